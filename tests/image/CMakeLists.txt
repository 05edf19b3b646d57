st_add_test(test_image SOURCES test_image_io.cpp test_gif_io.cpp LIBS st_image)
