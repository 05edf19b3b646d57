# The toon model (issue 18): ToonParams, the one toon rule, the per-keyframe evaluator that
# every ratio solver, the offsets, the depth stage, the depth objective, compare and verify
# call (toon_evaluator.h), and the albedo (surface_albedo.h, albedo_image.h: issue 21). CPU only;
# reads the G-buffer and segmentation as plain structs.
add_library(st_toon STATIC toon_params.cpp toon_evaluator.cpp albedo_image.cpp)
target_link_libraries(st_toon PUBLIC st_depth st_image st_mesh)
