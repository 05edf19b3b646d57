find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test code: analytic shapes, CLI runner, paths to test data.
find_package(ZLIB REQUIRED)
add_library(st_test_support STATIC support/shapes.cpp support/test_util.cpp support/cpu_gbuffer.cpp
  support/shared_data.cpp support/oracle.cpp)
target_include_directories(st_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(st_test_support PUBLIC st_mesh CLI11::CLI11 GTest::gtest
  PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
target_compile_definitions(st_test_support PUBLIC
  STEREOTOON_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  STEREOTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STEREOTOON_BINARY="$<TARGET_FILE:stereotoon>")

# One test executable per stage: tests/<stage>/CMakeLists.txt defines it with st_add_test.
function(st_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # st_cli is an OBJECT library: linked directly so that every command's registrar is in.
  target_link_libraries(${name} PRIVATE st_test_support st_cli ${ARG_LIBS} GTest::gtest_main)
  add_dependencies(${name} stereotoon)
  # PASSIVE: ctest -j runs test processes side by side on 2 cores; spinning OpenMP workers then
  # turn every barrier into a wait for a descheduled thread (a 128² refinement: 15 s spinning,
  # 0.5 s passive). Every executable linking st_core sets the same itself (lib/core/parallel.cpp).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
    ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()

foreach(stage core image mesh anim curvature view gl gbuffer segment depth toon shading light lines pipeline bake gltf render cli e2e cmake_package bazel golden web robustness)
  if(stage IN_LIST STEREOTOON_SKIP_STAGES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
