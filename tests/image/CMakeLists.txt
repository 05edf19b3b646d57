find_package(JPEG REQUIRED)  # the JPEG test writes its inputs with libjpeg's own compressor
st_add_test(test_image SOURCES test_image_io.cpp test_gif_io.cpp test_jpeg_io.cpp
  LIBS st_image JPEG::JPEG)
