# tests/web: the web page in a real browser (browser_test.mjs: playwright-core driving
# Debian's chromium against `hevcal serve` with a temporary database; screenshots and
# timings in ${CMAKE_CURRENT_BINARY_DIR}/output), plus GoogleTest checks of the endpoints
# the page relies on (*_test.cc, using the API fixture).
hevcal_add_test_suite(hevcal_web_api_tests ${CMAKE_CURRENT_SOURCE_DIR} hevcal_test_server hevcal_server)
if(TARGET hevcal_web_api_tests)
  add_dependencies(hevcal_web_api_tests hevcal)
endif()

find_program(HEVCAL_NODE node)
if(NOT HEVCAL_NODE)
  message(WARNING "node not found: the browser test (tests/web) is not registered; run deploy/install-deps.sh")
  return()
endif()
add_test(NAME web.browser
         COMMAND ${HEVCAL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                 --binary $<TARGET_FILE:hevcal>
                 --web ${PROJECT_SOURCE_DIR}/web
                 --shared ${HEVCAL_SHARED_DIR}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/output
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Long jobs (generation, two eec2 runs) run inside; keep it off the other tests' cores.
set_tests_properties(web.browser PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
# The lock file's packages must run on Debian 12's own Node.js (a newer one here would hide it).
add_test(NAME web.lock_engines
         COMMAND ${HEVCAL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/lock_engines_test.mjs ${PROJECT_SOURCE_DIR}/package-lock.json)
# The page's test-run channel guessing mirrors the server's rules (read from its sources).
add_test(NAME web.testcell_guess
         COMMAND ${HEVCAL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/testcell_guess_test.mjs ${PROJECT_SOURCE_DIR})
