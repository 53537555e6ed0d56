#!/bin/sh
# demos/bus-damper-degradation/run.sh [OUTDIR] — frequency responses of the city bus of
# constants/bus-full.ini (a vertical harmonic road displacement under the front-left wheel,
# papers/000 Fig. 6) for the damper states eps = 1.0, 0.8, 0.6, 0.4, 0.2; the folds (jumps)
# with their frequencies and jump sizes; and the damper state below which hysteresis first
# appears, located by continuation in eps at fixed frequencies. See README.md.
#
# OUTDIR defaults to demo-out/bus-damper-degradation. The binary is $RIDECONT_BIN (default:
# bin/ridecont of this source tree); gnuplot must be on PATH (or $RIDECONT_GNUPLOT).
# QUICK=1 (what make check runs): only the sweeps at eps = 0.6 and 0.4, their folds and plots
# (no threshold search; the test checks the threshold by two continuations in eps).
set -eu
DEMO=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$DEMO/../.." && pwd)
RC=${RIDECONT_BIN:-$ROOT/bin/ridecont}
case $RC in /*) ;; */*) RC=$(pwd)/$RC ;; esac # the plots run in OUTDIR
GP=${RIDECONT_GNUPLOT:-gnuplot}
OUT=${1:-demo-out/bus-damper-degradation}
QUICK=${QUICK:-0}
INI=$ROOT/constants/bus-full.ini
export OPENBLAS_NUM_THREADS=1
# one thread per run unless told otherwise: the runs are small, and on a busy 2-core machine the
# engine's parallel condensation (OpenMP) made them up to twice as slow
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
[ -x "$RC" ] || { echo "run.sh: no ridecont at $RC (make, or set RIDECONT_BIN)" >&2; exit 2; }
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)

AMP=0.015       # m: road amplitude under the front-left wheel (README: why this one)
TSTATIC=25792   # N: static load of a front wheel, (12000 x 0.38 / 2 + 350) kg x 9.80665 m/s^2
if [ "$QUICK" = 1 ]; then EPSS="0.6 0.4"; else EPSS="1.0 0.8 0.6 0.4 0.2"; fi
FTOL=0.0002     # relative width of the final frequency bracket of the threshold search

run() { # NAME [--set ...]: bus-full.ini at the demo's amplitude into OUT/{b,s,d}.NAME
    run_name=$1
    shift
    "$RC" run "$INI" --out "$OUT" --name "$run_name" --force --quiet --set amp=$AMP "$@"
}
lps() { # NAME: the values of the continued parameter at the LP points of OUT/b.NAME
    awk '/^#/ || !NF { next } $3 == "LP" { print $5 }' "$OUT/b.$1"
}

# 1. Frequency sweeps 0.5-30 Hz, one per damper state (DSMAX 0.05: halving it moves no fold
#    by more than 1e-4 Hz).
for e in $EPSS; do
    echo "run.sh: frequency response, eps = $e"
    run "eps$e" --set eps=$e --set DSMAX=0.05
done

# 2. The jumps (folds.awk): every point where a stable part of a branch ends, with the jump of
#    the driver-seat RMS acceleration and of the front-left suspension travel.
{
    echo "# eps TY LAB sweep f[Hz] rms(driver)[m/s^2]: at-point other-branch jump" \
        "max(travel_fl)[m]: at-point other-branch jump max(tyre_fl)[N] tension>static"
    for e in $EPSS; do
        awk -v label="$e" -v y1='rms(driver)' -v y2='max(travel_fl)' -v t='max(tyre_fl)' \
            -v tmax=$TSTATIC -f "$DEMO/folds.awk" "$OUT/b.eps$e"
    done
} > "$OUT/folds.txt"

if [ "$QUICK" != 1 ]; then
# 3. Where hysteresis first appears. A fold pair of a sweep at eps_lo (the "down" fold at
#    f_down, where a downward sweep leaves the branch, and the "up" fold at f_up > f_down) is the
#    section at eps_lo of a region of the (f, eps) plane bounded by two fold curves that meet
#    in a cusp at (f*, eps*), the largest eps with hysteresis there. The region is tilted: its
#    fold frequencies either fall as eps rises (the cusp lies below f_down: a hardening
#    resonance, bent to higher frequency by the stops, whose bend shrinks with more damping) or
#    rise (the cusp lies above f_up). Continued in eps at fixed f from above eps* (the next
#    sweep up has no fold) down to eps_lo - 0.05, the response passes both fold curves (two LP
#    in eps) for f between f* and the region's edge at the lowest eps, and neither beyond f*.
#    At f_down the continuation crosses the down-fold curve at eps_lo and the up-fold curve
#    above eps_lo when the frequencies fall (search downwards from f_down), below it when they
#    rise; then from f_up it crosses the down-fold curve above eps_lo (search upwards from
#    f_up). Steps of 5 % of f away from the start to a frequency without LP pair, then bisection
#    on f converges to f*, and the LP pair there, which closes up, gives eps*.
lp_pair() { # F EPS_TOP EPS_BOTTOM: the LP eps values at fixed frequency F (sorted), or nothing
    "$RC" run "$INI" --out "$OUT/cusp" --name "f$1" --force --quiet --set amp=$AMP \
        --set freq=$1 --set eps=$2 --set parameter=eps --set DS=-0.005 --set DSMAX=0.02 \
        --set STOP=$3 >/dev/null
    awk '/^#/ || !NF { next } $3 == "LP" { print $5 }' "$OUT/cusp/b.f$1" | sort -g
}
npair() { echo "$1" | grep -c . || true; }
# 1 when the LP pair (sorted, one per line) has its upper value above EPS + 0.002
upper_above() { echo "$1" | tail -1 | awk -v e="$2" '{ exit !($1 > e + 0.002) }'; }
cusp() { # NAME F_DOWN F_UP EPS_LO EPS_TOP: bisection; appends a line to cusps.txt (its header)
    cname=$1 fdn=$2 fup=$3 elo=$4 etop=$5
    ebot=$(awk -v e="$elo" 'BEGIN { print e - 0.05 }')
    fin=$fdn dir=-1
    pair=$(lp_pair "$fin" "$etop" "$ebot")
    if [ "$(npair "$pair")" -lt 2 ] || ! upper_above "$pair" "$elo"; then
        fin=$fup dir=1
        pair=$(lp_pair "$fin" "$etop" "$ebot")
        { [ "$(npair "$pair")" -ge 2 ] && upper_above "$pair" "$elo"; } ||
            { echo "run.sh: $cname: no LP pair above eps $elo at $fdn or $fup Hz" >&2; return 1; }
    fi
    fstart=$fin
    step=$(awk -v f="$fin" -v d="$dir" 'BEGIN { print d * 0.05 * f }')
    for _ in 1 2 3 4 5; do
        fout=$(awk -v f="$fin" -v s="$step" 'BEGIN { printf "%.6f", f + s }')
        [ "$(npair "$(lp_pair "$fout" "$etop" "$ebot")")" -lt 2 ] && break
        fin=$fout
        pair=$(lp_pair "$fin" "$etop" "$ebot")
    done
    fnone=$fout
    while awk -v a="$fin" -v b="$fout" -v t="$FTOL" 'BEGIN { d = b - a; if (d < 0) d = -d; exit !(d > t * a) }'; do
        fm=$(awk -v a="$fin" -v b="$fout" 'BEGIN { printf "%.6f", (a + b) / 2 }')
        p=$(lp_pair "$fm" "$etop" "$ebot")
        if [ "$(npair "$p")" -ge 2 ]; then fin=$fm pair=$p; else fout=$fm; fi
    done
    ea=$(echo "$pair" | head -1)
    eb=$(echo "$pair" | tail -1)
    echo "$cname $fin $eb $ea $fout $fstart $fnone" >> "$OUT/cusps.txt"
    echo "run.sh: $cname: hysteresis for eps < $eb (cusp near $fin Hz)"
}
rm -rf "$OUT/cusp" "$OUT/cusps.txt"
mkdir -p "$OUT/cusp"
echo "# region f*[Hz] eps* eps_a f_out[Hz] f_start[Hz] f_none[Hz]  (LP pair in eps at f*: eps_a..eps*," \
    "none at f_out, just beyond f*; the search started at f_start, a fold frequency of the sweep," \
    "and stepped to f_none)" \
    > "$OUT/cusps.txt"
# each fold region, from the lowest eps at which it was seen: its sweep-down fold there and
# the sweep-up fold nearest to it
prev=
for e in $EPSS; do
    above=$prev
    prev=$e
    [ -n "$above" ] || continue
    awk -v e="$e" '$1 == e && $2 == "LP" && $4 == "down" { print $5 }' "$OUT/folds.txt" |
        while read -r f; do
            # a region already seen at the sweep above is located from there
            awk -v a="$above" -v f="$f" '$1 == a && $2 == "LP" && $4 == "down" &&
                ($5 - f < 0.1 * f && f - $5 < 0.1 * f) { found = 1 } END { exit !found }' \
                "$OUT/folds.txt" && continue
            fu=$(awk -v e="$e" -v f="$f" '$1 == e && $2 == "LP" && $4 == "up" && $5 > f &&
                (u == "" || $5 < u) { u = $5 } END { print u }' "$OUT/folds.txt")
            [ -n "$fu" ] || fu=$f
            top=$(awk -v a="$above" 'BEGIN { print a + 0.1 }')
            cusp "f$f-eps$e" "$f" "$fu" "$e" "$top"
        done
done

# 4. Check of each cusp by two frequency sweeps over f* +- 3 %: a fold pair 0.005 below eps*,
#    none 0.005 above it.
rm -f "$OUT/cusp-checks.txt"
while read -r cname fs es ea fb f0 fn; do
    case $cname in \#*) continue ;; esac
    for d in -0.005 0.005; do
        e=$(awk -v e="$es" -v d="$d" 'BEGIN { printf "%.4f", e + d }')
        fa=$(awk -v f="$fs" 'BEGIN { printf "%.4f", 0.97 * f }')
        fz=$(awk -v f="$fs" 'BEGIN { printf "%.4f", 1.03 * f }')
        run "check-$cname-$e" --set eps=$e --set freq=$fa --set STOP=$fz --set DSMAX=0.005
        echo "$cname $e $(lps "check-$cname-$e" | tr '\n' ' ')" >> "$OUT/cusp-checks.txt"
    done
done < "$OUT/cusps.txt"
fi

# 5. Plots: the sweeps on one plot (stable solid, unstable dashed, special points labelled),
#    the body-mode range enlarged, the front-left suspension travel, the eps-continuations.
ebr=""
for e in $EPSS; do ebr="$ebr b.eps$e"; done
cd "$OUT"
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'rms(driver)' -o fr-driver.png --quiet \
    --title "bus-full, front-left road $AMP m: RMS driver-seat acceleration, eps = $(echo $EPSS | tr ' ' '/')"
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'rms(driver)' -o fr-driver-body.png --script fr-driver-body.gp --quiet \
    --title "RMS driver-seat acceleration, 0.5-2 Hz (body roll 0.71 Hz, pitch 1.0 Hz, bounce 1.2 Hz)"
sed 's/^set autoscale fix$/set autoscale fix\nset xrange [0.5:2]/' fr-driver-body.gp > fr-driver-body.gp.tmp
mv fr-driver-body.gp.tmp fr-driver-body.gp
"$GP" fr-driver-body.gp
# the wheel-hop region enlarged: the folds and torus points of the softening resonance
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'rms(driver)' -o fr-driver-hop.png --script fr-driver-hop.gp --quiet \
    --title "RMS driver-seat acceleration, 7-9.5 Hz (front-left wheel hop, the wheel leaving the road)"
sed 's/^set autoscale fix$/set autoscale fix\nset xrange [7:9.5]/' fr-driver-hop.gp > fr-driver-hop.gp.tmp
mv fr-driver-hop.gp.tmp fr-driver-hop.gp
"$GP" fr-driver-hop.gp
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'max(travel_fl)' -o fr-travel.png --script fr-travel.gp --quiet \
    --title "front-left suspension travel, largest extension (rebound stop at 0.08 m, dotted)"
sed 's/^plot /set arrow from graph 0, first 0.08 to graph 1, first 0.08 nohead lw 2 lc rgb "#777777" dt 3\nplot /' \
    fr-travel.gp > fr-travel.gp.tmp
mv fr-travel.gp.tmp fr-travel.gp
"$GP" fr-travel.gp
# the eps-continuations at three frequencies per fold region: the sweep's fold frequency
# (an S-curve with two folds), f* (the two folds merge) and the first one without folds
[ -f cusps.txt ] && while read -r cname fs es ea fb f0 fn; do
    case $cname in \#*) continue ;; esac
    es4=$(awk -v e="$es" 'BEGIN { printf "%.4f", e }')
    "$RC" plot "cusp/b.f$f0" "cusp/b.f$fs" "cusp/b.f$fn" --x eps --y 'rms(driver)' \
        -o "cusp-$cname.png" --quiet \
        --title "continuation in eps at fixed frequency (Hz, in the file names): folds for eps < $es4 only"
done < cusps.txt

# 6. The numbers: summary.txt, "key value" per line (compared with expected.txt by
#    tests/cli/test_demo_bus_damper.sh).
{
    echo "# demos/bus-damper-degradation summary ($( [ "$QUICK" = 1 ] && echo quick || echo full ) run)"
    awk '!/^#/ { c[$1 $2]++; k = "eps" $1 "." $2 c[$1 $2]; print k ".f " $5
                 if ($7 != "-") print k ".jump " $8; if ($10 != "-") print k ".jump_travel " $11 }' folds.txt
    for e in $EPSS; do echo "eps$e.nLP $(lps "eps$e" | grep -c . || true)"; done
    if [ -f cusps.txt ]; then
        awk '!/^#/ { print "cusp." $1 ".f " $2; print "cusp." $1 ".eps " $3 }' cusps.txt
        awk '{ print "check." $1 "." $2 ".nLP " NF - 2 }' cusp-checks.txt
        awk '!/^#/ && $3 > m { m = $3; f = $2; fo = $5 }
             END { print "threshold.eps " m; print "threshold.f " f; print "threshold.f_out " fo }' cusps.txt
    fi
} > summary.txt
echo "run.sh: files in $OUT (summary.txt, folds.txt, cusps.txt, *.png)"
