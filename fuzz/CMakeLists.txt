# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -DSTEREOTOON_FUZZ=ON ...   (scripts/fuzz.sh does it)
# Every library is built with -fsanitize=fuzzer-no-link,address,undefined; each target links
# -fsanitize=fuzzer. Corpora: fuzz/corpus/<target>/ (committed seeds and finds).
set(FUZZ_TARGETS obj ply off stl views baked gltf)
foreach(t ${FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
foreach(t obj ply off stl)
  target_link_libraries(fuzz_${t} PRIVATE st_mesh)
endforeach()
target_link_libraries(fuzz_views PRIVATE st_view)
target_link_libraries(fuzz_baked PRIVATE st_bake)
target_link_libraries(fuzz_gltf PRIVATE st_gltf)
