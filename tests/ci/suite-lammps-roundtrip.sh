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
. tests/ci/lammps-venv.sh

cargo build --quiet --release --locked -p sdpd-cli
sdpd="${CARGO_TARGET_DIR:-$root/target}/release/sdpd"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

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
    run_lammps "$work/$name-$r" "$r"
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
