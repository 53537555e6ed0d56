#!/bin/sh
# The unit tests' temporary files follow TMPDIR (tests/test_util.h, test_tmp_template): with
# TMPDIR a directory that does not exist, the tests that write files cannot make them and
# fail; with a fresh one they pass and leave it empty. (Before, /tmp was written in.)
. "$(dirname "$0")/lib.sh"
B=${BUILD:-build}/tests
export OPENBLAS_NUM_THREADS=1
for t in test_io test_auto test_study test_columns test_cont; do
    [ -x "$B/$t" ] || { notok "$t" "no $B/$t (make tests)"; continue; }
    TMPDIR="$TMP/absent" "$B/$t" >/dev/null 2>&1 && notok "$t with TMPDIR absent" "passed: it writes elsewhere" ||
        ok "$t fails with TMPDIR a missing directory"
    mkdir -p "$TMP/$t"
    TMPDIR="$TMP/$t" "$B/$t" >/dev/null 2>&1 && ok "$t passes with TMPDIR=$TMP/$t" ||
        notok "$t with TMPDIR set" "failed"
    [ -z "$(ls -A "$TMP/$t")" ] && ok "$t leaves TMPDIR empty" ||
        notok "$t leaves files" "$(ls -A "$TMP/$t" | head -3)"
done
finish
