"""The glTF cases of the bad-input corpus that hold each field iblab reads to its glTF 2.0 schema
bound (and the spec's "must" rules): imported by make_cases.py, which passes its helpers."""


def add_cases(write, case, render_gltf, quad_gltf, glb_doc, glb, dump):
    pass
