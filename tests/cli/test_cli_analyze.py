#!/usr/bin/env python3
"""Black-box tests of `rwtacho analyze` and `rwtacho demo` (the built binary): the CLI contract of
issue 4 (`rwtacho analyze LOG [--pulses-per-rev P] [--ts S] [--effect NAME[:key=value,...]]...
[--diagnose] [--json FILE] [--plots DIR]`), the JSON fields it promises, bad input named by
FILE:LINE with exit status 2 and no crash, and outputs that are never half-written.

usage: test_cli_analyze.py RWTACHO_BINARY [TestClass.test_name ...]
       test_cli_analyze.py --list           (one test id per line, for CMake)
"""
import bisect
import json
import math
import os
import random
import re
import shutil
import subprocess
import tempfile
import unittest

RWTACHO = None


def run(args, timeout=300, **kw):
    return subprocess.run([RWTACHO] + list(args), capture_output=True, text=True, timeout=timeout, **kw)


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def ideal_counts(p, ts, rpm, n, phase_deg=3.0):
    """Counts of an ideal wheel under SUMMARY.md's convention: sample n counts the pulses whose
    angle lies in (phi(n-1), phi(n)], pulses at k*360/P."""
    spacing = 360.0 / p
    out = []
    for i in range(1, n + 1):
        a0 = phase_deg + rpm * 6.0 * ts * (i - 1)
        a1 = phase_deg + rpm * 6.0 * ts * i
        out.append(math.floor(a1 / spacing) - math.floor(a0 / spacing))
    return out


class Base(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="rwtacho-analyze-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def simulate(self, name, *args):
        out = self.path(name)
        r = run(["simulate", "--out", out] + list(args))
        self.assertEqual(r.returncode, 0, r.stderr)
        return out

    def expect_input_error(self, text, line, words, extra=()):
        log = self.path("bad.csv")
        write(log, text)
        js = self.path("bad.json")
        r = run(["analyze", log, "--json", js] + list(extra))
        self.assertEqual(r.returncode, 2, "stdout:\n%s\nstderr:\n%s" % (r.stdout, r.stderr))
        self.assertIn("rwtacho analyze: error:", r.stderr)
        if line is not None:
            self.assertIn("%s:%d:" % (log, line), r.stderr)
        for w in words:
            self.assertIn(w, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertFalse(os.path.exists(js), "no JSON may be written for a log that was not read")
        return r


class BadInput(Base):
    HEADER = "# pulses_per_rev: 18\n# ts: 0.1\n"

    def test_missing_count_column(self):
        self.expect_input_error(self.HEADER + "t\n0.1\n0.2\n", 3, ["count"])

    def test_missing_field_in_a_row(self):
        self.expect_input_error(self.HEADER + "t,count\n0.1,1\n0.2\n0.3,2\n", 5, [])

    def test_non_numeric_count(self):
        self.expect_input_error(self.HEADER + "t,count\n0.1,1\n0.2,x\n", 5, ["'x'", "not a number"])

    def test_non_numeric_time(self):
        self.expect_input_error(self.HEADER + "t,count\n0.1,1\nabc,2\n", 5, ["abc"])

    def test_negative_count(self):
        self.expect_input_error(self.HEADER + "t,count\n0.1,1\n0.2,-3\n", 5, ["-3"])

    def test_non_monotonic_time(self):
        self.expect_input_error(self.HEADER + "t,count\n0.1,1\n0.3,2\n0.2,1\n", 6, ["time"])

    def test_empty_file(self):
        self.expect_input_error("", None, ["empty"])

    def test_header_only(self):
        self.expect_input_error(self.HEADER + "t,count\n", None, [])

    def test_wrong_header(self):
        self.expect_input_error(self.HEADER + "time,pulses\n0.1,1\n", 3, [])

    def test_pulses_per_rev_missing(self):
        r = self.expect_input_error("# ts: 0.1\nt,count\n0.1,1\n0.2,2\n", None, ["pulses"])
        self.assertIn("--pulses-per-rev", r.stderr)

    def test_bad_flag_values(self):
        log = self.path("ok.csv")
        write(log, self.HEADER + "t,count\n0.1,1\n0.2,2\n")
        for args, word in ((["--pulses-per-rev", "0"], "pulses"), (["--ts", "-1"], "ts"),
                           (["--ts", "abc"], "ts"), (["--effect", "no_such_effect"], "no_such_effect"),
                           (["--effect", "nonuniformity:theta_e=abc"], "theta_e"),
                           (["--max-steps", "0"], "max-steps"), (["--bogus"], "bogus")):
            r = run(["analyze", log] + args)
            self.assertEqual(r.returncode, 2, "%s: %s" % (args, r.stderr))
            self.assertIn(word, r.stderr, args)

    def test_missing_log_file(self):
        r = run(["analyze", self.path("nope.csv")])
        self.assertEqual(r.returncode, 2)
        self.assertIn("nope.csv", r.stderr)

    def test_missing_log_argument(self):
        r = run(["analyze"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("LOG", r.stderr)

    def test_binary_garbage_does_not_crash(self):
        log = self.path("garbage.csv")
        with open(log, "wb") as f:
            f.write(bytes(range(256)) * 8)
        r = run(["analyze", log])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("rwtacho analyze: error:", r.stderr)


class Contract(Base):
    """The JSON contract of issue 4 on a simulated log with a hidden misplacement."""

    @classmethod
    def setUpClass(cls):
        cls.shared = tempfile.mkdtemp(prefix="rwtacho-analyze-shared-")
        cls.log = os.path.join(cls.shared, "nu.csv")
        r = run(["simulate", "--pulses-per-rev", "18", "--ts", "0.1", "--rpm", "47", "--samples", "3000",
                 "--seed", "11", "--no-ref", "--effect", "nonuniformity:theta_e=1", "--out", cls.log])
        assert r.returncode == 0, r.stderr
        cls.json = os.path.join(cls.shared, "out.json")
        cls.plots = os.path.join(cls.shared, "plots")
        cls.result = run(["analyze", cls.log, "--diagnose", "--json", cls.json, "--plots", cls.plots])

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.shared, ignore_errors=True)

    def test_exit_status_and_report(self):
        r = self.result
        self.assertEqual(r.returncode, 0, r.stderr)
        for section in ("COMPARE", "LOCATE", "DIAGNOSE", "VERDICT"):
            self.assertIn(section, r.stdout)
        self.assertIn("missing effect: nonuniformity", r.stdout)

    def test_json_fields(self):
        with open(self.json) as f:
            d = json.load(f)
        self.assertEqual(d["samples"], 3000)
        self.assertIsInstance(d["error_metric"], str)
        self.assertIn("log-likelihood", d["error_metric"])
        self.assertEqual(d["model"], ["paper"])
        self.assertGreater(d["error_before"], 0.1)
        self.assertLess(d["error_after"], 0.01)
        self.assertTrue(d["explained"])
        diag = d["diagnosis"]
        self.assertGreaterEqual(len(diag), 10, "every candidate of the library is listed")
        self.assertEqual(diag[0]["effect"], "nonuniformity")
        self.assertAlmostEqual(diag[0]["error"], d["error_after"], places=9)
        for c in diag:
            self.assertIn("effect", c)
            self.assertIn("error", c)
            self.assertIsInstance(c["params"], dict)
        # best first: by delta BIC, descending
        bics = [c["delta_bic"] for c in diag if c.get("delta_bic") is not None]
        self.assertEqual(bics, sorted(bics, reverse=True))
        params = diag[0]["params"]
        self.assertIn("theta_e", params)
        self.assertEqual(len([k for k in params if k.startswith("d") and k[1:].isdigit()]), 18)
        self.assertLess(abs(params["theta_e"] - 1.0), 0.6)

    def test_plots_written(self):
        pngs = [f for f in os.listdir(self.plots) if f.endswith(".png")]
        self.assertGreaterEqual(len(pngs), 5, pngs)
        for f in pngs:
            with open(os.path.join(self.plots, f), "rb") as fh:
                self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n", f)

    def test_adding_the_named_effect_makes_the_error_fall(self):
        js = self.path("with.json")
        r = run(["analyze", self.log, "--effect", "nonuniformity", "--json", js])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(js) as f:
            d = json.load(f)
        self.assertEqual(d["model"], ["paper", "nonuniformity"])
        with open(self.json) as f:
            before = json.load(f)
        self.assertLess(d["error_before"], 0.01)
        self.assertLess(d["error_before"], before["error_before"] / 10.0)


class HandMade(Base):
    def test_hand_made_ideal_log_is_explained(self):
        counts = ideal_counts(18, 0.1, 47.3, 1500)
        lines = ["# pulses_per_rev: 18", "# ts: 0.1", "t,count"]
        lines += ["%.1f,%d" % ((i + 1) * 0.1, c) for i, c in enumerate(counts)]
        log = self.path("hand.csv")
        write(log, "\n".join(lines) + "\n")
        js = self.path("hand.json")
        r = run(["analyze", log, "--diagnose", "--json", js])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(js) as f:
            d = json.load(f)
        self.assertLess(d["error_before"], 1e-3)
        self.assertFalse(d["explained"], "a log the paper model explains needs no effect")
        self.assertFalse(d["missing_effect"])  # null: nothing is missing

    def test_header_supplied_by_flags(self):
        counts = ideal_counts(24, 0.125, 100.0, 800)
        log = self.path("noheader.csv")
        write(log, "t,count\n" + "".join("%.3f,%d\n" % ((i + 1) * 0.125, c) for i, c in enumerate(counts)))
        r = run(["analyze", log, "--pulses-per-rev", "24", "--ts", "0.125"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("P = 24", r.stdout)

    def test_hand_made_debounce_keeping_one_pulse_in_three_is_fitted_in_its_class(self):
        # A dead time of 2.25 pulse spacings keeps every third evenly spaced pulse (P 18 at 1037 rpm:
        # 31.1 pulses a sample, 10 or 11 kept). Written here from the physics, not the simulator.
        # The coarse search of 5 dead times (0.5 to 6 spacings, geometric) had none between 2 and 3
        # spacings: the refinement from 1.73 spacings ended at 2.02, on the class's edge, where the
        # kept pulses flip with a fraction of a spacing of trajectory error: error 2.49 nats/sample.
        p, rpm, ts, n = 18, 1037.0, 0.1, 1500
        rate = p * rpm / 60.0
        dead = 2.25 / rate
        accepted, last, j = [], -1e9, 0
        while (j + 0.37) / rate <= n * ts:
            t = (j + 0.37) / rate
            if t - last >= dead:
                accepted.append(t)
                last = t
            j += 1
        counts = [bisect.bisect_right(accepted, (i + 1) * ts) - bisect.bisect_right(accepted, i * ts)
                  for i in range(n)]
        self.assertEqual(sorted(set(counts)), [10, 11])
        lines = ["# pulses_per_rev: 18", "# ts: 0.1", "t,count,ref_rpm"]
        lines += ["%.1f,%d,%.1f" % ((i + 1) * ts, c, rpm) for i, c in enumerate(counts)]
        log = self.path("debounce3.csv")
        write(log, "\n".join(lines) + "\n")
        js = self.path("debounce3.json")
        r = run(["analyze", log, "--effect", "debounce", "--json", js])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(js) as f:
            d = json.load(f)
        fitted = re.search(r"min_spacing=([0-9.]+(?:e[+-]?[0-9]+)?)", r.stdout)
        self.assertIsNotNone(fitted, r.stdout)
        spacings = float(fitted.group(1)) * rate
        self.assertTrue(2.0 < spacings < 3.0, "dead time fitted at %.3f spacings, not in (2, 3)" % spacings)
        self.assertLess(d["error_before"], 1e-3, "the debounce model does not explain the log")

    def lost_pulse_log(self, name, drop):
        # an ideal 47 rpm wheel with a reference, and a pulse dropped in the samples drop(i) picks
        counts = ideal_counts(18, 0.1, 47.0, 3000)
        for i in range(3000):
            if drop(i) and counts[i] > 0:
                counts[i] -= 1
        lines = ["# pulses_per_rev: 18", "# ts: 0.1", "t,count,ref_rpm"]
        lines += ["%.1f,%d,47.0" % ((i + 1) * 0.1, c) for i, c in enumerate(counts)]
        log = self.path(name + ".csv")
        write(log, "\n".join(lines) + "\n")
        js = self.path(name + ".json")
        r = run(["analyze", log, "--diagnose", "--json", js])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(js) as f:
            return json.load(f)

    def test_hand_made_log_with_missing_pulses_named(self):
        # missed pulses as the effect means them: each sample loses one with probability 1/37,
        # drawn at random (a fixed seed), 1 % of the pulses
        rng = random.Random(20261215)
        d = self.lost_pulse_log("lost", lambda i: rng.random() < 1.0 / 37.0)
        self.assertEqual(d["missing_effect"], "missed_pulses", d["verdict"])
        self.assertLess(d["error_after"], d["error_before"])

    def test_hand_made_log_with_pulses_dropped_at_fixed_samples_is_not_called_random(self):
        # the same rate, but a pulse dropped in every 37th sample: a deterministic process, which
        # missed_pulses' claim "at random" does not fit (issue 13: no catch-all acceptance)
        d = self.lost_pulse_log("fixed", lambda i: i % 37 == 0)
        self.assertIsNone(d["missing_effect"], d["verdict"])
        self.assertIn("contradicts", d["verdict"])
        c = [x for x in d["diagnosis"] if x["effect"] == "missed_pulses"]
        self.assertEqual(len(c), 1)
        self.assertFalse(c[0]["accepted"])
        self.assertIn("CONTRADICTED", c[0]["evidence"])
        self.assertIn("steady pace", c[0]["evidence"])


class NothingRecordedIsLost(Base):
    def test_failed_analysis_keeps_an_existing_json(self):
        js = self.path("keep.json")
        write(js, '{"recorded": true}\n')
        log = self.path("bad.csv")
        write(log, "# pulses_per_rev: 18\n# ts: 0.1\nt,count\n0.1,1\n0.2,oops\n")
        r = run(["analyze", log, "--json", js])
        self.assertEqual(r.returncode, 2)
        with open(js) as f:
            self.assertEqual(f.read(), '{"recorded": true}\n')

    def test_unwritable_json_is_reported_and_the_report_still_printed(self):
        log = self.simulate("ok.csv", "--pulses-per-rev", "18", "--ts", "0.1", "--rpm", "47", "--samples", "300")
        r = run(["analyze", log, "--json", os.path.join(self.dir, "no", "such", "dir", "x.json")])
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("COMPARE", r.stdout)
        self.assertIn("x.json", r.stderr)

    def test_plots_into_a_file_path_is_an_error_not_a_crash(self):
        log = self.simulate("ok.csv", "--pulses-per-rev", "18", "--ts", "0.1", "--rpm", "47", "--samples", "300")
        blocker = self.path("file")
        write(blocker, "x")
        js = self.path("ok.json")
        r = run(["analyze", log, "--json", js, "--plots", blocker])
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertTrue(os.path.exists(js), "the JSON is written even when the plots fail")
        with open(blocker) as f:
            self.assertEqual(f.read(), "x")

    def test_the_log_itself_is_never_modified(self):
        log = self.simulate("ok.csv", "--pulses-per-rev", "18", "--ts", "0.1", "--rpm", "47", "--samples", "300",
                            "--effect", "nonuniformity:theta_e=1")
        with open(log, "rb") as f:
            before = f.read()
        r = run(["analyze", log, "--diagnose", "--json", self.path("o.json")])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(log, "rb") as f:
            self.assertEqual(f.read(), before)


class Demo(Base):
    def test_demo_runs_the_whole_loop(self):
        out = self.path("demo")
        r = run(["demo", "--out", out], timeout=600)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "analysis.json")) as f:
            d = json.load(f)
        self.assertTrue(d["explained"], d["verdict"])
        self.assertLess(d["error_after"], d["error_before"])
        self.assertTrue(any(f.endswith(".png") for f in os.listdir(os.path.join(out, "plots"))))


if __name__ == "__main__":
    import cli_main

    cli_main.main(__name__, [BadInput, Contract, HandMade, NothingRecordedIsLost, Demo])
