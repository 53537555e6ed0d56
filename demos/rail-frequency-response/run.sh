#!/bin/sh
# The metro car's frequency response (Martinod et al., 2012): the complete car of constants/rail-full.ini
# (updated against Table 1) running at 80 km/h over a periodic vertical track irregularity of
# 1 mm, its periodic response continued in the irregularity's frequency from 0.2 to 30 Hz
# with the secondary dampers nominal (eps2 = 1.0) and degraded (eps2 = 0.2). Writes the b/s/d
# files, PNGs of the floor's vertical acceleration above bogie 1, at mid-car and above
# bogie 2, and prints the peaks and the ISO 2631 comfort classes.
#   demos/rail-frequency-response/run.sh [OUTDIR]   (default demo-out/rail-frequency-response)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
RC=${RIDECONT_BIN:-$top/bin/ridecont}
OUT=${1:-$top/demo-out/rail-frequency-response}
MODEL=$top/constants/rail-full.ini
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT"
start=$(date +%s)
# The two branches at once (two cores). The model is linear and damped: detection stays on
# and must find nothing, every point stable (tests/cli/test_demo_rail_frequency.sh checks).
for e in 1.0 0.2; do
    "$RC" run "$MODEL" --out "$OUT" --name "eps2-$e" --force --quiet --set eps2="$e" \
        > "$OUT/run-eps2-$e.log" 2>&1 &
done
wait
for e in 1.0 0.2; do
    tail -1 "$OUT/b.eps2-$e" 2>/dev/null | grep -q ' EP ' || { cat "$OUT/run-eps2-$e.log"; exit 1; }
done
# single periodic solves at fixed frequencies (independent of the branch's steps)
for e in 1.0 0.2; do
    for f in 1.0 1.47 2.1 5.7 10 20; do
        "$RC" run "$MODEL" --out "$OUT/points" --name "eps2-$e-f$f" --force --quiet \
            --set eps2="$e" --set freq="$f" --set NMX=0
    done
done
for p in front mid rear; do
    case $p in front) where="above bogie 1 (x = 7.5 m)";; mid) where="at mid-car";; rear) where="above bogie 2 (x = -7.5 m)";; esac
    "$RC" plot "$OUT/b.eps2-1.0" --legend "eps2 = 1.0 (nominal secondary dampers)" \
        "$OUT/b.eps2-0.2" --legend "eps2 = 0.2 (worn)" --y "max(floor_${p}_z)" \
        -o "$OUT/floor-$p.png" --quiet --size 1000x600 --logy \
        --title "Metro car, 80 km/h, 1 mm track irregularity: floor acceleration $where, eps2 = 1.0 and 0.2"
done
# front and rear lie on top of each other almost everywhere (the car is nearly symmetric):
# the rear is drawn first, so that the front stays visible
"$RC" plot "$OUT/b.eps2-1.0" --legend "nominal dampers" --y 'max(floor_rear_z)' --y 'max(floor_mid_z)' \
    --y 'max(floor_front_z)' -o "$OUT/floor-nominal.png" --quiet --size 1000x600 --logy \
    --title "Metro car, 80 km/h, 1 mm track irregularity: floor acceleration, eps2 = 1.0 (nominal); front and rear nearly coincide"
end=$(date +%s)
echo "== metro car at 80 km/h on a 1 mm periodic track irregularity, 0.2-30 Hz =="
"$RC" summary "$OUT/b.eps2-1.0" "$OUT/b.eps2-0.2" --y 'max(floor_front_z)' --y 'max(floor_mid_z)' \
    --y 'max(floor_rear_z)' --y 'wrms(floor_front_z)' --y 'wrms(floor_mid_z)' --y 'wrms(floor_rear_z)'
echo
echo "single periodic solves (floor vertical acceleration, max and ISO 2631 Wk-weighted rms [m/s^2]):"
printf "%5s %6s %14s %14s %14s %14s %14s %14s\n" eps2 f max_front max_mid max_rear wrms_front wrms_mid wrms_rear
for e in 1.0 0.2; do
    for f in 1.0 1.47 2.1 5.7 10 20; do
        B=$OUT/points/b.eps2-$e-f$f
        hdr=$(grep '^#   BR' "$B")
        grep -v '^#' "$B" | grep . | tail -1 | awk -v h="$hdr" -v e="$e" -v f="$f" 'BEGIN { n = split(h, H, " ") }
            { for (i = 2; i <= n; i++) c[H[i]] = i - 1
              printf "%5s %6s %14.9g %14.9g %14.9g %14.9g %14.9g %14.9g\n", e, f, $c["max(floor_front_z)"], $c["max(floor_mid_z)"],
                  $c["max(floor_rear_z)"], $c["wrms(floor_front_z)"], $c["wrms(floor_mid_z)"], $c["wrms(floor_rear_z)"] }'
    done
done | tee "$OUT/points.txt"
echo
echo "computed in $((end - start)) s; files in $OUT/:"
echo "  branches  b.eps2-1.0 b.eps2-0.2 (and s., d.)"
echo "  plots     floor-front.png floor-mid.png floor-rear.png floor-nominal.png"
