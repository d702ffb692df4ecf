#!/usr/bin/env python3
"""Flight rule: every loop has a fixed bound.

Usage: check_loops.py --root DIR [FILE[@NAMESPACE] ...]   (default: the flight sources)

In flight code (flight_sources.py) this lint forbids `while`, `do` and `goto`, range-for (its
bound is not visible in the text) and `for(;;)`, and requires every for-loop to be
    for (T i = START; i < BOUND; ++i)        (or <=, i++, i += STEP)
where BOUND is built only from literals, constexpr constants (declared constexpr in a flight
file), template parameters and sizeof; the loop variable must not be written in the body.
Exit status 0 when every loop is bounded, 1 otherwise.
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flight_sources as fs  # noqa: E402

TYPE_WORDS = {"std", "uint8_t", "uint16_t", "uint32_t", "uint64_t", "int8_t", "int16_t", "int32_t", "int64_t",
              "size_t", "ptrdiff_t", "int", "unsigned", "long", "short", "char", "signed", "const", "auto",
              "static_cast", "sizeof"}


def balanced(text, open_at):
    """Index just past the bracket matching text[open_at] ('(' or '{')."""
    pairs = {"(": ")", "{": "}", "[": "]"}
    close = pairs[text[open_at]]
    depth, i = 0, open_at
    while i < len(text):
        if text[i] == text[open_at]:
            depth += 1
        elif text[i] == close:
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    return len(text)


def split_top(s, sep, brackets="([{"):
    closing = {"(": ")", "[": "]", "{": "}", "<": ">"}
    closers = "".join(closing[b] for b in brackets)
    parts, depth, cur = [], 0, []
    for c in s:
        if c in brackets:
            depth += 1
        elif c in closers:
            depth -= 1
        if c == sep and depth == 0:
            parts.append("".join(cur))
            cur = []
        else:
            cur.append(c)
    parts.append("".join(cur))
    return parts


def bound_ok(expr, constants, tparams):
    expr = expr.strip()
    if not expr:
        return False, "empty bound"
    if re.search(r"\.|->|\[", expr):
        return False, f"bound '{expr}' reads an object at run time"
    for m in re.finditer(r"[A-Za-z_]\w*", expr):
        word = m.group(0)
        after = expr[m.end():].lstrip()
        if after.startswith("::"):
            continue  # namespace or class qualifier
        if word in TYPE_WORDS or word in constants or word in tparams:
            continue
        if re.fullmatch(r"[0-9]+[uUlL]*", word):
            continue
        if after.startswith("("):
            return False, f"bound '{expr}' calls {word}()"
        return False, f"bound '{expr}': '{word}' is not a compile-time constant or template parameter"
    return True, ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", required=True)
    ap.add_argument("files", nargs="*")
    a = ap.parse_args()
    specs = a.files or fs.flight_files(a.root)
    loaded = [fs.load(a.root, s) for s in specs]

    constants = set()
    for _, _, text, (b, e) in loaded:
        for m in re.finditer(r"\bconstexpr\b[^;=(){}]*?\b([A-Za-z_]\w*)\s*(=|\{)", text):
            constants.add(m.group(1))
        for m in re.finditer(r"\benum\s+(?:class\s+)?\w*\s*(?::\s*[\w:]+\s*)?\{([^}]*)\}", text):
            constants.update(re.findall(r"\b([A-Za-z_]\w*)\s*(?:=|,|$)", m.group(1)))

    problems, loops = [], 0
    for path, _, text, (b, e) in loaded:
        region = text[b:e]
        tparams = set()
        for m in re.finditer(r"\btemplate\s*<([^>]*)>", text):
            for p in split_top(m.group(1), ",", "([{<"):
                pm = re.search(r"([A-Za-z_]\w*)\s*(?:=.*)?$", p.strip())
                if pm:
                    tparams.add(pm.group(1))
        for kw in ("while", "do", "goto"):
            for m in re.finditer(r"\b" + kw + r"\b", region):
                problems.append(f"{path}:{fs.line_of(text, b + m.start())}: '{kw}' is forbidden in flight code "
                                f"(use a for-loop with a constant bound)")
        for m in re.finditer(r"\bfor\s*\(", region):
            loops += 1
            start = b + m.end() - 1
            end = balanced(text, start)
            head = text[start + 1:end - 1]
            where = f"{path}:{fs.line_of(text, start)}"
            parts = split_top(head, ";")
            if len(parts) != 3:
                problems.append(f"{where}: range-for or malformed for: its bound is not visible")
                continue
            init, cond, incr = (p.strip() for p in parts)
            vm = re.search(r"([A-Za-z_]\w*)\s*(?:=|\{)", init)
            if not vm or not cond:
                problems.append(f"{where}: for-loop without a loop variable and condition (for(;;)?)")
                continue
            var = vm.group(1)
            cm = re.fullmatch(r"\s*" + re.escape(var) + r"\s*(<=|<)\s*(.+)", cond, re.S)
            if not cm:
                cm2 = re.fullmatch(r"\s*(.+?)\s*(>=|>)\s*" + re.escape(var) + r"\s*", cond, re.S)
                if not cm2:
                    problems.append(f"{where}: condition '{cond}' is not '{var} < BOUND' or '{var} <= BOUND'")
                    continue
                bound = cm2.group(1)
            else:
                bound = cm.group(2)
            ok, why = bound_ok(bound, constants, tparams)
            if not ok:
                problems.append(f"{where}: {why}")
            if not re.fullmatch(r"(\+\+\s*" + re.escape(var) + r"|" + re.escape(var) + r"\s*\+\+|"
                                + re.escape(var) + r"\s*\+=\s*[\w:]+)", incr):
                problems.append(f"{where}: increment '{incr}' is not ++{var}, {var}++ or {var} += STEP")
            # body: a block or one statement
            k = end
            while k < len(text) and text[k].isspace():
                k += 1
            body_end = balanced(text, k) if k < len(text) and text[k] == "{" else text.find(";", k) + 1
            body = text[k:body_end]
            if re.search(r"(?<![\w.>])" + re.escape(var) + r"\s*(=(?!=)|\+=|-=|\*=|/=|<<=|>>=|\+\+|--)", body) or \
                    re.search(r"(\+\+|--)\s*" + re.escape(var) + r"\b", body):
                problems.append(f"{where}: loop variable '{var}' is written in the loop body")

    for p in problems:
        print(f"FLIGHT RULE VIOLATED: {p}")
    if problems:
        return 1
    print(f"check_loops: OK: {loops} for-loops in {len(loaded)} flight sources, all with constant bounds; "
          f"no while/do/goto")
    return 0


if __name__ == "__main__":
    sys.exit(main())
