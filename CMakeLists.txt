cmake_minimum_required(VERSION 3.20)
project(stereotoon VERSION 0.1.0 LANGUAGES C CXX)

# stereotoon: asset-pipeline tool for stereoscopic toon shading.
# Layout: lib/<stage>/ (one static library per pipeline stage, data flows one way),
# tools/ (the single `stereotoon` executable), tests/, shaders/, assets/, docs/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # CGAL refuses to configure without a build type, and an unoptimized build is
  # far too slow for meshes of a million triangles.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STEREOTOON_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STEREOTOON_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STEREOTOON_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

add_compile_options(-Wall -Wextra)
if(STEREOTOON_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# CGAL ships a FindOpenMesh.cmake that fails on Debian 12: ask for the config file.
find_package(OpenMesh CONFIG REQUIRED)

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/stereotoon/version.h @ONLY)

# Stages appear as their issues land; each folder defines its own target st_<stage>.
# STEREOTOON_SKIP_STAGES (a ;-list) leaves stages out of a development build.
set(STEREOTOON_SKIP_STAGES "" CACHE STRING "stages (lib/ and tests/ folders) to leave out")
foreach(stage core image mesh curvature view gl gbuffer segment light shading lines depth pipeline bake render)
  if(stage IN_LIST STEREOTOON_SKIP_STAGES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/${stage}/CMakeLists.txt)
    add_subdirectory(lib/${stage})
  endif()
endforeach()

add_subdirectory(tools)

if(STEREOTOON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STEREOTOON_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
