file(GLOB compare_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(iblab_compare ${compare_sources})
target_include_directories(iblab_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(iblab_compare
  PUBLIC iblab_approx iblab_farm iblab_renderer
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
# where the plot scripts are found at run time (compare/plot_fresnel.py)
target_compile_definitions(iblab_compare PRIVATE IBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
