#!/bin/sh
# demos/bus-damper-degradation/map.sh: the settings of one stream of loci and the guard of a PD
# locus continued through its codimension-two points (LOCUS_PAST). locus_sets gives LOCUS_SETS
# and then LOCUS_SETS_TY_BAND (bus-full's body band runs on NTST 120, the rest of its map on
# NTST 60). locus_back tells a restart that goes back along the locus: the located end of a
# segment can lie behind its last step (bus-full's PD locus from 0.98295 Hz at eps 0.1: the
# fold-flip point at eps 0.145966 located 2.2e-5 below the last step, the restart from it went
# on downwards and retraced 180 points to eps 0.115 and 0.127), so the way of the last five
# rows is the reference, not the last step; and a restart just past a turn steps the right way
# first and then retraces, so a restart whose next rows lie on the locus goes back too.
# Made-up b-files with the columns of a locus.
. "$(dirname "$0")/lib.sh"
DEMO=$(pwd)/demos/bus-damper-degradation
bf() { # FILE ROWS: "TY eps freq" rows as a b-file
    { echo "#   BR    PT  TY   LAB  eps  freq"
      echo "$2" | awk 'NF { printf "1 %d %s %d %s %s\n", NR, $1, NR, $2, $3 }'; } > "$TMP/$1"
}
# upwards in eps, the end located behind the last step
bf seg "-- 0.1450 0.99150
-- 0.1455 0.99146
-- 0.1458 0.99143
-- 0.1460 0.99142
EP 0.14597 0.991424"
bf back "EP 0.14597 0.991424
-- 0.14590 0.991428"
bf on "EP 0.14597 0.991424
-- 0.14620 0.991410"
# shellcheck disable=SC1090
(. "$DEMO/map.sh" && locus_back "$TMP/seg" "$TMP/back") && ok "a restart downwards from an end located behind the last step goes back" ||
    notok "locus_back" "the restart going back not seen"
# shellcheck disable=SC1090
(. "$DEMO/map.sh" && locus_back "$TMP/seg" "$TMP/on") && notok "locus_back" "the restart going on taken as going back" ||
    ok "a restart upwards goes on"
# a turn in eps just before the end: the restart first steps down, the way of the last rows,
# and then climbs back along the locus (the same PD locus past eps 0.115)
bf turn "-- 0.1300 0.99100
-- 0.1250 0.99120
-- 0.1200 0.99140
-- 0.1160 0.99150
LP 0.11517 0.991538
EP 0.11518 0.991540"
bf retrace "EP 0.11518 0.991540
-- 0.11517 0.991538
-- 0.1170 0.991475
-- 0.1190 0.991420
-- 0.1230 0.991280
-- 0.1270 0.991120"
# shellcheck disable=SC1090
(. "$DEMO/map.sh" && locus_back "$TMP/turn" "$TMP/retrace") && ok "a restart past a turn that retraces the locus goes back" ||
    notok "locus_back" "the retrace after the turn not seen"
# shellcheck disable=SC1090,SC2034
got=$(. "$DEMO/map.sh" && LOCUS_SETS="DSMAX=0.05" && LOCUS_SETS_PD_body="NTST=120 IAD=0" &&
    echo "$(locus_sets PD body) / $(locus_sets TR body)")
# shellcheck disable=SC2086
[ "$(echo $got)" = "DSMAX=0.05 NTST=120 IAD=0 / DSMAX=0.05" ] && ok "locus_sets: LOCUS_SETS, then the stream's own" ||
    notok "locus_sets" "'$got'"
finish
