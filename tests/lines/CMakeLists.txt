st_add_test(test_lines SOURCES test_apparent_ridges.cpp test_contours.cpp test_cluster_strokes.cpp
  test_cli_ridges.cpp LIBS st_lines st_view)
