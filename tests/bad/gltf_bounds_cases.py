"""The glTF cases of the bad-input corpus that hold each field iblab reads to its glTF 2.0 schema
bound (and the spec's "must" rules): imported by make_cases.py, which passes its helpers.

About one case per kind of bound (minimum, exclusive minimum, maximum, enum, array length, index,
required, type, a sibling it needs or excludes) per group of fields, and one per rule between
fields; each a valid quad (quad_gltf) with one field broken, expecting the file, the JSON path with
the value, and the bound in iblab's message.
"""
import base64
import copy
import math


def add_cases(write, case, render_gltf, quad_gltf, glb_doc, glb, dump):
    def put(pointer, value):
        """An edit that sets the field at a JSON pointer ("/bufferViews/0/byteStride")."""
        def edit(doc):
            *path, key = pointer.strip("/").split("/")
            at = doc
            for part in path:
                at = at[int(part)] if isinstance(at, list) else at[part]
            if isinstance(at, list):
                at[int(key)] = copy.deepcopy(value)
            else:
                at[key] = copy.deepcopy(value)
        return edit

    def drop(pointer):
        def edit(doc):
            *path, key = pointer.strip("/").split("/")
            at = doc
            for part in path:
                at = at[int(part)] if isinstance(at, list) else at[part]
            del at[key]
        return edit

    def bad(name, words, *edits, status="fail", quad=None):
        doc, data = quad if quad else quad_gltf()
        for edit in edits:
            edit(doc)
        write(name, dump(doc))
        render_gltf(name, ([name] if status == "fail" else []) + words, status)

    def set_data(doc, data):
        doc["buffers"][0]["byteLength"] = len(data)
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()

    def texcoords(component_type, normalized, byte_offset=0):
        """The quad with a TEXCOORD_0 of four elements of the type, in a view of its own after the
        others (accessor 3, view 3)."""
        doc, data = quad_gltf()
        size = {5121: 1, 5123: 2, 5126: 4}[component_type]
        uv = bytes(byte_offset + 4 * 2 * size)
        view = {"buffer": 0, "byteOffset": len(data), "byteLength": len(uv)}
        accessor = {"bufferView": 3, "componentType": component_type, "type": "VEC2", "count": 4}
        if byte_offset:
            accessor["byteOffset"] = byte_offset
        if normalized:
            accessor["normalized"] = True
        doc["bufferViews"].append(view)
        doc["accessors"].append(accessor)
        doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 3
        data += uv
        set_data(doc, data)
        return doc, data

    def spare_accessor(**fields):
        """An edit that adds accessor 3, read by no primitive."""
        return lambda doc: doc["accessors"].append(dict({"componentType": 5126, "type": "SCALAR", "count": 1},
                                                        **fields))

    def with_material(material):
        def edit(doc):
            doc["materials"] = [material]
            doc["meshes"][0]["primitives"][0]["material"] = 0
        return edit

    def with_texture(doc):
        doc["textures"] = [{"source": 0}]
        doc["images"] = [{"uri": "good_quad_texture.png"}]

    def with_extension(name, fields):
        def edit(doc):
            doc["extensionsUsed"] = [name]
            with_material({"name": "m", "extensions": {name: fields}})(doc)
        return edit

    def with_camera(camera):
        def edit(doc):
            doc["cameras"] = [camera]
            doc["nodes"].append({"camera": 0, "translation": [0, 0, 3]})
            doc["scenes"][0]["nodes"].append(1)
        return edit

    def with_light(light, index=0):
        def edit(doc):
            doc["extensionsUsed"] = ["KHR_lights_punctual"]
            doc["extensions"] = {"KHR_lights_punctual": {"lights": [light]}}
            doc["nodes"][0]["extensions"] = {"KHR_lights_punctual": {"light": index}}
        return edit

    def with_nodes(nodes, roots):
        def edit(doc):
            doc["nodes"] = nodes
            doc["scenes"][0]["nodes"] = roots
        return edit

    # buffers and buffer views (buffer.schema.json, bufferView.schema.json)
    bad("bound_buffer_length_zero.gltf", ["buffers[0].byteLength = 0: must be at least 1"],
        put("/buffers/0/byteLength", 0))
    bad("bound_view_buffer_index.gltf",
        ["bufferViews[0].buffer = 1: must be the index of one of the 1 buffers"], put("/bufferViews/0/buffer", 1))
    bad("bound_view_stride_not_multiple.gltf", ["bufferViews[0].byteStride = 13: must be a multiple of 4"],
        put("/bufferViews/0/byteStride", 13))
    bad("bound_view_length_missing.gltf", ["bufferViews[2].byteLength: must be given"],
        drop("/bufferViews/2/byteLength"))

    # accessors (accessor.schema.json; section 3.6.2.4, data alignment)
    bad("bound_accessor_count_zero.gltf", ["accessors[1].count = 0: must be at least 1"], put("/accessors/1/count", 0))
    bad("bound_accessor_count_fraction.gltf", ["accessors[0].count = 4.5: must be an integer"],
        put("/accessors/0/count", 4.5))
    bad("bound_accessor_component_type.gltf", ["accessors[0].componentType = 5124: must be one of 5120 (BYTE)"],
        put("/accessors/0/componentType", 5124))
    bad("bound_accessor_offset_unaligned.gltf", ["accessors[1].byteOffset = 2: must be a multiple of 4"],
        put("/accessors/1/byteOffset", 2))
    bad("bound_accessor_view_offset_unaligned.gltf",
        ["bufferViews[1].byteOffset = 50: accessors[1] then starts at byte 50", "multiple of 4"],
        put("/bufferViews/1/byteOffset", 50))
    bad("bound_accessor_normalized_float.gltf",
        ["accessors[3].normalized = true: must not be true for componentType 5126 (FLOAT)"],
        spare_accessor(normalized=True))
    bad("bound_accessor_offset_without_view.gltf",
        ["accessors[3].byteOffset = 4: must be given only with bufferView"], spare_accessor(byteOffset=4))

    # the formats and layout of attributes and indices (section 3.7.2.1, mesh.primitive.schema.json)
    bad("bound_normal_vec2.gltf",
        ["meshes[0].primitives[0].attributes.NORMAL = 1: must be an accessor of VEC3 FLOAT"],
        put("/accessors/1/type", "VEC2"))
    bad("bound_texcoord_bytes_not_normalized.gltf",
        ["attributes.TEXCOORD_0 = 3: must be an accessor of VEC2 FLOAT, normalized VEC2 UNSIGNED_BYTE",
         "accessors[3] is VEC2 UNSIGNED_BYTE"], quad=texcoords(5121, False))
    bad("bound_attribute_offset_unaligned.gltf",
        ["attributes.TEXCOORD_0 = 3: accessors[3].byteOffset is 2", "multiple of 4"],
        quad=texcoords(5123, True, byte_offset=2))
    bad("bound_indices_float.gltf", ["meshes[0].primitives[0].indices = 2: must be an accessor of SCALAR"],
        put("/accessors/2/componentType", 5126))
    # 65535 is past the four vertices too: the restart value is refused first
    bad("bound_indices_restart.gltf",
        ["meshes[0].primitives[0].indices = 2: element 5 of accessors[2] is 65535", "primitive restart"],
        quad=quad_gltf(indices=[0, 1, 2, 0, 2, 65535]))
    strided, strided_data = quad_gltf()
    strided_data += bytes(12)  # the indices' view long enough for a stride of 4
    set_data(strided, strided_data)
    bad("bound_indices_view_stride.gltf",
        ["bufferViews[2].byteStride = 4: must not be given for a view of indices"],
        put("/bufferViews/2/byteStride", 4), put("/bufferViews/2/byteLength", 24), quad=(strided, strided_data))
    bad("bound_view_shared_without_stride.gltf",
        ["bufferViews[0].byteStride: must be given, as accessors 0 and 1 (vertex attributes) share the view"],
        put("/accessors/1/bufferView", 0))
    bad("bound_view_indices_and_attributes.gltf",
        ["meshes[0].primitives[0].indices = 2: reads indices from bufferViews[0], which also holds vertex "
         "attributes"], put("/accessors/2/bufferView", 0))
    bad("bound_attribute_counts_differ.gltf",
        ["attributes.POSITION = 0: accessors[0] has 4 elements and NORMAL's has 3", "same count"],
        put("/accessors/1/count", 3))

    # meshes (mesh.schema.json, mesh.primitive.schema.json; section 3.7.2.1, topology)
    bad("bound_primitives_empty.gltf", ["meshes[0].primitives = []: must not be empty"],
        put("/meshes/0/primitives", []))
    bad("bound_mode_enum.gltf", ["meshes[0].primitives[0].mode = 7: must be one of 0 (POINTS)"],
        put("/meshes/0/primitives/0/mode", 7))
    bad("bound_lines_odd.gltf", ["meshes[0].primitives[0].indices = 2: 3 indices", "a multiple of 2 (LINES)"],
        put("/meshes/0/primitives/0/mode", 1), quad=quad_gltf(indices=[0, 1, 2]))

    # textures, samplers, and the texture coordinates a material's textures read
    bad("bound_texture_source_index.gltf", ["textures[0].source = 2: must be the index of one of the 1 images"],
        with_texture, put("/textures/0/source", 2))
    bad("bound_sampler_wrap_enum.gltf", ["samplers[0].wrapS = 1234: must be one of 33071 (CLAMP_TO_EDGE)"],
        put("/samplers", [{"wrapS": 1234}]))
    bad("bound_texcoord_missing_for_texture.gltf",
        ["meshes[0].primitives[0].material = 0: materials[0].pbrMetallicRoughness.baseColorTexture reads "
         "TEXCOORD_0, which the primitive does not have"],
        with_texture, with_material({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}))

    # materials (material.schema.json, material.pbrMetallicRoughness.schema.json, textureInfo.schema.json)
    bad("bound_base_color_length.gltf",
        ["materials[0].pbrMetallicRoughness.baseColorFactor = [1,1,1]: must have 4 elements"],
        with_material({"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1]}}))
    bad("bound_base_color_above_one.gltf",
        ["materials[0].pbrMetallicRoughness.baseColorFactor[1] = 1.5: must be at most 1"],
        with_material({"pbrMetallicRoughness": {"baseColorFactor": [1, 1.5, 1, 1]}}))
    bad("bound_metallic_negative.gltf", ["materials[0].pbrMetallicRoughness.metallicFactor = -0.5: must be at least 0"],
        with_material({"pbrMetallicRoughness": {"metallicFactor": -0.5}}))
    bad("bound_alpha_mode_enum.gltf", ['materials[0].alphaMode = "GLASS": must be one of "OPAQUE", "MASK", "BLEND"'],
        with_material({"alphaMode": "GLASS"}))
    bad("bound_material_texture_index.gltf",
        ["materials[0].pbrMetallicRoughness.baseColorTexture.index = 3: must be the index of one of the 1 textures"],
        with_texture, with_material({"pbrMetallicRoughness": {"baseColorTexture": {"index": 3}}}))
    bad("bound_transmission_above_one.gltf",
        ["materials[0].extensions.KHR_materials_transmission.transmissionFactor = 1.5: must be at most 1"],
        with_extension("KHR_materials_transmission", {"transmissionFactor": 1.5}))
    # KHR_materials_ior's schema: "oneOf": [{"minimum": 0, "maximum": 0}, {"minimum": 1}]
    bad("bound_ior_half.gltf", ["materials[0].extensions.KHR_materials_ior.ior = 0.5: must be 0 or at least 1"],
        with_extension("KHR_materials_ior", {"ior": 0.5}))
    bad("bound_attenuation_zero.gltf",
        ["materials[0].extensions.KHR_materials_volume.attenuationDistance = 0: must be greater than 0"],
        with_extension("KHR_materials_volume", {"attenuationDistance": 0}))
    bad("bound_specular_above_one.gltf",
        ["materials[0].extensions.KHR_materials_specular.specularFactor = 2: must be at most 1"],
        with_extension("KHR_materials_specular", {"specularFactor": 2}))

    # cameras (camera.schema.json, camera.perspective.schema.json)
    bad("bound_camera_yfov_zero.gltf", ["cameras[0].perspective.yfov = 0: must be greater than 0"],
        with_camera({"type": "perspective", "perspective": {"yfov": 0, "znear": 0.1}}))
    bad("bound_camera_yfov_pi.gltf",
        ["cameras[0].perspective.yfov = 3.5: must be less than 3.141592653589793", "pinhole camera"],
        with_camera({"type": "perspective", "perspective": {"yfov": 3.5, "znear": 0.1}}))
    bad("bound_camera_type_enum.gltf",
        ['cameras[0].type = "fisheye": must be one of "perspective", "orthographic"'],
        with_camera({"type": "fisheye", "perspective": {"yfov": 0.5, "znear": 0.1}}))
    bad("bound_camera_perspective_missing.gltf",
        ['cameras[0].type = "perspective": the camera must then have cameras[0].perspective'],
        with_camera({"type": "perspective"}))
    bad("bound_camera_both_projections.gltf", ["cameras[0].perspective = ", "must not be given with orthographic"],
        with_camera({"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1},
                     "orthographic": {"xmag": 1, "ymag": 1, "zfar": 10, "znear": 0}}))
    doc, data = glb_doc()
    with_camera({"type": "perspective", "perspective": {"yfov": 0, "znear": 0.1}})(doc)
    write("bound_camera_yfov_zero.glb", glb(doc, data))
    render_gltf("bound_camera_yfov_zero.glb",
                ["bound_camera_yfov_zero.glb", "cameras[0].perspective.yfov = 0: must be greater than 0"])

    # KHR_lights_punctual (light.schema.json, light.spot.schema.json, node.KHR_lights_punctual.schema.json)
    bad("bound_light_type_enum.gltf",
        ['extensions.KHR_lights_punctual.lights[0].type = "area": must be one of "directional", "point", "spot"'],
        with_light({"type": "area"}))
    bad("bound_light_intensity_negative.gltf",
        ["extensions.KHR_lights_punctual.lights[0].intensity = -1: must be at least 0"],
        with_light({"type": "point", "intensity": -1}))
    bad("bound_light_color_above_one.gltf",
        ["extensions.KHR_lights_punctual.lights[0].color[1] = 2: must be at most 1"],
        with_light({"type": "directional", "color": [1, 2, 1]}))
    bad("bound_spot_outer_too_wide.gltf",
        ["extensions.KHR_lights_punctual.lights[0].spot.outerConeAngle = 2: must be at most %r" % (math.pi / 2)],
        with_light({"type": "spot", "spot": {"outerConeAngle": 2}}))
    bad("bound_spot_inner_not_less.gltf",
        ["extensions.KHR_lights_punctual.lights[0].spot.innerConeAngle = 0.5: must be less than outerConeAngle"],
        with_light({"type": "spot", "spot": {"innerConeAngle": 0.5, "outerConeAngle": 0.4}}))
    bad("bound_light_index.gltf",
        ["nodes[0].extensions.KHR_lights_punctual.light = 2: must be the index of one of the 1 lights"],
        with_light({"type": "point"}, index=2))

    # nodes (node.schema.json; section 3.5.3, transformations)
    bad("bound_node_mesh_index.gltf", ["nodes[0].mesh = 5: must be the index of one of the 1 meshes"],
        put("/nodes/0/mesh", 5))
    bad("bound_node_children_repeat.gltf", ["nodes[0].children[1] = 1: must not repeat nodes[0].children[0]"],
        with_nodes([{"children": [1, 1]}, {"mesh": 0}], [0]))
    projective = [1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    bad("bound_node_matrix_projective.gltf",
        ["nodes[0].matrix = ", "decomposable into translation, rotation and scale", "last row is 0.5, 0, 0, 1"],
        put("/nodes/0/matrix", projective))
    identity = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    bad("bound_node_matrix_with_trs.gltf", ["nodes[0].translation = [0,0,1]: must not be given with matrix"],
        put("/nodes/0/matrix", identity), put("/nodes/0/translation", [0, 0, 1]))
    bad("bound_node_rotation_above_one.gltf", ["nodes[0].rotation[3] = 2: must be at most 1"],
        put("/nodes/0/rotation", [0, 0, 0, 2]))
    # a "should": the loader normalizes the quaternion, and says so
    bad("bound_node_rotation_not_unit.gltf",
        ["warning", "bound_node_rotation_not_unit.gltf: nodes[0].rotation = [0,0,0,0.5]: should be of unit "
         "length, not 0.5"], put("/nodes/0/rotation", [0, 0, 0, 0.5]), status="ok")

    # the node hierarchy (section 3.5.2) and the scenes' roots (section 3.5.1)
    bad("bound_node_two_parents.gltf",
        ["nodes[1].children[0] = 2: node 2 is already a child of node 0, and a node has at most one parent"],
        with_nodes([{"children": [2]}, {"children": [2]}, {"mesh": 0}], [0, 1]))
    bad("bound_node_cycle_three.gltf", ["nodes[3].children[0] = 1: makes a cycle of children, 1 > 2 > 3 > 1"],
        with_nodes([{"mesh": 0}, {"children": [2]}, {"children": [3]}, {"children": [1]}], [0]))
    bad("bound_scene_root_is_child.gltf",
        ["scenes[0].nodes[1] = 1: node 1 is a child of node 0, and a scene lists only root nodes"],
        with_nodes([{"children": [1]}, {"mesh": 0}], [0, 1]))

    # the scenes and the extensions the file requires (glTF.schema.json; section 3.12)
    bad("bound_scene_index.gltf", ["scene = 2: must be the index of one of the 1 scenes"], put("/scene", 2))
    bad("bound_extension_required_unlisted.gltf",
        ['extensionsRequired[0] = "KHR_materials_ior": must also be listed in extensionsUsed'],
        put("/extensionsRequired", ["KHR_materials_ior"]))
