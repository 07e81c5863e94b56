#!/usr/bin/env bash
# Benchmark: wasm steps/s (under node) against native for the same browser
# presets, measured in one run; both final state hashes must agree.
#
#   bash wasm/bench.sh [PRESET|all [STEPS]]     (default: all 200)
set -euo pipefail
cd "$(dirname "$0")/.."
target=${CARGO_TARGET_DIR:-target}
bash wasm/build.sh >/dev/null
cargo build --locked --release -q -p sdpd-examples --example preset_hash
node wasm/tests/bench.mjs wasm/www/sdpd_wasm.wasm "$target/release/examples/preset_hash" "$@"
