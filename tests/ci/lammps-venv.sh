# Sourced by the LAMMPS suites (from the repository root, with `root` set): PyPI's
# lammps and the mpich wheel its lmp links against, installed into tests/ci/.venv
# with tests/ci/requirements.txt (idempotent). Sets `venv`, `py`, `lmp` and
# `have_mpirun`, and exports LD_LIBRARY_PATH (lmp finds libmpi.so.12 in the venv's
# lib) and OMP_NUM_THREADS=1; defines run_lammps.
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
[ -x "$lmp" ] || { echo "no lmp executable at $lmp" >&2; exit 1; }
export LD_LIBRARY_PATH="$root/$venv/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OMP_NUM_THREADS=1
have_mpirun=0
[ -x "$venv/bin/mpirun" ] && have_mpirun=1

# run_lammps DIR RANKS [LMP ARGS...]: run DIR/in.lmp on RANKS ranks (log in
# DIR/log.lammps); print its warnings and wall time; on failure the log's tail, exit 1.
run_lammps() {
  local dir=$1 ranks=$2 start
  shift 2
  start=$(date +%s)
  if [ "$ranks" = 1 ]; then
    (cd "$dir" && "$lmp" -in in.lmp "$@" -nocite -screen none -log log.lammps)
  else
    (cd "$dir" && "$root/$venv/bin/mpirun" -np "$ranks" "$lmp" -in in.lmp "$@" -nocite -screen none -log log.lammps)
  fi || { tail -n 20 "$dir/log.lammps" >&2; exit 1; }
  grep -q "on $ranks procs" "$dir/log.lammps"
  if grep -q WARNING "$dir/log.lammps"; then grep WARNING "$dir/log.lammps" | sort | uniq -c; fi
  echo "   LAMMPS on $ranks rank(s): $(( $(date +%s) - start )) s"
}
