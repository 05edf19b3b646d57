st_add_test(test_anim SOURCES test_sample_animation.cpp test_pose.cpp LIBS st_anim)
# Issue 22 end to end: glTF → lib/anim, posed scenes, per-pose analysis, render/verify.
st_add_test(test_anim_gltf SOURCES test_anim_gltf.cpp skinned_spot.cpp
  LIBS st_pipeline st_gltf st_gltf_test_util st_render st_verify)
# GPU posing (shaders/skin.vert) against the CPU reference pose, rendered.
st_add_test(test_gpu_pose SOURCES test_gpu_pose.cpp skinned_spot.cpp ../bake/bake_test_util.cpp
  LIBS st_gltf st_gltf_test_util st_render st_curvature)
