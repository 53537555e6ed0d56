#!/bin/sh
# An ordinary one-parameter branch restarted from a point of a locus (no `free` key): it starts
# from the point's orbit and parameters. The Duffing oscillator's fold curve in (F, omega): a
# branch in F at the fixed omega of its point at F = 0.3 starts on that orbit and has its LP
# there; the damped Mathieu equation's PD locus in (eps, delta): a branch in eps at the fixed
# delta of its point at eps = 0.3 has its PD there, and from its TR locus of x = 0 in (delta,
# zeta) a branch in zeta at delta = 0.15 its TR at zeta = 0; the HB locus of AUTO-07p's abc
# reactor in (D, B): a branch of equilibria in D at the fixed B of its point at D = 0.21 has its
# HB there. The LP locus of autonomous cycles of AUTO-07p's plp in (s0, rho): a branch in rho at
# s0 = 111 has its LP there.
. "$(dirname "$0")/lib.sh"
DUF=demos/duffing/duffing.ini
MAT=demos/mathieu/mathieu-damped.ini
ABC=tests/peers/auto07p/abc/abc1.ini
rows() { grep -v '^#' "$1" | grep .; }
# col NAME FILE: the b-file column of NAME (from the column header)
col() { grep '^#   BR' "$2" | awk -v n="$1" '{for (i = 2; i <= NF; i++) if ($i == n) print i - 1}'; }
# val TYPE K FILE NAME: NAME at the K-th point of TYPE
val() { rows "$3" | awk -v t="$1" -v k="$2" -v c="$(col "$4" "$3")" '$3 == t && ++n == k {print $c}'; }
# lab TYPE FILE: the first label of TYPE
lab() { rows "$2" | awk -v t="$1" '$3 == t {print $4; exit}'; }
# states FILE LAB N: the first N states of every row of block LAB, one number a line
states() { awk -v l="$2" -v n="$3" '/^#@ label=/ { on = ($0 ~ "^#@ label=" l " ") }
    !on || /^#/ || !NF { next } { for (i = 2; i <= n + 1; i++) print $i }' "$1"; }
# maxdiff A B: the largest |a - b| of two lists of numbers (1 when their lengths differ)
maxdiff() { paste "$1" "$2" | awk 'NF != 2 { bad = 1 } { d = $1 - $2; d = d < 0 ? -d : d;
    if (d > m) m = d } END { printf "%.3g", bad || !NR ? 1 : m }'; }
small() { awk -v d="$1" -v t="$2" 'BEGIN {exit !(d < t)}'; }
# started TAG LOCUS-S LAB S D NOTE N: the d-file D names the start from point LAB of the locus
# (its note's end NOTE), and the first N states of the first block of S are that point's
# orbit or equilibrium (to 1e-10)
started() {
    grep -q "^#! point 1 EP: restart from a point of $6" "$5" &&
        ok "$1: the d-file names the start" || notok "$1: d-file note" "$(grep -m1 '^#!' "$5")"
    states "$2" "$3" "$7" > "$TMP/a"
    states "$4" 1 "$7" > "$TMP/b"
    d=$(maxdiff "$TMP/a" "$TMP/b")
    small "$d" 1e-10 && ok "$1: the first point is the locus's orbit ($d)" || notok "$1: orbit" "$d"
}
# near WHAT GOT WANT TOL: ok when |GOT - WANT| < TOL
near() {
    d=$(awk -v a="$2" -v b="$3" 'BEGIN {d = a - b; printf "%.3g", (d < 0 ? -d : d)}')
    small "$d" "$4" && ok "$1 ($d)" || notok "$1" "$d (got '$2', expected '$3')"
}

# --- Duffing: the fold curve from the first LP, with a labelled point at F = 0.3
expect_exit "Duffing branch in omega" 0 "" "$RC" run "$DUF" --out "$TMP/d" --name w --quiet
expect_exit "fold curve" 0 "" "$RC" run "$DUF" --out "$TMP/d" --name lp --quiet \
    --from "$TMP/d/s.w" --restart "$(lab LP "$TMP/d/b.w")" --set parameter=F --set free=omega \
    --set STOP=0.01,0.5 --set DS=-0.01 --set UZR=0.3
uz=$(lab UZ "$TMP/d/b.lp")
om=$(val UZ 1 "$TMP/d/b.lp" omega)
expect_exit "a branch in F from the fold curve's point" 0 "" "$RC" run "$DUF" --out "$TMP/d" \
    --name f --quiet --from "$TMP/d/s.lp" --restart "$uz" --set parameter=F --set DS=-0.01 \
    --set NMX=20
started LP "$TMP/d/s.lp" "$uz" "$TMP/d/s.f" "$TMP/d/d.f" "an LP locus of orbits: its orbit" 2
near "omega of the locus point" "$(val EP 1 "$TMP/d/b.f" omega)" "$om" 1e-12
near "F of the locus point" "$(val EP 1 "$TMP/d/b.f" F)" 0.3 1e-12
near "the branch has its LP at the locus point" "$(val LP 1 "$TMP/d/b.f" F)" 0.3 1e-6

# --- damped Mathieu: the PD locus from the delta-branch's first PD, a point at eps = 0.3
expect_exit "Mathieu branch in delta" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name d --quiet
expect_exit "PD locus" 0 "" "$RC" run "$MAT" --out "$TMP/m" --name pd --quiet \
    --from "$TMP/m/s.d" --restart "$(lab PD "$TMP/m/b.d")" --set parameter=eps \
    --set free=delta --set DS=-0.02 --set STOP=0.8 --set UZR=0.3
uz=$(lab UZ "$TMP/m/b.pd")
de=$(val UZ 1 "$TMP/m/b.pd" delta)
expect_exit "a branch in eps from the PD locus's point" 0 "" "$RC" run "$MAT" --out "$TMP/m" \
    --name e --quiet --from "$TMP/m/s.pd" --restart "$uz" --set parameter=eps --set DS=0.01 \
    --set NMX=20
started PD "$TMP/m/s.pd" "$uz" "$TMP/m/s.e" "$TMP/m/d.e" "a PD locus of orbits: its orbit" 2
near "eps of the locus point" "$(val EP 1 "$TMP/m/b.e" eps)" 0.3 1e-12
near "delta of the locus point" "$(val EP 1 "$TMP/m/b.e" delta)" "$de" 1e-12
near "the branch has its PD at the locus point" "$(val PD 1 "$TMP/m/b.e" eps)" 0.3 1e-6

# --- damped Mathieu: the TR locus of x = 0 in (delta, zeta) (zeta = 0 on it), a point at
#     delta = 0.15: a branch in zeta at that delta has its TR at zeta = 0
expect_exit "Mathieu branch in zeta" 0 "" "$RC" run "$MAT" --out "$TMP/t" --name z --quiet \
    --set parameter=zeta --set zeta=-0.05 --set delta=0.1 --set eps=0.1 --set STOP=0.05 \
    --set DSMAX=0.01
expect_exit "TR locus" 0 "" "$RC" run "$MAT" --out "$TMP/t" --name tr --quiet \
    --from "$TMP/t/s.z" --restart "$(lab TR "$TMP/t/b.z")" --set parameter=delta \
    --set free=zeta --set DS=0.01 --set STOP=1 --set UZR=0.15
uz=$(lab UZ "$TMP/t/b.tr")
expect_exit "a branch in zeta from the TR locus's point" 0 "" "$RC" run "$MAT" --out "$TMP/t" \
    --name e --quiet --from "$TMP/t/s.tr" --restart "$uz" --set parameter=zeta --set DS=0.01 \
    --set NMX=20
started TR "$TMP/t/s.tr" "$uz" "$TMP/t/s.e" "$TMP/t/d.e" "a TR locus of orbits: its orbit" 2
near "delta of the locus point" "$(val EP 1 "$TMP/t/b.e" delta)" 0.15 1e-12
near "the branch has its TR at the locus point" "$(val TR 1 "$TMP/t/b.e" zeta)" 0 1e-6

# --- AUTO-07p's plp: the LP locus of autonomous cycles in (s0, rho), a point at s0 = 111: a
#     branch of cycles in rho at that s0 has its LP there
export RIDECONT_CACHE="$TMP/cache" # the peer systems include peer.h, which the cache key misses
PLP=tests/peers/auto07p/plp
"$RC" run "$PLP/plp-ss.ini" --out "$TMP/p" --name ss --quiet 2>/dev/null
"$RC" run "$PLP/plp-ps.ini" --out "$TMP/p" --name ps --quiet --from "$TMP/p/s.ss" \
    --restart "$(lab HB "$TMP/p/b.ss")" --set IAD=0 2>/dev/null
expect_exit "plp: LP locus of autonomous cycles" 0 "" "$RC" run "$PLP/plp-lp.ini" --out "$TMP/p" \
    --name lp --quiet --from "$TMP/p/s.ps" --restart "$(lab LP "$TMP/p/b.ps")" --set STOP=112
uz=$(lab UZ "$TMP/p/b.lp")
rho=$(val UZ 1 "$TMP/p/b.lp" rho)
expect_exit "a branch in rho from the LP locus's point" 0 "" "$RC" run "$PLP/plp-ps.ini" \
    --out "$TMP/p" --name e --quiet --from "$TMP/p/s.lp" --restart "$uz" --set DS=-0.01 \
    --set NMX=30
started "autonomous LP" "$TMP/p/s.lp" "$uz" "$TMP/p/s.e" "$TMP/p/d.e" \
    "an LP locus of orbits: its orbit" 2
near "s0 of the locus point" "$(val EP 1 "$TMP/p/b.e" s0)" 111 1e-12
near "the branch has its LP at the locus point" "$(val LP 1 "$TMP/p/b.e" rho)" "$rho" 1e-6

# --- abc: the HB locus from the first HB of the branch in D, a point at D = 0.21
expect_exit "abc equilibria" 0 "" "$RC" run "$ABC" --out "$TMP/q" --name eq --quiet
expect_exit "HB locus" 0 "" "$RC" run "$ABC" --out "$TMP/q" --name hb --quiet \
    --from "$TMP/q/s.eq" --restart "$(lab HB "$TMP/q/b.eq")" --set parameter=D --set free=B \
    --set DSMAX=0.02 --set STOP=0.1,0.4 --set UZR=0.21
uz=$(lab UZ "$TMP/q/b.hb")
bb=$(val UZ 1 "$TMP/q/b.hb" B)
expect_exit "a branch in D from the HB locus's point" 0 "" "$RC" run "$ABC" --out "$TMP/q" \
    --name e --quiet --from "$TMP/q/s.hb" --restart "$uz" --set parameter=D --set DS=-0.001 \
    --set NMX=20
started HB "$TMP/q/s.hb" "$uz" "$TMP/q/s.e" "$TMP/q/d.e" \
    "an HB locus of equilibria: its equilibrium" 3
near "B of the locus point" "$(val EP 1 "$TMP/q/b.e" B)" "$bb" 1e-12
near "the branch has its HB at the locus point" "$(val HB 1 "$TMP/q/b.e" D)" 0.21 1e-6
grep -qi 'nan' "$TMP/m/b.e" "$TMP/d/b.f" "$TMP/t/b.e" "$TMP/p/b.e" "$TMP/q/b.e" && notok "no NaN" "found" || ok "no NaN"
finish
