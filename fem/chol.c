/* aeroblade fem: sparse Cholesky through CHOLMOD. The CHOLMOD common (parameters, statistics,
 * workspace) lives inside the ab_fem_chol object: no global state.
 *
 * analyze (once per pattern):
 *   1. CHOLMOD chooses the fill-reducing ordering P (AMD or its default strategy, with the
 *      elimination-tree postorder) on a zero-copy lower-triangle view of A;
 *   2. the object builds B = P A P^T (full symmetric storage, sorted columns) and the map from each
 *      entry of A to its place in B;
 *   3. the symbolic factor of step 1 is already B's (column counts and supernodes permuted with P):
 *      its ordering is renamed natural (Perm = I), so L's ordering is natural without a second analysis.
 * factor (values, repeated): scatter A's values into B through the map (O(nnz), no allocation) and
 *   factorise B. With a natural ordering CHOLMOD uses the input as is when it is handed the view it
 *   prefers (lower triangle for the supernodal method, upper for the simplicial one): no permuted
 *   copy per factorisation. (The supernodal method still allocates a small update buffer per call
 *   inside CHOLMOD.)
 * solve: permute b, cholmod_solve2 with kept X/Y/E workspace, permute back: no allocation after the
 *   first solve. (A hand-written in-place triangular solve saved 28 % of a solve's instructions on a
 *   60k-DOF chain; it was taken out again: the house rule is CHOLMOD's own solves.)
 * LL' is forced (final_ll) so an indefinite matrix is always reported as not positive definite.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <cholmod.h>
#include <stdlib.h>
#include <string.h>

#include "fem/fem_impl.h"

struct ab_fem_chol {
  cholmod_common c;
  int started;
  int nmethods0, postorder0, ordering0; /* CHOLMOD's defaults, restored for step 1 */
  cholmod_factor *L;
  cholmod_dense *X, *Y, *E;
  int n;
  size_t nnz;                   /* pattern analysed */
  int *perm;                    /* n: row/column k of B is row/column perm[k] of A */
  int *vmap;                    /* nnz: position in B of each entry of A */
  ab_fem_matrix *B;             /* P A P^T */
  double *pb;                   /* n: permuted right-hand side */
  int stype;                    /* view of B handed to CHOLMOD */
  const int *cp_seen, *ri_seen; /* arrays of the matrix last checked against the analysed pattern */
  unsigned long long pattern_hash;
  int factored;
  int failed_col;
  ab_fem_chol_stats stats;
};

static cholmod_sparse sym_view(const ab_fem_matrix *A, int stype) {
  cholmod_sparse v;
  memset(&v, 0, sizeof v);
  v.nrow = (size_t)A->n;
  v.ncol = (size_t)A->n;
  v.nzmax = A->nnz;
  v.p = A->colptr;
  v.i = A->rowind;
  v.x = A->val;
  v.stype = stype;
  v.itype = CHOLMOD_INT;
  v.xtype = CHOLMOD_REAL;
  v.dtype = CHOLMOD_DOUBLE;
  v.sorted = 1;
  v.packed = 1;
  return v;
}

/* CHOLMOD status -> ab_status with a message */
static ab_status cholmod_failure(ab_ctx *ctx, const cholmod_common *c, const char *what) {
  if (c->status == CHOLMOD_OUT_OF_MEMORY)
    return AB_ERR(ctx, AB_E_NOMEM, "CHOLMOD ran out of memory during %s: the problem is too large for this machine",
                  what);
  if (c->status == CHOLMOD_TOO_LARGE)
    return AB_ERR(ctx, AB_E_NOMEM, "CHOLMOD %s: the factor would exceed the integer index range (problem too large)",
                  what);
  return AB_ERR(ctx, AB_E_LIBRARY, "CHOLMOD failed during %s (status %d)", what, c->status);
}

static void chol_clear(ab_fem_chol *p) {
  cholmod_free_factor(&p->L, &p->c);
  cholmod_free_dense(&p->X, &p->c);
  cholmod_free_dense(&p->Y, &p->c);
  cholmod_free_dense(&p->E, &p->c);
  ab_free(p->perm);
  ab_free(p->vmap);
  ab_free(p->pb);
  ab_fem_matrix_destroy(&p->B);
  p->perm = p->vmap = NULL;
  p->pb = NULL;
  p->cp_seen = p->ri_seen = NULL;
  p->factored = 0;
  p->failed_col = -1;
  p->n = 0;
  p->nnz = 0;
}

ab_status ab_fem_chol_create(ab_ctx *ctx, ab_fem_chol **ch) {
  ab_status st = AB_OK;
  ab_fem_chol *p = NULL;
  AB_CHECK(ch != NULL, AB_E_USAGE, "ab_fem_chol_create: ch is NULL");
  *ch = NULL;
  AB_ALLOC(p, 1);
  if (!cholmod_start(&p->c)) {
    st = AB_ERR(ctx, AB_E_LIBRARY, "CHOLMOD could not be initialised");
    goto cleanup;
  }
  p->started = 1;
  p->c.print = 0;    /* the library never prints */
  p->c.final_ll = 1; /* LL' (not LDL'): a non-positive pivot is reported as not positive definite */
  p->c.final_asis = 0;
  p->c.final_super = 1;
  p->nmethods0 = p->c.nmethods;
  p->postorder0 = p->c.postorder;
  p->ordering0 = p->c.method[0].ordering;
  p->failed_col = -1;
  *ch = p;
  p = NULL;
cleanup:
  ab_fem_chol_destroy(&p);
  return st;
}

void ab_fem_chol_destroy(ab_fem_chol **ch) {
  ab_fem_chol *p;
  if (!ch || !*ch) return;
  p = *ch;
  if (p->started) {
    chol_clear(p);
    cholmod_finish(&p->c);
  }
  ab_free(p);
  *ch = NULL;
}

/* FNV-1a over the column pointers and row indices */
static unsigned long long pattern_hash(const ab_fem_matrix *A) {
  unsigned long long h = 1469598103934665603ull;
  for (int c = 0; c <= A->n; c++) h = (h ^ (unsigned)A->colptr[c]) * 1099511628211ull;
  for (size_t p = 0; p < A->nnz; p++) h = (h ^ (unsigned)A->rowind[p]) * 1099511628211ull;
  return h;
}

typedef struct rowpos {
  int row, src;
} rowpos;

static int cmp_rowpos(const void *a, const void *b) {
  int x = ((const rowpos *)a)->row, y = ((const rowpos *)b)->row;
  return (x > y) - (x < y);
}

/* B = P A P^T with rows sorted in each column, and vmap[p] = position in B of A's entry p. */
static ab_status build_permuted(ab_ctx *ctx, ab_fem_chol *ch, const ab_fem_matrix *A) {
  ab_status st = AB_OK;
  int n = A->n, *pinv = NULL;
  rowpos *buf = NULL;
  ab_fem_matrix *B = NULL;
  AB_ALLOC(pinv, n);
  AB_ALLOC(buf, n);
  AB_ALLOC(ch->vmap, A->nnz);
  ab_prefault(ch->vmap, A->nnz * sizeof *ch->vmap);
  AB_TRY(ab_fem_matrix_alloc_(ctx, n, A->nnz, &B));
  for (int k = 0; k < n; k++) pinv[ch->perm[k]] = k;
  B->colptr[0] = 0;
  for (int k = 0; k < n; k++) {
    int j = ch->perm[k], len = A->colptr[j + 1] - A->colptr[j], q = B->colptr[k];
    for (int t = 0; t < len; t++) {
      int p = A->colptr[j] + t;
      buf[t].row = pinv[A->rowind[p]];
      buf[t].src = p;
    }
    if (len > 16) {
      qsort(buf, (size_t)len, sizeof *buf, cmp_rowpos);
    } else {
      for (int a = 1; a < len; a++) { /* insertion sort: FE columns are short */
        rowpos x = buf[a];
        int b = a - 1;
        while (b >= 0 && buf[b].row > x.row) buf[b + 1] = buf[b], b--;
        buf[b + 1] = x;
      }
    }
    for (int t = 0; t < len; t++) {
      B->rowind[q + t] = buf[t].row;
      ch->vmap[buf[t].src] = q + t;
    }
    B->colptr[k + 1] = q + len;
  }
  ch->B = B;
  B = NULL;
cleanup:
  ab_free(pinv);
  ab_free(buf);
  ab_fem_matrix_destroy(&B);
  return st;
}

ab_status ab_fem_chol_analyze(ab_ctx *ctx, ab_fem_chol *ch, const ab_fem_matrix *A) {
  ab_status st = AB_OK;
  cholmod_sparse v;
  cholmod_factor *L0 = NULL;
  double t0;
  AB_CHECK(ch != NULL && A != NULL, AB_E_USAGE, "ab_fem_chol_analyze: bad arguments");
  t0 = ab_fem_clock_();
  chol_clear(ch);
  /* 1. ordering */
  ch->c.nmethods = ch->nmethods0;
  ch->c.postorder = ch->postorder0;
  ch->c.method[0].ordering = ch->ordering0;
  v = sym_view(A, -1);
  L0 = cholmod_analyze(&v, &ch->c);
  if (!L0) {
    st = cholmod_failure(ctx, &ch->c, "the symbolic analysis");
    goto cleanup;
  }
  AB_ALLOC(ch->perm, A->n);
  memcpy(ch->perm, L0->Perm, (size_t)A->n * sizeof *ch->perm);
  /* 2. permuted copy and value map */
  AB_TRY(build_permuted(ctx, ch, A));
  AB_ALLOC(ch->pb, A->n);
  /* 3. the symbolic factor of B in its own (natural) order is L0 itself: its column counts (and supernodes)
   * are those of P A P^T already (CHOLMOD permutes them with the postorder it folds into Perm), so the
   * ordering is only renamed (Perm = I, ordering natural: CHOLMOD then factorises B as given) instead of
   * analysing B a second time */
  {
    int *Lp = L0->Perm;
    for (int k = 0; k < A->n; k++) Lp[k] = k;
    L0->ordering = CHOLMOD_NATURAL;
    ch->L = L0;
    L0 = NULL;
  }
  /* the input CHOLMOD factorises without a copy for a natural ordering */
  ch->stype = ch->L->is_super ? -1 : 1;
  ch->n = A->n;
  ch->nnz = A->nnz;
  ch->pattern_hash = pattern_hash(A);
  ch->cp_seen = A->colptr;
  ch->ri_seen = A->rowind;
  ch->stats.analyze_seconds = ab_fem_clock_() - t0;
  ch->stats.nnz_L = ch->c.lnz;
cleanup:
  if (ch) {
    cholmod_free_factor(&L0, &ch->c);
    if (st != AB_OK) chol_clear(ch);
  }
  return st;
}

ab_status ab_fem_chol_factor(ab_ctx *ctx, ab_fem_chol *ch, const ab_fem_matrix *A) {
  ab_status st = AB_OK;
  cholmod_sparse v;
  double t0;
  AB_CHECK(ch != NULL && A != NULL, AB_E_USAGE, "ab_fem_chol_factor: bad arguments");
  AB_CHECK(ch->L != NULL, AB_E_USAGE, "ab_fem_chol_factor: call ab_fem_chol_analyze first");
  AB_CHECK(
      A->n == ch->n && A->nnz == ch->nnz, AB_E_USAGE,
      "ab_fem_chol_factor: the matrix (%d x %d, %zu non-zeros) is not the pattern analysed (%d x %d, %zu non-zeros)",
      A->n, A->n, A->nnz, ch->n, ch->n, ch->nnz);
  if (A->colptr != ch->cp_seen || A->rowind != ch->ri_seen) {
    /* another matrix object: its pattern must be the one analysed (checked once per object) */
    AB_CHECK(pattern_hash(A) == ch->pattern_hash, AB_E_USAGE,
             "ab_fem_chol_factor: the matrix (%d x %d, %zu non-zeros) is not the pattern analysed", A->n, A->n, A->nnz);
    ch->cp_seen = A->colptr;
    ch->ri_seen = A->rowind;
  }
  t0 = ab_fem_clock_();
  ch->factored = 0;
  ch->failed_col = -1;
  for (size_t p = 0; p < A->nnz; p++) ch->B->val[ch->vmap[p]] = A->val[p];
  v = sym_view(ch->B, ch->stype);
  if (!cholmod_factorize(&v, ch->L, &ch->c) || ch->c.status < CHOLMOD_OK) {
    st = cholmod_failure(ctx, &ch->c, "the numeric factorisation");
    goto cleanup;
  }
  ch->stats.factor_seconds = ab_fem_clock_() - t0;
  ch->stats.nnz_L = ch->c.lnz;
  ch->stats.flops = ch->c.fl;
  ch->stats.supernodal = ch->L->is_super ? 1 : 0;
  if (ch->c.status == CHOLMOD_NOT_POSDEF || ch->L->minor < ch->L->n) {
    size_t k = ch->L->minor;
    ch->failed_col = k < (size_t)ch->n ? ch->perm[k] : (int)k;
    st = AB_ERR(
        ctx, AB_E_NOT_POSDEF,
        "matrix not positive definite: pivot %zu of %d fails at DOF %d (reduced numbering); check the constraints "
        "(an unsupported rigid-body motion), negative stiffness or mass, or the eigenvalue shift",
        k + 1, ch->n, ch->failed_col);
    goto cleanup;
  }
  ch->factored = 1;
cleanup:
  return st;
}

int ab_fem_chol_failed_column(const ab_fem_chol *ch) { return ch ? ch->failed_col : -1; }

ab_status ab_fem_chol_solve(ab_ctx *ctx, ab_fem_chol *ch, const double *b, double *x) {
  ab_status st = AB_OK;
  cholmod_dense B;
  const double *xs;
  AB_CHECK(ch != NULL && b != NULL && x != NULL, AB_E_USAGE, "ab_fem_chol_solve: bad arguments");
  AB_CHECK(ch->factored, AB_E_USAGE, "ab_fem_chol_solve: no valid factorisation (factor failed or was not called)");
  for (int k = 0; k < ch->n; k++) ch->pb[k] = b[ch->perm[k]];
  memset(&B, 0, sizeof B);
  B.nrow = (size_t)ch->n;
  B.ncol = 1;
  B.nzmax = (size_t)ch->n;
  B.d = (size_t)ch->n;
  B.x = ch->pb;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, ch->L, &B, NULL, &ch->X, NULL, &ch->Y, &ch->E, &ch->c)) {
    st = cholmod_failure(ctx, &ch->c, "the triangular solves");
    goto cleanup;
  }
  xs = ch->X->x;
  for (int k = 0; k < ch->n; k++) x[ch->perm[k]] = xs[k];
cleanup:
  return st;
}

void ab_fem_chol_get_stats(const ab_fem_chol *ch, ab_fem_chol_stats *stats) {
  if (!stats) return;
  if (!ch) {
    memset(stats, 0, sizeof *stats);
    return;
  }
  *stats = ch->stats;
}
