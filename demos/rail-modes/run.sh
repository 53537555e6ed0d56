#!/bin/sh
# The metro car's modes (Martinod et al., 2012): its Table 3 for the three rail models (our numbers
# against the paper's and the measured Table 1), the damped carbody modes against the primary
# and the secondary dampers' technical state eps_i = 0, 0.2, ..., 1.0 (its Figs. 5 and 6), and
# the comfort criteria of its Appendix C for every state. PNGs with gnuplot when installed.
#   demos/rail-modes/run.sh [OUTDIR]        (default demo-out/rail-modes)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
RC=${RIDECONT_BIN:-$top/bin/ridecont}
OUT=${1:-$top/demo-out/rail-modes}
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
C=$top/constants
MODES="lower roll:bounce:yaw:upper roll:pitch"
# undamped frequency of a carbody mode from a `ridecont modes` output, or --
und() { awk -v m="carbody $2" '/^undamped/ {u = 1} /^damped/ {u = 0} u && index($0, m " ") {print $2; f = 1; exit} END {if (!f) print "--"}' "$1"; }
"$RC" modes "$C/rail-quarter.ini" > "$OUT/modes-quarter.txt"
"$RC" modes "$C/rail-half.ini" > "$OUT/modes-half.txt"
"$RC" modes "$C/rail-full.ini" > "$OUT/modes-full.txt"
"$RC" modes "$top/demos/rail-update/rail-full-appendix-a.ini" > "$OUT/modes-full-appendix-a.txt"
{
    echo "== Table 3: natural frequencies [Hz] of the carbody modes, null-damping condition eps_0 =="
    printf '%-34s %10s %10s %10s %10s %10s\n' "model" "Gamma1" "Gamma2" "Gamma3" "Gamma4" "Gamma5"
    printf '%-34s %10s %10s %10s %10s %10s\n' "" "low roll" "bounce" "yaw" "up roll" "pitch"
    printf '%-34s %10s %10s %10s %10s %10s\n' "Table 1, measured (EMA)" 0.80 1.47 1.68 1.80 2.10
    printf '%-34s %10s %10s %10s %10s %10s\n' "paper, synthesized" 0.784 1.463 -- 1.828 --
    printf '%-34s %10s %10s %10s %10s %10s\n' "paper, simplified" 0.795 1.471 -- 1.842 --
    printf '%-34s %10s %10s %10s %10s %10s\n' "paper, complete" 0.795 1.471 1.676 1.842 2.086
    for m in "quarter:rail-quarter.ini (synthesized)" "half:rail-half.ini (simplified)" \
        "full:rail-full.ini (complete)" "full-appendix-a:complete, Appendix A as printed"; do
        f=$OUT/modes-${m%%:*}.txt
        printf '%-34s' "${m#*:}"
        IFS=:
        for n in $MODES; do printf ' %10s' "$(und "$f" "$n")"; done
        unset IFS
        printf '\n'
    done
} > "$OUT/table3.txt"
# the sweeps: damped modes at eps1 (eps2 = 1) and at eps2 (eps1 = 1)
for stage in 1 2; do
    other=$((3 - stage))
    : > "$OUT/fig$((stage + 4)).dat"
    : > "$OUT/comfort-eps$stage.txt"
    for i in 0 2 4 6 8 10; do
        e=$(awk -v i="$i" 'BEGIN { printf "%.1f", i / 10 }')
        f=$OUT/modes-eps$stage-$e.txt
        "$RC" modes "$C/rail-full.ini" --set eps$stage="$e" --set eps$other=1 > "$f"
        # per carbody mode: f_d and zeta of the damped mode (f_n in the .dat too)
        row="$e"
        IFS=:
        for n in $MODES; do
            row="$row $(awk -v m="carbody $n" '/^damped/ {d = 1} d && index($0, m " ") {print $4, $3, $2; f = 1; exit} END {if (!f) print "nan nan nan"}' "$f")"
        done
        unset IFS
        echo "$row" >> "$OUT/fig$((stage + 4)).dat"
        # Appendix C: damping ratio <= 5 % (carbody modes), roll below 0.5 Hz, 8-10 Hz band,
        # and any unstable (Re lambda > 0) mode
        awk -v e="$e" '/^damped/ {d = 1} /^comfort/ {d = 0}
            d && $1 ~ /^[0-9]+$/ && $0 !~ /Maxwell/ {
                if ($0 ~ /carbody/ && $3 <= 0.05) low++
                if ($0 ~ /carbody/ && $3 < zmin) { zmin = $3 }
                if ($0 ~ /roll below limit/) roll++
                if ($0 ~ /in comfort band/) { n = $7 " " $8 " " $9; sub(/ *(low|in|$).*/, "", n); band = band sprintf("%s%s %.2f Hz", band ? ", " : "", n, $2) }
                if ($5 > 0) unst++ }
            BEGIN { zmin = 1 }
            END { printf "eps = %s: carbody modes with zeta <= 5 %%: %d of 5 (smallest %.4f); roll below 0.5 Hz: %s; 8-10 Hz band: %s; unstable: %s\n",
                  e, low, zmin, roll ? roll " mode(s)" : "none", band ? band : "none", unst ? unst : "none" }' "$f" >> "$OUT/comfort-eps$stage.txt"
    done
done
cat "$OUT/table3.txt"
for stage in 1 2; do
    echo
    [ $stage = 1 ] && echo "== Fig. 5: primary vertical dampers eps1 (secondary nominal): damped frequency f_d [Hz] and damping ratio ==" \
                   || echo "== Fig. 6: secondary vertical dampers eps2 (primary nominal): damped frequency f_d [Hz] and damping ratio =="
    printf '%5s  %-21s %-21s %-21s %-21s %-21s\n' "eps" "lower roll" "bounce" "yaw" "upper roll" "pitch"
    awk '{ printf "%5s ", $1; for (k = 0; k < 5; k++) printf " %9.6f %9.6f  ", $(2 + 3 * k), $(3 + 3 * k); printf "\n" }' "$OUT/fig$((stage + 4)).dat"
    echo "comfort criteria (Appendix C):"
    sed 's/^/  /' "$OUT/comfort-eps$stage.txt"
done
if command -v gnuplot >/dev/null 2>&1; then
    for stage in 1 2; do
        fig=$((stage + 4))
        [ $stage = 1 ] && what="primary vertical dampers eps1 (eps2 = 1)" || what="secondary vertical dampers eps2 (eps1 = 1)"
        [ $stage = 1 ] && xl="technical state eps1 of the primary vertical dampers" || xl="technical state eps2 of the secondary vertical dampers"
        gnuplot <<EOG
set terminal pngcairo size 1000,800 noenhanced
set output '$OUT/fig$fig.png'
set multiplot layout 2,1 title 'Metro car (Martinod et al. 2012, Fig. $fig): carbody modes against the $what'
set grid
set key outside right
set xlabel '$xl'
set ylabel 'damped natural frequency f_d [Hz]'
set xrange [-0.05:1.05]
set offsets 0, 0, graph 0.05, graph 0.05
names = 'lower-roll bounce yaw upper-roll pitch'
# colour-blind-safe colours (Okabe-Ito), as ridecont plot draws
colours = '#0072B2 #D55E00 #009E73 #CC79A7 #E69F00'
plot for [k=0:4] '$OUT/fig$fig.dat' using 1:(column(2+3*k)) with linespoints pt 7 lw 2 \
     lc rgb word(colours, k+1) title word(names, k+1)
set ylabel 'damping ratio zeta [-]'
set yrange [0:*]
set offsets 0, 0, graph 0.05, 0
plot for [k=0:4] '$OUT/fig$fig.dat' using 1:(column(3+3*k)) with linespoints pt 7 lw 2 \
     lc rgb word(colours, k+1) title word(names, k+1)
unset multiplot
EOG
    done
    echo
    echo "plots: $OUT/fig5.png $OUT/fig6.png"
fi
echo "files in $OUT/: table3.txt, fig5.dat, fig6.dat (eps, then per mode f_d zeta f_n), comfort-eps1.txt, comfort-eps2.txt, modes-*.txt"
