/* aeroblade aero: inflow-model interface (dispatch over the function table), momentum theory, mass flow,
 * Hayden's ground-effect factor. SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Conventions: ab_aero.h "INFLOW MODELS" and aero/README.md (inflow ratios on Omega R, positive down,
 * time Omega t, psi = 0 over the tail, chi from the disk normal). */
#include <math.h>
#include <string.h>

#include "aero/aero_impl.h"

void ab_aero_inflow_opts_default(ab_aero_inflow_opts *o) {
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->model = AB_AERO_INFLOW_UNIFORM;
  o->harmonics = 4;
  o->polynomials = 0;
  o->ground_height = 0.0;
  o->tol = 1e-13;
  o->max_iter = 100;
  o->skew_tol = 1e-3;
}

ab_status ab_aero_inflow_opts_from_input(ab_ctx *ctx, const ab_input_aero *aero, ab_aero_inflow_opts *o) {
  ab_status st = AB_OK;
  AB_CHECK(aero != NULL && o != NULL, AB_E_USAGE,
           "inflow: options from input need an aero block and an options struct");
  ab_aero_inflow_opts_default(o);
  if (!aero->present) goto cleanup; /* defaults: uniform momentum inflow */
  switch (aero->inflow) {
    case AB_INPUT_INFLOW_UNIFORM:
      o->model = AB_AERO_INFLOW_UNIFORM;
      break;
    case AB_INPUT_INFLOW_PETERS_HAQUANG:
      o->model = AB_AERO_INFLOW_PETERS_HAQUANG;
      break;
    case AB_INPUT_INFLOW_PETERS_HE:
      o->model = AB_AERO_INFLOW_PETERS_HE;
      break;
    default:
      st = AB_ERR_AT(ctx, AB_E_INPUT, aero->inflow_loc,
                     "aero.inflow: unknown inflow model code %d (expected uniform, peters-haquang or peters-he)",
                     (int)aero->inflow);
      goto cleanup;
  }
  if (aero->harmonics > 0) o->harmonics = aero->harmonics;
  if (aero->polynomials > 0) o->polynomials = aero->polynomials;
  o->ground_height = aero->ground_height;
  AB_CHECK_AT(isfinite(o->ground_height) && o->ground_height >= 0.0, AB_E_INPUT, aero->inflow_loc,
              "aero.inflow: ground_height must be >= 0 [hub height / R, 0 = out of ground effect], got %g",
              o->ground_height);
cleanup:
  return st;
}

double ab_aero_inflow_ground_factor(double h) {
  /* Hayden's fit of induced-power ratio at equal thrust (seed 000 eq 8): k_G = 1/(0.9926 + 0.03794 (2R/z)^2).
   * The fit constants are Hayden's; it tends to 1/0.9926 > 1 far from the ground, so it is limited to the
   * out-of-ground value 1 (reached at h = 2 sqrt(0.03794/0.0074) = 4.53). */
  double k;
  if (!(h > 0.0) || !isfinite(h)) return 1.0;
  k = 1.0 / (0.9926 + 0.03794 * (2.0 / h) * (2.0 / h));
  return k < 1.0 ? k : 1.0;
}

/* |g(x)| = |2 x sqrt(mu^2 + (lambda_f + x)^2) - CT|, the momentum residual */
static double momentum_residual(double mu, double lambda_f, double ct, double x) {
  double lam = lambda_f + x;
  return fabs(2.0 * x * sqrt(mu * mu + lam * lam) - ct);
}

ab_status ab_aero_inflow_momentum(ab_ctx *ctx, const ab_aero_inflow_opts *o, double mu, double lambda_f, double ct,
                                  double *u, int *iters) {
  ab_status st = AB_OK;
  double x = 0.0, dx = 0.0, r_m2 = -1.0, r_m1 = -1.0, r_end;
  int it = 0, conv = 0, undefined = 0;
  AB_CHECK(isfinite(mu) && mu >= 0.0, AB_E_INPUT, "inflow: advance ratio mu must be >= 0, got %g", mu);
  AB_CHECK(isfinite(lambda_f), AB_E_INPUT, "inflow: free-stream inflow ratio must be finite, got %g", lambda_f);
  AB_CHECK(isfinite(ct) && ct >= 0.0, AB_E_INPUT, "inflow: momentum theory needs a thrust coefficient CT >= 0, got %g",
           ct);
  if (ct == 0.0) {
    conv = 1;
    goto done;
  }
  /* Newton on g(x) = 2 x sqrt(mu^2 + (lambda_f + x)^2) - CT from the hover value (Johnson, Helicopter
   * Theory, sec. 4.1: converges from sqrt(CT/2) for positive lambda). */
  x = sqrt(0.5 * ct);
  for (it = 1; it <= o->max_iter; it++) {
    double lam = lambda_f + x, s = sqrt(mu * mu + lam * lam);
    double g = 2.0 * x * s - ct, dg = 2.0 * s + 2.0 * x * lam / s;
    r_m2 = r_m1;
    r_m1 = fabs(g);
    if (!(s > 0.0) || !(dg != 0.0)) {
      undefined = 1;
      break;
    }
    dx = g / dg;
    x -= dx;
    if (!isfinite(x)) {
      undefined = 1;
      break;
    }
    if (fabs(dx) <= o->tol) {
      conv = 1;
      break;
    }
  }
  if (!conv) {
    /* Two ways to fail: the iteration limit cut a converging iteration short (the residual fell over the last
     * steps, up to three), or Newton does not settle: in descent (lambda_f < 0) g has a local maximum and, with
     * little edgewise flow, no root near the hover guess, and Newton cycles or meets g' = 0, the vortex-ring region
     * where momentum theory fails (Johnson, Helicopter Theory, sec. 4.1.2). */
    r_end = undefined ? -1.0 : momentum_residual(mu, lambda_f, ct, x);
    if (!undefined && r_end < r_m1 && (r_m2 < 0.0 || r_m1 < r_m2)) {
      st = AB_ERR(ctx, AB_E_NO_CONVERGENCE,
                  "inflow: momentum inflow did not converge in %d iterations (CT = %g, mu = %g, lambda_f = %g): the "
                  "iteration limit was reached with the residual still decreasing (|2 lambda_i V - CT| = %.3g, last "
                  "step %.3g, tolerance %g): raise max_iter (now %d)",
                  o->max_iter, ct, mu, lambda_f, r_end, fabs(dx), o->tol, o->max_iter);
    } else if (lambda_f < 0.0) {
      st = AB_ERR(ctx, AB_E_NO_CONVERGENCE,
                  "inflow: momentum inflow did not converge in %d iterations (CT = %g, mu = %g, lambda_f = %g): the "
                  "Newton iteration %s (|2 lambda_i V - CT| = %.3g) in descent: momentum theory has no solution here "
                  "(vortex-ring state?)",
                  it > o->max_iter ? o->max_iter : it, ct, mu, lambda_f,
                  undefined ? "met a zero slope" : "oscillates without settling", undefined ? r_m1 : r_end);
    } else {
      st = AB_ERR(ctx, AB_E_NO_CONVERGENCE,
                  "inflow: momentum inflow did not converge in %d iterations (CT = %g, mu = %g, lambda_f = %g): the "
                  "Newton iteration %s (|2 lambda_i V - CT| = %.3g) although it converges for lambda_f >= 0: check CT "
                  "and mu, or a tolerance below rounding (now %g)",
                  it > o->max_iter ? o->max_iter : it, ct, mu, lambda_f,
                  undefined ? "met a zero slope" : "does not settle", undefined ? r_m1 : r_end, o->tol);
    }
    goto cleanup;
  }
done:
  *u = x;
  if (iters) *iters = it;
cleanup:
  return st;
}

void ab_aero_inflow_mass_flow(double mu, double lambda_f, double u, double *vt, double *v, double *chi) {
  /* seed 004 eqs 15, 16, 20: V_T = sqrt(mu^2 + lambda^2), V = (mu^2 + (lambda + lambda_m) lambda) / V_T,
   * lambda = lambda_f + lambda_m; chi = atan(mu / |lambda|) from the disk normal. */
  double lam = lambda_f + u, t = sqrt(mu * mu + lam * lam);
  *vt = t;
  *v = t > 0.0 ? (mu * mu + (lam + u) * lam) / t : 0.0;
  *chi = atan2(mu, fabs(lam));
}

ab_status ab_aero_inflow_create(ab_ctx *ctx, const ab_aero_inflow_opts *opts, ab_aero_inflow **out) {
  ab_status st = AB_OK;
  ab_aero_inflow *f = NULL;
  ab_aero_inflow_opts o;
  AB_CHECK(out != NULL, AB_E_USAGE, "inflow: create needs an output pointer");
  *out = NULL;
  if (opts)
    o = *opts;
  else
    ab_aero_inflow_opts_default(&o);
  AB_CHECK(o.model == AB_AERO_INFLOW_UNIFORM || o.model == AB_AERO_INFLOW_PETERS_HAQUANG ||
               o.model == AB_AERO_INFLOW_PETERS_HE,
           AB_E_INPUT, "inflow: unknown model %d (expected uniform, peters-haquang or peters-he)", (int)o.model);
  AB_CHECK(isfinite(o.ground_height) && o.ground_height >= 0.0, AB_E_INPUT,
           "inflow: ground height must be >= 0 [hub height / R, 0 = out of ground effect], got %g", o.ground_height);
  AB_CHECK(isfinite(o.tol) && o.tol > 0.0, AB_E_INPUT, "inflow: tolerance must be > 0, got %g", o.tol);
  AB_CHECK(o.max_iter >= 1, AB_E_INPUT, "inflow: max_iter must be >= 1, got %d", o.max_iter);
  AB_CHECK(isfinite(o.skew_tol) && o.skew_tol >= 0.0, AB_E_INPUT, "inflow: skew_tol must be >= 0 rad, got %g",
           o.skew_tol);
  AB_ALLOC(f, 1);
  f->o = o;
  f->kg = ab_aero_inflow_ground_factor(o.ground_height);
  f->ops = o.model == AB_AERO_INFLOW_UNIFORM          ? &ab_aero_inflow_ops_uniform
           : o.model == AB_AERO_INFLOW_PETERS_HAQUANG ? &ab_aero_inflow_ops_peters_haquang
                                                      : &ab_aero_inflow_ops_peters_he;
  AB_TRY(f->ops->setup(ctx, f));
  *out = f;
  f = NULL;
cleanup:
  ab_aero_inflow_destroy(&f);
  return st;
}

void ab_aero_inflow_destroy(ab_aero_inflow **pf) {
  ab_aero_inflow *f;
  if (!pf || !*pf) return;
  f = *pf;
  ab_free(f->sm);
  ab_free(f->sn);
  ab_free(f->twin);
  ab_free(f->coff);
  ab_free(f->ccnt);
  ab_free(f->coef);
  ab_free(f->K);
  ab_free(f->ir1);
  ab_free(f->ir2);
  ab_free(f->gam);
  ab_free(f->linv_c);
  ab_free(f->linv_s);
  ab_free(f->lbuild);
  ab_free(f->lwork);
  ab_free(f->ipiv);
  ab_free(f->y);
  ab_free(f->fws);
  ab_free(f->xws);
  ab_free(f->zws);
  ab_free(f);
  *pf = NULL;
}

ab_aero_inflow_kind ab_aero_inflow_kind_get(const ab_aero_inflow *f) { return f->o.model; }
const char *ab_aero_inflow_name(const ab_aero_inflow *f) { return f->ops->name; }
int ab_aero_inflow_nstates(const ab_aero_inflow *f) { return f->ns; }
int ab_aero_inflow_nforcing(const ab_aero_inflow *f) { return f->nf; }

ab_status ab_aero_inflow_state_label(ab_ctx *ctx, const ab_aero_inflow *f, int i, int *m, int *n, int *is_sin) {
  ab_status st = AB_OK;
  static const int m3[3] = {0, 1, 1}, n3[3] = {1, 2, 2}, s3[3] = {0, 1, 0};
  AB_CHECK(i >= 0 && i < f->ns, AB_E_USAGE, "inflow: state index %d outside 0..%d", i, f->ns - 1);
  if (f->o.model == AB_AERO_INFLOW_PETERS_HE) {
    *m = f->sm[i];
    *n = f->sn[i];
    *is_sin = i >= f->ncos;
  } else {
    *m = m3[i];
    *n = n3[i];
    *is_sin = s3[i];
  }
cleanup:
  return st;
}

void ab_aero_inflow_stats_get(const ab_aero_inflow *f, ab_aero_inflow_stats *stats) { *stats = f->stats; }

void ab_aero_inflow_forcing_zero(const ab_aero_inflow *f, double *forcing) {
  for (int i = 0; i < f->nf; i++) forcing[i] = 0.0;
}

void ab_aero_inflow_forcing_add(const ab_aero_inflow *f, double r, double psi, double dr, double lift,
                                double *forcing) {
  f->ops->forcing_add(f, r, psi, dr, lift, forcing);
}

void ab_aero_inflow_forcing_loads(const ab_aero_inflow *f, double ct, double cmx, double cmy, double *forcing) {
  f->ops->forcing_loads(f, ct, cmx, cmy, forcing);
}

ab_status ab_aero_inflow_deriv(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                               const double *forcing, double *xdot) {
  ab_status st = AB_OK;
  for (int i = 0; i < f->ns; i++)
    AB_CHECK(isfinite(x[i]), AB_E_NUMERIC, "inflow: state %d is not finite (%g): the coupled solution diverged", i,
             x[i]);
  AB_CHECK(isfinite(fl->mu) && fl->mu >= 0.0 && isfinite(fl->lambda_f), AB_E_INPUT,
           "inflow: flight condition needs mu >= 0 and a finite lambda_f, got mu = %g, lambda_f = %g", fl->mu,
           fl->lambda_f);
  f->stats.derivs++;
  AB_TRY(f->ops->deriv(ctx, f, fl, x, forcing, xdot));
cleanup:
  return st;
}

ab_status ab_aero_inflow_steady(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *forcing,
                                double *x, ab_aero_inflow_result *res) {
  ab_status st = AB_OK;
  ab_aero_inflow_result r;
  memset(&r, 0, sizeof r);
  AB_CHECK(isfinite(fl->mu) && fl->mu >= 0.0, AB_E_INPUT, "inflow: advance ratio mu must be >= 0, got %g", fl->mu);
  AB_CHECK(isfinite(fl->lambda_f), AB_E_INPUT, "inflow: free-stream inflow ratio must be finite, got %g", fl->lambda_f);
  for (int i = 0; i < f->nf; i++)
    AB_CHECK(isfinite(forcing[i]), AB_E_INPUT, "inflow: forcing entry %d is not finite (%g)", i, forcing[i]);
  AB_TRY(f->ops->steady(ctx, f, fl, forcing, x, &r));
  if (res) *res = r;
cleanup:
  return st;
}

ab_status ab_aero_inflow_steady_loads(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, double ct,
                                      double cmx, double cmy, double *x, ab_aero_inflow_result *res) {
  ab_status st = AB_OK;
  AB_CHECK(isfinite(ct) && isfinite(cmx) && isfinite(cmy), AB_E_INPUT,
           "inflow: loads must be finite, got CT = %g, CMx = %g, CMy = %g", ct, cmx, cmy);
  f->ops->forcing_loads(f, ct, cmx, cmy, f->fws);
  AB_TRY(ab_aero_inflow_steady(ctx, f, fl, f->fws, x, res));
cleanup:
  return st;
}

double ab_aero_inflow_eval(const ab_aero_inflow *f, const double *x, double r, double psi) {
  return f->ops->eval(f, x, r, psi);
}

void ab_aero_inflow_summary(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                            ab_aero_inflow_result *res) {
  memset(res, 0, sizeof *res);
  f->ops->summary(f, fl, x, res);
}

ab_status ab_aero_inflow_matrices(ab_ctx *ctx, const ab_aero_inflow *f, double chi, double *mass, double *gain) {
  ab_status st = AB_OK;
  AB_CHECK(isfinite(chi) && chi >= 0.0 && chi <= 0.5 * AB_PI, AB_E_INPUT,
           "inflow: wake skew angle must be in [0, 90] deg, got %g deg", chi / AB_DEG);
  AB_TRY(f->ops->matrices(ctx, f, chi, mass, gain));
cleanup:
  return st;
}

/* Forcing of the load-driven models (uniform, Peters-HaQuang): {CT, CMx, CMy} accumulated from the section lift per
 * unit span (nondimensional as in aero/README.md "Inflow"), or given directly. */
void ab_aero_inflow_loads3_forcing_add(const ab_aero_inflow *f, double r, double psi, double dr, double lift,
                                       double *F) {
  (void)f;
  F[0] += lift * dr / AB_PI;
  F[1] += lift * r * sin(psi) * dr / AB_PI;
  F[2] -= lift * r * cos(psi) * dr / AB_PI;
}

void ab_aero_inflow_loads3_forcing_loads(const ab_aero_inflow *f, double ct, double cmx, double cmy, double *F) {
  (void)f;
  F[0] = ct;
  F[1] = cmx;
  F[2] = cmy;
}
