# Benchmarks (Google Benchmark): every bench/bench_<name>.cpp becomes an executable
# bench_<name> linked with all stage libraries. scripts/bench-suite.py runs them (and the CLI)
# and writes docs/benchmarks.md; scripts/bench.sh runs all of their cases. Nothing here runs in
# the test suite.
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
set(BENCH_LIBS)
foreach(stage core image mesh curvature view gl gbuffer segment light shading lines depth pipeline bake render)
  if(TARGET st_${stage})
    list(APPEND BENCH_LIBS st_${stage})
  endif()
endforeach()
# OpenCV (libopencv-dev) is a benchmark-only dependency: bench_depth compares the EDT with
# cv::distanceTransform and is left out when OpenCV is missing.
find_package(OpenCV QUIET COMPONENTS core imgproc)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "bench_anim" AND NOT TARGET st_gltf_test_util)
    message(STATUS "bench_anim skipped: it writes its asset with the tests' glTF builder (tests off)")
    continue()
  endif()
  if(name STREQUAL "bench_depth" AND NOT OpenCV_FOUND)
    message(STATUS "bench_depth skipped: OpenCV not found (install libopencv-dev)")
    continue()
  endif()
  add_executable(${name} ${src} ${PROJECT_SOURCE_DIR}/tests/support/shapes.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${BENCH_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    STEREOTOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name STREQUAL "bench_anim")  # the generated skinned Spot of tests/anim (issue 22)
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/anim/skinned_spot.cpp)
    target_link_libraries(${name} PRIVATE st_gltf st_gltf_test_util st_test_support st_cli)
  endif()
  if(name STREQUAL "bench_depth")
    target_include_directories(${name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${OpenCV_LIBS})
  endif()
endforeach()

# The suite script's own parts (plot/PNG writer, generated mesh, docs splicing), < 2 s, no
# binaries run. The suite itself (scripts/bench-suite.py, ~15–20 min; --quick ~2 min) is not in
# CI: it times things.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND AND STEREOTOON_BUILD_TESTS)
  add_test(NAME bench_suite_selftest
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/bench-suite.py --self-test)
endif()
