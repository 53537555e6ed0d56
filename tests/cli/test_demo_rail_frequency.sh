#!/bin/sh
# demos/rail-frequency-response: the complete metro car at 80 km/h on a 1 mm periodic track
# irregularity, 0.2-30 Hz, eps2 = 1.0 and 0.2: branch files to 30 Hz, single periodic solves at
# six frequencies and the branches' peaks against demos/rail-frequency-response/expected.txt,
# the physics (degraded dampers: higher resonance peaks, lower response above 10 Hz; the
# mid-car floor still at 20 Hz; the response linear in the amplitude), and the PNGs.
. "$(dirname "$0")/lib.sh"
D=demos/rail-frequency-response
EXP=$D/expected.txt
demo=$(RIDECONT_BIN="$RC" sh $D/run.sh "$TMP/fr" 2>&1) && ok "demo runs" || { notok "demo runs" "$demo"; finish; }
for e in 1.0 0.2; do
    for k in b s d; do [ -s "$TMP/fr/$k.eps2-$e" ] || notok "file $k.eps2-$e" "missing"; done
    last=$(grep -v '^#' "$TMP/fr/b.eps2-$e" | grep . | tail -1 | awk '{print $3, $5}')
    case "$last" in "EP 3.0"*) ok "eps2 = $e reaches 30 Hz";; *) notok "eps2 = $e reaches 30 Hz" "$last";; esac
    first=$(grep -v '^#' "$TMP/fr/b.eps2-$e" | grep . | head -1 | awk '{print $3, $5}')
    case "$first" in "EP 2.0"*"e-01") ok "eps2 = $e starts at 0.2 Hz";; *) notok "eps2 = $e start" "$first";; esac
done
grep -qi 'nan\|inf' "$TMP"/fr/b.* && notok "no NaN" "found" || ok "no NaN"
# linear and damped: detection on finds no special point but the end points, and every point
# is stable (the periodic QR once made about 20 of them unstable, with spurious torus points)
for e in 1.0 0.2; do
    bad=$(awk '/^# *BR/ { for (i = 1; i <= NF; i++) if ($i == "STAB") c = i - 1 }
        !/^#/ && NF { if (($3 != "--" && $3 != "EP") || $c != 1) n++ } END { print n + 0 }' "$TMP/fr/b.eps2-$e")
    [ "$bad" = 0 ] && ok "eps2 = $e: all stable, no special points" ||
        notok "eps2 = $e: all stable, no special points" "$bad rows"
done
# single solves: every value to 1e-6 (absolute floor 1e-12 m/s^2)
grep '^[0-9]' "$EXP" | while read -r e f a b c d g h; do
    got=$(awk -v e="$e" -v f="$f" '$1 + 0 == e + 0 && $2 + 0 == f + 0 {print $3, $4, $5, $6, $7, $8}' "$TMP/fr/points.txt")
    if echo "$got" | awk -v w="$a $b $c $d $g $h" 'BEGIN { split(w, W, " ") }
        { for (i = 1; i <= 6; i++) { s = W[i] < 0 ? -W[i] : W[i]; if (s < 1e-12) s = 1e-12; d = $i - W[i]; if (d < 0) d = -d
              if (d > 1e-6 * s && d > 1e-12) exit 1 } }'; then
        echo "ok eps2 = $e, $f Hz: $got"
    else
        echo "not ok eps2 = $e, $f Hz: $got, stored $a $b $c $d $g $h"
        echo x > "$TMP/failed"
    fi
done
[ -e "$TMP/failed" ] && FAILED=1
# the branches' peaks (2 %)
col() { grep '^#   BR' "$1" | tr -s ' ' '\n' | grep -n "^$2\$" | cut -d: -f1 | awk '{print $1 - 1}'; }
peak() { c=$(col "$1" "$2"); grep -v '^#' "$1" | grep . | awk -v c="$c" 'BEGIN{m=-1e300} $c > m {m = $c} END {printf "%.10g", m}'; }
for e in 1.0 0.2; do
    for p in front mid rear; do
        got=$(peak "$TMP/fr/b.eps2-$e" "max(floor_${p}_z)")
        line=$(grep "^peak_${p}_$e " "$EXP")
        want=$(echo "$line" | awk '{print $2}'); tol=$(echo "$line" | awk '{print $3}')
        awk -v a="$got" -v b="$want" -v t="$tol" 'BEGIN { d = a / b - 1; if (d < 0) d = -d; exit !(d <= t) }' \
            && ok "peak $p, eps2 = $e: $got (stored $want, $tol)" || notok "peak $p, eps2 = $e" "$got, stored $want"
    done
done
pt() { awk -v e="$1" -v f="$2" -v c="$3" '$1 + 0 == e + 0 && $2 + 0 == f + 0 {print $c}' "$TMP/fr/points.txt"; }
# degraded secondary dampers: the bounce resonance more than 3 times higher, the response above
# the resonances lower (better isolation at 10 and 20 Hz)
awk -v a="$(pt 0.2 1.47 4)" -v b="$(pt 1.0 1.47 4)" 'BEGIN { exit !(a > 3 * b) }' && ok "eps2 = 0.2: bounce peak > 3x nominal" || notok "bounce peak" "$(pt 0.2 1.47 4) vs $(pt 1.0 1.47 4)"
for f in 10 20; do
    awk -v a="$(pt 0.2 $f 3)" -v b="$(pt 1.0 $f 3)" 'BEGIN { exit !(a < b) }' && ok "eps2 = 0.2: lower at $f Hz" || notok "isolation at $f Hz" "$(pt 0.2 $f 3) vs $(pt 1.0 $f 3)"
done
# at 20 Hz (wavelength 1.11 m) the bogies, 15 m = 13.5 wavelengths apart, move in antiphase:
# no bounce, mid-car floor at rest, front and rear equal
awk -v m="$(pt 1.0 20 4)" -v a="$(pt 1.0 20 3)" -v b="$(pt 1.0 20 5)" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(m < 1e-12 && d < 1e-9 * a) }' \
    && ok "20 Hz: mid-car at rest, front = rear" || notok "20 Hz" "$(pt 1.0 20 4)"
# linear in the amplitude: 2 mm gives twice the response (1e-9)
"$RC" run constants/rail-full.ini --out "$TMP/lin" --name a2 --quiet --set freq=5.7 --set NMX=0 --set track_amp=0.002 >/dev/null 2>&1
c=$(col "$TMP/lin/b.a2" 'max(floor_front_z)')
a2=$(grep -v '^#' "$TMP/lin/b.a2" | grep . | tail -1 | awk -v c="$c" '{print $c}')
awk -v a="$a2" -v b="$(pt 1.0 5.7 3)" 'BEGIN { r = a / (2 * b) - 1; if (r < 0) r = -r; exit !(r < 1e-8) }' && ok "response linear in the amplitude" || notok "linear" "$a2 vs 2 x $(pt 1.0 5.7 3)"
for p in front mid rear nominal; do
    sig=$(head -c 8 "$TMP/fr/floor-$p.png" | od -An -tx1 | tr -d ' \n')
    [ "$sig" = 89504e470d0a1a0a ] && ok "floor-$p.png" || notok "floor-$p.png" "not a PNG ($sig)"
done
echo "$demo" | grep -q "ISO 2631-1 comfort: extremely uncomfortable" && ok "comfort class reported" || notok "comfort class" "$demo"
finish
