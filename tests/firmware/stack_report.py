"""Worst-case stack depth of the firmware cycle from GCC's -fcallgraph-info=su output: the deepest
path of static frames from each entry point through the call graph of the translation unit. Calls
into libraries (libm's sqrt, libgcc) are listed, their frames are not in the graph."""

import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "((?:[^"\\]|\\.)*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES = re.compile(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)")


def parse(path):
    text = open(path, encoding="utf-8").read()
    frames, names, calls = {}, {}, {}
    for title, label in NODE.findall(text):
        names[title] = label.split("\\n")[0]
        match = BYTES.search(label)
        frames[title] = int(match.group(1)) if match else None
        if match and match.group(2) != "static":
            frames[title] = None  # dynamic frame: no static bound
    for source, target in EDGE.findall(text):
        # Complete-object constructors and destructors (C1, D1) are aliases of the base-object ones
        # (C2, D2) that carry the frame.
        for alias, body in (("C1E", "C2E"), ("D1E", "D2E")):
            if target not in frames and target.replace(alias, body) in frames:
                target = target.replace(alias, body)
        calls.setdefault(source, []).append(target)
    return frames, names, calls


def deepest(node, frames, calls, memo, active):
    if node in memo:
        return memo[node]
    if node in active:
        raise SystemExit(f"stack_report: recursion through {node}: no static bound")
    active.add(node)
    own = frames.get(node) or 0
    below = max((deepest(c, frames, calls, memo, active) for c in calls.get(node, [])), default=0)
    active.discard(node)
    memo[node] = own + below
    return memo[node]


def main(path, *entries):
    frames, names, calls = parse(path)
    dynamic = [names[n] for n, f in frames.items() if f is None and n in names and "bytes" in names[n]]
    if dynamic:
        raise SystemExit(f"stack_report: dynamic stack frames: {dynamic}")
    external = sorted({names.get(t, t).split(":")[-1] for ts in calls.values() for t in ts if t not in frames})
    memo = {}
    for entry in entries:
        roots = [n for n in names if n == entry or n.endswith(":" + entry)]
        if not roots:
            raise SystemExit(f"stack_report: entry point {entry} not found in {path}")
        print(f"  {entry}: {deepest(roots[0], frames, calls, memo, set())} bytes worst-case stack")
    print(f"  library calls not counted: {', '.join(external) if external else 'none'}")


if __name__ == "__main__":
    main(*sys.argv[1:])
