#!/usr/bin/env python3
"""gyroctl report, watch --json and wait-converged end to end: the real gyroctl against
the shipped gyrod on its simulator (socket and journal in a private directory).

A gyro measurement is started and followed (watch --json shows gyrod's HISTORY,
wait-converged returns 0 once "you may stop"), stopped, and reported through gyrod (the
JOURNAL request). Then gyrod is stopped, its state directory copied ("the office
laptop") and the report drawn offline from the copy, with the SVG and PNG figures, and
a measurement set's report. Checked: the PDF's text (pdftotext) holds the result's
numbers exactly as `gyroctl results` shows them; every page rasterised (pdftoppm) is not
blank; every figure's plot area holds drawn data; the SVGs parse.

usage: gyroctl_report_test.py GYROCTL GYROD SOURCE_DIR
"""
import json
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
import zlib

GYROCTL, GYROD, SOURCE_DIR = sys.argv[1], sys.argv[2], sys.argv[3]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


def gyroctl(*args, timeout=120):
    p = subprocess.run([GYROCTL, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def read_png(path):
    """RGB rows of an 8-bit PNG (colour type 2 or 6), without any library."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6), (path, depth, ctype)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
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
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def ink(width, height, bpp, rows, x0, y0, x1, y1):
    """Fraction of dark pixels in the box [x0, x1) x [y0, y1)."""
    dark = total = 0
    for y in range(max(0, y0), min(height, y1)):
        row = rows[y]
        for x in range(max(0, x0), min(width, x1)):
            r, g, b = row[x * bpp], row[x * bpp + 1], row[x * bpp + 2]
            dark += (r + g + b) < 600
            total += 1
    return dark / total if total else 0.0


def read_ppm(path):
    data = open(path, "rb").read()
    parts = data.split(maxsplit=4)
    assert parts[0] == b"P6", path
    width, height = int(parts[1]), int(parts[2])
    return width, height, parts[4][:width * height * 3]


tmp = tempfile.mkdtemp(prefix="gyroctl-report-test.")
sock = os.path.join(tmp, "run", "gyrod.sock")
state = os.path.join(tmp, "state")
daemon = None
try:
    os.makedirs(os.path.dirname(sock), mode=0o750)
    os.chmod(os.path.dirname(sock), 0o750)
    config = os.path.join(tmp, "gyrod.toml")
    with open(config, "w") as f:
        f.write(f'[socket]\npath = "{sock}"\n[journal]\ndirectory = "{state}"\nfsync_interval_s = 0.2\n'
                '[source]\nuri = "sim"\n[sim]\nspeed = 25\nseed = 7\n[measurement]\nautostart = false\n'
                '[site]\nlatitude_deg = 50.92\n')
    daemon = subprocess.Popen([GYROD, "--config", config], stdout=subprocess.DEVNULL,
                              stderr=open(os.path.join(tmp, "gyrod.err"), "w"))
    deadline = time.monotonic() + 20
    while not os.path.exists(sock) and time.monotonic() < deadline and daemon.poll() is None:
        time.sleep(0.05)
    if not os.path.exists(sock):
        print(open(os.path.join(tmp, "gyrod.err")).read(), file=sys.stderr)
        raise SystemExit("gyrod did not create its socket")

    # The new subcommands' --help teaches, with examples; bad arguments exit 2.
    for sub in ["report", "wait-converged"]:
        rc, out, _ = gyroctl(sub, "--help")
        check(rc == 0 and "Examples:" in out and f"gyroctl {sub}" in out, f"{sub} --help has no examples")
    rc, _, err = gyroctl("report", "--socket", sock)
    check(rc == 2 and "ID" in err, f"report without ids: exit {rc}: {err!r}")
    rc, _, err = gyroctl("wait-converged", "--timeout", "-1", "--socket", sock)
    check(rc == 2 and "wait-converged --help" in err, f"wait-converged --timeout -1: exit {rc}: {err!r}")

    # wait-converged without a measurement: exit 4, said why.
    rc, _, err = gyroctl("wait-converged", "--timeout", "5", "--socket", sock)
    check(rc == 4 and "no measurement" in err, f"wait-converged while idle: exit {rc}: {err!r}")

    rc, out, err = gyroctl("start", "gyro", "--alpha-s", "307.2", "--note", "setting 1", "--json", "--socket", sock)
    check(rc == 0, f"start: exit {rc}: {err}")
    mid = json.loads(out).get("id", "") if rc == 0 else ""

    # A short timeout passes first: exit 3.
    rc, _, err = gyroctl("wait-converged", "--timeout", "0.5", "--socket", sock)
    check(rc == 3 and "not converged" in err, f"wait-converged --timeout 0.5: exit {rc}: {err!r}")

    time.sleep(4)  # some swing for HISTORY
    rc, out, err = gyroctl("watch", "--json", "--count", "2", "--socket", sock, timeout=30)
    records = [json.loads(l) for l in out.splitlines() if l.strip()]
    classes = [r.get("class") for r in records]
    check(rc == 0 and classes[:2] == ["VERSION", "STATUS"], f"watch --json: exit {rc}: {classes} {err}")
    history = next((r for r in records if r.get("class") == "HISTORY"), {})
    check(history.get("id") == mid and history.get("running") is True and len(history.get("t", [])) > 20,
          f"watch --json: no HISTORY of the running measurement: {str(history)[:300]}")
    check(classes.count("FRAME") == 2, f"watch --json --count 2: {classes}")

    rc, out, err = gyroctl("wait-converged", "--timeout", "120", "--socket", sock, timeout=150)
    check(rc == 0 and "you may stop" in out and mid in out, f"wait-converged: exit {rc}: {out!r} {err!r}")

    rc, out, err = gyroctl("stop", "--z", "42.3456", "--socket", sock)
    check(rc == 0, f"stop: exit {rc}: {err}")
    rc, table, err = gyroctl("results", "--socket", sock)
    check(rc == 0 and mid in table, f"results: exit {rc}: {table!r} {err}")
    header, row = table.splitlines()[0], next((l for l in table.splitlines() if l.startswith(mid)), "")
    # The cells of the result's row, cut at the header's column starts.
    starts = [header.index(h) for h in ["id", "kind", "end", "duration", "frames (lost)", "mean [incr]",
                                        "period [s]", "alpha_s [gon]", "z [gon]", "note"]]
    cells = [row[a:b].strip() for a, b in zip(starts, starts[1:] + [len(row)])]
    print("results row:", cells)

    through = os.path.join(tmp, "through.pdf")
    t0 = time.monotonic()
    rc, out, err = gyroctl("report", mid, "-o", through, "--socket", sock)
    check(rc == 0 and os.path.exists(through), f"report through gyrod: exit {rc}: {out!r} {err!r}")
    print(f"report through gyrod: {time.monotonic() - t0:.2f} s, {os.path.getsize(through) if os.path.exists(through) else 0} bytes")

    daemon.send_signal(signal.SIGTERM)
    daemon.wait(timeout=30)
    daemon = None

    # --- Offline: a copy of the state directory, no gyrod anywhere.
    laptop = os.path.join(tmp, "laptop-copy")
    shutil.copytree(state, laptop, ignore=shutil.ignore_patterns("recordings", "snapshots"))
    offline = os.path.join(tmp, "offline.pdf")
    svg_dir, png_dir = os.path.join(tmp, "svg"), os.path.join(tmp, "png")
    rc, out, err = gyroctl("report", "--journal", laptop, mid, "-o", offline, "--svg", svg_dir, "--png", png_dir,
                           "--dpi", "72", "--socket", os.path.join(tmp, "no-gyrod.sock"))
    check(rc == 0 and os.path.exists(offline), f"report offline: exit {rc}: {out!r} {err!r}")
    rc2, _, err2 = gyroctl("report", "--journal", laptop, mid, "-o", offline)
    check(rc2 == 2 and "--force" in err2, f"report over an existing PDF: exit {rc2}: {err2!r}")
    rc2, _, err2 = gyroctl("report", "--journal", laptop, "20990101-000000-gyro", "-o", offline + "2")
    check(rc2 == 2 and "20990101-000000-gyro" in err2, f"report of an unknown id: exit {rc2}: {err2!r}")

    for pdf in [through, offline]:
        text = subprocess.run(["pdftotext", "-layout", pdf, "-"], capture_output=True, text=True).stdout
        for name, cell in zip(["id", "kind", "end", "duration", "frames (lost)", "mean", "period", "alpha_s", "z"],
                              cells):
            check(cell and cell in text, f"{os.path.basename(pdf)}: {name} {cell!r} as results shows it is not in the text")
        check("setting 1" in text, f"{os.path.basename(pdf)}: the note is not in the text")
        pages = subprocess.run(["pdfinfo", pdf], capture_output=True, text=True).stdout
        check(re.search(r"^Pages:\s+2$", pages, re.M), f"{os.path.basename(pdf)}: not 2 pages: {pages}")
        raster = os.path.join(tmp, os.path.basename(pdf) + "-page")
        subprocess.run(["pdftoppm", "-r", "40", pdf, raster], check=True)
        shots = sorted(p for p in os.listdir(tmp) if p.startswith(os.path.basename(raster)))
        check(len(shots) == 2, f"pdftoppm {pdf}: {shots}")
        for shot in shots:
            w, h, pixels = read_ppm(os.path.join(tmp, shot))
            dark = sum(1 for i in range(0, len(pixels), 3) if pixels[i] + pixels[i + 1] + pixels[i + 2] < 600)
            check(dark / (w * h) > 0.01, f"{shot}: blank ({dark} dark pixels of {w * h})")

    svgs = sorted(os.listdir(svg_dir)) if os.path.isdir(svg_dir) else []
    check(len(svgs) == 7, f"--svg: {svgs}")  # 5 figures, 2 pages
    for s in svgs:
        try:
            root = ET.parse(os.path.join(svg_dir, s)).getroot()
            check(root.tag.endswith("svg"), f"{s}: root {root.tag}")
        except ET.ParseError as e:
            check(False, f"{s} does not parse: {e}")
    pngs = sorted(p for p in os.listdir(png_dir) if not "-page-" in p) if os.path.isdir(png_dir) else []
    check(len(pngs) == 5, f"--png figures: {pngs}")
    for p in pngs:
        w, h, bpp, rows = read_png(os.path.join(png_dir, p))
        # At 72 dpi a point is a pixel; the figure's outer box is inset 4 pt; its data area
        # is 48 pt from the left, 6 from the right, 13 from the top, 22 from the bottom.
        fraction = ink(w, h, bpp, rows, 4 + 48 + 3, 4 + 13 + 2, w - 4 - 6 - 2, h - 4 - 22 - 2)
        check(fraction > 0.01, f"{p}: the plot area holds no drawn data ({fraction:.4f})")

    # --- A measurement set: the paper's Table 3 with this result as the first setting.
    example = json.load(open(os.path.join(SOURCE_DIR, "docs", "examples", "north-table3.json")))
    example["meta"] = {"sources": {"gyro1": mid, "tape_zero": "20990101-000000-tape-zero"}}
    set_file = os.path.join(tmp, "station12.json")
    json.dump(example, open(set_file, "w"))
    set_pdf = os.path.join(tmp, "station12.pdf")
    rc, out, err = gyroctl("report", "--journal", laptop, "--set", set_file, "-o", set_pdf)
    check(rc == 0 and os.path.exists(set_pdf), f"report --set: exit {rc}: {out!r} {err!r}")
    check("tape_zero" in err, f"report --set: the missing journal is not named: {err!r}")
    _, north, _ = gyroctl("north", set_file)
    text = subprocess.run(["pdftotext", "-layout", set_pdf, "-"], capture_output=True, text=True).stdout
    w_line = next((l for l in north.splitlines() if l.strip().startswith("W = Z - alpha_K")), "")
    w_value, w_sigma = w_line.split()[-3], w_line.split()[-2]
    for what in [w_value, w_sigma, "135.23363", mid, "0.58512", "alpha_s1", "49.8 %"]:
        check(what in text, f"set report: {what!r} not in its text")
    pages = subprocess.run(["pdfinfo", set_pdf], capture_output=True, text=True).stdout
    check(re.search(r"^Pages:\s+4$", pages, re.M), f"set report: not 2 set pages + 2 of the measurement: {pages}")
finally:
    if daemon is not None:
        daemon.send_signal(signal.SIGTERM)
        try:
            daemon.wait(timeout=30)
        except subprocess.TimeoutExpired:
            daemon.kill()
    shutil.rmtree(tmp, ignore_errors=True)

if failures:
    print(f"{len(failures)} failed", file=sys.stderr)
    sys.exit(1)
print("gyroctl report end to end: all checks passed")
