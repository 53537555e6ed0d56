#!/bin/sh
# `branches = all` on demos/branch-point (the forced pitchfork u1' = p u1 - u1^3,
# u2' = -u2 + cos t): one run follows the orbits u1 = 0 from p = -0.5 to 0.5 and, from their BP
# at p = 0, the new branch in both directions, u1 = +sqrt(p) and u1 = -sqrt(p), into the same
# files: branches 1, 2, 3 with labels 1 to 7, each switched branch from p = 0 to the STOP at
# p = 0.5; appended to existing files the numbers go on; a bad value of the keys is refused
# with its file and line.
. "$(dirname "$0")/lib.sh"
INI=demos/branch-point/pitchfork.ini
D="$TMP/out"
B="$D/b.pitchfork"

expect_exit "run with branches = all" 0 "3 branches" "$RC" run "$INI" --out "$D" \
    --set branches=all
rows() { grep -v '^#' "$B" | grep .; }
col() { grep '^# *BR' "$B" | head -1 | tr -s ' ' '\n' | grep -v '^#$' | grep -n "^$1\$" | cut -d: -f1; }
brs=$(rows | awk '{ print $1 }' | uniq | tr '\n' ' ')
[ "$brs" = "1 2 3 " ] && ok "branches 1 2 3 in one b-file" || notok "branches 1 2 3" "$brs"
labs=$(grep '^#@ label=' "$D/s.pitchfork" | sed 's/^#@ label=\([0-9]*\).*/\1/' | tr '\n' ' ')
[ "$labs" = "1 2 3 4 5 6 7 " ] && ok "labels 1 to 7 in one s-file" || notok "labels 1 to 7" "$labs"
cmax=$(col 'max(u1)') cmin=$(col 'min(u1)')
# branch 2: max(u1) = sqrt(p); branch 3: min(u1) = -sqrt(p) (1e-8 after the first point); both
# from p = 0 (1e-9) to 0.5
for b in 2 3; do
    res=$(rows | awk -v b="$b" -v cx="$cmax" -v cn="$cmin" '$1 == b { n++; if (n == 1) { p0 = $5; next }
            v = b == 2 ? $cx - sqrt($5) : $cn + sqrt($5); if (v < 0) v = -v; if (v > m) m = v; last = $5 }
            END { printf "%d %.3g %s %s", n, m, p0, last }')
    set -- $res
    if [ "$1" -gt 5 ] && awk -v m="$2" -v a="$3" -v z="$4" \
        'BEGIN { exit !(m < 1e-8 && a < 1e-9 && a > -1e-9 && z > 0.5 - 1e-9 && z < 0.5 + 1e-9) }'; then
        ok "branch $b: $1 points on u1 = $([ "$b" = 2 ] && echo +)$([ "$b" = 3 ] && echo -)sqrt(p) (error $2), p = $3 to $4"
    else notok "branch $b" "points $1, error $2, from p = $3 to $4"; fi
done
# a tree appended to the files of a run (a restart from its label 1 without --from): its
# branches and labels go on after the file's, in the b-file and in the summary
expect_exit "first run" 0 "" "$RC" run "$INI" --out "$TMP/ap" --quiet
out=$("$RC" run "$INI" --out "$TMP/ap" --restart 1 --set branches=all 2>&1)
brs=$(grep -v '^#' "$TMP/ap/b.pitchfork" | grep . | awk '{ print $1 }' | uniq | tr '\n' ' ')
[ "$brs" = "1 2 3 4 " ] && ok "appended tree: branches 1 2 3 4" || notok "appended tree" "$brs"
echo "$out" | grep -q '^ *4 *10 EP ' && ok "summary: branch 4, label 10 as in the files" ||
    notok "summary numbers" "$(echo "$out" | tail -3)"
# branch_depth 1 is the same here (the switched branches have no BP)
expect_exit "branch_depth = 1" 0 "3 branches" "$RC" run "$INI" --out "$D" --force \
    --set branches=all --set branch_depth=1
# a locus has no branches to follow: refused before anything runs
expect_exit "branches = all on a locus" 2 "a locus (free = p) has none" "$RC" run "$INI" \
    --out "$TMP/o4" --restart 2 --from "$D/s.pitchfork" --set free=p --set parameter=p \
    --set branches=all
printf '[system]\nsource = %s\n[run]\nparameter = p\nbranches = every\n' \
    "$PWD/demos/branch-point/pitchfork.c" > "$TMP/bad.ini"
expect_exit "branches = every" 2 "bad.ini:5: .*branches: 'every' is not one or all" "$RC" run \
    "$TMP/bad.ini" --out "$TMP/o3"
finish
