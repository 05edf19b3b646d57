add_library(st_anim STATIC sample_animation.cpp pose_nodes.cpp pose_vertices.cpp)
target_link_libraries(st_anim PUBLIC st_core Eigen3::Eigen)
