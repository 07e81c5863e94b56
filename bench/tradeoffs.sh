#!/usr/bin/env bash
# The speed/accuracy trade study: builds the harness in f64+libm, f32 and
# f32+micromath, runs each (and the scaling example in f64), collects the CSV
# into docs/tradeoffs.csv and docs/scaling.csv, draws docs/img/pareto.svg and
# docs/img/scaling.svg, and writes both tables into docs/tradeoffs.md.
#
#   bash bench/tradeoffs.sh [--long]
#
# --long runs every accuracy measurement 5x longer (and the costs 5x more steps).
set -euo pipefail
cd "$(dirname "$0")/.."
extra=()
if [[ "${1:-}" == "--long" ]]; then extra=(--long); fi
mkdir -p docs/img
csv=docs/tradeoffs.csv
# The host crate has its own precision features: forward them too.
builds=("" "f32,sdpd-cli/f32" "micromath,sdpd-cli/micromath,sdpd-cli/f32")
first=1
for feat in "${builds[@]}"; do
  args=(--release -p sdpd-examples --example tradeoffs --example scaling)
  if [[ -n "$feat" ]]; then args+=(--features "$feat"); fi
  cargo build "${args[@]}" >&2
  exe="${CARGO_TARGET_DIR:-target}/release/examples/tradeoffs"
  if ((first)); then
    "$exe" --header --csv "$csv" "${extra[@]}"
    first=0
  else
    "$exe" --csv "$csv" "${extra[@]}"
  fi
  if [[ -z "$feat" ]]; then
    # Scaling in f64 (the default build), while that binary is current.
    "${CARGO_TARGET_DIR:-target}/release/examples/scaling" --header | tee docs/scaling.csv
  fi
done
python3 bench/plot.py "$csv" docs/scaling.csv docs/img docs/tradeoffs.md
echo "wrote $csv, docs/scaling.csv, docs/img/pareto.svg, docs/img/scaling.svg, tables in docs/tradeoffs.md" >&2
