st_add_test(test_shading SOURCES test_offsets.cpp
  LIBS st_shading st_curvature st_gbuffer st_segment st_light)
