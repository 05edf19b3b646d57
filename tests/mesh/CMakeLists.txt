st_add_test(test_mesh SOURCES test_read_obj.cpp LIBS st_mesh)
