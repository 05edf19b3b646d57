st_add_test(test_depth SOURCES test_distance_transform.cpp test_depth_error.cpp test_harmonic_depth.cpp LIBS st_depth)
# The matcher's tests render both eyes (GL) to check the disparity formula against them.
st_add_test(test_stereo_matcher SOURCES test_stereo_matcher.cpp LIBS st_depth st_gbuffer)
target_link_libraries(test_stereo_matcher PRIVATE OpenMP::OpenMP_CXX)
