#!/bin/sh
# demos/bus-damper-degradation/run.sh [OUTDIR] — frequency responses of the city bus of
# constants/bus-full.ini (a vertical harmonic road displacement under the front-left wheel,
# the city-bus paper's Fig. 6) for the damper states eps = 1.0, 0.8, 0.6, 0.4, 0.2; the folds (jumps)
# with their frequencies and jump sizes; and the damper state below which hysteresis first
# appears, located by continuation of the fold curves in (eps, freq). See README.md.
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
# PARTS: the parts to run, blank-separated (default all of them, in this order): sweeps (the
# frequency responses, folds, fold curves, cusp checks and their plots), quarter, full, amp (the
# degradation maps) and summary (firsts.txt, summary.txt from what the others wrote). The parts
# write separate files, so they can also run as separate processes into one OUTDIR, the
# summary last.
PARTS=${PARTS:-sweeps quarter full amp summary}
has() { case " $PARTS " in *" $1 "*) return 0 ;; esac; return 1; }
for p in $PARTS; do
    case $p in sweeps | quarter | full | amp | summary) ;;
    *) echo "run.sh: PARTS: unknown part '$p' (sweeps, quarter, full, amp, summary)" >&2; exit 2 ;;
    esac
done
cd "$OUT"

AMP=0.015       # m: road amplitude under the front-left wheel (README: why this one)
TSTATIC=25792   # N: static load of a front wheel, (12000 x 0.38 / 2 + 350) kg x 9.80665 m/s^2
if [ "$QUICK" = 1 ]; then EPSS="0.6 0.4"; else EPSS="1.0 0.8 0.6 0.4 0.2"; fi

# CURVE_TOL = 0: the iteration count alone sets the steps (AUTO-07p's rule), as when
# expected.txt was made. With the curve control at DSMAX 0.05 the steps fall differently at
# eps 0.4 next to the fold at 7.5948 Hz, where two torus points lie 0.002 Hz apart: they fell
# into one step and were not detected (a sign change twice within a step).
run() { # NAME [--set ...]: bus-full.ini at the demo's amplitude into OUT/{b,s,d}.NAME
    run_name=$1
    shift
    "$RC" run "$INI" --out "$OUT" --name "$run_name" --force --quiet --set amp=$AMP \
        --set CURVE_TOL=0 "$@"
}
# the degradation map's functions (boundaries, first_appearance, map_plot) and col
. "$DEMO/map.sh"
lps() { # NAME: the values of the continued parameter at the LP points of OUT/b.NAME
    awk '/^#/ || !NF { next } $3 == "LP" { print $5 }' "$OUT/b.$1"
}

if has sweeps; then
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
# 3. Where hysteresis first appears. The two folds of a fold pair of the sweep at eps_lo lie
#    on one fold curve in the (f, eps) plane, which turns at a cusp (f*, eps*): above eps* the
#    region has no fold. The fold curve is continued (`fold = freq`: two-parameter
#    continuation of the LP, freq solved for) from each fold of the pair, upwards in eps; its
#    first LP in eps above eps_lo is the cusp. From both folds the same cusp is found when the
#    curve is well resolved; when one of them does not get there (the curve below a cusp can
#    wind through small spurious turns at NTST 60), the other gives it. DSMAX 0.01 on the curve:
#    with 0.05 the curve from the wheel-hop down fold stepped over the cusp and located an LP
#    0.0035 above it (README).
fold_curve() { # NAME EPS LABEL TOP: the fold curve from LP LABEL of the sweep at EPS, in eps
    #            from EPS - 0.05 to TOP; prints "eps f" of its first LP above EPS, or nothing
    "$RC" run "$INI" --out "$OUT/cusp" --name "$1" --force --quiet --set amp=$AMP \
        --from "$OUT/s.eps$2" --restart "$3" --set parameter=eps --set fold=freq --set DS=0.002 \
        --set DSMAX=0.01 --set NMX=1000 \
        --set STOP="$(awk -v e="$2" 'BEGIN { print e - 0.05 }'),$4" >/dev/null 2>&1 || true
    [ -f "$OUT/cusp/b.$1" ] || return 0
    fc=$(col "$OUT/cusp/b.$1" freq)
    awk -v e="$2" -v fc="$fc" '/^#/ || !NF { next } $3 == "LP" && $5 > e + 0.001 {
        print $5, $fc; exit }' "$OUT/cusp/b.$1"
}
cusp() { # NAME EPS_LO LAB_DOWN F_DOWN LAB_UP EPS_TOP: appends a line to cusps.txt
    cname=$1 elo=$2 ldown=$3 fdown=$4 lup=$5 etop=$6
    ra=$(fold_curve "$cname-up" "$elo" "$lup" "$etop")
    rb=$(fold_curve "$cname-down" "$elo" "$ldown" "$etop")
    best=$(printf '%s\n%s\n' "$ra" "$rb" | grep . | sort -g | tail -1)
    [ -n "$best" ] || { echo "run.sh: $cname: no cusp on the fold curves" >&2; return 1; }
    es=${best%% *} fs=${best#* }
    echo "$cname $fs $es $fdown ${ra:-- -} ${rb:-- -}" >> "$OUT/cusps.txt"
    echo "run.sh: $cname: hysteresis for eps < $es (cusp at $fs Hz)"
}
rm -rf "$OUT/cusp" "$OUT/cusps.txt"
mkdir -p "$OUT/cusp"
echo "# region f*[Hz] eps* f_sweep[Hz] eps_up f_up eps_down f_down  (the cusp: the first LP in eps" \
    "of the fold curves from the sweep's up and down folds ('-': that curve did not reach it);" \
    "f_sweep: the sweep-down fold frequency at the region's lowest eps)" > "$OUT/cusps.txt"
# each fold region, from the lowest eps at which it was seen: its sweep-down fold there and
# the sweep-up fold nearest to it
prev=
for e in $EPSS; do
    above=$prev
    prev=$e
    [ -n "$above" ] || continue
    awk -v e="$e" '$1 == e && $2 == "LP" && $4 == "down" { print $5, $3 }' "$OUT/folds.txt" |
        while read -r f ldown; do
            # a region already seen at the sweep above is located from there
            awk -v a="$above" -v f="$f" '$1 == a && $2 == "LP" && $4 == "down" &&
                ($5 - f < 0.1 * f && f - $5 < 0.1 * f) { found = 1 } END { exit !found }' \
                "$OUT/folds.txt" && continue
            lup=$(awk -v e="$e" -v f="$f" '$1 == e && $2 == "LP" && $4 == "up" && $5 > f &&
                (u == "" || $5 < u) { u = $5; l = $3 } END { print l }' "$OUT/folds.txt")
            [ -n "$lup" ] || lup=$ldown
            top=$(awk -v a="$above" 'BEGIN { print a + 0.1 }')
            cusp "f$f-eps$e" "$e" "$ldown" "$f" "$lup" "$top"
        done
done

# 4. Check of each cusp by two frequency sweeps over f* +- 3 %: a fold pair 0.005 below eps*,
#    none 0.005 above it.
rm -f "$OUT/cusp-checks.txt"
while read -r cname fs es _; do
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
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'rms(driver)' -o fr-driver.png --quiet \
    --title "bus-full, front-left road $AMP m: RMS driver-seat acceleration, eps = $(echo $EPSS | tr ' ' '/')"
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'rms(driver)' -o fr-driver-body.png --xrange 0.5:2 --quiet \
    --title "RMS driver-seat acceleration, 0.5-2 Hz (body roll 0.71 Hz, pitch 1.0 Hz, bounce 1.2 Hz)"
# the wheel-hop region enlarged: the folds and torus points of the softening resonance
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'rms(driver)' -o fr-driver-hop.png --xrange 7:9.5 --quiet \
    --title "RMS driver-seat acceleration, 7-9.5 Hz (front-left wheel hop, the wheel leaving the road)"
# shellcheck disable=SC2086
"$RC" plot $ebr --y 'max(travel_fl)' -o fr-travel.png --ref '0.08=rebound stop' --quiet \
    --title "front-left suspension travel, largest extension (rebound stop at 0.08 m, dotted)"
# the fold curves of each region in the (freq, eps) plane: the region with hysteresis lies
# between its branches, below the cusp (LP)
[ -f cusps.txt ] && while read -r cname _; do
    case $cname in \#*) continue ;; esac
    fl=""
    for k in up down; do [ -f "cusp/b.$cname-$k" ] && fl="$fl cusp/b.$cname-$k"; done
    # shellcheck disable=SC2086
    "$RC" plot $fl --x freq --y eps -o "cusp-$cname.png" --quiet \
        --title "fold curves from the folds of the sweep ($cname): hysteresis below the cusp (LP)"
done < cusps.txt
fi

# 6. The degradation maps (map.sh): for each model, the boundaries in (frequency, second
#    parameter) from the source that `boundaries` chooses (MAP_SOURCE: loci, the default, the
#    LP, TR and PD points of a coarse grid of frequency responses followed as two-parameter
#    loci; grid, frequency responses at every grid level), the first appearance of each kind of
#    region (the loci's turning points, checked by two sweeps; grid: bisection), and the PNG.
#    QUICK: the quarter car from eps 0.8 to 0.9 only (where its first torus region appears).
#    CURVE_TOL=0 for the same reason as in run() above: the maps' values were computed with
#    AUTO-07p's step rule.
QINI=$ROOT/constants/bus-quarter.ini
if [ "$QUICK" = 1 ]; then QGRID=0.8:0.05:0.9; else QGRID=0.1:0.05:1; fi
if has quarter; then
    echo "run.sh: degradation map of the quarter car, eps = $QGRID"
    boundaries quarter "$QINI" eps $QGRID down NTST=120 IAD=0 DSMAX=0.05 CURVE_TOL=0
    first_appearance quarter "$QINI" eps down 0.002 NTST=120 IAD=0 DSMAX=0.05 CURVE_TOL=0
    map_plot quarter "damper state eps (1 = nominal)" \
        "bus quarter car (constants/bus-quarter.ini), sinusoidal road 15 mm: periodic response against damper state"
fi
if [ "$QUICK" != 1 ] && has full; then
    echo "run.sh: degradation map of bus-full, eps = 0.1:0.05:1"
    # its loci with DSMAX 0.05 and the curve control: a third of the CPU time of DSMAX 0.01; the
    # adaptive mesh (IAD 3) kept: on the seed's mesh (IAD 0) the loci are step-independent but
    # not more accurate (README, "The loci's steps"). The body band's loci and their checks on
    # NTST 120: there the suspension hits both stops and the excited tyre leaves the road every
    # period, and at NTST 60 its TR loci ended at MX and its PD loci at false flip-Neimark-Sacker
    # points next to eps 0.1 (README, "bus-full's body band: the mesh"); its PD loci are
    # continued through their codimension-two points (LOCUS_PAST); a body-band TR locus that
    # ends at MX on NTST 120 is followed again on NTST 240 (LOCUS_RETRY_TR_body: six of them
    # ended at MX, all six come back to eps 0.1 on NTST 240)
    # (map.sh reads these variables: locus_sets, locus_follow, confirm_kind)
    # shellcheck disable=SC2034
    {
        LOCUS_SETS="DSMAX=0.05 CURVE_TOL=0.01"
        LOCUS_SETS_LP_body="NTST=120" LOCUS_SETS_TR_body="NTST=120" LOCUS_SETS_PD_body="NTST=120"
        LOCUS_PAST=8 LOCUS_RETRY_TR_body="NTST=240"
    }
    boundaries full "$INI" eps 0.1:0.05:1 down amp=$AMP DSMAX=0.05 CURVE_TOL=0
    # shellcheck disable=SC2034
    {
        LOCUS_SETS='' LOCUS_SETS_LP_body='' LOCUS_SETS_TR_body='' LOCUS_SETS_PD_body='' LOCUS_PAST=''
        CONFIRM_SETS_body="NTST=120"
    }
    first_appearance full "$INI" eps down 0.002 amp=$AMP DSMAX=0.05 CURVE_TOL=0
    # shellcheck disable=SC2034
    CONFIRM_SETS_body=
    # shellcheck disable=SC2046
    map_plot full "damper state eps (1 = nominal)" \
        "bus-full (constants/bus-full.ini), road 15 mm under the front-left wheel: periodic response against damper state" \
        $(ls cusp/b.* 2>/dev/null)
fi
if [ "$QUICK" != 1 ] && has amp; then
    echo "run.sh: bus-full at eps = 1 against the amplitude, 10-30 mm"
    boundaries amp "$INI" amp 0.01:0.002:0.03 up eps=1 DSMAX=0.05 CURVE_TOL=0
    first_appearance amp "$INI" amp up 0.0001 eps=1 DSMAX=0.05 CURVE_TOL=0
    map_plot amp "road amplitude under the front-left wheel [m]" \
        "bus-full (constants/bus-full.ini), nominal dampers (eps = 1): periodic response against the road amplitude"
fi
has summary || exit 0
# the table of first appearances, every map
{
    echo "# map kind band y_present y_absent y* f*[Hz] [f_past f_before confirmed]  (kind: jump = several periodic"
    echo "# responses, torus = unstable to quasi-periodic motion, pd = period doubling; band: body (f < 4 Hz) or hop"
    echo "# (f > 4 Hz); y: eps, amp for the amp map; y_present, y_absent: the grid levels either side; loci: y*, f*"
    echo "# the locus's turning point, f_past and f_before where the check sweeps past it and before it saw the"
    echo "# kind ('-': not), confirmed 1 when seen past and not before; grid: y* the middle of the bisection"
    echo "# bracket, f* where the sweep there saw it)"
    for mp in quarter full amp; do
        [ -f "map-$mp/tips.txt" ] && awk -v m=$mp '{ print m, $0 }' "map-$mp/tips.txt"
    done
} > firsts.txt

# 7. The numbers: summary.txt, "key value" per line (compared with expected.txt by
#    tests/cli/test_demo_bus_damper.sh).
{
    echo "# demos/bus-damper-degradation summary ($( [ "$QUICK" = 1 ] && echo quick || echo full ) run)"
    awk '!/^#/ { c[$1 $2]++; k = "eps" $1 "." $2 c[$1 $2]; print k ".f " $5
                 if ($7 != "-") print k ".jump " $8; if ($10 != "-") print k ".jump_travel " $11 }' folds.txt
    for e in $EPSS; do echo "eps$e.nLP $(lps "eps$e" | grep -c . || true)"; done
    if [ -f cusps.txt ]; then
        awk '!/^#/ { print "cusp." $1 ".f " $2; print "cusp." $1 ".eps " $3 }' cusps.txt
        awk '{ print "check." $1 "." $2 ".nLP " NF - 2 }' cusp-checks.txt
        awk '!/^#/ && $3 > m { m = $3; f = $2; fs = $4 }
             END { print "threshold.eps " m; print "threshold.f " f; print "threshold.f_sweep " fs }' cusps.txt
    fi
    awk '!/^#/ { k = "first." $1 "." $2 "." $3; print k ".y " $6; print k ".f " $7
                 if (NF >= 10) print k ".confirmed " $10 }' firsts.txt
    # the TR points of the quarter car at eps 0.85 (the test compares them with a direct run):
    # the UZ points of its TR loci there (the grid source: the grid sweep's TR points)
    if [ "$(cat map-quarter/source)" = loci ]; then
        awk '$1 == "TR" && $2 == 0.85 { print $3 }' map-quarter/loci.pts
    else awk '$1 == "P" && $2 == 0.85 && $3 == "TR" { print $4 }' map-quarter/map.txt; fi |
        sort -g | awk '{ printf "map.quarter.eps0.85.TR%d.f %s\n", NR, $1 }'
    # the largest distance between a point of a sweep of the seed grid and the nearest point
    # of a locus of its type at that level, per map (checks.txt)
    for mp in quarter full amp; do
        [ -f "map-$mp/checks.txt" ] && awk -v m=$mp '$1 == "sweep" && $5 != "-" && $5 > d { d = $5 }
            $1 == "sweep" && $5 == "-" { u++ } END { print "map." m ".sweep_to_locus " d + 0; print "map." m ".sweep_unfollowed " u + 0 }' "map-$mp/checks.txt"
    done
} > summary.txt
echo "run.sh: files in $OUT (summary.txt, folds.txt, cusps.txt, firsts.txt, *.png, map-*/)"
