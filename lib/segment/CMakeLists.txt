add_library(st_segment STATIC segment_gbuffer.cpp segment_anchors.cpp match_segments.cpp
                              debug_images.cpp)
target_link_libraries(st_segment PUBLIC st_core st_mesh st_image)
