/* aeroblade aero: uniform momentum inflow (iterated, forward flight, Hayden ground effect).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * lambda_i = k_G u, u = CT / (2 sqrt(mu^2 + (lambda_f + u)^2)) (Glauert momentum theory; Johnson,
 * Helicopter Theory, eq. 4.1.x); one algebraic state {lambda_0}; forcing {CT, CMx, CMy} (moments unused). */
#include <math.h>

#include "aero/aero_impl.h"

static ab_status uni_setup(ab_ctx *ctx, ab_aero_inflow *f) {
  ab_status st = AB_OK;
  f->ns = 1;
  f->nf = 3;
  AB_ALLOC(f->fws, 3);
cleanup:
  return st;
}

static ab_status uni_deriv(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                           const double *F, double *xdot) {
  (void)ctx, (void)f, (void)fl, (void)x, (void)F;
  xdot[0] = 0.0; /* algebraic model: the loop calls ab_aero_inflow_steady */
  return AB_OK;
}

static ab_status uni_steady(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *F, double *x,
                            ab_aero_inflow_result *res) {
  ab_status st = AB_OK;
  double u = 0.0, vt, v, chi;
  int it = 0;
  AB_TRY(ab_aero_inflow_momentum(ctx, &f->o, fl->mu, fl->lambda_f, F[0], &u, &it));
  ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, u, &vt, &v, &chi);
  x[0] = f->kg * u;
  res->lambda_0 = res->lambda_mean = res->lambda_m = x[0];
  res->lambda_s = res->lambda_c = 0.0;
  res->lambda_total = fl->lambda_f + u;
  res->chi = chi;
  res->v_t = vt;
  res->v_mass = v;
  res->k_ground = f->kg;
  res->iterations = it;
cleanup:
  return st;
}

static double uni_eval(const ab_aero_inflow *f, const double *x, double r, double psi) {
  (void)f, (void)r, (void)psi;
  return x[0];
}

static void uni_summary(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                        ab_aero_inflow_result *res) {
  double u = x[0] / f->kg;
  res->lambda_0 = res->lambda_mean = res->lambda_m = x[0];
  res->lambda_total = fl->lambda_f + u;
  ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, u, &res->v_t, &res->v_mass, &res->chi);
  res->k_ground = f->kg;
}

static ab_status uni_matrices(ab_ctx *ctx, const ab_aero_inflow *f, double chi, double *mass, double *gain) {
  (void)ctx, (void)f, (void)chi;
  mass[0] = 0.0;
  gain[0] = 0.5;
  return AB_OK;
}

const ab_aero_inflow_ops ab_aero_inflow_ops_uniform = {"uniform",  uni_setup, ab_aero_inflow_loads3_forcing_add, ab_aero_inflow_loads3_forcing_loads, uni_deriv,
                                             uni_steady, uni_eval,  uni_summary,     uni_matrices};
