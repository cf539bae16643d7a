#!/usr/bin/env bash
# Parallel in situ (issue 19): `mpirun -np 4` of the example simulation — each rank steps its slab
# of the annulus, swaps halo planes over MPI and publishes its own block of one live dataset —
# against the same problem in one process publishing the same four blocks (--blocks 4): the
# daemon assembles the ranks' parts into a dataset whose frames equal the single run's, pixel for
# pixel, at every published step. The single-zone run's difference (other zones, other warps) is
# printed, not asserted.
set -euo pipefail
warpvisd=$1
example=$2
example_mpi=$3
client=$4
warpvis=$5
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../tool/daemon_address.sh"
if ! command -v mpirun >/dev/null 2>&1 || [ ! -x "$example_mpi" ]; then
  echo "mpi_example: Open MPI (mpirun) or warpvis-insitu-example-mpi is missing (scripts/install-deps.sh installs libopenmpi-dev and openmpi-bin): skipped"
  exit 77
fi
dir=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$dir"' EXIT
mkdir -p "$dir/data"
"$warpvisd" --data-root "$dir/data" --port 0 --warp-cache none --live-warp-voxels 13824 >"$dir/d.log" 2>&1 &
pids+=("$!")
url=$(daemon_address "$!" "$dir/d.log" 'http://127\.0\.0\.1:[0-9]*/' 600)
ws=${url/http:/ws:}
ws=${ws%/}
run=(--url "$ws" --dims 24x16x13 --steps 40 --publish-every 10)
"$example" "${run[@]}" --dataset whole >"$dir/whole.log" 2>&1
"$example" "${run[@]}" --dataset blocks --blocks 4 >"$dir/blocks.log" 2>&1
# Open MPI refuses root unless told; on loopback with more ranks than cores here.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
t0=$(date +%s%N)
mpirun -np 4 --oversubscribe "$example_mpi" "${run[@]}" --dataset ranks >"$dir/ranks.log" 2>&1 || { cat "$dir/ranks.log"; exit 1; }
echo "mpirun -np 4: $(( ($(date +%s%N) - t0) / 1000000 )) ms"
grep '^rank' "$dir/ranks.log"
for _ in $(seq 1 300); do
  listed=$("$client" list --url "$ws")
  n=$(grep -c $'\tlive: 4 steps' <<<"$listed" || true)
  [ "$n" -eq 3 ] && break
  sleep 0.1
done
echo "$listed"
[ "$n" -eq 3 ] || { cat "$dir/d.log"; echo "the three live datasets did not reach 4 steps"; exit 1; }
for ds in whole blocks ranks; do
  "$client" frames --url "$ws" --dataset "live/$ds" --steps 0:3 --size 160x120 -o "$dir/$ds/%05d.png" >"$dir/f-$ds.log" 2>&1 ||
    { cat "$dir/f-$ds.log"; exit 1; }
done
for f in "$dir"/blocks/*.png; do
  cmp "$f" "$dir/ranks/$(basename "$f")"
done
echo "4 steps: the ranks' assembled dataset renders as the single run of the same blocks, pixel for pixel"
echo "against the single-zone run (one zone, one warp): $("$warpvis" compare "$dir/whole/00003.png" "$dir/ranks/00003.png")"
grep -q 'live/ranks: grid generation 1 ready' "$dir/d.log"
echo ok
