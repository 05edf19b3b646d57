find_package(PNG REQUIRED)
find_package(GIF 5 REQUIRED)  # giflib (Debian's libgif-dev): animated previews
find_package(JPEG REQUIRED)   # libjpeg-turbo (Debian's libjpeg-dev): glTF JPEG textures
add_library(st_image STATIC png_io.cpp pfm_io.cpp gif_io.cpp jpeg_io.cpp)
target_link_libraries(st_image PUBLIC st_core PRIVATE PNG::PNG GIF::GIF JPEG::JPEG)
