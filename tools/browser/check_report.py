#!/usr/bin/env python3
"""The study's report.html checked in a real browser (headless Chromium).

Usage: check_report.py REPORT_HTML [SCREENSHOT_PNG]

Chromium loads the page from disk (it fetches nothing else: figures, style and script
are inline), dumps the DOM after the page's own check has run (`data-check` on <body>),
and takes a screenshot at 1280 x 900. The script fails (exit 1, naming what) unless:
- the browser logged no console error and the page caught no script error;
- every figure of the report is present as inline SVG (as many as the page embeds, and
  at least one);
- the summary's heading is above the fold (its top within the first screen);
- the tables are there, and the screenshot is not blank (it has ink: more than 2 % of
  its pixels are not white, in more than 10 colours).
It prints one line per check. Python standard library only; the PNG is decoded here.
"""
import html
import json
import pathlib
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib


def browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("check_report: no Chromium on PATH (Debian: apt-get install chromium)")


def run(exe, extra, url):
    args = [exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
            "--hide-scrollbars", "--window-size=1280,900", "--virtual-time-budget=10000",
            "--enable-logging=stderr", "--v=0", "--user-data-dir=" + tempfile.mkdtemp(prefix="rockfrag-chromium-"),
            *extra, url]
    return subprocess.run(args, capture_output=True, text=True, timeout=180)


def png_pixels(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA, non-interlaced PNG."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and color in (2, 6) and interlace == 0, f"PNG kind {depth}/{color}/{interlace}"
            bpp = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = width * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(height):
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
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    report = pathlib.Path(sys.argv[1]).resolve()
    shot = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else report.with_name("report_screenshot.png")
    exe = browser()
    url = report.as_uri()
    problems = []
    dom_run = run(exe, ["--dump-dom"], url)
    if dom_run.returncode != 0:
        sys.exit(f"check_report: Chromium failed ({dom_run.returncode}): {dom_run.stderr[-2000:]}")
    console = [l for l in dom_run.stderr.splitlines() if "CONSOLE" in l and ("rror" in l or "Uncaught" in l)]
    print(f"console errors: {len(console)}")
    problems += [f"console: {l}" for l in console]
    m = re.search(r'data-check="([^"]*)"', dom_run.stdout)
    if not m:
        sys.exit("check_report: the page's self-check did not run (no data-check on <body>)")
    check = json.loads(html.unescape(m.group(1)))
    print(f"page check: {check}")
    if check["errors"]:
        problems.append(f"script errors: {check['errors']}")
    if not (check["figures"] >= 1 and check["figures"] == check["expected_figures"]):
        problems.append(f"figures: {check['figures']} inline SVG, {check['expected_figures']} expected")
    if not check["summary_above_fold"]:
        problems.append(f"the summary starts at {check['summary_top']} px, below the fold ({check['viewport_height']} px)")
    if check["tables"] < 1:
        problems.append("no table")
    shot_run = run(exe, [f"--screenshot={shot}"], url)
    if shot_run.returncode != 0 or not shot.exists():
        problems.append(f"no screenshot ({shot_run.returncode}): {shot_run.stderr[-500:]}")
    else:
        w, h, rows = png_pixels(shot)
        pixels = [p for row in rows for p in row]
        ink = sum(1 for p in pixels if p != (255, 255, 255)) / len(pixels)
        colours = len(set(pixels))
        print(f"screenshot {shot}: {w} x {h}, {100 * ink:.1f} % ink, {colours} colours")
        if ink <= 0.02 or colours <= 10:
            problems.append(f"the screenshot is blank ({100 * ink:.1f} % ink, {colours} colours)")
    for p in problems:
        print(f"check_report: {p}", file=sys.stderr)
    print("report.html: " + ("FAILED" if problems else "ok in Chromium"))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
