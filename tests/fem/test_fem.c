/* fem: DOF map, triplets, CSC matrices, lincomb, Matrix Market, CHOLMOD, UMFPACK, error paths.
 * SPDX-License-Identifier: GPL-2.0-or-later */

// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX declarations */
// clang-format on
#include <float.h>
#include <stdint.h>
#include <unistd.h>

#include "fem/ab_fem.h"

/* fixed-seed generator (splitmix64) for reproducible high-entropy inputs */
static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static double urand(void) {
  uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return (double)(z >> 11) / 9007199254740992.0;
}

/* the last error message recorded in ctx contains `needle` */
static int last_error_has(const ab_ctx *ctx, const char *needle) {
  int n = ab_ctx_error_count(ctx);
  const ab_err *e = n > 0 ? ab_ctx_error_get(ctx, n - 1) : NULL;
  if (!e) return 0;
  if (!strstr(e->msg, needle)) {
    printf("     message was: %s\n", e->msg);
    return 0;
  }
  return 1;
}

static double max_abs_diff(int n, const double *a, const double *b) {
  double d = 0;
  for (int i = 0; i < n; i++)
    if (fabs(a[i] - b[i]) > d) d = fabs(a[i] - b[i]);
  return d;
}

/* Fixed-free chain of n springs k: K = k * tridiag(-1, 2, -1) with K(n-1, n-1) = k. */
static ab_fem_matrix *spring_chain(ab_ctx *ctx, int n, double k, int fixed_free) {
  ab_fem_triplet *t = NULL;
  ab_fem_matrix *K = NULL;
  ab_fem_triplet_create(ctx, n, 0, &t);
  for (int e = 0; e < n; e++) { /* spring e joins node e-1 (ground when e = 0) and node e */
    int idx[2] = {e - 1, e};
    double ke[4] = {k, -k, -k, k};
    if (!fixed_free) idx[0] = e, idx[1] = e + 1 < n ? e + 1 : -1;
    ab_fem_triplet_add_block(ctx, t, 2, idx, ke);
  }
  ab_fem_matrix_from_triplet(ctx, t, &K);
  ab_fem_triplet_destroy(&t);
  return K;
}

static void test_dofmap(ab_ctx *ctx) {
  ab_fem_dofmap *m = NULL;
  double xr[3] = {1, 2, 3}, xf[5];
  ab_status st;
  AB_TEST_CHECK(ab_fem_dofmap_create(ctx, 5, &m) == AB_OK, "dofmap create");
  ab_fem_dofmap_fix(ctx, m, 0);
  ab_fem_dofmap_fix(ctx, m, 3);
  ab_fem_dofmap_fix(ctx, m, 3); /* fixing twice is harmless */
  st = ab_fem_dofmap_fix(ctx, m, 7);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "cannot fix DOF 7: outside 0..4"), "fix out of range");
  AB_TEST_CHECK(ab_fem_dofmap_finalize(ctx, m) == AB_OK, "finalize");
  AB_TEST_CHECK(ab_fem_dofmap_n_full(m) == 5 && ab_fem_dofmap_n_free(m) == 3, "n_full 5, n_free 3");
  AB_TEST_CHECK(ab_fem_dofmap_reduced(m, 0) == -1 && ab_fem_dofmap_reduced(m, 1) == 0 &&
                    ab_fem_dofmap_reduced(m, 2) == 1 && ab_fem_dofmap_reduced(m, 3) == -1 &&
                    ab_fem_dofmap_reduced(m, 4) == 2,
                "reduced numbering in increasing full order");
  AB_TEST_CHECK(ab_fem_dofmap_full(m, 0) == 1 && ab_fem_dofmap_full(m, 2) == 4 && ab_fem_dofmap_full(m, 3) == -1,
                "full index of reduced DOFs");
  ab_fem_dofmap_expand(m, xr, xf);
  AB_TEST_CHECK(xf[0] == 0 && xf[1] == 1 && xf[2] == 2 && xf[3] == 0 && xf[4] == 3, "expand puts zeros at fixed DOFs");
  st = ab_fem_dofmap_fix(ctx, m, 1);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "already finalized"), "fix after finalize");
  st = ab_fem_dofmap_finalize(ctx, m);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "already finalized"), "finalize twice");
  ab_fem_dofmap_destroy(&m);
  ab_fem_dofmap_destroy(&m);
  AB_TEST_CHECK(m == NULL, "destroy is NULL-safe");
  st = ab_fem_dofmap_create(ctx, -1, &m);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "DOF map size must be >= 0, got -1"), "negative size");
  ab_ctx_clear(ctx);
}

static void test_triplet_matrix(ab_ctx *ctx) {
  enum { N = 37, NT = 900 };
  ab_fem_triplet *t = NULL;
  ab_fem_matrix *A = NULL, *B = NULL;
  static double D[N * N], Dd[N * N];
  double x[N], y[N], yd[N];
  const int *cp, *ri;
  const double *v;
  int sorted = 1;
  ab_status st;
  memset(D, 0, sizeof D);
  ab_fem_triplet_create(ctx, N, 4, &t); /* small hint: exercises growth */
  for (int k = 0; k < NT; k++) {
    int i = (int)(urand() * N), j = (int)(urand() * N);
    double val = urand() - 0.5;
    ab_fem_triplet_add(ctx, t, i, j, val);
    D[j * N + i] += val; /* dense reference, column-major */
  }
  AB_TEST_CHECK(ab_fem_triplet_nnz(t) == NT && ab_fem_triplet_n(t) == N, "triplet counts");
  st = ab_fem_triplet_add(ctx, t, N, 0, 1.0);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "triplet entry (37, 0) outside the 37 x 37 matrix"),
                "triplet out of range");
  AB_TEST_CHECK(ab_fem_matrix_from_triplet(ctx, t, &A) == AB_OK, "compress");
  ab_fem_matrix_csc(A, &cp, &ri, &v);
  for (int c = 0; c < N; c++)
    for (int p = cp[c] + 1; p < cp[c + 1]; p++) sorted &= ri[p] > ri[p - 1];
  AB_TEST_CHECK(sorted, "rows strictly increasing in every column (duplicates summed)");
  AB_TEST_CHECK(ab_fem_matrix_nnz(A) < NT && cp[N] == (int)ab_fem_matrix_nnz(A), "duplicates merged");
  ab_fem_matrix_to_dense(A, Dd);
  /* summation order differs from the dense reference: a few ulps of the entry sums */
  AB_TEST_NEAR(max_abs_diff(N * N, Dd, D), 0.0, 1e-14, "to_dense equals the summed triplets");
  AB_TEST_NEAR(ab_fem_matrix_get(A, 3, 5), D[5 * N + 3], 1e-14, "get(3,5)");
  for (int i = 0; i < N; i++) x[i] = urand() - 0.5, y[i] = urand(), yd[i] = y[i];
  ab_fem_matrix_mult(A, 2.0, x, -0.5, y);
  for (int i = 0; i < N; i++) {
    double s = 0;
    for (int j = 0; j < N; j++) s += D[j * N + i] * x[j];
    yd[i] = 2.0 * s - 0.5 * yd[i];
  }
  AB_TEST_NEAR(max_abs_diff(N, y, yd), 0.0, 1e-13, "mult y = 2 A x - 0.5 y against dense");
  {
    double yt[N], ytd[N];
    for (int i = 0; i < N; i++) yt[i] = ytd[i] = urand();
    ab_fem_matrix_mult_transpose(A, -1.5, x, 2.0, yt);
    for (int i = 0; i < N; i++) {
      double s = 0;
      for (int j = 0; j < N; j++) s += D[i * N + j] * x[j];
      ytd[i] = -1.5 * s + 2.0 * ytd[i];
    }
    AB_TEST_NEAR(max_abs_diff(N, yt, ytd), 0.0, 1e-13, "mult_transpose y = -1.5 A^T x + 2 y against dense");
  }
  {
    double s = 0;
    for (int i = 0; i < N; i++)
      for (int j = 0; j < N; j++) s += x[i] * D[j * N + i] * yd[j];
    AB_TEST_NEAR(ab_fem_matrix_inner(A, x, yd), s, 1e-12, "inner x^T A y against dense");
  }
  /* symmetric part: A + A^T is symmetric to rounding, A - A^T skew */
  {
    ab_fem_triplet *ts = NULL;
    ab_fem_matrix *S = NULL, *W = NULL;
    ab_fem_triplet_create(ctx, N, 0, &ts);
    for (int c = 0; c < N; c++)
      for (int p = cp[c]; p < cp[c + 1]; p++) {
        ab_fem_triplet_add(ctx, ts, ri[p], c, v[p]);
        ab_fem_triplet_add(ctx, ts, c, ri[p], v[p]);
      }
    ab_fem_matrix_from_triplet(ctx, ts, &S);
    ab_fem_triplet_reset(ts);
    for (int c = 0; c < N; c++)
      for (int p = cp[c]; p < cp[c + 1]; p++) {
        ab_fem_triplet_add(ctx, ts, ri[p], c, v[p]);
        ab_fem_triplet_add(ctx, ts, c, ri[p], -v[p]);
      }
    ab_fem_matrix_from_triplet(ctx, ts, &W);
    AB_TEST_CHECK(ab_fem_matrix_symmetry(S, 1) == 0.0, "A + A^T exactly symmetric (got %g)",
                  ab_fem_matrix_symmetry(S, 1));
    AB_TEST_CHECK(ab_fem_matrix_symmetry(W, -1) == 0.0, "A - A^T exactly skew");
    /* asymmetry of the random A: max |A - A^T| / max |A| computed densely */
    {
      double dmax = 0, amax = 0;
      for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
          if (fabs(Dd[j * N + i] - Dd[i * N + j]) > dmax) dmax = fabs(Dd[j * N + i] - Dd[i * N + j]);
          if (fabs(Dd[j * N + i]) > amax) amax = fabs(Dd[j * N + i]);
        }
      AB_TEST_NEAR(ab_fem_matrix_symmetry(A, 1), dmax / amax, 1e-15, "symmetry measure of a general matrix");
      AB_TEST_NEAR(ab_fem_matrix_max_abs(A), amax, 0.0, "max_abs");
    }
    ab_fem_matrix_destroy(&S);
    ab_fem_matrix_destroy(&W);
    ab_fem_triplet_destroy(&ts);
  }
  /* copy and scale */
  AB_TEST_CHECK(ab_fem_matrix_copy(ctx, A, &B) == AB_OK, "copy");
  ab_fem_matrix_scale(B, -3.0);
  AB_TEST_NEAR(ab_fem_matrix_get(B, 3, 5), -3.0 * ab_fem_matrix_get(A, 3, 5), 1e-15, "scale by -3");
  AB_TEST_CHECK(ab_fem_matrix_n(B) == N && ab_fem_matrix_nnz(B) == ab_fem_matrix_nnz(A), "copy has same shape");
  ab_fem_matrix_destroy(&B);
  /* copy without exact zeros: same values, fewer entries, diagonal kept */
  {
    ab_fem_triplet *tz = NULL;
    ab_fem_matrix *Z = NULL, *C = NULL;
    int idx[3] = {0, 1, 2};
    double blk[9] = {0, 1, 0, 1, 2, 0, 0, 0, 3};
    ab_fem_triplet_create(ctx, 3, 0, &tz);
    ab_fem_triplet_add_block(ctx, tz, 3, idx, blk);
    ab_fem_matrix_from_triplet(ctx, tz, &Z);
    AB_TEST_CHECK(
        ab_fem_matrix_copy_nonzero(ctx, Z, &C) == AB_OK && ab_fem_matrix_nnz(Z) == 9 && ab_fem_matrix_nnz(C) == 5,
        "copy_nonzero keeps 2 off-diagonal and 3 diagonal entries of 9 (got %zu)", C ? ab_fem_matrix_nnz(C) : 0);
    if (C) {
      int same = 1;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) same &= ab_fem_matrix_get(C, i, j) == ab_fem_matrix_get(Z, i, j);
      AB_TEST_CHECK(same, "copy_nonzero has the same values");
    }
    ab_fem_matrix_destroy(&Z);
    ab_fem_matrix_destroy(&C);
    ab_fem_triplet_destroy(&tz);
  }
  /* copies on one shared pattern: union of the non-zeros; values kept; a lincomb over them shares the
   * pattern and equals (bitwise) the lincomb over separate copies (same sums, plus exact zero terms) */
  {
    ab_fem_triplet *t1 = NULL, *t2 = NULL;
    ab_fem_matrix *Z1 = NULL, *Z2 = NULL, *U[2] = {NULL, NULL}, *S1 = NULL, *S2 = NULL;
    ab_fem_lincomb *lu = NULL, *ls = NULL;
    int idx[3] = {0, 1, 2};
    double b1[9] = {0, 1, 0, 1, 2, 0, 0, 0, 3}, b2[9] = {4, 0, 0.5, 0, 0, 0, 0.5, 0, 0};
    double cc[2] = {0.3, -1.7};
    ab_fem_triplet_create(ctx, 3, 0, &t1);
    ab_fem_triplet_create(ctx, 3, 0, &t2);
    ab_fem_triplet_add_block(ctx, t1, 3, idx, b1);
    ab_fem_triplet_add_block(ctx, t2, 3, idx, b2);
    ab_fem_matrix_from_triplet(ctx, t1, &Z1);
    ab_fem_matrix_from_triplet(ctx, t2, &Z2);
    st = ab_fem_matrix_copy_nonzero_union(ctx, 2, (const ab_fem_matrix *const[2]){Z1, Z2}, U);
    /* union of {(0,1), (1,0), diagonal} and {(0,2), (2,0), diagonal}: 3 + 4 = 7 entries */
    AB_TEST_CHECK(st == AB_OK && ab_fem_matrix_nnz(U[0]) == 7 && ab_fem_matrix_nnz(U[1]) == 7,
                  "copy_nonzero_union: 7 entries in the union (got %zu)", U[0] ? ab_fem_matrix_nnz(U[0]) : 0);
    if (st == AB_OK) {
      const int *cp0, *cp1, *ri0, *ri1;
      int same = 1;
      ab_fem_matrix_csc(U[0], &cp0, &ri0, NULL);
      ab_fem_matrix_csc(U[1], &cp1, &ri1, NULL);
      AB_TEST_CHECK(cp0 == cp1 && ri0 == ri1, "copy_nonzero_union: one shared pattern");
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
          same &= ab_fem_matrix_get(U[0], i, j) == ab_fem_matrix_get(Z1, i, j) &&
                  ab_fem_matrix_get(U[1], i, j) == ab_fem_matrix_get(Z2, i, j);
      AB_TEST_CHECK(same, "copy_nonzero_union keeps every value");
      ab_fem_matrix_copy_nonzero(ctx, Z1, &S1);
      ab_fem_matrix_copy_nonzero(ctx, Z2, &S2);
      ab_fem_lincomb_create(ctx, 2, (const ab_fem_matrix *const[2]){U[0], U[1]}, &lu);
      ab_fem_lincomb_create(ctx, 2, (const ab_fem_matrix *const[2]){S1, S2}, &ls);
      if (lu && ls) {
        const ab_fem_matrix *ou = ab_fem_lincomb_eval(lu, cc), *os = ab_fem_lincomb_eval(ls, cc);
        const int *cpo;
        int eq = ab_fem_matrix_nnz(ou) == ab_fem_matrix_nnz(os);
        ab_fem_matrix_csc(ou, &cpo, NULL, NULL);
        AB_TEST_CHECK(cpo == cp0, "lincomb over shared-pattern terms shares their pattern");
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) {
            double d = cc[0] * ab_fem_matrix_get(Z1, i, j) + cc[1] * ab_fem_matrix_get(Z2, i, j);
            eq &= ab_fem_matrix_get(ou, i, j) == ab_fem_matrix_get(os, i, j) && ab_fem_matrix_get(ou, i, j) == d;
          }
        AB_TEST_CHECK(eq, "lincomb on the shared pattern = lincomb on separate copies = dense sum (bitwise)");
      }
    }
    ab_fem_lincomb_destroy(&lu);
    ab_fem_lincomb_destroy(&ls);
    ab_fem_matrix_destroy(&U[1]);
    ab_fem_matrix_destroy(&U[0]);
    /* different patterns (the merging path): Z1 with {(1,2) = 5, (2,1) = 5, (0,0) = 0 kept as a diagonal} */
    {
      ab_fem_triplet *t3 = NULL;
      ab_fem_matrix *Z3 = NULL;
      ab_fem_triplet_create(ctx, 3, 0, &t3);
      ab_fem_triplet_add(ctx, t3, 1, 2, 5.0);
      ab_fem_triplet_add(ctx, t3, 2, 1, 5.0);
      ab_fem_triplet_add(ctx, t3, 0, 0, 0.0);
      ab_fem_matrix_from_triplet(ctx, t3, &Z3);
      st = ab_fem_matrix_copy_nonzero_union(ctx, 2, (const ab_fem_matrix *const[2]){Z1, Z3}, U);
      /* {(0,1), (1,0), diagonal} + {(1,2), (2,1), (0,0)}: 3 + 2 + 2 = 7 */
      AB_TEST_CHECK(st == AB_OK && ab_fem_matrix_nnz(U[0]) == 7,
                    "copy_nonzero_union of different patterns: 7 entries (got %zu)",
                    U[0] ? ab_fem_matrix_nnz(U[0]) : 0);
      if (st == AB_OK) {
        int same = 1;
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++)
            same &= ab_fem_matrix_get(U[0], i, j) == ab_fem_matrix_get(Z1, i, j) &&
                    ab_fem_matrix_get(U[1], i, j) == ab_fem_matrix_get(Z3, i, j);
        AB_TEST_CHECK(same, "copy_nonzero_union of different patterns keeps every value");
      }
      ab_fem_matrix_destroy(&U[1]);
      ab_fem_matrix_destroy(&U[0]);
      ab_fem_matrix_destroy(&Z3);
      ab_fem_triplet_destroy(&t3);
    }
    ab_fem_matrix_destroy(&S1);
    ab_fem_matrix_destroy(&S2);
    ab_fem_matrix_destroy(&Z1);
    ab_fem_matrix_destroy(&Z2);
    ab_fem_triplet_destroy(&t1);
    ab_fem_triplet_destroy(&t2);
  }
  /* from_csc input checks */
  {
    int bcp[3] = {0, 2, 3}, bri[3] = {1, 0, 1};
    double bv[3] = {1, 2, 3};
    st = ab_fem_matrix_from_csc(ctx, 2, bcp, bri, bv, &B);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "strictly increasing in each column (column 0, row 0)"),
                  "unsorted CSC rejected");
    bri[0] = 0, bri[1] = 1;
    AB_TEST_CHECK(ab_fem_matrix_from_csc(ctx, 2, bcp, bri, bv, &B) == AB_OK && ab_fem_matrix_get(B, 1, 0) == 2.0,
                  "from_csc copies");
    ab_fem_matrix_destroy(&B);
    bri[2] = 5;
    st = ab_fem_matrix_from_csc(ctx, 2, bcp, bri, bv, &B);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "row index 5 in column 1 outside 0..1"),
                  "CSC row out of range");
  }
  /* from_csc_take: the values are adopted (a longer block is trimmed); on failure the caller keeps them */
  {
    int bcp[3] = {0, 2, 3}, bri[3] = {1, 0, 1};
    double *bv = ab_calloc(ctx, 8, sizeof *bv);
    bv[0] = 1, bv[1] = 2, bv[2] = 3;
    st = ab_fem_matrix_from_csc_take(ctx, 2, bcp, bri, &bv, &B);
    AB_TEST_CHECK(st == AB_E_USAGE && bv != NULL && B == NULL &&
                      last_error_has(ctx, "strictly increasing in each column (column 0, row 0)"),
                  "from_csc_take: unsorted CSC rejected, the caller keeps the values");
    bri[0] = 0, bri[1] = 1;
    ab_ctx_set_alloc_fail(ctx, 1, 0);
    st = ab_fem_matrix_from_csc_take(ctx, 2, bcp, bri, &bv, &B);
    ab_ctx_set_alloc_fail(ctx, 0, 0);
    AB_TEST_CHECK(st == AB_E_NOMEM && bv != NULL && B == NULL && last_error_has(ctx, "out of memory"),
                  "from_csc_take: allocation failure, the caller keeps the values");
    st = ab_fem_matrix_from_csc_take(ctx, 2, bcp, bri, &bv, &B);
    AB_TEST_CHECK(st == AB_OK && bv == NULL && ab_fem_matrix_nnz(B) == 3 && ab_fem_matrix_get(B, 1, 0) == 2.0 &&
                      ab_fem_matrix_get(B, 1, 1) == 3.0 && ab_fem_matrix_get(B, 0, 0) == 1.0,
                  "from_csc_take adopts the values");
    ab_fem_matrix_destroy(&B);
    ab_free(bv);
  }
  /* block scatter with eliminated DOFs */
  {
    int idx[3] = {2, -1, 0};
    double blk[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    ab_fem_triplet_reset(t);
    ab_fem_triplet_add_block(ctx, t, 3, idx, blk);
    AB_TEST_CHECK(ab_fem_triplet_nnz(t) == 4, "block with one eliminated DOF gives 2x2 entries");
    ab_fem_matrix_destroy(&B);
    ab_fem_matrix_from_triplet(ctx, t, &B);
    AB_TEST_CHECK(ab_fem_matrix_get(B, 2, 2) == 1 && ab_fem_matrix_get(B, 2, 0) == 3 &&
                      ab_fem_matrix_get(B, 0, 2) == 7 && ab_fem_matrix_get(B, 0, 0) == 9,
                  "block entries at the right places");
    idx[1] = 99;
    st = ab_fem_triplet_add_block(ctx, t, 3, idx, blk);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "block index 99 (entry 1) outside"),
                  "block index out of range");
    ab_fem_matrix_destroy(&B);
  }
  ab_fem_matrix_destroy(&A);
  ab_fem_triplet_destroy(&t);
  ab_ctx_clear(ctx);
}

static void test_lincomb(ab_ctx *ctx) {
  enum { N = 25 };
  ab_fem_matrix *A[3] = {NULL, NULL, NULL};
  ab_fem_lincomb *lc = NULL;
  static double Dk[3][N * N], Dout[N * N];
  for (int k = 0; k < 3; k++) {
    ab_fem_triplet *t = NULL;
    ab_fem_triplet_create(ctx, N, 0, &t);
    for (int e = 0; e < 60; e++) ab_fem_triplet_add(ctx, t, (int)(urand() * N), (int)(urand() * N), urand() - 0.5);
    ab_fem_matrix_from_triplet(ctx, t, &A[k]);
    ab_fem_matrix_to_dense(A[k], Dk[k]);
    ab_fem_triplet_destroy(&t);
  }
  AB_TEST_CHECK(ab_fem_lincomb_create(ctx, 3, (const ab_fem_matrix *const *)A, &lc) == AB_OK, "lincomb create");
  for (int trial = 0; trial < 2; trial++) {
    double c[3] = {1.5, -2.0, 0.25};
    const ab_fem_matrix *out;
    double maxd = 0;
    if (trial) c[0] = 0.0, c[1] = 7.0, c[2] = -1.0;
    out = ab_fem_lincomb_eval(lc, c);
    ab_fem_matrix_to_dense(out, Dout);
    for (int i = 0; i < N * N; i++) {
      double ref = c[0] * Dk[0][i] + c[1] * Dk[1][i] + c[2] * Dk[2][i];
      if (fabs(Dout[i] - ref) > maxd) maxd = fabs(Dout[i] - ref);
    }
    /* three products and two additions per entry: a few ulps */
    AB_TEST_NEAR(maxd, 0.0, 1e-14, "lincomb equals the dense sum");
  }
  ab_fem_lincomb_destroy(&lc);
  {
    ab_fem_matrix *S = spring_chain(ctx, 4, 1.0, 1);
    const ab_fem_matrix *two[2] = {A[0], S};
    ab_status st = ab_fem_lincomb_create(ctx, 2, two, &lc);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "term 0 is 25 x 25, term 1 is 4 x 4"),
                  "lincomb size mismatch");
    ab_fem_matrix_destroy(&S);
  }
  for (int k = 0; k < 3; k++) ab_fem_matrix_destroy(&A[k]);
  ab_ctx_clear(ctx);
}

static void test_matrix_market(ab_ctx *ctx) {
  ab_fem_matrix *A = spring_chain(ctx, 12, 3.25e7, 1);
  char path[256];
  FILE *fp;
  char line[512];
  int n1 = 0, n2 = 0, hdr = 0, ncomment = 0, nread = 0, ok = 1;
  long nnz = 0;
  snprintf(path, sizeof path, "test_fem_mm_%d.mtx", (int)getpid());
  ab_fem_matrix_scale(A, 1.0 / 3.0); /* non-representable decimals: %.17g must round-trip */
  AB_TEST_CHECK(ab_fem_matrix_write_mm(ctx, A, path, "spring chain\nsecond line") == AB_OK, "write mm");
  fp = fopen(path, "r");
  AB_TEST_CHECK(fp != NULL, "mm file exists");
  if (fp) {
    while (fgets(line, sizeof line, fp)) {
      if (!hdr) {
        hdr = strcmp(line, "%%MatrixMarket matrix coordinate real general\n") == 0;
        if (!hdr) break;
        continue;
      }
      if (line[0] == '%') {
        ncomment++;
        continue;
      }
      if (!n1) {
        if (sscanf(line, "%d %d %ld", &n1, &n2, &nnz) != 3) ok = 0;
        continue;
      }
      {
        int i, j;
        double x;
        if (sscanf(line, "%d %d %lg", &i, &j, &x) != 3 || x != ab_fem_matrix_get(A, i - 1, j - 1)) ok = 0;
        nread++;
      }
    }
    fclose(fp);
  }
  AB_TEST_CHECK(hdr, "Matrix Market banner");
  AB_TEST_CHECK(ncomment == 2, "two comment lines (got %d)", ncomment);
  AB_TEST_CHECK(n1 == 12 && n2 == 12 && nnz == (long)ab_fem_matrix_nnz(A) && nread == nnz, "size line and entry count");
  AB_TEST_CHECK(ok, "every entry read back bit-exact");
  remove(path);
  /* atomic: a failed commit leaves no file */
  ab_ctx_set_write_fail(ctx, 1);
  AB_TEST_CHECK(ab_fem_matrix_write_mm(ctx, A, path, NULL) == AB_E_IO && access(path, F_OK) != 0 &&
                    last_error_has(ctx, "no space left on device"),
                "failed write leaves nothing behind");
  AB_TEST_CHECK(ab_fem_matrix_write_mm(ctx, A, "/nonexistent-dir/x.mtx", NULL) == AB_E_IO &&
                    last_error_has(ctx, "cannot create a file next to /nonexistent-dir/x.mtx"),
                "unwritable directory");
  ab_fem_matrix_destroy(&A);
  ab_ctx_clear(ctx);
}

static void test_chol(ab_ctx *ctx) {
  enum { N = 50 };
  const double k = 2.0e5, F = 150.0;
  ab_fem_matrix *K = spring_chain(ctx, N, k, 1);
  ab_fem_chol *ch = NULL;
  ab_fem_chol_stats s1, s2;
  double b[N], x[N], xref[N];
  ab_status st;
  AB_TEST_CHECK(ab_fem_chol_create(ctx, &ch) == AB_OK, "chol create");
  st = ab_fem_chol_factor(ctx, ch, K);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "call ab_fem_chol_analyze first"), "factor before analyze");
  AB_TEST_CHECK(ab_fem_chol_analyze(ctx, ch, K) == AB_OK, "analyze");
  st = ab_fem_chol_solve(ctx, ch, b, x);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "no valid factorisation"), "solve before factor");
  AB_TEST_CHECK(ab_fem_chol_factor(ctx, ch, K) == AB_OK, "factor spring chain");
  /* tip load F on a fixed-free chain of springs k: u_i = F (i + 1) / k (series springs, Hooke) */
  for (int i = 0; i < N; i++) b[i] = i == N - 1 ? F : 0.0, xref[i] = F * (i + 1) / k;
  AB_TEST_CHECK(ab_fem_chol_solve(ctx, ch, b, x) == AB_OK, "solve");
  /* condition number of the chain ~ (4N/pi)^2 ~ 4e3: relative error well below 1e-12 */
  AB_TEST_NEAR(max_abs_diff(N, x, xref) / xref[N - 1], 0.0, 1e-12, "tip-loaded chain u_i = F (i+1)/k");
  ab_fem_chol_get_stats(ch, &s1);
  AB_TEST_CHECK(s1.nnz_L >= N && s1.nnz_L <= 2 * N, "tridiagonal factor has ~2N non-zeros (got %g)", s1.nnz_L);
  /* refactor with new values, same pattern, without re-analysis; solve in place (aliasing) */
  ab_fem_matrix_scale(K, 4.0);
  AB_TEST_CHECK(ab_fem_chol_factor(ctx, ch, K) == AB_OK, "refactor");
  memcpy(x, b, sizeof x);
  ab_fem_chol_solve(ctx, ch, x, x);
  for (int i = 0; i < N; i++) xref[i] /= 4.0;
  AB_TEST_NEAR(max_abs_diff(N, x, xref) / xref[N - 1], 0.0, 1e-12, "refactored stiffer chain, aliased solve");
  ab_fem_chol_get_stats(ch, &s2);
  AB_TEST_CHECK(s2.analyze_seconds == s1.analyze_seconds, "refactor did not re-analyse");
  /* a negative spring on the diagonal: not positive definite, failing DOF reported */
  {
    ab_fem_triplet *t = NULL;
    ab_fem_matrix *D = NULL;
    ab_fem_triplet_create(ctx, 10, 0, &t);
    for (int i = 0; i < 10; i++) ab_fem_triplet_add(ctx, t, i, i, i == 6 ? -1.0 : 1.0 + i);
    ab_fem_matrix_from_triplet(ctx, t, &D);
    ab_fem_chol_analyze(ctx, ch, D);
    st = ab_fem_chol_factor(ctx, ch, D);
    AB_TEST_CHECK(st == AB_E_NOT_POSDEF && ab_fem_chol_failed_column(ch) == 6, "diagonal -1 at DOF 6: failed column %d",
                  ab_fem_chol_failed_column(ch));
    AB_TEST_CHECK(last_error_has(ctx, "not positive definite: pivot") &&
                      last_error_has(ctx, "at DOF 6 (reduced numbering)") &&
                      last_error_has(ctx, "check the constraints"),
                  "actionable NOT_POSDEF message");
    st = ab_fem_chol_solve(ctx, ch, b, x);
    AB_TEST_CHECK(st == AB_E_USAGE, "no solve after a failed factorisation");
    /* an indefinite matrix with non-zero pivots (LDL' would accept it; LL' must not) */
    {
      ab_fem_matrix *T = NULL;
      ab_fem_triplet_reset(t);
      ab_fem_triplet_add(ctx, t, 0, 0, 1.0);
      ab_fem_triplet_add(ctx, t, 1, 0, 2.0);
      ab_fem_triplet_add(ctx, t, 0, 1, 2.0);
      ab_fem_triplet_add(ctx, t, 1, 1, 1.0);
      ab_fem_matrix_from_triplet(ctx, t, &T);
      ab_fem_chol_analyze(ctx, ch, T);
      AB_TEST_CHECK(ab_fem_chol_factor(ctx, ch, T) == AB_E_NOT_POSDEF, "[[1 2][2 1]] (eigenvalues 3, -1) rejected");
      ab_fem_matrix_destroy(&T);
    }
    /* pattern mismatch: other size, and same size and count but other rows */
    st = ab_fem_chol_factor(ctx, ch, K);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "is not the pattern analysed"), "pattern mismatch detected");
    {
      ab_fem_matrix *P1 = NULL, *P2 = NULL;
      int cp[4] = {0, 2, 3, 4}, r1[4] = {0, 1, 1, 2}, r2[4] = {0, 2, 1, 2};
      double v4[4] = {2, 0, 2, 2};
      ab_fem_matrix_from_csc(ctx, 3, cp, r1, v4, &P1);
      ab_fem_matrix_from_csc(ctx, 3, cp, r2, v4, &P2);
      ab_fem_chol_analyze(ctx, ch, P1);
      AB_TEST_CHECK(ab_fem_chol_factor(ctx, ch, P1) == AB_OK, "factor the analysed 3 x 3 pattern");
      st = ab_fem_chol_factor(ctx, ch, P2);
      AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "is not the pattern analysed"),
                    "same size and non-zero count, other rows: mismatch detected");
      ab_fem_matrix_destroy(&P1);
      ab_fem_matrix_destroy(&P2);
    }
    ab_fem_matrix_destroy(&D);
    ab_fem_triplet_destroy(&t);
  }
  ab_fem_chol_destroy(&ch);
  ab_fem_chol_destroy(&ch);
  ab_fem_matrix_destroy(&K);
  ab_ctx_clear(ctx);
}

/* dense random SPD A = B B^T / n + I: CHOLMOD picks the supernodal method */
static void test_chol_supernodal(ab_ctx *ctx) {
  enum { N = 300 };
  static double B[N * N], A[N * N];
  ab_fem_triplet *t = NULL;
  ab_fem_matrix *S = NULL;
  ab_fem_chol *ch = NULL;
  ab_fem_chol_stats stt;
  static double b[N], x[N], r[N];
  double bn = 0, rn = 0;
  for (int i = 0; i < N * N; i++) B[i] = urand() - 0.5;
  ab_fem_triplet_create(ctx, N, (size_t)N * N, &t);
  for (int j = 0; j < N; j++)
    for (int i = 0; i < N; i++) {
      double s = 0;
      for (int l = 0; l < N; l++) s += B[l * N + i] * B[l * N + j];
      A[j * N + i] = s / N + (i == j);
      ab_fem_triplet_add(ctx, t, i, j, A[j * N + i]);
    }
  ab_fem_matrix_from_triplet(ctx, t, &S);
  ab_fem_chol_create(ctx, &ch);
  AB_TEST_CHECK(ab_fem_chol_analyze(ctx, ch, S) == AB_OK && ab_fem_chol_factor(ctx, ch, S) == AB_OK,
                "dense SPD factor");
  ab_fem_chol_get_stats(ch, &stt);
  AB_TEST_CHECK(stt.supernodal == 1, "supernodal method chosen for a dense matrix");
  for (int i = 0; i < N; i++) b[i] = urand() - 0.5, bn = fmax(bn, fabs(b[i]));
  ab_fem_chol_solve(ctx, ch, b, x);
  memcpy(r, b, sizeof r);
  ab_fem_matrix_mult(S, 1.0, x, -1.0, r);
  for (int i = 0; i < N; i++) rn = fmax(rn, fabs(r[i]));
  /* backward-stable Cholesky: residual ~ n eps ||A|| ||x|| (Higham, Accuracy and Stability, thm 10.4) */
  AB_TEST_NEAR(rn / bn, 0.0, 1e-12, "supernodal solve residual");
  /* shift into indefiniteness: A - 10 I has negative eigenvalues (lambda_min(A) < 2 for this B) */
  {
    ab_fem_matrix *Sh = NULL;
    ab_fem_matrix_copy(ctx, S, &Sh);
    ab_fem_triplet_reset(t);
    for (int i = 0; i < N; i++) ab_fem_triplet_add(ctx, t, i, i, -10.0);
    {
      ab_fem_matrix *I10 = NULL;
      const ab_fem_matrix *terms[2];
      ab_fem_lincomb *lc = NULL;
      double c1[2] = {1.0, 1.0}, c2[2] = {1.0, 0.0};
      ab_fem_matrix_from_triplet(ctx, t, &I10);
      terms[0] = S;
      terms[1] = I10;
      ab_fem_lincomb_create(ctx, 2, terms, &lc);
      ab_fem_chol_analyze(ctx, ch, ab_fem_lincomb_eval(lc, c1));
      AB_TEST_CHECK(ab_fem_chol_factor(ctx, ch, ab_fem_lincomb_eval(lc, c1)) == AB_E_NOT_POSDEF,
                    "supernodal: indefinite rejected");
      AB_TEST_CHECK(ab_fem_chol_failed_column(ch) >= 0 && ab_fem_chol_failed_column(ch) < N,
                    "failed column in range (%d)", ab_fem_chol_failed_column(ch));
      /* after a failure the same object refactors a good matrix (the shift-retry path of modal) */
      AB_TEST_CHECK(ab_fem_chol_factor(ctx, ch, ab_fem_lincomb_eval(lc, c2)) == AB_OK, "refactor after failure");
      ab_fem_chol_solve(ctx, ch, b, x);
      memcpy(r, b, sizeof r);
      ab_fem_matrix_mult(S, 1.0, x, -1.0, r);
      rn = 0;
      for (int i = 0; i < N; i++) rn = fmax(rn, fabs(r[i]));
      AB_TEST_NEAR(rn / bn, 0.0, 1e-12, "solve residual after refactor");
      ab_fem_lincomb_destroy(&lc);
      ab_fem_matrix_destroy(&I10);
    }
    ab_fem_matrix_destroy(&Sh);
  }
  ab_fem_chol_destroy(&ch);
  ab_fem_matrix_destroy(&S);
  ab_fem_triplet_destroy(&t);
  ab_ctx_clear(ctx);
}

static void test_lu(ab_ctx *ctx) {
  /* 1-D convection-diffusion, central differences: -u'' + P u' = 1 on (0,1), u(0) = u(1) = 0,
   * h = 1/(N+1). The discrete solution is known in closed form:
   * u_i = (x_i - (r^i - 1)/(r^(N+1) - 1)) / P with r = (1 + Ph/2)/(1 - Ph/2) (difference equation,
   * e.g. Morton & Mayers, Numerical Solution of PDEs, sec. 2.13). */
  enum { N = 40 };
  const double P = 10.0, h = 1.0 / (N + 1);
  ab_fem_triplet *t = NULL;
  ab_fem_matrix *A = NULL;
  ab_fem_lu *lu = NULL;
  double b[N], x[N], xref[N], y[N], r[N];
  double rr = (1 + P * h / 2) / (1 - P * h / 2);
  ab_status st;
  ab_fem_triplet_create(ctx, N, 0, &t);
  for (int i = 0; i < N; i++) {
    ab_fem_triplet_add(ctx, t, i, i, 2.0 / (h * h));
    if (i > 0) ab_fem_triplet_add(ctx, t, i, i - 1, -1.0 / (h * h) - P / (2 * h));
    if (i < N - 1) ab_fem_triplet_add(ctx, t, i, i + 1, -1.0 / (h * h) + P / (2 * h));
    b[i] = 1.0;
    xref[i] = ((i + 1) * h - (pow(rr, i + 1) - 1) / (pow(rr, N + 1) - 1)) / P;
  }
  ab_fem_matrix_from_triplet(ctx, t, &A);
  AB_TEST_CHECK(ab_fem_matrix_symmetry(A, 1) > 0.1, "the system is unsymmetric");
  ab_fem_lu_create(ctx, &lu);
  st = ab_fem_lu_factor(ctx, lu, A);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "call ab_fem_lu_analyze first"), "LU factor before analyze");
  AB_TEST_CHECK(ab_fem_lu_analyze(ctx, lu, A) == AB_OK && ab_fem_lu_factor(ctx, lu, A) == AB_OK, "LU analyze + factor");
  AB_TEST_CHECK(ab_fem_lu_solve(ctx, lu, b, x, 0) == AB_OK, "LU solve");
  /* condition ~ 4/(pi h)^2 ~ 700: error a few hundred ulps of max u ~ 0.08 at most */
  AB_TEST_NEAR(max_abs_diff(N, x, xref), 0.0, 1e-13, "convection-diffusion difference solution");
  /* transpose solve: A^T y = b, check residual */
  ab_fem_lu_solve(ctx, lu, b, y, 1);
  for (int i = 0; i < N; i++) r[i] = -b[i];
  {
    const int *cp, *ri;
    const double *v;
    ab_fem_matrix_csc(A, &cp, &ri, &v);
    for (int c = 0; c < N; c++)
      for (int p = cp[c]; p < cp[c + 1]; p++) r[c] += v[p] * y[ri[p]];
  }
  AB_TEST_NEAR(max_abs_diff(N, r, (double[N]){0}), 0.0, 1e-10, "A^T y = b residual (||A|| ~ 3e3)");
  /* singular: a zero column */
  {
    ab_fem_matrix *Z = NULL;
    ab_fem_triplet_reset(t);
    ab_fem_triplet_add(ctx, t, 0, 0, 1.0);
    ab_fem_triplet_add(ctx, t, 1, 0, 1.0);
    ab_fem_triplet_add(ctx, t, 0, 1, 2.0);
    ab_fem_triplet_add(ctx, t, 1, 1, 2.0);
    ab_fem_matrix_from_triplet(ctx, t, &Z);
    ab_fem_lu_analyze(ctx, lu, Z);
    st = ab_fem_lu_factor(ctx, lu, Z);
    AB_TEST_CHECK(st == AB_E_SINGULAR && last_error_has(ctx, "matrix singular (UMFPACK found a zero pivot"),
                  "singular matrix reported");
    st = ab_fem_lu_solve(ctx, lu, b, x, 0);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "no valid factorisation"),
                  "no solve after a singular factor");
    st = ab_fem_lu_factor(ctx, lu, A);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "is not the pattern analysed"), "LU pattern mismatch");
    {
      ab_fem_matrix *Z2 = NULL;
      int cp2[3] = {0, 1, 3}, ri2[3] = {1, 0, 1};
      double v2[3] = {1, 2, 3};
      ab_fem_matrix_from_csc(ctx, 2, cp2, ri2, v2, &Z2);
      ab_fem_lu_analyze(ctx, lu, Z2);
      AB_TEST_CHECK(ab_fem_lu_factor(ctx, lu, Z2) == AB_OK, "factor the analysed 2 x 2 pattern");
      ri2[0] = 0; /* same size and count, other rows: (0,0), (0,1), (1,1) */
      ab_fem_matrix_destroy(&Z);
      ab_fem_matrix_from_csc(ctx, 2, cp2, ri2, v2, &Z);
      st = ab_fem_lu_factor(ctx, lu, Z);
      AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "is not the pattern analysed"),
                    "LU: same size and count, other rows: mismatch detected");
      ab_fem_matrix_destroy(&Z2);
    }
    ab_fem_matrix_destroy(&Z);
  }
  ab_fem_lu_destroy(&lu);
  ab_fem_lu_destroy(&lu);
  ab_fem_matrix_destroy(&A);
  ab_fem_triplet_destroy(&t);
  ab_ctx_clear(ctx);
}

/* Argument checks: each refused call with its message. */
static void test_argument_errors(ab_ctx *ctx) {
  ab_fem_triplet *t = NULL, *t2 = NULL;
  ab_fem_matrix *A = NULL, *B = NULL;
  ab_fem_lincomb *lc = NULL;
  ab_fem_dofmap *m = NULL;
  double b[2] = {1, 2}, x[2], blk[4] = {1, 0, 0, 1};
  int cp_bad0[3] = {1, 1, 2}, cp_dec[3] = {0, 2, 1}, ri[2] = {0, 1};
  double v[2] = {1, 1};
  struct {
    ab_status st;
    const char *msg;
  } c[40];
  int nc = 0;
#define EXPECT(call, text) (c[nc].st = (call), c[nc].msg = (text), nc++)
  ab_fem_triplet_create(ctx, 2, 0, &t);
  ab_fem_triplet_add_block(ctx, t, 2, (int[2]){0, 1}, blk);
  ab_fem_matrix_from_triplet(ctx, t, &A);
  EXPECT(ab_fem_dofmap_create(ctx, 3, NULL), "ab_fem_dofmap_create: map is NULL");
  EXPECT(ab_fem_dofmap_fix(ctx, NULL, 0), "ab_fem_dofmap_fix: map is NULL");
  EXPECT(ab_fem_dofmap_finalize(ctx, NULL), "ab_fem_dofmap_finalize: map is NULL");
  EXPECT(ab_fem_triplet_create(ctx, 3, 0, NULL), "ab_fem_triplet_create: t is NULL");
  EXPECT(ab_fem_triplet_create(ctx, -2, 0, &t2), "triplet matrix size must be >= 0, got -2");
  EXPECT(ab_fem_triplet_add(ctx, NULL, 0, 0, 1.0), "ab_fem_triplet_add: t is NULL");
  EXPECT(ab_fem_triplet_add_block(ctx, t, 2, NULL, blk), "ab_fem_triplet_add_block: bad arguments");
  EXPECT(ab_fem_matrix_from_triplet(ctx, NULL, &B), "ab_fem_matrix_from_triplet: bad arguments");
  EXPECT(ab_fem_matrix_from_csc(ctx, 2, NULL, ri, v, &B), "ab_fem_matrix_from_csc: bad arguments");
  EXPECT(ab_fem_matrix_from_csc(ctx, 2, cp_bad0, ri, v, &B), "CSC column pointer must start at 0, got 1");
  EXPECT(ab_fem_matrix_from_csc(ctx, 2, cp_dec, ri, v, &B), "CSC column pointer decreases at column 1");
  EXPECT(ab_fem_matrix_from_csc_take(ctx, 2, cp_dec, ri, NULL, &B), "ab_fem_matrix_from_csc_take: bad arguments");
  EXPECT(ab_fem_matrix_copy(ctx, NULL, &B), "ab_fem_matrix_copy: bad arguments");
  EXPECT(ab_fem_matrix_copy_nonzero(ctx, NULL, &B), "ab_fem_matrix_copy_nonzero: bad arguments");
  {
    ab_fem_matrix *U[2];
    ab_fem_matrix *B3 = NULL;
    ab_fem_triplet *t3 = NULL;
    ab_fem_triplet_create(ctx, 3, 0, &t3);
    ab_fem_triplet_add(ctx, t3, 2, 2, 1.0);
    ab_fem_matrix_from_triplet(ctx, t3, &B3);
    EXPECT(ab_fem_matrix_copy_nonzero_union(ctx, 0, (const ab_fem_matrix *const[1]){A}, U),
           "ab_fem_matrix_copy_nonzero_union: bad arguments");
    EXPECT(ab_fem_matrix_copy_nonzero_union(ctx, 2, (const ab_fem_matrix *const[2]){A, NULL}, U),
           "ab_fem_matrix_copy_nonzero_union: matrix 1 is NULL");
    EXPECT(ab_fem_matrix_copy_nonzero_union(ctx, 2, (const ab_fem_matrix *const[2]){A, B3}, U),
           "ab_fem_matrix_copy_nonzero_union: matrix 1 is 3 x 3, matrix 0 is 2 x 2");
    ab_fem_matrix_destroy(&B3);
    ab_fem_triplet_destroy(&t3);
  }
  EXPECT(ab_fem_matrix_write_mm(ctx, NULL, "x.mtx", NULL), "ab_fem_matrix_write_mm: bad arguments");
  EXPECT(ab_fem_lincomb_create(ctx, 1, (const ab_fem_matrix *const[1]){A}, NULL), "ab_fem_lincomb_create: lc is NULL");
  EXPECT(ab_fem_lincomb_create(ctx, 0, (const ab_fem_matrix *const[1]){A}, &lc),
         "a linear combination needs at least one matrix, got 0");
  EXPECT(ab_fem_lincomb_create(ctx, 2, (const ab_fem_matrix *const[2]){A, NULL}, &lc),
         "linear combination term 1 is NULL");
  EXPECT(ab_fem_chol_create(ctx, NULL), "ab_fem_chol_create: ch is NULL");
  EXPECT(ab_fem_chol_analyze(ctx, NULL, A), "ab_fem_chol_analyze: bad arguments");
  EXPECT(ab_fem_chol_factor(ctx, NULL, A), "ab_fem_chol_factor: bad arguments");
  EXPECT(ab_fem_chol_solve(ctx, NULL, b, x), "ab_fem_chol_solve: bad arguments");
  EXPECT(ab_fem_lu_create(ctx, NULL), "ab_fem_lu_create: lu is NULL");
  EXPECT(ab_fem_lu_analyze(ctx, NULL, A), "ab_fem_lu_analyze: bad arguments");
  EXPECT(ab_fem_lu_factor(ctx, NULL, A), "ab_fem_lu_factor: bad arguments");
  EXPECT(ab_fem_lu_solve(ctx, NULL, b, x, 0), "ab_fem_lu_solve: bad arguments");
#undef EXPECT
  AB_TEST_CHECK(ab_ctx_error_count(ctx) == nc, "one error record per refused call (%d of %d)", ab_ctx_error_count(ctx),
                nc);
  for (int i = 0; i < nc && i < ab_ctx_error_count(ctx); i++) {
    const ab_err *e = ab_ctx_error_get(ctx, i);
    AB_TEST_CHECK(c[i].st == AB_E_USAGE && e->code == AB_E_USAGE && strstr(e->msg, c[i].msg) != NULL,
                  "refused with AB_E_USAGE: \"%s\" (got %s: \"%s\")", c[i].msg, ab_status_name(c[i].st), e->msg);
  }
  AB_TEST_CHECK(B == NULL && lc == NULL && m == NULL && t2 == NULL, "no object handed back by a refused call");
  ab_fem_matrix_destroy(&A);
  ab_fem_triplet_destroy(&t);
  ab_ctx_clear(ctx);
}

/* Empty problems (every DOF constrained): size-0 objects work and do nothing. */
static void test_empty(ab_ctx *ctx) {
  ab_fem_dofmap *m = NULL;
  ab_fem_triplet *t = NULL;
  ab_fem_matrix *A = NULL;
  ab_fem_chol *ch = NULL;
  double b[1] = {0}, x[1] = {0};
  ab_fem_dofmap_create(ctx, 2, &m);
  ab_fem_dofmap_fix(ctx, m, 0);
  ab_fem_dofmap_fix(ctx, m, 1);
  ab_fem_dofmap_finalize(ctx, m);
  AB_TEST_CHECK(ab_fem_dofmap_n_free(m) == 0, "all DOFs fixed: 0 free");
  AB_TEST_CHECK(ab_fem_triplet_create(ctx, 0, 0, &t) == AB_OK && ab_fem_matrix_from_triplet(ctx, t, &A) == AB_OK &&
                    ab_fem_matrix_n(A) == 0 && ab_fem_matrix_nnz(A) == 0,
                "0 x 0 matrix");
  ab_fem_chol_create(ctx, &ch);
  AB_TEST_CHECK(ab_fem_chol_analyze(ctx, ch, A) == AB_OK && ab_fem_chol_factor(ctx, ch, A) == AB_OK &&
                    ab_fem_chol_solve(ctx, ch, b, x) == AB_OK,
                "0 x 0 Cholesky analyse, factor, solve");
  AB_TEST_CHECK(ab_ctx_error_count(ctx) == 0, "no error recorded for the empty problem");
  ab_fem_chol_destroy(&ch);
  ab_fem_matrix_destroy(&A);
  ab_fem_triplet_destroy(&t);
  ab_fem_dofmap_destroy(&m);
  ab_ctx_clear(ctx);
}

/* Every create path under allocation failure: the n-th allocation fails, for n = 1, 2, ... until the
 * whole sequence succeeds. The status must be AB_E_NOMEM and nothing may leak (run under ASan). */
static ab_status create_all(ab_ctx *ctx) {
  ab_status st = AB_OK;
  ab_fem_dofmap *m = NULL;
  ab_fem_triplet *t = NULL;
  ab_fem_matrix *A = NULL, *B = NULL;
  ab_fem_lincomb *lc = NULL;
  ab_fem_chol *ch = NULL;
  ab_fem_lu *lu = NULL;
  int idx[2];
  double blk[4] = {2, -1, -1, 2};
  const ab_fem_matrix *terms[2];
  AB_TRY(ab_fem_dofmap_create(ctx, 30, &m));
  AB_TRY(ab_fem_dofmap_fix(ctx, m, 0));
  AB_TRY(ab_fem_dofmap_finalize(ctx, m));
  AB_TRY(ab_fem_triplet_create(ctx, 29, 2, &t));
  for (int e = 0; e < 29; e++) {
    idx[0] = ab_fem_dofmap_reduced(m, e);
    idx[1] = ab_fem_dofmap_reduced(m, e + 1);
    AB_TRY(ab_fem_triplet_add_block(ctx, t, 2, idx, blk));
  }
  AB_TRY(ab_fem_matrix_from_triplet(ctx, t, &A));
  AB_TRY(ab_fem_matrix_copy(ctx, A, &B));
  ab_fem_matrix_destroy(&B);
  AB_TRY(ab_fem_matrix_copy_nonzero(ctx, A, &B));
  {
    ab_fem_matrix *U[2] = {NULL, NULL};
    ab_fem_lincomb *luc = NULL;
    st = ab_fem_matrix_copy_nonzero_union(ctx, 2, (const ab_fem_matrix *const[2]){A, B}, U);
    if (st == AB_OK) st = ab_fem_lincomb_create(ctx, 2, (const ab_fem_matrix *const[2]){U[0], U[1]}, &luc);
    ab_fem_lincomb_destroy(&luc);
    ab_fem_matrix_destroy(&U[1]);
    ab_fem_matrix_destroy(&U[0]);
    if (st != AB_OK) goto cleanup;
    /* one pattern (the fast path) */
    st = ab_fem_matrix_copy_nonzero_union(ctx, 2, (const ab_fem_matrix *const[2]){A, A}, U);
    ab_fem_matrix_destroy(&U[1]);
    ab_fem_matrix_destroy(&U[0]);
    if (st != AB_OK) goto cleanup;
  }
  terms[0] = A;
  terms[1] = B;
  AB_TRY(ab_fem_lincomb_create(ctx, 2, terms, &lc));
  AB_TRY(ab_fem_chol_create(ctx, &ch));
  {
    double c2[2] = {1.0, 0.5};
    AB_TRY(ab_fem_chol_analyze(ctx, ch, ab_fem_lincomb_eval(lc, c2)));
    AB_TRY(ab_fem_chol_factor(ctx, ch, ab_fem_lincomb_eval(lc, c2)));
  }
  AB_TRY(ab_fem_lu_create(ctx, &lu));
  AB_TRY(ab_fem_lu_analyze(ctx, lu, A));
cleanup:
  ab_fem_lu_destroy(&lu);
  ab_fem_chol_destroy(&ch);
  ab_fem_lincomb_destroy(&lc);
  ab_fem_matrix_destroy(&A);
  ab_fem_matrix_destroy(&B);
  ab_fem_triplet_destroy(&t);
  ab_fem_dofmap_destroy(&m);
  return st;
}

static void test_alloc_failure(ab_ctx *ctx) {
  int n_fail = 0, all_nomem = 1;
  for (long n = 1; n < 1000; n++) {
    ab_status st;
    ab_ctx_clear(ctx);
    ab_ctx_set_alloc_fail(ctx, n, 1);
    st = create_all(ctx);
    ab_ctx_set_alloc_fail(ctx, 0, 0);
    if (st == AB_OK) break;
    n_fail++;
    if (st != AB_E_NOMEM || !last_error_has(ctx, "out of memory")) all_nomem = 0;
  }
  AB_TEST_CHECK(n_fail > 10, "allocation-failure loop covered %d failure points", n_fail);
  AB_TEST_CHECK(all_nomem, "every injected failure reported as AB_E_NOMEM with a message");
  ab_ctx_clear(ctx);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_ctx_create(&ctx);
  test_dofmap(ctx);
  test_triplet_matrix(ctx);
  test_lincomb(ctx);
  test_matrix_market(ctx);
  test_chol(ctx);
  test_chol_supernodal(ctx);
  test_lu(ctx);
  test_empty(ctx);
  test_argument_errors(ctx);
  test_alloc_failure(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
