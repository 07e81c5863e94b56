#!/usr/bin/env python3
"""The chain-model scan as a Markdown table, from chain-model-scan.sh's scan.json.

    examples/paper/scan-table.py runs/chain-model-scan/scan.json

One row per bond (R0, K = k R0^2/kT): the N = 20 chain's bond statistics over its
10^5 steps (or up to the step where a bond reached R0), its swelling over the
ideal chain of the same bonds, the N = 5 chain's swelling, and the verdict of the
criterion of docs/paper.md. Standard library only.
"""
import json
import re
import sys


def fmt(e, digits=3):
    if not e or e.get("value") is None:
        return "n/a"
    v, err = e["value"], e.get("err")
    return f"{v:.{digits}f} ± {err:.{digits}f}" if err is not None else f"{v:.{digits}f}"


def main():
    r = json.load(open(sys.argv[1]))
    rows = {}
    for t in r["traces"]:
        m = re.search(r"r([0-9.]+)-k([0-9.]+)-n([0-9]+)\.mcap", t["path"])
        if not m:
            continue
        r0, kk, n = float(m.group(1)), float(m.group(2)), int(m.group(3))
        rows.setdefault((r0, kk), {})[n] = t
    print("| R0 | K | k | N = 20: run | mean b | rms b | largest b / R0 | share > 0.9 R0 "
          "| <Rg^2> | swelling N = 20 | swelling N = 5 | criterion 1 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (r0, kk) in sorted(rows):
        t20, t5 = rows[(r0, kk)].get(20), rows[(r0, kk)].get(5)
        if not t20:
            continue
        c = t20["chain"]
        b = c.get("bonds") or {}
        failed = t20["status"] != "completed"
        run = (f"failed at step {t20['steps'][1]} (bond at R0)" if failed
               else f"{t20['steps'][1]} steps")
        largest = b.get("max_run", float("nan")) / r0
        ok = (not failed) and largest < 0.9
        sw5 = "n/a"
        if t5 and t5["status"] == "completed":
            sw5 = fmt(t5["chain"].get("swelling"), 2)
        if failed:
            # Too short to measure anything but the start: only the verdict.
            print(f"| {r0} | {kk:g} | {kk / r0 ** 2:.4g} | {run} | | | 1 | | | | {sw5} | fail |")
            continue
        print(f"| {r0} | {kk:g} | {kk / r0 ** 2:.4g} | {run} | {fmt(b.get('mean'))} "
              f"| {fmt(b.get('rms'))} | {largest:.3f} | {100 * b.get('beyond_0_9_r0', 0):.2f}% "
              f"| {fmt(c.get('rg2'), 2)} | {fmt(c.get('swelling'), 2)} | {sw5} "
              f"| {'pass' if ok else 'fail'} |")


if __name__ == "__main__":
    main()
