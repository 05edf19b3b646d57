# Every test_*.cpp in this folder is part of test_mesh, which links the mesh library only: the
# cases that run the command line are test_mesh_cli (cli/).
file(GLOB MESH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
st_add_test(test_mesh SOURCES ${MESH_TESTS} LIBS st_mesh)
add_subdirectory(cli)
