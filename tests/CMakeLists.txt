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
# Only the executables that use the CLI link it (issue 20: otherwise a lib/mesh test builds
# every stage library and the CLI after any change): those whose sources, or the headers
# beside them, name RunCli, RunBinary, st::cli or STEREOTOON_BINARY. They compile
# support/run_cli.cpp, link st_cli and build after the stereotoon binary. The scanned files
# are configure dependencies: a test that starts using the CLI re-runs cmake by itself.
function(st_uses_cli out)
  set(files)
  foreach(src ${ARGN})
    get_filename_component(abs ${src} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    get_filename_component(dir ${abs} DIRECTORY)
    file(GLOB headers ${dir}/*.h)
    list(APPEND files ${abs} ${headers})
  endforeach()
  list(REMOVE_DUPLICATES files)
  set(uses FALSE)
  foreach(f ${files})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
    file(STRINGS ${f} hits REGEX "RunCli|RunBinary|cli::|STEREOTOON_BINARY")
    if(hits)
      set(uses TRUE)
    endif()
  endforeach()
  set(${out} ${uses} PARENT_SCOPE)
endfunction()

function(st_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  st_uses_cli(uses_cli ${ARG_SOURCES})
  if(uses_cli)
    # st_cli is an OBJECT library: linked directly so that every command's registrar is in.
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/run_cli.cpp)
    target_link_libraries(${name} PRIVATE st_test_support st_cli ${ARG_LIBS} GTest::gtest_main)
    add_dependencies(${name} stereotoon)
  else()
    target_link_libraries(${name} PRIVATE st_test_support ${ARG_LIBS} GTest::gtest_main)
  endif()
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
