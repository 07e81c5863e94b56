"""Compare the traces `sdpd import lammps` makes of LAMMPS runs with a native run.

    python lammps_roundtrip.py NATIVE.mcap NATIVE.json IMPORTED.mcap=IMPORTED.json [...]

The JSON files are `sdpd analyze --json` of each trace. Checks:
  1. each imported trace has the native trace's channels (topic, encoding) with the
     same schemas, byte for byte, and messages on every channel the native run wrote;
     every /observables and /profiles message validates against its schema;
  2. the imported trace's metadata says where it came from (the `sdpd.import`
     record: engine, LAMMPS version, ranks, exported scene and hash = the native's);
  3. LAMMPS's own reductions in the run's thermo.txt (per-axis temperature, kinetic
     energy, momentum) equal the imported /observables of the same steps to 1e-9:
     the dump holds the states LAMMPS integrated, and sdpd::observe reads them with
     the formulas the export wrote into in.lmp;
  4. the analyses hold the same quantities: every number the native one estimates
     the imported one estimates too (null stays null);
  5. every estimate with an error bar agrees: |a - b| <= K sqrt(ea^2 + eb^2), K = 4
     (the trajectories differ, LAMMPS integrates the density by continuity and draws
     its own random numbers, so only the statistics can agree). Printed as a table.
     Fitted quantities (relaxation times tau_*, the diffusion fit d_fit, D_L, D_inf,
     nu) carry the fit's error, which ignores the correlation between lags
     (docs/cli.md, Estimators) and is several times too small for one short run:
     they must agree within K sigma or 50% of the native value, whichever is larger.
     The slab velocities are compared in the centre-of-mass frame (com_frame).
"""

import json
import math
import re
import sys

import jsonschema
from mcap.reader import make_reader

K = 4.0
FIT = re.compile(r"(tau_|d_fit|d_inf|\.d$|nu_)")
FIT_REL = 0.5


def channels(path):
    """topic -> (encoding, schema name, schema bytes, message count), and metadata."""
    with open(path, "rb") as f:
        r = make_reader(f)
        s = r.get_summary()
        out = {}
        for cid, ch in s.channels.items():
            sc = s.schemas[ch.schema_id]
            n = s.statistics.channel_message_counts.get(cid, 0)
            out[ch.topic] = (ch.message_encoding, sc.name, bytes(sc.data), n)
        meta = {m.name: dict(m.metadata) for m in r.iter_metadata()}
    return out, meta


def validate(path, topics):
    with open(path, "rb") as f:
        r = make_reader(f)
        validators = {}
        for schema, channel, message in r.iter_messages(topics=topics):
            v = validators.setdefault(channel.topic, jsonschema.Draft202012Validator(json.loads(schema.data)))
            v.validate(json.loads(message.data))


def estimates(doc, path=""):
    """Flatten the report: (path, value, error) for every {value, error}-like pair,
    and (path, value, None) for other numbers."""
    if isinstance(doc, dict):
        keys = set(doc)
        for vk, ek in (("value", "err"), ("value", "error")):
            if vk in keys and ek in keys and isinstance(doc[vk], (int, float, type(None))):
                yield path, doc[vk], doc[ek]
                keys -= {vk, ek}
                break
        for k in sorted(keys):
            yield from estimates(doc[k], f"{path}.{k}" if path else k)
    elif isinstance(doc, list):
        for i, x in enumerate(doc):
            yield from estimates(x, f"{path}[{i}]")
    elif isinstance(doc, bool) or doc is None or isinstance(doc, str):
        return
    elif isinstance(doc, (int, float)):
        yield path, doc, None


def thermo_check(mcap_path, folder):
    """Failures where thermo.txt and the imported /observables disagree."""
    rows = {}
    for line in open(f"{folder}/thermo.txt"):
        if line.startswith("#") or not line.strip():
            continue
        w = line.split()
        rows[int(w[0])] = [float(x) for x in w[1:]]
    out, n = [], 0
    with open(mcap_path, "rb") as f:
        for _, _, message in make_reader(f).iter_messages(topics=["/observables"]):
            d = json.loads(message.data)
            if d["step"] not in rows:
                continue
            n += 1
            t = rows[d["step"]]
            ke = d["kinetic_energy"]
            # Momentum scale: sqrt(2 m KE) with the unit mass of the reduced scenes (the
            # total momentum is a sum of cancelling terms, so no relative test).
            pscale = math.sqrt(2 * ke)
            for a in range(3):
                if abs(t[a] - d["temperature"][a]) > 1e-9 * abs(t[a]):
                    out.append(f"step {d['step']}: T[{a}] thermo.txt {t[a]} /observables {d['temperature'][a]}")
                if abs(t[4 + a] - d["momentum"][a]) > 1e-9 * pscale:
                    out.append(f"step {d['step']}: P[{a}] thermo.txt {t[4 + a]} /observables {d['momentum'][a]}")
            if abs(t[3] - ke) > 1e-9 * abs(ke):
                out.append(f"step {d['step']}: KE thermo.txt {t[3]} /observables {ke}")
    if n == 0:
        out.append("no step of thermo.txt in /observables")
    return out, n


def com_frame(report):
    """The slab velocities `flow.vx` less their mean: the body force sums to zero only
    for equal halves, so the whole fluid random-walks along x (lammps_compare.py's
    com_frame); that Galilean mode differs between runs and is not the profile."""
    for t in report.get("traces", []):
        vx = (t.get("flow") or {}).get("vx")
        if vx and all(isinstance(v, dict) and v.get("value") is not None for v in vx):
            mean = sum(v["value"] for v in vx) / len(vx)
            for v in vx:
                v["value"] -= mean
    return report


def main(argv):
    native_mcap, native_json = argv[1], argv[2]
    ch0, meta0 = channels(native_mcap)
    report0 = com_frame(json.load(open(native_json)))
    e0 = {p: (v, e) for p, v, e in estimates(report0)}
    failures = []
    for arg in argv[3:]:
        mcap_path, json_path = arg.split("=", 1)
        label = mcap_path.rsplit("/", 1)[-1]
        ch, meta = channels(mcap_path)
        for topic, (enc, name, data, n0) in ch0.items():
            if topic not in ch:
                failures.append(f"{label}: no channel {topic}")
                continue
            e1, n1, d1, c1 = ch[topic]
            if (e1, n1, d1) != (enc, name, data):
                failures.append(f"{label}: channel {topic} has another encoding or schema")
            if n0 > 0 and c1 == 0:
                failures.append(f"{label}: no messages on {topic} (native: {n0})")
            print(f"   {label}: {topic}: {c1} messages (native {n0})")
        validate(mcap_path, ["/observables", "/profiles"])
        imp = meta.get("sdpd.import", {})
        for k in ("engine", "lammps_version", "ranks", "exported_scene", "exported_scene_hash"):
            if not imp.get(k):
                failures.append(f"{label}: sdpd.import metadata lacks {k}")
        if imp.get("exported_scene_hash") != meta0["sdpd"]["scene_hash"]:
            failures.append(f"{label}: exported_scene_hash {imp.get('exported_scene_hash')} != native scene_hash {meta0['sdpd']['scene_hash']}")
        print(f"   {label}: LAMMPS {imp.get('lammps_version')} on {imp.get('ranks')} rank(s), scene {imp.get('exported_scene')} {imp.get('exported_scene_hash')}")
        bad, n = thermo_check(mcap_path, imp.get("folder", ""))
        failures += [f"{label}: {b}" for b in bad[:5]]
        print(f"   {label}: thermo.txt against /observables at {n} steps: {len(bad)} differences above 1e-9")
        report = com_frame(json.load(open(json_path)))
        e1 = {p: (v, e) for p, v, e in estimates(report)}
        compared = 0
        print(f"   {'quantity':<48} {'native':>24} {'imported':>24} {'|d|/sigma':>9}")
        for p, (v0, err0) in e0.items():
            if p not in e1:
                failures.append(f"{label}: {p} missing (native {v0})")
                continue
            v1, err1 = e1[p]
            if (v0 is None) != (v1 is None):
                failures.append(f"{label}: {p} is {v1} (native {v0})")
                continue
            if v0 is None or err0 is None or err1 is None:
                continue
            sigma = math.hypot(err0, err1)
            z = abs(v1 - v0) / sigma if sigma > 0 else (0.0 if v1 == v0 else math.inf)
            compared += 1
            fit = bool(FIT.search(p))
            ok = z <= K or (fit and abs(v1 - v0) <= FIT_REL * abs(v0))
            flag = ("  fit" if fit else "") + ("" if ok else "  FAIL")
            print(f"   {p:<48} {v0:>12.5g} ± {err0:<9.3g} {v1:>12.5g} ± {err1:<9.3g} {z:>9.2f}{flag}")
            if not ok:
                failures.append(f"{label}: {p}: {v1} ± {err1} against native {v0} ± {err0}: {z:.1f} sigma > {K}")
        if compared == 0:
            failures.append(f"{label}: no estimate with an error bar to compare")
    if failures:
        for f in failures:
            print("FAIL:", f, file=sys.stderr)
        sys.exit(1)
    print("   round trip agrees")


if __name__ == "__main__":
    main(sys.argv)
