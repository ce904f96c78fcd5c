#!/usr/bin/env python3
"""Open the `airship validate --out DIR` report in headless Chromium and check that it renders.

    python3 tests/html/check_report.py DIR/validation.html [--screenshot OUT.png] [--chromium PATH]

Checks (standard library only):
1. the page loads with no console messages and no uncaught errors: Chromium's log on stderr
   (--enable-logging=stderr --v=0) prints every console message as "CONSOLE(line)"; the report
   has no scripts, so any console message, and any "Uncaught", is a failure. A negative control
   (a page that logs a console error) is run first to show the log would catch one;
2. the screenshot (1280 x 4000) is not blank: enough non-white pixels, and enough strongly
   coloured pixels (the plots' lines, markers and bars; the table's verdict colours are pale) that
   the inline SVG plots rendered.
Exit status 0 if every check holds, 1 otherwise.
"""

import argparse
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

WINDOW = (1280, 4000)


def find_chromium(explicit):
    for c in [explicit, "chromium", "chromium-browser", "google-chrome"]:
        if c and shutil.which(c):
            return shutil.which(c)
    sys.exit("check_report: no chromium found (Debian: apt-get install chromium)")


def run_chromium(chromium, page, png):
    profile = tempfile.mkdtemp(prefix="chromium-profile-")
    try:
        cmd = [
            chromium,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            f"--user-data-dir={profile}",
            "--enable-logging=stderr",
            "--v=0",
            f"--screenshot={png}",
            f"--window-size={WINDOW[0]},{WINDOW[1]}",
            "file://" + os.path.abspath(page),
        ]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        return r.returncode, r.stderr
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def console_problems(log):
    return [
        line.strip()
        for line in log.splitlines()
        if "CONSOLE(" in line or "Uncaught" in line
    ]


def read_png(path):
    """Decode an 8-bit, non-interlaced RGB or RGBA PNG: (width, height, channels, rows)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, head = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    w, h, depth, ctype, _, _, interlace = head
    if depth != 8 or ctype not in (2, 6) or interlace:
        raise ValueError(f"unsupported PNG (depth {depth}, colour type {ctype})")
    ch = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * ch
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(h):
        ft = raw[i]
        line = bytearray(raw[i + 1 : i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - ch] if x >= ch else 0
            b = prev[x]
            c = prev[x - ch] if x >= ch else 0
            if ft == 1:
                line[x] = (line[x] + a) & 255
            elif ft == 2:
                line[x] = (line[x] + b) & 255
            elif ft == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, ch, rows


def pixel_counts(path):
    w, h, ch, rows = read_png(path)
    non_white = coloured = 0
    for row in rows:
        for x in range(0, w * ch, ch):
            r, g, b = row[x], row[x + 1], row[x + 2]
            if r < 245 or g < 245 or b < 245:
                non_white += 1
            if max(r, g, b) - min(r, g, b) > 100:
                coloured += 1
    return w, h, non_white, coloured


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("page")
    ap.add_argument("--screenshot", default=None)
    ap.add_argument("--chromium", default=None)
    a = ap.parse_args()
    chromium = find_chromium(a.chromium)
    failures = []

    # Negative control: a page that logs a console error must be caught by the log scan.
    with tempfile.TemporaryDirectory() as d:
        bad = os.path.join(d, "bad.html")
        with open(bad, "w") as f:
            f.write("<!DOCTYPE html><html><body><script>console.error('control');"
                    "undefined_function();</script></body></html>")
        _, log = run_chromium(chromium, bad, os.path.join(d, "bad.png"))
        if not console_problems(log):
            failures.append("the console-error scan does not see a page's console errors "
                            "(Chromium's log format changed?)")

    png = a.screenshot or os.path.join(tempfile.mkdtemp(), "validation.png")
    code, log = run_chromium(chromium, a.page, png)
    if code != 0 or not os.path.exists(png):
        failures.append(f"chromium exited with {code} and no screenshot:\n{log[-2000:]}")
    else:
        problems = console_problems(log)
        if problems:
            failures.append("console messages:\n  " + "\n  ".join(problems))
        w, h, non_white, coloured = pixel_counts(png)
        total = w * h
        print(f"screenshot {png}: {w}x{h}, non-white {non_white / total:.1%}, "
              f"strongly coloured {coloured} px")
        if (w, h) != WINDOW:
            failures.append(f"screenshot is {w}x{h}, expected {WINDOW[0]}x{WINDOW[1]}")
        if non_white < 0.05 * total:
            failures.append(f"screenshot nearly blank: {non_white / total:.1%} non-white")
        if coloured < 5000:
            failures.append(f"only {coloured} strongly coloured pixels: the plots did not render")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("report renders: no console errors, plots visible")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
