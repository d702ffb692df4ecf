#!/usr/bin/env python3
"""Runs the preemption stress firmware under QEMU and checks its verdict line (issue 12).

  check_stress.py --qemu QEMU --elf IMAGE --log FILE [--timeout S] [--min-interrupts N]
                  [--expect clean|torn] [--machine M] [--qemu-option OPT ...] [--console uart|semihosting]

QEMU runs the image on the emulated board (mps2-an386, or microbit for the Cortex-M0) with -icount
(interrupts are taken at exact instruction boundaries, deterministically) and the firmware's
console (the first UART, or semihosting) written to FILE, under a hard timeout. The
firmware (firmware/preempt_stress) checks every value the core handed its task against its stress
interrupt's own tally and prints one STRESS line; this script reads that line only:
  clean: at least N interrupts, interrupts landed inside the read paths (at several distinct
         instructions) and inside steps, and nothing torn, lost, duplicated or out of order; the
         firmware's exit status 0;
  torn:  the firmware built with an unprotected snapshot (the negative test) must report torn
         snapshots or wrong counts, and exit 1.
Exit 0 on pass, 1 on failure, 77 (ctest SKIP, with a message) when QEMU is not installed.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

ERRORS = ("torn_accepted", "count_mismatch", "capture_torn", "backwards", "lost_or_duplicated", "too_old")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--timeout", type=int, default=300)
    ap.add_argument("--min-interrupts", type=int, default=1)
    ap.add_argument("--expect", choices=("clean", "torn"), default="clean")
    ap.add_argument("--machine", default="mps2-an386")
    ap.add_argument("--qemu-option", action="append", default=[], help="one more QEMU argument (repeatable)")
    ap.add_argument("--console", choices=("uart", "semihosting"), default="uart",
                    help="where the firmware prints: the first UART (-serial) or semihosting")
    a = ap.parse_args()
    qemu = shutil.which(a.qemu) or (a.qemu if os.path.exists(a.qemu) else None)
    if not qemu:
        print(f"SKIP: {a.qemu} not installed (scripts/setup.sh --tests installs qemu-system-arm): stress NOT run")
        return 77
    if os.path.exists(a.log):
        os.remove(a.log)
    if a.console == "uart":
        console = ["-serial", f"file:{a.log}", "-semihosting-config", "enable=on,target=native"]
    else:
        console = ["-chardev", f"file,id=console,path={a.log}", "-semihosting-config",
                   "enable=on,target=native,chardev=console"]
    cmd = [qemu, "-M", a.machine, *a.qemu_option, "-nodefaults", "-display", "none", "-monitor", "none",
           "-icount", "shift=4,sleep=off", *console, "-kernel", a.elf]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
    except subprocess.TimeoutExpired:
        print(f"FAIL: the stress firmware did not finish within the hard timeout of {a.timeout} s")
        return 1
    with open(a.log, encoding="ascii", errors="replace") as f:
        lines = [l for l in f.read().splitlines() if l.startswith("STRESS ")]
    if len(lines) != 1:
        print(f"FAIL: {len(lines)} STRESS lines (one expected); status {p.returncode}: {p.stderr.strip()}")
        return 1
    v = {}
    for k, val in re.findall(r"(\w+)=(\d+)", lines[0]):
        v[k] = int(val)
    missing = [k for k in ERRORS + ("interrupts", "reads_preempted", "steps_preempted", "read_pcs") if k not in v]
    if missing:
        print(f"FAIL: the STRESS line lacks {', '.join(missing)}: {lines[0]}")
        return 1
    print(f"check_stress: {lines[0].strip()} (status {p.returncode})")
    problems = []
    found = {k: v[k] for k in ERRORS if v[k] != 0}
    if a.expect == "torn":
        if not (v["torn_accepted"] or v["count_mismatch"] or v["capture_torn"]):
            problems.append("an unprotected snapshot was never caught torn: the stress does not reach the read path")
        if p.returncode != 1:
            problems.append(f"the firmware's status is {p.returncode}, 1 expected when it found tearing")
    else:
        if found:
            problems.append(f"torn, lost, duplicated or unchecked values: {found}")
        if p.returncode != 0:
            problems.append(f"the firmware's status is {p.returncode} (0 expected)")
        if v["interrupts"] < a.min_interrupts:
            problems.append(f"{v['interrupts']} interrupts, at least {a.min_interrupts} expected")
        if v["reads_preempted"] == 0 or v["steps_preempted"] == 0 or v["read_pcs"] < 8:
            problems.append("the interrupts did not land inside the read paths and the step at several places")
    for pr in problems:
        print(f"FAIL: {pr}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
