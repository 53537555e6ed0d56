#!/bin/sh
# demos/branch-point: a BP on the forced orbits u1 = 0 of the forced pitchfork, located at
# p = 0; restarting from its label switches to the branch u1 = sqrt(p) (the direction comes
# from the tangent stored in the s-file); `switch = none` stays on the old branch; an s-file
# without the tangent gives a clear error.
. "$(dirname "$0")/lib.sh"
INI=demos/branch-point/pitchfork.ini
D="$TMP/out"
B="$D/b.pitchfork"

expect_exit "run the branch u1 = 0" 0 "" "$RC" run "$INI" --out "$D" --quiet
rows() { grep -v '^#' "$B" | grep .; }
bp=$(rows | awk '$3 == "BP" { print $4 " " $5 }')
lab=${bp%% *}
p0=${bp#* }
if [ "$(echo "$bp" | grep -c .)" -eq 1 ] &&
    awk -v p="$p0" 'BEGIN { exit !(p < 1e-9 && p > -1e-9) }'; then
    ok "one BP, at p = $p0 (|p| < 1e-9)"
else notok "one BP at p = 0" "$bp"; fi
grep -q '^#@ tangent period=0 p=1$' "$D/s.pitchfork" && ok "the s-file stores the tangent" ||
    notok "the s-file stores the tangent" "$(grep '^#@ tangent' "$D/s.pitchfork" | head -1)"

# column of max(u1) in the b-file
col=$(grep '^# *BR' "$B" | head -1 | tr -s ' ' '\n' | grep -v '^#$' | grep -n '^max(u1)$' | cut -d: -f1)
expect_exit "restart at the BP label" 0 "" "$RC" run "$INI" --out "$D" --quiet --restart "$lab"
# branch 2: max(u1) = sqrt(p) (1e-8) at every point after the first, stable, up to p = 0.5
res=$(rows | awk -v c="$col" '$1 == 2 { n++; if (n == 1) next; d = $c - sqrt($5); if (d < 0) d = -d;
        if (d > m) m = d; if ($(NF - 1) != 1) uns++; last = $5 }
        END { printf "%d %.3g %d %s", n, m, uns + 0, last }')
set -- $res
if [ "$1" -gt 5 ] && awk -v m="$2" 'BEGIN { exit !(m < 1e-8) }' && [ "$3" -eq 0 ] &&
    awk -v p="$4" 'BEGIN { exit !(p > 0.5 - 1e-9 && p < 0.5 + 1e-9) }'; then
    ok "switched: $1 points on u1 = sqrt(p) (largest error $2), stable, to p = $4"
else notok "switched to u1 = sqrt(p)" "points $1, error $2, unstable $3, last p $4"; fi

# switch = none continues the old branch from the BP: u1 stays 0
expect_exit "restart with switch = none" 0 "" "$RC" run "$INI" --out "$D" --quiet --restart "$lab" \
    --set switch=none
m3=$(rows | awk -v c="$col" '$1 == 3 { d = $c; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
awk -v m="$m3" 'BEGIN { exit !(m < 1e-10) }' && ok "switch = none: u1 stays 0 ($m3)" ||
    notok "switch = none: u1 stays 0" "$m3"

# switch = bp at a point that is no BP is refused
expect_exit "switch = bp at an EP" 2 "needs a restart from a BP point" "$RC" run "$INI" --out "$D" \
    --quiet --restart 1 --set switch=bp

# an s-file block without the tangent (an older file): a clear error, nothing appended
grep -v '^#@ tangent' "$D/s.pitchfork" > "$TMP/s.old"
expect_exit "no stored direction" 2 "direction" "$RC" run "$INI" --out "$TMP/o2" --quiet \
    --restart "$lab" --from "$TMP/s.old"
[ ! -e "$TMP/o2/b.pitchfork" ] || [ "$(grep -vc '^#' "$TMP/o2/b.pitchfork")" -eq 0 ] &&
    ok "nothing written" || notok "nothing written" "$(ls "$TMP/o2")"
finish
