#!/usr/bin/env python3
"""Nothing lost when a process dies, and huge or hostile inputs with bounded memory: black-box
tests of the built `rwtacho` binary (python3 standard library only).

usage: test_reliability.py RWTACHO_BINARY [TestClass.test_name ...]
       test_reliability.py --list           (one test id per line, for CMake)

Every writer (simulate --out/--edges, analyze --json/--plots) must leave each file it writes
either complete or as it was, after SIGKILL at a random point, after a full disk (RLIMIT_FSIZE,
with SIGXFSZ killing the process or ignored so that write() fails), and after SIGTERM/SIGINT.
Kill points are drawn from a seeded generator (RELIABILITY_SEED, default 12); each test prints
how many runs it killed and how many bytes of recorded data were lost (the assertion: 0).
"""
import os
import random
import resource
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
import cli_main  # noqa: E402

RWTACHO = None
SEED = int(os.environ.get("RELIABILITY_SEED", "12"))
KILLS = int(os.environ.get("RELIABILITY_KILLS", "10"))

RECORDED = "# pulses_per_rev: 18\n# ts: 0.1\n# site: recorded before the test\nt,count,ref_rpm\n" + "".join(
    "%.6f,%d,50.000000\n" % (0.1 * (i + 1), 1 + i % 2) for i in range(40))


def report(what, **figures):
    print("[reliability] %s: %s" % (what, ", ".join("%s=%s" % kv for kv in figures.items())), flush=True)


def limit_file_size(limit_bytes, sigxfsz_kills):
    def preexec():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
        signal.signal(signal.SIGXFSZ, signal.SIG_DFL if sigxfsz_kills else signal.SIG_IGN)
    return preexec


def read_count_log(path):
    """(headers, columns, rows) of a complete count log, or raises AssertionError."""
    with open(path, "rb") as f:
        data = f.read()
    text = data.decode("ascii")
    assert text.endswith("\n"), "the log does not end with a complete line"
    headers, columns, rows = {}, None, []
    for line in text.split("\n")[:-1]:
        if line.startswith("#"):
            k, _, v = line[1:].partition(":")
            headers[k.strip()] = v.strip()
        elif columns is None:
            columns = line.split(",")
        else:
            fields = line.split(",")
            assert len(fields) == len(columns), "ragged row %r" % line
            float(fields[0])
            int(fields[1])
            rows.append(fields)
    assert columns is not None and columns[:2] == ["t", "count"], "no column line"
    return headers, columns, rows


def png_complete(path):
    """A PNG that ends with its IEND chunk (a truncated one does not)."""
    with open(path, "rb") as f:
        data = f.read()
    return data[:8] == b"\x89PNG\r\n\x1a\n" and data[-12:-8] == struct.pack(">I", 0) and data[-8:-4] == b"IEND"


class Base(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="rwtacho-reliability-")
        self.dir = self._tmp.name
        self.rng = random.Random("%d:%s" % (SEED, self.id()))

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def write(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)

    def read(self, name):
        with open(self.path(name), "rb") as f:
            return f.read()

    def debris(self):
        return sorted(n for n in os.listdir(self.dir) if ".tmp" in n)

    def run_tool(self, args, **kw):
        return subprocess.run([RWTACHO] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              errors="replace", **kw)

    def small_log(self, name="wheel.csv", samples="3000"):
        r = self.run_tool(["simulate", "--rpm", "50", "--samples", samples, "--theta-e", "1", "--seed", "3",
                           "--out", self.path(name)])
        self.assertEqual(r.returncode, 0, r.stderr)
        return self.path(name)


class KilledWriters(Base):
    """SIGKILL at seeded random points of real runs; then read what is left."""

    LONG_SIMULATE = ["simulate", "--rpm", "3000", "--ts", "0.02", "--samples", "200000", "--theta-e", "0.5",
                     "--effect", "missed_pulses:p=0.01"]

    def duration(self, args):
        t0 = time.monotonic()
        r = self.run_tool(args)
        self.assertEqual(r.returncode, 0, r.stderr)
        return time.monotonic() - t0

    def kill_at_random_points(self, args, check, kills=KILLS):
        """Runs `args` once to time it, then `kills` times killed at a uniform random fraction of
        that span; check(run_index) inspects what is left after each kill. The machine's speed
        changes between runs (load, caches; CI's is faster): a run that ends before its kill
        instant is checked too, and that instant is drawn again, within the span that run took,
        up to 4 times, so the kills land while the runs work whatever the speed."""
        span = self.duration(args)
        killed = 0
        for i in range(kills):
            u = self.rng.uniform(0.0, 1.0)
            for _ in range(5):
                t0 = time.monotonic()
                proc = subprocess.Popen([RWTACHO] + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                while proc.poll() is None and time.monotonic() - t0 < u * span:
                    time.sleep(0.002)
                working = proc.poll() is None
                if working:
                    proc.send_signal(signal.SIGKILL)
                proc.wait()
                check(i)
                if working:
                    killed += 1
                    break
                span = min(span, time.monotonic() - t0)  # this run was faster: draw within it
        return span, killed

    def test_simulate_killed_anywhere_leaves_the_old_log_or_a_complete_new_one(self):
        out = self.path("log.csv")
        edges = self.path("edges.csv")
        args = self.LONG_SIMULATE + ["--out", out, "--edges", edges]
        old_edges = "t,pulse\n0.5,3\n"
        outcomes = {"old": 0, "new": 0}
        lost = 0

        def check(i):
            nonlocal lost
            data = self.read("log.csv").decode()
            if data == RECORDED:
                outcomes["old"] += 1
                # the edges are committed before the log: the old log may sit beside new edges
            else:
                _, _, rows = read_count_log(out)
                self.assertEqual(len(rows), 200000, "a replaced log must be complete")
                outcomes["new"] += 1
                with open(edges) as f:
                    e = f.read()
                self.assertTrue(e.endswith("\n") and e.startswith("t,pulse\n"))
            lost += 0 if data in (RECORDED,) or data.endswith("\n") else len(RECORDED)
            # restore the recorded state for the next kill
            self.write("log.csv", RECORDED)
            self.write("edges.csv", old_edges)
            for n in self.debris():
                os.unlink(self.path(n))

        self.write("log.csv", RECORDED)
        self.write("edges.csv", old_edges)
        span, killed = self.kill_at_random_points(args, check)
        report("simulate SIGKILL", runs=KILLS, killed=killed, kept_old=outcomes["old"], complete_new=outcomes["new"],
               bytes_lost=lost, run_s="%.2f" % span)
        self.assertEqual(lost, 0)
        self.assertGreater(killed, 0, "no run was killed while it worked: the run is too short")

    def test_analyze_killed_anywhere_leaves_the_old_json_or_a_complete_new_one(self):
        import json
        log = self.small_log()
        js = self.path("a.json")
        old = '{"recorded": "before the test"}\n'
        self.write("a.json", old)
        args = ["analyze", log, "--diagnose", "--max-steps", "1", "--quiet", "--json", js]
        outcomes = {"old": 0, "new": 0}

        def check(i):
            data = self.read("a.json").decode()
            if data == old:
                outcomes["old"] += 1
            else:
                json.loads(data)  # complete, or this raises
                outcomes["new"] += 1
            self.write("a.json", old)

        span, killed = self.kill_at_random_points(args, check)
        report("analyze --json SIGKILL", runs=KILLS, killed=killed, kept_old=outcomes["old"],
               complete_new=outcomes["new"], bytes_lost=0, run_s="%.2f" % span)
        self.assertGreater(killed, 0)

    def test_plots_killed_anywhere_leave_each_old_plot_or_a_complete_new_one(self):
        log = self.small_log()
        plots = self.path("plots")
        r = self.run_tool(["analyze", log, "--quiet", "--plots", plots])
        self.assertEqual(r.returncode, 0, r.stderr)
        names = sorted(n for n in os.listdir(plots) if n.endswith(".png"))
        self.assertGreater(len(names), 5)
        before = {n: open(os.path.join(plots, n), "rb").read() for n in names}
        args = ["analyze", log, "--quiet", "--plots", plots]
        torn = 0

        def check(i):
            nonlocal torn
            for n in os.listdir(plots):
                p = os.path.join(plots, n)
                if n.endswith(".png") and not png_complete(p):
                    torn += 1
            for n, data in before.items():  # restore
                with open(os.path.join(plots, n), "wb") as f:
                    f.write(data)

        span, killed = self.kill_at_random_points(args, check)
        report("analyze --plots SIGKILL", runs=KILLS, killed=killed, torn_png=torn, run_s="%.2f" % span)
        self.assertEqual(torn, 0, "a killed run left truncated PNG files")
        self.assertGreater(killed, 0)


def fake_gnuplot(bindir, marker):
    """A `gnuplot` for PATH that writes its pid to `marker`, then an empty file into its working
    directory (the staging directory) every 20 ms or so, for about a minute, going on when the
    directory is gone (`true`, not the special builtin `:`, whose failed redirection would end the
    shell): it stands in for a real gnuplot still rendering when rwtacho dies. (It writes no faster
    than a gnuplot writes its PNGs: the interrupt cleanup's few passes over the directory are not
    meant to outrun a writer.)"""
    os.makedirs(bindir, exist_ok=True)
    script = os.path.join(bindir, "gnuplot")
    with open(script, "w") as f:
        f.write("#!/bin/sh\necho $$ > '%s.part' && mv '%s.part' '%s'\n" % (marker, marker, marker)
                + "i=0\nwhile [ $i -lt 3000 ]; do true 2>/dev/null > \"f$i.png\"; sleep 0.02; i=$((i + 1)); done\n")
    os.chmod(script, 0o755)
    return dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))


def alive(pid):
    """True while `pid` runs (a zombie, dead but not yet reaped by its new parent, is not alive)."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


class OrphanedPlotter(Base):
    """gnuplot is rwtacho's child: it must not outlive the run that started it (an orphan would
    go on writing into the staging directory that the next run or a cleanup is removing)."""

    def plot_until_gnuplot_runs(self, env, marker):
        log = self.small_log()
        proc = subprocess.Popen([RWTACHO, "analyze", log, "--quiet", "--plots", self.path("plots")], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 120.0
        while not os.path.exists(marker) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        self.assertTrue(os.path.exists(marker), "gnuplot never started")
        with open(marker) as f:
            pid = int(f.read())
        self.addCleanup(lambda: alive(pid) and os.kill(pid, signal.SIGKILL))
        return proc, pid

    def assert_gone_soon(self, pid, why):
        deadline = time.monotonic() + 10.0
        while alive(pid) and time.monotonic() < deadline:
            time.sleep(0.01)
        self.assertFalse(alive(pid), "gnuplot (pid %d) still runs %s" % (pid, why))

    def test_gnuplot_dies_with_a_killed_run(self):
        marker = self.path("gnuplot.pid")
        env = fake_gnuplot(self.path("bin"), marker)
        proc, pid = self.plot_until_gnuplot_runs(env, marker)
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
        self.assert_gone_soon(pid, "10 s after rwtacho was killed (SIGKILL)")

    def test_gnuplot_ends_with_an_interrupted_run_which_leaves_no_staging(self):
        for sig in (signal.SIGTERM, signal.SIGINT):
            marker = self.path("gnuplot-%d.pid" % sig)
            env = fake_gnuplot(self.path("bin"), marker)
            proc, pid = self.plot_until_gnuplot_runs(env, marker)
            proc.send_signal(sig)
            proc.communicate(timeout=60)
            self.assertEqual(proc.returncode, -sig)
            self.assert_gone_soon(pid, "after rwtacho ended on %s" % sig.name)
            plots = self.path("plots")
            self.assertEqual([n for n in os.listdir(plots) if n.startswith(".rwtacho-staging.")], [],
                             "staging left behind after %s" % sig.name)


class Signals(Base):
    def test_sigterm_and_sigint_leave_the_old_log_and_no_debris(self):
        for sig in (signal.SIGTERM, signal.SIGINT):
            self.write("log.csv", RECORDED)
            # 100x the killed writers' run (tens of seconds on any machine); the signal goes as soon
            # as the temporary file exists, so it always lands while the log is being written.
            args = list(KilledWriters.LONG_SIMULATE)
            args[args.index("--samples") + 1] = "20000000"
            proc = subprocess.Popen([RWTACHO] + args + ["--out", self.path("log.csv")],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            deadline = time.monotonic() + 300.0
            while not self.debris() and proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.005)
            self.assertIsNone(proc.poll(), "the run ended before the signal")
            self.assertNotEqual(self.debris(), [], "no temporary file appeared within 300 s")
            proc.send_signal(sig)
            _, err = proc.communicate()
            self.assertNotEqual(proc.returncode, 0)
            self.assertEqual(self.read("log.csv").decode(), RECORDED)
            self.assertEqual(self.debris(), [], "temporary files left behind after %s" % sig.name)

    def test_sigterm_and_sigint_while_plotting_leave_the_old_plots_and_no_staging(self):
        log = self.small_log()
        plots = self.path("plots")
        args = [RWTACHO, "analyze", log, "--quiet", "--plots", plots]
        r = self.run_tool(args[1:])
        self.assertEqual(r.returncode, 0, r.stderr)

        def contents():
            return {n: open(os.path.join(plots, n), "rb").read() for n in sorted(os.listdir(plots))}

        def staging():
            return [n for n in os.listdir(plots) if n.startswith(".rwtacho-staging.")]

        before = contents()
        for sig in (signal.SIGTERM, signal.SIGINT):
            # the signal goes as soon as the staging directory exists (while the data and gnuplot's
            # PNGs are written into it); a run that finished first does not count: run again
            for _ in range(10):
                proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                deadline = time.monotonic() + 300.0
                while not staging() and proc.poll() is None and time.monotonic() < deadline:
                    time.sleep(0.002)
                proc.send_signal(sig)
                proc.communicate()
                if proc.returncode == -sig:
                    break
            self.assertEqual(proc.returncode, -sig, "the signal never landed while plotting (10 runs)")
            self.assertEqual(staging(), [], "staging left behind after %s" % sig.name)
            # all old (or all replaced by the same plots, if the signal came after the commit)
            self.assertEqual(contents(), before, "the plots changed after %s" % sig.name)


class FullDisk(Base):
    """RLIMIT_FSIZE stands in for a full disk: below the limit writes succeed, at it they fail
    (SIGXFSZ ignored: write() returns EFBIG) or the process is killed (SIGXFSZ default)."""

    def test_simulate_on_a_full_disk_keeps_the_old_log(self):
        for kills in (False, True):
            self.write("log.csv", RECORDED)
            r = self.run_tool(["simulate", "--rpm", "50", "--samples", "20000", "--out", self.path("log.csv")],
                              preexec_fn=limit_file_size(64 * 1024, kills))
            self.assertNotEqual(r.returncode, 0)
            self.assertEqual(self.read("log.csv").decode(), RECORDED)
            if not kills:
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn("write failed", r.stderr)
                self.assertEqual(self.debris(), [])

    def json_size(self, log):
        js = self.path("probe.json")
        r = self.run_tool(["analyze", log, "--quiet", "--json", js])
        self.assertEqual(r.returncode, 0, r.stderr)
        size = os.path.getsize(js)
        os.unlink(js)
        return size

    def test_analyze_json_on_a_full_disk_keeps_the_old_json(self):
        log = self.small_log()
        size = self.json_size(log)
        old = '{"recorded": "before the test"}\n'
        # the limit falls in the last buffered block too, which only the final flush writes
        for limit in sorted({size // 3, size - 1, (size // 8192) * 8192 + 1 if size > 8192 else size - 7}):
            for kills in (False, True):
                self.write("a.json", old)
                r = self.run_tool(["analyze", log, "--quiet", "--json", self.path("a.json")],
                                  preexec_fn=limit_file_size(limit, kills))
                self.assertNotEqual(r.returncode, 0, "limit %d: a full disk went unnoticed" % limit)
                self.assertEqual(self.read("a.json").decode(), old, "limit %d destroyed the old JSON" % limit)
                if not kills:
                    self.assertIn("a.json", r.stderr)
                    self.assertEqual(self.debris(), [], "limit %d left temporary files" % limit)

    def test_plots_on_a_full_disk_keep_the_old_plots(self):
        log = self.small_log()
        plots = self.path("plots")
        r = self.run_tool(["analyze", log, "--quiet", "--plots", plots])
        self.assertEqual(r.returncode, 0, r.stderr)
        before = {n: open(os.path.join(plots, n), "rb").read() for n in os.listdir(plots) if n.endswith(".png")}
        r = self.run_tool(["analyze", log, "--quiet", "--plots", plots], preexec_fn=limit_file_size(20000, False))
        self.assertEqual(r.returncode, 1, r.stderr)
        for n, data in before.items():
            with open(os.path.join(plots, n), "rb") as f:
                self.assertEqual(f.read(), data, "%s was damaged by a failed run" % n)
        self.assertEqual([n for n in os.listdir(plots) if n.startswith(".")], [], "staging debris left")


def peak_rss_kb(args):
    """Runs args; returns (returncode, stderr, peak RSS of the child in KiB)."""
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = proc.stderr.read()
    _, status, ru = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, err.decode("ascii", "replace"), ru.ru_maxrss


class HugeInputs(Base):
    """Huge and hostile inputs: a clear error or a result, with memory bounded by the data."""

    def test_binary_file_is_refused_at_once_by_name(self):
        data = random.Random(SEED).randbytes(2 * 1024 * 1024)
        with open(self.path("blob.bin"), "wb") as f:
            f.write(b"\x7fELF" + data)
        rc, err, rss = peak_rss_kb([RWTACHO, "analyze", self.path("blob.bin")])
        self.assertEqual(rc, 2, err)
        self.assertIn(self.path("blob.bin") + ":", err)
        self.assertEqual(len(err.splitlines()), 1, err)
        self.assertTrue(all(32 <= ord(c) < 127 for c in err.strip()), "unprintable bytes in the error: %r" % err)
        report("binary 2 MiB file", peak_rss_kb=rss, error=err.strip()[-70:])

    def test_a_one_megabyte_line_gets_a_short_clear_error(self):
        self.write("long.csv", "# pulses_per_rev: 18\n# ts: 0.1\nt,count\n0.1," + "7" * 1000000 + "x\n")
        rc, err, rss = peak_rss_kb([RWTACHO, "analyze", self.path("long.csv")])
        self.assertEqual(rc, 2, err)
        self.assertIn("long.csv:4: count", err)
        self.assertLess(len(err), 300)
        self.write("longer.csv", "t,count\n" + "1" * (2 * 1024 * 1024) + "\n")
        rc2, err2, rss2 = peak_rss_kb([RWTACHO, "analyze", self.path("longer.csv")])
        self.assertEqual(rc2, 2, err2)
        self.assertIn("longer.csv:2: line longer than 1048576 bytes", err2)
        report("1 MB line", peak_rss_kb=rss, error=err.strip()[-60:])
        report("2 MiB line", peak_rss_kb=rss2, error=err2.strip()[-60:])

    def test_ten_million_sample_log_is_read_with_memory_bounded_by_its_data(self):
        samples = int(os.environ.get("RELIABILITY_HUGE_SAMPLES", "10000000"))
        log = self.path("huge.csv")
        rc, err, sim_rss = peak_rss_kb([RWTACHO, "simulate", "--rpm", "50", "--samples", str(samples), "--quiet",
                                        "--out", log])
        self.assertEqual(rc, 0, err)
        size = os.path.getsize(log)
        # an analysis that refuses early still reads the whole log: --ts far too long for the log
        rc, err, rss = peak_rss_kb([RWTACHO, "analyze", log, "--ts", "1000", "--quiet"])
        self.assertEqual(rc, 2, err)
        self.assertIn("less than Ts", err)
        # the data: t, count, ref_rpm as doubles/int64 = 24 B per sample; the reader's vectors
        # grow by doubling and the analysis copies t and count (16 B): about 2x the data. The text
        # of the file (as large as the data) is never held whole.
        data_kb = 24 * samples // 1024
        report("%d-sample log (%d MB)" % (samples, size // 1000000), simulate_peak_rss_kb=sim_rss,
               analyze_read_peak_rss_kb=rss, data_kb=data_kb, file_kb=size // 1024)
        self.assertLess(rss, 2.2 * data_kb + 64 * 1024, "peak RSS %d KiB for %d KiB of data" % (rss, data_kb))


if __name__ == "__main__":
    cli_main.main(__name__, [KilledWriters, OrphanedPlotter, Signals, FullDisk, HugeInputs])
