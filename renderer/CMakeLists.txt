configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.h @ONLY)

add_library(iblab_renderer
  bsdf.cpp bvh.cpp camera.cpp env_sampling.cpp envmap.cpp error.cpp gltf.cpp image.cpp
  cpu_model.cpp integrator.cpp material.cpp math.cpp output_files.cpp render.cpp render_command.cpp rng.cpp sampling.cpp
  scene_card.cpp memory_limit.cpp merge_command.cpp render_state.cpp)
target_include_directories(iblab_renderer
  PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(iblab_renderer
  PUBLIC fmt::fmt TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE embree OpenImageIO::OpenImageIO OpenEXR::OpenEXRCore TinyGLTF::TinyGLTF)
