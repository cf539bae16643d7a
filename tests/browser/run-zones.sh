#!/usr/bin/env bash
# The browser's zone list against a multi-zone dataset: writes a 4-block shell with
# `warpvis make-grid --blocks` and runs zones.test.mjs through run.sh, which serves it with
# --dataset instead of the demo.
#
#   tests/browser/run-zones.sh path/to/warpvisd path/to/warpvis
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
warpvisd=${1:?usage: run-zones.sh WARPVISD WARPVIS}
warpvis=${2:?usage: run-zones.sh WARPVISD WARPVIS}
data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT
"$warpvis" make-grid shell --dims 49x41x24 --blocks 2x2x1 --steps 2 -o "$data" >/dev/null
WARPVIS_BROWSER_DATASET="$data/shell.json" "$here/run.sh" "$warpvisd" "$here/zones.test.mjs"
