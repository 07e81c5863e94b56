#!/usr/bin/env bash
# The docs' examples, run: every `sdpd ...` command (and `cargo run ... -p sdpd-cli
# -- ...`) in the fenced code blocks of README.md and docs/*.md runs, shortened to
# 20 steps, in a scratch folder, and every `--set KEY=VALUE` they name is accepted
# (tests/ci/docs_commands.py says how each command is adapted). Then the README's
# caption of the browser demo's screenshot: its state hash must be the one the CLI
# prints for that preset and step (the Chromium test checks that the page shows it).
# Then docs/tradeoffs.md's table of each scene's time step against `sdpd check`.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
target=${CARGO_TARGET_DIR:-$root/target}

cargo build --locked --release -q -p sdpd-cli
sdpd="$target/release/sdpd"

echo "-- every documented command and --set key"
start=$(date +%s)
python3 -u tests/ci/docs_commands.py "$sdpd" README.md docs/*.md
echo "   took $(( $(date +%s) - start )) s"

echo "-- docs/tradeoffs.md's time step of each scene against sdpd check"
python3 tests/ci/docs_dt_table.py "$sdpd"

echo "-- the README's screenshot caption against the CLI"
caption=$(grep -oE 'step [0-9]+ of [a-z0-9-]+, state hash 0x[0-9a-f]{16}' README.md || true)
if [ -z "$caption" ]; then
  echo "error: README.md has no caption 'step N of PRESET, state hash 0x...' for docs/img/wasm-demo.png" >&2
  exit 1
fi
read -r _ steps _ preset _ _ want <<< "${caption//,/}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
got=$(cd "$work" && "$sdpd" run "$preset" --steps "$steps" --print-hash --quiet | tail -n 1)
got=${got#state-hash: }
echo "   README: $preset step $steps $want; CLI: $got"
if [ "$got" != "$want" ]; then
  echo "error: README.md's caption gives $want for $preset at step $steps, the CLI $got:" \
    "rerun bash tests/ci/suite-wasm.sh, copy out/ci-artifacts/wasm-demo.png to docs/img/ and fix the caption" >&2
  exit 1
fi
echo "docs checks passed"
