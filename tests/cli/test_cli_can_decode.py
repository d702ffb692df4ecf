#!/usr/bin/env python3
"""Black-box tests of `rwtacho record --decode --wheel` (a count log from the wheel's own CAN
frames, on the wheel's clock) that need no CAN bus: its flags checked with an error naming them,
a hand-made candump -L log of WHEEL_COUNTER and WHEEL_EDGES frames (written here from the
protocol doc, not by the project's encoder) decoded to the counts of its edges, and a bad log
refused by line without touching an existing output.

usage: test_cli_can_decode.py RWTACHO_BINARY [TestClass.test_name ...]
       test_cli_can_decode.py --list           (one test id per line, for CMake)
"""
import os
import shutil
import subprocess
import tempfile
import unittest

RWTACHO = None


def run(args):
    return subprocess.run([RWTACHO] + args, capture_output=True, text=True, timeout=120)


def le(value, nbytes):
    return "".join("%02X" % ((value >> (8 * i)) & 0xFF) for i in range(nbytes))


def counter_frame(seq, count, last_us):
    """WHEEL_COUNTER, id 0x101: seq u8, edge_count u32, last_edge_time u24 (docs/can-protocol.md)."""
    return "101#" + le(seq & 0xFF, 1) + le(count & 0xFFFFFFFF, 4) + le(last_us & 0xFFFFFF, 3)


def edges_frame(seq, first, t_us, next_us=None):
    """WHEEL_EDGES, id 0x121: seq u8, first_edge u16, edge_time u24, next_delta u16 (1 + delta)."""
    delta = 0 if next_us is None else next_us - t_us + 1
    return "121#" + le(seq & 0xFF, 1) + le(first & 0xFFFF, 2) + le(t_us & 0xFFFFFF, 3) + le(delta, 2)


def board_log(edges, period_us=1000, with_edge_events=False):
    lines, seq, i, last = [], 0, 0, 0
    t = edges[0] + period_us // 2
    eseq = 0
    while t <= edges[-1] + period_us:
        new = []
        while i < len(edges) and edges[i] <= t:
            last = edges[i]
            i += 1
            new.append((i, last))
        stamp = "(%d.%06d) vcan0 " % (1700000000 + t // 1000000, t % 1000000)
        lines.append(stamp + counter_frame(seq, i, last))
        seq += 1
        if with_edge_events:
            for k in range(0, len(new), 2):
                n, e = new[k]
                nxt = new[k + 1][1] if k + 1 < len(new) else None
                lines.append(stamp + edges_frame(eseq, n, e, nxt))
                eseq += 1
        t += period_us
    return "\n".join(lines) + "\n"


def count_in(edges, t0, ts_us, n):
    return [sum(1 for e in edges if t0 + (k - 1) * ts_us < e <= t0 + k * ts_us) for k in range(1, n + 1)]


def read_counts(path):
    rows = [l for l in open(path).read().splitlines() if l and not l.startswith("#") and not l.startswith("t,")]
    return [int(r.split(",")[1]) for r in rows]


class WheelDecode(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="rwtacho-can-decode-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_flags_are_checked_by_name(self):
        log = self.write("bus.log", board_log([1000 + 4000 * i for i in range(1, 50)]))
        out = os.path.join(self.dir, "o.csv")
        for args, word in [(["--decode", log, "--wheel", "--out", out], "--ts"),
                           (["--decode", log, "--ts", "0.01", "--out", out], "--wheel"),
                           (["--decode", log, "--wheel", "--ts", "0.01", "--pulses-per-rev", "0", "--out", out],
                            "--pulses-per-rev"),
                           (["--wheel", "--ts", "0.01", "--out", out], "--decode")]:
            r = run(["record"] + args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(word, r.stderr, args)
        self.assertFalse(os.path.exists(out))

    def test_counter_frames_give_the_counts_of_their_edges(self):
        # a slightly misplaced pattern of 6 pulses, edges 3.7 ms apart, frames every 1 ms
        pattern = [0, 180, -240, 90, 0, -120]
        edges = [1000 + 3700 * i + pattern[i % 6] for i in range(1, 2001)]
        log = self.write("bus.log", board_log(edges))
        out = os.path.join(self.dir, "wheel.csv")
        r = run(["record", "--decode", log, "--wheel", "--ts", "0.01", "--pulses-per-rev", "6", "--out", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        got = read_counts(out)
        self.assertGreater(len(got), 700)
        self.assertEqual(got, count_in(edges, edges[0], 10000, len(got)))
        self.assertIn("# source: candump-wheel-counter", open(out).read())

    def test_edge_events_time_edges_the_counter_frames_cannot(self):
        edges = [1000 + 300 * i + (40 if i % 5 == 0 else 0) for i in range(1, 3001)]  # 3 edges a frame
        log = self.write("bus.log", board_log(edges, with_edge_events=True))
        out = os.path.join(self.dir, "wheel.csv")
        r = run(["record", "--decode", log, "--wheel", "--ts", "0.0105", "--pulses-per-rev", "5", "--out", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        got = read_counts(out)
        self.assertEqual(got, count_in(edges, edges[0], 10500, len(got)))
        text = open(out).read()
        self.assertIn("# source: candump-wheel-edges", text)
        self.assertIn("# wheel_samples_interpolated: 0", text)

    def test_a_restart_is_refused_by_line_and_an_existing_output_kept(self):
        edges = [1000 + 4000 * i for i in range(1, 100)]
        text = board_log(edges)
        log = self.write("bus.log", text + board_log(edges[:10]))
        out = self.write("wheel.csv", "keep me\n")
        r = run(["record", "--decode", log, "--wheel", "--ts", "0.01", "--pulses-per-rev", "18", "--out", out])
        self.assertEqual(r.returncode, 1)
        self.assertIn("bus.log:%d:" % (len(text.splitlines()) + 1), r.stderr)  # its first frame
        self.assertIn("restarted", r.stderr)
        self.assertEqual(open(out).read(), "keep me\n")


if __name__ == "__main__":
    import cli_main

    cli_main.main(__name__, [WheelDecode])
