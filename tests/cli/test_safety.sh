#!/bin/sh
# Runs that lose nothing: SIGTERM/SIGINT end a run at a labelled, restartable point; a second
# writer of the same run is refused; names with control characters are refused; a full disk
# keeps every completed row and names the file; odd inputs get a reason; the compiled-system
# cache is per user and checked.
. "$(dirname "$0")/lib.sh"
DEMO=demos/duffing/duffing.ini
rows() { grep -v '^#' "$1" | grep -c .; }

# --- signals: RIDECONT_TEST_SIGNAL raises the signal just before point 25 is written --------
expect_exit "run duffing (reference)" 0 "" "$RC" run "$DEMO" --out "$TMP/ref" --quiet
RIDECONT_TEST_SIGNAL=25 expect_exit "SIGTERM: exit 143" 143 \
    "interrupted by SIGTERM after point 25; restart with --restart 2" \
    "$RC" run "$DEMO" --out "$TMP/k" --quiet
B="$TMP/k/b.duffing"
[ "$(rows "$B")" -eq 25 ] && ok "SIGTERM: 25 rows" || notok "SIGTERM: 25 rows" "$(rows "$B")"
last=$(grep -v '^#' "$B" | grep . | tail -1 | awk '{print $2, $3, $4}')
[ "$last" = "25 EP 2" ] && ok "SIGTERM: last point labelled EP 2" ||
    notok "SIGTERM: last point labelled EP 2" "$last"
grep -q '^#@ label=2 type=EP branch=1 point=25 ' "$TMP/k/s.duffing" &&
    ok "SIGTERM: its solution stored" || notok "SIGTERM: its solution stored" "no block"
grep -q '^#! interrupted by SIGTERM after point 25' "$TMP/k/d.duffing" &&
    ok "SIGTERM: noted in the d-file" || notok "SIGTERM: noted in the d-file" "$(tail -1 "$TMP/k/d.duffing")"
# the restart from label 2 finds the reference's folds and end point
expect_exit "restart after SIGTERM" 0 "" "$RC" run "$DEMO" --out "$TMP/k" --quiet --restart 2
special() { grep -v '^#' "$1" | awk -v br="$2" '$1 == br && ($3 == "LP" || $3 == "EP") {printf "%s %.9f\n", $3, $5}' | tail -n +2; }
want=$(special "$TMP/ref/b.duffing" 1)
got=$(special "$B" 2)
[ -n "$want" ] && [ "$want" = "$got" ] && ok "restart reproduces the folds and the end" ||
    notok "restart reproduces the folds and the end" "want '$want' got '$got'"
# a kill between the b row and the s block of the last label (the s-file lacks label 7): the
# next branch must not reuse label 7
mkdir -p "$TMP/cut"
cp "$TMP/ref/b.duffing" "$TMP/ref/d.duffing" "$TMP/cut/"
sed '/^#@ label=7 /,$d' "$TMP/ref/s.duffing" > "$TMP/cut/s.duffing"
expect_exit "restart after a lost block" 0 "" "$RC" run "$DEMO" --out "$TMP/cut" --quiet --restart 5
first=$(grep -v '^#' "$TMP/cut/b.duffing" | awk '$1 == 2 && $4 > 0 {print $4; exit}')
[ "$first" = 8 ] && ok "labels go on after the b-file's last label" ||
    notok "labels go on after the b-file's last label" "first label of branch 2: $first"
RIDECONT_TEST_SIGNAL=1:INT expect_exit "SIGINT at the first point: exit 130" 130 \
    "interrupted by SIGINT after point 1; restart with --restart 1" \
    "$RC" run "$DEMO" --out "$TMP/i" --quiet
[ "$(rows "$TMP/i/b.duffing")" -eq 1 ] && ok "SIGINT: one row" || notok "SIGINT: one row" "$(rows "$TMP/i/b.duffing")"
RIDECONT_TEST_SIGNAL=x expect_exit "bad RIDECONT_TEST_SIGNAL" 2 "expected N" \
    "$RC" run "$DEMO" --out "$TMP/i2" --quiet

# --- the lock: a second writer of the same run is refused while the first holds it ---------
exec 9>>"$B"
flock -n 9 || notok "taking the lock" "flock failed"
n0=$(rows "$B")
expect_exit "second writer refused" 1 "is being written by another ridecont run" \
    "$RC" run "$DEMO" --out "$TMP/k" --quiet --restart 2
[ "$(rows "$B")" -eq "$n0" ] && ok "second writer wrote nothing" ||
    notok "second writer wrote nothing" "$n0 -> $(rows "$B") rows"
expect_exit "--force refused too" 1 "is being written by another" "$RC" run "$DEMO" --out "$TMP/k" --quiet --force
[ "$(rows "$B")" -eq "$n0" ] && ok "--force truncated nothing" || notok "--force truncated nothing" "$(rows "$B") rows"
exec 9>&-

# --- names: control characters refused on the command line, escaped in the header ----------
nl=$(printf 'a\nb')
expect_exit "newline in --name" 2 "control character 0x0a" "$RC" run "$DEMO" --out "$TMP/n" --name "$nl"
expect_exit "newline in --out" 2 "control character 0x0a" "$RC" run "$DEMO" --out "$TMP/$nl"
expect_exit "empty --out" 2 "--out '': the name is empty" "$RC" run "$DEMO" --out ""
D="$TMP/$(printf 'x\ny')"
mkdir -p "$D"
cp demos/duffing/duffing.ini demos/duffing/duffing.c "$D/"
expect_exit "newline in the file name" 0 "" "$RC" run "$D/duffing.ini" --out "$TMP/o" --name d --quiet --set STOP=0.2,0.4
ncol=$(grep '^#   BR' "$TMP/o/b.d" | awk '{print NF - 1}')
bad=$(grep -v '^#' "$TMP/o/b.d" | grep . | awk -v n="$ncol" 'NF != n' | wc -l)
[ "$bad" -eq 0 ] && grep -q '^# command: .*/x\\ny/duffing.ini' "$TMP/o/b.d" && ok "header escaped" ||
    notok "header escaped" "$bad bad rows; $(grep command "$TMP/o/b.d")"

# --- odd inputs: a reason, never an endless read ---------------------------------------------
expect_exit "modes /dev/zero" 2 "/dev/zero: is not a regular file" timeout 20 "$RC" modes /dev/zero
expect_exit "run a directory" 2 "is a directory, not a constants file" "$RC" run demos/duffing --out "$TMP/dir"
truncate -s 17M "$TMP/big.ini"
expect_exit "a 17 MiB file" 2 "big.ini: is larger than 16 MiB" "$RC" run "$TMP/big.ini" --out "$TMP/big"
: > "$TMP/plain"
expect_exit "mkdir failure gives the reason" 1 "cannot create the output directory $TMP/plain/sub: Not a directory" \
    "$RC" run "$DEMO" --out "$TMP/plain/sub" --quiet

# --- values given by parameters: the file's checks at the --set values and along the branch ---
expect_exit "smooth = w_stop with --set w_stop=-1" 2 \
    "bus-quarter.ini:88: \[element bump_stop\]: smooth = -1 must be non-negative (parameter w_stop = -1)" \
    "$RC" run constants/bus-quarter.ini --out "$TMP/w" --quiet --set w_stop=-1
{ sed 's/^mass = 2280 .*/mass = msprung/' constants/bus-quarter.ini; printf '[parameter msprung]\nvalue = 2280\n'; } > "$TMP/mq.ini"
expect_exit "mass through a parameter" 2 "mq.ini:54: \[body sprung\]: mass = -1 must be positive (parameter msprung = -1)" \
    "$RC" run "$TMP/mq.ini" --out "$TMP/m1" --quiet --set msprung=-1
expect_exit "continuation of the mass past zero" 3 \
    "mq.ini:54: \[body sprung\]: mass = -[0-9.e-]* must be positive (parameter msprung = " \
    "$RC" run "$TMP/mq.ini" --out "$TMP/m2" --quiet --set parameter=msprung --set STOP=-10 --set DS=-100 --set DSMAX=500

# --- memory: a run that would not fit is refused before it allocates ------------------------
expect_exit "NTST 100000 on bus-full over 4G" 2 "the run would need about 6.3[0-9]* GiB of memory .* limit of 4 GiB" \
    "$RC" run constants/bus-full.ini --out "$TMP/mem" --quiet --set NTST=100000 --set memory_limit=4G
expect_exit "over the default share of physical memory" 2 "more than the limit of .* (the default = 25%)" \
    "$RC" run constants/rail-full.ini --out "$TMP/mem" --quiet --set NTST=100000 --set NCOL=7
# the case of the report: bus-full at NTST 100000 on a machine with less than 25 GiB
kb=$(awk '/^MemTotal:/ {print $2}' /proc/meminfo 2>/dev/null)
if [ -n "$kb" ] && [ "$kb" -lt 26000000 ]; then
    expect_exit "NTST 100000 on bus-full by default" 2 "the run would need about 6.3[0-9]* GiB" \
        "$RC" run constants/bus-full.ini --out "$TMP/mem" --quiet --set NTST=100000
else
    echo "ok NTST 100000 on bus-full by default # skip: $kb kB of memory"
fi
expect_exit "memory_limit not a size" 2 "memory_limit = '12Q': expected a size" \
    "$RC" run "$DEMO" --out "$TMP/mem" --quiet --set memory_limit=12Q
expect_exit "a run within memory_limit" 0 "" "$RC" run "$DEMO" --out "$TMP/mem" --quiet --set memory_limit=64M

# --- a full disk: b and d rows are written before the s block, the error names the file -----
mkdir -p "$TMP/full"
ln -s /dev/full "$TMP/full/s.duffing"
expect_exit "s-file on /dev/full" 1 "writing $TMP/full/s.duffing failed: No space left on device" \
    "$RC" run "$DEMO" --out "$TMP/full" --quiet --force
[ "$(rows "$TMP/full/b.duffing")" -eq 1 ] && [ "$(rows "$TMP/full/d.duffing")" -eq 1 ] &&
    ok "full s-file: the b and d rows kept" ||
    notok "full s-file: the b and d rows kept" "$(rows "$TMP/full/b.duffing") / $(rows "$TMP/full/d.duffing")"
# a small tmpfs that fills during a bus-full run (root only; skipped elsewhere)
mkdir -p "$TMP/tmpfs"
if mount -t tmpfs -o size=700k tmpfs "$TMP/tmpfs" 2>/dev/null; then
    expect_exit "tmpfs fills up" 1 "failed: No space left on device" "$RC" run constants/bus-full.ini \
        --out "$TMP/tmpfs" --quiet --set NPR=10
    BF="$TMP/tmpfs/b.bus-full"
    ncol=$(grep '^#   BR' "$BF" | awk '{print NF - 1}')
    nrow=$(rows "$BF")
    bad=$(grep -v '^#' "$BF" | grep . | awk -v n="$ncol" 'NF != n' | wc -l)
    [ "$nrow" -gt 1 ] && [ "$bad" -eq 0 ] && ok "full tmpfs: $nrow whole rows" ||
        notok "full tmpfs: whole rows" "$nrow rows, $bad incomplete"
    lab=$(grep '^#@ label=' "$TMP/tmpfs/s.bus-full" | tail -1 | sed 's/^#@ label=\([0-9]*\) .*/\1/')
    expect_exit "full tmpfs: the last s block restarts" 0 "" "$RC" run constants/bus-full.ini \
        --out "$TMP/after" --quiet --from "$TMP/tmpfs/s.bus-full" --restart "$lab" --set NMX=3
    umount "$TMP/tmpfs"
else
    echo "ok full tmpfs # skip: cannot mount a tmpfs here"
fi

# --- the compiled-system cache ---------------------------------------------------------------
# a header the source includes is part of the key: editing it recompiles
mkdir -p "$TMP/hdr"
sed -e 's/p\[FORCE\]/(FORCE_SCALE * p[FORCE])/g' -e 's/ = c;/ = FORCE_SCALE * c;/' \
    -e 's/#include <ridecont.h>/#include <ridecont.h>\n#include "scale.h"/' demos/duffing/duffing.c > "$TMP/hdr/duffing.c"
cp "$DEMO" "$TMP/hdr/"
echo '#define FORCE_SCALE 1.0' > "$TMP/hdr/scale.h"
l2() { grep -v '^#' "$1" | grep . | head -1 | awk '{print $10}'; }
C="$TMP/cache"
RIDECONT_CACHE="$C" expect_exit "header: first build" 0 "" "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h1" --quiet --set STOP=0.2,0.3
echo '#define FORCE_SCALE 2.0' > "$TMP/hdr/scale.h"
RIDECONT_CACHE="$C" expect_exit "header: edited" 0 "" "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h2" --quiet --set STOP=0.2,0.3
a=$(l2 "$TMP/h1/b.duffing") b=$(l2 "$TMP/h2/b.duffing")
[ -n "$a" ] && [ "$a" != "$b" ] && ok "edited header recompiled (L2 $a -> $b)" ||
    notok "edited header recompiled" "L2 $a and $b"
# the dependency list of the last run is reused (no cc -M while nothing changed); when a
# header changes its includes are listed again: a header it now includes is part of the key
echo '#include "scale2.h"' > "$TMP/hdr/scale.h"
echo '#define FORCE_SCALE 3.0' > "$TMP/hdr/scale2.h"
RIDECONT_CACHE="$C" expect_exit "header: includes a new header" 0 "" "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h4" --quiet --set STOP=0.2,0.3
echo '#define FORCE_SCALE 4.0' > "$TMP/hdr/scale2.h"
RIDECONT_CACHE="$C" expect_exit "header: the new header edited" 0 "" "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h5" --quiet --set STOP=0.2,0.3
c=$(l2 "$TMP/h4/b.duffing") d=$(l2 "$TMP/h5/b.duffing")
[ -n "$c" ] && [ "$c" != "$b" ] && [ "$c" != "$d" ] && ok "a newly included header is in the key (L2 $b -> $c -> $d)" ||
    notok "a newly included header is in the key" "L2 $b, $c and $d"
n1=$(ls "$C"/duffing-*.so | wc -l)
RIDECONT_CACHE="$C" expect_exit "header: unchanged rerun" 0 "" "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h6" --quiet --set STOP=0.2,0.3
[ "$(ls "$C"/duffing-*.so | wc -l)" = "$n1" ] && [ "$(l2 "$TMP/h6/b.duffing")" = "$d" ] &&
    ok "unchanged sources: the cached object is used" || notok "unchanged sources reuse" "$(ls "$C")"
# the dependency list is read as a string: under valgrind the key's computation reads no byte
# past the list (it did, uninitialised memory after the file's bytes, when the list was not
# NUL-terminated)
if grep -qa __asan_init "$RC"; then
    echo "ok the cache key reads only the list # skip: an AddressSanitizer build (no valgrind)"
elif command -v valgrind >/dev/null 2>&1; then
    RIDECONT_CACHE="$C" OMP_NUM_THREADS=1 valgrind --error-exitcode=9 "$RC" run "$TMP/hdr/duffing.ini" \
        --out "$TMP/hv" --quiet --set STOP=0.2,0.21 >"$TMP/vg.log" 2>&1
    vg=$?
    [ $vg -eq 0 ] && ! grep -q "for_each_dep\|hash_contents\|key_stat\|slurp" "$TMP/vg.log" && ok "the cache key reads only the list (valgrind)" ||
        notok "the cache key reads only the list (valgrind)" "exit $vg; $(grep -m3 -A2 'uninitialised\|Invalid' "$TMP/vg.log")"
else
    echo "ok the cache key reads only the list # skip: no valgrind"
fi
mf=$(ls "$C"/duffing-*.deps | head -1)
chmod g+w "$mf"
RIDECONT_CACHE="$C" expect_exit "dependency list writable by others refused" 1 "dependency list .* is writable by other users" \
    "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h3" --quiet --set STOP=0.2,0.3 --force
chmod g-w "$mf"
mode=$(stat -c %a "$C")
[ "$mode" = 700 ] && ok "cache directory created with mode 700" || notok "cache directory mode 700" "$mode"
expect_exit "no cache directory without HOME" 2 "set RIDECONT_CACHE, XDG_CACHE_HOME or HOME" \
    env -u HOME -u XDG_CACHE_HOME -u RIDECONT_CACHE "$RC" run "$DEMO" --out "$TMP/nohome" --quiet
# under the common umask 002 the compiler makes a group-writable object: the cache stores it 0700
U="$TMP/cache-umask"
( umask 002; RIDECONT_CACHE="$U" "$RC" run "$DEMO" --out "$TMP/um" --quiet ) >"$TMP/um.log" 2>&1 &&
    [ "$(stat -c %a "$(ls "$U"/*.so | head -1)")" = 700 ] && ok "umask 002: object stored 0700 and loaded" ||
    notok "umask 002" "$(cat "$TMP/um.log" | head -3)"
chmod 777 "$C"
RIDECONT_CACHE="$C" expect_exit "cache writable by others refused" 1 "is writable by other users (mode 777)" \
    "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h3" --quiet --set STOP=0.2,0.3
chmod 700 "$C"
so=$(ls -t "$C"/duffing-*.so | head -1)
chmod g+w "$so"
RIDECONT_CACHE="$C" expect_exit "object writable by others refused" 1 "compiled system .* is writable by other users" \
    "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h3" --quiet --set STOP=0.2,0.3 --force
chmod g-w "$so"
if [ "$(id -u)" = 0 ] && chown nobody "$so" 2>/dev/null; then
    RIDECONT_CACHE="$C" expect_exit "object of another user refused" 1 "belongs to user $(id -u nobody), not to you" \
        "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h3" --quiet --set STOP=0.2,0.3 --force
    chown root "$so"
    chown nobody "$C"
    RIDECONT_CACHE="$C" expect_exit "cache directory of another user refused" 1 "cache directory $C belongs to user" \
        "$RC" run "$TMP/hdr/duffing.ini" --out "$TMP/h3" --quiet --set STOP=0.2,0.3 --force
    chown root "$C"
else
    echo "ok owner checks # skip: not root"
fi
# the record of the files' identities (STEM-HASH.key): written once the files are 2 s old; while
# they are the same files it names the object without reading them, and an edit of the same
# size made right after it is still seen
K="$TMP/cache-key"
mkdir -p "$TMP/key"
cp "$TMP/hdr/duffing.c" "$DEMO" "$TMP/key/"
echo '#define FORCE_SCALE 1.0' > "$TMP/key/scale.h"
sleep 2.1
RIDECONT_CACHE="$K" expect_exit "record: first build" 0 "" "$RC" run "$TMP/key/duffing.ini" --out "$TMP/k1" --quiet --set STOP=0.2,0.3
rec=$(ls "$K"/duffing-*.key 2>/dev/null | head -1)
[ -n "$rec" ] && [ "$(stat -c %a "$rec")" = 600 ] && ok "record written (mode 600)" || notok "record written" "$(ls -l "$K")"
if command -v strace >/dev/null 2>&1; then
    RIDECONT_CACHE="$K" strace -f -e trace=open,openat -o "$TMP/k2.trace" "$RC" run "$TMP/key/duffing.ini" \
        --out "$TMP/k2" --quiet --set STOP=0.2,0.3 >/dev/null 2>&1
    ! grep -q 'scale.h\|math.h' "$TMP/k2.trace" && grep -q 'duffing-.*\.so' "$TMP/k2.trace" &&
        ok "with the record no included file is read" || notok "with the record no included file is read" "$(grep -c include "$TMP/k2.trace") opens"
else
    echo "ok with the record no included file is read # skip: no strace"
fi
echo '#define FORCE_SCALE 2.0' > "$TMP/key/scale.h"
RIDECONT_CACHE="$K" expect_exit "record: header edited" 0 "" "$RC" run "$TMP/key/duffing.ini" --out "$TMP/k3" --quiet --set STOP=0.2,0.3
a=$(l2 "$TMP/k1/b.duffing") b=$(l2 "$TMP/k3/b.duffing")
[ -n "$a" ] && [ "$a" != "$b" ] && [ "$(ls "$K"/duffing-*.so | wc -l)" = 2 ] &&
    ok "an edit of the same size right after the record recompiles (L2 $a -> $b)" ||
    notok "an edit after the record recompiles" "L2 $a and $b; $(ls "$K")"
chmod g+w "$rec"
RIDECONT_CACHE="$K" expect_exit "record writable by others refused" 1 "cache record .* is writable by other users" \
    "$RC" run "$TMP/key/duffing.ini" --out "$TMP/k4" --quiet --set STOP=0.2,0.3
chmod g-w "$rec"

finish
