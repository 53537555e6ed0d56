#!/bin/sh
# demos/damper-state: eps2 of the secondary dampers from the bounce frequency and damping ratio
# with 1 % noise, for eps2 = 0.2, 0.4, 0.6, 0.8: the estimates and uncertainties against
# demos/damper-state/expected.txt, each estimate within 3 sigma of the truth, the stored case
# equal to the one the script writes, and the frequency alone not determining eps2.
. "$(dirname "$0")/lib.sh"
D=demos/damper-state
demo=$(RIDECONT_BIN="$RC" sh $D/run.sh "$TMP/ds" 2>&1) && ok "demo runs" || { notok "demo runs" "$demo"; finish; }
grep -v '^#' $D/expected.txt | while read -r t e s; do
    row=$(awk -v t="$t" '$1 + 0 == t + 0 && NR > 1' "$TMP/ds/table.txt")
    ge=$(echo "$row" | awk '{print $6}')
    gs=$(echo "$row" | awk '{print $7}')
    if awk -v ge="$ge" -v gs="$gs" -v e="$e" -v s="$s" -v t="$t" 'BEGIN {
        d = ge - e; if (d < 0) d = -d; r = gs / s - 1; if (r < 0) r = -r; q = (ge - t) / gs; if (q < 0) q = -q
        exit !(d <= 2e-4 && r <= 0.02 && q <= 3) }'; then
        echo "ok eps2 = $t: estimate $ge +- $gs (stored $e +- $s), within 3 sigma of the truth"
    else
        echo "not ok eps2 = $t: estimate $ge +- $gs, stored $e +- $s"
        echo FAIL > "$TMP/failed"
    fi
done
[ -e "$TMP/failed" ] && FAILED=1
# the stored fit file is the script's eps2 = 0.4 case (model path aside)
grep -v '^model = ' $D/damper-state.ini | grep -v '^;' > "$TMP/a"
grep -v '^model = ' "$TMP/ds/state-0.4.ini" | grep -v '^;' > "$TMP/b"
cmp -s "$TMP/a" "$TMP/b" && ok "damper-state.ini is the eps2 = 0.4 case" || notok "damper-state.ini is the eps2 = 0.4 case" "$(diff "$TMP/a" "$TMP/b")"
expect_exit "stored case fits" 0 "eps2 .* 0.4005" "$RC" fit $D/damper-state.ini
# from the frequency alone the uncertainty is larger than the whole range of eps2
echo "$demo" | grep -q "from the bounce frequency alone" && ok "frequency-only case run" || notok "frequency-only" "$demo"
fs=$(echo "$demo" | sed -n 's/^  eps2 = [^ ]* +- \([^ ]*\).*/\1/p')
awk -v s="$fs" 'BEGIN { exit !(s > 1.5) }' && ok "frequency alone: sigma $fs > the range of eps2" || notok "frequency alone" "sigma $fs"
finish
