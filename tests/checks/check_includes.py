#!/usr/bin/env python3
"""Flight rule: the flight core includes no OS or POSIX header.

Usage: check_includes.py --root DIR [FILE[@NAMESPACE] ...]   (default: the flight sources)

Every #include of a flight source, and transitively of every project header it includes, must be
  * a standard header on the freestanding-safe allowlist below (header-only, no OS: the
    functions of <cmath> are still caught by the libm symbol scan), or
  * a project header that is itself flight code (rwtacho/core/*, rwtacho/model/fixed_point.hpp,
    rwtacho/model/narrow_div.hpp, rwtacho/model/equations.hpp, rwtacho/hal/*).
OS/POSIX headers (unistd.h, pthread.h, sys/*, <thread>, <mutex>, <chrono>, <cstdio>, ...) and
anything else are violations. Exit status 0 when clean, 1 otherwise.
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flight_sources as fs  # noqa: E402

ALLOWED_STD = {"cstdint", "cstddef", "climits", "cstdbool", "limits", "type_traits", "array", "atomic", "utility",
               "cmath", "stdint.h", "stddef.h"}
OS_HEADERS = re.compile(r"^(unistd\.h|pthread\.h|sched\.h|semaphore\.h|signal\.h|csignal|time\.h|ctime|fcntl\.h|"
                        r"dirent\.h|dlfcn\.h|errno\.h|cerrno|poll\.h|termios\.h|syslog\.h|windows\.h|stdio\.h|"
                        r"cstdio|stdlib\.h|cstdlib|sys/.*|linux/.*|asm/.*|net/.*|netinet/.*|arpa/.*|thread|mutex|"
                        r"shared_mutex|condition_variable|future|chrono|semaphore|stop_token|iostream|fstream|"
                        r"sstream|filesystem|cstring|string|memory|new|exception|stdexcept|functional|vector|"
                        r"map|set|unordered_map|unordered_set|deque|list|random|regex|locale)$")
FLIGHT_PROJECT = re.compile(r"^rwtacho/(core/[\w./]+|model/fixed_point\.hpp|model/narrow_div\.hpp|model/equations\.hpp|"
                            r"hal/[\w./]+)$")
SEARCH = ["include", "hal/include"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", required=True)
    ap.add_argument("files", nargs="*")
    a = ap.parse_args()
    specs = a.files or fs.flight_files(a.root)

    problems, seen = [], set()
    todo = [s.partition("@")[0] for s in specs]
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        full = path if os.path.isabs(path) else os.path.join(a.root, path)
        with open(full, encoding="utf-8") as f:
            lines = f.read().split("\n")
        text = fs.strip_comments_and_strings("\n".join(lines))
        for no, line in enumerate(text.split("\n"), 1):
            m = re.match(r'\s*#\s*include\s*([<"])', line)
            if not m:
                continue
            target = re.match(r'\s*#\s*include\s*[<"]([^>"]+)[>"]', lines[no - 1])
            name = target.group(1) if target else "?"
            where = f"{path}:{no}"
            if m.group(1) == "<":
                if name in ALLOWED_STD:
                    continue
                if OS_HEADERS.match(name):
                    problems.append(f"{where}: OS/POSIX or hosted header <{name}> in flight code")
                else:
                    problems.append(f"{where}: <{name}> is not on the freestanding allowlist")
                continue
            if not FLIGHT_PROJECT.match(name):
                problems.append(f'{where}: "{name}" is not a flight header (core, fixed_point, narrow_div, equations, hal)')
                continue
            for d in SEARCH:
                cand = os.path.join(d, name)
                if os.path.exists(os.path.join(a.root, cand)):
                    todo.append(cand)
                    break
            else:
                problems.append(f'{where}: "{name}" not found under {SEARCH}')

    for p in problems:
        print(f"FLIGHT RULE VIOLATED: {p}")
    if problems:
        return 1
    print(f"check_includes: OK: {len(seen)} flight files, only freestanding standard headers and flight headers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
