#!/bin/sh
# demos/bus-damper-degradation/map.sh: a region of a locus map is filled as one polygon per
# locus, closed by the straight line between the locus's two ends. Where both ends lie on the
# same edge of the map's range (the loci's STOP) that side is the map's edge; every other
# closing side (from an end at MX, at an end not located, or inside the range) is no computed
# boundary, and locus_regions must write it apart (chord-KIND.dat), for map_plot to draw it
# dotted and name it "not computed" in the legend. Three made-up loci on the levels 0.1-0.3:
# a TR locus seeded at 0.2 whose two directions both reach eps 0.1 (its closing side is the
# map's lower edge: no chord), a TR locus seeded at 0.1 that ends at MX at 0.17 (a chord from
# there back to its seed) and an LP locus seeded at 0.2 whose upward part ends at MX at 0.25
# and its downward part at eps 0.1 (a chord between the two ends). (The earlier map.sh drew
# every closing side like a computed boundary and wrote no chord file.)
. "$(dirname "$0")/lib.sh"
DEMO=$(pwd)/demos/bus-damper-degradation
OUT=$TMP
M=$OUT/map-c
mkdir -p "$M/loci" "$M/family"
echo "0.1 0.2 0.3" > "$M/levels"
echo loci > "$M/source"
echo "member,eps" > "$M/family/index.csv"
: > "$M/map.txt"
: > "$M/tips.txt"
bfile() { # NAME ROWS: a b-file with the columns BR PT TY LAB eps freq, one row per "TY eps f"
    { echo "#   BR    PT  TY   LAB  eps  freq"
      echo "$2" | awk 'NF { printf "1 %d %s %d %s %s\n", NR, $1, NR, $2, $3 }'; } > "$M/loci/b.$1"
}
bfile TRb1-up "EP 0.2 0.80
-- 0.25 0.82
-- 0.2 0.84
EP 0.1 0.86"
bfile TRb1-down "EP 0.2 0.80
EP 0.1 0.79"
bfile TRb2-up "EP 0.1 0.90
-- 0.15 0.91
MX 0.17 0.93"
bfile LPh1-up "EP 0.2 7.6
-- 0.22 7.7
MX 0.25 7.9"
bfile LPh1-down "EP 0.2 7.6
EP 0.1 7.3"
cat > "$M/loci.txt" <<EOF
LPh1 LP 0.2 7.6 m0002 2 MX EP
TRb1 TR 0.2 0.80 m0002 3 EP EP
TRb2 TR 0.1 0.90 m0001 4 MX -
EOF
# shellcheck disable=SC1090
(RC=$RC OUT=$OUT DEMO=$DEMO && . "$DEMO/map.sh" && locus_regions c) > "$TMP/lr.log" 2>&1 ||
    notok "locus_regions" "$(tail -1 "$TMP/lr.log")"
blocks() { # FILE: "f y f y;" per block of two points
    awk 'NF { s = s $1 " " $2 " " } !NF && s != "" { print s; s = "" } END { if (s != "") print s }' "$1" 2>/dev/null
}
got=$(blocks "$M/chord-torus.dat")
[ "$got" = "0.93 0.17 0.90 0.1 " ] || [ "$got" = "0.90 0.1 0.93 0.17 " ] &&
    ok "TR: the chord from the MX end (0.93 Hz, eps 0.17) to the seed, none along eps 0.1" ||
    notok "chord-torus.dat" "'$got' (want the one block 0.90 0.1 / 0.93 0.17)"
got=$(blocks "$M/chord-jump.dat")
[ "$got" = "7.3 0.1 7.9 0.25 " ] && ok "LP: the chord between the end at eps 0.1 and the MX end" ||
    notok "chord-jump.dat" "'$got' (want 7.3 0.1 7.9 0.25)"
[ -f "$M/chord-pd.dat" ] && [ ! -s "$M/chord-pd.dat" ] && ok "PD: no loci, an empty chord file" ||
    notok "chord-pd.dat" "missing or not empty"
# the polygons themselves are unchanged: each locus's down part reversed, then its up part
n=$(awk 'NF { n++ } END { print n + 0 }' "$M/poly-torus.dat" 2>/dev/null)
[ "$n" = 9 ] && ok "poly-torus.dat: the two TR polygons (9 points)" || notok "poly-torus.dat" "$n points, want 9"
# the plot script draws the chords apart, dotted, and names them in the legend
# shellcheck disable=SC1090
(export RIDECONT_GNUPLOT=true && RC=$RC OUT=$OUT DEMO=$DEMO && . "$DEMO/map.sh" && map_plot c "eps" "test") > "$TMP/mp.log" 2>&1 ||
    notok "map_plot" "$(tail -1 "$TMP/mp.log")"
grep -q "'chord-torus.dat' with lines dt 3" "$M/map.gp" 2>/dev/null && grep -q "'chord-jump.dat' with lines dt 3" "$M/map.gp" &&
    ok "map.gp draws the chords dotted" || notok "map.gp" "no dotted chord-*.dat plots"
grep -q "title 'not computed: straight side" "$M/map.gp" 2>/dev/null && ok "the legend names them 'not computed'" ||
    notok "map.gp legend" "no 'not computed: straight side' entry"
finish
