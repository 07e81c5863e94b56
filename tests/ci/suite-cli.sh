#!/usr/bin/env bash
# The CLI end to end, as a user runs it:
#  1. the README's command, `cargo run --release -p sdpd-cli -- run`, with no scene
#     (the default preset, 4000 steps), in a scratch folder;
#  2. its trace read back by another tool: Python's `mcap` package (tests/ci/.venv,
#     mcap==1.6.0 from requirements.txt) checks channels, schemas, message counts,
#     point clouds, the metadata and end records, and validates every /observables
#     and /profiles message against the JSON Schema stored in the trace
#     (`jsonschema`, from the same file);
#  3. `sdpd inspect` and `sdpd check` on the result, and a resume from its checkpoint.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)

. tests/ci/venv.sh

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "-- cargo run --release -p sdpd-cli -- run   (in a scratch folder)"
start=$(date +%s)
(cd "$work" && cargo run --quiet --release --locked --manifest-path "$root/Cargo.toml" -p sdpd-cli -- run --print-hash) \
  | tee "$work/run.txt"
echo "   took $(( $(date +%s) - start )) s"
test -f "$work/out/default.mcap"
test -f "$work/out/default.ckpt"
test ! -e "$work/out/default.mcap.part"
grep -Eq '^state-hash: 0x[0-9a-f]{16}$' <(tail -n 1 "$work/run.txt")

sdpd="${CARGO_TARGET_DIR:-$root/target}/release/sdpd"

echo "-- Python mcap reads the trace"
"$venv/bin/python" - "$work/out/default.mcap" "$("$sdpd" scenes show default)" <<'PY'
import base64, json, sys
import jsonschema
from mcap.reader import make_reader

path, scene = sys.argv[1], sys.argv[2]
def setting(key):
    section = None
    for line in scene.splitlines():
        line = line.split("#")[0].strip()
        if line.startswith("["):
            section = line.strip("[]")
        elif "=" in line:
            k, v = (x.strip() for x in line.split("=", 1))
            if (f"{section}.{k}" if section else k) == key:
                return v
    raise KeyError(key)

steps = int(setting("steps"))
frames_every = int(setting("output.frames_every"))
observe_every = int(setting("output.observe_every"))
n = eval(setting("box.n").replace("[", "(").replace("]", ")"))
particles = n[0] * n[1] * n[2]
chains = int(setting("chains.count"))

with open(path, "rb") as f:
    reader = make_reader(f)
    summary = reader.get_summary()
    assert summary is not None, "no summary: the trace is not finished"
    topics = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
    want = {"/particles": "foxglove.PointCloud", "/chains": "foxglove.SceneUpdate",
            "/observables": "sdpd.Observables", "/profiles": "sdpd.Profiles"}
    assert {t: s.name for t, s in topics.items()} == want, topics
    assert all(s.encoding == "jsonschema" for s in topics.values())
    assert all(c.message_encoding == "json" for c in summary.channels.values())
    assert summary.chunk_indexes and all(c.compression in ("zstd", "lz4") for c in summary.chunk_indexes)
    schemas = {t: json.loads(s.data) for t, s in topics.items()}

    counts = {t: 0 for t in want}
    last_step, last_time = -1, -1
    for schema, channel, message in reader.iter_messages():
        counts[channel.topic] += 1
        doc = json.loads(message.data)
        if channel.topic == "/particles":
            data = base64.b64decode(doc["data"])
            assert doc["point_stride"] == 20 and len(data) == 20 * particles
            assert [f["name"] for f in doc["fields"]] == ["x", "y", "z", "vx", "kind"]
        elif channel.topic == "/chains":
            lines = doc["entities"][0]["lines"]
            assert len(lines) == chains
        else:
            jsonschema.validate(doc, schemas[channel.topic])
            if channel.topic == "/observables":
                assert doc["step"] > last_step and message.log_time >= last_time
                last_step, last_time = doc["step"], message.log_time
                assert len(doc["rg2"]) == chains
    frames = steps // frames_every + 1
    obs = steps // observe_every + 1
    assert counts == {"/particles": frames, "/chains": frames, "/observables": obs, "/profiles": obs}, counts
    assert last_step == steps
    stats = {summary.channels[c].topic: k for c, k in summary.statistics.channel_message_counts.items()}
    assert stats == counts, (stats, counts)

    meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert "[box]" in meta["sdpd"]["scene"] and meta["sdpd"]["units"] == "reduced"
    assert meta["sdpd"]["seed"] == setting("seed")
    assert meta["sdpd.end"]["status"] == "completed"
    assert meta["sdpd.end"]["last_step"] == str(steps)
print(f"   ok: {counts}")
PY

echo "-- sdpd inspect"
"$sdpd" inspect "$work/out/default.mcap" | sed -n '1,12p'
"$sdpd" inspect "$work/out/default.mcap" | grep -q "ended      completed at step"

echo "-- sdpd resume from the end checkpoint (20 more steps)"
(cd "$work" && "$sdpd" resume out/default.ckpt --steps 20 --quiet --print-hash)
test -f "$work/out/default-from-$(sed -n 's/^steps = \([0-9]*\).*/\1/p' examples/scenes/default.toml).mcap"

echo "-- every example scene file passes sdpd check"
for f in examples/scenes/*.toml; do
  "$sdpd" check "$f" --trial-steps 1 >/dev/null
done
echo "suite-cli passed"
