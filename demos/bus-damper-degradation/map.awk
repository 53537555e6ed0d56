# demos/bus-damper-degradation/map.awk — the boundary points and unstable or multi-valued
# frequency intervals of one frequency response, for the degradation map.
#
#   awk -v y=VALUE -f map.awk D-FILE B-FILE
#
# D-FILE and B-FILE are the diagnostics and branch files of one continuation in the forcing
# frequency (column 5 of the b-file, the continued parameter) at the fixed value y of the map's
# second parameter (eps, or the amplitude). The d-file gives each point's Floquet multipliers
# (the re/im pairs after ERR); rows are matched by BR and PT. Prints, one record a line:
#   P y TY f          each LP, PD and TR point of the branch (its frequency f)
#   I y KIND lo hi    a frequency interval, KIND one of
#       jump   a stretch of the branch running backwards in f between two LPs: over [lo, hi]
#              the branch has three or more periodic responses (between two fold curves), and
#              a sweep jumps at the LP that ends a stable part;
#       torus  a run of points with a complex pair of multipliers outside the unit circle
#              (the periodic response has lost stability to quasi-periodic motion), extended
#              to the TR points that bound it;
#       pd     a run of points with a real multiplier below -1 (period doubling), extended to
#              the PD points that bound it.
#   E y f             the branch ended at an MX point; f is the largest frequency it reached:
#                     above f (the sweeps run upwards) the level is not computed
# A multiplier counts as outside the unit circle when its modulus exceeds 1 + tol (tol 1e-5
# unless -v tol= is given): at a located TR or PD point it is 1 to the location's accuracy.
# Intervals of one kind are not merged here (map-regions.awk takes their union).
BEGIN { if (tol == "") tol = 1e-5 }
FNR == 1 { file++ }
file == 1 && /^# *BR/ {
    for (i = 2; i <= NF; i++) if ($i == "re(mu1)") mu0 = i - 1   # $1 is "#"
    next
}
file == 1 && !/^#/ && NF {
    if (!mu0) { print "map.awk: " FILENAME ": no re(mu1) column" > "/dev/stderr"; bad = 1; exit 2 }
    k = $1 " " $2
    t = 0; p = 0
    for (i = mu0; i + 1 <= NF; i += 2) {
        re = $i; im = $(i + 1)
        if (re * re + im * im <= (1 + tol) * (1 + tol)) continue
        if (im > 1e-9 || im < -1e-9) t = 1
        else if (re < 0) p = 1
    }
    tor[k] = t; flip[k] = p
    next
}
file == 2 && !/^#/ && NF {
    k = $1 " " $2
    if (!(k in tor)) { print "map.awk: " FILENAME ": point " k " not in the d-file" > "/dev/stderr"; bad = 1; exit 2 }
    n++; ty[n] = $3; f[n] = $5; isT[n] = tor[k]; isP[n] = flip[k]
}
function run_intervals(kind, sp, flag,    i, j, a, b, lo, hi) {
    # maximal runs a..b with flag[] set, extended to a bounding special point of type sp; the
    # interval is the run's frequency range (a run may pass through folds)
    for (i = 1; i <= n; i++) {
        if (!flag[i]) continue
        a = i
        while (i < n && flag[i + 1]) i++
        b = i
        if (a > 1 && ty[a - 1] == sp) a--
        if (b < n && ty[b + 1] == sp) b++
        lo = hi = f[a]
        for (j = a + 1; j <= b; j++) { if (f[j] < lo) lo = f[j]; if (f[j] > hi) hi = f[j] }
        print_interval(kind, lo, hi)
    }
}
function print_interval(kind, u, v,    w) {
    if (u > v) { w = u; u = v; v = w }
    if (v > u) printf "I %s %s %.10g %.10g\n", y, kind, u, v
}
END {
    if (bad) exit 2
    last = 0
    for (i = 1; i <= n; i++) {
        if (ty[i] != "LP" && ty[i] != "PD" && ty[i] != "TR") continue
        printf "P %s %s %.10g\n", y, ty[i], f[i]
        if (ty[i] != "LP") continue
        if (last && f[i] < f[last]) print_interval("jump", f[i], f[last])
        last = i
    }
    for (i = 1; i <= n; i++) { ft[i] = isT[i]; fp[i] = isP[i] }
    run_intervals("torus", "TR", ft)
    run_intervals("pd", "PD", fp)
    if (n && ty[n] == "MX") {
        hi = f[1]
        for (i = 2; i <= n; i++) if (f[i] > hi) hi = f[i]
        printf "E %s %.10g\n", y, hi
    }
}
