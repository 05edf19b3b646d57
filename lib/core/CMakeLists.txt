find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(st_core STATIC atomic_file.cpp check_outputs.cpp content_hash.cpp
  huge_page_scratch.cpp large_blocks_on_huge_pages.cpp limit_malloc_arenas.cpp parallel.cpp release_mapped_code.cpp
  reuse_large_heap_blocks.cpp
  run_beside.cpp
  run_child_processes.cpp to_chars_g9.cpp)
target_include_directories(st_core PUBLIC ${PROJECT_SOURCE_DIR}/lib ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(st_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen PRIVATE OpenSSL::Crypto)
