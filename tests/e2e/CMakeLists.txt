# The web app: unit tests of its logic (Node's built-in test runner, no dependency) and browser
# end-to-end tests against the real system (headless Debian Chromium driven by playwright-core,
# which `npm ci --prefix webapp` installs into webapp/node_modules).
find_program(BIONIC_NODE node)
if(NOT BIONIC_NODE)
  # Keep the tests: they then fail saying node is missing, instead of vanishing from ctest.
  set(BIONIC_NODE node)
endif()

set(webapp_dir ${PROJECT_SOURCE_DIR}/webapp)
file(GLOB webapp_unit_tests CONFIGURE_DEPENDS ${webapp_dir}/test/*.test.js)
add_test(NAME webapp.unit COMMAND ${BIONIC_NODE} --test ${webapp_unit_tests} WORKING_DIRECTORY ${webapp_dir})
# The sensor client is also run against the firmware's own protocol implementation.
set_tests_properties(webapp.unit PROPERTIES
  ENVIRONMENT "BIONIC_SENSOR_SIM=$<TARGET_FILE:bionic-sensor-sim>" TIMEOUT 60)

# The web app's own checks, as `npm run lint`, `format:check` and `typecheck` run them, with the
# tools pinned in webapp/package-lock.json: ESLint's recommended rules (a warning fails too),
# Prettier's layout of the files it owns (.prettierignore says which it leaves), and TypeScript
# checking the JSDoc types of app/, dashboard/ and lib/ (jsconfig.json; it emits nothing, the
# pages stay without a build step). Each fails when its tool reports a problem, and when
# webapp/node_modules lacks the tool, rather than passing without having looked.
set(webapp_tools ${webapp_dir}/node_modules)
add_test(NAME webapp.eslint
         COMMAND ${BIONIC_NODE} ${webapp_tools}/eslint/bin/eslint.js --max-warnings 0 .
         WORKING_DIRECTORY ${webapp_dir})
add_test(NAME webapp.prettier
         COMMAND ${BIONIC_NODE} ${webapp_tools}/prettier/bin/prettier.cjs --check .
         WORKING_DIRECTORY ${webapp_dir})
add_test(NAME webapp.typecheck
         COMMAND ${BIONIC_NODE} ${webapp_tools}/typescript/bin/tsc -p jsconfig.json
         WORKING_DIRECTORY ${webapp_dir})
set_tests_properties(webapp.eslint webapp.prettier webapp.typecheck PROPERTIES TIMEOUT 120)

# Each scenario runs its own processes on its own DDS domain (phones 180, offline 181, link 182,
# field 183, a11y 184, cross_origin 185, restart 186, sensor_profile 187, limits 188) and lets
# the gateway choose free ports, so they may run in parallel. `field` needs gdalinfo (gdal-bin)
# and sqlite3; `a11y` and `restart` need @axe-core/playwright.
foreach(scenario phones offline link field a11y cross_origin restart sensor_profile limits)
  add_test(NAME e2e.${scenario}
           COMMAND ${BIONIC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${scenario}.test.mjs
                   $<TARGET_FILE:bionic> $<TARGET_FILE:bionic-sensor-sim>)
  set_tests_properties(e2e.${scenario} PROPERTIES TIMEOUT 240 LABELS e2e)
endforeach()
