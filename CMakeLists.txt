cmake_minimum_required(VERSION 3.20)
project(iblab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wdouble-promotion)

find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(TBB REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Ceres REQUIRED)

# Debian's OpenImageIO target lists /usr/include/opencv4, which does not exist: drop it.
foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${property})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${property} "${dirs}")
  endif()
endforeach()

# The path tracer's hot code spans the parts at the bottom (the integrator in renderer/ calls
# the environment map's mapping in scene/ and the math of core/ on every ray): in a release
# build they are optimized across files at link time (the default scene's bench_render ratio
# 0.51 -> 0.53 on a Zen 5 EPYC). The other parts are not: their code is not hot, and link-time
# optimization would only slow the build.
include(CheckIPOSupported)
check_ipo_supported(RESULT ipo_supported LANGUAGES CXX)
if(ipo_supported AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(IBLAB_LTO ON)
else()
  set(IBLAB_LTO OFF)
endif()

# the parts, from the bottom up: each uses only those above it here
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(renderer)
add_subdirectory(approx)
add_subdirectory(compare)
add_subdirectory(fit)
add_subdirectory(farm)
add_subdirectory(sweep)
add_subdirectory(study)
add_subdirectory(cli)

option(IBLAB_FUZZ "libFuzzer targets (clang)" OFF)
if(IBLAB_FUZZ)
  add_subdirectory(fuzz)
endif()

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
