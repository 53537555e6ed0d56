#!/bin/sh
# The main demo (make demo): the bus-full frequency response, nonlinear and linear, at 10 and
# 30 mm; its files, PNGs, summary and the numbers stored in demos/bus-frequency-response/.
. "$(dirname "$0")/lib.sh"
D=demos/bus-frequency-response
EXP=$D/expected.txt
out=$(RIDECONT_BIN="$RC" sh $D/run.sh "$TMP/demo" 2>&1) && ok "demo runs" || { notok "demo runs" "$out"; finish; }
for f in nonlinear-10mm linear-10mm nonlinear-30mm linear-30mm; do
    for k in b s d; do [ -s "$TMP/demo/$k.$f" ] || notok "file $k.$f" "missing"; done
done
ok "branch files"
for p in driver-wrms driver-rms roof-wrms roof-rms; do
    sig=$(head -c 8 "$TMP/demo/$p.png" | od -An -tx1 | tr -d ' \n')
    [ "$sig" = 89504e470d0a1a0a ] && ok "$p.png" || notok "$p.png" "not a PNG ($sig)"
done
echo "$out" | grep -q "folds (jumps) at freq = 10.13" && ok "summary names the folds" || notok "summary names the folds" "$out"
echo "$out" | grep -q "ISO 2631-1 comfort: extremely uncomfortable" && ok "comfort class" || notok "comfort class" "$out"
grep -qi 'nan\|inf' "$TMP"/demo/b.* && notok "no NaN" "found" || ok "no NaN"
# column of a name in a b-file
col() { grep '^#   BR' "$1" | tr -s ' ' '\n' | grep -n "^$2\$" | cut -d: -f1 | awk '{print $1 - 1}'; }
peak() { c=$(col "$1" "$2"); grep -v '^#' "$1" | grep . | awk -v c="$c" 'BEGIN{m=-1e300} $c > m {m = $c} END {printf "%.10g", m}'; }
special() { grep -v '^#' "$1" | awk -v t="$2" '$3 == t {print $5}' | sed -n "${3}p"; }
check() { # name measured
    line=$(grep "^$1 " "$EXP")
    want=$(echo "$line" | awk '{print $2}')
    tol=$(echo "$line" | awk '{print $3}')
    if awk -v a="$2" -v b="$want" -v t="$tol" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t * (b < 0 ? -b : b)) }'; then
        ok "$1 = $2 (stored $want, tolerance $tol)"
    else
        notok "$1" "$2, stored $want, tolerance $tol"
    fi
}
B=$TMP/demo/b
check fold1_30mm "$(special $B.nonlinear-30mm LP 1)"
check fold2_30mm "$(special $B.nonlinear-30mm LP 2)"
check torus1_30mm "$(special $B.nonlinear-30mm TR 1)"
check torus2_30mm "$(special $B.nonlinear-30mm TR 2)"
check peak_driver_nl10 "$(peak $B.nonlinear-10mm 'wrms(driver)')"
check peak_driver_lin10 "$(peak $B.linear-10mm 'wrms(driver)')"
check peak_driver_nl30 "$(peak $B.nonlinear-30mm 'wrms(driver)')"
check peak_driver_lin30 "$(peak $B.linear-30mm 'wrms(driver)')"
check peak_roof_nl10 "$(peak $B.nonlinear-10mm 'wrms(roof)')"
check peak_roof_nl30 "$(peak $B.nonlinear-30mm 'wrms(roof)')"
# the linear model scales with the amplitude: at 30 Hz (the end point) exactly 3x (1e-9)
c=$(col $B.linear-10mm 'wrms(driver)')
l10=$(grep -v '^#' $B.linear-10mm | grep . | tail -1 | awk -v c="$c" '{print $c}')
l30=$(grep -v '^#' $B.linear-30mm | grep . | tail -1 | awk -v c="$c" '{print $c}')
awk -v a="$l30" -v b="$l10" 'BEGIN { r = a / (3 * b) - 1; exit !(r < 1e-9 && r > -1e-9) }' && ok "linear response scales with the amplitude" || notok "linear scaling" "$l30 vs 3 x $l10"
# the nonlinear deviation grows with the amplitude (peak ratio nonlinear / linear)
r10=$(awk -v a="$(peak $B.nonlinear-10mm 'wrms(driver)')" -v b="$(peak $B.linear-10mm 'wrms(driver)')" 'BEGIN{print a / b}')
r30=$(awk -v a="$(peak $B.nonlinear-30mm 'wrms(driver)')" -v b="$(peak $B.linear-30mm 'wrms(driver)')" 'BEGIN{print a / b}')
awk -v a="$r10" -v b="$r30" 'BEGIN { exit !(b - 1 > 5 * (a - 1) && a > 1) }' && ok "deviation grows with amplitude ($r10 -> $r30)" || notok "deviation grows" "$r10, $r30"
finish
