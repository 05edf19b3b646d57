# The baked file format (issue 8, docs/format.md): BakedAsset, .glb/.drc writer and reader.
# Draco from Debian's libdraco-dev; never tinygltf (it clashes with libdraco at link time).
find_package(draco CONFIG REQUIRED)
add_library(st_bake STATIC
  baked_asset.cpp baked_detail.cpp write_baked.cpp read_baked.cpp inspect_baked.cpp
  make_baked_asset.cpp glb_container.cpp)
target_link_libraries(st_bake
  PUBLIC st_core st_mesh st_curvature st_view nlohmann_json::nlohmann_json
  PRIVATE draco::draco)

# The analysis record's one mapping to the producer's toon and segmentation parameters
# (analysis_record.h), in its own target so that st_bake (the file format) links no stage:
# the bake (st_pipeline) writes through it, `verify` (st_verify) reads through it. Not defined
# in builds that leave the toon or segment stage out (the sanitizer and fuzz builds).
if(TARGET st_toon AND TARGET st_segment)
  add_library(st_analysis_record STATIC analysis_record.cpp)
  target_link_libraries(st_analysis_record PUBLIC st_bake st_toon st_segment)
endif()
