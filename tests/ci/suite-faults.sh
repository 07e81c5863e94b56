#!/usr/bin/env bash
# The CLI when things go wrong, from the command line (docs/cli.md, "What is kept
# when things go wrong"): two runs on one output, existing outputs, kill -9 and
# `sdpd recover`, a full disk (1 MiB and 200 KiB tmpfs, root only), a checkpoint
# folder made read-only mid-run, a damaged trace, thread counts, log times that
# cannot fit, parallel sweeps, and the small input checks. Each case asserts the
# exit code and the message's key words; at the end every file left behind must be
# a finished trace that Python's `mcap` reader reads (tests/ci/.venv), a
# checkpoint, or a `.part` that `sdpd recover` turns into one.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)

. tests/ci/venv.sh

py="$root/$venv/bin/python"
cargo build --quiet --release --locked -p sdpd-cli
sdpd="${CARGO_TARGET_DIR:-$root/target}/release/sdpd"
work=$(mktemp -d)
mounts=()
cleanup() {
  for m in "${mounts[@]}"; do umount "$m" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }
# expect CODE WORDS... -- ARGS...: run sdpd ARGS, require exit CODE and every
# word in its stderr.
expect() {
  local want=$1; shift
  local words=()
  while [ "$1" != "--" ]; do words+=("$1"); shift; done
  shift
  local rc=0
  "$sdpd" "$@" > out.txt 2> err.txt || rc=$?
  [ "$rc" = "$want" ] || { cat err.txt >&2; fail "sdpd $* exited $rc, wanted $want"; }
  for w in "${words[@]}"; do
    grep -qF -- "$w" err.txt || { cat err.txt >&2; fail "sdpd $*: no '$w' in the message"; }
  done
  echo "   exit $rc: $(head -c 300 err.txt | head -n 1)"
}
pyread() {
  "$py" - "$@" <<'PY'
import sys
from mcap.reader import make_reader
for path in sys.argv[1:]:
    with open(path, "rb") as f:
        r = make_reader(f)
        assert r.get_summary() is not None, f"{path}: no summary"
        n = sum(1 for _ in r.iter_messages())
        meta = {m.name: m.metadata for m in r.iter_metadata()}
        assert "sdpd" in meta and "sdpd.end" in meta, (path, list(meta))
        print(f"   python reads {path}: {n} messages, ended {meta['sdpd.end']['status']} at step {meta['sdpd.end']['last_step']}")
PY
}
wait_for() { for _ in $(seq 600); do [ -e "$1" ] && return 0; sleep 0.1; done; fail "$1 never appeared"; }

echo "-- two runs on one output: the second is refused naming the first"
"$sdpd" run default --steps 1000000 -q --out c/x.mcap --checkpoint-every 50 & first=$!
wait_for c/x.ckpt
expect 2 "in use by another run" "pid $first" -- run golden --steps 5 -q --out c/x.mcap --overwrite
expect 2 "in use by another run" "pid $first" -- run golden --steps 5 -q --out c/y.mcap --checkpoint c/x.ckpt
sleep 1

echo "-- kill -9: the .part is named, recovered, and read by Python"
kill -9 "$first"; wait "$first" 2>/dev/null || true
test -f c/x.mcap.part || fail "no c/x.mcap.part after kill -9"
expect 2 "taking over the lock file" "sdpd recover c/x.mcap.part" -- run golden --steps 5 -q --out c/x.mcap
"$sdpd" inspect c/x.mcap.part | grep -q "NOT finished" || fail "inspect of the .part"
"$sdpd" recover c/x.mcap.part
pyread c/x.mcap
"$sdpd" inspect c/x.mcap | grep -q "ended      recovered at step" || fail "inspect of the recovered trace"
rm c/x.mcap.part

echo "-- an existing trace is replaced only with --overwrite"
"$sdpd" run golden --steps 10 -q --out e/a.mcap
expect 2 "trace e/a.mcap: exists" "--overwrite" -- run golden --steps 10 -q --out e/a.mcap
expect 2 "trace e/a.mcap: exists" "--overwrite" -- resume e/a.ckpt --steps 5 -q --out e/a.mcap
"$sdpd" run golden --steps 10 -q --out e/a.mcap --overwrite

echo "-- sweep: parallel runs on distinct stems; a second sweep needs --overwrite"
"$sdpd" sweep golden --beads 3,4 --seeds 2 --steps 20 --jobs 4 --out sw --json > /dev/null
expect 2 "exists" "--overwrite" -- sweep golden --beads 3,4 --seeds 2 --steps 20 --out sw --json
"$sdpd" sweep golden --beads 3,4 --seeds 2 --steps 20 --jobs 4 --out sw --json --overwrite > /dev/null

echo "-- a damaged trace is refused unless --salvage"
"$sdpd" run single-chain --steps 400 --set 'box.n=[10,10,10]' --set chains.beads=4 --observe-every 2 --frames-every 20 -q --out z/t.mcap
python3 - z/t.mcap <<'PY'
import sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
b[len(b) // 2] = 0 if b[len(b) // 2] else 1
open(p, "wb").write(b)
PY
expect 2 "trace z/t.mcap is damaged" "--salvage" -- inspect z/t.mcap
expect 2 "is damaged" -- analyze z/t.mcap
expect 0 "warning: trace z/t.mcap is damaged" -- inspect z/t.mcap --salvage
"$sdpd" recover z/t.mcap -o z/fixed.mcap
pyread z/fixed.mcap
rm z/t.mcap

echo "-- a checkpoint that cannot be written: the trace is still finished"
mkdir -p k/ck/c.ckpt.tmp
expect 3 "checkpoint k/ck/c.ckpt: cannot write" "(at step 20)" "kept: trace k/t.mcap finished to step 20" -- \
  run golden --steps 60 -q --out k/t.mcap --checkpoint k/ck/c.ckpt --checkpoint-every 20
pyread k/t.mcap
rmdir k/ck/c.ckpt.tmp

echo "-- thread counts the machine cannot give"
expect 2 "--threads 100000: allowed 0 (one per core) to" -- run golden --threads 100000 --out th/t.mcap
test ! -e th || fail "--threads 100000 left files"

echo "-- log times that cannot fit are refused"
expect 2 "log time" "allowed steps <=" -- check golden --set time.dt=0.009 --steps 9000000000000000000 --trial-steps 0
expect 2 "log time" -- run golden --set time.dt=0.009 --steps 9000000000000000000 --out lt/t.mcap
test ! -e lt || fail "a refused run left files"

echo "-- small input checks"
"$sdpd" scenes show golden | sed 's/^\[box\]$/[box]\ndx = 1.0/' > dup.toml
expect 2 "box.dx is given twice" -- check dup.toml --trial-steps 0
SDPD_MAX_MEMORY=abc expect 2 'SDPD_MAX_MEMORY = "abc"' "allowed a whole number of bytes" -- check golden --trial-steps 0
expect 2 "3.2e-299" -- check default --set box.dx=1e-300 --trial-steps 0
expect 2 "eos.c = 1e308" -- check default --set eos.c=1e308 --trial-steps 0
"$sdpd" resume --help | grep -qF "out/<name>-from-<step>.mcap" || fail "resume --help default"
rm -f dup.toml

echo "-- a full disk (1 MiB and 200 KiB tmpfs)"
if [ "$(id -u)" != 0 ]; then
  echo "   skipped: not root (mount -t tmpfs needs root)"
else
  for size in 1m 200k; do
    mkdir -p "full-$size"
    if ! mount -t tmpfs -o "size=$size" tmpfs "full-$size" 2>/dev/null; then
      echo "   skipped: mount -t tmpfs failed"; rmdir "full-$size"; break
    fi
    mounts+=("$work/full-$size")
    expect 3 "No space left on device" "(at step" "kept: " -- \
      run rpf-2d --steps 4000 -q --out "full-$size/x.mcap" --checkpoint-every 200
    grep -qE "checkpoint full-$size/x.ckpt at step [0-9]+|no checkpoint" err.txt || fail "no checkpoint named"
    ls "full-$size" | grep -E '\.tmp|\.lock|\.probe' && fail "stray files in full-$size"
    if [ -f "full-$size/x.mcap" ]; then pyread "full-$size/x.mcap"; fi
    if [ -f "full-$size/x.mcap.part" ]; then
      grep -qF "sdpd recover full-$size/x.mcap.part" err.txt || fail "the .part is not named"
    fi
    if [ -f "full-$size/x.ckpt" ]; then
      "$sdpd" resume "full-$size/x.ckpt" --steps 1 -q --out "resumed-$size.mcap"
    fi
  done

fi

echo "-- a checkpoint folder made read-only mid-run: the trace is still finished"
as=()
if [ "$(id -u)" = 0 ]; then
  # chmod does not stop root: run as nobody.
  as=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  chmod 755 "$work"
fi
mkdir -p ro/ck
[ "$(id -u)" = 0 ] && chown -R 65534:65534 ro
if [ "$(id -u)" = 0 ] && ! "${as[@]}" test -x "$sdpd"; then
  echo "   skipped: nobody cannot run $sdpd"
else
  rc=0
  "${as[@]}" "$sdpd" run rpf-2d --steps 100000 -q --out ro/t.mcap --checkpoint ro/ck/c.ckpt \
    --checkpoint-every 50 2> err.txt & pid=$!
  wait_for ro/ck/c.ckpt
  chmod a-w ro/ck
  wait "$pid" || rc=$?
  chmod u+w ro/ck
  [ "$rc" = 3 ] || { cat err.txt >&2; fail "read-only checkpoint folder: exit $rc"; }
  for w in "checkpoint ro/ck/c.ckpt: cannot write" "Permission denied" "kept: trace ro/t.mcap finished to step" "checkpoint ro/ck/c.ckpt at step"; do
    grep -qF "$w" err.txt || { cat err.txt >&2; fail "read-only checkpoint folder: no '$w'"; }
  done
  echo "   exit 3: $(head -c 300 err.txt)"
  pyread ro/t.mcap
  # The lock file could not be removed from the read-only folder; it is not held.
  if [ -e ro/ck/c.lock ]; then flock -n ro/ck/c.lock true || fail "ro/ck/c.lock is still held"; rm ro/ck/c.lock; fi
fi

echo "-- every file left behind is a readable trace, a checkpoint or a recoverable .part"
rm -f out.txt err.txt
while IFS= read -r f; do
  case "$f" in
    *.mcap) pyread "$f" >/dev/null ;;
    *.mcap.part) "$sdpd" recover "$f" -o "$f.check.mcap" >/dev/null; pyread "$f.check.mcap" >/dev/null; rm "$f.check.mcap" ;;
    *.ckpt | *.ckpt.prev) ;;
    # A kill -9, or a folder made read-only, in the middle of a checkpoint write
    # leaves its temporary (the last checkpoint is intact beside it): a timing
    # matter, so allowed only where the test does that.
    ./c/x.ckpt.tmp | ./ro/ck/c.ckpt.tmp) ;;
    *) fail "unexpected file left behind: $f" ;;
  esac
done < <(find . -type f | sort)
echo "suite-faults: ok"
