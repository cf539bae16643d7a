#!/usr/bin/env bash
# The main job, end to end: warpvisd generates the demo dataset, prints the address, serves the
# client page, /healthz and /api/status (naming the renderer and the dataset), and stops cleanly
# on SIGTERM.
set -euo pipefail
warpvisd=$1
dir=$(mktemp -d)
log="$dir/out.log"
"$warpvisd" --demo "$dir/demo" --port 0 >"$log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
url=""
for _ in $(seq 1 300); do  # the first start writes the demo (a few seconds under ASan)
  url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$log" || true)
  [ -n "$url" ] && break
  kill -0 "$pid" 2>/dev/null || { cat "$log"; echo "warpvisd exited early"; exit 1; }
  sleep 0.1
done
[ -n "$url" ] || { cat "$log"; echo "warpvisd printed no address"; exit 1; }
cat "$log"
[ "$(curl -fsS "${url}healthz")" = "ok" ]
curl -fsS "$url" | grep -q '<title>warpvis</title>'
status=$(curl -fsS "${url}api/status")
echo "$status"
grep -q '"name":"demo-shell"' <<<"$status"
grep -q '"dims":\[96,64,48\]' <<<"$status"
grep -q '"glRenderer":"' <<<"$status"
[ "$(curl -s -o /dev/null -w '%{http_code}' "${url}nope")" = "404" ]
kill -TERM "$pid"
wait "$pid"
echo "ok: warpvisd stopped with status $?"
