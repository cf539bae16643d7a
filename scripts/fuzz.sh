#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: Clang, ASan + UBSan) and runs each for a
# while, seeded from the protocol's examples (protocol/PROTOCOL.md), the catalog example
# (docs/catalog.md) and, for the readers, the real datasets under $WARPVIS_DATA (default
# ../shared/data; skipped with a note when absent). A crash, leak, timeout or allocation past the
# limit fails the script and leaves the input in build/fuzz/findings/.
#   scripts/fuzz.sh              20 s a target (what CI runs)
#   scripts/fuzz.sh --seconds N  N s a target (the long runs of the closing notes)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=20
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    *) echo "usage: scripts/fuzz.sh [--seconds N]" >&2; exit 2 ;;
  esac
done
cmake --preset fuzz >/dev/null
cmake --build build/fuzz --target warpvis_fuzzers -j "$(nproc)"
bin=build/fuzz/tests/fuzz
corpus=build/fuzz/corpus
findings=build/fuzz/findings
mkdir -p "$findings"
for t in request binary_headers readers catalog; do mkdir -p "$corpus/$t"; done

# Seeds. Requests: every example message of the protocol.
n=0
grep -o '{"type": *"[a-z_]*".*}' protocol/PROTOCOL.md | while IFS= read -r line; do
  n=$((n + 1))
  printf '%s' "$line" >"$corpus/request/example-$n.json"
done
# The catalog file example.
sed -n '/^```json/,/^```/p' docs/catalog.md | sed '1d;$d' >"$corpus/catalog/example.json"
# Readers: the first byte chooses the reader ('0'..'7' are 0..7 modulo 8, see FuzzReaders.cpp),
# then up to 64 KiB of a real file of that kind.
data=${WARPVIS_DATA:-../shared/data}
if [ -d "$data" ]; then
  seed() {  # selector, file
    local out="$corpus/readers/$1-$(basename "$2")"
    { printf '%s' "$1"; head -c 65536 "$2"; } >"$out"
  }
  while IFS= read -r -d '' f; do
    case "$f" in
      *.vts) seed 2 "$f" ;;
      *.pvd) seed 3 "$f" ;;
      *.vtm) seed 4 "$f" ;;
      *.p3d) seed 5 "$f" ;;
      *.cgns) seed 7 "$f" ;;
      *.xyz|*xyz.bin) seed 0 "$f" ;;
    esac
  done < <(find "$data" -type f -size -4M -print0)
else
  echo "fuzz: $data is absent (set WARPVIS_DATA): the readers start from no seeds"
fi

status=0
for t in request binary_headers readers catalog; do
  log="build/fuzz/$t.log"
  if ! "$bin/warpvis_fuzz_$t" "$corpus/$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
      -malloc_limit_mb=1024 -timeout=10 -print_final_stats=1 -artifact_prefix="$findings/$t-" >"$log" 2>&1; then
    echo "fuzz: $t FAILED (log: $log, input in $findings/):"
    grep -E "ERROR|runtime error|SUMMARY" "$log" | head -5
    status=1
    continue
  fi
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  echo "fuzz: $t: $execs executions in ${seconds} s, $cov edges covered, corpus $(ls "$corpus/$t" | wc -l) inputs, 0 crashes"
done
exit $status
