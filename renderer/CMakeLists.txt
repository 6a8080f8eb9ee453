# The ground truth's path tracer: BVH (the one Embree file), sampling, BSDFs, integrators, the
# render and its checkpoints, merges of sample ranges.
add_library(iblab_renderer
  bsdf.cpp bvh.cpp env_sampling.cpp integrator.cpp merge_command.cpp render.cpp render_command.cpp
  render_state.cpp rng.cpp sampling.cpp)
target_link_libraries(iblab_renderer
  PUBLIC iblab_scene TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE embree)
set_target_properties(iblab_renderer PROPERTIES INTERPROCEDURAL_OPTIMIZATION ${IBLAB_LTO})
