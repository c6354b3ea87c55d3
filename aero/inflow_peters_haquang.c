/* aeroblade aero: Peters-HaQuang 3-state dynamic inflow (seed 004 eqs 14-22; Peters & HaQuang 1988,
 * "Dynamic inflow for practical applications", JAHS 33(4); Pitt & Peters 1981, Vertica 5).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * States x = {lambda_0, lambda_s, lambda_c}, lambda(r, psi) = l0 + r (ls sin psi + lc cos psi) (eq 14).
 *   M x' + V L(chi)^-1 x = k_G {CT, CMx, -CMy}                                   (eq 22, ' = d/d(Omega t))
 *   M = diag(8/(3 pi), 16/(45 pi), 16/(45 pi)): apparent mass of an impermeable disk in plunge,
 *       (8/3) rho R^3, and in roll/pitch about a diameter, (16/45) rho R^5 (Lamb, Hydrodynamics,
 *       art. 108; Tuckerman 1925), made nondimensional with rho pi R^3 and rho pi R^5 for CT and for
 *       moment coefficients on rho pi R^2 (Omega R)^2 R with the harmonics as slopes on r = radius/R.
 *       The same values follow from the Peters-He apparent mass K = (2/pi) H truncated to (0,1), (1,2)
 *       (tests/aero_inflow: the 64/(45 pi) statement corresponds to another moment normalisation).
 *   V = diag(V_T, V, V) (eqs 15-17); L(chi) (eq 19, wake in the psi = 0 plane, X = tan(chi/2)):
 *       [ 1/2            0             -15 pi/64 X         ]
 *       [ 0              4/(1+cos chi)  0                  ]
 *       [ 15 pi/64 X     0              4 cos chi/(1+cos chi)]
 *   lambda_m = (1/2) [1 0 0] L^-1 x (eq 21): the momentum inflow, = CT / (2 V_T) in steady state;
 *   with ground effect the mass flow uses lambda_m / k_G (the out-of-ground equivalent). */
#include <math.h>
#include <string.h>

#include "aero/aero_impl.h"

static const double phq_mass[3] = {8.0 / (3.0 * AB_PI), 16.0 / (45.0 * AB_PI), 16.0 / (45.0 * AB_PI)};

/* L(chi), row-major over (l0, ls, lc). */
static void phq_L(double chi, double *L) {
  double X = tan(0.5 * chi), c = cos(chi), k = 15.0 * AB_PI / 64.0 * X;
  memset(L, 0, 9 * sizeof *L);
  L[0] = 0.5;
  L[2] = -k;
  L[4] = 4.0 / (1.0 + c);
  L[6] = k;
  L[8] = 4.0 * c / (1.0 + c);
}

/* L(chi)^-1 in closed form: the (l0, lc) block is 2x2, ls decouples. */
static void phq_Linv(double chi, double *Li) {
  double L[9], det;
  phq_L(chi, L);
  det = L[0] * L[8] - L[2] * L[6]; /* = 2 cos/(1+cos) + (15 pi/64 X)^2 > 0 for chi < 90 deg */
  memset(Li, 0, 9 * sizeof *Li);
  Li[0] = L[8] / det;
  Li[2] = -L[2] / det;
  Li[6] = -L[6] / det;
  Li[8] = L[0] / det;
  Li[4] = 1.0 / L[4];
}

static ab_status phq_setup(ab_ctx *ctx, ab_aero_inflow *f) {
  ab_status st = AB_OK;
  f->ns = 3;
  f->nf = 3;
  AB_ALLOC(f->fws, 3);
cleanup:
  return st;
}

static ab_status phq_deriv(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                           const double *F, double *xdot) {
  double vt, v, chi, lm, Vd[3], rhs[3], y[3];
  (void)ctx;
  if (!f->have_cache) {
    f->chi_cache = 0.0;
    phq_Linv(0.0, f->l3inv);
    f->have_cache = 1;
    f->stats.rebuilds++;
  }
  /* eq 21 with the cached L^-1, then the skew of this state; rebuild when it moved by > skew_tol */
  lm = 0.5 * (f->l3inv[0] * x[0] + f->l3inv[1] * x[1] + f->l3inv[2] * x[2]);
  ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, lm / f->kg, &vt, &v, &chi);
  for (int it = 0; it < f->o.max_iter && fabs(chi - f->chi_cache) > f->o.skew_tol; it++) {
    double lm2;
    phq_Linv(chi, f->l3inv); /* eq 21 is implicit in chi: fixed point, normally 0 passes in a time loop */
    f->chi_cache = chi;
    f->stats.rebuilds++;
    lm2 = 0.5 * (f->l3inv[0] * x[0] + f->l3inv[1] * x[1] + f->l3inv[2] * x[2]);
    ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, lm2 / f->kg, &vt, &v, &chi);
    if (fabs(lm2 - lm) <= f->o.tol) break;
    lm = lm2;
  }
  Vd[0] = vt;
  Vd[1] = Vd[2] = v;
  rhs[0] = f->kg * F[0];
  rhs[1] = f->kg * F[1];
  rhs[2] = -f->kg * F[2];
  for (int i = 0; i < 3; i++) y[i] = f->l3inv[3 * i] * x[0] + f->l3inv[3 * i + 1] * x[1] + f->l3inv[3 * i + 2] * x[2];
  for (int i = 0; i < 3; i++) xdot[i] = (rhs[i] - Vd[i] * y[i]) / phq_mass[i];
  return AB_OK;
}

static ab_status phq_steady(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *F, double *x,
                            ab_aero_inflow_result *res) {
  ab_status st = AB_OK;
  double u = 0.0, vt, v, chi, L[9], g[3];
  int it = 0;
  /* steady state of eq 22: x = k_G L V^-1 F'; then (L^-1 x)_0 = k_G CT / V_T, so eq 21 makes lambda_m
   * exactly the momentum inflow: solve it first (Newton), then the gains at its skew angle */
  AB_TRY(ab_aero_inflow_momentum(ctx, &f->o, fl->mu, fl->lambda_f, F[0], &u, &it));
  ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, u, &vt, &v, &chi);
  AB_CHECK(vt > 0.0 || (F[1] == 0.0 && F[2] == 0.0), AB_E_NUMERIC,
           "inflow: zero mass flow (CT = 0, mu = 0, lambda_f = 0) with moment forcing has no steady inflow");
  phq_L(chi, L);
  g[0] = vt > 0.0 ? F[0] / vt : 0.0;
  g[1] = v > 0.0 ? F[1] / v : 0.0;
  g[2] = v > 0.0 ? -F[2] / v : 0.0;
  for (int i = 0; i < 3; i++) x[i] = f->kg * (L[3 * i] * g[0] + L[3 * i + 1] * g[1] + L[3 * i + 2] * g[2]);
  res->lambda_0 = res->lambda_mean = x[0];
  res->lambda_s = x[1];
  res->lambda_c = x[2];
  res->lambda_m = f->kg * u;
  res->lambda_total = fl->lambda_f + u;
  res->chi = chi;
  res->v_t = vt;
  res->v_mass = v;
  res->k_ground = f->kg;
  res->iterations = it;
cleanup:
  return st;
}

static double phq_eval(const ab_aero_inflow *f, const double *x, double r, double psi) {
  (void)f;
  return x[0] + r * (x[1] * sin(psi) + x[2] * cos(psi));
}

static void phq_summary(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                        ab_aero_inflow_result *res) {
  double Li[9], lm = x[0], vt = 0.0, v = 0.0, chi = 0.0;
  /* eq 21 is implicit in chi: fixed point from lambda_m = lambda_0 */
  for (int it = 0; it < f->o.max_iter; it++) {
    double prev = lm;
    ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, lm / f->kg, &vt, &v, &chi);
    phq_Linv(chi, Li);
    lm = 0.5 * (Li[0] * x[0] + Li[1] * x[1] + Li[2] * x[2]);
    res->iterations = it + 1;
    if (fabs(lm - prev) <= f->o.tol) break;
  }
  ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, lm / f->kg, &vt, &v, &chi);
  res->lambda_0 = res->lambda_mean = x[0];
  res->lambda_s = x[1];
  res->lambda_c = x[2];
  res->lambda_m = lm;
  res->lambda_total = fl->lambda_f + lm / f->kg;
  res->chi = chi;
  res->v_t = vt;
  res->v_mass = v;
  res->k_ground = f->kg;
}

static ab_status phq_matrices(ab_ctx *ctx, const ab_aero_inflow *f, double chi, double *mass, double *gain) {
  (void)ctx, (void)f;
  for (int i = 0; i < 3; i++) mass[i] = phq_mass[i];
  phq_L(chi, gain);
  return AB_OK;
}

const ab_aero_inflow_ops ab_aero_inflow_ops_peters_haquang = {"peters-haquang",  phq_setup,   ab_aero_inflow_loads3_forcing_add,
                                                    ab_aero_inflow_loads3_forcing_loads, phq_deriv,   phq_steady,
                                                    phq_eval,          phq_summary, phq_matrices};
