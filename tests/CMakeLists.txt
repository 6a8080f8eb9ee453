file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(iblab_tests ${test_sources} chi2.cpp temp_files.cpp slurm_cluster.cpp)
target_link_libraries(iblab_tests PRIVATE iblab_cli GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF
  OpenImageIO::OpenImageIO)
add_dependencies(iblab_tests iblab)
target_compile_definitions(iblab_tests PRIVATE
  IBLAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  IBLAB_SCENES="${PROJECT_SOURCE_DIR}/scenes"
  IBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IBLAB_BINARY="$<TARGET_FILE:iblab>")
include(GoogleTest)
gtest_discover_tests(iblab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
