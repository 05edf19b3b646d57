find_package(PNG REQUIRED)
add_library(st_image STATIC png_io.cpp pfm_io.cpp)
target_link_libraries(st_image PUBLIC st_core PRIVATE PNG::PNG)
