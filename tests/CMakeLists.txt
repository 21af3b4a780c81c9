# Test suites mirror the source tree: tests/core, tests/server (unit), tests/api (a real
# server on 127.0.0.1), tests/web (browser), tests/bench (Google Benchmark, not run by ctest),
# tests/fuzz (libFuzzer targets; their corpora replayed as tests).
find_package(GTest REQUIRED)
include(GoogleTest)

# HEVCAL_SHARED_DIR: the public reference data, ../shared relative to the repository root.
get_filename_component(HEVCAL_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# hevcal_add_test_suite(NAME DIR LIBS...): one GoogleTest executable per folder.
function(hevcal_add_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cc ${dir}/*_testlib.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HEVCAL_SHARED_DIR="${HEVCAL_SHARED_DIR}"
    HEVCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HEVCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Labelled by suite, so that a run can pick suites: ctest -L 'hevcal_(core|api)_tests'.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${name})
endfunction()

# The build's include check (cmake/check_layers.cmake) catches planted violations.
add_test(NAME layers.check_catches_violations
         COMMAND ${CMAKE_COMMAND} -DREPO=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layers
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/planted_violations.cmake)

foreach(sub IN ITEMS core mdf4 codec cli sim server service jobs export api web readme bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
