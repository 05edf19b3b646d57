st_add_test(test_anim SOURCES test_sample_animation.cpp test_pose.cpp LIBS st_anim)
