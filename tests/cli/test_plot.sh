#!/bin/sh
# `ridecont plot` on the Duffing demo: images, scripts, defaults, and the error paths.
. "$(dirname "$0")/lib.sh"
DEMO=demos/duffing/duffing.ini
# the C system of the demo is compiled against the source tree's header
export RIDECONT_INCLUDE="${RIDECONT_INCLUDE:-$(pwd)/src}"

expect_exit "run duffing" 0 "" "$RC" run "$DEMO" --out "$TMP/a" --quiet
B="$TMP/a/b.duffing"
S="$TMP/a/s.duffing"
png_ok() { # NAME FILE: PNG signature, a non-trivial size
    sig=$(od -An -tx1 -N8 "$2" 2>/dev/null | tr -d ' \n')
    size=$(wc -c < "$2" 2>/dev/null || echo 0)
    if [ "$sig" = 89504e470d0a1a0a ] && [ "$size" -gt 10000 ]; then ok "$1"; else notok "$1" "signature $sig, $size bytes"; fi
}

# a branch: PNG by default beside the b-file, or -o with png/svg/pdf
expect_exit "plot branch" 0 "wrote $B.png" "$RC" plot "$B"
png_ok "default PNG" "$B.png"
expect_exit "plot -o png" 0 "" "$RC" plot "$B" -o "$TMP/f.png" --y "MAX(X)" --x omega --title "Duffing" --quiet
png_ok "PNG" "$TMP/f.png"
expect_exit "plot -o svg" 0 "" "$RC" plot "$B" -o "$TMP/f.svg" --quiet
grep -q '<svg' "$TMP/f.svg" && ok "SVG" || notok "SVG" "no <svg"
expect_exit "plot -o pdf" 0 "" "$RC" plot "$B" -o "$TMP/f.pdf" --size 1200x800 --quiet
[ "$(head -c 5 "$TMP/f.pdf")" = "%PDF-" ] && ok "PDF" || notok "PDF" "no %PDF- header"
# two files on one plot
cp "$B" "$TMP/b.copy"
expect_exit "two files" 0 "" "$RC" plot "$B" "$TMP/b.copy" --y 9 -o "$TMP/two.png" --quiet
png_ok "two files PNG" "$TMP/two.png"

# --script: a self-contained script that gnuplot runs on its own
expect_exit "script" 0 "run: gnuplot" "$RC" plot "$B" --script "$TMP/p.gp" -o "$TMP/s.png"
[ -e "$TMP/s.png" ] && notok "script only" "the image was made" || ok "script only"
grep -q "^set xlabel 'omega'$" "$TMP/p.gp" && ok "script x label" || notok "script x label" "$(grep xlabel "$TMP/p.gp")"
grep -q "^set title 'forced Duffing oscillator'$" "$TMP/p.gp" && ok "script title" || notok "script title" "$(grep title "$TMP/p.gp" | head -1)"
nlp=$(grep -c ' "LP [0-9]*"$' "$TMP/p.gp")
[ "$nlp" -eq 2 ] && ok "two LP labels" || notok "two LP labels" "$nlp"
(cd "$TMP" && mkdir -p elsewhere && cd elsewhere && gnuplot ../p.gp) && png_ok "gnuplot runs the script" "$TMP/s.png"

# a solution: the time history at a label
expect_exit "plot solution" 0 "wrote $S.4.png" "$RC" plot "$S" --label 4
png_ok "solution PNG" "$S.4.png"
expect_exit "phase portrait" 0 "" "$RC" plot "$S" --label 2 --label 6 --x x --y v -o "$TMP/phase.png" --quiet
png_ok "phase portrait PNG" "$TMP/phase.png"
# labels of two files (FILE:N picks a label of that file alone): the legend names each file,
# an unstable orbit is dashed
expect_exit "run duffing again" 0 "" "$RC" run "$DEMO" --out "$TMP/b" --quiet --set F=0.3
expect_exit "two s-files" 0 "" "$RC" plot "$S:2" "$TMP/b/s.duffing:4" --script "$TMP/two.gp" --quiet
grep -q "title 'x, $TMP/a/s.duffing label 2'" "$TMP/two.gp" && grep -q "title 'x, $TMP/b/s.duffing label 4'" "$TMP/two.gp" &&
    ok "legend names the files" || notok "legend names the files" "$(grep title "$TMP/two.gp")"
grep -q '^plot \$S1 using 1:2 with lines lw 2 lc rgb .* dt 1 ' "$TMP/two.gp" &&
    grep -q '^     \$S2 using 1:2 with lines lw 2 lc rgb .* dt 2 ' "$TMP/two.gp" &&
    ok "unstable orbit dashed" || notok "unstable orbit dashed" "$(grep '\$S[12] using' "$TMP/two.gp")"
grep -q "labels 2 (UZ, stable), 4 (UZ, unstable)'" "$TMP/two.gp" && ok "title lists both" ||
    notok "title lists both" "$(grep 'set title' "$TMP/two.gp")"
expect_exit "FILE:N, no such label" 2 "no label 42" "$RC" plot "$S:42"

# errors: one line, exit 2 for bad input, 1 when gnuplot is missing or fails
expect_exit "no file" 2 "no file" "$RC" plot
expect_exit "missing file" 2 "cannot open $TMP/none" "$RC" plot "$TMP/none"
expect_exit "unknown column" 2 "no column 'wrms(seat)' (columns: BR PT TY LAB omega" "$RC" plot "$B" --y "wrms(seat)"
expect_exit "column number" 2 "no column '99'" "$RC" plot "$B" --x 99
expect_exit "bad extension" 2 "unsupported image type '.jpg' (use .png, .svg or .pdf)" "$RC" plot "$B" -o "$TMP/f.jpg"
expect_exit "no extension" 2 "unsupported image type" "$RC" plot "$B" -o "$TMP/plot"
expect_exit "no such label" 2 "no label 99 (labels: 1 2 3 4 5 6 7)" "$RC" plot "$S" --label 99
expect_exit "bad label" 2 "expected a label number (1 to 2147483647)" "$RC" plot "$S" --label x
expect_exit "s-file without label" 2 "is a solution file: give --label N (labels: 1 EP, 2 UZ" "$RC" plot "$S"
expect_exit "unknown output" 2 "no output or state 'y'" "$RC" plot "$S" --label 2 --y y
expect_exit "label on a b-file" 2 "b.duffing:1: expected a '#@ label=' line (is it a ridecont s-file?)" "$RC" plot "$B" --label 1
expect_exit "unknown option" 2 "unknown option '--bogus'" "$RC" plot "$B" --bogus
expect_exit "option without value" 2 "needs a value" "$RC" plot "$B" --y
expect_exit "bad size" 2 "each side must be" "$RC" plot "$B" --size 10x10 -o "$TMP/z.png"
expect_exit "not a b-file" 2 "data before the column header" "$RC" plot demos/duffing/duffing.ini -o "$TMP/z.png"
expect_exit "gnuplot missing" 1 "gnuplot: not found; plotting needs gnuplot" env PATH=/nonexistent "$RC" plot "$B" -o "$TMP/z.png"
expect_exit "RIDECONT_GNUPLOT missing" 1 "/nonexistent/gp: not found" env RIDECONT_GNUPLOT=/nonexistent/gp "$RC" plot "$B" -o "$TMP/z.png"
expect_exit "gnuplot fails" 1 "gnuplot failed (exit 1)" env RIDECONT_GNUPLOT=false "$RC" plot "$B" -o "$TMP/z.png"
[ -e "$TMP/z.png" ] && notok "no image on errors" "$TMP/z.png exists" || ok "no image on errors"
n=$("$RC" plot "$B" --y nope 2>&1 | wc -l)
[ "$n" -eq 1 ] && ok "one-line message" || notok "one-line message" "$n lines"
# axis options: ranges, log scales, dB, reference lines, legend names, one branch
expect_exit "append a branch" 0 "" "$RC" run "$DEMO" --out "$TMP/a" --quiet --restart 3 \
    --set parameter=F --set fold=omega --set STOP=0.01,0.5 --set DS=-0.01
expect_exit "axis options" 0 "" "$RC" plot "$B" --branch 1 --xrange 0.5:2.5 --yrange 0.05:3 --logy \
    --ref "0.315=a little uncomfortable" --ref 2 --legend "Duffing, F = 0.5" --script "$TMP/ax.gp" -o "$TMP/ax.png" --quiet
g="$TMP/ax.gp"
grep -qx "set xrange \[0.5:2.5\]" "$g" && grep -qx "set yrange \[0.05:3\]" "$g" && ok "ranges" ||
    notok "ranges" "$(grep range "$g")"
grep -qx "set logscale y" "$g" && ! grep -q "logscale x" "$g" && ok "log y only" || notok "log y only" "$(grep logscale "$g")"
grep -qx "set format y '%g'" "$g" && ok "log y: decades as 1, 0.1" || notok "log y format" "$(grep 'format' "$g")"
[ "$(grep -c '^set arrow from graph 0, first ' "$g")" -eq 2 ] && ok "two reference lines" ||
    notok "two reference lines" "$(grep arrow "$g")"
grep -q "^set label 'a little uncomfortable' at graph 0.01, first 0.315 " "$g" && ok "reference label" ||
    notok "reference label" "$(grep '^set label' "$g")"
[ "$(grep -c '^set label' "$g")" -eq 1 ] && ok "unlabelled reference line" || notok "unlabelled reference line" "$(grep '^set label' "$g")"
grep -q "title 'Duffing, F = 0.5'" "$g" && ok "legend name" || notok "legend name" "$(grep title "$g" | tail -2)"
grep -q '^\$F1_B2' "$g" && notok "--branch 1 only" "branch 2 drawn" || ok "--branch 1 only"
(cd "$TMP" && gnuplot ax.gp) && png_ok "gnuplot runs the axis options" "$TMP/ax.png"
"$RC" plot "$B" --branch 2 --script "$TMP/b2.gp" -o "$TMP/b2.png" --quiet
grep -qx "set xlabel 'F'" "$TMP/b2.gp" && ! grep -q '^\$F1_B1' "$TMP/b2.gp" && ok "--branch 2: in F" ||
    notok "--branch 2: in F" "$(grep -E 'xlabel|^\$F' "$TMP/b2.gp")"
# dB: 20 log10(max(x) / 0.5) at the fold LP 3 (max(x) 2.31598 there: 13.315 dB)
"$RC" plot "$B" --branch 1 --db 0.5 --script "$TMP/db.gp" -o "$TMP/db.png" --quiet
grep -qx "set ylabel 'max(x) \[dB re 0.5\]'" "$TMP/db.gp" && ok "dB label" || notok "dB label" "$(grep ylabel "$TMP/db.gp")"
v=$(awk '/^\$F1_B1_P/ { on = 1; next } on && /LP 3/ { print $2; exit }' "$TMP/db.gp")
awk -v v="$v" 'BEGIN { exit !(v > 13.30 && v < 13.33) }' && ok "dB value at LP 3 ($v)" || notok "dB value at LP 3" "'$v'"
expect_exit "dB of a negative column" 2 "min(x) = -0.439029 cannot be drawn in dB" "$RC" plot "$B" --y 'min(x)' --db 1
expect_exit "dB of an orbit" 2 "dB is for branch plots" "$RC" plot "$S" --label 2 --db 1 -o "$TMP/o.png"
expect_exit "no such branch" 2 "no branch 7 (BR)" "$RC" plot "$B" --branch 7
expect_exit "bad range" 2 "--xrange 1: expected LOW:HIGH" "$RC" plot "$B" --xrange 1
expect_exit "empty range" 2 "xrange 3:1: two finite numbers, low < high" "$RC" plot "$B" --xrange 3:1
expect_exit "log y from 0" 2 "log y axis with the range starting at 0" "$RC" plot "$B" --logy --yrange 0:1
expect_exit "log y reference at 0" 2 "reference line at 0 on a log y axis" "$RC" plot "$B" --logy --ref 0
expect_exit "bad reference" 2 "--ref x=1: expected VALUE or VALUE=LABEL" "$RC" plot "$B" --ref x=1
expect_exit "bad dB reference" 2 "--db 0: expected the reference value" "$RC" plot "$B" --db 0
expect_exit "legend first" 2 "give it after the file it names" "$RC" plot --legend a "$B"
# an orbit's outputs in three units (m/s^2, m, N): one panel per unit, each with its y label
expect_exit "quarter car" 0 "" "$RC" run constants/bus-quarter.ini --out "$TMP/q" --quiet --set NMX=3
"$RC" plot "$TMP/q/s.bus-quarter" --label 1 --script "$TMP/q.gp" -o "$TMP/q.png" --quiet
grep -qx "set multiplot layout 3,1" "$TMP/q.gp" && [ "$(grep -c '^plot ' "$TMP/q.gp")" -eq 3 ] &&
    ok "a panel per unit" || notok "a panel per unit" "$(grep -E '^(plot|set multiplot)' "$TMP/q.gp")"
grep -qx "set ylabel 'seat \[m/s^2\]'" "$TMP/q.gp" && grep -qx "set ylabel 'travel \[m\]'" "$TMP/q.gp" &&
    grep -qx "set ylabel 'tyre_force \[N\]'" "$TMP/q.gp" && ok "panel y labels" ||
    notok "panel y labels" "$(grep ylabel "$TMP/q.gp")"
(cd "$TMP" && gnuplot q.gp) && png_ok "gnuplot draws the panels" "$TMP/q.png"
"$RC" plot "$TMP/q/s.bus-quarter" --label 1 --y seat --y travel --script "$TMP/q2.gp" -o "$TMP/q2.png" --quiet
grep -q "multiplot" "$TMP/q2.gp" && notok "columns given: one plot" "multiplot" || ok "columns given: one plot"
finish
