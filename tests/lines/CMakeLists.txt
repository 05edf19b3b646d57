st_add_test(test_lines SOURCES test_apparent_ridges.cpp test_contours.cpp test_cluster_strokes.cpp
  test_cli_ridges.cpp LIBS st_lines st_view)
# Against the trimesh2/rtsc reference data in ../shared/oracle (skipped without it).
st_add_test(test_oracle SOURCES test_oracle.cpp LIBS st_lines)
