# demos/bus-damper-degradation/map-regions.awk — polygons and boundary lines of one kind of
# region of the degradation map, from the intervals of the grid of frequency responses.
#
#   awk -v kind=KIND -v what=poly|line -v levels="Y1 Y2 ..." -v tips=TIPS -f map-regions.awk MAP
#
# MAP holds the records of map.awk for every grid level (I y KIND lo hi); levels lists the
# grid's values of y in ascending order (every computed level, also those without an
# interval). TIPS (a file; may be empty or absent) holds first-appearance records "KIND BAND y_present y_absent y* f*" (may be
# empty). At each level the intervals of KIND are merged (union). Two intervals at adjacent
# levels that overlap in frequency are joined by the quadrilateral between them: its left and
# right edges are the boundary lines. An interval with no overlapping interval at an adjacent
# level that was computed is closed towards that level by a triangle whose tip is the located
# first appearance (y*, f*) when TIPS has one between these two levels within the interval's
# reach, else the point half-way between the levels above the interval's middle (unresolved).
# Prints for gnuplot, one polygon or line per block (blank line between blocks):
#   what=poly  closed polygons "f y" (for filledcurves);  what=line  segments "f y".
BEGIN {
    if (tips != "")
        while ((getline line < tips) > 0)
            if (split(line, a, " ") >= 6 && a[1] == kind) { nt++; tk[nt] = a[3] " " a[4]; ty[nt] = a[5]; tf[nt] = a[6] }
}
$1 == "I" && $3 == kind { raw[$2] = raw[$2] $4 " " $5 "\n" }
function merge(yv,    m, i, j, a, b, lo, hi, t, nn) {
    # the union of the intervals at level yv, sorted: nI[yv], LO[yv, i], HI[yv, i]
    nn = split(raw[yv], t, "\n")
    m = 0
    for (i = 1; i <= nn; i++) if (split(t[i], a, " ") == 2) { m++; lo[m] = a[1] + 0; hi[m] = a[2] + 0 }
    for (i = 2; i <= m; i++)          # insertion sort on lo
        for (j = i; j > 1 && lo[j - 1] > lo[j]; j--) {
            b = lo[j]; lo[j] = lo[j - 1]; lo[j - 1] = b
            b = hi[j]; hi[j] = hi[j - 1]; hi[j - 1] = b
        }
    nI[yv] = 0
    for (i = 1; i <= m; i++) {
        if (nI[yv] && lo[i] <= HI[yv, nI[yv]]) { if (hi[i] > HI[yv, nI[yv]]) HI[yv, nI[yv]] = hi[i]; continue }
        nI[yv]++; LO[yv, nI[yv]] = lo[i]; HI[yv, nI[yv]] = hi[i]
    }
}
function overlaps(y1, i, y2,    j) {
    for (j = 1; j <= nI[y2]; j++) if (LO[y1, i] <= HI[y2, j] && LO[y2, j] <= HI[y1, i]) return 1
    return 0
}
function tip(y1, i, y2,    k, w) {
    # the tip closing interval i of level y1 towards level y2: TX, TY
    w = HI[y1, i] - LO[y1, i]; if (w < 0.1) w = 0.1
    for (k = 1; k <= nt; k++)
        if ((tk[k] == y1 " " y2) && tf[k] >= LO[y1, i] - w && tf[k] <= HI[y1, i] + w) { TX = tf[k]; TY = ty[k]; return }
    TX = (LO[y1, i] + HI[y1, i]) / 2; TY = (y1 + y2) / 2
}
function cap(y1, i, y2) {
    tip(y1, i, y2)
    if (what == "poly") printf "%.10g %s\n%.10g %s\n%.10g %.10g\n%.10g %s\n\n", LO[y1, i], y1, HI[y1, i], y1, TX, TY, LO[y1, i], y1
    else printf "%.10g %s\n%.10g %.10g\n%.10g %s\n\n", LO[y1, i], y1, TX, TY, HI[y1, i], y1
}
END {
    nl = split(levels, L, " ")
    for (k = 1; k <= nl; k++) merge(L[k])
    for (k = 1; k <= nl; k++) {
        y1 = L[k]
        for (i = 1; i <= nI[y1]; i++) {
            if (k < nl) {
                y2 = L[k + 1]
                for (j = 1; j <= nI[y2]; j++) {
                    if (!(LO[y1, i] <= HI[y2, j] && LO[y2, j] <= HI[y1, i])) continue
                    if (what == "poly")
                        printf "%.10g %s\n%.10g %s\n%.10g %s\n%.10g %s\n%.10g %s\n\n", LO[y1, i], y1, HI[y1, i], y1,
                            HI[y2, j], y2, LO[y2, j], y2, LO[y1, i], y1
                    else printf "%.10g %s\n%.10g %s\n\n%.10g %s\n%.10g %s\n\n", LO[y1, i], y1, LO[y2, j], y2,
                        HI[y1, i], y1, HI[y2, j], y2
                }
                if (!overlaps(y1, i, y2)) cap(y1, i, y2)
            }
            if (k > 1 && !overlaps(y1, i, L[k - 1])) cap(y1, i, L[k - 1])
        }
    }
}
