# libFuzzer targets (clang only): configure with -DIBLAB_FUZZ=ON, the compiler clang++-14 and
# CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined (see the Makefile's fuzz target).
foreach(target fuzz_scene_card fuzz_gltf fuzz_envmap)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE iblab_scene)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE IBLAB_BAD="${PROJECT_SOURCE_DIR}/tests/bad")
endforeach()
