#!/bin/sh
# Loci through the rounded corners of the force laws: the bus quarter car's fold curve (LP
# locus in damper state eps, frequency free) from the fold at 1.4701 Hz of its frequency
# response at eps = 0.6 (NTST 120, uniform mesh; demos/bus-damper-degradation/README.md gives
# the same runs). The orbit there lifts the wheel and reaches the digressive damper's knees, so
# the collocation points cross the ends of rounded corners all along the locus. With the C1
# (parabolic) rounding the locus's extended system had a Jacobian that jumps there and the
# locus ended at MX after 25 steps upwards and 139 downwards; with the C2 rounding
# (doc/models.md, "Rounded corners"; doc/methods.md §9) the downward direction runs its 160
# steps. The upward one turns in eps at 0.6015, 0.5923 and 0.6061 and then comes back to its
# turning point at 0.5923 (point 29): from there it went on along the path it had followed,
# its LP rows repeating to 14 digits for 5500+ points. It ends there now, with the note that
# it returns to a point located before (doc/manual.md, "A branch that returns to itself").
. "$(dirname "$0")/lib.sh"
QC=constants/bus-quarter.ini
rows() { grep -v '^#' "$1" | grep .; }
expect_exit "frequency response at eps = 0.6" 0 "" "$RC" run "$QC" --out "$TMP" --name q \
    --quiet --set eps=0.6 --set NTST=120 --set IAD=0 --set DSMAX=0.05 --set CURVE_TOL=0
lab=$(rows "$TMP/b.q" | awk '$3 == "LP" && $5 > 1.46 && $5 < 1.48 { print $4; exit }')
[ -n "$lab" ] && ok "the fold near 1.4701 Hz (label $lab)" || notok "the fold near 1.4701 Hz" none
for d in up down; do
    [ $d = up ] && ds=0.005 || ds=-0.005
    expect_exit "fold curve $d: no MX" 0 "" "$RC" run "$QC" --out "$TMP" --name "lp-$d" \
        --quiet --from "$TMP/s.q" --restart "${lab:-3}" --set NTST=120 --set IAD=0 \
        --set parameter=eps --set free=freq --set DS=$ds --set DSMAX=0.01 --set CURVE_TOL=0 \
        --set STOP=0.1,0.75 --set NMX=$([ $d = up ] && echo 600 || echo 160)
    # (the point numbers count the located LP rows too)
    last=$(rows "$TMP/b.lp-$d" | tail -1 | awk '{ print $2, $3 }')
    if [ $d = down ]; then
        echo "$last" | awk '{ exit !($1 > 160 && $2 == "EP") }' &&
            ok "fold curve $d: NMX reached ($last)" || notok "fold curve $d: NMX reached" "last point $last"
    else
        # the branch ends at its first return: a last LP row with the columns (after the
        # point number and label, to 11 digits but for STAB and MU; the outputs' extrema are
        # refined to 1e-13 of their range) of an earlier one, the only repeat, and the d-file
        # says so
        rep=$(rows "$TMP/b.lp-$d" | awk '$3 == "LP" { k = ""; for (i = 5; i <= NF - 2; i++) k = k " " sprintf("%.10e", $i)
            n[k]++; if (n[k] == 2) { r++; p = $2 } } END { print r + 0, p + 0 }')
        echo "$last $rep" | awk '{ exit !($2 == "LP" && $3 == 1 && $4 == $1 && $1 < 160) }' &&
            ok "fold curve $d: ends where it returns to an earlier LP ($last)" ||
            notok "fold curve $d: ends at its first return" "last point $last, repeats/at: $rep"
        grep -q "point $(echo "$last" | cut -d' ' -f1) LP: the branch returns to point 29 (label 3)" \
            "$TMP/d.lp-$d" && ok "fold curve $d: the d-file notes the return" ||
            notok "fold curve $d: the d-file notes the return" "$(grep returns "$TMP/d.lp-$d")"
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
