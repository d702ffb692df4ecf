"""An independent writer of logic-analyzer captures for the capture tests: an exact pulse
timeline of a tacho line computed here (not by rwtacho), written as a VCD file and as a sigrok
session (.sr, srzip version 2, written with Python's zipfile), and the counts a correct reader
must find. Times are integers of the capture's tick, so the expected counts are exact."""
import math
import zipfile


def pulse_timeline(p, rpm, seconds, offsets_deg=None, phase_deg=3.0, duty=0.3, tick_s=1e-9, seed=None):
    """Rising and falling edge ticks of a wheel at constant `rpm` whose pulse k sits at
    (k + offsets_deg[k % p] / spacing) pulse spacings. Returns (rising, falling, end_tick)."""
    spacing = 360.0 / p
    deg_per_s = rpm * 6.0
    offsets = offsets_deg or [0.0] * p
    rising, falling = [], []
    end_tick = int(round(seconds / tick_s))
    j = 0
    while True:
        angle = j * spacing + offsets[j % p]
        t = (angle - phase_deg) / deg_per_s
        j += 1
        if t <= 0:
            continue
        r = int(math.floor(t / tick_s))
        f = int(math.floor((t + duty * spacing / deg_per_s) / tick_s))
        if f >= end_tick:
            break
        rising.append(r)
        falling.append(f)
    return rising, falling, end_tick


def expected_counts(edges, ts_ticks, end_tick, phase_ticks=0):
    """Edges in (b_(n-1), b_n], b_n = phase + n Ts, for every boundary inside the capture."""
    n_samples = (end_tick - phase_ticks) // ts_ticks
    counts = [0] * n_samples
    for e in edges:
        if e <= phase_ticks:
            continue
        n = -(-(e - phase_ticks) // ts_ticks)  # ceil
        if n <= n_samples:
            counts[n - 1] += 1
    return counts


def write_vcd(path, timescale, end_tick, signals, bus=True):
    """signals: list of (name, rising, falling, initial level). One scalar wire each, plus (bus)
    an 8-bit bus whose bit 2 copies the first signal (to test vector bit selection)."""
    ids = ["!", '"', "#", "$", "%"]
    events = {}
    for i, (_, rising, falling, _) in enumerate(signals):
        for t in rising:
            events.setdefault(t, []).append((i, 1))
        for t in falling:
            events.setdefault(t, []).append((i, 0))
    with open(path, "w") as f:
        f.write("$date today $end\n$version capture_gen.py $end\n$timescale %s $end\n" % timescale)
        f.write("$scope module bench $end\n")
        for i, (name, _, _, _) in enumerate(signals):
            f.write("$var wire 1 %s %s $end\n" % (ids[i], name))
        if bus:
            f.write("$var wire 8 & bus [7:0] $end\n")
        f.write("$upscope $end\n$enddefinitions $end\n")
        f.write("#0\n$dumpvars\n")
        levels = [s[3] for s in signals]
        for i, lv in enumerate(levels):
            f.write("%d%s\n" % (lv, ids[i]))
        if bus:
            f.write("b%s &\n" % format(levels[0] << 2, "b"))
        f.write("$end\n")
        for t in sorted(events):
            if t == 0:
                continue
            f.write("#%d\n" % t)
            for i, lv in events[t]:
                f.write("%d%s\n" % (lv, ids[i]))
                levels[i] = lv
                if i == 0 and bus:
                    f.write("b%s &\n" % format(lv << 2 | 0b10000001, "b"))
        f.write("#%d\n" % end_tick)


def levels_at_samples(rising, falling, initial, n_samples):
    """The level (0 or 1, one byte each) at each sample of a channel whose level becomes 1 at
    each rising tick and 0 at each falling tick."""
    out = bytearray(n_samples)
    changes = sorted([(t, 1) for t in rising] + [(t, 0) for t in falling])
    lv, since = initial, 0
    for t, new in changes + [(n_samples, None)]:
        t = min(t, n_samples)
        if lv == 1:
            out[since:t] = b"\x01" * (t - since)
        lv, since = new, t
    return out


def write_sr(path, samplerate_text, n_samples, channels, chunk_samples=1 << 20, version="2", probe_numbers=None):
    """channels: list of (name, rising, falling, initial) in sample ticks; the k-th channel is
    bit k. probe_numbers: the probeN numbers to write (default 1..len)."""
    probes = probe_numbers or list(range(1, len(channels) + 1))
    packed = 0
    for bit, (_, rising, falling, initial) in enumerate(channels):
        # each byte is 0 or 1: shifting the whole array as one integer moves that bit to `bit`
        packed |= int.from_bytes(levels_at_samples(rising, falling, initial, n_samples), "little") << bit
    packed = bytearray(packed.to_bytes(n_samples, "little"))
    meta = "[global]\nsigrok version=capture_gen.py\n\n[device 1]\ncapturefile=logic-1\n"
    meta += "total probes=8\nsamplerate=%s\ntotal analog=0\n" % samplerate_text
    for n, (name, _, _, _) in zip(probes, channels):
        meta += "probe%d=%s\n" % (n, name)
    meta += "unitsize=1\n"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("version", version)
        z.writestr("metadata", meta)
        for k, start in enumerate(range(0, n_samples, chunk_samples)):
            z.writestr("logic-1-%d" % (k + 1), bytes(packed[start:start + chunk_samples]))
