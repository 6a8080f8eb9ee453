# What every part uses: math, images and their I/O (the one file that touches OpenImageIO and
# OpenEXR), errors, enum names, output files, child processes, memory, the CPU model, timing.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/core/version.h @ONLY)
add_library(iblab_core
  cpu_model.cpp error.cpp image.cpp math.cpp memory_limit.cpp output_files.cpp process.cpp python_script.cpp)
target_include_directories(iblab_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(iblab_core
  PUBLIC fmt::fmt
  PRIVATE OpenImageIO::OpenImageIO OpenEXR::OpenEXRCore)
