#!/usr/bin/env bash
# Time to the first frame of each real dataset, as a new user gets it: warpvisd serves
# $WARPVIS_DATA (default ../shared/data beside the repository; without it this script says so and
# exits 0) with an empty warp cache; warpvis-client opens each dataset with the daemon's default
# scene (the first field that is not constant, its display range and opacity, every zone) and
# saves its first frame at 640x480 — cold (read, seam probe, warps built) and again (the daemon
# still has the dataset open: the session's new scene and frame only). Prints a markdown table; --save also writes bench/results/first-frame-llvmpipe.md.
#
#   bench/first-frame.sh [--save]      knobs: BUILD [build/dev]  DATASETS [the list below]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build/dev}"
DATA="${WARPVIS_DATA:-$ROOT/../shared/data}"
DATASETS="${DATASETS:-blunt-fin/bluntfin lox-post/post delta-wing/plot3d/delta combustor/comb constricting-channel-cgns/sqnz_s.hdf multielement-airfoil-cgns/multi_hdf5 butterfly-5blocks-cgns/5blocks}"
if [ ! -d "$DATA" ]; then
  echo "first-frame.sh: $DATA is absent (set WARPVIS_DATA): nothing to measure"
  exit 0
fi
dir=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
"$BUILD/server/daemon/warpvisd" --data-root "$DATA" --warp-cache "$dir/warps" --port 0 --log-level warn >"$dir/log" 2>&1 &
pid=$!
url=""
for _ in $(seq 1 300); do
  url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$dir/log" | head -1 || true)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { cat "$dir/log"; echo "first-frame.sh: warpvisd printed no address"; exit 1; }
ws="ws://${url#http://}"
ws="${ws%/}/ws"
client="$BUILD/client/cli/warpvis-client"
table="| dataset | first frame, cold (read, warps built) s | again (the daemon has it open) s |
|---|---|---|"
for name in $DATASETS; do
  times=()
  for run in cold warm; do
    t0=$(date +%s.%N)
    if "$client" frames --url "$ws" --dataset "$name" --steps 0 --size 640x480 --no-progress --force \
      -o "$dir/${name//\//-}-$run-%05d.png" >/dev/null 2>"$dir/err"; then
      times+=("$(echo "$(date +%s.%N) - $t0" | bc -l | xargs printf '%.2f')")
    else
      times+=("failed: $(tail -1 "$dir/err")")
    fi
  done
  table+=$'\n'"| $name | ${times[0]} | ${times[1]} |"
done
echo "$table"
if [ "${1:-}" = "--save" ]; then
  {
    echo "# Time to the first frame of the real datasets"
    echo
    echo "\`bench/first-frame.sh --save\`, $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs),"
    echo "EGL: $("$BUILD/server/warpvis" info 2>/dev/null | grep -m1 -o 'llvmpipe[^|]*' || echo unknown). Each time is one"
    echo "\`warpvis-client frames --steps 0 --size 640x480\` run: connect, open (read, seam probe, warps of the"
    echo "daemon's default 128^3 budget), the default scene (field, range, opacity: docs/render.md \"The"
    echo "first picture\"), one PNG frame."
    echo
    echo "$table"
  } >"$ROOT/bench/results/first-frame-llvmpipe.md"
  echo "wrote bench/results/first-frame-llvmpipe.md"
fi
