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
for k in ("vx", "fit", "tau_xy", "n1", "n2", "sigma_diag", "balance", "rheology", "density"):
    assert f.get(k) is not None, k
print("   fields present")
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
echo "suite-analyze: ok"
