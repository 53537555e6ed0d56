#!/bin/sh
# A test function whose sign a mesh adaptation changes at a point (the zero lies within the
# change of discretization, behind the point: the step that ended there saw the old sign at
# both ends, the next one starts from the new sign) is located between the point and one
# behind it on the new mesh and reported after it with the adaptation's note. The fold curve
# of the damper demo's up fold at eps 0.6 (tests/data/remesh) adapts its mesh at the point just
# before the cusp (eps 0.6467): without this the cusp is passed without an LP. A STOP = LP1
# counts the located point as it counts a step's.
. "$(dirname "$0")/lib.sh"
D=tests/data/remesh
"$RC" run constants/bus-full.ini --out "$TMP/fc" --name fc --force --quiet --set amp=0.015 \
    --from "$D/lp-eps0.6.s" --restart 2 --set parameter=eps --set fold=freq --set DS=0.002 \
    --set DSMAX=0.05 --set NMX=100 --set STOP=0.55,0.7 --set MESH_TOL=1e-3 > "$TMP/fc.log" 2>&1
lp=$(awk '/^#/ || !NF { next } $3 == "LP" { print $2, $5 }' "$TMP/fc/b.fc")
set -- $lp
if [ $# -eq 2 ] && echo "$2" | awk '{ d = $1 - 0.6467149; exit !(d < 5e-4 && d > -5e-4) }'; then
    ok "the cusp: LP at point $1, eps $2"
else notok "the cusp" "LP rows: '$lp' ($(tail -1 "$TMP/fc.log"))"; fi
note=$(grep "^#! point ${1:-0} LP:" "$TMP/fc/d.fc")
echo "$note" | grep -q 'the mesh adaptation at point [0-9]* (NTST [0-9]* to [0-9]*) changed the sign of the LP test there' &&
    ok "its note: ${note#\#! }" || notok "the note" "'$note'"
# the point before it in the file is the adapted one, on the far side of the cusp's parameter
prev=$(awk -v p="${1:-0}" '/^#/ || !NF { next } $2 == p - 1 { print $5 }' "$TMP/fc/b.fc")
echo "$prev $2" | awk '{ exit !($1 < $2 && $2 - $1 < 1e-3) }' &&
    ok "the adapted point at eps $prev, just below the cusp" || notok "the adapted point" "'$prev' against '$2'"
[ "$(awk '/^#/ || !NF { next } { t = $3 } END { print t }' "$TMP/fc/b.fc")" = EP ] &&
    ok "the curve goes on to its STOP" || notok "the end" "$(tail -1 "$TMP/fc.log")"
# STOP = LP1 counts it, as it counts a step's LP: the curve ends there
"$RC" run constants/bus-full.ini --out "$TMP/fs" --name fs --force --quiet --set amp=0.015 \
    --from "$D/lp-eps0.6.s" --restart 2 --set parameter=eps --set fold=freq --set DS=0.002 \
    --set DSMAX=0.05 --set NMX=100 --set STOP=0.55,0.7,LP1 --set MESH_TOL=1e-3 > "$TMP/fs.log" 2>&1
last=$(awk '/^#/ || !NF { next } { t = $3 " " $5 } END { print t }' "$TMP/fs/b.fs")
[ "$last" = "LP $2" ] && grep -q "^#! point ${1:-0} LP: STOP = LP1" "$TMP/fs/d.fs" &&
    ok "STOP = LP1 ends the curve at it" || notok "STOP = LP1" "last row '$last'; $(tail -1 "$TMP/fs.log")"
finish
