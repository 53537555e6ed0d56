#!/bin/sh
# Identification of a damper law from a force-velocity test: fits the asymmetric digressive law
# (rebound/jounce slopes below and above a knee velocity) of damper-fit.ini to its synthetic
# table (the law at known parameters plus 60 N noise, make-table.py), from four starts; prints
# truth against estimate with uncertainties, writes the fitted model and a PNG of the data and
# the fitted law.
#   demos/damper-fit/run.sh [OUTDIR]        (default demo-out/damper-fit)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
RC=${RIDECONT_BIN:-$top/bin/ridecont}
OUT=${1:-$top/demo-out/damper-fit}
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
cd "$top"
"$RC" fit demos/damper-fit/damper-fit.ini -o "$OUT/damper-fitted.ini" --force > "$OUT/fit.txt"
echo "== asymmetric digressive damper law from a force-velocity table (noise 60 N) =="
printf '%-4s %-16s %10s %12s %10s %8s\n' "" "parameter" "true" "fitted" "1-sigma" "error/s"
for p in "cr:c_rebound:13000" "cj:c_jounce:5500" "crh:c_rebound_high:6000" "cjh:c_jounce_high:2500" "vk:v_knee:0.3"; do
    n=${p%%:*}; rest=${p#*:}; long=${rest%%:*}; t=${rest#*:}
    awk -v n="$n" -v l="$long" -v t="$t" '$1 == n && NF >= 8 {
        printf "%-4s %-16s %10g %12.6g %10.3g %+8.2f\n", n, l, t, $3, $8, ($3 - t) / $8; exit }' "$OUT/fit.txt"
done
grep '^objective\|^condition\|^all .* starts\|^the starts\|^NLopt' "$OUT/fit.txt"
# the data and the fitted law (the law's formula in awk, for the plot only)
sed -n 's/^  test\[[0-9]*\] *damper *force of test_damper at \([-0-9.e]*\) m\/s *\([-0-9.e+]*\) .*/\1 \2/p' "$OUT/fit.txt" > "$OUT/table.dat"
par() { awk -v n="$1" '$1 == n && NF >= 8 {print $3; exit}' "$OUT/fit.txt"; }
awk -v cr="$(par cr)" -v cj="$(par cj)" -v crh="$(par crh)" -v cjh="$(par cjh)" -v vk="$(par vk)" '
    function ramp(x, w) { if (x <= -w / 2) return 0; if (x >= w / 2) return x; return (x + w / 2) ^ 2 / (2 * w) }
    function th(x) { if (x > 20) return 1; if (x < -20) return -1; return (exp(2 * x) - 1) / (exp(2 * x) + 1) }
    function F(v, a, b, c, d, k) { w = 0.02; dr = a * v + (c - a) * ramp(v - k, w); dj = b * v - (d - b) * ramp(-v - k, w)
        bb = 0.5 * (1 + th(v / w)); return bb * dr + (1 - bb) * dj }
    BEGIN { for (i = 0; i <= 400; i++) { v = -0.85 + 1.7 * i / 400
        printf "%.5f %.3f %.3f\n", v, F(v, cr, cj, crh, cjh, vk), F(v, 13000, 5500, 6000, 2500, 0.3) } }' > "$OUT/law.dat"
if command -v gnuplot >/dev/null 2>&1; then
    gnuplot <<EOG
set terminal pngcairo size 900,600
set output '$OUT/damper-fit.png'
set title 'Damper law from a force-velocity test: asymmetric digressive, 60 N noise'
set xlabel 'velocity [m/s] (rebound positive)'
set ylabel 'force [N]'
set grid
set key left top
plot '$OUT/table.dat' using 1:2:(60) with yerrorbars pt 7 lc rgb '#000000' title 'test (+-60 N)', \
     '$OUT/law.dat' using 1:2 with lines lw 2 lc rgb '#d62728' title 'fitted law', \
     '$OUT/law.dat' using 1:3 with lines lw 1 dt 2 lc rgb '#1f77b4' title 'true law'
EOG
    echo "plot: $OUT/damper-fit.png"
fi
echo "fitted model: $OUT/damper-fitted.ini (report: $OUT/fit.txt)"
