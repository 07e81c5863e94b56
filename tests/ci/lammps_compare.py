"""Compare time-averaged velocity profiles of sdpd and LAMMPS runs of one exported scene.

    python lammps_compare.py SCENE.toml SDPD.mcap LABEL=profiles.txt [LABEL=profiles.txt ...]

sdpd's profiles come from the trace's /profiles channel, LAMMPS's from the fix ave/chunk
file the export writes (one block of instantaneous slab averages per sample). Both are
taken in the centre-of-mass frame (see com_frame), averaged over the samples from step `start` on (8 start-up times tau_1 = L^2/(4 pi^2 nu)),
with the standard error of each slab mean from 5 consecutive blocks.

Tolerance per slab, derived in docs/lammps.md:
    |v_lammps - v_sdpd| <= 4 sqrt(se_lammps^2 + se_sdpd^2) + (2 |delta| + 0.02) v_max
with delta = <rho_lammps>/<rho_sdpd> - 1 the relative difference of the mean densities
(LAMMPS integrates the continuity equation, sdpd sums; the effective viscosity goes as
eta (n/<d>)^2, so the flow scales as <d>^2), and 0.02 v_max for the integrators'
O(dt) differences in the density each code feeds the forces. The Newtonian yardstick:
each code's profile amplitude (least squares onto the exact slab averages of
v_x = (rho g / 2 eta_eff) y (L/2 - y), eta_eff = eta (n/<d>)^2) within 10% of 1 (the
kernel smooths the two kinks of the profile over h).
"""

import json
import math
import sys

from mcap.reader import make_reader

from lammps_chunks import read_chunks

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib


def com_frame(vx, count):
    """The slab velocities in the centre-of-mass frame: the body force sums to zero only
    when both halves hold the same number of particles, so the whole fluid random-walks
    along x; that Galilean mode differs from run to run and is not part of the profile."""
    vcm = sum(v * c for v, c in zip(vx, count)) / sum(count)
    return [v - vcm for v in vx]


def sdpd_profiles(path):
    blocks, dens = [], []
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(topics=["/profiles", "/observables"]):
            doc = json.loads(message.data)
            if channel.topic == "/profiles":
                blocks.append((doc["step"], doc["y"], com_frame(doc["vx"], doc["count"])))
            else:
                # The SPH summation density (`density` in traces before the rename).
                d = doc.get("summation_density", doc.get("density"))
                dens.append((doc["step"], d["mean"]))
    return blocks, dens


def lammps_profiles(path):
    chunks = read_chunks(path, "Coord1", "vx", "Ncount", "c_sdpd_rho")
    return [(s, c["Coord1"], com_frame(c["vx"], c["Ncount"]), c["c_sdpd_rho"]) for s, c in chunks]


def average(series, nblocks=5):
    """Mean of each column and its standard error from nblocks consecutive blocks."""
    n = len(series)
    m = len(series[0])
    mean = [sum(s[k] for s in series) / n for k in range(m)]
    size = n // nblocks
    bm = [[sum(s[k] for s in series[b * size:(b + 1) * size]) / size for k in range(m)] for b in range(nblocks)]
    se = [math.sqrt(sum((b[k] - sum(x[k] for x in bm) / nblocks) ** 2 for b in bm) / (nblocks - 1) / nblocks)
          for k in range(m)]
    return mean, se


def main():
    scene = tomllib.load(open(sys.argv[1], "rb"))
    trace = sys.argv[2]
    runs = [a.split("=", 1) for a in sys.argv[3:]]
    dx = scene["box"]["dx"]
    n = scene["box"]["n"]
    ly = n[1] * dx
    eta = scene["fluid"]["eta"]
    rho0 = scene["eos"]["rho0"]
    g = scene["body"]["g"]
    mass = scene["particles"]["masses"][0]
    nu = eta / rho0
    tau1 = ly * ly / (4 * math.pi ** 2 * nu)
    dt = scene["time"]["dt"]
    start = int(math.ceil(8 * tau1 / dt))
    numb = 1 / dx ** 3  # lattice number density

    sb, sd = sdpd_profiles(trace)
    ys = sb[0][1]
    s_series = [v for step, _, v in sb if step >= start]
    s_mean, s_se = average(s_series)
    d_sdpd = sum(d for step, d in sd if step >= start) / len([1 for step, _ in sd if step >= start])
    rho_sdpd = mass * d_sdpd

    # Exact slab averages of the Newtonian profile (unit amplitude shape times prefactor).
    w = ly / len(ys)

    def newton(y):
        yy = y % ly
        s = 1.0 if yy < ly / 2 else -1.0
        yy = yy if yy < ly / 2 else yy - ly / 2
        return s * yy * (ly / 2 - yy)

    def slab_avg(y0):
        k = 200
        return sum(newton(y0 - w / 2 + (i + 0.5) * w / k) for i in range(k)) / k

    shape = [slab_avg(y) for y in ys]
    eta_eff = eta * (numb / d_sdpd) ** 2
    pref = rho_sdpd * g / (2 * eta_eff)
    vmax = rho_sdpd * g * ly * ly / (32 * eta_eff)

    def amplitude(v):
        return sum(a * b for a, b in zip(v, shape)) / sum(b * b for b in shape) / pref

    print(f"   window: steps >= {start} (8 tau_1, tau_1 = {tau1:.3f}), {len(s_series)} sdpd samples;"
          f" v_max (Newtonian, eta_eff = {eta_eff:.4f}) = {vmax:.4f}")
    print(f"   sdpd  : <rho> = {rho_sdpd:.5f}, amplitude / Newtonian = {amplitude(s_mean):.4f}")
    ok = True
    a_s = amplitude(s_mean)
    if abs(a_s - 1) > 0.10:
        print(f"   FAIL: sdpd's amplitude {a_s:.4f} is more than 10% from the Newtonian profile")
        ok = False
    for label, path in runs:
        lb = lammps_profiles(path)
        l_series = [v for step, _, v, _ in lb if step >= start]
        r_series = [r for step, _, _, r in lb if step >= start]
        l_mean, l_se = average(l_series)
        rho_l = sum(sum(r) / len(r) for r in r_series) / len(r_series)
        delta = rho_l / rho_sdpd - 1
        a_l = amplitude(l_mean)
        print(f"   {label}: <rho> = {rho_l:.5f} (delta = {delta:+.5f}), amplitude / Newtonian = {a_l:.4f},"
              f" ratio to sdpd {a_l / a_s:.4f}")
        if len(l_mean) != len(s_mean):
            print(f"   FAIL: {label} has {len(l_mean)} slabs, sdpd {len(s_mean)}")
            ok = False
            continue
        worst = 0.0
        print("      y        sdpd      +-       " + f"{label:<8} +-       diff     tol")
        for k, y in enumerate(ys):
            tol = 4 * math.hypot(l_se[k], s_se[k]) + (2 * abs(delta) + 0.02) * vmax
            diff = l_mean[k] - s_mean[k]
            worst = max(worst, abs(diff) / tol)
            flag = "" if abs(diff) <= tol else "  <- out"
            print(f"   {y:7.3f} {s_mean[k]:9.5f} {s_se[k]:7.5f} {l_mean[k]:9.5f} {l_se[k]:7.5f}"
                  f" {diff:+8.5f} {tol:7.5f}{flag}")
        print(f"   {label}: worst |diff| / tol = {worst:.3f}")
        if worst > 1:
            ok = False
        if abs(a_l - 1) > 0.10:
            print(f"   FAIL: {label}'s amplitude {a_l:.4f} is more than 10% from the Newtonian profile")
            ok = False
    if not ok:
        sys.exit(1)
    print("   profiles agree")


main()
