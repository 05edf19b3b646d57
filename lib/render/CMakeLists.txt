# The consumer side: frame interpolation (no GL), the toon renderer (GL), verification.
add_library(st_render STATIC frame_state.cpp toon_renderer.cpp runtime_lines.cpp verify_baked.cpp
  verify_poses.cpp)
target_link_libraries(st_render PUBLIC st_bake st_view st_gl st_image st_gbuffer st_segment st_shading st_depth st_lines)
