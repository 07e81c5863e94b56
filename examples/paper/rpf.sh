#!/usr/bin/env bash
# Paper section 4 (figures 8-14): reverse-Poiseuille flow of the pure solvent, melts of
# N = 2, 5, 25 and a 50% solution of 25-bead chains (SI units, Table 2), with the
# Irving-Kirkwood stresses, then the profiles, power-law fits, momentum balance,
# viscosity and normal-stress coefficients, and bead-density peaks.
#
#   examples/paper/rpf.sh quick [OUT]   # 9 x 73 x 9 sites, 16000 steps (second half averaged)
#   examples/paper/rpf.sh paper [OUT]   # 29 x 73 x 15 sites, 10^6 steps (Table 2)
#
# Writes OUT/ (default runs/rpf-<size>): one trace per scene, report.json,
# summary.txt, tables/ and plots/ (<scene>-fig8-velocity, -fig9-density,
# -fig10-tau-xy, -fig12-normal-stress, -viscosity; figure 13 and 14 are the
# velocity and density plots of solution-50). SDPD names the sdpd binary.
set -euo pipefail
size=${1:-quick}
out=${2:-runs/rpf-$size}
sdpd=${SDPD:-sdpd}
case $size in
quick) box=9,73,9; steps=16000; every=40; skip=0.5 ;;
paper) box=29,73,15; steps=1000000; every=2500; skip=0.2 ;;
*) echo "usage: $0 quick|paper [OUT]" >&2; exit 2 ;;
esac
mkdir -p "$out"
. "$(dirname "${BASH_SOURCE[0]}")/chains.sh"
# scene, beads per chain, fraction of the sites in chains
runs=("rpf-solvent 0 0" "melt-n25 25 1" "solution-50 25 0.5" "melt-n2 2 1" "melt-n5 5 1")
pids=()
for r in "${runs[@]}"; do
    read -r scene beads frac <<< "$r"
    count=$(chain_count "$box" "$beads" "$frac")
    "$sdpd" run "$scene" --steps $steps --set "box.n=[$box]" \
        --set chains.count=$count --set output.stress=true \
        --set output.observe_every=$every --set output.frames_every=0 \
        --set output.checkpoint_every=0 --out "$out/$scene.mcap" --overwrite -q &
    pids+=($!)
    # Two runs at a time (one per core of a small machine; set JOBS for more).
    if [ ${#pids[@]} -ge "${JOBS:-2}" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p"; done
traces=()
for r in "${runs[@]}"; do read -r scene _ <<< "$r"; traces+=("$out/$scene.mcap"); done
"$sdpd" analyze "${traces[@]}" --skip $skip --json --csv "$out/tables" --plots "$out/plots" > "$out/report.json"
"$sdpd" analyze "${traces[@]}" --skip $skip > "$out/summary.txt"
cat "$out/summary.txt"
