#!/usr/bin/env bash
# `warpvis render` renders a generated dataset with every mode to PNGs that `warpvis compare`
# reads back; the GPU modes agree with the CPU reference; bad scenes and options fail with exit
# status 2 and a message naming what is wrong, never a picture.
set -euo pipefail
warpvis=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$warpvis" make-grid shell --dims 24x20x12 --steps 2 -o "$dir" >/dev/null
common=(--size 64x48 --warp-voxels 32768 --threads 2 --range 0,0.3)
for mode in raycast slice resampled reference; do
  # A failing run prints what it said before the script stops (set -e would stop it silently).
  out=$("$warpvis" render "$dir/shell.json" "${common[@]}" --mode "$mode" --slices 200 --resampled 48 \
        --step 1 -o "$dir/$mode.png" 2>&1) || { echo "$out"; echo "render --mode $mode failed"; exit 1; }
  echo "$out"
  grep -q "field 'density', step 1" <<<"$out"
  grep -q "wrote $dir/$mode.png (64x48)" <<<"$out"
done
grep -q "raycast+STENCIL+RAY_BOUNDS on" <<<"$("$warpvis" render "$dir/shell.json" "${common[@]}" -o "$dir/r.png" 2>&1)"
# The ray caster and the reference sample the same rays at the same points.
"$warpvis" compare "$dir/raycast.png" "$dir/reference.png" --max-rmse 2
out=$("$warpvis" render "$dir/shell.json" "${common[@]}" --compare-reference --diff "$dir/diff.png" -o "$dir/c.png" 2>&1)
grep -Eq "against the reference .*: rmse [0-9.]+, psnr [0-9.inf]+ dB, max [0-9]+; predicted rmse" <<<"$out"
[ -s "$dir/diff.png" ]
# A vertical gradient, BOTTOM:TOP: the ray caster and the reference composite over the same rows,
# and it is not the default black.
for mode in raycast reference; do
  "$warpvis" render "$dir/shell.json" "${common[@]}" --mode "$mode" --step 1 --background 0,0,0.2:0.9,0.9,1 \
    -o "$dir/gradient-$mode.png" >/dev/null
done
"$warpvis" compare "$dir/gradient-raycast.png" "$dir/gradient-reference.png" --max-rmse 2
if "$warpvis" compare "$dir/gradient-raycast.png" "$dir/raycast.png" --max-rmse 2 >/dev/null 2>&1; then
  echo "the gradient background did not change the image"
  exit 1
fi
# --invert (and the JSON form's "invert") turn the preset end for end: not the upright map.
for tf in jet '{"preset": "jet", "range": [0, 0.3], "max_opacity": 0.8}'; do
  "$warpvis" render "$dir/shell.json" --size 64x48 --warp-voxels 32768 --threads 2 -o "$dir/upright.png" \
    --tf "$tf" >/dev/null
  if [ "$tf" = jet ]; then
    "$warpvis" render "$dir/shell.json" --size 64x48 --warp-voxels 32768 --threads 2 -o "$dir/inverted.png" \
      --tf jet --invert >/dev/null
  else
    "$warpvis" render "$dir/shell.json" --size 64x48 --warp-voxels 32768 --threads 2 -o "$dir/inverted.png" \
      --tf "${tf/\"preset\"/\"invert\": true, \"preset\"}" >/dev/null
  fi
  if "$warpvis" compare "$dir/inverted.png" "$dir/upright.png" --max-rmse 2 >/dev/null 2>&1; then
    echo "invert did not change the colours of $tf"
    exit 1
  fi
done
# --scalar-bar burns the bar into the image: the right part changes, nothing else does.
"$warpvis" render "$dir/shell.json" --size 160x120 --warp-voxels 32768 --threads 2 -o "$dir/plain.png" >/dev/null
"$warpvis" render "$dir/shell.json" --size 160x120 --warp-voxels 32768 --threads 2 --scalar-bar -o "$dir/bar.png" >/dev/null
if "$warpvis" compare "$dir/plain.png" "$dir/bar.png" --max-rmse 1 >/dev/null 2>&1; then
  echo "--scalar-bar drew nothing"
  exit 1
fi
# Explicit camera and transfer function as JSON, ParaView's names.
"$warpvis" render "$dir/shell.json" --size 32x24 --warp-voxels 32768 -o "$dir/json.png" \
  --camera '{"position": [8, 6, 12], "focal_point": [0, 0, 0], "view_up": [0, 1, 0], "view_angle": 40}' \
  --tf '{"color": [[0, 0, 0, 1], [0.3, 1, 0, 0]], "opacity": [[0, 0], [0.3, 0.9]]}' >/dev/null
refuse() {  # expected message, then the arguments
  local expect=$1
  shift
  set +e
  msg=$("$warpvis" render "$dir/shell.json" --warp-voxels 32768 -o "$dir/bad.png" "$@" 2>&1)
  rc=$?
  set -e
  if [ "$rc" -ne 2 ] || ! grep -q -- "$expect" <<<"$msg"; then
    echo "expected exit 2 and '$expect' for $*, got $rc: $msg"
    exit 1
  fi
}
refuse "width: 0 is outside" --size 0x10
refuse "height: 100000 is outside" --size 10x100000
refuse "expected WIDTHxHEIGHT" --size big
refuse "unknown preset\|known presets\|viridis" --tf rainbow
refuse "focal_point" --camera '{"position": [0, 0, 1], "focal_point": [0, 0, 1]}'
refuse "view_up" --camera '{"view_up": [0, 0]}'
refuse "mode" --mode ultra
refuse "too small for one" --size 40x30 --scalar-bar
refuse "the top colour, after ':'" --background 0,0,0:1,1
refuse "background.top\[2\]: 2 is outside 0..1" --background 0,0,0:1,1,2
refuse "opacity" --tf '{"color": [[0, 0, 0, 0]], "opacity": [[1, 0.5], [0, 0.2]]}'
refuse "out of range" --step 7
refuse "needs --compare-reference" --diff "$dir/d.png"
refuse "already reference" --mode reference --compare-reference
refuse "needs a --range above 0" --log --range 0,1
refuse "apply to a preset" --tf '{"color": [[0, 0, 0, 1]], "opacity": [[0, 0.5]]}' --range 0,1
refuse "invert. apply to a preset\|--invert apply" --tf '{"color": [[0, 0, 0, 1]], "opacity": [[0, 0.5]]}' --invert
[ ! -e "$dir/bad.png" ]
echo ok
