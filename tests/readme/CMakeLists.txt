# tests/readme: the README's five-minute tour, pasted as a user would, against a real server
# seeded like deploy/run.sh's, in a sandbox that mirrors the repository (build/hevcal,
# var/, ../shared); checks its answers and that it writes nothing into the repository.
find_program(HEVCAL_BASH bash)
find_program(HEVCAL_JQ jq)
find_program(HEVCAL_CURL curl)
if(NOT HEVCAL_BASH OR NOT HEVCAL_JQ OR NOT HEVCAL_CURL)
  message(WARNING "bash, jq or curl not found: readme.tour is not registered; run deploy/install-deps.sh")
  return()
endif()
add_test(NAME readme.tour
         COMMAND ${HEVCAL_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tour_test.sh
                 ${PROJECT_SOURCE_DIR}/README.md $<TARGET_FILE:hevcal> ${HEVCAL_SHARED_DIR})
set_tests_properties(readme.tour PROPERTIES TIMEOUT 900)
