# Lines stage (thesis §4.2): apparent ridges, contours and border lines, stroke clustering.
# Pure CPU numerics on the mesh and the curvature field; no GL.
add_library(st_lines STATIC view_dependent_curvature.cpp apparent_ridges.cpp contours.cpp
  cluster_strokes.cpp draw_lines.cpp)
target_link_libraries(st_lines PUBLIC st_curvature st_mesh st_view)
