#!/usr/bin/env python3
"""Black-box tests of `rwtacho simulate` (the built binary): the fixed CLI contract, the
count-log CSV contract, error handling that never crashes or destroys recorded data, progress
on stderr, and the recorded regression traces in tests/data.

usage: test_cli.py RWTACHO_BINARY [TestClass.test_name ...]
       test_cli.py --list           (one test id per line, for CMake)
Expected values come from the paper (Son 2021) or from reasoning written next to them.
"""
import math
import os
import signal
import subprocess
import tempfile
import time
import unittest

RWTACHO = None
DATA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")

# Every effect and parameter with its physical unit, as the documentation promises them.
EFFECT_PARAMS = {
    "nonuniformity": [("theta_e", "deg"), ("offsets", "deg"), ("pattern", "-"), ("phase", "deg"), ("seed", "-")],
    "acceleration": [("rate", "rpm/s"), ("start", "s"), ("duration", "s"), ("step", "rpm"), ("at", "s"),
                     ("sine_amp", "rpm"), ("sine_period", "s"), ("sine_phase", "deg"), ("profile", "-")],
    "speed_ripple": [("k", "1/rev"), ("amplitude", "rpm"), ("fraction", "-"), ("phase", "deg")],
    "sampling_jitter": [("sigma", "s")],
    "clock_drift": [("ppm", "ppm")],
    "missed_pulses": [("p", "-")],
    "spurious_pulses": [("rate", "1/s")],
    "edge_jitter": [("sigma", "s")],
    "debounce": [("min_spacing", "s")],
    "counter_width": [("bits", "bit")],
}

# One valid use of each effect (the contract-format test runs every one).
EFFECT_EXAMPLES = {
    "nonuniformity": "nonuniformity:theta_e=1,pattern=eccentric",
    "acceleration": "acceleration:rate=20,start=0.5,duration=1",
    "speed_ripple": "speed_ripple:k=3,fraction=0.2",
    "sampling_jitter": "sampling_jitter:sigma=1e-3",
    "clock_drift": "clock_drift:ppm=500",
    "missed_pulses": "missed_pulses:p=0.05",
    "spurious_pulses": "spurious_pulses:rate=3",
    "edge_jitter": "edge_jitter:sigma=1e-4",
    "debounce": "debounce:min_spacing=1e-3",
    "counter_width": "counter_width:bits=4",
}


def run(args, **kw):
    return subprocess.run([RWTACHO] + list(args), capture_output=True, text=True, timeout=120, **kw)


def read_log(path):
    """Parses the count-log contract strictly; returns (headers, columns, rows)."""
    with open(path, newline="") as f:
        lines = f.read().split("\n")
    assert lines[-1] == "", "the log must end with a newline"
    lines = lines[:-1]
    headers = {}
    i = 0
    while lines[i].startswith("#"):
        key, _, value = lines[i][1:].partition(":")
        headers[key.strip()] = value.strip()
        i += 1
    columns = lines[i].split(",")
    rows = [line.split(",") for line in lines[i + 1:]]
    for r in rows:
        assert len(r) == len(columns), "ragged row %r" % r
    return headers, columns, rows


class Cli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="rwtacho_cli_")
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def write(self, name, text):
        p = self.path(name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def simulate(self, *args, out="log.csv"):
        p = run(["simulate"] + list(args) + ["--out", self.path(out)])
        self.assertEqual(p.returncode, 0, "rwtacho simulate %s failed: %s" % (" ".join(args), p.stderr))
        return read_log(self.path(out))

    def assertContract(self, headers, columns, rows, samples, ts=0.1, pulses=18, ref=True):
        self.assertEqual(headers.get("pulses_per_rev"), str(pulses))
        self.assertEqual(float(headers.get("ts")), ts)
        self.assertEqual(columns[:3] if ref else columns[:2], ["t", "count", "ref_rpm"] if ref else ["t", "count"])
        self.assertEqual(len(rows), samples)
        for n, r in enumerate(rows, start=1):
            t = r[0]
            self.assertRegex(t, r"^\d+\.\d{6,}$", "t with (at least) 6 decimals")
            self.assertAlmostEqual(float(t), n * ts, places=6)
            self.assertRegex(r[1], r"^\d+$", "count is a non-negative integer")
            if ref:
                self.assertTrue(math.isfinite(float(r[2])))


class Help(Cli):
    def test_help_documents_every_effect_and_parameter_with_unit(self):
        p = run(["simulate", "--help"])
        self.assertEqual(p.returncode, 0)
        self.assertEqual(p.stderr, "")
        text = p.stdout
        for flag in ["--pulses-per-rev", "--ts", "--rpm", "--samples", "--phase", "--theta-e", "--seed", "--offsets",
                     "--effect", "--out", "--edges", "--progress", "--profile", "--no-ref"]:
            self.assertIn("  " + flag, text)
        lines = text.split("\n")
        for effect, params in EFFECT_PARAMS.items():
            self.assertIn("  " + effect + "\n", text + "\n", "effect %s listed" % effect)
            start = lines.index("  " + effect)
            block = []
            for line in lines[start + 1:]:
                if line.startswith("  ") and not line.startswith("   "):
                    break
                block.append(line)
            self.assertTrue(any("looks like:" in b for b in block), "%s documents its signature" % effect)
            for key, unit in params:
                self.assertTrue(any(b.strip().startswith("%s [%s]" % (key, unit)) for b in block),
                                "%s: parameter %s [%s] documented" % (effect, key, unit))

    def test_top_level_usage(self):
        p = run(["--help"])
        self.assertEqual(p.returncode, 0)
        self.assertIn("simulate", p.stdout)
        p = run([])
        self.assertEqual(p.returncode, 2)
        p = run(["frobnicate"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("unknown command 'frobnicate'", p.stderr)


class BadInput(Cli):
    def expect_usage_error(self, args, needle, code=2):
        out = self.path("never.csv")
        full = ["simulate"] + args + (["--out", out] if "--out" not in args and "NO_OUT" not in args else [])
        full = [a for a in full if a != "NO_OUT"]
        p = run(full)
        self.assertEqual(p.returncode, code, "%s: exit %d, stderr %r" % (args, p.returncode, p.stderr))
        err = p.stderr.strip("\n")
        self.assertEqual(len(err.split("\n")), 1, "%s: one line, got %r" % (args, p.stderr))
        self.assertTrue(err.startswith("rwtacho simulate: error: "), err)
        self.assertIn(needle, err, "%s: %r should name the problem" % (args, err))
        self.assertEqual(p.stdout, "")
        self.assertFalse(os.path.exists(out), "%s: a failed run created the log" % args)
        self.assertEqual([f for f in os.listdir(self.dir) if f.startswith(".")], [], "temporary files left behind")

    def test_bad_flags_and_values_exit_2_with_one_line_naming_the_problem(self):
        bad_profile = self.write("bad_profile.csv", "t,rpm\n0,50\n1,abc\n")
        zero_profile = self.write("zero_profile.csv", "t,rpm\n0,50\n0.5,-50\n")
        base = ["--rpm", "50", "--samples", "10"]
        cases = [
            (["--rpm", "50", "--samples", "10", "--pulses-per-rev", "0"], "--pulses-per-rev must be at least 1 (got 0)"),
            (["--rpm", "50", "--samples", "10", "--pulses-per-rev", "-5"], "--pulses-per-rev must be at least 1"),
            (["--rpm", "50", "--samples", "10", "--pulses-per-rev", "4294967314"], "--pulses-per-rev must be at most 1024"),
            (base + ["--ts", "0"], "--ts must be > 0"),
            (base + ["--ts", "-0.1"], "--ts must be > 0"),
            (base + ["--ts", "1e300"], "the run is too long"),
            (base + ["--effect", "wobble"], "unknown effect 'wobble'"),
            (base + ["--effect", "wobble:x=1"], "unknown effect 'wobble'"),
            (base + ["--effect", "missed_pulses:q=0.1"], "missed_pulses: unknown parameter 'q' (known: p)"),
            (base + ["--effect", "missed_pulses:p=1.5"], "missed_pulses: p=1.5 is out of range 0..1"),
            (base + ["--effect", "missed_pulses:p=abc"], "missed_pulses: p='abc' is not a number"),
            (base + ["--effect", "missed_pulses:p"], "expected key=value"),
            (base + ["--effect", "missed_pulses"], "missed_pulses: needs p="),
            (base + ["--effect", "counter_width:bits=3.5"], "is not an integer"),
            (base + ["--effect", "debounce:min_spacing=1e-3,min_spacing=2e-3"], "given twice"),
            (base + ["--profile", bad_profile], bad_profile + ":3: expected two numbers 't,rpm'"),
            (base + ["--effect", "acceleration:profile=" + bad_profile], bad_profile + ":3:"),
            (base + ["--profile", self.path("missing.csv")], "missing.csv: cannot open file"),
            (base + ["--profile", zero_profile], "crosses 0 rpm"),
            (base + ["--effect", "acceleration:rate=-100"], "crosses 0 rpm"),
            (["--rpm", "50", "--samples", "10", "NO_OUT"], "--out is required"),
            (["--samples", "10"], "--rpm is required"),
            (["--rpm", "50"], "--samples is required"),
            (["--rpm", "fast", "--samples", "10"], "--rpm: 'fast' is not a number"),
            (["--rpm", "50", "--samples", "1.5"], "--samples: '1.5' is not an integer"),
            (["--rpm", "50", "--samples", "ten"], "--samples: 'ten' is not an integer"),
            (base + ["--ts", "abc"], "--ts: 'abc' is not a number"),
            (base + ["--pulses-per-rev", "x"], "--pulses-per-rev: 'x' is not an integer"),
            (base + ["--phase", "north"], "--phase: 'north' is not a number"),
            (base + ["--seed", "s"], "--seed: 's' is not an integer"),
            (base + ["--seed", "-1"], "--seed must be a non-negative integer"),
            (base + ["--rpm", "60"], "option --rpm given twice"),
            (["--samples", "10", "--rpm"], "option --rpm needs a value"),
            (base + ["--bogus", "1"], "unknown option '--bogus'"),
            (base + ["stray"], "unexpected argument 'stray'"),
            (["--rpm", "50", "--samples", "0"], "--samples must be at least 1"),
            (["--rpm", "50", "--samples", "999999999999"], "--samples must be 1..200000000"),
            (["--rpm", "1e6", "--samples", "864000"], "beyond the exact angle range"),
            (base + ["--rpm", "nan"], "option --rpm given twice"),
            (["--rpm", "nan", "--samples", "10"], "--rpm: 'nan' is not a number"),
            (base + ["--theta-e", "20"], "theta_e must be below one pulse spacing 360/P = 20 deg"),
            (base + ["--theta-e", "-1"], "--theta-e must be >= 0"),
            (base + ["--theta-e", "1", "--offsets", "1,2"], "not both"),
            (base + ["--offsets", "1,-1,0.5"], "3 offsets given for 18 pulses per revolution"),
            (base + ["--offsets", "1,x"], "--offsets: '1,x' is not a comma-separated list"),
            (base + ["--effect", "sampling_jitter:sigma=0.05"], "sigma must be at most Ts/4"),
            (base + ["--effect", "speed_ripple:k=2"], "exactly one of amplitude"),
            (base + ["--effect", "nonuniformity:theta_e=1", "--theta-e", "1"], "nonuniformity given twice"),
            (base + ["--edges", self.path("never.csv")], "--edges must name a file other than --out"),
            (base + ["--window", "0", "--flight-core"], "--window must be"),
            (base + ["--monitor-theta-e", "-2"], "--monitor-theta-e must be"),
            (["--rpm", "50", "--samples", "10", "--out", ""], "--out: empty file name"),
        ]
        for args, needle in cases:
            with self.subTest(args=args):
                self.expect_usage_error(args, needle)

    def test_unwritable_outputs_exit_1(self):
        d = self.path("adir")
        os.mkdir(d)
        p = run(["simulate", "--rpm", "50", "--samples", "4", "--out", d])
        self.assertEqual(p.returncode, 1)
        self.assertIn(d + ": is a directory", p.stderr)
        p = run(["simulate", "--rpm", "50", "--samples", "4", "--out", "/nonexistent/dir/log.csv"])
        self.assertEqual(p.returncode, 1)
        self.assertIn("/nonexistent/dir/log.csv: cannot open for writing", p.stderr)


class NothingRecordedIsLost(Cli):
    RECORDED = "# pulses_per_rev: 18\n# ts: 0.1\nt,count\n0.100000,7,\n"

    def assertUntouched(self, *names):
        for n in names:
            with open(self.path(n)) as f:
                self.assertEqual(f.read(), self.RECORDED, "%s was modified" % n)
        debris = [f for f in os.listdir(self.dir) if f.startswith(".")]
        self.assertEqual(debris, [], "temporary files left behind")

    def test_failing_runs_leave_existing_out_and_edges_files_intact(self):
        self.write("log.csv", self.RECORDED)
        self.write("edges.csv", self.RECORDED)
        bad_profile = self.write("bad.csv", "t,rpm\n0,x\n")
        failing = [
            ["--pulses-per-rev", "0"],
            ["--ts", "-1"],
            ["--effect", "wobble"],
            ["--effect", "missed_pulses:q=1"],
            ["--profile", bad_profile],
            ["--effect", "acceleration:rate=-1000"],
            ["--rpm", "1e6", "--samples", "864000"],
        ]
        for extra in failing:
            args = ["simulate", "--rpm", "50", "--samples", "10", "--out", self.path("log.csv"),
                    "--edges", self.path("edges.csv")]
            if "--samples" in extra:
                args = ["simulate", "--out", self.path("log.csv"), "--edges", self.path("edges.csv")]
            p = run(args + extra)
            self.assertNotEqual(p.returncode, 0, extra)
            self.assertUntouched("log.csv", "edges.csv")
        # --edges cannot be written: the log is not replaced either
        p = run(["simulate", "--rpm", "50", "--samples", "10", "--out", self.path("log.csv"),
                 "--edges", "/nonexistent/dir/edges.csv"])
        self.assertEqual(p.returncode, 1)
        self.assertUntouched("log.csv")

    def test_a_killed_run_leaves_the_existing_log_intact(self):
        self.write("log.csv", self.RECORDED)
        # a long edge-path run (1.8e8 edges, seconds of work), killed while it works
        proc = subprocess.Popen([RWTACHO, "simulate", "--rpm", "6000", "--ts", "0.02", "--samples", "5000000",
                                 "--effect", "missed_pulses:p=0.01", "--out", self.path("log.csv")],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        time.sleep(0.5)
        self.assertIsNone(proc.poll(), "the run ended before it could be killed: make it longer")
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        with open(self.path("log.csv")) as f:
            self.assertEqual(f.read(), self.RECORDED)

    def test_a_successful_run_replaces_the_log(self):
        self.write("log.csv", self.RECORDED)
        headers, columns, rows = self.simulate("--rpm", "50", "--samples", "4")
        self.assertEqual([r[1] for r in rows], ["1", "2", "1", "2"])
        self.assertEqual([f for f in os.listdir(self.dir) if f.startswith(".")], [])

    def test_out_may_not_overwrite_the_profile(self):
        prof = self.write("profile.csv", "t,rpm\n0,50\n1,60\n")
        p = run(["simulate", "--rpm", "50", "--samples", "4", "--profile", prof, "--out", prof])
        self.assertEqual(p.returncode, 2)
        self.assertIn("would overwrite the --profile input", p.stderr)
        with open(prof) as f:
            self.assertEqual(f.read(), "t,rpm\n0,50\n1,60\n")


class Progress(Cli):
    def test_progress_goes_to_stderr_not_into_the_log(self):
        p = run(["simulate", "--rpm", "3000", "--samples", "400000", "--theta-e", "1", "--progress",
                 "--out", self.path("log.csv")])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout, "")
        lines = p.stderr.strip().split("\n")
        self.assertGreaterEqual(len(lines), 2, p.stderr)
        for line in lines:
            self.assertRegex(line, r"^rwtacho simulate: +\d+%$")
        self.assertTrue(lines[-1].endswith("100%"))
        headers, columns, rows = read_log(self.path("log.csv"))
        self.assertContract(headers, columns, rows, 400000)

    def test_no_progress_when_not_asked_off_a_terminal_or_when_quiet(self):
        for extra in [[], ["--progress", "--quiet"]]:
            p = run(["simulate", "--rpm", "3000", "--samples", "300000", "--out", self.path("log.csv")] + extra)
            self.assertEqual(p.returncode, 0)
            self.assertEqual(p.stderr, "", extra)

    def test_progress_on_the_edge_path(self):
        p = run(["simulate", "--rpm", "3000", "--samples", "300000", "--effect", "missed_pulses:p=0.01",
                 "--progress", "--out", self.path("log.csv")])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(p.stderr.strip().endswith("100%"), p.stderr)


class ContractFormat(Cli):
    def test_contract_example_line_for_line(self):
        p = run(["simulate", "--pulses-per-rev", "18", "--ts", "0.1", "--rpm", "50", "--samples", "4",
                 "--out", self.path("a.csv")])
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(self.path("a.csv")) as f:
            self.assertEqual(f.read(), "# pulses_per_rev: 18\n# ts: 0.1\nt,count,ref_rpm\n"
                                       "0.100000,1,50.000000\n0.200000,2,50.000000\n"
                                       "0.300000,1,50.000000\n0.400000,2,50.000000\n")  # paper Table 2

    def test_every_effect_produces_a_contract_log(self):
        for name, spec in EFFECT_EXAMPLES.items():
            with self.subTest(effect=name):
                headers, columns, rows = self.simulate("--rpm", "500", "--samples", "30", "--effect", spec)
                self.assertContract(headers, columns, rows, 30)
                if name == "counter_width":
                    self.assertTrue(all(int(r[1]) < 16 for r in rows))

    def test_combinations_produce_contract_logs(self):
        profile = self.write("profile.csv", "t,rpm\n0,400\n2,900\n3,600\n")
        combos = [
            ["--theta-e", "1", "--seed", "4", "--effect", EFFECT_EXAMPLES["acceleration"],
             "--effect", EFFECT_EXAMPLES["missed_pulses"], "--effect", EFFECT_EXAMPLES["spurious_pulses"]],
            ["--offsets", ",".join(["0.5", "-0.5"] * 9), "--effect", EFFECT_EXAMPLES["speed_ripple"],
             "--effect", EFFECT_EXAMPLES["edge_jitter"], "--effect", EFFECT_EXAMPLES["debounce"],
             "--effect", EFFECT_EXAMPLES["counter_width"]],
            ["--profile", profile, "--effect", EFFECT_EXAMPLES["sampling_jitter"], "--effect", EFFECT_EXAMPLES["clock_drift"]],
            ["--rpm", "-500", "--theta-e", "0.5", "--effect", EFFECT_EXAMPLES["edge_jitter"]],
        ]
        for extra in combos:
            with self.subTest(extra=extra):
                args = ["--samples", "40"] + (extra if "--rpm" in extra else ["--rpm", "500"] + extra)
                headers, columns, rows = self.simulate(*args)
                self.assertContract(headers, columns, rows, 40)

    def test_no_ref_and_flight_core_columns(self):
        headers, columns, rows = self.simulate("--rpm", "100", "--samples", "5", "--no-ref")
        self.assertContract(headers, columns, rows, 5, ref=False)
        self.assertEqual(columns, ["t", "count"])
        headers, columns, rows = self.simulate("--rpm", str(100.0 / 3.0), "--samples", "36", "--theta-e", "1",
                                               "--flight-core")
        self.assertContract(headers, columns, rows, 36)
        self.assertEqual(columns, ["t", "count", "ref_rpm", "sim_count", "core_avg_rpm", "core_band_lo",
                                   "core_band_hi", "core_status"])
        for r in rows:
            self.assertEqual(int(r[1]), int(float(r[3])), "flight core count equals the simulator's")
        self.assertIn("counted_by", headers)

    def test_small_sample_period_keeps_times_increasing(self):
        headers, columns, rows = self.simulate("--rpm", "6000", "--ts", "1e-5", "--samples", "20")
        ts = [float(r[0]) for r in rows]
        self.assertTrue(all(b > a for a, b in zip(ts, ts[1:])))
        for n, t in enumerate(ts, start=1):
            self.assertAlmostEqual(t, n * 1e-5, delta=1e-9)


class PaperThroughTheCli(Cli):
    def counts(self, *args):
        return [int(r[1]) for r in self.simulate(*args)[2]]

    def test_table7_via_offsets_and_phase(self):
        expected = [[1, 1, 0], [1, 1, 0], [2, 2, 1]]
        for row in range(3):
            for col in range(3):
                offsets = [0.0] * 18
                offsets[0] = row - 1.0
                offsets[1] = col - 1.0
                got = self.counts("--rpm", repr(100.0 / 3.0), "--samples", "1", "--phase", "0.5",
                                  "--offsets", ",".join(repr(x) for x in offsets))
                self.assertEqual(got, [expected[row][col]], (row, col))

    def test_tables_11_and_12_via_offsets(self):
        alt = ",".join(["1", "-1"] * 9)  # Table 10: 1, 19, 41, 59, ...
        self.assertEqual(self.counts("--rpm", repr(100.0 / 3.0), "--samples", "4", "--offsets", alt), [2, 0, 2, 0])
        self.assertEqual(self.counts("--rpm", repr(50.0 / 3.0), "--samples", "4", "--offsets", alt), [1, 1, 0, 0])
        self.assertEqual(self.counts("--rpm", "600", "--samples", "10", "--offsets", alt), [18] * 10)

    def test_table3_frequencies(self):
        for rpm, twos in [(repr(100.0 / 3.0), 0), ("35", 1), ("50", 10), ("65", 19), (repr(200.0 / 3.0), 20)]:
            c = self.counts("--rpm", rpm, "--samples", "40")
            self.assertEqual(c.count(2), 2 * twos, rpm)
            self.assertEqual(c.count(1) + c.count(2), 40, rpm)


class Reproducibility(Cli):
    ARGS = ["--rpm", "1500", "--samples", "300", "--theta-e", "1", "--effect", "missed_pulses:p=0.02",
            "--effect", "spurious_pulses:rate=2", "--effect", "sampling_jitter:sigma=1e-4"]

    def bytes_of(self, seed, name):
        self.simulate(*(self.ARGS + ["--seed", str(seed)]), out=name)
        with open(self.path(name), "rb") as f:
            return f.read()

    def test_same_seed_same_bytes_other_seed_other_log(self):
        a = self.bytes_of(5, "a.csv")
        b = self.bytes_of(5, "b.csv")
        c = self.bytes_of(6, "c.csv")
        self.assertEqual(a, b)
        self.assertNotEqual(a, c)


class EdgesFile(Cli):
    def check_edges_bin_into_counts(self, *args):
        headers, columns, rows = self.simulate(*(list(args) + ["--edges", self.path("edges.csv")]))
        ts = float(headers["ts"])
        counts = [int(r[1]) for r in rows]
        with open(self.path("edges.csv")) as f:
            lines = f.read().strip().split("\n")
        self.assertEqual(lines[0], "t,pulse")
        edges = [(float(a), int(b)) for a, b in (line.split(",") for line in lines[1:])]
        self.assertEqual(len(edges), sum(counts))
        binned = [0] * len(counts)
        for t, pulse in edges:
            # the sample whose (t - Ts, t] holds the edge, with the nominal instants as logged
            n = 0
            while n < len(counts) and t > (n + 1) * ts:
                n += 1
            self.assertLess(n, len(counts))
            self.assertGreater(t, 0.0)
            binned[n] += 1
            self.assertGreaterEqual(pulse, -1)
        self.assertEqual(binned, counts)

    def test_edges_bin_into_the_logged_counts_including_ties(self):
        # 600 rpm from 0 deg: a pulse falls exactly on every sample boundary
        self.check_edges_bin_into_counts("--rpm", "600", "--samples", "20")
        self.check_edges_bin_into_counts("--rpm", "50", "--samples", "40", "--theta-e", "1")
        self.check_edges_bin_into_counts("--rpm", "-600", "--samples", "20")
        self.check_edges_bin_into_counts("--rpm", "700", "--samples", "30", "--effect", "spurious_pulses:rate=10")


class RecordedTraces(Cli):
    """tests/data holds small logs recorded with the commands in tests/data/README.md; the
    simulator must keep reproducing them byte for byte (a change is deliberate or a bug)."""

    def check_trace(self, name, args):
        self.simulate(*args, out=name)
        with open(self.path(name)) as f, open(os.path.join(DATA_DIR, name)) as g:
            self.assertEqual(f.read(), g.read(), "%s no longer reproduces" % name)

    def test_table11_trace(self):
        self.check_trace("table11_alternating_33rpm.csv",
                         ["--rpm", "33.333333333333336", "--samples", "36", "--effect",
                          "nonuniformity:theta_e=1,pattern=alternating"])

    def test_all_effects_trace(self):
        self.check_trace("all_effects_seed7.csv",
                         ["--rpm", "2500", "--samples", "200", "--seed", "7", "--theta-e", "1",
                          "--effect", "acceleration:rate=50,sine_amp=100,sine_period=3",
                          "--effect", "speed_ripple:k=2,fraction=0.02",
                          "--effect", "sampling_jitter:sigma=2e-4", "--effect", "clock_drift:ppm=100",
                          "--effect", "missed_pulses:p=0.01", "--effect", "spurious_pulses:rate=1",
                          "--effect", "edge_jitter:sigma=1e-5", "--effect", "debounce:min_spacing=5e-5",
                          "--effect", "counter_width:bits=8"])


if __name__ == "__main__":
    import cli_main

    cli_main.main(__name__, [Help, BadInput, NothingRecordedIsLost, Progress, ContractFormat, PaperThroughTheCli,
                             Reproducibility, EdgesFile, RecordedTraces])
