#!/bin/sh
# The 12 m city bus with a flexible body: gen-bus.py writes the beam-frame finite-element model
# of the body (the matrices bus.sti, bus.mas, bus.dof in CalculiX's MATRIXSTORAGE format, and
# the CalculiX deck bus-ccx.inp of the same frame), CalculiX solves the deck's free-free modes
# (classify.py names them by their symmetry at the spring points), `ridecont modes` gives the
# reduced body's free-free modes and the modes of the vehicle (bus-flex.ini), and the
# frequency responses 0.5-30 Hz of bus-full (rigid body) and bus-flex (flexible body) at the
# driver's seat and the roof go on one plot.
#   demos/bus-flex/run.sh [OUTDIR]        (default demo-out/bus-flex)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
RC=${RIDECONT_BIN:-$top/bin/ridecont}
case $RC in /*) ;; */*) RC=$(pwd)/$RC ;; esac
CCX=${RIDECONT_CCX:-ccx}
OUT=${1:-$top/demo-out/bus-flex}
export OPENBLAS_NUM_THREADS=1
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
start=$(date +%s)
cd "$OUT"
python3 "$here/gen-bus.py" bus > gen.txt
cp "$here/bus-flex.ini" .
"$CCX" bus-ccx > ccx.log 2>&1 || { echo "run.sh: ccx failed, see $OUT/ccx.log" >&2; exit 1; }
python3 "$here/classify.py" bus-ccx.dat > modes-ccx.txt
# the reduced body alone (free-free): the same interface and cutoff as bus-flex.ini
sed -n '/^\[flexbody bus\]/,/^$/p' bus-flex.ini | grep -v '^max_frequency' > free.ini
printf '[model]\nname = bus body, free-free\n' >> free.ini
"$RC" modes free.ini > modes-free.txt
"$RC" modes bus-flex.ini > modes-vehicle.txt
"$RC" run "$top/constants/bus-full.ini" --out "$OUT" --name rigid --force --quiet \
    --set DSMAX=0.2
"$RC" run bus-flex.ini --out "$OUT" --name flexible --force --quiet
# log scale: the flexible body's resonances are ten times the rigid body's response
"$RC" plot b.rigid --legend "rigid body (bus-full)" b.flexible --legend "flexible body (bus-flex)" \
    --y 'rms(driver)' --y 'rms(roof)' --logy -o response.png --quiet \
    --title "12 m city bus, 10 mm at the front-left wheel: rigid and flexible body (flexible: 0.5 Hz steps)"
end=$(date +%s)
echo "== the body frame (gen-bus.py) =="
cat gen.txt
echo
echo "== free-free body modes: CalculiX (B32R box beams) and the reduced model (ridecont) =="
printf '%4s %12s %14s  %s\n' mode "ccx [Hz]" "reduced [Hz]" "shape (ccx, at the spring points)"
awk '/^undamped/ { u = 1; next } /^damped/ { u = 0 } u && $1 ~ /^[0-9]+$/ { print $1, $2 }' \
    modes-free.txt > free.tmp
awk 'NR == FNR { r[$1] = $2; next } $1 >= 7 && $1 <= 16 { printf "%4d %12.3f %14.3f  %s\n", $1, $2, r[$1], $3 }' \
    free.tmp modes-ccx.txt
rm -f free.tmp
echo
echo "== the vehicle's body modes below 16 Hz (bus-flex.ini, undamped) =="
awk '/^undamped/ { u = 1; next } /^damped/ { u = 0 } u && $1 ~ /^[0-9]+$/ && $2 < 16' modes-vehicle.txt
echo
echo "== frequency response: rigid and flexible body =="
"$RC" summary b.rigid b.flexible --y 'rms(driver)' --y 'rms(roof)'
echo
echo "computed in $((end - start)) s; files in $OUT/: response.png, b.rigid, b.flexible, modes-*.txt"
