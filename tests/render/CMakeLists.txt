st_add_test(test_render SOURCES test_frame_state.cpp test_toon_renderer.cpp test_verify.cpp
  test_runtime_lines.cpp test_verify_shared.cpp
  LIBS st_render st_render_frame st_verify st_curvature st_bake st_lines)
