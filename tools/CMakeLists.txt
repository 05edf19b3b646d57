# Commands register themselves: every tools/cmd_*.cpp is part of the CLI. An OBJECT
# library keeps their static registrars (a static archive would drop them).
file(GLOB STEREOTOON_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# Development builds may leave commands out (names without cmd_ and .cpp), e.g. while the
# stage a command needs is being written.
set(STEREOTOON_SKIP_COMMANDS "" CACHE STRING "commands to leave out of a development build")
foreach(cmd ${STEREOTOON_SKIP_COMMANDS})
  list(REMOVE_ITEM STEREOTOON_COMMANDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${cmd}.cpp)
endforeach()
# analysis_cli.cpp (the analysis commands' shared options) needs the pipeline stage; a
# development build without it (e.g. scripts/sanitize-tests.sh) must skip those commands.
set(STEREOTOON_CLI_SOURCES cli.cpp ${STEREOTOON_COMMANDS})
if(TARGET st_pipeline)
  list(APPEND STEREOTOON_CLI_SOURCES analysis_cli.cpp)
endif()
add_library(st_cli OBJECT ${STEREOTOON_CLI_SOURCES})
target_include_directories(st_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Every stage library that exists is available to the commands.
set(STEREOTOON_STAGE_LIBS)
foreach(stage core image mesh anim curvature view gl gbuffer segment depth toon shading light lines pipeline bake gltf render render_frame verify)
  if(TARGET st_${stage})
    list(APPEND STEREOTOON_STAGE_LIBS st_${stage})
  endif()
endforeach()
target_link_libraries(st_cli PUBLIC ${STEREOTOON_STAGE_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(stereotoon main.cpp)
target_link_libraries(stereotoon PRIVATE st_cli)

# `stereotoon view` (issue 14, docs/viewer.md) serves web/: from the source tree in a build
# tree, from <prefix>/share/stereotoon/web when installed. The three.js files the page
# imports come from web/node_modules (scripts/install-npm.sh); installed only if present.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cmd_view.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             STEREOTOON_WEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}/web")
set(STEREOTOON_WEB_DEST ${CMAKE_INSTALL_DATADIR}/stereotoon/web)
if(NOT CMAKE_INSTALL_DATADIR)
  set(STEREOTOON_WEB_DEST share/stereotoon/web)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/web/index.html ${PROJECT_SOURCE_DIR}/web/viewer.css
        DESTINATION ${STEREOTOON_WEB_DEST})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/src DESTINATION ${STEREOTOON_WEB_DEST})
install(FILES ${PROJECT_SOURCE_DIR}/web/node_modules/three/LICENSE
        DESTINATION ${STEREOTOON_WEB_DEST}/node_modules/three OPTIONAL)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/node_modules/three/build
        DESTINATION ${STEREOTOON_WEB_DEST}/node_modules/three OPTIONAL
        FILES_MATCHING PATTERN "three.module.js" PATTERN "three.core.js")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/node_modules/three/examples/jsm
        DESTINATION ${STEREOTOON_WEB_DEST}/node_modules/three/examples OPTIONAL)
