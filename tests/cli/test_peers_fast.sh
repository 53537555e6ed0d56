#!/bin/sh
# The fast subset of the AUTO-07p peer suite (tests/peers/auto07p; `make check-peers` runs all
# of it): the demos listed in tests/peers/auto07p/fast, about 12 s. Each special point is
# compared with AUTO-07p's reference output and the exact value; known failures print XFAIL.
# First the checker itself: a wrong expected value, a wrong type list and a missing point must
# fail, a listed known failure must be XFAIL, and a listed check that passes XPASS.
. "$(dirname "$0")/lib.sh"
P=tests/peers/auto07p
mkdir -p "$TMP/suite/cusp"
cp "$P/run.sh" "$P/peer.h" "$TMP/suite/"
cp "$P/cusp/cusp.c" "$P/cusp/cusp.ini" "$TMP/suite/cusp/"
grep -E '^(up|down) ' "$P/cusp/runs" > "$TMP/suite/cusp/runs" # the one-parameter runs
cat > "$TMP/suite/cusp/expected" <<'END'
up   LP1 mu   3.84900E-01 1e-6  0.3849001795 1e-8
up   LP1 mu   3.84990E-01 1e-6  - -
up   types LP LP
up   HB1 mu   0 1 - -
down LP1 mu  -3.84900E-01 1e-6 -0.3849 1e-8
down EP2 mu   2 1e-9 - -
END
printf 'down LP1 mu a listed failure\ndown EP2 mu listed but passing\n' > "$TMP/suite/cusp/xfail"
case $RC in /*) ;; *) RC=$(pwd)/$RC ;; esac
out=$(RIDECONT_BIN=$RC sh "$TMP/suite/run.sh" cusp 2>&1)
st=$?
last=$(echo "$out" | tail -2 | tr '\n' ' ')
[ "$st" -eq 1 ] && [ "$last" = "1 xfail (known failures), 1 xpass (listed as known failures but passing) 4 passed, 3 failed " ] &&
    echo "$out" | grep -q '^not ok cusp/up LP1 mu: .*AUTO 3.84990E-01' &&
    echo "$out" | grep -q "^not ok cusp/up types special: found 'LP', AUTO 'LP LP'" &&
    echo "$out" | grep -q '^not ok cusp/up HB1 mu: no HB1 point' &&
    echo "$out" | grep -q '^not ok cusp/down LP1 mu: .*# XFAIL a listed failure' &&
    echo "$out" | grep -q '^ok cusp/down EP2 mu: .*# XPASS' &&
    ok "the peer checker fails wrong values, types and missing points; XFAIL and XPASS marked" ||
    notok "the peer checker" "exit $st; $(echo "$out" | grep -v '^ok .*run status' | head -8)"

# the time-integration checks need build/peers/orbit_max (make tests builds it)
[ -x build/peers/orbit_max ] && export PEERS_ORBIT="$(pwd)/build/peers/orbit_max"
out=$(RIDECONT_BIN=$RC sh "$P/run.sh" $(grep -v '^#' "$P/fast") 2>&1)
st=$?
echo "$out"
[ "$st" -eq 0 ] && ok "peer demos: $(echo "$out" | tail -2 | tr '\n' ' ')" ||
    notok "peer demos" "$(echo "$out" | grep '^not ok' | grep -v XFAIL | head -5)"
finish
