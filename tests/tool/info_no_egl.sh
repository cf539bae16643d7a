#!/usr/bin/env bash
# Without any EGL vendor driver, `warpvis info` fails cleanly (exit 1, no crash) and names the
# packages to install. glvnd reads its vendor list from this variable; a missing file = none.
set -uo pipefail
out=$(__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/warpvis-test.json "$1" info 2>&1)
rc=$?
echo "$out"
[ "$rc" -eq 1 ] || { echo "expected exit status 1, got $rc"; exit 1; }
grep -q 'libegl-mesa0' <<<"$out" || { echo "the error does not name libegl-mesa0"; exit 1; }
out=$("$1" info --egl-device nonsense 2>&1)
rc=$?
[ "$rc" -eq 2 ] || { echo "expected exit status 2 for a bad --egl-device, got $rc"; exit 1; }
grep -q "EGL device 'nonsense' is not one of" <<<"$out" || { echo "unclear error: $out"; exit 1; }
echo ok
