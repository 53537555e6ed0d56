#!/bin/sh
# demos/bus-road/run.sh [OUTDIR] — the city bus on a periodic rough road (the city-bus paper,
# Figs. 3-5): periodic steady-state histories of the driver's and a passenger's vertical
# displacement at 50 and 20 km/h, nonlinear against linearized, with nominal and half-stiffness
# main springs, and the branches continued in speed from 10 to 100 km/h. See README.md.
#
# OUTDIR defaults to demo-out/bus-road. The binary is $RIDECONT_BIN (default: bin/ridecont of
# this source tree); gnuplot must be on PATH (or $RIDECONT_GNUPLOT). QUICK=1 skips the speed
# branches over 10-100 km/h: the histories then come from orbits computed directly at 20 and
# 50 km/h (the same orbits as the branches' UZ points: the mesh is fixed) and only the
# window 88.9-90.2 km/h of the nominal nonlinear branch is continued (what make check runs).
# shellcheck disable=SC2086 # $LIN, $HALF and $a are lists of options, split on purpose
set -eu
DEMO=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$DEMO/../.." && pwd)
RC=${RIDECONT_BIN:-$ROOT/bin/ridecont}
case $RC in /*) ;; */*) RC=$(pwd)/$RC ;; esac # the plots run in OUTDIR
GP=${RIDECONT_GNUPLOT:-gnuplot}
OUT=${1:-demo-out/bus-road}
QUICK=${QUICK:-0}
INI=$DEMO/bus-road.ini
export OPENBLAS_NUM_THREADS=1
# one thread per run unless told otherwise: the runs are small, and on a busy 2-core machine the
# engine's parallel condensation (OpenMP) made them up to twice as slow
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
[ -x "$RC" ] || { echo "run.sh: no ridecont at $RC (make, or set RIDECONT_BIN)" >&2; exit 2; }
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)

HALF="--set k_front=7.5e4 --set k_rear=1.25e5" # the city-bus paper's Fig. 4: main springs at half stiffness
LIN="--set model=linear"                       # the linearization about static equilibrium

run() { # NAME [--set ...]: one run into OUT/{b,s,d}.NAME
    run_name=$1
    shift
    "$RC" run "$INI" --out "$OUT" --name "$run_name" --force --quiet "$@"
}
# label_at NAME V: the label of the UZ point at speed V in OUT/b.NAME
label_at() {
    awk -v v="$2" '/^#/ { next } NF && $3 == "UZ" && $5 + 0 == v + 0 { print $4; exit }' "$OUT/b.$1"
}
# col NAME COLUMN: the column of the first row of OUT/b.NAME
col() {
    awk -v c="$2" '/^#/ && $2 == "BR" { for (j = 2; j <= NF; j++) if ($j == c) k = j - 1; next }
                   /^#/ || !NF { next } { print $k; exit }' "$OUT/b.$1"
}

# 1. The branches in speed (nominal and half-stiffness springs, nonlinear and linearized), each
#    with UZ labels at 20 and 50 km/h; the histories are restarted from those labels into
#    single-orbit files nl-50, lin-50, ... (label 1 each), so that they plot side by side. The
#    nonlinear runs start from the linearized orbit at their first speed (Newton converges
#    from it in a few iterations; the engine's own start, from the response of the
#    period-averaged linearization, needs the slower continuation from zero forcing here).
nl_from_lin() { # NAME LINEAR-NAME [--set ...]: a nonlinear run from label 1 of OUT/s.LINEAR-NAME
    nl_name=$1 lin=$2
    shift 2
    st=0
    run "$nl_name" --from "$OUT/s.$lin" --restart 1 "$@" || st=$?
    # exit status 1: Newton did not converge from the linearized orbit; start as the engine does
    if [ $st = 1 ]; then run "$nl_name" "$@"; elif [ $st != 0 ]; then exit $st; fi
}
if [ "$QUICK" = 1 ]; then
    for V in 20 50; do
        run "lin-$V" --set V=$V --set NMX=0 $LIN
        run "half-lin-$V" --set V=$V --set NMX=0 $LIN $HALF
        nl_from_lin "nl-$V" "lin-$V" --set V=$V --set NMX=0
        nl_from_lin "half-$V" "half-lin-$V" --set V=$V --set NMX=0 $HALF
    done
    run speed-nl --set V=88.9 --set STOP=90.2
else
    for c in lin half-lin nl half; do
        case $c in
        lin) echo "run.sh: speed branch lin, 10-100 km/h"; run speed-lin $LIN ;;
        half-lin) echo "run.sh: speed branch half-lin, 10-100 km/h"; run speed-half-lin $LIN $HALF ;;
        nl) echo "run.sh: speed branch nl, 10-100 km/h"; nl_from_lin speed-nl speed-lin ;;
        half) echo "run.sh: speed branch half, 10-100 km/h"; nl_from_lin speed-half speed-half-lin $HALF ;;
        esac
        case $c in nl) a= ;; lin) a=$LIN ;; half) a=$HALF ;; half-lin) a="$LIN $HALF" ;; esac
        for V in 20 50; do
            lab=$(label_at "speed-$c" $V)
            [ -n "$lab" ] || { echo "run.sh: no UZ at $V km/h in b.speed-$c" >&2; exit 1; }
                run "$c-$V" --from "$OUT/s.speed-$c" --restart "$lab" --set NMX=0 $a
        done
    done
fi

# 2. Histories over one response period: driver and passenger of two orbits (label 1 of two
#    single-orbit files) on one plot, each curve in its own colour, against t, or against the
#    phase tau = t / T (0 to 1: one road period, 100 m) when the speeds differ.
history() { # PNG TITLE A LEGEND-A B LEGEND-B [tau]
    "$RC" plot "$OUT/s.$3:1" --legend "$4" "$OUT/s.$5:1" --legend "$6" --y zdriver --y zpassenger \
        ${7:+--x "$7"} --title "12 m city bus on the periodic rough road: $2" -o "$OUT/$1" --quiet
}
history fig3-50kmh.png "50 km/h, nominal springs (city-bus paper, Fig. 3)" nl-50 nonlinear lin-50 linearized
history fig4-50kmh-half.png "50 km/h, main springs at half stiffness (Fig. 4)" \
    half-50 nonlinear half-lin-50 linearized
history fig5-20kmh.png "20 km/h, nominal springs (the speed of Fig. 5)" nl-20 nonlinear lin-20 linearized
history fig4-20kmh-half.png "20 km/h, main springs at half stiffness" half-20 nonlinear half-lin-20 linearized
history fig5-50-vs-20kmh.png "nonlinear, 50 and 20 km/h over one road period, 100 m (Fig. 5)" \
    nl-50 "50 km/h" nl-20 "20 km/h" tau
history fig4-nominal-vs-half.png "50 km/h, nonlinear: nominal and half-stiffness springs" \
    nl-50 nominal half-50 "half stiffness"

# 3. The speed branches.
if [ "$QUICK" = 1 ]; then
    "$RC" plot "$OUT/b.speed-nl" --legend "nonlinear" --y 'rms(zdriver)' --y 'rms(zpassenger)' \
        -o "$OUT/speed.png" --quiet \
        --title "12 m city bus on the periodic rough road, nominal springs: 88.9-90.2 km/h"
else
    (cd "$OUT" &&
        "$RC" plot b.speed-nl b.speed-lin --y 'rms(zdriver)' --y 'rms(zpassenger)' -o speed.png --quiet \
            --title "RMS vertical displacement against speed: nominal springs, nonlinear and linearized" &&
        "$RC" plot b.speed-half b.speed-half-lin --y 'rms(zdriver)' --y 'rms(zpassenger)' \
            -o speed-half.png --quiet \
            --title "RMS vertical displacement against speed: half-stiffness springs" &&
        "$RC" plot b.speed-nl b.speed-lin --y 'min(travel_fl)' --y 'min(travel_rl)' -o speed-travel.png \
            --ref '-0.06=bump stops' --quiet \
            --title "largest jounce (bump stops at -0.06 m, dotted): nominal springs" &&
        "$RC" plot b.speed-nl --y 'max(tdefl_fr)' --y 'max(tdefl_rr)' -o speed-liftoff.png --quiet \
            --ref '0.027149=front lift-off' --ref '0.022297=rear lift-off' \
            --title "largest tyre extension (dotted: lift-off above 0.02715 m front, 0.02230 m rear)")
fi

# 4. The road profile over one period (left track; the right one is shifted by 1 m).
awk '
    /^\[/ { inroad = tolower($0) ~ /^\[input road\]/; key = ""; next }
    !inroad { next }
    {
        line = $0
        sub(/[;#].*/, "", line)
        if (line ~ /^[A-Za-z_]+ *=/) { key = line; sub(/ *=.*/, "", key); sub(/^[^=]*=/, "", line) }
        else if (line !~ /^[ \t]/) key = ""
        if (key != "amplitudes" && key != "phases") next
        gsub(/,/, " ", line)
        n = split(line, v, " ")
        for (i = 1; i <= n; i++) if (key == "amplitudes") A[++na] = v[i]; else P[++np] = v[i]
    }
    END {
        pi = atan2(0, -1)
        for (j = 0; j <= 2000; j++) {
            x = 100 * j / 2000; r = 0; rr = 0
            for (k = 1; k <= na; k++) {
                r += A[k] * sin(k * 2 * pi * x / 100 + P[k])
                rr += A[k] * sin(k * 2 * pi * (x + 1) / 100 + P[k])
            }
            printf "%.3f %.6f %.6f\n", x, r, rr
        }
    }' "$INI" > "$OUT/road.dat"
cat > "$OUT/road.gp" <<EOF
set terminal pngcairo size 900,400 font 'sans,11' noenhanced
set output '$OUT/road.png'
set grid
set key below
set title 'bus-road.ini: the road over one period (50 harmonics, ISO 8608 G0 = 1.6e-3 m^3)'
set xlabel 'distance along the road [m]'
set ylabel 'road height [m]'
plot '$OUT/road.dat' using 1:2 with lines lw 2 lc rgb '#0072B2' title 'left track', \\
     '' using 1:3 with lines lw 1 lc rgb '#D55E00' title 'right track (left shifted 1 m)'
EOF
"$GP" "$OUT/road.gp"

# 5. The numbers: OUT/summary.txt, one "key value" per line (compared with expected.txt by
#    tests/cli/test_demo_bus_road.sh).
{
    echo "# demos/bus-road summary ($( [ "$QUICK" = 1 ] && echo quick || echo full ) run)"
    for c in nl lin half half-lin; do
        for V in 20 50; do
            for y in zdriver zpassenger; do
                echo "$c-$V.max($y) $(col "$c-$V" "max($y)")"
                echo "$c-$V.min($y) $(col "$c-$V" "min($y)")"
            done
            # the deepest jounce and rebound over the four corners (stops at -0.06 and 0.08 m)
            lo=1 hi=-1
            for w in fl fr rl rr; do
                lo=$(awk -v a="$lo" -v b="$(col "$c-$V" "min(travel_$w)")" 'BEGIN { print (b < a) ? b : a }')
                hi=$(awk -v a="$hi" -v b="$(col "$c-$V" "max(travel_$w)")" 'BEGIN { print (b > a) ? b : a }')
            done
            echo "$c-$V.min(travel) $lo"
            echo "$c-$V.max(travel) $hi"
            echo "$c-$V.stable $(col "$c-$V" STAB)"
        done
    done
    # the largest difference between the nonlinear and the linearized history at one instant
    # (both on the same fixed mesh, so the rows are at the same times)
    for p in nl-20:lin-20 nl-50:lin-50 half-20:half-lin-20 half-50:half-lin-50; do
        for y in zdriver zpassenger; do
            d=$(paste "$OUT/s.${p%:*}" "$OUT/s.${p#*:}" | awk -v y="$y" '
                /^#@/ { next }
                /^#/ { n = NF / 2 - 1; for (j = 2; j <= n + 1; j++) if ($j == y) k = j - 1; next }
                !NF { next }
                { if ($1 != $(1 + n)) { print "mesh"; exit } d = $k - $(k + n); if (d < 0) d = -d; if (d > m) m = d }
                END { if (m != "") print m }')
            echo "${p%:*}.nl-lin($y) $d"
        done
    done
    # special points of the speed branches: <branch>.<TY><n> and the speed, in branch order
    for f in "$OUT"/b.speed*; do
        name=$(basename "$f" | sed 's/^b\.//')
        awk -v n="$name" '/^#/ || !NF { next }
            $3 == "LP" || $3 == "PD" || $3 == "TR" || $3 == "BP" || $3 == "MX" {
                c[$3]++; printf "%s.%s%d %s\n", n, $3, c[$3], $5 }' "$f"
    done
    # the first speed on the nominal nonlinear branch at which a wheel leaves the road (a tyre
    # extends beyond its static compression), interpolated between the two rows around it
    if [ "$QUICK" != 1 ]; then
        awk '/^#/ && $2 == "BR" { for (j = 2; j <= NF; j++) if ($j ~ /^max\(tdefl_/) k[$j] = j - 1; next }
             /^#/ || !NF { next }
             {
                 for (c in k) {
                     d = (c ~ /_f/) ? 0.027149 : 0.022297; y = $(k[c])
                     if (y > d) {
                         v = (NR > 1 && (c in y0) && y0[c] < d) ? v0 + (d - y0[c]) / (y - y0[c]) * ($5 - v0) : $5
                         print "speed-nl.liftoff " v; exit
                     }
                     y0[c] = y
                 }
                 v0 = $5
             }' "$OUT/b.speed-nl"
    fi
} > "$OUT/summary.txt"
echo "run.sh: files in $OUT (summary.txt, *.png)"
