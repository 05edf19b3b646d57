# The baked file format (issue 8, docs/format.md): BakedAsset, .glb/.drc writer and reader.
# Draco from Debian's libdraco-dev; never tinygltf (it clashes with libdraco at link time).
find_package(draco CONFIG REQUIRED)
add_library(st_bake STATIC
  baked_asset.cpp baked_detail.cpp write_baked.cpp read_baked.cpp inspect_baked.cpp
  make_baked_asset.cpp glb_container.cpp)
target_link_libraries(st_bake
  PUBLIC st_core st_mesh st_curvature st_view nlohmann_json::nlohmann_json
  PRIVATE draco::draco)
