#!/usr/bin/env bash
# Build the demo's wasm module with plain cargo and put it next to the page:
# wasm/www/sdpd_wasm.wasm. Debug info is stripped and panics abort (a smaller
# module; neither changes the computed numbers).
set -euo pipefail
cd "$(dirname "$0")/.."
target=${CARGO_TARGET_DIR:-target}
CARGO_PROFILE_RELEASE_DEBUG=0 CARGO_PROFILE_RELEASE_STRIP=debuginfo CARGO_PROFILE_RELEASE_PANIC=abort \
  cargo build --locked --release -p sdpd-wasm --target wasm32-unknown-unknown
cp "$target/wasm32-unknown-unknown/release/sdpd_wasm.wasm" wasm/www/sdpd_wasm.wasm
echo "built wasm/www/sdpd_wasm.wasm ($(wc -c < wasm/www/sdpd_wasm.wasm) bytes)"
