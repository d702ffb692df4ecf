#!/usr/bin/env python3
"""Black-box tests of `rwtacho analyze`'s run-time settings (issue 13): RWTACHO_THREADS parsed by
the CLI (a bad value is an error naming it; the result does not depend on the thread count),
RWTACHO_TIMING, and the progress line, drawn on stderr only when stderr is a terminal; and the
plot call, made without a shell (a quote or a dollar in --plots is just a character).

usage: test_cli_analyze_env.py RWTACHO_BINARY [TestClass.test_name ...]
       test_cli_analyze_env.py --list           (one test id per line, for CMake)
"""
import math
import os
import pty
import shutil
import subprocess
import tempfile
import unittest

RWTACHO = None


def write_log(path, n=800, p=18, ts=0.1, rpm=47.0, lose_every=37):
    """An ideal wheel with ref_rpm, a pulse dropped every `lose_every` samples: a failing model
    that --diagnose fixes (missed pulses)."""
    spacing = 360.0 / p
    lines = ["# pulses_per_rev: %d" % p, "# ts: %g" % ts, "t,count,ref_rpm"]
    for i in range(1, n + 1):
        a0 = 3.0 + rpm * 6.0 * ts * (i - 1)
        a1 = 3.0 + rpm * 6.0 * ts * i
        c = math.floor(a1 / spacing) - math.floor(a0 / spacing)
        if i % lose_every == 0 and c > 0:
            c -= 1
        lines.append("%.1f,%d,%g" % (i * ts, c, rpm))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def run(args, env_extra, timeout=300):
    env = dict(os.environ)
    env.pop("RWTACHO_THREADS", None)
    env.pop("RWTACHO_TIMING", None)
    env.update(env_extra)
    return subprocess.run([RWTACHO] + list(args), capture_output=True, text=True, timeout=timeout, env=env)


class Environment(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="rwtacho-env-")
        self.log = os.path.join(self.dir, "log.csv")
        write_log(self.log)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_bad_thread_count_is_named(self):
        for bad in ["abc", "0", "-2", "3x", "99999"]:
            r = run(["analyze", self.log], {"RWTACHO_THREADS": bad})
            self.assertEqual(r.returncode, 2, "RWTACHO_THREADS=%s: %s" % (bad, r.stderr))
            self.assertIn("RWTACHO_THREADS", r.stderr)
            self.assertNotIn("Traceback", r.stderr)

    def test_result_does_not_depend_on_the_thread_count(self):
        outs = []
        for threads in ["1", "3"]:
            js = os.path.join(self.dir, "t%s.json" % threads)
            r = run(["analyze", self.log, "--diagnose", "--quiet", "--json", js], {"RWTACHO_THREADS": threads})
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(js) as f:
                outs.append(f.read().replace(js, ""))
        self.assertEqual(outs[0], outs[1])

    def test_timing_on_request_and_silent_otherwise(self):
        r = run(["analyze", self.log, "--diagnose", "--quiet"], {"RWTACHO_TIMING": "1"})
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("timing: fit the model", r.stderr)
        self.assertIn("timing:   candidate missed_pulses", r.stderr)
        # stderr is a pipe here, not a terminal: no progress line, nothing at all
        r = run(["analyze", self.log, "--diagnose", "--quiet"], {})
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr, "")

    def test_progress_line_on_a_terminal(self):
        master, slave = pty.openpty()
        env = dict(os.environ)
        env.pop("RWTACHO_TIMING", None)
        p = subprocess.Popen([RWTACHO, "analyze", self.log, "--diagnose", "--quiet"], stdout=subprocess.DEVNULL,
                             stderr=slave, env=env)
        os.close(slave)
        seen = b""
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # the other side closed (Linux: EIO)
                break
            if not chunk:
                break
            seen += chunk
        os.close(master)
        self.assertEqual(p.wait(timeout=300), 0)
        text = seen.decode("utf-8", "replace")
        self.assertIn("rwtacho analyze: fit the model", text)
        self.assertIn("step 1: candidates", text)
        self.assertIn("left in this phase", text)  # an estimate once a candidate has finished
        self.assertTrue(text.endswith("\r\x1b[K"), repr(text[-40:]))  # the line is cleared at the end


class PlotPaths(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="rwtacho-plots-")
        self.log = os.path.join(self.dir, "log.csv")
        write_log(self.log, n=300, lose_every=1000)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    @unittest.skipIf(shutil.which("gnuplot") is None, "gnuplot not installed (scripts/setup.sh installs gnuplot-nox)")
    def test_quote_and_dollar_in_the_plot_directory(self):
        for name in ["it's plots", "a $HOME `x` dir", 'say "hi"']:
            out = os.path.join(self.dir, name)
            r = run(["analyze", self.log, "--quiet", "--plots", out], {})
            self.assertEqual(r.returncode, 0, name + ": " + r.stderr)
            pngs = [f for f in os.listdir(out) if f.endswith(".png")]
            self.assertIn("counts.png", pngs, name)
            self.assertGreater(os.path.getsize(os.path.join(out, "counts.png")), 0)


if __name__ == "__main__":
    import cli_main

    cli_main.main(__name__, [Environment, PlotPaths])
