"""Compare a walled Couette flow of sdpd and of LAMMPS on one exported scene (kT ~ 0).

    python lammps_couette.py SCENE.toml SDPD.mcap LABEL=profiles.txt [LABEL=profiles.txt ...]

The bottom wall rests, the top one moves at u_hi; both codes start from rest. Over the
last quarter of the run (from 6.4 decay times H_eff^2/(pi^2 nu) of the slowest mode,
H_eff the gap with the slip):

- per fluid slab (centre between walls.lo and walls.hi), the time-averaged v_x of LAMMPS
  against sdpd's within 0.5% of u_hi: at kT ~ 0 both runs are deterministic and
  integrate alike (time.lambda = 1); what differs is the density (LAMMPS's continuity
  equation for fluid and wall particles, sdpd's summation, 0.1% apart), which moves the
  profile by about that fraction (docs/lammps.md);
- the slope of a least-squares line through the fluid slabs, LAMMPS against sdpd, within
  0.5%; it sets the effective gap u_hi/slope, whose excess over walls.hi - walls.lo is
  twice the slip length (docs/model.md 6.5: about 0.6 dx without the velocity
  extrapolation). Yardstick: each code's slip between 0.3 and 0.9 dx.
"""

import sys

from lammps_chunks import read_chunks, sdpd_profiles

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib


def lammps_profiles(path):
    return [(s, c["Coord1"], c["vx"]) for s, c in read_chunks(path, "Coord1", "vx")]


def fluid_mean(blocks, start, lo, hi):
    use = [b for b in blocks if b[0] >= start]
    ys = use[0][1]
    keep = [k for k, y in enumerate(ys) if lo < y < hi]
    return [ys[k] for k in keep], [sum(b[2][k] for b in use) / len(use) for k in keep], len(use)


def slope(x, y):
    mx, my = sum(x) / len(x), sum(y) / len(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)


def main():
    scene = tomllib.load(open(sys.argv[1], "rb"))
    runs = [a.split("=", 1) for a in sys.argv[3:]]
    w = scene["walls"]
    lo, hi, du = w["lo"], w["hi"], w["u_hi"] - w["u_lo"]
    dx = scene["box"]["dx"]
    start = scene["steps"] * 3 // 4
    ys, s_v, n = fluid_mean(sdpd_profiles(sys.argv[2]), start, lo, hi)
    s_slope = slope(ys, s_v)
    s_slip = (du / s_slope - (hi - lo)) / 2 / dx
    print(f"   window: steps >= {start} ({n} sdpd profiles), {len(ys)} fluid slabs; wall speed {du}")
    print(f"   sdpd  : slope = {s_slope:.6f}, effective gap = {du / s_slope:.4f}, slip = {s_slip:.4f} dx")
    ok = 0.3 <= s_slip <= 0.9
    for label, path in runs:
        ly, l_v, _ = fluid_mean(lammps_profiles(path), start, lo, hi)
        if [round(y, 6) for y in ly] != [round(y, 6) for y in ys]:
            print(f"   FAIL: {label}'s slabs {ly} are not sdpd's {ys}")
            ok = False
            continue
        l_slope = slope(ys, l_v)
        l_slip = (du / l_slope - (hi - lo)) / 2 / dx
        worst = max(abs(a - b) for a, b in zip(l_v, s_v)) / abs(du)
        print(f"   {label}: slope = {l_slope:.6f} ({l_slope / s_slope:.5f} of sdpd's), slip = {l_slip:.4f} dx,"
              f" worst slab |v_lammps - v_sdpd| = {worst:.2e} u_hi")
        print("      y      sdpd       " + label)
        for y, a, b in zip(ys, s_v, l_v):
            print(f"   {y:6.2f} {a:9.6f} {b:9.6f}")
        ok &= worst <= 0.005 and abs(l_slope / s_slope - 1) <= 0.005 and 0.3 <= l_slip <= 0.9
    if not ok:
        print("   FAIL: tolerances are in the docstring of tests/ci/lammps_couette.py")
        sys.exit(1)
    print("   Couette profiles agree")


main()
