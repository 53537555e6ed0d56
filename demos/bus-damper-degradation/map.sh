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

locus_covered() { # FILE TY Y F: true when a locus of type TY has a point (its UZ point at the grid
    #             level, or an end) at Y within 1e-3 Hz of F (FILE: "TY y f" of every locus of
    #             its stream followed so far)
    [ -s "$1" ] || return 1
    awk -v t="$2" -v y="$3" -v f="$4" '$1 == t && $2 - y < 1e-9 && y - $2 < 1e-9 && $3 - f < 1e-3 &&
        f - $3 < 1e-3 { hit = 1; exit } END { exit !hit }' "$1"
}

locus_sets() { # TY BAND: the NAME=VALUE words of the loci of type TY in BAND: LOCUS_SETS, then
    #         LOCUS_SETS_TY_BAND (e.g. LOCUS_SETS_PD_body: a finer mesh for one stream only)
    eval "printf '%s %s' \"\${LOCUS_SETS:-}\" \"\${LOCUS_SETS_$1_$2:-}\""
}

locus_retry() { # TY BAND: the NAME=VALUE words of LOCUS_RETRY_TY_BAND (empty: no second run of a
    #          locus that ends at MX)
    eval "printf '%s' \"\${LOCUS_RETRY_$1_$2:-}\""
}

locus_follow() { # INI Y FIRST LAST UZR TY BAND DIR ID SFILE LABEL DS NAME=VALUE...: one direction
    #          of a locus, restarted from LABEL of SFILE with DS, into DIR/{b,s,d}.ID (log DIR/ID.log).
    #          A PD locus that ends at a codimension-two point inside (FIRST, LAST) (a flip-
    #          Neimark-Sacker, 1:2 resonance or fold-flip point: the period-doubling curve goes on
    #          through them) is restarted from that end, the same way on, at most LOCUS_PAST times
    #          (default 0: it ends there): the K-th such run into DIR/{b,s,d}.ID.cK, its rows and
    #          notes appended to DIR/b.ID and d.ID (so the locus is one curve there).
    #          A first run that ends at MX is run once more from LABEL with LOCUS_RETRY_TY_BAND
    #          (NAME=VALUE words, e.g. a finer mesh) after the stream's settings, replacing it.
    lf_ini=$1 lf_y=$2 lf_first=$3 lf_last=$4 lf_uzr=$5 lf_ty=$6 lf_band=$7 lf_dir=$8 lf_id=$9
    shift 9
    lf_s=$1 lf_lab=$2 lf_ds=$3
    shift 3
    lf_k=0 lf_name=$lf_id lf_back= lf_retry=
    : > "$lf_dir/$lf_id.log"
    while :; do
        # shellcheck disable=SC2046,SC2086
        "$RC" run "$lf_ini" --out "$lf_dir" --name "$lf_name" --force --quiet $(map_sets "$@") \
            --from "$lf_s" --restart "$lf_lab" --set parameter="$lf_y" \
            --set free=freq --set DS="$lf_ds" --set DSMAX=0.01 $(map_sets $(locus_sets "$lf_ty" "$lf_band")) \
            $(map_sets $lf_retry) \
            --set NMX=800 --set STOP="$lf_first,$lf_last" --set UZR="$lf_uzr" >> "$lf_dir/$lf_id.log" 2>&1
        [ -f "$lf_dir/b.$lf_name" ] || return 0
        if [ "$lf_k" -eq 0 ] && [ -z "$lf_retry" ] && [ -n "$(locus_retry "$lf_ty" "$lf_band")" ] &&
            [ "$(awk '/^#/ || !NF { next } { t = $3 } END { print t }' "$lf_dir/b.$lf_name")" = MX ]; then
            lf_retry=$(locus_retry "$lf_ty" "$lf_band")
            echo "map.sh: $lf_id ended at MX: followed again with $lf_retry" >> "$lf_dir/$lf_id.log"
            continue
        fi
        # a restart next to a turn in Y (where both ways raise or both lower Y) may go back
        # along the curve (locus_back): it runs again the other way
        if [ "$lf_k" -gt 0 ] && locus_back "$lf_dir/b.$lf_id" "$lf_dir/b.$lf_name"; then
            # (both ways back: the locus ends there)
            [ -z "$lf_back" ] || return 0
            lf_back=1 lf_ds=$(awk -v d="$lf_ds" 'BEGIN { print -d }')
            continue
        fi
        lf_back=
        if [ "$lf_k" -gt 0 ]; then
            grep -v '^#' "$lf_dir/b.$lf_name" >> "$lf_dir/b.$lf_id"
            grep -v '^# ' "$lf_dir/d.$lf_name" >> "$lf_dir/d.$lf_id"
        fi
        lf_k=$((lf_k + 1))
        [ "$lf_ty" = PD ] && [ "$lf_k" -le "${LOCUS_PAST:-0}" ] || return 0
        # the last point: an EP inside the range whose note names a point the PD curve passes
        # through; the restart goes on in the direction of the locus's last five rows in Y
        read -r lf_lab lf_ds <<EOF5
$(awk -v a="$lf_first" -v b="$lf_last" '/^#/ || !NF { next } { n++; Y[n % 5] = $5; t = $3; l = $4; y = $5 }
    END { p = Y[n >= 5 ? (n + 1) % 5 : 1 % 5]
          if (t == "EP" && (y - a) * (y - a) > 1e-18 && (y - b) * (y - b) > 1e-18)
              print l, (y >= p ? 0.005 : -0.005) }' "$lf_dir/b.$lf_id")
EOF5
        [ -n "$lf_lab" ] && grep '^#! point' "$lf_dir/d.$lf_name" | tail -1 |
            grep -q 'EP: \(flip-Neimark-Sacker\|1:2 resonance\|fold-flip\).*the PD locus ends' || return 0
        lf_s=$lf_dir/s.$lf_name lf_name=$lf_id.c$lf_k
    done
}

locus_back() { # B-FILE NEW-B-FILE: true when NEW-B-FILE (a restart from the last point of
    #         B-FILE) goes back along B-FILE: its first step points against B-FILE's way over its
    #         last five rows (five, not the last step: a located end can lie behind the last
    #         step), or its rows 2 to 6 lie within 3e-5 of B-FILE's polyline in (Y, freq) (a
    #         restart just past a turn in Y first steps the right way in Y and then retraces;
    #         bus-full's PD loci: 1.4e-5 and 1.6e-6 on a retrace, 6e-5 to 8e-4 going on)
    awk -v fa="$(col "$1" freq)" -v fb="$(col "$2" freq)" '
        function seg(px, py, ax, ay, bx, by,   dx, dy, t, l) { dx = bx - ax; dy = by - ay
            l = dx * dx + dy * dy; t = (l > 0 ? ((px - ax) * dx + (py - ay) * dy) / l : 0)
            if (t < 0) t = 0; if (t > 1) t = 1
            return sqrt((px - ax - t * dx) ^ 2 + (py - ay - t * dy) ^ 2) }
        FNR == 1 { file++ } /^#/ || !NF { next }
        file == 1 { n1++; X[n1] = $5; G[n1] = $fa; next }
        { n++; if (n == 1) { y0 = $5; f0 = $fb; next } if (n == 2) { y1 = $5; f1 = $fb }
          if (n > 6) exit
          d = 1e9; for (i = 1; i < n1; i++) { e = seg($5, $fb, X[i], G[i], X[i + 1], G[i + 1]); if (e < d) d = e }
          if (d > w) w = d }
        END { if (n1 < 2 || n < 2) exit 1
              k = (n1 >= 5 ? n1 - 4 : 1)
              exit !((y1 - y0) * (X[n1] - X[k]) + (f1 - f0) * (G[n1] - G[k]) < 0 || w < 3e-5) }' "$1" "$2"
}

locus_stream() { # NAME INI Y FIRST LAST UZR TY BAND NAME=VALUE...: the loci of the seeds of type TY
    #            in BAND (body: f < 4 Hz, hop) of OUT/map-NAME's seed grid (members.order, the
    #            levels in the order of degradation), into OUT/map-NAME/loci/ with the IDs
    #            TY{b,h}N, listed in loci-TY-BAND.txt; covered-TY-BAND.pts their UZ points and
    #            ends. A seed that lies on a locus of the stream already followed seeds none; at
    #            most MAP_LOCI (default 30) loci, the points left listed as not-followed. Each
    #            direction is followed by locus_follow (its settings: locus_sets).
    ls_name=$1 ls_ini=$2 ls_y=$3 ls_first=$4 ls_last=$5 ls_uzr=$6 ls_ty=$7 ls_band=$8
    shift 8
    ls_out=$OUT/map-$ls_name
    ls_txt=$ls_out/loci-$ls_ty-$ls_band.txt ls_cov=$ls_out/covered-$ls_ty-$ls_band.pts
    ls_pre=$ls_ty$([ "$ls_band" = body ] && echo b || echo h)
    : > "$ls_txt"
    : > "$ls_cov"
    ls_n=0
    while read -r m yv; do
        # (of a cluster of points of one type within 2e-3 Hz, turns of the branch not resolved
        # by its mesh, the first only)
        awk -v ty="$ls_ty" -v band="$ls_band" '/^#/ || !NF { next } $3 == "LP" || $3 == "TR" || $3 == "PD" {
                for (i = 1; i <= n; i++) if (t[i] == $3 && $5 - f[i] < 2e-3 && f[i] - $5 < 2e-3) next
                n++; t[n] = $3; f[n] = $5
                if ($3 == ty && ($5 < 4) == (band == "body")) print $3, $4, $5 }' \
            "$ls_out/family/$m/b.run" > "$ls_out/seeds-$ls_ty-$ls_band"
        while read -r ty lab f; do
            locus_covered "$ls_cov" "$ty" "$yv" "$f" && continue
            if [ "$ls_n" -ge "${MAP_LOCI:-30}" ]; then
                echo "- $ty $yv $f $m $lab not-followed -" >> "$ls_txt"
                continue
            fi
            ls_n=$((ls_n + 1))
            id=$ls_pre$ls_n
            # the two directions at once (two processes)
            for d in up down; do
                [ $d = up ] && ds=0.005 || ds=-0.005
                rm -f "$ls_out/loci/b.$id-$d"
                # a seed at an end of the range is followed into it only
                awk -v y="$yv" -v e="$([ $d = up ] && echo "$ls_last" || echo "$ls_first")" \
                    'BEGIN { exit !(y - e < 1e-9 && e - y < 1e-9) }' && continue
                locus_follow "$ls_ini" "$ls_y" "$ls_first" "$ls_last" "$ls_uzr" "$ls_ty" "$ls_band" \
                    "$ls_out/loci" "$id-$d" "$ls_out/family/$m/s.run" "$lab" "$ds" "$@" &
            done
            wait
            st=""
            for d in up down; do
                if [ -f "$ls_out/loci/b.$id-$d" ]; then
                    st="$st $(awk '/^#/ || !NF { next } { t = $3 } END { print (t == "" ? "none" : t) }' "$ls_out/loci/b.$id-$d")"
                elif [ -f "$ls_out/loci/$id-$d.log" ]; then st="$st failed"; else st="$st -"; fi
            done
            echo "$id $ty $yv $f $m $lab$st" >> "$ls_txt"
            for d in up down; do
                b=$ls_out/loci/b.$id-$d
                [ -f "$b" ] && awk -v fc="$(col "$b" freq)" -v t="$ty" '/^#/ || !NF { next }
                    $3 == "UZ" || $3 == "EP" { print t, $5, $fc }' "$b" >> "$ls_cov"
            done
        done < "$ls_out/seeds-$ls_ty-$ls_band"
    done < "$ls_out/members.order"
    rm -f "$ls_out/seeds-$ls_ty-$ls_band"
}

locus_boundaries() { # NAME INI Y FIRST:STEP:LAST down|up NAME=VALUE...: the seed grid (every other
    #                level of FIRST:STEP:LAST, grid_boundaries) and from its special points the
    #                two-parameter loci (freq free) of the LP, TR and PD points into
    #                OUT/map-NAME/loci/, listed in loci.txt ("ID TY y f member label status-up
    #                status-down"). One stream (locus_stream) per type and band (body: f < 4 Hz,
    #                wheel hop), the six as parallel processes: a locus of one type cannot pass
    #                through a seed of another. In each the levels are visited in the order of
    #                degradation (down: Y falling); a point that lies on a locus of the stream
    #                already followed (its UZ point at that level within 1e-3 Hz) seeds none,
    #                every other one a locus in both directions from Y = FIRST to LAST (STOP),
    #                with UZ points at every grid level (the cross-check against the sweeps).
    lb_name=$1 lb_ini=$2 lb_y=$3 lb_grid=$4 lb_dir=$5
    shift 5
    lb_first=${lb_grid%%:*} lb_last=${lb_grid##*:} lb_step=${lb_grid#*:}
    lb_step=${lb_step%:*}
    lb_seed=$(awk -v a="$lb_first" -v s="$lb_step" -v b="$lb_last" 'BEGIN { printf "%s:%.10g:%s", a, 2 * s, b }')
    grid_boundaries "$lb_name" "$lb_ini" "$lb_y" "$lb_seed" "$@" || return 1
    lb_out=$OUT/map-$lb_name
    rm -rf "$lb_out/loci" "$lb_out"/loci-*.txt "$lb_out"/covered-*.pts
    mkdir -p "$lb_out/loci"
    # UZ points at every level of the full grid (those of the seed grid: the cross-check)
    lb_uzr=$(awk -v a="$lb_first" -v s="$lb_step" -v b="$lb_last" 'BEGIN {
        for (i = 0; a + i * s <= b + s / 1e6; i++) printf "%s%.10g", (i ? "," : ""), a + i * s }')
    # the start step 0.005 and the largest step (arclength: mostly the frequency and the orbit's
    # change, also in the amp map, where steps of 1/90 and 1/45 of its range took 513 points
    # from 30 to 26 mm and ended at MX). DSMAX 0.01 as for the fold curves of run.sh: with
    # larger steps a fold curve can step over its cusp. LOCUS_SETS (NAME=VALUE words, set by
    # run.sh per map) are set on the loci after the map's own settings: bus-full's loci run
    # with DSMAX 0.05 and the curve control (CURVE_TOL 0.01), a third of the CPU time (README)
    [ "$lb_dir" = down ] && sort -k2,2gr "$lb_out/members" > "$lb_out/members.order" ||
        sort -k2,2g "$lb_out/members" > "$lb_out/members.order"
    for ty in LP TR PD; do
        for band in body hop; do
            locus_stream "$lb_name" "$lb_ini" "$lb_y" "$lb_first" "$lb_last" "$lb_uzr" "$ty" "$band" "$@" &
        done
    done
    wait
    for ty in LP TR PD; do for band in body hop; do cat "$lb_out/loci-$ty-$band.txt"; done; done > "$lb_out/loci.txt"
    for ty in LP TR PD; do for band in body hop; do cat "$lb_out/covered-$ty-$band.pts"; done; done > "$lb_out/covered.pts"
    rm -f "$lb_out"/loci-*.txt "$lb_out"/covered-*.pts
    locus_regions "$lb_name"
    locus_checks "$lb_name"
}

locus_regions() { # NAME: from OUT/map-NAME/loci.txt the map's lines and regions, per kind (LP:
    #             jump, TR: torus, PD: pd): line-KIND.dat the loci in (freq, Y), one block per
    #             direction; poly-KIND.dat each locus as one closed polygon (its down part
    #             reversed, then its up part: closed by the straight line between its two ends);
    #             chord-KIND.dat that closing side, one block of two points per locus, where it
    #             is not a computed boundary (locus_chord)
    lr=$OUT/map-$1
    : > "$lr/locus-mx.dat"
    for kind in jump torus pd; do
        case $kind in jump) ty=LP ;; torus) ty=TR ;; pd) ty=PD ;; esac
        : > "$lr/line-$kind.dat"
        : > "$lr/poly-$kind.dat"
        : > "$lr/chord-$kind.dat"
        for id in $(awk -v t=$ty '$2 == t && $1 != "-" { print $1 }' "$lr/loci.txt"); do
            rm -f "$lr/loci/$id-down.fy" "$lr/loci/$id-up.fy"
            for d in down up; do
                b=$lr/loci/b.$id-$d
                [ -f "$b" ] || continue
                awk -v fc="$(col "$b" freq)" '/^#/ || !NF { next } { print $fc, $5 }' "$b" > "$lr/loci/$id-$d.fy"
                awk -v fc="$(col "$b" freq)" '/^#/ || !NF { next } $3 == "MX" { print $fc, $5 }' "$b" >> "$lr/locus-mx.dat"
                cat "$lr/loci/$id-$d.fy" >> "$lr/line-$kind.dat"
                echo >> "$lr/line-$kind.dat"
            done
            : > "$lr/loci/$id.poly"
            if [ -f "$lr/loci/$id-down.fy" ]; then tac "$lr/loci/$id-down.fy" >> "$lr/loci/$id.poly"; fi
            if [ -f "$lr/loci/$id-up.fy" ]; then cat "$lr/loci/$id-up.fy" >> "$lr/loci/$id.poly"; fi
            cat "$lr/loci/$id.poly" >> "$lr/poly-$kind.dat"
            echo >> "$lr/poly-$kind.dat"
            locus_chord "$lr/loci/$id.poly" "$(cat "$lr/levels")" >> "$lr/chord-$kind.dat"
        done
    done
}

locus_chord() { # POLY LEVELS: the closing side of a locus's polygon (POLY: "f y" lines, the ends
    #           of the locus its first and last) as "f0 y0", "f1 y1" and a blank line, or
    #           nothing when that side is computed: both ends on the same edge of the map's range
    #           (the lowest or the highest of LEVELS, where the loci stop), so the side is the
    #           map's edge. Every other closing side (from an end at MX, at an end not located,
    #           EP?, at a codimension-two point or at NMX, to the other end) is a straight line
    #           that no computation gave.
    awk -v levels="$2" 'BEGIN { n = split(levels, L, " "); lo = hi = L[1]
                                for (i = 2; i <= n; i++) { if (L[i] < lo) lo = L[i]; if (L[i] > hi) hi = L[i] } }
        function at(y, e) { return (y - e) * (y - e) <= 1e-18 * (1 + e * e) }
        NF { if (!m++) { f0 = $1; y0 = $2 } f1 = $1; y1 = $2 }
        END { if (m < 2 || ((at(y0, lo) && at(y1, lo)) || (at(y0, hi) && at(y1, hi)))) exit
              printf "%s %s\n%s %s\n\n", f0, y0, f1, y1 }' "$1"
}

locus_rows() { # NAME TYPES: the rows of the loci of OUT/map-NAME/loci.txt whose TY is one of TYPES
    #        (blank-separated), as "LOCUS-TY Y f TY ID-DIRECTION"
    lw=$OUT/map-$1
    for id in $(awk '$1 != "-" { print $1 }' "$lw/loci.txt"); do
        ty=$(awk -v i="$id" '$1 == i { print $2 }' "$lw/loci.txt")
        for d in up down; do
            b=$lw/loci/b.$id-$d
            [ -f "$b" ] || continue
            awk -v fc="$(col "$b" freq)" -v t="$ty" -v i="$id-$d" -v types=" $2 " '/^#/ || !NF { next }
                index(types, " " $3 " ") { print t, $5, $fc, $3, i }' "$b"
        done
    done
}

locus_checks() { # NAME: OUT/map-NAME/checks.txt, the loci against the sweeps of the seed grid: per
    #            special point of a sweep (LP, TR, PD) the distance in frequency to the nearest
    #            point of a locus of its type at that level ("-" when no locus passes there),
    #            per UZ point of a locus the distance to the nearest sweep point of its type
    lc=$OUT/map-$1
    locus_rows "$1" "UZ EP" | awk '{ print $1, $2, $3, $5 }' > "$lc/loci.pts"
    awk '$1 == "P" { print $3, $2, $4 }' "$lc/map.txt" > "$lc/sweep.pts"
    awk 'function near(t, y, f, A, n,    i, d, m) { m = -1
             for (i = 1; i <= n; i++) if (A[i, 1] == t && A[i, 2] - y < 1e-9 && y - A[i, 2] < 1e-9) {
                 d = A[i, 3] - f; if (d < 0) d = -d; if (m < 0 || d < m) m = d }
             return m }
         FNR == 1 { file++ }
         file == 1 { nl++; L[nl, 1] = $1; L[nl, 2] = $2; L[nl, 3] = $3; Li[nl] = $4; next }
         { ns++; S[ns, 1] = $1; S[ns, 2] = $2; S[ns, 3] = $3 }
         END { print "# sweep|locus TY y f[Hz] distance[Hz] (to the nearest point of the other of its type at y; - none)"
               for (i = 1; i <= ns; i++) { d = near(S[i, 1], S[i, 2], S[i, 3], L, nl)
                   printf "sweep %s %s %.10g %s\n", S[i, 1], S[i, 2], S[i, 3], (d < 0 ? "-" : sprintf("%.3g", d)) }
               for (i = 1; i <= nl; i++) { d = near(L[i, 1], L[i, 2], L[i, 3], S, ns)
                   printf "locus %s %s %.10g %s %s\n", L[i, 1], L[i, 2], L[i, 3], (d < 0 ? "-" : sprintf("%.3g", d)), Li[i] } }' \
        "$lc/loci.pts" "$lc/sweep.pts" > "$lc/checks.txt"
}

boundaries() { # NAME INI Y FIRST:STEP:LAST down|up NAME=VALUE...: OUT/map-NAME/map.txt, levels
    # and source. The boundary source of every map, MAP_SOURCE: loci (the default) follows the
    # LP, TR and PD points of a coarse seed grid as two-parameter loci (locus_boundaries);
    # grid (the cross-check) takes one-parameter continuations in the frequency at every
    # level of FIRST:STEP:LAST and joins their boundary points by straight lines
    # (grid_boundaries). down|up: the direction of degradation (Y falling or rising).
    bd_n=$1
    case ${MAP_SOURCE:-loci} in
    loci) locus_boundaries "$@" ;;
    grid) bd_1=$1 bd_2=$2 bd_3=$3 bd_4=$4
        shift 5
        grid_boundaries "$bd_1" "$bd_2" "$bd_3" "$bd_4" "$@" ;;
    *) echo "run.sh: MAP_SOURCE must be loci or grid, not '$MAP_SOURCE'" >&2; exit 2 ;;
    esac || return 1
    echo "${MAP_SOURCE:-loci}" > "$OUT/map-$bd_n/source"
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
    kind_seen "$pr_kind" "$pr_lo" "$pr_hi" "$pr_dir/b.$pr_kind-$pr_v"
}

locus_firsts() { # NAME down|up: OUT/map-NAME/tips.txt from the loci: for each kind (LP: jump, TR:
    #          torus, PD: pd) and band (f* below or above 4 Hz) the turning points of its loci in
    #          Y (their LP rows, located by the continuation), the largest Y first (down) or the
    #          smallest (up), each with the grid levels either side of it and the locus it lies
    #          on (ID-DIRECTION); of turns within 1e-3 in Y (a zigzag of the locus) only the
    #          first. A kind whose locus reaches the grid's first level (STOP) is there already:
    #          it gives no line. confirm_firsts keeps one line per kind and band.
    lf=$OUT/map-$1
    locus_rows "$1" "LP EP" | awk -v dir="$2" -v levels="$(cat "$lf/levels")" '
        BEGIN { n = split(levels, L, " "); top = (dir == "down" ? L[n] : L[1]) }
        { k = ($1 == "LP" ? "jump" : $1 == "TR" ? "torus" : "pd") " " ($3 < 4 ? "body" : "hop") }
        $4 == "EP" { if ($2 - top < 1e-9 && top - $2 < 1e-9) there[k] = 1; next }
        { m++; K[m] = k; Y[m] = $2; F[m] = $3; I[m] = $5 }
        END { for (i = 1; i <= m; i++) { if (K[i] in there) continue
                  lo = L[1]; hi = L[n]
                  for (j = 1; j <= n; j++) { if (L[j] <= Y[i] && L[j] > lo) lo = L[j]; if (L[j] >= Y[i] && L[j] < hi) hi = L[j] }
                  printf "%s %s %s %.6g %.6g %s\n", K[i], (dir == "down" ? lo : hi), (dir == "down" ? hi : lo), Y[i], F[i], I[i] } }' |
        sort -k1,2 -k5,5g$([ "$2" = down ] && echo r) |
        awk '$1 " " $2 == k && (y - $5 < 1e-3 && $5 - y < 1e-3) { next } { k = $1 " " $2; y = $5; print }' > "$lf/tips.txt"
}

kind_seen() { # KIND LO HI B-FILE...: the frequency at which the branches of the b-files (one
    #         frequency sweep, its two directions) show KIND inside [LO, HI] (torus: a TR point;
    #         pd: a PD point; jump: the mean of two LP points), or nothing
    ks_kind=$1 ks_lo=$2 ks_hi=$3
    shift 3
    for b in "$@"; do [ -f "$b" ] && awk '/^#/ || !NF { next } { print $3, $5 }' "$b"; done |
        awk -v k="$ks_kind" -v lo="$ks_lo" -v hi="$ks_hi" '$2 < lo || $2 > hi { next }
            k == "torus" && $1 == "TR" { print $2; exit }
            k == "pd" && $1 == "PD" { print $2; exit }
            k == "jump" && $1 == "LP" { if (++n == 1) a = $2; else { print (a + $2) / 2; exit } }'
}

locus_point() { # DIR ID Y* F*: of locus ID (an LP or PD locus) in DIR/{b,s}.ID and its
    #         continuations DIR/{b,s}.ID.cK (locus_follow), the labelled point nearest (Y*, F*):
    #         prints its s-file and label (a restart from it without `free` continues an
    #         ordinary branch from the point's orbit); false when none
    lo_best=$(for b in "$1/b.$2" "$1/b.$2".c*; do
        [ -f "$b" ] && [ -f "$1/s.${b#"$1"/b.}" ] || continue
        awk -v f="$b" -v y="$3" -v g="$4" -v fc="$(col "$b" freq)" '/^#/ || !NF { next } $2 == 1 && r++ { exit } $4 != 0 {
            printf "%.12g %s %s\n", ($5 - y) ^ 2 + ($fc - g) ^ 2, f, $4 }' "$b"
    done | sort -g | head -1)
    [ -n "$lo_best" ] || return 1
    set -- "$1" $lo_best
    echo "$1/s.${3#"$1"/b.} $4"
}

sheet_sweeps() { # NAME INI KIND FLO FHI SFILE LABEL TAG NAME=VALUE...: from the labelled point
    #           LABEL of SFILE, frequency sweeps over [FLO, FHI] in both directions (DSMAX
    #           0.005, each to its second point of the kind's type at most, 600 steps: an isola
    #           is a closed branch) into OUT/map-NAME/confirm/TAG-{up,down}; prints where they
    #           show KIND (kind_seen), or nothing
    ss_name=$1 ss_ini=$2 ss_kind=$3 ss_lo=$4 ss_hi=$5 ss_s=$6 ss_lab=$7 ss_tag=$8
    shift 8
    ss_dir=$OUT/map-$ss_name/confirm
    for d in up down; do
        # shellcheck disable=SC2046
        "$RC" run "$ss_ini" --out "$ss_dir" --name "$ss_tag-$d" --force --quiet $(map_sets "$@") \
            --from "$ss_s" --restart "$ss_lab" --set parameter=freq \
            --set DS="$([ $d = up ] && echo 0.001 || echo -0.001)" --set DSMAX=0.005 --set NMX=600 \
            --set STOP="$ss_lo,$ss_hi,$(kind_type "$ss_kind")2" > "$ss_dir/$ss_tag-$d.log" 2>&1 || true
    done
    kind_seen "$ss_kind" "$ss_lo" "$ss_hi" "$ss_dir/b.$ss_tag-up" "$ss_dir/b.$ss_tag-down"
}

kind_type() { # KIND: the point type of a kind of region (torus: TR, pd: PD, jump: LP)
    case $1 in torus) echo TR ;; pd) echo PD ;; *) echo LP ;; esac
}

confirm_turn() { # NAME INI Y KIND Y* F* PAST BEFORE LOCUS NAME=VALUE...: checks one turn of a
    #          locus (ID-DIRECTION LOCUS, seeded by the point LABEL of member M's sweep at
    #          Y = Y_s, loci.txt) by one-parameter continuations on the locus's own sheet of
    #          responses (a sweep started afresh near F* can lie on another one), in
    #          OUT/map-NAME/confirm/: (A) from the seed along its sweep in the frequency to F*,
    #          the first two UZ points in each direction; (B) from each, in Y at fixed F*, UZ
    #          points at PAST and BEFORE (Y* -+ DELTA), until one shows the kind's point type
    #          (TR, PD, LP) within 4 DELTA of Y*: there the line F = F* crosses the locus, on its
    #          sheet (none: the first B that reaches PAST and BEFORE, or PAST and turns back
    #          in Y within 4 DELTA of Y*); (A') when no B ran (A found no UZ), B both ways from
    #          the locus's own orbit at its labelled point nearest the turn (locus_point; LP
    #          and PD loci); (C) from that branch's
    #          first UZ at PAST and at BEFORE frequency sweeps over
    #          F* +- 3 % (sheet_sweeps). Prints "Y_line f_past f_before": Y_line the value of Y
    #          at which that B shows the type ("-": no B did), f_* where the sweeps from PAST and
    #          BEFORE show the kind ("-": not; "x": not run, no such B or it did not reach there;
    #          f_before "end": B turned back in Y within 4 DELTA of Y* before BEFORE, the sheet
    #          that carries the kind ends there: the kind is absent before Y* on it)
    ct_name=$1 ct_ini=$2 ct_y=$3 ct_kind=$4 ct_ys=$5 ct_fs=$6 ct_past=$7 ct_before=$8 ct_id=$9
    shift 9
    ct=$OUT/map-$ct_name
    mkdir -p "$ct/confirm"
    ct_tag=$ct_kind-$ct_ys
    read -r ct_y0 ct_f0 ct_m ct_lab <<EOF3
$(awk -v i="${ct_id%-*}" '$1 == i { print $3, $4, $5, $6 }' "$ct/loci.txt")
EOF3
    ct_ty=$(kind_type "$ct_kind")
    ct_lo=$(awk -v f="$ct_fs" -v g="$ct_f0" 'BEGIN { if (g < f) f = g; printf "%.6g", 0.97 * f }')
    ct_hi=$(awk -v f="$ct_fs" -v g="$ct_f0" 'BEGIN { if (g > f) f = g; printf "%.6g", 1.03 * f }')
    # the range of B: from Y_s to beyond BEFORE; its first step a twelfth of 4 DELTA
    read -r ct_ylo ct_yhi ct_ds <<EOF3
$(awk -v a="$ct_y0" -v b="$ct_ys" -v p="$ct_past" -v q="$ct_before" 'BEGIN {
    lo = a; hi = a; if (b < lo) lo = b; if (b > hi) hi = b
    d = 2 * (q - p); if (d < 0) d = -d
    printf "%.6g %.6g %.3g", lo - d, hi + d, (b > a ? 1 : -1) * d / 12 }')
EOF3
    ct_b="" ct_line="" ct_fb=""
    for d in down up; do
        # (A) the seed's sweep to F*
        # shellcheck disable=SC2046
        "$RC" run "$ct_ini" --out "$ct/confirm" --name "$ct_tag-A$d" --force --quiet $(map_sets "$@") \
            --from "$ct/family/$ct_m/s.run" --restart "$ct_lab" --set parameter=freq \
            --set DS="$([ $d = up ] && echo 0.001 || echo -0.001)" --set DSMAX=0.005 --set NMX=800 \
            --set UZR="$ct_fs" --set STOP="$ct_lo,$ct_hi,UZ2" > "$ct/confirm/$ct_tag-A$d.log" 2>&1 || true
        for a in $(awk '/^#/ || !NF { next } $3 == "UZ" { print $4 }' "$ct/confirm/b.$ct_tag-A$d" 2>/dev/null); do
            # (B) in Y at fixed F*
            # shellcheck disable=SC2046
            "$RC" run "$ct_ini" --out "$ct/confirm" --name "$ct_tag-B$d$a" --force --quiet $(map_sets "$@") \
                --from "$ct/confirm/s.$ct_tag-A$d" --restart "$a" --set parameter="$ct_y" \
                --set DS="$ct_ds" --set DSMAX=0.02 --set NMX=800 --set UZR="$ct_past,$ct_before" \
                --set STOP="$ct_ylo,$ct_yhi" > "$ct/confirm/$ct_tag-B$d$a.log" 2>&1 || true
            ct_line=$(awk -v t="$ct_ty" -v y="$ct_ys" -v p="$ct_past" -v q="$ct_before" '
                /^#/ || !NF || $2 == 1 { next }
                $3 == t { d = $5 - y; e = 2 * (q - p); if (d < 0) d = -d; if (e < 0) e = -e
                          if (d <= e) { print $5; exit } }' "$ct/confirm/b.$ct_tag-B$d$a" 2>/dev/null)
            [ -n "$ct_line" ] && ct_b=$ct_tag-B$d$a && break 2
            # (a line through a cusp touches the fold curve only there: the first B that
            # reaches PAST and BEFORE is taken when none crosses the locus; or one that reaches
            # PAST and turns back in Y within 4 DELTA of Y*, where the locus ends on the sheet's
            # fold)
            [ -n "$ct_fb" ] || [ "$(awk -v p="$ct_past" -v q="$ct_before" -v y="$ct_ys" '/^#/ || !NF { next }
                function near(a, b) { return (a - b) * (a - b) <= (1e-9 * b) * (1e-9 * b) + 1e-24 }
                $3 == "UZ" && near($5, p) { s1 = 1 } $3 == "UZ" && near($5, q) { s2 = 1 }
                $3 == "LP" && (($5 - y) * ($5 - y) <= 4 * (q - p) * (q - p)) { t = 1 }
                END { print (s1 && (s2 || t)) ? 2 : 0 }' \
                "$ct/confirm/b.$ct_tag-B$d$a" 2>/dev/null)" != 2 ] || ct_fb=$ct_tag-B$d$a
        done
    done
    [ -n "$ct_b" ] || ct_b=$ct_fb
    # (A') no B from the seed's sweep (it can end, at MX, before F*: bus-full's PD locus
    # through a 1:2 resonance, whose tip lies on the large response): B from the locus's own orbit at its labelled point nearest
    # the turn (an LP or PD locus: locus_point; the restart from the locus's block takes its
    # orbit), on the locus's sheet by construction, both ways in Y (BLu, BLd); its first point
    # is the line's crossing (Y_line: the point's Y)
    ct_bs=$ct_b
    if [ -z "$ct_b" ] && [ "$ct_ty" != TR ] &&
        ct_pt=$(locus_point "$ct/loci" "$ct_id" "$ct_ys" "$ct_fs"); then
        ct_ls=${ct_pt% *} ct_lab=${ct_pt##* }
        ct_bs=
        # the way towards PAST first: (C) takes PAST's first UZ from it, before any turn in Y
        # shellcheck disable=SC2013
        for w in $(awk -v p="$ct_past" -v y="$ct_ys" 'BEGIN { print (p < y ? "d u" : "u d") }'); do
            # shellcheck disable=SC2046
            "$RC" run "$ct_ini" --out "$ct/confirm" --name "$ct_tag-BL$w" --force --quiet $(map_sets "$@") \
                --from "$ct_ls" --restart "$ct_lab" --set parameter="$ct_y" \
                --set DS="$(awk -v d="$ct_ds" -v w="$w" 'BEGIN { if (d < 0) d = -d; print (w == "u" ? d : -d) }')" \
                --set DSMAX=0.02 --set NMX=800 --set UZR="$ct_past,$ct_before" --set STOP="$ct_ylo,$ct_yhi" \
                > "$ct/confirm/$ct_tag-BL$w.log" 2>&1 || true
            [ -f "$ct/confirm/b.$ct_tag-BL$w" ] && ct_bs="$ct_bs $ct_tag-BL$w"
        done
        [ -n "$ct_bs" ] && ct_b=${ct_bs# } && ct_b=${ct_b%% *} &&
            ct_line=$(awk '/^#/ || !NF { next } { print $5; exit }' "$ct/confirm/b.$ct_b")
    fi
    [ -n "$ct_b" ] || { echo "- x x"; return 0; }
    ct_out=${ct_line:--}
    # (C) the sweeps from the first UZ at PAST and the first at BEFORE on that branch (on one
    # of the two of A')
    for v in "$ct_past" "$ct_before"; do
        lab="" ct_b=
        for b in $ct_bs; do
            lab=$(awk -v v="$v" '/^#/ || !NF { next } $3 == "UZ" { d = $5 - v; if (d < 0) d = -d
                if (d <= 1e-9 * (v < 0 ? -v : v) + 1e-12) { print $4; exit } }' "$ct/confirm/b.$b")
            [ -n "$lab" ] && ct_b=$b && break
        done
        if [ -z "$lab" ]; then
            # B turned back in Y (an LP of B) near Y* without reaching V: its sheet ends there
            [ "$v" = "$ct_before" ] && for b in $ct_bs; do cat "$ct/confirm/b.$b"; done |
                awk -v y="$ct_ys" -v p="$ct_past" -v q="$ct_before" '
                /^#/ || !NF { next } $3 == "LP" { d = $5 - y; e = 2 * (q - p); if (d < 0) d = -d
                if (e < 0) e = -e; if (d <= e) f = 1 } END { exit !f }' &&
                ct_out="$ct_out end" && continue
            ct_out="$ct_out x"
            continue
        fi
        fsn=$(sheet_sweeps "$ct_name" "$ct_ini" "$ct_kind" "$ct_lo" "$ct_hi" "$ct/confirm/s.$ct_b" "$lab" "$ct_tag-C$v" "$@")
        ct_out="$ct_out ${fsn:--}"
    done
    echo "$ct_out"
}

confirm_kind() { # NAME INI Y KIND BAND SIGN DELTA NAME=VALUE...: of the candidates of KIND and BAND
    #          in OUT/map-NAME/tips.txt the first confirmed by confirm_turn with PAST and BEFORE at
    #          DELTA either side of it (SIGN -1: past is below), at most MAP_TRIES (default 3);
    #          where that fails, by two sweeps started afresh (presence) at PAST and BEFORE;
    #          the runs get NAME=VALUE... and then CONFIRM_SETS_BAND;
    #          prints its line with the columns f_past f_before confirmed Y_line LOCUS HOW
    #          (confirmed 1: the kind seen from PAST, not from BEFORE; HOW: sheet or fresh), or
    #          the first candidate's with 0 and HOW "-"
    ck_name=$1 ck_ini=$2 ck_y=$3 ck_kind=$4 ck_band=$5 ck_sg=$6 ck_d=$7
    shift 7
    # the band's own settings last (CONFIRM_SETS_body, CONFIRM_SETS_hop: NAME=VALUE words, e.g.
    # the finer mesh its loci ran on)
    # shellcheck disable=SC2046
    set -- "$@" $(eval "printf '%s' \"\${CONFIRM_SETS_$ck_band:-}\"")
    ck_first="" ck_tries=0
    while read -r ya yb ys fs id; do
        [ "$ck_tries" -lt "${MAP_TRIES:-3}" ] || break
        ck_tries=$((ck_tries + 1))
        past=$(awk -v y="$ys" -v d="$ck_d" -v s="$ck_sg" 'BEGIN { printf "%.6g", y + s * d }')
        before=$(awk -v y="$ys" -v d="$ck_d" -v s="$ck_sg" 'BEGIN { printf "%.6g", y - s * d }')
        read -r yl fp fb <<EOF4
$(confirm_turn "$ck_name" "$ck_ini" "$ck_y" "$ck_kind" "$ys" "$fs" "$past" "$before" "$id" "$@")
EOF4
        ok=$(awk -v p="$fp" -v b="$fb" 'BEGIN { print (p != "-" && p != "x" && (b == "-" || b == "end")) ? 1 : 0 }')
        how=sheet
        if [ "$ok" = 0 ]; then
            # not confirmed on the locus's sheet (or that sheet not found): two sweeps started
            # afresh at 0.97 f*, the previous version's check (a kind not seen before the turn
            # there may still lie on another sheet: weaker)
            flo=$(awk -v f="$fs" 'BEGIN { printf "%.4f", 0.97 * f }')
            fhi=$(awk -v f="$fs" 'BEGIN { printf "%.4f", 1.03 * f }')
            fp2=$(presence "$ck_name" "$ck_ini" "$ck_y" "$past" "$ck_kind" "$flo" "$fhi" "$@")
            fb2=$(presence "$ck_name" "$ck_ini" "$ck_y" "$before" "$ck_kind" "$flo" "$fhi" "$@")
            [ -n "$fp2" ] && [ -z "$fb2" ] && ok=1 how=fresh fp=$fp2 fb=-
        fi
        line="$ck_kind $ck_band $ya $yb $ys $fs $fp $fb"
        [ -n "$ck_first" ] || ck_first="$line $ok $yl $id -"
        if [ "$ok" = 1 ]; then ck_first="$line 1 $yl $id $how"; break; fi
    done <<EOF2
$(awk -v k="$ck_kind" -v b="$ck_band" '$1 == k && $2 == b { print $3, $4, $5, $6, $7 }' "$OUT/map-$ck_name/tips.txt")
EOF2
    echo "$ck_first"
}

confirm_firsts() { # NAME INI Y down|up DELTA NAME=VALUE...: OUT/map-NAME/tips.txt, one line per kind
    #            and band of the candidates (locus_firsts): confirm_kind's, "KIND BAND y_present
    #            y_absent y* f* f_past f_before confirmed Y_line LOCUS HOW" (past: the degraded side,
    #            below in eps, above in amp). The kinds and bands run as parallel processes.
    cf_name=$1 cf_ini=$2 cf_y=$3 cf_dir=$4 cf_d=$5
    shift 5
    cf=$OUT/map-$cf_name
    rm -rf "$cf/confirm" "$cf"/tips-*.part
    mkdir -p "$cf/confirm"
    [ "$cf_dir" = down ] && sg=-1 || sg=1
    for kb in $(awk '{ print $1 "/" $2 }' "$cf/tips.txt" | uniq); do
        confirm_kind "$cf_name" "$cf_ini" "$cf_y" "${kb%/*}" "${kb#*/}" "$sg" "$cf_d" "$@" \
            > "$cf/tips-${kb%/*}-${kb#*/}.part" &
    done
    wait
    for kb in $(awk '{ print $1 "/" $2 }' "$cf/tips.txt" | uniq); do cat "$cf/tips-${kb%/*}-${kb#*/}.part"; done > "$cf/tips-check.txt"
    rm -f "$cf"/tips-*.part
    mv "$cf/tips-check.txt" "$cf/tips.txt"
}

first_appearance() { # NAME INI Y down|up TOL NAME=VALUE...: OUT/map-NAME/tips.txt
    # From the loci (source loci: locus_firsts, each checked by confirm_firsts at 1.5 TOL either
    # side) or, for the grid source, by bisection:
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
    if [ "$(cat "$fa_out/source")" = loci ]; then
        locus_firsts "$fa_name" "$fa_dir"
        confirm_firsts "$fa_name" "$fa_ini" "$fa_y" "$fa_dir" \
            "$(awk -v t="$fa_tol" 'BEGIN { printf "%.3g", 1.5 * t }')" "$@"
        return
    fi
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
    src=$(cat "$mp/source")
    [ "$src" = grid ] && rm -f "$mp/locus-mx.dat" "$mp"/chord-*.dat
    # the grid source: the regions from the grid's intervals (the loci's are written by locus_regions)
    [ "$src" = grid ] && for kind in jump torus pd; do
        for what in poly line; do
            awk -v kind=$kind -v what=$what -v levels="$levels" -v tips="$mp/tips.txt" \
                -f "$DEMO/map-regions.awk" "$mp/map.txt" > "$mp/$what-$kind.dat"
        done
    done
    if [ "$src" = grid ]; then
        lt_jump="between the fold curves" lt_torus="inside the TR boundary" lt_pd="inside the PD boundary"
        lt_mark="of a grid sweep" lt_tip="first appearance (bisection)"
    else
        lt_jump="inside the LP locus" lt_torus="inside the TR locus" lt_pd="inside the PD locus"
        lt_mark="of a seed sweep" lt_tip="first appearance (turn of a locus; ?: not confirmed)"
    fi
    for ty in LP TR PD; do awk -v t=$ty '$1 == "P" && $3 == t { print $4, $2 }' "$mp/map.txt" > "$mp/points-$ty.dat"; done
    # (a first appearance its check sweeps did not confirm is labelled with a question mark)
    awk '{ print $6, $5, $1 (NF >= 9 && $9 == 0 ? "?" : ""), $2 }' "$mp/tips.txt" > "$mp/tips.dat"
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
    panels=$( { awk '$1 == "P" { print $4 } $1 == "I" { print $4; print $5 }' "$mp/map.txt"
        [ "$src" = loci ] && cat "$mp"/line-*.dat | awk 'NF { print $1 }'; } | sort -g |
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
            # the polygons' closing sides that no computation gave: thin, dotted, in the legend
            for kind in jump torus pd; do
                f=$(nonempty chord-$kind.dat) && line="$line$sep'$f' with lines dt 3 lw 1.5 lc rgb 'black'" && sep=", "
            done
            f=$(nonempty points-LP.dat) && line="$line$sep'$f' with points pt 6 ps 0.8 lc rgb '#1f3f7f'" && sep=", "
            f=$(nonempty points-TR.dat) && line="$line$sep'$f' with points pt 8 ps 0.9 lc rgb torus" && sep=", "
            f=$(nonempty points-PD.dat) && line="$line$sep'$f' with points pt 4 ps 0.8 lc rgb pd" && sep=", "
            f=$(nonempty locus-mx.dat) && line="$line$sep'$f' with points pt 2 ps 1.2 lw 1.5 lc rgb 'black'" && sep=", "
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
        echo "plot 2 notitle, keyentry with filledcurves fs transparent solid 0.30 lc rgb jump title 'several periodic responses ($lt_jump): a sweep jumps at the edges',\\"
        echo "  keyentry with filledcurves fs transparent pattern 4 lc rgb torus title 'unstable to quasi-periodic motion ($lt_torus)',\\"
        echo "  keyentry with filledcurves fs transparent pattern 5 lc rgb pd title 'unstable to period doubling ($lt_pd)',\\"
        echo "  keyentry with points pt 6 lc rgb '#1f3f7f' title 'LP $lt_mark', keyentry with points pt 8 lc rgb torus title 'TR $lt_mark',\\"
        echo "  keyentry with points pt 4 lc rgb pd title 'PD $lt_mark', keyentry with points pt 3 ps 2 lw 2 lc rgb 'black' title '$lt_tip'$( [ -s "$mp/ended.dat" ] && echo ", keyentry with boxes fs solid 0.35 lc rgb '#999999' title 'not computed: the sweep ended (MX)'")$( [ -s "$mp/loci.dat" ] && echo ", keyentry with lines lw 1.5 lc rgb 'black' title 'fold curve (LP locus)'")$( [ -s "$mp/locus-mx.dat" ] && echo ", keyentry with points pt 2 ps 1.2 lw 1.5 lc rgb 'black' title 'a locus ends: no convergence (MX)'")$(cat "$mp"/chord-*.dat 2>/dev/null | grep -q . && echo ", keyentry with lines dt 3 lw 1.5 lc rgb 'black' title 'not computed: straight side closing a region (between the ends of a locus)'")"
        echo "unset multiplot"
    } > "$mp/map.gp"
    (cd "$mp" && "${RIDECONT_GNUPLOT:-gnuplot}" map.gp) || { echo "run.sh: gnuplot failed on $mp/map.gp" >&2; return 1; }
}
