#!/usr/bin/env python3
"""The table of each built-in scene's time step in docs/tradeoffs.md, against
`sdpd check`: the rows between the markers `<!-- dt-table -->` and
`<!-- /dt-table -->` must be the ones this script makes from `sdpd scenes` and
`sdpd check SCENE` (every scene, its dt, its binding limit, dt over it, and dt over
the measured stability edge), so the table cannot go stale.

    docs_dt_table.py SDPD [--write]    # check (exit 1 on a difference), or rewrite
"""
import re
import subprocess
import sys

DOC = "docs/tradeoffs.md"
BEGIN, END = "<!-- dt-table -->", "<!-- /dt-table -->"


def run(*argv):
    return subprocess.run(argv, capture_output=True, text=True, check=True).stdout


def rows(sdpd):
    out = ["| scene | dt | binding limit | dt / limit | dt / stability edge |", "|---|---|---|---:|---:|"]
    for line in run(sdpd, "scenes").splitlines():
        if not line.strip():
            continue
        s = line.split()[0]
        c = run(sdpd, "check", s)
        dt = re.search(r"^time step\s+(\S+)", c, re.M).group(1)
        b = re.search(r"^binding\s+(\S+) (\S+): dt is (\S+) of it", c, re.M)
        e = re.search(r"^stability\s.*up to (\d+) x it .*dt is (\S+) of that edge", c, re.M)
        edge = f"{e.group(2)} ({e.group(1)}x the limit)" if e else "not measured"
        out.append(f"| `{s}` | {dt} | {b.group(1)} {b.group(2)} | {b.group(3)} | {edge} |")
    return out


def main():
    sdpd, write = sys.argv[1], "--write" in sys.argv[2:]
    text = open(DOC).read()
    head, rest = text.split(BEGIN + "\n", 1)
    old, tail = rest.split(END, 1)
    new = "\n".join(rows(sdpd)) + "\n"
    if write:
        open(DOC, "w").write(head + BEGIN + "\n" + new + END + tail)
        return
    if old != new:
        sys.stderr.write(f"error: {DOC}'s time-step table differs from `sdpd check`:\n")
        for a, b in zip(old.splitlines(), new.splitlines()):
            if a != b:
                sys.stderr.write(f"  doc:   {a}\n  check: {b}\n")
        if len(old.splitlines()) != len(new.splitlines()):
            sys.stderr.write(f"  {len(old.splitlines())} rows in the doc, {len(new.splitlines())} from check\n")
        sys.stderr.write(f"  rewrite it with: python3 tests/ci/docs_dt_table.py SDPD --write\n")
        sys.exit(1)
    print(f"   {len(new.splitlines()) - 2} scenes' time steps agree with sdpd check")


if __name__ == "__main__":
    main()
