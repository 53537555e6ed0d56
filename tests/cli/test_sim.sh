#!/bin/sh
# ridecont sim on the 30 mm bus-full response (demos/bus-frequency-response): the continued
# branch has torus bifurcations at 7.722 and 8.630 Hz and period doublings at 13.201 and
# 16.145 Hz. Integrated from the collocation orbits (perturbed by 1e-3 of each state's range),
# the motion must stay on the orbit below and above the torus interval (7.6, 8.7 Hz), become
# quasi-periodic inside it (7.8, 8.55 Hz), settle on a period-2 orbit inside the period-doubling
# interval (14.5 Hz) and stay on the stable orbit at 5 Hz; plus the history file, the figure
# and the input errors. About 25 s. NTST 120: sim calls the motion "the starting orbit" within
# 1 % of each state's range of it, so the collocation orbit must be closer than that: at 7.6 Hz
# the adapted NTST-60 mesh's orbit is 1.07 % off the integrated one (0.2 % before the corner
# rounding of the force laws was C2), NTST 80 0.14 %, NTST 120 0.064 %, a uniform NTST 240
# 6e-6 (either rounding).
. "$(dirname "$0")/lib.sh"
M=constants/bus-full.ini
"$RC" run $M --out "$TMP" --name bus --quiet --set amp=0.03 --set DSMAX=0.2 --set STOP=16.5 --set NTST=120 \
    --set UZR=5,7.6,7.8,8.55,8.7,14.5 >/dev/null 2>&1 && ok "bus branch" || { notok "bus branch" "run failed"; finish; }
# label of the UZ point at frequency F
lab() { grep '^#@ label=' -A1 "$TMP/s.bus" | awk -v f="$1" '/^#@ label=/ { split($2, a, "="); l = a[2] }
    /^#@ par/ { split($3, b, "="); if (b[2] + 0 > f - 1e-9 && b[2] + 0 < f + 1e-9) print l }'; }
sim() { f=$1; shift; "$RC" sim $M --from "$TMP/s.bus" --label "$(lab "$f")" --perturb 1e-3 \
    --out "$TMP" --name "f$f" --no-plot "$@" 2>&1; }
check() { # FREQ PATTERN [OPTIONS]: the result line of sim at FREQ matches PATTERN
    f=$1 pat=$2; shift 2
    out=$(sim "$f" "$@")
    echo "$out" | grep "result:" | grep -q -- "$pat" && ok "sim at $f Hz: $pat" ||
        notok "sim at $f Hz: $pat" "$(echo "$out" | grep -v '^  largest')"
}
[ -n "$(lab 7.8)" ] && ok "UZ labels" || notok "UZ labels" "$(grep '^#@ par' "$TMP/s.bus" | cut -c1-30)"
check 5 "the starting orbit, period 1" --periods 300 --rtol 1e-10
check 7.6 "the starting orbit, period 1" --periods 300 --rtol 1e-10
check 7.8 "quasi-periodic or irregular" --periods 300 --rtol 1e-8
check 8.55 "quasi-periodic or irregular" --periods 300 --rtol 1e-8
check 8.7 "the starting orbit, period 1" --periods 300 --rtol 1e-10
# the period-2 orbit attracts slowly (d_2 falls by about 3 % per period) and the small ranges of
# the rear wheels need the default rtol 1e-10 to bring d_2 below 1e-4
check 14.5 "period 2 .*not the starting orbit (period 1" --periods 600
# the history file: header, columns (t, 14 states, 5 outputs), 600 x 32 + 1 rows, finite
H=$TMP/h.f14.5
grep -q '^# result: periodic order=2' "$H" && ok "history header" || notok "history header" "$(head -5 "$H")"
ncols=$(grep -v '^#' "$H" | awk 'NR == 1 { print NF }')
nrows=$(grep -vc '^#' "$H")
[ "$ncols" = 20 ] && [ "$nrows" = 19201 ] && ok "history size" || notok "history size" "$ncols columns, $nrows rows"
grep -v '^#' "$H" | grep -qi 'nan\|inf' && notok "history finite" "NaN" || ok "history finite"
# t advances by T_F / 32: row 33 is one forcing period
awk '!/^#/ && ++n == 33 { d = $1 - 1 / 14.5; exit !(d < 1e-12 && d > -1e-12) }' "$H" && ok "history times" || notok "history times" "row 33"
# the figure and its script (when gnuplot is there)
if command -v gnuplot >/dev/null 2>&1; then
    "$RC" sim $M --from "$TMP/s.bus" --label "$(lab 8.55)" --periods 100 --rtol 1e-8 --record 40 \
        --out "$TMP" --name fig --y driver --phase wheel_fl.z,wheel_fl.vz -o "$TMP/fig.png" >/dev/null 2>&1
    sig=$(head -c 8 "$TMP/fig.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')
    [ "$sig" = 89504e470d0a1a0a ] && ok "figure" || notok "figure" "no PNG"
    grep -q "Poincaré section" "$TMP/h.fig.gp" && ok "figure script" || notok "figure script" "no Poincaré panel"
fi
# errors: exit 2 with the reason
expect_exit "unknown option" 2 "unknown option '--plot'" "$RC" sim $M --plot
expect_exit "existing history" 2 "exists (--force" sim 5 --periods 40 --record 34
expect_exit "label without file" 2 "go together" "$RC" sim $M --label 3
expect_exit "no such label" 2 "label 99" "$RC" sim $M --from "$TMP/s.bus" --label 99
expect_exit "too few periods" 2 "expected an integer >= 34" "$RC" sim $M --periods 10
expect_exit "record above periods" 2 "more than --periods" "$RC" sim $M --periods 40 --record 50
expect_exit "bad --y" 2 "no output or state" "$RC" sim $M --y nothing --periods 40 --record 34 --out "$TMP"
expect_exit "bad --phase" 2 "two state names" "$RC" sim $M --phase body.z --periods 40 --record 34 --out "$TMP"
expect_exit "bad parameter" 2 "freqq" "$RC" sim $M --set freqq=3 --out "$TMP"
# a fold-curve block (orbit and null vector) is not a starting orbit
D=demos/duffing/duffing.ini
"$RC" run $D --out "$TMP" --name duf --quiet --set NMX=400 >/dev/null 2>&1
lp=$(awk '!/^#/ && $3 == "LP" { print $4; exit }' "$TMP/b.duf")
"$RC" run $D --out "$TMP" --name fold --from "$TMP/s.duf" --restart "$lp" --set parameter=F \
    --set fold=omega --set NMX=3 --quiet >/dev/null 2>&1
expect_exit "fold-curve block" 2 "fold-curve block" "$RC" sim $D --from "$TMP/s.fold" --label 1 --out "$TMP"
expect_exit "not forced" 2 "not forced" "$RC" sim demos/hopf/brusselator.ini --out "$TMP" --periods 40 --record 34
finish
