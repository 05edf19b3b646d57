st_add_test(test_e2e SOURCES test_main_job.cpp test_cli.cpp test_bake_batch.cpp test_kill_safety.cpp
  test_thin_cli.cpp LIBS st_mesh st_bake)
