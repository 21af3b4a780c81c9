#!/usr/bin/env bash
# HTTP benchmark (not a timed test): starts `hevcal serve` on 127.0.0.1 with a temporary
# database holding the shared engine map, then runs wrk on loopback against
#   GET /api/v1/maps/engine/saturn-1p9l/versions/1
# Target on 2 cores: >= 10 000 requests/s with p99 < 10 ms at 64 connections.
#
#   tests/bench/http_wrk.sh [DURATION_S=10] [CONNECTIONS=64]
# Environment: HEVCAL_BIN (default build/hevcal), WRK_THREADS (default 2),
# HEVCAL_SERVE_ARGS (extra serve flags, e.g. "--workers 1").
set -euo pipefail
cd "$(dirname "$0")/../.."
duration=${1:-10}
connections=${2:-64}
bin=${HEVCAL_BIN:-build/hevcal}
shared=${HEVCAL_SHARED_DIR:-../shared}
command -v wrk >/dev/null || { echo "http_wrk.sh: wrk is missing (deploy/install-deps.sh installs it)" >&2; exit 1; }
[[ -x $bin ]] || { echo "http_wrk.sh: $bin not built (deploy/build.sh)" >&2; exit 1; }

# shellcheck source=tests/bench/bench_server.sh
source tests/bench/bench_server.sh

mkdir -p "$work/data/json/maps"
cp "$shared/data/json/maps/engine-saturn-1p9l.json" "$work/data/json/maps/"
"$bin" import "$work/data" --db "$work/bench.db" >/dev/null
token=$("$bin" token create --db "$work/bench.db" --role viewer --name bench)

# shellcheck disable=SC2086
bench_serve ${HEVCAL_SERVE_ARGS:-}
url="http://127.0.0.1:$port/api/v1/maps/engine/saturn-1p9l/versions/1"
curl -fsS -o /dev/null -H "Authorization: Bearer $token" "$url"

echo "wrk: $connections connections, ${duration}s, GET $url"
wrk -t "${WRK_THREADS:-2}" -c "$connections" -d "${duration}s" --latency \
  -H "Authorization: Bearer $token" "$url"
