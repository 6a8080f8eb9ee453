"""Render an independent reference of an iblab scene with Blender Cycles.

Run inside Blender (Debian 12's blender 3.4.1 works), headless:

    blender -b --factory-startup --python-exit-code 1 -P tools/cycles_reference.py -- \\
        scenes/default.json --width 160 --height 120 --spp 1024 -o ref.exr
    blender -b --factory-startup --python-exit-code 1 -P tools/cycles_reference.py -- \\
        model.glb --env scenes/env/courtyard.exr --spp 1024 -o ref.exr

The scene is a scene card (../shared/CONVENTIONS.md section 5) or a .gltf/.glb with --env.
Geometry comes from Blender's bundled glTF importer; everything that decides what the image
means is set here from the glTF JSON and the card, so that Cycles renders the conventions:

- materials (section 4): Lambertian -> Diffuse BSDF (roughness 0); mirror -> Glossy BSDF, Sharp;
  glossy metal -> Glossy BSDF, GGX, roughness r (Cycles' alpha = r^2, as glTF's); transmission ->
  Glass BSDF, Sharp, IOR from KHR_materials_ior (default 1.5), or where the glass is tinted a
  tinted Refraction BSDF and a white Glossy BSDF, Sharp, mixed by a Fresnel node (iblab tints
  the transmission only; Cycles' Glass BSDF would tint the reflection too); no material ->
  Lambertian 0.8.
  The colour is the base colour factor, times the importer's base colour texture chain if any,
  its byte sRGB images decoded to linear float texel by texel (so filtered as iblab filters).
  Cycles 3.4 has no dispersion: KHR_materials_dispersion is ignored with a warning. Cycles' GGX
  uses the separable Smith G (iblab: height-correlated).
- punctual lights (section 4): directional -> Sun of strength = intensity (the irradiance it
  gives), angle 0; point -> Point of power 4 pi x intensity (its radiant intensity), radius 0;
  times the colour; not the importer's 683 lm/W. Spot lights and range are ignored, as by iblab.
  Only the scene's nodes are rendered (the importer would bring in every node).
- environment (section 2): lat-long only, Environment Texture with Closest interpolation,
  strength = intensity, rotation_deg about glTF +Y = Blender +Z (a Mapping node), world MIS on.
- camera (section 1): rebuilt from the glTF node's world transform (or the card's eye/target),
  sensor fit vertical with angle_y = yfov, so the aspect comes from the film.
- Cycles: CPU, box filter of width 1 (one pixel), no denoising, no adaptive sampling, no
  clamping, no glossy filter, caustics on, 64 bounces of every kind, no shadow terminator
  offsets, view transform Standard. The output is a float32 linear OpenEXR (R, G, B).

--direct renders iblab's `direct` integrator: a diffuse or rough glossy point gets light straight
from the environment, by light and BSDF sampling with MIS, and the path ends at the next surface;
mirror and glass chains are followed as before. Diffuse bounces are set to 0 for it. A rough glossy
bounce is a glossy one to Cycles, like a mirror's, so no bounce limit can end the one and not the
other: every material instead turns black, with no BSDF, for a ray that comes from a glossy
bounce that is not singular (Light Path: Is Glossy Ray and not Is Singular Ray). --diffuse-bounces,
--glossy-bounces and --transmission-bounces set each limit (64 by default).

--stats FILE writes a JSON of what the render measured: render_seconds (the wall time of Cycles'
render call: scene sync, BVH, the world's importance map, every sample; not Blender's start-up,
the glTF import or writing the file), render_cpu_seconds (the CPU time of every thread over the
same call), spp, width, height, seed, threads, bounces, Blender version.

--index FILE also writes Cycles' object index pass (glTF node index + 1, 0 for the background;
the first sample's object, not a filtered value) as a float EXR, for per-object masks.
"""
import argparse
import json
import math
import os
import shutil
import struct
import sys
import tempfile
import time

import bpy
from mathutils import Matrix

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gltf_file import read_gltf  # noqa: E402

# glTF (Y up) to Blender (Z up), as the importer does: (x, y, z) -> (x, -z, y).
Y_UP_TO_Z_UP = Matrix(((1, 0, 0, 0), (0, 0, -1, 0), (0, 1, 0, 0), (0, 0, 0, 1)))
MATERIAL_PREFIX = "iblab_material_"
LIGHT_PREFIX = "iblab_light_"


def fail(message):
    print("cycles_reference.py: error: " + message, file=sys.stderr)
    sys.exit(1)


def warn(message):
    print("cycles_reference.py: warning: " + message, file=sys.stderr)


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="cycles_reference.py", description=__doc__.split("\n")[0])
    p.add_argument("scene", help="scene card (.json) or .gltf/.glb")
    p.add_argument("-o", "--output", required=True, help="output OpenEXR (linear float RGB)")
    p.add_argument("--env", help="lat-long environment map (required with a .gltf/.glb)")
    p.add_argument("--intensity", type=float, help="environment intensity (overrides the card)")
    p.add_argument("--rotation-deg", type=float, help="environment rotation about +Y (overrides the card)")
    p.add_argument("--width", type=int, help="film width (overrides the card; default 640)")
    p.add_argument("--height", type=int, help="film height (overrides the card; default 480)")
    p.add_argument("--spp", type=int, default=1024, help="samples per pixel (1024)")
    p.add_argument("--seed", type=int, default=0, help="Cycles seed (0)")
    p.add_argument("--threads", type=int, default=0, help="CPU threads (0: every core)")
    p.add_argument("--index", help="also write the object index pass here (float EXR)")
    p.add_argument("--direct", action="store_true",
                   help="iblab's direct integrator: no diffuse bounces (same as --diffuse-bounces 0)")
    for kind in ("diffuse", "glossy", "transmission"):
        p.add_argument("--%s-bounces" % kind, type=int, default=64, help="most %s bounces (64)" % kind)
    p.add_argument("--stats", help="also write what the render measured here (JSON)")
    args = p.parse_args(argv)
    if args.direct:
        args.diffuse_bounces = 0
    for kind in ("diffuse", "glossy", "transmission"):
        if not 0 <= getattr(args, kind + "_bounces") <= 1024:
            p.error("--%s-bounces must be in [0, 1024]" % kind)
    return args


def load_card(args):
    """Return (gltf path, environment dict, camera (index or dict), width, height)."""
    path = os.path.abspath(args.scene)
    env = {"file": None, "format": "auto", "intensity": 1.0, "rotation_deg": 0.0}
    camera, width, height = 0, 640, 480
    if path.lower().endswith(".json"):
        with open(path) as f:
            card = json.load(f)
        base = os.path.dirname(path)
        if "gltf" not in card:
            fail("%s: the card has no 'gltf'" % path)
        gltf = os.path.join(base, card["gltf"])
        env.update(card.get("environment", {}))
        if env["file"]:
            env["file"] = os.path.join(base, env["file"])
        camera = card.get("camera", 0)
        width = card.get("film", {}).get("width", width)
        height = card.get("film", {}).get("height", height)
    else:
        gltf = path
    if args.env:
        env["file"] = os.path.abspath(args.env)
    if args.intensity is not None:
        env["intensity"] = args.intensity
    if args.rotation_deg is not None:
        env["rotation_deg"] = args.rotation_deg
    if not env["file"]:
        fail("no environment map: give a card with one or --env")
    return gltf, env, camera, args.width or width, args.height or height


def write_tagged_copy(path, doc, binary, directory):
    """A copy of the glTF whose materials (one added for primitives without one) and punctual lights
    are named by index, so that the importer's Blender materials and lights can be told apart
    exactly, without what iblab ignores and the importer would render (vertex colours, base colour
    textures on TEXCOORD_1+, texture transforms, nodes outside the scene). External URIs made
    absolute."""
    doc = json.loads(json.dumps(doc))
    materials = doc.setdefault("materials", [])
    for i, m in enumerate(materials):
        m["name"] = MATERIAL_PREFIX + str(i)
    default_index = len(materials)
    materials.append({"name": MATERIAL_PREFIX + "default",
                      "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0],
                                               "metallicFactor": 0.0, "roughnessFactor": 1.0}})
    for mesh in doc.get("meshes", []):
        for prim in mesh.get("primitives", []):
            prim.setdefault("material", default_index)
            # iblab reads no vertex colours (the importer would multiply COLOR_0 into the colour)
            for key in [k for k in prim.get("attributes", {}) if k.startswith("COLOR_")]:
                del prim["attributes"][key]
    for m in materials:
        # nor a base colour texture on another UV set, nor a texture transform
        texture = m.get("pbrMetallicRoughness", {}).get("baseColorTexture")
        if texture is not None:
            if texture.get("texCoord", 0) != 0:
                del m["pbrMetallicRoughness"]["baseColorTexture"]
            texture.get("extensions", {}).pop("KHR_texture_transform", None)
    for i, light in enumerate(doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])):
        light["name"] = LIGHT_PREFIX + str(i)
    # The importer brings in every node, those outside the scene too; iblab renders the scene's
    # (the default one, else the first): the others are emptied.
    nodes, scenes = doc.get("nodes", []), doc.get("scenes", [])
    in_scene, todo = set(), list(scenes[doc.get("scene", 0)].get("nodes", [])) if scenes else []
    while todo:
        i = todo.pop()
        if i not in in_scene:
            in_scene.add(i)
            todo += nodes[i].get("children", [])
    for i, node in enumerate(nodes):
        if i not in in_scene:
            for key in ("mesh", "extensions"):
                node.pop(key, None)
    base = os.path.dirname(os.path.abspath(path))
    for item in doc.get("buffers", []) + doc.get("images", []):
        uri = item.get("uri")
        if uri and not uri.startswith("data:") and not os.path.isabs(uri):
            item["uri"] = os.path.join(base, uri).replace("\\", "/")
    if binary is None:
        out = os.path.join(directory, "scene.gltf")
        with open(out, "w") as f:
            json.dump(doc, f)
        return out
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    binary = binary + b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    out = os.path.join(directory, "scene.glb")
    with open(out, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return out


def node_matrix(node):
    if "matrix" in node:
        m = node["matrix"]  # column-major
        return Matrix([[m[c * 4 + r] for c in range(4)] for r in range(4)])
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    t, s = node.get("translation", [0.0, 0.0, 0.0]), node.get("scale", [1.0, 1.0, 1.0])
    rot = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
           [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
           [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return Matrix([[rot[r][c] * s[c] for c in range(3)] + [t[r]] for r in range(3)] + [[0, 0, 0, 1]])


def camera_from_gltf(doc, index):
    """(world matrix in glTF space, yfov, znear) of the first node of the scene showing camera index."""
    cameras = doc.get("cameras", [])
    if not 0 <= index < len(cameras) or cameras[index].get("type") != "perspective":
        fail("glTF camera %d is not a perspective camera" % index)
    nodes = doc.get("nodes", [])
    found = []

    def visit(i, parent):
        world = parent @ node_matrix(nodes[i])
        if nodes[i].get("camera") == index:
            found.append(world)
        for child in nodes[i].get("children", []):
            visit(child, world)

    for root in doc["scenes"][doc.get("scene", 0)]["nodes"] if doc.get("scenes") else range(len(nodes)):
        visit(root, Matrix.Identity(4))
    if not found:
        fail("no node of the scene shows glTF camera %d" % index)
    persp = cameras[index]["perspective"]
    return found[0], persp["yfov"], persp.get("znear", 0.01)


def camera_from_card(cam):
    eye, target = [float(v) for v in cam["eye"]], [float(v) for v in cam["target"]]
    up = [float(v) for v in cam.get("up", [0, 1, 0])]

    def norm(a):
        n = math.sqrt(sum(x * x for x in a))
        return [x / n for x in a]

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    back = norm([e - t for e, t in zip(eye, target)])  # the camera's +Z
    right = norm(cross(up, back))
    true_up = cross(back, right)
    m = Matrix([[right[r], true_up[r], back[r], eye[r]] for r in range(3)] + [[0, 0, 0, 1]])
    return m, math.radians(float(cam.get("yfov_deg", 40.0))), 0.01


def gltf_material(doc, index):
    """(kind, base colour factor RGB, roughness, ior) of a glTF material as CONVENTIONS section 4 reads it."""
    m = doc["materials"][index] if index < len(doc.get("materials", [])) else {}
    pbr = m.get("pbrMetallicRoughness", {})
    ext = m.get("extensions", {})
    color = pbr.get("baseColorFactor", [1.0, 1.0, 1.0, 1.0])[:3]
    metallic, roughness = pbr.get("metallicFactor", 1.0), pbr.get("roughnessFactor", 1.0)
    ior = ext.get("KHR_materials_ior", {}).get("ior", 1.5)
    if ext.get("KHR_materials_dispersion", {}).get("dispersion", 0.0) > 0:
        warn("material %d: KHR_materials_dispersion ignored (Cycles 3.4 has no dispersion)" % index)
    if ext.get("KHR_materials_transmission", {}).get("transmissionFactor", 0.0) > 0:
        return "glass", color, 0.0, ior
    if metallic >= 0.5:
        return ("mirror" if roughness == 0 else "glossy"), color, roughness, ior
    return "lambertian", color, 1.0, ior


def linear_texture(image, copies):
    """A float copy of a byte sRGB image with every texel decoded to linear (the IEC 61966-2-1
    curve), as iblab decodes a base colour texture before it filters (CONVENTIONS 4: albedo =
    factor x texture). Cycles filters a byte sRGB image's encoded values and decodes afterwards,
    which darkened every edge of a textured checker against iblab (relMSE 0.029 where the two
    renderers' noise was 3e-4). Float images are left as Blender reads them."""
    if image.is_float or image.colorspace_settings.name != "sRGB":
        return image
    if image.name not in copies:
        import numpy
        w, h = image.size
        texels = numpy.empty(w * h * 4, dtype=numpy.float32)
        image.pixels.foreach_get(texels)  # RGBA as encoded, bottom row first
        texels = texels.reshape(-1, 4)
        rgb = texels[:, :3]
        texels[:, :3] = numpy.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
        copy = bpy.data.images.new(image.name + "_linear", w, h, alpha=True, float_buffer=True)
        copy.colorspace_settings.name = "Linear"
        copy.pixels.foreach_set(texels.ravel())
        copies[image.name] = copy
    return copies[image.name]


def replace_material(mat, kind, color, roughness, ior, direct):
    """Rebuild mat's node tree output from one Cycles BSDF, keeping the importer's base colour chain.

    direct: the surface ends a path that comes from a rough glossy bounce (see --direct)."""
    tree = mat.node_tree
    principled = next((n for n in tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    color_source = None
    if principled is not None and principled.inputs["Base Color"].is_linked:
        color_source = principled.inputs["Base Color"].links[0].from_socket  # texture x factor
    for n in list(tree.nodes):
        if n.type in ("OUTPUT_MATERIAL", "BSDF_PRINCIPLED"):
            tree.nodes.remove(n)
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    out.target = "CYCLES"
    surface = None  # the BSDF's output, unless a mix of two
    if kind == "lambertian":
        bsdf = tree.nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Roughness"].default_value = 0.0
    elif kind in ("mirror", "glossy"):
        bsdf = tree.nodes.new("ShaderNodeBsdfGlossy")
        bsdf.distribution = "SHARP" if kind == "mirror" else "GGX"
        bsdf.inputs["Roughness"].default_value = roughness
    elif color_source is not None or list(color) != [1.0, 1.0, 1.0]:  # tinted glass
        # iblab's dielectric tints the refraction only, where Cycles' Glass BSDF tints both ways:
        # so the refraction (tinted) and a white reflection, mixed by the exact Fresnel
        # reflectance of the shading normal (1 in total internal reflection). Cycles samples the
        # mix less well than its Glass BSDF (15% more variance per sample on a tinted glass
        # sphere), so clear glass keeps the Glass BSDF, which is the same for it.
        bsdf = tree.nodes.new("ShaderNodeBsdfRefraction")
        bsdf.distribution = "SHARP"
        bsdf.inputs["IOR"].default_value = ior
        reflection = tree.nodes.new("ShaderNodeBsdfGlossy")
        reflection.distribution = "SHARP"
        reflection.inputs["Color"].default_value = [1.0, 1.0, 1.0, 1.0]
        fresnel = tree.nodes.new("ShaderNodeFresnel")
        fresnel.inputs["IOR"].default_value = ior
        split = tree.nodes.new("ShaderNodeMixShader")
        tree.links.new(fresnel.outputs["Fac"], split.inputs["Fac"])
        tree.links.new(bsdf.outputs["BSDF"], split.inputs[1])
        tree.links.new(reflection.outputs["BSDF"], split.inputs[2])
        surface = split.outputs["Shader"]
    else:
        bsdf = tree.nodes.new("ShaderNodeBsdfGlass")
        bsdf.distribution = "SHARP"
        bsdf.inputs["IOR"].default_value = ior
    bsdf.inputs["Color"].default_value = list(color) + [1.0]
    if color_source is not None:
        tree.links.new(color_source, bsdf.inputs["Color"])
    if surface is None:
        surface = bsdf.outputs["BSDF"]
    if not direct:
        tree.links.new(surface, out.inputs["Surface"])
        return
    light_path = tree.nodes.new("ShaderNodeLightPath")
    not_singular = tree.nodes.new("ShaderNodeMath")
    not_singular.operation = "SUBTRACT"
    not_singular.inputs[0].default_value = 1.0
    tree.links.new(light_path.outputs["Is Singular Ray"], not_singular.inputs[1])
    after_rough_glossy = tree.nodes.new("ShaderNodeMath")
    after_rough_glossy.operation = "MULTIPLY"
    tree.links.new(light_path.outputs["Is Glossy Ray"], after_rough_glossy.inputs[0])
    tree.links.new(not_singular.outputs["Value"], after_rough_glossy.inputs[1])
    black = tree.nodes.new("ShaderNodeEmission")
    black.inputs["Strength"].default_value = 0.0
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(after_rough_glossy.outputs["Value"], mix.inputs["Fac"])
    tree.links.new(surface, mix.inputs[1])
    tree.links.new(black.outputs["Emission"], mix.inputs[2])
    tree.links.new(mix.outputs["Shader"], out.inputs["Surface"])


def setup_light(ob, light):
    """A KHR_lights_punctual light as iblab reads it (CONVENTIONS 4: delta lights, in the units of
    the map's radiance): a directional light's intensity is the irradiance it gives a surface
    facing it, a point light's its radiant intensity, both times the colour; no 683 lm/W (the
    importer's default divides by it), no soft shadows. Cycles' sun strength is that irradiance;
    a point lamp of power P has radiant intensity P / (4 pi). Spot lights and range are ignored, as
    iblab ignores them."""
    data = ob.data
    data.color = light.get("color", [1.0, 1.0, 1.0])[:3]
    intensity = light.get("intensity", 1.0)
    if light["type"] == "directional":
        data.energy = intensity
        data.angle = 0.0
    elif light["type"] == "point":
        data.energy = 4 * math.pi * intensity
        data.shadow_soft_size = 0.0
    else:
        warn("%s light ignored (iblab ignores lights of type %s)" % (light["type"], light["type"]))
        bpy.data.objects.remove(ob, do_unlink=True)
        return
    if "range" in light:
        warn("light range ignored (iblab ignores it)")


def setup_world(env):
    fmt = env.get("format", "auto")
    image = bpy.data.images.load(env["file"], check_existing=False)
    w, h = image.size
    if fmt not in ("auto", "latlong") or (fmt == "auto" and w != 2 * h):
        fail("%s: only lat-long (2:1) maps are supported, not %s %dx%d" % (env["file"], fmt, w, h))
    image.colorspace_settings.name = "Linear"
    world = bpy.data.worlds.new("iblab_world")
    bpy.context.scene.world = world
    world.use_nodes = True
    tree = world.node_tree
    tree.nodes.clear()
    coord = tree.nodes.new("ShaderNodeTexCoord")
    mapping = tree.nodes.new("ShaderNodeMapping")
    mapping.vector_type = "POINT"
    # iblab looks a direction d up at R_y(-a) d (the map turns by +a about +Y); glTF +Y is
    # Blender +Z, and a Point mapping rotates the lookup vector by its angle: so -a.
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, -math.radians(env.get("rotation_deg", 0.0)))
    tex = tree.nodes.new("ShaderNodeTexEnvironment")
    tex.image = image
    tex.projection = "EQUIRECTANGULAR"
    tex.interpolation = "Closest"
    background = tree.nodes.new("ShaderNodeBackground")
    background.inputs["Strength"].default_value = env.get("intensity", 1.0)
    out = tree.nodes.new("ShaderNodeOutputWorld")
    tree.links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
    tree.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    clamp = tree.nodes.new("ShaderNodeVectorMath")  # CONVENTIONS 2: negative texels count as zero
    clamp.operation = "MAXIMUM"
    clamp.inputs[1].default_value = (0.0, 0.0, 0.0)
    tree.links.new(tex.outputs["Color"], clamp.inputs[0])
    tree.links.new(clamp.outputs["Vector"], background.inputs["Color"])
    tree.links.new(background.outputs["Background"], out.inputs["Surface"])
    world.cycles.sampling_method = "MANUAL"
    world.cycles.sample_map_resolution = max(w, 64)
    world.cycles.max_bounces = 1024


def setup_render(args, width, height):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = args.spp
    c.seed = args.seed
    c.use_animated_seed = False
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.light_sampling_threshold = 0.0
    c.min_light_bounces = 0
    c.min_transparent_bounces = 0
    for key in ("max_bounces", "volume_bounces", "transparent_max_bounces"):
        setattr(c, key, 64)
    c.diffuse_bounces = args.diffuse_bounces
    c.glossy_bounces = args.glossy_bounces
    c.transmission_bounces = args.transmission_bounces
    c.film_exposure = 1.0
    scene.render.film_transparent = False
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0
    scene.render.use_border = False
    scene.render.use_persistent_data = False
    scene.render.threads_mode = "FIXED" if args.threads > 0 else "AUTO"
    if args.threads > 0:
        scene.render.threads = args.threads
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.use_compositing = bool(args.index)
    scene.render.use_sequencer = False
    settings = scene.render.image_settings
    settings.file_format = "OPEN_EXR"
    settings.color_mode = "RGB"
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"


def setup_index_output(scene, directory):
    """Compositor: Combined to the render output, IndexOB to directory/index<frame> (a float EXR)."""
    scene.view_layers[0].use_pass_object_index = True
    scene.use_nodes = True
    tree = scene.node_tree
    tree.nodes.clear()
    layers = tree.nodes.new("CompositorNodeRLayers")
    composite = tree.nodes.new("CompositorNodeComposite")
    composite.use_alpha = False
    tree.links.new(layers.outputs["Image"], composite.inputs["Image"])
    files = tree.nodes.new("CompositorNodeOutputFile")
    files.base_path = directory
    files.format.file_format = "OPEN_EXR"
    files.format.color_depth = "32"
    files.format.color_mode = "RGB"
    files.file_slots[0].path = "index"
    tree.links.new(layers.outputs["IndexOB"], files.inputs[0])


def main():
    args = parse_args()
    gltf, env, camera, width, height = load_card(args)
    doc, binary = read_gltf(gltf)
    work = tempfile.mkdtemp(prefix="cycles_reference_")
    try:
        bpy.ops.wm.read_factory_settings(use_empty=True)
        tagged = write_tagged_copy(gltf, doc, binary, work)
        import numpy  # Debian's Blender 3.4 importer still uses np.bool, which numpy 1.24 removed
        if "bool" not in numpy.__dict__:
            numpy.bool = bool
        result = bpy.ops.import_scene.gltf(filepath=tagged)
        if "FINISHED" not in result:
            fail("%s: Blender's glTF importer failed" % gltf)
        scene = bpy.context.scene

        linear_copies = {}
        for mat in bpy.data.materials:
            if not mat.name.startswith(MATERIAL_PREFIX):
                continue
            tag = mat.name[len(MATERIAL_PREFIX):].split(".")[0]
            if tag == "default":
                kind, color, roughness, ior = "lambertian", [0.8, 0.8, 0.8], 1.0, 1.5
            else:
                kind, color, roughness, ior = gltf_material(doc, int(tag))
            replace_material(mat, kind, color, roughness, ior, args.direct)
            for n in mat.node_tree.nodes:
                if n.type == "TEX_IMAGE" and n.image is not None:
                    n.image = linear_texture(n.image, linear_copies)
            print("material %s: %s colour %s roughness %g ior %g" % (tag, kind, color, roughness, ior))

        node_names = [n.get("name") for n in doc.get("nodes", [])]
        lights = doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
        for ob in list(scene.objects):
            if ob.type == "CAMERA":
                bpy.data.objects.remove(ob, do_unlink=True)
                continue
            if ob.type == "LIGHT":
                if not ob.data.name.startswith(LIGHT_PREFIX):
                    fail("%s: a Blender light %s that is not one of the glTF's punctual lights" % (gltf, ob.name))
                setup_light(ob, lights[int(ob.data.name[len(LIGHT_PREFIX):].split(".")[0])])
                continue
            ob.cycles.shadow_terminator_offset = 0.0
            ob.cycles.shadow_terminator_geometry_offset = 0.0
            if ob.type == "MESH":
                ob.pass_index = node_names.index(ob.name) + 1 if ob.name in node_names else 0

        if isinstance(camera, dict):
            matrix, yfov, znear = camera_from_card(camera)
        else:
            matrix, yfov, znear = camera_from_gltf(doc, int(camera))
        cam_data = bpy.data.cameras.new("iblab_camera")
        cam_data.type = "PERSP"
        cam_data.sensor_fit = "VERTICAL"
        cam_data.angle_y = yfov
        cam_data.clip_start = znear
        cam_data.clip_end = 1e6
        cam_data.shift_x = cam_data.shift_y = 0.0
        cam = bpy.data.objects.new("iblab_camera", cam_data)
        scene.collection.objects.link(cam)
        cam.matrix_world = Y_UP_TO_Z_UP @ matrix  # the camera's local frame is glTF's: -Z forward, +Y up
        scene.camera = cam

        setup_world(env)
        setup_render(args, width, height)
        if args.index:
            setup_index_output(scene, work)
        output = os.path.abspath(args.output)
        scene.render.filepath = output + ".tmp.exr"
        scene.render.use_file_extension = False
        start, cpu_start = time.perf_counter(), time.process_time()
        bpy.ops.render.render()
        render_seconds = time.perf_counter() - start
        render_cpu_seconds = time.process_time() - cpu_start
        bpy.data.images["Render Result"].save_render(output + ".tmp.exr", scene=scene)
        os.replace(output + ".tmp.exr", output)
        if args.stats:
            stats = {"render_seconds": render_seconds, "render_cpu_seconds": render_cpu_seconds,
                     "spp": args.spp, "width": width, "height": height, "seed": args.seed,
                     "threads": scene.render.threads, "direct": args.direct,
                     "bounces": {"diffuse": args.diffuse_bounces, "glossy": args.glossy_bounces,
                                 "transmission": args.transmission_bounces},
                     "blender": bpy.app.version_string}
            with open(args.stats + ".tmp", "w") as f:
                json.dump(stats, f)
            os.replace(args.stats + ".tmp", args.stats)
        if args.index:
            written = [f for f in os.listdir(work) if f.startswith("index")]
            if not written:
                fail("the object index pass was not written")
            shutil.move(os.path.join(work, written[0]), os.path.abspath(args.index))
        print("wrote %s (%dx%d, %d spp, seed %d, %.3f s of rendering)"
              % (output, width, height, args.spp, args.seed, render_seconds))
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
