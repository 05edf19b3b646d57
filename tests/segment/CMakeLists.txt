st_add_test(test_segment SOURCES test_hoshen_kopelman.cpp test_segment_gbuffer.cpp
            test_cmd_segments.cpp test_segment_anchors.cpp
            LIBS st_segment st_gbuffer st_curvature)
