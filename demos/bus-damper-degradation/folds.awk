# folds.awk — the jumps of a frequency-response branch (a b-file of one branch, continued in
# frequency): every special point LP, TR or PD at which a stable part of the branch ends (one
# neighbouring row stable, the other unstable) is where a frequency sweep leaves the branch.
# At that frequency the response jumps to another stable part of the same branch, found by
# linear interpolation between two consecutive stable rows that bracket the frequency (the
# nearest in Y1 when there are several; "none" when there is none: the sweep then leaves the
# periodic branches, e.g. for a quasi-periodic motion after TR).
#   awk -v label=eps0.4 -v y1='rms(driver)' -v y2='max(travel_fl)' -v t='max(tyre_fl)' \
#       -v tmax=25792 -f folds.awk b.FILE
# prints one line per jump:
#   label TY LAB sweep f Y1-at-the-point Y1-after Y1-jump Y2-at-the-point Y2-after Y2-jump T tension
# (sweep: "up" or "down", the direction of the sweep that leaves the branch there; T: the
# column t at the point, tension "yes" when it exceeds tmax, the static wheel load, i.e. the
# tyre of the model pulls on the road there); special points at which no stable part ends are
# listed with sweep "-" (a fold between two unstable parts, or a stable one in the middle).
/^#/ {
    if ($2 == "BR")
        for (j = 2; j <= NF; j++) {
            if ($j == y1) c1 = j - 1
            if ($j == y2) c2 = j - 1
            if ($j == t) ct = j - 1
            if ($j == "STAB") cs = j - 1
        }
    next
}
NF == 0 { next }
{
    n++
    f[n] = $5; ty[n] = $3; lab[n] = $4; a[n] = $c1; b[n] = $c2; st[n] = $cs; tt[n] = $ct
}
function other(i, x, best, d, k, w, v) {
    # the stable parts of the branch (other than the two segments at row i) containing x
    found = 0; best = ""; bestd = 0
    for (k = 1; k < n; k++) {
        if (k == i || k + 1 == i || st[k] != 1 || st[k + 1] != 1) continue
        if (ty[k] != "--" && ty[k] != "EP" && ty[k] != "UZ") continue
        if (ty[k + 1] != "--" && ty[k + 1] != "EP" && ty[k + 1] != "UZ") continue
        if ((f[k] - x) * (f[k + 1] - x) > 0 || f[k] == f[k + 1]) continue
        w = (x - f[k]) / (f[k + 1] - f[k])
        v = a[k] + w * (a[k + 1] - a[k])
        d = v - a[i]; if (d < 0) d = -d
        if (best == "" || d < bestd) { best = k; bestd = d; oa = v; ob = b[k] + w * (b[k + 1] - b[k]) }
        found++
    }
    return best
}
END {
    for (i = 2; i < n; i++) {
        if (ty[i] != "LP" && ty[i] != "TR" && ty[i] != "PD") continue
        sweep = "-"
        if (st[i - 1] == 1 && st[i + 1] != 1) sweep = (f[i] > f[i - 1]) ? "up" : "down"
        if (st[i + 1] == 1 && st[i - 1] != 1) sweep = (f[i] > f[i + 1]) ? "up" : "down"
        ten = (tt[i] > tmax) ? "yes" : "no"
        if (sweep == "-" || other(i, f[i]) == "") {
            printf "%s %s %s %s %.4f %.4g - - %.4g - - %.0f %s\n", label, ty[i], lab[i], sweep, f[i], a[i], b[i], tt[i], ten
            continue
        }
        printf "%s %s %s %s %.4f %.4g %.4g %.4g %.4g %.4g %.4g %.0f %s\n", label, ty[i], lab[i], sweep, f[i], a[i], oa, oa - a[i], b[i], ob, ob - b[i], tt[i], ten
    }
}
