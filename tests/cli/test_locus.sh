#!/bin/sh
# Two-parameter loci of equilibria from the command line (`--set free=P1`), on two of the AUTO
# peer models: the LP locus of the cusp normal form against its closed form 4 lambda^3 =
# 27 mu^2 with its cusp (CP), and an HB locus of the A -> B -> C reactor (with its column l1)
# against one-parameter runs at the second parameter's value taken from the locus. Plus the
# refusal of a type without a locus.
. "$(dirname "$0")/lib.sh"
CUSP=tests/peers/auto07p/cusp/cusp.ini
ABC=tests/peers/auto07p/abc/abc1.ini
rows() { grep -v '^#' "$1" | grep .; }
# col NAME FILE: the b-file column of NAME (from the column header)
col() { grep '^#   BR' "$2" | awk -v n="$1" '{for (i = 2; i <= NF; i++) if ($i == n) print i - 1}'; }

expect_exit "cusp equilibria" 0 "" "$RC" run "$CUSP" --out "$TMP/c" --name up --quiet
lp=$(rows "$TMP/c/b.up" | awk '$3 == "LP" {print $4; exit}')
expect_exit "cusp LP locus" 0 "" "$RC" run "$CUSP" --out "$TMP/c" --name lp --quiet \
    --from "$TMP/c/s.up" --restart "$lp" --set parameter=lambda --set free=mu --set DS=-0.01 \
    --set STOP=1
B="$TMP/c/b.lp"
L=$(col lambda "$B") M=$(col mu "$B")
worst=$(rows "$B" | awk -v l="$L" -v m="$M" '{d = 4 * $l^3 - 27 * $m^2; d = d < 0 ? -d : d;
    if (d > w) w = d} END {printf "%.3g", (NR > 20 ? w : 1)}')
awk -v w="$worst" 'BEGIN {exit !(w < 1e-9)}' && ok "every point on 4 lambda^3 = 27 mu^2 ($worst)" ||
    notok "every point on 4 lambda^3 = 27 mu^2" "$worst"
cusp=$(rows "$B" | awk -v l="$L" -v m="$M" '$3 == "CP" {print $l, $m}')
echo "$cusp" | awk '{exit !(NF == 2 && $1 < 1e-6 && $1 > -1e-6 && $2 < 1e-8 && $2 > -1e-8)}' &&
    ok "the cusp is the locus's one CP ($cusp)" || notok "the cusp is the locus's one CP" "$cusp"
n=$(rows "$B" | awk '$3 != "--" && $3 != "EP"' | wc -l)
[ "$n" -eq 1 ] && ok "no other special point (no LP at the cusp)" ||
    notok "no other special point" "$(rows "$B" | awk '$3 != "--" && $3 != "EP" {print $3}')"
grep -q "^#! point [0-9]* CP: cusp: the fold's normal-form coefficient" "$TMP/c/d.lp" &&
    ok "the CP's note in the d-file" || notok "the CP's note in the d-file" "$(grep CP "$TMP/c/d.lp")"
end=$(rows "$B" | tail -1 | awk -v l="$L" -v m="$M" '{print $3, $l, $m}')
case "$end" in "EP 1.0000000000000e+00 -3.84900179459"*) ok "ends at the other fold";;
    *) notok "ends at the other fold" "$end";; esac
grep -q "^#@ columns tau=1 states=2-3 " "$TMP/c/s.lp" && ok "x and w stored" ||
    notok "x and w stored" "$(grep -m1 '^#@ columns' "$TMP/c/s.lp")"
grep -qi 'nan' "$B" && notok "no NaN" "found" || ok "no NaN"
# exported to AUTO-07p's format the cusp carries AUTO's code for CP (-2)
expect_exit "export the locus" 0 "AUTO-07p format" "$RC" export --auto "$B"
ty=$(awk '$1 != 0 && NF > 4 && $4 != 0 {printf "%s ", $3}' "$TMP/c/auto/b.lp")
[ "$ty" = "9 -2 9 " ] && ok "AUTO types EP CP EP ($ty)" || notok "AUTO types EP CP EP" "$ty"

expect_exit "abc equilibria" 0 "" "$RC" run "$ABC" --out "$TMP/a" --name eq --quiet
hb=$(rows "$TMP/a/b.eq" | awk '$3 == "HB" {print $4; exit}')
expect_exit "abc HB locus" 0 "" "$RC" run "$ABC" --out "$TMP/a" --name hb --quiet \
    --from "$TMP/a/s.eq" --restart "$hb" --set parameter=D --set free=B --set DSMAX=0.02 \
    --set STOP=0.1,0.4 --set UZR=0.21
grep -q "^#@ columns tau=1 states=2-9 " "$TMP/a/s.hb" && ok "u, omega^2, v, pad stored" ||
    notok "u, omega^2, v, pad stored" "$(grep -m1 '^#@ columns' "$TMP/a/s.hb")"
# the first Lyapunov coefficient is a column of HB loci: negative (supercritical) along this one
l1=$(rows "$TMP/a/b.hb" | awk -v c="$(col l1 "$TMP/a/b.hb")" '{if (c == "" || $c >= 0) bad++}
    END {print NR, bad + 0}')
case "$l1" in *" 0") ok "column l1 < 0 on every row ($l1)";; *) notok "column l1 < 0" "$l1";; esac
# at the Hopf point it restarts from, the locus's l1 (from its vector v) equals the one in the
# note of the one-parameter run's HB (from the eigenvector there)
a=$(rows "$TMP/a/b.hb" | head -1 | awk -v c="$(col l1 "$TMP/a/b.hb")" '{print $c}')
b=$(grep -m1 '^#! point [0-9]* HB: first Lyapunov coefficient' "$TMP/a/d.eq" | sed 's/.*l1 = \([^ ]*\) .*/\1/')
awk -v a="$a" -v b="$b" 'BEGIN {d = a - b; exit !(b != "" && d < 1e-6 && d > -1e-6)}' &&
    ok "l1 in the HB note ($b) = the locus's first l1 ($a)" || notok "l1 of the HB note" "'$b' vs '$a'"
# the locus's B at D = 0.21, and a one-parameter run in D at that B: a Hopf point at D = 0.21
b21=$(rows "$TMP/a/b.hb" | awk -v b="$(col B "$TMP/a/b.hb")" '$3 == "UZ" {print $b; exit}')
expect_exit "abc at the locus's B" 0 "" "$RC" run "$ABC" --out "$TMP/a" --name fix --quiet \
    --set B="$b21" --set EPSS=1e-8
d=$(rows "$TMP/a/b.fix" | awk -v c="$(col D "$TMP/a/b.fix")" '$3 == "HB" {e = $c - 0.21;
    e = e < 0 ? -e : e; if (!n++ || e < m) m = e} END {printf "%.3g", (n ? m : 1)}')
awk -v d="$d" 'BEGIN {exit !(d < 1e-6)}' && ok "one-parameter Hopf point at D = 0.21 ($d)" ||
    notok "one-parameter Hopf point at D = 0.21" "$d (B = $b21)"

expect_exit "no locus of EP points" 2 "no locus of EP points of equilibria yet" "$RC" run "$ABC" \
    --out "$TMP/a" --name ep --from "$TMP/a/s.eq" --restart 1 --set parameter=D --set free=B
finish
