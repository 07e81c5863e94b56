#!/usr/bin/env bash
# Paper section 3, step 2: the single-chain campaign, run in resumable segments
# across working sessions (docs/paper.md, "Section 3: the campaign").
#
#   examples/paper/single-chain-campaign.sh run [DIR]       # advance every run, segment by segment
#   examples/paper/single-chain-campaign.sh status [DIR]    # each run's step against its length
#   examples/paper/single-chain-campaign.sh turn [DIR]      # the plan lines of the runs `run` would advance next (JOBS of them)
#   examples/paper/single-chain-campaign.sh analyze [DIR]   # report.json, tables/, plots/ of the finished runs (PARTIAL=1: all)
#   examples/paper/single-chain-campaign.sh quick [DIR]     # a tiny campaign end to end (CI)
#
# DIR (default examples/paper/campaign) holds plan.txt, one line a run:
#   <name> <beads N> <seed> <box sites L> <steps> <observe every> [group]
# The runs are the `single-chain` preset with frames off (a trace holds only the
# observations: chains, four Rouse modes, S(k) at 24 wave numbers); the seeds of
# one chain length advance together, the plan's shortest chains first. `analyze`
# analyses the runs of group `main` together and every other group (e.g. the
# box-size test) on its own, skipping the first 10% (SKIP). Segments, checkpoints,
# stopping and resuming, and the environment (SDPD, SEG, CKPT, JOBS):
# examples/paper/segments.sh.
set -euo pipefail
mode=${1:-status}
dir=${2:-examples/paper/campaign}
total_field=4
group_field=6
skip_default=0.1
. "$(dirname "${BASH_SOURCE[0]}")/segments.sh"

first_segment() {
    local rd=$1 len=$2 n=$4 seed=$5 l=$6 every=$8
    "$sdpd" run single-chain --steps "$len" --set "chains.beads=$n" --set "seed=$seed" \
        --set "box.n=[$l,$l,$l]" --set "output.observe_every=$every" \
        --set output.frames_every=0 --set "output.checkpoint_every=$ckpt_every" \
        --set output.chains=true --set output.rouse_modes=4 \
        --set output.structure_factor=24 --quiet --out "$rd/seg-0.mcap"
}
turn_key() { echo "$2"; }
describe() { printf 'N = %-3s seed %-2s box %s^3' "$2" "$3" "$4"; }

case $mode in
run) run_all ;;
status) status ;;
turn) next_turn ;;
analyze) analyze ;;
quick)
    # Two lengths, two seeds and a box run, 3 segments each (tests/ci/suite-analyze.sh
    # then kills a segment and resumes it).
    mkdir -p "$dir"
    cat > "$dir/plan.txt" <<'PLAN'
# name    N  seed  L  steps  observe  group
n4-s1     4  1     9  1200   10
n4-s2     4  2     9  1200   10
n8-s1     8  1     9  1200   10
n8-s2     8  2     9  1200   10
n8-box    8  1     10 1200   10       box
PLAN
    (seg=400; ckpt_every=100; jobs=2; run_all)
    status
    SKIP=0.1 analyze
    ;;
*) echo "usage: $0 run|status|turn|analyze|quick [DIR]" >&2; exit 2 ;;
esac
