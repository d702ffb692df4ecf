#!/usr/bin/env python3
"""The freezing latch found from a bench log (issue 13, part 2): a log written by speed_logs.py (an
independent generator, not the simulator) whose OBC latch freezes for one sample now and then;
`rwtacho analyze --diagnose` must name freezing_latch, bring the error down to its noise floor,
and fit p within its standard error of the log's freeze rate (the frozen instants over the
samples; the generator's p = 0.01 within three).

usage: test_freezing_latch.py RWTACHO WORKDIR RPM SAMPLES
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
P_FREEZE = 0.01


def main():
    exe, work, rpm, samples = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "latch_%s.csv" % rpm)
    js = os.path.join(work, "latch_%s.json" % rpm)
    subprocess.run([sys.executable, os.path.join(HERE, "speed_logs.py"), log, "--p", "18", "--rpm", rpm, "--ref",
                    "--freeze", str(P_FREEZE), "--samples", str(samples), "--seed", "5"], check=True)
    with open(log) as f:
        zeros = sum(1 for line in f if line[0].isdigit() and line.split(",")[1] == "0")
    r = subprocess.run([exe, "analyze", log, "--diagnose", "--json", js, "--quiet"], capture_output=True, text=True)
    if r.returncode not in (0, 3):
        print(r.stdout, r.stderr)
        return 1
    with open(js) as f:
        res = json.load(f)
    fails = []
    if res["missing_effect"] != "freezing_latch":
        fails.append("named %r, not freezing_latch (verdict: %s)" % (res["missing_effect"], res["verdict"]))
    if not res["explained"]:
        fails.append("not explained: " + res["verdict"])
    if not res["final_error"] <= res["final_noise_floor"] * 1.05 + 0.002:
        fails.append("error %.4g above the floor %.4g" % (res["final_error"], res["final_noise_floor"]))
    if not res["error_before"] > 1.5 * res["final_noise_floor"]:
        fails.append("the log did not fail before: %.4g" % res["error_before"])
    fit = res["final_params"].get("freezing_latch", {})
    p = fit.get("params", {}).get("p")
    se = fit.get("uncertainty", {}).get("p")
    rate = zeros / float(samples)  # every logged 0 at these speeds is a frozen instant
    if p is None or se is None or not abs(p - rate) <= se or not abs(p - P_FREEZE) <= 3 * se:
        fails.append("p %s +- %s, the log froze %d of %d samples (generator p %g)" % (p, se, zeros, samples, P_FREEZE))
    print("verdict: %s\nfitted: %s +- %s (log rate %g)" % (res["verdict"], p, se, rate))
    for f in fails:
        print("FAIL: " + f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
