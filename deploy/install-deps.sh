#!/usr/bin/env bash
# Installs the Debian 12 packages hevcal needs that are missing; quiet and a no-op when all
# are present. Runs as root, or through sudo otherwise.
#
# THE PACKAGE LIST: add what a new capability needs to PACKAGES below (one place only).
set -euo pipefail

PACKAGES=(
  # build (clang: deploy/test.sh checks the lock annotations with -Wthread-safety)
  cmake ninja-build g++ clang pkg-config
  # libraries (Boost 1.81: Debian's default 1.74 lacks http::message_generator)
  libboost1.81-dev nlohmann-json3-dev libsqlite3-dev libssl-dev libnlopt-cxx-dev zlib1g-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev wrk curl ca-certificates
  octave libpugixml-dev  # export tests: GNU Octave runs the .m export, pugixml reads CDFX and SVG
  # tools
  sqlite3 jq  # jq: the README tour reads job results with it
  # sanitizers and fuzzing (deploy/test-sanitizers.sh, deploy/fuzz.sh): clang with its
  # runtime libraries (ASan, UBSan, libFuzzer)
  clang libclang-rt-14-dev
  # web page: npm installs its libraries from package-lock.json; the browser test drives chromium
  nodejs npm chromium
)

missing=()
for package in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  # A command of the package's name also counts (npm comes inside NodeSource's nodejs package).
  if [[ "$status" != "install ok installed" ]] && ! command -v "$package" >/dev/null 2>&1; then
    missing+=("$package")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-deps.sh: missing packages (${missing[*]}) and neither root nor sudo" >&2
  exit 1
fi

echo "install-deps.sh: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
