#!/usr/bin/env bash
# Browser demo suite: build the wasm module with plain cargo, check under node that
# K steps of every browser preset give the native state hash, then test the page
# in headless Chromium (hashes, controls, rotation, a screenshot that shows
# particles at step SHOT of rpf-2d, kept as out/ci-artifacts/wasm-demo.png: the
# picture of the README, docs/img/wasm-demo.png, is a copy), and print a short
# benchmark.
set -euo pipefail
cd "$(dirname "$0")/../.."
target=${CARGO_TARGET_DIR:-target}
K=20
SHOT=6000 # the step of the README's screenshot and caption

# npm packages of the browser test, from the committed lockfile (idempotent).
want=$(node -p "require('./wasm/package-lock.json').packages['node_modules/playwright-core'].version")
have=$(node -p "try { require('./wasm/node_modules/playwright-core/package.json').version } catch { '' }")
if [ "$want" != "$have" ]; then
  (cd wasm && npm ci --no-audit --no-fund --loglevel=error)
fi
if [ ! -x /usr/bin/chromium ]; then
  echo "error: /usr/bin/chromium is missing: run tests/ci/install.sh" >&2
  exit 1
fi

bash wasm/build.sh
cargo build --locked --release -p sdpd-examples --example preset_hash
native="$target/release/examples/preset_hash"

echo "-- node: wasm hash against native, $K steps per preset"
node wasm/tests/node-hash.mjs wasm/www/sdpd_wasm.wasm "$native" "$K"

echo "-- headless Chromium"
node wasm/tests/browser.mjs "$native" out/ci-artifacts/wasm-demo.png "$K" "$SHOT"

echo "-- benchmark (informational)"
node wasm/tests/bench.mjs wasm/www/sdpd_wasm.wasm "$native" rpf-2d 200
