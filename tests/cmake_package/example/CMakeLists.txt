# A tiny game project that bakes its toon assets with the installed stereotoon package
# (docs/pipeline.md). Configured and built by tests/cmake_package/run.sh.
cmake_minimum_required(VERSION 3.20)
project(toon_game NONE)
find_package(stereotoon REQUIRED)
stereotoon_bake_assets(TARGET toon_assets OUTPUT_DIR ${CMAKE_BINARY_DIR}/assets
                       SOURCES models/a.obj models/b.obj VIEWS views.json
                       OPTIONS --size 128x128)
