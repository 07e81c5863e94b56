#!/usr/bin/env bash
# Cross-target determinism: the `golden` preset must end in the same state hash on
# x86_64 (cargo test; and tests/wasi's golden command built natively with the core's
# std feature and -C target-cpu=native), wasm32-wasip1 (under
# Node's WASI) and a bare-metal Cortex-M4F
# (thumbv7em-none-eabihf under qemu-system-arm -machine mps2-an386), for each backend:
# f64 (libm), f32 (libm), f32 + micromath. Every hash is compared with the constant in
# tests/golden_hashes.rs; prints a table and exits non-zero on any mismatch.
#
#   bash tests/ci/suite-portability.sh          # check
#   bash tests/ci/suite-portability.sh --mint   # rewrite the constants in
#       tests/golden_hashes.rs, only for backends on which all three targets agree
#
# Needs: rustup targets wasm32-wasip1 and thumbv7em-none-eabihf, node >= 20,
# qemu-system-arm, binutils-arm-none-eabi (all from tests/ci/install.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."

mint=0
case "${1:-}" in
  "") ;;
  --mint) mint=1 ;;
  *) echo "usage: $0 [--mint]" >&2; exit 2 ;;
esac

golden=tests/golden_hashes.rs
backends=(f64 f32 micromath)
targets=(x86_64 x86_64-native wasm32-wasip1 thumbv7em-none-eabihf)
tdir="${CARGO_TARGET_DIR:-target}/portability"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

for tool in node qemu-system-arm arm-none-eabi-size python3; do
  command -v "$tool" >/dev/null || { echo "missing $tool (run tests/ci/install.sh)" >&2; exit 1; }
done

steps=$(sed -n 's/^pub const GOLDEN_STEPS: u64 = \([0-9_]*\);.*/\1/p' "$golden")
expected() { sed -n "s/^ *(\"$1\", \(0x[0-9a-fA-F]*\)),.*/\1/p" "$golden"; }
for b in "${backends[@]}"; do
  [ -n "$(expected "$b")" ] || { echo "no constant for $b in $golden" >&2; exit 1; }
done

echo "-- the cross-target crates lock sdpd's dependency tree at the root versions"
python3 - Cargo.lock tests/embedded/Cargo.lock tests/wasi/Cargo.lock <<'EOF'
import sys, tomllib

def tree(path):
    """(name, version) of sdpd and everything it depends on, from a Cargo.lock."""
    with open(path, "rb") as f:
        pkgs = tomllib.load(f)["package"]
    by_name = {}
    for p in pkgs:
        by_name.setdefault(p["name"], []).append(p)
    def find(dep):
        parts = dep.split(" ")
        cands = by_name[parts[0]]
        if len(parts) > 1:
            cands = [p for p in cands if p["version"] == parts[1]]
        assert len(cands) == 1, f"{path}: ambiguous dependency {dep}"
        return cands[0]
    seen, todo = set(), [find("sdpd")]
    while todo:
        p = todo.pop()
        key = (p["name"], p["version"])
        if key in seen:
            continue
        seen.add(key)
        todo.extend(find(d) for d in p.get("dependencies", []))
    return seen

root = tree(sys.argv[1])
bad = False
for lock in sys.argv[2:]:
    got = tree(lock)
    if got != root:
        bad = True
        print(f"{lock}: sdpd's dependency tree differs from {sys.argv[1]}:")
        for n, v in sorted(root - got):
            print(f"  root has {n} {v}")
        for n, v in sorted(got - root):
            print(f"  {lock} has {n} {v}")
if bad:
    print("copy the root versions (cargo update -p NAME --precise VERSION in that crate)")
    sys.exit(1)
print("  " + ", ".join(f"{n} {v}" for n, v in sorted(root)))
EOF

echo "-- format and clippy of the cross-target crates (not workspace members)"
cargo fmt --manifest-path tests/embedded/Cargo.toml --check
cargo fmt --manifest-path tests/wasi/Cargo.toml --check
cargo clippy --release --locked -q --manifest-path tests/embedded/Cargo.toml \
  --target thumbv7em-none-eabihf --target-dir "$tdir/embedded" -- -D warnings
cargo clippy --release --locked -q --manifest-path tests/wasi/Cargo.toml \
  --target wasm32-wasip1 --target-dir "$tdir/wasi" -- -D warnings

features() { [ "$1" = f64 ] && echo "" || echo "--features $1"; }
declare -A hash
record() { # target backend logfile
  local line
  line=$(grep -m1 "^golden target=" "$3" || true)
  if [ -z "$line" ]; then
    echo "   no hash printed; output:"; sed 's/^/   | /' "$3"
    hash[$1/$2]="(none)"
  elif ! grep -q " backend=$2 steps=$steps " <<<"$line"; then
    echo "   wrong build: $line"
    hash[$1/$2]="(wrong build)"
  else
    hash[$1/$2]=${line##*hash=}
    echo "   $line"
  fi
}

for b in "${backends[@]}"; do
  f=$(features "$b"); sdf=${f:+--features $b}

  echo "-- x86_64, $b: cargo test (tests/tests/golden.rs)"
  log="$out/x86_64-$b.log"
  # The same package selection as tests/run-all.sh, so its build is reused.
  if [ "$b" = f64 ]; then pkgs=(--workspace); else pkgs=(-p sdpd -p sdpd-tests); fi
  # shellcheck disable=SC2086
  ok=1
  cargo test --profile checks --locked -q "${pkgs[@]}" --test golden $sdf -- --nocapture \
    >"$log" 2>&1 || ok=0
  record x86_64 "$b" "$log"
  # Minting follows a deliberate change: the committed constant is expected to
  # differ then, but every other golden test must still pass.
  if [ "$ok" = 0 ] && [ "$mint" = 1 ] \
    && [ "$(grep -c -- '--- FAILED' "$log")" = 1 ] \
    && grep -q 'golden_hash_matches_the_committed_constant --- FAILED' "$log"; then
    ok=1
  fi
  if [ "$ok" = 0 ]; then
    # Also the order and seed tests: a failure of any golden test is a mismatch.
    echo "   cargo test failed:"; grep -E "panicked|^test |FAILED|error" "$log" | sed 's/^/   | /' | head -n 20
    hash[x86_64/$b]="${hash[x86_64/$b]}(failed)"
  fi

  echo "-- x86_64 built for this machine's CPU (-C target-cpu=native: AVX2, FMA if it has them), $b: tests/wasi natively, with std"
  log="$out/native-$b.log"
  # The compiler may use wider vectors but never fuses a multiply and an add the
  # source does not ask for: the same bits. The golden command of tests/wasi, built
  # for this machine with the core's `std` feature (square roots as in the CLI).
  RUSTFLAGS="-C target-cpu=native" cargo build --release --locked -q \
    --manifest-path tests/wasi/Cargo.toml --target-dir "$tdir/native" --features "std${f:+,$b}"
  "$tdir/native/release/sdpd-wasi" >"$log" 2>&1 || echo "   exit status $?"
  record x86_64-native "$b" "$log"

  echo "-- wasm32-wasip1, $b: node tests/wasi/run.mjs"
  log="$out/wasm-$b.log"
  # shellcheck disable=SC2086
  cargo build --release --locked -q --manifest-path tests/wasi/Cargo.toml \
    --target wasm32-wasip1 --target-dir "$tdir/wasi" $f
  node --no-warnings tests/wasi/run.mjs "$tdir/wasi/wasm32-wasip1/release/sdpd-wasi.wasm" \
    >"$log" 2>&1 || echo "   exit status $?"
  record wasm32-wasip1 "$b" "$log"

  echo "-- thumbv7em-none-eabihf, $b: qemu-system-arm -machine mps2-an386"
  log="$out/thumb-$b.log"
  # shellcheck disable=SC2086
  cargo build --release --locked -q --manifest-path tests/embedded/Cargo.toml \
    --target thumbv7em-none-eabihf --target-dir "$tdir/embedded" $f
  elf="$tdir/embedded/thumbv7em-none-eabihf/release/sdpd-embedded"
  start=$SECONDS
  timeout 300 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -kernel "$elf" \
    >"$log" 2>&1 || echo "   exit status $?"
  echo "   $(grep -m1 '^scene' "$log" || true)"
  echo "   $(grep -m1 '^stack' "$log" || true); $((SECONDS - start)) s under QEMU"
  echo "   $(arm-none-eabi-size "$elf" | tail -n1)"
  record thumbv7em-none-eabihf "$b" "$log"
done

echo
printf '%-22s %-10s %-28s %s\n' target backend hash result
fail=0
for b in "${backends[@]}"; do
  want=$(expected "$b")
  for t in "${targets[@]}"; do
    got=${hash[$t/$b]}
    if [ "$got" = "$want" ]; then r=OK; else r=MISMATCH; fail=1; fi
    printf '%-22s %-10s %-28s %s\n' "$t" "$b" "$got" "$r"
  done
  printf '%-22s %-10s %-28s\n' "(expected)" "$b" "$want"
done
echo "steps: $steps"

if [ "$mint" = 1 ]; then
  for b in "${backends[@]}"; do
    h=${hash[x86_64/$b]}
    if [ "${hash[wasm32-wasip1/$b]}" != "$h" ] || [ "${hash[thumbv7em-none-eabihf/$b]}" != "$h" ] \
      || [ "${hash[x86_64-native/$b]}" != "$h" ] \
      || ! [[ "$h" =~ ^0x[0-9a-f]{16}$ ]]; then
      echo "NOT minting: the targets disagree on $b (see the table); find out why first" >&2
      exit 1
    fi
  done
  for b in "${backends[@]}"; do
    h=${hash[x86_64/$b]}
    sed -i "s/^\( *(\"$b\", \)0x[0-9a-fA-F]*\(),.*\)/\1$h\2/" "$golden"
    echo "minted $b = $h in $golden"
  done
  exit 0
fi

if [ "$fail" = 1 ]; then
  cat <<'EOF'

MISMATCH: a target does not reproduce the committed golden hash.
What usually breaks determinism (docs/determinism.md):
  - a changed dependency version in a Cargo.lock (libm, micromath, nalgebra, simba,
    num-traits, rand_core, rand_xorshift, heapless);
  - a fused multiply-add (mul_add, or contraction allowed by compiler flags);
  - std float methods instead of sdpd::math in core;
  - an iteration order change (cells, neighbours, bonds, noise keys);
  - a deliberate physics change (then re-mint, once every target agrees:
    bash tests/ci/suite-portability.sh --mint).
If only one target differs, the difference is that target's: compare its maths
(libm vs platform, soft-float f64 on thumbv7em, FMA) with the others.
EOF
  exit 1
fi
echo "portability: all targets agree with the committed hashes"
