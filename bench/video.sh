#!/usr/bin/env bash
# Video against JPEG at 1280x720 (issue 20): renders, through warpvisd and warpvis-client as PNG
# (lossless), a 10 s orbit of a real dataset (Blunt Fin of $WARPVIS_DATA, default
# ../shared/data; the generated shell when absent) — 300 frames at 30 frames/s, 120 degrees —
# and a 100-step playback of the generated time-varying shell; then warpvis_bench_video encodes
# each sequence as JPEG q50/q80, H.264 and VP9 (constant quality and two bitrates) and prints
# bytes per second, PSNR against the PNG frames and encode ms per frame.
#
#   bench/video.sh [--save]      knobs: BUILD [build/dev]  SIZE [1280x720]  FRAMES [300]  STEPS [100]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build/dev}"
DATA="${WARPVIS_DATA:-$ROOT/../shared/data}"
SIZE="${SIZE:-1280x720}"
FRAMES="${FRAMES:-300}"
STEPS="${STEPS:-100}"
save=0
[ "${1:-}" = "--save" ] && save=1
dir=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$dir"' EXIT
client="$BUILD/client/cli/warpvis-client"

ws=""
start_daemon() {  # ROOT NAME: serves ROOT, sets $ws
  local log="$dir/$2.log"
  "$BUILD/server/daemon/warpvisd" --data-root "$1" --warp-cache "$dir/warps" --port 0 --log-level warn >"$log" 2>&1 &
  pids+=($!)
  local url=""
  for _ in $(seq 1 300); do
    url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$log" | head -1 || true)
    [ -n "$url" ] && break
    sleep 0.1
  done
  [ -n "$url" ] || { cat "$log"; echo "video.sh: warpvisd printed no address" >&2; exit 1; }
  ws="ws://${url#http://}"
  ws="${ws%/}/ws"
}

"$BUILD/server/warpvis" make-grid shell --dims 64x48x40 --steps "$STEPS" -o "$dir/data/shell" >/dev/null
start_daemon "$dir/data" shell
shell_ws=$ws
if [ -f "$DATA/blunt-fin/bluntfinxyz.bin" ]; then
  start_daemon "$DATA" real
  orbit_ws=$ws orbit_name="blunt-fin/bluntfin" orbit_label="Blunt Fin orbit"
else
  echo "video.sh: $DATA is absent (set WARPVIS_DATA): the orbit is of the generated shell" >&2
  orbit_ws=$shell_ws orbit_name="shell/$(basename "$(ls "$dir"/data/shell/*.json)" .json)" orbit_label="shell orbit"
fi
shell_name="shell/$(basename "$(ls "$dir"/data/shell/*.json)" .json)"

t0=$(date +%s.%N)
"$client" frames --url "$orbit_ws" --dataset "$orbit_name" --steps 0 --frames "$FRAMES" --orbit 120 \
  --size "$SIZE" --format png --no-progress -o "$dir/orbit/%05d.png" 2>/dev/null
"$client" frames --url "$shell_ws" --dataset "$shell_name" --steps "0:$((STEPS - 1))" --azimuth 30 \
  --size "$SIZE" --format png --no-progress -o "$dir/playback/%05d.png" 2>/dev/null
echo "video.sh: rendered $FRAMES + $STEPS frames in $(echo "$(date +%s.%N) - $t0" | bc) s" >&2

out=$("$BUILD/bench/warpvis_bench_video" "$dir/orbit" --fps 30 --label "$orbit_label, 10 s at 30 frames/s"
      "$BUILD/bench/warpvis_bench_video" "$dir/playback" --fps 30 --label "shell playback, $STEPS steps")
echo "$out"
if [ "$save" -eq 1 ]; then
  {
    echo "# Video against JPEG (bench/video.sh), $(date -u +%F)"
    echo
    echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); frames rendered by llvmpipe."
    echo "$out"
  } >"$ROOT/bench/results/video-llvmpipe.md"
fi
