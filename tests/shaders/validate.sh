#!/usr/bin/env bash
# Validates one shader stage offline, composed as the runtime composes it (composeSource in
# server/render/gl/src/ShaderBuild.cpp): the #version line, the variant's #defines, then each
# source file. Usage: validate.sh VALIDATOR DEFINES FILE... where DEFINES is a comma-separated
# list of names (or "-" for none) and the last file's extension names the stage.
set -euo pipefail
validator=$1 defines=$2
shift 2
last=${!#}
case "$last" in
  *.vert) stage=vert ;; *.frag) stage=frag ;; *.comp) stage=comp ;; *.geom) stage=geom ;;
  *) echo "unknown stage for $last"; exit 1 ;;
esac
tmp=$(mktemp --suffix=".$stage")
trap 'rm -f "$tmp"' EXIT
{
  echo '#version 450 core'
  if [[ $defines != - ]]; then
    IFS=, read -ra names <<< "$defines"
    for name in "${names[@]}"; do echo "#define $name 1"; done
  fi
  n=1
  for file in "$@"; do echo "#line 1 $n"; cat "$file"; n=$((n + 1)); done
} > "$tmp"
"$validator" -S "$stage" "$tmp"
