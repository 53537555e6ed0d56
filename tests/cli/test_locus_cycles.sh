#!/bin/sh
# Two-parameter loci of period doublings (PD) and torus bifurcations (TR) of forced orbits from
# the command line (`--set parameter=P2 --set free=P1` from a PD or TR label), and restarts
# from points of loci of autonomous cycles (LP and TR, AUTO-07p's plp and tor): the damped
# Mathieu tongue, the torus locus of the Mathieu equation's trivial solution ending at the 1:2
# and 1:1 resonances, and the TR and PD loci of the bus quarter car in (damper state eps,
# frequency) against one-parameter frequency sweeps at fixed eps (each point to 1e-6 Hz).
. "$(dirname "$0")/lib.sh"
MAT=demos/mathieu/mathieu-damped.ini
QC=constants/bus-quarter.ini
rows() { grep -v '^#' "$1" | grep .; }
# col NAME FILE: the b-file column of NAME (from the column header)
col() { grep '^#   BR' "$2" | awk -v n="$1" '{for (i = 2; i <= NF; i++) if ($i == n) print i - 1}'; }
# at TYPE LAB FILE COLUMN: the value of COLUMN at the LAB-th point of TYPE
at() { rows "$3" | awk -v t="$1" -v k="$2" -v c="$(col "$4" "$3")" '$3 == t && ++n == k {print $c}'; }
# near FILE TYPE X: the distance from X of the nearest point of TYPE (column 5)
near() { rows "$1" | awk -v t="$2" -v x="$3" '$3 == t {d = $5 - x; d = d < 0 ? -d : d;
    if (!n++ || d < m) m = d} END {printf "%.3g", (n ? m : 1)}'; }
small() { awk -v d="$1" -v t="$2" 'BEGIN {exit !(d < t)}'; }

# --- the damped Mathieu tongue (zeta = 0.05): from the lower PD of the delta-branch at
#     eps = 0.5 down to the tip and up to eps = 0.5 on the upper boundary
expect_exit "Mathieu branch in delta" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name d --quiet
lo=$(rows "$TMP/m/b.d" | awk '$3 == "PD" {print $4; exit}')
hi=$(at PD 2 "$TMP/m/b.d" delta)
expect_exit "PD locus from the PD label" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name pd \
    --quiet --from "$TMP/m/s.d" --restart "$lo" --set parameter=eps --set free=delta \
    --set DS=-0.02 --set STOP=0.8 --set UZR=0.5
d=$(awk -v a="$(at UZ 1 "$TMP/m/b.pd" delta)" -v b="$hi" 'BEGIN {d = a - b; printf "%.3g", d < 0 ? -d : d}')
small "$d" 1e-7 && ok "back at eps = 0.5 on the upper PD of the delta-branch ($d)" ||
    notok "back at eps = 0.5 on the upper PD" "$d"
grep -q "^# model: Mathieu equation, PD locus" "$TMP/m/b.pd" && ok "named a PD locus" ||
    notok "named a PD locus" "$(grep -m1 '^# model' "$TMP/m/b.pd")"
"$RC" summary "$TMP/m/b.pd" | grep -q "LP .*turning point of the locus" &&
    ok "the tongue's tip is a turning point in the summary" ||
    notok "the tip in the summary" "$("$RC" summary "$TMP/m/b.pd" | grep LP)"
grep -q "^#@ columns tau=1 states=2-5 " "$TMP/m/s.pd" && ok "x, v and w stored" ||
    notok "x, v and w stored" "$(grep -m1 '^#@ columns' "$TMP/m/s.pd")"
grep -qi 'nan' "$TMP/m/b.pd" && notok "no NaN" "found" || ok "no NaN"
# the same PD point continued in zeta: the other multiplier -exp(-4 pi zeta) reaches -1 at 0
expect_exit "PD locus in zeta" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name pdz --quiet \
    --from "$TMP/m/s.d" --restart "$lo" --set parameter=zeta --set free=delta --set DS=-0.01 \
    --set STOP=-0.05
grep -q "^#! point [0-9]* EP: 1:2 resonance (a second multiplier at -1): the PD locus ends" \
    "$TMP/m/d.pdz" && ok "it ends at the 1:2 resonance, named in the d-file" ||
    notok "ends at the 1:2 resonance" "$(grep '#!' "$TMP/m/d.pdz" | tail -1)"
z=$(rows "$TMP/m/b.pdz" | tail -1 | awk -v c="$(col zeta "$TMP/m/b.pdz")" '{printf "%.3g", $c}')
small "${z#-}" 1e-8 && ok "at zeta = 0 ($z)" || notok "at zeta = 0" "$z"
"$RC" summary "$TMP/m/b.pdz" | grep -q "EP .*1:2 resonance (a second multiplier at -1)" &&
    ok "and in the summary" || notok "1:2 end in the summary" "$("$RC" summary "$TMP/m/b.pdz" | tail -1)"

# --- the torus locus of x = 0 (delta = 0.1, eps = 0.1): zeta = 0, theta from 0 to pi
expect_exit "Mathieu branch in zeta" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name z --quiet \
    --set parameter=zeta --set zeta=-0.05 --set delta=0.1 --set eps=0.1 --set STOP=0.05 \
    --set DSMAX=0.01
tr=$(rows "$TMP/m/b.z" | awk '$3 == "TR" {print $4; exit}')
expect_exit "TR locus to the 1:2 resonance" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name tr \
    --quiet --from "$TMP/m/s.z" --restart "$tr" --set parameter=delta --set free=zeta \
    --set DS=0.01 --set STOP=1
grep -q "^#! point [0-9]* EP: 1:2 resonance (theta = pi" "$TMP/m/d.tr" &&
    ok "ends at the 1:2 resonance, named in the d-file" ||
    notok "ends at the 1:2 resonance" "$(grep '#!' "$TMP/m/d.tr" | tail -1)"
"$RC" summary "$TMP/m/b.tr" | grep -q "EP .*1:2 resonance (theta = pi): end of the TR locus" &&
    ok "and in the summary" || notok "1:2 in the summary" "$("$RC" summary "$TMP/m/b.tr" | tail -2)"
# b_1(0.2)/4 = 0.19878096702096582 (tests/data/reference/mathieu.json) to 1e-7, theta = pi
end=$(rows "$TMP/m/b.tr" | tail -1 | awk -v d="$(col delta "$TMP/m/b.tr")" \
    -v t="$(col theta "$TMP/m/b.tr")" '{a = $d - 0.19878096702096582; b = $t - 3.14159265358979;
    printf "%.3g %.3g", a < 0 ? -a : a, b < 0 ? -b : b}')
echo "$end" | awk '{exit !($1 < 1e-7 && $2 < 1e-8)}' &&
    ok "at delta = b_1(0.2)/4, theta = pi (off by $end)" ||
    notok "at delta = b_1(0.2)/4, theta = pi" "$end"
grep -q "^#@ columns tau=1 states=2-7 " "$TMP/m/s.tr" && ok "x, v, Re z and Im z stored" ||
    notok "x, v, Re z and Im z stored" "$(grep -m1 '^#@ columns' "$TMP/m/s.tr")"
expect_exit "TR locus to the 1:1 resonance" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name tr1 \
    --quiet --from "$TMP/m/s.z" --restart "$tr" --set parameter=delta --set free=zeta \
    --set DS=-0.01 --set STOP=-1 --set NMX=400
grep -q "^#! point [0-9]* EP: 1:1 resonance (theta = 0" "$TMP/m/d.tr1" &&
    ok "the other way it ends at the 1:1 resonance" ||
    notok "ends at the 1:1 resonance" "$(grep '#!' "$TMP/m/d.tr1" | tail -1)"
expect_exit "restart from a point of the TR locus" 0 "" "$RC" run "$MAT" --out "$TMP/m" \
    --name tr2 --quiet --from "$TMP/m/s.tr" --restart 1 --set parameter=delta --set free=zeta \
    --set DS=0.01 --set NMX=5
z=$(rows "$TMP/m/b.tr2" | awk -v c="$(col zeta "$TMP/m/b.tr2")" '{v = $c < 0 ? -$c : $c;
    if (v > m) m = v} END {printf "%.3g", m}')
small "$z" 1e-9 && ok "it stays on zeta = 0 ($z)" || notok "it stays on zeta = 0" "$z"

# --- the bus quarter car (constants/bus-quarter.ini), uniform mesh (IAD = 0) in every run so
#     that the locus and the sweeps solve the same discrete equations
C="--set IAD=0 --set EPSS=1e-8"
expect_exit "quarter car, wheel hop at eps = 0.5" 0 "" "$RC" run "$QC" --out "$TMP/q" \
    --name w --quiet --set eps=0.5 --set freq=6.5 --set STOP=10 $C
tr=$(rows "$TMP/q/b.w" | awk '$3 == "TR" {l = $4} END {print l}')
expect_exit "TR locus eps 0.5 -> 0.1" 0 "" "$RC" run "$QC" --out "$TMP/q" --name trl --quiet \
    --from "$TMP/q/s.w" --restart "$tr" --set parameter=eps --set free=freq $C --set DS=-0.01 \
    --set DSMAX=0.02 --set STOP=0.1 --set UZR=0.45,0.35,0.25,0.15
# compare TYPE LOCUS FROM STOP EPS...: at each EPS the locus's frequency (its UZ point) against
# the TYPE points of a sweep from FROM to STOP Hz at that eps
compare() {
    ty=$1 lf=$2 from=$3 stop=$4
    shift 4
    for e in "$@"; do
        f=$(rows "$lf" | awk -v e="$e" -v c="$(col freq "$lf")" '$3 == "UZ" && $5 == e + 0 {print $c}')
        "$RC" run "$QC" --out "$TMP/q" --name "$ty$e" --quiet --set eps="$e" --set freq="$from" \
            --set STOP="$stop" $C 2>/dev/null
        d=$(near "$TMP/q/b.$ty$e" "$ty" "$f")
        small "$d" 1e-6 && ok "$ty locus at eps = $e: f = $f Hz, the sweep's $ty $d away" ||
            notok "$ty locus at eps = $e" "f = $f, nearest $ty of the sweep $d away"
        n=$((n + 1))
    done
}
n=0
compare TR "$TMP/q/b.trl" 6.5 10 0.45 0.35 0.25 0.15
expect_exit "quarter car, body mode at eps = 0.3" 0 "" "$RC" run "$QC" --out "$TMP/q" \
    --name b --quiet --set eps=0.3 --set freq=0.8 --set STOP=1.58 $C
pd=$(rows "$TMP/q/b.b" | awk '$3 == "PD" {l = $4} END {print l}')
expect_exit "PD locus eps 0.3 -> 0.1" 0 "" "$RC" run "$QC" --out "$TMP/q" --name pdl --quiet \
    --from "$TMP/q/s.b" --restart "$pd" --set parameter=eps --set free=freq $C --set DS=-0.01 \
    --set DSMAX=0.02 --set STOP=0.1 --set UZR=0.28,0.2
compare PD "$TMP/q/b.pdl" 0.8 1.56 0.28 0.2
[ "$n" = 6 ] && ok "six comparisons" || notok "six comparisons" "$n"
grep -qi 'nan' "$TMP/q/b.trl" "$TMP/q/b.pdl" && notok "no NaN" "found" || ok "no NaN"
# --- loci of autonomous cycles (AUTO-07p's plp and tor, tests/peers/auto07p): a restart from a
#     point of an LP locus (2n states, beta) and of a TR locus (3n states, the rate nu) read
#     back from the s-file continues the same locus
export RIDECONT_CACHE="$TMP/cache" # the peer systems include peer.h, which the cache key misses
# after NAME INI FROM TYPE ARGS...: runs INI as NAME into $TMP/a from the first TYPE label of
# the run FROM
after() {
    name=$1 ini=$2 from=$3 type=$4
    shift 4
    lab=$(rows "$TMP/a/b.$from" | awk -v t="$type" '$3 == t {print $4; exit}')
    "$RC" run "$ini" --out "$TMP/a" --name "$name" --quiet --from "$TMP/a/s.$from" \
        --restart "$lab" "$@" 2>/dev/null
}
PLP=tests/peers/auto07p/plp
"$RC" run "$PLP/plp-ss.ini" --out "$TMP/a" --name ss --quiet 2>/dev/null
after ps "$PLP/plp-ps.ini" ss HB --set IAD=0
lp=$(rows "$TMP/a/b.ps" | awk '$3 == "LP" {print $4; exit}')
expect_exit "plp: LP locus of autonomous cycles" 0 "" "$RC" run "$PLP/plp-lp.ini" --out "$TMP/a" \
    --name lp --quiet --from "$TMP/a/s.ps" --restart "$lp" --set STOP=112
uz=$(rows "$TMP/a/b.lp" | awk '$3 == "UZ" {print $4; exit}')
r0=$(at UZ 1 "$TMP/a/b.lp" rho)
expect_exit "plp: restart from a point of the LP locus" 0 "" "$RC" run "$PLP/plp-lp.ini" \
    --out "$TMP/a" --name lp2 --quiet --from "$TMP/a/s.lp" --restart "$uz" --set NMX=4
r1=$(rows "$TMP/a/b.lp2" | awk -v c="$(col rho "$TMP/a/b.lp2")" 'NR == 1 {print $c}')
d=$(awk -v a="$r0" -v b="$r1" 'BEGIN {d = a - b; printf "%.3g", d < 0 ? -d : d}')
small "$d" 1e-9 && ok "it starts on the locus point (rho $r1)" || notok "starts on the point" "$r0 $r1"
[ "$(col beta "$TMP/a/b.lp2")" != "" ] && ok "beta is a column" || notok "beta column" "missing"
TOR=tests/peers/auto07p/tor
"$RC" run "$TOR/tor1.ini" --out "$TMP/a" --name o --quiet 2>/dev/null
after po "$TOR/tor2.ini" o HB
after bp "$TOR/tor3.ini" po BP --set NMX=12
tr=$(rows "$TMP/a/b.bp" | awk '$3 == "TR" {print $4; exit}')
expect_exit "tor: TR locus of autonomous cycles" 0 "" "$RC" run "$TOR/tor4.ini" --out "$TMP/a" \
    --name tr --quiet --from "$TMP/a/s.bp" --restart "$tr" --set NMX=8
nu0=$(rows "$TMP/a/b.tr" | awk -v c="$(col nu "$TMP/a/b.tr")" 'NR == 1 {print $c}')
expect_exit "tor: restart from a point of the TR locus" 0 "" "$RC" run "$TOR/tor4.ini" \
    --out "$TMP/a" --name tr2 --quiet --from "$TMP/a/s.tr" --restart 1 --set NMX=3
nu=$(rows "$TMP/a/b.tr2" | awk -v c="$(col nu "$TMP/a/b.tr2")" 'NR == 1 {print $c}')
# at TR1 theta = 0.6096 rad over the period 8.794: nu = 0.0693
awk -v v="$nu" -v w="$nu0" 'BEGIN {d = v - w; exit !(v > 0.06 && v < 0.08 && d * d < 1e-20)}' &&
    ok "nu = theta/T is a column, the restart's first point the stored one's ($nu)" ||
    notok "nu column" "'$nu', stored '$nu0'"
# the LP locus of the Bautin cycles (tests/data/bautin) ends at the fold-flip b2 = 0.9, named
# in the d-file and by `ridecont summary`
BAU=tests/data/bautin/bautin.ini
"$RC" run "$BAU" --out "$TMP/a" --name bc --quiet 2>/dev/null
lp=$(rows "$TMP/a/b.bc" | awk '$3 == "LP" {print $4; exit}')
expect_exit "Bautin: LP locus to the fold-flip" 0 "" "$RC" run "$BAU" --out "$TMP/a" --name bl \
    --quiet --from "$TMP/a/s.bc" --restart "$lp" --set parameter=b2 --set free=b1 \
    --set DS=-0.02 --set DSMAX=0.05 --set NMX=200
grep -q "^#! point [0-9]* EP: fold-flip (a multiplier at -1): the LP locus ends" "$TMP/a/d.bl" &&
    ok "the end is named in the d-file" || notok "d-file name" "$(grep '#!' "$TMP/a/d.bl" | tail -1)"
"$RC" summary "$TMP/a/b.bl" 2>&1 | grep -q "EP .*fold-flip" && ok "and by ridecont summary" ||
    notok "summary name" "$("$RC" summary "$TMP/a/b.bl" 2>&1 | tail -2)"
e=$(rows "$TMP/a/b.bl" | tail -1 | awk -v c="$(col b2 "$TMP/a/b.bl")" '{d = $c - 0.9;
    printf "%.3g", d < 0 ? -d : d}')
small "$e" 1e-6 && ok "at b2 = 0.9 ($e)" || notok "fold-flip at b2 = 0.9" "$e"
finish
