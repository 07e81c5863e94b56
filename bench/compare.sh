#!/usr/bin/env bash
# sdpd against LAMMPS on the same 44^3 SDPD fluid, same machine, one run.
#
#   bash bench/compare.sh
#
# Installs PyPI's LAMMPS (bench/lammps/install.sh), builds sdpd's benchmark (f64 and f32,
# and f64 for this machine's CPU: -C target-cpu=native, the same bits), then times,
# alternating, REPEATS times each: LAMMPS on one core, sdpd f64, f32, f64 native; then
# once each: LAMMPS with summation density (sph/rhosum) and LAMMPS on 2 MPI ranks. Prints
# one table; the best of the repeats counts (the machine may be shared). Logs go to
# bench/out/.
#
# Environment: REPEATS (2), LMP_STEPS (60), LMP_WARMUP (10), SDPD_STEPS (50), SKIN (0.8),
# N (44), SUM_STEPS (40), MPI2 (1: also run LAMMPS on 2 ranks; 0: skip), NATIVE (1: also
# the native build; 0: skip).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
REPEATS="${REPEATS:-2}"
LMP_STEPS="${LMP_STEPS:-60}"
LMP_WARMUP="${LMP_WARMUP:-10}"
SDPD_STEPS="${SDPD_STEPS:-50}"
SUM_STEPS="${SUM_STEPS:-40}"
SKIN="${SKIN:-0.8}"
N="${N:-44}"
MPI2="${MPI2:-1}"
NATIVE="${NATIVE:-1}"
ROW="noise on (espanol-revenga)"
out=bench/out
mkdir -p "$out"
venv=bench/.venv
py="$venv/bin/python"
cores="$(getconf _NPROCESSORS_ONLN)"

echo "== installing LAMMPS (bench/lammps/install.sh)"
lmp="$(bash bench/lammps/install.sh | tail -n 1)"
venv_lib="$(cd "$venv/lib" && pwd)"
export LD_LIBRARY_PATH="$venv_lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OMP_NUM_THREADS=1
lammps_version="$("$lmp" -h | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -n 1)"

# Build first, so that no compilation overlaps a timing.
build() { # $@: extra cargo args; prints the path of the bench executable
  local log="$1"
  shift
  cargo build --release -p sdpd-cli --example bench --message-format=json-render-diagnostics "$@" 2>"$log" |
    "$py" -c '
import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "bench" and m.get("executable"):
        print(m["executable"])'
}
echo "== building sdpd's bench (f64, f32)"
sdpd64="$(build "$out/build-f64.log")" || true
[ -n "$sdpd64" ] || { tail -n 20 "$out/build-f64.log" >&2; echo "compare.sh: could not build sdpd's bench (f64)" >&2; exit 1; }
sdpd64_copy="$out/bench-f64"
cp "$sdpd64" "$sdpd64_copy"
sdpd32_copy=""
# sdpd-cli (HeapStore) reads and writes Real itself: it needs its own f32 feature too.
if sdpd32="$(build "$out/build-f32.log" --features f32,sdpd-cli/f32)" && [ -n "$sdpd32" ]; then
  sdpd32_copy="$out/bench-f32"
  cp "$sdpd32" "$sdpd32_copy"
else
  grep -m 1 -A 3 '^error' "$out/build-f32.log" >&2 || true
  echo "compare.sh: the f32 build failed (see $out/build-f32.log); its rows are left out" >&2
fi
sdpd64n_copy=""
if [ "$NATIVE" = 1 ]; then
  # Its own target directory: other RUSTFLAGS would rebuild the default one.
  if sdpd64n="$(export RUSTFLAGS="-C target-cpu=native"
    build "$out/build-f64-native.log" --target-dir "${CARGO_TARGET_DIR:-target}/native")" &&
    [ -n "$sdpd64n" ]; then
    sdpd64n_copy="$out/bench-f64-native"
    cp "$sdpd64n" "$sdpd64n_copy"
  else
    echo "compare.sh: the native build failed (see $out/build-f64-native.log); its row is left out" >&2
  fi
fi
sdpd_version="$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n 1)"
sdpd_commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if ! git diff --quiet HEAD -- core host examples 2>/dev/null; then sdpd_commit="$sdpd_commit+dirty"; fi

results="$out/results.tsv"
: >"$results"

# One LAMMPS run. $1 label, $2 ranks, $3 density (cont|sum), $4 steps.
run_lammps() {
  local label="$1" ranks="$2" density="$3" steps="$4" log
  log="$out/lammps-$label.log"
  local cmd=("$lmp" -in bench/lammps/fluid44.lmp -var n "$N" -var skin "$SKIN"
    -var warmup "$LMP_WARMUP" -var steps "$steps" -var density "$density"
    -nocite -log "$log" -screen none)
  if [ "$ranks" -gt 1 ]; then cmd=("$venv/bin/mpirun" -np "$ranks" "${cmd[@]}"); fi
  local rss
  rss="$("$py" -c '
import resource, subprocess, sys
r = subprocess.run(sys.argv[1:])
if r.returncode:
    sys.exit(r.returncode)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "${cmd[@]}")" ||
    { echo "compare.sh: LAMMPS failed, see $log" >&2; return 1; }
  # The timed run is the last "Loop time" line; memory: the last allocation line (max, per rank).
  local loop mem cpu
  loop="$(grep '^Loop time of' "$log" | tail -n 1)"
  mem="$(grep '^Per MPI rank memory allocation' "$log" | tail -n 1 | awk '{print $(NF-1)}')"
  cpu="$(grep 'CPU use with' "$log" | tail -n 1 | awk '{print $1}')"
  # Loop time of X on P procs for N steps with M atoms
  echo "$loop" | awk -v label="$label" -v ranks="$ranks" -v mem="$mem" -v cpu="$cpu" -v rss="$rss" '{
    t = $4; p = $6; s = $9; m = $12
    rate = m * s / t
    printf "%s\tlammps\tf64\t%d\t%d\t%.3f\t%.0f\t%.0f\t%s\t%.0f\n",
      label, p, m, t, rate, mem * 1048576 * p / m, cpu, rss * 1024 * p / m
  }' | tee -a "$results"
}

# One sdpd run: the bench's first row. The bench prints rows as it goes; once the row is
# there it is complete, and the process is stopped (the other rows are not needed here).
run_sdpd() {
  local label="$1" exe="$2" prec="$3" log pid line t0 tick
  log="$out/sdpd-$label.log"
  tick="$(getconf CLK_TCK)"
  : >"$log" # truncate first: the background redirection may come after the first poll
  t0="$(date +%s.%N)"
  "$exe" --steps "$SDPD_STEPS" --n "$N" >"$log" 2>&1 &
  pid=$!
  line=""
  while kill -0 "$pid" 2>/dev/null; do
    line="$(grep -F "$ROW" "$log" || true)"
    [ -n "$line" ] && break
    sleep 0.2
  done
  [ -n "$line" ] || line="$(grep -F "$ROW" "$log" || true)"
  local cpu="" rss=""
  if [ -r "/proc/$pid/stat" ]; then
    local now
    now="$(date +%s.%N)"
    cpu="$(awk -v t0="$t0" -v now="$now" -v tick="$tick" '{printf "%.1f%%", 100 * ($14 + $15) / tick / (now - t0)}' "/proc/$pid/stat")"
    rss="$(awk '/^VmHWM:/ {print $2}' "/proc/$pid/status")"
    kill "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
  [ -n "$line" ] || { echo "compare.sh: sdpd printed no row '$ROW', see $log" >&2; return 1; }
  # case... particles seconds particle-steps/s B/part
  echo "$line" | awk -v label="$label" -v prec="$prec" -v cpu="$cpu" -v rss="$rss" '{
    printf "%s\tsdpd\t%s\t1\t%d\t%.3f\t%.0f\t%d\t%s\t%.0f\n",
      label, prec, $(NF-3), $(NF-2), $(NF-1), $NF, cpu, rss * 1024 / $(NF-3)
  }' | tee -a "$results"
}

echo "== timing ($REPEATS repeats; label code precision ranks atoms seconds rate B/part cpu rss/part)"
for r in $(seq 1 "$REPEATS"); do
  run_lammps "cont-1-r$r" 1 cont "$LMP_STEPS"
  run_sdpd "f64-r$r" "$sdpd64_copy" f64
  if [ -n "$sdpd32_copy" ]; then run_sdpd "f32-r$r" "$sdpd32_copy" f32; fi
  if [ -n "$sdpd64n_copy" ]; then run_sdpd "f64n-r$r" "$sdpd64n_copy" f64; fi
done
run_lammps "sum-1" 1 sum "$SUM_STEPS"
if [ "$MPI2" = 1 ]; then run_lammps "cont-2" 2 cont "$LMP_STEPS" || echo "compare.sh: LAMMPS on 2 ranks failed" >&2; fi

best() { # $1 label prefix -> the line with the highest rate
  awk -F'\t' -v p="$1" 'index($1, p) == 1 && $7 > best {best = $7; line = $0} END {print line}' "$results"
}
ref="$(best cont-1- | cut -f7)"
ref_cpu="$(best cont-1- | awk -F'\t' '{print $7 / ($9 / 100)}')"

echo
echo "sdpd against LAMMPS: ${N}^3 = $((N * N * N)) particles, Lucy h = 2.7, espanol-revenga noise, kT = 1, dt = 0.025"
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $cores cores; load before the run: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "versions: sdpd $sdpd_version ($sdpd_commit, $(rustc --version)), LAMMPS $lammps_version (PyPI lammps $("$py" -c 'from importlib import metadata; print(metadata.version("lammps"))'), mpich $("$py" -c 'from importlib import metadata; print(metadata.version("mpich"))'))"
echo "best of $REPEATS by wall-clock rate (the machine may be shared); cpu = the process's CPU share"
echo "while timed; per CPU-s = rate / cpu share (a correction for a loaded machine, not a measurement)"
echo
printf '%-34s %-4s %5s %16s %7s %6s %11s %7s %7s %9s\n' "code" "prec" "ranks" "particle-steps/s" "ratio" "cpu" "per CPU-s" "ratio" "B/part" "RSS/part"
row() { # $1 label prefix, $2 description
  local l
  l="$(best "$1")"
  [ -n "$l" ] || return 0
  echo "$l" | awk -F'\t' -v d="$2" -v ref="$ref" -v refc="$ref_cpu" '{
    # no cpu share or RSS when the process was gone before it could be read (tiny N)
    if ($9 == "") { cpu = "-"; c = "-"; cr = "-" } else { cpu = $9; c = sprintf("%.0f", $7 / ($9 / 100)); cr = sprintf("%.2f", c / refc) }
    rss = ($10 > 0) ? sprintf("%d", $10) : "-"
    printf "%-34s %-4s %5d %16.0f %7.2f %6s %11s %7s %7d %9s\n", d, $3, $4, $7, $7 / ref, cpu, c, cr, $8, rss
  }'
}
row f64- "sdpd (summation density)"
row f32- "sdpd (summation density)"
row f64n- "sdpd, -C target-cpu=native"
row cont-1- "LAMMPS (continuity density)"
row sum-1 "LAMMPS (sph/rhosum summation)"
echo "ratio: sdpd/LAMMPS against the LAMMPS continuity row; B/part: each code's own accounting"
echo "(sdpd: storage; LAMMPS: 'Per MPI rank memory allocation'); RSS/part: peak resident set / particles"
[ -z "$sdpd64n_copy" ] || echo "native: built for this machine's CPU, the same bits (tests/ci/suite-portability.sh checks it)"
echo
echo "not single-core (for reference):"
row cont-2 "LAMMPS, 2 MPI ranks (continuity)"
echo
echo "commands:"
echo "  sdpd:   cargo build --release -p sdpd-cli --example bench [--features f32,sdpd-cli/f32] (native: RUSTFLAGS='-C target-cpu=native'); bench --steps $SDPD_STEPS --n $N (row \"$ROW\")"
echo "  LAMMPS: OMP_NUM_THREADS=1 LD_LIBRARY_PATH=bench/.venv/lib ${lmp#"$PWD"/} -in bench/lammps/fluid44.lmp -var n $N -var skin $SKIN -var warmup $LMP_WARMUP -var steps $LMP_STEPS -var density cont|sum"
echo "          (2 ranks: bench/.venv/bin/mpirun -np 2 lmp ...)"
echo "logs and raw results: $out/"
