#!/usr/bin/env bash
# The fair share (issue 18): how long a small frame (64x48) waits while another session's
# heaviest allowed frame renders (1024x1024 at 32 000 samples a ray: the default
# --max-frame-samples of 2^35), with costly frames drawn in bands (the default --band-samples
# 2^27) and without (--band-samples 0: the whole frame holds the render thread). The demo shell
# (192x192x64), warps built before the clock starts. Prints a markdown table of the small
# frame's wall time from its request to its file, over 3 runs each (median).
#
#   bench/fair-share.sh        knobs: BUILD [build/dev]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build/dev}"
source "$ROOT/tests/tool/daemon_address.sh"
dir=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$dir"' EXIT
client="$BUILD/client/cli/warpvis-client"
# The demo's box diagonal is 13.58: 32 000 samples a ray, 3.4e10 samples a frame.
echo '{"sample_distance": 0.000424}' >"$dir/heavy.json"

# One run: prints the small frame's seconds.
run() {
  "$BUILD/server/daemon/warpvisd" --demo "$dir/demo" --port 0 --warp-cache "$dir/warps" --log-level warn "$@" \
    >"$dir/out.log" 2>&1 &
  local pid=$!
  pids+=("$pid")
  local url ws
  url=$(daemon_address "$pid" "$dir/out.log" 'http://127\.0\.0\.1:[0-9]*/' 600)
  ws=${url/http:/ws:}
  ws=${ws%/}
  # The warp built and cached (and the shaders compiled) before anything is timed.
  "$client" frames --url "$ws" --dataset demo --steps 0:0 --size 64x48 -o "$dir/warm%05d.png" --force --no-progress \
    >/dev/null 2>&1
  "$client" frames --url "$ws" --dataset demo --steps 0:0 --size 1024x1024 --scene "$dir/heavy.json" \
    -o "$dir/heavy%05d.png" --force --no-progress >/dev/null 2>&1 &
  pids+=("$!")
  for _ in $(seq 1 600); do
    grep -q '^warpvis_frames_rendering 1$' <<<"$(curl -fsS "${url}metrics")" && break
    sleep 0.05
  done
  local t0 t1
  t0=$(date +%s%N)
  "$client" frames --url "$ws" --dataset demo --steps 0:0 --size 64x48 -o "$dir/small%05d.png" --force --no-progress \
    >/dev/null 2>&1
  t1=$(date +%s%N)
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", (b - a) / 1e9 }'
}

median() { printf '%s\n' "$@" | sort -n | sed -n "$(( ($# + 1) / 2 ))p"; }

echo "| costly frames | small frame's wait, s (median of 3) | runs, s |"
echo "|---|---|---|"
for mode in "in bands (--band-samples 2^27)" "whole (--band-samples 0)"; do
  flags=()
  [[ $mode == whole* ]] && flags=(--band-samples 0)
  times=()
  for _ in 1 2 3; do times+=("$(run "${flags[@]}")"); done
  echo "| $mode | $(median "${times[@]}") | ${times[*]} |"
done
