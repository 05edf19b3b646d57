# Every test_*.cpp in this folder is part of test_core.
file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
st_add_test(test_core SOURCES ${CORE_TESTS} LIBS st_core)
