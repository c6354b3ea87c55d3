/* aeroblade modal: undamped modes K x = omega^2 M x.
 * ARPACK dsaupd/dseupd (C binding of ARPACK-ng) in shift-invert mode 3, OP = (K - sigma M)^{-1} M,
 * B = M, with the CHOLMOD factorisation of fem/. The dense LAPACKE dsygvd path is the cross-check.
 *
 * Automatic shift. K - sigma M is positive definite iff sigma is below the lowest eigenvalue
 * (Sylvester's law of inertia), and the Cholesky factorisation is the test. sigma = 0 is tried
 * first (the best shift for a positive definite K: the lowest modes are the largest of OP); if K is
 * singular (rigid hinged-blade modes, free structures) or indefinite (spin softening), sigma moves
 * below zero along sigma_k = -shift_start s_ref shift_growth^(k-1), s_ref = max_i K_ii / M_ii, until
 * the factorisation succeeds. Starting a few tens of eps s_ref away (the rounding level of K's entries)
 * keeps sigma as close to the rigid modes as rounding allows, which keeps the wanted part of OP's
 * spectrum well separated; the first success lies within one growth factor of the lowest eigenvalue
 * (or of that rounding level). Between solves of one object (sweeps) the last successful shift is
 * tried right after sigma = 0, and the sequence continues from it when it no longer works.
 *
 * Note: ARPACK keeps its reverse-communication state in Fortran SAVE variables, so only one
 * ARPACK iteration may run at a time in a process.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <arpack.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "modal/modal_impl.h"


void ab_modal_opts_default(ab_modal_opts *o) {
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->n_modes = 10;
  o->method = AB_MODAL_ARPACK;
  o->tol = 1e-13;
  o->max_iter = 1000;
  o->ncv = 0;
  o->auto_shift = 1;
  o->sigma = 0.0;
  o->shift_start = 1e-14;
  o->shift_growth = 10.0;
  o->max_shift_tries = 20;
  o->sym_tol = 1e-10;
  o->refine_max = 50;
  o->refine_above = 1e-7;
}

/* ---- results ----------------------------------------------------------------------------------- */

ab_status ab_modal_result_create(ab_ctx *ctx, int n_dof, int n_max, ab_modal_result **res) {
  ab_status st = AB_OK;
  ab_modal_result *r = NULL;
  AB_CHECK(res != NULL, AB_E_USAGE, "ab_modal_result_create: res is NULL");
  *res = NULL;
  AB_CHECK(n_dof > 0 && n_max > 0, AB_E_USAGE, "a modal result needs n_dof > 0 and n_max > 0 (got %d, %d)", n_dof,
           n_max);
  AB_ALLOC(r, 1);
  r->n_dof = n_dof;
  r->n_max = n_max;
  r->cluster_rtol = 1e-8;
  AB_ALLOC(r->omega2, n_max);
  AB_ALLOC(r->omega, n_max);
  AB_ALLOC(r->zeta, n_max);
  AB_ALLOC(r->shape, (size_t)n_dof * (size_t)n_max);
  ab_prefault(r->shape, (size_t)n_dof * (size_t)n_max * sizeof *r->shape);
  AB_ALLOC(r->energy, (size_t)AB_BEAM_NKIND * (size_t)n_max);
  AB_ALLOC(r->kind, n_max);
  AB_ALLOC(r->order, n_max);
  AB_ALLOC(r->label, n_max);
  AB_ALLOC(r->residual, n_max);
  *res = r;
  r = NULL;
cleanup:
  ab_modal_result_destroy(&r);
  return st;
}

ab_status ab_modal_result_complex(ab_ctx *ctx, ab_modal_result *res) {
  ab_status st = AB_OK;
  AB_CHECK(res != NULL, AB_E_USAGE, "ab_modal_result_complex: res is NULL");
  if (!res->shape_im) AB_ALLOC(res->shape_im, (size_t)res->n_dof * (size_t)res->n_max);
cleanup:
  return st;
}

void ab_modal_result_destroy(ab_modal_result **res) {
  ab_modal_result *r;
  if (!res || !*res) return;
  r = *res;
  ab_free(r->omega2);
  ab_free(r->omega);
  ab_free(r->zeta);
  ab_free(r->shape);
  ab_free(r->shape_im);
  ab_free(r->energy);
  ab_free(r->kind);
  ab_free(r->order);
  ab_free(r->label);
  ab_free(r->residual);
  ab_free(r);
  *res = NULL;
}

/* ---- solver object ----------------------------------------------------------------------------- */

/* max |A - A^T| / max |A| in O(nnz) (rows sorted in each column): the lower entries (r > c) are met in
 * increasing c, so the partner (c, r) is found by a cursor that only moves forward in column r; upper
 * entries the cursor steps over, or never reaches, have no partner. cursor: n ints of workspace.
 * (*bad_i, *bad_j) receive the entry with the largest defect. */
static double sym_defect(const ab_fem_matrix *A, int *cursor, int *bad_i, int *bad_j) {
  const int *cp, *ri;
  const double *v;
  int n = ab_fem_matrix_n(A);
  double d = 0.0, mx = ab_fem_matrix_max_abs(A);
  ab_fem_matrix_csc(A, &cp, &ri, &v);
  *bad_i = *bad_j = -1;
  for (int c = 0; c < n; c++) cursor[c] = cp[c];
#define AB_SYM_NOTE(e, i, j)                          \
  do {                                                \
    if ((e) > d) d = (e), *bad_i = (i), *bad_j = (j); \
  } while (0)
  for (int c = 0; c < n; c++) {
    for (int p = cp[c]; p < cp[c + 1]; p++) {
      int r = ri[p], q;
      if (r <= c) continue;
      q = cursor[r];
      while (q < cp[r + 1] && ri[q] < c) { /* upper entries of column r without a lower partner */
        AB_SYM_NOTE(fabs(v[q]), ri[q], r);
        q++;
      }
      if (q < cp[r + 1] && ri[q] == c) {
        AB_SYM_NOTE(fabs(v[p] - v[q]), r, c);
        q++;
      } else {
        AB_SYM_NOTE(fabs(v[p]), r, c);
      }
      cursor[r] = q;
    }
  }
  for (int r = 0; r < n; r++)
    for (int q = cursor[r]; q < cp[r + 1] && ri[q] < r; q++) AB_SYM_NOTE(fabs(v[q]), ri[q], r);
#undef AB_SYM_NOTE
  return mx > 0 ? d / mx : 0.0;
}

void ab_modal_sym_destroy(ab_modal_sym **s) {
  ab_modal_sym *p;
  if (!s || !*s) return;
  p = *s;
  ab_fem_lincomb_destroy(&p->lcA);
  ab_fem_chol_destroy(&p->chol);
  ab_ctx_destroy(&p->scratch);
  ab_fem_matrix_destroy(&p->Kec); /* Mc owns the shared pattern: last */
  ab_fem_matrix_destroy(&p->Kwc);
  ab_fem_matrix_destroy(&p->Mc);
  ab_free(p->resid);
  ab_free(p->V);
  ab_free(p->workd);
  ab_free(p->workl);
  ab_free(p->d);
  ab_free(p->select);
  ab_free(p->Kx);
  ab_free(p->pcg);
  ab_free(p->Kd);
  ab_free(p->Md);
  ab_free(p->w);
  ab_free(p->work);
  ab_free(p->iwork);
  ab_free(p);
  *s = NULL;
}

/* max_i |K_ii| / M_ii over DOFs with mass; 0 if none */
static double stiffness_scale(const ab_fem_matrix *K, const ab_fem_matrix *M) {
  double s = 0.0;
  int n = ab_fem_matrix_n(K);
  for (int i = 0; i < n; i++) {
    double m = ab_fem_matrix_get(M, i, i), k = fabs(ab_fem_matrix_get(K, i, i));
    if (m > 0 && k / m > s) s = k / m;
  }
  return s;
}

ab_status ab_modal_sym_create(ab_ctx *ctx, const ab_fem_matrix *M, const ab_fem_matrix *Ke, const ab_fem_matrix *Komega,
                              const ab_modal_opts *opts, ab_modal_sym **s) {
  ab_status st = AB_OK;
  ab_modal_sym *p = NULL;
  ab_modal_opts o;
  int n;
  int *cursor = NULL;
  AB_CHECK(s != NULL, AB_E_USAGE, "ab_modal_sym_create: s is NULL");
  *s = NULL;
  AB_CHECK(M != NULL && Ke != NULL, AB_E_USAGE, "ab_modal_sym_create: M and Ke are required");
  if (opts)
    o = *opts;
  else
    ab_modal_opts_default(&o);
  n = ab_fem_matrix_n(M);
  AB_CHECK(n > 0, AB_E_USAGE, "the eigenvalue problem is empty (0 free DOFs): check the constraints");
  AB_CHECK(ab_fem_matrix_n(Ke) == n && (!Komega || ab_fem_matrix_n(Komega) == n), AB_E_USAGE,
           "M (%d x %d), Ke (%d x %d) and Komega (%d x %d) differ in size", n, n, ab_fem_matrix_n(Ke),
           ab_fem_matrix_n(Ke), Komega ? ab_fem_matrix_n(Komega) : n, Komega ? ab_fem_matrix_n(Komega) : n);
  AB_CHECK(o.n_modes >= 1, AB_E_USAGE, "number of modes must be >= 1, got %d", o.n_modes);
  AB_CHECK(
      o.n_modes <= n, AB_E_USAGE,
      "%d modes requested but the model has only %d free DOFs: lower the number of modes (--modes) or refine the mesh",
      o.n_modes, n);
  AB_CHECK(o.method == AB_MODAL_ARPACK || o.method == AB_MODAL_DENSE, AB_E_USAGE, "unknown eigen-solver method %d",
           (int)o.method);
  AB_CHECK(o.tol > 0 && isfinite(o.tol), AB_E_USAGE,
           "ARPACK tolerance must be > 0 (got %g); 0 (machine precision) is not passed to the C binding", o.tol);
  AB_CHECK(o.max_iter >= 1, AB_E_USAGE, "ARPACK max_iter must be >= 1, got %d", o.max_iter);
  AB_CHECK(o.auto_shift || isfinite(o.sigma), AB_E_USAGE, "the shift sigma must be finite");
  AB_CHECK(o.sym_tol >= 0, AB_E_USAGE, "the symmetry tolerance must be >= 0, got %g", o.sym_tol);
  AB_CHECK(!o.auto_shift || (o.shift_start > 0 && o.shift_growth > 1 && o.max_shift_tries >= 1), AB_E_USAGE,
           "automatic shift needs shift_start > 0, shift_growth > 1 and max_shift_tries >= 1 (got %g, %g, %d)",
           o.shift_start, o.shift_growth, o.max_shift_tries);
  AB_ALLOC(p, 1);
  {
    /* the symmetric solver reads one triangle in CHOLMOD and the other in products: insist on symmetry */
    const ab_fem_matrix *mats[3] = {M, Ke, Komega};
    const char *names[3] = {"mass matrix M", "stiffness matrix Ke", "stiffness matrix Komega"};
    AB_ALLOC(cursor, n);
    for (int k = 0; k < 3; k++) {
      int bi, bj;
      double def;
      if (!mats[k]) continue;
      {
        const int *cp, *ri;
        const double *v;
        ab_fem_matrix_csc(mats[k], &cp, &ri, &v);
        for (int cc = 0; cc < n; cc++)
          for (int q = cp[cc]; q < cp[cc + 1]; q++)
            AB_CHECK(isfinite(v[q]), AB_E_USAGE,
                     "%s has a non-finite entry (%g) at DOF pair (%d, %d): check the section properties and factors",
                     names[k], v[q], ri[q], cc);
      }
      def = sym_defect(mats[k], cursor, &bi, &bj);
      AB_CHECK(def <= o.sym_tol, AB_E_USAGE,
               "%s is not symmetric (max |A - A^T| / max |A| = %.3g > %.3g, worst at DOF pair (%d, %d)): the undamped "
               "eigen-solver needs symmetric matrices",
               names[k], def, o.sym_tol, bi, bj);
    }
  }
  p->n = n;
  p->opts = o;
  /* compacted copies: the blade matrices keep exact zeros so that their pattern never depends on
   * values; for the life of this solver the values are fixed, and dropping the zeros shrinks every
   * product, the linear combination and the factor (often by a factor of several). The three copies
   * share one pattern (the union of their non-zeros, owned by Mc): the combination below is then a
   * plain pass over value arrays and its result shares the pattern too (one pattern instead of four,
   * no position maps; products gain only exact zero terms) */
  {
    const ab_fem_matrix *src[3] = {M, Ke, Komega};
    ab_fem_matrix *cp[3] = {NULL, NULL, NULL};
    st = ab_fem_matrix_copy_nonzero_union(ctx, Komega ? 3 : 2, src, cp);
    p->Mc = cp[0];
    p->Kec = cp[1];
    p->Kwc = cp[2];
    if (st != AB_OK) goto cleanup;
  }
  p->M = p->Mc;
  p->Ke = p->Kec;
  p->Komega = p->Kwc;
  p->nev = o.n_modes;
  p->dense = o.method == AB_MODAL_DENSE || o.n_modes >= n; /* ARPACK needs nev < n */
  /* stiffness-to-mass scale of the structure (H = 1) for the shift sequence, and a mass check */
  p->s_ref0 = stiffness_scale(p->Ke, p->M);
  {
    int has_mass = 0;
    for (int i = 0; i < n && !has_mass; i++) has_mass = ab_fem_matrix_get(p->M, i, i) > 0;
    AB_CHECK(has_mass, AB_E_USAGE, "the mass matrix has no positive diagonal entry: no DOF carries mass");
  }
  if (ab_ctx_create(&p->scratch) != AB_OK) {
    st = AB_ERR(ctx, AB_E_NOMEM, "out of memory (solver context)");
    goto cleanup;
  }
  {
    /* A = H Ke [+ Omega^2 Komega] - sigma M */
    const ab_fem_matrix *ta[3] = {p->Ke, p->Komega ? p->Komega : p->M, p->M};
    AB_TRY(ab_fem_lincomb_create(ctx, p->Komega ? 3 : 2, ta, &p->lcA));
  }
  if (p->dense) {
    double wq = 0;
    int iwq = 0, info;
    AB_CHECK(n <= AB_MODAL_DENSE_MAX || o.method == AB_MODAL_DENSE, AB_E_USAGE,
             "all %d modes requested: ARPACK needs fewer modes than DOFs and the dense fallback is limited to %d "
             "DOFs; lower the number of modes",
             n, AB_MODAL_DENSE_MAX);
    AB_CHECK(n <= AB_MODAL_DENSE_MAX, AB_E_USAGE,
             "the dense eigen-solver is for small problems (%d DOFs > %d): use the ARPACK method", n,
             AB_MODAL_DENSE_MAX);
    AB_ALLOC(p->Kx, 2 * (size_t)n * (size_t)o.n_modes); /* residual workspace: K X and M X */
    AB_ALLOC(p->Kd, (size_t)n * (size_t)n);
    AB_ALLOC(p->Md, (size_t)n * (size_t)n);
    AB_ALLOC(p->w, n);
    info = LAPACKE_dsygvd_work(LAPACK_COL_MAJOR, 1, 'V', 'L', n, p->Kd, n, p->Md, n, p->w, &wq, -1, &iwq, -1);
    AB_CHECK(info == 0, AB_E_LIBRARY, "LAPACK dsygvd workspace query failed (info %d)", info);
    p->lwork = (int)wq + 1;
    p->liwork = iwq + 1;
    AB_ALLOC(p->work, p->lwork);
    AB_ALLOC(p->iwork, p->liwork);
  } else {
    int ncv = o.ncv;
    if (ncv <= 0) {
      ncv = 2 * p->nev + 1;
      if (ncv < 20) ncv = 20;
      if (ncv > n) ncv = n;
    }
    /* dsaupd needs nev < ncv <= n (ARPACK dsaupd.f) */
    AB_CHECK(ncv > p->nev && ncv <= n, AB_E_USAGE,
             "ncv = %d is too %s for %d modes: ARPACK (dsaupd) needs n_modes < ncv <= n, i.e. %d .. %d Lanczos vectors "
             "here: %s, or set ncv to 0 for the automatic choice",
             ncv, ncv <= p->nev ? "small" : "large", p->nev, p->nev + 1, n,
             ncv <= p->nev ? "raise ncv or lower the number of modes" : "lower ncv");
    p->ncv = ncv;
    p->lworkl = ncv * (ncv + 8);
    AB_ALLOC(p->resid, n);
    /* the Lanczos basis is written by ARPACK before it is read: no zeroing, huge pages */
    p->V = ab_malloc(ctx, (size_t)n * (size_t)ncv * sizeof *p->V);
    if (!p->V) {
      st = AB_E_NOMEM;
      goto cleanup;
    }
    ab_prefault(p->V, (size_t)n * (size_t)ncv * sizeof *p->V);
    AB_ALLOC(p->workd, 3 * (size_t)n);
    AB_ALLOC(p->workl, p->lworkl);
    AB_ALLOC(p->d, ncv); /* dseupd writes the Ritz vectors straight into the result; the residuals use V */
    AB_ALLOC(p->select, ncv);
    AB_TRY(ab_fem_chol_create(ctx, &p->chol));
    /* symbolic analysis once, on the union pattern of Ke, Komega and M */
    AB_TRY(ab_fem_chol_analyze(ctx, p->chol, ab_fem_lincomb_eval(p->lcA, (const double[3]){1.0, 1.0, 1.0})));
  }
  *s = p;
  p = NULL;
cleanup:
  ab_free(cursor);
  ab_modal_sym_destroy(&p);
  return st;
}

/* ---- helpers ----------------------------------------------------------------------------------- */

/* A = H Ke + Omega^2 Komega - sigma M (sigma = 0: K itself); owned by s->lcA */
static const ab_fem_matrix *eval_A(ab_modal_sym *s, double H, double Om2, double sigma) {
  double c[3];
  c[0] = H;
  if (s->Komega) {
    c[1] = Om2;
    c[2] = -sigma;
  } else {
    c[1] = -sigma;
  }
  return ab_fem_lincomb_eval(s->lcA, c);
}

/* deterministic, well-spread starting vector (reproducible runs and sweeps) */
static void start_vector(int n, double *r) {
  unsigned long long z = 0x2545f4914f6cdd1dull;
  for (int i = 0; i < n; i++) {
    z ^= z << 13;
    z ^= z >> 7;
    z ^= z << 17;
    r[i] = 0.5 + (double)(z >> 11) / 9007199254740992.0; /* in [0.5, 1.5) */
  }
}

/* Y = A X for a symmetric A and nb column-major vectors of length n (Y = A^T X by column gather):
 * one pass over A for all vectors, in blocks of up to 8. */
static void block_mult(const ab_fem_matrix *A, int nb, const double *X, double *Y) {
  const int *cp, *ri;
  const double *v;
  int n = ab_fem_matrix_n(A);
  ab_fem_matrix_csc(A, &cp, &ri, &v);
  for (int j0 = 0; j0 < nb; j0 += 8) {
    int m = nb - j0 < 8 ? nb - j0 : 8;
    const double *Xb = X + (size_t)j0 * n;
    double *Yb = Y + (size_t)j0 * n;
    for (int c = 0; c < n; c++) {
      double t[8] = {0};
      for (int p = cp[c]; p < cp[c + 1]; p++) {
        const double a = v[p];
        const double *xr = Xb + ri[p];
        for (int j = 0; j < m; j++) t[j] += a * xr[(size_t)j * n];
      }
      for (int j = 0; j < m; j++) Yb[(size_t)j * n + c] = t[j];
    }
  }
}

/* YK = K X and YM = M X as block_mult does each (the same sums), in one pass when K and M share their
 * pattern (the solver's matrices do): the row indices and the gathered X entries are loaded once. */
static void block_mult2(const ab_fem_matrix *K, const ab_fem_matrix *M, int nb, const double *X, double *YK,
                        double *YM) {
  const int *cp, *ri, *cpm, *rim;
  const double *vk, *vm;
  int n = ab_fem_matrix_n(K);
  ab_fem_matrix_csc(K, &cp, &ri, &vk);
  ab_fem_matrix_csc(M, &cpm, &rim, &vm);
  if (cp != cpm || ri != rim) {
    block_mult(K, nb, X, YK);
    block_mult(M, nb, X, YM);
    return;
  }
  for (int j0 = 0; j0 < nb; j0 += 8) {
    int m = nb - j0 < 8 ? nb - j0 : 8;
    const double *Xb = X + (size_t)j0 * n;
    double *Kb = YK + (size_t)j0 * n, *Mb = YM + (size_t)j0 * n;
    for (int c = 0; c < n; c++) {
      double tk[8] = {0}, tm[8] = {0};
      if (m == 8) { /* constant trip count: the sums stay in registers */
        for (int p = cp[c]; p < cp[c + 1]; p++) {
          const double a = vk[p], b = vm[p];
          const double *xr = Xb + ri[p];
          for (int j = 0; j < 8; j++) {
            const double x = xr[(size_t)j * n];
            tk[j] += a * x;
            tm[j] += b * x;
          }
        }
      } else {
        for (int p = cp[c]; p < cp[c + 1]; p++) {
          const double a = vk[p], b = vm[p];
          const double *xr = Xb + ri[p];
          for (int j = 0; j < m; j++) {
            const double x = xr[(size_t)j * n];
            tk[j] += a * x;
            tm[j] += b * x;
          }
        }
      }
      for (int j = 0; j < m; j++) {
        Kb[(size_t)j * n + c] = tk[j];
        Mb[(size_t)j * n + c] = tm[j];
      }
    }
  }
}

/* Post-process eigenpairs in res (omega2[j], shape[:, j] for j < nm): sort increasing, M-normalise,
 * fix the sign (largest component positive), omega, residuals. W: workspace of 2 n cb doubles (K X and
 * M X for cb modes at a time: ARPACK's Lanczos basis V once dseupd is done, cb = ncv / 2). No allocation. */
static void finish_modes(ab_modal_sym *s, const ab_fem_matrix *K, ab_modal_result *res, int nm, double *W, int cb) {
  int n = s->n;
  double *kx_blk = W, *mx_blk = W;
  for (int a = 0; a < nm; a++) { /* selection sort with column swaps (nm small) */
    int best = a;
    for (int b = a + 1; b < nm; b++)
      if (res->omega2[b] < res->omega2[best]) best = b;
    if (best != a) {
      double t = res->omega2[a];
      double *xa = res->shape + (size_t)a * n, *xb = res->shape + (size_t)best * n;
      res->omega2[a] = res->omega2[best];
      res->omega2[best] = t;
      for (int i = 0; i < n; i++) {
        double u = xa[i];
        xa[i] = xb[i];
        xb[i] = u;
      }
    }
  }
  for (int j = 0; j < nm; j++) {
    double *x = res->shape + (size_t)j * n, *kx, *mx;
    double mm = 0, big = 0, lam = res->omega2[j], nr = 0, nk = 0, nmx = 0, den, sc;
    int ib = 0, jc = j % cb;
    if (jc == 0) { /* K X and M X for the next cb modes in two sweeps over the matrices (block products) */
      int m = nm - j < cb ? nm - j : cb;
      block_mult2(K, s->M, m, x, W, W + (size_t)m * n);
      kx_blk = W;
      mx_blk = W + (size_t)m * n;
    }
    kx = kx_blk + (size_t)jc * n;
    mx = mx_blk + (size_t)jc * n;
    for (int i = 0; i < n; i++) {
      mm += x[i] * mx[i];
      if (fabs(x[i]) > big) big = fabs(x[i]), ib = i;
    }
    sc = mm > 0 ? 1.0 / sqrt(mm) : 1.0; /* x^T M x = 1, largest component positive */
    if (x[ib] < 0) sc = -sc;
    for (int i = 0; i < n; i++) {
      double r;
      x[i] *= sc;
      kx[i] *= sc;
      mx[i] *= sc;
      r = kx[i] - lam * mx[i];
      nr += r * r;
      nk += kx[i] * kx[i];
      nmx += mx[i] * mx[i];
    }
    den = sqrt(nk) + fabs(lam) * sqrt(nmx);
    res->residual[j] = den > 0 ? sqrt(nr) / den : 0.0;
    res->omega[j] = lam >= 0 ? sqrt(lam) : -sqrt(-lam);
    res->zeta[j] = 0.0;
    res->kind[j] = AB_BEAM_KIND_FLAP;
    res->order[j] = 0;
    res->label[j][0] = '\0';
    for (int k = 0; k < AB_BEAM_NKIND; k++) res->energy[(size_t)j * AB_BEAM_NKIND + k] = 0.0;
  }
  res->n = nm;
}

static ab_status solve_dense(ab_ctx *ctx, ab_modal_sym *s, const ab_fem_matrix *K, ab_modal_result *res) {
  ab_status st = AB_OK;
  int n = s->n, info;
  double t0 = ab_clock_monotonic();
  ab_fem_matrix_to_dense(K, s->Kd);
  ab_fem_matrix_to_dense(s->M, s->Md);
  info = LAPACKE_dsygvd_work(LAPACK_COL_MAJOR, 1, 'V', 'L', n, s->Kd, n, s->Md, n, s->w, s->work, s->lwork, s->iwork,
                             s->liwork);
  AB_CHECK(
      info <= n || info > 2 * n, AB_E_NOT_POSDEF,
      "mass matrix not positive definite (leading minor of order %d, DOF %d): the dense solver needs mass on every "
      "DOF; use the ARPACK method or give the DOF mass",
      info - n, info - n - 1);
  AB_CHECK(info == 0, info > 0 ? AB_E_NO_CONVERGENCE : AB_E_LIBRARY, "LAPACK dsygvd failed (info %d)", info);
  for (int j = 0; j < s->nev; j++) {
    res->omega2[j] = s->w[j];
    memcpy(res->shape + (size_t)j * n, s->Kd + (size_t)j * n, (size_t)n * sizeof(double));
  }
  AB_CHECK(isfinite(res->omega2[0]) && isfinite(res->omega2[s->nev - 1]), AB_E_NUMERIC,
           "the dense eigen-solver returned non-finite eigenvalues: check the matrices for NaN or Inf");
  finish_modes(s, K, res, s->nev, s->Kx, s->nev);
  res->stats.sigma = 0.0;
  res->stats.n_converged = s->nev;
  res->stats.seconds_eigen = ab_clock_monotonic() - t0;
cleanup:
  return st;
}

/* Factor K - sigma M, choosing sigma automatically (or the user's); counts factorisations.
 * Leaves s->lcA holding the last matrix tried. */
static ab_status factor_shifted(ab_ctx *ctx, ab_modal_sym *s, double H, double Om2, ab_modal_result *res) {
  ab_status st = AB_OK;
  double t0 = ab_clock_monotonic(), sigma = 0.0, cand[3];
  int nc = 0, tries, geo = 0;
  ab_status fst = AB_OK;
  if (s->opts.auto_shift) {
    if (s->warm_sigma > 0) cand[nc++] = s->warm_sigma; /* clustered spectrum at the previous solve */
    if (!s->skip_zero) cand[nc++] = 0.0;
    if (s->last_sigma < 0) cand[nc++] = s->last_sigma; /* singular / indefinite at the previous solve */
    tries = nc + s->opts.max_shift_tries;
  } else {
    cand[nc++] = s->opts.sigma;
    tries = 1;
  }
  for (int k = 0; k < tries; k++) {
    if (k < nc) {
      sigma = cand[k];
    } else if (!geo) {
      geo = 1;
      if (sigma < 0) {
        sigma *= s->opts.shift_growth; /* continue below the previous solve's shift */
      } else {
        /* K's diagonal gives the stiffness-to-mass scale (the structure's at H = 1 if K's vanishes, e.g. H = 0) */
        double sref = fmax(stiffness_scale(eval_A(s, H, Om2, 0.0), s->M), s->s_ref0);
        AB_CHECK(sref > 0, AB_E_USAGE,
                 "the stiffness matrices have no non-zero diagonal entry on a DOF with mass: nothing to solve");
        sigma = -s->opts.shift_start * sref;
      }
    } else {
      sigma *= s->opts.shift_growth;
    }
    ab_ctx_clear(s->scratch);
    fst = ab_fem_chol_factor(s->scratch, s->chol, eval_A(s, H, Om2, sigma));
    res->stats.n_factor++;
    if (fst == AB_OK) break;
    if (fst != AB_E_NOT_POSDEF) {
      const ab_err *e = ab_ctx_error_get(s->scratch, 0);
      st = AB_ERR(ctx, fst, "%s", e ? e->msg : ab_status_string(fst));
      goto cleanup;
    }
  }
  if (fst == AB_OK && s->opts.auto_shift) s->last_sigma = sigma < 0 ? sigma : 0.0;
  res->stats.seconds_factor = ab_clock_monotonic() - t0;
  res->stats.sigma = sigma;
  if (fst != AB_OK) {
    if (s->opts.auto_shift)
      st = AB_ERR(
          ctx, AB_E_NOT_POSDEF,
          "no shift makes K - sigma M positive definite (%d tries down to sigma = %.6g (rad/s)^2, last failure at "
          "DOF %d): the stiffness has a large negative eigenvalue (unstable blade, e.g. spin softening beyond the "
          "structural stiffness) or the mass matrix is not positive semi-definite",
          tries, sigma, ab_fem_chol_failed_column(s->chol));
    else
      st = AB_ERR(
          ctx, AB_E_NOT_POSDEF,
          "K - sigma M is not positive definite for sigma = %.6g (rad/s)^2 (failure at DOF %d): choose sigma below "
          "the lowest eigenvalue, or use the automatic shift",
          sigma, ab_fem_chol_failed_column(s->chol));
  }
cleanup:
  return st;
}

static const char *arpack_info_text(int info) {
  switch (info) {
    case 3:
      return "no shifts could be applied during the implicit restart: raise ncv";
    case -7:
      return "workspace too small (internal error)";
    case -8:
      return "the tridiagonal eigenvalue computation failed (LAPACK dsteqr): raise ncv";
    case -9:
      return "the starting vector is zero (internal error)";
    case -9999:
      return "could not build a Lanczos factorisation: raise ncv, or check M (zero mass on all DOFs?)";
    case -14:
      return "dsaupd found no eigenvalue to the requested accuracy: raise tol or max_iter";
    case -17:
      return "dseupd found a different number of converged Ritz values than dsaupd";
    default:
      return "invalid parameters (internal error)";
  }
}

ab_status ab_modal_sym_set_Ke_factored(ab_ctx *ctx, ab_modal_sym *s, const ab_fem_factored *Kf) {
  ab_status st = AB_OK;
  AB_CHECK(s != NULL, AB_E_USAGE, "ab_modal_sym_set_Ke_factored: solver is NULL");
  AB_CHECK(!Kf || ab_fem_factored_n(Kf) == s->n, AB_E_USAGE,
           "ab_modal_sym_set_Ke_factored: factored Ke has %d DOFs, the solver %d", ab_fem_factored_n(Kf), s->n);
  if (Kf && !s->pcg) AB_ALLOC(s->pcg, 5 * (size_t)s->n);
  s->Kf = Kf;
cleanup:
  return st;
}

ab_status ab_modal_sym_create_beam(ab_ctx *ctx, const ab_beam *beam, const ab_modal_opts *opts, ab_modal_sym **s) {
  ab_status st = AB_OK;
  ab_modal_opts d;
  AB_CHECK(beam != NULL && s != NULL, AB_E_USAGE, "ab_modal_sym_create_beam: bad arguments");
  if (!opts) ab_modal_opts_default(&d), opts = &d;
  AB_TRY(ab_modal_sym_create(ctx, ab_beam_M(beam), ab_beam_Ke(beam), ab_beam_Komega(beam), opts, s));
  if (ab_beam_Ke_factored(beam) && ab_beam_roundoff_bound(beam) > opts->refine_above)
    AB_TRY(ab_modal_sym_set_Ke_factored(ctx, *s, ab_beam_Ke_factored(beam)));
cleanup:
  return st;
}

/* y = (H Kf + Om2 Komega - sigma M) x with the factored Ke */
static void apply_accurate(const ab_modal_sym *s, double H, double Om2, double sigma, const double *x, double *y) {
  ab_fem_factored_mult(s->Kf, H, x, 0.0, y);
  if (s->Komega && Om2 != 0.0) ab_fem_matrix_mult_transpose(s->Komega, Om2, x, 1.0, y);
  if (sigma != 0.0) ab_fem_matrix_mult_transpose(s->M, -sigma, x, 1.0, y);
}

static double dot(int n, const double *a, const double *b) {
  double v = 0.0;
  for (int i = 0; i < n; i++) v += a[i] * b[i];
  return v;
}

/* Refine y ~ A^{-1} b (y from the assembled factor) by preconditioned conjugate gradients on the factored A, the
 * assembled factor the preconditioner (A symmetric positive definite: the factor exists). r^T F^{-1} r estimates the
 * squared A-norm of the error and b^T y = y^T A y the solution's: the energy norm weighs every mode by its
 * eigenvalue, so near-rigid components (a hinged blade under a small negative shift), which dominate |y|, do not
 * hide the elastic ones. Stops at a relative energy error of 4 eps, when it stagnates (no halving in 5 steps: the
 * operator's own rounding), at refine_max steps, or on a breakdown (keeps the last iterate). */
static ab_status refine_solve(ab_ctx *ctx, ab_modal_sym *s, double H, double Om2, double sigma, const double *b, double *y,
                              ab_modal_result *res) {
  ab_status st = AB_OK;
  const int n = s->n;
  double *r = s->pcg, *z = r + n, *p = z + n, *q = p + n, rz;
  apply_accurate(s, H, Om2, sigma, y, q);
  for (int i = 0; i < n; i++) r[i] = b[i] - q[i];
  AB_TRY(ab_fem_chol_solve(ctx, s->chol, r, z));
  memcpy(p, z, sizeof *p * (size_t)n);
  rz = dot(n, r, z);
  {
    const double tol2 = 16 * 2.220446049250313e-16 * 2.220446049250313e-16;
    double best = rz;
    int since = 0;
    for (int it = 0; it < s->opts.refine_max && rz > tol2 * fabs(dot(n, b, y)); it++) {
      double pq, a, rz1;
      apply_accurate(s, H, Om2, sigma, p, q);
      pq = dot(n, p, q);
      if (!(pq > 0)) break;
      a = rz / pq;
      for (int i = 0; i < n; i++) {
        y[i] += a * p[i];
        r[i] -= a * q[i];
      }
      res->stats.n_refine++;
      AB_TRY(ab_fem_chol_solve(ctx, s->chol, r, z));
      rz1 = dot(n, r, z);
      if (!(rz1 > 0)) break;
      if (rz1 < 0.5 * best)
        best = rz1, since = 0;
      else if (++since >= 5)
        break;
      for (int i = 0; i < n; i++) p[i] = z[i] + (rz1 / rz) * p[i];
      rz = rz1;
    }
  }
cleanup:
  return st;
}

static ab_status solve_arpack(ab_ctx *ctx, ab_modal_sym *s, double H, double Om2, ab_modal_result *res) {
  ab_status st = AB_OK;
  a_int ido = 0, info = 1, iparam[11], ipntr[14];
  int n = s->n, nconv;
  double t0;
  AB_TRY(factor_shifted(ctx, s, H, Om2, res));
  t0 = ab_clock_monotonic();
  memset(iparam, 0, sizeof iparam);
  memset(ipntr, 0, sizeof ipntr);
  iparam[0] = 1;                /* exact shifts */
  iparam[2] = s->opts.max_iter; /* restarts */
  iparam[6] = 3;                /* shift-invert, B = M */
  start_vector(n, s->resid);
  /* M and K are symmetric: A x is computed as A^T x (column gather, the faster loop) */
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", s->nev, s->opts.tol, s->resid, s->ncv, s->V, n, iparam, ipntr, s->workd, s->workl,
             s->lworkl, &info);
    if (ido == -1 || ido == 1) {
      double *x = s->workd + ipntr[0] - 1, *y = s->workd + ipntr[1] - 1;
      const double *Mx = s->workd + ipntr[2] - 1;
      if (ido == -1) { /* M x into y, then the solve in place (no n-sized buffer of our own) */
        ab_fem_matrix_mult_transpose(s->M, 1.0, x, 0.0, y);
        Mx = y;
      }
      if (s->Kf) { /* the right-hand side kept for the refinement */
        double *bb = s->pcg + 4 * (size_t)n;
        memcpy(bb, Mx, sizeof *bb * (size_t)n);
        AB_TRY(ab_fem_chol_solve(ctx, s->chol, bb, y));
        AB_TRY(refine_solve(ctx, s, H, Om2, res->stats.sigma, bb, y, res));
      } else
        AB_TRY(ab_fem_chol_solve(ctx, s->chol, Mx, y));
      res->stats.n_op++;
    } else if (ido == 2) {
      ab_fem_matrix_mult_transpose(s->M, 1.0, s->workd + ipntr[0] - 1, 0.0, s->workd + ipntr[1] - 1);
    } else {
      break;
    }
  }
  res->stats.iterations = iparam[2];
  res->stats.n_converged = iparam[4];
  if (info == 1) {
    st =
        AB_ERR(ctx, AB_E_NO_CONVERGENCE,
               "ARPACK did not converge after %d restarts (%d of %d modes): raise the number of modes (--modes) or ncv "
               "(now %d), or max_iter",
               (int)iparam[2], (int)iparam[4], s->nev, s->ncv);
    goto cleanup;
  }
  AB_CHECK(info == 0, info > 0 ? AB_E_NO_CONVERGENCE : AB_E_LIBRARY, "ARPACK dsaupd failed (info %d): %s", (int)info,
           arpack_info_text((int)info));
  /* Ritz vectors straight into the result (n_max >= nev columns of n) */
  dseupd_c(1, "A", s->select, s->d, res->shape, n, res->stats.sigma, "G", n, "LM", s->nev, s->opts.tol, s->resid,
           s->ncv, s->V, n, iparam, ipntr, s->workd, s->workl, s->lworkl, &info);
  AB_CHECK(info == 0, info == -14 ? AB_E_NO_CONVERGENCE : AB_E_LIBRARY, "ARPACK dseupd failed (info %d): %s", (int)info,
           arpack_info_text((int)info));
  nconv = iparam[4];
  AB_CHECK(nconv >= s->nev, AB_E_NO_CONVERGENCE,
           "ARPACK converged %d of %d modes: raise ncv (now %d) or max_iter (now %d)", nconv, s->nev, s->ncv,
           s->opts.max_iter);
  for (int j = 0; j < s->nev; j++) {
    AB_CHECK(isfinite(s->d[j]), AB_E_NUMERIC,
             "ARPACK returned a non-finite eigenvalue: check the matrices for NaN or Inf");
    res->omega2[j] = s->d[j];
  }
  /* the factor is done: lcA may hold K now; the Lanczos basis V is free (the next solve restarts) */
  finish_modes(s, eval_A(s, H, Om2, 0.0), res, s->nev, s->V, s->ncv / 2);
  {
    /* when the wanted eigenvalues sit in a cluster farther from 0 than its width, a shift just below the
     * cluster separates them far better than sigma = 0: remember one for the next solve (sweeps) */
    double l1 = res->omega2[0], ln = res->omega2[s->nev - 1];
    s->warm_sigma = (s->opts.auto_shift && l1 > 0 && ln - l1 < l1) ? l1 - (ln - l1) : 0.0;
  }
  res->stats.seconds_eigen = ab_clock_monotonic() - t0;
cleanup:
  return st;
}

ab_status ab_modal_sym_solve(ab_ctx *ctx, ab_modal_sym *s, double H, double Omega, ab_modal_result *res) {
  ab_status st = AB_OK;
  AB_CHECK(s != NULL && res != NULL, AB_E_USAGE, "ab_modal_sym_solve: bad arguments");
  AB_CHECK(res->n_dof == s->n && res->n_max >= s->nev, AB_E_USAGE,
           "modal result (%d DOFs, room for %d modes) does not fit the problem (%d DOFs, %d modes)", res->n_dof,
           res->n_max, s->n, s->nev);
  AB_CHECK(isfinite(H) && isfinite(Omega), AB_E_USAGE, "stiffness factor H and rotor speed must be finite (got %g, %g)",
           H, Omega);
  memset(&res->stats, 0, sizeof res->stats);
  res->n = 0;
  s->skip_zero = 0;
  if (s->dense)
    AB_TRY(solve_dense(ctx, s, eval_A(s, H, Omega * Omega, 0.0), res));
  else {
    AB_TRY(solve_arpack(ctx, s, H, Omega * Omega, res));
    /* A refined solve needs K - sigma M well away from singular: on a fine mesh the assembled factor exists at
       sigma = 0 even for a singular K (a hinged blade at rest), where the refinement has no solution to converge
       to. A lowest eigenvalue 1e-10 below the highest wanted one is such a K: solved again below 0. */
    if (s->Kf && s->opts.auto_shift && res->stats.sigma == 0.0 && res->n > 1 &&
        fabs(res->omega2[0]) <= 1e-10 * fabs(res->omega2[res->n - 1])) {
      ab_modal_stats first = res->stats;
      s->skip_zero = 1;
      memset(&res->stats, 0, sizeof res->stats);
      res->n = 0;
      AB_TRY(solve_arpack(ctx, s, H, Omega * Omega, res));
      res->stats.n_factor += first.n_factor;
      res->stats.n_op += first.n_op;
      res->stats.n_refine += first.n_refine;
    }
  }
cleanup:
  return st;
}

ab_status ab_modal_solve(ab_ctx *ctx, const ab_fem_matrix *K, const ab_fem_matrix *M, const ab_modal_opts *opts,
                         ab_modal_result **res) {
  ab_status st = AB_OK;
  ab_modal_sym *s = NULL;
  ab_modal_result *r = NULL;
  AB_CHECK(res != NULL, AB_E_USAGE, "ab_modal_solve: res is NULL");
  *res = NULL;
  AB_TRY(ab_modal_sym_create(ctx, M, K, NULL, opts, &s));
  AB_TRY(ab_modal_result_create(ctx, s->n, s->nev, &r));
  AB_TRY(ab_modal_sym_solve(ctx, s, 1.0, 0.0, r));
  *res = r;
  r = NULL;
cleanup:
  ab_modal_result_destroy(&r);
  ab_modal_sym_destroy(&s);
  return st;
}
