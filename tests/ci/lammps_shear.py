"""Compare a Lees-Edwards shear run of sdpd and of LAMMPS on one exported scene (kT ~ 0).

    python lammps_shear.py SCENE.toml SDPD.mcap SDPD-ANALYZE.json LABEL=DIR [LABEL=DIR ...]

DIR is an exported folder after its LAMMPS run (profiles.txt, stress.txt). Compared, per
LAMMPS run, with the tolerances docs/lammps.md justifies from the measured numbers:

- the steady profile's slope (least squares of the time-averaged slab v_x against y over
  the second half of the run) in each code against the imposed gamma_dot, within 1%;
- the viscosity from the start-up: from rest, the deviation from the steady line decays
  mode by mode, its slowest mode sin(2 pi y/Ly) as exp(-nu k^2 t), k = 2 pi/Ly. The rate
  fitted to the projection of each profile onto that mode, from 1 to 5 tau_1
  (tau_1 = 1/(nu k^2)), gives eta = rho rate/k^2 for either code; LAMMPS's within 2% of
  sdpd's. Yardstick: sdpd's within 10% of its own Irving-Kirkwood
  eta = <tau_xy>/gamma_dot (`sdpd analyze`'s shear_viscosity); the SPH viscous operator
  is softer at k h = 1.4 than at k = 0 (4% by the continuum integral over the Lucy
  kernel, 8% measured on the lattice);
- LAMMPS's pxy from `compute pressure NULL virial` (stress.txt) is sum x f_y / V, not the
  shear stress: the friction of sdpd/taitwater/isothermal (as sdpd's) is not central, so
  its virial is not symmetric; for F ~ v_ij + e (e . v_ij) in simple shear the angular
  averages give sum x f_y = (1/15)/(6/15) of the momentum flux sum y f_x = eta gamma_dot V.
  So -pxy/(gamma_dot eta_IK) must be 1/6 within 5%: the LAMMPS stress of the boundary
  pairs and of the bulk against sdpd's Irving-Kirkwood stress (docs/lammps.md).
"""

import json
import math
import sys

from lammps_chunks import read_chunks, sdpd_profiles

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib


def lammps_profiles(path, ly):
    """Blocks of profiles.txt; Coord1 is y/Ly in a sheared (triclinic) box."""
    return [(s, [y * ly for y in c["Coord1"]], c["vx"]) for s, c in read_chunks(path, "Coord1", "vx")]


def line_fit(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx, my


def slope(blocks, start):
    """Slope of the time-averaged profile over the blocks from `start` on."""
    use = [b for b in blocks if b[0] >= start]
    ys = use[0][1]
    mean = [sum(b[2][k] for b in use) / len(use) for k in range(len(ys))]
    return line_fit(ys, mean)[0]


def decay_rate(blocks, gd, ly, dt, t_lo, t_hi):
    """Rate of the slowest mode of v_x - gamma_dot (y - Ly/2), fitted to log of its
    projection between t_lo and t_hi."""
    k = 2 * math.pi / ly
    ts, la = [], []
    for step, ys, vs in blocks:
        t = step * dt
        if t < t_lo or t > t_hi:
            continue
        a = sum((v - gd * (y - ly / 2)) * math.sin(k * y) for y, v in zip(ys, vs)) * 2 / len(ys)
        ts.append(t)
        la.append(math.log(abs(a)))
    return -line_fit(ts, la)[0], len(ts)


def main():
    scene = tomllib.load(open(sys.argv[1], "rb"))
    trace, analyzed = sys.argv[2], sys.argv[3]
    runs = [a.split("=", 1) for a in sys.argv[4:]]
    ly = scene["box"]["n"][1] * scene["box"]["dx"]
    dt = scene["time"]["dt"]
    steps = scene["steps"]
    gd = scene["shear"]["gamma_dot"]
    eta = scene["fluid"]["eta"]
    rho = scene["particles"]["masses"][0] / scene["box"]["dx"] ** 3
    k2 = (2 * math.pi / ly) ** 2
    tau1 = rho / (eta * k2)
    t_lo, t_hi = 1 * tau1, 5 * tau1
    half = steps // 2

    sv = json.load(open(analyzed))["traces"][0]["shear_viscosity"]
    eta_ik, eta_ik_err = sv["eta"]["value"], sv["eta"]["err"]
    sb = sdpd_profiles(trace)
    s_slope = slope(sb, half)
    s_rate, n_fit = decay_rate(sb, gd, ly, dt, t_lo, t_hi)
    s_eta = rho * s_rate / k2
    print(f"   gamma_dot = {gd}, Ly = {ly}, tau_1 = Ly^2/(4 pi^2 nu) = {tau1:.4f}; start-up fit"
          f" over t = {t_lo:.3f} .. {t_hi:.3f} ({n_fit} profiles), slope over steps >= {half}")
    print(f"   sdpd  : slope / gamma_dot = {s_slope / gd:.5f}, eta (start-up) = {s_eta:.4f},"
          f" eta (Irving-Kirkwood tau_xy / gamma_dot) = {eta_ik:.4f} +- {eta_ik_err:.4f}")
    ok = True
    checks = [("sdpd slope / gamma_dot", s_slope / gd, 0.01),
              ("sdpd eta (start-up) / eta (Irving-Kirkwood)", s_eta / eta_ik, 0.10)]
    for label, d in runs:
        lb = lammps_profiles(f"{d}/profiles.txt", ly)
        l_slope = slope(lb, half)
        l_rate, _ = decay_rate(lb, gd, ly, dt, t_lo, t_hi)
        l_eta = rho * l_rate / k2
        pxy = [float(r.split()[4]) for r in open(f"{d}/stress.txt")
               if not r.startswith("#") and int(r.split()[0]) >= half]
        pxy = sum(pxy) / len(pxy)
        print(f"   {label}: slope / gamma_dot = {l_slope / gd:.5f}, eta (start-up) = {l_eta:.4f}"
              f" ({l_eta / s_eta:.4f} of sdpd's); -pxy / gamma_dot = {-pxy / gd:.4f}"
              f" (= {-pxy / gd / eta_ik:.4f} eta: the x f_y virial, not the shear stress)")
        checks += [(f"{label} slope / gamma_dot", l_slope / gd, 0.01),
                   (f"{label} eta (start-up) / sdpd's", l_eta / s_eta, 0.02),
                   (f"{label} -pxy / (gamma_dot eta_IK / 6)", -6 * pxy / gd / eta_ik, 0.05)]
    for name, r, tol in checks:
        flag = "ok" if abs(r - 1) <= tol else "FAIL"
        print(f"   {flag:4} {name} = {r:.5f} (tolerance {tol:.0%})")
        ok &= abs(r - 1) <= tol
    if not ok:
        sys.exit(1)
    print("   shear agrees")


main()
