# tests/api: the real `hevcal serve` binary on 127.0.0.1 with a temporary database, driven
# by a real HTTP client. The fixture (server_fixture.h) is a library so that other suites
# (tests/web, jobs, calibrations) can link it: target_link_libraries(X PRIVATE
# hevcal_test_server) and add_dependencies(X hevcal).
add_library(hevcal_test_server STATIC ${CMAKE_CURRENT_SOURCE_DIR}/server_fixture.cc)
target_link_libraries(hevcal_test_server PUBLIC hevcal_server GTest::gtest)
target_include_directories(hevcal_test_server PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hevcal_test_server PRIVATE HEVCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")

hevcal_add_test_suite(hevcal_api_tests ${CMAKE_CURRENT_SOURCE_DIR} hevcal_test_server hevcal_server)
if(TARGET hevcal_api_tests)
  add_dependencies(hevcal_api_tests hevcal)
  # The calibration download tests check every export with the export tests' checkers.
  find_package(pugixml REQUIRED)
  target_link_libraries(hevcal_api_tests PRIVATE hevcal_export_checks)
endif()

# The OpenAPI document against an independent validator and live answers against their
# schemas (ajv, draft 2020-12); the npm packages come from package-lock.json (deploy/web-setup.sh).
find_program(HEVCAL_NODE node)
if(HEVCAL_NODE)
  add_test(NAME api.openapi
           COMMAND ${HEVCAL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/openapi_test.mjs
                   --binary $<TARGET_FILE:hevcal> --web ${PROJECT_SOURCE_DIR}/web --shared ${HEVCAL_SHARED_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(api.openapi PROPERTIES TIMEOUT 600)
endif()
