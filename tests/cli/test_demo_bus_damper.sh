#!/bin/sh
# demos/bus-damper-degradation: the quick run of run.sh (frequency sweeps of bus-full.ini at
# eps = 0.6 and 0.4, their folds and jumps, the plots) reproduces
# demos/bus-damper-degradation/expected.txt within the tolerances stated there, and the
# hysteresis threshold stored there (the cusp of the fold curve) is confirmed by two
# continuations in eps at fixed frequency: just inside the fold region (on the side of the cusp
# frequency where the sweep's fold is) the response folds twice, the upper fold just below the
# threshold; just outside it not at all. The quick run's degradation map of the quarter car: its
# TR locus passes through the TR points of a direct continuation at eps 0.85 and of the seed
# sweeps (1e-6 Hz), and the stored first appearance of its torus region (the locus's turning
# point) is confirmed by two continuations either side of it.
. "$(dirname "$0")/lib.sh"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
DEMO=demos/bus-damper-degradation
EXP=$DEMO/expected.txt

OUT="$TMP/out"
if QUICK=1 RIDECONT_BIN="$RC" sh "$DEMO/run.sh" "$OUT" > "$TMP/run.log" 2>&1; then ok "run.sh (quick)"
else notok "run.sh (quick)" "$(tail -3 "$TMP/run.log" | tr '\n' ';')"; fi
for p in fr-driver fr-driver-body fr-driver-hop fr-travel map-quarter; do
    f="$OUT/$p.png"
    sig=$(od -An -tx1 -N8 "$f" 2>/dev/null | tr -d ' \n')
    size=$(wc -c < "$f" 2>/dev/null || echo 0)
    if [ "$sig" = 89504e470d0a1a0a ] && [ "$size" -gt 10000 ]; then ok "$p.png"; else notok "$p.png" "$size bytes"; fi
done
grep -q '^0.4 LP .* up ' "$OUT/folds.txt" && grep -q '^0.4 LP .* down ' "$OUT/folds.txt" \
    && ok "fold table: both jumps at eps 0.4" || notok "fold table" "$(cat "$OUT/folds.txt" | head -3)"

# the quick run's keys of expected.txt within their tolerances (the keys marked "quick" must be there)
res=$(awk 'NR == FNR { if (!/^#/ && NF >= 2) s[$1] = $2; next }
           /^#/ || NF < 3 { next }
           {
               k = $1; want = $2; tol = $3; q = ($4 == "quick")
               if (!(k in s)) { if (q) { print "not ok " k ": missing"; bad++ }; next }
               d = s[k] - want; if (d < 0) d = -d
               if (d <= tol) { print "ok " k " = " s[k]; n++ }
               else { print "not ok " k " = " s[k] ", expected " want " +- " tol; bad++ }
           }
           END { print "checked " n + 0 " " bad + 0 }' "$OUT/summary.txt" "$EXP")
echo "$res" | grep -v '^checked' | sed 's/^ok /ok expected: /; s/^not ok /not ok expected: /'
set -- $(echo "$res" | grep '^checked')
if [ "${3:-1}" -eq 0 ] && [ "${2:-0}" -ge 8 ]; then ok "expected.txt: $2 values"; else notok "expected.txt" "$2 within tolerance, $3 not"; fi

# the threshold from the fold curve: continued from the quick run's up fold at eps 0.6 (two-
# parameter continuation), its first LP in eps is the stored cusp (5e-4 in eps: with the C2
# rounding of the force laws the full run's curves from the two folds on the fixed NTST 60 meet
# it 4.6e-5 apart and this one on the adaptive mesh 4.2e-5 from the stored value, expected.txt;
# 0.001 Hz). The mesh adapts (MESH_TOL): on the fixed NTST 60 the fold curve's error estimate
# reaches 2.7.
lup=$(awk '$1 == 0.6 && $2 == "LP" && $4 == "up" { print $3; exit }' "$OUT/folds.txt")
"$RC" run constants/bus-full.ini --out "$TMP/fc" --name fc --force --quiet --set amp=0.015 \
    --from "$OUT/s.eps0.6" --restart "$lup" --set parameter=eps --set fold=freq --set DS=0.002 \
    --set DSMAX=0.05 --set NMX=100 --set STOP=0.55,0.7 --set MESH_TOL=1e-3 > "$TMP/fc.log" 2>&1
fcc=$(grep '^# *BR' "$TMP/fc/b.fc" | head -1 | tr -s ' ' '\n' | grep -v '^#$' | grep -n '^freq$' | cut -d: -f1)
cz=$(awk -v c="$fcc" '/^#/ || !NF { next } $3 == "LP" && $5 > 0.601 { print $5, $c; exit }' "$TMP/fc/b.fc")
ee=$(awk '$1 == "threshold.eps" { print $2 }' "$EXP")
fe=$(awk '$1 == "threshold.f" { print $2 }' "$EXP")
if [ -n "$cz" ] && echo "$cz" | awk -v e="$ee" -v f="$fe" '{ de = $1 - e; df = $2 - f
        exit !(de < 5e-4 && de > -5e-4 && df < 0.001 && df > -0.001) }'; then
    ok "fold curve: cusp at eps, f = $cz"
else notok "fold curve: cusp" "got '$cz', expected $ee $fe ($(tail -1 "$TMP/fc.log"))"; fi

# the threshold: continuation in eps from 0.7 to 0.5 at 0.001 Hz from f* into the fold region
# and at 0.02 Hz from f* out of it
fs=$(awk '$1 == "threshold.f" { print $2 }' "$EXP")
es=$(awk '$1 == "threshold.eps" { print $2 }' "$EXP")
lp_eps() { # F: the eps values of the LP points of the continuation in eps at frequency F
    "$RC" run constants/bus-full.ini --out "$TMP/cusp" --name "f$1" --force --quiet --set amp=0.015 \
        --set freq="$1" --set eps=0.7 --set parameter=eps --set DS=-0.005 --set DSMAX=0.02 --set STOP=0.5 \
        > "$TMP/cusp.log" 2>&1 || echo "failed"
    awk '/^#/ || !NF { next } $3 == "LP" { print $5 }' "$TMP/cusp/b.f$1" 2>/dev/null
}
fw=$(awk '$1 == "threshold.f_sweep" { print $2 }' "$EXP")
# the fold region lies on the side of f* where the sweep's fold is
inside=$(awk -v f="$fs" -v w="$fw" 'BEGIN { printf "%.4f", f + (w > f ? 0.001 : -0.001) }')
outside=$(awk -v f="$fs" -v w="$fw" 'BEGIN { printf "%.4f", f + (w > f ? -0.02 : 0.02) }')
la=$(lp_eps "$inside")
lb=$(lp_eps "$outside")
top=$(echo "$la" | sort -g | tail -1)
if [ "$(echo "$la" | grep -c '^[0-9.e+-]*$')" -eq 2 ] &&
    awk -v t="$top" -v e="$es" 'BEGIN { exit !(t < e && t > e - 0.006) }'; then
    ok "two folds in eps at $inside Hz, the upper at $top (threshold $es)"
else notok "two folds in eps at $inside Hz" "LP at: $(echo $la) (threshold $es)"; fi
[ -z "$lb" ] && ok "no fold in eps at $outside Hz" || notok "no fold in eps at $outside Hz" "LP at: $(echo $lb)"
# the degradation map of the quarter car (quick: eps from 0.8 to 0.9, the seed sweeps at 0.8 and
# 0.9). Its boundaries are loci: the TR locus's points at eps 0.85 (UZ) against the TR points of a
# direct continuation in the frequency at eps 0.85 (the same discrete equations: uniform mesh, IAD 0;
# to 1e-6 Hz)
QINI=constants/bus-quarter.ini
QS="--set NTST=120 --set IAD=0 --set DSMAX=0.05"
"$RC" run "$QINI" --out "$TMP/q" --name q0.85 --force --quiet --set eps=0.85 $QS > "$TMP/q.log" 2>&1
direct=$(awk '/^#/ || !NF { next } $3 == "TR" { print $5 }' "$TMP/q/b.q0.85")
inmap=$(awk '$1 ~ /^map\.quarter\.eps0\.85\.TR/ { print $2 }' "$OUT/summary.txt")
echo "$direct" > "$TMP/direct"
echo "$inmap" > "$TMP/inmap"
if [ "$(wc -w < "$TMP/direct")" -eq 2 ] && [ "$(wc -l < "$TMP/direct")" -eq "$(wc -l < "$TMP/inmap")" ] &&
    paste "$TMP/direct" "$TMP/inmap" | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-6) bad = 1 } END { exit bad }'; then
    ok "map: the TR locus at eps 0.85 is at the TR points of a direct continuation ($(echo $direct))"
else notok "map: TR locus at eps 0.85" "map: $(echo $inmap); direct: $(echo $direct)"; fi
# the seed sweeps' TR points lie on the locus (its ends at eps 0.8) to 1e-6 Hz
d=$(awk '$1 == "map.quarter.sweep_to_locus" { print $2 }' "$OUT/summary.txt")
u=$(awk '$1 == "map.quarter.sweep_unfollowed" { print $2 }' "$OUT/summary.txt")
awk -v d="${d:-1}" -v u="${u:-1}" 'BEGIN { exit !(d < 1e-6 && u == 0) }' &&
    ok "map: every TR of the seed sweeps on the locus ($d Hz)" || notok "map: seed points on the locus" "$d Hz, $u not followed"
# the first appearance of the torus region (wheel hop): the turning point of the TR locus in
# eps (expected.txt's first.quarter.torus.hop.* keys, compared above), confirmed by two
# continuations in the frequency over 0.5-30 Hz: TR points above 4 Hz 0.001 below it, none 0.001 above
ys=$(awk '$1 == "first.quarter.torus.hop.y" { print $2 }' "$OUT/summary.txt")
ntr() { # EPS: the number of TR points above 4 Hz of the quarter car at EPS
    "$RC" run "$QINI" --out "$TMP/q" --name "t$1" --force --quiet --set eps="$1" $QS > "$TMP/q.log" 2>&1
    awk '/^#/ || !NF { next } $3 == "TR" && $5 > 4 { n++ } END { print n + 0 }' "$TMP/q/b.t$1"
}
if [ -n "$ys" ]; then
    lo=$(awk -v y="$ys" 'BEGIN { printf "%.4f", y - 0.001 }')
    hi=$(awk -v y="$ys" 'BEGIN { printf "%.4f", y + 0.001 }')
    nlo=$(ntr "$lo")
    nhi=$(ntr "$hi")
    [ "$nlo" -ge 2 ] && [ "$nhi" -eq 0 ] && ok "map: torus region from eps $ys ($nlo TR at $lo, none at $hi)" ||
        notok "map: torus first appearance $ys" "$nlo TR points at eps $lo, $nhi at $hi"
else notok "map: first appearance" "no first.quarter.torus.hop.y in summary.txt"; fi
finish
