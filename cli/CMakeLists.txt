add_executable(iblab main.cpp)
target_link_libraries(iblab PRIVATE iblab_study CLI11::CLI11)
set_target_properties(iblab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
