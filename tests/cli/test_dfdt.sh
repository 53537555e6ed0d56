#!/bin/sh
# A C system's df/dt (rc_system_set_dfdt) is compared with central differences in t when
# `ridecont run` loads it: the Duffing demo with a 10 % wrong df/dt (which, unchecked, ran 2001
# points to NMX and found neither fold) stops with exit 2 and says which derivative disagrees;
# a 1e-6 error passes.
. "$(dirname "$0")/lib.sh"
mkdir -p "$TMP/wrong" "$TMP/close"
for d in wrong close; do cp demos/duffing/duffing.ini "$TMP/$d/"; done
sed 's/ft\[1\] = -p\[FORCE\]/ft[1] = -1.1 * p[FORCE]/' demos/duffing/duffing.c > "$TMP/wrong/duffing.c"
sed 's/ft\[1\] = -p\[FORCE\]/ft[1] = -(1 + 1e-6) * p[FORCE]/' demos/duffing/duffing.c > "$TMP/close/duffing.c"
if grep -q -- '-1.1 \* p\[FORCE\]' "$TMP/wrong/duffing.c" && grep -q '1e-6' "$TMP/close/duffing.c"; then
    ok "edited copies"
else
    notok "edited copies" "the demo's df/dt line changed: update this test"
fi
expect_exit "wrong df/dt refused" 2 \
    "duffing.ini:4: .*duffing.c: the time derivative df/dt disagrees with central differences in t: at t = 11.6239, dv/dt is " \
    "$RC" run "$TMP/wrong/duffing.ini" --out "$TMP/w" --quiet
expect_exit "df/dt within the tolerance runs" 0 "" \
    "$RC" run "$TMP/close/duffing.ini" --out "$TMP/c" --quiet --set STOP=0.2,0.3
finish
