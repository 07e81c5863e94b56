#!/usr/bin/env bash
# Install everything the tests need on a fresh Debian machine with rustup, then run
# every test: formatting, lints, the static determinism checks, the workspace tests
# in f64, f32 and f32+micromath, the Cortex-M build, and the cross-target suites.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

# Each stage's heading shows the minutes and seconds since the start.
step() { printf '\n== [%dm%02ds] %s\n' $((SECONDS / 60)) $((SECONDS % 60)) "$*"; }

step "install toolchain targets and packages"
bash tests/ci/install.sh

step "format"
cargo fmt --all --check

step "clippy (banned float methods: clippy.toml)"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "static determinism checks"
bash tests/ci/static-checks.sh

step "core alone for thumbv7em (no std can leak in)"
cargo build -p sdpd --locked --target thumbv7em-none-eabihf
cargo build -p sdpd --locked --target thumbv7em-none-eabihf --features micromath

# The tests build with the `checks` profile (Cargo.toml): optimised as the physics
# tests need, without the release build's link-time optimisation, in a third of its
# compile time; the suites below build and check the release binaries themselves.
step "workspace tests, f64 (profile checks)"
cargo test --workspace --profile checks --locked

step "core and validation tests, f32"
cargo test --profile checks --locked -p sdpd -p sdpd-tests --features f32

step "core and validation tests, f32 + micromath"
cargo test --profile checks --locked -p sdpd -p sdpd-tests --features micromath

for suite in tests/ci/suite-*.sh; do
  [ -e "$suite" ] || continue
  step "suite ${suite#tests/ci/suite-}"
  bash "$suite"
done

step "all suites passed"
