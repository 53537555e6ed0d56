#!/bin/sh
# demos/damper-fit: the asymmetric digressive damper law from a noisy force-velocity table:
# the estimates and uncertainties against demos/damper-fit/expected.txt, every parameter within
# 3 sigma of the truth, the residuals consistent with the noise, one optimum from four starts,
# the fitted model file and the PNG.
. "$(dirname "$0")/lib.sh"
D=demos/damper-fit
demo=$(RIDECONT_BIN="$RC" sh $D/run.sh "$TMP/df" 2>&1) && ok "demo runs" || { notok "demo runs" "$demo"; finish; }
grep -v '^#' $D/expected.txt | grep -v '^S ' | while read -r p t e s; do
    row=$(echo "$demo" | awk -v p="$p" '$1 == p')
    ge=$(echo "$row" | awk '{print $4}')
    gs=$(echo "$row" | awk '{print $5}')
    if awk -v ge="$ge" -v gs="$gs" -v e="$e" -v s="$s" -v t="$t" 'BEGIN {
        d = ge / e - 1; if (d < 0) d = -d; r = gs / s - 1; if (r < 0) r = -r; q = (ge - t) / gs; if (q < 0) q = -q
        exit !(d <= 1e-4 && r <= 0.01 && q <= 3) }'; then
        echo "ok $p: $ge +- $gs (stored $e +- $s), true $t within 3 sigma"
    else
        echo "not ok $p: $ge +- $gs, stored $e +- $s, true $t"
        echo FAIL > "$TMP/failed"
    fi
done
[ -e "$TMP/failed" ] && FAILED=1
S=$(echo "$demo" | sed -n 's/^objective S = sum of r^2: .* at the start, \([^ ]*\) fitted.*/\1/p')
awk -v s="$S" 'BEGIN { r = s / 12; exit !(r > 0.5 && r < 2 && s / 12.6361 - 1 < 1e-4 && 1 - s / 12.6361 < 1e-4) }' \
    && ok "S = $S: S / (17 - 5) consistent with the noise, as stored" || notok "S" "$S"
echo "$demo" | grep -q "all 4 starts converged to the same optimum" && ok "four starts, one optimum" || notok "starts" "$demo"
grep -q "^value = 13556.7" "$TMP/df/damper-fitted.ini" && ok "fitted file" || notok "fitted file" "$(grep -A1 'parameter cr' "$TMP/df/damper-fitted.ini")"
if command -v gnuplot >/dev/null 2>&1; then
    sig=$(head -c 8 "$TMP/df/damper-fit.png" | od -An -tx1 | tr -d ' \n')
    [ "$sig" = 89504e470d0a1a0a ] && ok "damper-fit.png" || notok "damper-fit.png" "not a PNG"
fi
finish
