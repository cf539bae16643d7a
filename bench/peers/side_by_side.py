#!/usr/bin/python3
"""Combines warpvis's --pvd benchmark table with the VTK peers' per-case JSON into one table.

  side_by_side.py --ours OUT/warpvis.md --peers-results OUT [--grids ...] [--mappers ...]

OUT/warpvis.md is the output of `warpvis_bench_render --pvd ...` (its markdown table is
found by its header); OUT/GRID_MAPPER.json are the files the peers' bench_case.py writes
(keys setup_s, first_frame_s, median_frame_s, update_s, spacing, status, gl). Prints one
markdown table: per grid, warpvis's rows and then the peers', with peer/warpvis ratios of the
frame and the new-step time against warpvis's raycast row at the 256^3 warp budget (sphere-fit
camera, diagonal/500 step: the "reference" row), and of the frame against the "matched" row (the
same with the peers' grid-fit framing and gpu256's half-voxel sample distance).
Standard library only.
"""
import argparse
import json
import os
import sys

GRIDS = ["bluntfin", "taper", "kdphrd"]
MAPPERS = ["pt", "bunyk", "gpu128", "gpu256"]
PEER_LABEL = {
    "pt": "VTK pt: tets + vtkProjectedTetrahedraMapper",
    "bunyk": "VTK bunyk: tets + vtkUnstructuredGridVolumeRayCastMapper (CPU)",
    "zsweep": "VTK zsweep: tets + vtkUnstructuredGridVolumeZSweepMapper (CPU)",
}


def peer_label(m):
    if m in PEER_LABEL:
        return PEER_LABEL[m]
    for prefix, what in (("gpu", "vtkGPUVolumeRayCastMapper"), ("fp", "vtkFixedPointVolumeRayCastMapper"),
                         ("smart", "vtkSmartVolumeMapper")):
        if m.startswith(prefix):
            n = m[len(prefix):]
            return "VTK %s: vtkResampleToImage %s^3 + %s" % (m, n, what)
    return "VTK " + m


def fmt(v, nd=3):
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    if abs(v) >= 100:
        return "%.0f" % v
    if abs(v) >= 10:
        return "%.1f" % v
    return ("%." + str(nd) + "f") % v


def ratio(peer, ours):
    if peer is None or not ours:
        return "-"
    return "%.1fx" % (peer / ours) if peer / ours >= 10 else "%.2fx" % (peer / ours)


def read_ours(path):
    """Rows of the --pvd table, keyed by grid name (the volume label's first word)."""
    rows, header, gl = {}, None, None
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("# warpvis render benchmark on "):
                gl = line[len("# warpvis render benchmark on "):]
            if not line.startswith("|"):
                header = None if not line.strip() else header
                continue
            cells = [c.strip() for c in line.strip("|").split("|")]
            if cells[:5] == ["volume", "budget", "warp", "mode", "camera"]:
                header = cells
                continue
            if header is None or set(line) <= set("|-"):
                continue
            r = dict(zip(header, cells))
            rows.setdefault(r["volume"].split()[0], []).append(r)
    return rows, gl


def num(r, key):
    try:
        return float(r[key])
    except (KeyError, ValueError):
        return None


def read_peer(d, grid, m):
    p = os.path.join(d, "%s_%s.json" % (grid, m))
    if not os.path.exists(p):
        return None
    with open(p) as f:
        j = json.load(f)
    rc = None
    rcp = os.path.join(d, "%s_%s.rc" % (grid, m))
    if os.path.exists(rcp):
        rc = open(rcp).read().strip()
    if rc in ("124", "137") and j.get("status") != "ok":
        j["status"] = "killed at the case time-out"
    elif rc not in (None, "0") and j.get("status") != "ok":
        j["status"] = "error rc=%s" % rc
    return j


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ours", required=True)
    ap.add_argument("--peers-results", required=True)
    ap.add_argument("--grids", nargs="*", default=GRIDS)
    ap.add_argument("--mappers", nargs="*", default=MAPPERS)
    args = ap.parse_args()

    ours, our_gl = read_ours(args.ours)
    if not ours:
        sys.exit("side_by_side: no --pvd table in %s" % args.ours)
    hdr = ["grid", "renderer", "setup s", "first s", "frame s", "frames/s", "new step s", "grid extent",
           "sample distance", "peer/warpvis frame", "peer/warpvis step", "peer/warpvis frame (matched)"]
    out = ["| " + " | ".join(hdr) + " |", "|" + "---|" * len(hdr)]
    peer_gl = set()
    for grid in args.grids:
        mine = ours.get(grid, [])
        dims = mine[0]["volume"].split()[1] if mine else ""
        name = ("%s %s" % (grid, dims)).strip()

        def pick(mode, budget, camera, half_voxel=False):
            for r in mine:
                if (r["mode"], r["budget"], r["camera"]) == (mode, budget, camera) and \
                        ("half voxel" in r["sample distance"]) == half_voxel:
                    return r
            return None

        ref = pick("raycast", "256^3", "sphere")
        matched = pick("raycast", "256^3", "grid", True)
        ref_frame, ref_step = (num(ref, "frame s"), num(ref, "new step s")) if ref else (None, None)
        matched_frame = num(matched, "frame s") if matched else None
        order = [("raycast", "128^3", "sphere", False), ("raycast", "256^3", "sphere", False),
                 ("raycast", "256^3", "grid", False), ("raycast", "256^3", "grid", True),
                 ("resampled(256)", "128^3", "sphere", False), ("resampled(256)", "256^3", "sphere", False)]
        for mode, budget, camera, half in order:
            r = pick(mode, budget, camera, half)
            if r is None:
                continue
            what = "warpvis %s, warp %s budget (%s)" % (mode, budget, r["warp"])
            if camera == "grid":
                what += ", grid-fit camera"
            if half:
                what += ", half-voxel step"
            if r is ref:
                what = "**" + what + "** (reference)"
            elif r is matched:
                what = "*" + what + "* (matched)"
            out.append("| " + " | ".join([
                name, what, fmt(num(r, "warp build s")), fmt(num(r, "first s")), fmt(num(r, "frame s")),
                fmt(num(r, "frames/s"), 2), fmt(num(r, "new step s")), r["grid extent"],
                r["sample distance"].split(" (")[0], "-", "-", "-"]) + " |")
        if not mine:
            out.append("| %s | warpvis | - | - | - | - | - | - | - | - | - | - |" % name)
        for m in args.mappers:
            j = read_peer(args.peers_results, grid, m)
            if j is None:
                continue
            for g in j.get("gl", []):
                peer_gl.add(g)
            status = j.get("status", "?")
            frame, step = j.get("median_frame_s"), j.get("update_s")
            if m.startswith(("gpu", "fp")) and j.get("spacing"):
                sd = "%.4g (half voxel)" % (0.5 * min(j["spacing"]))
            elif m in ("pt", "bunyk", "zsweep"):
                sd = "exact per tet"
            else:
                sd = "auto"
            label = peer_label(m)
            if status != "ok":
                label += " (%s)" % status
            out.append("| " + " | ".join([
                name, label, fmt(j.get("setup_s")), fmt(j.get("first_frame_s")), fmt(frame),
                fmt(j.get("fps"), 2), fmt(step), "0.95", sd, ratio(frame, ref_frame), ratio(step, ref_step),
                ratio(frame, matched_frame)]) + " |")
    if our_gl:
        print("warpvis: EGL, %s" % our_gl)
    if peer_gl:
        print("VTK peers: GLX under Xvfb, %s" % "; ".join(sorted(peer_gl)))
    print()
    print("\n".join(out))


if __name__ == "__main__":
    main()
