#!/usr/bin/env python3
"""Count logs at real wheel speeds for the analysis speed benchmark (issue 13).

Written independently of the project's simulator (python3 standard library only): the wheel turns
at a constant speed; pulse j sits at angle (j + d_(j mod P)) * 360/P deg (d: nonuniformity, in
pulse spacings); each pulse passes at time (angle - PHI0) / (6 rpm) s. Sample n counts the pulse
events in (tau_(n-1), tau_n], tau_n = n Ts (+ a Gaussian error per instant with sampling jitter).
Missed pulses drop each pulse with probability p (geometric gaps over the pulse stream), spurious
pulses add a Poisson process of events in time. The log keeps the nominal times and, with --ref,
the true speed as ref_rpm.

Clock drift: the true instants are n Ts (1 + ppm 1e-6). Edge jitter: each pulse's time gets its
own Gaussian error (only pulses within 8 sigma of an instant can change a count, so only those are
drawn). Counter width: the logged count is taken modulo 2^bits. Freezing latch: the OBC latches
the cumulative count at each instant, but with probability --freeze per instant the latch keeps
its previous value (an own random stream, so the other effects' draws are unchanged); each
sample logs the difference of two latched values.

Three effects need no random draws, so the other effects' streams are unchanged by them:
Debounce: the pulse line has a dead time D s after each accepted pulse; a pulse less than D after
the last accepted one is not counted (walked over the wheel's pulse times from pulse 0, accepted;
not written together with edge jitter, missed or spurious pulses). Acceleration: a constant
angular acceleration over the log, the speed rpm (1 + h (t / T - 1/2)), T = samples Ts, so it ramps
by the fraction h over the log, centred on rpm; the angle is its integral, and ref_rpm is the true
instantaneous speed at each logged time (the analysis integrates ref_rpm by the trapezoid rule,
exact for a ramp). Speed ripple: the speed is a function of the wheel angle,
w(theta) = W (1 + a sin(k theta + psi)), k cycles per revolution, W = 2 pi rpm / 60 / sqrt(1 - a^2)
so that the mean speed (revolutions per time) is rpm; the time at angle theta is the integral of
1 / w, in closed form, and the angle at an instant is found from it by Newton's method; ref_rpm is
the mean speed rpm. The angle then swings by about (a/k) rad about its mean course.

usage: speed_logs.py OUT.csv --p P --rpm RPM [--samples N] [--ts TS] [--ref] [--seed S]
                     [--theta-e DEG] [--missed P] [--spurious RATE] [--jitter SIGMA]
                     [--edge-jitter SIGMA] [--ppm PPM] [--bits B] [--freeze P]
                     [--debounce D] [--accel H] [--ripple A [--ripple-k K] [--ripple-phase DEG]]
       speed_logs.py OUT.csv --case NAME [--samples N]   (the issue's cases, see CASES)
       speed_logs.py DIR --grid [--no-ref] [--samples N] (the benchmark's grid, see GRID; --no-ref:
                     the same logs without ref_rpm, named NAME_noref.csv)
"""
import argparse
import bisect
import math
import os
import random

PHI0 = 3.7  # deg, wheel angle at t = 0

# the cases of issue 13's table (20 000 samples each unless --samples says otherwise)
CASES = {
    "missed_P30_3000": dict(p=30, rpm=3000.0, ref=True, missed=0.002),
    "spurious_P18_800": dict(p=18, rpm=800.0, ref=True, spurious=0.5),
    "jitter_P18_1500": dict(p=18, rpm=1500.0, ref=True, jitter=0.002),
    "nonunif_missed_P18_2400": dict(p=18, rpm=2400.0, ref=True, theta_e=1.0, missed=0.001),
    "nonunif_P18_317_noref": dict(p=18, rpm=317.0, ref=False, theta_e=1.0),
    "nonunif_P24_1234": dict(p=24, rpm=1234.0, ref=True, theta_e=1.0),
}


# the benchmark's grid: every effect this script can write, at speeds 10..6000 rpm, P 18 and 36
GRID_EFFECTS = {
    "nonuniformity": dict(theta_e=1.0),
    "missed_pulses": dict(missed=0.002),
    "spurious_pulses": dict(spurious=0.5),
    "sampling_jitter": dict(jitter=0.001),
    "edge_jitter": dict(edge_jitter=0.0005),
    "clock_drift": dict(ppm=300.0),
    "counter_width": dict(bits=4),
    "freezing_latch": dict(freeze=0.01),
    # a 0.6 ms dead time (an input good up to about 1 700 pulses/s): it merges pulses at P 36 /
    # 3000 rpm and at 6000 rpm; a +20 % ramp of the speed over the log; a 2 % speed ripple once per
    # revolution (an angle swing of 0.02 rad = 1.15 deg, the size of the nonuniformity above)
    "debounce": dict(debounce=0.0006),
    "acceleration": dict(accel=0.2),
    "speed_ripple": dict(ripple=0.02, ripple_k=1),
}
GRID_SPEEDS = [10.0, 300.0, 1500.0, 3000.0, 6000.0]
GRID_P = [18, 36]


def offsets(p, theta_e_deg, rng):
    """Pulse offsets in spacings, mean zero, largest |d| * 360/P = theta_e."""
    if theta_e_deg <= 0.0:
        return [0.0] * p
    d = [rng.uniform(-1.0, 1.0) for _ in range(p)]
    mean = sum(d) / p
    d = [x - mean for x in d]
    peak = max(abs(x) for x in d)
    scale = theta_e_deg / (360.0 / p) / peak
    return [x * scale for x in d]


def pulses_before(angle_deg, p, d):
    """The cumulative pulse count at this angle: max j with pos(j) <= angle, plus 1."""
    spacing = 360.0 / p
    u = angle_deg / spacing
    j = math.floor(u) + 2
    while j + d[j % p] > u:
        j -= 1
    return j + 1


class Motion:
    """The wheel's angle (deg) at a time (s) and the time at an angle: constant speed, a constant
    acceleration, or a speed ripple locked to the angle (see the module's docstring)."""

    def __init__(self, rpm, total, accel=0.0, ripple=0.0, ripple_k=1, ripple_phase_deg=0.0):
        if accel != 0.0 and ripple != 0.0:
            raise ValueError("--accel and --ripple are not written together")
        if not 0.0 <= abs(ripple) < 1.0:
            raise ValueError("--ripple must be a fraction of the speed below 1")
        if ripple != 0.0 and ripple_k < 1:
            raise ValueError("--ripple-k must be a whole number of cycles per revolution, at least 1")
        self.rpm, self.total, self.h = rpm, total, accel
        self.deg_per_s = 6.0 * rpm
        self.a, self.k, self.psi = ripple, ripple_k, math.radians(ripple_phase_deg)
        if self.a != 0.0:
            self.s = math.sqrt(1.0 - self.a * self.a)
            self.big_w = 2.0 * math.pi * rpm / 60.0 / self.s  # rad/s
            self.g_start = self.g(self.k * math.radians(PHI0) + self.psi)
        if self.h != 0.0:
            self.v0 = 6.0 * rpm * (1.0 - 0.5 * self.h)  # deg/s at t = 0
            self.b = 6.0 * rpm * self.h / total  # deg/s^2

    def g(self, x):
        """The integral of 1 / (1 + a sin x') from 0 to x (x in rad)."""
        m = round(x / (2.0 * math.pi))
        y = x - 2.0 * math.pi * m  # in [-pi, pi]
        s = self.s
        return 2.0 * math.pi * m / s + 2.0 / s * (math.atan((math.tan(0.5 * y) + self.a) / s) - math.atan(self.a / s))

    def speed_rpm(self, t):
        if self.h != 0.0:
            return self.rpm * (1.0 + self.h * (t / self.total - 0.5))
        return self.rpm

    def time_of(self, angle_deg):
        if self.h != 0.0:
            u = angle_deg - PHI0
            return 2.0 * u / (self.v0 + math.sqrt(self.v0 * self.v0 + 2.0 * self.b * u))
        if self.a != 0.0:
            return (self.g(self.k * math.radians(angle_deg) + self.psi) - self.g_start) / (self.big_w * self.k)
        return (angle_deg - PHI0) / self.deg_per_s

    def angle(self, t):
        if self.h != 0.0:
            return PHI0 + self.v0 * t + 0.5 * self.b * t * t
        if self.a != 0.0:
            th = math.radians(PHI0) + 2.0 * math.pi * self.rpm / 60.0 * t  # the mean course, rad
            for _ in range(50):
                x = self.k * th + self.psi
                step = (self.time_of(math.degrees(th)) - t) * self.big_w * (1.0 + self.a * math.sin(x))
                th -= step
                if abs(step) < 1e-13 * max(1.0, abs(th)):
                    break
            return math.degrees(th)
        return PHI0 + self.deg_per_s * t


def debounced(acc, p, d, motion, dead):
    """The cumulative count of accepted pulses at each instant: the k-th pulse (index k - 1) is
    accepted when it comes at least `dead` s after the last accepted one; pulse 0 is accepted."""
    spacing = 360.0 / p
    out = [0] * len(acc)
    last = None
    taken = 0
    k = 0
    for n, a in enumerate(acc):
        while k < a:
            j = k
            t = motion.time_of((j + d[j % p]) * spacing)
            if last is None or t - last >= dead:
                last = t
                taken += 1
            k += 1
        out[n] = taken
    return out


def write_log(out, p, rpm, samples, ts, ref, seed, theta_e=0.0, missed=0.0, spurious=0.0, jitter=0.0,
              edge_jitter=0.0, ppm=0.0, bits=0, freeze=0.0, debounce=0.0, accel=0.0, ripple=0.0, ripple_k=1,
              ripple_phase=0.0):
    if debounce < 0.0:
        raise ValueError("--debounce must be a dead time in s, not negative")
    if debounce > 0.0 and (edge_jitter > 0.0 or missed > 0.0 or spurious > 0.0):
        raise ValueError("--debounce is not written together with --edge-jitter, --missed or --spurious")
    if abs(accel) >= 2.0:
        raise ValueError("--accel must ramp the speed by a fraction below 2 (the speed would reverse)")
    motion = Motion(rpm, samples * ts, accel=accel, ripple=ripple, ripple_k=ripple_k, ripple_phase_deg=ripple_phase)
    rng = random.Random(seed)
    d = offsets(p, theta_e, rng)
    deg_per_s = 6.0 * rpm
    spacing = 360.0 / p
    tau = [0.0] * (samples + 1)
    for n in range(samples + 1):
        tau[n] = n * ts * (1.0 + ppm * 1e-6) + (rng.gauss(0.0, jitter) if jitter > 0.0 else 0.0)
        if n > 0 and tau[n] <= tau[n - 1]:
            tau[n] = tau[n - 1] + 1e-9
    # cumulative true pulses at each instant
    acc = [pulses_before(motion.angle(t), p, d) for t in tau]
    if edge_jitter > 0.0:
        # a pulse counts before instant n when its own jittered time is <= tau_n; only pulses whose
        # nominal time is within 8 sigma of tau_n can land on the other side
        reach = 8.0 * edge_jitter * deg_per_s / spacing  # in pulses
        moved = {}
        for n in range(samples + 1):
            lo = acc[n] - int(reach) - 2
            hi = acc[n] + int(reach) + 2
            for k in range(max(lo, 1), hi + 1):
                if k not in moved:
                    j = k - 1  # the k-th pulse is pulse index j
                    t_nom = motion.time_of((j + d[j % p]) * spacing)
                    moved[k] = t_nom + rng.gauss(0.0, edge_jitter)
            # pulses up to lo are before tau_n whatever their jitter, those beyond hi after it
            acc[n] = max(lo, 0) + sum(1 for k in range(max(lo, 1), hi + 1) if moved[k] <= tau[n])
            if len(moved) > 4096:
                for k in [k for k in moved if k < lo - 64]:
                    del moved[k]
    if debounce > 0.0:
        acc = debounced(acc, p, d, motion, debounce)
    total = acc[-1]
    lost = []
    if missed > 0.0:
        k = acc[0]
        lg = math.log(1.0 - missed)
        while True:
            k += int(math.log(1.0 - rng.random()) / lg) + 1
            if k > total:
                break
            lost.append(k)  # the k-th pulse (cumulative count) is dropped
    extra = []
    if spurious > 0.0:
        t = tau[0]
        while True:
            t += rng.expovariate(spurious)
            if t > tau[-1]:
                break
            extra.append(t)
    lines = ["# pulses_per_rev: %d" % p, "# ts: %g" % ts, "t,count,ref_rpm" if ref else "t,count"]
    # the counter the OBC reads at each instant (true pulses, minus lost, plus extra), and what its latch holds
    counter = [acc[n] - bisect.bisect_right(lost, acc[n]) + bisect.bisect_right(extra, tau[n]) for n in range(samples + 1)]
    latched = list(counter)
    if freeze > 0.0:
        frng = random.Random(seed * 7919 + 1)
        for n in range(1, samples + 1):
            if frng.random() < freeze:
                latched[n] = latched[n - 1]
    for n in range(1, samples + 1):
        c = latched[n] - latched[n - 1]
        if bits > 0:
            c %= 1 << bits
        if ref:
            lines.append("%.6f,%d,%.6f" % (n * ts, c, motion.speed_rpm(n * ts)))
        else:
            lines.append("%.6f,%d" % (n * ts, c))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--case", choices=sorted(CASES))
    ap.add_argument("--p", type=int, default=18)
    ap.add_argument("--rpm", type=float, default=1000.0)
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("--ts", type=float, default=0.1)
    ap.add_argument("--ref", action="store_true")
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--theta-e", type=float, default=0.0)
    ap.add_argument("--missed", type=float, default=0.0)
    ap.add_argument("--spurious", type=float, default=0.0)
    ap.add_argument("--jitter", type=float, default=0.0)
    ap.add_argument("--edge-jitter", type=float, default=0.0)
    ap.add_argument("--ppm", type=float, default=0.0)
    ap.add_argument("--bits", type=int, default=0)
    ap.add_argument("--freeze", type=float, default=0.0)
    ap.add_argument("--debounce", type=float, default=0.0)
    ap.add_argument("--accel", type=float, default=0.0)
    ap.add_argument("--ripple", type=float, default=0.0)
    ap.add_argument("--ripple-k", type=int, default=1)
    ap.add_argument("--ripple-phase", type=float, default=0.0)
    ap.add_argument("--grid", action="store_true")
    ap.add_argument("--no-ref", action="store_true")
    a = ap.parse_args()
    if a.grid:
        os.makedirs(a.out, exist_ok=True)
        for name, eff in GRID_EFFECTS.items():
            for p in GRID_P:
                for rpm in GRID_SPEEDS:
                    path = os.path.join(a.out, "%s_P%d_%drpm%s.csv" % (name, p, rpm, "_noref" if a.no_ref else ""))
                    write_log(path, p=p, rpm=rpm, samples=a.samples, ts=a.ts, ref=not a.no_ref, seed=a.seed, **eff)
        return
    if a.no_ref:
        ap.error("--no-ref is for --grid (a single log is written without ref_rpm unless --ref)")
    kw = dict(p=a.p, rpm=a.rpm, ref=a.ref, theta_e=a.theta_e, missed=a.missed, spurious=a.spurious,
              jitter=a.jitter, edge_jitter=a.edge_jitter, ppm=a.ppm, bits=a.bits,
              freeze=a.freeze, debounce=a.debounce, accel=a.accel, ripple=a.ripple, ripple_k=a.ripple_k,
              ripple_phase=a.ripple_phase)
    if a.case:
        kw = dict(p=18, rpm=1000.0, ref=False)
        kw.update(CASES[a.case])
    try:
        write_log(a.out, samples=a.samples, ts=a.ts, seed=a.seed, **kw)
    except ValueError as e:
        ap.error(str(e))


if __name__ == "__main__":
    main()
