# The command line (iblab_cli: every subcommand's options and the call it makes) and the `iblab`
# executable, which parses and calls.
add_library(iblab_cli commands.cpp)
target_link_libraries(iblab_cli PUBLIC iblab_study CLI11::CLI11)
add_executable(iblab main.cpp)
target_link_libraries(iblab PRIVATE iblab_cli)
set_target_properties(iblab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
