"""Reading a glTF file's JSON document and binary chunk (standard library only), shared by
scenes/make_default_scene.py and tools/cycles_reference.py."""
import json
import struct


def read_gltf(path):
    """(JSON document, BIN chunk bytes or None) of a .gltf or .glb file."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"glTF":
        return json.loads(data.decode("utf-8")), None
    _, version, length = struct.unpack_from("<4sII", data, 0)
    if version != 2 or length != len(data):
        raise ValueError(f"{path}: not a glTF 2.0 binary of {len(data)} bytes")
    doc, binary, pos = None, None, 12
    while pos < length:
        chunk_length, chunk_type = struct.unpack_from("<I4s", data, pos)
        chunk = data[pos + 8:pos + 8 + chunk_length]
        if chunk_type == b"JSON":
            doc = json.loads(chunk)
        elif chunk_type == b"BIN\0":
            binary = chunk
        pos += 8 + chunk_length
    return doc, binary
