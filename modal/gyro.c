/* aeroblade modal: gyroscopic and damped modes.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Quadratic problem (s^2 M + s D + K) x = 0 with
 *   K = H Ke + Omega^2 Komega,
 *   D = f_d [ C + eta M + lambda H Ke + M Phi diag(2 zeta_k omega_k) Phi^T M ] + Omega G
 * (C discrete dampers; Rayleigh eta, lambda, seed 004 eq 3; modal ratios zeta_k on the undamped modes Phi, which
 * gives exactly diag(2 zeta_k omega_k) in modal coordinates since Phi^T M Phi = I; Omega G Coriolis).
 * First-order form A z = s B z, z = [x; s x], A = [0 I; -K -D], B = [I 0; 0 M] (Tisseur & Meerbergen 2001,
 * SIAM Review 43(2), "The quadratic eigenvalue problem", sec. 3.4). ARPACK dnaupd/dneupd in mode 3 with a real
 * shift sigma: OP = (A - sigma B)^{-1} B. With y = B w the solve (A - sigma B) z = y reduces to one n x n system
 *   (K + sigma D + sigma^2 M) z1 = -(M w2 + (D + sigma M) w1),   z2 = w1 + sigma z1,
 * factorised once per (H, Omega) by UMFPACK (symbolic analysis once). The low-rank modal-damping term enters
 * through the Sherman-Morrison-Woodbury identity (p extra solves per factorisation, p = damped modes).
 * Frequencies reported: omega = |Im s| (damped frequency, rad/s), damping ratio zeta = -Re s / |s|.
 * Dense cross-check: LAPACKE_dggev on (A, B).
 */
#define _POSIX_C_SOURCE 200809L
#include <arpack.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "modal/ab_modal.h"

struct ab_modal_gyro {
  int n;
  const ab_fem_matrix *M, *Ke, *Komega, *G, *C;
  ab_fem_lincomb *S_lc;  /* K + sigma D + sigma^2 M (sparse part) over [Ke, Komega, G, M, C] */
  ab_fem_lincomb *D_lc;  /* D sparse part over [Ke, G, M, C] */
  ab_fem_lu *lu;
  int analysed;
  ab_modal_opts opts;
  ab_modal_sym *sym;     /* undamped modes for modal damping */
  ab_modal_result *und;
  /* modal damping low rank: W = M Phi (n x p), c_k = f_d 2 zeta_k omega_k */
  int p;
  double *W, *c, *Y, *Q; /* Y = S^{-1} W (n x p); Q = LU of diag(1/(sigma c)) + W^T Y */
  int *ipiv;
  /* ARPACK workspace */
  int nev, ncv;
  double *resid, *v, *workd, *workl, *workev, *dr, *di, *z, *tmp1, *tmp2, *tmp3, *tmp4;
  double *rv; /* 6 n: K, D, M times the real and imaginary parts (residuals) */
  double H, Omega;
  int *select;
  double sigma;
  const ab_fem_matrix *D; /* last D (owned by D_lc) */
  const ab_fem_matrix *S;
};

void ab_modal_damping_default(ab_modal_damping *d) {
  memset(d, 0, sizeof *d);
  d->factor = 1.0;
}

ab_status ab_modal_rayleigh_from_pairs(ab_ctx *ctx, double f1, double zeta1, double f2, double zeta2, double *eta,
                                       double *lambda) {
  /* zeta(omega) = eta / (2 omega) + lambda omega / 2 (seed 004 eq 6) at two frequencies */
  double w1 = 2 * AB_PI * f1, w2 = 2 * AB_PI * f2, det;
  if (!(f1 > 0) || !(f2 > 0) || fabs(f1 - f2) <= 1e-12 * fmax(f1, f2))
    return AB_ERR(ctx, AB_E_INPUT, "Rayleigh damping needs two different positive frequencies f1, f2 [Hz], got %g and %g",
                  f1, f2);
  det = (1 / (2 * w1)) * (w2 / 2) - (w1 / 2) * (1 / (2 * w2));
  *eta = (zeta1 * (w2 / 2) - (w1 / 2) * zeta2) / det;
  *lambda = ((1 / (2 * w1)) * zeta2 - zeta1 * (1 / (2 * w2))) / det;
  return AB_OK;
}

ab_status ab_modal_damping_from_model(ab_ctx *ctx, const ab_input_model *m, ab_modal_damping *d, int *damped) {
  const ab_input_damping *in = &m->structure.damping;
  int any = 0;
  ab_modal_damping_default(d);
  d->factor = m->structure.f_damping;
  if (in->model == AB_INPUT_DAMPING_MODAL && in->n_ratio > 0) {
    d->n_zeta = in->n_ratio;
    d->zeta = in->ratio;
    any = 1;
  } else if (in->model == AB_INPUT_DAMPING_RAYLEIGH) {
    if (in->rayleigh_from_pairs) {
      const ab_status st = ab_modal_rayleigh_from_pairs(ctx, in->f1, in->zeta1, in->f2, in->zeta2, &d->eta, &d->lambda);
      if (st != AB_OK) return st;
    } else {
      d->eta = in->eta;
      d->lambda = in->lambda;
    }
    any = d->eta != 0 || d->lambda != 0;
  }
  if (damped) *damped = any;
  return AB_OK;
}

void ab_modal_gyro_destroy(ab_modal_gyro **gp) {
  ab_modal_gyro *g;
  if (!gp || !*gp) return;
  g = *gp;
  ab_fem_lincomb_destroy(&g->S_lc);
  ab_fem_lincomb_destroy(&g->D_lc);
  ab_fem_lu_destroy(&g->lu);
  ab_modal_sym_destroy(&g->sym);
  ab_modal_result_destroy(&g->und);
  ab_free(g->W);
  ab_free(g->c);
  ab_free(g->Y);
  ab_free(g->Q);
  ab_free(g->ipiv);
  ab_free(g->resid);
  ab_free(g->v);
  ab_free(g->workd);
  ab_free(g->workl);
  ab_free(g->workev);
  ab_free(g->dr);
  ab_free(g->di);
  ab_free(g->z);
  ab_free(g->tmp1);
  ab_free(g->tmp2);
  ab_free(g->tmp3);
  ab_free(g->tmp4);
  ab_free(g->select);
  ab_free(g->rv);
  ab_free(g);
  *gp = NULL;
}

int ab_modal_gyro_needed(const ab_beam *beam, int coriolis, int damped) {
  return coriolis || damped || ab_beam_C(beam);
}

ab_status ab_modal_gyro_create(ab_ctx *ctx, const ab_fem_matrix *M, const ab_fem_matrix *Ke, const ab_fem_matrix *Komega,
                               const ab_fem_matrix *G, const ab_fem_matrix *C, const ab_modal_opts *opts,
                               ab_modal_gyro **out) {
  ab_status st = AB_OK;
  ab_modal_gyro *g = NULL;
  const ab_fem_matrix *sm[5], *dm[4];
  int nt, n, lworkl;
  *out = NULL;
  AB_CHECK(M && Ke && Komega && G, AB_E_USAGE, "gyroscopic solver needs M, Ke, Komega and G");
  n = ab_fem_matrix_n(M);
  AB_ALLOC(g, 1);
  g->n = n;
  g->M = M;
  g->Ke = Ke;
  g->Komega = Komega;
  g->G = G;
  g->C = C;
  if (opts)
    g->opts = *opts;
  else
    ab_modal_opts_default(&g->opts);
  AB_CHECK(g->opts.n_modes >= 1, AB_E_USAGE, "at least one mode must be asked for, got %d", g->opts.n_modes);
  AB_CHECK(g->opts.tol > 0, AB_E_USAGE, "ARPACK tolerance must be > 0 (0 would lose the default on later calls)");
  if (g->opts.n_modes > n) g->opts.n_modes = n;
  sm[0] = Ke;
  sm[1] = Komega;
  sm[2] = G;
  sm[3] = M;
  nt = 4;
  if (C) sm[nt++] = C;
  AB_TRY(ab_fem_lincomb_create(ctx, nt, sm, &g->S_lc));
  dm[0] = Ke;
  dm[1] = G;
  dm[2] = M;
  nt = 3;
  if (C) dm[nt++] = C;
  AB_TRY(ab_fem_lincomb_create(ctx, nt, dm, &g->D_lc));
  AB_TRY(ab_fem_lu_create(ctx, &g->lu));
  /* ARPACK sizes: eigenvalues in conjugate pairs, so ask for 2 n_modes (+ 2 for a split pair) */
  g->nev = 2 * g->opts.n_modes + 2;
  if (g->nev > 2 * n - 2) g->nev = 2 * n - 2;
  g->ncv = g->opts.ncv > 0 ? g->opts.ncv : 2 * g->nev + 1;
  if (g->ncv < 30) g->ncv = 30;
  if (g->ncv > 2 * n) g->ncv = 2 * n;
  /* dnaupd needs nev + 2 <= ncv <= N (N = 2 n, ARPACK dnaupd.f: "NCV-NEV >= 2 and less than or equal to N"); it
   * would stop with info -3 only at the first solve */
  AB_CHECK(g->ncv >= g->nev + 2, AB_E_USAGE,
           "ncv = %d is too small for %d gyroscopic modes: ARPACK (dnaupd) is asked for nev = 2 n_modes + 2 = %d "
           "eigenvalues of the first-order system and needs nev + 2 .. 2 n (%d .. %d) Arnoldi vectors%s: raise ncv, "
           "or set it to 0 for the automatic choice",
           g->opts.ncv, g->opts.n_modes, g->nev, g->nev + 2, 2 * n,
           g->opts.ncv < 30 ? " (values below 30 are raised to 30)" : "");
  lworkl = 3 * g->ncv * g->ncv + 6 * g->ncv;
  AB_ALLOC(g->resid, 2 * n);
  AB_ALLOC(g->v, (size_t)2 * n * g->ncv);
  AB_ALLOC(g->workd, 3 * 2 * n);
  AB_ALLOC(g->workl, lworkl);
  AB_ALLOC(g->workev, 3 * g->ncv);
  AB_ALLOC(g->dr, g->nev + 1);
  AB_ALLOC(g->di, g->nev + 1);
  AB_ALLOC(g->z, (size_t)2 * n * (g->nev + 1));
  AB_ALLOC(g->select, g->ncv);
  AB_ALLOC(g->tmp1, n);
  AB_ALLOC(g->tmp2, n);
  AB_ALLOC(g->tmp3, n);
  AB_ALLOC(g->tmp4, n);
  AB_ALLOC(g->rv, (size_t)6 * n);
  *out = g;
  return AB_OK;
cleanup:
  ab_modal_gyro_destroy(&g);
  return st;
}

/* y += D x (sparse part and the modal low-rank part) */
static void apply_D(const ab_modal_gyro *g, const double *x, double *y) {
  ab_fem_matrix_mult(g->D, 1.0, x, 1.0, y);
  for (int k = 0; k < g->p; k++) {
    const double *w = g->W + (size_t)k * g->n;
    double d = 0;
    for (int i = 0; i < g->n; i++) d += w[i] * x[i];
    d *= g->c[k];
    for (int i = 0; i < g->n; i++) y[i] += d * w[i];
  }
}

/* z = S_total^{-1} b (Woodbury for the modal low-rank term); b and z may not alias tmp4 */
static ab_status solve_S(ab_ctx *ctx, ab_modal_gyro *g, const double *b, double *z) {
  ab_status st = AB_OK;
  AB_TRY(ab_fem_lu_solve(ctx, g->lu, b, z, 0));
  if (g->p > 0) {
    double t[64];
    int p = g->p;
    for (int k = 0; k < p; k++) {
      const double *w = g->W + (size_t)k * g->n;
      double d = 0;
      for (int i = 0; i < g->n; i++) d += w[i] * z[i];
      t[k] = d;
    }
    LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', p, 1, g->Q, p, g->ipiv, t, p);
    for (int k = 0; k < p; k++) {
      const double *y = g->Y + (size_t)k * g->n;
      for (int i = 0; i < g->n; i++) z[i] -= t[k] * y[i];
    }
  }
cleanup:
  return st;
}

#define AB_GYRO_MAX_MODAL 64

static ab_status setup_modal_damping(ab_ctx *ctx, ab_modal_gyro *g, double H, double Omega, const ab_modal_damping *dp) {
  ab_status st = AB_OK;
  int p;
  g->p = 0;
  if (!dp || dp->n_zeta <= 0) return AB_OK;
  p = dp->n_zeta == 1 ? g->opts.n_modes + 2 : dp->n_zeta;
  if (p > AB_GYRO_MAX_MODAL) p = AB_GYRO_MAX_MODAL;
  if (p > g->n) p = g->n;
  if (!g->sym) {
    ab_modal_opts so = g->opts;
    so.n_modes = p;
    so.method = AB_MODAL_ARPACK;
    if (g->opts.method == AB_MODAL_DENSE) so.method = AB_MODAL_DENSE;
    AB_TRY(ab_modal_sym_create(ctx, g->M, g->Ke, g->Komega, &so, &g->sym));
    AB_TRY(ab_modal_result_create(ctx, g->n, p, &g->und));
    AB_ALLOC(g->W, (size_t)g->n * p);
    AB_ALLOC(g->c, p);
    AB_ALLOC(g->Y, (size_t)g->n * p);
    AB_ALLOC(g->Q, (size_t)p * p);
    AB_ALLOC(g->ipiv, p);
  }
  AB_TRY(ab_modal_sym_solve(ctx, g->sym, H, Omega, g->und));
  if (p > g->und->n) p = g->und->n;
  {
    int q = 0;
    for (int k = 0; k < p; k++) {
      double z = dp->n_zeta == 1 ? dp->zeta[0] : dp->zeta[k];
      double w = g->und->omega[k];
      if (!(z > 0) || !(w > 0)) continue;
      ab_fem_matrix_mult(g->M, 1.0, g->und->shape + (size_t)k * g->n, 0.0, g->W + (size_t)q * g->n);
      g->c[q] = dp->factor * 2 * z * w;
      q++;
    }
    g->p = q;
  }
cleanup:
  return st;
}

/* Factor S = K + sigma D + sigma^2 M (and the Woodbury pieces). */
static ab_status factor_shift(ab_ctx *ctx, ab_modal_gyro *g, double H, double Omega, const ab_modal_damping *dp,
                              double sigma) {
  ab_status st = AB_OK;
  double fd = dp ? dp->factor : 1.0, eta = dp ? dp->eta : 0.0, lam = dp ? dp->lambda : 0.0;
  double cs[5], cd[4];
  /* D sparse = fd (C + eta M + lam H Ke) + Omega G */
  cd[0] = fd * lam * H;
  cd[1] = Omega;
  cd[2] = fd * eta;
  cd[3] = fd;
  g->D = ab_fem_lincomb_eval(g->D_lc, cd);
  cs[0] = H + sigma * fd * lam * H;
  cs[1] = Omega * Omega;
  cs[2] = sigma * Omega;
  cs[3] = sigma * fd * eta + sigma * sigma;
  cs[4] = sigma * fd;
  g->S = ab_fem_lincomb_eval(g->S_lc, cs);
  if (!g->analysed) {
    AB_TRY(ab_fem_lu_analyze(ctx, g->lu, g->S));
    g->analysed = 1;
  }
  AB_TRY(ab_fem_lu_factor(ctx, g->lu, g->S));
  if (g->p > 0) {
    int p = g->p;
    for (int k = 0; k < p; k++) AB_TRY(ab_fem_lu_solve(ctx, g->lu, g->W + (size_t)k * g->n, g->Y + (size_t)k * g->n, 0));
    for (int a = 0; a < p; a++)
      for (int b = 0; b < p; b++) {
        double d = 0;
        const double *w = g->W + (size_t)a * g->n, *y = g->Y + (size_t)b * g->n;
        for (int i = 0; i < g->n; i++) d += w[i] * y[i];
        g->Q[a + (size_t)b * p] = d + (a == b ? 1.0 / (sigma * g->c[a]) : 0.0);
      }
    if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, p, p, g->Q, p, g->ipiv) != 0)
      return AB_ERR(ctx, AB_E_SINGULAR, "modal damping update is singular at shift %g: change the shift", sigma);
  }
cleanup:
  return st;
}

/* OP w = (A - sigma B)^{-1} B w for w = [w1; w2] (length 2n). */
static ab_status apply_op(ab_ctx *ctx, ab_modal_gyro *g, const double *w, double *out) {
  ab_status st = AB_OK;
  int n = g->n;
  const double *w1 = w, *w2 = w + n;
  double *rhs = g->tmp1, *z1 = out, *z2 = out + n;
  /* rhs = -(M w2 + D w1 + sigma M w1) */
  ab_fem_matrix_mult(g->M, 1.0, w2, 0.0, rhs);
  ab_fem_matrix_mult(g->M, g->sigma, w1, 1.0, rhs);
  apply_D(g, w1, rhs);
  for (int i = 0; i < n; i++) rhs[i] = -rhs[i];
  AB_TRY(solve_S(ctx, g, rhs, z1));
  for (int i = 0; i < n; i++) z2[i] = w1[i] + g->sigma * z1[i];
cleanup:
  return st;
}

typedef struct eig {
  double re, im;
  int col;  /* column of the (real part of the) eigenvector in z, -1 dense */
  int cplx; /* 1 when the imaginary part is in column col + 1 */
} eig;

/* Increasing natural frequency |s| (ties: more damped first), the order ab_modal_classify requires (omega2 = |s|^2). */
static void sort_eigs(eig *e, int m) {
  for (int i = 1; i < m; i++)
    for (int j = i; j > 0 && (hypot(e[j].re, e[j].im) < hypot(e[j - 1].re, e[j - 1].im) ||
                             (hypot(e[j].re, e[j].im) == hypot(e[j - 1].re, e[j - 1].im) && e[j].re < e[j - 1].re));
         j--) {
      eig t = e[j];
      e[j] = e[j - 1];
      e[j - 1] = t;
    }
}

/* Store mode k from the complex displacement x = xr + i xi (xi NULL for a real eigenvalue) and eigenvalue s. */
static void store_mode(ab_modal_gyro *g, ab_modal_result *res, int k, double sre, double sim, const double *xr,
                       const double *xi) {
  int n = g->n;
  double *sh = res->shape + (size_t)k * n;
  double imax = 0, cr = 1, ci = 0, nrm, mag = hypot(sre, sim);
  double *Kr = g->rv, *Ki = g->rv + n, *Dr = g->rv + 2 * n, *Di = g->rv + 3 * n, *Mr = g->rv + 4 * n, *Mi = g->rv + 5 * n;
  double s2re = sre * sre - sim * sim, s2im = 2 * sre * sim, rr = 0, nk = 0, nd = 0, nm = 0;
  int im = 0;
  /* residual of the quadratic problem: |(s^2 M + s D + K) x| / (|K x| + |s| |D x| + |s|^2 |M x|) */
  for (int part = 0; part < 2; part++) {
    const double *x = part ? xi : xr;
    double *K = part ? Ki : Kr, *D = part ? Di : Dr, *Mm = part ? Mi : Mr;
    if (!x) {
      memset(K, 0, (size_t)n * sizeof *K);
      memset(D, 0, (size_t)n * sizeof *D);
      memset(Mm, 0, (size_t)n * sizeof *Mm);
      continue;
    }
    ab_fem_matrix_mult(g->Ke, g->H, x, 0.0, K);
    ab_fem_matrix_mult(g->Komega, g->Omega * g->Omega, x, 1.0, K);
    memset(D, 0, (size_t)n * sizeof *D);
    apply_D(g, x, D);
    ab_fem_matrix_mult(g->M, 1.0, x, 0.0, Mm);
  }
  for (int i = 0; i < n; i++) {
    double re = s2re * Mr[i] - s2im * Mi[i] + sre * Dr[i] - sim * Di[i] + Kr[i];
    double imv = s2re * Mi[i] + s2im * Mr[i] + sre * Di[i] + sim * Dr[i] + Ki[i];
    rr += re * re + imv * imv;
    nk += Kr[i] * Kr[i] + Ki[i] * Ki[i];
    nd += Dr[i] * Dr[i] + Di[i] * Di[i];
    nm += Mr[i] * Mr[i] + Mi[i] * Mi[i];
  }
  res->residual[k] = sqrt(rr) / (sqrt(nk) + mag * sqrt(nd) + mag * mag * sqrt(nm) + 1e-300);
  /* shape: rotate the phase so the largest component is real, keep the real part, M-normalise */
  for (int i = 0; i < n; i++) {
    double a = hypot(xr[i], xi ? xi[i] : 0.0);
    if (a > imax) {
      imax = a;
      im = i;
    }
  }
  if (xi && imax > 0) {
    cr = xr[im] / imax;
    ci = -xi[im] / imax;
  }
  for (int i = 0; i < n; i++) sh[i] = xr[i] * cr - (xi ? xi[i] * ci : 0.0);
  ab_fem_matrix_mult(g->M, 1.0, sh, 0.0, g->tmp2);
  nrm = 0;
  for (int i = 0; i < n; i++) nrm += sh[i] * g->tmp2[i];
  nrm = nrm > 0 ? sqrt(nrm) : 1.0;
  for (int i = 0; i < n; i++) sh[i] /= nrm;
  if (res->shape_im) { /* the imaginary part after the same rotation and scale, of the root with Im s >= 0 */
    double *si = res->shape_im + (size_t)k * n, sg = sim < 0 ? -1.0 : 1.0;
    for (int i = 0; i < n; i++) si[i] = xi ? sg * (xr[i] * ci + xi[i] * cr) / nrm : 0.0;
  }
  res->omega[k] = fabs(sim);
  res->omega2[k] = mag * mag;
  res->zeta[k] = mag > 0 ? -sre / mag : 0.0;
  /* A zero root (rigid mode of an unsprung hinge at rest) comes back as +-rounding; a double zero (flap hinge, no
   * damping) is defective and comes back as +-sqrt(eps)-sized real roots (measured 3e-5 against |sigma| = 3): report
   * real roots below 1e-4 |sigma| as zero modes (no frequency, no damping sign). Genuine slow real roots (an
   * overdamped lag mode at low rotor speed) are orders of magnitude larger. */
  if (sim == 0.0 && mag <= 1e-4 * fabs(g->sigma)) {
    res->omega[k] = 0.0;
    res->omega2[k] = 0.0;
    res->zeta[k] = 0.0;
  }
}

static ab_status solve_dense(ab_ctx *ctx, ab_modal_gyro *g, ab_modal_result *res) {
  ab_status st = AB_OK;
  int n = g->n, N = 2 * n, m = 0, info;
  double *A = NULL, *B = NULL, *ar = NULL, *ai = NULL, *be = NULL, *VR = NULL, *Kd = NULL, *Dd = NULL, *Md = NULL, *col = NULL;
  eig *e = NULL;
  AB_CHECK(n <= 3000, AB_E_USAGE, "dense gyroscopic solve limited to 3000 DOF (got %d): use the ARPACK method", n);
  AB_ALLOC(A, (size_t)N * N);
  AB_ALLOC(B, (size_t)N * N);
  AB_ALLOC(ar, N);
  AB_ALLOC(ai, N);
  AB_ALLOC(be, N);
  AB_ALLOC(VR, (size_t)N * N);
  AB_ALLOC(Kd, (size_t)n * n);
  AB_ALLOC(Dd, (size_t)n * n);
  AB_ALLOC(Md, (size_t)n * n);
  AB_ALLOC(col, n);
  AB_ALLOC(e, N);
  /* dense K, D, M column by column through the same operators as the sparse path */
  for (int j = 0; j < n; j++) {
    memset(col, 0, (size_t)n * sizeof *col);
    col[j] = 1.0;
    ab_fem_matrix_mult(g->Ke, g->H, col, 0.0, Kd + (size_t)j * n);
    ab_fem_matrix_mult(g->Komega, g->Omega * g->Omega, col, 1.0, Kd + (size_t)j * n);
    memset(Dd + (size_t)j * n, 0, (size_t)n * sizeof *Dd);
    apply_D(g, col, Dd + (size_t)j * n);
    ab_fem_matrix_mult(g->M, 1.0, col, 0.0, Md + (size_t)j * n);
  }
  for (int j = 0; j < n; j++) {
    A[(size_t)(n + j) * N + j] = 1.0;            /* A(0:n, n:2n) = I */
    B[(size_t)j * N + j] = 1.0;                  /* B(0:n, 0:n) = I */
    for (int i = 0; i < n; i++) {
      A[(size_t)j * N + n + i] = -Kd[(size_t)j * n + i];       /* A(n:, 0:n) = -K */
      A[(size_t)(n + j) * N + n + i] = -Dd[(size_t)j * n + i]; /* A(n:, n:) = -D */
      B[(size_t)(n + j) * N + n + i] = Md[(size_t)j * n + i];  /* B(n:, n:) = M */
    }
  }
  info = LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'V', N, A, N, B, N, ar, ai, be, NULL, N, VR, N);
  AB_CHECK(info == 0, AB_E_NO_CONVERGENCE, "dense QZ (LAPACK dggev) failed, info = %d", info);
  for (int j = 0; j < N; j++) {
    if (!(fabs(be[j]) > 0)) continue; /* infinite eigenvalue */
    double re = ar[j] / be[j], imv = ai[j] / be[j];
    int cplx = ai[j] != 0.0;
    if (cplx && imv < 0) { /* conjugate: its partner (j - 1) holds the positive one */
      continue;
    }
    e[m].re = re;
    e[m].im = imv;
    e[m].col = j;
    e[m].cplx = cplx;
    m++;
    if (cplx) j++; /* columns j (real) and j + 1 (imaginary) belong to this pair */
  }
  sort_eigs(e, m);
  res->n = 0;
  for (int k = 0; k < m && res->n < g->opts.n_modes; k++) {
    const double *xr = VR + (size_t)e[k].col * N, *xi = e[k].cplx ? VR + (size_t)(e[k].col + 1) * N : NULL;
    double sim = e[k].im;
    /* dggev returns the pair as (ar + i ai, ar - i ai) with vectors v = vr +- i vi */
    store_mode(g, res, res->n, e[k].re, sim, xr, xi);
    res->n++;
  }
  res->stats.n_converged = m;
cleanup:
  ab_free(A);
  ab_free(B);
  ab_free(ar);
  ab_free(ai);
  ab_free(be);
  ab_free(VR);
  ab_free(Kd);
  ab_free(Dd);
  ab_free(Md);
  ab_free(col);
  ab_free(e);
  return st;
}

static const char *arpack_info_text(int info) {
  switch (info) {
    case 1: return "maximum number of restarts reached";
    case 3: return "no shifts could be applied: increase ncv";
    case -9: return "starting vector is zero";
    case -9999: return "could not build an Arnoldi factorisation";
    default: return "see the ARPACK documentation of dnaupd/dneupd";
  }
}

ab_status ab_modal_gyro_solve(ab_ctx *ctx, ab_modal_gyro *g, double H, double Omega, const ab_modal_damping *dp,
                              ab_modal_result *res) {
  ab_status st = AB_OK;
  int n = g->n, N = 2 * n, ido = 0, info = 0, iparam[11] = {0}, ipntr[14] = {0};
  int lworkl = 3 * g->ncv * g->ncv + 6 * g->ncv, nconv, m = 0;
  double t0 = ab_clock_monotonic(), sig_ref;
  eig e[512];
  AB_CHECK(res && res->n_dof == n && res->n_max >= g->opts.n_modes, AB_E_USAGE,
           "gyroscopic solve: result sized for %d DOF x %d modes, need %d x %d", res ? res->n_dof : 0, res ? res->n_max : 0,
           n, g->opts.n_modes);
  AB_CHECK(H > 0 && Omega >= 0, AB_E_USAGE, "gyroscopic solve needs H > 0 and Omega >= 0 (got H = %g, Omega = %g)", H, Omega);
  g->H = H;
  g->Omega = Omega;
  memset(&res->stats, 0, sizeof res->stats);
  AB_TRY(setup_modal_damping(ctx, g, H, Omega, dp));
  /* real shift below the spectrum's imaginary axis: a small negative sigma keeps S regular even when K is
   * singular (rigid hinged blade at Omega = 0), and the eigenvalues nearest it are the lowest modes. */
  sig_ref = 0;
  {
    const int *cp, *ri;
    const double *vk, *vm;
    ab_fem_matrix_csc(g->Ke, &cp, &ri, &vk);
    for (int j = 0; j < n; j++)
      for (int p = cp[j]; p < cp[j + 1]; p++)
        if (ri[p] == j) {
          double mjj = ab_fem_matrix_get(g->M, j, j);
          if (mjj > 0 && vk[p] > 0) sig_ref = sig_ref > 0 ? fmin(sig_ref, vk[p] * H / mjj) : vk[p] * H / mjj;
        }
    (void)vm;
  }
  g->sigma = -(g->opts.auto_shift ? 1e-3 * sqrt(sig_ref > 0 ? sig_ref : 1.0) + 1e-2 * Omega : sqrt(fabs(g->opts.sigma)));
  if (g->sigma == 0) g->sigma = -1e-3;
  {
    double tf = ab_clock_monotonic();
    /* a singular shifted matrix: farther shifts, tried without recording their errors in the caller's context (the
     * last one is repeated with it, so that a failure is reported once) */
    st = factor_shift(NULL, g, H, Omega, dp, g->sigma);
    for (int tries = 0; st == AB_E_SINGULAR && tries < 6; tries++) {
      g->sigma *= 3.7;
      st = factor_shift(NULL, g, H, Omega, dp, g->sigma);
    }
    if (st != AB_OK) AB_TRY(factor_shift(ctx, g, H, Omega, dp, g->sigma));
    res->stats.seconds_factor = ab_clock_monotonic() - tf;
  }
  res->stats.sigma = g->sigma;
  res->stats.n_factor = 1;
  if (g->opts.method == AB_MODAL_DENSE) {
    AB_TRY(solve_dense(ctx, g, res));
    res->stats.seconds_eigen = ab_clock_monotonic() - t0;
    goto cleanup;
  }
  iparam[0] = 1;
  iparam[2] = g->opts.max_iter;
  iparam[6] = 3;
  for (int i = 0; i < N; i++) g->resid[i] = 1.0 + 0.1 * sin(1.0 + i); /* deterministic start vector */
  info = 1;
  for (;;) {
    dnaupd_c(&ido, "I", N, "LM", g->nev, g->opts.tol, g->resid, g->ncv, g->v, N, iparam, ipntr, g->workd, g->workl, lworkl,
             &info);
    if (ido == -1 || ido == 1) {
      /* mode 3, bmat I on the first-order operator OP = (A - sigma B)^{-1} B */
      AB_TRY(apply_op(ctx, g, g->workd + ipntr[0] - 1, g->workd + ipntr[1] - 1));
      res->stats.n_op++;
    } else {
      break;
    }
  }
  AB_CHECK(!(info < 0 || (info == 1 && iparam[4] < g->nev / 2)), AB_E_NO_CONVERGENCE,
           "ARPACK (dnaupd) failed for the gyroscopic/damped problem: info %d (%s), %d of %d eigenvalues converged after "
           "%d restarts: ask for fewer modes or raise the iteration limit",
           info, arpack_info_text(info), iparam[4], g->nev, iparam[2]);
  dneupd_c(1, "A", g->select, g->dr, g->di, g->z, N, g->sigma, 0.0, g->workev, "I", N, "LM", g->nev, g->opts.tol, g->resid,
           g->ncv, g->v, N, iparam, ipntr, g->workd, g->workl, lworkl, &info);
  AB_CHECK(info == 0, AB_E_NO_CONVERGENCE, "ARPACK (dneupd) failed for the gyroscopic/damped problem: info %d (%s)",
           info, arpack_info_text(info));
  nconv = iparam[4];
  res->stats.iterations = iparam[2];
  res->stats.n_converged = nconv;
  for (int j = 0; j < nconv && m < (int)(sizeof e / sizeof e[0]); j++) {
    /* a complex pair occupies slots j, j + 1: Z(:, j) and Z(:, j + 1) are the real and imaginary parts of the
     * eigenvector of DR(j) + i DI(j) (ARPACK Users' Guide, dneupd) */
    int cplx = g->di[j] != 0.0;
    e[m].re = g->dr[j];
    e[m].im = g->di[j];
    e[m].col = j;
    e[m].cplx = cplx;
    m++;
    if (cplx) j++;
  }
  sort_eigs(e, m);
  res->n = 0;
  for (int k = 0; k < m && res->n < g->opts.n_modes; k++) {
    const double *xr = g->z + (size_t)e[k].col * N, *xi = e[k].cplx ? g->z + (size_t)(e[k].col + 1) * N : NULL;
    store_mode(g, res, res->n, e[k].re, e[k].im, xr, xi); /* conjugate pairs give the same shape and |Im s| */
    res->n++;
  }
  if (res->n < g->opts.n_modes)
    return AB_ERR(ctx, AB_E_NO_CONVERGENCE,
                  "ARPACK found %d of the %d gyroscopic/damped modes asked for: raise ncv or ask for fewer modes", res->n,
                  g->opts.n_modes);
  res->stats.seconds_eigen = ab_clock_monotonic() - t0 - res->stats.seconds_factor;
cleanup:
  return st;
}
