#!/usr/bin/env bash
# The one test command: installs dependencies, builds the `dev` preset (warnings are errors)
# and runs every test. GL tests need a context; they fail rather than skip here
# (WARPVIS_REQUIRE_GL=1), since install-deps.sh installs Mesa's llvmpipe.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
scripts/install-deps.sh
cmake --preset dev
cmake --build --preset dev -j "$jobs"
WARPVIS_REQUIRE_GL=${WARPVIS_REQUIRE_GL:-1} ctest --preset dev -j "$jobs"
