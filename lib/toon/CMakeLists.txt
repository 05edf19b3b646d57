# The toon model (issue 18): ToonParams, the one toon rule, the per-keyframe evaluator that
# every ratio solver, the offsets, the depth stage, the depth objective, compare and verify
# call (toon_evaluator.h), and the albedo (surface_albedo.h, albedo_image.h: issue 21). CPU only;
# reads the G-buffer and segmentation as plain structs.
add_library(st_toon STATIC toon_params.cpp toon_evaluator.cpp albedo_image.cpp)
# The evaluator's per-pixel toon dot products (Dots) vectorize only when std::sqrt needs no
# errno and the toon rule's guarded 1/|l| may be computed before its test (issue 20; nothing
# reads errno or the FP exception flags; no float reduction there: results unchanged).
set_source_files_properties(toon_evaluator.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
target_link_libraries(st_toon PUBLIC st_depth st_image st_mesh)
