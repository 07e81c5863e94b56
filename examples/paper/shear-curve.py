#!/usr/bin/env python3
"""The N = 25 melt's viscosity against shear rate: steady Lees-Edwards runs
(`analyze --json` of the le-*.mcap traces, `shear_viscosity`) against the
reverse-Poiseuille run of the same fluid (`flow.fit`: eta = kappa gamma_dot^(p-1);
`flow.rheology`: slab tau_xy / (dv/dy), slabs within a factor sqrt(2) of the rate).

    shear-curve.py le.json rpf.json [-o shear-curve.json]
"""
import argparse
import json
import math


def val(x):
    """(value, err) of an estimate {value, err, method}; err NaN when not statistical."""
    if x is None:
        return (math.nan, math.nan)
    err = x.get("err")
    return (x["value"], math.nan if err is None else err)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("le")
    ap.add_argument("rpf")
    ap.add_argument("-o", "--out")
    a = ap.parse_args()
    le = json.load(open(a.le))["traces"]
    rpf = json.load(open(a.rpf))["traces"][0]["flow"]
    p, dp = val(rpf["fit"]["p"])
    kappa, dk = val(rpf["fit"]["kappa"])
    slabs = [s for s in rpf["rheology"] if s["shear_rate"] is not None and s["viscosity"] is not None]
    rows = []
    for t in sorted(le, key=lambda t: t["shear_viscosity"]["gamma_dot_imposed"]):
        s = t["shear_viscosity"]
        g = s["gamma_dot_imposed"]
        gm, dgm = val(s["gamma_dot_measured"])
        eta, deta = val(s["eta"])
        n1, dn1 = val(s["n1"])
        # Power law: eta = kappa g^(p-1); the errors of p and kappa added in
        # quadrature (their correlation is left out, so this overstates it).
        pl = kappa * g ** (p - 1.0)
        dpl = pl * math.hypot(dk / kappa, math.log(g) * dp)
        near = [x["viscosity"] for x in slabs if g / math.sqrt(2) <= abs(x["shear_rate"]) <= g * math.sqrt(2)]
        if len(near) >= 2:
            m = sum(near) / len(near)
            sd = math.sqrt(sum((v - m) ** 2 for v in near) / (len(near) - 1))
            local = (m, sd / math.sqrt(len(near)), len(near))
        else:
            local = (math.nan, math.nan, len(near))
        rows.append({
            "gamma_dot": g,
            "gamma_dot_measured": [gm, dgm],
            "eta_lees_edwards": [eta, deta],
            "n1_lees_edwards": [n1, dn1],
            "eta_power_law": [pl, dpl],
            "eta_rpf_slabs": [local[0], local[1]],
            "rpf_slabs": local[2],
            "steps": t["steps"],
        })
    report = {
        "about": "N = 25 melt (Table 2, SI): eta in Pa s, gamma_dot in 1/s; [value, error]",
        "rpf_fit": {"p": [p, dp], "kappa": [kappa, dk]},
        "rows": rows,
    }
    print(f"reverse-Poiseuille fit: p = {p:.3f} +- {dp:.3f}, kappa = {kappa:.4g} +- {dk:.2g}")
    print(f"{'rate':>6} {'measured':>16} {'eta LE':>20} {'eta power law':>20} {'eta RPF slabs':>24}")
    for r in rows:
        e, pl, lo = r["eta_lees_edwards"], r["eta_power_law"], r["eta_rpf_slabs"]
        gm = r["gamma_dot_measured"]
        print(f"{r['gamma_dot']:6g} {gm[0]:8.2f} +- {gm[1]:5.2f} {e[0]:9.5f} +- {e[1]:7.5f} "
              f"{pl[0]:9.5f} +- {pl[1]:7.5f} {lo[0]:9.5f} +- {lo[1]:7.5f} ({r['rpf_slabs']:2d})")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(report, f, indent=1, allow_nan=True)
            f.write("\n")


if __name__ == "__main__":
    main()
