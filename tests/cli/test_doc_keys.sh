#!/bin/sh
# Every key the readers accept (`ridecont keys`) is listed in doc/manual.md's key reference,
# in the row of its section: the manual and the readers cannot drift apart.
. "$(dirname "$0")/lib.sh"
M=doc/manual.md
keys=$("$RC" keys) || { notok "ridecont keys" "failed"; finish; }
n=0
missing=""
for k in $keys; do
    sec=${k%%.*}
    key=${k#*.}
    row=$(grep -F "| \`[$sec]\`" "$M" | head -1)
    case "$row" in
        *"\`$key\`"*) n=$((n + 1)) ;;
        *) missing="$missing $k" ;;
    esac
done
[ -z "$missing" ] && ok "all $n keys in doc/manual.md" || notok "keys missing from doc/manual.md" "$missing"
# and every run key in the run-key table of section 6 (with its default)
for k in $("$RC" keys | grep '^run\.' | cut -d. -f2); do
    grep -q "^| \`$k\`" "$M" || missing="$missing run.$k(section 6)"
done
[ -z "$missing" ] && ok "every run key described in section 6" || notok "run keys not described" "$missing"
finish
