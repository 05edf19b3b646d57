# The Bazel rules (issue 24): example workspace, shared HTTP cache between two output bases,
# hermeticity checks. A script test; exit 77 (skip) without bazel/nginx unless CI=true.
add_test(NAME bazel_remote_cache
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/remote_cache_test.sh $<TARGET_FILE:stereotoon>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(bazel_remote_cache PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
