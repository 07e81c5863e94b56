#!/usr/bin/env bash
# Installs the peer, PyPI's LAMMPS wheel and the MPICH wheel it links against, into
# bench/.venv. Idempotent: a second run only checks. Prints the lmp path on its last line.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$(cd "$here/.." && pwd)/.venv"
LAMMPS_VERSION="${LAMMPS_VERSION:-2025.7.22.4.0}"
MPICH_VERSION="${MPICH_VERSION:-5.0.2}"
PYTHON="${PYTHON:-python3}"

have() {
  "$venv/bin/python" - "$LAMMPS_VERSION" "$MPICH_VERSION" <<'PY' 2>/dev/null
import sys
from importlib import metadata
sys.exit(0 if metadata.version("lammps") == sys.argv[1]
         and metadata.version("mpich") == sys.argv[2] else 1)
PY
}

if [ ! -x "$venv/bin/python" ]; then
  "$PYTHON" -m venv "$venv"
fi
if ! have; then
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    "lammps==$LAMMPS_VERSION" "mpich==$MPICH_VERSION" >&2
fi

lmp="$("$venv/bin/python" -c 'import os, lammps; print(os.path.join(os.path.dirname(lammps.__file__), "lmp"))')"
[ -x "$lmp" ] || { echo "install.sh: no lmp executable at $lmp" >&2; exit 1; }
# lmp links libmpi.so.12, which the mpich wheel puts in the venv's lib.
[ -e "$venv/lib/libmpi.so.12" ] || { echo "install.sh: no libmpi.so.12 in $venv/lib" >&2; exit 1; }
help="$(LD_LIBRARY_PATH="$venv/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$lmp" -h)"
grep -q 'DPD-SMOOTH' <<<"$help" || { echo "install.sh: LAMMPS lacks package DPD-SMOOTH" >&2; exit 1; }
for style in sdpd/taitwater/isothermal sph/rhosum; do
  grep -qw -- "$style" <<<"$help" || { echo "install.sh: LAMMPS lacks pair_style $style" >&2; exit 1; }
done
echo "$lmp"
