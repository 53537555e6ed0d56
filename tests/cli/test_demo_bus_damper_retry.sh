#!/bin/sh
# demos/bus-damper-degradation/map.sh: a locus that ends at MX is followed once more from its
# seed with LOCUS_RETRY_TY_BAND after the stream's settings (bus-full's body band: its TR loci
# on NTST 120 ended at MX where the impacting orbits need NTST 240), and that run replaces it;
# without LOCUS_RETRY_TY_BAND, or when the first run ends elsewhere, there is one run only.
# A stand-in for ridecont writes a locus's b-file that ends at MX unless NTST=240 is set, and
# logs each command line.
. "$(dirname "$0")/lib.sh"
DEMO=$(pwd)/demos/bus-damper-degradation
cat > "$TMP/fake" <<'F'
#!/bin/sh
# ridecont stand-in: run ... --out DIR --name NAME ...: DIR/b.NAME ends at MX unless NTST=240
out= name= ntst=
while [ $# -gt 0 ]; do
    case $1 in
    --out) out=$2; shift ;;
    --name) name=$2; shift ;;
    NTST=*) ntst=${1#NTST=} ;;
    esac
    shift
done
echo "$ntst" >> "$out/calls"
end=MX
[ "$ntst" = 240 ] && end=EP
printf '#   BR    PT  TY   LAB  eps  freq\n1 1 EP 1 0.1 0.9\n1 2 -- 0 0.12 0.91\n1 3 %s 2 0.13 0.92\n' "$end" > "$out/b.$name"
F
chmod +x "$TMP/fake"
follow() { # DIR: locus_follow of TRb1-up into DIR with the stand-in
    mkdir -p "$1"
    # shellcheck disable=SC1090
    (RC=$TMP/fake && . "$DEMO/map.sh" && locus_follow ini eps 0.1 1 0.1 TR body "$1" TRb1-up s.seed 3 0.005 amp=0.015)
}
# shellcheck disable=SC2034
LOCUS_SETS_TR_body="NTST=120" LOCUS_RETRY_TR_body="NTST=240"
export LOCUS_SETS_TR_body LOCUS_RETRY_TR_body
follow "$TMP/a"
[ "$(tr '\n' ' ' < "$TMP/a/calls")" = "120 240 " ] && ok "an MX end is followed again with LOCUS_RETRY_TR_body" ||
    notok "retry" "runs with NTST: $(tr '\n' ' ' < "$TMP/a/calls")"
[ "$(awk '!/^#/ { t = $3 } END { print t }' "$TMP/a/b.TRb1-up")" = EP ] && ok "the second run replaces the first" ||
    notok "retry" "the b-file still ends at $(awk '!/^#/ { t = $3 } END { print t }' "$TMP/a/b.TRb1-up")"
grep -q "ended at MX: followed again with NTST=240" "$TMP/a/TRb1-up.log" && ok "the retry is logged" ||
    notok "retry" "no note in the log"
LOCUS_RETRY_TR_body=""
follow "$TMP/b"
[ "$(tr '\n' ' ' < "$TMP/b/calls")" = "120 " ] && ok "without LOCUS_RETRY_TR_body one run" ||
    notok "no retry" "runs with NTST: $(tr '\n' ' ' < "$TMP/b/calls")"
LOCUS_SETS_TR_body="NTST=240" LOCUS_RETRY_TR_body="NTST=480"
follow "$TMP/c"
[ "$(tr '\n' ' ' < "$TMP/c/calls")" = "240 " ] && ok "a first run that ends at EP is not repeated" ||
    notok "no retry" "runs with NTST: $(tr '\n' ' ' < "$TMP/c/calls")"
finish
