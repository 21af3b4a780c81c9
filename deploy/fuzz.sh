#!/usr/bin/env bash
# Fuzzing: builds the libFuzzer targets of tests/fuzz (clang; the whole build instrumented
# with ASan + UBSan; the build deploy/test-sanitizers.sh uses) into build-sanitize/ and runs each for HEVCAL_FUZZ_SECONDS (default 600),
# HEVCAL_FUZZ_PARALLEL at a time (default 2), niced. A target's new inputs go to
# build-sanitize/corpus/<name> (seeded from tests/fuzz/corpus/<name>, which it never writes);
# a finding (crash, sanitizer report, timeout, out of memory) goes to
# build-sanitize/findings/<name>/. Copy a finding's input into tests/fuzz/corpus/<name>/ as a
# regression-*.* file with its fix. Prints executions and findings per target.
#   deploy/fuzz.sh [name...]        (names: json map_json ... ; default all)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${HEVCAL_FUZZ_SECONDS:-600}
parallel=${HEVCAL_FUZZ_PARALLEL:-2}
if [[ $# -gt 0 ]]; then
  names=("$@")
else
  mapfile -t names < <(cd tests/fuzz && ls *_fuzz.cc | sed 's/_fuzz\.cc$//')
fi
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DHEVCAL_SANITIZE=ON -DHEVCAL_FUZZ=ON -DHEVCAL_WERROR=ON -DHEVCAL_BUILD_TESTS=ON -DHEVCAL_BUILD_BENCH=OFF \
  ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} >/dev/null
# shellcheck disable=SC2046
nice cmake --build build-sanitize -j "$(nproc)" --target $(printf 'hevcal_%s_fuzz ' "${names[@]}")

run() {  # run NAME
  local name=$1 out=build-sanitize/fuzz-logs
  mkdir -p "$out" "build-sanitize/corpus/$name" "build-sanitize/findings/$name"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    nice -n 15 "build-sanitize/tests/fuzz/hevcal_${name}_fuzz" -max_total_time="$seconds" -print_final_stats=1 \
    -timeout=10 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="build-sanitize/findings/$name/" \
    "build-sanitize/corpus/$name" "tests/fuzz/corpus/$name" >"$out/$name.log" 2>&1 || true
}
running=0
for name in "${names[@]}"; do
  run "$name" &
  running=$((running + 1))
  if [[ $running -ge $parallel ]]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

printf '%-14s %12s %8s %9s  %s\n' target executions exec/s findings log
for name in "${names[@]}"; do
  log=build-sanitize/fuzz-logs/$name.log
  execs=$(grep -oP 'stat::number_of_executed_units:\s+\K[0-9]+' "$log" | tail -1 || true)
  rate=$(grep -oP 'stat::average_exec_per_sec:\s+\K[0-9]+' "$log" | tail -1 || true)
  findings=$(find "build-sanitize/findings/$name" -type f | wc -l)
  printf '%-14s %12s %8s %9s  %s\n' "$name" "${execs:-?}" "${rate:-?}" "$findings" "$log"
done
