#!/usr/bin/python3
"""Writes the bad-input corpus of tests/bad/: small glTF, GLB, image and scene-card files, and
cases.json, the manifest that tests/test_bad_inputs.cpp runs against the real iblab binary.

Each case: the command and its arguments ({bad}: this folder, {scenes}: scenes/, {out}: the test's
scratch folder, where every output goes), the exit status it must have (non-zero for bad input;
0 for the inputs that are accepted with a warning), and the words stderr must hold. A failing case
must leave nothing in {out}.

Run from anywhere: /usr/bin/python3 tests/bad/make_cases.py (rewrites the files in place).
"""
import base64
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
cases = []


def write(name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(HERE, name), mode) as f:
        f.write(data)


def case(name, command, args, expect, status="fail"):
    cases.append({"name": name, "command": command, "args": args, "expect": expect, "status": status})


# --- glTF -------------------------------------------------------------------------------------
def quad_buffer(positions=None, indices=None, normals=True):
    """A unit quad in the z = 0 plane facing +Z: positions, normals, uint16 indices."""
    if positions is None:
        positions = [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0]
    if indices is None:
        indices = [0, 1, 2, 0, 2, 3]
    pos = struct.pack("<%df" % len(positions), *positions)
    nrm = struct.pack("<%df" % len(positions), *([0, 0, 1] * (len(positions) // 3))) if normals else b""
    idx = struct.pack("<%dH" % len(indices), *indices)
    while len(idx) % 4:
        idx += b"\0"
    return pos, nrm, idx


def quad_gltf(positions=None, indices=None, normals=True, uri=None, count=None):
    pos, nrm, idx = quad_buffer(positions, indices, normals)
    data = pos + nrm + idx
    n_vertices = len(pos) // 12
    n_indices = len(indices) if indices is not None else 6
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)}]
    accessors = [{"bufferView": 0, "componentType": 5126, "type": "VEC3",
                  "count": count if count is not None else n_vertices,
                  "min": [-1, -1, 0], "max": [1, 1, 0]}]
    attributes = {"POSITION": 0}
    if normals:
        views.append({"buffer": 0, "byteOffset": len(pos), "byteLength": len(nrm)})
        accessors.append({"bufferView": 1, "componentType": 5126, "type": "VEC3", "count": n_vertices})
        attributes["NORMAL"] = 1
    views.append({"buffer": 0, "byteOffset": len(pos) + len(nrm), "byteLength": n_indices * 2})
    accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "type": "SCALAR",
                      "count": n_indices})
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"name": "quad", "primitives": [{"attributes": attributes,
                                                     "indices": len(accessors) - 1}]}],
        "buffers": [{"byteLength": len(data),
                     "uri": uri if uri else "data:application/octet-stream;base64," +
                     base64.b64encode(data).decode()}],
        "bufferViews": views,
        "accessors": accessors,
    }
    return doc, data


def glb(doc, data):
    js = json.dumps(doc).encode()
    while len(js) % 4:
        js += b" "
    bin_ = data
    while len(bin_) % 4:
        bin_ += b"\0"
    total = 12 + 8 + len(js) + 8 + len(bin_)
    return (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(js), 0x4E4F534A) + js +
            struct.pack("<II", len(bin_), 0x004E4942) + bin_)


def glb_doc(**kw):
    doc, data = quad_gltf(**kw)
    doc["buffers"] = [{"byteLength": len(data)}]
    return doc, data


def dump(doc):
    return json.dumps(doc, indent=1) + "\n"


RENDER = ["--env", "{bad}/wide_8x4.pfm", "--width", "8", "--height", "8", "--spp", "1", "-q",
          "-o", "{out}/r.exr"]


bad_gltfs = []  # (file, expect) of every glTF that render refuses: approx and bake-ao must too


def render_gltf(name, expect, status="fail"):
    case(name, "render", ["{bad}/" + name] + RENDER, expect, status)
    if status == "fail":
        bad_gltfs.append((name, expect))


good, good_data = quad_gltf()
write("good_quad.gltf", dump(good))
write("good_quad.glb", glb(*glb_doc()))

text = dump(good)
write("truncated.gltf", text[: len(text) // 2])
render_gltf("truncated.gltf", ["truncated.gltf"])

whole = glb(*glb_doc())
write("truncated.glb", whole[: len(whole) * 2 // 3])
render_gltf("truncated.glb", ["truncated.glb"])

write("bad_magic.glb", b"glTX" + whole[4:])
render_gltf("bad_magic.glb", ["bad_magic.glb"])

doc, data = glb_doc()
js = json.dumps(doc).encode()
write("glb_chunk_past_end.glb", struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js)) +
      struct.pack("<II", len(js) + 4096, 0x4E4F534A) + js)
render_gltf("glb_chunk_past_end.glb", ["glb_chunk_past_end.glb"])

write("not_json.gltf", "\x00\x01binary garbage, not JSON\n")
render_gltf("not_json.gltf", ["not_json.gltf"])

doc, data = quad_gltf()
doc["buffers"][0]["byteLength"] = len(data) + 64  # declares more than the data URI holds
write("buffer_short.gltf", dump(doc))
render_gltf("buffer_short.gltf", ["buffer_short.gltf"])

doc, data = quad_gltf()
doc["bufferViews"][0]["byteLength"] = len(data) + 100
write("view_past_buffer.gltf", dump(doc))
render_gltf("view_past_buffer.gltf", ["view_past_buffer.gltf"])

doc, data = quad_gltf(count=1000)
write("accessor_past_view.gltf", dump(doc))
render_gltf("accessor_past_view.gltf", ["accessor_past_view.gltf"])

doc, data = quad_gltf()
doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 99
write("accessor_missing.gltf", dump(doc))
render_gltf("accessor_missing.gltf", ["accessor_missing.gltf", "attributes.POSITION = 99", "accessors"])

doc, data = quad_gltf()
doc["accessors"][0]["type"] = "VEC2"
doc["accessors"][0]["count"] = 4
write("position_vec2.gltf", dump(doc))
render_gltf("position_vec2.gltf", ["position_vec2.gltf", "POSITION"])

doc, data = quad_gltf(indices=[0, 1, 2, 0, 2, 7])
write("index_past_vertices.gltf", dump(doc))
render_gltf("index_past_vertices.gltf", ["index_past_vertices.gltf", "index 7 out of range"])

doc, data = quad_gltf(indices=[0, 1, 2, 0])
write("indices_not_triangles.gltf", dump(doc))
render_gltf("indices_not_triangles.gltf", ["indices_not_triangles.gltf", "multiple of 3"])

nan = float("nan")
inf = float("inf")
doc, data = quad_gltf(positions=[-1, -1, 0, 1, nan, 0, 1, 1, 0, -1, 1, 0])
write("nan_position.gltf", dump(doc))
render_gltf("nan_position.gltf", ["nan_position.gltf", "POSITION", "not finite"])

doc, data = quad_gltf(positions=[-1, -1, 0, 1, -1, 0, inf, 1, 0, -1, 1, 0])
write("inf_position.gltf", dump(doc))
render_gltf("inf_position.gltf", ["inf_position.gltf", "POSITION", "not finite"])

doc, data = quad_gltf()
doc["nodes"][0]["scale"] = [1e38, 1e38, 1e38]
doc["nodes"] = [{"children": [1], "scale": [1e38, 1e38, 1e38]}, {"mesh": 0, "scale": [1e38, 1e38, 1e38]}]
write("transform_overflow.gltf", dump(doc))
render_gltf("transform_overflow.gltf", ["transform_overflow.gltf", "not finite"])

# a triangle whose corners are one point, one on a line, and the quad's good triangle
doc, data = quad_gltf(positions=[-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0, 0, 0, 0, 0.5, 0.5, 0],
                      indices=[0, 1, 2, 4, 4, 4, 0, 4, 2])
write("degenerate_triangles.gltf", dump(doc))
render_gltf("degenerate_triangles.gltf", ["warning", "skipped 2 degenerate triangles"], status="ok")

doc, data = quad_gltf(indices=[0, 0, 1, 2, 2, 2])
write("only_degenerate.gltf", dump(doc))
render_gltf("only_degenerate.gltf", ["only_degenerate.gltf", "skipped 2 degenerate", "no triangles"])

doc, data = quad_gltf(normals=False)
write("no_normals.gltf", dump(doc))
render_gltf("no_normals.gltf", [], status="ok")  # shaded with the geometric normal

for name, uri in [("buffer_escape.gltf", "../../../../../../etc/passwd"),
                  ("buffer_escape_dotdot.gltf", "../scenes_outside.bin"),
                  ("buffer_absolute.gltf", "/etc/passwd")]:
    doc, data = quad_gltf(uri=uri)
    write(name, dump(doc))
    render_gltf(name, [name, "refused", "leave the scene's folder"])

doc, data = quad_gltf()
doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
doc["meshes"][0]["primitives"][0]["material"] = 0
doc["textures"] = [{"source": 0}]
doc["images"] = [{"uri": "../../../../etc/hostname.png"}]
write("image_escape.gltf", dump(doc))
render_gltf("image_escape.gltf", ["image_escape.gltf", "refused", "leave the scene's folder"])

doc, data = quad_gltf(uri="good_quad_missing.bin")
write("buffer_missing_file.gltf", dump(doc))
render_gltf("buffer_missing_file.gltf", ["buffer_missing_file.gltf", "good_quad_missing.bin"])

for name, ext in [("requires_draco.gltf", "KHR_draco_mesh_compression"),
                  ("requires_meshopt.gltf", "EXT_meshopt_compression")]:
    doc, data = quad_gltf()
    doc["extensionsUsed"] = [ext]
    doc["extensionsRequired"] = [ext]
    write(name, dump(doc))
    render_gltf(name, [name, "requires the extension " + ext])
doc, data = glb_doc()
doc["extensionsUsed"] = doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
write("requires_draco.glb", glb(doc, data))
render_gltf("requires_draco.glb", ["requires_draco.glb", "KHR_draco_mesh_compression"])

doc, data = quad_gltf()
del doc["scenes"], doc["scene"]
write("no_scene.gltf", dump(doc))
render_gltf("no_scene.gltf", ["no_scene.gltf", "no scene"])

doc, data = quad_gltf()
doc["nodes"] = [{"mesh": 0, "children": [0]}]
write("node_cycle.gltf", dump(doc))
render_gltf("node_cycle.gltf", ["node_cycle.gltf", "cycle"])

doc, data = quad_gltf()
doc["meshes"][0]["primitives"][0]["material"] = 3
write("material_missing.gltf", dump(doc))
render_gltf("material_missing.gltf", ["material_missing.gltf", "material"])

for name, ior in [("ior_zero.gltf", 0.0), ("ior_negative.gltf", -1.5)]:
    doc, data = quad_gltf()
    doc["extensionsUsed"] = ["KHR_materials_transmission", "KHR_materials_ior"]
    doc["materials"] = [{"name": "glass", "extensions": {
        "KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_ior": {"ior": ior}}}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    write(name, dump(doc))
    render_gltf(name, [name, "ior"])

# every bound of the glTF 2.0 schema that iblab reads, and the spec's "must" rules (gltf_bounds_cases.py)
import gltf_bounds_cases  # noqa: E402 (beside this file)
gltf_bounds_cases.add_cases(write=write, case=case, render_gltf=render_gltf, quad_gltf=quad_gltf,
                            glb_doc=glb_doc, glb=glb, dump=dump)

# --- environment maps -------------------------------------------------------------------------
def pfm(width, height, value=(1.0, 1.0, 1.0), special=None):
    """A little-endian RGB portable float map; special = ((x, y), (r, g, b)) for one texel."""
    rows = []
    for y in range(height):
        row = b""
        for x in range(width):
            v = special[1] if special and special[0] == (x, y) else value
            row += struct.pack("<3f", *v)
        rows.append(row)
    return ("PF\n%d %d\n-1.0\n" % (width, height)).encode() + b"".join(reversed(rows))  # bottom row first


bad_maps = []  # (card, map, format, expect) of every map that render refuses: approx and irradiance too


def render_env(name, expect, status="fail", fmt=None):
    """The map through a card (with its format), so that every route into load_envmap is covered."""
    card = {"gltf": "good_quad.gltf", "environment": {"file": name}, "film": {"width": 8, "height": 8}}
    if fmt:
        card["environment"]["format"] = fmt
    card_name = "card_env_" + os.path.splitext(name)[0] + (("_" + fmt) if fmt else "") + ".json"
    write(card_name, dump(card))
    case(card_name, "render", ["{bad}/" + card_name, "--spp", "1", "-q", "-o", "{out}/r.exr"], expect, status)
    if status == "fail":
        bad_maps.append((card_name, name, fmt, expect))


write("nan_texel.pfm", pfm(8, 4, special=((3, 1), (1, nan, 1))))
render_env("nan_texel.pfm", ["nan_texel.pfm", "texel (3, 1)", "NaN"])
write("inf_texel.pfm", pfm(8, 4, special=((5, 2), (inf, 1, 1))))
render_env("inf_texel.pfm", ["inf_texel.pfm", "texel (5, 2)", "Inf"])
write("negative_texels.pfm", pfm(8, 4, special=((0, 0), (-1, 0.5, 0.5))))
render_env("negative_texels.pfm", ["warning", "1 texels with negative values clamped"], status="ok")
write("tall_30x90.pfm", pfm(30, 90))
render_env("tall_30x90.pfm", ["tall_30x90.pfm", "30x90", "not a lat-long map"], fmt="latlong")
render_env("tall_30x90.pfm", ["tall_30x90.pfm", "cannot tell the layout"])
write("one_texel.pfm", pfm(1, 1))
render_env("one_texel.pfm", ["one_texel.pfm", "too small"])
render_env("one_texel.pfm", ["one_texel.pfm", "too small"], fmt="angular")
write("tiny_2x1.pfm", pfm(2, 1))
render_env("tiny_2x1.pfm", ["tiny_2x1.pfm", "too small"])
write("wide_8x4.pfm", pfm(8, 4))
render_env("wide_8x4.pfm", ["wide_8x4.pfm", "cube map must be"], fmt="cube")
render_env("wide_8x4.pfm", ["wide_8x4.pfm", "angular map must be square"], fmt="angular")
render_env("wide_8x4.pfm", ["wide_8x4.pfm", "unknown environment format 'panorama'"], fmt="panorama")
# a header that claims 200000 x 100000 texels, with four texels of data
write("huge_header.pfm", b"PF\n200000 100000\n-1.0\n" + struct.pack("<12f", *([1.0] * 12)))
render_env("huge_header.pfm", ["huge_header.pfm"])
# a header of 800 x 400 texels, with four texels of data: refused before allocating
write("short_data.pfm", b"PF\n800 400\n-1.0\n" + struct.pack("<12f", *([1.0] * 12)))
render_env("short_data.pfm", ["short_data.pfm", "too short for the 800x400 pixels"])
with open(os.path.join(ROOT, "tests", "data", "sunrise.exr"), "rb") as f:
    exr = f.read()
write("truncated.exr", exr[:3000])
render_env("truncated.exr", ["truncated.exr"])


def exr_declaring(key, size, length):
    """sunrise.exr's first `length` bytes, the attribute whose name and type end in `key` declaring
    `size` bytes."""
    at = exr.index(key) + len(key)
    return (exr[:at] + struct.pack("<i", size) + exr[at + 4:])[:length]


# a header attribute that declares 2 GB in a file of 2000 bytes (OpenEXR would allocate it first)
write("exr_attribute_huge.exr", exr_declaring(b"compression\0compression\0", 0x7fffff00, 2000))
render_env("exr_attribute_huge.exr", ["exr_attribute_huge.exr", "header is invalid", "Invalid size 2147483392"])
# found by the environment-map fuzzer: a string attribute declaring 1.3 GB (OpenEXR's C++ library
# allocated it, 1.4 GB of memory, before finding the file too short)
write("exr_string_huge.exr", exr_declaring(b"string\0", 0x4D4D4DBB, 1657))
render_env("exr_string_huge.exr", ["exr_string_huge.exr", "header is invalid", "Invalid size 1296911803"])
write("not_an_image.exr", "this is not an OpenEXR file\n")
render_env("not_an_image.exr", ["not_an_image.exr", "cannot read image"])
render_env("no_such_map.exr", ["no_such_map.exr"])

# --- scene cards ------------------------------------------------------------------------------
bad_cards = []  # (card, expect) of every card that render refuses for what it says: approx too


def render_card(name, card, expect, extra=()):
    write(name, card if isinstance(card, str) else dump(card))
    case(name, "render", ["{bad}/" + name, "--spp", "1", "-q", "-o", "{out}/r.exr"] + list(extra), expect)
    if not extra:
        bad_cards.append((name, expect))


ENV = {"file": "wide_8x4.pfm"}
render_card("card_bad_json.json", '{"gltf": "good_quad.gltf", "film": {"width": 8,\n',
            ["card_bad_json.json", "not a scene card"])
render_card("card_not_object.json", "[1, 2, 3]\n", ["card_not_object.json", "JSON object"])
render_card("card_unknown_key.json", {"gltf": "good_quad.gltf", "environment": ENV, "lights": 2},
            ["card_unknown_key.json", "unknown key 'lights'"])
render_card("card_unknown_env_key.json", {"gltf": "good_quad.gltf", "environment": dict(ENV, exposure=2)},
            ["card_unknown_env_key.json", "unknown key 'exposure' in environment"])
render_card("card_missing_gltf.json", {"environment": ENV}, ["card_missing_gltf.json", "needs 'gltf'"])
render_card("card_gltf_wrong_type.json", {"gltf": 7, "environment": ENV},
            ["card_gltf_wrong_type.json", "'gltf'", "wrong type"])
render_card("card_film_wrong_type.json",
            {"gltf": "good_quad.gltf", "environment": ENV, "film": {"width": "wide", "height": 8}},
            ["card_film_wrong_type.json", "'width' in film"])
render_card("card_film_fraction.json",
            {"gltf": "good_quad.gltf", "environment": ENV, "film": {"width": 8.5, "height": 8}},
            ["card_film_fraction.json", "'width' in film must be an integer"])
render_card("card_film_huge_int.json",
            {"gltf": "good_quad.gltf", "environment": ENV, "film": {"width": 10**12, "height": 8}},
            ["card_film_huge_int.json", "'width' in film must be an integer"])
render_card("card_film_negative.json",
            {"gltf": "good_quad.gltf", "environment": ENV, "film": {"width": -5, "height": 8}},
            ["card_film_negative.json", "out of range"])
render_card("card_film_absurd.json",
            {"gltf": "good_quad.gltf", "environment": ENV, "film": {"width": 1000000, "height": 1000000}},
            ["card_film_absurd.json", "out of range"])
# within the film limit, but its sums and layers would need more memory than the machine has
render_card("card_film_memory.json",
            {"gltf": "good_quad.gltf", "environment": ENV, "film": {"width": 16384, "height": 16384}},
            ["card_film_memory.json", "GiB of memory"],
            extra=["--aov", "albedo,normal,irradiance,visible_irradiance,variance,depth,ao"])
render_card("card_env_not_object.json", {"gltf": "good_quad.gltf", "environment": "sky.exr"},
            ["card_env_not_object.json", "'environment' must be an object"])
render_card("card_intensity_negative.json",
            {"gltf": "good_quad.gltf", "environment": dict(ENV, intensity=-1)},
            ["card_intensity_negative.json", "intensity"])
render_card("card_rotation_string.json",
            {"gltf": "good_quad.gltf", "environment": dict(ENV, rotation_deg="north")},
            ["card_rotation_string.json", "'rotation_deg' in environment has the wrong type"])
render_card("card_camera_missing.json", {"gltf": "good_quad.gltf", "environment": ENV, "camera": 5},
            ["card_camera_missing.json", "camera 5 does not exist"])
render_card("card_camera_fov.json", {"gltf": "good_quad.gltf", "environment": ENV,
                                     "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "yfov_deg": 0}},
            ["card_camera_fov.json", "yfov_deg"])
render_card("card_gltf_missing_file.json", {"gltf": "nowhere.gltf", "environment": ENV},
            ["card_gltf_missing_file.json", "nowhere.gltf", "does not exist"])
render_card("card_gltf_draco.json", {"gltf": "requires_draco.gltf", "environment": ENV},
            ["requires_draco.gltf", "KHR_draco_mesh_compression"])

# --- options ----------------------------------------------------------------------------------
GOOD_CARD = "{bad}/card_env_wide_8x4_latlong.json"
render_env("wide_8x4.pfm", [], status="ok", fmt="latlong")  # the good card the option cases use
case("render_spp_zero", "render", [GOOD_CARD, "--spp", "0", "-o", "{out}/r.exr"],
     ["--spp: must be a positive number, not '0'"])
case("render_ao_distance_nan", "render", [GOOD_CARD, "--ao-distance", "nan", "-o", "{out}/r.exr"],
     ["--ao-distance", "positive number"])
case("render_unknown_option", "render", [GOOD_CARD, "--sp", "4", "-o", "{out}/r.exr"], ["--sp"])
case("render_width_negative", "render", [GOOD_CARD, "--width", "-4", "-o", "{out}/r.exr"], ["--width"])
case("render_output_not_exr", "render", [GOOD_CARD, "--spp", "1", "-q", "-o", "{out}/r.png"],
     ["r.png", "must be an .exr"])
case("render_unknown_aov", "render", [GOOD_CARD, "--aov", "albedo,glow", "-o", "{out}/r.exr"],
     ["unknown value 'glow'"])
case("render_missing_scene", "render", ["{bad}/no_such_card.json", "-o", "{out}/r.exr"],
     ["no_such_card.json", "no such file"])
case("render_gltf_without_env", "render", ["{bad}/good_quad.gltf", "-o", "{out}/r.exr"],
     ["good_quad.gltf", "--env"])

# approx, irradiance, bake-ao and compare with the same inputs
APPROX = ["--width", "8", "--height", "8", "-o", "{out}/a.exr"]
case("approx_eta_zero", "approx", [GOOD_CARD, "--eta", "0"] + APPROX, ["--eta"])
case("approx_eta_nan", "approx", [GOOD_CARD, "--eta", "nan"] + APPROX, ["--eta", "positive number"])
case("approx_fresnel_power_inf", "approx", [GOOD_CARD, "--fresnel-power", "inf"] + APPROX,
     ["--fresnel-power", "positive number"])
case("approx_etas_negative", "approx", [GOOD_CARD, "--etas", "0.6,-0.7,0.7"] + APPROX, ["--etas"])
case("approx_draco", "approx", ["{bad}/requires_draco.gltf", "--env", "{bad}/wide_8x4.pfm"] + APPROX,
     ["requires_draco.gltf", "KHR_draco_mesh_compression"])
case("approx_buffer_escape", "approx", ["{bad}/buffer_escape.gltf", "--env", "{bad}/wide_8x4.pfm"] + APPROX,
     ["buffer_escape.gltf", "leave the scene's folder"])
case("approx_nan_map", "approx", ["{bad}/good_quad.gltf", "--env", "{bad}/nan_texel.pfm"] + APPROX,
     ["nan_texel.pfm", "NaN"])
case("approx_tall_latlong", "approx", ["{bad}/card_env_tall_30x90_latlong.json"] + APPROX,
     ["tall_30x90.pfm", "not a lat-long map"])
case("approx_unknown_key", "approx", ["{bad}/card_unknown_key.json"] + APPROX, ["unknown key 'lights'"])
case("approx_truncated_glb", "approx", ["{bad}/truncated.glb", "--env", "{bad}/wide_8x4.pfm"] + APPROX,
     ["truncated.glb"])

IRR = ["-o", "{out}/i.exr"]
case("irradiance_nan", "irradiance", ["{bad}/nan_texel.pfm"] + IRR, ["nan_texel.pfm", "NaN"])
case("irradiance_one_texel", "irradiance", ["{bad}/one_texel.pfm"] + IRR, ["one_texel.pfm", "too small"])
case("irradiance_tall_latlong", "irradiance", ["{bad}/tall_30x90.pfm", "--format", "latlong"] + IRR,
     ["tall_30x90.pfm", "not a lat-long map"])
case("irradiance_truncated", "irradiance", ["{bad}/truncated.exr"] + IRR, ["truncated.exr"])
case("irradiance_huge_header", "irradiance", ["{bad}/huge_header.pfm"] + IRR, ["huge_header.pfm"])
case("irradiance_size_absurd", "irradiance", ["{bad}/wide_8x4.pfm", "--size", "100000x50000"] + IRR,
     ["--size", "out of range"])
case("irradiance_size_garbage", "irradiance", ["{bad}/wide_8x4.pfm", "--size", "big"] + IRR, ["--size"])

BAKE = ["-o", "{out}/b.glb"]
case("bake_ao_truncated", "bake-ao", ["{bad}/truncated.glb"] + BAKE, ["truncated.glb"])
case("bake_ao_escape", "bake-ao", ["{bad}/buffer_escape.gltf"] + BAKE, ["leave the scene's folder"])
case("bake_ao_draco", "bake-ao", ["{bad}/requires_draco.glb"] + BAKE, ["KHR_draco_mesh_compression"])
case("bake_ao_nan", "bake-ao", ["{bad}/nan_position.gltf"] + BAKE, ["nan_position.gltf", "not finite"])
case("bake_ao_index", "bake-ao", ["{bad}/index_past_vertices.gltf"] + BAKE, ["out of range"])
case("bake_ao_max_distance_inf", "bake-ao", ["{bad}/good_quad.gltf", "--max-distance", "inf"] + BAKE,
     ["--max-distance", "positive number"])
case("bake_ao_rays_zero", "bake-ao", ["{bad}/good_quad.gltf", "--rays", "0"] + BAKE, ["--rays"])

write("small_8x4.pfm", pfm(8, 4, (0.5, 0.5, 0.5)))
write("small_8x8.pfm", pfm(8, 8, (0.5, 0.5, 0.5)))
case("compare_sizes_differ", "compare", ["{bad}/small_8x4.pfm", "{bad}/small_8x8.pfm", "-o", "{out}/c.json"],
     ["8x4", "8x8"])
case("compare_truncated", "compare", ["{bad}/truncated.exr", "{bad}/small_8x4.pfm", "-o", "{out}/c.json"],
     ["truncated.exr"])
case("compare_nan", "compare", ["{bad}/nan_texel.pfm", "{bad}/small_8x4.pfm", "-o", "{out}/c.json"],
     ["nan_texel.pfm"])
case("compare_missing", "compare", ["{bad}/small_8x4.pfm", "{bad}/nowhere.exr", "-o", "{out}/c.json"],
     ["nowhere.exr"])

# --- every option, each outside the range its method gives it (cli/commands.cpp states them) ----
R = ["-q", "-o", "{out}/r.exr"]
A = ["--width", "8", "--height", "8", "-o", "{out}/a.exr"]
ST = ["-o", "{out}/study"]
OPTION_CASES = [  # command, its other arguments, the option, a value outside its range, the words expected
    ("render", [GOOD_CARD] + R, "--time", "0", "positive number"),
    ("render", [GOOD_CARD] + R, "--time", "nan", "positive number"),
    ("render", [GOOD_CARD] + R, "--threads", "-1", "non-negative number"),
    ("render", [GOOD_CARD] + R, "--max-depth", "-1", "non-negative number"),
    ("render", [GOOD_CARD] + R, "--seed", "-1", "whole number from 0"),
    ("render", [GOOD_CARD] + R, "--seed", "1.5", "whole number from 0"),
    ("render", [GOOD_CARD] + R, "--height", "0", "positive number"),
    ("render", [GOOD_CARD] + R, "--checkpoint-every", "-1", "non-negative number"),
    ("render", [GOOD_CARD] + R, "--integrator", "bidirectional", "bidirectional"),
    ("render", [GOOD_CARD] + R, "--light-sampling", "cosine", "cosine"),
    ("render", [GOOD_CARD] + R, "--sample-range", "5:2", "0 <= A < B"),
    ("approx", [GOOD_CARD] + A, "--fresnel-power", "0", "positive number"),
    ("approx", [GOOD_CARD] + A, "--fresnel-power", "-5", "positive number"),
    ("approx", [GOOD_CARD] + A, "--shininess", "0", "positive number"),
    ("approx", [GOOD_CARD] + A, "--ao-rays", "0", "positive number"),
    ("approx", [GOOD_CARD] + A, "--spp", "-2", "positive number"),
    ("approx", [GOOD_CARD] + A, "--seed", "-1", "whole number from 0"),
    ("approx", [GOOD_CARD] + A, "--irradiance", "spherical", "spherical"),
    ("approx", [GOOD_CARD] + A, "--etas", "0.6,0.7", "three positive numbers"),
    ("approx", [GOOD_CARD] + A, "--etas", "0.6,0.7,1e39", "three positive numbers"),  # Inf as a float
    ("approx", [GOOD_CARD] + A, "--eta", "1e39", "positive number"),  # Inf as a float
    ("approx", [GOOD_CARD] + A, "--eta", "1e-50", "positive number"),  # zero as a float
    ("approx", [GOOD_CARD] + A, "--toon-ramps", "{bad}/small_8x4.pfm", "three images"),
    ("irradiance", ["{bad}/wide_8x4.pfm"] + IRR, "--size", "0x0", "positive whole numbers"),
    ("irradiance", ["{bad}/wide_8x4.pfm"] + IRR, "--size", "64x32px", "positive whole numbers"),
    ("irradiance", ["{bad}/wide_8x4.pfm"] + IRR, "--format", "mercator", "mercator"),
    ("irradiance", ["{bad}/wide_8x4.pfm"] + IRR, "--method", "montecarlo", "montecarlo"),
    ("envconvert", ["{bad}/wide_8x4.pfm", "--to", "cube", "-o", "{out}/c.exr"], "--size", "-4",
     "positive whole numbers"),
    ("envconvert", ["{bad}/wide_8x4.pfm", "-o", "{out}/c.exr"], "--to", "sphere", "sphere"),
    ("envconvert", ["{bad}/wide_8x4.pfm", "--to", "cube", "-o", "{out}/c.exr"], "--format", "mercator",
     "mercator"),
    ("bake-ao", ["{bad}/good_quad.gltf"] + BAKE, "--seed", "-1", "whole number from 0"),
    ("bake-ao", ["{bad}/good_quad.gltf"] + BAKE, "--max-distance", "0", "positive number"),
    ("compare", ["{bad}/small_8x4.pfm", "{bad}/small_8x4.pfm", "-o", "{out}/c.json"], "--map-max", "0",
     "positive number"),
    ("compare", ["{bad}/small_8x4.pfm", "{bad}/small_8x4.pfm", "-o", "{out}/c.json"], "--colormap", "viridis",
     "viridis"),
    ("compare", ["{bad}/small_8x4.pfm", "{bad}/small_8x4.pfm", "-o", "{out}/c.json"], "--map-kind", "loudness",
     "loudness"),
    ("fit fresnel", ["-o", "{out}/f.json"], "--ior", "1", "above 1"),
    ("fit fresnel", ["-o", "{out}/f.json"], "--ior", "nan", "above 1"),
    ("fit fresnel", ["-o", "{out}/f.json"], "--samples", "0", "positive number"),
    ("fit fresnel", ["-o", "{out}/f.json"], "--bins", "0", "positive number"),
    ("fit fresnel", ["-o", "{out}/f.json"], "--weight", "sine", "sine"),
    ("fit image", [GOOD_CARD, "--reference", "{bad}/small_8x8.pfm", "-o", "{out}/f.json"], "--spp", "0",
     "positive number"),
    ("fit image", [GOOD_CARD, "--reference", "{bad}/small_8x8.pfm", "-o", "{out}/f.json"], "--fresnel-power",
     "0", "positive number"),
    ("fit image", [GOOD_CARD, "--reference", "{bad}/small_8x8.pfm", "-o", "{out}/f.json"], "--params",
     "eta,gamma", "gamma"),
    ("fit ao-bounce", [GOOD_CARD, "--reference", "{bad}/small_8x8.pfm", "-o", "{out}/f.json"], "--width", "0",
     "positive number"),
    ("study", [GOOD_CARD] + ST, "--budget", "flip=1.5", "from 0 to 1"),
    ("study", [GOOD_CARD] + ST, "--budget", "ssim=0", "above 0 and at most 1"),
    ("study", [GOOD_CARD] + ST, "--budget", "relmse=-1", "0 or more"),
    ("study", [GOOD_CARD] + ST, "--budget", "psnr=30", "psnr"),
    ("study", [GOOD_CARD] + ST, "--repeats", "0", "positive number"),
    ("study", [GOOD_CARD] + ST, "--reference-noise", "0", "positive number"),
    ("study", [GOOD_CARD] + ST, "--reference-time", "-1", "positive number"),
    ("study", [GOOD_CARD] + ST, "--reference-max-seconds", "0", "positive number"),
    ("study", [GOOD_CARD] + ST, "--direct-spp", "0", "positive number"),
    ("study", [GOOD_CARD] + ST, "--sweeps", "every", "every"),
    ("sweep", ["fresnel", "-o", "{out}/s"], "--env", "{bad}/no_such_map.exr", "uses no environment map"),
    ("sweep", ["refraction", "-o", "{out}/s"], "--env", "{bad}/wide_8x4.pfm", "uses no environment map"),
    ("sweep", ["sh-ringing", "--quick", "-o", "{out}/s"], "--env", "{bad}/no_such_map.exr", "no such file"),
    ("farm plan", [GOOD_CARD, "--spp", "8", "-o", "{out}/farm"], "--shards", "0", "positive number"),
    ("farm plan", [GOOD_CARD, "--shards", "2", "-o", "{out}/farm"], "--spp", "0", "positive number"),
    ("farm plan", [GOOD_CARD, "--spp", "4", "-o", "{out}/farm"], "--shards", "8", "between 1 and --spp"),
    ("farm run", ["{bad}/no_plan.json"], "--jobs", "0", "positive number"),
    ("farm run", ["{bad}/no_plan.json"], "--cpus-per-task", "0", "positive number"),
    ("farm run", ["{bad}/no_plan.json"], "--engine", "kubernetes", "kubernetes"),
]
for command, others, option, value, words in OPTION_CASES:
    case(f"{command} {option} {value}", command, others + [option, value], [option, words])
case("merge_missing_part", "merge", ["{bad}/no_such_part.exr", "-o", "{out}/m.exr"], ["no_such_part.exr"])
case("sweep_unknown", "sweep", ["spectral", "-o", "{out}/s"], ["spectral"])

# options that the other choices leave unused: a warning, and the command runs
UNUSED_CASES = [  # command, arguments, the option warned about
    ("render", [GOOD_CARD, "--spp", "1", "--ao-distance", "2"] + R, "--ao-distance"),
    ("approx", [GOOD_CARD, "--shininess", "8"] + A, "--shininess"),
    ("approx", [GOOD_CARD, "--style", "toon", "--fresnel-power", "3"] + A, "--fresnel-power"),
    ("approx", [GOOD_CARD, "--irradiance", "map", "--window", "hann"] + A, "--window"),
    ("approx", [GOOD_CARD, "--fresnel", "exact", "--fresnel-power", "3"] + A, "--fresnel-power"),
    ("approx", [GOOD_CARD, "--ao", "none", "--ao-rays", "16"] + A, "--ao-rays"),
    ("approx", [GOOD_CARD, "--eta", "0.7", "--etas", "0.6,0.65,0.7"] + A, "--eta"),
    ("irradiance", ["{bad}/wide_8x4.pfm", "--method", "convolve", "--window", "hann", "--size", "8x4"] + IRR,
     "--window"),
    ("compare", ["{bad}/small_8x4.pfm", "{bad}/small_8x4.pfm", "--colormap", "magma", "-o", "{out}/c.json"],
     "--colormap"),
]
for command, args, option in UNUSED_CASES:
    case(f"{command} unused {option}", command, args, ["warning: " + option, "ignored"], status="ok")

# --- every command that reads a kind of file, with every bad file of that kind ----------------
for name, expect in bad_gltfs:
    case("approx " + name, "approx", ["{bad}/" + name, "--env", "{bad}/wide_8x4.pfm"] + APPROX, expect)
    case("bake-ao " + name, "bake-ao", ["{bad}/" + name] + BAKE, expect)
for card_name, expect in bad_cards:  # the card's own film size: --width would override a bad one
    case("approx " + card_name, "approx", ["{bad}/" + card_name, "-o", "{out}/a.exr"], expect)
for card_name, name, fmt, expect in bad_maps:
    case("approx " + card_name, "approx", ["{bad}/" + card_name] + APPROX, expect)
    # a format that is no layout's name is refused as an option (the card's is read by the loader)
    known = fmt in (None, "auto", "latlong", "cube", "angular")
    case("irradiance " + card_name, "irradiance",
         ["{bad}/" + name] + (["--format", fmt] if fmt else []) + IRR, expect if known else ["--format", fmt])
# the maps that are bad as images (not only as a layout) against compare, as either image
for name in ["nan_texel.pfm", "inf_texel.pfm", "huge_header.pfm", "truncated.exr", "not_an_image.exr",
             "exr_attribute_huge.exr", "no_such_map.exr"]:
    case("compare test " + name, "compare", ["{bad}/" + name, "{bad}/small_8x4.pfm", "-o", "{out}/c.json"],
         [name])
    case("compare reference " + name, "compare",
         ["{bad}/small_8x4.pfm", "{bad}/" + name, "-o", "{out}/c.json"], [name])

write("cases.json", json.dumps(cases, indent=1) + "\n")
print("wrote %d cases to %s" % (len(cases), os.path.join(HERE, "cases.json")))
