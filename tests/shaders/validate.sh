#!/usr/bin/env bash
# Validates one shader stage file offline, with the same preamble the runtime prepends
# (see composeSource in server/render/gl/src/ShaderBuild.cpp).
set -euo pipefail
validator=$1 file=$2
case "$file" in
  *.vert) stage=vert ;; *.frag) stage=frag ;; *.comp) stage=comp ;; *.geom) stage=geom ;;
  *) echo "unknown stage for $file"; exit 1 ;;
esac
tmp=$(mktemp --suffix=".$stage")
trap 'rm -f "$tmp"' EXIT
{ echo '#version 450 core'; echo '#line 1 1'; cat "$file"; } > "$tmp"
"$validator" -S "$stage" "$tmp"
