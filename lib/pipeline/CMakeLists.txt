add_library(st_pipeline STATIC analyze_mesh.cpp analysis_report.cpp bake_analysis.cpp
  bake_batch.cpp bake_cache.cpp plan_bake_jobs.cpp
  render_stereo_eyes.cpp draw_eye_lines.cpp analyze_poses.cpp)
target_link_libraries(st_pipeline PUBLIC st_mesh st_curvature st_view st_gbuffer st_segment st_toon st_light st_shading st_lines st_depth st_bake st_analysis_record st_gltf)
