#!/usr/bin/env bash
# The analysis outputs end to end: short runs with every optional trace field on
# (output.chains, rouse_modes, structure_factor, stress), every /observables and
# /profiles message validated in Python against the JSON Schema stored in the trace
# (additionalProperties is false, so a new field must be in the schema), then
# `sdpd analyze --json` read back and checked for its fields, and the quick paper
# recipes' argument checking. Uses tests/ci/.venv (mcap from requirements.txt,
# jsonschema from the same file).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)

. tests/ci/venv.sh

cargo build --quiet --release --locked -p sdpd-cli
sdpd="${CARGO_TARGET_DIR:-$root/target}/release/sdpd"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "-- short single-chain and reverse-Poiseuille runs with every optional output"
"$sdpd" run single-chain --steps 200 --set box.n=[10,10,10] --set chains.beads=6 \
  --set output.chains=true --set output.rouse_modes=3 --set output.structure_factor=5 \
  --set output.stress=true --observe-every 10 --frames-every 100 --out "$work/c.mcap" -q
"$sdpd" run rpf-2d --steps 200 --set output.stress=true --set output.chains=true \
  --set output.rouse_modes=2 --observe-every 10 --frames-every 100 --out "$work/f.mcap" -q

echo "-- Python validates every message against the stored schemas"
"$venv/bin/python" - "$work/c.mcap" "$work/f.mcap" <<'PY'
import json, sys
import jsonschema
from mcap.reader import make_reader

for path in sys.argv[1:]:
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        schemas = {c.topic: json.loads(summary.schemas[c.schema_id].data)
                   for c in summary.channels.values()}
        seen = {"/observables": 0, "/profiles": 0}
        for schema, channel, message in reader.iter_messages(topics=list(seen)):
            doc = json.loads(message.data)
            jsonschema.validate(doc, schemas[channel.topic])
            seen[channel.topic] += 1
            if channel.topic == "/observables":
                chains = len(doc["rg2"])
                assert len(doc["com"]) == chains and len(doc["rouse"]) == chains, doc.keys()
                if "sk" in doc:
                    assert len(doc["sk"]) == chains and len(doc["sk"][0]) == len(doc["k"])
            else:
                n = len(doc["y"])
                assert len(doc["tau_xy"]) == n and len(doc["n1"]) == n and len(doc["n2"]) == n
                assert len(doc["sigma_diag"]) == n and len(doc["sigma_diag"][0]) == 3
        assert seen["/observables"] >= 20 and seen["/profiles"] >= 20, seen
        print(f"   {path.split('/')[-1]}: {seen}")
PY

echo "-- sdpd analyze --json"
"$sdpd" analyze "$work/c.mcap" --json --skip 0 > "$work/c.json"
"$sdpd" analyze "$work/f.mcap" --json --skip 0 --csv "$work/tables" --plots "$work/plots" > "$work/f.json"
"$venv/bin/python" - "$work/c.json" "$work/f.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["traces"][0]["chain"]
for k in ("rg2", "re2", "c_g", "msd", "d_fit", "rouse", "k", "s_k"):
    assert c.get(k) is not None, k
assert len(c["rouse"]) == 3 and len(c["k"]) == 5
f = json.load(open(sys.argv[2]))["traces"][0]["flow"]
for k in ("vx", "fit", "tau_xy", "n1", "n2", "sigma_diag", "balance", "rheology", "number_density", "number_mass_density"):
    assert f.get(k) is not None, k
print("   fields present")

# Every error is a statistical one or none: a fit residual only in d_fit.
def methods(x, path):
    if isinstance(x, dict):
        if "method" in x and "err" in x:
            yield path, x["method"]
        for k, v in x.items():
            yield from methods(v, path + "/" + k)
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from methods(v, path + "/" + str(i))
for name in sys.argv[1:]:
    for path, m in methods(json.load(open(name)), ""):
        assert "fit residuals" not in m or "/d_fit/" in path, (name, path, m)
print("   no fit residual as an error outside d_fit")
PY
test -s "$work/tables/f-profile.csv"
test -s "$work/plots/f-fig10-tau-xy.svg"

echo "-- paper recipes: syntax and usage"
for s in examples/paper/*.sh; do
  bash -n "$s"
  if SDPD="$sdpd" bash "$s" nonsense "$work/x" 2>/dev/null; then
    echo "$s accepted a bad size" >&2; exit 1
  fi
done
echo "-- rpf.sh runs each scene with its chain count (a stand-in for sdpd logs the calls)"
mkdir -p "$work/fake"
cat > "$work/fake/sdpd" <<'SH'
#!/usr/bin/env bash
echo "$*" >> "$(dirname "$0")/calls"
if [ "$1" = analyze ]; then echo '{}'; else
  while [ $# -gt 0 ]; do [ "$1" = --out ] && : > "$2"; shift; done
fi
SH
chmod +x "$work/fake/sdpd"
SDPD="$work/fake/sdpd" JOBS=1 bash examples/paper/rpf.sh quick "$work/fake/rpf" > /dev/null
for want in "rpf-solvent 0" "melt-n25 236" "solution-50 118" "melt-n2 2956" "melt-n5 1182"; do
  read -r scene count <<< "$want"
  grep -q "^run $scene .*box.n=\[9,73,9\] --set chains.count=$count " "$work/fake/calls" \
    || { echo "rpf.sh: no run of $scene with $count chains" >&2; cat "$work/fake/calls" >&2; exit 1; }
done
echo "-- the chain-model scan, quick: bond statistics in every trace"
SDPD="$sdpd" JOBS=2 bash examples/paper/chain-model-scan.sh quick "$work/scan" > /dev/null
"$venv/bin/python" - "$work/scan/scan.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert len(r["traces"]) == 4, len(r["traces"])
for t in r["traces"]:
    b = t["chain"]["bonds"]
    assert b and b["samples"] > 0 and 0 < b["mean"]["value"] < b["r0"], t["path"]
    assert abs(sum(b["histogram"]) - 1) < 1e-9
    assert len(t["kind_temperature"]) == 2
print("   scan: bonds of", [round(t["chain"]["bonds"]["mean"]["value"], 3) for t in r["traces"]])
PY

echo "-- the single-chain campaign, quick: killed mid-segment, resumed, analysed"
camp="$work/campaign"
SDPD="$sdpd" SEG=400 CKPT=100 bash examples/paper/single-chain-campaign.sh quick "$camp" > /dev/null
# Kill one segment of a second pass hard, as the end of a working session would.
sed -i 's/ 1200 / 2000 /' "$camp/plan.txt"
SDPD="$sdpd" SEG=800 CKPT=100 JOBS=2 bash examples/paper/single-chain-campaign.sh run "$camp" > "$work/camp.log" 2>&1 &
runner=$!
for _ in $(seq 100); do
  pid=$(pgrep -f "resume $camp/runs/" | head -n 1 || true)
  [ -n "$pid" ] && break
  sleep 0.05
done
sleep 0.3
if [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; then
  echo "   killed a running segment (pid $pid)"
else
  echo "   no segment caught running to kill (the runs were too quick): resumed runs only"
fi
wait "$runner" || true
SDPD="$sdpd" SEG=800 CKPT=100 bash examples/paper/single-chain-campaign.sh run "$camp" > /dev/null
SDPD="$sdpd" bash examples/paper/single-chain-campaign.sh status "$camp" | tail -n 1 | grep -q "runs not finished: 0"
SDPD="$sdpd" bash examples/paper/single-chain-campaign.sh analyze "$camp" > /dev/null
"$venv/bin/python" examples/paper/paper-results.py --single-chain "$camp/analysis/main/report.json" \
  -o "$work/paper-results.json" > /dev/null
"$venv/bin/python" - "$camp/analysis/main/report.json" "$work/paper-results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
# Four runs (two lengths, two seeds), each joined from its segments into one
# series from step 0 to 2000.
assert len(r["traces"]) == 4, [t["path"] for t in r["traces"]]
for t in r["traces"]:
    assert t["steps"][1] == 2000 and " + " in t["path"], (t["path"], t["steps"])
    # 201 observations (steps 0, 10, ..., 2000) once each, less the 10% skip.
    assert t["observations"] == 201 - 20, t["observations"]
res = json.load(open(sys.argv[2]))["single_chain"]
assert res["n"] == [4, 8] and res["seeds"] == 2, res
for k in ("nu_rg", "nu_d", "nu_tau_z", "tau_p_exponent"):
    assert res[k] and len(res[k]) == 2, k
print("   campaign: 4 runs joined from their segments; paper-results.json written")
PY

echo "-- a campaign's turn: the plan's order by each key's first unfinished line"
turns="$work/campaign-turns"
mkdir -p "$turns"
cat > "$turns/plan.txt" <<'PLAN'
# name  N  seed  L  steps  observe  group
a-s1    4  1     9  100    10
a-s2    4  2     9  100    10
b-s1    8  1     9  100    10
b-s2    8  2     9  100    10
a-s3    4  3     9  100    10
a-s4    4  4     9  100    10
c-box   4  1     10 100    10       box
PLAN
# A checkpoint's step is the u64 at byte 24: files with that field only.
fake_ckpt() { mkdir -p "$turns/runs/$1"; "$venv/bin/python" -c \
  'import struct, sys; open(sys.argv[1], "wb").write(bytes(24) + struct.pack("<Q", int(sys.argv[2])))' \
  "$turns/runs/$1/seg-$2.ckpt" "$2"; }
fake_ckpt a-s1 100; fake_ckpt a-s2 100; fake_ckpt b-s1 40; fake_ckpt b-s2 20; fake_ckpt a-s4 10
turn() { # $1: JOBS; prints the names of the next turn's runs on one line
  JOBS=$1 bash examples/paper/single-chain-campaign.sh turn "$turns" | awk '{ printf "%s ", $1 }'
}
# N = 4's first unfinished line (a-s3) comes after N = 8's: N = 8 first, its least
# advanced seed first; then N = 4's, the least advanced first; the box group last.
[ "$(turn 2)" = "b-s2 b-s1 " ] || { echo "turn of 2: $(turn 2)" >&2; exit 1; }
[ "$(turn 5)" = "b-s2 b-s1 a-s3 a-s4 c-box " ] || { echo "turn of 5: $(turn 5)" >&2; exit 1; }
fake_ckpt b-s2 100
[ "$(turn 2)" = "b-s1 a-s3 " ] || { echo "turn with b-s2 done: $(turn 2)" >&2; exit 1; }
fake_ckpt b-s1 100
[ "$(turn 2)" = "a-s3 a-s4 " ] || { echo "turn with N = 8 done: $(turn 2)" >&2; exit 1; }
echo "   runs appended to a finished key's plan wait for the keys above them"

echo "-- a campaign stopped with TERM keeps one checkpoint a run and logs its segments"
term="$work/campaign-term"
cp -r "$camp" "$term"
rm -rf "$term/analysis"
sed -i 's/ 2000 / 40000 /' "$term/plan.txt"
logged=$(wc -l < "$term/segments.log")
# In a session of its own, as a campaign runs in the background; the signal goes
# to the whole group, as `kill -TERM -- -PGID` sends it.
setsid bash -c 'SDPD="$1" SEG=20000 CKPT=100 JOBS=2 exec bash examples/paper/single-chain-campaign.sh run "$2"' \
  _ "$sdpd" "$term" > "$work/term.log" 2>&1 &
pid=
for _ in $(seq 200); do
  pid=$(pgrep -f "resume $term/runs/" | head -n 1 || true)
  [ -n "$pid" ] && break
  sleep 0.05
done
[ -n "$pid" ] || { echo "no segment of the stopped campaign started" >&2; cat "$work/term.log" >&2; exit 1; }
pg=$(ps -o pgid= -p "$pid" | tr -d ' ')
sleep 0.5
kill -TERM -- "-$pg"
for _ in $(seq 600); do pgrep -g "$pg" > /dev/null || break; sleep 0.1; done
! pgrep -g "$pg" > /dev/null || { echo "the stopped campaign did not end" >&2; exit 1; }
grep -q "^stopped: run again to continue" "$work/term.log" || { cat "$work/term.log" >&2; exit 1; }
stopped=$(grep -c "(exit 130)" "$work/term.log" || true)
[ "$stopped" -ge 1 ] || { echo "no segment stopped by the signal" >&2; cat "$work/term.log" >&2; exit 1; }
# Every stopped segment has its line in segments.log, and every run keeps its
# newest checkpoint only (none of the older ones, no .ckpt.prev).
[ "$(wc -l < "$term/segments.log")" = $((logged + stopped)) ] \
  || { echo "segments.log lacks the stopped segments" >&2; tail -n 4 "$term/segments.log" >&2; exit 1; }
for rd in "$term"/runs/*/; do
  n=$(find "$rd" -maxdepth 1 \( -name 'seg-*.ckpt' -o -name 'seg-*.ckpt.prev' \) | wc -l)
  [ "$n" = 1 ] || { echo "$rd keeps $n checkpoints after the stop:" >&2; ls "$rd" >&2; exit 1; }
done
SDPD="$sdpd" bash examples/paper/single-chain-campaign.sh status "$term" | grep -q "runs not finished: 5"
echo "   $stopped segments stopped by TERM, each logged, one checkpoint a run"

echo "-- the reverse-Poiseuille campaign, quick: joined segments give the whole run's flow"
SDPD="$sdpd" bash examples/paper/rpf-campaign.sh quick "$work/rpf-camp" > /dev/null
SDPD="$sdpd" bash examples/paper/rpf-campaign.sh status "$work/rpf-camp" | tail -n 1 | grep -q "runs not finished: 0"
"$venv/bin/python" - "$work/rpf-camp/analysis/main/report.json" "$work/rpf-camp/whole/report.json" <<'PY'
import json, sys
runs = {t["scene"]: t for t in json.load(open(sys.argv[1]))["traces"]}
whole = json.load(open(sys.argv[2]))["traces"]
assert sorted(runs) == ["melt-n5", "rpf-solvent"], sorted(runs)
for t in runs.values():
    assert t["path"].count(" + ") == 2 and t["steps"][1] == 600, (t["path"], t["steps"])
    assert t["flow"]["fit"]["p"]["err"] > 0, t["flow"]["fit"]
# Three segments resumed from checkpoints hold the same states as one run, so
# every profile, fit and stress of the flow is the same number.
assert len(whole) == 1 and runs["rpf-solvent"]["flow"] == whole[0]["flow"]
assert runs["rpf-solvent"]["observations"] == whole[0]["observations"] == 25
print("   rpf campaign: 2 runs of 3 segments; the solvent's flow equals its run in one piece")
PY
"$venv/bin/python" examples/paper/paper-results.py --single-chain "$camp/analysis/main/report.json" \
  --rpf "$work/rpf-camp/analysis/main/report.json" \
  -o "$work/rpf-results.json" > /dev/null
"$venv/bin/python" - "$work/rpf-results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["rpf"]
assert r["solvent"]["p"][1] > 0 and r["n5"]["vc"][1] > 0 and r["n25"] is None, r
PY

echo "-- the committed campaigns' checkpoints still resume (format and physics hash)"
n=0
for ck in examples/paper/*campaign/runs/*/seg-*.ckpt; do
  [ -e "$ck" ] || continue
  "$sdpd" resume "$ck" --steps 3 --out "$work/resume-$n.mcap" -q
  n=$((n + 1))
done
echo "   $n checkpoints resumed"

echo "suite-analyze: ok"
