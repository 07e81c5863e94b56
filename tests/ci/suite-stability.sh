#!/usr/bin/env bash
# Stability suite: a smoke run of the stability-map generator (a few steps per case:
# it checks that the generator works, the map itself is docs/stability.md), and a
# longer budget of the random-scene fuzzing than the 64 cases of the plain test run,
# and of the scene-parser fuzzing than its 256 cases.
set -euo pipefail
cd "$(dirname "$0")/../.."
cases=${STABILITY_FUZZ_CASES:-1000}
parser_cases=${SCENE_FUZZ_CASES:-5000}

echo "-- stability map, smoke"
cargo run --locked --profile checks -q -p sdpd-examples --example stability -- --smoke --threads 2 > /dev/null

echo "-- random scenes, $cases cases per property"
PROPTEST_CASES=$cases cargo test --locked --profile checks -q -p sdpd-tests --test random_scenes

echo "-- scene parser, $parser_cases cases per property"
SDPD_FUZZ_CASES=$parser_cases cargo test --locked --profile checks -q -p sdpd-cli --test scene_fuzz
