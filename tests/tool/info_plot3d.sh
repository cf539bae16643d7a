#!/usr/bin/env bash
# `warpvis info` on the real Blunt Fin PLOT3D files: detected format, dims, and derived ranges.
# Exit 77 (skipped) when the real datasets are absent.
set -euo pipefail
warpvis=$1 data=${WARPVIS_DATA:-$2}
[ -f "$data/blunt-fin/bluntfinxyz.bin" ] || { echo "skipped: $data/blunt-fin is absent (set WARPVIS_DATA)"; exit 77; }
out=$("$warpvis" info "$data/blunt-fin/bluntfinxyz.bin" --q "$data/blunt-fin/bluntfinq.bin")
echo "$out"
grep -q "PLOT3D grid (C binary, big-endian, float32, single-block), 1 zone(s)" <<<"$out"
grep -q "zone 'block0' 40x32x32" <<<"$out"
grep -q "mach 2.95" <<<"$out"
grep -q "density: \[0.1926" <<<"$out"
grep -q "vorticity-magnitude: \[" <<<"$out"
set +e
msg=$("$warpvis" info "$data/vtk-plot3d-format-tests/multi-bin-2D.xyz" 2>&1); rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "2D PLOT3D grid" <<<"$msg"
# Forcing a layout the file contradicts is refused, naming the layouts tried; a bad flag value is exit 2.
set +e
msg=$("$warpvis" info "$data/blunt-fin/bluntfinxyz.bin" --plot3d-endian little 2>&1); rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "in any layout the hints allow" <<<"$msg"
out=$("$warpvis" info "$data/blunt-fin/bluntfinxyz.bin" --plot3d-endian big --plot3d-encoding c --plot3d-blocks single)
grep -q "zone 'block0' 40x32x32" <<<"$out"
set +e
msg=$("$warpvis" info "$data/blunt-fin/bluntfinxyz.bin" --plot3d-precision 16 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "\-\-plot3d-precision '16' is not 32 or 64" <<<"$msg"
# A VTK .p3d descriptor is read as such (not as a PLOT3D grid): its first step's grid and Q.
out=$("$warpvis" info "$data/vtk-plot3d-format-tests/multi.p3d")
grep -q "VTK PLOT3D descriptor, 1 time step(s)" <<<"$out"
grep -q "PLOT3D grid (Fortran unformatted, little-endian, float64, multi-block), 2 zone(s)" <<<"$out"
grep -q "density: \[" <<<"$out"
echo ok
