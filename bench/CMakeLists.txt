add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE iblab_renderer benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE IBLAB_SCENES="${PROJECT_SOURCE_DIR}/scenes")
set_target_properties(bench_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
