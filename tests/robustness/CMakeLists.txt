# Robustness (issue 11, docs/robustness.md): the bad-input corpus run through the real binary
# under memory and time limits, and the input budgets (--max-triangles, Draco pre-parse).
st_add_test(test_robustness SOURCES limited_run.cpp test_bad_inputs.cpp test_limits.cpp
            LIBS st_mesh st_bake)
# File safety and fault injection (issue 25, docs/robustness.md "Never losing a file"):
# outputs over inputs, batch collisions, the verified cache, full disks and file-size limits,
# stale temporary files, concurrent writers, read errors, SIGKILL in a batch. The read faults
# come from an LD_PRELOAD shim (fault_shim.c).
add_library(st_fault_shim MODULE fault_shim.c)
target_link_libraries(st_fault_shim PRIVATE ${CMAKE_DL_LIBS})
st_add_test(test_file_safety SOURCES test_file_safety.cpp LIBS st_core st_mesh st_bake)
target_compile_definitions(test_file_safety PRIVATE
  STEREOTOON_FAULT_SHIM="$<TARGET_FILE:st_fault_shim>")
add_dependencies(test_file_safety st_fault_shim)
