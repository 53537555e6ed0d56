#!/bin/sh
# The city-bus frequency response (the bus paper's Fig. 6): constants/bus-full.ini under a
# vertical harmonic road displacement at the front-left wheel, continued in its frequency over
# 0.5-30 Hz, nonlinear and linearized, at 10 mm and 30 mm. Writes the b/s/d files and PNGs of
# the driver-seat and roof accelerations (rms and ISO 2631 weighted rms) into OUTDIR and prints
# the peaks, the jump (fold) frequencies and the comfort classes.
#   demos/bus-frequency-response/run.sh [OUTDIR]      (default demo-out/bus-frequency-response)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
RC=${RIDECONT_BIN:-$top/bin/ridecont}
OUT=${1:-$top/demo-out/bus-frequency-response}
MODEL=$top/constants/bus-full.ini
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT"
start=$(date +%s)
for a in 10 30; do
    amp=$(awk "BEGIN { print $a / 1000 }")
    for m in nonlinear linear; do
        "$RC" run "$MODEL" --out "$OUT" --name "$m-${a}mm" --force --quiet \
            --set amp="$amp" --set DSMAX=0.2 --set model="$m"
    done
done
for p in driver roof; do
    for q in wrms rms; do
        "$RC" plot "$OUT/b.nonlinear-10mm" "$OUT/b.linear-10mm" "$OUT/b.nonlinear-30mm" \
            "$OUT/b.linear-30mm" --y "$q($p)" -o "$OUT/$p-$q.png" --quiet \
            --title "12 m city bus: $p, excitation at the front-left wheel (10 and 30 mm)"
    done
done
end=$(date +%s)
echo "== city bus, vertical harmonic excitation at the front-left wheel, 0.5-30 Hz =="
"$RC" summary "$OUT/b.nonlinear-10mm" "$OUT/b.linear-10mm" "$OUT/b.nonlinear-30mm" \
    "$OUT/b.linear-30mm" --y 'wrms(driver)' --y 'wrms(roof)'
echo
echo "computed in $((end - start)) s; files in $OUT/:"
echo "  branches  b.nonlinear-10mm b.linear-10mm b.nonlinear-30mm b.linear-30mm (and s., d.)"
echo "  plots     driver-wrms.png driver-rms.png roof-wrms.png roof-rms.png"
