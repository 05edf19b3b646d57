# Bake format tests (issue 8): round trips and damaged files (test_bake), the CLI (bake,
# inspect of baked files), and third-party readers through node (test_bake_npm, needs the
# packages of tests/npm: scripts/install-npm.sh).
# The analysis record's mapping needs the toon and segment stages (lib/bake/CMakeLists.txt):
# left out of builds without them (the sanitizer build).
set(BAKE_TEST_SOURCES test_bake_format.cpp test_cli_bake.cpp bake_test_util.cpp)
set(BAKE_TEST_LIBS st_bake st_curvature)
if(TARGET st_analysis_record)
  list(APPEND BAKE_TEST_SOURCES test_analysis_record.cpp)
  list(APPEND BAKE_TEST_LIBS st_analysis_record)
endif()
st_add_test(test_bake SOURCES ${BAKE_TEST_SOURCES} LIBS ${BAKE_TEST_LIBS})
st_add_test(test_bake_npm SOURCES test_bake_npm.cpp bake_test_util.cpp LIBS st_bake st_curvature)
