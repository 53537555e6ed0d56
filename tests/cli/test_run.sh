#!/bin/sh
# `ridecont run` on the Duffing demo: files, restart, and the error paths of bad input.
. "$(dirname "$0")/lib.sh"
DEMO=demos/duffing/duffing.ini

expect_exit "run duffing" 0 "" "$RC" run "$DEMO" --out "$TMP/a" --quiet
B="$TMP/a/b.duffing"
if [ -f "$B" ] && [ -f "$TMP/a/s.duffing" ] && [ -f "$TMP/a/d.duffing" ]; then ok "three files"; else notok "three files" "missing"; fi
hdr=$(grep '^#' "$B" | tail -1)
case "$hdr" in "#   BR     PT  TY   LAB"*) ok "column header";; *) notok "column header" "$hdr";; esac
first=$(grep -v '^#' "$B" | head -1 | awk '{print $3}')
[ "$first" = EP ] && ok "first row EP" || notok "first row EP" "$first"
last=$(grep -v '^#' "$B" | grep . | tail -1 | awk '{print $3}')
[ "$last" = EP ] && ok "last row EP" || notok "last row EP" "$last"
nlp=$(grep -v '^#' "$B" | awk '$3 == "LP"' | wc -l)
[ "$nlp" -eq 2 ] && ok "two folds" || notok "two folds" "$nlp"
grep -v '^#' "$B" | grep -qi 'nan\|inf' && notok "no NaN" "found" || ok "no NaN" # the rows: the header's command line holds mktemp's random name
# every row has the same number of columns as the header
ncol=$(echo "$hdr" | awk '{print NF - 1}')
bad=$(grep -v '^#' "$B" | grep . | awk -v n="$ncol" 'NF != n' | wc -l)
[ "$bad" -eq 0 ] && ok "rows complete" || notok "rows complete" "$bad rows"

# the files are not overwritten without --force
expect_exit "existing files" 1 "exists and replacing it was not asked for; choose another --name, or --force" "$RC" run "$DEMO" --out "$TMP/a" --quiet
expect_exit "--force replaces" 0 "" "$RC" run "$DEMO" --out "$TMP/a" --quiet --force

# restart from the second fold's label, continuing in F: a new branch in the same files
lab=$(grep -v '^#' "$B" | awk '$3 == "LP" {print $4}' | tail -1)
expect_exit "restart in another parameter" 0 "" "$RC" run "$DEMO" --out "$TMP/a" --quiet \
    --restart "$lab" --set parameter=F --set STOP=0.1,0.8 --set UZR=0.6
nbr=$(grep -v '^#' "$B" | grep . | awk '{print $1}' | sort -u | wc -l)
[ "$nbr" -eq 2 ] && ok "appended branch" || notok "appended branch" "$nbr branches"

# the fold curve from the first LP label, continued in F with omega free: it passes the cusp
# and ends at F = 0.5 at the other fold (1.43867014551, duffing.json)
lp1=$(grep -v '^#' "$B" | awk '$1 == 1 && $3 == "LP" {print $4}' | head -1)
expect_exit "fold curve" 0 "" "$RC" run "$DEMO" --out "$TMP/f" --quiet --from "$TMP/a/s.duffing" \
    --restart "$lp1" --set parameter=F --set fold=omega --set STOP=0.01,0.5 --set DS=-0.01
fend=$(grep -v '^#' "$TMP/f/b.duffing" | grep . | tail -1 | awk '{print $3, $5, $8}')
case "$fend" in "EP 5.0000000000000e-01 1.43867014551"*) ok "fold curve ends at the other fold";;
    *) notok "fold curve ends at the other fold" "$fend";; esac
grep -q "^#@ columns tau=1 states=2-5 " "$TMP/f/s.duffing" && ok "fold curve: u and w stored" ||
    notok "fold curve: u and w stored" "$(grep -m1 '^#@ columns' "$TMP/f/s.duffing")"
expect_exit "fold from an EP" 2 "no locus of EP points of forced orbits" "$RC" run "$DEMO" --out "$TMP/f2" \
    --from "$TMP/a/s.duffing" --restart 1 --set parameter=F --set fold=omega
expect_exit "fold without restart" 2 "restart from an LP label" "$RC" run "$DEMO" --out "$TMP/f2" \
    --set parameter=F --set fold=omega
expect_exit "fold in the same parameter" 2 "must be another parameter" "$RC" run "$DEMO" \
    --out "$TMP/f2" --from "$TMP/a/s.duffing" --restart "$lp1" --set fold=omega
expect_exit "fold point without fold: an ordinary branch from its orbit" 0 "" "$RC" run "$DEMO" \
    --out "$TMP/f2" --from "$TMP/f/s.duffing" --restart 1 --set NMX=3

# bad input: clear one-line messages, exit 2, nothing written
expect_exit "unknown --set" 2 "neither a run key nor a parameter" "$RC" run "$DEMO" --out "$TMP/b" --set BOGUS=1
expect_exit "NTST 0" 2 "NTST must be" "$RC" run "$DEMO" --out "$TMP/b" --set NTST=0
expect_exit "NCOL 9" 2 "NCOL must be between 2 and 7" "$RC" run "$DEMO" --out "$TMP/b" --set NCOL=9
expect_exit "bad number" 2 "not a number" "$RC" run "$DEMO" --out "$TMP/b" --set omega=1.2.3
expect_exit "no such file" 2 "cannot open" "$RC" run "$TMP/none.ini" --out "$TMP/b"
expect_exit "unknown option" 2 "unknown option" "$RC" run "$DEMO" --bogus
expect_exit "restart label missing" 2 "no label 99" "$RC" run "$DEMO" --out "$TMP/a" --restart 99
[ -e "$TMP/b" ] && notok "nothing written" "$(ls "$TMP/b")" || ok "nothing written"

# a system that does not compile: the compiler's message, exit 2
mkdir -p "$TMP/c"
cat > "$TMP/c/broken.c" <<'EOC'
#include <ridecont.h>
rc_system *ridecont_system(void) { return rc_system_create(2, 1) /* missing semicolon */ }
EOC
printf '[system]\nsource = broken.c\n[run]\nparameter = p1\n' > "$TMP/c/broken.ini"
expect_exit "does not compile" 2 "does not compile" "$RC" run "$TMP/c/broken.ini" --out "$TMP/c/out"
# a source without the entry point
printf '#include <ridecont.h>\nint unrelated(void) { return 0; }\n' > "$TMP/c/noentry.c"
printf '[system]\nsource = noentry.c\n' > "$TMP/c/noentry.ini"
expect_exit "no entry point" 2 "ridecont_system" "$RC" run "$TMP/c/noentry.ini" --out "$TMP/c/out"
# unknown keys and sections in the constants file
printf '[system]\nsource = %s\n[run]\nparameter = omega\nbogus = 1\n' "$(pwd)/demos/duffing/duffing.c" > "$TMP/c/badkey.ini"
expect_exit "unknown run key" 2 "badkey.ini:5: \[run\]" "$RC" run "$TMP/c/badkey.ini" --out "$TMP/c/out"
printf '[system]\nsource = %s\n[nonsense]\nx = 1\n' "$(pwd)/demos/duffing/duffing.c" > "$TMP/c/badsec.ini"
expect_exit "unknown section" 2 "badsec.ini:3: unknown section" "$RC" run "$TMP/c/badsec.ini" --out "$TMP/c/out"
printf '[system]\nsource = %s\n[parameter nope]\nvalue = 1\n' "$(pwd)/demos/duffing/duffing.c" > "$TMP/c/badpar.ini"
expect_exit "unknown parameter" 2 "badpar.ini:3" "$RC" run "$TMP/c/badpar.ini" --out "$TMP/c/out"
[ -e "$TMP/c/out" ] && notok "nothing written (c)" "$(ls "$TMP/c/out")" || ok "nothing written (c)"

# Newton failing at DSMIN: an MX row with the reason, exit 3
expect_exit "MX at DSMIN" 3 "MX" "$RC" run "$DEMO" --out "$TMP/d" --quiet --set ITNW=1 --set NWTN=1 --set EPSU=1e-14 --set EPSL=1e-14 --set DSMIN=1e-3
last=$(grep -v '^#' "$TMP/d/b.duffing" | grep . | tail -1 | awk '{print $3}')
[ "$last" = MX ] && ok "MX row" || notok "MX row" "$last"
grep -q '^#! point .* MX: no convergence' "$TMP/d/d.duffing" && ok "MX reason in d-file" || notok "MX reason in d-file" "missing"
finish
