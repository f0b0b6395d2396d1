#!/usr/bin/env python3
"""Helpers of scripts/report_test.sh (standard library only).

    report_check.py --serve DIR --port-file FILE   # serve DIR on 127.0.0.1 (a free port,
                                                   # written to FILE), with /check.html
    report_check.py --screenshot PNG               # exit 1 if the screenshot shows no figure

/check.html?page=P loads P in a frame of the same origin and, once it has loaded, writes
`REPORT-CHECK ok images=N` into its own DOM when the page has a figures section and N > 0
images, every one decoded (`naturalWidth > 0`), else `REPORT-CHECK failed ...` (Chromium's
--dump-dom prints it), and scrolls the frame to the figures (for --screenshot).

A screenshot shows a figure when at least 0.2 % of its pixels are coloured (channels
differing by more than 60 of 255: the plotted curves, markers and fills; text, tables and
rules are grey). Measured on 1280 x 1600 screenshots: a blank page and the report's text and
tables 0.0 %, line charts of one-axis studies and an optimization's 0.4-0.6 %, the scatter
panels of a Monte Carlo study 11 %.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import struct
import sys
import zlib
from pathlib import Path

CHECK_PAGE = b"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>report check</title></head>
<body style="margin:0"><p id="out">pending</p>
<iframe id="f" style="width:1260px;height:1500px;border:0"></iframe>
<script>
const page = new URLSearchParams(location.search).get("page");
const f = document.getElementById("f");
f.onload = () => {
  const d = f.contentDocument;
  const imgs = Array.from(d.images);
  const broken = imgs.filter(i => !i.complete || i.naturalWidth === 0).length;
  const ok = imgs.length > 0 && broken === 0 && d.getElementById("figures") !== null;
  document.getElementById("out").textContent =
    "REPORT-CHECK " + (ok ? "ok" : "failed") + " images=" + imgs.length + " broken=" + broken;
  const figures = d.getElementById("figures");
  if (figures) f.contentWindow.scrollTo(0, figures.offsetTop);
};
f.src = page;
</script></body></html>
"""


class Handler(http.server.SimpleHTTPRequestHandler):
    def do_GET(self):
        if self.path.startswith("/check.html"):
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(CHECK_PAGE)))
            self.end_headers()
            self.wfile.write(CHECK_PAGE)
        else:
            super().do_GET()

    def log_message(self, *args):
        pass


def serve(root: str, port_file: str) -> None:
    handler = functools.partial(Handler, directory=root)
    with http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler) as httpd:
        Path(port_file).write_text(str(httpd.server_address[1]))
        httpd.serve_forever()


def png_pixels(path: str):
    """Width, height, channels and the unfiltered rows of an 8-bit RGB or RGBA PNG."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat, head = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, color = head[0], head[1], head[2], head[3]
    assert depth == 8 and color in (2, 6), f"{path}: {depth}-bit colour type {color}"
    ch = 3 if color == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * ch
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b = prev[i]
            c = prev[i - ch] if i >= ch else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append(line)
        prev = line
    return w, h, ch, rows


def check_screenshot(path: str) -> int:
    w, h, ch, rows = png_pixels(path)
    coloured = 0
    for line in rows:
        for x in range(0, w * ch, ch):
            r, g, b = line[x], line[x + 1], line[x + 2]
            if max(r, g, b) - min(r, g, b) > 60:
                coloured += 1
    share = coloured / (w * h)
    ok = share >= 0.002
    print(f"report_check: {path}: {w}x{h}, {100 * share:.1f} % coloured pixels: {'a figure' if ok else 'no figure'}")
    return 0 if ok else 1


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--serve")
    ap.add_argument("--port-file")
    ap.add_argument("--screenshot")
    a = ap.parse_args()
    if a.serve:
        serve(a.serve, a.port_file)
        return 0
    return check_screenshot(a.screenshot)


if __name__ == "__main__":
    sys.exit(main())
