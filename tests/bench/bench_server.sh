# Sourced by the wrk benchmarks (http_wrk.sh, download_wrk.sh): a temporary folder `work`
# removed on exit, and bench_serve, which starts `hevcal serve` ($bin) on a free loopback
# port with the database $work/bench.db, waits until it listens, sets `port`, and stops
# it on exit. Needs `bin` set by the caller.
work=$(mktemp -d)
server_pid=
bench_cleanup() {
  if [[ -n $server_pid ]]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap bench_cleanup EXIT

# bench_serve [SERVE_ARGS...]: extra `hevcal serve` flags (e.g. --job-workers 2).
bench_serve() {
  mkdir -p "$work/web"
  "$bin" serve --db "$work/bench.db" --listen 127.0.0.1:0 --web "$work/web" --log-level warning \
    "$@" >"$work/stdout" 2>"$work/stderr" &
  server_pid=$!
  for _ in $(seq 100); do
    grep -q "listening on" "$work/stdout" 2>/dev/null && break
    sleep 0.05
  done
  port=$(sed -n 's/.*listening on http:\/\/127.0.0.1:\([0-9]*\).*/\1/p' "$work/stdout")
  [[ -n $port ]] || { echo "server did not start:"; cat "$work/stderr"; exit 1; }
}
