#!/usr/bin/env python3
"""The formatting check itself checked: on a scratch tree with the repository's .clang-format it must
fail on an unformatted file, name that file, and pass once the file is formatted.

Usage: check_format_rejects.py --root REPO --clang-format EXE
Exit 0 when the check behaves, 1 otherwise, 77 (a ctest SKIP, with a message) without clang-format.
"""
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_format  # noqa: E402  (the command line both checks take)

UNFORMATTED = "int  f( int a ){return a+1;}\n"


def run_check(here, exe, root):
    r = subprocess.run([sys.executable, os.path.join(here, "check_format.py"), "--root", root, "--clang-format", exe],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def main():
    a = check_format.parse_args(__doc__)
    if a is None:
        return check_format.SKIP
    here = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(os.path.join(a.root, ".clang-format"), tmp)
        os.makedirs(os.path.join(tmp, "src"))
        bad = os.path.join(tmp, "src", "bad.cpp")
        with open(bad, "w", encoding="utf-8") as fh:
            fh.write(UNFORMATTED)
        rc, out = run_check(here, a.clang_format, tmp)
        if rc != 1 or "src/bad.cpp: not formatted" not in out:
            print(f"FAIL: an unformatted file was not reported (exit {rc}):\n{out}")
            return 1
        subprocess.run([a.clang_format, "-i", "--style=file", bad], cwd=tmp, check=True)
        rc, out = run_check(here, a.clang_format, tmp)
        if rc != 0:
            print(f"FAIL: the formatted file was still reported (exit {rc}):\n{out}")
            return 1
    print("check_format.py rejects an unformatted file and accepts it formatted")
    return 0


if __name__ == "__main__":
    sys.exit(main())
