#!/usr/bin/env bash
# The README's five-minute tour (the first ```sh block under "## A five-minute tour"), run
# verbatim but for the address: a sandbox holds what the tour reads from the repository
# (build/hevcal, var/hevcal.db.admin-token, ../shared), the server is seeded as
# deploy/run.sh seeds it and listens on a free loopback port instead of 8080. Checks: the
# jobs are waited for (no null, no 404), the numbers and headers the comments promise, the
# downloads land in the tour's temporary folder, and no file appears in the repository.
#
#   tour_test.sh README.md build/hevcal ../shared
set -euo pipefail
readme=$1 binary=$2 shared=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/hevcal-tour-XXXXXX")
server_pid=
cleanup() {
  if [[ -n $server_pid ]]; then kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; echo "--- tour output:" >&2; cat "$work/out.txt" >&2 || true; echo "--- server log:" >&2; tail -n 40 "$work/server.log" >&2 || true; exit 1; }

repo=$work/repo
mkdir -p "$repo/build" "$repo/var" "$work/tmp"
ln -s "$(realpath "$binary")" "$repo/build/hevcal"
ln -s "$(realpath "$shared")" "$work/shared"
db=$repo/var/hevcal.db
"$binary" migrate --db "$db" >/dev/null
"$binary" seed --db "$db" >/dev/null
"$binary" import "$shared/data" --db "$db" >/dev/null 2>&1 || true   # as deploy/run.sh
"$binary" token create --db "$db" --role admin --name tour >"$db.admin-token"

: >"$work/stdout.txt"
"$binary" serve --db "$db" --listen 127.0.0.1:0 --web "$(dirname "$readme")/web" >"$work/stdout.txt" 2>"$work/server.log" &
server_pid=$!
port=
for _ in $(seq 200); do
  port=$(sed -n 's/^hevcal listening on http:\/\/[^:]*:\([0-9]*\).*/\1/p' "$work/stdout.txt")
  [[ -n $port ]] && break
  sleep 0.1
done
[[ -n $port ]] || fail "the server printed no listening line"

# The block, as a user pastes it; only the address differs.
awk '/^## A five-minute tour/{t=1} t&&/^```sh$/{b=1; next} b&&/^```$/{exit} b' "$readme" >"$work/tour.sh"
[[ $(wc -l <"$work/tour.sh") -gt 20 ]] || fail "no tour block found in $readme"
grep -q 'localhost:8080' "$work/tour.sh" || fail "the tour no longer talks to localhost:8080"
sed -i "s/localhost:8080/127.0.0.1:$port/g" "$work/tour.sh"
# What the tour's own `ls $O` prints, and where O is: the tour's temporary folder.
echo 'echo "tour-folder: $O"' >>"$work/tour.sh"

before=$(cd "$repo" && find . -path ./var -prune -o -print | sort)
(cd "$repo" && TMPDIR=$work/tmp bash "$work/tour.sh") >"$work/out.txt" 2>&1 || fail "the tour exited with $?"
after=$(cd "$repo" && find . -path ./var -prune -o -print | sort)
[[ $before == "$after" ]] || fail "the tour left files in the repository: $(comm -13 <(echo "$before") <(echo "$after") | tr '\n' ' ')"

out=$(cat "$work/out.txt")
[[ $(grep -c '^succeeded$' <<<"$out") -eq 3 ]] || fail "three jobs waited for until succeeded"
grep -q '^{"status":"succeeded","progress":1,"result":{"calibration":{"created":true,"name":"p3-demo","sha256":"[0-9a-f]*","state":"draft","version":1}}}$' <<<"$out" \
  || fail "the generate job's result as the comment shows it"
grep -q '^null$\|no run' <<<"$out" && fail "a null or a missing run in the output"
fuel=$(grep -o '"fuel_g":[0-9.]*' <<<"$out" | cut -d: -f2)
[[ -n $fuel ]] && awk -v f="$fuel" 'BEGIN{exit !(f > 3500 && f < 3620)}' || fail "fuel about 3525 g (got '$fuel')"
grep -q '^time_s,' <<<"$out" || fail "the CSV header of the time series"
# The validation before the release: six cases, and the gate as the comments describe it.
validation=$(grep '^{"passed":' <<<"$out") || fail "the validation's checklist"
[[ $(grep -o '"eec2@30: [a-z]*","eec2@35: [a-z]*","eec2@40: [a-z]*","udds@35: [a-z]*","hwfet@35: [a-z]*","us06@35: [a-z]*"' <<<"$validation") ]] \
  || fail "six checklist cases (got $validation)"
if grep -q '^{"passed":false' <<<"$validation"; then
  grep -q '^{"status":409,"errors":\["/validation","/validation/cases/' <<<"$out" || fail "the gate refuses a failed validation"
else
  grep -q '^{"status":409' <<<"$out" && fail "the gate refused a passed validation"
fi
grep '"release_override_reason":"eec2 is charge sustaining' <<<"$out" | grep -q '"release_validation_job_id":3,.*"state":"released"' \
  || fail "the release with its override reason and validation"
grep -qi 'content-disposition: attachment; filename="p3-demo_v1.dcm"' <<<"$out" || fail "the DCM file name"
grep -q '^304$' <<<"$out" || fail "the 304 of the repeated download"
folder=$(sed -n 's/^tour-folder: //p' <<<"$out")
[[ $folder == "$work/tmp/"* ]] || fail "the tour's folder is a temporary one ($folder)"
[[ $(ls "$folder" | tr '\n' ' ') == "gears.svg headers.txt keys.json lines.svg manifest.json manifest.sig p3-demo.dcm " ]] || fail "the tour's downloads ($(ls "$folder"))"
grep -q '<svg' "$folder/lines.svg" && grep -q 'KONSERVIERUNG_FORMAT' "$folder/p3-demo.dcm" || fail "an SVG and a DCM"
grep -q '^OK: p3-demo version 1 .*1 file(s) match the manifest' <<<"$out" || fail "hevcal verify accepts the vehicle's download"
echo "readme tour: ok (port $port, fuel $fuel g, files in $folder)"
