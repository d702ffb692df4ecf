#!/usr/bin/env python3
"""clang-tidy with the strict flight profile over the flight sources.

Usage: run_clang_tidy.py --root REPO --build BUILD_DIR [--clang-tidy PATH]

Takes the flight translation units (src/core/*.cpp) from BUILD_DIR/compile_commands.json,
drops the GCC-only options clang does not know (-fcallgraph-info, -fstack-usage,
-mgeneral-regs-only), and runs clang-tidy with src/core/.clang-tidy (WarningsAsErrors: '*').
Diagnostics count in the flight headers and, of equations.hpp, only in its fixed namespace (the
double forms are host code). Exits 77 (ctest SKIP) with a clear message when clang-tidy is not
installed, 1 on any finding, 0 when clean.
"""
import argparse
import concurrent.futures
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flight_sources as fs  # noqa: E402

GCC_ONLY = ("-fcallgraph-info", "-fstack-usage", "-mgeneral-regs-only", "-fno-threadsafe-statics")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--clang-tidy", default="")
    a = ap.parse_args()

    tidy = a.clang_tidy or shutil.which("clang-tidy")
    if not tidy or not os.path.exists(tidy):
        print("SKIP: clang-tidy is not installed (scripts/setup.sh --with-lint installs it); the flight "
              "profile was NOT checked")
        return 77
    cfg = os.path.join(a.root, "src", "core", ".clang-tidy")
    twin = os.path.join(a.root, "include", "rwtacho", "core", ".clang-tidy")
    with open(cfg, encoding="utf-8") as f1, open(twin, encoding="utf-8") as f2:
        if f1.read() != f2.read():
            print(f"FLIGHT RULE VIOLATED: {twin} and {cfg} differ: the flight profile must be the same in both")
            return 1

    db = os.path.join(a.build, "compile_commands.json")
    with open(db, encoding="utf-8") as f:
        entries = json.load(f)
    core_dir = os.path.join(os.path.realpath(a.root), "src", "core") + os.sep
    flight = []
    for e in entries:
        path = os.path.realpath(os.path.join(e["directory"], e["file"]))
        if not path.startswith(core_dir):
            continue
        args = e["arguments"] if "arguments" in e else shlex.split(e["command"])
        args = [x for x in args if not x.startswith(GCC_ONLY)]
        flight.append({"directory": e["directory"], "file": path, "arguments": args})
    if not flight:
        print(f"check: no flight sources (src/core) in {db}")
        return 1

    # only the fixed namespace of equations.hpp is flight code
    lines = []
    for spec in fs.flight_files(a.root):
        path, _, ns = spec.partition("@")
        if path.endswith("fixed_point.hpp"):
            continue  # outside the clang-tidy profile (see HeaderFilterRegex in the profile)
        if ns:
            _, _, text, (b, e) = fs.load(a.root, spec)
            lines.append({"name": path, "lines": [[fs.line_of(text, b), fs.line_of(text, e)]]})
        else:
            lines.append({"name": path})

    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "compile_commands.json"), "w", encoding="utf-8") as f:
            json.dump(flight, f)
        base = [tidy, f"--config-file={cfg}", "-p", tmp, "--quiet", "--extra-arg=-Wno-unknown-warning-option",
                f"--line-filter={json.dumps(lines)}"]
        # one clang-tidy per translation unit, as many at once as there are cores (at most 4):
        # the same checks and the same findings, in a fraction of the wall time
        jobs = max(1, min(4, os.cpu_count() or 1))
        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            runs = list(pool.map(lambda e: subprocess.run(base + [e["file"]], capture_output=True, text=True), flight))
    returncode = max(r.returncode for r in runs)
    p = subprocess.CompletedProcess(base, returncode, "".join(r.stdout for r in runs), "".join(r.stderr for r in runs))
    out = (p.stdout + p.stderr).strip()
    findings = [ln for ln in out.splitlines() if ": error:" in ln or ": warning:" in ln]
    if p.returncode != 0 or findings:
        print(out)
        print(f"FLIGHT RULE VIOLATED: clang-tidy (flight profile) reported {len(findings)} finding(s)")
        return 1
    print(f"check_clang_tidy: OK: {len(flight)} flight translation units clean under {cfg}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
