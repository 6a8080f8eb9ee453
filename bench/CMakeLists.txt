foreach(name bench_render bench_ao_bake bench_convergence bench_precompute)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE iblab_approx benchmark::benchmark TBB::tbb)
  target_compile_definitions(${name} PRIVATE IBLAB_SCENES="${PROJECT_SOURCE_DIR}/scenes" IBLAB_BUILD_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()

# iblab against Blender Cycles (runs tools/cycles_reference.py; its errors through compare/noise_floor.h)
add_executable(bench_cycles bench_cycles.cpp)
target_link_libraries(bench_cycles PRIVATE iblab_compare benchmark::benchmark TBB::tbb)
target_compile_definitions(bench_cycles PRIVATE IBLAB_SCENES="${PROJECT_SOURCE_DIR}/scenes"
  IBLAB_BUILD_DIR="${PROJECT_BINARY_DIR}" IBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IBLAB_BINARY="$<TARGET_FILE:iblab>")
add_dependencies(bench_cycles iblab)
set_target_properties(bench_cycles PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
