# Every Ceres fit (the one folder that links Ceres): Schlick's power and eta, on images too, and
# GTAO's multi-bounce cubic.
add_library(iblab_fit
  ao_bounce_command.cpp ao_bounce_fit.cpp fit_command.cpp fresnel_fit.cpp fresnel_plot.cpp glass_angles.cpp
  image_fit.cpp)
target_link_libraries(iblab_fit PUBLIC iblab_compare iblab_approx PRIVATE Ceres::ceres)
# where fit/plot_fresnel.py is found at run time
target_compile_definitions(iblab_fit PRIVATE IBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
