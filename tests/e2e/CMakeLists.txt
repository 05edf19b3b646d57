st_add_test(test_e2e SOURCES test_main_job.cpp test_cli.cpp LIBS st_mesh)
