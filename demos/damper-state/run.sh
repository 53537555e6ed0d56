#!/bin/sh
# The technical state of the secondary vertical dampers from the carbody bounce mode: for
# eps2 = 0.2, 0.4, 0.6, 0.8 the "measured" natural frequency and damping ratio of the bounce
# mode are the updated metro car's (constants/rail-full.ini, ridecont modes) with 1 % noise
# (fixed standard-normal draws, below); `ridecont fit` estimates eps2 from them, starting at
# the nominal 1.0, with its standard uncertainty. Prints the table estimate against truth.
#   demos/damper-state/run.sh [OUTDIR]        (default demo-out/damper-state)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
RC=${RIDECONT_BIN:-$top/bin/ridecont}
OUT=${1:-$top/demo-out/damper-state}
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
MODEL=$top/constants/rail-full.ini
# noise: 1 % x z, z standard normal: Python's random.gauss(0, 1) with seed 2012, in pairs
# (frequency, damping ratio) for eps2 = 0.2, 0.4, 0.6, 0.8
NOISE="0.2:0.7832:0.5425 0.4:-0.0664:0.1237 0.6:0.7242:-1.1967 0.8:0.7282:-0.5113"
printf '%6s %12s %12s %12s %12s %10s %9s %9s\n' "eps2" "f_n [Hz]" "zeta" "f_n meas." \
    "zeta meas." "estimate" "1-sigma" "error/s" > "$OUT/table.txt"
for case in $NOISE; do
    t=${case%%:*}; rest=${case#*:}; zf=${rest%%:*}; zz=${rest#*:}
    # the damped table comes second: take the line with a damping ratio (8 fields or more)
    line=$("$RC" modes "$MODEL" --set eps2="$t" | awk '/^damped modes/ {d = 1} d && /carbody bounce/ {print; exit}')
    fn=$(echo "$line" | awk '{print $2}')
    ze=$(echo "$line" | awk '{print $3}')
    fm=$(awk -v a="$fn" -v z="$zf" 'BEGIN { printf "%.6f", a * (1 + 0.01 * z) }')
    zm=$(awk -v a="$ze" -v z="$zz" 'BEGIN { printf "%.6g", a * (1 + 0.01 * z) }')
    sf=$(awk -v a="$fm" 'BEGIN { printf "%.6g", 0.01 * a }')
    sz=$(awk -v a="$zm" 'BEGIN { printf "%.6g", 0.01 * a }')
    F=$OUT/state-$t.ini
    cat > "$F" <<EOI
; demos/damper-state: the secondary dampers' state eps2 from the carbody bounce mode.
; "Measured" (synthetic): the model at eps2 = $t, f_n = $fn Hz and zeta = $ze, each with 1 %
; noise (z = $zf and $zz); sigma = 1 % of each measured value.
[fit]
model = $MODEL
xtol = 1e-10
[free eps2]
lower = 0.01
upper = 1.5
[target bounce_f]
type = frequency
modes = damped
mode = carbody bounce
value = $fm
sigma = $sf
[target bounce_zeta]
type = damping
mode = carbody bounce
value = $zm
sigma = $sz
EOI
    "$RC" fit "$F" > "$OUT/fit-$t.txt"
    est=$(awk '$1 == "eps2" && NF >= 8 {print $3, $8; exit}' "$OUT/fit-$t.txt")
    e=${est% *}; s=${est#* }
    awk -v t="$t" -v fn="$fn" -v ze="$ze" -v fm="$fm" -v zm="$zm" -v e="$e" -v s="$s" 'BEGIN {
        printf "%6.2f %12.6f %12.6f %12.6f %12.6f %10.5f %9.5f %+9.2f\n", t, fn, ze, fm, zm, e, s, (e - t) / s }' >> "$OUT/table.txt"
done
# the frequency alone (eps2 = 0.4): hardly depends on eps2, so it hardly determines it
sed -e '/^\[target bounce_zeta\]/,$d' "$OUT/state-0.4.ini" > "$OUT/state-0.4-f-only.ini"
"$RC" fit "$OUT/state-0.4-f-only.ini" > "$OUT/fit-0.4-f-only.txt" || true
echo "== eps2 of the secondary vertical dampers from the bounce mode (1 % noise) =="
cat "$OUT/table.txt"
echo
echo "from the bounce frequency alone (eps2 = 0.4):"
awk '$1 == "eps2" && NF >= 8 {printf "  eps2 = %s +- %s %s %s %s\n", $3, $8, $9, $10, $11; exit}' "$OUT/fit-0.4-f-only.txt"
echo
echo "sensitivity of the two residuals to eps2 (at eps2 = 0.4, per unit relative change, in sigmas):"
sed -n '/^sensitivity/,/^singular/p' "$OUT/fit-0.4.txt" | sed -n '3,4p'
echo "files in $OUT/: state-*.ini (the fits), fit-*.txt (reports), table.txt"
