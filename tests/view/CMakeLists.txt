st_add_test(test_view SOURCES test_views_file.cpp test_camera.cpp LIBS st_view)
