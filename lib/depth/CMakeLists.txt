# Depth-error stage (thesis §4.4): feature pixels, exact Euclidean distance transform with
# nearest-feature labels, perceived-depth error and its MSE, depth-adaptive ridge threshold.
# CPU only; reads G-buffer data as plain arrays (no GL).
add_library(st_depth STATIC distance_transform.cpp depth_error.cpp adaptive_threshold.cpp
  toon_image.cpp harmonic_depth.cpp)
target_link_libraries(st_depth PUBLIC st_image st_mesh)
