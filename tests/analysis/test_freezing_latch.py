#!/usr/bin/env python3
"""The freezing latch found from a bench log (issue 13, part 3): a log written by speed_logs.py (an
independent generator, not the simulator) whose OBC latch freezes for one sample now and then;
`rwtacho analyze --diagnose` must name freezing_latch, bring the error down to its noise floor,
and fit p near the generator's rate.

usage: test_freezing_latch.py RWTACHO WORKDIR
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    exe, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "latch.csv")
    js = os.path.join(work, "latch.json")
    subprocess.run([sys.executable, os.path.join(HERE, "speed_logs.py"), log, "--p", "18", "--rpm", "437", "--ref",
                    "--freeze", "0.01", "--samples", "3000", "--seed", "5"], check=True)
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
    if not res["error_before"] > 10 * res["final_noise_floor"]:
        fails.append("the log did not fail before: %.4g" % res["error_before"])
    p = res["final_params"].get("freezing_latch", {}).get("params", {}).get("p")
    # the generator froze `zeros` of 3000 samples
    if p is None or abs(p - zeros / 3000.0) > 0.004:
        fails.append("p %s, the log has %d freezes in 3000 samples" % (p, zeros))
    print("verdict: %s\nfitted: %s" % (res["verdict"], p))
    for f in fails:
        print("FAIL: " + f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
