#!/usr/bin/env bash
# Paper section 3 (figures 1-6, table 1): one chain in solvent, chain lengths x seeds,
# then every measurement with error bars.
#
#   examples/paper/single-chain.sh quick [OUT]   # 12^3 box, N = 4, 8, 16, 2 seeds, 10^4 steps
#   examples/paper/single-chain.sh paper [OUT]   # 44^3 box, N = 5..80, 10 seeds, 10^5 steps
#
# Writes OUT/ (default runs/single-chain-<size>): traces, report.json, summary.txt,
# tables/ (CSV) and plots/ (SVG: fig1-rg2-vs-n, fig2 per length, fig3-d-vs-n,
# fig4-tau-g-vs-n, fig5-tau-p-vs-n-over-p, fig6-tau-p-vs-mode-size).
# SDPD names the sdpd binary (default: sdpd on PATH); JOBS the runs at a time.
set -euo pipefail
size=${1:-quick}
out=${2:-runs/single-chain-$size}
sdpd=${SDPD:-sdpd}
case $size in
quick)
    beads=4,8,16; seeds=2; steps=10000; box=[12,12,12]; every=10; modes=3 ;;
paper)
    # 10^5 steps are shorter than tau_Z for N >= 40 (docs/model.md section 7):
    # size runs by tau for long chains (--steps), as single-chain-campaign.sh does.
    beads=5,10,20,40,60,80; seeds=10; steps=100000; box=[44,44,44]; every=50; modes=4 ;;
*)
    echo "usage: $0 quick|paper [OUT]" >&2; exit 2 ;;
esac
mkdir -p "$out"
"$sdpd" sweep single-chain --beads "$beads" --seeds "$seeds" --steps "$steps" \
    ${JOBS:+--jobs "$JOBS"} \
    --set "box.n=$box" --set output.observe_every=$every --set output.frames_every=0 \
    --set output.checkpoint_every=0 --set output.chains=true \
    --set output.rouse_modes=$modes --set output.structure_factor=24 \
    --out "$out/traces" --overwrite --json --csv "$out/tables" --plots "$out/plots" > "$out/report.json"
"$sdpd" analyze "$out"/traces/*.mcap > "$out/summary.txt"
cat "$out/summary.txt"
