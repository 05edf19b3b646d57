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
option(STEREOTOON_FUZZ "Build only the readers and the libFuzzer targets (clang)" OFF)
# Unity build of the stage libraries and the CLI (not the tests or benchmarks): each batch of
# up to 8 sources of a target is one translation unit, so Eigen, nlohmann-json and CLI11 are
# parsed and their inline code compiled once per batch instead of once per file. For a fresh
# build (README command 1 sets it: scripts/run-main.sh, scripts/first-use.sh); OFF by default
# because an edit recompiles its whole batch and ccache cannot share a batch between
# checkouts. docs/benchmarks.md "First use".
option(STEREOTOON_UNITY_BUILD "Unity build of the stage libraries and the CLI" OFF)

add_compile_options(-Wall -Wextra)
if(STEREOTOON_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STEREOTOON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STEREOTOON_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
  # Only what the readers need (the glTF reader decodes textures: image; toon/surface_albedo.h is
  # header-only, so st_gltf links no toon stage).
  set(STEREOTOON_SKIP_STAGES "gl;gbuffer;segment;depth;toon;shading;light;lines;pipeline;render"
      CACHE STRING "" FORCE)
  set(STEREOTOON_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(STEREOTOON_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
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
foreach(stage core image mesh anim curvature view gl gbuffer segment depth toon shading light lines pipeline bake gltf render)
  if(stage IN_LIST STEREOTOON_SKIP_STAGES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/${stage}/CMakeLists.txt)
    add_subdirectory(lib/${stage})
  endif()
endforeach()

if(STEREOTOON_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(tools)
endif()

if(STEREOTOON_UNITY_BUILD)
  # Every stage library and the CLI, except st_gl: its sources must see gl/gl.h's
  # GL_GLEXT_PROTOTYPES before any other GL header. Files that cannot share a translation
  # unit with their neighbours keep their own (a file with its own compile flags, such as
  # tiny_gltf_impl.cpp or cmd_view.cpp, is left out by CMake itself).
  foreach(stage core image mesh anim curvature view gbuffer segment depth toon shading light lines
                pipeline bake analysis_record gltf render render_frame verify cli)
    if(TARGET st_${stage})
      set_target_properties(st_${stage} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    endif()
  endforeach()
  # png_io.cpp and gif_io.cpp both have a file-local ReadCursor; harmonic_depth.cpp's Impl
  # holds file-local types (-Wsubobject-linkage outside its own translation unit).
  set_source_files_properties(lib/image/gif_io.cpp DIRECTORY lib/image
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  set_source_files_properties(lib/depth/harmonic_depth.cpp DIRECTORY lib/depth
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()

if(STEREOTOON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STEREOTOON_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(NOT STEREOTOON_FUZZ)
# Installable package: the binary (shaders are embedded) and a CMake package config with
# stereotoon_bake_assets() for game projects (docs/pipeline.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS stereotoon EXPORT stereotoonTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(STEREOTOON_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/stereotoon)
install(EXPORT stereotoonTargets NAMESPACE stereotoon:: DESTINATION ${STEREOTOON_CMAKE_DIR})
configure_package_config_file(cmake/stereotoonConfig.cmake.in
  ${CMAKE_BINARY_DIR}/stereotoonConfig.cmake INSTALL_DESTINATION ${STEREOTOON_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/stereotoonConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/stereotoonConfig.cmake
  ${CMAKE_BINARY_DIR}/stereotoonConfigVersion.cmake cmake/StereotoonBakeAssets.cmake
  DESTINATION ${STEREOTOON_CMAKE_DIR})
endif()
