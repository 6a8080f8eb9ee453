# What every part uses: math, images and their I/O (image.cpp: EXR by OpenEXR, PNG written by
# libpng, every other format through OpenImageIO's module, opened on first use), errors, enum
# names, output files, child processes, memory, the CPU model, timing.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/core/version.h @ONLY)
add_library(iblab_core
  cpu_model.cpp error.cpp huge_pages.cpp image.cpp math.cpp memory_limit.cpp openimageio.cpp output_files.cpp
  process.cpp python_script.cpp)
target_include_directories(iblab_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(iblab_core
  PUBLIC fmt::fmt
  PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore PNG::PNG ${CMAKE_DL_LIBS})

# libiblab_openimageio.so, beside the iblab executable: the one file that touches OpenImageIO, a
# module that links nothing of iblab's (core/openimageio_module.h).
add_library(iblab_openimageio MODULE openimageio_module.cpp)
target_include_directories(iblab_openimageio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(iblab_openimageio PRIVATE OpenImageIO::OpenImageIO fmt::fmt)
set_target_properties(iblab_openimageio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} PREFIX "lib")
add_dependencies(iblab_core iblab_openimageio)
target_compile_definitions(iblab_core PRIVATE IBLAB_OPENIMAGEIO_MODULE="$<TARGET_FILE:iblab_openimageio>")
set_target_properties(iblab_core PROPERTIES INTERPROCEDURAL_OPTIMIZATION ${IBLAB_LTO})
