#!/bin/sh
# demos/bus-damper-degradation/map.sh: the check of a first appearance runs on the locus's own
# sheet of periodic responses. The bus quarter car (constants/bus-quarter.ini, 15 mm, NTST 120,
# uniform mesh) at eps 0.5 has a torus region on the large response of its body resonance (the
# upper branch of a fold, 1.61-1.62 Hz); a sweep started afresh below that frequency runs on the
# small response and never sees it. A one-level map (the seed sweep at eps 0.5, the TR locus from
# its body-band TR point with the larger frequency, up in eps) gives the region's first
# appearance, the locus's turn; first_appearance must confirm it: the line f = f* crosses the
# locus near the turn, the sweeps from the locus's sheet see a TR point 0.003 below it and none
# 0.003 above. (The earlier check, two sweeps started afresh at 0.97 f*, saw no TR
# point below the turn: "not confirmed".)
. "$(dirname "$0")/lib.sh"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
DEMO=$(pwd)/demos/bus-damper-degradation
QINI=$(pwd)/constants/bus-quarter.ini
case $RC in /*) ;; *) RC=$(pwd)/$RC ;; esac
OUT=$TMP
M=$OUT/map-q
mkdir -p "$M/family/m0001" "$M/loci"
QS="--set NTST=120 --set IAD=0 --set DSMAX=0.05 --set CURVE_TOL=0"
# shellcheck disable=SC2086
"$RC" run "$QINI" --out "$M/family/m0001" --name run --force --quiet --set eps=0.5 $QS > "$TMP/seed.log" 2>&1 ||
    notok "seed sweep at eps 0.5" "$(tail -1 "$TMP/seed.log")"
# the body band's TR point with the larger frequency: a boundary of the region on the large response
seed=$(awk '/^#/ || !NF { next } $3 == "TR" && $5 < 4 { l = $4; f = $5 } END { if (l) print l, f }' "$M/family/m0001/b.run")
lab=${seed% *} fseed=${seed#* }
[ -n "$seed" ] && ok "seed: TR label $lab at $fseed Hz" || notok "seed" "no TR point below 4 Hz"
# shellcheck disable=SC2086
"$RC" run "$QINI" --out "$M/loci" --name TRb1-up --force --quiet $QS --from "$M/family/m0001/s.run" \
    --restart "$lab" --set parameter=eps --set free=freq --set DS=0.005 --set DSMAX=0.01 --set NMX=800 \
    --set STOP=0.5,1 > "$TMP/locus.log" 2>&1 || true
echo "TRb1 TR 0.5 $fseed m0001 $lab EP -" > "$M/loci.txt"
echo "0.5 1" > "$M/levels"
echo loci > "$M/source"
turns=$(awk '/^#/ || !NF { next } $3 == "LP" { n++ } END { print n + 0 }' "$M/loci/b.TRb1-up" 2>/dev/null)
[ "${turns:-0}" -ge 1 ] && ok "the TR locus turns in eps ($turns LP)" || notok "TR locus" "no turn: $(tail -1 "$TMP/locus.log")"
# shellcheck disable=SC1090
(RC=$RC OUT=$OUT DEMO=$DEMO && . "$DEMO/map.sh" && first_appearance q "$QINI" eps down 0.002 \
    NTST=120 IAD=0 DSMAX=0.05 CURVE_TOL=0) > "$TMP/fa.log" 2>&1
line=$(awk '$1 == "torus" && $2 == "body"' "$M/tips.txt" 2>/dev/null)
echo "# tips: $line"
set -- $line
if [ "$#" -ge 11 ] && [ "$9" = 1 ]; then ok "torus region first at eps $5 ($6 Hz): confirmed (TR at $7 Hz 0.003 below)"
else notok "first appearance confirmed" "tips line '$line' ($(tail -1 "$TMP/fa.log"))"; fi
# the line f = f* crosses the locus near the turn (within 0.006: the locus folds back and forth
# by up to 3e-3 in eps near its tip, and the line meets the first of those folds)
if [ "$#" -ge 11 ] && awk -v a="${10}" -v b="$5" 'BEGIN { d = a - b; exit !(a + 0 == a && d < 0.006 && d > -0.006) }'; then
    ok "the line f = $6 Hz crosses the locus at eps ${10} (turn $5)"
else notok "line f = f*" "crosses at '${10:-}', turn '${5:-}'"; fi
finish
