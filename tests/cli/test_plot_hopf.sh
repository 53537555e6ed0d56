#!/bin/sh
# Hopf diagrams and phase portraits against a closed form: the Stuart-Landau oscillator (the
# normal form of a Hopf bifurcation, e.g. Kuznetsov, Elements of Applied Bifurcation Theory,
# Springer, 3rd ed. 2004, section 3.4)
#   x' = mu x - w y - x (x^2 + y^2),   y' = w x + mu y - y (x^2 + y^2)
# has the equilibrium 0, stable for mu < 0 and unstable for mu > 0, and for mu > 0 the stable
# orbit x^2 + y^2 = mu of period 2 pi / w: max(x) = sqrt(mu), min(x) = -sqrt(mu). The test
# reads the data and settings of the gnuplot script `plot` writes, not just its exit status.
. "$(dirname "$0")/lib.sh"
export RIDECONT_INCLUDE="${RIDECONT_INCLUDE:-$(pwd)/src}"

cat > "$TMP/sl.c" <<'EOF'
/* The Stuart-Landau oscillator; its parameter mu has the name of the b-file's MU column
 * except for case, on purpose (the plot must not take one for the other). */
#include <ridecont.h>

enum { MU, W, NPAR };

static int rhs(double t, const double *u, const double *p, double *f, double *dfdu,
               double *dfdp, void *ctx)
{
    (void)t, (void)dfdu, (void)dfdp, (void)ctx;
    double x = u[0], y = u[1], r2 = x * x + y * y;
    f[0] = p[MU] * x - p[W] * y - x * r2;
    f[1] = p[W] * x + p[MU] * y - y * r2;
    return 0;
}

static int start(double t, const double *p, double *u, void *ctx)
{
    (void)t, (void)p, (void)ctx;
    u[0] = u[1] = 0;
    return 0;
}

rc_system *ridecont_system(void)
{
    rc_system *sys = rc_system_create(2, NPAR);
    if (!sys)
        return NULL;
    rc_system_set_name(sys, "Stuart-Landau oscillator");
    rc_system_set_rhs(sys, rhs, 0);
    rc_system_set_par(sys, MU, "mu", -0.37);
    rc_system_set_par(sys, W, "w", 1.3);
    rc_system_set_state_name(sys, 0, "x");
    rc_system_set_state_name(sys, 1, "y");
    rc_system_set_start(sys, start);
    return sys;
}
EOF
printf '[system]\nsource = sl.c\n\n[run]\nproblem = equilibrium\nparameter = mu\nSTOP = 0.45\nDSMAX = 0.05\n' > "$TMP/sl.ini"

# the equilibria, then in the same file the orbits from the HB (label 2)
expect_exit "equilibria" 0 "" "$RC" run "$TMP/sl.ini" --out "$TMP/o" --quiet
expect_exit "orbits from the HB" 0 "" "$RC" run "$TMP/sl.ini" --out "$TMP/o" --restart 2 \
    --set problem=autonomous --set STOP=0.45 --quiet
B="$TMP/o/b.sl"
expect_exit "plot the Hopf file" 0 "" "$RC" plot "$B" --script "$TMP/h.gp" -o "$TMP/h.png" --quiet

# block NAME FILE: the rows of datablock NAME
block() { awk -v b="$1" '$1 == b && $2 == "<<" { on = 1; next } on && $1 == "EOD" { exit } on && NF' "$2"; }
# the orbits: max(x) = sqrt(mu) and min(x) = -sqrt(mu) on every row: max^2 and min^2 equal
# to mu within 1e-7 (sqrt itself is steep at the HB, located at mu = 4e-11), max >= 0 >= min
sq() { awk '{ e1 = $2 * $2 - $1; e2 = $3 * $3 - $1; if (e1 < 0) e1 = -e1; if (e2 < 0) e2 = -e2
    if (e1 > 1e-7 || e2 > 1e-7 || $2 < 0 || $3 > 0 || NF != 3) bad++ } END { print NR ":" bad + 0 }'; }
n=$(block '$F1_B2_S' "$TMP/h.gp" | sq)
case $n in [1-9]*:0) ok "orbits: max = sqrt(mu), min = -sqrt(mu) ($n rows:bad)";; *) notok "orbit amplitudes" "$n";; esac
# joined at the Hopf point: the orbits start at mu = 0 with zero amplitude, stable from there
block '$F1_B2_S' "$TMP/h.gp" | head -1 | awk '{ exit !($1 * $1 < 1e-12 && $2 * $2 < 1e-12) }' &&
    ok "orbits start at the HB" || notok "orbits start at the HB" "$(block '$F1_B2_S' "$TMP/h.gp" | head -1)"
[ -n "$(block '$F1_B2_S' "$TMP/h.gp")" ] && [ -z "$(block '$F1_B2_U' "$TMP/h.gp")" ] && ok "orbits stable from the start (no dashed step)" ||
    notok "orbits stable" "$(block '$F1_B2_U' "$TMP/h.gp" | head -3)"
# the equilibria: 0, stable (solid) for mu <= 0, unstable (dashed) for mu >= 0
block '$F1_B1_S' "$TMP/h.gp" | awk '$1 > 1e-9 || $2 != 0 { bad++ } END { exit !(NR > 3 && !bad) }' &&
    ok "stable equilibria: mu <= 0" || notok "stable equilibria" "$(block '$F1_B1_S' "$TMP/h.gp" | tail -2)"
block '$F1_B1_U' "$TMP/h.gp" | awk '$1 < -1e-9 || $2 != 0 { bad++ } END { exit !(NR > 3 && !bad) }' &&
    ok "unstable equilibria: mu >= 0" || notok "unstable equilibria" "$(block '$F1_B1_U' "$TMP/h.gp" | head -2)"
grep -q "F1_B1_U using 1:2 with lines lw 2 lc rgb '#0072B2' dt 2 " "$TMP/h.gp" &&
    ok "unstable equilibria dashed" || notok "unstable equilibria dashed" "$(grep F1_B1_U "$TMP/h.gp" | tail -1)"
grep -q "F1_B2_S using 1:3 with lines lw 2 lc rgb '#D55E00' dt 1 notitle" "$TMP/h.gp" &&
    ok "min(x) envelope in the orbits' colour" || notok "envelope" "$(grep 'F1_B2_S using' "$TMP/h.gp")"
block '$LABELS' "$TMP/h.gp" | grep -q '"HB 2"' && ok "HB labelled" || notok "HB labelled" "$(block '$LABELS' "$TMP/h.gp")"
block '$F1_B1_P' "$TMP/h.gp" | awk '/"HB 2"/ { exit !($1 * $1 < 1e-12) } END { }' && ok "HB at mu = 0" || notok "HB at mu = 0" ""
grep -q "^set ylabel 'x; orbits: max(x), min(x)'$" "$TMP/h.gp" && ok "y label" || notok "y label" "$(grep ylabel "$TMP/h.gp")"
grep -q "title 'b.sl, branch 1 (equilibria)'" "$TMP/h.gp" && grep -q "title 'b.sl, branch 2 (orbits)'" "$TMP/h.gp" &&
    ok "legend: equilibria, orbits" || notok "legend" "$(grep -o "title '[^']*'" "$TMP/h.gp")"
(cd "$TMP" && gnuplot h.gp) && [ -s "$TMP/h.png" ] && ok "gnuplot draws the Hopf diagram" || notok "gnuplot" "no image"

# the same diagram from two files (as AUTO-07p's runs are kept: equilibria, then orbits)
expect_exit "orbits in their own file" 0 "" "$RC" run "$TMP/sl.ini" --out "$TMP/o" --name po \
    --from "$TMP/o/s.sl" --restart 2 --set problem=autonomous --set STOP=0.3 --quiet
"$RC" plot "$B" --branch 1 --script "$TMP/eq-only.gp" -o "$TMP/x.png" --quiet
[ -s "$TMP/eq-only.gp" ] && ! grep -q 'orbits' "$TMP/eq-only.gp" && ok "one branch: no Hopf diagram" ||
    notok "one branch: no Hopf diagram" "$(grep -s orbits "$TMP/eq-only.gp" | head -1)"
expect_exit "two files" 0 "" "$RC" plot "$B" --branch 1 "$TMP/o/b.po" --script "$TMP/h2.gp" -o "$TMP/h2.png" --quiet
n=$(block '$F2_B1_S' "$TMP/h2.gp" | sq)
case $n in [1-9]*:0) ok "two files: max and min +-sqrt(mu) ($n)";; *) notok "two files: envelope" "$n";; esac

# summary and the AUTO-07p export read the file with its two kinds of branches
expect_exit "summary" 0 "branch 2: .* points, mu from" "$RC" summary "$B"
expect_exit "export --auto" 0 "" "$RC" export --auto "$B" --out "$TMP/auto"
grep -qi nan "$TMP/auto/b.sl" && notok "export: no NaN" "$(grep -i nan "$TMP/auto/b.sl" | head -1)" || ok "export: no NaN"
grep -q 'PT  TY  LAB mu  *w  *PERIOD' "$TMP/auto/b.sl" && ok "export: the orbits' own header" ||
    notok "export: the orbits' own header" "$(grep 'PT  TY' "$TMP/auto/b.sl")"

# an equilibrium branch without monitor columns before a wider orbit branch: summary takes each
# branch's own last columns (STAB MU), not the widest branch's
printf '# ridecont 0.1 branch file\n#   BR PT TY LAB p L2 STAB MU\n1 1 EP 1 0.1 0 1 -0.5\n1 2 HB 2 0.2 0 0 0\n1 3 EP 3 0.3 0 0 0.1\n\n\n#   BR PT TY LAB p PERIOD L2 max(x) STAB MU\n2 1 EP 4 0.2 6.3 0 0 1 1\n2 2 EP 5 0.25 6.3 0.5 0.2 1 0.9\n' > "$TMP/mixed.b"
out=$("$RC" summary "$TMP/mixed.b" 2>&1)
echo "$out" | grep -q 'STAB\|MU:' && notok "summary: own columns per branch" "$out" ||
    { echo "$out" | grep -q 'max(x): peaks 0.2 at p = 0.25' && ok "summary: own columns per branch" || notok "summary per branch" "$out"; }

# phase portrait of the last orbit (label 5, mu = 0.45): the circle x^2 + y^2 = 0.45, from the
# b-file beside it its stability and parameter
expect_exit "phase portrait" 0 "" "$RC" plot "$TMP/o/s.sl" --label 5 --x x --y y --script "$TMP/ph.gp" -o "$TMP/ph.png" --quiet
n=$(block '$S1' "$TMP/ph.gp" | awk '{ e = $1 * $1 + $2 * $2 - 0.45; if (e < 0) e = -e; if (e > 1e-6) bad++ } END { print NR ":" bad + 0 }')
case $n in [1-9]*:0) ok "phase portrait: a circle of radius sqrt(0.45) ($n)";; *) notok "phase portrait circle" "$n";; esac
grep -q "^set title 'Stuart-Landau oscillator: label 5 (EP, mu = 0.45, stable)'$" "$TMP/ph.gp" &&
    ok "orbit title from the orbits' branch" || notok "orbit title" "$(grep title "$TMP/ph.gp" | head -1)"
finish
