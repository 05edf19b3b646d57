# Bake format tests (issue 8): round trips and damaged files (test_bake), the CLI (bake,
# inspect of baked files), and third-party readers through node (test_bake_npm, needs the
# packages of tests/npm: scripts/install-npm.sh).
st_add_test(test_bake SOURCES test_bake_format.cpp test_cli_bake.cpp test_analysis_record.cpp
  bake_test_util.cpp LIBS st_bake st_analysis_record st_curvature)
st_add_test(test_bake_npm SOURCES test_bake_npm.cpp bake_test_util.cpp LIBS st_bake st_curvature)
