# The consumer side: frame interpolation (no GL), the toon renderer (GL), verification.
# Producer stages linked, and only for `verify`'s re-measurement: gbuffer (the analysis
# G-buffer at the stored size), segment (the stored segmentation rule), toon (the evaluator's
# ratios), depth (both perceived-depth models of the GL renders); lines only for the runtime
# ridge helpers (view-dependent curvature); toon also for the albedo rule (surface_albedo.h).
# No curvature, light, shading or pipeline.
add_library(st_render STATIC frame_state.cpp toon_renderer.cpp runtime_lines.cpp verify_baked.cpp
  verify_poses.cpp)
target_link_libraries(st_render PUBLIC st_bake st_view st_gl st_image st_gbuffer st_segment st_toon st_depth st_lines)
