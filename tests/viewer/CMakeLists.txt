# The viewer in a real browser (headless Chromium driven by playwright-core, node --test), on
# recordings that `dyson run --record` writes in a fixture; and its JavaScript checked by eslint
# and prettier. The npm packages are those `npm ci` installed from viewer/package-lock.json.
find_program(DYSON_NODE node REQUIRED)
find_program(DYSON_NPM npm REQUIRED)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME viewer.recordings
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_recordings.sh $<TARGET_FILE:dyson> ${work}
                 ${CMAKE_BINARY_DIR}/dyson-cache
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(viewer.recordings PROPERTIES FIXTURES_SETUP viewer_recordings TIMEOUT 300)
foreach(name pendulum hopper)
  add_test(NAME viewer.browser.${name}
           COMMAND ${DYSON_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/viewer.test.mjs
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(viewer.browser.${name} PROPERTIES
    FIXTURES_REQUIRED viewer_recordings
    # One browser at a time: two SwiftShader renderers on two cores time each other out.
    RESOURCE_LOCK chromium
    TIMEOUT 300
    ENVIRONMENT "DYSON_VIEWER_DIST=${DYSON_VIEWER_BUILD_DIR};DYSON_TEST_RECORDING=${work}/${name}.dysonrec;DYSON_TEST_TRACE=${work}/${name}.csv")
endforeach()
add_test(NAME viewer.lint COMMAND ${DYSON_NPM} run --silent lint
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/viewer)
add_test(NAME viewer.format COMMAND ${DYSON_NPM} run --silent format:check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/viewer)
