# The mesh tests that run the command line (`stereotoon inspect`): their own executable, so that
# test_mesh (tests/mesh) links the mesh library only (issue 20).
st_add_test(test_mesh_cli SOURCES test_mesh_cli.cpp LIBS st_mesh nlohmann_json::nlohmann_json)
