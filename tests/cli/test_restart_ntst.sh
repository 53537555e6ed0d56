#!/bin/sh
# A given NTST (and NCOL) applies at every kind of restart, switching ones too: AUTO-07p's demo
# tor (tests/peers/auto07p/tor), the cycles from its Hopf point restarted at their BP
# (switch = auto: the other branch) with NTST = 50 and with NCOL = 3, and that branch's PD
# restarted with an odd NTST = 41, and its TR as a locus (NTST = 30, NCOL = 3). The stored
# points are interpolated to the run's mesh; the b-file header and the s-file blocks name the
# discretization used.
. "$(dirname "$0")/lib.sh"
export RIDECONT_INCLUDE="${RIDECONT_INCLUDE:-$(pwd)/src}"
T=tests/peers/auto07p/tor
D="$TMP/out"

expect_exit "equilibria" 0 "" "$RC" run $T/tor1.ini --out "$D" --name o --quiet --set NMX=40
hb=$(awk '!/^#/ && $3 == "HB" { print $4; exit }' "$D/b.o")
expect_exit "cycles from HB $hb" 0 "" "$RC" run $T/tor2.ini --out "$D" --name po --quiet \
    --from "$D/s.o" --restart "$hb" --set NMX=30
bp=$(awk '!/^#/ && $3 == "BP" { print $4; exit }' "$D/b.po")
grep -q "^#@ label=$bp type=BP .* ntst=20 ncol=4 " "$D/s.po" && ok "BP $bp stored with NTST 20" ||
    notok "BP $bp stored with NTST 20" "$(grep "^#@ label=$bp " "$D/s.po")"

# header_is NAME NTST NCOL: the b-file's discretization, and every s-file block's
header_is() {
    if grep -q "^# problem: autonomous; continued parameter: rn; NTST $2; NCOL $3$" "$D/b.$1" &&
        ! grep "^#@ label=" "$D/s.$1" | grep -qv " ntst=$2 ncol=$3 "; then
        ok "$1 runs with NTST $2, NCOL $3"
    else notok "$1 runs with NTST $2, NCOL $3" "$(sed -n 3p "$D/b.$1"; grep '^#@ label=' "$D/s.$1")"; fi
}
expect_exit "BP switch, NTST = 50" 0 "" "$RC" run $T/tor3.ini --out "$D" --name bp50 --quiet \
    --from "$D/s.po" --restart "$bp" --set NTST=50 --set NMX=20
header_is bp50 50 4
# the same branch as on the stored mesh: the first steps' rn agrees to the discretization error
expect_exit "BP switch, stored NTST" 0 "" "$RC" run $T/tor3.ini --out "$D" --name bp20 --quiet \
    --from "$D/s.po" --restart "$bp" --set NMX=5
header_is bp20 20 4
row() { awk -v p="$2" '!/^#/ && $2 == p { print $5 }' "$D/b.$1"; }
a=$(row bp20 5)
b=$(row bp50 5)
awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; exit !(a != "" && b != "" && d * d < 1e-12 && a < -0.587) }' &&
    ok "point 5 of the new branch: rn $a (NTST 20), $b (NTST 50)" ||
    notok "point 5 of the new branch on both meshes" "rn $a, $b"
expect_exit "BP switch, NCOL = 3" 0 "" "$RC" run $T/tor3.ini --out "$D" --name bpc3 --quiet \
    --from "$D/s.po" --restart "$bp" --set NCOL=3 --set NMX=3
header_is bpc3 20 3
pd=$(awk '!/^#/ && $3 == "PD" { print $4; exit }' "$D/b.bp50")
[ -n "$pd" ] && ok "a PD on the new branch (label $pd)" || notok "a PD on the new branch" "$(grep -v '^#' "$D/b.bp50" | awk '$4 != 0')"
expect_exit "PD switch, NTST = 41" 0 "" "$RC" run $T/tor3.ini --out "$D" --name pd41 --quiet \
    --from "$D/s.bp50" --restart "$pd" --set NTST=41 --set NMX=3
header_is pd41 41 4
# a locus (tor4.ini: the TR locus in (rn, be), NTST = 25 in the file) from the TR of bp50
tr=$(awk '!/^#/ && $3 == "TR" { print $4; exit }' "$D/b.bp50")
expect_exit "TR locus from TR $tr, NTST = 30, NCOL = 3" 0 "" "$RC" run $T/tor4.ini --out "$D" --name tr30 \
    --quiet --from "$D/s.bp50" --restart "$tr" --set NTST=30 --set NCOL=3 --set NMX=3
header_is tr30 30 3
# tor3.ini's NTST = 20 is given too: the doubled orbit takes it, not twice the stored 50
expect_exit "PD switch, the file's NTST" 0 "" "$RC" run $T/tor3.ini --out "$D" --name pd20 --quiet \
    --from "$D/s.bp50" --restart "$pd" --set NMX=3
header_is pd20 20 4
# the note of the switch says when the doubled orbit is not on the stored mesh twice (there
# the stored PD is not that discretization's own: the branch starts off it); NTST = 100,
# twice the stored 50, is that mesh
grep -q "^#! point 1 EP: branch switched at a period doubling; the doubled orbit on NTST 41, NCOL 4, not the stored mesh twice (NTST 100, NCOL 4)" "$D/d.pd41" &&
    ok "PD switch onto another mesh: noted" || notok "PD switch onto another mesh: noted" "$(grep '^#!' "$D/d.pd41" | head -3)"
expect_exit "PD switch, NTST = 100" 0 "" "$RC" run $T/tor3.ini --out "$D" --name pd100 --quiet \
    --from "$D/s.bp50" --restart "$pd" --set NTST=100 --set NMX=3
grep -q "^#! point 1 EP: branch switched at a period doubling$" "$D/d.pd100" &&
    ok "PD switch on the stored mesh twice: no mesh note" || notok "PD switch on the stored mesh twice" "$(grep '^#!' "$D/d.pd100" | head -3)"
finish
