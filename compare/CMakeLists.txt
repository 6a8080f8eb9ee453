# Error metrics and maps, FLIP, the noise floor, `iblab compare`.
add_library(iblab_compare compare_command.cpp flip.cpp image_ops.cpp metrics.cpp noise_floor.cpp)
target_link_libraries(iblab_compare PUBLIC iblab_renderer)
