#!/usr/bin/env bash
# The sanitizer run: builds with clang, AddressSanitizer and UndefinedBehaviorSanitizer
# (every UB report fatal) into build-sanitize/ and runs the unit, codec, CLI, simulation and
# API suites and the fuzz corpora under them. The build is the one deploy/fuzz.sh uses
# (-DHEVCAL_FUZZ=ON: also libFuzzer's coverage instrumentation), so the two share one
# compile. The API tests start the instrumented server; the
# fixture fails a test whose server log holds a sanitizer report. Not part of
# deploy/test.sh: a second full build does not fit CI's 45 minutes on 2 cores (README
# "Developing"). Exits non-zero when anything fails; prints the wall time.
#   deploy/test-sanitizers.sh [extra ctest arguments, e.g. -R Limits]
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
deploy/install-deps.sh
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DHEVCAL_SANITIZE=ON -DHEVCAL_FUZZ=ON -DHEVCAL_WERROR=ON -DHEVCAL_BUILD_TESTS=ON -DHEVCAL_BUILD_BENCH=OFF \
  ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} >/dev/null
suites=(hevcal_core_tests hevcal_codec_tests hevcal_server_tests hevcal_cli_tests hevcal_sim_tests hevcal_api_tests)
replays=$(cd tests/fuzz && ls *_fuzz.cc | sed 's/\.cc$/_replay/; s/^/hevcal_/')
nice cmake --build build-sanitize -j "$(nproc)" --target hevcal "${suites[@]}" $replays
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export HEVCAL_REQUIRE_TOOLS=1
labels=$(IFS='|'; echo "${suites[*]}|fuzz")
status=0
(cd build-sanitize && ctest --output-on-failure -j "$(nproc)" --timeout 1800 -L "^($labels)\$" "$@") || status=$?
echo "test-sanitizers.sh: $(( $(date +%s) - start )) s, ctest status $status"
exit $status
