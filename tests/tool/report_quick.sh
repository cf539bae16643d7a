#!/usr/bin/env bash
# `warpvis report --quick` runs the whole report pipeline on a small synthetic volume: the
# Markdown, CSV and SVG exist and are well-formed (CSV header and one row per configuration,
# the SVG parses as XML and marks the Pareto front), and an unknown dataset fails with status 1.
# A multi-block dataset is measured as one volume of all its zones (a closed O-grid split at its
# seam): raycast and slice rows with pooled errors, no probe or resampled rows; --zones picks.
set -euo pipefail
warpvis=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
start=$SECONDS
out=$("$warpvis" report --quick --threads 2 -o "$dir/out" 2>&1)
echo "$out"
echo "report --quick took $((SECONDS - start)) s"
for f in report.md report.csv report.svg README-section.md; do [ -s "$dir/out/$f" ]; done
md=$dir/out/report.md csv=$dir/out/report.csv svg=$dir/out/report.svg
grep -q "^# warpvis report" "$md"
grep -q "Renderer (EGL): " "$md"
grep -q "Machine: " "$md"
grep -q "^## Pareto front per volume" "$md"
grep -q "^## Device interpolation error" "$md"
grep -q "^| mode | warp / lattice |" "$md"
head -1 "$csv" | grep -q "^volume,paper_model,grid,pieces,mode,warp_res,method,precision,"
# --quick: trilinear x (rgba16, rgba32f) raycast, one slice, one resampled lattice = 4 rows.
[ "$(tail -n +2 "$csv" | wc -l)" -eq 4 ]
[ "$(tail -n +2 "$csv" | grep -c ',raycast,')" -eq 2 ]
[ "$(tail -n +2 "$csv" | grep -c ',slice,')" -eq 1 ]
[ "$(tail -n +2 "$csv" | grep -c ',resampled,')" -eq 1 ]
python3 - "$csv" "$svg" <<'PY'
import csv, math, sys, xml.etree.ElementTree as ET
rows = list(csv.DictReader(open(sys.argv[1])))
cols = len(open(sys.argv[1]).readline().split(','))
for r in rows:
    assert len(r) == cols, r
    for k in ('frame_s', 'rmse', 'bytes_per_step'):
        assert r[k] != '' and math.isfinite(float(r[k])) and float(r[k]) >= 0, (k, r)
    if r['mode'] != 'resampled':
        for k in ('err_mean_pct', 'probe_hw_mean_pct', 'probe_manual_mean_pct'):
            assert r[k] != '' and float(r[k]) >= 0, (k, r)
assert any(r['pareto'] == '1' for r in rows), 'no configuration on the Pareto front'
root = ET.parse(sys.argv[2]).getroot()
assert root.tag.endswith('svg'), root.tag
ns = '{http://www.w3.org/2000/svg}'
assert root.findall(f'.//{ns}polyline[@class="pareto-front"]'), 'Pareto front polyline missing'
assert len(root.findall(f'.//{ns}circle[@class="pareto-point"]')) == sum(r['pareto'] == '1' for r in rows)
print('report files well-formed:', len(rows), 'rows')
PY
# Several zones: a 2-block shell, and the cylinder O-grid's two seam pieces.
"$warpvis" make-grid shell --dims 24x20x12 --blocks 2x1x1 --steps 3 -o "$dir/blocks" >/dev/null
"$warpvis" make-grid cylinder --dims 32x16x8 --steps 3 -o "$dir/cyl" >/dev/null
out=$("$warpvis" report "$dir/blocks/shell.json" "$dir/cyl/cylinder.json" --quick --threads 2 -o "$dir/zones" 2>&1)
echo "$out"
grep -q "2 zone(s) as 2 pieces" <<<"$out"
grep -q "closes on itself .*: split into 2 pieces" <<<"$out"
python3 - "$dir/zones/report.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
blocks = [r for r in rows if r['grid'] == '2 zones']
assert len(blocks) == 6, rows  # two budgets x (rgba16 raycast + slice, rgba32f raycast)
assert all(r['pieces'] == '2' for r in blocks), blocks
cyl = [r for r in rows if r['pieces'] == '2' and r['grid'] != '2 zones']
assert cyl and all(r['mode'] != 'resampled' and r['probe_hw_mean_pct'] == '' for r in rows if r['pieces'] == '2')
for r in rows:
    for k in ('rmse', 'frame_s', 'err_mean_pct', 'err_p99_pct'):
        assert r[k] != '' and math.isfinite(float(r[k])) and float(r[k]) >= 0, (k, r)
    assert float(r['err_mean_pct']) <= float(r['err_max_pct']), r
# The finer budget is the more accurate warp.
for grid in ('2 zones',):
    g = [r for r in rows if r['grid'] == grid and r['mode'] == 'raycast' and r['precision'] == 'rgba32f']
    assert float(g[1]['err_mean_pct']) < float(g[0]['err_mean_pct']), g
print('multi-zone rows well-formed:', len(rows))
PY
out=$("$warpvis" report "$dir/blocks/shell.json" --zones 1 --quick --threads 2 -o "$dir/one" 2>&1)
[ "$(tail -n +2 "$dir/one/report.csv" | grep -c ',resampled,')" -eq 1 ]
# Bad options.
set +e
"$warpvis" report nosuchvolume --quick -o "$dir/bad" >/dev/null 2>&1
rc=$?
set -e
[ "$rc" -eq 1 ]
set +e
msg=$("$warpvis" report "$dir/blocks/shell.json" --zones 2 --quick -o "$dir/bad" 2>&1)
rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "'2' names a zone the dataset does not have" <<<"$msg"
