cmake_minimum_required(VERSION 3.25)
project(hevcal VERSION 0.1.0 LANGUAGES C CXX)

# hevcal: hybrid-electric vehicle calibration and map management service.
#   core/    std-only numerical library (hevcal_core)
#   server/  one library per layer (cmake/layers.cmake: util, codec, storage, export,
#            optimize, auth, config, service, jobs, http, api, cli; hevcal_server is all of
#            them) and the `hevcal` binary
#   tests/   GoogleTest suites, API and browser tests, Google Benchmark under tests/bench

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HEVCAL_WERROR "Treat compiler warnings as errors (the test build turns this on)" OFF)
option(HEVCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEVCAL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; instruments the whole build)" OFF)
option(HEVCAL_BUILD_TESTS "Build the test suites" ON)
option(HEVCAL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HEVCAL_THREAD_SAFETY "Check the lock annotations (clang's -Wthread-safety, as errors)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HEVCAL_WERROR)
  add_compile_options(-Werror)
endif()
if(HEVCAL_SANITIZE OR HEVCAL_FUZZ)
  # Every UB report is an error (a test failure), not a message to scroll past.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HEVCAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HEVCAL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(HEVCAL_THREAD_SAFETY)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HEVCAL_THREAD_SAFETY needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-Wthread-safety -Werror=thread-safety)
endif()

find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(server)

if(HEVCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
