# Reference sets over many machines: the plan, a local process pool, Slurm job arrays, status.
add_library(iblab_farm
  completion.cpp farm_command.cpp local_engine.cpp plan.cpp references.cpp slurm_engine.cpp status.cpp)
target_link_libraries(iblab_farm PUBLIC iblab_renderer)
