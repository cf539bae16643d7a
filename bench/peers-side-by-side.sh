#!/usr/bin/env bash
# warpvis against the VTK 9.1 peers on the same grids and image size, in one run.
#
#   bench/peers-side-by-side.sh [--save]
#
#   1. checks for the peers' scripts (WARPVIS_PEERS, default ../shared/peers/vtk beside the
#      repository: not part of warpvis; without them this script says so and exits 0) and for
#      Debian's VTK for /usr/bin/python3 (scripts/install-deps.sh --peers installs it);
#   2. writes the peers' three synthetic grids (bluntfin 40x32x32, taper 64x64x32, kdphrd
#      192x192x64) with their scalar at t = 0..3 as .vts + .pvd (bench/peers/export_steps.py,
#      which calls the peers' gen_grids.py) into build/peers-data/;
#   3. runs warpvis_bench_render --pvd on the three .pvd files (640x480, 3 deg azimuth/frame);
#   4. runs the peers' bench_case.py as their run_all.sh does (xvfb-run, /usr/bin/time -v,
#      /usr/bin/python3) for pt, gpu128, gpu256 on all three grids and bunyk on bluntfin and
#      taper (kdphrd bunyk takes minutes per frame and per step), into build/peers-results/;
#   5. prints one markdown table (bench/peers/side_by_side.py) and writes it with the machine,
#      the date and the load to build/peers-results/side-by-side.md; --save also copies it to
#      bench/results/peers-side-by-side.md.
#
# Before each timed part it waits (polling every 30 s, at most LOAD_WAIT s) until the 1-minute
# load average is below MAX_LOAD, so that a build running beside it does not skew the numbers
# (the 1-minute average also lags behind the previous case, so short waits between cases are
# normal); the loads it ran at are recorded. About 8-10 minutes on a 2-core machine (kdphrd pt alone is
# ~17 s per frame).
#
# Knobs (environment, defaults in brackets): WARPVIS_PEERS [../shared/peers/vtk]
#   BUILD [build/dev]  DATA [build/peers-data]  OUT [build/peers-results]
#   FRAMES [5]  WARMUP [1]  STEPS [2]  (both sides)   VIEW [-30,30] (ours, z up)
#   GRIDS [bluntfin taper kdphrd]  MAPPERS [pt gpu128 gpu256]  BUNYK_GRIDS [bluntfin taper]
#   MAX_FIRST [60]  CASE_TIMEOUT [600]  MAX_LOAD [1.5]  LOAD_WAIT [900]
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PEERS="${WARPVIS_PEERS:-$ROOT/../shared/peers/vtk}"
BUILD="${BUILD:-$ROOT/build/dev}"
DATA="${DATA:-$ROOT/build/peers-data}"
OUT="${OUT:-$ROOT/build/peers-results}"
FRAMES="${FRAMES:-5}"
WARMUP="${WARMUP:-1}"
STEPS="${STEPS:-2}"
VIEW="${VIEW:--30,30}"
GRIDS="${GRIDS:-bluntfin taper kdphrd}"
MAPPERS="${MAPPERS:-pt gpu128 gpu256}"
BUNYK_GRIDS="${BUNYK_GRIDS:-bluntfin taper}"
MAX_FIRST="${MAX_FIRST:-60}"
CASE_TIMEOUT="${CASE_TIMEOUT:-600}"
MAX_LOAD="${MAX_LOAD:-1.5}"
LOAD_WAIT="${LOAD_WAIT:-900}"
PY=/usr/bin/python3  # Debian's python: the one that sees python3-vtk9
read -ra grids <<<"$GRIDS"
read -ra mappers <<<"$MAPPERS"

save=0
for arg in "$@"; do
  case "$arg" in
    --save) save=1 ;;
    -h | --help)
      sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "peers-side-by-side: unknown option '$arg' (expected --save)" >&2
      exit 2
      ;;
  esac
done

skip() {
  echo "peers-side-by-side: SKIPPED: $*"
  exit 0
}

# ---- 1. what it needs ------------------------------------------------------------------------
if [ ! -f "$PEERS/bench_case.py" ] || [ ! -f "$PEERS/gen_grids.py" ]; then
  skip "no VTK peers at $PEERS (bench_case.py, gen_grids.py); set WARPVIS_PEERS to their folder"
fi
PEERS="$(cd "$PEERS" && pwd)"
if [ ! -x "$PY" ] || ! "$PY" -c 'import vtk, numpy' 2>/dev/null; then
  skip "$PY cannot import vtk and numpy; install them with: scripts/install-deps.sh --peers"
fi
for tool in xvfb-run /usr/bin/time timeout; do
  command -v "$tool" >/dev/null || skip "$tool is missing; install it with: scripts/install-deps.sh --peers"
done
mkdir -p "$DATA" "$OUT"
BENCH="$BUILD/bench/warpvis_bench_render"
if [ -f "$BUILD/CMakeCache.txt" ]; then  # brings the benchmark up to date (nothing to do when it is)
  cmake --build "$BUILD" -j"$(nproc)" --target warpvis_bench_render >"$OUT/build.log" 2>&1 || {
    echo "peers-side-by-side: building warpvis_bench_render failed (see $OUT/build.log)" >&2
    exit 1
  }
fi
[ -x "$BENCH" ] || {
  echo "peers-side-by-side: $BENCH not found; configure and build first (cmake --preset dev &&" \
    "cmake --build build/dev --target warpvis_bench_render), or set BUILD" >&2
  exit 1
}

loads=()
wait_load() {  # $1: what is about to run
  local waited=0 load
  while :; do
    load=$(cut -d' ' -f1 /proc/loadavg)
    if awk -v l="$load" -v m="$MAX_LOAD" 'BEGIN { exit !(l < m) }'; then break; fi
    if [ "$waited" -ge "$LOAD_WAIT" ]; then
      echo "peers-side-by-side: load $load still >= $MAX_LOAD after ${waited} s; running $1 anyway"
      break
    fi
    [ "$waited" -eq 0 ] && echo "peers-side-by-side: load $load >= $MAX_LOAD; waiting (at most $LOAD_WAIT s) before $1"
    sleep 30
    waited=$((waited + 30))
  done
  loads+=("$1: $(cut -d' ' -f1-3 /proc/loadavg)")
}

start=$(date +%s)
date_utc=$(date -u +%FT%TZ)

# ---- 2. the grids as .pvd time series --------------------------------------------------------
"$PY" "$ROOT/bench/peers/export_steps.py" --peers "$PEERS" --out "$DATA" --steps 4 "${grids[@]}" || exit 1

# ---- 3. warpvis --------------------------------------------------------------------------------
pvds=()
for g in "${grids[@]}"; do pvds+=(--pvd "$DATA/$g.pvd"); done
wait_load "warpvis"
echo "peers-side-by-side: warpvis_bench_render on ${grids[*]}"
"$BENCH" "${pvds[@]}" --frames "$FRAMES" --warmup "$WARMUP" --steps "$STEPS" --view "$VIEW" --up z \
  >"$OUT/warpvis.md" 2>"$OUT/warpvis.log" || {
  echo "peers-side-by-side: warpvis_bench_render failed (see $OUT/warpvis.log)" >&2
  cat "$OUT/warpvis.md" >&2
  exit 1
}
cat "$OUT/warpvis.md"

# ---- 4. the VTK peers (invoked as their run_all.sh does) --------------------------------------
cases=()
for g in "${grids[@]}"; do
  for m in "${mappers[@]}"; do cases+=("$g:$m"); done
  [[ " $BUNYK_GRIDS " == *" $g "* ]] && cases+=("$g:bunyk")
done
for c in "${cases[@]}"; do
  g=${c%%:*} m=${c#*:} tag="${c%%:*}_${c#*:}"
  rm -f "$OUT/$tag".*
  wait_load "VTK $tag"
  t0=$(date +%s.%N)
  timeout -k 10 "$CASE_TIMEOUT" \
    xvfb-run -a -s "-screen 0 1280x1024x24" \
    /usr/bin/time -v -o "$OUT/$tag.time" \
    "$PY" "$PEERS/bench_case.py" --size "$g" --mapper "$m" --out "$OUT" \
    --frames "$FRAMES" --warmup "$WARMUP" --steps "$STEPS" --max-first "$MAX_FIRST" \
    >"$OUT/$tag.log" 2>&1
  rc=$?
  echo "$rc" >"$OUT/$tag.rc"
  printf 'peers-side-by-side: VTK %-9s %-7s rc=%-3s wall=%6.1f s\n' "$g" "$m" "$rc" \
    "$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')"
done

# ---- 5. one table ----------------------------------------------------------------------------
md="$OUT/side-by-side.md"
{
  echo "# warpvis vs the VTK 9.1 peers, side by side"
  echo
  echo "* date: $date_utc; wall time of the whole run: $(($(date +%s) - start)) s"
  echo "* machine: $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), $(free -g | awk '/Mem:/{print $2}') GiB, no GPU"
  echo "* warpvis: $(sed -n 's/^# warpvis render benchmark on //p' "$OUT/warpvis.md"), EGL; LP_NUM_THREADS=${LP_NUM_THREADS:-unset}"
  echo "* VTK: $("$PY" -c 'import vtk; print(vtk.vtkVersion.GetVTKVersion())') ($(dpkg-query -W -f='${Version}' python3-vtk9 2>/dev/null)), GLX under Xvfb"
  echo "* warpvis camera: warpvis_bench_render --view $VIEW --up z (azimuth, elevation in degrees; z up)"
  echo "* 640x480, $FRAMES timed rotating frames after $WARMUP warm-up (3 deg azimuth each), $STEPS new time steps, on both sides"
  echo "* load average (1, 5, 15 min) when each part started:"
  for l in "${loads[@]}"; do echo "  * $l"; done
  echo
  mapfile -t shown < <(printf '%s\n' pt bunyk "${mappers[@]}" | awk '!seen[$0]++')
  "$PY" "$ROOT/bench/peers/side_by_side.py" --ours "$OUT/warpvis.md" --peers-results "$OUT" \
    --grids "${grids[@]}" --mappers "${shown[@]}"
  cat <<'EOF'

Columns: `setup s` is the one-off step (warpvis: the warp build; VTK: the tetrahedralisation or
the first vtkResampleToImage). `first s` is the first frame (shader compile, uploads; warpvis
resampled: also the lattice build). `frame s` is the median rotating frame. `new step s` is one
time step: new scalars (+ VTK's resample, + warpvis resampled's re-interpolation) + one frame;
the field's evaluation or file read is left out on both sides. `grid extent` is the largest
|NDC| of the projected grid nodes over the orbit (the peers zoom to 0.95). Ratios are
peer / warpvis: against the **reference** row (warpvis raycast, warp budget 256^3, bounding
sphere fills 95 % of the view, sample distance = box diagonal / 500) for frame and step, and
against the *matched* row (the same warp with the peers' framing and gpu256's half-voxel sample
distance) for frame.

Not the same on both sides: the transfer function (warpvis: viridis, opacity ramp 0 -> 0.8 over
the field's range, black background; VTK: its own 6-point colour map and opacity curve); the
view (warpvis: one azimuth/elevation for all grids, in a z-up frame, see above; the peers use
a slightly different direction per grid); the framing and sample distance of the reference row
(see above; the grid-fit and matched rows remove these two); the resampled grids (warpvis: 256
along the box's longest side, the others in proportion; VTK: 256 on every axis). VTK's frame is
Render() + glFinish; warpvis's includes the read-back of the image.
EOF
} >"$md"
echo
cat "$md"
if [ "$save" -eq 1 ]; then
  mkdir -p "$ROOT/bench/results"
  cp "$md" "$ROOT/bench/results/peers-side-by-side.md"
  echo "peers-side-by-side: saved bench/results/peers-side-by-side.md"
fi
