#!/usr/bin/env python3
"""Instructions per ISR call and per sampling step under callgrind, for several window lengths.

Usage: run_callgrind.py --valgrind VALGRIND --driver callgrind_driver --work DIR
                        [--windows 1 18 128] [--calls 1000] [--assert-flat]

Runs the driver once per window length under `valgrind --tool=callgrind --collect-atstart=no`,
reads the instruction total of each dumped phase, divides by the number of calls and subtracts
the baseline phase (loop + call of an empty function). Prints one table. With --assert-flat it
fails unless the step and the window push cost the same number of instructions for every window
length, to within max(5 %, 16 instructions): O(1), not O(window). (Work per window entry would
add at least 127 instructions between W = 1 and W = 128; the few instructions of spread come
from data-dependent branches of the division and band code.) Instruction counts are
deterministic, so this is a test, not a timing.
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys

PHASES = ["isr_on_edge", "isr_on_edge_captured", "isr_on_tick", "step", "window_push", "cal_step", "task_cal",
          "task_t", "task_mt"]


def read_dumps(pattern):
    totals = {}
    for path in sorted(glob.glob(pattern)):
        desc, total = None, None
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith("desc: Trigger: Client Request:"):
                    desc = line.split(":", 3)[3].strip()
                elif line.startswith(("summary:", "totals:")):
                    total = int(line.split()[1])
        if desc and total is not None:
            totals[desc] = total
    return totals


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--valgrind", default="")
    ap.add_argument("--driver", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--windows", nargs="+", type=int, default=[1, 18, 128])
    ap.add_argument("--calls", type=int, default=1000)
    ap.add_argument("--pulses", nargs="+", type=int, default=[18],
                    help="P values for the calibrated estimator's step (cal_step must be flat in P too)")
    ap.add_argument("--assert-flat", action="store_true")
    a = ap.parse_args()

    vg = a.valgrind or shutil.which("valgrind")
    if not vg or not os.path.exists(vg):
        print("SKIP: valgrind is not installed; instruction counts not measured")
        return 77
    os.makedirs(a.work, exist_ok=True)
    table = {}
    runs = [(w, p) for w in a.windows for p in a.pulses]
    for w, pulses in runs:
        for old in glob.glob(os.path.join(a.work, f"callgrind.w{w}.p{pulses}.*")):
            os.remove(old)
        out = os.path.join(a.work, f"callgrind.w{w}.p{pulses}.out")
        cmd = [vg, "--tool=callgrind", "--collect-atstart=no", f"--callgrind-out-file={out}", a.driver, str(w),
               str(a.calls), str(pulses)]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            print(p.stdout + p.stderr)
            print(f"callgrind run for window {w} failed")
            return 1
        totals = read_dumps(out + "*")
        if "baseline" not in totals or any(ph not in totals for ph in PHASES):
            print(f"missing phases in the dumps of window {w}: {sorted(totals)}")
            return 1
        base = totals["baseline"] / a.calls
        table[(w, pulses)] = {ph: totals[ph] / a.calls - base for ph in PHASES}
        table[(w, pulses)]["baseline"] = base

    print(f"instructions per call (callgrind Ir, {a.calls} calls per phase, baseline loop+call subtracted)")
    print(f"{'window':>8} {'P':>5} {'ISR_onEdge':>11} {'ISR_onEdgeCaptured':>19} {'ISR_onTick':>11} {'step':>9} "
          f"{'window push':>12} {'calibrated step (8 edges)':>26} {'step, calibrated':>17} {'step, T':>9} "
          f"{'step, M/T':>10} {'(baseline)':>11}")
    for w, pulses in runs:
        r = table[(w, pulses)]
        print(f"{w:>8} {pulses:>5} {r['isr_on_edge']:>11.1f} {r['isr_on_edge_captured']:>19.1f} {r['isr_on_tick']:>11.1f} "
              f"{r['step']:>9.1f} {r['window_push']:>12.1f} {r['cal_step']:>26.1f} {r['task_cal']:>17.1f} "
              f"{r['task_t']:>9.1f} {r['task_mt']:>10.1f} {r['baseline']:>11.1f}")

    if a.assert_flat:
        bad = []
        for ph in ("step", "window_push", "cal_step", "task_cal", "task_t", "task_mt"):
            vals = [table[k][ph] for k in runs]
            lo, hi = min(vals), max(vals)
            if hi - lo > max(0.05 * lo, 16.0):
                bad.append(f"{ph}: {lo:.1f} .. {hi:.1f} instructions across windows {a.windows} and P {a.pulses}")
        if bad:
            for b in bad:
                print(f"NOT O(1): {b}")
            return 1
        print("OK: step (with each estimator), window push and the calibrated step cost the same instructions for "
              "every window length and P (O(1))")
    return 0


if __name__ == "__main__":
    sys.exit(main())
