#!/usr/bin/env python3
"""Runs the tacho firmware demo under QEMU and checks what it printed against the model.

  check_telemetry.py --qemu QEMU --elf IMAGE --expect nonuniform|ideal --log FILE
                     --rpm-milli R --pulses P --offsets-mdeg a,b,... --start-mdeg S --seconds T
                     --clock-hz F [--timeout SECONDS]

QEMU runs the image on the emulated MPS2-AN386 (-icount: virtual time follows the instructions
executed, idle time is skipped, so the run is deterministic and takes well under a second of CPU)
with UART 0 written to FILE, under a hard timeout. The verdict comes only from parsing FILE:
  * every sample printed, in order (n = 1..samples, each spanning one period), no edge late;
  * each count equals the number of the wheel's edges between its two ticks, recomputed here from
    the wheel's description (firmware/tacho_demo/wheel_edges.py, exact arithmetic) and the tick
    and edge origins the firmware printed; an edge within 1 us of a tick may fall either side;
  * each count is within eq 20's N-1..N+2 (N = floor of the exact count per sample), each speed
    within the paper's bound |w - w_M| <= w_M,1CNT + w_e, each full-window average within that
    bound over the window (the average spans at least one revolution: eq 32);
  * nonuniform (monitor configured with the wheel's theta_e): no sample flagged, no fault;
    ideal (theta_e 0): the misplaced pulses are flagged (at least one sample), each flagged
    count is outside the firmware's band and outside what an ideal tacho can count (N..N+1),
    and every checked count outside the firmware's band is flagged.
Exit 0 on pass, 1 on a failed check, 77 (ctest SKIP, with a message) when QEMU is not installed.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
from fractions import Fraction

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src", "firmware", "tacho_demo"))
from wheel_edges import edge_times, parse_offsets  # noqa: E402

BAND_LOW, BAND_HIGH, BAND_CHECKED, FAULT, OVERRUN, AVG_VALID = 1 << 3, 1 << 4, 1 << 2, 1 << 5, 1 << 6, 1 << 15
FIELD = re.compile(r"(\w+)=(-?\w+)")


def fields(line):
    """key=value pairs of a telemetry line; integer values as int (decimal or 0x hex), others as text."""
    out = {}
    for k, v in FIELD.findall(line):
        try:
            out[k] = int(v, 0)
        except ValueError:
            out[k] = v
    return out


def run(a):
    qemu = shutil.which(a.qemu) or (a.qemu if os.path.exists(a.qemu) else None)
    if not qemu:
        print(f"SKIP: {a.qemu} not installed (scripts/setup.sh --tests installs qemu-system-arm): firmware NOT tested")
        sys.exit(77)
    if os.path.exists(a.log):
        os.remove(a.log)
    cmd = [qemu, "-M", "mps2-an386", "-nodefaults", "-nic", "none", "-display", "none", "-monitor", "none",
           "-icount", "shift=4,sleep=off", "-serial", f"file:{a.log}", "-semihosting-config", "enable=on,target=native",
           "-kernel", a.elf]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
    except subprocess.TimeoutExpired:
        print(f"FAIL: the firmware did not finish within the hard timeout of {a.timeout} s: {' '.join(cmd)}")
        sys.exit(1)
    if p.returncode != 0:
        print(f"FAIL: the firmware ended with status {p.returncode} (0 expected): {p.stderr.strip()}")
        sys.exit(1)
    with open(a.log, encoding="ascii", errors="replace") as f:
        return f.read().splitlines()


def main():
    try:
        return check()
    except (KeyError, TypeError) as e:
        print(f"FAIL: malformed telemetry: a line lacks the field {e} or holds a non-number there")
        return 1


def check():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--expect", choices=("nonuniform", "ideal"), required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--timeout", type=int, default=120)
    for name in ("rpm-milli", "pulses", "start-mdeg", "seconds", "clock-hz"):
        ap.add_argument("--" + name, type=int, required=True)
    ap.add_argument("--offsets-mdeg", required=True)
    a = ap.parse_args()

    lines = run(a)
    problems = []
    head = next((fields(l) for l in lines if l.startswith("RWTACHO demo")), None)
    start = next((fields(l) for l in lines if l.startswith("START ")), None)
    end = next((fields(l) for l in lines if l.startswith("END ")), None)
    samples = [fields(l) for l in lines if l.startswith("S ")]
    if head is None or start is None or end is None:
        print(f"FAIL: the telemetry lacks its header, START or END line ({len(lines)} lines in {a.log})")
        return 1

    pulses, ts_us, window = head["P"], head["Ts_us"], head["window"]
    if head["ideal"] != (1 if a.expect == "ideal" else 0):
        problems.append(f"the image reports ideal={head['ideal']}, the test expects {a.expect}")
    if pulses != a.pulses:
        problems.append(f"the firmware runs P = {pulses}, the wheel has {a.pulses} pulses")
    if len(samples) != head["samples"] or end["samples"] != head["samples"]:
        problems.append(f"{len(samples)} sample lines, {head['samples']} announced")
    if [s["n"] for s in samples] != list(range(1, len(samples) + 1)):
        problems.append("sample numbers are not 1, 2, 3, ...: a sample was lost or repeated")
    if end["late_edges"] != 0:
        problems.append(f"{end['late_edges']} edges were armed after their time (the replay fell behind)")

    # the model, independently: edge and tick times in the replay's cycles
    offsets = parse_offsets(a.offsets_mdeg, a.pulses)
    edges = edge_times(a.rpm_milli, a.pulses, offsets, a.start_mdeg, a.seconds, a.clock_hz)
    ts_cycles = ts_us * a.clock_hz // 1_000_000
    shift = (start["tick_start"] - start["edge_origin"]) % 2**32
    shift = shift - 2**32 if shift >= 2**31 else shift
    margin = a.clock_hz // 1_000_000  # 1 us
    rpm = Fraction(a.rpm_milli, 1000)
    exact = rpm * pulses * Fraction(ts_us, 1_000_000) / 60  # counts per sample
    n0 = math.floor(exact)
    theta_e = Fraction(max(abs(o) for o in offsets), 1000)
    w1 = Fraction(60, 1) / (pulses * Fraction(ts_us, 1_000_000))
    we = Fraction(60, 360) * 2 * theta_e / Fraction(ts_us, 1_000_000)
    bound = w1 + we
    fired = sum(1 for e in edges if e <= shift + len(samples) * ts_cycles)
    if abs(end["edges"] - fired) > 1:
        problems.append(f"the replay fired {end['edges']} edges, the wheel crosses {fired} by the last tick")

    def edges_upto(t):
        lo, hi = 0, len(edges)
        while lo < hi:
            mid = (lo + hi) // 2
            if edges[mid] <= t:
                lo = mid + 1
            else:
                hi = mid
        return lo

    mismatches = flagged = checked = outside_ideal = avg_checked = 0
    worst_speed = worst_avg = Fraction(0)
    for s in samples[1:]:  # sample 1 primes the task (kResync, no count)
        n = s["n"]
        if s["periods"] != 1 or s["status"] & OVERRUN:
            problems.append(f"sample {n} spans {s['periods']} periods (status {s['status']:#x}): the task overran")
        t0, t1 = shift + (n - 1) * ts_cycles, shift + n * ts_cycles
        want = edges_upto(t1) - edges_upto(t0)
        near = (edges_upto(t1 + margin) - edges_upto(t1 - margin)) + (edges_upto(t0 + margin) - edges_upto(t0 - margin))
        if abs(s["count"] - want) > near:
            mismatches += 1
            if mismatches <= 5:
                problems.append(f"sample {n}: count {s['count']}, the wheel crossed {want} edges between its ticks")
        c = s["count"]
        if not n0 - 1 <= c <= n0 + 2:
            problems.append(f"sample {n}: count {c} outside eq 20's {n0 - 1}..{n0 + 2}")
        outside_ideal += 0 if n0 <= c <= n0 + 1 else 1
        err = abs(Fraction(s["speed_q16"], 65536) - rpm)
        worst_speed = max(worst_speed, err)
        if err > bound:
            problems.append(f"sample {n}: speed {s['speed_q16'] / 65536:.3f} rpm is {float(err):.3f} rpm off "
                            f"{float(rpm)} rpm (bound w_1CNT + w_e = {float(bound):.3f})")
        if s["status"] & AVG_VALID:
            avg_checked += 1
            aerr = abs(Fraction(s["avg_q16"], 65536) - rpm)
            worst_avg = max(worst_avg, aerr)
            if aerr > bound / window + Fraction(1, 1000):
                problems.append(f"sample {n}: average {s['avg_q16'] / 65536:.3f} rpm is {float(aerr):.3f} rpm off "
                                f"(bound (w_1CNT + w_e)/Navg = {float(bound / window):.3f})")
        is_flagged = bool(s["status"] & (BAND_LOW | BAND_HIGH))
        if s["status"] & BAND_CHECKED:
            checked += 1
            if is_flagged != (not s["lo"] <= c <= s["hi"]):
                problems.append(f"sample {n}: count {c}, band {s['lo']}..{s['hi']}, flagged {is_flagged}: inconsistent")
        if is_flagged:
            flagged += 1
            if a.expect == "ideal" and n0 <= c <= n0 + 1:
                problems.append(f"sample {n}: count {c} flagged, but an ideal tacho can count it ({n0}..{n0 + 1})")
        if a.expect == "nonuniform" and (is_flagged or s["status"] & FAULT):
            problems.append(f"sample {n}: flagged (status {s['status']:#x}) although the monitor knows theta_e")
    if mismatches > 5:
        problems.append(f"... {mismatches} samples in all whose count differs from the wheel's")
    if checked < len(samples) - 2 * window:
        problems.append(f"only {checked} of {len(samples)} samples were checked against the band")
    if a.expect == "ideal" and flagged == 0:
        problems.append(f"no sample flagged: the misplaced pattern ({outside_ideal} counts outside the ideal "
                        f"{n0}..{n0 + 1}) went unnoticed by a monitor configured for an ideal tacho")

    print(f"check_telemetry: {a.expect}: {len(samples)} samples, {end['edges']} edges, exact count "
          f"{float(exact):.4f}/sample (N = {n0}); counts match the wheel's edges ({mismatches} mismatches); "
          f"{outside_ideal} counts outside the ideal {n0}..{n0 + 1}; {checked} checked, {flagged} flagged; "
          f"worst speed error {float(worst_speed):.3f} rpm (bound {float(bound):.3f}), worst average error "
          f"{float(worst_avg):.3f} rpm over {avg_checked} samples (bound {float(bound / window):.3f})")
    for p in problems:
        print(f"FAIL: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
