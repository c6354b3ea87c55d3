/* The modal-reduced aeroelastic rotor loop: state, right-hand side, RK4 step, outputs, hub loads.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Equations: coupling/ab_coupling.h. State y = [q_0, q'_0, ..., q_{Nb-1}, q'_{Nb-1}, inflow], time in s.
 *
 * Inflow: the aero module's inflow models through their interface (aero/ab_aero.h, INFLOW section):
 * the forcing is accumulated from every blade station's lift, the state derivative (time Omega t) is
 * integrated with the blades; the uniform momentum model is algebraic and is re-solved (Newton on the
 * momentum equation) from the loads after every step.
 */
#define _POSIX_C_SOURCE 200809L
#include <cblas.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "coupling/coupling_impl.h"

void ab_coupling_opts_default(ab_coupling_opts *o) {
  o->dpsi = 0.0;
  o->H = 0.0;
  o->omega = 0.0;
  o->diverge_tip = 1.0;
  o->fixed_inflow = 0;
  o->lambda_fixed = 0.0;
  o->inflow_cache = 1;
  o->integrator = AB_COUPLING_AUTO;
  o->input_history = AB_COUPLING_INPUT_KEEP;
}

void ab_coupling_rotor_destroy(ab_coupling_rotor **rotor) {
  if (!rotor || !*rotor) return;
  ab_coupling_rotor *r = *rotor;
  ab_aero_be_destroy(&r->be);
  ab_aero_inflow_destroy(&r->inflow);
  ab_free(r->forcing);
  ab_free(r->fm);
  ab_free(r->fs);
  ab_free(r->xm);
  ab_free(r->xs);
  ab_free(r->A);
  ab_free(r->B);
  ab_free(r->xdot);
  ab_aero_airfoil_set_destroy(&r->afset);
  ab_free(r->Minv);
  ab_free(r->Kt);
  ab_free(r->Ct);
  ab_free(r->A21);
  ab_free(r->A22);
  ab_free(r->gq);
  ab_free(r->Jaq);
  ab_free(r->Jaqd);
  ab_free(r->etd_X);
  ab_free(r->etd_E);
  ab_free(r->etd_E2);
  ab_free(r->etd_phi);
  ab_free(r->etd_F1);
  ab_free(r->etd_F2);
  ab_free(r->etd_F3);
  ab_free(r->etd_P2);
  ab_free(r->etd_EW);
  ab_free(r->Jx);
  ab_free(r->ex_E);
  ab_free(r->ex_E2);
  ab_free(r->ex_P2);
  ab_free(r->ex_F1);
  ab_free(r->ex_F2);
  ab_free(r->ex_F3);
  ab_free(r->ex_W);
  ab_free(r->etd_V);
  ab_free(r->etd_work);
  ab_free(r->etd_ipiv);
  for (int j = 0; j < 4; j++) ab_free(r->etd_N[j]);
  ab_free(r->ya);
  ab_free(r->jac);
  ab_free(r->sh_lu);
  ab_free(r->sh_y0);
  ab_free(r->sh_f0);
  ab_free(r->sh_yp);
  ab_free(r->sh_fp);
  ab_free(r->sh_best);
  ab_free(r->sh_ipiv);
  ab_free(r->y);
  ab_free(r->y0);
  ab_free(r->k1);
  ab_free(r->k2);
  ab_free(r->k3);
  ab_free(r->k4);
  ab_free(r->yt);
  ab_free(r->yrev);
  for (int j = 0; j < 4; j++) ab_free(r->fh[j]);
  ab_free(r->rre);
  ab_free(r->ytrim);
  ab_free(r->qdd);
  ab_free(r->Pq);
  ab_free(r->Pqd);
  ab_free(r->Pf);
  ab_free(r->kin);
  ab_free(r->kind);
  ab_free(r->ld);
  ab_free(r->Fall);
  ab_free(r->hint);
  ab_free(r->st_fz);
  ab_free(r->st_fy);
  ab_free(r->st_mx);
  ab_free(r->st_w);
  ab_free(r->st_v);
  ab_free(r->hubv);
  ab_free(r->lqP);
  ab_free(r->zD);
  ab_free(r->zq);
  ab_free(r->mhubv);
  ab_free(r->bz_E);
  ab_free(r->bz_E2);
  ab_free(r->bz_P2);
  ab_free(r->bz_F1);
  ab_free(r->bz_F2);
  ab_free(r->bz_F3);
  ab_free(r->bz_W);
  ab_free(r->bz_work);
  ab_free(r->bz_ipiv);
  ab_free(r);
  *rotor = NULL;
}

/* Ainv = A^-1 (n x n column-major) by LAPACK's LU solve against the identity; work n^2 + n. Non-zero if singular. */
static int invert(int n, const double *A, double *Ainv, double *work) {
  lapack_int *ipiv = (lapack_int *)(work + (size_t)n * (size_t)n);
  memcpy(work, A, (size_t)n * (size_t)n * sizeof *A);
  for (int i = 0; i < n * n; i++) Ainv[i] = 0.0;
  for (int i = 0; i < n; i++) Ainv[i + i * n] = 1.0;
  return LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, n, work, n, ipiv, Ainv, n) != 0;
}

static void update_matrices(ab_coupling_rotor *r) {
  const ab_modal_reduced *red = r->red;
  const int nn = r->n * r->n;
  const double W = r->Omega;
  for (int k = 0; k < nn; k++) {
    r->Kt[k] = r->H * red->Ke[k] + W * W * red->Komega[k];
    r->Ct[k] = red->C[k] + W * red->G[k];
  }
  /* A21 = -M~^-1 Kt, A22 = -M~^-1 Ct */
  const int n = r->n;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double a = 0.0, c = 0.0;
      for (int k = 0; k < n; k++) {
        a += r->Minv[i + k * n] * r->Kt[k + j * n];
        c += r->Minv[i + k * n] * r->Ct[k + j * n];
      }
      r->A21[i + j * n] = -a;
      r->A22[i + j * n] = -c;
    }
  r->etd_ok = 0;
}

/* Mass-weighted shape integrals for the hub-motion inertial loads. */
static void hub_vectors(ab_coupling_rotor *r) {
  const ab_modal_reduced *red = r->red;
  const int n = r->n;
  double *Au = r->hubv, *Av = Au + n, *Aw = Av + n, *Bu = Aw + n, *Bv = Bu + n, *Bw = Bv + n;
  for (int i = 0; i < 6 * n; i++) r->hubv[i] = 0.0;
  const size_t nn = (size_t)n * (size_t)n;
  for (size_t i = 0; i < 9 * nn; i++) r->lqP[i] = 0.0;
  r->lq_m = r->lq_s1 = r->lq_s2 = 0.0;
  for (int j = 0; j < red->n_lq; j++) {
    const double dm = red->lq_dm[j], x = red->lq_r[j];
    const double *U[3] = {red->lq_u + (size_t)j * n, red->lq_v + (size_t)j * n, red->lq_w + (size_t)j * n};
    r->lq_m += dm;
    r->lq_s1 += dm * x;
    r->lq_s2 += dm * x * x;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        double *P = r->lqP + (size_t)(3 * a + b) * nn;
        for (int i = 0; i < n; i++)
          for (int k = 0; k < n; k++) P[k + (size_t)i * n] += dm * U[a][k] * U[b][i];
      }
    for (int i = 0; i < n; i++) {
      const size_t at = (size_t)j * (size_t)n + (size_t)i;
      Au[i] += dm * red->lq_u[at];
      Av[i] += dm * red->lq_v[at];
      Aw[i] += dm * red->lq_w[at];
      Bu[i] += dm * x * red->lq_u[at];
      Bv[i] += dm * x * red->lq_v[at];
      Bw[i] += dm * x * red->lq_w[at];
    }
  }
}

static double trig(int m, int is_sin, double psi) { return is_sin ? sin(m * psi) : cos(m * psi); }

/* Find, for a quantity q(k, psi) sampled at every station, the harmonic (m, is_sin) with q = a_k T(psi);
 * a_k written to a[k * stride]. Returns 0 on success. sample(k, psi) through the inflow interface. */
typedef double (*sample_fn)(const ab_coupling_rotor *r, int k, int comp, double psi, double *work);
static int fit_harmonic(const ab_coupling_rotor *r, sample_fn sample, int comp, int hmax, int *m_out, int *s_out,
                        double *a, int stride, double *work) {
  static const double P[3] = {0.37, 1.91, 4.2};
  for (int m = 0; m <= hmax; m++)
    for (int sn = 0; sn < 2; sn++) {
      if (m == 0 && sn == 1) continue;
      int ok = 1;
      for (int k = 0; k < r->ns && ok; k++) {
        double v[3], big = 0.0;
        for (int p = 0; p < 3; p++) {
          v[p] = sample(r, k, comp, P[p], work);
          big = fmax(big, fabs(v[p]));
        }
        const double t0 = trig(m, sn, P[0]);
        if (fabs(t0) < 0.05) {
          ok = big == 0.0;
          a[(size_t)k * (size_t)stride] = 0.0;
          continue;
        }
        const double ak = v[0] / t0;
        for (int p = 1; p < 3 && ok; p++) ok = fabs(v[p] - ak * trig(m, sn, P[p])) <= 1e-12 * (big + 1e-300);
        a[(size_t)k * (size_t)stride] = ak;
      }
      if (ok) {
        *m_out = m;
        *s_out = sn;
        return 0;
      }
    }
  return 1;
}

static double sample_forcing(const ab_coupling_rotor *r, int k, int comp, double psi, double *work) {
  const double R = r->R;
  ab_aero_inflow_forcing_zero(r->inflow, work);
  ab_aero_inflow_forcing_add(r->inflow, r->red->st_r[k] / R, psi, ab_aero_be_station_width(r->be, k) / R, 1.0, work);
  return work[comp];
}

static double sample_state(const ab_coupling_rotor *r, int k, int comp, double psi, double *work) {
  for (int i = 0; i < r->ni; i++) work[i] = i == comp ? 1.0 : 0.0;
  return ab_aero_inflow_eval(r->inflow, work, r->red->st_r[k] / r->R, psi);
}

/* Tabulate the inflow at the stations; cache_on = 0 when a component does not fit a single harmonic. */
static ab_status inflow_cache_build(ab_ctx *ctx, ab_coupling_rotor *r) {
  ab_status st = AB_OK;
  double *work = NULL;
  const int nf = r->nforce, ni = r->ni;
  int hmax = 1;
  for (int i = 0; i < ni; i++) {
    int m, n, is_sin;
    if (ab_aero_inflow_state_label(ctx, r->inflow, i, &m, &n, &is_sin) == AB_OK && m > hmax) hmax = m;
  }
  if (hmax > AB_COUPLING_MAX_INFLOW) hmax = AB_COUPLING_MAX_INFLOW;
  r->hmax = hmax;
  AB_ALLOC(work, (size_t)(nf > ni ? nf : ni) + 1);
  AB_ALLOC(r->fm, nf);
  AB_ALLOC(r->fs, nf);
  AB_ALLOC(r->xm, ni);
  AB_ALLOC(r->xs, ni);
  AB_ALLOC(r->A, (size_t)r->ns * (size_t)nf);
  AB_ALLOC(r->B, (size_t)r->ns * (size_t)ni);
  r->cache_on = 1;
  for (int j = 0; j < nf && r->cache_on; j++)
    if (fit_harmonic(r, sample_forcing, j, hmax, &r->fm[j], &r->fs[j], r->A + j, nf, work)) r->cache_on = 0;
  for (int i = 0; i < ni && r->cache_on; i++)
    if (fit_harmonic(r, sample_state, i, hmax, &r->xm[i], &r->xs[i], r->B + i, ni, work)) r->cache_on = 0;
cleanup:
  ab_free(work);
  return st;
}

const char *ab_coupling_integrator_name(ab_coupling_integrator i) {
  switch (i) {
    case AB_COUPLING_RK4:
      return "rk4";
    case AB_COUPLING_ABM4:
      return "abm4";
    case AB_COUPLING_ETD:
      return "etd";
    case AB_COUPLING_ETDRK4:
      return "etdrk4";
    default:
      return "auto";
  }
}

ab_status ab_coupling_integrator_parse(ab_ctx *ctx, const char *name, ab_coupling_integrator *i) {
  ab_status st = AB_OK;
  static const ab_coupling_integrator all[] = {AB_COUPLING_AUTO, AB_COUPLING_ETD, AB_COUPLING_ETDRK4, AB_COUPLING_RK4,
                                               AB_COUPLING_ABM4};
  AB_CHECK(name, AB_E_USAGE, "integrator: missing name (etd, etdrk4, rk4, abm4 or auto)");
  for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
    if (strcmp(name, ab_coupling_integrator_name(all[k])) == 0) {
      *i = all[k];
      goto cleanup;
    }
  AB_CHECK(0, AB_E_USAGE, "unknown integrator \"%s\": expected etd, etdrk4, rk4, abm4 or auto", name);
cleanup:
  return st;
}

/* Largest root modulus of the ABM4-PECE amplification polynomial for y' = lambda y at z = h lambda:
 * y_{n+1} = a0 y_n + a1 y_{n-1} + a2 y_{n-2} + a3 y_{n-3} (Durand-Kerner iteration on the quartic). */
static double abm4_root_max(double complex z) {
  const double complex c = z / 24.0, p = 9.0 * c;
  const double complex a[4] = {1.0 + 19.0 * c + p * (1.0 + 55.0 * c), -5.0 * c - 59.0 * p * c, c + 37.0 * p * c,
                               -9.0 * p * c};
  double complex r[4] = {0.4 + 0.9 * I, (0.4 + 0.9 * I) * (0.4 + 0.9 * I), 0, 0};
  r[2] = r[1] * r[0];
  r[3] = r[2] * r[0];
  for (int it = 0; it < 500; it++) {
    double moved = 0.0;
    for (int i = 0; i < 4; i++) {
      const double complex x = r[i];
      const double complex f = ((((x - a[0]) * x - a[1]) * x - a[2]) * x - a[3]);
      double complex d = 1.0;
      for (int j = 0; j < 4; j++)
        if (j != i) d *= x - r[j];
      const double complex dx = f / d;
      r[i] = x - dx;
      moved = fmax(moved, cabs(dx));
    }
    if (moved < 1e-15) break;
  }
  double m = 0.0;
  for (int i = 0; i < 4; i++) m = fmax(m, cabs(r[i]));
  return m;
}

/* 1 when z = h s lies in the stability region of the explicit integrator (RK4: |1 + z + z^2/2 + z^3/6 + z^4/24| <= 1;
 * ABM4-PECE: every root of its amplification quartic inside the unit circle), up to the tolerance below. */
static int explicit_stable(ab_coupling_integrator integ, double complex z, double steps_per_rev) {
  double amp;
  if (integ == AB_COUPLING_ABM4) {
    amp = abm4_root_max(z);
  } else {
    const double complex R = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
    amp = cabs(R);
  }
  /* a numerical growth below 0.1 % per revolution is accepted: ABM4 amplifies undamped modes that slightly, and
   * light aerodynamic or structural damping outweighs it */
  return steps_per_rev * log(amp) <= 1e-3;
}

/* Explicit integrators: the eigenvalues s of the linear modal system z' = A z (per blade, z = [q; q']) against the
 * method's stability region at the step; sets expl_mode (-1 when stable), its per-rev frequency and the largest
 * stable dpsi. */
static void explicit_check(ab_coupling_rotor *r) {
  r->expl_mode = -1;
  if (r->integ != AB_COUPLING_RK4 && r->integ != AB_COUPLING_ABM4) return;
  const int n = r->n, m = 2 * n;
  double *Am = r->etd_work, *wr = Am + (size_t)m * m, *wi = wr + m, *work = wi + m;
  for (int i = 0; i < m * m; i++) Am[i] = 0.0;
  for (int i = 0; i < n; i++) Am[i + (n + i) * m] = 1.0;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      Am[(n + i) + j * m] = r->A21[i + j * n];
      Am[(n + i) + (n + j) * m] = r->A22[i + j * n];
    }
  if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', m, Am, m, wr, wi, NULL, 1, NULL, 1, work, 8 * m) != 0) return;
  double worst = -1.0;
  for (int k = 0; k < m; k++) {
    const double complex s = wr[k] + I * wi[k];
    if (explicit_stable(r->integ, r->dt * s, r->spr) || cabs(s) <= worst) continue;
    worst = cabs(s);
    /* the kept mode of that frequency */
    int best = 0;
    for (int i = 1; i < n; i++)
      if (fabs(r->red->freq[i] - fabs(wi[k])) < fabs(r->red->freq[best] - fabs(wi[k]))) best = i;
    r->expl_mode = best;
    r->expl_per_rev = fabs(wi[k]) / r->Omega;
  }
  if (r->expl_mode < 0) return;
  /* largest stable fraction c of the step (bisection; stability regions are star-shaped about 0 along a ray here) */
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 60; it++) {
    const double c = 0.5 * (lo + hi);
    int ok = 1;
    for (int k = 0; k < m && ok; k++) ok = explicit_stable(r->integ, c * r->dt * (wr[k] + I * wi[k]), r->spr / c);
    if (ok)
      lo = c;
    else
      hi = c;
  }
  r->expl_dpsi = lo * r->dpsi;
}

/* AB_E_USAGE when the explicit integrator is unstable for a kept mode at the step (explicit_check). */
static ab_status integrator_status(ab_ctx *ctx, const ab_coupling_rotor *r) {
  ab_status st = AB_OK;
  AB_CHECK(r->expl_mode < 0, AB_E_USAGE,
           "the %s integrator is unstable at dpsi = %.4g deg for kept mode %d (%.4g per rev, %.4g Hz): its largest "
           "stable step is dpsi = %.4g deg; use the default exponential integrator (etd), a smaller dpsi or fewer "
           "modes",
           ab_coupling_integrator_name(r->integ), r->dpsi / AB_DEG, r->expl_mode + 1, r->expl_per_rev,
           r->expl_per_rev * r->Omega / (2.0 * AB_PI), r->expl_dpsi / AB_DEG);
cleanup:
  return st;
}

/* The inflow states of y at the steady inflow of the rigid (q = 0) rotor's loads at azimuth psi: fixed point loads at
 * the inflow -> steady inflow of those loads (uses k1, yt). */
static ab_status momentum_inflow(ab_ctx *ctx, ab_coupling_rotor *r, double psi, double *y) {
  ab_status st = AB_OK;
  double *x = y + 2 * r->n * r->nb;
  for (int it = 0; it < 200; it++) {
    AB_TRY(ab_coupling_rhs(ctx, r, psi, y, r->k1));
    const int pos = r->ct_aero > 0.0;
    AB_TRY(ab_coupling_inflow_steady(ctx, r, pos ? r->ct_aero : 0.0, pos ? r->cmx_aero : 0.0, pos ? r->cmy_aero : 0.0,
                                     r->yt));
    double dmax = 0.0;
    for (int i = 0; i < r->ni; i++) {
      const double d = r->yt[i] - x[i];
      dmax = fmax(dmax, fabs(d));
      x[i] += 0.5 * d;
    }
    if (dmax < 1e-13) break;
  }
cleanup:
  return st;
}

/* The aerodynamic stiffness and damping of one blade, Jaq = d g / d q and Jaqd = d g / d q' (g = M~^-1 F), by central
 * differences about the undeflected blade with zero inflow states at the current controls and flight condition (tip
 * deflection steps of 1e-6 R, rates Omega times that), averaged over the azimuths 0, 90, 180, 270 deg (so that the
 * set-up depends on the operating point only, not on the state): the exponential integrators propagate them exactly
 * with the structure, so that the forcing they extrapolate is only the rest (for modes far above the rotor speed, their
 * aerodynamic damping is what an extrapolated forcing could not follow). */
static ab_status aero_jacobian(ab_ctx *ctx, ab_coupling_rotor *r) {
  ab_status st = AB_OK;
  const int n = r->n, ny = r->ny, naz = 4, nq = 2 * n * r->nb, ni = r->ni;
  const int dyn = r->inflow && !r->inflow_uniform && ni > 0;
  for (int k = 0; k < n * n; k++) r->Jaq[k] = r->Jaqd[k] = 0.0;
  for (int k = 0; k < ni * ni; k++) r->Jx[k] = 0.0;
  if (!r->aero_on) return AB_OK;
  r->body_lock = 1; /* the blade's own aerodynamics, without the body's reaction */
  double *y0 = r->ya, *y = r->sh_yp, *gp = r->sh_fp, *xp = r->sh_best;
  /* the linearisation point: undeflected blades, the dynamic inflow at the steady inflow of their loads */
  for (int k = 0; k < ny; k++) y0[k] = 0.0;
  if (dyn) AB_TRY(momentum_inflow(ctx, r, 0.0, y0));
  for (int a = 0; a < naz; a++) {
    const double psi = 2.0 * AB_PI * a / naz;
    for (int j = 0; j < 2 * n; j++) {
      const int i = j % n;
      const double tip = fmax(fmax(fabs(r->red->tip_w[i]), fabs(r->red->tip_v[i])), r->R * fabs(r->red->tip_phi[i]));
      const double d = 1e-6 * r->R / (tip > 0.0 ? tip : 1.0) * (j >= n ? r->Omega : 1.0);
      memcpy(y, y0, (size_t)ny * sizeof *y);
      y[j] += d;
      AB_TRY(ab_coupling_rhs(ctx, r, psi, y, r->k2));
      memcpy(gp, r->gq, (size_t)n * sizeof *gp);
      y[j] -= 2.0 * d;
      AB_TRY(ab_coupling_rhs(ctx, r, psi, y, r->k2));
      double *J = j >= n ? r->Jaqd : r->Jaq;
      for (int k = 0; k < n; k++) J[k + (size_t)i * n] += (gp[k] - r->gq[k]) / (2.0 * d) / naz;
    }
    /* the inflow states' own linear part d x' / d x (through the loads they induce): steps of 1e-6 of the largest */
    if (dyn) {
      double sx = 1e-4;
      for (int i = 0; i < ni; i++) sx = fmax(sx, fabs(y0[nq + i]));
      const double d = 1e-6 * sx;
      for (int j = 0; j < ni; j++) {
        memcpy(y, y0, (size_t)ny * sizeof *y);
        y[nq + j] += d;
        AB_TRY(ab_coupling_rhs(ctx, r, psi, y, r->k2));
        memcpy(xp, r->k2 + nq, (size_t)ni * sizeof *xp);
        y[nq + j] -= 2.0 * d;
        AB_TRY(ab_coupling_rhs(ctx, r, psi, y, r->k2));
        for (int k = 0; k < ni; k++) r->Jx[k + (size_t)j * ni] += (xp[k] - r->k2[nq + k]) / (2.0 * d) / naz;
      }
    }
  }
cleanup:
  r->body_lock = 0;
  r->eval_ok = 0;
  return st;
}

/* Integrator and its set-up for the current Omega, H and step: the ETD weights, or the explicit stability check. */
static ab_status step_setup(ab_ctx *ctx, ab_coupling_rotor *r, int new_point) {
  ab_status st = AB_OK;
  /* AUTO: ETD-AB4; with body dofs or a free rotor speed ETDRK4, whose stages evaluate the body-blade inertial
   * coupling (the body's or the shaft's acceleration follows the blades' structural accelerations, up to the highest
   * kept mode) where AB4 would extrapolate it: AB4's stability interval on the imaginary axis (0.43 h omega) is
   * exceeded by the kept modes (a free-speed hingeless rotor with 8 modes at 3 deg diverged within 40 steps) */
  r->integ =
      r->opts.integrator == AB_COUPLING_AUTO ? (r->nz > 0 ? AB_COUPLING_ETDRK4 : AB_COUPLING_ETD) : r->opts.integrator;
  if (r->integ == AB_COUPLING_ETD || r->integ == AB_COUPLING_ETDRK4) {
    r->expl_mode = -1;
    if (new_point) AB_TRY(aero_jacobian(ctx, r));
    AB_CHECK(ab_coupling_etd_build(r) == 0, AB_E_NUMERIC,
             "the matrix exponential of the modal system failed (non-finite modal matrices at Omega = %g rad/s?)",
             r->Omega);
    AB_CHECK(ab_coupling_etd_inflow_build(r) == 0, AB_E_NUMERIC,
             "the inflow model's linear part at Omega = %g rad/s has no eigenvector basis (exponential weights)",
             r->Omega);
    r->etd_ok = 1;
  } else {
    explicit_check(r);
    AB_TRY(integrator_status(ctx, r));
  }
cleanup:
  return st;
}

static ab_status integrator_setup(ab_ctx *ctx, ab_coupling_rotor *r) { return step_setup(ctx, r, 1); }

ab_status ab_coupling_rotor_set_step(ab_ctx *ctx, ab_coupling_rotor *r, double dt) {
  ab_status st = AB_OK;
  AB_CHECK(r && isfinite(dt) && dt > 0.0 && r->Omega * dt <= AB_PI / 4.0, AB_E_USAGE,
           "time step %g s: expected > 0 and at most 45 deg of azimuth (%g s at %g rad/s)", dt,
           r ? AB_PI / 4.0 / r->Omega : 0.0, r ? r->Omega : 0.0);
  if (dt == r->dt) goto cleanup;
  r->dt = dt;
  r->dpsi = r->Omega * dt;
  ab_coupling_rotor_history_reset(r);
  AB_TRY(step_setup(ctx, r, 0));
cleanup:
  return st;
}

ab_coupling_integrator ab_coupling_rotor_integrator(const ab_coupling_rotor *r) { return r->integ; }

/* The body dofs (state order x, y, pitch, roll of those listed) and the per-blade lag dampers of the model. */
static ab_status body_setup(ab_ctx *ctx, ab_coupling_rotor *r, const ab_input_model *model) {
  ab_status st = AB_OK;
  const ab_input_body *b = &model->body;
  r->nz = 0;
  if (b->present)
    for (int d = 0; d < AB_INPUT_BODY_NDOF; d++)
      if (b->active[d]) {
        r->zdof[r->nz] = d;
        r->zM[r->nz] = b->mass[d];
        r->zK[r->nz] = b->stiffness[d];
        r->zC[r->nz] = b->damping[d];
        r->nz++;
      }
  r->zh = b->hub_height;
  r->nz_body = r->nz;
  r->sp_mode = model->rotor.speed_dof;
  r->sp_I = model->rotor.inertia;
  if (r->sp_mode == AB_INPUT_SPEED_GOVERNED) {
    r->sp_Kp = model->rotor.gov_gain;
    r->sp_Ki = model->rotor.gov_integral;
    r->sp_Qmax = model->rotor.gov_torque_max;
  }
  const ab_input_root *rt = &model->root;
  int on = 0, off = 0;
  for (int k = 0; k < r->nb; k++) {
    r->damper_off[k] = rt->n_lag_dampers == r->nb && rt->lag_dampers[k] == 0;
    if (r->damper_off[k])
      off++;
    else
      on++;
  }
  r->blades_differ = on > 0 && off > 0 && r->red->lag_damper > 0.0;
  AB_CHECK_AT(off == 0 || r->red->lag_damper > 0.0, AB_E_INPUT, rt->dampers_loc,
              "blade.root.lag_dampers marks inoperative dampers but the blade has no lag damper (blade.root.lag_damper "
              "is %g N m s/rad)",
              rt->lag_damper);
cleanup:
  return st;
}

ab_status ab_coupling_rotor_create(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red,
                                   const ab_coupling_opts *opts, ab_coupling_rotor **rotor) {
  ab_status st = AB_OK;
  ab_coupling_rotor *r = NULL;
  double *work = NULL;
  AB_CHECK(model && red && rotor, AB_E_USAGE, "ab_coupling_rotor_create: NULL argument");
  *rotor = NULL;
  AB_CHECK_AT(model->rotor.blades >= 1 && model->rotor.blades <= AB_COUPLING_MAX_BLADES, AB_E_INPUT, model->rotor.loc,
              "rotor.blades = %d: the aeroelastic loop handles 1 to %d blades", model->rotor.blades,
              AB_COUPLING_MAX_BLADES);
  AB_ALLOC(r, 1);
  r->model = model;
  r->red = red;
  if (opts)
    r->opts = *opts;
  else
    ab_coupling_opts_default(&r->opts);
  r->nb = model->rotor.blades;
  r->n = red->n;
  AB_CHECK(red->n >= 1 && red->n <= 64, AB_E_USAGE, "the aeroelastic loop handles 1 to 64 modes per blade (got %d)",
           red->n);
  r->Omega = r->opts.omega > 0.0 ? r->opts.omega : model->rotor.omega;
  AB_CHECK_AT(r->Omega > 0.0, AB_E_INPUT, model->rotor.omega_loc,
              "rotor speed must be > 0 for the aeroelastic loop (got %g rad/s)", r->Omega);
  r->H = r->opts.H > 0.0 ? r->opts.H : red->H_ref;
  r->R = model->rotor.radius;
  r->e = model->root.offset;
  {
    double dpsi = r->opts.dpsi > 0.0 ? r->opts.dpsi : model->simulation.dpsi;
    if (!(dpsi > 0.0)) dpsi = 2.0 * AB_DEG;
    AB_CHECK_AT(dpsi <= AB_PI / 4.0, AB_E_INPUT, model->simulation.loc,
                "simulation.dpsi = %g deg is too coarse for the RK4 loop; expected at most 45 deg", dpsi / AB_DEG);
    r->spr = (int)floor(2.0 * AB_PI / dpsi + 0.5);
    r->dpsi = 2.0 * AB_PI / r->spr;
    r->dt = r->dpsi / r->Omega;
  }
  if (!model->aero.present) r->opts.fixed_inflow = 1; /* no aerodynamics: the structure (and body) alone */
  if (!r->opts.fixed_inflow) {
    ab_aero_inflow_opts io;
    AB_TRY(ab_aero_inflow_opts_from_input(ctx, &model->aero, &io));
    AB_TRY(ab_aero_inflow_create(ctx, &io, &r->inflow));
    r->inflow_uniform = ab_aero_inflow_kind_get(r->inflow) == AB_AERO_INFLOW_UNIFORM;
    r->ni = ab_aero_inflow_nstates(r->inflow);
    r->nforce = ab_aero_inflow_nforcing(r->inflow);
    AB_CHECK(r->ni <= AB_COUPLING_MAX_INFLOW, AB_E_USAGE, "inflow model with %d states: the loop handles up to %d",
             r->ni, AB_COUPLING_MAX_INFLOW);
    AB_ALLOC(r->forcing, r->nforce > 0 ? r->nforce : 1);
    AB_ALLOC(r->xdot, r->ni > 0 ? r->ni : 1);
  }
  r->zoff = 2 * r->n * r->nb + r->ni;
  AB_TRY(body_setup(ctx, r, model));
  r->ny = r->zoff + 2 * r->nz;
  r->aero_on = model->aero.present;

  if (model->aero.present) {
    AB_TRY(ab_aero_airfoil_set_create(ctx, model, &r->afset));
    ab_aero_be_opts bo;
    ab_aero_be_opts_from_model(model, &bo);
    if (bo.radius <= 0.0) bo.radius = model->rotor.radius;
    r->beo = bo;
    r->rho = bo.density;
    AB_TRY(ab_aero_be_create(ctx, model, r->afset, &bo, &r->be));
    r->ns = ab_aero_be_station_count(r->be);
  } else {
    r->rho = model->operating.density > 0.0 ? model->operating.density : 1.225;
    r->ns = 0;
  }
  AB_CHECK(!model->aero.present || red->n_st == r->ns, AB_E_USAGE,
           "the reduced blade has mode shapes at %d stations, the model's blade element %d (aero.stations)", red->n_st,
           r->ns);
  for (int k = 0; k < r->ns; k++) {
    const double rk = ab_aero_be_station(r->be, k)->r;
    AB_CHECK(fabs(rk - red->st_r[k]) <= 1e-9 * r->R, AB_E_USAGE,
             "reduced-blade station %d at r = %.9g m differs from the blade-element station at %.9g m", k, red->st_r[k],
             rk);
  }
  /* state storage for the largest layout: with the rotor-speed states (ab_coupling_rotor_set_speed_free) */
  const int nz_max = r->nz_body + (r->sp_mode != AB_INPUT_SPEED_FIXED);
  const size_t nn = (size_t)r->n * (size_t)r->n, ny = (size_t)(r->zoff + 2 * nz_max),
               nbs = (size_t)r->nb * (size_t)r->ns;
  AB_ALLOC(r->Minv, nn);
  AB_ALLOC(r->Kt, nn);
  AB_ALLOC(r->Ct, nn);
  AB_ALLOC(r->A21, nn);
  AB_ALLOC(r->A22, nn);
  AB_ALLOC(r->gq, (size_t)r->nb * (size_t)r->n);
  AB_ALLOC(r->Jaq, nn);
  AB_ALLOC(r->Jaqd, nn);
  AB_ALLOC(work, 2 * nn + (size_t)r->n);
  AB_CHECK(invert(r->n, red->M, r->Minv, work) == 0, AB_E_SINGULAR,
           "the reduced modal mass matrix is singular: check the modes given to the reduction");
  AB_ALLOC(r->y, ny);
  AB_ALLOC(r->y0, ny);
  AB_ALLOC(r->k1, ny);
  AB_ALLOC(r->k2, ny);
  AB_ALLOC(r->k3, ny);
  AB_ALLOC(r->k4, ny);
  AB_ALLOC(r->yt, ny);
  AB_ALLOC(r->yrev, ny);
  for (int j = 0; j < 4; j++) AB_ALLOC(r->fh[j], ny);
  AB_ALLOC(r->rre, ny * (AB_COUPLING_RRE_MAX + 2));
  AB_ALLOC(r->ytrim, ny);
  AB_ALLOC(r->qdd, (size_t)r->nb * (size_t)r->n);
  AB_ALLOC(r->Pq, 5 * (size_t)r->ns * (size_t)r->n);
  AB_ALLOC(r->Pqd, 2 * (size_t)r->ns * (size_t)r->n);
  AB_ALLOC(r->Pf, 3 * (size_t)r->ns * (size_t)r->n);
  AB_ALLOC(r->kin, 5 * nbs);
  AB_ALLOC(r->kind, 2 * nbs);
  AB_ALLOC(r->ld, 3 * nbs);
  AB_ALLOC(r->Fall, (size_t)r->nb * (size_t)r->n);
  for (int k = 0; k < r->ns; k++)
    for (int i = 0; i < r->n; i++) {
      const size_t ki = (size_t)k * (size_t)r->n + (size_t)i;
      const double *src[5] = {red->shape_w, red->shape_v, red->shape_phi, red->slope_w, red->slope_v};
      for (int c = 0; c < 5; c++) r->Pq[(size_t)(5 * k + c) + (size_t)i * 5 * (size_t)r->ns] = src[c][ki];
      for (int c = 0; c < 2; c++) r->Pqd[(size_t)(2 * k + c) + (size_t)i * 2 * (size_t)r->ns] = src[c][ki];
      for (int c = 0; c < 3; c++) r->Pf[(size_t)k * 3 * (size_t)r->n + (size_t)c * r->n + i] = src[c][ki];
    }
  AB_ALLOC(r->hint, 2 * nbs);
  AB_ALLOC(r->st_fz, nbs);
  AB_ALLOC(r->st_fy, nbs);
  AB_ALLOC(r->st_mx, nbs);
  AB_ALLOC(r->st_w, nbs);
  AB_ALLOC(r->st_v, nbs);
  AB_ALLOC(r->hubv, 6 * (size_t)r->n);
  AB_ALLOC(r->lqP, 9 * nn);
  AB_ALLOC(r->zq, (size_t)r->nb * 8 * (size_t)r->n);
  {
    const size_t m = 2 * (size_t)r->n, mn = m * (size_t)r->n;
    r->nN = r->n * r->nb + r->ni + r->nz;
    const size_t nN_max = (size_t)(r->nN + nz_max - r->nz);
    AB_ALLOC(r->etd_X, m * m);
    AB_ALLOC(r->etd_E, m * m);
    AB_ALLOC(r->etd_E2, m * m);
    AB_ALLOC(r->etd_phi, 4 * mn);
    AB_ALLOC(r->etd_F1, mn);
    AB_ALLOC(r->etd_F2, mn);
    AB_ALLOC(r->etd_F3, mn);
    AB_ALLOC(r->etd_P2, mn);
    AB_ALLOC(r->etd_EW, 3 * m * m);
    {
      const size_t ni2 = (size_t)(r->ni > 0 ? r->ni : 1) * (size_t)(r->ni > 0 ? r->ni : 1);
      AB_ALLOC(r->Jx, ni2);
      AB_ALLOC(r->ex_E, ni2);
      AB_ALLOC(r->ex_E2, ni2);
      AB_ALLOC(r->ex_P2, ni2);
      AB_ALLOC(r->ex_F1, ni2);
      AB_ALLOC(r->ex_F2, ni2);
      AB_ALLOC(r->ex_F3, ni2);
      AB_ALLOC(r->ex_W, 4 * ni2);
    }
    AB_ALLOC(r->etd_V, 3 * m * (size_t)r->nb);
    AB_ALLOC(r->etd_work, ab_coupling_etd_work_size(r->n));
    AB_ALLOC(r->etd_ipiv, 6 * (size_t)r->n);
    for (int j = 0; j < 4; j++) AB_ALLOC(r->etd_N[j], nN_max);
    AB_ALLOC(r->ya, ny);
    AB_ALLOC(r->jac, ny * ny);
    AB_ALLOC(r->sh_lu, ny * ny);
    AB_ALLOC(r->sh_y0, ny);
    AB_ALLOC(r->sh_f0, ny);
    AB_ALLOC(r->sh_yp, ny);
    AB_ALLOC(r->sh_fp, ny);
    AB_ALLOC(r->sh_best, ny);
    AB_ALLOC(r->sh_ipiv, ny);
  }
  update_matrices(r);
  hub_vectors(r);
  {
    double tmax = 0.0;
    for (int i = 0; i < r->n; i++)
      tmax = fmax(tmax, fmax(fmax(fabs(red->tip_w[i]), fabs(red->tip_v[i])), r->R * fabs(red->tip_phi[i])));
    r->q_floor = 1e-9 * r->R / (tmax > 0.0 ? tmax : 1.0);
  }
  if (nz_max > 0) {
    const int nz = nz_max, m = 2 * nz;
    AB_ALLOC(r->zD, (size_t)r->nb * (size_t)r->n * (size_t)(nz + 1));
    AB_ALLOC(r->mhubv, 6 * (size_t)r->n);
    for (int a = 0; a < 6; a++)
      for (int i = 0; i < r->n; i++) {
        double g = 0.0;
        for (int j = 0; j < r->n; j++) g += r->Minv[i + j * r->n] * r->hubv[(size_t)a * r->n + j];
        r->mhubv[(size_t)a * r->n + i] = g;
      }
    AB_ALLOC(r->bz_E, (size_t)m * m);
    AB_ALLOC(r->bz_E2, (size_t)m * m);
    AB_ALLOC(r->bz_P2, (size_t)m * nz);
    AB_ALLOC(r->bz_F1, (size_t)m * nz);
    AB_ALLOC(r->bz_F2, (size_t)m * nz);
    AB_ALLOC(r->bz_F3, (size_t)m * nz);
    AB_ALLOC(r->bz_W, 3 * (size_t)m * m);
    AB_ALLOC(r->bz_work, ab_coupling_etd_body_work_size(nz));
    AB_ALLOC(r->bz_ipiv, 6 * (size_t)nz);
    /* the linear part's mass: the body's plus the blades' rigid-body mass (translation; pitch and roll: the blades'
     * mass at the hub height and the rotor disk's inertia about a diameter) */
    for (int k = 0; k < r->nz_body; k++) {
      const int tr = r->zdof[k] == AB_INPUT_BODY_X || r->zdof[k] == AB_INPUT_BODY_Y;
      r->zMt[k] = r->zM[k] + r->nb * (tr ? r->lq_m : r->lq_m * r->zh * r->zh + 0.5 * r->lq_s2);
      AB_CHECK_AT(r->zMt[k] > 0.0, AB_E_INPUT, model->body.loc,
                  "body %s: the body and blade mass (inertia) is zero; give body.%s.%s > 0",
                  ab_input_body_dof_name(r->zdof[k]), tr ? "mass" : "inertia", ab_input_body_dof_name(r->zdof[k]));
    }
  }
  if (r->inflow && r->opts.inflow_cache) AB_TRY(inflow_cache_build(ctx, r));
  r->ctrl.collective = model->operating.collective;
  r->ctrl.cyclic_c = model->operating.cyclic_c;
  r->ctrl.cyclic_s = model->operating.cyclic_s;
  r->mu = model->operating.mu;
  r->lambda_free = ab_aero_flight_lambda_free(model->operating.mu, model->operating.shaft_tilt);
  r->area = AB_PI * r->R * r->R;
  r->norm_T = r->rho * r->area * (r->Omega * r->R) * (r->Omega * r->R);
  r->Wa = r->Omega;
  AB_TRY(integrator_setup(ctx, r)); /* at the operating point: the exponential integrators' aerodynamic part */
  *rotor = r;
  r = NULL;
cleanup:
  ab_free(work);
  ab_coupling_rotor_destroy(&r);
  return st;
}

/* A sampled input changed: the evaluation cache is stale; the ABM4 history as opts.input_history says. */
static void input_changed(ab_coupling_rotor *r) {
  r->eval_ok = 0;
  if (r->opts.input_history == AB_COUPLING_INPUT_RESTART)
    ab_coupling_rotor_history_reset(r);
  else if (r->opts.input_history == AB_COUPLING_INPUT_REFRESH)
    r->hstale = 1;
}

void ab_coupling_rotor_set_controls(ab_coupling_rotor *r, const ab_coupling_controls *c) {
  r->ctrl = *c;
  input_changed(r);
}
void ab_coupling_rotor_get_controls(const ab_coupling_rotor *r, ab_coupling_controls *c) { *c = r->ctrl; }
void ab_coupling_rotor_set_flight(ab_coupling_rotor *r, double mu, double lambda_free) {
  r->mu = mu;
  r->lambda_free = lambda_free;
  input_changed(r);
}
void ab_coupling_rotor_set_hub(ab_coupling_rotor *r, const ab_coupling_hub *hub) {
  if (hub) {
    r->hub = *hub;
    r->has_hub = 1;
  } else {
    memset(&r->hub, 0, sizeof r->hub);
    r->has_hub = 0;
  }
  input_changed(r);
}
void ab_coupling_rotor_set_H(ab_coupling_rotor *r, double H) {
  if (H > 0.0) {
    r->H = H;
    update_matrices(r);
    /* a failure (the explicit integrator unstable at the new H) is reported by the next step */
    (void)integrator_setup(NULL, r);
  }
  ab_coupling_rotor_history_reset(r);
}
ab_status ab_coupling_rotor_set_omega(ab_ctx *ctx, ab_coupling_rotor *r, double omega) {
  ab_status st = AB_OK;
  AB_CHECK(r && isfinite(omega) && omega > 0.0, AB_E_USAGE, "rotor speed must be > 0 rad/s (got %g)", omega);
  /* what ab_coupling_rotor_create derives from Omega */
  r->Omega = omega;
  r->opts.omega = omega;
  r->dt = r->dpsi / omega;
  r->norm_T = r->rho * r->area * (omega * r->R) * (omega * r->R);
  r->Wa = omega + (r->sp_on ? r->y[r->zoff + 2 * r->nz - 1] : 0.0);
  update_matrices(r);
  ab_coupling_rotor_history_reset(r);
  AB_TRY(integrator_setup(ctx, r));
cleanup:
  return st;
}
ab_status ab_coupling_rotor_set_speed_free(ab_ctx *ctx, ab_coupling_rotor *r, int on, double q_ff) {
  ab_status st = AB_OK;
  AB_CHECK(r, AB_E_USAGE, "ab_coupling_rotor_set_speed_free: NULL rotor");
  AB_CHECK(!on || r->sp_mode != AB_INPUT_SPEED_FIXED, AB_E_USAGE,
           "the rotor speed is fixed in this model: give rotor.speed_dof: free or governed (and rotor.inertia)");
  r->sp_Qff = q_ff;
  if (!on != !r->sp_on) {
    const int nzb = r->nz_body;
    double *z = r->y + r->zoff;
    if (on) { /* [z; z'] -> [z, lead; z', dW] */
      memmove(z + nzb + 1, z + nzb, (size_t)nzb * sizeof *z);
      z[nzb] = 0.0;
      z[2 * nzb + 1] = 0.0;
      r->zdof[nzb] = AB_COUPLING_DOF_SPEED;
      r->zM[nzb] = r->sp_I;
      /* the linear part: the governor's PI as spring and damper, the blades' rigid inertia about the shaft */
      r->zK[nzb] = r->sp_mode == AB_INPUT_SPEED_GOVERNED ? r->sp_Ki : 0.0;
      r->zC[nzb] = r->sp_mode == AB_INPUT_SPEED_GOVERNED ? r->sp_Kp : 0.0;
      r->zMt[nzb] = r->sp_I + r->nb * r->lq_s2;
      AB_CHECK_AT(r->zMt[nzb] > 0.0, AB_E_INPUT, r->model->rotor.speed_dof_loc,
                  "free rotor speed: the rotor has no inertia about the shaft; give rotor.inertia > 0 [kg m^2]");
      r->nz = nzb + 1;
    } else {
      memmove(z + nzb, z + nzb + 1, (size_t)nzb * sizeof *z);
      r->nz = nzb;
    }
    r->sp_on = !!on;
    r->ny = r->zoff + 2 * r->nz;
    r->nN = r->n * r->nb + r->ni + r->nz;
    r->Wa = r->Omega;
    r->jac_ok = 0;
    AB_TRY(step_setup(ctx, r, 0));
  }
  ab_coupling_rotor_history_reset(r);
cleanup:
  return st;
}
ab_status ab_coupling_rotor_release_speed(ab_ctx *ctx, ab_coupling_rotor *r) {
  ab_status st = AB_OK;
  ab_coupling_output out;
  AB_TRY(ab_coupling_rotor_get(ctx, r, &out));
  AB_TRY(ab_coupling_rotor_set_speed_free(ctx, r, 1, fmax(0.0, -out.hub_fixed[5])));
cleanup:
  return st;
}
int ab_coupling_rotor_speed_free(const ab_coupling_rotor *r) { return r->sp_on; }
void ab_coupling_rotor_restart(ab_coupling_rotor *r) { ab_coupling_rotor_history_reset(r); }
void ab_coupling_rotor_freeze_inflow(ab_coupling_rotor *r, int frozen) {
  r->inflow_frozen = frozen;
  ab_coupling_rotor_history_reset(r);
}
void ab_coupling_rotor_set_aero(ab_coupling_rotor *r, int aero_on) {
  r->aero_on = aero_on && r->be;   /* a model without aerodynamics stays without */
  (void)integrator_setup(NULL, r); /* the exponential integrators' aerodynamic part; a failure shows at the next step */
  ab_coupling_rotor_history_reset(r);
}
int ab_coupling_axisym_hover(const ab_coupling_rotor *r) {
  return r->mu == 0.0 && r->lambda_free == 0.0 && !r->has_hub && !r->blades_differ && r->ctrl.cyclic_c == 0.0 &&
         r->ctrl.cyclic_s == 0.0;
}
int ab_coupling_rotor_n_state(const ab_coupling_rotor *r) { return r->ny; }
int ab_coupling_rotor_n_modes(const ab_coupling_rotor *r) { return r->n; }
int ab_coupling_rotor_n_blades(const ab_coupling_rotor *r) { return r->nb; }
void ab_coupling_rotor_state_get(const ab_coupling_rotor *r, double *y) { memcpy(y, r->y, (size_t)r->ny * sizeof *y); }
void ab_coupling_rotor_state_set(ab_coupling_rotor *r, const double *y) {
  memcpy(r->y, y, (size_t)r->ny * sizeof *y);
  ab_coupling_rotor_history_reset(r);
}
double ab_coupling_rotor_time(const ab_coupling_rotor *r) { return r->time; }
double ab_coupling_rotor_psi(const ab_coupling_rotor *r) { return r->psi; }
double ab_coupling_rotor_dpsi(const ab_coupling_rotor *r) { return r->dpsi; }
double ab_coupling_rotor_omega(const ab_coupling_rotor *r) { return r->Omega; }
int ab_coupling_rotor_steps_per_rev(const ab_coupling_rotor *r) { return r->spr; }

double ab_coupling_rotor_energy(const ab_coupling_rotor *r) {
  const int n = r->n;
  const double *M = r->red->M;
  double E = 0.0;
  for (int b = 0; b < r->nb; b++) {
    const double *q = r->y + (size_t)b * 2 * (size_t)n, *qd = q + n;
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) E += 0.5 * (qd[i] * M[i + j * n] * qd[j] + q[i] * r->Kt[i + j * n] * q[j]);
  }
  return E;
}

/* C (m x nb) = A X with A (m x k column-major) and X (k x nb, leading dimension ldx): the rhs's and the ETD step's
 * small products (k the modes or the station loads) by BLAS (its run-time dispatched kernels measured 20 % fewer
 * instructions per step than the compiler's loops of the same products). */
/* Hub-motion terms of blade b at azimuth psib, blade components: hub angular rate about the blade axis (wbx) and the
 * angular acceleration (wdy, wdz), linear acceleration ex; from the hub motion h (NULL: none). The hub's rate about
 * the rotor axis is no hub term: it adds to the rotor speed the blades see (Wa, ab_coupling_rhs). */
typedef struct hub_terms {
  double ex[3], wbx, wdy, wdz;
} hub_terms;

static void blade_hub_terms(const ab_coupling_hub *hm, double psib, hub_terms *t) {
  memset(t, 0, sizeof *t);
  if (hm) {
    const double c = cos(psib), s = sin(psib);
    const double *h = hm->rate, *hd = hm->rate_dot, *a = hm->acc;
    t->wbx = h[0] * c + h[1] * s;
    t->wdy = -hd[0] * s + hd[1] * c;
    t->wdz = hd[2];
    t->ex[0] = a[0] * c + a[1] * s;
    t->ex[1] = -a[0] * s + a[1] * c;
    t->ex[2] = a[2];
  }
}

/* The hub motion the blades see (prescribed plus body) of the last rhs, or NULL when there is none. */
static const ab_coupling_hub *hub_seen(const ab_coupling_rotor *r) { return r->hubx_on ? &r->hubx : NULL; }

/* F += the modal inertial loads of the hub motion t on one blade (coupling/README.md). */
static void hub_forcing_add(const ab_coupling_rotor *r, const hub_terms *t, double *F) {
  const int n = r->n;
  const double *Au = r->hubv, *Av = Au + n, *Aw = Av + n, *Bu = Aw + n, *Bv = Bu + n, *Bw = Bv + n;
  for (int i = 0; i < n; i++)
    F[i] += -(t->ex[0] * Au[i] + t->ex[1] * Av[i] + t->ex[2] * Aw[i]) - t->wdz * Bv[i] + t->wdy * Bw[i] +
            -2.0 * r->Wa * t->wbx * Bw[i];
}

/* The hub motion of a unit rate (or acceleration) of body dof k: hub velocity (acceleration) acc, angular rate
 * (acceleration) rd; the hub sits zh above the centre of mass, so pitch moves it aft and roll to port. */
static void body_unit(const ab_coupling_rotor *r, int k, double acc[3], double rd[3]) {
  for (int d = 0; d < 3; d++) acc[d] = rd[d] = 0.0;
  switch (r->zdof[k]) {
    case AB_INPUT_BODY_X:
      acc[0] = 1.0;
      break;
    case AB_INPUT_BODY_Y:
      acc[1] = 1.0;
      break;
    case AB_INPUT_BODY_PITCH:
      acc[0] = r->zh;
      rd[1] = 1.0;
      break;
    case AB_COUPLING_DOF_SPEED: /* the rotor's angular acceleration (its speed enters as Wa, not as a hub rate) */
      rd[2] = 1.0;
      break;
    default: /* roll */
      acc[1] = -r->zh;
      rd[0] = 1.0;
      break;
  }
}

/* The generalised body force of dof k from the hub loads H (hub frame, about the rotor centre). */
static double body_force(const ab_coupling_rotor *r, int k, const double H[6]) {
  switch (r->zdof[k]) {
    case AB_INPUT_BODY_X:
      return H[0];
    case AB_INPUT_BODY_Y:
      return H[1];
    case AB_INPUT_BODY_PITCH:
      return H[4] + r->zh * H[0];
    case AB_COUPLING_DOF_SPEED: /* the blades' moment on the hub about the shaft */
      return H[5];
    default:
      return H[3] - r->zh * H[1];
  }
}

static void root_loads_aero(const ab_coupling_rotor *r, int b, double out[6]);
static void root_loads(const ab_coupling_rotor *r, double psib, const double *q, const double *qd, const double *qdd,
                       const ab_coupling_hub *hm, int steady, const double *zq, const double aero[6], double out[6]);
static void lq_products(const ab_coupling_rotor *r, const double *q, double *z);
static double dot_n(int n, const double *a, const double *b);

/* H += blade root loads L (blade frame, about the root point at e on the blade axis) of the blade at azimuth psib, in
 * the hub frame about the rotor centre. */
static void hub_add(double H[6], double psib, double e, const double L[6]) {
  const double c = cos(psib), s = sin(psib);
  const double Fh[3] = {c * L[0] - s * L[1], s * L[0] + c * L[1], L[2]};
  const double Mh[3] = {c * L[3] - s * L[4], s * L[3] + c * L[4], L[5]};
  const double P[3] = {e * c, e * s, 0.0};
  H[0] += Fh[0];
  H[1] += Fh[1];
  H[2] += Fh[2];
  H[3] += Mh[0] + P[1] * Fh[2] - P[2] * Fh[1];
  H[4] += Mh[1] + P[2] * Fh[0] - P[0] * Fh[2];
  H[5] += Mh[2] + P[0] * Fh[1] - P[1] * Fh[0];
}

/* Hub loads H (hub frame, about the rotor centre) of all blades at blade-0 azimuth psi, states y, accelerations
 * qdd (nb x n), hub motion hm; the root loads of each blade (blade frame) into root (NULL: not kept). steady = 0
 * leaves out each blade's centrifugal force of the undeflected blade, which the blades' sum cancels (nb > 1): the
 * body's response to small motions is then not drowned in its round-off. */
static void hub_loads(ab_coupling_rotor *r, double psi, const double *y, const double *qdd, const ab_coupling_hub *hm,
                      int steady, int fresh, double H[6], double (*root)[6]) {
  const int n = r->n;
  /* the products of the deflections (lq_products) of every blade, kept in r->zq for calls at the same state */
  if (fresh)
    for (int b = 0; b < r->nb; b++) {
      lq_products(r, y + (size_t)b * 2 * (size_t)n, r->zq + (size_t)b * 8 * (size_t)n);
      root_loads_aero(r, b, r->zaero[b]);
    }
  for (int d = 0; d < 6; d++) H[d] = 0.0;
  for (int b = 0; b < r->nb; b++) {
    const double psib = psi + 2.0 * AB_PI * b / r->nb;
    const double *q = y + (size_t)b * 2 * (size_t)n;
    double L[6];
    root_loads(r, psib, q, q + n, qdd + (size_t)b * (size_t)n, hm, steady, r->zq + (size_t)b * 8 * (size_t)n,
               r->zaero[b], L);
    if (root)
      for (int d = 0; d < 6; d++) root[b][d] = L[d];
    /* blade -> hub frame: X = c x - s y, Y = s x + c y; root point at e (c, s, 0) */
    hub_add(H, psib, r->e, L);
  }
}

/* The part of a blade's root loads (blade frame, about the root point) that is linear in the accelerations: of the
 * modal accelerations qdd and the hub's linear and angular accelerations (t: ex, wdy, wdz), at the deflections q with
 * their products zq (root_loads without its aerodynamic, centrifugal, Coriolis and hub-rate terms). */
static void root_loads_accel(const ab_coupling_rotor *r, const double *q, const double *qdd, const hub_terms *t,
                             const double *zq, double out[6]) {
  const int n = r->n;
  const double e = r->e, m = r->lq_m, S1 = r->lq_s1, S2 = r->lq_s2, *ex = t->ex;
  const double *Au = r->hubv, *Av = Au + n, *Aw = Av + n, *Bu = Aw + n, *Bv = Bu + n, *Bw = Bv + n;
  enum { UU = 0, UV = 1, UW = 2, VU = 3, VV = 4, VW = 5, WU = 6, WV = 7 };
  const double *z[8];
  for (int ab = 0; ab < 8; ab++) z[ab] = zq + (size_t)ab * n;
  const double Auq = dot_n(n, Au, q), Avq = dot_n(n, Av, q), Awq = dot_n(n, Aw, q);
  const double Buq = dot_n(n, Bu, q), Bvq = dot_n(n, Bv, q), Bwq = dot_n(n, Bw, q);
  const double Auqdd = dot_n(n, Au, qdd), Avqdd = dot_n(n, Av, qdd), Awqdd = dot_n(n, Aw, qdd);
  const double Bvqdd = dot_n(n, Bv, qdd), Bwqdd = dot_n(n, Bw, qdd);
  out[0] = -Auqdd - ex[0] * m;
  out[1] = -Avqdd - ex[1] * m - t->wdz * S1;
  out[2] = -Awqdd - ex[2] * m + t->wdy * S1;
  const double vf2 = -dot_n(n, z[VW], qdd) - ex[2] * Avq + t->wdy * Bvq;
  const double wf1 = -dot_n(n, z[WV], qdd) - ex[1] * Awq - t->wdz * Bwq;
  const double wf0 = -dot_n(n, z[WU], qdd) - ex[0] * Awq;
  const double p0f2 = -(Bwqdd - e * Awqdd) - ex[2] * (S1 - e * m) + t->wdy * (S2 - e * S1) - dot_n(n, z[UW], qdd) -
                      ex[2] * Auq + t->wdy * Buq;
  const double p0f1 = -(Bvqdd - e * Avqdd) - ex[1] * (S1 - e * m) - t->wdz * (S2 - e * S1) - dot_n(n, z[UV], qdd) -
                      ex[1] * Auq - t->wdz * Buq;
  const double vf0 = -dot_n(n, z[VU], qdd) - ex[0] * Avq;
  out[3] = vf2 - wf1;
  out[4] = wf0 - p0f2;
  out[5] = p0f1 - vf0;
}

/* Hub loads H (hub frame, about the rotor centre) of the accelerations alone: modal accelerations dqdd (nb x n) and the
 * hub accelerations of hm (acc, rate_dot), at the states y whose deflection products the last hub_loads kept in
 * r->zq. The hub loads are affine in the accelerations: this is their derivative, for body_solve's matrix. */
static void hub_loads_accel(const ab_coupling_rotor *r, double psi, const double *y, const double *dqdd,
                            const ab_coupling_hub *hm, double H[6]) {
  const int n = r->n;
  for (int d = 0; d < 6; d++) H[d] = 0.0;
  for (int b = 0; b < r->nb; b++) {
    const double psib = psi + 2.0 * AB_PI * b / r->nb;
    hub_terms t;
    double L[6];
    blade_hub_terms(hm, psib, &t);
    root_loads_accel(r, y + (size_t)b * 2 * (size_t)n, dqdd + (size_t)b * (size_t)n, &t,
                     r->zq + (size_t)b * 8 * (size_t)n, L);
    hub_add(H, psib, r->e, L);
  }
}

/* The drive torque (N m) on the shaft at azimuth lead z and speed change zd: none for a free rotor; the governor's
 * PI on the speed error, from its feed-forward torque, limited to 0 .. torque_max (a freewheel: the engine never
 * brakes the rotor). */
static double drive_torque(const ab_coupling_rotor *r, double z, double zd) {
  if (r->sp_mode != AB_INPUT_SPEED_GOVERNED) return 0.0;
  return fmin(fmax(r->sp_Qff - r->sp_Kp * zd - r->sp_Ki * z, 0.0), r->sp_Qmax);
}

/* The body's accelerations with the blades' (rigid-body coupling through the hub): the blade accelerations
 * r->qdd (nb x n, without hub acceleration) and the body force are affine in the body accelerations a, so
 * (diag(M) - dQ/da) a = Q(0) - K z - C z' is assembled by superposition (one hub-load sum per dof) and solved;
 * then r->qdd, r->gq and r->hubx take a. */
static ab_status body_solve(ab_ctx *ctx, ab_coupling_rotor *r, double psi, const double *y) {
  ab_status st = AB_OK;
  const int n = r->n, nb = r->nb, nz = r->nz;
  const size_t nbn = (size_t)nb * (size_t)n;
  const double *z = y + r->zoff, *zd = z + nz;
  enum { MZ = AB_COUPLING_MAX_Z };
  double H[6], Q0[MZ], A[MZ * MZ], rhs[MZ];
  lapack_int ipiv[MZ];
  /* D_bk = M~^-1 (modal hub forcing of a unit acceleration of dof k on blade b), from M~^-1 A_a, M~^-1 B_a */
  const double *mAu = r->mhubv, *mAv = mAu + n, *mAw = mAv + n, *mBv = mAu + 4 * n, *mBw = mAu + 5 * n;
  for (int k = 0; k < nz; k++) {
    ab_coupling_hub u;
    memset(&u, 0, sizeof u);
    body_unit(r, k, u.acc, u.rate_dot);
    for (int b = 0; b < nb; b++) {
      hub_terms t;
      blade_hub_terms(&u, psi + 2.0 * AB_PI * b / nb, &t);
      double *D = r->zD + (size_t)k * nbn + (size_t)b * (size_t)n;
      for (int i = 0; i < n; i++)
        D[i] = -(t.ex[0] * mAu[i] + t.ex[1] * mAv[i] + t.ex[2] * mAw[i]) - t.wdz * mBv[i] + t.wdy * mBw[i];
    }
  }
  hub_loads(r, psi, y, r->qdd, &r->hubx, r->nb == 1, 1, H, NULL);
  for (int k = 0; k < nz; k++) Q0[k] = body_force(r, k, H);
  for (int k = 0; k < nz; k++) {
    /* the hub loads' part linear in the accelerations, of a unit acceleration of dof k and its blade response D_k */
    ab_coupling_hub u;
    memset(&u, 0, sizeof u);
    body_unit(r, k, u.acc, u.rate_dot);
    hub_loads_accel(r, psi, y, r->zD + (size_t)k * nbn, &u, H);
    for (int j = 0; j < nz; j++) A[j + MZ * k] = -body_force(r, j, H);
    A[k + MZ * k] += r->zM[k];
  }
  for (int k = 0; k < nz; k++)
    rhs[k] = r->zdof[k] == AB_COUPLING_DOF_SPEED ? Q0[k] + (r->sp_Q = drive_torque(r, z[k], zd[k]) + r->sp_Qin)
                                                 : Q0[k] - r->zK[k] * z[k] - r->zC[k] * zd[k];
  AB_CHECK(LAPACKE_dgesv(LAPACK_COL_MAJOR, nz, 1, A, MZ, ipiv, rhs, MZ) == 0, AB_E_NUMERIC,
           "the rotor-body mass matrix is singular at psi = %g deg", psi / AB_DEG);
  for (int k = 0; k < nz; k++) {
    const double a = rhs[k], *D = r->zD + (size_t)k * nbn;
    double acc[3], rd[3];
    r->zacc[k] = a;
    for (size_t i = 0; i < nbn; i++) {
      r->qdd[i] += a * D[i];
      r->gq[i] += a * D[i];
    }
    body_unit(r, k, acc, rd);
    for (int d = 0; d < 3; d++) {
      r->hubx.acc[d] += a * acc[d];
      r->hubx.rate_dot[d] += a * rd[d];
    }
  }
cleanup:
  return st;
}

static void small_nn(int m, int nb, int k, const double *A, const double *X, int ldx, double *C) {
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, m, nb, k, 1.0, A, m, X, ldx, 0.0, C, m);
}

/* Induced inflow ratio at r / R = x, azimuth psi. */
static double lambda_at(const ab_coupling_rotor *r, const double *y, double x, double psi) {
  return r->inflow ? ab_aero_inflow_eval(r->inflow, y + 2 * r->n * r->nb, x, psi) : r->opts.lambda_fixed;
}

/* Right-hand side dy/dt at azimuth psi (blade 0) and state y. Stores section loads, positions and
 * modal accelerations of this evaluation in the workspace (used by the outputs). */
ab_status ab_coupling_rhs(ab_ctx *ctx, ab_coupling_rotor *r, double psi, const double *y, double *dydt) {
  ab_status st = AB_OK;
  const int n = r->n, ns = r->ns, nb = r->nb;
  const ab_modal_reduced *red = r->red;
  r->eval_ok = 0; /* this evaluation overwrites the workspace the cache refers to */
  for (int i = 0; i < r->ny; i++)
    AB_CHECK(isfinite(y[i]), AB_E_DIVERGED,
             "aeroelastic response diverged at t = %.6g s (psi = %.6g deg): non-finite state on blade %d", r->time,
             psi / AB_DEG, i < 2 * n * nb ? i / (2 * n) : 0);
  /* the rotor speed and azimuth this evaluation sees: with the speed dof, the reference ones plus its states (the
   * airspeed held: mu and lambda scale with Omega / Wa) */
  const int ks = r->sp_on ? r->nz - 1 : -1;
  const double dW = (ks >= 0 ? y[r->zoff + r->nz + ks] : 0.0) + (r->has_hub ? r->hub.rate[2] : 0.0);
  if (ks >= 0) psi += y[r->zoff + ks];
  /* the rotor speed the blades see: the shaft's (reference plus the speed dof's change) plus the hub's yaw rate, the
   * rotation of the blades about the rotor axis in inertial space */
  const double Wa = r->Omega + dW, sc = r->Omega / Wa;
  AB_CHECK(Wa > 0.0, AB_E_DIVERGED, "the rotor stopped at t = %.6g s: rotor speed %.6g rad/s (free rotor speed)",
           r->time, Wa);
  r->Wa = Wa;
  ab_aero_flight fl;
  memset(&fl, 0, sizeof fl);
  fl.omega = Wa;
  fl.radius = r->R;
  fl.mu = r->mu * sc;
  fl.lambda_free = r->lambda_free * sc;
  /* the hub motion: prescribed, plus the body's velocities (its accelerations follow from body_solve) */
  if (r->has_hub)
    r->hubx = r->hub;
  else
    memset(&r->hubx, 0, sizeof r->hubx);
  r->hubx_on = r->has_hub || r->nz > 0;
  for (int k = 0; k < r->nz; k++) {
    double v[3], w[3];
    if (k == ks) continue;
    body_unit(r, k, v, w);
    const double zd = y[r->zoff + r->nz + k];
    for (int d = 0; d < 3; d++) {
      r->hubx.vel[d] += zd * v[d];
      r->hubx.rate[d] += zd * w[d];
    }
  }
  if (r->hubx_on) {
    for (int d = 0; d < 3; d++) {
      fl.hub_rate[d] = r->hubx.rate[d];
      fl.hub_vel[d] = r->hubx.vel[d];
    }
    fl.hub_rate[2] = 0.0; /* in fl.omega = Wa */
  }
  double T = 0.0, cmx = 0.0, cmy = 0.0;
  const double lnorm = 1.0 / (r->rho * Wa * Wa * r->R * r->R * r->R);
  if (r->inflow) ab_aero_inflow_forcing_zero(r->inflow, r->forcing);
  /* the section kinematics of every blade in two products (w, v, phi, w', v' from q; w', v' rates from q'), the
   * generalised forces in one (coupling_impl.h: Pq, Pqd, Pf) */
  small_nn(5 * ns, nb, n, r->Pq, y, 2 * n, r->kin);
  small_nn(2 * ns, nb, n, r->Pqd, y + n, 2 * n, r->kind);
  for (int b = 0; b < nb; b++) {
    const double psib = psi + 2.0 * AB_PI * b / nb;
    const double c = cos(psib), s = sin(psib);
    const double theta = r->ctrl.collective + r->ctrl.cyclic_c * c + r->ctrl.cyclic_s * s;
    const double *kin = r->kin + (size_t)b * 5 * (size_t)ns, *kind = r->kind + (size_t)b * 2 * (size_t)ns;
    double *ld = r->ld + (size_t)b * 3 * (size_t)ns;
    if (r->cache_on) {
      r->hc[0] = 1.0;
      r->hs[0] = 0.0;
      for (int m = 1; m <= r->hmax; m++) {
        r->hc[m] = r->hc[m - 1] * c - r->hs[m - 1] * s;
        r->hs[m] = r->hs[m - 1] * c + r->hc[m - 1] * s;
      }
      for (int j = 0; j < r->nforce; j++) {
        r->tf[j] = r->fs[j] ? r->hs[r->fm[j]] : r->hc[r->fm[j]];
        r->fblade[j] = 0.0;
      }
      const double *x = y + 2 * n * nb;
      for (int i = 0; i < r->ni; i++) r->tx[i] = x[i] * (r->xs[i] ? r->hs[r->xm[i]] : r->hc[r->xm[i]]);
    }
    for (int k = 0; k < ns; k++) {
      const double w = kin[5 * k], v = kin[5 * k + 1], ph = kin[5 * k + 2], ws = kin[5 * k + 3], vs = kin[5 * k + 4];
      const double wd = kind[2 * k], vd = kind[2 * k + 1];
      const size_t at = (size_t)b * (size_t)ns + (size_t)k;
      r->st_w[at] = w;
      r->st_v[at] = v;
      if (!r->aero_on) {
        r->st_fz[at] = r->st_fy[at] = r->st_mx[at] = 0.0;
        ld[3 * k] = ld[3 * k + 1] = ld[3 * k + 2] = 0.0;
        continue;
      }
      ab_aero_motion mo;
      const double xr = red->st_r[k] / r->R;
      if (r->cache_on) {
        const double *Bk = r->B + (size_t)k * (size_t)r->ni;
        double li = 0.0;
        for (int i = 0; i < r->ni; i++) li += Bk[i] * r->tx[i];
        mo.lambda_i = li;
      } else {
        mo.lambda_i = lambda_at(r, y, xr, psib);
      }
      mo.w_dot = wd;
      mo.v_dot = vd;
      mo.w_slope = ws;
      mo.v_slope = vs;
      mo.phi = ph;
      ab_aero_section_loads L;
      ab_aero_velocity vel;
      const ab_aero_section *sec = ab_aero_be_station(r->be, k);
      ab_aero_section_velocity_cs(&fl, sec->r, c, s, &mo, &vel);
      AB_TRY(ab_aero_section_loads_eval(ctx, &r->beo, sec, &vel, theta + sec->twist + mo.phi, r->hint + 2 * at, &L));
      const double dr = ab_aero_be_station_width(r->be, k);
      r->st_fz[at] = L.f_z;
      r->st_fy[at] = L.f_y;
      r->st_mx[at] = L.m_x;
      T += L.f_z * dr;
      cmx += L.f_z * dr * red->st_r[k] * s;
      cmy -= L.f_z * dr * red->st_r[k] * c;
      if (r->cache_on) {
        /* blade sums first; the azimuthal factor T_j(psi_b) is applied once per blade below */
        const double *Ak = r->A + (size_t)k * (size_t)r->nforce, l = L.f_z * lnorm;
        for (int j = 0; j < r->nforce; j++) r->fblade[j] += l * Ak[j];
      } else if (r->inflow) {
        ab_aero_inflow_forcing_add(r->inflow, xr, psib, dr / r->R, L.f_z * lnorm, r->forcing);
      }
      ld[3 * k] = dr * L.f_z;
      ld[3 * k + 1] = dr * L.f_y;
      ld[3 * k + 2] = dr * L.m_x;
    }
    if (r->cache_on)
      for (int j = 0; j < r->nforce; j++) r->forcing[j] += r->fblade[j] * r->tf[j];
  }
  /* generalised forces F_b = sum_k (Sw_k fz + Sv_k fy + Sp_k mx) dr for every blade */
  small_nn(n, nb, 3 * ns, r->Pf, r->ld, 3 * ns, r->Fall);
  for (int b = 0; b < nb; b++) {
    const double *q = y + (size_t)b * 2 * (size_t)n, *qd = q + n;
    double *F = r->Fall + (size_t)b * (size_t)n;
    const double psib = psi + 2.0 * AB_PI * b / nb;
    if (r->hubx_on) {
      hub_terms t;
      blade_hub_terms(&r->hubx, psib, &t);
      hub_forcing_add(r, &t, F);
    }
    if (dW != 0.0) /* the linear part's K~ and C~ are at Omega: the rest of Wa^2 Komega~ and Wa G~ */
      for (int i = 0; i < n; i++) {
        double f = 0.0;
        for (int j = 0; j < n; j++)
          f += (Wa * Wa - r->Omega * r->Omega) * red->Komega[i + j * n] * q[j] + dW * red->G[i + j * n] * qd[j];
        F[i] -= f;
      }
    if (r->damper_off[b]) { /* an inoperative lag damper: take its share of C~ back */
      const double *vs = red->root_vs;
      double rate = 0.0;
      for (int i = 0; i < n; i++) rate += vs[i] * qd[i];
      for (int i = 0; i < n; i++) F[i] += red->lag_damper * vs[i] * rate;
    }
    /* q'' = g + A21 q + A22 q', g = M~^-1 F (the forcing the exponential integrators take apart) */
    double *acc = r->qdd + (size_t)b * (size_t)n, *gb = r->gq + (size_t)b * (size_t)n;
    for (int i = 0; i < n; i++) {
      double g = 0.0;
      for (int j = 0; j < n; j++) g += r->Minv[i + j * n] * F[j];
      gb[i] = g;
    }
    for (int i = 0; i < n; i++) {
      double a2 = gb[i];
      for (int j = 0; j < n; j++) a2 += r->A21[i + j * n] * q[j] + r->A22[i + j * n] * qd[j];
      acc[i] = a2;
    }
  }
  if (r->nz > 0) {
    if (r->body_lock)
      for (int k = 0; k < r->nz; k++) r->zacc[k] = 0.0;
    else
      AB_TRY(body_solve(ctx, r, psi, y));
    for (int k = 0; k < r->nz; k++) {
      dydt[r->zoff + k] = y[r->zoff + r->nz + k];
      dydt[r->zoff + r->nz + k] = r->zacc[k];
    }
  }
  for (int b = 0; b < nb; b++) {
    const double *qd = y + (size_t)b * 2 * (size_t)n + n, *acc = r->qdd + (size_t)b * (size_t)n;
    double *dq = dydt + (size_t)b * 2 * (size_t)n, *dqd = dq + n;
    for (int i = 0; i < n; i++) {
      dq[i] = qd[i];
      dqd[i] = acc[i];
    }
  }
  const double normW = r->norm_T / (sc * sc);
  r->ct_aero = T / normW;
  r->cmx_aero = cmx / (normW * r->R);
  r->cmy_aero = cmy / (normW * r->R);
  if (r->inflow) {
    double *dx = dydt + 2 * n * nb;
    if (r->inflow_uniform) {
      for (int i = 0; i < r->ni; i++) dx[i] = 0.0; /* algebraic: updated after each step */
    } else {
      r->ifl.mu = r->mu * sc;
      r->ifl.lambda_f = r->lambda_free * sc;
      AB_TRY(ab_aero_inflow_deriv(ctx, r->inflow, &r->ifl, y + 2 * n * nb, r->forcing, r->xdot));
      for (int i = 0; i < r->ni; i++) dx[i] = Wa * r->xdot[i]; /* d/d(Omega t) -> d/dt */
    }
  }
cleanup:
  return st;
}

/* Steady inflow state x (ni) of the loads (CT, CMx, CMy) (uniform-pressure + linear-moment disk loading). */
ab_status ab_coupling_inflow_steady(ab_ctx *ctx, ab_coupling_rotor *r, double ct, double cmx, double cmy, double *x) {
  const double sc = r->Omega / r->Wa; /* the flight condition at the speed of the last evaluation */
  ab_aero_inflow_flight fl = {r->mu * sc, r->lambda_free * sc};
  return ab_aero_inflow_steady_loads(ctx, r->inflow, &fl, ct, cmx, cmy, x, NULL);
}

ab_status ab_coupling_rotor_init(ab_ctx *ctx, ab_coupling_rotor *r, double psi0, int inflow_from_momentum) {
  ab_status st = AB_OK;
  for (int i = 0; i < r->ny; i++) r->y[i] = 0.0;
  ab_coupling_rotor_history_reset(r);
  r->psi = psi0;
  r->time = 0.0;
  if (r->inflow && inflow_from_momentum) AB_TRY(momentum_inflow(ctx, r, psi0, r->y));
cleanup:
  return st;
}

/* Tip flap / lag of blade b in state y. */
static void tip_of(const ab_coupling_rotor *r, const double *y, int b, double *w, double *v) {
  const double *q = y + (size_t)b * 2 * (size_t)r->n;
  double tw = 0.0, tv = 0.0;
  for (int i = 0; i < r->n; i++) {
    tw += r->red->tip_w[i] * q[i];
    tv += r->red->tip_v[i] * q[i];
  }
  *w = tw;
  *v = tv;
}

/* The kept mode with the largest tip deflection on blade b of state y (0-based), and that deflection (m). */
static int growing_mode(const ab_coupling_rotor *r, const double *y, int b, double *amp) {
  const double *q = y + (size_t)b * 2 * (size_t)r->n;
  int best = 0;
  *amp = -1.0;
  for (int i = 0; i < r->n; i++) {
    const double t =
        fabs(q[i]) * fmax(fmax(fabs(r->red->tip_w[i]), fabs(r->red->tip_v[i])), r->R * fabs(r->red->tip_phi[i]));
    if (t > *amp || !isfinite(t)) {
      *amp = t;
      best = i;
      if (!isfinite(t)) break;
    }
  }
  return best;
}

/* Divergence check of a new state: non-finite values or a tip deflection past the bound, naming the mode that grew. */
static ab_status check_state(ab_ctx *ctx, const ab_coupling_rotor *r, const double *yt) {
  ab_status st = AB_OK;
  const double bound = r->opts.diverge_tip * r->R, h = r->dt, dp = r->dpsi;
  for (int b = 0; b < r->nb; b++) {
    double w, v, amp;
    tip_of(r, yt, b, &w, &v);
    int bad = !isfinite(w) || !isfinite(v) || fabs(w) > bound || fabs(v) > bound;
    for (int i = 0; !bad && i < 2 * r->n; i++) bad = !isfinite(yt[(size_t)b * 2 * (size_t)r->n + (size_t)i]);
    if (!bad) continue;
    const int m = growing_mode(r, yt, b, &amp);
    AB_CHECK(0, AB_E_DIVERGED,
             "aeroelastic response diverged at t = %.6g s (revolution %.3f) on blade %d: tip flap %.4g m, lag %.4g m "
             "past the bound %.4g m (%.3g R); the growing mode is kept mode %d (%.4g per rev at the reference speed, "
             "tip deflection %.4g m) under the %s integrator",
             r->time + h, (r->psi + dp) / (2.0 * AB_PI), b, w, v, bound, r->opts.diverge_tip, m + 1,
             r->red->freq[m] / r->red->omega_ref, amp, ab_coupling_integrator_name(r->integ));
  }
  for (int i = 2 * r->n * r->nb; i < r->ny; i++)
    AB_CHECK(isfinite(yt[i]), AB_E_DIVERGED, "inflow state diverged at t = %.6g s", r->time + h);
cleanup:
  return st;
}

/* The uniform momentum inflow is algebraic: re-solved from the loads of the last evaluation; momentum theory
 * has no solution for negative thrust on this branch: a negative CT is taken as zero (no induced inflow). */
static ab_status uniform_update(ab_ctx *ctx, ab_coupling_rotor *r, double *y) {
  if (!r->inflow_uniform || r->inflow_frozen) return AB_OK;
  const int pos = r->ct_aero > 0.0;
  return ab_coupling_inflow_steady(ctx, r, pos ? r->ct_aero : 0.0, pos ? r->cmx_aero : 0.0, pos ? r->cmy_aero : 0.0,
                                   y + 2 * r->n * r->nb);
}

void ab_coupling_rotor_history_reset(ab_coupling_rotor *r) {
  r->nh = 0;
  r->hcur = 0;
  r->hstale = 0;
  r->eval_ok = 0;
}

/* dy/dt at the current state into k1 (with the section loads in the workspace), from the cache when valid. */
static ab_status eval_current(ab_ctx *ctx, ab_coupling_rotor *r) {
  ab_status st = AB_OK;
  if (!r->eval_ok) {
    AB_TRY(ab_coupling_rhs(ctx, r, r->psi, r->y, r->k1));
    r->eval_ok = 1;
  }
cleanup:
  return st;
}

/* push f (ny entries; ETD: the nN forcing entries) into the derivative history ring (slot 0 newest) */
static void hist_push(ab_coupling_rotor *r, const double *f) {
  double *last = r->fh[3];
  for (int j = 3; j > 0; j--) r->fh[j] = r->fh[j - 1];
  r->fh[0] = last;
  memcpy(r->fh[0], f, (size_t)(r->integ == AB_COUPLING_ETD ? r->nN : r->ny) * sizeof *f);
  if (r->nh < 4) r->nh++;
}

/* Forcing N = [g_b - Jaq q_b - Jaqd q'_b (b = 0 .. nb-1), inflow derivative] of the last rhs (at state y, dydt its
 * output): what the exponential integrators do not propagate exactly. */
static void gather_N(const ab_coupling_rotor *r, const double *y, const double *dydt, double *N) {
  const int n = r->n, nq = n * r->nb;
  for (int b = 0; b < r->nb; b++) {
    const double *q = y + (size_t)b * 2 * (size_t)n, *qd = q + n, *g = r->gq + (size_t)b * (size_t)n;
    double *Nb = N + (size_t)b * (size_t)n;
    for (int i = 0; i < n; i++) Nb[i] = g[i];
    for (int j = 0; j < n; j++) {
      const double *Jq = r->Jaq + (size_t)j * n, *Jd = r->Jaqd + (size_t)j * n;
      for (int i = 0; i < n; i++) Nb[i] -= Jq[i] * q[j] + Jd[i] * qd[j];
    }
  }
  const int ni = r->ni;
  const double *x = y + 2 * nq;
  for (int i = 0; i < ni; i++) N[nq + i] = dydt[2 * nq + i];
  if (r->ex_on)
    for (int j = 0; j < ni; j++) {
      const double *Jj = r->Jx + (size_t)j * ni;
      for (int i = 0; i < ni; i++) N[nq + i] -= Jj[i] * x[j];
    }
  /* the body: its acceleration less the linear part -K/Mt z - C/Mt z' */
  const int nz = r->nz;
  const double *z = y + r->zoff;
  for (int k = 0; k < nz; k++)
    N[nq + ni + k] = dydt[r->zoff + nz + k] + (r->zK[k] * z[k] + r->zC[k] * z[nz + k]) / r->zMt[k];
}

/* out (2 nz) = Ez z + sum_k c_k Wz_k N_z^(k) (Ez: m x m, Wz_k: m x nz, m = 2 nz); the body's exponential step. */
static void body_combine(const ab_coupling_rotor *r, const double *Ez, const double *z, int nt, const double *const *Wz,
                         const double *c, const double *const *Nk, double *out) {
  const int nz = r->nz, m = 2 * nz, off = r->n * r->nb + r->ni;
  for (int i = 0; i < m; i++) {
    double s = 0.0;
    for (int j = 0; j < m; j++) s += Ez[i + (size_t)j * m] * z[j];
    for (int k = 0; k < nt; k++)
      for (int j = 0; j < nz; j++) s += c[k] * Wz[k][i + (size_t)j * m] * Nk[k][off + j];
    out[i] = s;
  }
}

/* x_out (ni) = E x + sum_k c_k W_k N_k (inflow parts of N); the inflow's exponential step. */
static void ex_combine(const ab_coupling_rotor *r, const double *E, const double *x, int nt, const double *const *W,
                       const double *c, const double *const *Nk, double *out) {
  const int ni = r->ni, nq = r->n * r->nb;
  for (int i = 0; i < ni; i++) out[i] = 0.0;
  for (int j = 0; j < ni; j++) {
    const double *Ej = E + (size_t)j * ni;
    for (int i = 0; i < ni; i++) out[i] += Ej[i] * x[j];
  }
  for (int k = 0; k < nt; k++)
    for (int j = 0; j < ni; j++) {
      const double g = c[k] * Nk[k][nq + j], *Wj = W[k] + (size_t)j * ni;
      for (int i = 0; i < ni; i++) out[i] += Wj[i] * g;
    }
}

/* out = per blade E z_b + sum_k c_k W_k g_b^(k) (E: m x m, W_k: m x n), dynamic inflow Ex x + sum_k c_k Wx_k N_x^(k)
 * (ex_combine; without one the inflow states are copied: none, or the algebraic uniform inflow, x' = 0), from the
 * forcings Nk[k] (gather_N layout); out must not alias z. */
static void etd_combine(const ab_coupling_rotor *r, const double *E, const double *z, int nt, const double *const *W,
                        const double *c, const double *const *Nk, const double *Ex, const double *const *Wx,
                        const double *Ez, const double *const *Wz, double *out) {
  const int n = r->n, m = 2 * n;
  for (int b = 0; b < r->nb; b++) {
    const double *zb = z + (size_t)b * (size_t)m;
    double *ob = out + (size_t)b * (size_t)m;
    for (int i = 0; i < m; i++) ob[i] = 0.0;
    for (int j = 0; j < m; j++) {
      const double zj = zb[j], *Ej = E + (size_t)j * (size_t)m;
      for (int i = 0; i < m; i++) ob[i] += Ej[i] * zj;
    }
    for (int k = 0; k < nt; k++) {
      const double *g = Nk[k] + (size_t)b * (size_t)n;
      for (int j = 0; j < n; j++) {
        const double gj = c[k] * g[j], *Wj = W[k] + (size_t)j * (size_t)m;
        for (int i = 0; i < m; i++) ob[i] += Wj[i] * gj;
      }
    }
  }
  const int nq = n * r->nb;
  if (r->ex_on)
    ex_combine(r, Ex, z + 2 * nq, nt, Wx, c, Nk, out + 2 * nq);
  else
    memcpy(out + 2 * nq, z + 2 * nq, (size_t)r->ni * sizeof *out);
  if (r->nz > 0) body_combine(r, Ez, z + r->zoff, nt, Wz, c, Nk, out + r->zoff);
}

/* One step of the exponential integrators: ETD-AB4 when its history is complete, else ETDRK4 (its starter). */
static ab_status step_etd(ab_ctx *ctx, ab_coupling_rotor *r) {
  ab_status st = AB_OK;
  const double h = r->dt, psi = r->psi, dp = r->dpsi;
  double *y = r->y, *yt = r->yt;
  const int ab = r->integ == AB_COUPLING_ETD;
  AB_CHECK(r->etd_ok, AB_E_NUMERIC, "the exponential integrator has no valid weights at Omega = %g rad/s, H = %g",
           r->Omega, r->H);
  if (ab && r->hstale && r->hcur) {
    AB_TRY(eval_current(ctx, r));
    gather_N(r, y, r->k1, r->fh[0]);
  }
  r->hstale = 0;
  if (ab && r->nh >= 3 && !r->hcur) {
    AB_TRY(eval_current(ctx, r));
    gather_N(r, y, r->k1, r->etd_N[0]);
    hist_push(r, r->etd_N[0]);
    r->hcur = 1;
  }
  if (ab && r->nh == 4 && r->hcur) {
    /* per blade z+ = [E W0 W1 W2 W3] [z; g_n; g_n-1; g_n-2; g_n-3]: one product for all blades */
    const int n = r->n, m = 2 * n, nq = n * r->nb;
    for (int b = 0; b < r->nb; b++) {
      double *v = r->etd_V + (size_t)b * 6 * (size_t)n;
      memcpy(v, y + (size_t)b * m, (size_t)m * sizeof *v);
      for (int j = 0; j < 4; j++) memcpy(v + m + j * n, r->fh[j] + (size_t)b * n, (size_t)n * sizeof *v);
    }
    small_nn(m, r->nb, 6 * n, r->etd_EW, r->etd_V, 6 * n, yt);
    if (r->ex_on) {
      const size_t ni2 = (size_t)r->ni * (size_t)r->ni;
      const double *Wx[4] = {r->ex_W, r->ex_W + ni2, r->ex_W + 2 * ni2, r->ex_W + 3 * ni2};
      const double one[4] = {1.0, 1.0, 1.0, 1.0}, *Nk[4] = {r->fh[0], r->fh[1], r->fh[2], r->fh[3]};
      ex_combine(r, r->ex_E, y + 2 * nq, 4, Wx, one, Nk, yt + 2 * nq);
    } else {
      /* no dynamic inflow: none, or the uniform one (algebraic, x' = 0 here, updated after the step) */
      memcpy(yt + 2 * nq, y + 2 * nq, (size_t)r->ni * sizeof *yt);
    }
    if (r->nz > 0) {
      const size_t m2 = 4 * (size_t)r->nz * (size_t)r->nz, mz = 2 * (size_t)r->nz * (size_t)r->nz;
      const double *Wz[4] = {r->bz_W + m2, r->bz_W + m2 + mz, r->bz_W + m2 + 2 * mz, r->bz_W + m2 + 3 * mz};
      const double one[4] = {1.0, 1.0, 1.0, 1.0}, *Nk[4] = {r->fh[0], r->fh[1], r->fh[2], r->fh[3]};
      body_combine(r, r->bz_E, y + r->zoff, 4, Wz, one, Nk, yt + r->zoff);
    }
    AB_TRY(check_state(ctx, r, yt));
    if (r->inflow_uniform) {
      /* the algebraic inflow from the loads at the new blade state, then the evaluation there with it */
      AB_TRY(ab_coupling_rhs(ctx, r, psi + dp, yt, r->k1));
      AB_TRY(uniform_update(ctx, r, yt));
    }
    AB_TRY(ab_coupling_rhs(ctx, r, psi + dp, yt, r->k1));
    memcpy(y, yt, (size_t)r->ny * sizeof *y);
    gather_N(r, y, r->k1, r->etd_N[0]);
    hist_push(r, r->etd_N[0]);
    r->psi += dp;
    r->time += h;
    r->eval_ok = 1; /* the evaluation is at the accepted state: get() and the next step reuse it */
  } else {
    /* ETDRK4 (Cox & Matthews 2002, eqs 26): a = E2 u + P2 N_u, b = E2 u + P2 N_a, c = E2 a + P2 (2 N_b - N_u),
     * u+ = E u + F1 N_u + 2 F2 (N_a + N_b) + F3 N_c; the inflow states (no linear part) take classical RK4 */
    double **N = r->etd_N;
    const double one = 1.0;
    AB_TRY(eval_current(ctx, r));
    gather_N(r, y, r->k1, N[0]);
    {
      const double *W[1] = {r->etd_P2}, *Nk[1] = {N[0]}, *Wx[1] = {r->ex_P2}, *Wz[1] = {r->bz_P2};
      etd_combine(r, r->etd_E2, y, 1, W, &one, Nk, r->ex_E2, Wx, r->bz_E2, Wz, r->ya);
    }
    AB_TRY(ab_coupling_rhs(ctx, r, psi + 0.5 * dp, r->ya, r->k2));
    gather_N(r, r->ya, r->k2, N[1]);
    {
      const double *W[1] = {r->etd_P2}, *Nk[1] = {N[1]}, *Wx[1] = {r->ex_P2}, *Wz[1] = {r->bz_P2};
      etd_combine(r, r->etd_E2, y, 1, W, &one, Nk, r->ex_E2, Wx, r->bz_E2, Wz, yt);
    }
    AB_TRY(ab_coupling_rhs(ctx, r, psi + 0.5 * dp, yt, r->k3));
    gather_N(r, yt, r->k3, N[2]);
    {
      const double *W[2] = {r->etd_P2, r->etd_P2}, *Nk[2] = {N[2], N[0]}, *Wx[2] = {r->ex_P2, r->ex_P2};
      const double *Wz[2] = {r->bz_P2, r->bz_P2};
      const double c[2] = {2.0, -1.0};
      etd_combine(r, r->etd_E2, r->ya, 2, W, c, Nk, r->ex_E2, Wx, r->bz_E2, Wz, yt);
    }
    AB_TRY(ab_coupling_rhs(ctx, r, psi + dp, yt, r->k4));
    gather_N(r, yt, r->k4, N[3]);
    {
      const double *W[4] = {r->etd_F1, r->etd_F2, r->etd_F2, r->etd_F3}, *Nk[4] = {N[0], N[1], N[2], N[3]};
      const double *Wx[4] = {r->ex_F1, r->ex_F2, r->ex_F2, r->ex_F3};
      const double *Wz[4] = {r->bz_F1, r->bz_F2, r->bz_F2, r->bz_F3};
      const double c[4] = {1.0, 2.0, 2.0, 1.0};
      etd_combine(r, r->etd_E, y, 4, W, c, Nk, r->ex_E, Wx, r->bz_E, Wz, yt);
    }
    AB_TRY(check_state(ctx, r, yt));
    if (ab) {
      hist_push(r, N[0]); /* forcing at the state this step started from */
      r->hcur = 0;
    }
    memcpy(y, yt, (size_t)r->ny * sizeof *y);
    AB_TRY(uniform_update(ctx, r, y)); /* from the loads of the last stage (at psi + dpsi) */
    r->psi += dp;
    r->time += h;
    r->eval_ok = 0;
  }
cleanup:
  return st;
}

ab_status ab_coupling_rotor_step(ab_ctx *ctx, ab_coupling_rotor *r) {
  ab_status st = AB_OK;
  const int ny = r->ny;
  const double h = r->dt, psi = r->psi, dp = r->dpsi;
  double *y = r->y, *yt = r->yt;
  if (r->integ == AB_COUPLING_ETD || r->integ == AB_COUPLING_ETDRK4) return step_etd(ctx, r);
  AB_TRY(integrator_status(ctx, r));
  const int abm = r->integ == AB_COUPLING_ABM4;
  if (abm && r->hstale && r->hcur) {
    /* input_history REFRESH: the newest derivative again at the new inputs (free after a get) */
    AB_TRY(eval_current(ctx, r));
    memcpy(r->fh[0], r->k1, (size_t)ny * sizeof *r->k1);
  }
  r->hstale = 0;
  if (abm && r->nh >= 3 && !r->hcur) {
    /* history of the three previous states complete: add the derivative at the current one */
    AB_TRY(eval_current(ctx, r));
    hist_push(r, r->k1);
    r->hcur = 1;
  }
  if (abm && r->nh == 4 && r->hcur) {
    /* Adams-Bashforth-Moulton 4 (PECE): predictor AB4, corrector AM4, two evaluations per step */
    const double *f0 = r->fh[0], *f1 = r->fh[1], *f2 = r->fh[2], *f3 = r->fh[3];
    for (int i = 0; i < ny; i++) yt[i] = y[i] + h / 24.0 * (55.0 * f0[i] - 59.0 * f1[i] + 37.0 * f2[i] - 9.0 * f3[i]);
    AB_TRY(ab_coupling_rhs(ctx, r, psi + dp, yt, r->k2));
    for (int i = 0; i < ny; i++) yt[i] = y[i] + h / 24.0 * (9.0 * r->k2[i] + 19.0 * f0[i] - 5.0 * f1[i] + f2[i]);
    AB_TRY(check_state(ctx, r, yt));
    AB_TRY(uniform_update(ctx, r, yt));
    AB_TRY(ab_coupling_rhs(ctx, r, psi + dp, yt, r->k1));
    memcpy(y, yt, (size_t)ny * sizeof *y);
    hist_push(r, r->k1);
    r->psi += dp;
    r->time += h;
    r->eval_ok = 1; /* the final evaluation is at the accepted state: get() reuses it */
  } else {
    /* classical fourth-order Runge-Kutta (also the starter of ABM4); the first stage from the cache when a get()
     * evaluated the current state */
    AB_TRY(eval_current(ctx, r));
    for (int i = 0; i < ny; i++) yt[i] = y[i] + 0.5 * h * r->k1[i];
    AB_TRY(ab_coupling_rhs(ctx, r, psi + 0.5 * dp, yt, r->k2));
    for (int i = 0; i < ny; i++) yt[i] = y[i] + 0.5 * h * r->k2[i];
    AB_TRY(ab_coupling_rhs(ctx, r, psi + 0.5 * dp, yt, r->k3));
    for (int i = 0; i < ny; i++) yt[i] = y[i] + h * r->k3[i];
    AB_TRY(ab_coupling_rhs(ctx, r, psi + dp, yt, r->k4));
    for (int i = 0; i < ny; i++) yt[i] = y[i] + h / 6.0 * (r->k1[i] + 2.0 * r->k2[i] + 2.0 * r->k3[i] + r->k4[i]);
    AB_TRY(check_state(ctx, r, yt));
    if (abm) {
      hist_push(r, r->k1); /* derivative at the state this step started from */
      r->hcur = 0;
    }
    memcpy(y, yt, (size_t)ny * sizeof *y);
    /* from the loads of the last stage (at psi + dpsi) */
    AB_TRY(uniform_update(ctx, r, y));
    r->psi += dp;
    r->time += h;
    r->eval_ok = 0;
  }
cleanup:
  return st;
}

/* d'Alembert force f (blade frame) of load-recovery point j with modal state (q, q', q''): centrifugal, Coriolis,
 * relative acceleration, hub motion; pos = its position from the rotor centre (x + u, v, w). */
static void mass_point_force(const ab_coupling_rotor *r, int j, const double *q, const double *qd, const double *qdd,
                             const hub_terms *t, double f[3], double pos[3]) {
  const ab_modal_reduced *red = r->red;
  const int n = r->n;
  const double W = r->Wa;
  const double *Uu = red->lq_u + (size_t)j * n, *Uv = red->lq_v + (size_t)j * n, *Uw = red->lq_w + (size_t)j * n;
  double u = 0, v = 0, w = 0, ud = 0, vd = 0, udd = 0, vdd = 0, wdd = 0;
  for (int i = 0; i < n; i++) {
    u += Uu[i] * q[i];
    v += Uv[i] * q[i];
    w += Uw[i] * q[i];
    ud += Uu[i] * qd[i];
    vd += Uv[i] * qd[i];
    udd += Uu[i] * qdd[i];
    vdd += Uv[i] * qdd[i];
    wdd += Uw[i] * qdd[i];
  }
  const double dm = red->lq_dm[j], x = red->lq_r[j];
  f[0] = dm * (W * W * (x + u) + 2.0 * W * vd - udd - t->ex[0]);
  f[1] = dm * (W * W * v - 2.0 * W * ud - vdd - t->ex[1] - t->wdz * x);
  f[2] = dm * (-wdd - t->ex[2] + t->wdy * x - 2.0 * W * t->wbx * x);
  pos[0] = x + u;
  pos[1] = v;
  pos[2] = w;
}

static double dot_n(int n, const double *a, const double *b) {
  double s = 0.0;
  for (int i = 0; i < n; i++) s += a[i] * b[i];
  return s;
}

/* Loads of blade b on the hub at its root point, blade frame, at modal state (q, q', q'') under hub motion hm (NULL:
 * none); the section loads are those of the preceding rhs evaluation. */
/* z_ab = P_ab^T q (a, b = u, v, w; ww left out), 8 n entries, for root_loads */
static void lq_products(const ab_coupling_rotor *r, const double *q, double *z) {
  const int n = r->n;
  const size_t nn = (size_t)n * (size_t)n;
  for (int ab = 0; ab < 8; ab++) {
    const double *P = r->lqP + (size_t)ab * nn;
    for (int i = 0; i < n; i++) {
      double acc = 0.0;
      for (int k = 0; k < n; k++) acc += q[k] * P[k + (size_t)i * n];
      z[(size_t)ab * n + i] = acc;
    }
  }
}

/* The aerodynamic part of blade b's root loads (the section loads of the last rhs), blade frame, about the root. */
static void root_loads_aero(const ab_coupling_rotor *r, int b, double out[6]) {
  const ab_modal_reduced *red = r->red;
  const double e = r->e;
  double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  for (int k = 0; k < r->ns; k++) {
    const size_t at = (size_t)b * (size_t)r->ns + (size_t)k;
    const double dr = ab_aero_be_station_width(r->be, k);
    const double p[3] = {red->st_r[k] - e, r->st_v[at], r->st_w[at]};
    const double f[3] = {0.0, r->st_fy[at] * dr, r->st_fz[at] * dr};
    F[1] += f[1];
    F[2] += f[2];
    M[0] += p[1] * f[2] - p[2] * f[1] + r->st_mx[at] * dr;
    M[1] += p[2] * f[0] - p[0] * f[2];
    M[2] += p[0] * f[1] - p[1] * f[0];
  }
  for (int d = 0; d < 3; d++) {
    out[d] = F[d];
    out[3 + d] = M[d];
  }
}

/* Root loads of a blade at azimuth psib: its aerodynamic part aero (root_loads_aero) plus the inertial loads at (q, q',
 * q'') under the hub motion hm. */
static void root_loads(const ab_coupling_rotor *r, double psib, const double *q, const double *qd, const double *qdd,
                       const ab_coupling_hub *hm, int steady, const double *zq, const double aero[6], double out[6]) {
  const int n = r->n;
  const double e = r->e;
  double F[3] = {aero[0], aero[1], aero[2]}, M[3] = {aero[3], aero[4], aero[5]};
  hub_terms t;
  blade_hub_terms(hm, psib, &t);
  /* the d'Alembert forces of the load-recovery points (mass_point_force) summed in modal form: linear terms through
   * A_a = sum dm U_a, B_a = sum dm x U_a (hubv), the products of two deflections through z_ab = P_ab^T q, so that
   * sum_j dm (U_a,j . q)(U_b,j . y) = z_ab . y (hub_direct keeps the point-by-point sum as the check) */
  const double W = r->Wa, W2 = W * W, m = r->lq_m, S1 = r->lq_s1, S2 = r->lq_s2;
  const double *Au = r->hubv, *Av = Au + n, *Aw = Av + n, *Bu = Aw + n, *Bv = Bu + n, *Bw = Bv + n;
  const double *z[8];
  for (int ab = 0; ab < 8; ab++) z[ab] = zq + (size_t)ab * n;
#define AB_DOT(a, y) dot_n(n, a, y)
  enum { UU = 0, UV = 1, UW = 2, VU = 3, VV = 4, VW = 5, WU = 6, WV = 7 };
  const double c2 = t.wdy - 2.0 * W * t.wbx, *ex = t.ex;
  const double Auq = AB_DOT(Au, q), Avq = AB_DOT(Av, q), Awq = AB_DOT(Aw, q);
  const double Buq = AB_DOT(Bu, q), Bvq = AB_DOT(Bv, q), Bwq = AB_DOT(Bw, q);
  const double Auqd = AB_DOT(Au, qd), Avqd = AB_DOT(Av, qd), Buqd = AB_DOT(Bu, qd);
  const double Auqdd = AB_DOT(Au, qdd), Avqdd = AB_DOT(Av, qdd), Awqdd = AB_DOT(Aw, qdd);
  const double Bvqdd = AB_DOT(Bv, qdd), Bwqdd = AB_DOT(Bw, qdd);
  F[0] += W2 * ((steady ? S1 : 0.0) + Auq) + 2.0 * W * Avqd - Auqdd - ex[0] * m;
  F[1] += W2 * Avq - 2.0 * W * Auqd - Avqdd - ex[1] * m - t.wdz * S1;
  F[2] += -Awqdd - ex[2] * m + c2 * S1;
  /* M0 = sum (v f2 - w f1) */
  const double vf2 = -AB_DOT(z[VW], qdd) - ex[2] * Avq + c2 * Bvq;
  const double wf1 =
      W2 * AB_DOT(z[WV], q) - 2.0 * W * AB_DOT(z[WU], qd) - AB_DOT(z[WV], qdd) - ex[1] * Awq - t.wdz * Bwq;
  /* M1 = sum (w f0 - p0 f2), p0 = x - e + u */
  const double wf0 = W2 * (Bwq + AB_DOT(z[WU], q)) + 2.0 * W * AB_DOT(z[WV], qd) - AB_DOT(z[WU], qdd) - ex[0] * Awq;
  const double p0f2 =
      -(Bwqdd - e * Awqdd) - ex[2] * (S1 - e * m) + c2 * (S2 - e * S1) - AB_DOT(z[UW], qdd) - ex[2] * Auq + c2 * Buq;
  /* M2 = sum (p0 f1 - v f0) */
  const double p0f1 = W2 * (Bvq - e * Avq) - 2.0 * W * (Buqd - e * Auqd) - (Bvqdd - e * Avqdd) - ex[1] * (S1 - e * m) -
                      t.wdz * (S2 - e * S1) + W2 * AB_DOT(z[UV], q) - 2.0 * W * AB_DOT(z[UU], qd) - AB_DOT(z[UV], qdd) -
                      ex[1] * Auq - t.wdz * Buq;
  const double vf0 = W2 * (Bvq + AB_DOT(z[VU], q)) + 2.0 * W * AB_DOT(z[VV], qd) - AB_DOT(z[VU], qdd) - ex[0] * Avq;
#undef AB_DOT
  M[0] += vf2 - wf1;
  M[1] += wf0 - p0f2;
  M[2] += p0f1 - vf0;
  for (int d = 0; d < 3; d++) {
    out[d] = F[d];
    out[3 + d] = M[d];
  }
}

/* The azimuth of blade 0 at the current state: the reference azimuth plus the speed dof's lead. */
static double psi_seen(const ab_coupling_rotor *r) { return r->psi + (r->sp_on ? r->y[r->zoff + r->nz - 1] : 0.0); }

ab_status ab_coupling_rotor_get(ab_ctx *ctx, ab_coupling_rotor *r, ab_coupling_output *out) {
  ab_status st = AB_OK;
  const int n = r->n;
  AB_TRY(eval_current(ctx, r));
  memset(out, 0, sizeof *out);
  const double psi = psi_seen(r), sc = r->Omega / r->Wa, normW = r->norm_T / (sc * sc);
  out->time = r->time;
  out->psi = psi;
  out->n_blades = r->nb;
  out->omega = r->Omega + (r->sp_on ? r->y[r->zoff + 2 * r->nz - 1] : 0.0); /* the shaft's, relative to the hub */
  if (r->sp_on) {
    out->omega_dot = r->zacc[r->nz - 1];
    out->q_drive = r->sp_Q;
  }
  double H[6];
  for (int b = 0; b < r->nb; b++) {
    const double *q = r->y + (size_t)b * 2 * (size_t)n, *qd = q + n;
    for (int i = 0; i < n; i++) {
      out->tip_w[b] += r->red->tip_w[i] * q[i];
      out->tip_v[b] += r->red->tip_v[i] * q[i];
      out->tip_phi[b] += r->red->tip_phi[i] * q[i];
      out->tip_w_dot[b] += r->red->tip_w[i] * qd[i];
      out->tip_v_dot[b] += r->red->tip_v[i] * qd[i];
      out->tip_phi_dot[b] += r->red->tip_phi[i] * qd[i];
    }
  }
  hub_loads(r, psi, r->y, r->qdd, hub_seen(r), 1, 1, H, out->root);
  out->n_body = r->nz_body;
  for (int k = 0; k < r->nz_body; k++) {
    out->body[k] = r->y[r->zoff + k];
    out->body_dot[k] = r->y[r->zoff + r->nz + k];
    out->body_dof[k] = r->zdof[k];
  }
  const double c0 = cos(psi), s0 = sin(psi);
  for (int d = 0; d < 6; d++) out->hub_fixed[d] = H[d];
  out->hub_rot[0] = c0 * H[0] + s0 * H[1];
  out->hub_rot[1] = -s0 * H[0] + c0 * H[1];
  out->hub_rot[2] = H[2];
  out->hub_rot[3] = c0 * H[3] + s0 * H[4];
  out->hub_rot[4] = -s0 * H[3] + c0 * H[4];
  out->hub_rot[5] = H[5];
  out->ct = H[2] / normW;
  out->cq = -H[5] / (normW * r->R);
  out->cp = out->cq;
  out->ct_aero = r->ct_aero;
  out->n_inflow = r->ni;
  for (int i = 0; i < r->ni; i++) out->inflow[i] = r->y[2 * n * r->nb + i];
  out->cmx_aero = r->cmx_aero;
  out->cmy_aero = r->cmy_aero;
  if (r->inflow) {
    ab_aero_inflow_result ir;
    ab_aero_inflow_flight fl = {r->mu * sc, r->lambda_free * sc};
    ab_aero_inflow_summary(r->inflow, &fl, r->y + 2 * n * r->nb, &ir);
    out->lambda_mean = ir.lambda_mean;
    out->lambda_m = ir.lambda_m;
  } else {
    out->lambda_mean = out->lambda_m = r->opts.lambda_fixed;
  }
cleanup:
  return st;
}

ab_status ab_coupling_rotor_hub_direct(ab_ctx *ctx, ab_coupling_rotor *r, double hub[6]) {
  ab_status st = AB_OK;
  const ab_modal_reduced *red = r->red;
  const int n = r->n;
  AB_TRY(eval_current(ctx, r));
  for (int d = 0; d < 6; d++) hub[d] = 0.0;
  for (int b = 0; b < r->nb; b++) {
    const double psib = psi_seen(r) + 2.0 * AB_PI * b / r->nb;
    const double c = cos(psib), s = sin(psib);
    const double *q = r->y + (size_t)b * 2 * (size_t)n, *qd = q + n, *qdd = r->qdd + (size_t)b * (size_t)n;
    /* one point load f (blade components) at blade position p, plus a couple m, in hub coordinates */
#define AB_ADD_POINT(p, f, m)                                                        \
  do {                                                                               \
    const double P_[3] = {c * (p)[0] - s * (p)[1], s * (p)[0] + c * (p)[1], (p)[2]}; \
    const double F_[3] = {c * (f)[0] - s * (f)[1], s * (f)[0] + c * (f)[1], (f)[2]}; \
    const double M_[3] = {c * (m)[0] - s * (m)[1], s * (m)[0] + c * (m)[1], (m)[2]}; \
    hub[0] += F_[0];                                                                 \
    hub[1] += F_[1];                                                                 \
    hub[2] += F_[2];                                                                 \
    hub[3] += P_[1] * F_[2] - P_[2] * F_[1] + M_[0];                                 \
    hub[4] += P_[2] * F_[0] - P_[0] * F_[2] + M_[1];                                 \
    hub[5] += P_[0] * F_[1] - P_[1] * F_[0] + M_[2];                                 \
  } while (0)
    for (int k = 0; k < r->ns; k++) {
      const size_t at = (size_t)b * (size_t)r->ns + (size_t)k;
      const double dr = ab_aero_be_station_width(r->be, k);
      const double p[3] = {red->st_r[k], r->st_v[at], r->st_w[at]};
      const double f[3] = {0.0, r->st_fy[at] * dr, r->st_fz[at] * dr};
      const double m[3] = {r->st_mx[at] * dr, 0.0, 0.0};
      AB_ADD_POINT(p, f, m);
    }
    hub_terms t;
    blade_hub_terms(hub_seen(r), psib, &t);
    for (int j = 0; j < red->n_lq; j++) {
      double f[3], p[3];
      const double m[3] = {0, 0, 0};
      mass_point_force(r, j, q, qd, qdd, &t, f, p);
      AB_ADD_POINT(p, f, m);
    }
#undef AB_ADD_POINT
  }
cleanup:
  return st;
}
