#!/usr/bin/env bash
# Fail on std float transcendental or target-dependent calls in the core: every
# such call must go through core/src/math.rs (the only caller of libm/micromath).
set -euo pipefail
cd "$(dirname "$0")/../.."
pattern='\.(sqrt|cbrt|exp|exp2|exp_m1|ln|ln_1p|log|log2|log10|powi|powf|sin|cos|tan|sin_cos|asin|acos|atan|atan2|sinh|cosh|tanh|hypot|mul_add|max|min|clamp|floor|ceil|round|trunc|fract|rem_euclid|div_euclid)\('
bad=$(grep -nE "$pattern" core/src/*.rs | grep -v '^core/src/math.rs:' | grep -vE '^\S+:\s*(//|///)' || true)
if [ -n "$bad" ]; then
  echo "std float methods in core (call crate::math instead):"
  echo "$bad"
  exit 1
fi
# No fused multiply-add anywhere in code, and no fast-math or FMA code generation
# flags in any manifest or cargo configuration.
fma=$(grep -rnE '\.mul_add\(' --include='*.rs' --exclude-dir=target --exclude-dir=node_modules core host wasm examples tests | grep -vE '^\S+:\s*(//|///)' || true)
flags=$(grep -rnE 'fast-math|fast_math|target-feature=\+fma|target-cpu=native' --include='Cargo.toml' --include='config.toml' --include='config' . 2>/dev/null | grep -v '/target/' || true)
if [ -n "$fma$flags" ]; then
  echo "fused multiply-add or fast-math found:"
  echo "$fma$flags"
  exit 1
fi
# No import loops among the modules of the core or of the host (a hard check):
# each crate's modules form layers, from the number formatting and the scene key
# table at the bottom to the command line at the top.
bash tests/ci/import-loops.sh core/src host/src
echo "static checks passed"
