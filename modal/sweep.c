/* aeroblade modal: sweeps over rotor speed or stiffness factor with MAC branch tracking,
 * Southwell coefficients and per-rev crossings (fan / Campbell diagrams, H studies).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Tracking: at each point n_track + n_extra modes are solved; branch b at point i is the mode j that
 * maximises MAC(x_b(i-1), x_j(i)) = (x_b^T M x_j)^2 / ((x_b^T M x_b)(x_j^T M x_j)) (Allemang 2003,
 * "The modal assurance criterion - twenty years of use and abuse"), assigned greedily by decreasing MAC
 * so two branches never take the same mode. Mass weighting makes MAC = 1 exactly for an unchanged shape.
 *
 * Southwell coefficient: omega^2 = omega_0^2 + K Omega^2 (Southwell & Gough 1921); fitted by least squares
 * in Omega^2 (quadratic in Omega^2 when >= 4 points) over the low-speed points, K = slope at Omega = 0.
 */
#define _POSIX_C_SOURCE 200809L
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "modal/ab_modal.h"
#include "modal/modal_impl.h"

void ab_modal_sweep_opts_default(ab_modal_sweep_opts *o) {
  o->n_track = 8;
  o->n_extra = 4;
  o->mac_warn = 0.5;
  o->southwell_fraction = 0.35;
  o->max_per_rev = 8;
  o->fast = 1;
  o->residual_tol = 1e-4;
  o->basis_max = 0;
  o->static_check = 1;
}

/* Dominant kind of mode k of res (energy fractions). */
static const char *dominant_kind_name(const ab_modal_result *res, int k) {
  static const char *name[AB_BEAM_NKIND] = {"axial", "lag", "flap", "torsion"};
  int best = 0;
  for (int q = 1; q < AB_BEAM_NKIND; q++)
    if (res->energy[(size_t)k * AB_BEAM_NKIND + q] > res->energy[(size_t)k * AB_BEAM_NKIND + best]) best = q;
  return name[best];
}

/* Onset of a static instability between a stable point (Hp, Op) and an unstable one (Hi, Oi): bisection on the sign
 * of the lowest eigenvalue of K(t) = H(t) Ke + W(t) Komega, H and W = Omega^2 linear in t (that eigenvalue is the
 * minimum of linear functions of (H, W), so concave in t: exactly one zero in the bracket). Solves with s into res
 * (their state is the failing sweep's to throw away); *t_out the bracket's midpoint once narrower than 1e-6. */
static ab_status onset_bisect(ab_ctx *ctx, ab_modal_sym *s, ab_modal_result *res, double Hp, double Op, double Hi,
                              double Oi, double s_ke, double s_kw, double *t_out) {
  ab_status st = AB_OK;
  double a = 0, b = 1;
  for (int it = 0; it < 60 && b - a > 1e-6; it++) {
    double t = 0.5 * (a + b), Ht = Hp + t * (Hi - Hp), W = Op * Op + t * (Oi * Oi - Op * Op), lmin;
    AB_TRY(ab_modal_sym_solve(ctx, s, Ht, sqrt(W), res));
    lmin = res->n > 0 ? res->omega2[0] : 0.0;
    for (int k = 1; k < res->n; k++) lmin = fmin(lmin, res->omega2[k]);
    if (lmin < -10 * 2.220446049250313e-16 * (Ht * s_ke + W * s_kw))
      b = t;
    else
      a = t;
  }
  *t_out = 0.5 * (a + b);
cleanup:
  return st;
}

/* Diagonal scales max_i A_ii / M_ii (|A_ii| with absolute): the rounding level of a zero eigenvalue. */
static double diag_scale(const ab_fem_matrix *A, const ab_fem_matrix *M) {
  double s = 0;
  if (!A) return 0;
  for (int i = 0; i < ab_fem_matrix_n(M); i++) {
    double mii = ab_fem_matrix_get(M, i, i);
    if (mii > 0) s = fmax(s, fabs(ab_fem_matrix_get(A, i, i)) / mii);
  }
  return s;
}

/* ---- reduced basis (Rayleigh-Ritz on the span of solved modes and their derivatives) ---------------------
 * V (n x p) M-orthonormal; KeV = Ke V, KwV = Komega V, MV = M V; projections Ker = V^T Ke V, Kwr = V^T Komega V
 * (V^T M V = I); per-kind mass projections G_k = V^T M_kk V give the energy fractions of a Ritz vector
 * x = V y as y^T G_k y (the same split as ab_modal_classify).
 * Residual without n-sized work per point: the residual of a Ritz pair (lambda, x = V y) is
 * r = K x - lambda M x = Z c with Z = [Ke v_q, Komega v_q, M v_q]_q (n x 3p) and c_q = (H y_q, Omega^2 y_q, -lambda
 * y_q); Z = Q R is kept by appending columns (classical Gram-Schmidt, two passes: Giraud et al. 2005, "Rounding error
 * analysis of the classical Gram-Schmidt orthogonalization process"), so ||r|| = ||R c|| to rounding of ||Z|| ||c||,
 * the same accuracy as forming r in full. The denominators ||K x|| and ||M x|| only scale the residual, so they come
 * from the Gram matrices Gee = KeV^T KeV, Gew = KeV^T KwV, Gww = KwV^T KwV, Gmm = MV^T MV.
 * A point costs one p x p eigenproblem (dsyevr, the lowest nsolve pairs only), one triangular product and a few
 * p x p x nsolve products; nothing of size n and nothing is allocated per point. */
typedef struct rbasis {
  int n, p, pmax, nsolve;
  const ab_fem_matrix *M, *Ke, *Kw;
  const ab_fem_factored *Kf; /* the solver's factored Ke (NULL: the assembled one): products on the operator its
                                full solves refine on */
  const ab_beam_kind *kind;
  double *V, *KeV, *KwV, *MV;    /* n x pmax */
  double *Ker, *Kwr;             /* pmax x pmax (leading dimension pmax) */
  double *G[AB_BEAM_NKIND];      /* pmax x pmax */
  double *Gee, *Gew, *Gww, *Gmm; /* pmax x pmax */
  double *Q, *R;                 /* n x 3 pmax, 3 pmax x 3 pmax (upper triangular) */
  double *Hq, *zn;               /* 3 pmax x 3 nsolve block projections, 3 nsolve column norms */
  double *A, *Y, *w;             /* p x p matrix, p x nsolve eigenvectors, eigenvalues */
  double *C, *T;                 /* 3 pmax x nsolve, pmax x nsolve */
  double *D;                     /* n x nsolve: derivative directions (basis enrichment) */
  double *work, *tmp, *tmp2;
  int *iwork, lwork, liwork;
} rbasis;

static void rbasis_clear(rbasis *b) {
  ab_free(b->V);
  ab_free(b->KeV);
  ab_free(b->KwV);
  ab_free(b->MV);
  ab_free(b->Ker);
  ab_free(b->Kwr);
  for (int k = 0; k < AB_BEAM_NKIND; k++) ab_free(b->G[k]);
  ab_free(b->Gee);
  ab_free(b->Gew);
  ab_free(b->Gww);
  ab_free(b->Gmm);
  ab_free(b->Q);
  ab_free(b->R);
  ab_free(b->Hq);
  ab_free(b->zn);
  ab_free(b->A);
  ab_free(b->Y);
  ab_free(b->w);
  ab_free(b->C);
  ab_free(b->T);
  ab_free(b->D);
  ab_free(b->work);
  ab_free(b->tmp);
  ab_free(b->tmp2);
  ab_free(b->iwork);
}

/* Workspace written before it is read (every entry below the current basis size, every column before use):
 * plain malloc, so a sweep does not pay for clearing megabytes it never touches (calloc zeroes reused heap). */
#define ALLOC_UNINIT(p, n)                           \
  do {                                               \
    (p) = ab_malloc(ctx, (size_t)(n) * sizeof *(p)); \
    if (!(p)) {                                      \
      st = AB_E_NOMEM;                               \
      goto cleanup;                                  \
    }                                                \
  } while (0)

static ab_status rbasis_init(ab_ctx *ctx, rbasis *b, const ab_modal_sym *s, const ab_beam_kind *kind, int nsolve,
                             int pmax) {
  ab_status st = AB_OK;
  b->n = s->n;
  b->M = s->M;
  b->Ke = s->Ke;
  b->Kf = s->Kf;
  b->Kw = s->Komega;
  b->kind = kind;
  b->nsolve = nsolve;
  b->pmax = pmax;
  b->p = 0;
  ALLOC_UNINIT(b->V, (size_t)b->n * pmax);
  ALLOC_UNINIT(b->KeV, (size_t)b->n * pmax);
  ALLOC_UNINIT(b->KwV, (size_t)b->n * pmax);
  ALLOC_UNINIT(b->MV, (size_t)b->n * pmax);
  ALLOC_UNINIT(b->Ker, (size_t)pmax * pmax);
  ALLOC_UNINIT(b->Kwr, (size_t)pmax * pmax);
  for (int k = 0; k < AB_BEAM_NKIND; k++) ALLOC_UNINIT(b->G[k], (size_t)pmax * pmax);
  ALLOC_UNINIT(b->Gee, (size_t)pmax * pmax);
  ALLOC_UNINIT(b->Gew, (size_t)pmax * pmax);
  ALLOC_UNINIT(b->Gww, (size_t)pmax * pmax);
  ALLOC_UNINIT(b->Gmm, (size_t)pmax * pmax);
  ALLOC_UNINIT(b->Q, (size_t)b->n * 3 * pmax);
  ALLOC_UNINIT(b->R, (size_t)9 * pmax * pmax);
  ALLOC_UNINIT(b->Hq, (size_t)9 * pmax * nsolve);
  ALLOC_UNINIT(b->zn, (size_t)3 * nsolve);
  ALLOC_UNINIT(b->A, (size_t)pmax * pmax);
  ALLOC_UNINIT(b->Y, (size_t)pmax * pmax);
  AB_ALLOC(b->w, 3 * pmax);
  ALLOC_UNINIT(b->C, (size_t)3 * pmax * nsolve);
  ALLOC_UNINIT(b->T, (size_t)pmax * nsolve);
  ALLOC_UNINIT(b->D, (size_t)b->n * nsolve);
  AB_ALLOC(b->tmp, b->n);
  AB_ALLOC(b->tmp2, b->n);
  /* dsyevd workspace for the largest basis (LAPACK's minimum for JOBZ = 'V': 1 + 6N + 2N^2 and 3 + 5N), so no
   * allocation happens per point */
  b->lwork = 1 + 6 * pmax + 2 * pmax * pmax;
  b->liwork = 3 + 5 * pmax;
  AB_ALLOC(b->work, b->lwork);
  AB_ALLOC(b->iwork, b->liwork);
cleanup:
  return st;
}

/* Products with M, Ke, Komega use ab_fem_matrix_mult_transpose: the matrices are symmetric (checked by
 * ab_modal_sym_create), and fem/ documents the column-gather transpose product as the faster way to form A x. */

/* y = M_bd x, M_bd = sum_k M_kk: the entries of M whose row and column DOFs are of the same kind. Row i of y of kind k
 * is then (M_kk x)_i, so one pass over M's CSC view gives all four kind products (ab_modal_classify's split). */
static void mult_kinds(const rbasis *b, const double *x, double *y) {
  const int *cp, *ri;
  const double *val;
  ab_fem_matrix_csc(b->M, &cp, &ri, &val);
  memset(y, 0, (size_t)b->n * sizeof *y);
  for (int j = 0; j < b->n; j++)
    for (int q = cp[j]; q < cp[j + 1]; q++)
      if (b->kind[ri[q]] == b->kind[j]) y[ri[q]] += val[q] * x[j];
}

/* Orthogonalise the k new columns j0 .. j0+k-1 of Q (the raw columns of Z) into Z = Q R: two block classical
 * Gram-Schmidt passes against Q(:, 0:j0) with BLAS-3 products, then two passes column by column within the block
 * ("twice is enough": Giraud et al. 2005, "Rounding error analysis of the classical Gram-Schmidt orthogonalization
 * process"). A column already in the span to rounding (relative 1e-14: e.g. K x = lambda M x for an exact mode)
 * becomes a zero column of Q with a zero diagonal in R, so Z = Q R still holds to rounding. */
static void qr_block(rbasis *b, int j0, int k) {
  int n = b->n, L = 3 * b->pmax;
  double *Z = b->Q + (size_t)j0 * n, *Rb = b->R + (size_t)j0 * L;
  for (int i = 0; i < k; i++) {
    b->zn[i] = cblas_dnrm2(n, Z + (size_t)i * n, 1);
    memset(Rb + (size_t)i * L, 0, (size_t)(j0 + i + 1) * sizeof(double)); /* upper triangle only: dtrmm reads no more */
  }
  if (j0 > 0 && k > 0)
    for (int pass = 0; pass < 2; pass++) {
      cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, j0, k, n, 1.0, b->Q, n, Z, n, 0.0, b->Hq, j0);
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, k, j0, -1.0, b->Q, n, b->Hq, j0, 1.0, Z, n);
      for (int i = 0; i < k; i++) cblas_daxpy(j0, 1.0, b->Hq + (size_t)i * j0, 1, Rb + (size_t)i * L, 1);
    }
  for (int i = 0; i < k; i++) {
    double *q = Z + (size_t)i * n, *r = Rb + (size_t)i * L, nq;
    if (i > 0)
      for (int pass = 0; pass < 2; pass++) {
        cblas_dgemv(CblasColMajor, CblasTrans, n, i, 1.0, Z, n, q, 1, 0.0, b->w, 1);
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, i, -1.0, Z, n, b->w, 1, 1.0, q, 1);
        cblas_daxpy(i, 1.0, b->w, 1, r + j0, 1);
      }
    nq = cblas_dnrm2(n, q, 1);
    if (nq > 1e-14 * b->zn[i]) {
      cblas_dscal(n, 1.0 / nq, q, 1);
      r[j0 + i] = nq;
    } else {
      memset(q, 0, (size_t)n * sizeof *q);
    }
  }
}

/* S(0:c, c) = S(c, 0:c) = U(:, 0:c)^T x (S symmetric, leading dimension pmax) */
static void proj_col(rbasis *b, const double *U, const double *x, int c, double *S) {
  double *col = S + (size_t)c * b->pmax;
  cblas_dgemv(CblasColMajor, CblasTrans, b->n, c + 1, 1.0, U, b->n, x, 1, 0.0, col, 1);
  for (int q = 0; q < c; q++) S[c + (size_t)q * b->pmax] = col[q];
}

/* Add vectors (columns of X, n x k) to the basis: M-orthonormalise against it (two Gram-Schmidt passes),
 * drop those already in the span to rounding, extend the projections by one row and column each. */
static void rbasis_add(rbasis *b, const double *X, int k) {
  int n = b->n, P = b->pmax, p0 = b->p;
  if (k > b->nsolve) k = b->nsolve; /* the block workspace Hq holds 3 nsolve columns */
  for (int j = 0; j < k && b->p < b->pmax; j++) {
    int c = b->p;
    double *v = b->V + (size_t)c * n, *mv = b->MV + (size_t)c * n, *kev = b->KeV + (size_t)c * n,
           *kwv = b->KwV + (size_t)c * n, nrm0, nrm;
    memcpy(v, X + (size_t)j * n, (size_t)n * sizeof *v);
    ab_fem_matrix_mult_transpose(b->M, 1.0, v, 0.0, mv);
    nrm0 = 0;
    for (int i = 0; i < n; i++) nrm0 += v[i] * mv[i];
    nrm0 = sqrt(fabs(nrm0));
    if (!(nrm0 > 0)) continue;
    for (int pass = 0; pass < 2; pass++) { /* v -= V (V^T M v) */
      if (c > 0) {
        cblas_dgemv(CblasColMajor, CblasTrans, n, c, 1.0, b->V, n, mv, 1, 0.0, b->w, 1);
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, c, -1.0, b->V, n, b->w, 1, 1.0, v, 1);
      }
      ab_fem_matrix_mult_transpose(b->M, 1.0, v, 0.0, mv);
    }
    nrm = 0;
    for (int i = 0; i < n; i++) nrm += v[i] * mv[i];
    nrm = sqrt(fabs(nrm));
    if (!(nrm > 1e-13 * nrm0)) continue; /* already in the span to rounding */
    for (int i = 0; i < n; i++) {
      v[i] /= nrm;
      mv[i] /= nrm;
    }
    if (b->Kf)
      ab_fem_factored_mult(b->Kf, 1.0, v, 0.0, kev);
    else
      ab_fem_matrix_mult_transpose(b->Ke, 1.0, v, 0.0, kev);
    if (b->Kw)
      ab_fem_matrix_mult_transpose(b->Kw, 1.0, v, 0.0, kwv);
    else
      memset(kwv, 0, (size_t)n * sizeof(double));
    b->p++;
    /* new row and column c of the projections and Gram matrices: one matrix-vector product each */
    proj_col(b, b->V, kev, c, b->Ker);
    proj_col(b, b->V, kwv, c, b->Kwr);
    proj_col(b, b->KeV, kev, c, b->Gee);
    proj_col(b, b->KwV, kwv, c, b->Gww);
    proj_col(b, b->MV, mv, c, b->Gmm);
    cblas_dgemv(CblasColMajor, CblasTrans, n, c + 1, 1.0, b->KeV, n, kwv, 1, 0.0, b->Gew + (size_t)c * P, 1);
    cblas_dgemv(CblasColMajor, CblasTrans, n, c + 1, 1.0, b->KwV, n, kev, 1, 0.0, b->tmp, 1);
    for (int q = 0; q <= c; q++) b->Gew[c + (size_t)q * P] = b->tmp[q];
    mult_kinds(b, v, b->tmp);
    for (int kk = 0; kk < AB_BEAM_NKIND; kk++) {
      for (int i = 0; i < n; i++) b->tmp2[i] = (int)b->kind[i] == kk ? b->tmp[i] : 0.0;
      proj_col(b, b->V, b->tmp2, c, b->G[kk]);
    }
    memcpy(b->Q + (size_t)3 * c * n, kev, (size_t)n * sizeof(double));
    memcpy(b->Q + (size_t)(3 * c + 1) * n, kwv, (size_t)n * sizeof(double));
    memcpy(b->Q + (size_t)(3 * c + 2) * n, mv, (size_t)n * sizeof(double));
  }
  qr_block(b, 3 * p0, 3 * (b->p - p0));
}

/* Enrich the basis with the first-order change of the k modes X along the sweep direction dK = dH Ke + dW Komega
 * (dW a change of Omega^2): z_j = (K - sigma M)^{-1} dK x_j with the factor of the full solve just done. The exact
 * derivative is x_j' = -(K - lambda_j M)^+ (dK - lambda_j' M) x_j (Nelson 1976, AIAA J. 14(9)); in the span of the
 * modes already in the basis, z_j differs from it only along the unresolved modes m, by the factor
 * (lambda_j - sigma)/(lambda_m - sigma), so the Ritz error near the point drops from first to (nearly) second
 * order in the step without a factorisation per mode. */
static ab_status rbasis_enrich(ab_ctx *ctx, rbasis *b, ab_modal_sym *s, const double *X, int k, double dH, double dW) {
  ab_status st = AB_OK;
  int n = b->n;
  if (k > b->nsolve) k = b->nsolve;
  for (int j = 0; j < k; j++) {
    const double *x = X + (size_t)j * n;
    if (b->Kf)
      ab_fem_factored_mult(b->Kf, dH, x, 0.0, b->tmp);
    else
      ab_fem_matrix_mult_transpose(b->Ke, dH, x, 0.0, b->tmp);
    if (b->Kw) ab_fem_matrix_mult_transpose(b->Kw, dW, x, 1.0, b->tmp);
    AB_TRY(ab_fem_chol_solve(ctx, s->chol, b->tmp, b->D + (size_t)j * n));
  }
  rbasis_add(b, b->D, k);
cleanup:
  return st;
}

/* Rayleigh-Ritz at (H, Omega): the lowest nsolve pairs into res (omega2, omega, zeta, residual, energy; no shapes,
 * no labels: the sweep takes both from its full points) and their coefficients into b->Y (p x nsolve, x = V y).
 * Returns the largest residual, -1 on failure. */
static double rbasis_solve(rbasis *b, double H, double Omega, ab_modal_result *res) {
  int p = b->p, P = b->pmax, ns = b->nsolve, p3 = 3 * p, info;
  double om2 = Omega * Omega, worst = 0;
  if (p < ns) return -1;
  /* all p pairs by divide and conquer (dsyevd, in place in Y), the lowest ns used. Measured on the 36 x 36
   * projected matrix of bench_fan (one thread): dsyevd 60 us, dsyev 64 us, dsyevr (MRRR, all) 108 us, dsytrd +
   * dstemr (index range) + dormtr 98 us, dsyevr / dsyevx with an index range (bisection + inverse iteration at
   * the accurate tolerance) 186 us; the lowest eigenvalue of a graded test matrix equally accurate in all. */
  for (int c = 0; c < p; c++)
    for (int r = 0; r <= c; r++)
      b->Y[r + (size_t)c * p] = H * b->Ker[r + (size_t)c * P] + om2 * b->Kwr[r + (size_t)c * P];
  info = LAPACKE_dsyevd_work(LAPACK_COL_MAJOR, 'V', 'U', p, b->Y, p, b->w, b->work, b->lwork, b->iwork, b->liwork);
  if (info != 0) return -1;
  /* residuals: ||R c_k|| with c_k = (H y, Omega^2 y, -lambda_k y) interleaved per basis vector */
  for (int k = 0; k < ns; k++) {
    const double *y = b->Y + (size_t)k * p;
    double *c = b->C + (size_t)k * p3, lam = b->w[k];
    for (int q = 0; q < p; q++) {
      c[3 * q] = H * y[q];
      c[3 * q + 1] = om2 * y[q];
      c[3 * q + 2] = -lam * y[q];
    }
  }
  cblas_dtrmm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, p3, ns, 1.0, b->R, 3 * P, b->C, p3);
  /* ||K x||^2 = y^T (H^2 Gee + H Omega^2 (Gew + Gew^T) + Omega^4 Gww) y, ||M x||^2 = y^T Gmm y (scale only) */
  for (int c = 0; c < p; c++)
    for (int r = 0; r < p; r++)
      b->A[r + (size_t)c * p] = H * H * b->Gee[r + (size_t)c * P] +
                                H * om2 * (b->Gew[r + (size_t)c * P] + b->Gew[c + (size_t)r * P]) +
                                om2 * om2 * b->Gww[r + (size_t)c * P];
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, p, ns, p, 1.0, b->A, p, b->Y, p, 0.0, b->T, p);
  for (int k = 0; k < ns; k++) res->residual[k] = cblas_ddot(p, b->Y + (size_t)k * p, 1, b->T + (size_t)k * p, 1);
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, p, ns, p, 1.0, b->Gmm, P, b->Y, p, 0.0, b->T, p);
  for (int k = 0; k < ns; k++) {
    double lam = b->w[k], nk = sqrt(fmax(res->residual[k], 0.0)),
           nm = sqrt(fmax(cblas_ddot(p, b->Y + (size_t)k * p, 1, b->T + (size_t)k * p, 1), 0.0)),
           nr = cblas_dnrm2(p3, b->C + (size_t)k * p3, 1);
    res->omega2[k] = lam;
    res->omega[k] = lam >= 0 ? sqrt(lam) : -sqrt(-lam);
    res->zeta[k] = 0.0;
    res->residual[k] = (nk > 0 || nm > 0) ? nr / (nk + fabs(lam) * nm) : 0.0;
    if (res->residual[k] > worst) worst = res->residual[k];
  }
  /* energy fractions y^T G_k y */
  for (int k = 0; k < ns; k++) memset(res->energy + (size_t)k * AB_BEAM_NKIND, 0, AB_BEAM_NKIND * sizeof(double));
  for (int kk = 0; kk < AB_BEAM_NKIND; kk++) {
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, p, ns, p, 1.0, b->G[kk], P, b->Y, p, 0.0, b->T, p);
    for (int k = 0; k < ns; k++) {
      double e = cblas_ddot(p, b->Y + (size_t)k * p, 1, b->T + (size_t)k * p, 1);
      res->energy[(size_t)k * AB_BEAM_NKIND + kk] = e > 0 ? e : 0.0;
    }
  }
  for (int k = 0; k < ns; k++) {
    double *e = res->energy + (size_t)k * AB_BEAM_NKIND, tot = 0;
    for (int kk = 0; kk < AB_BEAM_NKIND; kk++) tot += e[kk];
    for (int kk = 0; kk < AB_BEAM_NKIND; kk++) e[kk] = tot > 0 ? e[kk] / tot : 0.0;
  }
  res->n = ns;
  return worst;
}

void ab_modal_sweep_destroy(ab_modal_sweep **sw) {
  ab_modal_sweep *s;
  if (!sw || !*sw) return;
  s = *sw;
  ab_free(s->Omega);
  ab_free(s->H);
  ab_free(s->omega);
  ab_free(s->zeta);
  ab_free(s->energy);
  ab_free(s->mac);
  ab_free(s->label);
  ab_free(s->kind);
  ab_free(s->southwell);
  ab_free(s->crossings);
  ab_free(s);
  *sw = NULL;
}

/* Least-squares slope at x = 0 of y(x) fitted by a + b x (+ c x^2 when n >= 4); x = Omega^2, y = omega^2. */
static double southwell_fit(int n, const double *x, const double *y) {
  double S[3][3] = {{0}}, r[3] = {0};
  int p = n >= 4 ? 3 : 2;
  if (n < 2) return NAN;
  for (int i = 0; i < n; i++) {
    double phi[3] = {1.0, x[i], x[i] * x[i]};
    for (int a = 0; a < p; a++) {
      r[a] += phi[a] * y[i];
      for (int b = 0; b < p; b++) S[a][b] += phi[a] * phi[b];
    }
  }
  /* Gaussian elimination with partial pivoting on the p x p normal equations */
  for (int k = 0; k < p; k++) {
    int piv = k;
    for (int i = k + 1; i < p; i++)
      if (fabs(S[i][k]) > fabs(S[piv][k])) piv = i;
    if (fabs(S[piv][k]) == 0) return NAN;
    if (piv != k) {
      for (int j = 0; j < p; j++) {
        double t = S[k][j];
        S[k][j] = S[piv][j];
        S[piv][j] = t;
      }
      double t = r[k];
      r[k] = r[piv];
      r[piv] = t;
    }
    for (int i = k + 1; i < p; i++) {
      double f = S[i][k] / S[k][k];
      for (int j = k; j < p; j++) S[i][j] -= f * S[k][j];
      r[i] -= f * r[k];
    }
  }
  {
    double c[3] = {0};
    for (int k = p - 1; k >= 0; k--) {
      double v = r[k];
      for (int j = k + 1; j < p; j++) v -= S[k][j] * c[j];
      c[k] = v / S[k][k];
    }
    return c[1];
  }
}

ab_status ab_modal_sweep_run(ab_ctx *ctx, ab_modal_sym *sym, const ab_fem_matrix *M, const ab_beam_kind *dof_kind,
                             int n_points, const double *H, const double *Omega, const ab_modal_sweep_opts *opts,
                             ab_modal_sweep **out) {
  ab_status st = AB_OK;
  ab_modal_sweep *sw = NULL;
  ab_modal_result *res = NULL;
  ab_modal_sweep_opts o;
  double *prev = NULL, *MX = NULL, *macm = NULL, *dots = NULL, *prevc = NULL, *xs = NULL, *ys = NULL, dH = 0, dW = 0;
  int *taken = NULL, *assign = NULL;
  int nb, nsolve, n, cap_cross = 0;
  double t0 = ab_clock_monotonic();
  rbasis rb = {0};
  int use_fast = 0, prev_coef = 0;
  double s_ke = 0, s_kw = 0, lam_prev = 0;

  *out = NULL;
  if (opts)
    o = *opts;
  else
    ab_modal_sweep_opts_default(&o);
  AB_CHECK(n_points >= 1, AB_E_USAGE, "a sweep needs at least one point, got %d", n_points);
  AB_CHECK(o.n_track >= 1 && o.n_extra >= 0, AB_E_USAGE, "sweep: n_track must be >= 1 and n_extra >= 0");
  n = ab_fem_matrix_n(M);
  nb = o.n_track;
  nsolve = o.n_track + o.n_extra;
  if (nsolve > n) nsolve = n;
  if (nb > nsolve) nb = nsolve;

  AB_ALLOC(sw, 1);
  sw->n_points = n_points;
  sw->n_branches = nb;
  AB_ALLOC(sw->Omega, n_points);
  AB_ALLOC(sw->H, n_points);
  AB_ALLOC(sw->omega, (size_t)n_points * nb);
  AB_ALLOC(sw->zeta, (size_t)n_points * nb);
  AB_ALLOC(sw->energy, (size_t)n_points * nb * AB_BEAM_NKIND);
  AB_ALLOC(sw->mac, (size_t)n_points * nb);
  AB_ALLOC(sw->label, nb);
  AB_ALLOC(sw->kind, nb);
  AB_ALLOC(sw->southwell, nb);
  AB_ALLOC(prev, (size_t)n * nb);
  AB_ALLOC(MX, (size_t)n * nsolve);
  AB_ALLOC(macm, (size_t)nb * nsolve);
  AB_ALLOC(dots, (size_t)nb * nsolve);
  AB_ALLOC(taken, nsolve);
  AB_ALLOC(assign, nb);
  AB_ALLOC(xs, n_points);
  AB_ALLOC(ys, n_points);
  AB_TRY(ab_modal_result_create(ctx, n, nsolve, &res));
  use_fast = o.fast && n_points >= 3 && !sym->dense && 2 * nsolve < n;
  if (use_fast) {
    int pmax = o.basis_max > 0 ? o.basis_max : 8 * nsolve;
    double H0 = H ? H[0] : 1.0, O0 = Omega ? Omega[0] : 0.0, H1 = H ? H[n_points - 1] : 1.0,
           O1 = Omega ? Omega[n_points - 1] : 0.0;
    if (pmax > n / 2) pmax = n / 2;
    if (pmax < 2 * nsolve) pmax = 2 * nsolve;
    dH = H1 - H0;
    dW = O1 * O1 - O0 * O0;
    AB_TRY(rbasis_init(ctx, &rb, sym, dof_kind, nsolve, pmax));
    AB_ALLOC(prevc, (size_t)pmax * nb);
    /* anchor: the last point in full (the first comes in the loop) */
    AB_TRY(ab_modal_sym_solve(ctx, sym, H1, O1, res));
    rbasis_add(&rb, res->shape, res->n);
    sw->n_full++;
  }
  sw->max_residual = 0;
  if (o.static_check) {
    s_ke = diag_scale(sym->Ke, M);
    s_kw = diag_scale(sym->Komega, M);
  }

  for (int i = 0; i < n_points; i++) {
    double Hi = H ? H[i] : 1.0, Oi = Omega ? Omega[i] : 0.0;
    double worst = -1;
    int rb_used = 0, nj;
    sw->H[i] = Hi;
    sw->Omega[i] = Oi;
    if (use_fast && i > 0) {
      worst = rbasis_solve(&rb, Hi, Oi, res);
      rb_used = worst >= 0 && worst <= o.residual_tol;
    }
    if (!rb_used) {
      if (prev_coef) { /* the previous branch shapes in full: V c (the basis only grows, so V's columns still hold) */
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, nb, rb.p, 1.0, rb.V, n, prevc, rb.pmax, 0.0, prev, n);
        prev_coef = 0;
      }
      AB_TRY(ab_modal_sym_solve(ctx, sym, Hi, Oi, res));
      sw->n_full++;
      if (use_fast) {
        rbasis_add(&rb, res->shape, res->n);
        /* first point: its modes' change along the sweep too (the anchor's modes cover the far end) */
        if (i == 0 && (dH != 0 || dW != 0)) AB_TRY(rbasis_enrich(ctx, &rb, sym, res->shape, res->n, dH, dW));
      }
      worst = 0;
      for (int k = 0; k < res->n; k++) worst = fmax(worst, res->residual[k]);
      AB_TRY(ab_modal_classify(ctx, res, M, dof_kind));
    }
    sw->max_residual = fmax(sw->max_residual, worst);
    if (o.static_check) { /* a negative omega^2 is a static instability, not a mode */
      int kmin = 0;
      double tol = 10 * 2.220446049250313e-16 * (Hi * s_ke + Oi * Oi * s_kw);
      for (int k = 1; k < res->n; k++)
        if (res->omega2[k] < res->omega2[kmin]) kmin = k;
      if (res->n > 0 && res->omega2[kmin] < -tol) {
        const char *what = dominant_kind_name(res, kmin);
        double lam = res->omega2[kmin];
        if (i == 0) {
          AB_CHECK(0, AB_E_NUMERIC,
                   "static instability (divergence) at the sweep's first point, rotor speed %.6g rad/s (%.6g rpm), "
                   "H = %g: K = H Ke + Omega^2 Komega is not positive definite (lowest eigenvalue omega^2 = %.6g "
                   "rad^2/s^2 < 0, type %s): there are no vibration modes there; start the sweep at a lower speed "
                   "(or a stiffer H)",
                   Oi, Oi / AB_RPM, Hi, lam, what);
        } else {
          double Hp = sw->H[i - 1], Op = sw->Omega[i - 1], t = 0;
          AB_TRY(onset_bisect(ctx, sym, res, Hp, Op, Hi, Oi, s_ke, s_kw, &t));
          if (Oi != Op) {
            double Oc = sqrt(Op * Op + t * (Oi * Oi - Op * Op));
            AB_CHECK(0, AB_E_NUMERIC,
                     "static instability (divergence) from %.6g rad/s (%.6g rpm), H = %g: there the lowest eigenvalue "
                     "of K = H Ke + Omega^2 Komega crosses zero (at the sweep's points %.6g and %.6g rpm: omega^2 = "
                     "%.6g and %.6g rad^2/s^2, type %s), K is no longer positive definite (spin softening exceeds the "
                     "stiffness) and there are no vibration modes beyond; end the sweep below that speed",
                     Oc, Oc / AB_RPM, Hi, Op / AB_RPM, Oi / AB_RPM, lam_prev, lam, what);
          } else {
            double Hc = Hp + t * (Hi - Hp);
            AB_CHECK(0, AB_E_NUMERIC,
                     "static instability (divergence) below H = %.6g at rotor speed %.6g rad/s (%.6g rpm): there the "
                     "lowest eigenvalue of K = H Ke + Omega^2 Komega crosses zero (at the sweep's points H = %g and "
                     "%g: omega^2 = %.6g and %.6g rad^2/s^2, type %s), K is no longer positive definite and there "
                     "are no vibration modes beyond; keep H above that value",
                     Hc, Oi, Oi / AB_RPM, Hp, Hi, lam_prev, lam, what);
          }
        }
      }
      lam_prev = res->n > 0 ? res->omega2[kmin] : 0.0;
    }
    AB_CHECK(res->n >= nb, AB_E_NO_CONVERGENCE, "sweep point %d (Omega = %g rad/s, H = %g): only %d of %d modes found",
             i + 1, Oi, Hi, res->n, nb);
    nj = res->n < nsolve ? res->n : nsolve;
    if (i == 0) {
      for (int b = 0; b < nb; b++) {
        assign[b] = b;
        sw->mac[b] = 1.0;
        memcpy(sw->label[b], res->label[b], sizeof sw->label[b]);
        sw->kind[b] = res->kind[b];
      }
    } else {
      /* dots = P^T M X between the previous branch shapes and the new modes (all M-normalised); MAC = dots^2.
       * Reduced point: X = V Y and P^T M V = (MV^T P)^T, so dots = C^T Y with C = MV^T P (C = the previous point's
       * coefficients when that point was reduced too): no n-sized work. */
      if (rb_used) {
        if (!prev_coef)
          cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, rb.p, nb, n, 1.0, rb.MV, n, prev, n, 0.0, prevc,
                      rb.pmax);
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nb, nj, rb.p, 1.0, prevc, rb.pmax, rb.Y, rb.p, 0.0, dots,
                    nb);
      } else {
        for (int j = 0; j < nj; j++)
          ab_fem_matrix_mult_transpose(M, 1.0, res->shape + (size_t)j * n, 0.0, MX + (size_t)j * n);
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nb, nj, n, 1.0, prev, n, MX, n, 0.0, dots, nb);
      }
      for (int q = 0; q < nb * nj; q++) macm[q] = dots[q] * dots[q];
      for (int j = 0; j < nsolve; j++) taken[j] = 0;
      for (int b = 0; b < nb; b++) assign[b] = -1;
      for (int round = 0; round < nb; round++) { /* greedy: the largest remaining MAC first */
        double best = -1;
        int bb = -1, bj = -1;
        for (int b = 0; b < nb; b++) {
          if (assign[b] >= 0) continue;
          for (int j = 0; j < nj; j++) {
            if (taken[j]) continue;
            if (macm[(size_t)j * nb + b] > best) {
              best = macm[(size_t)j * nb + b];
              bb = b;
              bj = j;
            }
          }
        }
        if (bb < 0) break;
        assign[bb] = bj;
        taken[bj] = 1;
        sw->mac[(size_t)i * nb + bb] = best;
      }
    }
    for (int b = 0; b < nb; b++) {
      int j = assign[b];
      double sign = 1.0;
      if (i > 0) { /* keep a consistent sign along the branch */
        if (dots[(size_t)j * nb + b] < 0) sign = -1.0;
        if (sw->mac[(size_t)i * nb + b] < o.mac_warn) sw->n_weak++;
      }
      if (rb_used) {
        const double *yj = rb.Y + (size_t)j * rb.p;
        double *cb = prevc + (size_t)b * rb.pmax;
        for (int q = 0; q < rb.p; q++) cb[q] = sign * yj[q];
      } else {
        const double *xj = res->shape + (size_t)j * n;
        double *pb = prev + (size_t)b * n;
        for (int k = 0; k < n; k++) pb[k] = sign * xj[k];
      }
      sw->omega[(size_t)i * nb + b] = res->omega[j];
      sw->zeta[(size_t)i * nb + b] = res->zeta ? res->zeta[j] : 0.0;
      memcpy(sw->energy + ((size_t)i * nb + b) * AB_BEAM_NKIND, res->energy + (size_t)j * AB_BEAM_NKIND,
             AB_BEAM_NKIND * sizeof(double));
    }
    prev_coef = rb_used;
    if (i == 0) sw->seconds_first = ab_clock_monotonic() - t0;
  }

  /* Southwell coefficients over the low-speed points */
  {
    double omax = 0;
    for (int i = 0; i < n_points; i++) omax = fmax(omax, sw->Omega[i]);
    for (int b = 0; b < nb; b++) {
      int m = 0;
      for (int i = 0; i < n_points; i++) {
        if (omax <= 0 || sw->Omega[i] > o.southwell_fraction * omax) continue;
        xs[m] = sw->Omega[i] * sw->Omega[i];
        ys[m] = sw->omega[(size_t)i * nb + b] * sw->omega[(size_t)i * nb + b];
        m++;
      }
      sw->southwell[b] = (m >= 2 && omax > 0) ? southwell_fit(m, xs, ys) : NAN;
    }
  }

  /* crossings of each branch with the n/rev lines (omega - n Omega changes sign between points) */
  for (int b = 0; b < nb; b++) {
    for (int nr = 1; nr <= o.max_per_rev; nr++) {
      for (int i = 1; i < n_points; i++) {
        double f0 = sw->omega[(size_t)(i - 1) * nb + b] - nr * sw->Omega[i - 1];
        double f1 = sw->omega[(size_t)i * nb + b] - nr * sw->Omega[i];
        if ((f0 > 0 && f1 <= 0) || (f0 < 0 && f1 >= 0)) {
          double t = f0 / (f0 - f1);
          if (sw->n_crossings == cap_cross) {
            int cap = cap_cross ? 2 * cap_cross : 16;
            ab_modal_crossing *c = ab_realloc(ctx, sw->crossings, (size_t)cap * sizeof *c);
            if (!c) {
              st = AB_E_NOMEM;
              goto cleanup;
            }
            sw->crossings = c;
            cap_cross = cap;
          }
          sw->crossings[sw->n_crossings].branch = b;
          sw->crossings[sw->n_crossings].per_rev = nr;
          sw->crossings[sw->n_crossings].Omega = sw->Omega[i - 1] + t * (sw->Omega[i] - sw->Omega[i - 1]);
          sw->n_crossings++;
        }
      }
    }
  }
  sw->seconds_total = ab_clock_monotonic() - t0;
  sw->basis_size = rb.p;
  *out = sw;
  sw = NULL;

cleanup:
  rbasis_clear(&rb);
  ab_modal_sweep_destroy(&sw);
  ab_modal_result_destroy(&res);
  ab_free(prev);
  ab_free(MX);
  ab_free(macm);
  ab_free(dots);
  ab_free(prevc);
  ab_free(taken);
  ab_free(assign);
  ab_free(xs);
  ab_free(ys);
  return st;
}
