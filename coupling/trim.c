/* Trim on the periodic steady state: hover (collective for CT) and wind-tunnel trim (collective and
 * cyclic for CT with zero first-harmonic flapping). Newton with a finite-difference Jacobian, then
 * Broyden's rank-one updates (Broyden 1965, "good" update).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "coupling/coupling_impl.h"

void ab_coupling_trim_opts_default(ab_coupling_trim_opts *o) {
  o->ct = 0.0;
  o->wind_tunnel = -1;
  o->max_iter = 30;
  o->tol_ct = 1e-7;
  o->tol_beta = 1e-6;
  o->fd_step = 1e-4;
  o->max_step = 2.0 * AB_DEG;
  o->continuation = 0.1;
  ab_coupling_periodic_opts_default(&o->periodic);
  o->n_jacobian = 0;
  for (int i = 0; i < 9; i++) o->jacobian[i] = 0.0;
}

static void set_x(ab_coupling_rotor *r, int nx, const double *x) {
  ab_coupling_controls c = r->ctrl;
  c.collective = x[0];
  if (nx == 3) {
    c.cyclic_c = x[1];
    c.cyclic_s = x[2];
  }
  ab_coupling_rotor_set_controls(r, &c);
}

/* Residual at controls x from the saved state ytrim (warm start). */
static ab_status eval(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_trim_opts *o, int nx, const double *x,
                      double *res, ab_coupling_rev *rev) {
  ab_status st = AB_OK;
  set_x(r, nx, x);
  memcpy(r->y, r->ytrim, (size_t)r->ny * sizeof *r->y);
  ab_coupling_rotor_history_reset(r);
  AB_TRY(ab_coupling_rotor_periodic(ctx, r, &o->periodic, rev));
  res[0] = rev->ct - o->ct;
  res[1] = rev->beta1c;
  res[2] = rev->beta1s;
cleanup:
  return st;
}

/* Solve the nx x nx system A d = b (row-major A, copied; nx <= 3) with LAPACK's dgesv (LU, partial pivoting).
 * Returns non-zero when A is singular. */
static int solve_small(int nx, const double *A_in, const double *b_in, double *d) {
  double A[9];
  lapack_int ipiv[3];
  memcpy(A, A_in, (size_t)(nx * nx) * sizeof *A);
  memcpy(d, b_in, (size_t)nx * sizeof *d);
  return LAPACKE_dgesv_work(LAPACK_ROW_MAJOR, nx, 1, A, nx, ipiv, d, 1) != 0;
}

static double scaled_norm(int nx, const double *res, const ab_coupling_trim_opts *o) {
  double m = fabs(res[0]) / o->tol_ct;
  for (int i = 1; i < nx; i++) m = fmax(m, fabs(res[i]) / o->tol_beta);
  return m;
}

/* Newton / Broyden on the controls x (nx of them) at the rotor's flight condition, from x; J (nx x nx, row-major)
 * is the Jacobian to start from when *have_jac, and is returned. Fills res, norm, the iterations, the averages. */
static ab_status solve(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_trim_opts *o0, int nx, double *x, double *J,
                       int *have_jac, double *res, double *norm_out, int *iter_out, ab_coupling_rev *rev) {
  ab_status st = AB_OK;
  /* after the first evaluation every periodic solve starts from a nearly periodic state: Newton at once */
  ab_coupling_trim_opts warm = *o0;
  const ab_coupling_trim_opts *o = &warm;
  warm.periodic.init_revs = 0;
  double xn[3], rn[3], dx[3];
  int iter = 0, need_jac = !*have_jac;
  memcpy(r->ytrim, r->y, (size_t)r->ny * sizeof *r->y);
  AB_TRY(eval(ctx, r, o0, nx, x, res, rev));
  memcpy(r->ytrim, r->y, (size_t)r->ny * sizeof *r->y);
  double norm = scaled_norm(nx, res, o);
  while (norm > 1.0 && iter < o->max_iter) {
    if (need_jac) {
      for (int j = 0; j < nx; j++) {
        double xp[3] = {x[0], x[1], x[2]}, rp[3];
        ab_coupling_rev rv;
        xp[j] += o->fd_step;
        AB_TRY(eval(ctx, r, o, nx, xp, rp, &rv));
        for (int i = 0; i < nx; i++) J[i * nx + j] = (rp[i] - res[i]) / o->fd_step;
      }
      need_jac = 0;
      *have_jac = 1;
    }
    double mres[3] = {-res[0], -res[1], -res[2]};
    AB_CHECK(solve_small(nx, J, mres, dx) == 0, AB_E_NO_CONVERGENCE,
             "trim: the Jacobian of (CT, beta_1c, beta_1s) with respect to the controls is singular at collective "
             "%.4g deg; the controls have no authority here",
             x[0] / AB_DEG);
    double big = 0.0;
    for (int i = 0; i < nx; i++) big = fmax(big, fabs(dx[i]));
    if (big > o->max_step)
      for (int i = 0; i < nx; i++) dx[i] *= o->max_step / big;
    for (int i = 0; i < nx; i++) xn[i] = x[i] + dx[i];
    for (int i = nx; i < 3; i++) xn[i] = x[i];
    AB_TRY(eval(ctx, r, o, nx, xn, rn, rev));
    iter++;
    const double nn = scaled_norm(nx, rn, o);
    /* Broyden: J += (dr - J dx) dx^T / (dx^T dx) */
    double dd = 0.0;
    for (int i = 0; i < nx; i++) dd += dx[i] * dx[i];
    for (int i = 0; i < nx && dd > 0.0; i++) {
      double Jdx = 0.0;
      for (int j = 0; j < nx; j++) Jdx += J[i * nx + j] * dx[j];
      const double u = (rn[i] - res[i] - Jdx) / dd;
      for (int j = 0; j < nx; j++) J[i * nx + j] += u * dx[j];
    }
    if (nn > norm) need_jac = 1; /* no progress: rebuild the Jacobian at the accepted point */
    for (int i = 0; i < 3; i++) {
      x[i] = xn[i];
      res[i] = rn[i];
    }
    norm = nn;
    memcpy(r->ytrim, r->y, (size_t)r->ny * sizeof *r->y);
  }
cleanup:
  *norm_out = scaled_norm(nx, res, o);
  *iter_out = iter;
  return st;
}

ab_status ab_coupling_trim(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_trim_opts *opts,
                           ab_coupling_trim_result *out) {
  ab_status st = AB_OK;
  ab_coupling_trim_opts o;
  ab_coupling_rev rev;
  double x[3], res[3] = {0, 0, 0}, J[9], norm = INFINITY;
  int iter = 0, have_jac = 0, nx = 1;
  AB_CHECK(r && out, AB_E_USAGE, "ab_coupling_trim: NULL argument");
  AB_CHECK_AT(r->be, AB_E_INPUT, r->model->rotor.loc,
              "the model has no aero block: trim needs aero stations, airfoils and inflow");
  if (opts)
    o = *opts;
  else
    ab_coupling_trim_opts_default(&o);
  memset(out, 0, sizeof *out);
  memset(&rev, 0, sizeof rev);
  AB_CHECK(o.ct > 0.0 && o.tol_ct > 0.0 && o.tol_beta > 0.0 && o.fd_step > 0.0 && o.max_step > 0.0, AB_E_USAGE,
           "trim: the thrust target and tolerances must be > 0 (ct %g, tol_ct %g, tol_beta %g, fd_step %g)", o.ct,
           o.tol_ct, o.tol_beta, o.fd_step);
  /* the monodromy of one periodic solve serves the next ones (controls change little between evaluations) */
  o.periodic.reuse_jacobian = 1;
  const double mu = r->mu, lf = r->lambda_free;
  const int wt = o.wind_tunnel < 0 ? (mu > 0.0) : o.wind_tunnel;
  nx = wt ? 3 : 1;
  if (o.n_jacobian == nx) {
    /* the caller's Jacobian (a sweep's previous point) */
    memcpy(J, o.jacobian, (size_t)(nx * nx) * sizeof *J);
    have_jac = 1;
  }
  x[0] = r->ctrl.collective;
  x[1] = r->ctrl.cyclic_c;
  x[2] = r->ctrl.cyclic_s;
  if (x[0] == 0.0 && x[1] == 0.0 && x[2] == 0.0) {
    /* no controls given: start from blade-element momentum theory's hover collective, theta_0 = 6 CT / (sigma a) +
     * 1.5 sqrt(CT / 2) with a = 2 pi and the blade's mean chord (a rotor at zero thrust, a zero-twist blade at zero
     * pitch, sits where the momentum inflow sqrt(CT / 2) has no derivative) */
    double cdr = 0.0;
    for (int k = 0; k < r->ns; k++) cdr += ab_aero_be_station(r->be, k)->chord * ab_aero_be_station_width(r->be, k);
    const double sigma = r->nb * cdr / (AB_PI * r->R * r->R);
    if (sigma > 0.0) x[0] = 6.0 * o.ct / (sigma * 2.0 * AB_PI) + 1.5 * sqrt(0.5 * o.ct);
  }
  /* continuation in advance ratio: trims at mu_k = k dmu (k = 1, 2, ...) before mu, each started from the previous
   * one's controls, state and Jacobian (extrapolated linearly in mu), so that the first periodic solve never
   * starts from the untrimmed, stalled (possibly not periodic) forward-flight rotor */
  const int stages = wt && o.continuation > 0.0 && mu > o.continuation ? (int)ceil(mu / o.continuation - 1e-9) : 1;
  double xprev[3] = {x[0], x[1], x[2]}, muprev = -1.0;
  for (int k = 1; k <= stages; k++) {
    const double mk = k == stages ? mu : mu * k / stages;
    ab_coupling_rotor_set_flight(r, mk, lf * (mu > 0.0 ? mk / mu : 1.0));
    if (k > 2 && muprev >= 0.0) {
      const double x1[3] = {x[0], x[1], x[2]};
      const double f = (mk - mu * (k - 1) / stages) / (mu * (k - 1) / stages - muprev);
      for (int i = 0; i < 3; i++) x[i] = x1[i] + f * (x1[i] - xprev[i]);
      memcpy(xprev, x1, sizeof xprev);
    } else {
      memcpy(xprev, x, sizeof xprev);
    }
    muprev = k > 1 ? mu * (k - 1) / stages : 0.0;
    int it = 0;
    st = solve(ctx, r, &o, nx, x, J, &have_jac, res, &norm, &it, &rev);
    iter += it;
    AB_TRY(st);
    AB_CHECK(norm <= 1.0 || k == stages, AB_E_NO_CONVERGENCE,
             "trim did not converge at the continuation point mu = %.3g on the way to mu = %.3g: CT - target = %.3g, "
             "beta_1c = %.3g deg, beta_1s = %.3g deg",
             mk, mu, res[0], res[1] / AB_DEG, res[2] / AB_DEG);
  }
  out->iterations = iter;
  for (int i = 0; i < 3; i++) out->residual[i] = i < nx ? res[i] : 0.0;
  out->residual_norm = norm;
  ab_coupling_rotor_get_controls(r, &out->controls);
  out->rev = rev;
  out->n_jacobian = have_jac ? nx : 0;
  if (have_jac) memcpy(out->jacobian, J, (size_t)(nx * nx) * sizeof *J);
  out->converged = norm <= 1.0;
  AB_CHECK(out->converged, AB_E_NO_CONVERGENCE,
           "trim did not converge in %d iterations: CT - target = %.3g (tolerance %.3g), beta_1c = %.3g deg, "
           "beta_1s = %.3g deg (tolerance %.3g deg); last controls: collective %.4g, cyclic_c %.4g, cyclic_s %.4g deg, "
           "CT %.4g against the target %.4g%s",
           iter, res[0], o.tol_ct, nx == 3 ? res[1] / AB_DEG : 0.0, nx == 3 ? res[2] / AB_DEG : 0.0,
           o.tol_beta / AB_DEG, out->controls.collective / AB_DEG, out->controls.cyclic_c / AB_DEG,
           out->controls.cyclic_s / AB_DEG, rev.ct, o.ct,
           res[0] < 0.0 ? ": the target may be beyond what the rotor can lift (stall)" : "");
cleanup:
  if (st != AB_OK && out) {
    out->iterations = iter;
    for (int i = 0; i < 3; i++) out->residual[i] = i < nx ? res[i] : 0.0;
    out->residual_norm = norm;
    out->rev = rev;
  }
  return st;
}
