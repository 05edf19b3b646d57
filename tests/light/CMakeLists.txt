# Every test_*.cpp in this folder is part of test_light.
file(GLOB LIGHT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
st_add_test(test_light SOURCES ${LIGHT_TESTS} LIBS st_light st_gbuffer st_segment st_curvature)
