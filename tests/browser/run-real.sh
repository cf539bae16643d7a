#!/usr/bin/env bash
# The first pictures of real datasets in a real browser: serves $WARPVIS_DATA (default: the
# second argument, ../shared/data) as the daemon's catalog and runs real.test.mjs through
# run.sh. Exits 77 (skipped) with a message when the datasets are absent.
#
#   tests/browser/run-real.sh path/to/warpvisd [data folder]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
warpvisd=${1:?usage: run-real.sh WARPVISD [DATA]}
data=${WARPVIS_DATA:-${2:-$here/../../../shared/data}}
for d in lox-post delta-wing blunt-fin; do
  if [ ! -d "$data/$d" ]; then
    echo "run-real.sh: skipped: the real dataset folder $data/$d is absent (set WARPVIS_DATA)"
    exit 77
  fi
done
WARPVIS_BROWSER_DATA_ROOT=$(realpath "$data") "$here/run.sh" "$warpvisd" "$here/real.test.mjs"
