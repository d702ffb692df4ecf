#!/usr/bin/env python3
"""The --report page (issue 14) checked in a real browser: Debian's chromium, headless, loads
the page written by `rwtacho analyze --report`; the test asserts it loaded without a console
message (no script error, no blocked resource: the page's Content-Security-Policy forbids every
load, so one would be reported), that its script ran and found every chart drawn, that it shows
the verdict of the JSON, the true parameters beside the fitted ones, and that a screenshot is
not blank. Also: the file is self-contained and written atomically.

usage: test_report.py RWTACHO_BINARY [TestClass.test_name ...]
       test_report.py --list
"""
import html
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
from cli_main import main  # noqa: E402

RWTACHO = None
SKIP = 77
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def run(args, timeout=300):
    return subprocess.run([RWTACHO] + list(args), capture_output=True, text=True, timeout=timeout)


def chromium():
    for name in ("chromium", "chromium-browser"):
        exe = shutil.which(name)
        if exe:
            return exe
    sys.stderr.write("\n*** SKIPPED: chromium is not installed (scripts/setup.sh --tests installs it); "
                     "the HTML report's browser test did not run ***\n")
    sys.exit(SKIP)


def png_pixels(path):
    """Width, height and the RGB(A) rows of an 8-bit, non-interlaced PNG (what Chromium writes)."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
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
    assert depth == 8 and ctype in (2, 6) and interlace == 0, "unexpected PNG layout %r" % (ihdr,)
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    rows, prev, stride = [], bytearray(w * bpp), w * bpp
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ft == 1:
                line[i] = (line[i] + a) & 0xFF
            elif ft == 2:
                line[i] = (line[i] + b) & 0xFF
            elif ft == 3:
                line[i] = (line[i] + (a + b) // 2) & 0xFF
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def make_page(directory):
    """The page under test: a simulated wheel with misplaced pulses (truth in its header),
    analyzed with --diagnose --json --report. Returns the paths (log, page, json)."""
    os.makedirs(directory, exist_ok=True)
    log = os.path.join(directory, "wheel.csv")
    page = os.path.join(directory, "report.html")
    js = os.path.join(directory, "r.json")
    r = run(["simulate", "--rpm", "47", "--samples", "3000", "--theta-e", "1", "--seed", "5",
             "--record-truth", "--out", log])
    assert r.returncode == 0, r.stderr
    r = run(["analyze", log, "--diagnose", "--json", js, "--report", page, "--quiet"])
    assert r.returncode == 0, r.stderr
    return log, page, js


class Report(unittest.TestCase):
    """On the page made once by the ctest fixture (RWTACHO_REPORT_DIR), or here when run alone."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="rwtacho-report-")
        shared = os.environ.get("RWTACHO_REPORT_DIR")
        if shared and os.path.exists(os.path.join(shared, "report.html")):
            cls.log, cls.page, cls.json = (os.path.join(shared, n) for n in ("wheel.csv", "report.html", "r.json"))
        else:
            cls.log, cls.page, cls.json = make_page(cls.dir)
        with open(cls.json) as f:
            cls.res = json.load(f)
        with open(cls.page) as f:
            cls.text = f.read()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def browser(self, *args):
        profile = tempfile.mkdtemp(prefix="rwtacho-chromium-", dir=self.dir)
        cmd = [chromium()] + CHROMIUM_FLAGS + ["--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0"]
        r = subprocess.run(cmd + list(args) + ["file://" + self.page], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr[-3000:])
        return r

    def test_browser_loads_the_page_without_errors_and_shows_the_verdict(self):
        r = self.browser("--dump-dom")
        console = [l for l in r.stderr.splitlines() if ":CONSOLE" in l]
        self.assertEqual(console, [], "the page logged to the console (script error or blocked load)")
        dom = r.stdout
        charts = re.search(r'data-charts="(\d+)"', dom)
        drawn = re.search(r'data-charts-drawn="(\d+)"', dom)
        self.assertIsNotNone(charts, "the page's script did not run")
        self.assertGreaterEqual(int(charts.group(1)), 7)
        self.assertEqual(drawn.group(1), charts.group(1), "a chart has no size in the browser")
        m = re.search(r'<div id="verdict"[^>]*>(.*?)</div>', dom, re.S)
        self.assertIsNotNone(m)
        self.assertEqual(html.unescape(m.group(1)), self.res["verdict"])
        self.assertIn('data-missing-effect="nonuniformity"', dom)

    def test_screenshot_is_not_blank(self):
        shot = os.path.join(self.dir, "shot.png")
        self.browser("--screenshot=" + shot, "--window-size=1000,1800", "--hide-scrollbars")
        w, h, bpp, rows = png_pixels(shot)
        self.assertGreaterEqual((w, h), (1000, 1800))
        colours = set()
        dark = 0
        for row in rows[::4]:
            for i in range(0, len(row), bpp * 4):
                px = row[i:i + 3]
                colours.add(px)
                dark += 1 if sum(px) < 200 else 0
        self.assertGreater(len(colours), 20, "the screenshot is (nearly) one colour")
        self.assertGreater(dark, 200, "no text drawn")

    def test_page_is_self_contained(self):
        for attr in re.findall(r'(?:src|href)\s*=\s*"([^"]*)"', self.text):
            self.assertTrue(attr.startswith("data:") or attr.startswith("#"), "external resource: " + attr)
        self.assertNotIn("<link", self.text)
        self.assertNotIn("url(", self.text)
        self.assertIn("default-src 'none'", self.text)

    def test_report_holds_every_part(self):
        for part in ["Verdict", "Compare", "Where the model fails", "Diagnosis: candidate effects, best first",
                     "The error, step by step", "Fitted parameters"]:
            self.assertIn(part, self.text)
        first = self.res["diagnosis"][0]
        self.assertEqual(first["effect"], "nonuniformity")
        rows = re.findall(r'<tr class="accepted"><td>1</td><td>nonuniformity \(added\)</td><td>([^<]*)</td>', self.text)
        self.assertEqual(len(rows), 1, "the accepted candidate is ranked first")
        self.assertAlmostEqual(float(rows[0]), first["error"], delta=1e-3 * max(1e-6, abs(first["error"])) + 1e-6)

    def test_true_parameters_beside_the_fitted(self):
        with open(self.log) as f:
            header = [l for l in f if l.startswith("# true_nonuniformity:")]
        self.assertEqual(len(header), 1)
        true_theta = float(re.search(r"theta_e=([^,]+)", header[0]).group(1))
        self.assertLessEqual(true_theta, 1.0)
        row = re.search(r"<tr><td>nonuniformity</td><td>theta_e</td><td>([^<&]+)[^<]*</td><td>deg</td><td>([^<]+)</td>",
                        self.text)
        self.assertIsNotNone(row, "no theta_e row with a true value")
        fitted, shown_true = float(row.group(1)), float(row.group(2))
        self.assertAlmostEqual(shown_true, true_theta, places=3)
        self.assertAlmostEqual(fitted, self.res["final_params"]["nonuniformity"]["params"]["theta_e"], places=3)
        self.assertIn('data-name="true"', self.text, "the offsets chart has no true series")


class ReportFile(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="rwtacho-report-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_failed_run_leaves_an_existing_report_untouched(self):
        page = os.path.join(self.dir, "report.html")
        with open(page, "w") as f:
            f.write("old report\n")
        bad = os.path.join(self.dir, "bad.csv")
        with open(bad, "w") as f:
            f.write("# pulses_per_rev: 18\n# ts: 0.1\nt,count\n0.1,x\n")
        r = run(["analyze", bad, "--report", page])
        self.assertEqual(r.returncode, 2)
        with open(page) as f:
            self.assertEqual(f.read(), "old report\n")
        self.assertEqual(sorted(os.listdir(self.dir)), ["bad.csv", "report.html"], "debris left behind")

    def test_unwritable_report_is_an_error_and_the_json_is_kept(self):
        log = os.path.join(self.dir, "w.csv")
        r = run(["simulate", "--rpm", "50", "--samples", "300", "--out", log])
        self.assertEqual(r.returncode, 0, r.stderr)
        js = os.path.join(self.dir, "r.json")
        r = run(["analyze", log, "--json", js, "--report", os.path.join(self.dir, "no", "such", "r.html"), "--quiet"])
        self.assertEqual(r.returncode, 1)
        self.assertIn("rwtacho analyze: error:", r.stderr)
        self.assertIn("r.html", r.stderr)
        self.assertTrue(os.path.exists(js))

    def test_report_of_a_log_without_truth_has_no_true_column(self):
        log = os.path.join(self.dir, "w.csv")
        r = run(["simulate", "--rpm", "50", "--samples", "300", "--out", log])
        self.assertEqual(r.returncode, 0, r.stderr)
        page = os.path.join(self.dir, "r.html")
        r = run(["analyze", log, "--report", page, "--quiet"])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(page) as f:
            text = f.read()
        self.assertNotIn("<th>true</th>", text)
        self.assertIn("Not run (give <code>--diagnose</code>)", text)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[2] == "--make-page":
        RWTACHO = os.path.abspath(sys.argv[1])
        make_page(sys.argv[3])
        sys.exit(0)
    main(__name__, [Report, ReportFile])
