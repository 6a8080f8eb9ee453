# The scene: glTF, the scene card, environment maps, materials, camera.
add_library(iblab_scene camera.cpp envmap.cpp gltf.cpp gltf_bounds.cpp material.cpp scene_card.cpp)
target_link_libraries(iblab_scene
  PUBLIC iblab_core
  PRIVATE nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
set_target_properties(iblab_scene PROPERTIES INTERPROCEDURAL_OPTIMIZATION ${IBLAB_LTO})
