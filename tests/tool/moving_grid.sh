#!/usr/bin/env bash
# A moving grid from files, as a user meets one: `make-grid moving-shell` writes a .p3d whose
# steps name their own grid files (a grid every two steps); `play` builds one warp per grid
# generation and leaves the steps between on the grid shown; `render --step` draws a step on its
# own grid with the view of the first, so it matches the played frame — and a step of another
# grid is another picture.
set -euo pipefail
warpvis=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out=$("$warpvis" make-grid moving-shell --dims 24x20x12 --steps 6 --steps-per-grid 2 -o "$dir")
echo "$out"
grep -q "6 steps on 3 grid(s): a moving grid" <<<"$out"
[ "$(ls "$dir"/moving-shell-grid*.xyz | wc -l)" -eq 3 ]
common=(--size 64x48 --warp-voxels 4096 --threads 2 --range 0,1 --max-opacity 0.5)
out=$("$warpvis" play "$dir/moving-shell.p3d" "${common[@]}" --quiet -o "$dir/f%d.png" 2>&1)
echo "$out"
grep -q "played 6 of 6 steps" <<<"$out"
grep -Eq "moving grid: 3 grid\(s\) built in playback \([0-9.]+ s\), 3 step\(s\) on the grid shown before" <<<"$out"
grep -q "3 upload(s)" <<<"$out"
"$warpvis" render "$dir/moving-shell.p3d" --step 3 "${common[@]}" -o "$dir/r3.png" >/dev/null 2>&1
"$warpvis" compare "$dir/f3.png" "$dir/r3.png" --max-rmse 0.5
if "$warpvis" compare "$dir/f3.png" "$dir/f1.png" --max-rmse 2 >/dev/null 2>&1; then
  echo "steps 1 and 3 (grids 0 and 1) look the same: the grid did not move"
  exit 1
fi
# A grid that does not fit: refused when opened, naming it.
cp "$dir/moving-shell-grid0.xyz" "$dir/keep.xyz"
head -c 100 "$dir/keep.xyz" >"$dir/moving-shell-grid2.xyz"
set +e
msg=$("$warpvis" render "$dir/moving-shell.p3d" --step 0 "${common[@]}" -o "$dir/bad.png" 2>&1)
rc=$?
set -e
echo "$msg"
[ "$rc" -ne 0 ]
grep -q "moving-shell-grid2.xyz" <<<"$msg"
