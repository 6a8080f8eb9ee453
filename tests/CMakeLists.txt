file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(iblab_tests ${test_sources} chi2.cpp temp_files.cpp slurm_cluster.cpp)
target_link_libraries(iblab_tests PRIVATE iblab_cli GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF
  OpenEXR::OpenEXR)
add_dependencies(iblab_tests iblab)
target_compile_definitions(iblab_tests PRIVATE
  IBLAB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  IBLAB_SCENES="${PROJECT_SOURCE_DIR}/scenes"
  IBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IBLAB_BINARY="$<TARGET_FILE:iblab>")
include(GoogleTest)
# Every test case is a ctest test and `make test` runs them in parallel (ctest -j). The start-up
# timing and headless Chromium run alone (RUN_SERIAL); the one-node Slurm cluster runs beside the
# others but never beside another cluster (RESOURCE_LOCK), started first (COST): it waits on Slurm
# for most of its minute and a half.
set(alone "startup.*:study_report.loads_in_headless_chromium_*")
set(cluster "farm_end_to_end.slurm_*")
gtest_discover_tests(iblab_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${alone}:${cluster}"
  PROPERTIES TIMEOUT 600)
gtest_discover_tests(iblab_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${alone}"
  PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
gtest_discover_tests(iblab_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${cluster}"
  PROPERTIES TIMEOUT 600 RESOURCE_LOCK slurm_cluster COST 10000)
