#!/usr/bin/env bash
# `warpvis warp` builds a warp for a generated grid and prints the build line and the error
# table; bad options fail with exit status 2 and a message.
set -euo pipefail
warpvis=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$warpvis" make-grid shell --dims 24x20x12 --steps 1 -o "$dir" >/dev/null
out=$("$warpvis" warp "$dir/shell.json" --res 32x32x24 --samples 20000 --threads 2 -o "$dir/shell.warp" --vti "$dir/shell.vti")
echo "$out"
grep -q "zone 'shell-sector' 24x20x12: warp 32x32x24, trilinear, rgba16" <<<"$out"
grep -Eq "^  build [0-9.]+ s; voxels: [0-9]+ interior, [0-9]+ boundary" <<<"$out"
grep -Eq "^  all +[0-9]+ +[0-9.]+ " <<<"$out"
grep -Eq "^  boundary +[0-9]+ " <<<"$out"
grep -q "wrote $dir/shell.warp" <<<"$out"
[ "$(head -c 8 "$dir/shell.warp")" = "WVWARP01" ]
grep -q '<VTKFile type="ImageData"' "$dir/shell.vti"
grep -q "0 inverted cells (skipped), 0 iblank-hole cells (skipped), 0 degenerate cells, 0 seam crossings" <<<"$out"
"$warpvis" make-grid cylinder --dims 32x16x8 --steps 1 -o "$dir" >/dev/null
out=$("$warpvis" warp "$dir/cylinder.json" --res 48x48x16 --samples 1000 2>/dev/null)
grep -q "split it at the seam" <<<"$out"
set +e
msg=$("$warpvis" warp "$dir/shell.json" --res 32x32 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "is not NXxNYxNZ or N" <<<"$msg"
set +e
msg=$("$warpvis" warp "$dir/shell.json" --res 16 --method spline 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "'spline' is not trilinear or tetra" <<<"$msg"
echo ok
