add_library(st_gbuffer STATIC render_gbuffer.cpp)
target_link_libraries(st_gbuffer PUBLIC st_view st_mesh PRIVATE st_gl)
