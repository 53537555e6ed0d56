# demos/bus-damper-degradation/map.sh — the degradation map's functions, sourced by run.sh
# (which sets RC, OUT and DEMO). A map is computed in OUT/map-NAME/ from a model, a second
# parameter Y (eps, or the amplitude) on a grid, and run keys or parameters held fixed:
#   boundaries   the boundary points and intervals at each Y of the grid (map.txt, levels);
#                the one place that says where the LP, PD and TR boundaries come from
#   first_appearance  the value of Y at which each kind of region first appears (tips.txt)
#   map_plot     the PNG
# Fixed settings are given as NAME=VALUE words; every function of one map takes the same ones.

map_sets() { # NAME=VALUE...: the words as --set options
    for kv in "$@"; do printf ' --set %s' "$kv"; done
}

grid_boundaries() { # NAME INI Y FIRST:STEP:LAST NAME=VALUE...: a family of frequency responses,
    #                 one per grid value of Y (ridecont family), and from each member's b- and
    #                 d-file the LP, PD and TR points and the jump, torus and pd intervals
    #                 (map.awk) into OUT/map-NAME/map.txt; the grid values into levels
    gb_name=$1 gb_ini=$2 gb_y=$3 gb_grid=$4
    shift 4
    gb_dir=$OUT/map-$gb_name
    mkdir -p "$gb_dir"
    {
        echo "; the grid of frequency responses of the $gb_name map (written by run.sh)"
        echo "[family]"
        echo "model = $gb_ini"
        echo "$gb_y = $gb_grid"
        for kv in "$@"; do echo "${kv%%=*} = ${kv#*=}"; done
    } > "$gb_dir/family.ini"
    # a finished member is kept by ridecont family: start afresh
    rm -rf "$gb_dir/family"
    "$RC" family "$gb_dir/family.ini" --out "$gb_dir/family" -j "${MAP_JOBS:-2}" --quiet \
        > "$gb_dir/family.log" 2>&1 || {
        echo "run.sh: the $gb_name family did not complete (status in $gb_dir/family/index.csv)" >&2
        return 1
    }
    ycol=$(head -1 "$gb_dir/family/index.csv" | tr ',' '\n' | grep -n "^$gb_y\$" | cut -d: -f1)
    awk -F, -v c="$ycol" 'NR > 1 { print $1, $c }' "$gb_dir/family/index.csv" | sort -k2,2g > "$gb_dir/members"
    : > "$gb_dir/map.txt"
    while read -r m yv; do
        awk -v y="$yv" -f "$DEMO/map.awk" "$gb_dir/family/$m/d.run" "$gb_dir/family/$m/b.run" \
            >> "$gb_dir/map.txt" || return 1
    done < "$gb_dir/members"
    awk '{ printf "%s%s", (NR > 1 ? " " : ""), $2 } END { print "" }' "$gb_dir/members" > "$gb_dir/levels"
}

boundaries() { # NAME INI Y FIRST:STEP:LAST NAME=VALUE...: OUT/map-NAME/map.txt and levels.
    # The boundary source of every map. Today: one-parameter continuations in the frequency at
    # a grid of Y (grid_boundaries). A two-parameter locus of the LP, PD and TR points would
    # replace it by writing the same records (P y TY f; I y KIND lo hi) at the same levels.
    grid_boundaries "$@"
}

presence() { # NAME INI Y YVALUE KIND FLO FHI NAME=VALUE...: a frequency sweep over [FLO, FHI]
    #          at Y = YVALUE; prints the frequency at which KIND is seen (torus: its first TR
    #          point; pd: its first PD point; jump: the mean of its first two LPs), or nothing
    pr_name=$1 pr_ini=$2 pr_y=$3 pr_v=$4 pr_kind=$5 pr_lo=$6 pr_hi=$7
    shift 7
    pr_dir=$OUT/map-$pr_name/bisect
    mkdir -p "$pr_dir"
    # shellcheck disable=SC2046
    "$RC" run "$pr_ini" --out "$pr_dir" --name "$pr_kind-$pr_v" --force --quiet $(map_sets "$@") \
        --set "$pr_y=$pr_v" --set freq="$pr_lo" --set STOP="$pr_hi" --set DSMAX=0.005 \
        > "$pr_dir/$pr_kind-$pr_v.log" 2>&1 || true
    [ -f "$pr_dir/b.$pr_kind-$pr_v" ] || return 0
    # (the branch may leave the band backwards: only points inside it count)
    awk -v k="$pr_kind" -v lo="$pr_lo" -v hi="$pr_hi" '/^#/ || !NF || $5 < lo || $5 > hi { next }
        k == "torus" && $3 == "TR" { print $5; exit }
        k == "pd" && $3 == "PD" { print $5; exit }
        k == "jump" && $3 == "LP" { if (++n == 1) a = $5; else { print (a + $5) / 2; exit } }' \
        "$pr_dir/b.$pr_kind-$pr_v"
}

first_appearance() { # NAME INI Y down|up TOL NAME=VALUE...: OUT/map-NAME/tips.txt
    # For each kind (jump, torus, pd) and band (f below or above 4 Hz: body modes, wheel hop):
    # the grid level nearest to where the kind first appears as Y falls (down: the damper
    # degrading) or rises (up: the amplitude growing), and the grid level just before it
    # (without it); then bisection in Y between the two by frequency sweeps (DSMAX 0.005) over
    # the range of all intervals of the band at the first level (padded by 3 %, at least
    # 0.05 Hz; only points inside it count) until the bracket is
    # at most TOL wide. Line: KIND BAND y_present y_absent y* f* (y*: the bracket's middle;
    # f*: where the sweep at the bracket's present end saw it). A kind already present at the
    # grid's first level (or never) gets no line.
    fa_name=$1 fa_ini=$2 fa_y=$3 fa_dir=$4 fa_tol=$5
    shift 5
    fa_out=$OUT/map-$fa_name
    : > "$fa_out/tips.txt"
    levels=$(cat "$fa_out/levels")
    [ "$fa_dir" = down ] && order=$(echo "$levels" | tr ' ' '\n' | sort -gr) ||
        order=$(echo "$levels" | tr ' ' '\n' | sort -g)
    for kind in jump torus pd; do
        for band in body hop; do
            # the first level (in the order of degradation) with the kind in the band, the one before
            pa=$(awk -v order="$order" -v k="$kind" -v b="$band" '$1 == "I" && $3 == k &&
                    ((b == "body") == (($4 + $5) / 2 < 4)) { seen[$2] = 1 }
                END { n = split(order, o, " ")
                      for (i = 1; i <= n; i++) if (o[i] in seen) { if (i > 1) print o[i - 1], o[i]; exit } }' \
                "$fa_out/map.txt")
            [ -n "$pa" ] || continue
            ya=${pa% *} yp=${pa#* }
            # the sweep covers every interval of the band at that level (of any kind): started
            # inside a region with several responses it could miss the branch that has the kind
            range=$(awk -v y="$yp" -v b="$band" '$1 == "I" && $2 == y &&
                    ((b == "body") == (($4 + $5) / 2 < 4)) { if (lo == "" || $4 < lo) lo = $4; if ($5 > hi) hi = $5 }
                END { p = 0.03 * hi; if (p < 0.05) p = 0.05; printf "%.4f %.4f", lo - p, hi + p }' "$fa_out/map.txt")
            flo=${range% *} fhi=${range#* }
            fp=$(presence "$fa_name" "$fa_ini" "$fa_y" "$yp" "$kind" "$flo" "$fhi" "$@")
            [ -n "$fp" ] || { echo "run.sh: $fa_name: $kind ($band) not seen again at $fa_y = $yp" >&2; continue; }
            a=$ya p=$yp
            while awk -v a="$a" -v p="$p" -v t="$fa_tol" 'BEGIN { d = a - p; exit !(d > t || -d > t) }'; do
                m=$(awk -v a="$a" -v p="$p" 'BEGIN { printf "%.6g", (a + p) / 2 }')
                fm=$(presence "$fa_name" "$fa_ini" "$fa_y" "$m" "$kind" "$flo" "$fhi" "$@")
                if [ -n "$fm" ]; then p=$m fp=$fm; else a=$m; fi
            done
            awk -v k="$kind" -v b="$band" -v yp="$yp" -v ya="$ya" -v a="$a" -v p="$p" -v f="$fp" \
                'BEGIN { printf "%s %s %s %s %.6g %.6g\n", k, b, yp, ya, (a + p) / 2, f }' >> "$fa_out/tips.txt"
        done
    done
}

col() { # FILE NAME: the column number of NAME in the header of a b-file
    grep '^# *BR' "$1" | head -1 | tr -s ' ' '\n' | grep -v '^#$' | grep -n "^$2\$" | cut -d: -f1
}

map_plot() { # NAME Y-LABEL TITLE [LOCUS-B-FILE...]: OUT/map-NAME.png from OUT/map-NAME/
    #          (map.txt, levels, tips.txt): frequency on x, one panel per group of frequencies
    #          (gaps above 2 Hz split them), Y on y; the regions filled, their boundary lines,
    #          the LP, PD and TR points of the grid marked, the first appearances starred and
    #          labelled; the b-files given (fold loci) drawn as black lines (columns freq, Y)
    mp_name=$1 mp_ylabel=$2 mp_title=$3
    shift 3
    mp=$OUT/map-$mp_name
    levels=$(cat "$mp/levels")
    for kind in jump torus pd; do
        for what in poly line; do
            awk -v kind=$kind -v what=$what -v levels="$levels" -v tips="$mp/tips.txt" \
                -f "$DEMO/map-regions.awk" "$mp/map.txt" > "$mp/$what-$kind.dat"
        done
    done
    for ty in LP TR PD; do awk -v t=$ty '$1 == "P" && $3 == t { print $4, $2 }' "$mp/map.txt" > "$mp/points-$ty.dat"; done
    awk '{ print $6, $5, $1, $2 }' "$mp/tips.txt" > "$mp/tips.dat"
    # the levels whose sweep ended at an MX point: a grey box above its end, half a grid step high
    awk -v levels="$levels" 'BEGIN { n = split(levels, L, " ") }
        $1 == "E" { for (i = 1; i <= n; i++) if (L[i] == $2) break
                    h = (i > 1 ? L[i] - L[i - 1] : L[i + 1] - L[i]) / 2
                    printf "%.10g %s %.10g %g\n", ($3 + 1000) / 2, $2, (1000 - $3) / 2, h }' \
        "$mp/map.txt" > "$mp/ended.dat"
    ycol=$(head -1 "$mp/family/index.csv" | tr ',' '\n' | sed -n 2p)
    : > "$mp/loci.dat"
    for b in "$@"; do
        [ -f "$b" ] || continue
        awk -v fc="$(col "$b" freq)" -v yc="$(col "$b" "$ycol")" '/^#/ || !NF { next } { print $fc, $yc }' "$b" >> "$mp/loci.dat"
        echo >> "$mp/loci.dat"
    done
    # the panels: frequency groups of the points and intervals
    panels=$(awk '$1 == "P" { print $4 } $1 == "I" { print $4; print $5 }' "$mp/map.txt" | sort -g |
        awk 'NR == 1 { lo = hi = $1; next } $1 - hi > 2 { out(); lo = $1 } { hi = $1 }
             function out(  p) { p = 0.06 * (hi - lo); if (p < 0.05) p = 0.05; printf "%.3f:%.3f ", lo - p, hi + p }
             END { if (NR) out() }')
    yr=$(echo "$levels" | tr ' ' '\n' | sort -g | awk 'NR == 1 { lo = $1 } { hi = $1 }
        END { p = 0.04 * (hi - lo); printf "%g:%g", lo - p, hi + p }')
    np=$(echo "$panels" | wc -w)
    nonempty() { [ -s "$mp/$1" ] && echo "$1"; }
    {
        echo "# gnuplot script of map-$mp_name.png (written by run.sh)"
        echo "set terminal pngcairo size $((500 + 550 * np)),820 font ',11'"
        echo "set output '../map-$mp_name.png'"
        echo "set multiplot title \"$mp_title\" font ',13'"
        echo "jump = '#3b7dd8'; torus = '#d7301f'; pd = '#1a9850'"
        k=0
        for pr in $panels; do
            echo "set origin $(awk -v k=$k -v n="$np" 'BEGIN { printf "%g", 0.01 + 0.98 * k / n }'),0.17"
            echo "set size $(awk -v n="$np" 'BEGIN { printf "%g", 0.98 / n }'),0.76"
            echo "set xrange [$pr]; set yrange [$yr]"
            echo "set xlabel 'excitation frequency [Hz]'; set ylabel '$mp_ylabel'; set grid; unset key"
            line="plot"
            sep=" "
            f=$(nonempty ended.dat) && line="$line$sep'$f' with boxxyerror fs solid 0.35 noborder lc rgb '#999999'" && sep=", "
            f=$(nonempty poly-jump.dat) && line="$line$sep'$f' with filledcurves closed fs transparent solid 0.30 noborder lc rgb jump" && sep=", "
            f=$(nonempty poly-torus.dat) && line="$line$sep'$f' with filledcurves closed fs transparent pattern 4 noborder lc rgb torus" && sep=", "
            f=$(nonempty poly-pd.dat) && line="$line$sep'$f' with filledcurves closed fs transparent pattern 5 noborder lc rgb pd" && sep=", "
            f=$(nonempty line-jump.dat) && line="$line$sep'$f' with lines lw 2 lc rgb jump" && sep=", "
            f=$(nonempty line-torus.dat) && line="$line$sep'$f' with lines lw 2 lc rgb torus" && sep=", "
            f=$(nonempty line-pd.dat) && line="$line$sep'$f' with lines lw 1.5 lc rgb pd" && sep=", "
            f=$(nonempty loci.dat) && line="$line$sep'$f' with lines lw 1.5 lc rgb 'black'" && sep=", "
            f=$(nonempty points-LP.dat) && line="$line$sep'$f' with points pt 6 ps 0.8 lc rgb '#1f3f7f'" && sep=", "
            f=$(nonempty points-TR.dat) && line="$line$sep'$f' with points pt 8 ps 0.9 lc rgb torus" && sep=", "
            f=$(nonempty points-PD.dat) && line="$line$sep'$f' with points pt 4 ps 0.8 lc rgb pd" && sep=", "
            f=$(nonempty tips.dat) && line="$line$sep'$f' using 1:2 with points pt 3 ps 2.5 lw 2 lc rgb 'black'" &&
                line="$line, '$f' using 1:2:(sprintf('%s %.3g', strcol(3), \$2)) with labels offset 0,1.3 font ',10'"
            [ "$line" = plot ] && line="plot 1e9 notitle"
            echo "$line"
            k=$((k + 1))
        done
        # the legend: a strip below the panels
        echo "set origin 0,0; set size 1,0.15; unset border; unset tics; unset xlabel; unset ylabel; unset grid"
        echo "set lmargin 0; set rmargin 0; set tmargin 0; set bmargin 0"
        echo "set xrange [0:1]; set yrange [0:1]; set key center center horizontal maxrows 3 width 2 samplen 3 reverse Left"
        echo "plot 2 notitle, keyentry with filledcurves fs transparent solid 0.30 lc rgb jump title 'several periodic responses (between the fold curves): a sweep jumps at the edges',\\"
        echo "  keyentry with filledcurves fs transparent pattern 4 lc rgb torus title 'unstable to quasi-periodic motion (inside the TR boundary)',\\"
        echo "  keyentry with filledcurves fs transparent pattern 5 lc rgb pd title 'unstable to period doubling (inside the PD boundary)',\\"
        echo "  keyentry with points pt 6 lc rgb '#1f3f7f' title 'LP of a grid sweep', keyentry with points pt 8 lc rgb torus title 'TR of a grid sweep',\\"
        echo "  keyentry with points pt 4 lc rgb pd title 'PD of a grid sweep', keyentry with points pt 3 ps 2 lw 2 lc rgb 'black' title 'first appearance (bisection)'$( [ -s "$mp/ended.dat" ] && echo ", keyentry with boxes fs solid 0.35 lc rgb '#999999' title 'not computed: the sweep ended (MX)'")$( [ -s "$mp/loci.dat" ] && echo ", keyentry with lines lw 1.5 lc rgb 'black' title 'fold curve (LP locus)'")"
        echo "unset multiplot"
    } > "$mp/map.gp"
    (cd "$mp" && "${RIDECONT_GNUPLOT:-gnuplot}" map.gp) || { echo "run.sh: gnuplot failed on $mp/map.gp" >&2; return 1; }
}
