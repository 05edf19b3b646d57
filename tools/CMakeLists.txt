# Commands register themselves: every tools/cmd_*.cpp is part of the CLI. An OBJECT
# library keeps their static registrars (a static archive would drop them).
file(GLOB STEREOTOON_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# Development builds may leave commands out (names without cmd_ and .cpp), e.g. while the
# stage a command needs is being written.
set(STEREOTOON_SKIP_COMMANDS "" CACHE STRING "commands to leave out of a development build")
foreach(cmd ${STEREOTOON_SKIP_COMMANDS})
  list(REMOVE_ITEM STEREOTOON_COMMANDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${cmd}.cpp)
endforeach()
add_library(st_cli OBJECT cli.cpp analysis_cli.cpp ${STEREOTOON_COMMANDS})
target_include_directories(st_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Every stage library that exists is available to the commands.
set(STEREOTOON_STAGE_LIBS)
foreach(stage core image mesh curvature view gl gbuffer segment light shading lines depth pipeline bake render)
  if(TARGET st_${stage})
    list(APPEND STEREOTOON_STAGE_LIBS st_${stage})
  endif()
endforeach()
target_link_libraries(st_cli PUBLIC ${STEREOTOON_STAGE_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(stereotoon main.cpp)
target_link_libraries(stereotoon PRIVATE st_cli)
