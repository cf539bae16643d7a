#!/usr/bin/env bash
# make-grid writes a dataset that `warpvis info FILE` reads back with the dims asked for; bad
# options fail with a message and exit status 2.
set -euo pipefail
warpvis=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$warpvis" make-grid shell --dims 9x8x7 --steps 3 -o "$dir"
out=$("$warpvis" info "$dir/shell.json")
echo "$out"
grep -q "zone 'shell-sector' 9x8x7" <<<"$out"
grep -q "field 'density': 3 step(s), t = 0 .. 0.5" <<<"$out"
[ "$(ls "$dir" | wc -l)" -eq 5 ]  # descriptor + coordinates + 3 steps
set +e
msg=$("$warpvis" make-grid shell --dims 9x8 -o "$dir" 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "is not NIxNJxNK" <<<"$msg"
set +e
msg=$("$warpvis" make-grid shell --dims 9x8x1 -o "$dir" 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "not a 3D grid" <<<"$msg"
printf '{"format":"warpvis-raw"' > "$dir/bad.json"
set +e
msg=$("$warpvis" info "$dir/bad.json" 2>&1); rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "not valid JSON" <<<"$msg"
echo ok
