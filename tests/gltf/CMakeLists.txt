# glTF stage tests (issue 21): the reader, welding and the scene mesh (test_gltf), the
# enriched output through the CLI (test_gltf_bake), third-party readers through node
# (test_gltf_npm, needs tests/npm: scripts/install-npm.sh).
add_library(st_gltf_test_util STATIC gltf_test_util.cpp)
target_link_libraries(st_gltf_test_util PUBLIC st_bake GTest::gtest nlohmann_json::nlohmann_json)
st_add_test(test_gltf SOURCES test_read_gltf.cpp LIBS st_gltf st_gltf_test_util)
st_add_test(test_gltf_bake SOURCES test_gltf_bake.cpp LIBS st_gltf st_gltf_test_util)
st_add_test(test_gltf_npm SOURCES test_gltf_npm.cpp LIBS st_gltf st_gltf_test_util)
# Albedo in the toon rule (issue 21): sampling rule, CPU toon image with albedo against the GL
# render on the textured Spot, the texture visible, texture edges as depth features.
st_add_test(test_gltf_albedo SOURCES test_gltf_albedo.cpp
            LIBS st_gltf st_render st_gbuffer st_toon)
