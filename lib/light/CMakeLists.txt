# Light-position optimization (thesis §4.1, §5.0.2–5.0.3): consumes a GBuffer and a
# Segmentation (plain structs), so it needs no GL.
find_package(Ceres REQUIRED)
add_library(st_light STATIC
  light_problem.cpp optimize_light.cpp ceres_light.cpp light_report.cpp
  optimize_light_depth.cpp match_toon_stereo.cpp)
# The light stage's pixel loops (light_problem.cpp) vectorize only when std::sqrt needs no
# errno and the toon rule's guarded 1/|l| may be computed before its test (issue 20; nothing
# reads errno or the FP exception flags): results unchanged, the sums keep their order there.
set_source_files_properties(light_problem.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
target_link_libraries(st_light PUBLIC st_core st_toon st_view st_shading st_depth st_lines Ceres::ceres nlohmann_json::nlohmann_json)
