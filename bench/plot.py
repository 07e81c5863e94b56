#!/usr/bin/env python3
"""Hand-written SVG plots of the trade study (standard library only).

    python3 bench/plot.py docs/tradeoffs.csv docs/scaling.csv docs/img [docs/tradeoffs.md]

pareto.svg: combined error against cost (microseconds per particle per unit of
simulated time), one marker per row, coloured by build, Pareto front joined.
scaling.svg: particle-steps per second against particle count (log-log).
With a fourth argument, both CSV files are written as markdown tables between the
table markers of that document.
"""

import csv
import math
import sys

COLOURS = {"f64": "#1f77b4", "f32": "#d62728", "f32+micromath": "#2ca02c"}
W, H = 760, 520
L, R, T, B = 80, 200, 40, 60


def combined(r):
    """The error of a row: the worst of the resolved exact-answer checks (the kT > 0
    profile is left out: in the short runs its statistical error is as large as
    its value)."""
    return max(
        float(r["rpf0"]),
        abs(float(r["dT"])),
        abs(float(r["drift"])),
    )


def cost(r):
    """Microseconds per particle per unit of simulated time."""
    return 1e6 / float(r["ptus"])


def tag(r):
    parts = []
    if r["normals"] != "ziggurat":
        parts.append(r["normals"])
    if r["noise"] != "espanol-revenga":
        parts.append(r["noise"])
    if r["kernel"] != "lucy" or r["support"] != "2.7":
        parts.append(f'{r["kernel"]} {r["support"]}')
    if r["dt_frac"] != "0.5":
        parts.append(f'dt {r["dt_frac"]}')
    return ", ".join(parts) if parts else "baseline"


class Axes:
    def __init__(self, xs, ys):
        self.x0 = math.floor(math.log10(min(xs)) * 2) / 2
        self.x1 = math.ceil(math.log10(max(xs)) * 2) / 2
        self.y0 = math.floor(math.log10(min(ys)))
        self.y1 = math.ceil(math.log10(max(ys)))
        if self.x1 <= self.x0:
            self.x1 = self.x0 + 1
        if self.y1 <= self.y0:
            self.y1 = self.y0 + 1

    def px(self, x):
        f = (math.log10(x) - self.x0) / (self.x1 - self.x0)
        return L + f * (W - L - R)

    def py(self, y):
        f = (math.log10(y) - self.y0) / (self.y1 - self.y0)
        return H - B - f * (H - T - B)

    def frame(self, out, xlabel, ylabel, title):
        out.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="#333"/>')
        k = math.ceil(self.x0)
        while k <= self.x1:
            x = self.px(10**k)
            out.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{H - B}" stroke="#ddd"/>')
            out.append(f'<text x="{x:.1f}" y="{H - B + 18}" text-anchor="middle">1e{k}</text>')
            k += 1
        for k in range(int(self.y0), int(self.y1) + 1):
            y = self.py(10**k)
            out.append(f'<line x1="{L}" y1="{y:.1f}" x2="{W - R}" y2="{y:.1f}" stroke="#ddd"/>')
            out.append(f'<text x="{L - 6}" y="{y + 4:.1f}" text-anchor="end">1e{k}</text>')
        out.append(f'<text x="{(L + W - R) / 2}" y="{H - 15}" text-anchor="middle">{xlabel}</text>')
        out.append(
            f'<text x="18" y="{(T + H - B) / 2}" text-anchor="middle" '
            f'transform="rotate(-90 18 {(T + H - B) / 2})">{ylabel}</text>'
        )
        out.append(f'<text x="{L}" y="{T - 14}" font-weight="bold">{title}</text>')


def svg(out):
    head = (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
        f'viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="11">'
        f'<rect width="{W}" height="{H}" fill="white"/>'
    )
    return head + "\n".join(out) + "</svg>\n"


def pareto(rows, path):
    xs = [cost(r) for r in rows]
    ys = [max(combined(r), 1e-6) for r in rows]
    ax = Axes(xs, ys)
    out = []
    ax.frame(
        out,
        "cost: microseconds per particle per unit of simulated time (log)",
        "error: worst of rpf kT=0, |T/T0-1|, |energy drift| (log)",
        "sdpd speed against accuracy",
    )
    pts = sorted(zip(xs, ys, rows), key=lambda p: (p[0], p[1]))
    front, best = [], float("inf")
    for x, y, r in pts:
        if y < best:
            front.append((x, y))
            best = y
    d = " ".join(f"{ax.px(x):.1f},{ax.py(y):.1f}" for x, y in front)
    out.append(f'<polyline points="{d}" fill="none" stroke="#999" stroke-dasharray="4 3"/>')
    for x, y, r in pts:
        c = COLOURS.get(r["build"], "#000")
        out.append(f'<circle cx="{ax.px(x):.1f}" cy="{ax.py(y):.1f}" r="4" fill="{c}" fill-opacity="0.75">'
                   f'<title>{r["build"]}: {tag(r)}</title></circle>')
        if (x, y) in front:
            out.append(f'<text x="{ax.px(x) + 6:.1f}" y="{ax.py(y) - 5:.1f}" font-size="9">{tag(r)}</text>')
    for i, (name, c) in enumerate(COLOURS.items()):
        y = T + 20 + 18 * i
        out.append(f'<circle cx="{W - R + 20}" cy="{y}" r="5" fill="{c}"/>')
        out.append(f'<text x="{W - R + 30}" y="{y + 4}">{name}</text>')
    out.append(f'<text x="{W - R + 14}" y="{T + 86}" fill="#666">dashed: Pareto front</text>')
    with open(path, "w") as f:
        f.write(svg(out))


def scaling(rows, path):
    xs = [float(r["particles"]) for r in rows]
    ys = [float(r["psps"]) for r in rows]
    ax = Axes(xs, ys)
    out = []
    ax.frame(out, "particles (log)", "particle-steps per second (log)",
             "cost against particle count (3D fluid, Lucy h = 2.7, noise on)")
    for name, c in COLOURS.items():
        pts = [(x, y) for x, y, r in zip(xs, ys, rows) if r["build"] == name]
        if not pts:
            continue
        d = " ".join(f"{ax.px(x):.1f},{ax.py(y):.1f}" for x, y in pts)
        out.append(f'<polyline points="{d}" fill="none" stroke="{c}"/>')
        for x, y in pts:
            out.append(f'<circle cx="{ax.px(x):.1f}" cy="{ax.py(y):.1f}" r="4" fill="{c}">'
                       f'<title>{name}: {x:.0f} particles, {y:.0f} particle-steps/s</title></circle>')
    for i, (name, c) in enumerate(COLOURS.items()):
        y = T + 20 + 18 * i
        out.append(f'<circle cx="{W - R + 20}" cy="{y}" r="5" fill="{c}"/>')
        out.append(f'<text x="{W - R + 30}" y="{y + 4}">{name}</text>')
    out.append(f'<text x="{W - R + 14}" y="{T + 86}" fill="#666">flat line = linear cost</text>')
    with open(path, "w") as f:
        f.write(svg(out))


def table(rows, srows):
    """Markdown tables of both CSV files."""
    lines = [
        "| build | normals | noise | kernel h | dt/limit | dt | particle-steps/s | "
        "us per particle per time unit | B/part | rpf kT=0 (eta) | (eta_eff) | "
        "rpf kT>0 | +- | T/T0-1 | +- | density ratio | energy drift |",
        "|" + "---|" * 17,
    ]
    for r in rows:
        lines.append(
            f'| {r["build"]} | {r["normals"]} | {r["noise"]} | {r["kernel"]} {r["support"]} | '
            f'{r["dt_frac"]} | {float(r["dt"]):.4f} | {float(r["psps"]):.0f} | {cost(r):.0f} | '
            f'{r["bytes"]} | {float(r["rpf0"]):.4f} | {float(r["rpf0_eff"]):.4f} | '
            f'{float(r["rpft"]):.4f} | {float(r["rpft_se"]):.4f} | {float(r["dT"]):+.4f} | '
            f'{float(r["dT_se"]):.4f} | {float(r["dens"]):.2f} | {float(r["drift"]):+.1e} |'
        )
    lines += ["", "| build | particles | steps | seconds | particle-steps/s | B/part |", "|---|---|---|---|---|---|"]
    for r in srows:
        lines.append(
            f'| {r["build"]} | {r["particles"]} | {r["steps"]} | {r["seconds"]} | {r["psps"]} | {r["bytes"]} |'
        )
    return "\n".join(lines)


def splice(path, text):
    """Replace the text between the table markers of a markdown file."""
    start, end = "<!-- table: generated by bench/plot.py -->", "<!-- /table -->"
    with open(path) as f:
        doc = f.read()
    a, b = doc.find(start), doc.find(end)
    if a < 0 or b < a:
        print(f"{path}: no table markers, table not written", file=sys.stderr)
        return
    doc = doc[: a + len(start)] + "\n" + text + "\n" + doc[b:]
    with open(path, "w") as f:
        f.write(doc)


def main():
    if len(sys.argv) not in (4, 5):
        print("usage: plot.py TRADEOFFS.csv SCALING.csv OUTDIR [DOC.md]", file=sys.stderr)
        sys.exit(2)
    with open(sys.argv[1]) as f:
        rows = list(csv.DictReader(f))
    with open(sys.argv[2]) as f:
        srows = list(csv.DictReader(f))
    pareto(rows, f"{sys.argv[3]}/pareto.svg")
    scaling(srows, f"{sys.argv[3]}/scaling.svg")
    if len(sys.argv) == 5:
        splice(sys.argv[4], table(rows, srows))


if __name__ == "__main__":
    main()
