# The stability sweeps: each method's error along what breaks it.
add_library(iblab_sweep
  sweep.cpp sweep_ao.cpp sweep_command.cpp sweep_fresnel.cpp sweep_parallax.cpp sweep_refraction.cpp
  sweep_sampling.cpp sweep_sh.cpp sweep_tessellation.cpp)
target_link_libraries(iblab_sweep PUBLIC iblab_fit iblab_approx)
# where sweep/plot_sweep.py is found at run time
target_compile_definitions(iblab_sweep PRIVATE IBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
