#!/bin/sh
# The city-bus frequency response (the bus paper's Fig. 6): constants/bus-full.ini (tyres that
# can leave the road) under a vertical harmonic road displacement at the front-left wheel,
# continued in its frequency over 0.5-30 Hz, nonlinear and linearized, at 10 mm and 30 mm, and
# the period-2 branch that the 30 mm response's period doublings give rise to. Writes the
# b/s/d files and PNGs of the driver-seat and roof accelerations (rms and ISO 2631 weighted
# rms) and of the front-left tyre's lift-off into OUTDIR and prints the peaks, the
# bifurcations and the comfort classes.
#   demos/bus-frequency-response/run.sh [OUTDIR]      (default demo-out/bus-frequency-response)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
RC=${RIDECONT_BIN:-$top/bin/ridecont}
case $RC in /*) ;; */*) RC=$(pwd)/$RC ;; esac
OUT=${1:-$top/demo-out/bus-frequency-response}
MODEL=$top/constants/bus-full.ini
TSTATIC=25791   # N: static load of a front wheel, (12000 x 0.38 / 2 + 350) kg x 9.80665 m/s^2
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT"
start=$(date +%s)
# The steps: bus-full.ini's own, DSMAX 2 with the curve control (CURVE_TOL 0.01: the polyline
# through the points within 1 % of each output's range; doc/methods.md section 5), short at the
# peaks and the bifurcations, long where the response is straight. On the 30 mm branch the mesh,
# adapted every IAD steps, follows the steps, and the TR and PD points move with them: with
# DSMAX 0.2 and CURVE_TOL 0 the lower PD is 3.1e-3 Hz higher. Neither is exact: on a fixed
# NTST-480 mesh (NTST 240 and 360 agree to 1.3e-4 Hz) it is 13.20145 Hz, 2.6e-3 above this
# sequence's and 4.8e-4 below the other's; the other points are within 1e-3 Hz with both
# (expected.txt).
for a in 10 30; do
    amp=$(awk "BEGIN { print $a / 1000 }")
    for m in nonlinear linear; do
        "$RC" run "$MODEL" --out "$OUT" --name "$m-${a}mm" --force --quiet \
            --set amp="$amp" --set model="$m"
    done
done
# The period-2 branch: from the upper period doubling of the 30 mm branch (its last PD label)
# down in frequency (the engine switches to the doubled orbit, M = 2) to 13.21 Hz, 8 mHz above
# the lower one. Below, the branch folds within 1 mHz of that period doubling and comes back
# up as the same orbits shifted by one forcing period; STOP = LP1 would end it there on some
# meshes but, on the meshes that resolve it, at the fold within 1 mHz of the upper period
# doubling where it starts. NTST 120: the doubled orbit on twice the 30 mm branch's 60
# intervals, its stored mesh traversed twice, on which the stored PD is the period-2 branch's
# own start (on any other mesh the branch starts a few mHz from its own PD). Its orbit at
# 14.5 Hz is within 3e-5 of the time integration. On coarser meshes the first mHz of the branch
# are not resolved: with NTST 90 (45 intervals a period) and NTST 60 they hold one to six
# folds within 5 mHz of the PD, which move with the rounding and the steps; on meshes of 480
# and 960 intervals they are one fold, 0.5 and 0.02 mHz above the PD. UZ at 14.5 Hz: the orbit the test compares
# with a time integration.
pd=$(awk '/^#/ || !NF { next } $3 == "PD" { l = $4 } END { print l }' "$OUT/b.nonlinear-30mm")
[ -n "$pd" ] || { echo "run.sh: no period doubling on the 30 mm branch" >&2; exit 1; }
"$RC" run "$MODEL" --out "$OUT" --name period2-30mm --from "$OUT/s.nonlinear-30mm" \
    --restart "$pd" --force --quiet --set amp=0.03 --set DS=-0.01 \
    --set NTST=120 --set STOP=13.21,16.5 --set UZR=14.5
B="$OUT/b.nonlinear-10mm $OUT/b.linear-10mm $OUT/b.nonlinear-30mm $OUT/b.linear-30mm $OUT/b.period2-30mm"
# The five images come from one gnuplot process: each `plot` writes its gnuplot script (the
# data inline), and gnuplot runs the five, `reset` between them, instead of starting five
# times (0.35 of the plots' 0.55 s of CPU time were gnuplot's start-ups). The same gnuplot
# as `ridecont plot` would run: $RIDECONT_GNUPLOT, else the one on PATH.
GP=${RIDECONT_GNUPLOT:-gnuplot}
GPDIR=$(mktemp -d "${TMPDIR:-/tmp}/ridecont-demo.XXXXXX")
trap 'rm -rf "$GPDIR"' EXIT
# each branch file with its legend name (plot's --legend after the file it names)
plot_all() {
    "$RC" plot "$OUT/b.nonlinear-10mm" --legend "nonlinear, 10 mm" \
        "$OUT/b.linear-10mm" --legend "linearized, 10 mm" \
        "$OUT/b.nonlinear-30mm" --legend "nonlinear, 30 mm" \
        "$OUT/b.linear-30mm" --legend "linearized, 30 mm" \
        "$OUT/b.period2-30mm" --legend "nonlinear, 30 mm, period 2" --quiet "$@"
}
for p in driver roof; do
    for q in wrms rms; do
        case $q in wrms) what="ISO 2631-1 Wk-weighted rms";; rms) what="rms";; esac
        plot_all --y "$q($p)" -o "$OUT/$p-$q.png" --script "$GPDIR/$p-$q.gp" \
            --title "12 m city bus, road input at the front-left wheel: $p acceleration, $what"
    done
done
# the front-left tyre: its spring force k s at its largest; above the static load (dotted) the
# wheel is off the road (nonlinear) or the linear tyre pulls on the road (linear)
plot_all --y 'max(tyre_fl)' -o "$OUT/tyre-fl.png" --script "$GPDIR/tyre-fl.gp" \
    --ref "$TSTATIC=static load $TSTATIC N: above it the wheel is off the road" \
    --title "12 m city bus, road input at the front-left wheel: front-left tyre, largest force k s"
command -v "$GP" >/dev/null 2>&1 ||
    { echo "run.sh: $GP: not found; plotting needs gnuplot (Debian: apt-get install gnuplot-nox)" >&2; exit 1; }
for f in driver-wrms driver-rms roof-wrms roof-rms tyre-fl; do
    cat "$GPDIR/$f.gp"
    echo reset
done | "$GP"
end=$(date +%s)
echo "== city bus, vertical harmonic excitation at the front-left wheel, 0.5-30 Hz =="
# shellcheck disable=SC2086
"$RC" summary $B --y 'wrms(driver)' --y 'wrms(roof)'
echo
echo "computed in $((end - start)) s; files in $OUT/:"
echo "  branches  b.nonlinear-10mm b.linear-10mm b.nonlinear-30mm b.linear-30mm b.period2-30mm (and s., d.)"
echo "  plots     driver-wrms.png driver-rms.png roof-wrms.png roof-rms.png tyre-fl.png"
