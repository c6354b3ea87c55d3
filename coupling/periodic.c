/* One-revolution averages, periodic steady state, trim (Newton with a finite-difference Jacobian and
 * Broyden updates on the periodic steady state).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "coupling/coupling_impl.h"

void ab_coupling_periodic_opts_default(ab_coupling_periodic_opts *o) {
  o->max_revs = 200;
  o->tol = 1e-8;
  o->accelerate = 4;
  o->extrapolate = 6;
  o->method = AB_COUPLING_PERIODIC_AUTO;
  o->init_revs = 2;
  o->newton_max = 16;
  o->fd_step = 1e-6;
  o->symmetric = 1;
  o->reuse_jacobian = 0;
  o->approx_jacobian = 0;
  o->equilibrium = 1;
}

/* Weights of the state components: displacements on max |q|, rates on max(max |q'|, Omega max |q|), inflow
 * states on max(|x|, 1e-3 max |x| over the inflow states, 1e-6) (the periodic convergence measure: a harmonic
 * inflow state a thousand times below the leading one is measured on a thousandth of it, not on itself). */
static void state_scales(const ab_coupling_rotor *r, const double *y, double *sq, double *sqd) {
  double a = 0.0, b = 0.0;
  for (int bl = 0; bl < r->nb; bl++)
    for (int i = 0; i < r->n; i++) {
      const size_t iq = (size_t)bl * 2 * (size_t)r->n + (size_t)i;
      a = fmax(a, fabs(y[iq]));
      b = fmax(b, fabs(y[iq + (size_t)r->n]));
    }
  a = fmax(a, r->q_floor);
  b = fmax(b, r->Omega * a);
  *sq = a;
  *sqd = b;
}

/* the floor of an inflow state's scale: 1e-3 of the largest inflow state, at least 1e-6 */
static double inflow_floor(const ab_coupling_rotor *r, const double *y) {
  double m = 0.0;
  for (int i = 2 * r->n * r->nb; i < r->ny; i++) m = fmax(m, fabs(y[i]));
  return fmax(1e-3 * m, 1e-6);
}

static double weight(const ab_coupling_rotor *r, int i, const double *y, double sq, double sqd, double xf) {
  const int nq = 2 * r->n * r->nb;
  if (i >= nq) return 1.0 / fmax(fabs(y[i]), xf);
  return (i / r->n) % 2 ? 1.0 / sqd : 1.0 / sq;
}

/* Reduced-rank extrapolation of the K + 2 stored once-per-rev states Y (columns) into y:
 * y = sum_a g_a Y_a with sum g = 1 minimising |sum_a g_a W (Y_{a+1} - Y_a)|. Returns 0 on success. */
static int rre(const ab_coupling_rotor *r, int K, const double *Y, double *y) {
  double Gm[(AB_COUPLING_RRE_MAX + 1) * (AB_COUPLING_RRE_MAX + 1)], g[AB_COUPLING_RRE_MAX + 1];
  const int m = K + 1, ny = r->ny;
  double sq, sqd;
  state_scales(r, Y + (size_t)(K + 1) * (size_t)ny, &sq, &sqd);
  const double xf = inflow_floor(r, Y + (size_t)(K + 1) * (size_t)ny);
  for (int a = 0; a < m; a++)
    for (int b = a; b < m; b++) {
      double sum = 0.0;
      for (int i = 0; i < ny; i++) {
        const double w = weight(r, i, Y + (size_t)(K + 1) * (size_t)ny, sq, sqd, xf);
        const double ua = Y[(size_t)(a + 1) * ny + i] - Y[(size_t)a * ny + i];
        const double ub = Y[(size_t)(b + 1) * ny + i] - Y[(size_t)b * ny + i];
        sum += w * w * ua * ub;
      }
      Gm[a * m + b] = Gm[b * m + a] = sum;
    }
  double big = 0.0;
  for (int a = 0; a < m; a++) big = fmax(big, Gm[a * m + a]);
  if (!(big > 0.0)) return 1;
  for (int a = 0; a < m; a++) Gm[a * m + a] += 1e-13 * big; /* regularisation of the nearly dependent differences */
  /* solve Gm g = 1 by Cholesky */
  for (int j = 0; j < m; j++) {
    double d = Gm[j * m + j];
    for (int k = 0; k < j; k++) d -= Gm[j * m + k] * Gm[j * m + k];
    if (!(d > 0.0)) return 1;
    d = sqrt(d);
    Gm[j * m + j] = d;
    for (int i = j + 1; i < m; i++) {
      double v = Gm[i * m + j];
      for (int k = 0; k < j; k++) v -= Gm[i * m + k] * Gm[j * m + k];
      Gm[i * m + j] = v / d;
    }
  }
  for (int i = 0; i < m; i++) {
    double v = 1.0;
    for (int k = 0; k < i; k++) v -= Gm[i * m + k] * g[k];
    g[i] = v / Gm[i * m + i];
  }
  for (int i = m - 1; i >= 0; i--) {
    double v = g[i];
    for (int k = i + 1; k < m; k++) v -= Gm[k * m + i] * g[k];
    g[i] = v / Gm[i * m + i];
  }
  double sg = 0.0;
  for (int a = 0; a < m; a++) sg += g[a];
  if (!(fabs(sg) > 0.0) || !isfinite(sg)) return 1;
  for (int i = 0; i < ny; i++) {
    double v = 0.0;
    for (int a = 0; a < m; a++) v += g[a] / sg * Y[(size_t)a * ny + i];
    if (!isfinite(v)) return 1;
    y[i] = v;
  }
  return 0;
}

ab_status ab_coupling_rotor_rev(ab_ctx *ctx, ab_coupling_rotor *r, ab_coupling_rev *rev) {
  ab_status st = AB_OK;
  ab_coupling_output o;
  const int N = r->spr;
  const double span = r->R - r->e;
  double hc[6] = {0}, hs[6] = {0};
  memset(rev, 0, sizeof *rev);
  AB_CHECK(fabs(N * r->dpsi - 2.0 * AB_PI) <= 1e-9, AB_E_USAGE,
           "one-revolution averages need a step that divides the revolution; the step is %.6g deg (set by a host frame "
           "time): restore the model's step first",
           r->dpsi / AB_DEG);
  for (int s = 0; s < N; s++) {
    AB_TRY(ab_coupling_rotor_get(ctx, r, &o));
    const double c = cos(o.psi), sn = sin(o.psi), beta = o.tip_w[0] / span;
    rev->ct += o.ct;
    rev->cq += o.cq;
    rev->ct_aero += o.ct_aero;
    rev->cmx_aero += o.cmx_aero;
    rev->cmy_aero += o.cmy_aero;
    rev->beta0 += beta;
    rev->beta1c += 2.0 * beta * c;
    rev->beta1s += 2.0 * beta * sn;
    rev->tip_w_mean += o.tip_w[0];
    rev->tip_v_mean += o.tip_v[0];
    rev->tip_phi_mean += o.tip_phi[0];
    rev->lambda_mean += o.lambda_mean;
    rev->lambda_m += o.lambda_m;
    for (int d = 0; d < 6; d++) {
      rev->hub_mean[d] += o.hub_fixed[d];
      hc[d] += 2.0 * o.hub_fixed[d] * c;
      hs[d] += 2.0 * o.hub_fixed[d] * sn;
    }
    AB_TRY(ab_coupling_rotor_step(ctx, r));
  }
  rev->ct /= N;
  rev->cq /= N;
  rev->cp = rev->cq;
  rev->ct_aero /= N;
  rev->cmx_aero /= N;
  rev->cmy_aero /= N;
  rev->beta0 /= N;
  rev->beta1c /= N;
  rev->beta1s /= N;
  rev->tip_w_mean /= N;
  rev->tip_v_mean /= N;
  rev->tip_phi_mean /= N;
  rev->lambda_mean /= N;
  rev->lambda_m /= N;
  for (int d = 0; d < 6; d++) {
    rev->hub_mean[d] /= N;
    rev->hub_1p[d] = hypot(hc[d] / N, hs[d] / N);
  }
  rev->revs = 1;
cleanup:
  return st;
}

/* Fixed-point revolutions (at most max_revs) until the once-per-rev change is below tol; *change the last change. */
static ab_status fixed_point(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_periodic_opts *opts, int max_revs,
                             ab_coupling_rev *rev, double *change_out) {
  ab_status st = AB_OK;
  const ab_coupling_periodic_opts o = *opts;
  double change = INFINITY;
  int revs = 0, nstore = 0;
  const int nq = 2 * r->n * r->nb;
  const int K = o.extrapolate < 0 ? 0 : (o.extrapolate > AB_COUPLING_RRE_MAX ? AB_COUPLING_RRE_MAX : o.extrapolate);
  while (revs < max_revs) {
    /* the state at the start of the revolution */
    memcpy(r->yrev, r->y, (size_t)r->ny * sizeof *r->y);
    AB_TRY(ab_coupling_rotor_rev(ctx, r, rev));
    revs++;
    if (revs <= o.accelerate && r->inflow && !r->inflow_uniform) {
      AB_TRY(ab_coupling_inflow_steady(ctx, r, rev->ct_aero > 0.0 ? rev->ct_aero : 0.0,
                                       rev->ct_aero > 0.0 ? rev->cmx_aero : 0.0,
                                       rev->ct_aero > 0.0 ? rev->cmy_aero : 0.0, r->y + nq));
      ab_coupling_rotor_history_reset(r);
    }
    double dmax = 0.0, smax_q = 0.0, smax_qd = 0.0;
    for (int b = 0; b < r->nb; b++)
      for (int i = 0; i < r->n; i++) {
        const size_t iq = (size_t)b * 2 * (size_t)r->n + (size_t)i, iv = iq + (size_t)r->n;
        smax_q = fmax(smax_q, fabs(r->y[iq]));
        smax_qd = fmax(smax_qd, fabs(r->y[iv]));
      }
    /* rates are measured on Omega times the displacement scale (in hover the steady rates vanish) */
    smax_qd = fmax(smax_qd, r->Omega * smax_q);
    for (int b = 0; b < r->nb; b++)
      for (int i = 0; i < r->n; i++) {
        const size_t iq = (size_t)b * 2 * (size_t)r->n + (size_t)i, iv = iq + (size_t)r->n;
        dmax = fmax(dmax, fabs(r->y[iq] - r->yrev[iq]) / (smax_q > 0.0 ? smax_q : 1.0));
        dmax = fmax(dmax, fabs(r->y[iv] - r->yrev[iv]) / (smax_qd > 0.0 ? smax_qd : 1.0));
      }
    const double xf = inflow_floor(r, r->y);
    for (int i = nq; i < r->ny; i++) dmax = fmax(dmax, fabs(r->y[i] - r->yrev[i]) / fmax(fabs(r->y[i]), xf));
    change = dmax;
    if (change <= o.tol) break;
    /* with the multistep ABM4 and ETD only while far from the orbit: it restarts after each extrapolation, which
     * perturbs the orbit at the level of its truncation error, so its last revolutions run undisturbed */
    if (K > 0 && revs > o.accelerate &&
        (!(r->integ == AB_COUPLING_ABM4 || r->integ == AB_COUPLING_ETD) || change > 1e3 * o.tol)) {
      memcpy(r->rre + (size_t)nstore * (size_t)r->ny, r->y, (size_t)r->ny * sizeof *r->y);
      if (++nstore == K + 2) {
        /* extrapolate, then restart the sequence from the extrapolated state (kept when it is finite) */
        if (rre(r, K, r->rre, r->yt) == 0) {
          memcpy(r->y, r->yt, (size_t)r->ny * sizeof *r->y);
          ab_coupling_rotor_history_reset(r);
        }
        nstore = 0;
      }
    }
  }
  rev->revs = revs;
  rev->change = change;
cleanup:
  *change_out = change;
  return st;
}

/* Weighted size of the state difference d (the periodic convergence measure, scales of y). */
static double wnorm(const ab_coupling_rotor *r, const double *y, const double *d) {
  double sq, sqd, m = 0.0;
  state_scales(r, y, &sq, &sqd);
  const double xf = inflow_floor(r, y);
  for (int i = 0; i < r->ny; i++) m = fmax(m, fabs(d[i]) * weight(r, i, y, sq, sqd, xf));
  return m;
}

/* The map: the state after 1/frac revolution from y0 at the current azimuth (multistep history restarted), blade k
 * relabelled k + 1 when frac > 1, into out; the rotor's azimuth and time are restored, its state is left at the end. */
static ab_status shoot(ab_ctx *ctx, ab_coupling_rotor *r, const double *y0, int frac, double *out) {
  ab_status st = AB_OK;
  const double psi0 = r->psi, t0 = r->time;
  const int nsteps = r->spr / frac, m = 2 * r->n;
  ab_coupling_rotor_state_set(r, y0);
  for (int s = 0; s < nsteps && st == AB_OK; s++) st = ab_coupling_rotor_step(ctx, r);
  r->psi = psi0;
  r->time = t0;
  ab_coupling_rotor_history_reset(r);
  AB_TRY(st);
  if (frac > 1) {
    /* blade k ends where blade k + 1 started: (S y)_{k+1} = y_k */
    for (int b = 0; b < r->nb; b++)
      memcpy(out + (size_t)((b + 1) % r->nb) * (size_t)m, r->y + (size_t)b * (size_t)m, (size_t)m * sizeof *out);
    for (int i = m * r->nb; i < r->ny; i++) out[i] = r->y[i];
  } else {
    memcpy(out, r->y, (size_t)r->ny * sizeof *out);
  }
cleanup:
  return st;
}

void ab_coupling_fd_steps(const ab_coupling_rotor *r, const double *y0, double fd, double *d) {
  const int ny = r->ny, nq = 2 * r->n * r->nb;
  double sq, sqd, sx = 1e-4;
  state_scales(r, y0, &sq, &sqd);
  for (int i = nq; i < ny; i++) sx = fmax(sx, fabs(y0[i]));
  for (int j = 0; j < ny; j++) d[j] = fd * fmax(fabs(y0[j]), j >= nq ? sx : ((j / r->n) % 2 ? sqd : sq));
}

/* Forward-difference Jacobian of shoot at y0 into J (f0 = shoot(y0) given); steps fd of each state's scale. */
static ab_status jacobian(ab_ctx *ctx, ab_coupling_rotor *r, const double *y0, const double *f0, int frac, double fd,
                          double *J) {
  ab_status st = AB_OK;
  const int ny = r->ny;
  double *d = r->sh_best; /* free during the differences (newton() refills it) */
  ab_coupling_fd_steps(r, y0, fd, d);
  for (int j = 0; j < ny; j++) {
    memcpy(r->sh_yp, y0, (size_t)ny * sizeof *y0);
    r->sh_yp[j] += d[j];
    const double dj = r->sh_yp[j] - y0[j]; /* the step as represented */
    AB_TRY(shoot(ctx, r, r->sh_yp, frac, r->sh_fp));
    for (int i = 0; i < ny; i++) J[i + (size_t)j * ny] = (r->sh_fp[i] - f0[i]) / dj;
  }
cleanup:
  return st;
}

/* The monodromy of shoot approximated along the trajectory from y0: the map's nsteps steps cut into nseg segments,
 * each propagated by e^{A_k h_k} with A_k = d(rhs)/dy (forward differences, steps fd of each state's scale) at the
 * state and azimuth of the step nearest the segment's middle, h_k its duration; J = S e^{A_{K-1} h_{K-1}} ... e^{A_0
 * h_0} (S the blade relabelling when frac > 1). A Newton (chord) Jacobian, not the Floquet matrix: nseg (ny + 1)
 * right-hand sides and nseg matrix exponentials instead of ny maps. The rotor's azimuth and time are restored, its
 * state is left at the end of the map. Returns AB_E_NUMERIC when an exponential fails, AB_E_DIVERGED from the
 * trajectory. */
static ab_status lin_jacobian(ab_ctx *ctx, ab_coupling_rotor *r, const double *y0, int frac, int nseg, double fd,
                              double *J) {
  ab_status st = AB_OK;
  const int ny = r->ny, nsteps = r->spr / frac, m = 2 * r->n;
  const size_t nn = (size_t)ny * (size_t)ny;
  const double psi0 = r->psi, t0 = r->time;
  double *A = NULL, *E = NULL, *P = NULL, *work = NULL, *ym = NULL, *g0 = NULL, *d = NULL;
  int *ipiv = NULL;
  if (nseg > nsteps) nseg = nsteps;
  if (nseg < 1) nseg = 1;
  AB_ALLOC(A, nn);
  AB_ALLOC(E, nn);
  AB_ALLOC(P, nn);
  AB_ALLOC(work, ab_coupling_expm_work_size(ny));
  AB_ALLOC(ym, ny);
  AB_ALLOC(g0, ny);
  AB_ALLOC(d, ny);
  AB_ALLOC(ipiv, ny);
  /* J accumulates the product, P takes E J */
  for (size_t k = 0; k < nn; k++) J[k] = 0.0;
  for (int i = 0; i < ny; i++) J[i + (size_t)i * ny] = 1.0;
  ab_coupling_rotor_state_set(r, y0);
  int at = 0; /* steps taken */
  for (int k = 0; k < nseg; k++) {
    const int s0 = (int)((long)k * nsteps / nseg), s1 = (int)((long)(k + 1) * nsteps / nseg), sm = (s0 + s1) / 2;
    for (; at < sm; at++) AB_TRY(ab_coupling_rotor_step(ctx, r));
    /* A at the middle state (the right-hand sides leave the rotor's workspace, not its state) */
    const double psim = r->psi;
    memcpy(ym, r->y, (size_t)ny * sizeof *ym);
    AB_TRY(ab_coupling_rhs(ctx, r, psim, ym, g0));
    ab_coupling_fd_steps(r, ym, fd, d);
    for (int j = 0; j < ny; j++) {
      const double yj = ym[j];
      ym[j] = yj + d[j];
      const double dj = ym[j] - yj;
      AB_TRY(ab_coupling_rhs(ctx, r, psim, ym, r->sh_fp));
      ym[j] = yj;
      for (int i = 0; i < ny; i++) A[i + (size_t)j * ny] = (r->sh_fp[i] - g0[i]) / dj * ((s1 - s0) * r->dt);
    }
    AB_CHECK(ab_coupling_expm(ny, A, E, work, ipiv) == 0, AB_E_NUMERIC,
             "periodic: the matrix exponential of the linearised rotor failed at psi = %g deg", psim / AB_DEG);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ny, ny, ny, 1.0, E, ny, J, ny, 0.0, P, ny);
    memcpy(J, P, nn * sizeof *J);
    ab_coupling_rotor_state_set(r, ym); /* the multistep history restarts after the differences */
  }
  for (; at < nsteps; at++) AB_TRY(ab_coupling_rotor_step(ctx, r));
  if (frac > 1) {
    /* the rows of blade k become blade k + 1's, as shoot relabels its end state */
    for (int j = 0; j < ny; j++)
      for (int b = 0; b < r->nb; b++)
        memcpy(P + (size_t)j * ny + (size_t)((b + 1) % r->nb) * (size_t)m, J + (size_t)j * ny + (size_t)b * (size_t)m,
               (size_t)m * sizeof *P);
    for (int j = 0; j < ny; j++)
      for (int i = m * r->nb; i < ny; i++) P[i + (size_t)j * ny] = J[i + (size_t)j * ny];
    memcpy(J, P, nn * sizeof *J);
  }
cleanup:
  r->psi = psi0;
  r->time = t0;
  ab_coupling_rotor_history_reset(r);
  ab_free(A);
  ab_free(E);
  ab_free(P);
  ab_free(work);
  ab_free(ym);
  ab_free(g0);
  ab_free(d);
  ab_free(ipiv);
  return st;
}

static int map_frac(const ab_coupling_rotor *r, int symmetric) {
  return symmetric && r->nb > 1 && r->spr % r->nb == 0 && !r->blades_differ ? r->nb : 1;
}

ab_status ab_coupling_rotor_monodromy(ab_ctx *ctx, ab_coupling_rotor *r, int frac, double fd_step, double *J) {
  ab_status st = AB_OK;
  AB_CHECK(r && J, AB_E_USAGE, "ab_coupling_rotor_monodromy: NULL argument");
  AB_CHECK(!r->sp_on, AB_E_USAGE, "the monodromy is at a fixed rotor speed: the rotor speed is free");
  AB_CHECK(frac == 1 || (frac == r->nb && r->spr % r->nb == 0 && !r->blades_differ), AB_E_USAGE,
           "monodromy over 1/%d revolution: expected 1 or the blade count %d with steps per revolution (%d) divisible "
           "by it and identical blades",
           frac, r->nb, r->spr);
  memcpy(r->sh_y0, r->y, (size_t)r->ny * sizeof *r->y);
  st = shoot(ctx, r, r->sh_y0, frac, r->sh_f0);
  if (st == AB_OK) st = jacobian(ctx, r, r->sh_y0, r->sh_f0, frac, fd_step > 0.0 ? fd_step : 1e-6, J);
  ab_coupling_rotor_state_set(r, r->sh_y0);
cleanup:
  return st;
}

/* The inflow's highest azimuthal harmonic: the blades force harmonics that are multiples of Nb, so hover is an
 * equilibrium only when the inflow has none (uniform, Peters-HaQuang with Nb > 1, Peters-He below Nb). */
static int inflow_harmonic(const ab_coupling_rotor *r) {
  if (!r->inflow || r->inflow_uniform) return 0;
  return r->model->aero.inflow == AB_INPUT_INFLOW_PETERS_HE ? r->model->aero.harmonics : 1;
}

/* (J - I) dx = b (or J dx = b with shift 0) for the ny x ny J: LU, and where it is singular (a neutral state: a body
 * dof without a spring, a state nothing depends on) the minimum-norm least-squares step. b is overwritten by dx. */
static int newton_solve(ab_coupling_rotor *r, const double *J, double shift, double *b) {
  const int ny = r->ny;
  for (size_t k = 0; k < (size_t)ny * ny; k++) r->sh_lu[k] = J[k];
  for (int i = 0; i < ny; i++) r->sh_lu[i + (size_t)i * ny] -= shift;
  memcpy(r->sh_fp, b, (size_t)ny * sizeof *b);
  if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, ny, 1, r->sh_lu, ny, r->sh_ipiv, b, ny) == 0) {
    int fin = 1;
    for (int i = 0; i < ny; i++) fin = fin && isfinite(b[i]);
    if (fin) return 0;
  }
  for (size_t k = 0; k < (size_t)ny * ny; k++) r->sh_lu[k] = J[k];
  for (int i = 0; i < ny; i++) r->sh_lu[i + (size_t)i * ny] -= shift;
  memcpy(b, r->sh_fp, (size_t)ny * sizeof *b);
  lapack_int rank;
  double *sv = r->sh_best; /* ny singular values; the caller's sh_best is free here */
  return LAPACKE_dgelsd(LAPACK_COL_MAJOR, ny, ny, 1, r->sh_lu, ny, b, ny, sv, 1e-12, &rank) != 0;
}

/* Newton shooting from the current state: on success (*ok = 1) the rotor holds the periodic state y0 (residual
 * <= tol) at the starting azimuth; otherwise (*ok = 0) the best state found. Errors other than a failed shot
 * (divergence of a trial state) are returned. */
static ab_status newton(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_periodic_opts *o, ab_coupling_rev *rev,
                        int *ok) {
  ab_status st = AB_OK;
  const int ny = r->ny, frac = map_frac(r, o->symmetric);
  const int itmax =
      o->newton_max < 0 ? 0 : (o->newton_max > AB_COUPLING_NEWTON_MAX ? AB_COUPLING_NEWTON_MAX : o->newton_max);
  const double fd = o->fd_step > 0.0 ? o->fd_step : 1e-6;
  double *y0 = r->sh_y0, *f = r->sh_f0, *dx = r->sh_fp;
  *ok = 0;
  memcpy(y0, r->y, (size_t)ny * sizeof *y0);
  memcpy(r->sh_best, y0, (size_t)ny * sizeof *y0);
  AB_TRY(shoot(ctx, r, y0, frac, f));
  int shots = 1;
  for (int i = 0; i < ny; i++) f[i] -= y0[i];
  double res = wnorm(r, y0, f);
  rev->n_res = 1;
  rev->res[0] = res;
  const int reuse =
      o->reuse_jacobian && r->jac_ok && r->jac_frac == frac && r->jac_omega == r->Omega && r->jac_H == r->H;
  if (!reuse) r->jac_ok = 0;
  /* the linearised monodromy first (approx_jacobian), forward differences once it is slow */
  const int nseg = o->approx_jacobian > 0 ? (o->approx_jacobian + frac - 1) / frac : 0;
  int approx = o->reuse_jacobian && nseg > 0 && (!r->inflow_uniform || r->inflow_frozen), japprox = 0;
  for (int it = 0; it < itmax && res > o->tol; it++) {
    if (!r->jac_ok || !o->reuse_jacobian) {
      ab_status js = AB_OK;
      japprox = approx;
      if (approx) {
        /* its trajectory and its right-hand sides, counted in maps */
        const int per_map = (r->spr / frac) * (r->integ == AB_COUPLING_ETDRK4 || r->integ == AB_COUPLING_RK4 ? 4 : 1);
        js = lin_jacobian(NULL, r, y0, frac, nseg, fd, r->jac);
        shots += 1 + (nseg * (ny + 1) + per_map - 1) / per_map;
        if (js != AB_OK) japprox = approx = 0; /* forward differences below */
      }
      if (!japprox) {
        /* J = d(S Phi)/dy0 at y0: shoot(y0) = f + y0 */
        for (int i = 0; i < ny; i++) r->sh_yp[i] = f[i] + y0[i];
        memcpy(r->sh_lu, r->sh_yp, (size_t)ny * sizeof *y0); /* keep shoot(y0) while jacobian() uses sh_yp */
        js = jacobian(NULL, r, y0, r->sh_lu, frac, fd, r->jac);
        shots += ny;
      }
      rev->jacobians++;
      if (js == AB_E_DIVERGED) goto fail; /* a perturbed state diverged: not a periodic solve for Newton */
      if (js != AB_OK) AB_TRY(jacobian(ctx, r, y0, r->sh_lu, frac, fd, r->jac)); /* again, for the message */
      r->jac_ok = 1;
      r->jac_frac = frac;
      r->jac_omega = r->Omega;
      r->jac_H = r->H;
      r->jac_mu = r->mu;
    }
    /* (J - I) dx = -f */
    double *rhs = r->k4;
    for (int i = 0; i < ny; i++) rhs[i] = -f[i];
    if (newton_solve(r, r->jac, 1.0, rhs)) goto fail;
    memcpy(dx, rhs, (size_t)ny * sizeof *dx);
    /* the Newton step, halved (at most 4 times) while it does not reduce the residual */
    double lam = 1.0, res1 = INFINITY;
    for (int ls = 0; ls < 5; ls++, lam *= 0.5) {
      for (int i = 0; i < ny; i++) r->sh_best[i] = y0[i] + lam * dx[i];
      ab_status ss = shoot(NULL, r, r->sh_best, frac, r->sh_yp);
      shots++;
      if (ss == AB_E_DIVERGED) continue;                                  /* a trial state diverged: a shorter step */
      if (ss != AB_OK) AB_TRY(shoot(ctx, r, r->sh_best, frac, r->sh_yp)); /* again, for the message */
      for (int i = 0; i < ny; i++) r->sh_yp[i] -= r->sh_best[i];
      res1 = wnorm(r, r->sh_best, r->sh_yp);
      if (res1 < res) break;
    }
    if (!(res1 < res)) {
      /* no progress: a fresh Jacobian once (by forward differences after a linearised one), else give up */
      if (o->reuse_jacobian && (rev->jacobians == 0 || japprox)) {
        r->jac_ok = 0;
        approx = japprox = 0;
        continue;
      }
      break;
    }
    memcpy(y0, r->sh_best, (size_t)ny * sizeof *y0);
    memcpy(f, r->sh_yp, (size_t)ny * sizeof *f);
    if (o->reuse_jacobian && res1 > 0.5 * res) {
      r->jac_ok = 0; /* slow: refresh the monodromy, by forward differences after a linearised one */
      if (japprox) approx = 0;
    }
    res = res1;
    rev->newton = it + 1;
    rev->res[rev->n_res++] = res;
  }
  *ok = res <= o->tol;
fail:
  ab_coupling_rotor_state_set(r, y0);
  rev->revs += (shots + frac - 1) / frac;
  rev->change = res;
cleanup:
  return st;
}

/* The equilibrium's residual at y: the state derivative; for the algebraic uniform inflow, its distance from the
 * momentum value of the loads at y. */
static ab_status eq_residual(ab_ctx *ctx, ab_coupling_rotor *r, double psi, const double *y, double *out) {
  ab_status st = AB_OK;
  const int nq = 2 * r->n * r->nb;
  AB_TRY(ab_coupling_rhs(ctx, r, psi, y, out));
  if (r->inflow_uniform && !r->inflow_frozen) {
    const int pos = r->ct_aero > 0.0;
    AB_TRY(ab_coupling_inflow_steady(ctx, r, pos ? r->ct_aero : 0.0, pos ? r->cmx_aero : 0.0, pos ? r->cmy_aero : 0.0,
                                     out + nq));
    for (int i = 0; i < r->ni; i++) out[nq + i] = y[nq + i] - out[nq + i];
  }
cleanup:
  return st;
}

/* Hover of an axisymmetric rotor (identical blades, mu = 0, no cyclic, no prescribed hub motion): the periodic state
 * is an equilibrium, rhs(y) = 0 with the uniform inflow at its momentum value. Newton on it with a forward-difference
 * Jacobian (ny evaluations of the right-hand side, not ny shots), then one shot to measure its once-per-rev change
 * like any other periodic state. *ok = 1 when that change is within tol (the rotor holds the state). */
static ab_status equilibrium(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_periodic_opts *o,
                             ab_coupling_rev *rev, int *ok) {
  ab_status st = AB_OK;
  const int ny = r->ny, frac = map_frac(r, o->symmetric);
  const double psi = r->psi, fd = o->fd_step > 0.0 ? o->fd_step : 1e-6;
  double *y0 = r->sh_y0, *g = r->sh_f0, *gp = r->sh_yp, *J = r->jac, *dx = r->k4;
  *ok = 0;
  memcpy(y0, r->y, (size_t)ny * sizeof *y0);
  memcpy(r->yrev, r->y, (size_t)ny * sizeof *y0); /* the starting state, restored when this fails */
  for (int it = 0; it < 20; it++) {
    AB_TRY(eq_residual(ctx, r, psi, y0, g));
    ab_coupling_fd_steps(r, y0, fd, dx);
    for (int j = 0; j < ny; j++) {
      memcpy(r->ya, y0, (size_t)ny * sizeof *y0);
      r->ya[j] += dx[j];
      AB_TRY(eq_residual(ctx, r, psi, r->ya, gp));
      for (int i = 0; i < ny; i++) J[i + (size_t)j * ny] = (gp[i] - g[i]) / (r->ya[j] - y0[j]);
    }
    for (int i = 0; i < ny; i++) dx[i] = -g[i];
    if (newton_solve(r, J, 0.0, dx)) break;
    for (int i = 0; i < ny; i++) y0[i] += dx[i];
    rev->newton = it + 1;
    if (wnorm(r, y0, dx) < 1e-3 * o->tol) break;
  }
  r->jac_ok = 0; /* r->jac held the equilibrium's Jacobian, not a monodromy */
  /* its once-per-rev change, measured as the shooting's */
  AB_TRY(shoot(ctx, r, y0, frac, g));
  for (int i = 0; i < ny; i++) g[i] -= y0[i];
  rev->change = wnorm(r, y0, g);
  rev->res[0] = rev->change;
  rev->n_res = 1;
  rev->revs = 1;
  *ok = rev->change <= o->tol;
  ab_coupling_rotor_state_set(r, *ok ? y0 : r->yrev);
  return st;
cleanup:
  ab_coupling_rotor_state_set(r, r->yrev);
  return st;
}

ab_status ab_coupling_rotor_periodic(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_periodic_opts *opts,
                                     ab_coupling_rev *rev) {
  ab_status st = AB_OK;
  ab_coupling_periodic_opts o;
  ab_coupling_rev info;
  double change = INFINITY;
  AB_CHECK(!r->sp_on, AB_E_USAGE,
           "the periodic state is at a fixed rotor speed: the rotor speed is free (trim --autorotation finds the speed "
           "of zero torque)");
  if (opts)
    o = *opts;
  else
    ab_coupling_periodic_opts_default(&o);
  memset(&info, 0, sizeof info);
  memset(rev, 0, sizeof *rev);
  int revs = 0;
  if (o.method == AB_COUPLING_PERIODIC_AUTO && o.equilibrium && ab_coupling_axisym_hover(r) &&
      inflow_harmonic(r) < r->nb) {
    /* hover of an axisymmetric rotor: its equilibrium, else the shooting below from the best state found */
    int ok = 0;
    ab_coupling_rev eq;
    memset(&eq, 0, sizeof eq);
    ab_status es = equilibrium(NULL, r, &o, &eq, &ok);
    if (es == AB_OK && ok) {
      AB_TRY(ab_coupling_rotor_rev(ctx, r, rev)); /* the averages over one revolution from the periodic state */
      rev->revs = eq.revs + 1;
      rev->change = eq.change;
      rev->newton = eq.newton;
      rev->jacobians = 1;
      rev->n_res = eq.n_res;
      memcpy(rev->res, eq.res, sizeof rev->res);
      rev->equilibrium = 1;
      goto cleanup;
    }
  }
  if (o.method != AB_COUPLING_PERIODIC_NEWTON) {
    /* fixed point: all of it (FIXED) or the initial revolutions (AUTO) */
    const int n0 =
        o.method == AB_COUPLING_PERIODIC_FIXED ? o.max_revs : (o.init_revs < o.max_revs ? o.init_revs : o.max_revs);
    AB_TRY(fixed_point(ctx, r, &o, n0, rev, &change));
    revs += rev->revs;
  }
  /* Newton; when it stalls (AUTO), ten fixed-point revolutions from its best state (no inflow resets: they would
   * undo its progress) let the rotor's own damping carry the state towards the orbit, then Newton again */
  int tries = 0;
  while (change > o.tol && o.method != AB_COUPLING_PERIODIC_FIXED && tries < 4) {
    int ok = 0;
    ab_coupling_rev ni;
    memset(&ni, 0, sizeof ni);
    AB_TRY(newton(ctx, r, &o, &ni, &ok));
    tries++;
    revs += ni.revs;
    change = ni.change;
    info.newton += ni.newton;
    info.jacobians += ni.jacobians;
    for (int k = 0; k < ni.n_res && info.n_res <= AB_COUPLING_NEWTON_MAX; k++) info.res[info.n_res++] = ni.res[k];
    if (ok) {
      AB_TRY(ab_coupling_rotor_rev(ctx, r, rev)); /* the averages over one revolution from the periodic state */
      revs += 1;
      break;
    }
    if (o.method != AB_COUPLING_PERIODIC_AUTO || revs >= o.max_revs) break;
    ab_coupling_periodic_opts of = o;
    of.accelerate = 0;
    const int nf = tries < 4 ? 10 : o.max_revs - revs;
    AB_TRY(fixed_point(ctx, r, &of, nf < o.max_revs - revs ? nf : o.max_revs - revs, rev, &change));
    revs += rev->revs;
  }
  rev->revs = revs;
  rev->change = change;
  rev->newton = info.newton;
  rev->jacobians = info.jacobians;
  rev->n_res = info.n_res;
  memcpy(rev->res, info.res, sizeof rev->res);
  AB_CHECK(change <= o.tol, AB_E_NO_CONVERGENCE,
           "no periodic steady state after %d revolutions%s: the once-per-rev state still changes by %.3g "
           "(tolerance %.3g); the rotor may be unstable",
           revs, info.n_res ? " and Newton shooting" : "", change, o.tol);
cleanup:
  return st;
}
