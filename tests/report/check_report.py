#!/usr/bin/env python3
"""Acceptance check of an HTML job report (core/report/report_template.html filled by report_html).

    python3 tests/report/check_report.py REPORT.html SCREENSHOT.png [--expect-accuracy]

Opens the report in headless Chromium (software WebGL: ANGLE on SwiftShader) twice: once to dump
the DOM after the page's scripts ran, once to write SCREENSHOT.png. Then asserts that
  - the page finished (body data-status="ready"), <pre id="js-errors"> is empty and the console
    shows no uncaught error;
  - the plots (plot-angles, plot-folds, plot-energy, plot-distance and, with --expect-accuracy,
    plot-accuracy), the histograms (hist-input, hist-output), the canvas and the before/after
    buttons exist, and every chart has drawn marks;
  - the 3D view drew something: the page's own read-back of the WebGL canvas (#render-check)
    found at least 1 % of the pixels different from the clear colour;
  - the screenshot is a real picture: many distinct colours, and inside the canvas area a
    background plus at least 1 % of other pixels in several colours.
Only the Python standard library is used (the PNG is decoded with zlib). Exit status 0 on
success, 1 on a failed check, 2 when the check itself could not run (no Chromium, bad usage).
CHROMIUM in the environment overrides the browser binary.
"""

import argparse
import os
import pathlib
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from html.parser import HTMLParser

WINDOW = (1280, 2000)
TIMEOUT_S = 120
PLOTS = ["plot-angles", "plot-folds", "plot-energy", "plot-distance"]
HISTOGRAMS = ["hist-input", "hist-output"]
# Log-scale plots may legitimately have nothing to draw (e.g. a job without iterations, where
# every distance to the input is 0); the page then writes an explicit "no ... values" note.
MAY_BE_EMPTY = {"plot-energy", "plot-distance"}
MARK_TAGS = {"path", "polyline", "polygon", "rect", "circle", "line"}


class Failure(Exception):
    pass


# ------------------------------------------------------------------------------------ chromium

def find_chromium():
    for name in [os.environ.get("CHROMIUM"), "chromium", "chromium-browser", "google-chrome"]:
        if name:
            path = shutil.which(name)
            if path:
                return path
    return None


def chromium_flags(profile):
    return [
        "--headless=new", "--no-sandbox", "--disable-gpu-sandbox", "--no-first-run",
        "--no-default-browser-check", "--disable-extensions", "--disable-sync",
        "--disable-background-networking", "--disable-component-update", "--mute-audio",
        "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--hide-scrollbars", "--force-device-scale-factor=1",
        "--window-size=%d,%d" % WINDOW, "--virtual-time-budget=8000",
        "--enable-logging=stderr", "--v=0",
        "--user-data-dir=" + profile,
    ]


def run_chromium(chromium, extra, url, what):
    """Runs Chromium once; returns (stdout bytes, stderr text, seconds)."""
    profile = tempfile.mkdtemp(prefix="report-check-profile-")
    try:
        cmd = [chromium] + chromium_flags(profile) + extra + [url]
        t0 = time.monotonic()
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               stdin=subprocess.DEVNULL, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise Failure("chromium (%s) did not finish within %d s" % (what, TIMEOUT_S))
        dt = time.monotonic() - t0
        err = p.stderr.decode("utf-8", "replace")
        if p.returncode != 0:
            tail = "\n".join(err.strip().splitlines()[-15:])
            raise Failure("chromium (%s) exited with status %d:\n%s" % (what, p.returncode, tail))
        return p.stdout, err, dt
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def console_errors(stderr):
    """Uncaught exceptions the console printed (with --enable-logging=stderr)."""
    bad = []
    for line in stderr.splitlines():
        if "CONSOLE" in line and "Uncaught" in line:
            bad.append(line.strip())
    return bad


# ----------------------------------------------------------------------------------------- DOM

class DomScan(HTMLParser):
    """Collects elements by id, the text of #js-errors and the marks inside each <svg id=...>."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids = {}            # id -> (tag, attrs)
        self.body = None
        self.errors_text = None  # text of <pre id="js-errors">
        self._in_errors = False
        self._svg = []           # stack of svg ids (None for an svg without id)
        self.marks = {}          # svg id -> number of drawn marks (class "mark")
        self.shapes = {}         # svg id -> number of shape elements of any class
        self.nodata = {}         # svg id -> text of a "nodata" note
        self._nodata_open = None

    def _start(self, tag, attrs, closed):
        a = dict((k, v if v is not None else "") for k, v in attrs)
        if tag == "body":
            self.body = a
        if "id" in a:
            self.ids.setdefault(a["id"], (tag, a))
        if tag == "pre" and a.get("id") == "js-errors" and not closed:
            self._in_errors = True
            self.errors_text = ""
        owner = next((s for s in reversed(self._svg) if s), None)
        if tag == "svg":
            if not closed:
                self._svg.append(a.get("id") or owner)
            return
        if owner:
            classes = a.get("class", "").split()
            if tag in MARK_TAGS:
                self.shapes[owner] = self.shapes.get(owner, 0) + 1
                if "mark" in classes:
                    self.marks[owner] = self.marks.get(owner, 0) + 1
            if tag == "text" and "nodata" in classes and not closed:
                self._nodata_open = owner
                self.nodata[owner] = ""

    def handle_starttag(self, tag, attrs):
        self._start(tag, attrs, False)

    def handle_startendtag(self, tag, attrs):
        self._start(tag, attrs, True)

    def handle_endtag(self, tag):
        if tag == "pre" and self._in_errors:
            self._in_errors = False
        elif tag == "svg" and self._svg:
            self._svg.pop()
        elif tag == "text" and self._nodata_open:
            self._nodata_open = None

    def handle_data(self, data):
        if self._in_errors:
            self.errors_text += data
        if self._nodata_open:
            self.nodata[self._nodata_open] += data


def check_dom(dom, expect_accuracy, log):
    scan = DomScan()
    scan.feed(dom)
    scan.close()
    problems = []

    status = (scan.body or {}).get("data-status")
    if status != "ready":
        problems.append('body data-status is %r, expected "ready"' % status)
    else:
        log('body data-status = "ready"')

    if scan.errors_text is None:
        problems.append("<pre id=\"js-errors\"> is missing")
    elif scan.errors_text.strip():
        problems.append("js-errors is not empty:\n    " + scan.errors_text.strip().replace("\n", "\n    "))
    else:
        log("js-errors is empty")

    required = PLOTS + HISTOGRAMS + ["viewer", "show-input", "show-output", "render-check"]
    if expect_accuracy:
        required.append("plot-accuracy")
    missing = [i for i in required if i not in scan.ids]
    if missing:
        problems.append("missing elements: " + ", ".join("#" + m for m in missing))
    else:
        log("elements present: " + ", ".join("#" + i for i in required))
    if "viewer" in scan.ids and scan.ids["viewer"][0] != "canvas":
        problems.append("#viewer is a <%s>, expected a <canvas>" % scan.ids["viewer"][0])
    if not expect_accuracy:
        log("plot-accuracy " + ("present" if "plot-accuracy" in scan.ids else "absent (no reference)"))

    charts = PLOTS + HISTOGRAMS + (["plot-accuracy"] if expect_accuracy else [])
    summary = []
    for cid in charts:
        if cid not in scan.ids:
            continue
        if scan.ids[cid][0] != "svg":
            problems.append("#%s is a <%s>, expected an <svg>" % (cid, scan.ids[cid][0]))
            continue
        n = scan.marks.get(cid, 0)
        if n > 0:
            summary.append("%s %d" % (cid, n))
        elif cid in MAY_BE_EMPTY and cid in scan.nodata:
            summary.append("%s 0 (page says %r)" % (cid, scan.nodata[cid].strip()))
        else:
            problems.append("#%s has no drawn marks (%d shapes in all%s)" % (
                cid, scan.shapes.get(cid, 0),
                ", note: %r" % scan.nodata[cid].strip() if cid in scan.nodata else ""))
    if summary:
        log("drawn marks: " + ", ".join(summary))

    rect = None
    rc = scan.ids.get("render-check")
    if rc:
        a = rc[1]
        try:
            nonblank, total = int(a.get("data-nonblank", "")), int(a.get("data-total", ""))
        except ValueError:
            nonblank, total = -1, -1
        if total <= 0:
            problems.append("render-check: no pixel count (data-total=%r)" % a.get("data-total"))
        elif nonblank < 0.01 * total:
            problems.append("render-check: only %d of %d canvas pixels (%.2f %%) differ from the clear "
                            "colour, need >= 1 %%" % (nonblank, total, 100.0 * nonblank / total))
        else:
            log("render-check: %d of %d canvas pixels drawn (%.1f %%); page ready after %s ms" % (
                nonblank, total, 100.0 * nonblank / total, a.get("data-ready-ms", "?")))
        try:
            rect = [int(v) for v in a.get("data-rect", "").split(",")]
            if len(rect) != 4:
                rect = None
        except ValueError:
            rect = None
    return problems, rect


# ----------------------------------------------------------------------------------------- PNG

def _unfilter(raw, width, height, bpp, last_row):
    """Undoes the PNG row filters for rows 0..last_row; returns the list of row bytes."""
    stride = width * bpp
    rows = []
    prev = bytes(stride)
    pos = 0
    mask_lo = int.from_bytes(b"\x7f" * stride, "big")
    mask_hi = int.from_bytes(b"\x80" * stride, "big")
    for y in range(last_row + 1):
        ftype = raw[pos]
        line = raw[pos + 1:pos + 1 + stride]
        pos += stride + 1
        if ftype == 0:
            cur = bytes(line)
        elif ftype == 2:  # Up: bytewise (line + prev) mod 256, all bytes at once (SWAR on big ints)
            a = int.from_bytes(line, "big")
            b = int.from_bytes(prev, "big")
            s = ((a & mask_lo) + (b & mask_lo)) ^ ((a ^ b) & mask_hi)
            cur = s.to_bytes(stride, "big")
        else:
            cur = bytearray(line)
            if ftype == 1:  # Sub
                for i in range(bpp, stride):
                    cur[i] = (cur[i] + cur[i - bpp]) & 255
            elif ftype == 3:  # Average
                for i in range(bpp):
                    cur[i] = (cur[i] + (prev[i] >> 1)) & 255
                for i in range(bpp, stride):
                    cur[i] = (cur[i] + ((cur[i - bpp] + prev[i]) >> 1)) & 255
            elif ftype == 4:  # Paeth
                for i in range(bpp):
                    cur[i] = (cur[i] + prev[i]) & 255
                for i in range(bpp, stride):
                    a = cur[i - bpp]
                    b = prev[i]
                    c = prev[i - bpp]
                    pa = b - c if b > c else c - b          # |p - a|, p = a + b - c
                    pb = a - c if a > c else c - a          # |p - b|
                    pc = a + b - c - c
                    if pc < 0:
                        pc = -pc                            # |p - c|
                    if pa <= pb and pa <= pc:
                        cur[i] = (cur[i] + a) & 255
                    elif pb <= pc:
                        cur[i] = (cur[i] + b) & 255
                    else:
                        cur[i] = (cur[i] + c) & 255
            else:
                raise Failure("PNG: bad filter type %d in row %d" % (ftype, y))
            cur = bytes(cur)
        rows.append(cur)
        prev = cur
    return rows


def read_png(path, last_row=None):
    """8-bit RGB/RGBA, non-interlaced PNG -> (width, height, bytes per pixel, rows 0..last_row)."""
    data = pathlib.Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise Failure("%s is not a PNG file" % path)
    pos, idat, ihdr = 8, [], None
    while pos + 8 <= len(data):
        n, ctype = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if ctype == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", chunk)
        elif ctype == b"IDAT":
            idat.append(chunk)
        elif ctype == b"IEND":
            break
    if not ihdr:
        raise Failure("%s: no IHDR chunk" % path)
    width, height, depth, colour, _, _, interlace = ihdr
    if depth != 8 or colour not in (2, 6) or interlace != 0:
        raise Failure("%s: unsupported PNG (bit depth %d, colour type %d, interlace %d); "
                      "expected 8-bit RGB/RGBA, non-interlaced" % (path, depth, colour, interlace))
    bpp = 3 if colour == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    if len(raw) < height * (width * bpp + 1):
        raise Failure("%s: image data too short" % path)
    last = height - 1 if last_row is None else max(0, min(height - 1, last_row))
    return width, height, bpp, _unfilter(raw, width, height, bpp, last)


def check_png(path, rect, log):
    problems = []
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        return ["screenshot %s was not written" % path]
    t0 = time.monotonic()
    width, height, bpp, rows = read_png(path)
    # Distinct colours over the image (every 4th row, every 2nd pixel).
    colours = set()
    step = 2 * bpp
    for y in range(0, len(rows), 4):
        r = rows[y]
        for i in range(0, len(r) - 2, step):
            colours.add(r[i:i + 3])
    if len(colours) <= 50:
        problems.append("screenshot has only %d distinct colours (sampled), expected > 50" % len(colours))
    else:
        log("screenshot %dx%d: %d distinct colours (sampled)" % (width, height, len(colours)))

    # Inside the canvas: a background colour plus other colours covering >= 1 % of the area.
    if rect:
        scale = width / float(WINDOW[0])
        x, y, w, h = [int(round(v * scale)) for v in rect]
        x0, y0 = max(0, x + 2), max(0, y + 2)
        x1, y1 = min(width, x + w - 2), min(len(rows), y + h - 2)
        if x1 - x0 < 8 or y1 - y0 < 8:
            problems.append("canvas area %r is not inside the %dx%d screenshot" % (rect, width, height))
        else:
            counts = {}
            for yy in range(y0, y1, 2):
                r = rows[yy]
                for i in range(x0 * bpp, x1 * bpp, 2 * bpp):
                    c = r[i:i + 3]
                    counts[c] = counts.get(c, 0) + 1
            total = sum(counts.values())
            other = total - max(counts.values())
            # Shading varies the colours smoothly; count coarse colours (16 levels per channel),
            # other than the background's, that cover at least 0.5 % of the canvas each.
            bg = max(counts, key=counts.get)
            coarse = {}
            for c, n in counts.items():
                if c != bg:
                    q = (c[0] >> 4, c[1] >> 4, c[2] >> 4)
                    coarse[q] = coarse.get(q, 0) + n
            visible = sum(1 for n in coarse.values() if n >= 0.005 * total)
            share = 100.0 * other / total
            if share < 1.0 or visible < 2:
                problems.append("canvas area of the screenshot looks blank: %.2f %% non-background pixels, "
                                "%d coarse colours over 0.5 %%" % (share, visible))
            else:
                log("screenshot canvas area %dx%d at (%d,%d): %.1f %% non-background, %d distinct colours, "
                    "%d coarse colours over 0.5 %% each" % (x1 - x0, y1 - y0, x0, y0, share, len(counts), visible))
    else:
        log("screenshot: canvas position unknown, checked the whole image only")
    log("PNG decoded and checked in %.1f s" % (time.monotonic() - t0))
    return problems


# ---------------------------------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("report", help="the report HTML file")
    ap.add_argument("screenshot", help="where to write the PNG screenshot")
    ap.add_argument("--expect-accuracy", action="store_true",
                    help="the job had an analytic reference: require #plot-accuracy")
    args = ap.parse_args(argv)

    def log(msg):
        print("  ok: " + msg)
        sys.stdout.flush()

    report = pathlib.Path(args.report).resolve()
    if not report.is_file():
        print("check_report: %s does not exist" % report, file=sys.stderr)
        return 2
    chromium = find_chromium()
    if not chromium:
        print("check_report: chromium not found (set CHROMIUM=...)", file=sys.stderr)
        return 2
    shot = pathlib.Path(args.screenshot).resolve()
    shot.parent.mkdir(parents=True, exist_ok=True)
    if shot.exists():
        shot.unlink()
    url = report.as_uri()
    print("check_report: %s (%.1f MB) with %s" % (report, report.stat().st_size / 1e6, chromium))

    problems = []
    try:
        out, err, dt = run_chromium(chromium, ["--dump-dom"], url, "dump-dom")
        print("  chromium --dump-dom: %.1f s" % dt)
        uncaught = console_errors(err)
        if uncaught:
            problems.append("uncaught errors on the console:\n    " + "\n    ".join(uncaught))
        dom = out.decode("utf-8", "replace")
        del out
        # The scripts' text (three.js, the report data: megabytes) is of no interest here.
        dom = re.sub(r"(<script\b[^>]*>).*?(</script>)", r"\1\2", dom, flags=re.S | re.I)
        if "<body" not in dom:
            raise Failure("chromium --dump-dom printed no document")
        p, rect = check_dom(dom, args.expect_accuracy, log)
        problems += p

        _, err, dt = run_chromium(chromium, ["--screenshot=" + str(shot)], url, "screenshot")
        print("  chromium --screenshot: %.1f s -> %s" % (dt, shot))
        uncaught = console_errors(err)
        if uncaught:
            problems.append("uncaught errors on the console (screenshot run):\n    " + "\n    ".join(uncaught))
        problems += check_png(str(shot), rect, log)
    except Failure as e:
        problems.append(str(e))

    if problems:
        print("check_report: FAILED (%s)" % report.name, file=sys.stderr)
        for p in problems:
            print("  - " + p, file=sys.stderr)
        return 1
    print("check_report: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
