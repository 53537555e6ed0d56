#!/bin/sh
# UZR and STOP on b-file columns of a vehicle model (bus-quarter's output monitors), stops at the
# n-th point of a type, and the messages for names that are no column.
. "$(dirname "$0")/lib.sh"
Q=constants/bus-quarter.ini

# the sweep in freq ends where the seat's maximum acceleration reaches 3 m/s^2; UZR labels
# wrms(seat) = 1 on the way
expect_exit "STOP on max(seat)" 0 "" "$RC" run "$Q" --out "$TMP/q" --quiet \
    --set 'STOP=30, max(seat)=3' --set 'UZR=wrms(seat)=1'
B="$TMP/q/b.bus-quarter"
# column COLUMN of the rows of type TY
col() {
    awk -v ty="$1" -v c="$2" '/^# *BR / { for (i = 2; i <= NF; i++) if ($i == c) k = i - 1; next }
        !/^#/ && NF > 3 && $3 == ty { print $k }' "$B"
}
last=$(grep -v '^#' "$B" | grep . | tail -1 | awk '{print $3}')
[ "$last" = EP ] && ok "ends with an EP row" || notok "ends with an EP row" "$last"
mx=$(col EP 'max(seat)' | tail -1)
awk -v v="$mx" 'BEGIN { exit !(v - 3 < 1e-8 && 3 - v < 1e-8) }' && ok "last max(seat) = 3 ($mx)" ||
    notok "last max(seat) = 3" "$mx"
uz=$(col UZ 'wrms(seat)')
awk -v v="$uz" 'BEGIN { exit !(v != "" && v - 1 < 1e-8 && 1 - v < 1e-8) }' && ok "UZ at wrms(seat) = 1 ($uz)" ||
    notok "UZ at wrms(seat) = 1" "$uz"
ord=$(grep -v '^#' "$B" | awk '$3 != "--" { printf "%s ", $3 }')
[ "$ord" = "EP UZ EP " ] && ok "UZ before the STOP" || notok "UZ before the STOP" "$ord"

# names that are no column: file:line, the nearest column, exit 2, nothing written
sed 's/^STOP = 30$/STOP = 30, maxx(seat)=3/' "$Q" > "$TMP/bad.ini"
line=$(grep -n '^STOP = 30, maxx' "$TMP/bad.ini" | cut -d: -f1)
expect_exit "unknown column in [run]" 2 \
    "bad.ini:$line: \[run\]: STOP: unknown column 'maxx(seat)'; did you mean 'max(seat)'?" \
    "$RC" run "$TMP/bad.ini" --out "$TMP/b"
expect_exit "unknown column in --set" 2 \
    "--set UZR=0.3,wrm(seat)=1: UZR: unknown column 'wrm(seat)'; did you mean 'wrms(seat)'?" \
    "$RC" run "$Q" --out "$TMP/b" --set 'UZR=0.3,wrm(seat)=1'
expect_exit "a counter is no value" 2 "STOP: column 'PT' is no value along the branch" \
    "$RC" run "$Q" --out "$TMP/b" --set 'STOP=PT=30'
expect_exit "LP0" 2 "STOP: 'LP0' is neither a number, NAME=VALUE, nor a point type" \
    "$RC" run "$Q" --out "$TMP/b" --set 'STOP=LP0'
expect_exit "no period of equilibria" 2 "STOP: an equilibrium branch has no PERIOD" \
    "$RC" run "$Q" --out "$TMP/b" --set problem=equilibrium --set 'STOP=PERIOD=1'
[ -e "$TMP/b" ] && notok "nothing written" "$(ls "$TMP/b")" || ok "nothing written"

# STOP = LP1 on the Duffing demo: the branch ends at its first fold, an LP row (after the
# demo's UZ at omega = 1.5)
expect_exit "STOP = LP1" 0 "" "$RC" run demos/duffing/duffing.ini --out "$TMP/d" --quiet --set STOP=0.2,3,LP1
D="$TMP/d/b.duffing"
ord=$(grep -v '^#' "$D" | awk '$3 != "--" { printf "%s ", $3 }')
[ "$ord" = "EP UZ LP " ] && ok "ends at the first LP" || notok "ends at the first LP" "$ord"
grep -q "STOP = LP1: the branch ends at its LP number 1" "$TMP/d/d.duffing" && ok "d-file says why" ||
    notok "d-file says why" "$(grep '#!' "$TMP/d/d.duffing" | tail -2)"
finish
