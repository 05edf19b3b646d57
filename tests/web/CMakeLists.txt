# The web viewer (issue 14, docs/viewer.md).
# test_web: `stereotoon view`'s static server and the JS port of the interpolation and of
# the stereo rig against the C++ (node). web_browser: the page in Debian's Chromium through
# playwright-core, compared with the OSMesa renderer (tests/web/browser_test.mjs); it needs
# /usr/bin/chromium and web/node_modules (scripts/install-deps.sh, scripts/install-npm.sh):
# skipped when they are missing outside CI, failed when missing with CI=true.
st_add_test(test_web SOURCES test_web.cpp ../bake/bake_test_util.cpp
            LIBS st_bake st_render st_curvature nlohmann_json::nlohmann_json)

find_program(STEREOTOON_NODE node)
if(STEREOTOON_NODE)
  add_test(NAME web_browser
           COMMAND ${STEREOTOON_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                   $<TARGET_FILE:stereotoon> ${PROJECT_SOURCE_DIR})
  set_tests_properties(web_browser PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  # web_anim_browser (issue 22): the viewer plays the skinned Spot (AnimationMixer, skinning
  # in the toon shader); mid-animation frames against `render --time t` (anim_browser_test.mjs).
  add_test(NAME web_anim_browser
           COMMAND ${STEREOTOON_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/anim_browser_test.mjs
                   $<TARGET_FILE:stereotoon> ${PROJECT_SOURCE_DIR})
  set_tests_properties(web_anim_browser PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
