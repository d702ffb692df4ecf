"""Shared by the source-level flight checks: which files are flight code, and C++ text helpers."""
import os
import re

# Flight code: the core (headers and sources) and the integer twins of the model. A FILE@NS entry
# means only that namespace of the file is flight code (equations.hpp also holds the double forms).
FLIGHT_GLOBS = [
    ("include/rwtacho/core", (".hpp", ".h")),
    ("src/core", (".cpp", ".hpp", ".h")),
]
FLIGHT_PARTS = [
    "include/rwtacho/model/fixed_point.hpp",
    "include/rwtacho/model/narrow_div.hpp",
    "include/rwtacho/model/equations.hpp@rwtacho::model::fixed",
]


def flight_files(root):
    out = []
    for d, exts in FLIGHT_GLOBS:
        full = os.path.join(root, d)
        for name in sorted(os.listdir(full)):
            if name.endswith(exts):
                out.append(os.path.join(d, name))
    return out + FLIGHT_PARTS


def strip_comments_and_strings(text):
    """Replaces comments and string/char literals by spaces, keeping newlines (line numbers)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"' or c == "'":
            # raw strings are not used in flight code; a plain literal ends at the unescaped quote
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * max(0, j - i - 2) + (c if j - i >= 2 else ""))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def namespace_region(text, ns):
    """(start, end) offsets of the body of `namespace NS {` in stripped text, or None."""
    m = re.search(r"\bnamespace\s+" + re.escape(ns) + r"\s*\{", text)
    if not m:
        return None
    depth, i = 1, m.end()
    while i < len(text) and depth:
        if text[i] == "{":
            depth += 1
        elif text[i] == "}":
            depth -= 1
        i += 1
    return (m.end(), i - 1)


def load(root, spec):
    """Returns (path, stripped text, region (start, end)) for a FILE or FILE@NS spec."""
    path, _, ns = spec.partition("@")
    with open(os.path.join(root, path), encoding="utf-8") as f:
        raw = f.read()
    text = strip_comments_and_strings(raw)
    region = (0, len(text))
    if ns:
        r = namespace_region(text, ns)
        if r is None:
            raise SystemExit(f"flight check: namespace {ns} not found in {path}")
        region = r
    return path, raw, text, region


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1
