#!/usr/bin/env python3
"""Build scenes/default.glb, iblab's bundled default scene.

Run from the project root:  /usr/bin/python3 scenes/make_default_scene.py
Standard library only. Reads scenes/meshes/{bunny,suzanne}.glb and writes one
self-contained glTF 2.0 binary: an 8 m ground plane and, in a row along x, a
diffuse bunny, a dispersive glass sphere, a mirror sphere and a glossy gold
Suzanne, all resting on y = 0, plus a perspective camera. Metres, +Y up.
"""
import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from gltf_file import read_gltf  # noqa: E402

SCENES = os.path.dirname(os.path.abspath(__file__))
COMPONENTS = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
IDENTITY = [[float(r == c) for c in range(4)] for r in range(4)]

SPHERE_RADIUS = 0.45
ROW_X = {"bunny": -1.68, "glass_sphere": -0.58, "mirror_sphere": 0.47, "suzanne": 1.63}  # 0.15 m gaps
EYE, TARGET = [0.0, 1.6, 6.0], [0.0, 0.45, 0.0]  # z = 6 rather than 5 so the whole row fits a 4:3 frame
DISPERSION = 1.0  # 20 / Abbe number: 1.0 is V = 20 (dense flint), crown glass (V = 59) would be 0.33


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(a):
    length = math.sqrt(dot(a, a))
    assert length > 0.0, "zero-length vector"
    return [x / length for x in a]


def node_matrix(node):
    """A glTF node's local transform as a row-major 4x4 (its matrix, or T * R * S)."""
    if "matrix" in node:
        m = node["matrix"]  # column-major in glTF
        return [[m[c * 4 + r] for c in range(4)] for r in range(4)]
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    s, t = node.get("scale", [1.0, 1.0, 1.0]), node.get("translation", [0.0, 0.0, 0.0])
    rot = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
           [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
           [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[rot[r][c] * s[c] for c in range(3)] + [t[r]] for r in range(3)] + [[0.0, 0.0, 0.0, 1.0]]


def read_accessor(doc, binary, index):
    """An accessor's elements as tuples, honouring byteOffset, byteStride and componentType."""
    acc = doc["accessors"][index]
    assert "sparse" not in acc and not acc.get("normalized") and "bufferView" in acc
    view = doc["bufferViews"][acc["bufferView"]]
    assert view.get("buffer", 0) == 0 and "uri" not in doc["buffers"][0]
    element = struct.Struct("<%d%s" % (WIDTHS[acc["type"]], COMPONENTS[acc["componentType"]]))
    stride = view.get("byteStride", element.size)
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    return [element.unpack_from(binary, start + i * stride) for i in range(acc["count"])]


def load_mesh(path):
    """All triangles of a .glb's default scene, node transforms applied, as one mesh."""
    doc, binary = read_gltf(path)
    mesh = {"positions": [], "normals": [], "indices": []}

    def visit(node_index, parent):
        node = doc["nodes"][node_index]
        local = node_matrix(node)
        world = [[sum(parent[r][k] * local[k][c] for k in range(4)) for c in range(4)] for r in range(4)]
        a = [row[:3] for row in world[:3]]
        det = dot(a[0], cross(a[1], a[2]))
        normal_matrix = [cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1])]  # det * inverse transpose
        sign = 1.0 if det > 0 else -1.0
        for prim in doc["meshes"][node["mesh"]]["primitives"] if "mesh" in node else []:
            assert prim.get("mode", 4) == 4, "triangles only"
            pos = read_accessor(doc, binary, prim["attributes"]["POSITION"])
            nrm = read_accessor(doc, binary, prim["attributes"]["NORMAL"])
            tri = ([i for (i,) in read_accessor(doc, binary, prim["indices"])]
                   if "indices" in prim else list(range(len(pos))))
            base = len(mesh["positions"])
            mesh["positions"] += [[dot(world[r][:3], p) + world[r][3] for r in range(3)] for p in pos]
            mesh["normals"] += [normalize([dot(row, n) * sign for row in normal_matrix]) for n in nrm]
            for i in range(0, len(tri), 3):  # a mirroring transform flips the winding
                corners = tri[i:i + 3] if det > 0 else [tri[i], tri[i + 2], tri[i + 1]]
                mesh["indices"] += [base + v for v in corners]
        for child in node.get("children", []):
            visit(child, world)

    for root in doc["scenes"][doc.get("scene", 0)]["nodes"]:
        visit(root, IDENTITY)
    return mesh


def place_on_ground(mesh, size, axis):
    """Scale uniformly so the extent along axis is size; centre on x = z = 0; lowest point at y = 0."""
    lo = [min(p[k] for p in mesh["positions"]) for k in range(3)]
    hi = [max(p[k] for p in mesh["positions"]) for k in range(3)]
    scale = size / (hi[axis] - lo[axis])
    offset = [-(lo[0] + hi[0]) / 2, -lo[1], -(lo[2] + hi[2]) / 2]
    mesh["positions"] = [[(p[k] + offset[k]) * scale for k in range(3)] for p in mesh["positions"]]
    return mesh


def check_mesh(name, mesh):
    """Unit normals, indices in range, triangles counter-clockwise on the side their normals face."""
    pos, nrm, idx = mesh["positions"], mesh["normals"], mesh["indices"]
    assert len(idx) % 3 == 0 and all(0 <= i < len(pos) for i in idx), name
    assert all(abs(dot(n, n) - 1.0) < 1e-6 for n in nrm), name
    facing = [dot(cross(sub(pos[b], pos[a]), sub(pos[c], pos[a])), [sum(v) for v in zip(nrm[a], nrm[b], nrm[c])])
              for a, b, c in zip(idx[0::3], idx[1::3], idx[2::3])]
    assert sum(f > 0 for f in facing) >= 0.98 * len(facing), "%s: triangles face away from their normals" % name


def uv_sphere(radius, segments=64, rings=32):
    """Indexed UV sphere about the origin: one vertex per pole and rings - 1 circles of latitude."""
    normals = [[0.0, 1.0, 0.0]]
    for ring in range(1, rings):
        theta = math.pi * ring / rings
        for seg in range(segments):
            phi = 2 * math.pi * seg / segments
            normals.append([math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)])
    normals.append([0.0, -1.0, 0.0])
    bottom = len(normals) - 1

    def vertex(ring, seg):  # ring in 1 .. rings - 1
        return 1 + (ring - 1) * segments + seg % segments

    indices = []
    for seg in range(segments):
        indices += [0, vertex(1, seg), vertex(1, seg + 1)]
        indices += [bottom, vertex(rings - 1, seg + 1), vertex(rings - 1, seg)]
        for ring in range(1, rings - 1):
            a, b = vertex(ring, seg), vertex(ring, seg + 1)
            c, d = vertex(ring + 1, seg), vertex(ring + 1, seg + 1)
            indices += [a, c, d, a, d, b]
    return {"positions": [[radius * x for x in n] for n in normals], "normals": normals, "indices": indices}


def plane(size):
    """A size x size quad at y = 0 facing +Y, counter-clockwise seen from above."""
    h = size / 2
    return {"positions": [[-h, 0.0, -h], [-h, 0.0, h], [h, 0.0, h], [h, 0.0, -h]],
            "normals": [[0.0, 1.0, 0.0]] * 4, "indices": [0, 1, 2, 0, 2, 3]}


def look_at_quaternion(eye, target):
    """Rotation (x, y, z, w) turning a glTF camera's -Z towards target, with no roll (+Y up).

    It is a yaw about Y times a pitch about X: R_y(yaw) R_x(pitch) (0, 0, -1) = forward.
    """
    forward = normalize(sub(target, eye))
    yaw, pitch = math.atan2(-forward[0], -forward[2]), math.asin(forward[1])
    sy, cy, sx, cx = math.sin(yaw / 2), math.cos(yaw / 2), math.sin(pitch / 2), math.cos(pitch / 2)
    return [c + 0.0 for c in (cy * sx, sy * cx, -sy * sx, cy * cx)]  # + 0.0 turns -0.0 into 0.0


def add_accessor(doc, blob, values, kind, component, target):
    """Append values to blob as a new 4-byte aligned bufferView and accessor; return the accessor index."""
    flat = [x for v in values for x in v] if kind == "VEC3" else list(values)
    data = struct.pack("<%d%s" % (len(flat), COMPONENTS[component]), *flat)
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
    blob += data + b"\0" * (-len(data) % 4)
    acc = {"bufferView": len(doc["bufferViews"]) - 1, "byteOffset": 0, "componentType": component,
           "count": len(values), "type": kind}
    if kind == "VEC3":  # bounds of the stored float32 values, so that they match exactly
        stored = struct.unpack("<%df" % len(flat), data)
        acc["min"], acc["max"] = [min(stored[k::3]) for k in range(3)], [max(stored[k::3]) for k in range(3)]
    doc["accessors"].append(acc)
    return len(doc["accessors"]) - 1


def add_geometry(doc, blob, mesh):
    """Store a mesh's vertices and indices; return its triangle primitive, without a material."""
    index_type = 5123 if len(mesh["positions"]) <= 65535 else 5125
    return {"attributes": {"POSITION": add_accessor(doc, blob, mesh["positions"], "VEC3", 5126, ARRAY_BUFFER),
                           "NORMAL": add_accessor(doc, blob, mesh["normals"], "VEC3", 5126, ARRAY_BUFFER)},
            "indices": add_accessor(doc, blob, mesh["indices"], "SCALAR", index_type, ELEMENT_ARRAY_BUFFER),
            "mode": 4}


def write_glb(path, doc, blob):
    """Write doc and blob as a binary glTF: 12-byte header, JSON chunk, one BIN chunk, all 4-byte aligned."""
    doc["buffers"] = [{"byteLength": len(blob)}]
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(blob), b"BIN\0") + blob
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


def material(name, color, metallic, roughness, extensions=None):
    pbr = {"baseColorFactor": color, "metallicFactor": metallic, "roughnessFactor": roughness}
    return dict(name=name, pbrMetallicRoughness=pbr, **({"extensions": extensions} if extensions else {}))


def main():
    bunny = place_on_ground(load_mesh(os.path.join(SCENES, "meshes", "bunny.glb")), 1.0, axis=0)  # 1 m wide
    suzanne = place_on_ground(load_mesh(os.path.join(SCENES, "meshes", "suzanne.glb")), 0.8, axis=1)  # 0.8 m tall
    meshes = {"ground": plane(8.0), "bunny": bunny, "sphere": uv_sphere(SPHERE_RADIUS), "suzanne": suzanne}
    for name, mesh in meshes.items():
        check_mesh(name, mesh)

    diffuse = {"KHR_materials_specular": {"specularFactor": 0.0}}  # Lambertian: no dielectric specular layer
    glass = {"KHR_materials_transmission": {"transmissionFactor": 1.0},
             "KHR_materials_volume": {"thicknessFactor": 2 * SPHERE_RADIUS},  # a solid ball, not a thin shell
             "KHR_materials_ior": {"ior": 1.5},
             "KHR_materials_dispersion": {"dispersion": DISPERSION}}
    doc = {"asset": {"version": "2.0", "generator": "iblab scenes/make_default_scene.py"},
           "extensionsUsed": sorted(list(diffuse) + list(glass)),
           "scene": 0, "scenes": [], "nodes": [], "meshes": [], "accessors": [], "bufferViews": [],
           "materials": [material("ground", [0.8, 0.8, 0.8, 1.0], 0.0, 1.0, diffuse),
                         material("bunny", [0.75, 0.55, 0.45, 1.0], 0.0, 1.0, diffuse),
                         material("glass", [1.0, 1.0, 1.0, 1.0], 0.0, 0.0, glass),
                         material("mirror", [0.95, 0.95, 0.95, 1.0], 1.0, 0.0),
                         material("gold", [0.95, 0.75, 0.4, 1.0], 1.0, 0.35)],
           "cameras": [{"name": "camera", "type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.05}}]}
    blob = bytearray()
    primitives = {name: add_geometry(doc, blob, mesh) for name, mesh in meshes.items()}
    objects = [("ground", "ground", 0, [0.0, 0.0, 0.0]),
               ("bunny", "bunny", 1, [ROW_X["bunny"], 0.0, 0.0]),
               ("glass_sphere", "sphere", 2, [ROW_X["glass_sphere"], SPHERE_RADIUS, 0.0]),
               ("mirror_sphere", "sphere", 3, [ROW_X["mirror_sphere"], SPHERE_RADIUS, 0.0]),
               ("suzanne", "suzanne", 4, [ROW_X["suzanne"], 0.0, 0.0])]
    for name, geometry, material_index, translation in objects:  # both spheres share one set of accessors
        doc["meshes"].append({"name": name, "primitives": [dict(primitives[geometry], material=material_index)]})
        doc["nodes"].append({"name": name, "mesh": len(doc["meshes"]) - 1, "translation": translation})

    rotation = look_at_quaternion(EYE, TARGET)
    axes = node_matrix({"rotation": rotation})  # columns: the camera's +X, +Y, +Z in the world
    error = max(abs(-axes[k][2] - d) for k, d in enumerate(normalize(sub(TARGET, EYE))))
    assert error < 1e-12, "camera -Z misses the target by %g" % error
    assert abs(axes[1][0]) < 1e-12 and axes[1][1] > 0, "camera is rolled or upside down"
    doc["nodes"].append({"name": "camera", "camera": 0, "translation": EYE, "rotation": rotation})
    doc["scenes"].append({"name": "default", "nodes": list(range(len(doc["nodes"])))})

    path = os.path.join(SCENES, "default.glb")
    write_glb(path, doc, bytes(blob))
    print("wrote %s: %d nodes, %d bytes" % (path, len(doc["nodes"]), os.path.getsize(path)))


if __name__ == "__main__":
    main()
