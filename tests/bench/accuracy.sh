# make bench, equal accuracy (sourced by tests/bench/run.sh, which defines RC, TMPB, RUNS, AUTOV,
# cpu, median, interleave, ratio, auto_c and auto_cmd). For Duffing and the quarter car, a
# converged reference (ridecont, fine NTST, small DSMAX, AUTO's step rule) gives the special
# points and the true curve (the largest displacement against the frequency); each setting of
# a small grid over NTST and DSMAX is checked against it, AUTO-07p with its own step rule
# (IADS = 1), ridecont with its own (CURVE_TOL). A setting meets the accuracy when
#   - it has as many special points (LP, BP, PD, TR) as the reference, each within 1e-6
#     relative of the reference's (none missed, none false), and
#   - its plotted polyline is within 1 % of the true curve everywhere: the distance of every
#     point of either polyline to the other one, both axes scaled by the reference's ranges.
# Printed: every setting's points, one run's CPU, deviation and verdict, then the cheapest
# passing setting of each program (the fewest points x NTST, the work: one run's CPU time is
# near the timer's 10 ms resolution), timed interleaved (median of RUNS), and the ratio
# ridecont / AUTO.

ACC=$TMPB/acc
mkdir -p "$ACC"

# acc_rc_curve BFILE XCOL YCOL: "x y" per row of a ridecont b-file, in order
acc_rc_curve() {
    awk -v xc="$2" -v yc="$3" '/^# *BR / { for (i = 2; i <= NF; i++) { if ($i == xc) xi = i - 1; if ($i == yc) yi = i - 1 }; next }
        /^#/ || NF < 4 { next } { print $xi, $yi }' "$1"
}
# acc_rc_special BFILE XCOL: the parameter of every LP, BP, PD and TR row
acc_rc_special() {
    awk -v xc="$2" '/^# *BR / { for (i = 2; i <= NF; i++) if ($i == xc) xi = i - 1; next }
        /^#/ || NF < 4 { next } $3 ~ /^(LP|BP|PD|TR)/ { printf "%s ", $xi }' "$1"
}
# acc_auto_curve FORT7: "PAR MAX U(1)" per step of AUTO's fort.7 (columns 5 and 7), without its
# first row: the starting orbit of STPNT as given, before any correction (the quarter car's
# guess has 15 mm where the orbit has 18.1 mm)
acc_auto_curve() { awk '$1 != 0 && NF > 6 && ++n > 1 { print $5, $7 }' "$1"; }
# acc_auto_special FORT7: the parameter of AUTO's LP (2, 5), BP (1, 6), PD (7) and TR (8) rows
acc_auto_special() {
    awk '$1 != 0 && NF > 6 { t = $3 < 0 ? -$3 : $3; if (t == 1 || t == 2 || (t >= 5 && t <= 8)) printf "%s ", $5 }' "$1"
}

# acc_check REFCURVE CURVE "REF SPECIALS" "SPECIALS": prints "DEV% FOLDREL verdict"
acc_check() {
    awk -v rs="$3" -v ts="$4" '
    FNR == 1 { f++ }
    f == 1 { rx[++nr] = $1; ry[nr] = $2; next }
    { tx[++nt] = $1; ty[nt] = $2 }
    # distance of (px, py) to the polyline (qx, qy)[1..n], scaled coordinates
    function dpoly(px, py, qx, qy, n,    i, ax, ay, dx, dy, l, u, ex, ey, d, best) {
        best = 1e300
        for (i = 1; i < n; i++) {
            ax = qx[i]; ay = qy[i]; dx = qx[i + 1] - ax; dy = qy[i + 1] - ay
            l = dx * dx + dy * dy
            u = l > 0 ? ((px - ax) * dx + (py - ay) * dy) / l : 0
            if (u < 0) u = 0; else if (u > 1) u = 1
            ex = ax + u * dx - px; ey = ay + u * dy - py
            d = ex * ex + ey * ey
            if (d < best) best = d
        }
        return sqrt(best)
    }
    END {
        xlo = xhi = rx[1]; ylo = yhi = ry[1]
        for (i = 1; i <= nr; i++) {
            if (rx[i] < xlo) xlo = rx[i]; if (rx[i] > xhi) xhi = rx[i]
            if (ry[i] < ylo) ylo = ry[i]; if (ry[i] > yhi) yhi = ry[i]
        }
        if (nt < 2) { print "- - fails (no branch)"; exit }
        sx = xhi - xlo; sy = yhi - ylo
        for (i = 1; i <= nr; i++) { RX[i] = rx[i] / sx; RY[i] = ry[i] / sy }
        for (i = 1; i <= nt; i++) { TX[i] = tx[i] / sx; TY[i] = ty[i] / sy }
        dev = 0
        for (i = 1; i <= nr; i++) { d = dpoly(RX[i], RY[i], TX, TY, nt); if (d > dev) dev = d }
        for (i = 1; i <= nt; i++) { d = dpoly(TX[i], TY[i], RX, RY, nr); if (d > dev) dev = d }
        n1 = split(rs, a, " "); n2 = split(ts, b, " ")
        worst = 0
        if (n1 == n2) for (i = 1; i <= n1; i++) { e = (b[i] - a[i]) / a[i]; e = e < 0 ? -e : e; if (e > worst) worst = e }
        ok = nt > 1 && dev <= 0.01 && n1 == n2 && worst <= 1e-6
        why = n1 != n2 ? sprintf("%d special points, the reference %d", n2, n1) : (worst > 1e-6 ? "special point off" : (dev > 0.01 ? "curve off" : "meets"))
        printf "%.2f%% %.1e %s\n", 100 * dev, worst, ok ? "meets" : "fails (" why ")"
    }' "$1" "$2"
}

# acc_case NAME LABEL XCOL YCOL AUTONAME "NTST..." "DSMAX..." REF-ARGS -- RC-ARGS
#   REF-ARGS: the ridecont command's file and --set options of the reference;
#   RC-ARGS: those of ridecont's own run (the grid's NTST and DSMAX are added to them)
acc_case() {
    name=$1 label=$2 xcol=$3 ycol=$4 an=$5 ntsts=$6 dsmaxs=$7
    shift 7
    refargs=
    while [ "$1" != "--" ]; do refargs="$refargs $1"; shift; done
    shift
    rcargs="$*"
    echo
    echo "## equal accuracy: $label"
    rm -f "$ACC"/b.*
    $RC run $refargs --out "$ACC" --name "$name-ref" --force --quiet >/dev/null 2>&1
    acc_rc_curve "$ACC/b.$name-ref" "$xcol" "$ycol" >"$ACC/$name-ref.xy"
    rsp=$(acc_rc_special "$ACC/b.$name-ref" "$xcol")
    printf '  reference (%s points): special points at %s\n' "$(grep -c . "$ACC/$name-ref.xy")" "${rsp:-none}"
    printf '  %-8s %6s %6s %7s %8s %10s  %s\n' program NTST DSMAX points "CPU s" deviation verdict
    best_a= best_at=999999999 best_r= best_rt=999999999
    for an_n in $ntsts; do
        for an_d in $dsmaxs; do
            if [ -n "$AUTOV" ]; then
                auto_c "$an" fort.2 NTST "$an_n" DSMAX "$an_d"
                t=$(eval cpu "$(auto_cmd "$an")")
                acc_auto_curve "$TMPB/auto-$an/fort.7" >"$ACC/a.xy"
                v=$(acc_check "$ACC/$name-ref.xy" "$ACC/a.xy" "$rsp" "$(acc_auto_special "$TMPB/auto-$an/fort.7")")
                np=$(grep -c . "$ACC/a.xy")
                printf '  %-8s %6s %6s %7s %8s %10s  %s\n' AUTO-07p "$an_n" "$an_d" "$np" "$t" ${v%% *} "${v#* * }"
                case $v in *" meets") [ $((np * an_n)) -lt "$best_at" ] &&
                    best_a="NTST $an_n DSMAX $an_d" best_at=$((np * an_n)) ;; esac
            fi
            t=$(cpu $RC run $rcargs --set NTST="$an_n" --set DSMAX="$an_d" --out "$ACC" --name "$name-rc" --force --quiet)
            acc_rc_curve "$ACC/b.$name-rc" "$xcol" "$ycol" >"$ACC/r.xy"
            v=$(acc_check "$ACC/$name-ref.xy" "$ACC/r.xy" "$rsp" "$(acc_rc_special "$ACC/b.$name-rc" "$xcol")")
            np=$(grep -c . "$ACC/r.xy")
            printf '  %-8s %6s %6s %7s %8s %10s  %s\n' ridecont "$an_n" "$an_d" "$np" "$t" ${v%% *} "${v#* * }"
            case $v in *" meets") [ $((np * an_n)) -lt "$best_rt" ] &&
                best_r="$an_n $an_d" best_rt=$((np * an_n)) ;; esac
        done
    done
    # ridecont with the file's own settings
    $RC run $rcargs --out "$ACC" --name "$name-def" --force --quiet >/dev/null 2>&1
    acc_rc_curve "$ACC/b.$name-def" "$xcol" "$ycol" >"$ACC/d.xy"
    v=$(acc_check "$ACC/$name-ref.xy" "$ACC/d.xy" "$rsp" "$(acc_rc_special "$ACC/b.$name-def" "$xcol")")
    printf '  ridecont with the file'"'"'s settings: %s points, deviation %s, %s\n' "$(grep -c . "$ACC/d.xy")" ${v%% *} "${v#* * }"
    if [ -z "$best_r" ]; then
        echo "  no ridecont setting of the grid meets the accuracy"
        return
    fi
    set -- $best_r
    rcbest="$RC run $rcargs --set NTST=$1 --set DSMAX=$2 --out $ACC --name $name-rc --force --quiet"
    if [ -z "$best_a" ]; then
        [ -n "$AUTOV" ] && echo "  no AUTO-07p setting of the grid meets the accuracy"
        interleave "true" "$rcbest"
        printf '  ridecont cheapest (NTST=%s DSMAX=%s): %s s\n' "$1" "$2" "$MB"
        return
    fi
    auto_c "$an" fort.2 $best_a
    interleave "$(auto_cmd "$an")" "$rcbest"
    printf '  cheapest that meets it, median of %s interleaved: AUTO-07p (%s) %s s, ridecont (NTST=%s DSMAX=%s) %s s: ridecont / AUTO %s (goal <= 0.1)\n' \
        "$RUNS" "$(echo "$best_a" | sed 's/\([A-Z]\) \([0-9]\)/\1=\2/g')" "$MA" "$1" "$2" "$MB" "$(ratio "$MB" "$MA")"
}

# the quarter car with its sprung mass's displacement as an output (AUTO's U(1))
sed 's/^\[run\]$/[output zs]\nquantity = displacement\nbody = sprung\ndirection = z\n\n[run]/' \
    constants/bus-quarter.ini >"$ACC/qcar.ini"
acc_case duf "Duffing omega 0.2-3, NCOL 4: max(x) against omega" omega 'max(x)' duf "20 40" \
    "0.02 0.05 0.1 0.2 0.5" demos/duffing/duffing.ini --set NTST=160 --set DSMAX=0.005 \
    --set NMX=100000 --set CURVE_TOL=0 --set predictor=tangent -- demos/duffing/duffing.ini
acc_case qcar "quarter car 0.5-30 Hz, NCOL 4: max(zs) against freq" freq 'max(zs)' qcar "30 60" \
    "0.1 0.25 0.5 1 2" "$ACC/qcar.ini" --set NTST=200 --set DSMAX=0.02 --set NMX=100000 \
    --set CURVE_TOL=0 --set predictor=tangent -- "$ACC/qcar.ini"
