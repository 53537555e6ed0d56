# Helpers for the command-line tests: each check prints "ok NAME" or "not ok NAME" and the
# script exits non-zero when any failed.
RC=${RIDECONT_BIN:-bin/ridecont}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/ridecont-test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
FAILED=0
ok() { echo "ok $1"; }
notok() { echo "not ok $1: $2"; FAILED=1; }
# expect_exit NAME CODE PATTERN CMD...: CMD exits with CODE and its stderr+stdout matches PATTERN
expect_exit() {
    name=$1 code=$2 pat=$3
    shift 3
    out=$("$@" 2>&1)
    got=$?
    if [ "$got" -ne "$code" ]; then
        notok "$name" "exit $got, expected $code; output: $(echo "$out" | head -5)"
    elif [ -n "$pat" ] && ! echo "$out" | grep -q -- "$pat"; then
        notok "$name" "output does not match '$pat': $(echo "$out" | head -5)"
    else
        ok "$name"
    fi
}
finish() { exit $FAILED; }
