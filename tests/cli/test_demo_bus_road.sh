#!/bin/sh
# demos/bus-road: its constants file has not drifted from constants/bus-full.ini, its road is
# what road-harmonics.awk writes, and the quick run of run.sh (histories at 20 and 50 km/h,
# nonlinear and linearized, nominal and half-stiffness springs; the speed branch over
# 88.9-90.2 km/h) reproduces demos/bus-road/expected.txt within the tolerances stated there.
. "$(dirname "$0")/lib.sh"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
DEMO=demos/bus-road
INI=$DEMO/bus-road.ini
FULL=constants/bus-full.ini

# --- 1. every section shared with bus-full.ini is identical (keys and values, comments and
#        layout aside); the documented differences are the only ones (the sections bus-road.ini
#        replaces, and the key `to` of the tyres and their lift-off elements).
norm() { # FILE: "section<TAB>key<TAB>value" per key, continuation lines joined
    awk '
        function flush() { if (key != "") { gsub(/[ \t]+/, " ", val); gsub(/ ?, ?/, ",", val); print sec "\t" key "\t" val }; key = "" }
        { sub(/\r$/, ""); line = $0; sub(/(^|[ \t])[;#].*$/, "", line) }
        line ~ /^[ \t]*$/ { next }
        line ~ /^\[/ { flush(); sec = tolower(line); gsub(/[ \t]+/, " ", sec); sub(/ *\] *$/, "]", sec); next }
        line ~ /^[ \t]/ { sub(/^[ \t]+/, "", line); sub(/[ \t]+$/, "", line); val = val " " line; next }
        {
            flush()
            key = line; sub(/[ \t]*=.*$/, "", key); key = tolower(key)
            val = line; sub(/^[^=]*=[ \t]*/, "", val); sub(/[ \t]+$/, "", val)
        }
        END { flush() }' "$1"
}
norm "$FULL" > "$TMP/full.n"
drift_of() { # FILE: one line per difference from bus-full.ini outside the documented ones
    norm "$1" > "$TMP/road.n"
    awk -F '\t' '
        NR == FNR { f[$1 SUBSEP $2] = $3; fs[$1] = 1; next }
        { r[$1 SUBSEP $2] = $3; rs[$1] = 1 }
        END {
            # sections of bus-full.ini that bus-road.ini replaces (README, header of bus-road.ini)
            skip["[model]"] = skip["[run]"] = skip["[parameter freq]"] = skip["[parameter amp]"] = skip["[input fl]"] = 1
            for (k in f) {
                split(k, p, SUBSEP)
                if (p[1] in skip) continue
                if (!(p[1] in rs)) { print "missing section " p[1]; continue }
                # the tyres and their lift-off elements end on the road (bus-full.ini: the
                # front-left one on its excitation, the others on the ground)
                if (p[1] ~ /^\[element (tyre|liftoff)_/ && p[2] == "to") {
                    if (r[k] != "road road") print p[1] " to = " r[k] " (expected road road)"
                    continue
                }
                if (!(k in r)) print p[1] ": missing key " p[2]
                else if (r[k] != f[k]) print p[1] ": " p[2] " = " r[k] " (bus-full.ini: " f[k] ")"
            }
            for (k in r) {
                split(k, p, SUBSEP)
                if ((p[1] in fs) && !(p[1] in skip) && !(k in f)) print p[1] ": extra key " p[2]
            }
        }' "$TMP/full.n" "$TMP/road.n"
}
drift=$(drift_of "$INI")
nshared=$(cut -f1 "$TMP/full.n" | sort -u | grep -vc '^\[model\]$\|^\[run\]$\|^\[parameter freq\]$\|^\[parameter amp\]$\|^\[input fl\]$')
if [ -z "$drift" ] && [ "$nshared" -ge 30 ]; then ok "bus-road.ini: $nshared sections as in bus-full.ini"
else notok "bus-road.ini drifted from bus-full.ini" "$(echo "$drift" | head -5 | tr '\n' ';')"; fi
# the check itself catches a change: a copy with one altered damper coefficient, one with a
# tyre left on the ground, one without a stop
sed 's/^c_rebound = 20800 /c_rebound = 20801 /' "$INI" > "$TMP/a1.ini"
sed 's/^forces = 0, 0, -190000 /forces = 0, 0, -180000 /' "$INI" > "$TMP/a4.ini"
awk '/^\[element tyre_rr\]/ { t = 1 } t && /^to = / { print "to = ground"; t = 0; next } { print }' "$INI" > "$TMP/a2.ini"
awk '/^\[element bump_fr\]/ { skip = 1; next } /^\[/ { skip = 0 } !skip { print }' "$INI" > "$TMP/a3.ini"
case "$(drift_of "$TMP/a1.ini")" in *"[element damper_rl]: c_rebound = 20801"*) ok "drift check: a changed value" ;;
    *) notok "drift check: a changed value" "not seen" ;; esac
case "$(drift_of "$TMP/a2.ini")" in *"[element tyre_rr] to = ground"*) ok "drift check: a tyre off the road" ;;
    *) notok "drift check: a tyre off the road" "not seen" ;; esac
case "$(drift_of "$TMP/a4.ini")" in *"[element liftoff_r"*"]: forces = 0,0,-180000"*) ok "drift check: a changed lift-off table" ;;
    *) notok "drift check: a changed lift-off table" "not seen" ;; esac
case "$(drift_of "$TMP/a3.ini")" in *"missing section [element bump_fr]"*) ok "drift check: a missing section" ;;
    *) notok "drift check: a missing section" "not seen" ;; esac

# --- 2. the road is what road-harmonics.awk writes
gen=$(awk -f "$DEMO/road-harmonics.awk" | tr -s ' \n' '  ')
have=$(awk '/^\[input road\]/ { on = 1; next } /^\[/ { on = 0 }
            on && /^(amplitudes|phases) =/ { k = 1 } on && /^[a-z_]+ =/ && !/^(amplitudes|phases) =/ { k = 0 }
            on && k { print }' "$INI" | tr -s ' \n' '  ')
[ "$gen" = "$have" ] && ok "road harmonics regenerate" || notok "road harmonics regenerate" "differ"

# --- 3. the quick run of the demo
OUT="$TMP/out"
if QUICK=1 RIDECONT_BIN="$RC" sh "$DEMO/run.sh" "$OUT" > "$TMP/run.log" 2>&1; then ok "run.sh (quick)"
else notok "run.sh (quick)" "$(tail -3 "$TMP/run.log" | tr '\n' ';')"; fi
for p in fig3-50kmh fig4-50kmh-half fig5-20kmh fig4-20kmh-half fig5-50-vs-20kmh fig4-nominal-vs-half speed road; do
    f="$OUT/$p.png"
    sig=$(od -An -tx1 -N8 "$f" 2>/dev/null | tr -d ' \n')
    size=$(wc -c < "$f" 2>/dev/null || echo 0)
    if [ "$sig" = 89504e470d0a1a0a ] && [ "$size" -gt 10000 ]; then ok "$p.png"; else notok "$p.png" "$size bytes"; fi
done
# every key of expected.txt that the quick run writes, within its tolerance; the quick run
# must cover the keys marked "quick"
res=$(awk 'NR == FNR { if (!/^#/ && NF >= 2) s[$1] = $2; next }
           /^#/ || NF < 3 { next }
           {
               k = $1; want = $2; tol = $3; q = ($4 == "quick")
               if (!(k in s)) { if (q) { print "not ok " k ": missing"; bad++ }; next }
               d = s[k] - want; if (d < 0) d = -d
               if (d <= tol) { print "ok " k " = " s[k]; n++ }
               else { print "not ok " k " = " s[k] ", expected " want " +- " tol; bad++ }
           }
           END { print "checked " n + 0 " " bad + 0 }' "$OUT/summary.txt" "$DEMO/expected.txt")
echo "$res" | grep -v '^checked' | while read -r st rest; do
    case $st in ok) echo "ok expected: $rest" ;; *) echo "not ok expected: ${rest#ok }" ;; esac
done
set -- $(echo "$res" | grep '^checked')
if [ "${3:-1}" -eq 0 ] && [ "${2:-0}" -ge 60 ]; then ok "expected.txt: $2 values"; else notok "expected.txt" "$2 within tolerance, $3 not"; fi

# --- 4. no wheel leaves the road at 50 km/h: without the lift-off elements the orbit is the same
"$RC" run "$INI" --out "$OUT" --name nolift --from "$OUT/s.lin-50" --restart 1 --set V=50 --set NMX=0 \
    --set liftoff=0 --quiet --force > "$TMP/nolift.log" 2>&1 || notok "liftoff=0 run" "$(cat "$TMP/nolift.log")"
a=$(awk '/^#/ && $2 == "BR" { for (j = 2; j <= NF; j++) if ($j == "max(zdriver)") k = j - 1; next } /^#/ || !NF { next } { print $k; exit }' "$OUT/b.nl-50")
b=$(awk '/^#/ && $2 == "BR" { for (j = 2; j <= NF; j++) if ($j == "max(zdriver)") k = j - 1; next } /^#/ || !NF { next } { print $k; exit }' "$OUT/b.nolift")
awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; exit !(a != "" && b != "" && (d < 0 ? -d : d) < 1e-9) }' \
    && ok "lift-off elements idle at 50 km/h ($a m)" || notok "lift-off elements idle at 50 km/h" "$a vs $b"
finish
