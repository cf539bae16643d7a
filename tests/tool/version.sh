#!/usr/bin/env bash
# Both executables answer --version with their name and the project version.
set -euo pipefail
warpvis=$1 warpvisd=$2
out=$("$warpvis" --version)
[[ $out =~ ^warpvis\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || { echo "unexpected: '$out'"; exit 1; }
out=$("$warpvisd" --version)
[[ $out =~ ^warpvisd\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || { echo "unexpected: '$out'"; exit 1; }
echo "ok"
