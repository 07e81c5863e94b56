#!/usr/bin/env bash
# Paper section 4, long runs: the reverse-Poiseuille scenes of rpf.sh at the quick
# box (9 x 73 x 9 sites) run to 2 x 10^5 steps in resumable segments across working
# sessions (docs/paper.md, "Section 4").
#
#   examples/paper/rpf-campaign.sh run [DIR]       # advance every run, segment by segment
#   examples/paper/rpf-campaign.sh status [DIR]    # each run's step against its length
#   examples/paper/rpf-campaign.sh turn [DIR]      # the plan lines of the runs `run` would advance next (JOBS of them)
#   examples/paper/rpf-campaign.sh analyze [DIR]   # report.json, summary.txt, tables/, plots/ of the finished runs (PARTIAL=1: all)
#   examples/paper/rpf-campaign.sh quick [DIR]     # a tiny campaign end to end (CI)
#
# DIR (default examples/paper/rpf-campaign) holds plan.txt, one line a run:
#   <name> <scene> <beads per chain> <fraction of the sites in chains> <box sites X,Y,Z> <steps> <observe every> [group]
# Each run is the scene with the Irving-Kirkwood stresses on and frames off, its
# chain count computed from the fraction as rpf.sh does; the runs advance in the
# plan's order, and `analyze` skips the first 20% (SKIP) of each joined run.
# Segments, checkpoints, stopping and resuming, and the environment (SDPD, SEG,
# CKPT, JOBS): examples/paper/segments.sh.
set -euo pipefail
mode=${1:-status}
dir=${2:-examples/paper/rpf-campaign}
total_field=5
group_field=7
skip_default=0.2
. "$(dirname "${BASH_SOURCE[0]}")/segments.sh"
. "$(dirname "${BASH_SOURCE[0]}")/chains.sh"

first_segment() {
    local rd=$1 len=$2 scene=$4 beads=$5 frac=$6 box=$7 every=$9 count
    count=$(chain_count "$box" "$beads" "$frac")
    "$sdpd" run "$scene" --steps "$len" --set "box.n=[$box]" --set "chains.count=$count" \
        --set output.stress=true --set "output.observe_every=$every" \
        --set output.frames_every=0 --set "output.checkpoint_every=$ckpt_every" \
        --quiet --out "$rd/seg-0.mcap"
}
turn_key() { echo "$1"; }
describe() { printf '%-11s box %s' "$2" "$5"; }

case $mode in
run) run_all ;;
status) status ;;
turn) next_turn ;;
analyze) analyze ;;
quick)
    # The solvent and a melt on a small box, 3 segments each, and the solvent once
    # more in one piece (whole/): tests/ci/suite-analyze.sh checks that the joined
    # segments give the whole run's profile and fit.
    mkdir -p "$dir/whole"
    cat > "$dir/plan.txt" <<'PLAN'
# name       scene        beads  fraction  box     steps  observe
rpf-solvent  rpf-solvent  0      0         9,18,9  600    20
melt-n5      melt-n5      5      1         9,18,9  600    20
PLAN
    (seg=200; ckpt_every=100; jobs=2; run_all)
    status
    analyze
    rm -f "$dir/whole/seg-0.mcap"
    ckpt_every=0 first_segment "$dir/whole" 600 rpf-solvent rpf-solvent 0 0 9,18,9 600 20
    "$sdpd" analyze --skip "$skip_default" --json "$dir/whole/seg-0.mcap" > "$dir/whole/report.json"
    ;;
*) echo "usage: $0 run|status|turn|analyze|quick [DIR]" >&2; exit 2 ;;
esac
