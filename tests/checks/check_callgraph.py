#!/usr/bin/env python3
"""Flight rule: no recursion, bounded stack. Reads GCC's -fcallgraph-info=su call graphs (.ci).

Usage: check_callgraph.py [--entry REGEX=BYTES ...] [--allow-external NAME ...] FILE.ci|FILE.o ...

  * builds the call graph of all given translation units (a .o argument means its .ci beside it);
  * fails on any cycle (recursion, direct or mutual), any indirect call (a function pointer or a
    virtual call: the graph cannot be followed), any frame of unbounded dynamic size (alloca,
    VLA), and any callee reachable from an entry point that is defined nowhere in the given
    units (unless --allow-external names it: memcpy and friends);
  * reports the worst-case stack of each entry point (the deepest path of static frames) and
    fails if it exceeds the entry's budget. Every --entry must match at least one function.
Exit status 0 when every rule holds, 1 otherwise.
"""
import argparse
import os
import re
import sys

NODE_RE = re.compile(r'^node:\s*\{\s*title:\s*"([^"]*)"\s*label:\s*"((?:[^"\\]|\\.)*)"(.*)\}\s*$')
EDGE_RE = re.compile(r'^edge:\s*\{\s*sourcename:\s*"([^"]*)"\s*targetname:\s*"([^"]*)"')
STACK_RE = re.compile(r'(\d+) bytes \(([a-z,]+)\)')
DEFAULT_EXTERNAL = {"memcpy", "memset", "memmove", "memcmp"}


def canonical(title, unit):
    """Node titles are mangled names, prefixed with 'file:' for some (comdat/local) symbols.
    Internal-linkage names stay unit-qualified; everything else is global."""
    name = title
    m = re.match(r'^(.*\.(?:c|cc|cpp|cxx|h|hpp)):(.+)$', title)
    if m:
        name = m.group(2)
    if "_GLOBAL__N_" in name or name.startswith("_ZL"):
        return unit + ":" + name
    return name


def parse(path):
    unit = os.path.basename(path)
    nodes, edges = {}, []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.strip()
            m = NODE_RE.match(line)
            if m:
                title, label, rest = m.groups()
                label = label.replace("\\n", "\n")
                key = canonical(title, unit)
                external = "ellipse" in rest
                st = STACK_RE.search(label)
                nodes.setdefault(key, []).append({
                    "name": label.split("\n")[0],
                    "where": label.split("\n")[1] if "\n" in label else "",
                    "external": external,
                    "stack": int(st.group(1)) if st else 0,
                    "kind": st.group(2) if st else "",
                    "unit": unit,
                })
                continue
            m = EDGE_RE.match(line)
            if m:
                edges.append((canonical(m.group(1), unit), canonical(m.group(2), unit)))
    return nodes, edges


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--entry", action="append", default=[], help="REGEX=BYTES on the demangled name")
    ap.add_argument("--allow-external", action="append", default=[])
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()

    defined, names, graph, problems = {}, {}, {}, []
    for f in a.files:
        ci = f[:-2] + ".ci" if f.endswith(".o") else (f[:-4] + ".ci" if f.endswith(".obj") else f)
        if not os.path.exists(ci):
            print(f"check_callgraph: missing call graph {ci} (built without -fcallgraph-info?)")
            return 1
        nodes, edges = parse(ci)
        for key, infos in nodes.items():
            for info in infos:
                names.setdefault(key, info["name"])
                if not info["external"]:
                    prev = defined.get(key)
                    if prev is None or info["stack"] > prev["stack"]:
                        defined[key] = info
        for s, t in edges:
            graph.setdefault(s, set()).add(t)

    allowed_ext = DEFAULT_EXTERNAL | set(a.allow_external)

    for key, info in defined.items():
        if info["kind"] == "dynamic":
            problems.append(f"unbounded dynamic stack frame (alloca/VLA): {info['name']} ({info['where']})")
    for s, targets in graph.items():
        if "__indirect_call" in targets:
            problems.append(f"indirect call (function pointer or virtual) in {names.get(s, s)}")

    # Tarjan's strongly connected components over the defined functions
    index, low, onstack, stack, sccs = {}, {}, set(), [], []
    counter = [0]

    def strongconnect(v):
        work = [(v, iter(sorted(graph.get(v, ()))))]
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        onstack.add(v)
        while work:
            node, it = work[-1]
            advanced = False
            for w in it:
                if w not in defined:
                    continue
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    onstack.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                    advanced = True
                    break
                if w in onstack:
                    low[node] = min(low[node], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    w = stack.pop()
                    onstack.discard(w)
                    comp.append(w)
                    if w == node:
                        break
                sccs.append(comp)

    for v in sorted(defined):
        if v not in index:
            strongconnect(v)
    for comp in sccs:
        if len(comp) > 1 or comp[0] in graph.get(comp[0], ()):
            members = " -> ".join(names.get(c, c) for c in comp)
            problems.append(f"recursion (call-graph cycle): {members}")

    # worst-case stack from each entry (the graph is acyclic once the rules above hold)
    memo = {}

    def worst(v, depth=0):
        if v in memo:
            return memo[v]
        if v not in defined or depth > 200:
            return (0, [])
        best = (0, [])
        for w in graph.get(v, ()):
            if w == "__indirect_call":
                continue
            if w not in defined:
                if names.get(w, w) not in allowed_ext and w not in allowed_ext:
                    problems.append(f"callee defined nowhere in the flight units: {names.get(w, w)} "
                                    f"(called from {names.get(v, v)})")
                continue
            if any(w in c and len(c) > 1 for c in sccs) or w == v:
                continue
            cand = worst(w, depth + 1)
            if cand[0] > best[0]:
                best = cand
        memo[v] = (defined[v]["stack"] + best[0], [v] + best[1])
        return memo[v]

    print(f"check_callgraph: {len(defined)} functions in {len(a.files)} units")
    for spec in a.entry:
        rx, _, budget = spec.rpartition("=")
        budget = int(budget)
        matched = [k for k, i in defined.items() if re.search(rx, i["name"])]
        if not matched:
            problems.append(f"entry point /{rx}/ matches no function (renamed? not instantiated?)")
            continue
        for k in sorted(matched, key=lambda k: defined[k]["name"]):
            total, path = worst(k)
            chain = " -> ".join(f"{defined[p]['name'].split('(')[0]}[{defined[p]['stack']}]" for p in path)
            verdict = "ok" if total <= budget else "OVER BUDGET"
            print(f"  worst-case stack {total:5d} B (budget {budget}) {verdict}: {chain}")
            if total > budget:
                problems.append(f"stack of {defined[k]['name']} is {total} B, budget {budget} B")

    for p in sorted(set(problems)):
        print(f"FLIGHT RULE VIOLATED: {p}")
    if problems:
        return 1
    print("check_callgraph: OK: no recursion, no indirect calls, bounded stack")
    return 0


if __name__ == "__main__":
    sys.exit(main())
