#!/usr/bin/env python3
"""Count logs of a wheel whose tacho mark sometimes triggers twice (issue 15), for the report tests.

Written independently of the project's simulator (python3 standard library only). The wheel turns
at a constant speed from angle START_DEG at t = 0; pulse j sits at j * 360/P deg and passes at
time (j * 360/P - START_DEG) / (6 rpm) s. Each time mark MARK passes, it gives one extra count with
probability Q (a chattering magnet: the edge triggers twice, both edges inside the same sample).
Optionally: spurious pulses at random in time (--spurious RATE per second, a Poisson process);
a counter latch that freezes K times (--freeze K: two samples read 0, the third the three
samples' pulses); a Gaussian jitter of the sampling instants (--jitter S). Sample n counts the edges in ((n-1) Ts, n Ts]; the log
keeps the nominal times and, with --ref, the nominal speed as ref_rpm.

usage: mark_logs.py OUT.csv [--p 18] [--rpm 911] [--samples 20000] [--ts 0.1] [--ref]
                    [--mark 7] [--q 0.05] [--start-deg 0] [--seed 5] [--jitter S]
                    [--spurious RATE] [--freeze K]
"""
import argparse
import math
import random


def write_log(out, p=18, rpm=911.0, samples=20000, ts=0.1, ref=True, mark=7, q=0.05, start_deg=0.0, seed=5,
              jitter=0.0, spurious=0.0, freeze=0):
    rng = random.Random(seed)
    spacing = 360.0 / p
    deg_per_s = 6.0 * rpm
    # cumulative edges at each sampling instant: the pulses passed so far (pulse j has passed when
    # its angle is <= the wheel angle), plus the second triggers of the mark among them
    lines = ["# pulses_per_rev: %d" % p, "# ts: %g" % ts, "t,count,ref_rpm" if ref else "t,count"]
    prev_j = None
    prev_total = 0
    doubles = 0
    extra_times = []
    if spurious > 0.0:
        t = 0.0
        while True:
            t += rng.expovariate(spurious)
            if t > samples * ts:
                break
            extra_times.append(t)
    frozen = set()
    for _ in range(freeze):
        s0 = rng.randrange(10, samples - 10)
        frozen.update((s0, s0 + 1))
    counts = []
    for n in range(samples + 1):
        t = n * ts + (rng.gauss(0.0, jitter) if jitter > 0.0 else 0.0)
        angle = start_deg + deg_per_s * t
        j = math.floor(angle / spacing + 1e-12)  # last pulse index passed
        if prev_j is not None:
            for k in range(prev_j + 1, j + 1):
                if k % p == mark and rng.random() < q:
                    doubles += 1
        total = j + doubles + sum(1 for x in extra_times if x <= t)
        if prev_j is not None:
            counts.append(total - prev_total)
        prev_j = j
        prev_total = total
    # a frozen latch reads 0 and the next sample catches up
    for i in sorted(frozen):
        if i + 1 < len(counts):
            counts[i + 1] += counts[i]
            counts[i] = 0
    for i, c in enumerate(counts):
        n = i + 1
        if ref:
            lines.append("%.6f,%d,%.6f" % (n * ts, c, rpm))
        else:
            lines.append("%.6f,%d" % (n * ts, c))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    return doubles


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--p", type=int, default=18)
    ap.add_argument("--rpm", type=float, default=911.0)
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("--ts", type=float, default=0.1)
    ap.add_argument("--ref", action="store_true")
    ap.add_argument("--mark", type=int, default=7)
    ap.add_argument("--q", type=float, default=0.05)
    ap.add_argument("--start-deg", type=float, default=0.0)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--jitter", type=float, default=0.0)
    ap.add_argument("--spurious", type=float, default=0.0)
    ap.add_argument("--freeze", type=int, default=0)
    a = ap.parse_args()
    write_log(a.out, p=a.p, rpm=a.rpm, samples=a.samples, ts=a.ts, ref=a.ref, mark=a.mark, q=a.q,
              start_deg=a.start_deg, seed=a.seed, jitter=a.jitter, spurious=a.spurious, freeze=a.freeze)


if __name__ == "__main__":
    main()
