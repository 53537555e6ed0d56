#!/bin/sh
# Phase portraits: `ridecont plot --phase X,Y` of `ridecont sim` histories (a torus of the
# forced van der Pol oscillator, the period-2 orbit of the Mathieu demo with a cubic spring)
# and of labelled orbits (the three Duffing orbits at omega = 1.5). The checks read the data
# gnuplot gets.
. "$(dirname "$0")/lib.sh"
export RIDECONT_INCLUDE="${RIDECONT_INCLUDE:-$(pwd)/src}"
block() { awk -v b="$1" '$1 == b && $2 == "<<" { on = 1; next } on && $1 == "EOD" { exit } on && NF' "$2"; }

# x'' - mu (1 - x^2) x' + x = F cos(w t): at w = 1.7, far from the 1:1 and 1:2 lockings, the
# self-excited oscillation and the forcing stay apart: a torus (quasi-periodic motion)
cat > "$TMP/vdp.c" <<'CEOF'
#include <math.h>
#include <ridecont.h>

enum { MU, F, W, NPAR };

static int rhs(double t, const double *u, const double *p, double *f, double *dfdu,
               double *dfdp, void *ctx)
{
    (void)dfdu, (void)dfdp, (void)ctx;
    f[0] = u[1];
    f[1] = p[MU] * (1 - u[0] * u[0]) * u[1] - u[0] + p[F] * cos(p[W] * t);
    return 0;
}

static int period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[W];
    return 0;
}

static int outputs(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)t, (void)p, (void)ctx;
    y[0] = u[0];
    y[1] = u[1];
    return 0;
}

rc_system *ridecont_system(void)
{
    rc_system *sys = rc_system_create(2, NPAR);
    if (!sys)
        return NULL;
    static const char *const out[] = {"pos", "vel"};
    rc_system_set_name(sys, "forced van der Pol oscillator");
    rc_system_set_rhs(sys, rhs, 0);
    rc_system_set_par(sys, MU, "mu", 0.2);
    rc_system_set_par(sys, F, "F", 0.1);
    rc_system_set_par(sys, W, "w", 1.7);
    rc_system_set_state_name(sys, 0, "x");
    rc_system_set_state_name(sys, 1, "v");
    rc_system_set_forcing_period(sys, period);
    rc_system_set_outputs(sys, 2, out, outputs);
    rc_system_set_output_unit(sys, 0, "m");
    rc_system_set_output_unit(sys, 1, "m/s");
    rc_system_set_time_unit(sys, "s");
    return sys;
}
CEOF
printf '[system]\nsource = vdp.c\n' > "$TMP/vdp.ini"
expect_exit "sim: torus" 0 "quasi-periodic" "$RC" sim "$TMP/vdp.ini" --out "$TMP/o" --name tor \
    --periods 300 --record 64 --perturb 0.1 --no-plot
expect_exit "plot --phase of a history" 0 "" "$RC" plot "$TMP/o/h.tor" --phase pos,vel \
    --script "$TMP/tor.gp" -o "$TMP/tor.png" --quiet
grep -q "^set xlabel 'pos \[m\]'$" "$TMP/tor.gp" && grep -q "^set ylabel 'vel \[m/s\]'$" "$TMP/tor.gp" &&
    ok "phase portrait axes with units" || notok "axes with units" "$(grep 'label ' "$TMP/tor.gp")"
grep -q "^set title 'forced van der Pol oscillator: quasi-periodic or irregular (h.tor, last 64 forcing periods)'$" "$TMP/tor.gp" &&
    ok "title: model and sim's result" || notok "title" "$(grep title "$TMP/tor.gp" | head -1)"
# the recorded periods only: 64 x 32 samples + 1 rows, and 65 Poincare points, one per period
n=$(block '$S1' "$TMP/tor.gp" | wc -l); p=$(block '$P1' "$TMP/tor.gp" | wc -l)
[ "$n" -eq 2049 ] && [ "$p" -eq 65 ] && ok "last 64 periods: $n rows, $p Poincare points" ||
    notok "recorded rows" "$n rows, $p points"
# a torus: the Poincare points spread along a closed curve (not a few fixed points)
block '$P1' "$TMP/tor.gp" | awk 'NR == 1 { x0 = $1; y0 = $2 } { d = ($1 - x0)^2 + ($2 - y0)^2; if (d > m) m = d }
    END { exit !(m > 1) }' && ok "torus: the Poincare points spread" || notok "torus spread" ""
grep -q "P1 using 1:2 with points pt 7 ps 1.1 lc rgb '#000000' title 'Poincare section" "$TMP/tor.gp" &&
    ok "Poincare points drawn" || notok "Poincare points" "$(grep 'P1 using' "$TMP/tor.gp")"
(cd "$TMP" && gnuplot tor.gp) && [ -s "$TMP/tor.png" ] && ok "gnuplot draws it" || notok "gnuplot" "no image"

# the period-2 orbit of the Mathieu demo (continued from its PD, then integrated): the
# Poincare points alternate between two places
M=demos/mathieu/mathieu-cubic.ini
"$RC" run $M --out "$TMP/m" --quiet && "$RC" run $M --out "$TMP/m" --restart 2 --set STOP=0.2 --set DS=0.002 --quiet
lab=$(awk '/^#@ label=/ && / branch=2 / { sub(/.*label=/, ""); l = $1 } END { print l }' "$TMP/m/s.mathieu-cubic")
expect_exit "sim: period 2" 0 "period 2" "$RC" sim $M --from "$TMP/m/s.mathieu-cubic" --label "$lab" \
    --out "$TMP/m" --name p2 --periods 200 --record 64 --perturb 1e-3 --no-plot
# one unit per column also for a system without a time unit
awk '/^# units:/ { u = NF - 2 } !/^#/ { print (u == NF) ? "ok" : "units " u " for " NF " columns"; exit }' "$TMP/m/h.p2" |
    grep -q '^ok$' && ok "history: a unit for every column" || notok "history units" "$(grep '^# units' "$TMP/m/h.p2")"
expect_exit "plot the period-2 history" 0 "" "$RC" plot "$TMP/m/h.p2" --phase x,v --script "$TMP/p2.gp" -o "$TMP/p2.png" --quiet
block '$P1' "$TMP/p2.gp" | awk '{ x[NR] = $1; y[NR] = $2 } END {
    for (k = 1; k + 2 <= NR; k++) { a = (x[k+2]-x[k])^2 + (y[k+2]-y[k])^2; b = (x[k+1]-x[k])^2 + (y[k+1]-y[k])^2
        if (a > 1e-12 || b < 1e-2) bad++ } exit !(NR == 65 && !bad) }' &&
    ok "period 2: the Poincare points alternate" || notok "period 2 Poincare points" "$(block '$P1' "$TMP/p2.gp" | head -3)"
grep -q "^set title 'Mathieu equation: period 2 (h.p2, last 64 forcing periods)'$" "$TMP/p2.gp" &&
    ok "title: period 2" || notok "period-2 title" "$(grep title "$TMP/p2.gp" | head -1)"
expect_exit "two histories on one plot" 0 "" "$RC" plot "$TMP/m/h.p2" "$TMP/o/h.tor" --phase x,v --script "$TMP/two.gp" -o "$TMP/two.png" --quiet
grep -q "P2 using 1:2 with points pt 5 " "$TMP/two.gp" && ok "second history: its own point shape" || notok "second history" "$(grep 'P2 using' "$TMP/two.gp")"

# labelled orbits: the Duffing oscillator's three orbits at omega = 1.5, one curve each
expect_exit "run duffing" 0 "" "$RC" run demos/duffing/duffing.ini --out "$TMP/d" --quiet
expect_exit "plot --phase of labels" 0 "" "$RC" plot "$TMP/d/s.duffing" --label 2 --label 4 --label 6 \
    --phase x,v --script "$TMP/duf.gp" -o "$TMP/duf.png" --quiet
[ "$(grep -c '^\$S[123] << EOD' "$TMP/duf.gp")" -eq 3 ] && grep -q "^set xlabel 'x'$" "$TMP/duf.gp" &&
    grep -q "^set ylabel 'v'$" "$TMP/duf.gp" && ok "three orbits, x and v" || notok "Duffing phase portrait" "$(grep -c EOD "$TMP/duf.gp")"
grep -q "S2 using 1:2 with lines lw 2 lc rgb '#D55E00' dt 2 title 'label 4'" "$TMP/duf.gp" &&
    ok "the unstable orbit (label 4) dashed" || notok "unstable orbit dashed" "$(grep 'S2 using' "$TMP/duf.gp")"

# x = tau, the phase t / period (orbits of different periods over one period): no unit
"$RC" plot "$TMP/d/s.duffing" --label 2 --x tau --y x --script "$TMP/tau.gp" -o "$TMP/tau.png" --quiet
grep -q "^set xlabel 'tau'$" "$TMP/tau.gp" && block '$S1' "$TMP/tau.gp" | awk 'NR == 1 { a = $1 } { b = $1 } END { exit !(a == 0 && b == 1) }' &&
    ok "x = tau from 0 to 1, no unit" || notok "x = tau" "$(grep xlabel "$TMP/tau.gp")"

# errors
expect_exit "history: y not named" 2 "a time history; name the y column .*columns: t x v pos vel" "$RC" plot "$TMP/o/h.tor"
expect_exit "history: unknown column" 2 "no column 'speed' (columns: t x v pos vel)" "$RC" plot "$TMP/o/h.tor" --phase pos,speed
expect_exit "--phase without a comma" 2 "expected X,Y" "$RC" plot "$TMP/o/h.tor" --phase pos
expect_exit "--phase and --y" 2 "without --x or --y" "$RC" plot "$TMP/o/h.tor" --y pos --phase pos,vel
expect_exit "--y after --phase" 2 "phase gave the y column" "$RC" plot "$TMP/o/h.tor" --phase pos,vel --y pos
head -5 "$TMP/o/h.tor" > "$TMP/o/h.cut"
expect_exit "history without rows" 2 "no forcing period, result or column lines" "$RC" plot "$TMP/o/h.cut" --phase pos,vel
sed '/^#/!s/^\( *[^ ]* *[^ ]*\) .*/\1/' "$TMP/o/h.tor" | sed '20q' > "$TMP/o/h.short"
expect_exit "history: short row" 2 "h.short:8: column 3 (v): missing or not a number" "$RC" plot "$TMP/o/h.short" --phase pos,vel
finish
