#!/usr/bin/env bash
# `warpvis play` plays a generated series into PNG (or JPEG) frames, one per step, with a summary of
# steps/s, bytes uploaded per step and one warp build and upload; a missing and a truncated step
# file in the middle are reported by step (exit 1) while the other steps are still played; bad
# options fail with exit status 2 and a message. A closed O-grid plays split at its seam, its
# first frame what `warpvis render` shows of that step, and --zones picks zones.
set -euo pipefail
warpvis=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$warpvis" make-grid shell --dims 24x20x12 --steps 6 -o "$dir" >/dev/null
common=(--size 64x48 --warp-voxels 32768 --threads 2 --quiet)
mkdir "$dir/frames"
out=$("$warpvis" play "$dir/shell.json" "${common[@]}" --steps 0:6:1 --orbit 10 -o "$dir/frames/%05d.png" 2>&1)
echo "$out"
grep -Eq "played 6 of 6 steps in [0-9.]+ s: [0-9.]+ steps/s; 23040 bytes uploaded per step \(scalars 6 uploads\)" <<<"$out"
grep -q "warp: 1 built" <<<"$out"
grep -q "1 upload(s)" <<<"$out"
[ "$(ls "$dir/frames"/0*.png | wc -l)" -eq 6 ]
[ -s "$dir/frames/00005.png" ]
# Consecutive steps differ (the orbiting blobs move).
if "$warpvis" compare "$dir/frames/00000.png" "$dir/frames/00001.png" --max-rmse 0.01 >/dev/null 2>&1; then
  echo "frames of steps 0 and 1 are the same"
  exit 1
fi
# JPEG frames: real JPEG files (the SOI marker), close to the PNG of the same step.
"$warpvis" play "$dir/shell.json" "${common[@]}" --steps 0:2 -o "$dir/frames/j%05d.jpg" >/dev/null 2>&1
[ "$(head -c 2 "$dir/frames/j00001.jpg" | od -An -tx1 | tr -d ' ')" = "ffd8" ]
# 8-bit and a stride; the quantisation error is reported.
out=$("$warpvis" play "$dir/shell.json" "${common[@]}" --steps 1:6:2 --format unorm8 --range-mode global 2>&1)
echo "$out"
grep -q "played 3 of 3 steps" <<<"$out"
grep -q "5760 bytes uploaded per step" <<<"$out"
grep -Eq "quantisation \(unorm8\): max error [0-9.e-]+ in field units" <<<"$out"
# A missing and a truncated step: reported by step, the others played.
rm "$dir"/density.00002.*.f32
truncate -s 100 "$dir"/density.00004.*.f32
set +e
out=$("$warpvis" play "$dir/shell.json" "${common[@]}" -o "$dir/frames/b%d.png" 2>&1)
rc=$?
set -e
echo "$out"
[ "$rc" -eq 1 ]
grep -q "played 4 of 6 steps" <<<"$out"
grep -q "2 step(s) failed: 2 4" <<<"$out"
grep -q "step 2: .*density.00002.shell-sector.f32" <<<"$out"
grep -q "step 4: .*holds 100 bytes" <<<"$out"
[ -s "$dir/frames/b5.png" ] && [ ! -e "$dir/frames/b2.png" ]
refuse() {  # expected message, then the arguments
  local expect=$1
  shift
  set +e
  msg=$("$warpvis" play "$dir/shell.json" "${common[@]}" "$@" 2>&1)
  rc=$?
  set -e
  if [ "$rc" -ne 2 ] || ! grep -q -- "$expect" <<<"$msg"; then
    echo "expected exit 2 and '$expect' for $*, got $rc: $msg"
    exit 1
  fi
}
refuse "expected A:B" --steps 3
refuse "the dataset has steps 0..6" --steps 0:9
refuse "end the pattern in .png (lossless) or .jpg" -o "$dir/f%05d.tif"
refuse "one %d" -o "$dir/f.png"
refuse "not unorm8, unorm16 or float32" --format unorm12
# Several zones: the cylinder's two seam pieces, the frame what `render` makes of that step.
"$warpvis" make-grid cylinder --dims 32x16x8 --steps 3 -o "$dir/cyl" >/dev/null
out=$("$warpvis" play "$dir/cyl/cylinder.json" "${common[@]}" --range 0,1 -o "$dir/frames/c%d.png" 2>&1)
echo "$out"
grep -q "1 of 1 zone(s) as 2 piece(s)" <<<"$out"
pieceBytes=$(grep -o "[0-9]* bytes uploaded per step" <<<"$out" | cut -d' ' -f1)
grep -q "closes on itself .*: split into 2 pieces" <<<"$out"
grep -q "played 3 of 3 steps" <<<"$out"
grep -q "(scalars 6 uploads)" <<<"$out"
grep -q "warp: 2 built" <<<"$out"
# (Step 0: playback keeps the transfer function of its first step, render makes each step's own.)
"$warpvis" render "$dir/cyl/cylinder.json" --size 64x48 --warp-voxels 32768 --threads 2 --range 0,1 --step 0 \
  -o "$dir/render0.png" >/dev/null
"$warpvis" compare "$dir/frames/c0.png" "$dir/render0.png" --max-rmse 0 >/dev/null
out=$("$warpvis" play "$dir/cyl/cylinder.json" "${common[@]}" --keep-seams --steps 0:1 2>&1)
grep -q "1 of 1 zone(s) as 1 piece(s)" <<<"$out"
# 8-bit steps of both pieces: one range over them, a quarter of the float32 bytes uploaded.
out=$("$warpvis" play "$dir/cyl/cylinder.json" "${common[@]}" --format unorm8 2>&1)
grep -q "played 3 of 3 steps" <<<"$out"
grep -q "quantisation (unorm8): max error" <<<"$out"
[ "$(grep -o "[0-9]* bytes uploaded per step" <<<"$out" | cut -d' ' -f1)" -eq $((pieceBytes / 4)) ]
refuse "'1' names a zone the dataset does not have" --zones 1
echo "play command OK"
