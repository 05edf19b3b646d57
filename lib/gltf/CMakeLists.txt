# The glTF stage (issue 21, docs/gltf.md): reader (tinygltf under its own namespace, see
# tiny_gltf_ns.h; Draco primitives through libdraco), scene mesh, enriched-document writer.
find_package(draco CONFIG REQUIRED)
add_library(st_gltf STATIC
  tiny_gltf_impl.cpp read_gltf.cpp decode_gltf_accessor.cpp gltf_scene_mesh.cpp
  write_enriched_gltf.cpp inspect_gltf.cpp read_enriched_gltf.cpp
  gltf_from_obj.cpp read_gltf_animation.cpp pose_gltf_scene.cpp pose_baked_file.cpp scene_skinning.cpp
  gltf_albedo.cpp)
target_link_libraries(st_gltf
  PUBLIC st_core st_mesh st_anim st_bake st_image nlohmann_json::nlohmann_json
  PRIVATE draco::draco)
# tinygltf's own code is not ours to keep -Wextra clean.
set_source_files_properties(tiny_gltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
