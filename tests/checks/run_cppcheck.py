#!/usr/bin/env python3
"""cppcheck over the flight directories (src/core, include/rwtacho/core; the model headers they
include are analysed through them).

Usage: run_cppcheck.py --root REPO [--cppcheck PATH]
Exits 77 (ctest SKIP) with a clear message when cppcheck is not installed, 1 on any finding.
Suppressed, with the reason:
  missingIncludeSystem  cppcheck does not need the standard headers to analyse our code;
  unusedStructMember    plain telemetry/result structs are read by other translation units and
                        by the frame encoders, which a header-only analysis cannot see.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", required=True)
    ap.add_argument("--cppcheck", default="")
    a = ap.parse_args()
    tool = a.cppcheck or shutil.which("cppcheck")
    if not tool or not os.path.exists(tool):
        print("SKIP: cppcheck is not installed (scripts/setup.sh --with-lint installs it); flight dirs NOT checked")
        return 77
    files = sorted(glob.glob(os.path.join(a.root, "src/core/*.cpp"))) + \
        sorted(glob.glob(os.path.join(a.root, "include/rwtacho/core/*.hpp")))
    cmd = [tool, "--std=c++17", "--language=c++", "--enable=warning,style,performance,portability",
           "--inline-suppr", "--error-exitcode=1", "--quiet", "--suppress=missingIncludeSystem",
           "--suppress=unusedStructMember", "-I", os.path.join(a.root, "include"),
           "-I", os.path.join(a.root, "hal/include"), "--template={file}:{line}: {severity} [{id}] {message}"] + files
    p = subprocess.run(cmd, capture_output=True, text=True)
    out = (p.stdout + p.stderr).strip()
    if p.returncode != 0 or out:
        print(out)
        print("FLIGHT RULE VIOLATED: cppcheck reported findings in the flight directories")
        return 1
    print(f"check_cppcheck: OK: {len(files)} flight files clean")
    return 0


if __name__ == "__main__":
    sys.exit(main())
