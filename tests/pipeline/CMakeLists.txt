# Every test_*.cpp in this folder is part of test_pipeline.
file(GLOB PIPELINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
st_add_test(test_pipeline SOURCES ${PIPELINE_TESTS} LIBS st_pipeline st_render st_verify)
