#!/usr/bin/env python3
"""House rule: every C++ file of the repository is formatted with the repository's .clang-format.

Usage: check_format.py --root DIR --clang-format EXE

Runs `clang-format --dry-run --Werror --style=file` on every C++ source and header under the
repository (src, include, hal, platforms, tests, tools, ...; build directories and third-party
trees left out) and lists each file that is not formatted; every file is checked, none exempt.
Exit 0 when clean, 1 on a violation, 77 (a ctest SKIP, with a message) when clang-format is not
installed.
"""
import argparse
import os
import re
import subprocess
import sys

EXTENSIONS = (".cpp", ".hpp", ".h", ".cc", ".c", ".hh", ".cxx")
SKIP_DIRS = {"build", ".git", "third_party", "external", "_deps", "node_modules"}


def cxx_files(root):
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_DIRS and not d.startswith("build"))
        for f in sorted(filenames):
            if f.endswith(EXTENSIONS):
                out.append(os.path.relpath(os.path.join(dirpath, f), root))
    return out


def unformatted(exe, root, files):
    """The files clang-format would change, and its messages: one process per batch of files."""
    bad = {}
    for i in range(0, len(files), 64):
        batch = files[i:i + 64]
        r = subprocess.run([exe, "--dry-run", "--Werror", "--style=file", *batch], cwd=root, capture_output=True,
                           text=True)
        if r.returncode == 0:
            continue
        for line in r.stderr.splitlines():
            m = re.match(r"^(.+?):\d+:\d+: (?:error|warning): ", line)
            if m and m.group(1) in batch:
                bad.setdefault(m.group(1), line)
        if not any(f in bad for f in batch):
            # a failure that names no file (an unreadable .clang-format, a crash): report it whole
            raise SystemExit(f"error: {exe} failed: {r.stderr.strip()[:2000]}")
    return bad


SKIP = 77  # ctest's SKIP_RETURN_CODE (tests/checks/CMakeLists.txt)


def parse_args(doc):
    """The command line both checks take (--root DIR --clang-format EXE), usage from `doc`: the
    arguments, or None, with the SKIP message printed, when clang-format is not installed."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", required=True)
    ap.add_argument("--clang-format", default="")
    a = ap.parse_args()
    if not a.clang_format or not os.path.exists(a.clang_format):
        print("SKIP: clang-format is not installed (scripts/setup.sh --tests installs it); formatting not checked")
        return None
    return a


def main():
    a = parse_args(__doc__)
    if a is None:
        return SKIP
    if not os.path.exists(os.path.join(a.root, ".clang-format")):
        print(f"error: {a.root}/.clang-format not found")
        return 1
    files = cxx_files(a.root)
    changed = unformatted(a.clang_format, a.root, files)
    bad = [f"{rel}: not formatted ({changed[rel]})" for rel in files if rel in changed]
    for line in bad:
        print(line)
    print(f"{len(files)} C++ files, {len(bad)} not formatted")
    if bad:
        print(f"fix: clang-format -i --style=file FILE (clang-format {a.clang_format})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
