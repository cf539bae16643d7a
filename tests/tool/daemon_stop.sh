#!/usr/bin/env bash
# Shutdown in bounded time (issue 18): SIGTERM while the render thread draws a frame that would
# take many minutes (a 2048x2048 frame at a tiny sample distance, allowed by a raised
# --max-frame-samples) and cannot be cut (--band-samples 0) exits by the watchdog of
# --stop-timeout, not when the frame is done; a second signal exits at once even with a long
# --stop-timeout; and drawn in bands (the default) the same frame lets the stop finish after
# its current band, with no watchdog at all. The frame is known to be drawing
# when the signal goes: /metrics says warpvis_frames_rendering 1. The watchdog's log line proves
# the early exit (without it the script would wait for the frame and meet CTest's timeout); the
# time it took is printed, not asserted.
set -euo pipefail
warpvisd=$1
client=$2
source "$(dirname "$0")/daemon_address.sh"
dir=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$dir"' EXIT
# The demo's box diagonal is 13.58: 54 000 samples a ray (the limit is 65 536), 2.3e11 a frame.
echo '{"sample_distance": 0.00025}' >"$dir/heavy.json"

# Starts warpvisd with extra flags, then a client asking for the heavy frame; returns when the
# frame is being drawn. Sets $pid (the daemon) and $url.
start_heavy_frame() {
  : >"$dir/out.log"
  "$warpvisd" --demo "$dir/demo" --port 0 --warp-cache none --max-frame-samples 1000000000000000 "$@" \
    >"$dir/out.log" 2>&1 &
  pid=$!
  pids+=("$pid")
  url=$(daemon_address "$pid" "$dir/out.log" 'http://127\.0\.0\.1:[0-9]*/' 600)
  local ws=${url/http:/ws:}
  "$client" frames --url "${ws%/}" --dataset demo --steps 0:0 --size 2048x2048 --scene "$dir/heavy.json" \
    -o "$dir/f%05d.png" --force >"$dir/client.log" 2>&1 &
  local client_pid=$!
  pids+=("$client_pid")
  for _ in $(seq 1 1200); do  # opening the demo builds its warp first (a minute under ASan)
    kill -0 "$client_pid" 2>/dev/null || break  # the client gave up (an error): no frame is coming
    metrics=$(curl -fsS "${url}metrics")
    grep -q '^warpvis_frames_rendering 1$' <<<"$metrics" && return 0
    sleep 0.1
  done
  cat "$dir/out.log" "$dir/client.log"
  echo "the heavy frame never started"
  exit 1
}

# 1. One SIGTERM, --stop-timeout 2: out within 2 s and the margin of the 2 s session close.
start_heavy_frame --drain-seconds 0 --stop-timeout 2 --band-samples 0
t0=$(date +%s%N)
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
elapsed=$(( ($(date +%s%N) - t0) / 1000000 ))
cat "$dir/out.log"
echo "stopped in $elapsed ms with status $status"
[ "$status" = 0 ]
grep -q 'stop did not finish within --drain-seconds 0 + --stop-timeout 2 s' "$dir/out.log"

# 2. A second signal exits at once, whatever --stop-timeout says.
start_heavy_frame --drain-seconds 0 --stop-timeout 3600 --band-samples 0
t0=$(date +%s%N)
kill -TERM "$pid"
sleep 1
kill -INT "$pid" 2>/dev/null || true
status=0
wait "$pid" || status=$?
elapsed=$(( ($(date +%s%N) - t0) / 1000000 ))
echo "stopped in $elapsed ms with status $status after a second signal"
grep -q 'second stop signal: exiting now' "$dir/out.log"

# 3. In bands (2 rows of 2048 a band here), one SIGTERM with a long --stop-timeout: the render
# thread stops after its band and the process exits by itself, neither watchdog nor second signal.
start_heavy_frame --drain-seconds 0 --stop-timeout 3600
t0=$(date +%s%N)
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
elapsed=$(( ($(date +%s%N) - t0) / 1000000 ))
echo "stopped in $elapsed ms with status $status while a frame was drawn in bands"
[ "$status" = 0 ]
if grep -q 'stop did not finish within' "$dir/out.log"; then
  cat "$dir/out.log"
  echo "the watchdog was needed although the frame was drawn in bands"
  exit 1
fi
echo "ok: shutdown is bounded while a frame renders"
