# Google Benchmark programs. Not run as benchmarks by ctest: each gets a smoke test that
# runs every benchmark once (--benchmark_min_time=0.001), so they keep building and working.
# Run them by hand for numbers, e.g.
#   build/tests/bench/hevcal_schedule_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
if(NOT HEVCAL_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source IN LISTS bench_sources)
  get_filename_component(stem ${source} NAME_WE)
  set(target hevcal_${stem})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE hevcal_server benchmark::benchmark)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE HEVCAL_SHARED_DIR="${HEVCAL_SHARED_DIR}"
                             HEVCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${target}_smoke COMMAND ${target} --benchmark_min_time=0.001)
  set_tests_properties(${target}_smoke PROPERTIES TIMEOUT 300)
endforeach()
