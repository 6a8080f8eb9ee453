# The lecture's real-time approximations.
add_library(iblab_approx
  ao_bake.cpp approx_command.cpp approx_render.cpp env_filter.cpp envconvert.cpp glossy_prefilter.cpp
  irradiance_command.cpp irradiance_convolve.cpp dominant_light.cpp ray_differentials.cpp reflection_probe.cpp sh9.cpp source_texels.cpp)
target_link_libraries(iblab_approx PUBLIC iblab_renderer PRIVATE TinyGLTF::TinyGLTF)
