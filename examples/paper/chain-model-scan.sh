#!/usr/bin/env bash
# Paper section 3, step 1: choose the single chain's FENE bond (k, R0) by
# measurement, before any exponent is fitted (docs/paper.md, "The chain model").
#
#   examples/paper/chain-model-scan.sh full [OUT]    # the scan of docs/paper.md, 12^3 box
#   examples/paper/chain-model-scan.sh quick [OUT]   # two bonds, short runs (CI)
#   BONDS="2.5:20" examples/paper/chain-model-scan.sh full [OUT]   # only these R0:K
#
# Every run is the `single-chain` preset with `chains.r0` and `chains.k = K kT/R0^2`
# set (kT = 1): N = 20 runs last 10^5 steps (the length of the safety criterion),
# N = 5 runs 2x10^4. A run whose bond reaches R0 stops there (exit 3): that bond
# fails the criterion, and its trace still holds the steps before. Writes OUT/
# (default runs/chain-model-scan-<size>): traces/r<R0>-k<K>-n<N>.mcap and .log, and
# scan.json, `sdpd analyze --json` of every trace (bond statistics, Rg^2, Re^2).
# SDPD names the sdpd binary (default: sdpd on PATH); JOBS the runs at a time.
set -euo pipefail
size=${1:-full}
out=${2:-runs/chain-model-scan-$size}
sdpd=${SDPD:-sdpd}
jobs=${JOBS:-2}
case $size in
full)
    # R0:K pairs: the paper's R0 = 1.4 over K = 1..50, then longer R0 at the K
    # that pass the safety criterion (the largest r/R0 depends on K, not on R0).
    bonds="1.4:1 1.4:2 1.4:5 1.4:10 1.4:20 1.4:50 2.0:10 2.0:20 2.5:20 3.0:20 3.0:30"
    long=100000; short=20000; box=[12,12,12] ;;
quick)
    bonds="1.4:2 1.4:50"; long=2000; short=1000; box=[10,10,10] ;;
*)
    echo "usage: $0 full|quick [OUT]" >&2; exit 2 ;;
esac
# BONDS="R0:K ..." runs only those pairs of the scan (e.g. to add one).
bonds=${BONDS:-$bonds}
mkdir -p "$out/traces"
list=$(mktemp)
trap 'rm -f "$list"' EXIT
for b in $bonds; do
    r0=${b%%:*}; kk=${b##*:}
    k=$(awk -v a="$kk" -v r="$r0" 'BEGIN { printf "%.17g", a / (r * r) }')
    echo "$r0 $kk $k 20 $long" >> "$list"
    echo "$r0 $kk $k 5 $short" >> "$list"
done
run_one() {
    local r0=$1 kk=$2 k=$3 n=$4 steps=$5
    local stem=$out/traces/r$r0-k$kk-n$n
    if [ -e "$stem.mcap" ]; then
        echo "R0 = $r0, K = $kk, N = $n: $stem.mcap exists, kept"
        return 0
    fi
    local rc=0
    "$sdpd" run single-chain --steps "$steps" --set "box.n=$box" --set "chains.beads=$n" \
        --set "chains.r0=$r0" --set "chains.k=$k" --set output.observe_every=20 \
        --set output.frames_every=200 --set output.checkpoint_every=0 --quiet \
        --out "$stem.mcap" --overwrite > "$stem.log" 2>&1 || rc=$?
    case $rc in
    0) echo "R0 = $r0, K = $kk, N = $n: $steps steps" ;;
    3) echo "R0 = $r0, K = $kk, N = $n: failed: $(grep -o 'step [0-9]*: bond.*R0 = [0-9.]*' "$stem.log")" ;;
    *) echo "R0 = $r0, K = $kk, N = $n: exit $rc (see $stem.log)"; return 1 ;;
    esac
}
export -f run_one
export out sdpd box
xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _ < "$list"
"$sdpd" analyze --json --skip 0.1 "$out"/traces/*.mcap > "$out/scan.json"
echo "scan: $out/scan.json"
