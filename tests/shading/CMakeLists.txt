st_add_test(test_shading SOURCES test_offsets.cpp test_solve_screened_poisson.cpp test_offsets_shared.cpp
  test_build_vertex_graph.cpp test_offsets_stable.cpp test_locality_order.cpp
  LIBS st_shading st_curvature st_gbuffer st_segment st_light st_pipeline st_render)
