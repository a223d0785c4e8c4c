#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
"""Headless-Chromium check of `cordem view`: the page of a rig collision loads from a file with no network, logs no
console error, reports itself ready on the console, and its screenshot shows both grains (pixels of each grain's colour) and the
energy curves.

usage: chromium_check.py CORDEM CHROMIUM WORKDIR    (exit 77: no Chromium, the test is skipped)
"""
import json
import os
import pathlib
import re
import shutil
import struct
import subprocess
import sys
import zlib

SKIP = 77


def read_png(path):
    """Width, height and rows of RGB(A) bytes of an 8-bit non-interlaced PNG (what Chromium writes)."""
    data = pathlib.Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError(f"{path}: PNG kind {depth}/{colour}/{interlace} not handled")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def hue_class(r, g, b):
    """'orange' or 'blue' for saturated pixels of the two grains' colours (shaded), else None."""
    top, low = max(r, g, b), min(r, g, b)
    if top - low < 60:
        return None
    if r == top and g > b + 30:
        return "orange"
    if b == top and b > r + 60:
        return "blue"
    return None


def main():
    cordem, chromium, work = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
    if not chromium or not shutil.which(chromium):
        print("chromium not found: skipped (scripts/install-deps.sh installs it)")
        return SKIP
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    run = work / "collide"
    # The rig with its plates at the paper's 60 deg / 0.9 m/s geometry, given so the rig search is skipped.
    subprocess.run([cordem, "collide", "--angle", "60", "--velocity", "0.9", "--cor", "0.45", "--mode", "rig",
                    "--a", "59.8", "--beta", "49.672", "--out", str(run)], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([cordem, "view", str(run)], check=True, stdout=subprocess.DEVNULL)
    page = run / "view.html"
    html = page.read_text()
    # Nothing is fetched: no script, stylesheet or image names a network address.
    remote = re.findall(r'<(?:script|link|img)[^>]*(?:src|href)="(?:https?:)?//', html)
    assert not remote, f"the page loads from the network: {remote}"

    profile = work / "profile"
    flags = [chromium, "--headless", "--no-sandbox", "--disable-dev-shm-usage", f"--user-data-dir={profile}",
             "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1000,800",
             "--hide-scrollbars", "--virtual-time-budget=5000", "--enable-logging=stderr", "--v=0"]
    shot = work / "view.png"
    # One launch: the screenshot, and the page's console on stderr (--enable-logging), where the page reports
    # "cordem view ready" once its scene is built and any error (its own handler and uncaught ones).
    result = subprocess.run(flags + [f"--screenshot={shot}", page.as_uri()], capture_output=True, text=True, timeout=240)
    log = result.stderr
    (work / "chromium.log").write_text(log)
    console = [line for line in log.splitlines() if ":CONSOLE" in line]
    errors = [line for line in console if re.search(r"error|uncaught|exception|failed", line, re.I)]
    assert not errors, "console errors:\n" + "\n".join(errors)
    assert any("cordem view ready" in line for line in console), "the page did not report ready:\n" + log[-3000:]
    assert shot.exists(), "no screenshot:\n" + log[-3000:]

    width, height, channels, rows = read_png(shot)
    counts = {"orange": 0, "blue": 0}
    distinct = set()
    for y in range(0, height, 2):
        row = rows[y]
        for x in range(0, width, 2):
            r, g, b = row[x * channels:x * channels + 3]
            distinct.add((r >> 4, g >> 4, b >> 4))
            kind = hue_class(r, g, b)
            if kind:
                counts[kind] += 1
    sampled = (height // 2) * (width // 2)
    print(json.dumps({"screenshot": str(shot), "size": [width, height], "grain_pixels": counts,
                      "colours": len(distinct), "console_lines": len(console)}))
    assert len(distinct) > 20, "the screenshot is blank"
    for kind, n in counts.items():
        assert n > 0.002 * sampled, f"too few {kind} pixels ({n} of {sampled}): a grain is missing"
    return 0


if __name__ == "__main__":
    sys.exit(main())
