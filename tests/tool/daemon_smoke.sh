#!/usr/bin/env bash
# The main job, end to end: warpvisd generates the demo dataset, prints the address, serves the
# client page, /healthz, /metrics and /api/status (naming the renderer), answers /ws with 426
# to a plain HTTP request, and stops cleanly on SIGTERM. Then off loopback: a token is generated
# and printed, and the API refuses requests without it.
set -euo pipefail
warpvisd=$1
source "$(dirname "$0")/daemon_address.sh"
dir=$(mktemp -d)
log="$dir/out.log"
"$warpvisd" --demo "$dir/demo" --port 0 >"$log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
# The first start writes the demo (a few seconds under ASan).
url=$(daemon_address "$pid" "$log" 'http://127\.0\.0\.1:[0-9]*/' 300)
cat "$log"
[ "$(curl -fsS "${url}healthz")" = "ok" ]
grep -q '<title>warpvis</title>' <<<"$(curl -fsS "$url")"  # not a pipe: grep -q would cut curl short
status=$(curl -fsS "${url}api/status")
echo "$status"
grep -q '"datasets":1' <<<"$status"
grep -q '"glRenderer":"' <<<"$status"
grep -q '^warpvis_sessions 0$' <<<"$(curl -fsS "${url}metrics")"  # not a pipe: grep -q would cut curl short
[ "$(curl -s -o /dev/null -w '%{http_code}' "${url}nope")" = "404" ]
[ "$(curl -s -o /dev/null -w '%{http_code}' "${url}ws")" = "426" ]
kill -TERM "$pid"
wait "$pid"
echo "ok: warpvisd stopped with status $?"

# Off loopback: a token is generated, printed in the address, and required.
"$warpvisd" --demo "$dir/demo" --port 0 --bind 0.0.0.0 --warp-cache none >"$log" 2>&1 &
pid=$!
url=$(daemon_address "$pid" "$log" 'http://0\.0\.0\.0:[0-9]*/?token=[0-9a-f]*' 300)
port=$(sed -E 's#http://0\.0\.0\.0:([0-9]+)/.*#\1#' <<<"$url")
token=${url##*token=}
[ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/api/status")" = "401" ]
[ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/api/status?token=wrong")" = "401" ]
[ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/api/status?token=$token")" = "200" ]
[ "$(curl -s -o /dev/null -w '%{http_code}' -H "Authorization: Bearer $token" "http://127.0.0.1:$port/metrics")" = "200" ]
[ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/healthz")" = "200" ]
kill -TERM "$pid"
wait "$pid"
echo "ok: off loopback the token is required"
