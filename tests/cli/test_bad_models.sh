#!/bin/sh
# The corpus of malformed constants files in tests/data/bad: each names its mistake in its
# first line, "; expect line N: TEXT". `ridecont run` (and `ridecont modes`) must exit with
# status 2 and a one-line message "FILE:N: ... TEXT ...", write nothing, and not crash; and the
# messages must all differ (each mistake has its own message).
. "$(dirname "$0")/lib.sh"
DIR=tests/data/bad
n=0
: > "$TMP/messages"
for f in "$DIR"/*.ini; do
    n=$((n + 1))
    name=$(basename "$f" .ini)
    head=$(sed -n '1s/^; expect line \([0-9]*\): //p' "$f")
    line=$(sed -n '1s/^; expect line \([0-9]*\): .*/\1/p' "$f")
    if [ -z "$head" ] || [ -z "$line" ]; then
        notok "$name" "no '; expect line N: TEXT' header"
        continue
    fi
    out=$("$RC" run "$f" --out "$TMP/out-$name" 2>&1)
    got=$?
    if [ "$got" -ne 2 ]; then
        notok "$name" "exit $got, expected 2: $out"
    elif [ "$(echo "$out" | wc -l)" -ne 1 ]; then
        notok "$name" "more than one line: $out"
    elif ! echo "$out" | grep -qF -- "$f:$line: "; then
        notok "$name" "no '$f:$line:' in: $out"
    elif ! echo "$out" | grep -qF -- "$head"; then
        notok "$name" "message does not contain '$head': $out"
    elif [ -e "$TMP/out-$name" ]; then
        notok "$name" "files were written"
    else
        ok "$name"
    fi
    echo "$out" | sed "s|$f||" >> "$TMP/messages"
    # modes reads the same file the same way (the [run] key error aside)
    if [ "$name" != bad-run-key ] && [ "$name" != no-body ]; then
        out=$("$RC" modes "$f" 2>&1)
        got=$?
        [ "$got" -eq 2 ] && echo "$out" | grep -qF -- "$f:$line: " && ok "modes $name" ||
            notok "modes $name" "exit $got: $out"
    fi
done
[ "$n" -ge 30 ] && ok "corpus of $n files" || notok "corpus" "only $n files"
dups=$(sort "$TMP/messages" | uniq -d)
[ -z "$dups" ] && ok "distinct messages" || notok "distinct messages" "$dups"
finish
