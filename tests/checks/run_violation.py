#!/usr/bin/env python3
"""Negative tests of the flight-rule checks: each deliberately bad source in violations/ must be
caught, by the compiler with the flight options and/or by the checker that guards its rule.

Usage: run_violation.py --case NAME --root REPO --work DIR --cxx CXX --flags "F1 F2 ..."
                        [--nm NM] [--clang-tidy PATH] [--cppcheck PATH] [--cross-cxx CLANG]

A case is a list of steps; the case passes only when every step has the expected outcome:
  compile_fails  the flight options reject the source (and the message names the reason);
  compile_ok     the flight options accept it (so a checker below must catch it);
  symbols        check_symbols.py must fail with the given category (the object is built with
                 the flight options minus the compile-time guard that would already reject it:
                 what a cross toolchain without that guard would produce);
  cross_symbols  built for a bare Cortex-M0 with soft float (clang --target=armv6m-none-eabi),
                 check_symbols.py must fail (skipped when no such compiler is present);
  callgraph      check_callgraph.py must fail with the given message;
  loops/includes check_loops.py / check_includes.py must fail with the given message;
  tidy           clang-tidy with the flight profile must report the given check (skipped if
                 clang-tidy is not installed);
  cppcheck       cppcheck must report the given id (skipped if cppcheck is not installed).
The control case `good` expects every checker to pass. Exit 0: every step as expected; 1: a
rule was not caught; 77: every step of the case needed a tool that is not installed.
"""
import argparse
import os
import shlex
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
GUARDS = {"float": ["-mgeneral-regs-only"], "libm": ["-mgeneral-regs-only"], "exceptions": ["-fno-exceptions"],
          "rtti": ["-fno-rtti"]}

CASES = {
    "good": [("compile_ok", None), ("symbols_ok", None), ("callgraph_ok", "control=256"), ("loops_ok", None),
             ("includes_ok", None), ("tidy_ok", None), ("cppcheck_ok", None)],
    "uses_float": [("compile_fails", "SSE"), ("cross_symbols", "float")],
    "uses_libm": [("compile_fails", "SSE"), ("symbols", ("libm", "libm"))],
    "calls_new": [("compile_ok", None), ("symbols", (None, "heap")), ("tidy", "cppcoreguidelines-owning-memory")],
    "throws": [("compile_fails", "exception handling disabled"), ("symbols", ("exceptions", "exceptions"))],
    "uses_rtti": [("compile_fails", "-fno-rtti"), ("symbols", ("rtti", "rtti"))],
    "recursion": [("compile_ok", None), ("callgraph", "recursion"), ("tidy", "misc-no-recursion")],
    "big_stack": [("compile_ok", None), ("callgraph", "budget")],
    "while_loop": [("compile_ok", None), ("loops", "'while' is forbidden")],
    "do_while": [("compile_ok", None), ("loops", "'do' is forbidden")],
    "uses_goto": [("compile_ok", None), ("loops", "'goto' is forbidden"), ("tidy", "cppcoreguidelines-avoid-goto")],
    "runtime_loop_bound": [("compile_ok", None), ("loops", "is not a compile-time constant")],
    "os_header": [("includes", "OS/POSIX"), ("compile_ok", None), ("symbols", (None, "os-libc"))],
    "cppcheck_bug": [("cppcheck", "arrayIndexOutOfBounds")],
}


def run(cmd, cwd=None):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", required=True, choices=sorted(CASES))
    ap.add_argument("--root", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--cxx", required=True)
    ap.add_argument("--flags", required=True, help="the flight compile options, one shell-quoted string")
    ap.add_argument("--nm", default="nm")
    ap.add_argument("--clang-tidy", default="")
    ap.add_argument("--cppcheck", default="")
    ap.add_argument("--cross-cxx", default="")
    a = ap.parse_args()

    flags = shlex.split(a.flags)
    src = os.path.join(HERE, "violations", a.case + ".cpp")
    os.makedirs(a.work, exist_ok=True)
    py = sys.executable
    failures, skipped, done = [], [], 0

    def compile_(extra_remove=(), name=None):
        obj = os.path.join(a.work, (name or a.case) + ".o")
        fl = [f for f in flags if f not in extra_remove]
        rc, out = run([a.cxx, "-std=c++17"] + fl + ["-c", src, "-o", obj], cwd=a.work)
        return rc, out, obj

    def expect_fail(what, rc, out, needle):
        if rc == 0:
            failures.append(f"{what}: expected a failure, but it passed:\n{out}")
        elif needle and needle not in out:
            failures.append(f"{what}: failed, but not for the expected reason '{needle}':\n{out}")
        else:
            print(f"  caught by {what}: " + next((ln for ln in out.splitlines() if needle and needle in ln),
                                                 out.strip().splitlines()[-1] if out.strip() else ""))

    def expect_ok(what, rc, out):
        if rc != 0:
            failures.append(f"{what}: expected the control to pass:\n{out}")
        else:
            print(f"  {what}: ok")

    tidy_cfg = os.path.join(a.root, "src", "core", ".clang-tidy")
    for step, arg in CASES[a.case]:
        if step in ("compile_ok", "compile_fails"):
            rc, out, _ = compile_()
            (expect_ok if step == "compile_ok" else lambda w, r, o: expect_fail(w, r, o, arg))(
                "compile with the flight options", rc, out)
            done += 1
        elif step in ("symbols", "symbols_ok"):
            guard, category = arg if arg else (None, None)
            rc, out, obj = compile_(GUARDS.get(guard, []), a.case + ".noguard")
            if rc != 0:
                failures.append(f"could not build the object for the symbol scan:\n{out}")
                continue
            rc, out = run([py, os.path.join(HERE, "check_symbols.py"), "--nm", a.nm, obj])
            if step == "symbols_ok":
                expect_ok("check_symbols", rc, out)
            else:
                how = (f"object built without {' '.join(GUARDS[guard])}" if guard in GUARDS
                       else "object built with the flight options")
                expect_fail(f"check_symbols ({how})", rc, out, category + ":")
            done += 1
        elif step == "cross_symbols":
            if not a.cross_cxx:
                skipped.append("cross_symbols (no clang for --target=armv6m-none-eabi)")
                continue
            obj = os.path.join(a.work, a.case + ".armv6m.o")
            rc, out = run([a.cross_cxx, "--target=armv6m-none-eabi", "-mfloat-abi=soft", "-ffreestanding", "-O2",
                           "-std=c++17", "-fno-exceptions", "-fno-rtti", "-c", src, "-o", obj])
            if rc != 0:
                skipped.append(f"cross_symbols (cross compile failed: {out.strip()[:200]})")
                continue
            rc, out = run([py, os.path.join(HERE, "check_symbols.py"), "--nm", a.nm, obj])
            expect_fail("check_symbols on the Cortex-M0 soft-float object", rc, out, arg + ":")
            done += 1
        elif step in ("callgraph", "callgraph_ok"):
            rc, out, obj = compile_()
            if rc != 0:
                failures.append(f"could not build the object for the call graph:\n{out}")
                continue
            entry = arg if step == "callgraph_ok" else ("ISR_bigFrame=1024" if a.case == "big_stack" else "walk=1024")
            rc, out = run([py, os.path.join(HERE, "check_callgraph.py"), "--entry", entry, obj])
            (expect_ok("check_callgraph", rc, out) if step == "callgraph_ok"
             else expect_fail("check_callgraph", rc, out, arg))
            done += 1
        elif step in ("loops", "loops_ok", "includes", "includes_ok"):
            tool = "check_loops.py" if step.startswith("loops") else "check_includes.py"
            rc, out = run([py, os.path.join(HERE, tool), "--root", HERE, os.path.join("violations", a.case + ".cpp")])
            (expect_ok(tool, rc, out) if step.endswith("_ok") else expect_fail(tool, rc, out, arg))
            done += 1
        elif step in ("tidy", "tidy_ok"):
            if not a.clang_tidy:
                skipped.append("clang-tidy (not installed)")
                continue
            rc, out = run([a.clang_tidy, f"--config-file={tidy_cfg}", src, "--", "-std=c++17", "-fno-exceptions",
                           "-fno-rtti"])
            (expect_ok("clang-tidy (flight profile)", rc, out) if step == "tidy_ok"
             else expect_fail("clang-tidy (flight profile)", rc, out, arg))
            done += 1
        elif step in ("cppcheck", "cppcheck_ok"):
            if not a.cppcheck:
                skipped.append("cppcheck (not installed)")
                continue
            rc, out = run([a.cppcheck, "--std=c++17", "--language=c++", "--enable=warning,style,performance,portability",
                           "--error-exitcode=1", "--quiet", "--suppress=missingIncludeSystem",
                           "--template={file}:{line}: {severity} [{id}] {message}", src])
            (expect_ok("cppcheck", rc, out) if step == "cppcheck_ok" else expect_fail("cppcheck", rc, out, arg))
            done += 1

    for s in skipped:
        print(f"  skipped: {s}")
    if failures:
        for f in failures:
            print(f"NOT CAUGHT ({a.case}): {f}")
        return 1
    if done == 0:
        print(f"SKIP: every step of {a.case} needs a tool that is not installed")
        return 77
    print(f"run_violation: OK: {a.case}: " + ("the control passes every check" if a.case == "good"
                                              else f"caught ({done} step(s) as expected)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
