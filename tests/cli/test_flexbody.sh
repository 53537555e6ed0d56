#!/bin/sh
# A [flexbody] in a vehicle file through the command: modes and run on the free-free beam that
# test_flex generates with CalculiX (tests/out/flex/beam.*; run.sh runs the cmocka tests first),
# held by springs at its end corners and excited through one of them; bad keys exit 2.
. "$(dirname "$0")/lib.sh"
SRC=tests/out/flex
if [ ! -f "$SRC/beam.sti" ]; then
    notok "beam matrices" "$SRC/beam.sti missing: build/tests/test_flex writes it"
    finish
fi
cp "$SRC/beam.sti" "$SRC/beam.mas" "$SRC/beam.dof" "$TMP/"
spring() { # NAME NODE DIRECTION [TO]
    printf '[element %s]\nlaw = spring\nfrom = beam:%s\nto = %s\ndirection = %s\nk = 2e5\n' \
        "$1" "$2" "${4:-ground}" "$3"
}
{
    printf '[flexbody beam]\nstiffness = beam.sti\nmass = beam.mas\ndofs = beam.dof\n'
    printf 'interface = 1 41 83 123 247 287 329 369\nmodes = 8\ndamping = 0.02\n'
    printf 'max_frequency = 1500\n'
    spring s1 1 z; spring s2 83 z; spring s3 41 z "road r"; spring s4 123 z
    spring hx 1 x; spring hy1 1 y; spring hy2 369 y
    printf '[element d]\nlaw = damper\nfrom = beam:369\nto = ground\ndirection = z\nc = 50\n'
    printf '[input r]\ntype = road\namplitude = 0.001\nfrequency = f\n'
    printf '[parameter f]\nvalue = 5\nunit = Hz\n'
    printf '[output tipz]\nquantity = acceleration\nbody = beam:369\ndirection = z\n'
    printf '[run]\nparameter = f\nSTOP = 30\nDSMAX = 0.5\nNMX = 30\n'
} > "$TMP/beam.ini"
out=$("$RC" modes "$TMP/beam.ini" 2>&1)
if [ $? -eq 0 ] && echo "$out" | grep -q "(14 coordinates, 28 states)" &&
    echo "$out" | grep -Eq "beam elastic [0-9]+ \(106.3 Hz\)" &&
    echo "$out" | grep -q "beam rigid-body 1 "; then
    ok "modes: 14 modal coordinates of the beam below 1500 Hz, named by the beam's own modes"
else
    notok "modes" "$(echo "$out" | head -5)"
fi
out=$("$RC" run "$TMP/beam.ini" --out "$TMP/out" --quiet --force 2>&1)
pts=$(grep -v '^#' "$TMP/out/b.beam" 2>/dev/null | grep -c .)
if [ "$pts" -eq 31 ] && grep -q 'max(tipz)' "$TMP/out/b.beam"; then
    ok "run: 31 points with the tip acceleration column"
else
    notok "run" "$pts points; $(echo "$out" | head -3)"
fi
# an output at a node outside the interface (output_nodes: its displacement recovered from the
# reduction basis) against the same node made an interface node (a finer reduction, no element
# there): the mid-beam acceleration at 30 Hz, far below the beam's elastic modes
mid='[output midz]\nquantity = acceleration\nbody = beam:162\ndirection = z\n'
sed 's/^max_frequency = 1500$/max_frequency = 1500\noutput_nodes = 162/' "$TMP/beam.ini" > "$TMP/onode.ini"
sed 's/^interface = 1 41 83 123 247 287 329 369$/interface = 1 41 83 123 162 247 287 329 369/' "$TMP/beam.ini" > "$TMP/inode.ini"
printf "$mid" >> "$TMP/onode.ini"
printf "$mid" >> "$TMP/inode.ini"
"$RC" run "$TMP/onode.ini" --out "$TMP/on" --quiet --force >/dev/null 2>&1
"$RC" run "$TMP/inode.ini" --out "$TMP/in" --quiet --force >/dev/null 2>&1
last() { # FILE COLUMN: the value of COLUMN in the last row
    awk -v want="$2" '/^# *BR/ { for (i = 2; i <= NF; i++) if ($i == want) c = i - 1 }
        !/^#/ && NF { v = $c } END { print v }' "$1"
}
a=$(last "$TMP/on/b.onode" 'max(midz)'); b=$(last "$TMP/in/b.inode" 'max(midz)')
if [ -n "$a" ] && [ -n "$b" ] && awk -v a="$a" -v b="$b" 'BEGIN { d = (a - b) / b; exit !(b > 1 && d < 1e-3 && d > -1e-3) }'; then
    ok "output_nodes: mid-beam acceleration at 30 Hz $a against $b m/s^2 as an interface node"
else
    notok "output_nodes" "output node '$a', interface node '$b'"
fi
sed 's/^max_frequency = 1500$/max_frequency = 1500\noutput_nodes = 162 41/' "$TMP/beam.ini" > "$TMP/bad.ini"
expect_exit "output_nodes: an interface node refused" 2 "bad.ini:[0-9]*: .*output_nodes: node 41 is an interface node already" \
    "$RC" modes "$TMP/bad.ini"
sed 's/^from = beam:369$/from = beam:162/' "$TMP/onode.ini" > "$TMP/bad.ini"
expect_exit "an element at an output-only node refused" 2 "from = beam:162: node 162 is not in the interface of flexbody 'beam'" \
    "$RC" modes "$TMP/bad.ini"
sed 's/^max_frequency = 1500/max_frequency = -1/' "$TMP/beam.ini" > "$TMP/bad.ini"
expect_exit "max_frequency < 0" 2 "bad.ini:8: \[flexbody beam\]: max_frequency = -1 Hz must be positive" \
    "$RC" modes "$TMP/bad.ini"
sed 's/^from = beam:41/from = beam:42/' "$TMP/beam.ini" > "$TMP/bad.ini"
expect_exit "node not in the interface" 2 "from = beam:42: node 42 is not in the interface" \
    "$RC" modes "$TMP/bad.ini"
sed 's/^3 3  /3 3 -/' "$TMP/beam.sti" > "$TMP/neg.sti"
sed 's/^stiffness = beam.sti/stiffness = neg.sti/' "$TMP/beam.ini" > "$TMP/bad.ini"
expect_exit "negative diagonal" 2 "neg.sti:[0-9]*: negative diagonal entry (3, 3)" \
    "$RC" modes "$TMP/bad.ini"
# the reduction cache: only a directory of the user's alone is used; without one the body is
# reduced every time (the result is the same)
C="$TMP/cache-open"
mkdir -p "$C" && chmod 777 "$C"
RIDECONT_CACHE="$C" expect_exit "cache writable by others refused" 1 "is writable by other users (mode 777)" \
    "$RC" modes "$TMP/beam.ini"
# fit with a flexbody: the support springs' stiffness recovered from the two lowest natural
# frequencies the model gives at k = 2e5 N/m (ridecont modes above: 37.012185 Hz, dominated by
# the beam's rigid-body mode 3, and 39.914298 Hz, by its mode 1); the targets name the modes,
# since their order changes with k
sed 's/^k = 2e5$/k = ks/' "$TMP/beam.ini" > "$TMP/beamfit.ini"
printf '[parameter ks]\nvalue = 1.2e5\nunit = N/m\n[fit]\nalgorithm = LN_BOBYQA\nxtol = 1e-10\n' >> "$TMP/beamfit.ini"
printf '[free ks]\nlower = 5e4\nupper = 1e6\nscale = log\n' >> "$TMP/beamfit.ini"
printf '[target f1]\ntype = frequency\nmode = beam rigid-body 3\nvalue = 37.012185\n' >> "$TMP/beamfit.ini"
printf '[target f2]\ntype = frequency\nmode = beam rigid-body 1\nvalue = 39.914298\n' >> "$TMP/beamfit.ini"
out=$("$RC" fit "$TMP/beamfit.ini" -o "$TMP/beamfit-out.ini" 2>&1)
ks=$(sed -n '/^\[parameter ks\]/,/^value/{s/^value *= *\([^ ;]*\).*/\1/p}' "$TMP/beamfit-out.ini" 2>/dev/null)
if [ -n "$ks" ] && awk -v k="$ks" 'BEGIN { exit !(k > 0 && (k - 2e5) / 2e5 < 1e-5 && (2e5 - k) / 2e5 < 1e-5) }'; then
    ok "fit: the support stiffness of a flexbody recovered from two frequencies ($ks N/m)"
else
    notok "fit with a flexbody" "ks = '$ks'; $(echo "$out" | tail -5)"
fi
C="$TMP/cache-own"
err=$( (umask 002; RIDECONT_CACHE="$C" "$RC" modes "$TMP/beam.ini" 2>&1 >/dev/null) )
# the reduction (a cache miss) reports its stages on stderr, one line each when not a terminal
if echo "$err" | grep -q "^ridecont: reducing flexbody beam: fixed-interface modes, *30 %" &&
    echo "$err" | grep -q "^ridecont: reducing flexbody beam: done, 100 %"; then
    ok "reduction progress on stderr"
else
    notok "reduction progress" "$err"
fi
# a second load under umask 002 reads the stored body back (it was stored 0600), silently
out=$(umask 002; RIDECONT_CACHE="$C" "$RC" modes "$TMP/beam.ini" 2>&1) &&
    ! echo "$out" | grep -q "reducing flexbody" &&
    ok "umask 002: the cached body is read back" || notok "umask 002 cache" "$(echo "$out" | head -3)"
f=$(ls "$C"/flex-*.bin 2>/dev/null | head -1)
if [ -n "$f" ] && [ "$(stat -c %a "$C")" = 700 ]; then ok "cache directory 0700 with the reduced body"; else notok "cache directory" "$(ls -la "$C" 2>&1 | head -3)"; fi
chmod 666 "$f" 2>/dev/null
RIDECONT_CACHE="$C" expect_exit "cached body writable by others refused" 1 "cached flexbody .* is writable by other users" \
    "$RC" modes "$TMP/beam.ini"
out=$(env -u RIDECONT_CACHE -u XDG_CACHE_HOME -u HOME "$RC" modes "$TMP/beam.ini" 2>&1)
if [ $? -eq 0 ] && echo "$out" | grep -q "(14 coordinates, 28 states)"; then ok "no cache directory: reduced, same coordinates"; else notok "no cache directory" "$(echo "$out" | head -3)"; fi
finish
