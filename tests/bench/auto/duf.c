/* AUTO-07p equations of the forced Duffing oscillator with the usual appended oscillator
 * (x3, x4) = (sin wt, cos wt), for the speed comparison in make bench (tests/bench/run.sh). */
#include "auto_f2c.h"
#include <math.h>
/* forced Duffing with AUTO's appended oscillator: x3 = sin(w t), x4 = cos(w t) */
int func (integer ndim, const doublereal *u, const integer *icp, const doublereal *par,
          integer ijac, doublereal *f, doublereal *dfdu, doublereal *dfdp)
{
  doublereal z = par[0], g = par[1], F = par[2], w = par[3];
  doublereal x = u[0], v = u[1], s = u[2], c = u[3], r = s*s + c*c;
  f[0] = v;
  f[1] = -2*z*v - x - g*x*x*x + F*c;
  f[2] = s + w*c - s*r;
  f[3] = -w*s + c - c*r;
  return 0;
}
int stpnt (integer ndim, doublereal t, doublereal *u, doublereal *par)
{
  par[0] = 0.05; par[1] = 1.0; par[2] = 0.5; par[3] = 0.2;
  par[10] = 2*3.141592653589793/par[3];
  { doublereal ph = 2*3.141592653589793*t, a = 0.44;
    u[0] = a*cos(ph); u[1] = -a*par[3]*sin(ph); u[2] = sin(ph); u[3] = cos(ph); }
  return 0;
}
int bcnd (integer ndim, const doublereal *par, const integer *icp, integer nbc, const doublereal *u0, const doublereal *u1, integer ijac, doublereal *fb, doublereal *dbc) { return 0; }
int icnd (integer ndim, const doublereal *par, const integer *icp, integer nint, const doublereal *u, const doublereal *uold, const doublereal *udot, const doublereal *upold, integer ijac, doublereal *fi, doublereal *dint) { return 0; }
int fopt (integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac, doublereal *fs, doublereal *dfdu, doublereal *dfdp) { return 0; }
int pvls (integer ndim, const doublereal *u, doublereal *par) { return 0; }
