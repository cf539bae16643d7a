#!/usr/bin/env bash
# The main job: installs dependencies, builds the release daemon and serves a demo dataset
# that it generates on first start (a time-varying spherical-shell sector). Renders on the
# GPU when EGL offers one, on Mesa llvmpipe otherwise. Extra arguments go to warpvisd
# (e.g. --port 9000, --egl-device software).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target warpvisd
exec build/release/server/daemon/warpvisd --demo build/demo-data "$@"
