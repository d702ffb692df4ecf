#!/usr/bin/env python3
"""Cycle goal of issue 10: each ISR entry within N instructions, excluding exception entry and exit.

Usage: check_isr_length.py --objdump OBJDUMP [--max N] OBJECT ...

Disassembles the objects (objdump -d -C) and checks every function whose name contains
`::ISR_`: it must be straight-line code (no branch, no call, no table branch: then every
instruction runs once and the static count is the executed count; the return, `bx lr` or a
`pop {..., pc}` as the last instruction, is allowed) of at most N instructions (default 20).
Prints each function's count. Fails (exit 1) on a violation or when no ISR_ function is found
(a check that checks nothing); exit 2 on a usage error.
"""
import argparse
import re
import subprocess
import sys

FUNCTION = re.compile(r"^[0-9a-f]+ <(.*)>:$")
INSN = re.compile(r"^\s*[0-9a-f]+:\s+([a-z][a-z0-9.]*)\s*(.*)$")
# Thumb/Arm control flow other than the final return: branches, calls, compare-and-branch,
# table branches, and IT blocks (conditional execution: the count would depend on the data)
BRANCH = re.compile(r"^(b|bl|blx|bx|b[a-z]{2}|b[a-z]{2}\.[nw]|b\.[nw]|cbz|cbnz|tbb|tbh|it[te]*)$")


def functions(objdump, path):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", "-C", path], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"check_isr_length: {objdump} failed on {path}: {out.stderr.strip()}")
    name, body = None, []
    for line in out.stdout.splitlines():
        m = FUNCTION.match(line)
        if m:
            if name:
                yield name, body
            name, body = m.group(1), []
            continue
        i = INSN.match(line)
        if name and i:
            body.append((i.group(1), i.group(2).strip()))
    if name:
        yield name, body


def is_return(mnemonic, operands):
    return (mnemonic == "bx" and operands == "lr") or (mnemonic == "pop" and "pc" in operands)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--objdump", required=True)
    ap.add_argument("--max", type=int, default=20)
    ap.add_argument("objects", nargs="+")
    a = ap.parse_args()
    found, bad = 0, []
    for path in a.objects:
        for name, body in functions(a.objdump, path):
            if "::ISR_" not in name:
                continue
            found += 1
            flow = [f"{m} {o}" for k, (m, o) in enumerate(body)
                    if BRANCH.match(m) and not (k == len(body) - 1 and is_return(m, o))]
            flow += [f"{m} {o} (a return before the end)" for k, (m, o) in enumerate(body)
                     if m == "pop" and "pc" in o and k != len(body) - 1]
            verdict = "ok"
            if flow:
                verdict = "NOT STRAIGHT-LINE: " + "; ".join(flow)
            elif len(body) > a.max:
                verdict = f"OVER {a.max}"
            if verdict != "ok":
                bad.append(name)
            print(f"{len(body):3d} instructions  {name}: {verdict}")
    if found == 0:
        print("check_isr_length: no ISR_ function in " + " ".join(a.objects) + ": nothing checked")
        return 1
    if bad:
        print(f"check_isr_length: VIOLATED by {len(bad)} ISR entries (goal: straight-line, <= {a.max} instructions)")
        return 1
    print(f"check_isr_length: {found} ISR entries straight-line, each <= {a.max} instructions")
    return 0


if __name__ == "__main__":
    sys.exit(main())
