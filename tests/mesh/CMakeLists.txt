# Every test_*.cpp in this folder is part of test_mesh.
file(GLOB MESH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
st_add_test(test_mesh SOURCES ${MESH_TESTS} LIBS st_mesh)
