#!/usr/bin/env bash
# `warpvis info` names the renderer and passes the exact self-test. On a machine whose only
# EGL device is Mesa's software device (CI), the renderer must be llvmpipe.
set -euo pipefail
out=$("$1" info 2>&1)
echo "$out"
grep -q '^GL renderer: ' <<<"$out"
grep -q '^GL version:   4\.[5-9]' <<<"$out"
grep -q '^self-test:    exact' <<<"$out"
if ! grep -q '  hardware  ' <<<"$out"; then
  grep -q '^GL renderer:  llvmpipe' <<<"$out"
fi
out=$("$1" info --egl-device software 2>&1)
grep -q '^GL renderer:  llvmpipe' <<<"$out"
