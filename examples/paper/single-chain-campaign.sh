#!/usr/bin/env bash
# Paper section 3, step 2: the single-chain campaign, run in resumable segments
# across working sessions (docs/paper.md, "Section 3: the campaign").
#
#   examples/paper/single-chain-campaign.sh run [DIR]       # advance every run, segment by segment
#   examples/paper/single-chain-campaign.sh status [DIR]    # each run's step against its length
#   examples/paper/single-chain-campaign.sh analyze [DIR]   # report.json, tables/, plots/ of the finished runs (PARTIAL=1: all)
#   examples/paper/single-chain-campaign.sh quick [DIR]     # a tiny campaign end to end (CI)
#
# DIR (default examples/paper/campaign) holds plan.txt, one line a run:
#   <name> <beads N> <seed> <box sites L> <steps> <observe every> [group]
# and, per run, runs/<name>/seg-<first step>.mcap (one trace a segment; frames
# off, so a trace holds only the observations) and the latest checkpoint. A run
# advances by one segment of SEG steps (default 20000) per turn, in the plan's
# order (the seeds of one length together), JOBS at a time (default 2); each
# segment resumes the latest checkpoint (`sdpd resume` is bit-identical), so a
# killed campaign loses at most CKPT steps per run (default 5000) and `run` goes
# on where it stopped. Ctrl-C, or `kill -TERM -- -PGID` (the whole process
# group), stops it cleanly: every running segment finishes its trace and writes
# its checkpoint. A segment killed hard leaves an unfinished trace (.part), which
# `analyze` reads up to its last complete record. Older checkpoints are deleted
# once a newer one exists. `analyze` joins each run's segments (sdpd analyze
# does) and analyses the runs of group `main` together and every other group
# (e.g. the box-size test) on its own. Each segment's wall time goes to
# segments.log; `status` sums it.
# SDPD names the sdpd binary (default: sdpd on PATH).
set -euo pipefail
mode=${1:-status}
dir=${2:-examples/paper/campaign}
sdpd=${SDPD:-sdpd}
seg=${SEG:-20000}
ckpt_every=${CKPT:-5000}
jobs=${JOBS:-2}

# The step of a checkpoint: the u64 at byte 24 (docs/cli.md, checkpoint format).
ckpt_step() { od -An -t u8 -j 24 -N 8 "$1" | tr -d ' '; }

# The latest checkpoint of run $1 and its step ("-" 0 when none).
latest() {
    local best="-" step=0 f s
    for f in "$dir/runs/$1"/seg-*.ckpt; do
        [ -e "$f" ] || continue
        s=$(ckpt_step "$f")
        if [ "$best" = - ] || [ "$s" -gt "$step" ]; then best=$f; step=$s; fi
    done
    echo "$best $step"
}

plan() { grep -v '^\s*#' "$dir/plan.txt" | grep -v '^\s*$'; }

# Advance run $1 by one segment.
advance() {
    local name=$1 n=$2 seed=$3 l=$4 total=$5 every=$6
    local rd=$dir/runs/$name
    mkdir -p "$rd"
    read -r ck step <<< "$(latest "$name")"
    [ "$step" -lt "$total" ] || return 0
    local len=$(( total - step < seg ? total - step : seg ))
    # A segment killed before its first checkpoint left a trace at this start.
    rm -f "$rd/seg-$step.mcap" "$rd/seg-$step.mcap".part* "$rd"/*.tmp*
    local rc=0 t0=$SECONDS
    if [ "$ck" = - ]; then
        "$sdpd" run single-chain --steps "$len" --set "chains.beads=$n" --set "seed=$seed" \
            --set "box.n=[$l,$l,$l]" --set "output.observe_every=$every" \
            --set output.frames_every=0 --set "output.checkpoint_every=$ckpt_every" \
            --set output.chains=true --set output.rouse_modes=4 \
            --set output.structure_factor=24 --quiet --out "$rd/seg-0.mcap" || rc=$?
    else
        "$sdpd" resume "$ck" --steps "$len" --quiet --out "$rd/seg-$step.mcap" || rc=$?
    fi
    read -r ck2 step2 <<< "$(latest "$name")"
    for f in "$rd"/seg-*.ckpt "$rd"/seg-*.ckpt.prev; do
        if [ -e "$f" ] && [ "$f" != "$ck2" ]; then rm -f "$f"; fi
    done
    echo "$name: step $step -> $step2 of $total (exit $rc)"
    # Wall seconds of each segment (one core each), for the campaign's cost.
    echo "$name $step $step2 $(( SECONDS - t0 ))" >> "$dir/segments.log"
    [ "$rc" = 0 ] || [ "$rc" = 130 ]
}

status() {
    local left=0
    while read -r name n seed l total every group; do
        read -r ck step <<< "$(latest "$name")"
        printf '%-14s N = %-3s seed %-2s box %s^3: step %8s of %8s (%3d%%)\n' \
            "$name" "$n" "$seed" "$l" "$step" "$total" $(( 100 * step / total ))
        [ "$step" -ge "$total" ] || left=$((left + 1))
    done < <(plan)
    if [ -e "$dir/segments.log" ]; then
        awk '{ s += $4; n++ } END { printf "segments run: %d, %.2f core-hours of wall time\n", n, s / 3600 }' \
            "$dir/segments.log"
    fi
    echo "runs not finished: $left"
}

run_all() {
    # Ctrl-C in the terminal, or `kill -TERM -- -PGID` (a job started in the
    # background of a script ignores SIGINT), reaches every running sdpd once, and
    # each stops after its step with its trace finished and a checkpoint written;
    # this loop then starts no new segment. (Forwarding the signal would make it a
    # second one, on which sdpd stops at once.)
    local stop=0
    trap 'stop=1' INT TERM
    while [ "$stop" = 0 ]; do
        # The plan's order is the priority (short chains first, so that they are
        # complete early); among the runs of one chain length and group, the
        # least advanced first, so that their seeds move together.
        local turn
        turn=$(local i=0; while read -r name n seed l total every group; do
            i=$((i + 1))
            read -r ck step <<< "$(latest "$name")"
            if [ "$step" -lt "$total" ]; then
                echo "$n:${group:-main} $i $(( 1000000 * step / total )) $name $n $seed $l $total $every"
            fi
        done < <(plan) | awk '{ if (!($1 in first)) first[$1] = $2; print first[$1], $3, $0 }' \
            | sort -n -k1,1 -k2,2 | awk -v j="$jobs" 'NR <= j' | cut -d' ' -f6-)
        [ -n "$turn" ] || { echo "campaign complete"; break; }
        local pids=()
        while read -r name n seed l total every; do
            advance "$name" "$n" "$seed" "$l" "$total" "$every" &
            pids+=($!)
        done <<< "$turn"
        local ok=1 rc
        for p in "${pids[@]}"; do
            # A trapped signal interrupts `wait`: wait again until the segment ends.
            while true; do
                rc=0; wait "$p" || rc=$?
                kill -0 "$p" 2>/dev/null || break
            done
            [ "$rc" = 0 ] || ok=0
        done
        if [ "$stop" = 1 ]; then echo "stopped: run again to continue"; break; fi
        [ "$ok" = 1 ] || { echo "a segment failed: see above" >&2; return 1; }
    done
}

analyze() {
    local groups g
    groups=$(plan | awk '{ print ($7 == "" ? "main" : $7) }' | sort -u)
    for g in $groups; do
        local out=$dir/analysis/$g traces=()
        while read -r name n seed l total every group; do
            [ "${group:-main}" = "$g" ] || continue
            # Only the runs that reached their length, unless PARTIAL=1: a run
            # stopped part-way is shorter than its relaxation times ask for.
            read -r ck step <<< "$(latest "$name")"
            if [ "${PARTIAL:-0}" != 1 ] && [ "$step" -lt "$total" ]; then continue; fi
            # With the unfinished traces of killed segments (.part): they hold
            # states up to the checkpoint the next segment resumed from.
            for f in "$dir/runs/$name"/seg-*.mcap "$dir/runs/$name"/seg-*.mcap.part*; do
                if [ -e "$f" ]; then traces+=("$f"); fi
            done
        done < <(plan)
        [ "${#traces[@]}" -gt 0 ] || continue
        mkdir -p "$out"
        "$sdpd" analyze --skip "${SKIP:-0.1}" --json --csv "$out/tables" --plots "$out/plots" \
            "${traces[@]}" > "$out/report.json"
        "$sdpd" analyze --skip "${SKIP:-0.1}" "${traces[@]}" > "$out/summary.txt"
        echo "group $g: ${#traces[@]} segments -> $out"
    done
}

case $mode in
run) run_all ;;
status) status ;;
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
    SEG=400 CKPT=100 JOBS=2 "$0" run "$dir"
    status
    SKIP=0.1 "$0" analyze "$dir"
    ;;
*) echo "usage: $0 run|status|analyze|quick [DIR]" >&2; exit 2 ;;
esac
