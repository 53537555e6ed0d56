#!/bin/sh
# demos/bus-damper-degradation/map.sh, locus_point: the labelled point of a fold locus nearest a
# target, from which confirm_turn's fallback (A') starts its continuation in Y at the turn's
# frequency; ridecont's restart from the locus's own block (2n states, the orbit and its null
# vector) takes the orbit. The bus quarter car (constants/bus-quarter.ini) at eps 0.5: the fold
# locus from the sweep's first LP, a few steps up in eps; its labelled point nearest a target
# restarts a branch in eps at fixed frequency whose first point is that point of the locus (the
# same eps, frequency and orbit).
. "$(dirname "$0")/lib.sh"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
DEMO=$(pwd)/demos/bus-damper-degradation
QINI=$(pwd)/constants/bus-quarter.ini
case $RC in /*) ;; *) RC=$(pwd)/$RC ;; esac
"$RC" run "$QINI" --out "$TMP" --name run --force --quiet --set eps=0.5 > "$TMP/seed.log" 2>&1 ||
    notok "seed sweep at eps 0.5" "$(tail -1 "$TMP/seed.log")"
lab=$(awk '/^#/ || !NF { next } $3 == "LP" { print $4; exit }' "$TMP/b.run")
[ -n "$lab" ] && ok "seed: LP label $lab" || notok "seed" "no LP point"
mkdir -p "$TMP/loci"
"$RC" run "$QINI" --out "$TMP/loci" --name LPb1-up --force --quiet --from "$TMP/s.run" --restart "$lab" \
    --set parameter=eps --set free=freq --set DS=0.01 --set DSMAX=0.05 --set NMX=60 \
    --set UZR=0.55 --set STOP=0.5,1 > "$TMP/locus.log" 2>&1 || true
uz=$(awk '/^#/ || !NF { next } $3 == "UZ" { print $4, $5, $6; exit }' "$TMP/loci/b.LPb1-up")
[ -n "$uz" ] && ok "the fold locus reaches eps 0.55 (label, eps, freq: $uz)" ||
    notok "fold locus" "no UZ at eps 0.55: $(tail -1 "$TMP/locus.log")"
# shellcheck disable=SC2086
set -- $uz
# shellcheck disable=SC1090,SC1091,SC2034
got=$(OUT=$TMP && . "$DEMO/map.sh" && locus_point "$TMP/loci" LPb1-up 0.551 "$3")
[ "$got" = "$TMP/loci/s.LPb1-up $1" ] &&
    ok "locus_point takes the labelled point nearest (0.551, $3 Hz): label $1" ||
    notok "locus_point" "'$got', expected '$TMP/loci/s.LPb1-up $1'"
"$RC" run "$QINI" --out "$TMP" --name plain --force --quiet --from "${got% *}" --restart "${got##* }" \
    --set parameter=eps --set DS=0.005 --set NMX=3 > "$TMP/plain.log" 2>&1 ||
    notok "plain restart from the locus's block" "$(tail -1 "$TMP/plain.log")"
grep -q "^#! point 1 EP: restart from a point of an LP locus of orbits: its orbit" "$TMP/d.plain" &&
    ok "the d-file names the locus's point" || notok "d-file note" "$(grep -m1 '^#!' "$TMP/d.plain")"
first=$(awk '/^#/ || !NF { next } { print $5, $6; exit }' "$TMP/b.plain" 2>/dev/null)
if [ -n "$first" ] && awk -v a="$first" -v e="$2" -v f="$3" 'BEGIN { split(a, p, " ")
        d = p[1] - e; g = p[2] - f; exit !(d * d < 1e-20 && g * g < 1e-20) }'; then
    ok "the branch starts at the locus's point (eps, freq: $first)"
else notok "first point" "'$first', the locus's: $2 $3"; fi
# the orbit itself: the first state over the first mesh interval, the locus's block against the
# new branch's first block
a=$(awk -v l="$1" '/^#@ label=/ { on = ($0 ~ "^#@ label=" l " ") } !on || /^#/ { next } { print $2; if (++n == 5) exit }' "$TMP/loci/s.LPb1-up")
b=$(awk '/^#@ label=/ { on = ($0 ~ "^#@ label=1 ") } !on || /^#/ { next } { print $2; if (++n == 5) exit }' "$TMP/s.plain")
[ -n "$a" ] && [ "$a" = "$b" ] && ok "the same orbit (body state, first five collocation points)" ||
    notok "orbit" "locus: $a branch: $b"
finish
