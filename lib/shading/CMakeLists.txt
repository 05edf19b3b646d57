add_library(st_shading STATIC compute_offsets.cpp build_vertex_graph.cpp locality_order.cpp
            solve_screened_poisson.cpp)
target_link_libraries(st_shading PUBLIC st_mesh st_view st_toon)
