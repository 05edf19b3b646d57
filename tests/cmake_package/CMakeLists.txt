# The installed package used by a game project (issue 10): a shell-driven CTest test.
find_program(NINJA_EXECUTABLE ninja)
if(NINJA_EXECUTABLE)
  add_test(NAME cmake_package_bake_assets
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(cmake_package_bake_assets PROPERTIES TIMEOUT 600)
endif()
