#!/usr/bin/env bash
# Walls and Lees-Edwards shear, sdpd against LAMMPS (docs/lammps.md; called by
# tests/ci/suite-lammps.sh, runs alone too; not named suite-* so that tests/run-all.sh
# does not run it twice). Both scenes at kT = 1e-30 (deterministic):
#  1. tests/ci/lammps/shear-small.toml: 12 x 12 x 9 solvent under Lees-Edwards shear
#     from rest (triclinic box, fix deform remap v); tests/ci/lammps_shear.py compares
#     the steady slope, the viscosity from the start-up's slowest mode, and LAMMPS's
#     virial pxy against sdpd's Irving-Kirkwood tau_xy;
#  2. tests/ci/lammps/couette-small.toml: 9 x 18 x 9 with walls of 3 rows, the top one
#     moving, with the walls' repulsion; tests/ci/lammps_couette.py compares the slab
#     velocities and the slip;
# each exported, run in LAMMPS on 1 rank and, where the venv has mpirun, on 2 ranks,
# and natively with `sdpd run`. The tolerances are derived in the two scripts.
set -euo pipefail
cd "$(dirname "$0")/../../.."
root=$(pwd)
. tests/ci/lammps-venv.sh

cargo build --quiet --release --locked -p sdpd-cli
sdpd="${CARGO_TARGET_DIR:-$root/target}/release/sdpd"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for name in shear couette; do
  scene="$root/tests/ci/lammps/$name-small.toml"
  steps=$(sed -n 's/^steps = \([0-9]*\).*/\1/p' "$scene")
  echo "-- $name: sdpd export lammps $scene"
  "$sdpd" export lammps "$scene" -o "$work/$name-1" >/dev/null
  ranks=(1)
  if [ "$have_mpirun" = 1 ]; then
    cp -r "$work/$name-1" "$work/$name-2"
    ranks+=(2)
  else
    echo "   no mpirun in $venv: the 2-rank run is skipped"
  fi
  for r in "${ranks[@]}"; do
    run_lammps "$work/$name-$r" "$r" -var dump "$steps"
  done
  start=$(date +%s)
  "$sdpd" run "$scene" --out "$work/$name.mcap" --quiet
  echo "   sdpd run: $(( $(date +%s) - start )) s"
done

echo "-- Lees-Edwards shear: slope, start-up viscosity, stress"
args=()
for r in 1 2; do [ -d "$work/shear-$r" ] && args+=("$r-rank=$work/shear-$r"); done
"$sdpd" analyze "$work/shear.mcap" --json >"$work/shear.json"
"$py" tests/ci/lammps_shear.py "$root/tests/ci/lammps/shear-small.toml" "$work/shear.mcap" "$work/shear.json" "${args[@]}"

echo "-- walled Couette flow: slab velocities and slip"
args=()
for r in 1 2; do [ -d "$work/couette-$r" ] && args+=("$r-rank=$work/couette-$r/profiles.txt"); done
"$py" tests/ci/lammps_couette.py "$root/tests/ci/lammps/couette-small.toml" "$work/couette.mcap" "${args[@]}"
echo "walls and shear against LAMMPS passed"
