#!/usr/bin/env bash
# Renders a sweep's report.html in headless Chromium, saves a screenshot, and fails when the
# page came out blank (almost every pixel one colour) or Chromium could not render it.
#
#   scripts/check-report.sh sweep-out/report.html [screenshot.png]
#
# Installs Debian's chromium when it is missing (as root, apt-get). Chromium runs with the
# flags this machine's closed network needs, in a fresh profile directory.
set -euo pipefail

report="${1:?usage: scripts/check-report.sh DIR/report.html [SCREENSHOT.png]}"
shot="${2:-${report%.html}.png}"
[ -f "$report" ] || { echo "check-report: no such file: $report" >&2; exit 2; }

if ! command -v chromium >/dev/null 2>&1; then
    echo "check-report: installing Debian's chromium" >&2
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi

profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
rm -f "$shot"
timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --hide-scrollbars --window-size=1280,2000 \
    --screenshot="$(realpath -m "$shot")" "file://$(realpath "$report")" \
    >"$profile/chromium.log" 2>&1 || {
    echo "check-report: chromium failed:" >&2
    tail -20 "$profile/chromium.log" >&2
    exit 1
}
[ -s "$shot" ] || { echo "check-report: chromium wrote no screenshot" >&2; exit 1; }

# Decode the PNG (8-bit RGB/RGBA, as Chromium writes it) with the standard library only and
# count the pixels that differ from the page background.
python3 - "$shot" <<'PY'
import struct, sys, zlib

path = sys.argv[1]
data = open(path, "rb").read()
if data[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit(f"check-report: {path} is not a PNG")
pos, idat, ihdr = 8, b"", None
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        ihdr = struct.unpack(">IIBBBBB", body)
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
w, h, depth, ctype, _, _, interlace = ihdr
if depth != 8 or ctype not in (2, 6) or interlace:
    sys.exit(f"check-report: unsupported PNG layout (depth {depth}, colour type {ctype})")
bpp = 3 if ctype == 2 else 4
raw = zlib.decompress(idat)
stride = w * bpp
prev = bytearray(stride)
counts = {}
for y in range(h):
    f = raw[y * (stride + 1)]
    line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b = prev[i]
        c = prev[i - bpp] if i >= bpp else 0
        if f == 1:
            line[i] = (line[i] + a) & 255
        elif f == 2:
            line[i] = (line[i] + b) & 255
        elif f == 3:
            line[i] = (line[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    prev = line
    for x in range(0, stride, bpp * 4):  # every 4th pixel is plenty
        px = bytes(line[x:x + 3])
        counts[px] = counts.get(px, 0) + 1
total = sum(counts.values())
background, most = max(counts.items(), key=lambda kv: kv[1])
other = 1 - most / total
print(f"check-report: {path}: {w}x{h}, {len(counts)} colours, "
      f"{other:.1%} of the pixels differ from the background {background.hex()}")
if other < 0.02 or len(counts) < 8:
    sys.exit("check-report: the page rendered blank")
PY
echo "check-report: ok ($shot)"
