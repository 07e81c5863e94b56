#!/usr/bin/env bash
# Build the demo's wasm module with plain cargo and put it next to the page:
# wasm/www/sdpd_wasm.wasm. Debug info is stripped and panics abort (a smaller
# module; neither changes the computed numbers). The module uses WebAssembly SIMD
# (simd128: every current browser, node >= 16.4), with which the compiler
# vectorises loops; simd128 has no fused multiply-add, so
# the numbers are those of the scalar build (the portability suite's wasm32-wasip1
# build is scalar, and both give the golden hashes).
set -euo pipefail
cd "$(dirname "$0")/.."
target=${CARGO_TARGET_DIR:-target}
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="-C target-feature=+simd128" \
CARGO_PROFILE_RELEASE_DEBUG=0 CARGO_PROFILE_RELEASE_STRIP=debuginfo CARGO_PROFILE_RELEASE_PANIC=abort \
  cargo build --locked --release -p sdpd-wasm --target wasm32-unknown-unknown
cp "$target/wasm32-unknown-unknown/release/sdpd_wasm.wasm" wasm/www/sdpd_wasm.wasm
echo "built wasm/www/sdpd_wasm.wasm ($(wc -c < wasm/www/sdpd_wasm.wasm) bytes)"
