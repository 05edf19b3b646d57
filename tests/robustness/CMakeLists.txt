# Robustness (issue 11, docs/robustness.md): the bad-input corpus run through the real binary
# under memory and time limits, and the input budgets (--max-triangles, Draco pre-parse).
st_add_test(test_robustness SOURCES limited_run.cpp test_bad_inputs.cpp test_limits.cpp
            LIBS st_mesh st_bake)
