add_library(st_curvature STATIC curvature.cpp)
target_link_libraries(st_curvature PUBLIC st_mesh)
