#!/usr/bin/python3
"""Writes one of the VTK peers' synthetic curvilinear grids as a time series warpvis can open.

  export_steps.py --peers ../shared/peers/vtk --out build/peers-data [--steps 4] NAME [NAME ...]

For each NAME (bluntfin, taper, kdphrd: the sizes in the peers' gen_grids.py) it writes
OUT/NAME_t0.vts ... OUT/NAME_t{steps-1}.vts, the grid with its point scalar "density" at
t = 0, 1, 2, ..., and OUT/NAME.pvd listing them as time steps 0, 1, 2, ... . The grid and the
field come from the peers' own generator (gen_grids.make_points / make_scalars /
make_structured_grid), so both sides render the same data: the peers build it in memory, we
read it from these files. The .vts files are written by VTK (uncompressed appended raw binary).

Needs Debian's VTK for /usr/bin/python3 (scripts/install-deps.sh --peers). A NAME whose files
are all newer than gen_grids.py is left alone unless --force is given.
"""
import argparse
import os
import sys
import time
from xml.sax.saxutils import quoteattr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--peers", required=True, help="the peers' folder (holds gen_grids.py)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--steps", type=int, default=4, help="time steps t = 0 .. steps-1 (default 4)")
    ap.add_argument("--force", action="store_true", help="rewrite files that are up to date")
    ap.add_argument("names", nargs="+")
    args = ap.parse_args()
    if args.steps < 1:
        ap.error("--steps must be at least 1")

    gen_path = os.path.join(os.path.abspath(args.peers), "gen_grids.py")
    if not os.path.isfile(gen_path):
        sys.exit("export_steps: %s not found (is --peers the VTK peers' folder?)" % gen_path)
    sys.path.insert(0, os.path.dirname(gen_path))
    try:
        import gen_grids  # the peers' generator
        import vtk
        from vtk.util import numpy_support as ns
    except ImportError as e:
        sys.exit("export_steps: %s (needs python3-vtk9 and python3-numpy; scripts/install-deps.sh --peers)" % e)

    os.makedirs(args.out, exist_ok=True)
    for name in args.names:
        if name not in gen_grids.SIZES:
            sys.exit("export_steps: unknown grid '%s' (known: %s)" % (name, ", ".join(gen_grids.SIZES)))
        files = ["%s_t%d.vts" % (name, k) for k in range(args.steps)]
        pvd = os.path.join(args.out, name + ".pvd")
        targets = [pvd] + [os.path.join(args.out, f) for f in files]
        src_time = os.path.getmtime(gen_path)
        if not args.force and all(os.path.exists(p) and os.path.getmtime(p) > src_time for p in targets):
            print("export_steps: %s is up to date (%s)" % (name, pvd))
            continue
        t0 = time.perf_counter()
        pts, dims = gen_grids.make_points(name)
        sg = gen_grids.make_structured_grid(name, 0.0, pts)
        for k, f in enumerate(files):
            if k > 0:  # same grid, the field at t = k (as bench_case.py's time steps)
                arr = ns.numpy_to_vtk(gen_grids.make_scalars(name, pts, float(k)), deep=1)
                arr.SetName("density")
                sg.GetPointData().RemoveArray("density")
                sg.GetPointData().SetScalars(arr)
            w = vtk.vtkXMLStructuredGridWriter()
            w.SetFileName(os.path.join(args.out, f))
            w.SetInputData(sg)
            w.SetDataModeToAppended()
            w.EncodeAppendedDataOff()
            w.SetCompressorTypeToNone()
            if w.Write() != 1:
                sys.exit("export_steps: writing %s failed" % f)
        with open(pvd + ".tmp", "w") as out:
            out.write('<?xml version="1.0"?>\n')
            out.write('<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n  <Collection>\n')
            for k, f in enumerate(files):
                out.write('    <DataSet timestep="%d" group="" part="0" file=%s/>\n' % (k, quoteattr(f)))
            out.write("  </Collection>\n</VTKFile>\n")
        os.replace(pvd + ".tmp", pvd)
        lo, hi = sg.GetPointData().GetScalars().GetRange()
        print("export_steps: %s %s, %d points, %d steps -> %s (%.1f s; last step's range %.3g..%.3g)" %
              (name, "x".join(map(str, dims)), sg.GetNumberOfPoints(), args.steps, pvd, time.perf_counter() - t0,
               lo, hi))


if __name__ == "__main__":
    main()
