# The renderer's build identity (build_identity.h), rehashed whenever one of its sources changes.
file(GLOB identity_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/core/*.cpp ${PROJECT_SOURCE_DIR}/core/*.h ${PROJECT_SOURCE_DIR}/core/*.in
  ${PROJECT_SOURCE_DIR}/scene/*.cpp ${PROJECT_SOURCE_DIR}/scene/*.h
  ${PROJECT_SOURCE_DIR}/renderer/*.cpp ${PROJECT_SOURCE_DIR}/renderer/*.h)
set(identity_list ${PROJECT_BINARY_DIR}/generated/renderer/identity_sources.txt)
set(identity_cpp ${PROJECT_BINARY_DIR}/generated/renderer/build_identity.cpp)
list(JOIN identity_sources "\n" identity_lines)
file(GENERATE OUTPUT ${identity_list} CONTENT "${identity_lines}\n")
add_custom_command(OUTPUT ${identity_cpp}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_LIST=${identity_list} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${identity_cpp}
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS}"
    -P ${PROJECT_SOURCE_DIR}/tools/build_identity.cmake
  DEPENDS ${identity_sources} ${identity_list} ${PROJECT_SOURCE_DIR}/tools/build_identity.cmake
  COMMENT "Hashing the renderer's sources"
  VERBATIM)

# The ground truth's path tracer: BVH (the one Embree file), sampling, BSDFs, integrators, the
# render and its checkpoints, merges of sample ranges.
add_library(iblab_renderer
  bsdf.cpp bvh.cpp env_sampling.cpp integrator.cpp merge_command.cpp render.cpp render_command.cpp
  render_state.cpp rng.cpp sampling.cpp ${identity_cpp})
target_link_libraries(iblab_renderer
  PUBLIC iblab_scene TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE embree)
set_target_properties(iblab_renderer PROPERTIES INTERPROCEDURAL_OPTIMIZATION ${IBLAB_LTO})
