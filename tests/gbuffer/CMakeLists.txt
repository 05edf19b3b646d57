# A separate small program renders a fixed scene and prints a hash of the G-buffer, so the
# test can run it with different LP_NUM_THREADS (llvmpipe reads it at context creation).
add_executable(gbuffer_probe gbuffer_probe.cpp ${PROJECT_SOURCE_DIR}/tests/support/shapes.cpp)
target_include_directories(gbuffer_probe PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(gbuffer_probe PRIVATE st_gbuffer)
st_add_test(test_gbuffer SOURCES test_render_gbuffer.cpp LIBS st_gbuffer)
add_dependencies(test_gbuffer gbuffer_probe)
target_compile_definitions(test_gbuffer PRIVATE GBUFFER_PROBE="$<TARGET_FILE:gbuffer_probe>")
