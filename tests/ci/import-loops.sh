#!/usr/bin/env bash
# Import loops among the modules of a crate's source folder: every `use crate::...`
# and inline `crate::x::` path of every file is an edge from its module to module `x`
# (a file is a module; a folder with a `mod.rs` counts as one module; names that
# `lib.rs` re-exports count as the module they come from; `lib.rs` and `main.rs`
# are the root, not a layer). Comments are ignored, `#[cfg(test)]` code is not.
#
#   bash tests/ci/import-loops.sh core/src             # exit 1 on any loop
#   bash tests/ci/import-loops.sh --report host/src    # print the loops, exit 0
#
# Each loop is printed as one strongly connected set of modules and one cycle
# through it, with the file and line of each edge.
set -euo pipefail
cd "$(dirname "$0")/../.."

report=0
if [ "${1:-}" = "--report" ]; then
  report=1
  shift
fi
[ $# -ge 1 ] || { echo "usage: $0 [--report] SRC_DIR..." >&2; exit 2; }

status=0
for dir in "$@"; do
  python3 - "$dir" <<'EOF' || status=1
import os, re, sys

src = sys.argv[1].rstrip("/")
ROOTS = {"lib.rs", "main.rs"}

def module_of(path):
    """The module a file belongs to: its top folder, or its own stem."""
    rel = os.path.relpath(path, src)
    parts = rel.split(os.sep)
    return parts[0] if len(parts) > 1 else parts[0][:-3]

def strip(text):
    """Text without string literals and comments (line and block)."""
    text = re.sub(r'r#*"(?s:.*?)"#*', '""', text)
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    text = re.sub(r"/\*(?s:.*?)\*/", lambda m: "\n" * m.group(0).count("\n"), text)
    return re.sub(r"//[^\n]*", "", text)

def use_paths(tree, prefix=()):
    """Flatten a use tree (`a::{b, c::{d, e}}`) into paths."""
    out, depth, cur = [], 0, ""
    items = []
    for ch in tree:
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        if ch == "," and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += ch
    items.append(cur)
    for item in items:
        item = item.strip()
        if not item:
            continue
        m = re.match(r"^((?:[A-Za-z_][A-Za-z0-9_]*\s*::\s*)*)\{(.*)\}$", item, re.S)
        if m:
            head = tuple(s.strip() for s in m.group(1).split("::") if s.strip())
            out += use_paths(m.group(2), prefix + head)
        else:
            item = re.split(r"\s+as\s+", item)[0]
            out.append(prefix + tuple(s.strip() for s in item.split("::") if s.strip()))
    return out

files = []
for root, _, names in os.walk(src):
    for n in sorted(names):
        if n.endswith(".rs"):
            files.append(os.path.join(root, n))
files.sort()
modules = {module_of(f) for f in files if os.path.relpath(f, src) not in ROOTS}

# Names the root re-exports: `pub use a::{B, C};` makes `crate::B` mean module `a`.
reexport = {}
for r in ROOTS:
    p = os.path.join(src, r)
    if os.path.exists(p):
        for m in re.finditer(r"pub\s+use\s+([^;]+);", strip(open(p).read())):
            for path in use_paths(m.group(1)):
                if len(path) >= 2 and path[0] in modules:
                    reexport[path[-1]] = path[0]

edges = {}  # (from, to) -> "file:line"
for f in files:
    if os.path.relpath(f, src) in ROOTS:
        continue
    me = module_of(f)
    text = strip(open(f).read())
    def add(first, pos):
        to = first if first in modules else reexport.get(first)
        if to and to != me:
            line = text.count("\n", 0, pos) + 1
            edges.setdefault((me, to), f"{f}:{line}")
    for m in re.finditer(r"\buse\s+crate\s*::\s*([^;]+);", text):
        for path in use_paths(m.group(1)):
            if path:
                add(path[0], m.start())
    for m in re.finditer(r"\bcrate\s*::\s*([A-Za-z_][A-Za-z0-9_]*)", text):
        add(m.group(1), m.start())

graph = {m: sorted({b for (a, b) in edges if a == m}) for m in modules}

# Tarjan's strongly connected components.
index, low, stack, on, sccs, counter = {}, {}, [], set(), [], [0]
def visit(v):
    index[v] = low[v] = counter[0]
    counter[0] += 1
    stack.append(v)
    on.add(v)
    for w in graph[v]:
        if w not in index:
            visit(w)
            low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop()
            on.discard(w)
            comp.append(w)
            if w == v:
                break
        if len(comp) > 1:
            sccs.append(sorted(comp))
sys.setrecursionlimit(10000)
for v in sorted(modules):
    if v not in index:
        visit(v)

def cycle(comp):
    """A shortest cycle through the first module of `comp`, within `comp`."""
    start, inside = comp[0], set(comp)
    prev, queue = {start: None}, [start]
    while queue:
        v = queue.pop(0)
        for w in graph[v]:
            if w == start:
                path = [v]
                while prev[path[-1]] is not None:
                    path.append(prev[path[-1]])
                return list(reversed(path)) + [start]
            if w in inside and w not in prev:
                prev[w] = v
                queue.append(w)
    return [start]

if not sccs:
    print(f"{src}: no import loops among {len(modules)} modules")
    sys.exit(0)
print(f"{src}: {len(sccs)} import loop(s)")
for comp in sccs:
    print("  loop among: " + ", ".join(comp))
    c = cycle(comp)
    for a, b in zip(c, c[1:]):
        print(f"    {a} -> {b}   ({edges[(a, b)]})")
sys.exit(1)
EOF
done
if [ "$report" = 1 ]; then
  exit 0
fi
exit "$status"
