#!/usr/bin/env python3
"""A bench log with an effect the library does not have (docs/tutorial-analysis-loop.md).

The wheel is commanded to a constant speed, but the structure it is mounted on resonates: the
speed oscillates by AMP rpm at FREQ Hz, in time, not locked to the rotor angle. The OBC logs the
commanded speed as ref_rpm. Counts follow SUMMARY.md's convention: sample n counts the pulses
whose angle lies in (phi(t_{n-1}), phi(t_n)], pulses at k * 360/P (an ideal tacho).
Written independently of the simulator (python3 standard library only).

usage: bench_log.py OUT.csv [--samples N]
"""
import math
import sys

P, TS, RPM, AMP, FREQ, PHI0 = 18, 0.1, 1013.0, 6.0, 0.6667, 7.0


def angle_deg(t):
    # speed(t) = RPM + AMP sin(2 pi FREQ t) rpm; 1 rpm = 6 deg/s
    w = 2.0 * math.pi * FREQ
    return PHI0 + 6.0 * RPM * t + 6.0 * AMP * (1.0 - math.cos(w * t)) / w


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    samples = int(sys.argv[3]) if len(sys.argv) > 3 and sys.argv[2] == "--samples" else 3000
    spacing = 360.0 / P
    lines = ["# pulses_per_rev: %d" % P, "# ts: %g" % TS, "t,count,ref_rpm"]
    for n in range(1, samples + 1):
        c = math.floor(angle_deg(n * TS) / spacing) - math.floor(angle_deg((n - 1) * TS) / spacing)
        lines.append("%.6f,%d,%.6f" % (n * TS, c, RPM))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
