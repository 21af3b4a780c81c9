#!/usr/bin/env bash
# Released-calibration download benchmark (not a timed test), in the style of http_wrk.sh:
# starts `hevcal serve` on 127.0.0.1 with a temporary database holding the demo vehicle and
# the shared cycles, generates and releases a calibration through the API, starts a long
# sweep job that keeps one job worker busy, then runs wrk on loopback as the vehicle:
#   1. GET .../released/export?format=dcm with If-None-Match (the 304 path)
#   2. the same without it (the full body)
#   3. and 4. the same two with Accept-Encoding: gzip (the gzip ETag; the gzip body, checked
#      once to decompress to exactly the identity bytes)
# and reports the job submit-to-start latency (wait_ms) of jobs submitted to an idle worker.
# Target on 2 cores: >= 10 000 requests/s with p99 < 10 ms at 64 connections; submit-to-start
# under 50 ms.
#
#   tests/bench/download_wrk.sh [DURATION_S=10] [CONNECTIONS=64]
# Environment: HEVCAL_BIN (default build/hevcal), WRK_THREADS (default 2), FORMAT (default
# dcm), SOC_DEPENDENT (true: a 3-D schedule with 7 SOC layers, about 6x the bytes; default
# false), HEVCAL_SERVE_ARGS (extra serve flags; default "--job-workers 2").
set -euo pipefail
cd "$(dirname "$0")/../.."
duration=${1:-10}
connections=${2:-64}
bin=${HEVCAL_BIN:-build/hevcal}
shared=${HEVCAL_SHARED_DIR:-../shared}
format=${FORMAT:-dcm}
soc_dependent=${SOC_DEPENDENT:-false}
command -v wrk >/dev/null || { echo "download_wrk.sh: wrk is missing (deploy/install-deps.sh installs it)" >&2; exit 1; }
command -v curl >/dev/null || { echo "download_wrk.sh: curl is missing" >&2; exit 1; }
[[ -x $bin ]] || { echo "download_wrk.sh: $bin not built (deploy/build.sh)" >&2; exit 1; }

# shellcheck source=tests/bench/bench_server.sh
source tests/bench/bench_server.sh

engineer=$("$bin" token create --db "$work/bench.db" --role engineer --name bench-engineer)
releaser=$("$bin" token create --db "$work/bench.db" --role releaser --name bench-releaser)
vehicle=$("$bin" token create --db "$work/bench.db" --role vehicle --name bench-vehicle)
# shellcheck disable=SC2086
bench_serve ${HEVCAL_SERVE_ARGS:---job-workers 2}
api="http://127.0.0.1:$port/api/v1"
as() { local token=$1; shift; curl -fsS -H "Authorization: Bearer $token" "$@"; }
json_field() { python3 -c "import json,sys; d=json.load(sys.stdin); print(eval('d' + sys.argv[1]))" "$1"; }
wait_job() {
  local id=$1 status
  for _ in $(seq 600); do
    status=$(as "$engineer" "$api/jobs/$id" | json_field "['status']")
    [[ $status == succeeded || $status == failed || $status == cancelled ]] && { echo "$status"; return; }
    sleep 0.05
  done
  echo timeout
}

as "$engineer" -H 'Content-Type: application/json' --data-binary "@$shared/data/json/vehicles/p3-camaro-demo.json" \
  "$api/vehicles/p3-camaro-demo" >/dev/null
for cycle in udds hwfet us06; do
  as "$engineer" -H 'Content-Type: text/csv' --data-binary "@$shared/data/cycles/$cycle.csv" "$api/cycles/$cycle" >/dev/null
done
job=$(as "$engineer" -d '{"type":"generate","vehicle":"p3-camaro-demo","calibration":"bench","soc_dependent":'"$soc_dependent"'}' \
  "$api/jobs" | json_field "['id']")
[[ $(wait_job "$job") == succeeded ]] || { echo "generate job $job did not succeed"; exit 1; }
as "$releaser" -d '{"note":"benchmark","override_reason":"benchmark"}' "$api/calibrations/bench/versions/1/release" >/dev/null

# Submit-to-start latency with an idle worker: wait_ms of a few small jobs, one at a time.
latencies=()
for _ in 1 2 3 4 5; do
  id=$(as "$engineer" -d '{"type":"simulate","calibration":"bench","cycle":"udds","timeseries":false}' "$api/jobs" |
    json_field "['id']")
  wait_job "$id" >/dev/null
  latencies+=("$(as "$engineer" "$api/jobs/$id" | json_field "['wait_ms']")")
done
echo "job submit-to-start latency (ms, idle worker): ${latencies[*]}"

# A long sweep keeps one worker busy during each wrk run: a fresh one per run (the previous one
# cancelled), 5000 SOCs x 4 cycles (the most columns a sweep takes), far longer than one run;
# after each run the script says whether it was still running.
socs=$(python3 -c "print([round(30 + 40 * i / 5000, 4) for i in range(5000)])")
sweep=
start_sweep() {
  if [[ -n $sweep ]]; then
    as "$engineer" -X DELETE "$api/jobs/$sweep" >/dev/null || true
    wait_job "$sweep" >/dev/null  # cancelled: only the new sweep keeps a worker busy
  fi
  sweep=$(as "$engineer" -d "{\"type\":\"sweep\",\"calibrations\":[{\"name\":\"bench\",\"version\":1}],\"cycles\":[\"eec2\",\"udds\",\"hwfet\",\"us06\"],\"initial_soc_pct\":$socs}" \
    "$api/jobs" | json_field "['id']")
  sleep 0.5
}
sweep_status() {
  local job
  job=$(as "$engineer" "$api/jobs/$sweep")
  echo "sweep job $sweep after the run: $(json_field "['status']" <<<"$job"), progress $(json_field "['progress']" <<<"$job")"
}
# run_wrk TITLE [wrk header arguments...]
run_wrk() {
  local title=$1
  shift
  start_sweep
  echo
  echo "== $title: wrk $connections connections, ${duration}s, GET $url"
  wrk -t "${WRK_THREADS:-2}" -c "$connections" -d "${duration}s" --latency -H "Authorization: Bearer $vehicle" "$@" "$url"
  sweep_status
}

url="$api/calibrations/bench/released/export?format=$format"
etag=$(curl -fsS -D - -o "$work/body" -H "Authorization: Bearer $vehicle" "$url" | tr -d '\r' |
  sed -n 's/^[Ee][Tt][Aa][Gg]: //p')
echo "download: $(wc -c <"$work/body") bytes, ETag $etag"
curl -fsS -D "$work/gzip_headers" -o "$work/body.gz" -H "Authorization: Bearer $vehicle" -H 'Accept-Encoding: gzip' "$url"
gzip_etag=
if tr -d '\r' <"$work/gzip_headers" | grep -qi '^content-encoding: gzip$'; then
  gzip_etag=$(tr -d '\r' <"$work/gzip_headers" | sed -n 's/^[Ee][Tt][Aa][Gg]: //p')
  gzip -dc "$work/body.gz" | cmp -s - "$work/body" || { echo "the gzip download does not decompress to the identity bytes"; exit 1; }
  echo "gzip download: $(wc -c <"$work/body.gz") bytes, ETag $gzip_etag"
else
  echo "gzip download: the server answered without Content-Encoding: gzip (no gzip runs)"
fi

run_wrk "304 path (If-None-Match)" -H "If-None-Match: $etag"
run_wrk "full body"
if [[ -n $gzip_etag ]]; then
  run_wrk "304 path, gzip (Accept-Encoding: gzip, If-None-Match: the gzip ETag)" -H 'Accept-Encoding: gzip' \
    -H "If-None-Match: $gzip_etag"
  run_wrk "full body, gzip (Accept-Encoding: gzip)" -H 'Accept-Encoding: gzip'
fi
as "$engineer" -X DELETE "$api/jobs/$sweep" >/dev/null || true
