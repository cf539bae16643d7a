#!/usr/bin/env bash
# Cost of what a scene adds to the volume, per frame: `warpvis render` still frames (the second
# frame: nothing compiled or uploaded) of each dataset as the volume alone, with the grid plane
# k = 0 coloured by the scalar and the zones' outline, with every zone's boundary (opaque: the
# rays end where they enter), and with gradient shading.
# Median of RUNS runs each, side by side in one run of this script. The generated demo shell
# always; the real datasets of $WARPVIS_DATA (default ../shared/data) when present.
#
#   bench/scene-cost.sh [--save]      knobs: BUILD [build/dev]  RUNS [3]  SIZE [640x480]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build/dev}"
DATA="${WARPVIS_DATA:-$ROOT/../shared/data}"
RUNS="${RUNS:-3}"
SIZE="${SIZE:-640x480}"
warpvis="$BUILD/server/warpvis"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$warpvis" make-grid shell --dims 64x48x40 --steps 1 -o "$dir/shell" >/dev/null
inputs=("demo shell 64x48x40|$(ls "$dir"/shell/*.json)")
if [ -d "$DATA" ]; then
  inputs+=("Blunt Fin|$DATA/blunt-fin/bluntfinxyz.bin --q $DATA/blunt-fin/bluntfinq.bin"
           "LOx post|$DATA/lox-post/postxyz.bin --q $DATA/lox-post/postq.bin"
           "multi-element airfoil (4 zones)|$DATA/multielement-airfoil-cgns/multi_hdf5.cgns.gz")
else
  echo "scene-cost.sh: $DATA is absent (set WARPVIS_DATA): the demo shell only" >&2
fi
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
frame() {  # "dataset [its flags]", extra flags...: the median still-frame seconds
  local data=$1; shift
  for _ in $(seq "$RUNS"); do
    # shellcheck disable=SC2086 # the dataset's own flags split on purpose
    "$warpvis" render $data --size "$SIZE" --warp-voxels 2097152 -o "$dir/f.png" "$@" 2>&1 |
      sed -n 's/.* frame \([0-9.]*\) s (draw.*/\1/p'
  done | median
}
table="| dataset | volume only s | + plane k=0 and outline s | ratio | + every boundary (opaque) s | ratio | + shading s | ratio |
|---|---|---|---|---|---|---|---|"
for entry in "${inputs[@]}"; do
  name=${entry%%|*}
  data=${entry#*|}
  [ -e "${data%% *}" ] || { echo "scene-cost.sh: ${data%% *} is absent, skipped" >&2; continue; }
  base=$(frame "$data")
  plane=$(frame "$data" --surface k=0 --outline)
  boundary=$(frame "$data" --surface boundary)
  shaded=$(frame "$data" --shading)
  ratio() { awk -v a="$1" -v b="$base" 'BEGIN {printf "%.2f", a / b}'; }
  table+=$'\n'"| $name | $base | $plane | $(ratio "$plane") | $boundary | $(ratio "$boundary") | $shaded | $(ratio "$shaded") |"
done
renderer=$("$warpvis" info 2>/dev/null | grep -m1 -o 'llvmpipe[^|]*\|NVIDIA[^|]*' || echo "?")
echo "$table"
if [ "${1:-}" = "--save" ]; then
  {
    echo "# Surfaces and shading: cost per still frame ($SIZE, median of $RUNS, warp budget 2097152 voxels)"
    echo
    echo "\`bench/scene-cost.sh --save\` on $renderer, $(nproc) cores, $(date -u +%Y-%m-%d)."
    echo
    echo "$table"
  } >"$ROOT/bench/results/scene-cost-llvmpipe.md"
fi
