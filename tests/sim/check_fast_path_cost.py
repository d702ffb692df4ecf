#!/usr/bin/env python3
"""Proves the fast path's cost does not depend on the speed, without timing anything.

Counts the instructions executed inside rwtacho::sim::simulate (callgrind, --toggle-collect) for
the same log at 60 rpm and at 6000 rpm (100x the edges). The fast path must cost the same to
within 5 % (callgrind counts are deterministic; what differs is the depth of the O(log P) binary
search, 4 or 5 steps for P = 18 depending on where each boundary falls); as a control, the edge path at 6000 rpm must cost far more than at 60 rpm, which
shows the measurement can see a per-edge cost at all.

usage: check_fast_path_cost.py VALGRIND SIM_COST_PROBE
"""
import os
import re
import subprocess
import sys
import tempfile

SAMPLES = "20000"


def instructions(valgrind, probe, rpm, mode):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "cg.out")
        cmd = [valgrind, "--tool=callgrind", "--callgrind-out-file=" + out,
               "--toggle-collect=rwtacho::sim::simulate*", probe, str(rpm), SAMPLES] + ([mode] if mode else [])
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("probe failed: %s\n%s" % (" ".join(cmd), p.stderr))
        m = re.search(r"Collected\s*:\s*(\d+)", p.stderr)
        if not m:
            sys.exit("no instruction count in callgrind output:\n" + p.stderr)
        return int(m.group(1)), p.stdout.strip()


def main():
    valgrind, probe = sys.argv[1], sys.argv[2]
    slow, info_slow = instructions(valgrind, probe, 60, None)
    fast, info_fast = instructions(valgrind, probe, 6000, None)
    print("fast path: 60 rpm %d instructions (%s), 6000 rpm %d (%s), %.1f per sample"
          % (slow, info_slow, fast, info_fast, fast / float(SAMPLES)))
    ok = "fast_path=1" in info_slow and "fast_path=1" in info_fast
    if not ok:
        sys.exit("FAIL: the fast path was not taken")
    ratio = fast / float(slow)
    if not 0.95 <= ratio <= 1.05:
        sys.exit("FAIL: fast path costs %.3fx more at 100x the speed" % ratio)
    e_slow, _ = instructions(valgrind, probe, 60, "edge")
    e_fast, _ = instructions(valgrind, probe, 6000, "edge")
    print("edge path (control): 60 rpm %d, 6000 rpm %d instructions (%.1fx)" % (e_slow, e_fast, e_fast / float(e_slow)))
    if e_fast < 10 * e_slow:
        sys.exit("FAIL: control: the edge path should cost ~per edge")
    print("PASS: fast path cost ratio %.4f" % ratio)


if __name__ == "__main__":
    main()
