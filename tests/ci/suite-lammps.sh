#!/usr/bin/env bash
# sdpd against LAMMPS on one exported scene (docs/lammps.md):
#  1. installs PyPI's lammps and the mpich wheel it links against into tests/ci/.venv
#     (idempotent; lmp finds libmpi.so.12 through LD_LIBRARY_PATH = the venv's lib);
#  2. exactness of the mapping: the chain-3d preset (a FENE chain in solvent) in
#     reverse-Poiseuille flow at kT = 1e-30, exported with sdpd's forces; LAMMPS's
#     `run 0` forces on the same state (1 and 2 ranks) must agree to 1e-9 relative
#     (tests/ci/lammps_forces.py);
#  3. `sdpd export lammps` of tests/ci/lammps/rpf-small.toml (3D reverse-Poiseuille
#     solvent, 9 x 20 x 9 = 1620 particles, kT = 0.1, 2400 steps);
#  4. runs it in LAMMPS serially and, where the venv has mpirun, on 2 MPI ranks;
#  5. runs the same scene with `sdpd run` (trace with /profiles);
#  6. compares the time-averaged velocity profiles (tests/ci/lammps_compare.py: the
#     tolerance and the Newtonian yardstick are derived there and in docs/lammps.md);
#  7. walls and Lees-Edwards shear against LAMMPS (tests/ci/lammps/flow.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
. tests/ci/lammps-venv.sh

cargo build --quiet --release --locked -p sdpd-cli
sdpd="${CARGO_TARGET_DIR:-$root/target}/release/sdpd"
scene="$root/tests/ci/lammps/rpf-small.toml"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "-- forces on the exported state: sdpd against LAMMPS run 0 (chain-3d, kT = 1e-30)"
"$sdpd" export lammps chain-3d -o "$work/forces" --with-forces --set fluid.kt=1e-30 \
  --set 'body.kind="reverse-poiseuille"' --set body.g=0.05 >/dev/null
(
  cd "$work/forces"
  sed 's/^run .*/dump sdpd_f all custom 1 forces.lammps.txt id fx fy fz\ndump_modify sdpd_f sort id format float %.17g\nrun 0/' \
    in.lmp >check.lmp
  grep -q '^run 0$' check.lmp
  "$lmp" -in check.lmp -nocite -screen none -log log.lammps || { tail -n 20 log.lammps >&2; exit 1; }
  echo "   1 rank:"
  "$py" "$root/tests/ci/lammps_forces.py" forces.sdpd.txt forces.lammps.txt data.lmp
  if [ "$have_mpirun" = 1 ]; then
    rm forces.lammps.txt
    "$root/$venv/bin/mpirun" -np 2 "$lmp" -in check.lmp -nocite -screen none -log log2.lammps ||
      { tail -n 20 log2.lammps >&2; exit 1; }
    echo "   2 ranks:"
    "$py" "$root/tests/ci/lammps_forces.py" forces.sdpd.txt forces.lammps.txt data.lmp
  fi
)

echo "-- sdpd export lammps $scene"
"$sdpd" export lammps "$scene" -o "$work/serial"
cp -r "$work/serial" "$work/mpi2"

echo "-- LAMMPS, 1 rank"
run_lammps "$work/serial" 1

runs=("serial=$work/serial/profiles.txt")
if [ "$have_mpirun" = 1 ]; then
  echo "-- LAMMPS, 2 MPI ranks"
  run_lammps "$work/mpi2" 2
  runs+=("mpi2=$work/mpi2/profiles.txt")
else
  echo "-- no mpirun in $venv: the 2-rank run is skipped"
fi

echo "-- sdpd run"
start=$(date +%s)
"$sdpd" run "$scene" --out "$work/sdpd.mcap" --quiet
echo "   took $(( $(date +%s) - start )) s"

echo "-- time-averaged velocity profiles"
"$py" tests/ci/lammps_compare.py "$scene" "$work/sdpd.mcap" "${runs[@]}"

bash tests/ci/lammps/flow.sh
echo "suite-lammps passed"
