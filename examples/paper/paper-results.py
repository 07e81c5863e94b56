#!/usr/bin/env python3
"""Write docs/paper-results.json from the analysis outputs of the paper recipes.

    examples/paper/paper-results.py --single-chain DIR/analysis/main/report.json \
        [--rpf runs/rpf-quick/report.json] [-o docs/paper-results.json]

(--rpf: rpf.sh's report, or rpf-campaign.sh's analysis/main/report.json.)

Reads `sdpd analyze --json` reports, never hand-typed numbers. Single chain (paper
section 3): the exponents across chain lengths by weighted least squares in
log-log, each length's value the mean over its seeds with the error of that mean
(`groups[]`: the larger of the seed scatter and the propagated run errors); the
slope error is the fit's, scaled up by sqrt(chi^2/dof) when the points scatter
more than their errors. Reverse Poiseuille (section 4): p and Vc of each scene's
power-law fit. Standard library only.
"""
import argparse
import json
import math
import sys


def est(x):
    """[value, err] of an analyze estimate (None when absent)."""
    if not x or x.get("value") is None:
        return None
    return [x["value"], x.get("err")]


def loglog_slope(points):
    """Weighted fit of ln y = a + b ln x; points (x, y, err). Returns [b, err_b]."""
    pts = [(math.log(x), math.log(y), e / y) for x, y, e in points
           if x > 0 and y > 0 and e is not None and e > 0 and math.isfinite(e)]
    if len(pts) < 2:
        return None
    w = [1.0 / (s * s) for _, _, s in pts]
    sw = sum(w)
    sx = sum(wi * x for wi, (x, _, _) in zip(w, pts))
    sy = sum(wi * y for wi, (_, y, _) in zip(w, pts))
    sxx = sum(wi * x * x for wi, (x, _, _) in zip(w, pts))
    sxy = sum(wi * x * y for wi, (x, y, _) in zip(w, pts))
    det = sw * sxx - sx * sx
    if det <= 0:
        return None
    b = (sw * sxy - sx * sy) / det
    a = (sy - b * sx) / sw
    err = math.sqrt(sw / det)
    dof = len(pts) - 2
    if dof > 0:
        chi2 = sum(wi * (y - a - b * x) ** 2 for wi, (x, y, _) in zip(w, pts))
        err *= math.sqrt(max(1.0, chi2 / dof))
    return [b, err]


def scaled(v, factor):
    return None if v is None else [v[0] * factor, abs(v[1] * factor)]


def weighted_mean(vals):
    vals = [v for v in vals if v and v[1] and v[1] > 0]
    if not vals:
        return None
    w = [1.0 / (e * e) for _, e in vals]
    m = sum(wi * v for wi, (v, _) in zip(w, vals)) / sum(w)
    return [m, 1.0 / math.sqrt(sum(w))]


def single_chain(report, k, r0):
    groups = sorted(report["groups"], key=lambda g: g["beads"])
    ns = [g["beads"] for g in groups]
    seeds = min((g["traces"] for g in groups), default=0)

    def series(key):
        out = []
        for g in groups:
            v = g.get(key)
            if v and v.get("value") is not None:
                out.append((g["beads"], v["value"], v.get("err")))
        return out

    d_key = "d_inf" if any(g.get("d_inf") for g in groups) else "d"
    nu_rg = scaled(loglog_slope(series("rg2")), 0.5)
    nu_d = scaled(loglog_slope(series(d_key)), -1.0)
    nu_tau = scaled(loglog_slope(series("tau_g")), 1.0 / 3.0)
    sk = {str(g["beads"]): est(g.get("nu_sk")) for g in groups}
    # Table 1 of the paper gives nu(S(k)) for N = 20..80.
    nu_sk = weighted_mean([v for n, v in sk.items() if int(n) >= 20])
    sc = report.get("scaling", {})
    return {
        "n": ns,
        "seeds": seeds,
        "k": k,
        "r0": r0,
        "nu_rg": nu_rg,
        "nu_sk": nu_sk,
        "nu_sk_by_n": sk,
        # The same window fit of the ideal chain (nu = 1/2) at each length's N and
        # <Rg^2>: at N <= 40 the window is the Guinier crossover, and nu_sk is read
        # against this value rather than against 0.588.
        "nu_sk_ideal_by_n": {str(g["beads"]): (g.get("nu_sk_ideal") or {}).get("value")
                             for g in groups},
        "nu_d": nu_d,
        "nu_tau_z": nu_tau,
        "tau_p_exponent": est(sc.get("tau_p_exponent")),
        "tau_p_size_exponent": est(sc.get("tau_p_size_exponent")),
        "rg2_by_n": {str(g["beads"]): est(g["rg2"]) for g in groups},
        "tau_g_by_n": {str(g["beads"]): est(g.get("tau_g")) for g in groups},
        "d_by_n": {str(g["beads"]): est(g.get(d_key)) for g in groups},
        "errors": "each length: mean over seeds, error the larger of sd/sqrt(seeds) and the "
                  "propagated block errors; exponents: weighted log-log fit over lengths, "
                  "error scaled by sqrt(chi2/dof) when above 1; nu_sk: weighted mean over N >= 20; "
                  "tau_p exponents: pooled modes, error from the residuals",
        "d": d_key,
    }


SCENES = {"rpf-solvent": "solvent", "melt-n2": "n2", "melt-n5": "n5", "melt-n25": "n25",
          "solution-50": "solution50"}


def rpf(report):
    out = {v: None for v in SCENES.values()}
    for t in report.get("traces", []):
        name = SCENES.get(t.get("scene"))
        fit = (t.get("flow") or {}).get("fit")
        if name and fit:
            out[name] = {"p": est(fit["p"]), "vc": est(fit["vc"]), "kappa": est(fit["kappa"]),
                         "steps": t["steps"], "trace": t["path"]}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--single-chain", required=True, help="analyze --json report of the campaign")
    ap.add_argument("--rpf", help="analyze --json report of examples/paper/rpf.sh or rpf-campaign.sh")
    ap.add_argument("-o", "--out", default="docs/paper-results.json")
    a = ap.parse_args()
    rep = json.load(open(a.single_chain))
    if not rep.get("traces"):
        sys.exit(f"{a.single_chain}: no traces")
    bonds = {(t["chain"]["fene_k"], t["chain"]["fene_r0"]) for t in rep["traces"]}
    if len(bonds) != 1:
        sys.exit(f"{a.single_chain}: traces of {len(bonds)} different bonds (k, R0)")
    k, r0 = bonds.pop()
    res = {"single_chain": single_chain(rep, k, r0),
           "rpf": rpf(json.load(open(a.rpf))) if a.rpf else {v: None for v in SCENES.values()},
           "sources": {"single_chain": a.single_chain, "rpf": a.rpf}}
    with open(a.out, "w") as f:
        json.dump(res, f, indent=1)
        f.write("\n")
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
