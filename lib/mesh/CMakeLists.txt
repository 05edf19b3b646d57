add_library(st_mesh STATIC
  read_mesh.cpp read_obj.cpp read_ply.cpp read_off.cpp read_stl.cpp
  mesh_stats.cpp repair_mesh.cpp load_mesh.cpp mesh_topology.cpp mesh_adjacency.cpp
  subdivide_loop.cpp weld_vertices.cpp)
target_link_libraries(st_mesh PUBLIC st_core)
