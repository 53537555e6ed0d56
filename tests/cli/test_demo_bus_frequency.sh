#!/bin/sh
# The main demo (make demo): the bus-full frequency response (tyres that can leave the road),
# nonlinear and linear, at 10 and 30 mm, and the period-2 branch at 30 mm; its files, PNGs,
# summary, the numbers stored in demos/bus-frequency-response/expected.txt, the structure of
# the branches (which special points, where the response is unstable, where the wheel is off
# the road), and that liftoff = 0 still gives the linear-tyre model's folds.
. "$(dirname "$0")/lib.sh"
D=demos/bus-frequency-response
EXP=$D/expected.txt
out=$(RIDECONT_BIN="$RC" sh $D/run.sh "$TMP/demo" 2>&1) && ok "demo runs" || { notok "demo runs" "$out"; finish; }
for f in nonlinear-10mm linear-10mm nonlinear-30mm linear-30mm period2-30mm; do
    for k in b s d; do [ -s "$TMP/demo/$k.$f" ] || notok "file $k.$f" "missing"; done
done
ok "branch files"
for p in driver-wrms driver-rms roof-wrms roof-rms tyre-fl; do
    sig=$(head -c 8 "$TMP/demo/$p.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')
    size=$(wc -c < "$TMP/demo/$p.png" 2>/dev/null || echo 0)
    [ "$sig" = 89504e470d0a1a0a ] && [ "$size" -gt 10000 ] && ok "$p.png" || notok "$p.png" "not a PNG ($sig, $size bytes)"
done
# TR1 within its stored tolerance (expected.txt: 2e-3 of 7.7209, the path moves it by 1e-3)
echo "$out" | grep -Eq "torus bifurcations at freq = 7\.7[123]" && ok "summary names the torus points" || notok "summary names the torus points" "$out"
echo "$out" | grep -Eq "period doublings at freq = 13\.(19|20)" && ok "summary names the period doublings" || notok "summary names the period doublings" "$out"
# no folds on the period-1 branches (the period-2 branch's start at the upper PD may fold within
# 1 mHz of it: see below)
p1sum=$("$RC" summary "$TMP"/demo/b.nonlinear-10mm "$TMP"/demo/b.linear-10mm "$TMP"/demo/b.nonlinear-30mm "$TMP"/demo/b.linear-30mm 2>&1)
echo "$p1sum" | grep -q "folds (jumps)" && notok "no folds" "$p1sum" || ok "no folds on the period-1 branches"
echo "$out" | grep -q "ISO 2631-1 comfort: extremely uncomfortable" && ok "comfort class" || notok "comfort class" "$out"
grep -qi 'nan\|inf' "$TMP"/demo/b.* && notok "no NaN" "found" || ok "no NaN"
# column of a name in a b-file
col() { grep '^#   BR' "$1" | tr -s ' ' '\n' | grep -n "^$2\$" | cut -d: -f1 | awk '{print $1 - 1}'; }
rows() { grep -v '^#' "$1" | grep .; }
peak() { c=$(col "$1" "$2"); rows "$1" | awk -v c="$c" 'BEGIN{m=-1e300} $c > m {m = $c} END {printf "%.10g", m}'; }
# the frequency of the peak: the vertex of the parabola through the largest row and its two
# neighbours (the largest row alone lies anywhere in the part of a broad peak that is within
# CURVE_TOL of its top: 8.31 or 8.87 Hz on the linear 10 mm branch for a peak at 8.685 Hz)
peakf() {
    c=$(col "$1" "$2")
    rows "$1" | awk -v c="$c" '{ n++; f[n] = $5; y[n] = $c }
        END {
            m = 1
            for (i = 2; i <= n; i++) if (y[i] > y[m]) m = i
            if (m == 1 || m == n) { printf "%.10g", f[m]; exit }
            d01 = (y[m] - y[m - 1]) / (f[m] - f[m - 1]); d12 = (y[m + 1] - y[m]) / (f[m + 1] - f[m])
            a = (d12 - d01) / (f[m + 1] - f[m - 1])
            printf "%.10g", 0.5 * (f[m - 1] + f[m]) - d01 / (2 * a)
        }'
}
special() { rows "$1" | awk -v t="$2" '$3 == t {print $5}' | sed -n "${3}p"; }
count() { rows "$1" | awk -v t="$2" '$3 == t {n++} END {print n + 0}'; }
# crossing K (1, 2, ...) of max(tyre_fl) through the static wheel load, interpolated
crossing() {
    c=$(col "$1" 'max(tyre_fl)')
    rows "$1" | awk -v c="$c" -v k="$2" -v W=25791.49 '
        n && (y0 - W) * ($c - W) < 0 && ++m == k { printf "%.10g", f0 + (W - y0) / ($c - y0) * ($5 - f0); exit }
        { y0 = $c; f0 = $5; n++ }'
}
# the largest relative deviation of COLUMN between a nonlinear branch and the linear one at the
# same frequency (the linear branch, monotone in frequency, interpolated by the parabola through
# the two rows around the frequency and the nearer third: the straight line between two rows
# of the curve control's long steps is 0.6 % off the curve at 11.7 Hz)
deviation() {
    awk -v y="$3" '
        FNR == 1 { fi++ }
        /^#/ && $2 == "BR" { for (j = 2; j <= NF; j++) if ($j == y) c = j - 1; next }
        /^#/ || !NF { next }
        fi == 1 { nf++; f[nf] = $5; v[nf] = $c; next }
        { nl++; g[nl] = $5; w[nl] = $c }
        END {
            k = 1
            for (i = 1; i <= nf; i++) {
                while (k < nl - 1 && g[k + 1] < f[i]) k++
                if (f[i] < g[k] || f[i] > g[k + 1]) continue
                j = (k > 1 && (k + 2 > nl || f[i] - g[k] < g[k + 1] - f[i])) ? k - 1 : k + 2
                x = f[i]; a = g[k]; b = g[k + 1]; e = g[j]
                if (j > nl)
                    lin = w[k] + (x - a) / (b - a) * (w[k + 1] - w[k])
                else
                    lin = w[k] * (x - b) * (x - e) / ((a - b) * (a - e)) + \
                        w[k + 1] * (x - a) * (x - e) / ((b - a) * (b - e)) + \
                        w[j] * (x - a) * (x - b) / ((e - a) * (e - b))
                d = (v[i] - lin) / lin; if (d < 0) d = -d
                if (d > m) m = d
            }
            printf "%.6g", m
        }' "$1" "$2"
}
check() { # name measured
    line=$(grep "^$1 " "$EXP")
    want=$(echo "$line" | awk '{print $2}')
    tol=$(echo "$line" | awk '{print $3}')
    if [ -n "$line" ] && [ -n "$2" ] &&
        awk -v a="$2" -v b="$want" -v t="$tol" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t * (b < 0 ? -b : b)) }'; then
        ok "$1 = $2 (stored $want, tolerance $tol)"
    else
        notok "$1" "${2:-missing}, stored ${want:-nothing}, tolerance $tol"
    fi
}
B=$TMP/demo/b
N10=$B.nonlinear-10mm L10=$B.linear-10mm N30=$B.nonlinear-30mm L30=$B.linear-30mm P2=$B.period2-30mm
check torus1_30mm "$(special $N30 TR 1)"
check torus2_30mm "$(special $N30 TR 2)"
check pd1_30mm "$(special $N30 PD 1)"
check pd2_30mm "$(special $N30 PD 2)"
check peak_driver_nl10 "$(peak $N10 'wrms(driver)')"
check peak_driver_lin10 "$(peak $L10 'wrms(driver)')"
check peak_driver_nl30 "$(peak $N30 'wrms(driver)')"
check peak_driver_lin30 "$(peak $L30 'wrms(driver)')"
check peak_roof_nl10 "$(peak $N10 'wrms(roof)')"
check peak_roof_nl30 "$(peak $N30 'wrms(roof)')"
check peakf_driver_nl10 "$(peakf $N10 'wrms(driver)')"
check peakf_driver_lin10 "$(peakf $L10 'wrms(driver)')"
check peakf_driver_nl30 "$(peakf $N30 'wrms(driver)')"
check peakf_driver_lin30 "$(peakf $L30 'wrms(driver)')"
check liftoff_up_nl10 "$(crossing $N10 1)"
check liftoff_down_nl10 "$(crossing $N10 2)"
check liftoff_up_nl30 "$(crossing $N30 1)"
check liftoff_up_lin30 "$(crossing $L30 1)"
check tyre_max_nl30 "$(peak $N30 'max(tyre_fl)')"
check deviation_driver_10 "$(deviation $N10 $L10 'wrms(driver)')"
check deviation_driver_30 "$(deviation $N30 $L30 'wrms(driver)')"
check peak_driver_p2 "$(peak $P2 'wrms(driver)')"
# the period-2 orbit at 14.5 Hz (UZ); tests/test_sim.c reproduces it by time integration
uz() { c=$(col "$1" "$2"); rows "$1" | awk -v c="$c" '$3 == "UZ" { printf "%.10g", $c; exit }'; }
check p2_14.5_max_travel_fl "$(uz $P2 'max(travel_fl)')"
check p2_14.5_min_travel_fl "$(uz $P2 'min(travel_fl)')"
check p2_14.5_max_tyre_fl "$(uz $P2 'max(tyre_fl)')"
check p2_14.5_min_tyre_fl "$(uz $P2 'min(tyre_fl)')"

# the structure of the branches: the special points, exactly
s10="$(count $N10 LP) $(count $N10 TR) $(count $N10 PD) $(count $N10 BP) $(count $L10 LP) $(count $L30 LP) $(count $L30 TR) $(count $L30 PD)"
[ "$s10" = "0 0 0 0 0 0 0 0" ] && ok "no special points at 10 mm and on the linear branches" || notok "special points at 10 mm / linear" "$s10"
s30="$(count $N30 LP) $(count $N30 TR) $(count $N30 PD) $(count $N30 BP)"
[ "$s30" = "0 2 2 0" ] && ok "30 mm: 2 TR, 2 PD, no LP or BP" || notok "30 mm special points (LP TR PD BP)" "$s30"
# stability along the 30 mm branch: unstable exactly between TR1 and TR2 and between PD1 and PD2
# (the rows at the points themselves may go either way); everything else stable
st=$(col $N30 STAB)
bad=$(rows $N30 | awk -v c="$st" -v t1="$(special $N30 TR 1)" -v t2="$(special $N30 TR 2)" \
    -v p1="$(special $N30 PD 1)" -v p2="$(special $N30 PD 2)" '
    $3 != "--" { next }
    { inside = ($5 > t1 && $5 < t2) || ($5 > p1 && $5 < p2); if ($c != (inside ? 0 : 1)) n++ }
    END { print n + 0 }')
[ "$bad" = 0 ] && ok "30 mm: unstable between the TR points and between the PD points only" || notok "30 mm stability" "$bad rows"
bad=$(rows $N10 | awk -v c="$(col $N10 STAB)" '$c != 1 { n++ } END { print n + 0 }')
[ "$bad" = 0 ] && ok "10 mm: stable everywhere" || notok "10 mm stability" "$bad unstable rows"
# the period-2 branch: response period two forcing periods at every point (1e-9), between the two
# period doublings, stable apart from its rows within 2 mHz of the PD points and its subcritical
# start: at the upper PD it starts unstable and folds within a few mHz (the rows before a first
# LP within 10 mHz of that PD; the start's width depends on the mesh: 0.5 mHz on 480 intervals,
# 0.02 mHz on 960, not resolved on the demo's 120; with NTST 90 the branch started 1-2 mHz from
# its own PD and zig-zagged through folds that moved with the rounding)
p2=$(rows $P2 | awk -v c="$(col $P2 PERIOD)" -v s="$(col $P2 STAB)" -v p1="$(special $N30 PD 1)" -v p2="$(special $N30 PD 2)" '
    { d = $c * $5 / 2 - 1; if (d < 0) d = -d; if (d > 1e-9) bad++
      if ($5 < p1 - 0.01 || $5 > p2 + 0.01) out++
      near = ($5 - p1 < 0.002 && p1 - $5 < 0.002) || ($5 - p2 < 0.002 && p2 - $5 < 0.002)
      if (!lp && $3 == "LP" && p2 - $5 < 0.01 && $5 - p2 < 0.01) { lp = 1; un -= start }
      if ($3 == "--" && $s != 1 && !near) { un++; if (!lp) start++ } n++ }
    END { print n + 0, bad + 0, out + 0, un + 0 }')
set -- $p2
[ "${1:-0}" -ge 10 ] && [ "$2" = 0 ] && [ "$3" = 0 ] && [ "$4" = 0 ] &&
    ok "period-2 branch: $1 points, period 2/f, between the PD points, stable" || notok "period-2 branch" "points, bad period, outside, unstable: $p2"
# softening at 30 mm: the nonlinear peak 1 Hz or more below the linear one and lower; at 10 mm
# within 0.2 Hz of it
awk -v a="$(peakf $N30 'wrms(driver)')" -v b="$(peakf $L30 'wrms(driver)')" -v c="$(peak $N30 'wrms(driver)')" \
    -v d="$(peak $L30 'wrms(driver)')" 'BEGIN { exit !(a < b - 1 && c < d) }' &&
    ok "30 mm: softening (the peak below the linear one in frequency and value)" || notok "30 mm softening" "peak frequencies and values differ"
awk -v a="$(peakf $N10 'wrms(driver)')" -v b="$(peakf $L10 'wrms(driver)')" 'BEGIN { d = a - b; exit !(d < 0.2 && d > -0.2) }' &&
    ok "10 mm: peak within 0.2 Hz of the linear one" || notok "10 mm peak frequency" "differs"
# where the wheel leaves the road (during part of each period): at 10 mm only the nonlinear
# model lifts it (the linear tyre never reaches the static load); at 30 mm the nonlinear wheel
# leaves the road in every period from 6.6 Hz up to 30 Hz
awk -v a="$(peak $L10 'max(tyre_fl)')" 'BEGIN { exit !(a < 25791) }' && ok "10 mm linear: the tyre never pulls on the road" || notok "10 mm linear tyre" "above the static load"
[ -n "$(crossing $N30 1)" ] && [ -z "$(crossing $N30 2)" ] && ok "30 mm: the wheel leaves the road in every period above $(crossing $N30 1) Hz" || notok "30 mm lift-off" "crossings at $(crossing $N30 1) $(crossing $N30 2)"
# the linear model scales with the amplitude: at 30 Hz (the end point) exactly 3x (1e-9)
c=$(col $L10 'wrms(driver)')
l10=$(rows $L10 | tail -1 | awk -v c="$c" '{print $c}')
l30=$(rows $L30 | tail -1 | awk -v c="$c" '{print $c}')
awk -v a="$l30" -v b="$l10" 'BEGIN { r = a / (3 * b) - 1; exit !(r < 1e-9 && r > -1e-9) }' && ok "linear response scales with the amplitude" || notok "linear scaling" "$l30 vs 3 x $l10"
# the nonlinear deviation grows with the amplitude: the largest relative difference from the
# linear response at the same frequency, more than three times larger at 30 mm than at 10 mm
d10=$(deviation $N10 $L10 'wrms(driver)')
d30=$(deviation $N30 $L30 'wrms(driver)')
awk -v a="$d10" -v b="$d30" 'BEGIN { exit !(b > 3 * a) }' && ok "deviation grows with amplitude ($d10 -> $d30)" || notok "deviation grows" "$d10, $d30"
# liftoff = 0: the earlier model with linear tyres, its folds at 30 mm (stored before the lift-off
# elements were added: 10.13413090 and 10.12323111 Hz, 1e-5)
"$RC" run constants/bus-full.ini --out "$TMP/old" --name old --force --quiet --set amp=0.03 \
    --set DSMAX=0.2 --set liftoff=0 > "$TMP/old.log" 2>&1 || notok "liftoff=0 run" "$(cat "$TMP/old.log")"
check linear_tyres_fold1_30mm "$(special "$TMP/old/b.old" LP 1)"
check linear_tyres_fold2_30mm "$(special "$TMP/old/b.old" LP 2)"
finish
