#!/usr/bin/env bash
# The round trip with LAMMPS (docs/lammps.md): for a small chain scene and a small
# reverse-Poiseuille scene (tests/ci/lammps/*-roundtrip.toml),
#  1. `sdpd export lammps`, then LAMMPS runs in.lmp on 1 rank and, where the venv
#     has mpirun, on 2 ranks (the venv and lmp as suite-lammps.sh installs them);
#  2. `sdpd import lammps` makes a trace of each LAMMPS run; `inspect` reads it;
#  3. `sdpd run` runs the scene natively;
#  4. tests/ci/lammps_roundtrip.py checks that the imported traces have the native
#     channels and schemas, that LAMMPS's thermo.txt equals their /observables, and
#     compares `sdpd analyze --json` of each with the native one: the same
#     quantities present, each within its statistical error.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
LAMMPS_VERSION="${LAMMPS_VERSION:-2025.7.22.4.0}"
MPICH_VERSION="${MPICH_VERSION:-5.0.2}"

venv=tests/ci/.venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" - "$LAMMPS_VERSION" "$MPICH_VERSION" <<'PY' 2>/dev/null; then
import sys
from importlib import metadata
sys.exit(0 if metadata.version("lammps") == sys.argv[1]
         and metadata.version("mpich") == sys.argv[2]
         and metadata.version("mcap") else 1)
PY
  "$venv/bin/pip" install -q --disable-pip-version-check -r tests/ci/requirements.txt \
    "lammps==$LAMMPS_VERSION" "mpich==$MPICH_VERSION"
fi
py="$root/$venv/bin/python"
lmp="$("$py" -c 'import os, lammps; print(os.path.join(os.path.dirname(lammps.__file__), "lmp"))')"
[ -x "$lmp" ] || { echo "suite-lammps-roundtrip: no lmp executable at $lmp" >&2; exit 1; }
export LD_LIBRARY_PATH="$root/$venv/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OMP_NUM_THREADS=1

cargo build --quiet --release --locked -p sdpd-cli
sdpd="${CARGO_TARGET_DIR:-$root/target}/release/sdpd"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

have_mpirun=0
[ -x "$venv/bin/mpirun" ] && have_mpirun=1

# lammps DIR RANKS: run in.lmp in DIR on RANKS ranks.
lammps() {
  local dir=$1 ranks=$2 start
  start=$(date +%s)
  if [ "$ranks" = 1 ]; then
    (cd "$dir" && "$lmp" -in in.lmp -nocite -screen none -log log.lammps)
  else
    (cd "$dir" && "$root/$venv/bin/mpirun" -np "$ranks" "$lmp" -in in.lmp -nocite -screen none -log log.lammps)
  fi || { tail -n 20 "$dir/log.lammps" >&2; exit 1; }
  grep -q "on $ranks procs" "$dir/log.lammps"
  echo "   LAMMPS on $ranks rank(s): $(( $(date +%s) - start )) s"
}

for name in chain rpf; do
  scene="$root/tests/ci/lammps/$name-roundtrip.toml"
  echo "-- $name: sdpd export lammps $scene"
  "$sdpd" export lammps "$scene" -o "$work/$name-1" >/dev/null
  ranks=(1)
  if [ "$have_mpirun" = 1 ]; then
    cp -r "$work/$name-1" "$work/$name-2"
    ranks+=(2)
  else
    echo "   no mpirun in $venv: the 2-rank run is skipped"
  fi
  imported=()
  for r in "${ranks[@]}"; do
    lammps "$work/$name-$r" "$r"
    "$sdpd" import lammps "$work/$name-$r" -o "$work/$name-$r.mcap"
    "$sdpd" inspect "$work/$name-$r.mcap" >/dev/null
    "$sdpd" analyze "$work/$name-$r.mcap" --json >"$work/$name-$r.json"
    imported+=("$work/$name-$r.mcap=$work/$name-$r.json")
  done
  start=$(date +%s)
  "$sdpd" run "$scene" --out "$work/$name-native.mcap" --quiet
  echo "   sdpd run: $(( $(date +%s) - start )) s"
  "$sdpd" analyze "$work/$name-native.mcap" --json >"$work/$name-native.json"
  "$py" tests/ci/lammps_roundtrip.py "$work/$name-native.mcap" "$work/$name-native.json" "${imported[@]}"
done
echo "suite-lammps-roundtrip passed"
