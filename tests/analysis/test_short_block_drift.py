#!/usr/bin/env python3
"""Clock drift on short blocks (issue 13): a log written by speed_logs.py (an independent generator,
not the simulator) with the OBC's sampling clock 300 ppm slow at P 36, 300 rpm (the benchmark
grid's case: 18 pulses per sample, one more every 185 samples); `rwtacho analyze --diagnose` must
name clock_drift and fit the drift within its standard error of the generator's. The 1 500-sample
log is fitted whole; the 20 000-sample log is first screened on its central 1 000 samples, where
the drift's optimum is under 1 ppm wide (0.01 pulse of phase at the block's ends).

usage: test_short_block_drift.py RWTACHO WORKDIR SAMPLES [SEED]
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PPM = 300.0


def main():
    exe, work, samples = sys.argv[1], sys.argv[2], int(sys.argv[3])
    seed = sys.argv[4] if len(sys.argv) > 4 else "1"
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "drift_%d.csv" % samples)
    js = os.path.join(work, "drift_%d.json" % samples)
    subprocess.run([sys.executable, os.path.join(HERE, "speed_logs.py"), log, "--p", "36", "--rpm", "300", "--ref",
                    "--ppm", str(PPM), "--samples", str(samples), "--seed", seed], check=True)
    r = subprocess.run([exe, "analyze", log, "--diagnose", "--json", js, "--quiet"], capture_output=True, text=True)
    if r.returncode not in (0, 3):
        print(r.stdout, r.stderr)
        return 1
    with open(js) as f:
        res = json.load(f)
    fails = []
    if res["missing_effect"] != "clock_drift":
        fails.append("named %r, not clock_drift (verdict: %s)" % (res["missing_effect"], res["verdict"]))
    fit = res["final_params"].get("clock_drift", {})
    ppm = fit.get("params", {}).get("ppm")
    se = fit.get("uncertainty", {}).get("ppm")
    if ppm is None or se is None or not abs(ppm - PPM) <= se:
        fails.append("drift %s +- %s ppm, the generator's is %g" % (ppm, se, PPM))
    if not res["final_error"] <= res["final_noise_floor"] * 1.05 + 0.002:
        fails.append("error %.4g above the floor %.4g" % (res["final_error"], res["final_noise_floor"]))
    print("verdict: %s\nfitted: %s +- %s ppm" % (res["verdict"], ppm, se))
    for f in fails:
        print("FAIL: " + f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
