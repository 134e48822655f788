"""Worst-case stack depth of the firmware cycle from GCC's -fcallgraph-info=su output: the deepest
path of static frames from each entry point through the call graph of its translation units, merged by
symbol (GCC names a node "file:symbol"; an inline function emitted by two units is one function).
Calls into libraries (libm's sqrt, libgcc) are listed, their frames are not in the graph.

Usage: stack_report.py GRAPH.ci [GRAPH.ci ...] --entries NAME [NAME ...]"""

import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "((?:[^"\\]|\\.)*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES = re.compile(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)")


def symbol(title):
    """The node's symbol without the "file:" prefix GCC gives every function a unit defines."""
    return title.split(":", 1)[1] if ":" in title else title


def parse(paths):
    """Frames (bytes, of the functions the units define), names, calls and the dynamic frames."""
    frames, names, calls, dynamic = {}, {}, {}, set()
    text = "\n".join(open(path, encoding="utf-8").read() for path in paths)
    for title, label in NODE.findall(text):
        title = symbol(title)
        names.setdefault(title, label.split("\\n")[0])
        match = BYTES.search(label)
        if not match:
            continue  # called here, defined elsewhere: a library function (memcpy, cosf, ...)
        if match.group(2) != "static":
            dynamic.add(title)  # no static bound
        frames[title] = max(frames.get(title, 0), int(match.group(1)))
    for source, target in EDGE.findall(text):
        source, target = symbol(source), symbol(target)
        # Complete-object constructors and destructors (C1, D1) are aliases of the base-object ones
        # (C2, D2) that carry the frame.
        for alias, body in (("C1E", "C2E"), ("D1E", "D2E")):
            if target not in frames and target.replace(alias, body) in frames:
                target = target.replace(alias, body)
        calls.setdefault(source, []).append(target)
    return frames, names, calls, dynamic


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


def main(paths, entries):
    frames, names, calls, dynamic = parse(paths)
    if dynamic:
        raise SystemExit(f"stack_report: dynamic stack frames: {sorted(names[n] for n in dynamic)}")
    external = sorted({t for ts in calls.values() for t in ts if t not in frames})
    memo = {}
    for entry in entries:
        if entry not in names:
            raise SystemExit(f"stack_report: entry point {entry} not found in {' '.join(paths)}")
        print(f"  {entry}: {deepest(entry, frames, calls, memo, set())} bytes worst-case stack")
    print(f"  library calls not counted: {', '.join(external) if external else 'none'}")


if __name__ == "__main__":
    args = sys.argv[1:]
    if "--entries" not in args:
        raise SystemExit(__doc__)
    split = args.index("--entries")
    main(args[:split], args[split + 1 :])
