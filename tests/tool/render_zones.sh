#!/usr/bin/env bash
# `warpvis render` shows every zone of a dataset in one frame (--zones picks some), splits an
# O-grid at its seam unless --keep-seams, and refuses bad zone lists naming the item. The
# multi-block part uses the real 2-block PLOT3D test files and is left out when they are absent.
set -euo pipefail
warpvis=$1 data=${WARPVIS_DATA:-$2}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
common=(--size 64x48 --warp-voxels 32768 --threads 2)
"$warpvis" make-grid cylinder --dims 32x16x8 -o "$dir" >/dev/null
out=$("$warpvis" render "$dir/cylinder.json" "${common[@]}" -o "$dir/split.png" 2>&1)
echo "$out"
grep -q "1 of 1 zone(s) as 2 piece(s)" <<<"$out"
grep -q "closes on itself .*: split into 2 pieces" <<<"$out"
grep -q "nodes i 0\.\.15, j 0\.\.15, k 0\.\.7" <<<"$out"
grep -q "raycast+STENCIL+RAY_BOUNDS+MULTI_ZONE on" <<<"$out"
out=$("$warpvis" render "$dir/cylinder.json" "${common[@]}" --keep-seams -o "$dir/seam.png" 2>&1)
grep -q "1 of 1 zone(s) as 1 piece(s)" <<<"$out"
! grep -q "closes on itself" <<<"$out"
"$warpvis" render "$dir/cylinder.json" "${common[@]}" --mode reference -o "$dir/reference.png" >/dev/null
# The split grid renders closer to the exact reference than the seamed one.
split=$("$warpvis" compare "$dir/split.png" "$dir/reference.png" | grep -o 'rmse [0-9.]*' | cut -d' ' -f2)
seam=$("$warpvis" compare "$dir/seam.png" "$dir/reference.png" | grep -o 'rmse [0-9.]*' | cut -d' ' -f2)
echo "rmse against the reference: split $split, with the seam $seam"
awk -v a="$split" -v b="$seam" 'BEGIN { exit !(a < b) }'
refuse() {  # expected message, then the arguments
  local expect=$1
  shift
  set +e
  msg=$("$warpvis" render "$dir/cylinder.json" --warp-voxels 32768 -o "$dir/bad.png" "$@" 2>&1)
  rc=$?
  set -e
  if [ "$rc" -ne 2 ] || ! grep -q -- "$expect" <<<"$msg"; then
    echo "expected exit 2 and '$expect' for $*, got $rc: $msg"
    exit 1
  fi
}
refuse "'1' names a zone the dataset does not have" --zones 1
refuse "'2-0' is a range that runs backwards" --zones 2-0
refuse "'x' is not a zone number" --zones x
[ ! -e "$dir/bad.png" ]

if [ -f "$data/vtk-plot3d-format-tests/multi-bin.xyz" ]; then
  xyz=$data/vtk-plot3d-format-tests/multi-bin.xyz q=$data/vtk-plot3d-format-tests/multi-bin.q
  out=$("$warpvis" render "$xyz" --q "$q" --field density "${common[@]}" -o "$dir/both.png" 2>&1)
  grep -q "2 of 2 zone(s) as 2 piece(s)" <<<"$out"
  grep -q "MULTI_ZONE" <<<"$out"
  out=$("$warpvis" render "$xyz" --q "$q" --field density "${common[@]}" --zones 1 -o "$dir/one.png" 2>&1)
  grep -q "1 of 2 zone(s) as 1 piece(s)" <<<"$out"
  ! grep -q "MULTI_ZONE" <<<"$out"
else
  echo "multi-block part skipped: $data/vtk-plot3d-format-tests is absent (set WARPVIS_DATA)"
fi
echo ok
