#!/usr/bin/env bash
# Installs what is missing, builds with -Werror (and the server again with clang's
# thread-safety analysis) and runs every test (unit, API, browser).
# Exits non-zero when anything fails. The binary lands in build/hevcal, as for run.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
deploy/build.sh -DHEVCAL_WERROR=ON -DHEVCAL_BUILD_TESTS=ON
# The lock annotations, checked: the server built with clang's -Wthread-safety as errors
# (HEVCAL_THREAD_SAFETY) in build-clang/, the tree the sanitizer build also uses.
cmake -S . -B build-clang -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DHEVCAL_WERROR=ON -DHEVCAL_THREAD_SAFETY=ON -DHEVCAL_BUILD_TESTS=OFF -DHEVCAL_BUILD_BENCH=OFF >/dev/null
cmake --build build-clang -j "$(nproc)" --target hevcal
cd build
export HEVCAL_REQUIRE_TOOLS=1  # tests needing cc, octave or the binary fail instead of skipping
ctest --output-on-failure -j "$(nproc)" --timeout 900
