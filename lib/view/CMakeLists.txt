add_library(st_view STATIC camera.cpp views_file.cpp)
target_link_libraries(st_view PUBLIC st_core st_mesh PRIVATE nlohmann_json::nlohmann_json)
