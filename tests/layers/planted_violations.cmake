# ctest layers.check_catches_violations: cmake/check_layers.cmake must fail on a tree with
# planted up-arrows (jobs -> api, jobs -> http, storage -> api, codec -> http, core -> a
# third-party header) naming each one, and pass on a tree whose includes run downhill.
#   cmake -DREPO=<repository> -DWORK=<scratch folder> -P planted_violations.cmake
set(bad ${WORK}/bad)
set(good ${WORK}/good)
file(REMOVE_RECURSE ${WORK})
file(WRITE ${bad}/core/a.h "#include <vector>\n#include <nlohmann/json.hpp>\n")
file(WRITE ${bad}/server/jobs/j.cc "#include \"server/jobs/j.h\"\n#include \"server/api/routes.h\"\n#include \"server/http/problem.h\"\n")
file(WRITE ${bad}/server/jobs/j.h "#include \"server/service/catalog.h\"\n")
file(WRITE ${bad}/server/storage/s.cc "#include \"server/api/catalog.h\"\n")
file(WRITE ${bad}/server/codec/c.cc "#include \"server/http/multipart.h\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${bad} -P ${REPO}/cmake/check_layers.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the layer check passed a tree with violations:\n${all}")
endif()
foreach(expected
        "core/a.h: core may include only core/ and the C++ standard library, not <nlohmann/json.hpp>"
        "server/jobs/j.cc: jobs may not include server/api/routes.h (api)"
        "server/jobs/j.cc: jobs may not include server/http/problem.h (http)"
        "server/storage/s.cc: storage may not include server/api/catalog.h (api)"
        "server/codec/c.cc: codec may not include server/http/multipart.h (http)")
  string(FIND "${all}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the layer check did not report \"${expected}\":\n${all}")
  endif()
endforeach()
string(FIND "${all}" "server/jobs/j.h" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "the layer check refused jobs -> service, which is allowed:\n${all}")
endif()

file(WRITE ${good}/core/b.h "#include <vector>\n#include \"core/status.h\"\n")
file(WRITE ${good}/server/api/r.cc "#include \"server/jobs/job_queue.h\"\n#include \"server/http/router.h\"\n#include <nlohmann/json.hpp>\n")
file(WRITE ${good}/server/main.cc "#include \"server/cli/command.h\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${good} -P ${REPO}/cmake/check_layers.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the layer check refused a tree whose includes run downhill:\n${out}${err}")
endif()
message(STATUS "the layer check caught every planted violation")
