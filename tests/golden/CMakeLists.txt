# Golden images of the default asset, checked through `verify --golden` (issue 9).
add_test(NAME golden_default_asset
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:stereotoon> ${PROJECT_SOURCE_DIR})
set_tests_properties(golden_default_asset PROPERTIES TIMEOUT 600)
