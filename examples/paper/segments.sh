# A campaign of long runs advanced in resumable segments across working sessions,
# sourced by the campaign recipes (single-chain-campaign.sh, rpf-campaign.sh).
#
# DIR holds plan.txt, one line a run, whose first field is the run's name; the
# sourcing script says which field is its length in steps (total_field, counted
# from 0) and which its optional group (group_field), and defines three hooks:
#   first_segment RD LEN FIELDS...  start the run: its first LEN steps into RD/seg-0.mcap,
#                                   with output.checkpoint_every=$ckpt_every
#   turn_key FIELDS...              the runs with one key advance together (their seeds)
#   describe FIELDS...              the run's label in `status`
# Per run, runs/<name>/seg-<first step>.mcap (one trace a segment) and the latest
# checkpoint. A run advances by one segment of SEG steps (default 20000) per turn,
# in the plan's order (a key ranks by its first unfinished line; the least advanced
# of a key first: `next_turn`), JOBS at a time
# (default 2); each segment resumes the latest checkpoint (`sdpd resume` is
# bit-identical), so a killed campaign loses at most CKPT steps per run (default
# 5000) and `run` goes on where it stopped. Ctrl-C, or `kill -TERM -- -PGID` (the
# whole process group), stops it cleanly: every running segment finishes its trace
# and writes its checkpoint. A segment killed hard leaves an unfinished trace
# (.part), which `analyze` reads up to its last complete record. Older checkpoints
# are deleted once a newer one exists. `analyze` joins each run's segments (sdpd
# analyze does) and analyses each group's finished runs together, with
# `--skip ${SKIP:-$skip_default}`. Each segment's wall time goes to segments.log;
# `status` sums it. SDPD names the sdpd binary (default: sdpd on PATH).
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
    echo "segments.sh is sourced by the campaign recipes (single-chain-campaign.sh, rpf-campaign.sh)" >&2
    exit 2
fi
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

# The group of a plan line's fields ("main" when the line has none).
group_of() {
    local f=("$@")
    local g=${group_field:+${f[$group_field]:-}}
    echo "${g:-main}"
}

# Advance the run of plan fields $@ by one segment.
advance() {
    local f=("$@")
    local name=${f[0]} total=${f[$total_field]}
    local rd=$dir/runs/$name ck step ck2 step2
    mkdir -p "$rd"
    read -r ck step <<< "$(latest "$name")"
    [ "$step" -lt "$total" ] || return 0
    local len=$(( total - step < seg ? total - step : seg ))
    # A segment killed before its first checkpoint left a trace at this start.
    rm -f "$rd/seg-$step.mcap" "$rd/seg-$step.mcap".part* "$rd"/*.tmp*
    local rc=0 t0=$SECONDS
    if [ "$ck" = - ]; then
        first_segment "$rd" "$len" "$@" || rc=$?
    else
        "$sdpd" resume "$ck" --steps "$len" --quiet --out "$rd/seg-$step.mcap" || rc=$?
    fi
    read -r ck2 step2 <<< "$(latest "$name")"
    local c
    for c in "$rd"/seg-*.ckpt "$rd"/seg-*.ckpt.prev; do
        if [ -e "$c" ] && [ "$c" != "$ck2" ]; then rm -f "$c"; fi
    done
    echo "$name: step $step -> $step2 of $total (exit $rc)"
    # Wall seconds of each segment (one core each), for the campaign's cost.
    echo "$name $step $step2 $(( SECONDS - t0 ))" >> "$dir/segments.log"
    [ "$rc" = 0 ] || [ "$rc" = 130 ]
}

status() {
    local left=0 line f ck step total
    while read -r line; do
        read -r -a f <<< "$line"
        total=${f[$total_field]}
        read -r ck step <<< "$(latest "${f[0]}")"
        printf '%-14s %s: step %8s of %8s (%3d%%)\n' \
            "${f[0]}" "$(describe "${f[@]}")" "$step" "$total" $(( 100 * step / total ))
        [ "$step" -ge "$total" ] || left=$((left + 1))
    done < <(plan)
    if [ -e "$dir/segments.log" ]; then
        awk '{ s += $4; n++ } END { printf "segments run: %d, %.2f core-hours of wall time\n", n, s / 3600 }' \
            "$dir/segments.log"
    fi
    echo "runs not finished: $left"
}

# The plan lines of the next turn's runs (at most JOBS). The plan's order is the
# priority: a key's runs rank by the key's first unfinished line (so runs
# appended for a key whose earlier runs are finished come after the keys above
# them); among the runs of one key, the least advanced first, so that their
# seeds move together.
next_turn() {
    local i=0 line f ck step
    while read -r line; do
        i=$((i + 1))
        read -r -a f <<< "$line"
        read -r ck step <<< "$(latest "${f[0]}")"
        if [ "$step" -lt "${f[$total_field]}" ]; then
            echo "$(turn_key "${f[@]}"):$(group_of "${f[@]}") $i $(( 1000000 * step / f[total_field] )) $line"
        fi
    done < <(plan) | awk '{ if (!($1 in first)) first[$1] = $2; print first[$1], $3, $0 }' \
        | sort -n -k1,1 -k2,2 | awk -v j="$jobs" 'NR <= j' | cut -d' ' -f6-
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
        local turn
        turn=$(next_turn)
        [ -n "$turn" ] || { echo "campaign complete"; break; }
        local pids=() line f
        while read -r line; do
            read -r -a f <<< "$line"
            # Each segment runs in a subshell of its own, which a plain TERM or
            # INT would end before advance's clean-up; trapped (not ignored) the
            # signal still reaches the sdpd it starts, which stops after its step
            # with a checkpoint, and the clean-up and the log line follow.
            { trap : INT TERM; advance "${f[@]}"; } &
            pids+=($!)
        done <<< "$turn"
        local ok=1 rc p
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
    local groups g line f ck step c
    groups=$(while read -r line; do read -r -a f <<< "$line"; group_of "${f[@]}"; done < <(plan) | sort -u)
    for g in $groups; do
        local out=$dir/analysis/$g traces=()
        while read -r line; do
            read -r -a f <<< "$line"
            [ "$(group_of "${f[@]}")" = "$g" ] || continue
            # Only the runs that reached their length, unless PARTIAL=1: a run
            # stopped part-way is shorter than its relaxation times ask for.
            read -r ck step <<< "$(latest "${f[0]}")"
            if [ "${PARTIAL:-0}" != 1 ] && [ "$step" -lt "${f[$total_field]}" ]; then continue; fi
            # With the unfinished traces of killed segments (.part): they hold
            # states up to the checkpoint the next segment resumed from.
            for c in "$dir/runs/${f[0]}"/seg-*.mcap "$dir/runs/${f[0]}"/seg-*.mcap.part*; do
                if [ -e "$c" ]; then traces+=("$c"); fi
            done
        done < <(plan)
        [ "${#traces[@]}" -gt 0 ] || continue
        mkdir -p "$out"
        "$sdpd" analyze --skip "${SKIP:-$skip_default}" --json --csv "$out/tables" --plots "$out/plots" \
            "${traces[@]}" > "$out/report.json"
        "$sdpd" analyze --skip "${SKIP:-$skip_default}" "${traces[@]}" > "$out/summary.txt"
        echo "group $g: ${#traces[@]} segments -> $out"
    done
}

