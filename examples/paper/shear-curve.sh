#!/usr/bin/env bash
# The N = 25 melt's viscosity curve two ways (paper section 4, and the walls and
# shear extension): steady Lees-Edwards shear at several rates against the
# reverse-Poiseuille run of the same fluid (Table 2), through its power-law fit
# (eta = kappa gamma_dot^(p - 1)) and its slab-by-slab tau_xy / (dv/dy).
#
#   examples/paper/shear-curve.sh quick [OUT]    # 15-25 core-minutes
#
# Lees-Edwards: 12 x 16 x 9 sites filled with 69 chains of 25 beads (the melt-n25
# fluid; 3 solvent particles), STEPS steps (default 12000) at each rate of RATES
# (s^-1, default "25 50 100 200"), the second half averaged. Reverse-Poiseuille:
# melt-n25 at rpf.sh's quick size (9 x 73 x 9, 16000 steps, second half averaged).
# quick is the one size. Writes OUT/ (default runs/shear-curve): the traces,
# le.json, rpf.json and
# shear-curve.json (the comparison, by shear-curve.py). SDPD names the sdpd binary.
set -euo pipefail
case ${1:-} in
quick) ;;
*) echo "usage: $0 quick [OUT]" >&2; exit 2 ;;
esac
out=${2:-runs/shear-curve}
sdpd=${SDPD:-sdpd}
steps=${STEPS:-12000}
rates=${RATES:-25 50 100 200}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
# Two jobs: the reverse-Poiseuille run beside the Lees-Edwards rates, one after another.
"$sdpd" run melt-n25 --steps 16000 --set box.n=[9,73,9] --set chains.count=236 \
    --set output.stress=true --set output.observe_every=40 --set output.frames_every=0 \
    --set output.checkpoint_every=0 --out "$out/rpf-melt-n25.mcap" --overwrite -q &
rpf=$!
traces=()
for g in $rates; do traces+=("$out/le-$g.mcap"); done
for g in $rates; do
    "$sdpd" run shear-solution --steps "$steps" --set shear.gamma_dot="$g" \
        --set chains.count=69 --set chains.placement=packed --set output.stress=true \
        --set output.frames_every=0 --set output.checkpoint_every=0 \
        --out "$out/le-$g.mcap" --overwrite -q
done
wait "$rpf"
"$sdpd" analyze "${traces[@]}" --skip 0.5 --json > "$out/le.json"
"$sdpd" analyze "$out/rpf-melt-n25.mcap" --skip 0.5 --json > "$out/rpf.json"
python3 "$here/shear-curve.py" "$out/le.json" "$out/rpf.json" -o "$out/shear-curve.json"
