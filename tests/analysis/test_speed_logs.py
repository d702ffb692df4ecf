#!/usr/bin/env python3
"""The independent log writer's own effects (tests/analysis/speed_logs.py, issue 13): debounce,
acceleration and speed ripple checked against their physics, and the grid's --no-ref logs against
the logs with ref_rpm. Small logs, python3 standard library only, a few seconds of CPU.

usage: test_speed_logs.py WORKDIR
"""
import cmath
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import speed_logs  # noqa: E402


def read(path):
    with open(path) as f:
        lines = f.read().splitlines()
    head = [x for x in lines if x.startswith("#")]
    cols = [x for x in lines if not x.startswith("#")]
    names = cols[0].split(",")
    rows = [[float(v) for v in x.split(",")] for x in cols[1:]]
    return head, names, rows


def write(work, name, **kw):
    path = os.path.join(work, name + ".csv")
    args = dict(samples=2000, ts=0.1, ref=True, seed=13)
    args.update(kw)
    speed_logs.write_log(path, **args)
    return read(path)


def counts(rows):
    return [int(r[1]) for r in rows]


def test_debounce(work, fails):
    ts = 0.1
    for p, rpm, dead in [(36, 6000.0, 0.0006), (18, 6000.0, 0.0006), (36, 1500.0, 0.0006), (18, 3000.0, 0.004)]:
        _, _, rows = write(work, "deb_%d_%d" % (p, rpm), p=p, rpm=rpm, debounce=dead, samples=500)
        _, _, plain = write(work, "plain_%d_%d" % (p, rpm), p=p, rpm=rpm, samples=500)
        c, c0 = counts(rows), counts(plain)
        bound = ts / dead + 1
        if max(c) > bound:
            fails.append("debounce %g s at P %d, %g rpm: a count %d above Ts/deadtime + 1 = %g" % (dead, p, rpm, max(c), bound))
        spacing = 60.0 / (rpm * p)  # s between pulses
        # evenly spaced pulses: the dead time accepts every m-th, m = ceil(dead / spacing)
        m = max(1, math.ceil(dead / spacing - 1e-9))
        want = sum(c0) / m
        if abs(sum(c) - want) > 2:
            fails.append("debounce %g s at P %d, %g rpm: %d pulses over the log, want %g (every %d-th)" %
                         (dead, p, rpm, sum(c), want, m))
        if m == 1 and c != c0:
            fails.append("debounce %g s shorter than the spacing at P %d, %g rpm changed counts" % (dead, p, rpm))


def test_acceleration(work, fails):
    ts = 0.1
    for p, rpm, h in [(18, 10.0, 0.2), (36, 300.0, -0.2), (18, 3000.0, 0.2)]:
        _, names, rows = write(work, "acc_%d_%d" % (p, rpm), p=p, rpm=rpm, accel=h, samples=3000)
        if names != ["t", "count", "ref_rpm"]:
            fails.append("acceleration log columns %r" % names)
            continue
        ref = [r[2] for r in rows]
        # the speed ramps by h of rpm over the log, linearly, centred on rpm
        n = len(rows)
        total = n * ts
        for i in (0, n // 2, n - 1):
            t = rows[i][0]
            want = rpm * (1.0 + h * (t / total - 0.5))
            if abs(ref[i] - want) > 1e-5 * rpm + 1e-6:
                fails.append("acceleration P %d %g rpm: ref_rpm %g at t %g, want %g" % (p, rpm, ref[i], t, want))
        # the cumulative count follows the integral of the speed (trapezoid of ref_rpm, exact for a ramp)
        v0 = rpm * (1.0 - h / 2.0)
        cum, integ, worst = 0, 0.0, 0.0
        prev_t, prev_v = 0.0, v0
        for r in rows:
            cum += int(r[1])
            integ += 0.5 * (prev_v + r[2]) * (r[0] - prev_t) / 60.0 * p  # pulses
            prev_t, prev_v = r[0], r[2]
            worst = max(worst, abs(cum - integ))
        if worst > 1.0 + 1e-6:
            fails.append("acceleration P %d %g rpm: cumulative count off the speed's integral by %g pulses" %
                         (p, rpm, worst))
        # and the ramp shows in the counts: the last tenth counts more (or fewer) than the first
        first, last = sum(counts(rows[: n // 10])), sum(counts(rows[-n // 10:]))
        ratio = last / first
        want = (1.0 + 0.45 * h) / (1.0 - 0.45 * h)
        if abs(ratio - want) > 0.01 + 2.0 / first:
            fails.append("acceleration P %d %g rpm: last/first tenth counts %g, want %g" % (p, rpm, ratio, want))


def line(x, freq, ts):
    """Amplitude of the sinusoid at freq (Hz) in the series x (mean removed)."""
    m = sum(x) / len(x)
    s = sum((v - m) * cmath.exp(-2j * math.pi * freq * i * ts) for i, v in enumerate(x))
    return 2.0 * abs(s) / len(x)


def test_ripple(work, fails):
    # a speed whose pulses do not repeat on the sample grid, so the boundaries sample every phase of
    # the pulse spacing (at 10 rpm a sample holds exactly 0.3 spacings: the quantized counts then
    # show only the few pulses the ripple moves over a boundary, not its amplitude)
    ts, p, rpm, n = 0.1, 18, 10.37, 6000  # 104 revolutions
    f_rev = rpm / 60.0
    for k, a in [(1, 0.05), (2, 0.05), (3, 0.04)]:
        _, names, rows = write(work, "rip_%d" % k, p=p, rpm=rpm, ripple=a, ripple_k=k, samples=n)
        _, _, plain = write(work, "rip_plain", p=p, rpm=rpm, samples=n)
        # the cumulative count against the mean speed: the angle's ripple (a/k) rad, in spacings
        def resid(rs):
            out, cum = [], 0
            for r in rs:
                cum += int(r[1])
                out.append(cum - r[0] * f_rev * p)
            return out
        want = a / k * p / (2.0 * math.pi)
        got = line(resid(rows), k * f_rev, ts)
        none = line(resid(plain), k * f_rev, ts)
        if abs(got - want) > 0.15 * want:
            fails.append("ripple k %d a %g: line at k/rev %g spacings, want %g" % (k, a, got, want))
        if none > 0.2 * want:
            fails.append("ripple k %d: the log without ripple has a line %g at k/rev" % (k, none))
        other = line(resid(rows), (k + 0.5) * f_rev, ts)
        if other > 0.2 * want:
            fails.append("ripple k %d: a line %g at (k + 1/2)/rev, not only at k/rev" % (k, other))
        if abs(rows[0][2] - rpm) > 1e-6 or abs(rows[-1][2] - rpm) > 1e-6:
            fails.append("ripple: ref_rpm is not the mean speed %g" % rpm)
        total = sum(counts(rows))
        if abs(total - n * ts * f_rev * p) > 1.0 + 2 * want:
            fails.append("ripple k %d: %d pulses over the log, the mean speed gives %g" % (k, total, n * ts * f_rev * p))


def test_grid_no_ref(work, fails):
    script = os.path.join(HERE, "speed_logs.py")
    d = os.path.join(work, "grid")
    subprocess.run([sys.executable, script, d, "--grid", "--samples", "30"], check=True)
    subprocess.run([sys.executable, script, d, "--grid", "--no-ref", "--samples", "30"], check=True)
    names = sorted(os.listdir(d))
    ref = [x for x in names if not x.endswith("_noref.csv")]
    noref = [x for x in names if x.endswith("_noref.csv")]
    if len(ref) != len(noref) or len(ref) != len(speed_logs.GRID_EFFECTS) * 10:
        fails.append("grid: %d logs with ref, %d without" % (len(ref), len(noref)))
    for eff in ("debounce", "acceleration", "speed_ripple"):
        if eff not in speed_logs.GRID_EFFECTS:
            fails.append("grid: %s not in GRID_EFFECTS" % eff)
    for x in ref:
        h1, n1, r1 = read(os.path.join(d, x))
        h2, n2, r2 = read(os.path.join(d, x[:-4] + "_noref.csv"))
        if n1 != ["t", "count", "ref_rpm"] or n2 != ["t", "count"] or h1 != h2 or \
                [r[:2] for r in r1] != [r[:2] for r in r2]:
            fails.append("grid: %s without ref is not the same log less its ref_rpm" % x)


def main():
    work = sys.argv[1]
    os.makedirs(work, exist_ok=True)
    fails = []
    for t in (test_debounce, test_acceleration, test_ripple, test_grid_no_ref):
        try:
            t(work, fails)
        except Exception as e:  # a missing option or effect is a failure, not a crash of the runner
            fails.append("%s: %s: %s" % (t.__name__, type(e).__name__, e))
    for f in fails:
        print("FAIL:", f)
    print("%d failures" % len(fails))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
