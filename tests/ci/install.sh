#!/usr/bin/env bash
# Idempotent installs: rustup targets, Debian packages, and the Python and npm
# packages some suites need (into tests/ci/.venv and wasm/www/node_modules).
set -euo pipefail
cd "$(dirname "$0")/../.."
rustup component add rustfmt clippy >/dev/null 2>&1 || true
rustup target add wasm32-unknown-unknown wasm32-wasip1 thumbv7em-none-eabihf
need=()
for pkg in qemu-system-arm chromium binutils-arm-none-eabi; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi
if [ ! -x tests/ci/.venv/bin/python ]; then
  python3 -m venv tests/ci/.venv
fi
tests/ci/.venv/bin/pip install -q --disable-pip-version-check -r tests/ci/requirements.txt
