#!/bin/sh
# Loci through the rounded corners of the force laws: the bus quarter car's fold curve (LP
# locus in damper state eps, frequency free) from the fold at 1.4701 Hz of its frequency
# response at eps = 0.6 (NTST 120, uniform mesh; demos/bus-damper-degradation/README.md gives
# the same runs). The orbit there lifts the wheel and reaches the digressive damper's knees, so
# the collocation points cross the ends of rounded corners all along the locus. With the C1
# (parabolic) rounding the locus's extended system had a Jacobian that jumps there and the
# locus ended at MX after 25 steps upwards and 139 downwards; with the C2 rounding
# (doc/models.md, "Rounded corners"; doc/methods.md §9) the downward direction runs its 160
# steps. The upward one zigzags in eps: a staircase of turning points (LP rows), cusps of the
# fold curve, whose arms lie 1e-3 apart in L2. With DSMAX 0.01 its corrector once converged
# onto the arm beyond a turn (point 36, 13 iterations, 4.7 steps from its prediction): the
# determinant of the bordered Jacobian changed sign, the branch ran back along that arm and
# returned to its turn at 0.5923 (point 29) at point 70, where the retrace guard ended it.
# Such a step is now rejected (the orientation test, doc/methods.md §5) and the branch follows
# the path that DSMAX 0.001 gives: its first 24 turns, stored below, to 1e-6 (1e-12 measured).
. "$(dirname "$0")/lib.sh"
QC=constants/bus-quarter.ini
rows() { grep -v '^#' "$1" | grep .; }
expect_exit "frequency response at eps = 0.6" 0 "" "$RC" run "$QC" --out "$TMP" --name q \
    --quiet --set eps=0.6 --set NTST=120 --set IAD=0 --set DSMAX=0.05 --set CURVE_TOL=0
lab=$(rows "$TMP/b.q" | awk '$3 == "LP" && $5 > 1.46 && $5 < 1.48 { print $4; exit }')
[ -n "$lab" ] && ok "the fold near 1.4701 Hz (label $lab)" || notok "the fold near 1.4701 Hz" none
# `predictor = quadratic` is the tangent on a locus: from the parabola's guess the upward curve
# took the turns at 0.613757 and 0.613711 (4.6e-5 apart) within one step, which the orientation
# test cannot see (two turns), and returned to its point 219 at point 238.
# the turns of the upward fold curve with DS = DSMAX = 0.001 (5000 steps, this version), the
# first 24 (to point 284 of the run below; 290 steps give 27)
TURNS="0.601517 0.592341 0.606127 0.598043 0.611417 0.603753 0.616805 0.612491 0.612604 0.608012
0.613757 0.613711 0.619012 0.618995 0.625184 0.620841 0.627486 0.627422 0.633350 0.625971 0.638019
0.634344 0.635034 0.631041"
for d in up down; do
    [ $d = up ] && ds=0.005 || ds=-0.005
    expect_exit "fold curve $d: no MX" 0 "" "$RC" run "$QC" --out "$TMP" --name "lp-$d" \
        --quiet --from "$TMP/s.q" --restart "${lab:-3}" --set NTST=120 --set IAD=0 \
        --set parameter=eps --set free=freq --set DS=$ds --set DSMAX=0.01 --set CURVE_TOL=0 \
        --set STOP=0.1,0.75 --set NMX=$([ $d = up ] && echo 290 || echo 160) --set predictor=quadratic
    # (the point numbers count the located LP rows too)
    last=$(rows "$TMP/b.lp-$d" | tail -1 | awk '{ print $2, $3 }')
    if [ $d = down ]; then
        echo "$last" | awk '{ exit !($1 > 160 && $2 == "EP") }' &&
            ok "fold curve $d: NMX reached ($last)" || notok "fold curve $d: NMX reached" "last point $last"
    else
        echo "$last" | awk '{ exit !($1 > 290 && $2 == "EP") }' &&
            ok "fold curve $d: NMX reached, no return to a point located before ($last)" ||
            notok "fold curve $d: NMX reached" "last point $last; $(grep returns "$TMP/d.lp-$d")"
        got=$(rows "$TMP/b.lp-$d" | awk '$3 == "LP" { printf "%s%.6f", n++ ? " " : "", $5 }')
        echo "$got" | awk -v want="$TURNS" '{ n = split(want, w, /[ \n]+/); if (NF < n) exit 1
            for (i = 1; i <= n; i++) { d = $i - w[i]; if (d > 1e-6 || d < -1e-6) exit 1 } }' &&
            ok "fold curve $d: its 24 turns those of DSMAX 0.001" ||
            notok "fold curve $d: its turns those of DSMAX 0.001" "got $got"
    fi
    rows "$TMP/b.lp-$d" | awk '$3 == "MX" { bad = 1 } END { exit bad }' &&
        ok "fold curve $d: no MX row" || notok "fold curve $d: no MX row" "found"
    grep -qi nan "$TMP/b.lp-$d" && notok "fold curve $d: no NaN" found || ok "fold curve $d: no NaN"
done
# the locus turns in eps (LP rows) and so spans a range around the seed in both directions
span=$(cat "$TMP/b.lp-up" "$TMP/b.lp-down" |
    grep -v '^#' | grep . | awk 'NR == 1 { lo = hi = $5 } { if ($5 < lo) lo = $5; if ($5 > hi) hi = $5 }
    END { printf "%.4f %.4f", lo, hi }')
echo "$span" | awk '{ exit !($1 < 0.59 && $2 > 0.605) }' && ok "eps spans $span" ||
    notok "eps spans below 0.59 and above 0.605" "$span"
finish
