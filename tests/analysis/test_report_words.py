#!/usr/bin/env python3
"""The analysis report says what its own numbers show (issue 15, issue 13 section 2).

Black-box tests of `rwtacho analyze` on logs written by tests/analysis/mark_logs.py (python3
standard library, not the project's simulator). The analyses run once (--make DIR, a ctest
fixture); every test reads their outputs (RWTACHO_WORDS_DIR).

usage: test_report_words.py RWTACHO --make DIR
       test_report_words.py RWTACHO TEST          (reads $RWTACHO_WORDS_DIR)
       test_report_words.py --list
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mark_logs  # noqa: E402

# the chattering mark: pulse MARK triggers twice with probability Q each time it passes; the wheel
# is at START_DEG at t = 0, so the mark passes MARK * 20 - START_DEG deg after the first boundary
MARK = 7
START_DEG = 30.0
MARK_LOG = dict(p=18, rpm=911.0, samples=5000, ts=0.1, ref=True, mark=MARK, q=0.1, start_deg=START_DEG, seed=5)
# random spurious pulses (the library's spurious_pulses, as it claims: at random in time)
RANDOM_LOG = dict(p=18, rpm=151.0, samples=3000, ts=0.1, ref=True, mark=0, q=0.0, seed=9, spurious=0.3)
# a counter latch that freezes a few times: the error sits in a few samples
FREEZE_LOG = dict(p=18, rpm=151.0, samples=3000, ts=0.1, ref=True, mark=0, q=0.0, seed=11, freeze=3)


def run(exe, args, cwd):
    p = subprocess.run([exe, "analyze"] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=1200)
    return p.returncode, p.stdout, p.stderr


def make(exe, d):
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    mark_logs.write_log(os.path.join(d, "mark.csv"), **MARK_LOG)
    mark_logs.write_log(os.path.join(d, "random.csv"), **RANDOM_LOG)
    mark_logs.write_log(os.path.join(d, "freeze.csv"), **FREEZE_LOG)
    jobs = [
        ("mark_compare", ["mark.csv", "--json", "mark_compare.json", "--plots", "mark_compare_plots"]),
        ("mark_diagnose", ["mark.csv", "--diagnose", "--json", "mark_diagnose.json", "--plots", "mark_diagnose_plots"]),
        ("random_diagnose", ["random.csv", "--diagnose", "--json", "random_diagnose.json", "--plots",
                             "random_diagnose_plots"]),
        ("freeze_compare", ["freeze.csv", "--json", "freeze_compare.json"]),
    ]
    for name, args in jobs:
        rc, out, err = run(exe, args, d)
        with open(os.path.join(d, name + ".txt"), "w") as f:
            f.write(out)
        with open(os.path.join(d, name + ".err"), "w") as f:
            f.write(err)
        if rc != 0:
            print("%s: exit %d\n%s" % (name, rc, err))
            return 1
    return 0


class Outputs:
    def __init__(self, d):
        self.d = d

    def text(self, name):
        with open(os.path.join(self.d, name + ".txt")) as f:
            return f.read()

    def err(self, name):
        with open(os.path.join(self.d, name + ".err")) as f:
            return f.read()

    def json(self, name):
        with open(os.path.join(self.d, name + ".json")) as f:
            return json.load(f)


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def chi2_survival(x, k):
    """P(X >= x), X chi-square with k dof (series of the regularized lower gamma; independent of
    the project's code)."""
    a = k / 2.0
    z = x / 2.0
    term = 1.0 / a
    s = term
    for i in range(1, 2000):
        term *= z / (a + i)
        s += term
    return max(0.0, 1.0 - s * math.exp(-z + a * math.log(z) - math.lgamma(a)))


# ---- item 1: LOCATE's words come from a stated test of each breakdown ----
def test_locate_names_each_structured_breakdown(o):
    j = o.json("mark_compare")
    loc = j["locate"]
    s = loc["summary"]
    check("spread over time, speed and phase" not in s, "the summary still says 'spread': " + s)
    tests = {t["breakdown"]: t for t in loc["tests"]}
    check(set(tests) == {"time", "speed", "wheel phase", "phi_rem"}, tests.keys())
    ph = tests["wheel phase"]
    check(ph["tested"] and ph["structured"], ph)
    # the figure is a chi-square of its dof: recomputed here from chi2 and dof
    check(ph["dof"] == 17, ph)
    check(abs(chi2_survival(ph["chi2"], ph["dof"]) - ph["p_value"]) < 1e-3 * max(1e-6, ph["p_value"]) + 1e-9, ph)
    check(ph["p_value"] < 1e-3, ph)
    check("tied to the wheel phase (chi-square %s on 17 dof" % ("%.3g" % ph["chi2"]) in s, s)
    # every breakdown that fails is named, and only those
    for name, t in tests.items():
        named = ("by %s (chi-square" % name) in s
        if t["structured"]:
            check(not named, "%s is structured but listed as clean: %s" % (name, s))
        elif t["tested"]:
            check(named, "%s has no structure but the summary does not say so: %s" % (name, s))
    # constant speed: speed and phi_rem take one value, and the summary says they were not tested
    check(not tests["speed"]["tested"] and not tests["phi_rem"]["tested"], tests)
    check("not tested (one value only): speed, phi_rem" in s, s)
    txt = o.text("mark_compare")
    check("wheel phase: chi-square" in txt and ": structure" in txt, "the text has no test table")


# ---- item 2: spectra against a background that fits their shape; aliases named ----
def test_spectrum_line_is_named_as_an_alias(o):
    j = o.json("mark_compare")
    lines = j["locate"]["spectral_lines"]
    check(lines, "no line in the count residual's spectrum")
    top = lines[0]
    # once per revolution at 911 rpm, Ts 0.1 s: 1.518 rev/sample folds to 0.482 cycles/sample
    rev_per_sample = 911.0 / 60.0 * 0.1
    folded = 1.0 - (rev_per_sample - math.floor(rev_per_sample))
    check(abs(top["cycles_per_sample"] - folded) < 2.0 / 5000, top)
    check(top["harmonic"] == 1 and top["aliased"], top)
    check(top["false_alarm"] < 0.01 and top["above_background"] > 10, top)
    txt = o.text("mark_compare")
    check("the alias of 1 x the revolution frequency" in txt, "the text does not name the alias")


def red_noise_share(csv_path, lowest=20):
    """The lowest frequencies' largest periodogram value of the cumulative count residual (with its
    trend removed) over the mean of the whole periodogram: what a white-noise background would call
    a line. Computed here from the log alone (the mean count per sample as the prediction)."""
    counts = []
    with open(csv_path) as f:
        for row in f:
            if row[0].isdigit():
                counts.append(float(row.split(",")[1]))
    n = len(counts)
    mean = sum(counts) / n
    cum, acc = [], 0.0
    for c in counts:
        acc += c - mean
        cum.append(acc)
    # remove the straight line through the ends' trend (least squares)
    tm = (n - 1) / 2.0
    ym = sum(cum) / n
    slope = sum((i - tm) * (y - ym) for i, y in enumerate(cum)) / sum((i - tm) ** 2 for i in range(n))
    x = [y - ym - slope * (i - tm) for i, y in enumerate(cum)]

    def power(k):
        re_ = sum(v * math.cos(2 * math.pi * k * i / n) for i, v in enumerate(x))
        im_ = sum(v * math.sin(2 * math.pi * k * i / n) for i, v in enumerate(x))
        return re_ * re_ + im_ * im_

    total = sum(v * v for v in x) * n  # Parseval: the sum of all n periodogram values
    return max(power(k) for k in range(1, lowest + 1)) / (total / n)


def test_angle_spectrum_reports_no_line_in_red_noise(o):
    # random extra pulses (the random log) make the cumulative count residual a random walk: a
    # smooth 1/f^2 spectrum whose lowest bins stand far above its mean, which a white-noise
    # background would report as lines (the 0.0015, 0.0027, 0.0006 Hz)
    share = red_noise_share(os.path.join(o.d, "random.csv"))
    check(share > math.log(3000 / 2 / 0.01), "the random log's spectrum is not red enough to test: %.3g" % share)
    j = o.json("random_diagnose")
    for key in ("locate", "locate_final"):
        check(j[key]["angle_error_lines"] == [], (key, j[key]["angle_error_lines"]))
        check(j[key]["spectral_lines"] == [], (key, j[key]["spectral_lines"]))
    check("lines above its background: none (a smooth spectrum" in o.text("random_diagnose"),
          "the text does not say 'none'")
    # the chattering mark's extras repeat once per revolution: the cumulative sum keeps that line
    # (a linear filter scales a line and its background alike), and it is the only kind of line
    # there: the alias of a revolution harmonic, named as such; nothing in the red noise below it
    for name in ("mark_compare", "mark_diagnose"):
        lines = o.json(name)["locate"]["angle_error_lines"]
        for line in lines:
            check(line["harmonic"] >= 1 and line["aliased"], (name, line))
            check(line["hz"] > 0.1, (name, "a line in the red noise", line))
        check(any(line["harmonic"] == 1 for line in lines), (name, "the once-per-revolution alias is missing", lines))


def test_spectrum_plot_marks_the_lines_of_the_text(o):
    j = o.json("mark_compare")
    d = os.path.join(o.d, "mark_compare_plots")
    with open(os.path.join(d, "spectrum_lines.dat")) as f:
        rows = [r.split()[:2] for r in f if r.strip() and not r.startswith("NaN")]
    check(len(rows) == len(j["locate"]["spectral_lines"]), (rows, j["locate"]["spectral_lines"]))
    for row, line in zip(rows, j["locate"]["spectral_lines"]):
        check(abs(float(row[0]) - line["per_revolution"]) < 1e-3 and abs(float(row[1]) - line["above_background"]) <
              1e-3 * line["above_background"], (row, line))


# ---- item 3: every plot rendered and looked at ----
def render_svg(plot_dir):
    """Renders the plot script to SVG (same script, another terminal) and returns gnuplot's stderr."""
    with open(os.path.join(plot_dir, "plots.gp")) as f:
        gp = f.read()
    gp = re.sub(r"set terminal pngcairo[^\n]*", "set terminal svg size 1000,600", gp)
    gp = gp.replace(".png'", ".svg'")
    with open(os.path.join(plot_dir, "plots_svg.gp"), "w") as f:
        f.write(gp)
    p = subprocess.run(["gnuplot", "plots_svg.gp"], cwd=plot_dir, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=300)
    check(p.returncode == 0, p.stderr)
    return p.stderr


def svg_texts(path):
    with open(path) as f:
        s = f.read()
    out = []
    for m in re.finditer(r"<text[^>]*>(.*?)</text>", s, re.S):
        inner = m.group(1)
        out.append(("".join(re.findall(r">([^<]*)<", ">" + inner + "<")).strip(), "dy=" in inner))
    return out


def drawn_points(path):
    with open(path) as f:
        return len(re.findall(r"<use xlink:href='#gpPt\d+' transform", f.read()))


def test_plots_render_without_warnings(o):
    for name in ("mark_compare", "mark_diagnose", "random_diagnose"):
        check("arning" not in o.err(name), "%s: gnuplot warned: %s" % (name, o.err(name)))
        err = render_svg(os.path.join(o.d, name + "_plots"))
        check(err.strip() == "", "%s: gnuplot warned rendering SVG: %s" % (name, err))


def test_step_labels_are_typeset_as_written(o):
    d = os.path.join(o.d, "random_diagnose_plots")
    render_svg(d)
    j = o.json("random_diagnose")
    added = [s["added"] for s in j["steps"] if s["added"]]
    check("spurious_pulses" in added, j["steps"])
    texts = svg_texts(os.path.join(d, "error_steps.svg"))
    for a in added:
        label = [t for t in texts if t[0] == "+" + a]
        check(label, "label +%s not drawn as written; texts: %s" % (a, [t[0] for t in texts]))
        check(not label[0][1], "label +%s has a sub/superscript" % a)


def test_phirem_plot_draws_nothing_for_empty_bins(o):
    d = os.path.join(o.d, "mark_compare_plots")
    render_svg(d)
    bins = o.json("mark_compare")["locate"]["by_phi_rem_deg"]
    populated = sum(1 for b in bins if b["samples"] > 0)
    check(populated < len(bins), "the test needs empty bins")
    # one marker per populated bin and series (before, after), plus one per key entry
    check(drawn_points(os.path.join(d, "error_phirem.svg")) == 2 * populated + 2,
          drawn_points(os.path.join(d, "error_phirem.svg")))


# ---- item 4: the hidden second run is said ----
def test_second_run_without_ref_is_reported(o):
    j = o.json("mark_diagnose")
    rr = j["ref_rerun"]
    check(rr["ran"], rr)
    check(rr["reason"] and rr["other_verdict"] and rr["other_run"] in ("with ref_rpm", "without ref_rpm"), rr)
    txt = o.text("mark_diagnose")
    check("a second diagnosis ran without ref_rpm" in txt, "the text does not say the second run")
    check(rr["other_verdict"] in txt, "the other run's result is not shown")


# ---- item 5: pulse numbers: the convention, and an angle that maps them to the wheel ----
def test_pulse_numbers_say_their_origin_and_angle(o):
    txt = o.text("mark_compare")
    check("there is no index pulse" in txt, "the convention is not stated")
    j = o.json("mark_diagnose")
    angles = j["locate"]["pulse_angle_deg"]
    check(len(angles) == 18, angles)
    spur = [c for c in j["diagnosis"] if c["effect"] == "spurious_pulses"][0]
    m = re.search(r"strongest pulse (\d+),", spur["claim_check"])
    check(m, spur["claim_check"])
    k = int(m.group(1))
    # the chattering mark passes MARK*20 - START_DEG deg after the log's first boundary
    want = (MARK * 20.0 - START_DEG) % 360.0
    diff = (angles[k] - want + 180.0) % 360.0 - 180.0
    check(abs(diff) < 10.0, "pulse %d at %.2f deg, the mark at %.2f" % (k, angles[k], want))


# ---- item 6 / issue 13: every claim checked; no catch-all acceptance ----
def test_random_claim_is_tested_and_rejected(o):
    j = o.json("mark_diagnose")
    spur = [c for c in j["diagnosis"] if c["effect"] == "spurious_pulses"][0]
    check(spur["delta_bic"] > 10, spur)
    check(spur["contradicted"] and not spur["accepted"], spur)
    m = re.search(r"([0-9.]+) times as many slips per sample where pulse \d+ passes 2 times", spur["claim_check"])
    check(m and 1.5 < float(m.group(1)) < 3.0, spur["claim_check"])
    check(not j["explained"], j["verdict"])
    check("no library effect explains the failure" in j["verdict"], j["verdict"])
    check("tied to the wheel phase" in j["verdict"], "the verdict does not say where the residual lives: " + j["verdict"])


def test_random_slips_are_still_accepted(o):
    j = o.json("random_diagnose")
    check(j["missing_effect"] == "spurious_pulses" and j["explained"], j["verdict"])
    spur = [c for c in j["diagnosis"] if c["effect"] == "spurious_pulses"][0]
    check(spur["accepted"] and not spur["contradicted"], spur)
    check("consistent with the claim" in spur["claim_check"], spur["claim_check"])


def test_worst_samples_listed_when_the_error_sits_in_a_few(o):
    j = o.json("freeze_compare")
    loc = j["locate"]
    check(loc["concentrated"], loc["worst_samples"])
    zeros = [w for w in loc["worst_samples"] if w["count"] == 0]
    check(len(zeros) >= 3, loc["worst_samples"])
    txt = o.text("freeze_compare")
    check("worst samples (time, logged count, predicted count, error)" in txt, "no worst-sample list")
    check(re.search(r"t = [0-9.]+ s: logged 0, predicted [0-9.]+", txt), "no row with a logged 0")


TESTS = [n for n in sorted(globals()) if n.startswith("test_")]


def main():
    if len(sys.argv) == 2 and sys.argv[1] == "--list":
        print("\n".join(t[len("test_"):] for t in TESTS))
        return 0
    exe = os.path.abspath(sys.argv[1])
    if len(sys.argv) == 4 and sys.argv[2] == "--make":
        return make(exe, os.path.abspath(sys.argv[3]))
    name = "test_" + sys.argv[2]
    o = Outputs(os.environ["RWTACHO_WORDS_DIR"])
    try:
        globals()[name](o)
    except AssertionError as e:
        print("FAIL %s: %s" % (name, e))
        return 1
    print("ok %s" % name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
