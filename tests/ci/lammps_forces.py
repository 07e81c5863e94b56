"""Compare sdpd's forces on an exported state with LAMMPS's `run 0` forces on it.

    python lammps_forces.py forces.sdpd.txt forces.lammps.txt data.lmp [rel_tol]

The export is written at kT = 1e-30 (LAMMPS needs T > 0): the noise and the friction
(velocities are Maxwell at kT) are then ~1e-14 of the pressure forces, so what is left
is deterministic: Lucy kernel, summation density (LAMMPS reads sdpd's densities from
data.lmp), Tait pressure, FENE bonds and the body force must agree to round-off.
Passes when max |f_lammps - f_sdpd| <= rel_tol * max |f_sdpd| (default 1e-9), over all
particles and over the bonded ones alone.
"""

import sys


def forces(path):
    out, inside = {}, path.endswith(".sdpd.txt")
    for line in open(path):
        if line.startswith("ITEM: ATOMS"):
            inside = True
            continue
        if not inside or line.startswith("#") or line.startswith("ITEM"):
            continue
        f = line.split()
        out[int(f[0])] = tuple(float(x) for x in f[1:4])
    return out


def bonded(data):
    ids, inside = set(), False
    for line in open(data):
        t = line.strip()
        if t == "Bonds":
            inside = True
            continue
        if inside and t:
            if not t[0].isdigit():
                break
            _, _, a, b = t.split()
            ids.update((int(a), int(b)))
    return ids


s, l = forces(sys.argv[1]), forces(sys.argv[2])
tol = float(sys.argv[4]) if len(sys.argv) > 4 else 1e-9
assert s.keys() == l.keys(), f"{len(s)} sdpd atoms, {len(l)} LAMMPS atoms"
scale = max(max(abs(x) for x in f) for f in s.values())
err = {i: max(abs(a - b) for a, b in zip(s[i], l[i])) for i in s}
worst = max(err.values())
b = bonded(sys.argv[3])
worst_b = max((err[i] for i in b), default=0.0)
print(f"   {len(s)} particles ({len(b)} bonded): max |f| = {scale:.4g}, max |diff| = {worst:.3g}"
      f" ({worst / scale:.2g} relative; bonded {worst_b / scale:.2g}); allowed {tol:g}")
if worst > tol * scale:
    sys.exit("   FAIL: forces differ")
