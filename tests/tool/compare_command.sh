#!/usr/bin/env bash
# `warpvis compare` prints RMSE/PSNR/max/differing for two PNGs (text or JSON), writes the
# difference image, exits 1 beyond --max-rmse / --min-psnr and 2 for files it cannot compare.
set -euo pipefail
warpvis=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# Tiny RGBA8 PNGs, written with Python's zlib and struct: FILE W H R,G,B,A [X,Y,R,G,B,A ...]
# fills the image with the first colour and then sets the listed pixels.
png() {
  /usr/bin/python3 - "$@" <<'EOF'
import struct, sys, zlib
path, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
fill = [int(v) for v in sys.argv[4].split(',')]
px = [[list(fill) for _ in range(w)] for _ in range(h)]
for spec in sys.argv[5:]:
    x, y, *rgba = [int(v) for v in spec.split(',')]
    px[y][x] = rgba
raw = b''.join(b'\0' + bytes(v for p in row for v in p) for row in px)
def chunk(kind, data):
    return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data))
with open(path, 'wb') as f:
    f.write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0))
            + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
EOF
}

png "$dir/a.png" 4 4 100,100,100,255
png "$dir/b.png" 4 4 100,100,100,255 2,1,100,110,100,255   # one channel of one pixel off by 10
png "$dir/alpha.png" 4 4 100,100,100,7                     # alpha differs only: ignored
png "$dir/small.png" 3 4 100,100,100,255
# |a - b| · 10: black but for (2,1), whose green is 100.
png "$dir/expected_diff.png" 4 4 0,0,0,255 2,1,0,100,0,255

expect_status() {  # STATUS COMMAND...: runs it, keeps stdout+stderr in $out, checks the status
  local want=$1
  shift
  set +e
  out=$("$@" 2>&1)
  local rc=$?
  set -e
  if [ "$rc" -ne "$want" ]; then
    echo "expected status $want, got $rc: $*"
    echo "$out"
    exit 1
  fi
}

# Identical (and alpha-only differences): infinite PSNR.
expect_status 0 "$warpvis" compare "$dir/a.png" "$dir/a.png"
grep -qx "rmse 0.000  psnr inf dB  max 0  differing 0/16 pixels" <<<"$out"
expect_status 0 "$warpvis" compare "$dir/a.png" "$dir/alpha.png"
grep -q "differing 0/16 pixels" <<<"$out"

# rmse = sqrt(10² / 48) = 1.443, psnr = 20·log10(255 / 1.443) = 44.9 dB.
expect_status 0 "$warpvis" compare "$dir/a.png" "$dir/b.png" --diff "$dir/diff.png" --gain 10
echo "$out"
grep -qx "rmse 1.443  psnr 44.9 dB  max 10  differing 1/16 pixels" <<<"$out"
grep -q "wrote $dir/diff.png" <<<"$out"
expect_status 0 "$warpvis" compare "$dir/diff.png" "$dir/expected_diff.png"
grep -q "differing 0/16 pixels" <<<"$out"

# Limits for scripts: 1 beyond them, 0 within.
expect_status 1 "$warpvis" compare "$dir/a.png" "$dir/b.png" --max-rmse 1
grep -q "above --max-rmse" <<<"$out"
expect_status 0 "$warpvis" compare "$dir/a.png" "$dir/b.png" --max-rmse 1.5
expect_status 1 "$warpvis" compare "$dir/a.png" "$dir/b.png" --min-psnr 45
grep -q "below --min-psnr" <<<"$out"
expect_status 0 "$warpvis" compare "$dir/a.png" "$dir/b.png" --min-psnr 44.5 --max-rmse 2
expect_status 0 "$warpvis" compare "$dir/a.png" "$dir/a.png" --min-psnr 1000 --max-rmse 0

# JSON: one object on stdout; psnr null when identical.
json=$("$warpvis" compare "$dir/a.png" "$dir/b.png" --json)
/usr/bin/python3 - "$json" <<'EOF'
import json, math, sys
j = json.loads(sys.argv[1])
assert (j['width'], j['height'], j['pixels'], j['pixelsDiffering'], j['maxError']) == (4, 4, 16, 1, 10), j
assert abs(j['rmse'] - math.sqrt(100 / 48)) < 1e-9, j
assert abs(j['psnr'] - 20 * math.log10(255 / math.sqrt(100 / 48))) < 1e-9, j
assert abs(j['meanAbsError'] - 10 / 48) < 1e-9, j
assert j['identical'] is False and j['withinLimits'] is True, j
EOF
json=$("$warpvis" compare "$dir/a.png" "$dir/a.png" --json --max-rmse 0)
/usr/bin/python3 -c 'import json, sys; j = json.loads(sys.argv[1]); assert j["psnr"] is None and j["identical"], j' "$json"

# Files it cannot compare: status 2 and a message naming the file.
expect_status 2 "$warpvis" compare "$dir/a.png" "$dir/small.png"
grep -q "warpvis compare: .*image sizes differ: 4x4 and 3x4" <<<"$out"
expect_status 2 "$warpvis" compare "$dir/a.png" "$dir/missing.png"
grep -q "warpvis compare: $dir/missing.png: cannot open" <<<"$out"
echo "not a png at all" >"$dir/text.png"
expect_status 2 "$warpvis" compare "$dir/text.png" "$dir/a.png"
grep -q "warpvis compare: $dir/text.png: not a PNG file" <<<"$out"
head -c 50 "$dir/b.png" >"$dir/cut.png"
expect_status 2 "$warpvis" compare "$dir/a.png" "$dir/cut.png"
grep -q "warpvis compare: $dir/cut.png: bad PNG" <<<"$out"
expect_status 2 "$warpvis" compare "$dir/a.png" "$dir/b.png" --gain 0
grep -q "gain must be a number above 0" <<<"$out"
expect_status 2 "$warpvis" compare "$dir/a.png" "$dir/b.png" --diff "$dir/no/such/folder/d.png"
grep -q "folder/d.png" <<<"$out"
echo ok
