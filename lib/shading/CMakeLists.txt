add_library(st_shading STATIC compute_offsets.cpp)
target_link_libraries(st_shading PUBLIC st_mesh st_view)
