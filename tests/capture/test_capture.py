#!/usr/bin/env python3
"""Black-box tests of `rwtacho analyze` on logic-analyzer captures (issue 14): sigrok sessions
(.sr) and VCD files, written by an independent script (capture_gen.py: an exact pulse timeline
and the counts it must give) and by the real sigrok tool (sigrok-cli 0.7 / libsigrok 0.5: its
demo device, and its srzip and VCD writers converting the script's captures). Bad captures must
stop with exit status 2 and an error naming the problem.

One capture recorded by a physical logic analyzer (a ChronoVu LA-16 on an SPI bus, from
sigrok's public example captures: real/README.md) is read too, exactly against an independent
reading of the file, directly and after libsigrok converted it.

usage: test_capture.py RWTACHO_BINARY [TestClass.test_name ...]
       test_capture.py --list
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
import capture_gen as gen  # noqa: E402
from cli_main import main  # noqa: E402

RWTACHO = None
SKIP = 77  # ctest SKIP_RETURN_CODE: only when sigrok-cli is missing, with a loud message

# the wheel of the tests: P = 18, 300 rpm (90 pulses/s), pulses misplaced by up to 1.5 deg
P = 18
RPM = 300.0
OFFSETS = [1.5 * ((7 * k) % 11 - 5) / 5.0 for k in range(P)]


def run(args, timeout=300):
    return subprocess.run([RWTACHO] + list(args), capture_output=True, text=True, timeout=timeout)


def read_counts(path):
    counts, header = [], {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("#"):
                k, _, v = line[1:].partition(":")
                header[k.strip()] = v.strip()
            elif line and not line.startswith("t,"):
                counts.append(int(line.split(",")[1]))
    return counts, header


class Base(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="rwtacho-capture-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def counted(self, capture, *args):
        out = self.path("counted.csv")
        r = run(["analyze", capture, "--write-log", out, "--quiet", "--pulses-per-rev", str(P)] + list(args))
        self.assertEqual(r.returncode, 0, r.stderr)
        return read_counts(out)

    def expect_error(self, capture, words, *args):
        r = run(["analyze", capture, "--pulses-per-rev", str(P), "--ts", "0.1"] + list(args))
        self.assertEqual(r.returncode, 2, "stdout:\n%s\nstderr:\n%s" % (r.stdout, r.stderr))
        self.assertIn("rwtacho analyze: error:", r.stderr)
        for w in words:
            self.assertIn(w, r.stderr)
        return r.stderr


class IndependentVcd(Base):
    """The script's VCD: 1 ns timescale, the tacho on 'tacho', a second line, an 8-bit bus."""

    def setUp(self):
        super().setUp()
        self.rise, self.fall, self.end = gen.pulse_timeline(P, RPM, 20.0, OFFSETS, tick_s=1e-9)
        other_r, other_f, _ = gen.pulse_timeline(5, 60.0, 20.0, tick_s=1e-9)
        self.vcd = self.path("bench.vcd")
        gen.write_vcd(self.vcd, "1 ns", self.end, [("tacho", self.rise, self.fall, 0),
                                                   ("index", other_r, other_f, 0)])

    def test_rising_edges_counted_exactly(self):
        counts, header = self.counted(self.vcd, "--channel", "tacho", "--ts", "0.1")
        self.assertEqual(counts, gen.expected_counts(self.rise, 100_000_000, self.end))
        self.assertEqual(header["pulses_per_rev"], "18")
        self.assertEqual(header["capture_channel"], "tacho")

    def test_falling_and_both_edges(self):
        fall, _ = self.counted(self.vcd, "--channel", "tacho", "--ts", "0.1", "--edges", "falling")
        self.assertEqual(fall, gen.expected_counts(self.fall, 100_000_000, self.end))
        both, _ = self.counted(self.vcd, "--channel", "tacho", "--ts", "0.1", "--edges", "both")
        self.assertEqual(both, gen.expected_counts(sorted(self.rise + self.fall), 100_000_000, self.end))

    def test_boundary_phase_shifts_the_boundaries(self):
        counts, _ = self.counted(self.vcd, "--channel", "tacho", "--ts", "0.05", "--boundary-phase", "0.0123")
        self.assertEqual(counts, gen.expected_counts(self.rise, 50_000_000, self.end, phase_ticks=12_300_000))

    def test_channel_by_index_scoped_name_and_vector_bit(self):
        want = gen.expected_counts(self.rise, 100_000_000, self.end)
        self.assertEqual(self.counted(self.vcd, "--channel", "0", "--ts", "0.1")[0], want)
        self.assertEqual(self.counted(self.vcd, "--channel", "bench.tacho", "--ts", "0.1")[0], want)
        self.assertEqual(self.counted(self.vcd, "--channel", "bus[2]", "--ts", "0.1")[0], want)

    def test_vector_without_a_bit_is_refused(self):
        self.expect_error(self.vcd, ["bus[7:0] is a 8-bit vector", "bus[k]"], "--channel", "bus")

    def test_wrong_channel_lists_the_channels(self):
        self.expect_error(self.vcd, ["no channel 'D0'", "0:tacho", "1:index", "2:bus[7:0]"], "--channel", "D0")

    def test_no_channel_given_for_a_multichannel_capture(self):
        self.expect_error(self.vcd, ["choose one with --channel", "0:tacho"])

    def test_capture_needs_ts(self):
        r = run(["analyze", self.vcd, "--channel", "tacho", "--pulses-per-rev", "18"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("give --ts", r.stderr)

    def test_diagnosis_names_the_misplacement(self):
        """The whole loop on the capture: the script's pulses are misplaced (nonuniformity)."""
        rise, fall, end = gen.pulse_timeline(P, 47.0, 300.0, OFFSETS, tick_s=1e-6)
        vcd = self.path("slow.vcd")
        gen.write_vcd(vcd, "1 us", end, [("tacho", rise, fall, 0)], bus=False)
        js = self.path("a.json")
        r = run(["analyze", vcd, "--ts", "0.1", "--pulses-per-rev", "18", "--diagnose", "--json", js, "--quiet"])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(js) as f:
            res = json.load(f)
        self.assertEqual(res["samples"], 3000)
        self.assertEqual(res["missing_effect"], "nonuniformity")


class IndependentSigrok(Base):
    """The script's .sr: 1 MHz, channels tacho and index packed as bits 0 and 1."""

    def setUp(self):
        super().setUp()
        self.rise, self.fall, self.end = gen.pulse_timeline(P, RPM, 3.0, OFFSETS, tick_s=1e-6)
        r2, f2, _ = gen.pulse_timeline(5, 60.0, 3.0, tick_s=1e-6)
        self.n = self.end + 1
        self.channels = [("tacho", self.rise, self.fall, 0), ("index", r2, f2, 0)]
        self.sr = self.path("bench.sr")
        gen.write_sr(self.sr, "1 MHz", self.n, self.channels, chunk_samples=300_000)

    def test_counts_exactly_across_chunks(self):
        counts, header = self.counted(self.sr, "--channel", "tacho", "--ts", "0.1")
        self.assertEqual(counts, gen.expected_counts(self.rise, 100_000, self.end))
        self.assertIn("samplerate 1 MHz", header["capture"])

    def test_second_channel_by_index_with_sparse_probe_numbers(self):
        sr = self.path("sparse.sr")
        gen.write_sr(sr, "1000 kHz", self.n, self.channels, probe_numbers=[3, 7])
        counts, _ = self.counted(sr, "--channel", "1", "--ts", "0.1")
        self.assertEqual(counts, gen.expected_counts(self.channels[1][1], 100_000, self.end))

    def test_wrong_channel_lists_the_channels(self):
        self.expect_error(self.sr, ["no channel 'D3'", "0:tacho", "1:index"], "--channel", "D3")

    def test_channel_without_edges(self):
        sr = self.path("flat.sr")
        gen.write_sr(sr, "1 MHz", 500_000, [("tacho", [], [], 1)])
        self.expect_error(sr, ["channel tacho has no rising edges", "never changes", "wrong channel?"])

    def test_truncated_file(self):
        with open(self.sr, "rb") as f:
            data = f.read()
        cut = self.path("cut.sr")
        with open(cut, "wb") as f:
            f.write(data[: len(data) // 2])
        self.expect_error(cut, ["truncated"], "--channel", "tacho")

    def test_corrupt_member(self):
        with open(self.sr, "rb") as f:
            data = bytearray(f.read())
        with zipfile.ZipFile(self.sr) as z:
            info = z.getinfo("logic-1-2")
        start = info.header_offset + 30 + len(info.filename) + 40
        for i in range(start, start + 64):
            data[i] ^= 0x5A
        bad = self.path("corrupt.sr")
        with open(bad, "wb") as f:
            f.write(bytes(data))
        self.expect_error(bad, ["member logic-1-2", "corrupt"], "--channel", "tacho")

    def test_unsupported_version(self):
        sr = self.path("v3.sr")
        gen.write_sr(sr, "1 MHz", 1000, [("tacho", [10], [20], 0)], version="3")
        self.expect_error(sr, ["version '3' is not supported"], "--channel", "tacho")

    def test_not_a_zip(self):
        bad = self.path("text.sr")
        with open(bad, "w") as f:
            f.write("this is not a capture\n")
        self.expect_error(bad, ["not a ZIP archive"])

    def test_truncated_vcd(self):
        vcd = self.path("cut.vcd")
        with open(vcd, "w") as f:
            f.write("$timescale 1 us $end\n$scope module a $end\n$var wire 1 ! tacho")
        self.expect_error(vcd, ["cut.vcd:3:", "$var has no $end", "truncated"])

    def test_vcd_without_timescale(self):
        vcd = self.path("nots.vcd")
        with open(vcd, "w") as f:
            f.write("$var wire 1 ! tacho $end $enddefinitions $end\n#0 0!\n#5 1!\n#9 0!\n")
        self.expect_error(vcd, ["no $timescale"])


def sigrok_cli():
    exe = shutil.which("sigrok-cli")
    if exe is None:
        sys.stderr.write("\n*** SKIPPED: sigrok-cli is not installed (scripts/setup.sh --tests installs it); "
                         "the real-tool capture tests did not run ***\n")
        sys.exit(SKIP)
    return exe


class RealSigrokTool(Base):
    """Files written by sigrok-cli (libsigrok's srzip and VCD writers, its demo device)."""

    def test_demo_device_counter_pattern(self):
        """The demo device's 'incremental' pattern is a counter over the samples: D7 is bit 7, a
        square wave of 256 samples; at 200 kHz (its default) that is 781.25 rising edges/s."""
        exe = sigrok_cli()
        sr = self.path("demo.sr")
        r = subprocess.run([exe, "-d", "demo", "-g", "Logic", "-c", "pattern=incremental", "-C", "D0,D1,D2,D3,D4,D5,D6,D7",
                            "--samples", "600000", "-o", sr], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        with zipfile.ZipFile(sr) as z:
            meta = z.read("metadata").decode()
        self.assertIn("samplerate=200 kHz", meta)
        counts, _ = self.counted(sr, "--channel", "D7", "--ts", "0.1")
        # rising edges of bit 7 of the sample index: samples 128 + 256 k (counter starts at 0)
        rising = list(range(128, 600_000, 256))
        self.assertEqual(counts, gen.expected_counts(rising, 20_000, 599_999))
        d5, _ = self.counted(sr, "--channel", "D5", "--ts", "0.1")
        self.assertEqual(d5, gen.expected_counts(list(range(32, 600_000, 64)), 20_000, 599_999))

    def test_sigrok_converts_the_script_vcd_to_sr(self):
        """libsigrok reads the script's VCD and writes a .sr; both give the script's counts."""
        exe = sigrok_cli()
        rise, fall, end = gen.pulse_timeline(P, RPM, 2.0, OFFSETS, tick_s=1e-6)
        vcd = self.path("bench.vcd")
        # libsigrok 0.5.2's VCD input stops at the first vector change: scalars only here
        gen.write_vcd(vcd, "1 us", end, [("tacho", rise, fall, 0)], bus=False)
        sr = self.path("bench.sr")
        r = subprocess.run([exe, "-I", "vcd", "-i", vcd, "-o", sr], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        want = gen.expected_counts(rise, 100_000, end)
        from_sr, _ = self.counted(sr, "--channel", "tacho", "--ts", "0.1")
        self.assertEqual(from_sr[: len(want) - 1], want[: len(want) - 1])
        self.assertEqual(self.counted(vcd, "--channel", "tacho", "--ts", "0.1")[0], want)

    def test_sigrok_vcd_output_of_a_demo_capture(self):
        """libsigrok's VCD writer (several changes on one '#t' line) against its own .sr."""
        exe = sigrok_cli()
        sr = self.path("demo.sr")
        r = subprocess.run([exe, "-d", "demo", "-g", "Logic", "-c", "pattern=incremental", "-C", "D2,D6",
                            "--samples", "200000", "-o", sr], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        vcd = self.path("demo.vcd")
        r = subprocess.run([exe, "-i", sr, "-O", "vcd", "-o", vcd], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(vcd) as f:
            self.assertIn("$var wire 1 \" D6 $end", f.read())
        for ch in ("D2", "D6"):
            a, _ = self.counted(sr, "--channel", ch, "--ts", "0.01", "--edges", "both")
            b, _ = self.counted(vcd, "--channel", ch, "--ts", "0.01", "--edges", "both")
            # the .sr ends at its last sample (199 999); libsigrok's VCD ends one tick later, at
            # its closing timestamp #200000, so it has one more boundary (at 0.01 s steps: none)
            self.assertEqual(a, b[: len(a)], ch)
            self.assertLessEqual(len(b) - len(a), 1)
            self.assertGreater(sum(a), 1000)


REAL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "real")


def vcd_edges(path, ident):
    """An independent reading of a scalar wire's edges in a VCD (times in $timescale units), and
    the capture's last time: enough for the plain files a logic analyzer exports."""
    level, t, rising, falling = None, 0, [], []
    with open(path, newline="") as f:
        for line in f:
            line = line.strip()
            if line.startswith("#"):
                t = int(line[1:])
            elif len(line) >= 2 and line[0] in "01" and line[1:] == ident:
                v = int(line[0])
                if level == 0 and v == 1:
                    rising.append(t)
                elif level == 1 and v == 0:
                    falling.append(t)
                level = v
    return rising, falling, t


class RealLogicAnalyzer(Base):
    """A capture recorded by a physical logic analyzer: a ChronoVu LA-16 (16 channels, 1 ns
    timescale, CRLF lines, exported by ChronoVu's own software) on an SPI flash read, from
    sigrok's public example captures (sigrok-dumps, public domain; see real/README.md). Channel_0
    is the SPI clock: 160 real clock edges in 16 bursts. Its counts are checked against an
    independent reading of the file, and again after libsigrok converted it to a .sr."""

    LA16 = os.path.join(REAL, "chronovu_la16_spiflash_read16.vcd")
    TS = "0.00001"  # 10 us: 10 000 ticks of 1 ns; a burst of 8 clocks spans about 8 us

    def test_real_capture_counted_exactly_for_every_edge_kind_and_phase(self):
        rise, fall, end = vcd_edges(self.LA16, "0")
        self.assertEqual(len(rise), 160)
        for edges, want_edges in (("rising", rise), ("falling", fall), ("both", sorted(rise + fall))):
            counts, header = self.counted(self.LA16, "--channel", "Channel_0", "--ts", self.TS, "--edges", edges)
            self.assertEqual(counts, gen.expected_counts(want_edges, 10_000, end), edges)
        self.assertEqual(header["capture_channel"], "Channel_0")
        counts, _ = self.counted(self.LA16, "--channel", "0", "--ts", self.TS, "--boundary-phase", "0.000003217")
        self.assertEqual(counts, gen.expected_counts(rise, 10_000, end, phase_ticks=3217))
        self.assertGreater(max(counts), 1)

    def test_real_capture_through_libsigrok_gives_the_same_counts(self):
        exe = sigrok_cli()
        sr = self.path("la16.sr")
        # every change in the file lies on a 5 ns grid: downsampled to 200 MHz nothing moves
        r = subprocess.run([exe, "-I", "vcd:downsample=5", "-i", self.LA16, "-o", sr],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        from_sr, _ = self.counted(sr, "--channel", "Channel_0", "--ts", self.TS)
        from_vcd, _ = self.counted(self.LA16, "--channel", "Channel_0", "--ts", self.TS)
        self.assertEqual(from_sr, from_vcd[: len(from_sr)])
        self.assertEqual(sum(from_sr), 160)

    def test_real_capture_wrong_or_flat_channel_is_named(self):
        err = self.expect_error(self.LA16, ["no channel 'CLK'", "0:Channel_0", "15:Channel_15"], "--channel", "CLK")
        self.assertNotIn("Traceback", err)
        # Channel_13 stays low for the whole capture
        self.expect_error(self.LA16, ["Channel_13", "no rising edges"], "--channel", "Channel_13")


class TelemetryExport(Base):
    """A telemetry export with its own names, units and separator, read with --columns."""

    def simulated(self):
        log = self.path("wheel.csv")
        r = run(["simulate", "--rpm", "120", "--samples", "1500", "--theta-e", "1", "--seed", "3",
                 "--effect", "acceleration:rate=0.5", "--out", log])
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = []
        with open(log) as f:
            for line in f:
                if line[0].isdigit():
                    t, c, ref = line.strip().split(",")
                    rows.append((float(t), int(c), float(ref)))
        return log, rows

    def analyze_json(self, *args):
        js = self.path("r%d.json" % len(os.listdir(self.dir)))
        r = run(["analyze"] + list(args) + ["--diagnose", "--json", js, "--quiet"])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(js) as f:
            return json.load(f)

    def test_export_gives_the_same_analysis_as_the_contract_log(self):
        log, rows = self.simulated()
        export = self.path("telemetry.csv")
        with open(export, "w") as f:
            f.write("# wheel telemetry export\nframe;time_ms;pulses;wheel_speed_rads;temp_c\n")
            for i, (t, c, ref) in enumerate(rows):
                f.write("%d;%.3f;%d;%.9f;21.5\n" % (i, t * 1000.0, c, ref * 2 * 3.141592653589793 / 60.0))
        a = self.analyze_json(log)
        b = self.analyze_json(export, "--columns", "t=time_ms:ms,count=pulses,ref_rpm=wheel_speed_rads:rad/s",
                              "--pulses-per-rev", "18", "--ts", "0.1")
        self.assertEqual(b["samples"], 1500)
        self.assertTrue(b["has_ref"])
        self.assertEqual(b["missing_effect"], a["missing_effect"])
        self.assertEqual(a["missing_effect"], "nonuniformity")
        self.assertAlmostEqual(b["error_before"], a["error_before"], places=4)

    def test_cumulative_counter_in_rev_per_second(self):
        _, rows = self.simulated()
        export = self.path("telemetry.csv")
        total = 5000
        with open(export, "w") as f:
            f.write("t_s,counter,speed_rps\n0.0,%d,2.0\n" % total)
            for t, c, ref in rows:
                total += c
                f.write("%.6f,%d,%.9f\n" % (t, total, ref / 60.0))
        out = self.path("mapped.csv")
        r = run(["analyze", export, "--columns", "t=t_s,count=counter:cumulative,ref_rpm=speed_rps:rev/s",
                 "--pulses-per-rev", "18", "--ts", "0.1", "--write-log", out, "--quiet"])
        self.assertEqual(r.returncode, 0, r.stderr)
        counts, header = read_counts(out)
        self.assertEqual(counts, [c for _, c, _ in rows])
        self.assertEqual(header["columns"], "t=t_s,count=counter:cumulative,ref_rpm=speed_rps:rev/s")

    def test_bad_mapping_is_named(self):
        export = self.path("telemetry.csv")
        with open(export, "w") as f:
            f.write("time_s,pulses\n0.1,3\n0.2,4\n")
        for mapping, words in [("t=time_s,count=pulse", ["no column 'pulse' (mapped to count)", "'time_s', 'pulses'"]),
                               ("t=time_s:h,count=pulses", ["unit 'h' of t is not one of"]),
                               ("t=time_s,rpm=pulses", ["unknown target 'rpm'"])]:
            r = run(["analyze", export, "--columns", mapping, "--pulses-per-rev", "18", "--ts", "0.1"])
            self.assertEqual(r.returncode, 2, r.stderr)
            for w in words:
                self.assertIn(w, r.stderr)


if __name__ == "__main__":
    main(__name__, [IndependentVcd, IndependentSigrok, RealSigrokTool, RealLogicAnalyzer, TelemetryExport])
