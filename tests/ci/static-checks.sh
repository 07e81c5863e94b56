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
if grep -rnE 'fast-math|fast_math|\bmul_add\b' --include=Cargo.toml --include='*.rs' core host wasm examples tests/src tests/tests 2>/dev/null | grep -v 'clippy.toml'; then
  echo "fast-math or mul_add found"
  exit 1
fi
echo "static checks passed"
