/* Ziegler's column (derivations/ziegler.toml) for AUTO-07p: the state
 * u = (phi1, phi2, phi1_t, phi2_t), par = (P, m, l, k, c); the equations
 * are Lagrange's as the model file's [[checks]] write them, solved for the
 * accelerations (a 2x2 mass matrix). */
#include "auto_f2c.h"
#include <math.h>

int func(integer ndim, const doublereal *u, const integer *icp,
         const doublereal *par, integer ijac,
         doublereal *f, doublereal *dfdu, doublereal *dfdp)
{
  doublereal p = par[0], m = par[1], l = par[2], k = par[3], c = par[4];
  doublereal d = u[0] - u[1], s = sin(d), co = cos(d), ml2 = m * l * l;
  /* M [a1, a2] = [r1, r2] */
  doublereal r1 = -ml2 * u[3] * u[3] * s - k * (2 * u[0] - u[1])
                  - c * (2 * u[2] - u[3]) + p * l * s;
  doublereal r2 = ml2 * u[2] * u[2] * s - k * (u[1] - u[0]) - c * (u[3] - u[2]);
  doublereal m11 = 3 * ml2, m12 = ml2 * co, m22 = ml2;
  doublereal det = m11 * m22 - m12 * m12;
  f[0] = u[2];
  f[1] = u[3];
  f[2] = (m22 * r1 - m12 * r2) / det;
  f[3] = (m11 * r2 - m12 * r1) / det;
  return 0;
}

int stpnt(integer ndim, doublereal t, doublereal *u, doublereal *par)
{
  par[0] = 0.0; /* P */
  par[1] = 1.0; /* m */
  par[2] = 1.0; /* l */
  par[3] = 1.0; /* k */
  par[4] = 0.05; /* c */
  u[0] = u[1] = u[2] = u[3] = 0.0;
  return 0;
}

int bcnd(integer ndim, const doublereal *par, const integer *icp,
         integer nbc, const doublereal *u0, const doublereal *u1, integer ijac,
         doublereal *fb, doublereal *dbc) { return 0; }
int icnd(integer ndim, const doublereal *par, const integer *icp,
         integer nint, const doublereal *u, const doublereal *uold,
         const doublereal *udot, const doublereal *upold, integer ijac,
         doublereal *fi, doublereal *dint) { return 0; }
int fopt(integer ndim, const doublereal *u, const integer *icp,
         const doublereal *par, integer ijac,
         doublereal *fs, doublereal *dfdu, doublereal *dfdp) { return 0; }
int pvls(integer ndim, const doublereal *u, doublereal *par) { return 0; }
