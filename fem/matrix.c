/* aeroblade fem: square compressed-column matrices (CHOLMOD storage: rows sorted in each column,
 * duplicates summed, symmetric matrices stored with both triangles), products, norms, Matrix Market.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "fem/fem_impl.h"


double ab_fem_clock_(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

ab_status ab_fem_matrix_alloc_(ab_ctx *ctx, int n, size_t nnz, ab_fem_matrix **A) {
  ab_status st = AB_OK;
  ab_fem_matrix *m = NULL;
  *A = NULL;
  AB_CHECK(n >= 0, AB_E_USAGE, "matrix size must be >= 0, got %d", n);
  AB_CHECK(nnz <= (size_t)2147483647, AB_E_USAGE, "matrix with %zu non-zeros exceeds the int index range", nnz);
  AB_ALLOC(m, 1);
  m->n = n;
  m->nnz = nnz;
  AB_ALLOC(m->colptr, (size_t)n + 1);
  AB_ALLOC(m->rowind, nnz);
  AB_ALLOC(m->val, nnz);
  ab_prefault(m->rowind, nnz * sizeof *m->rowind); /* the callers write every entry */
  ab_prefault(m->val, nnz * sizeof *m->val);
  *A = m;
  m = NULL;
cleanup:
  ab_fem_matrix_destroy(&m);
  return st;
}

void ab_fem_matrix_destroy(ab_fem_matrix **A) {
  if (!A || !*A) return;
  if (!(*A)->pattern_of) {
    ab_free((*A)->colptr);
    ab_free((*A)->rowind);
  }
  ab_free((*A)->val);
  ab_free(*A);
  *A = NULL;
}

/* Compression in O(nnz + n): bucket the triplets by row, then traverse rows in increasing order
 * and bucket by column, which leaves each column's rows sorted; then sum duplicates in place. */
ab_status ab_fem_matrix_from_triplet(ab_ctx *ctx, const ab_fem_triplet *t, ab_fem_matrix **A) {
  ab_status st = AB_OK;
  ab_fem_matrix *m = NULL;
  int *rowptr = NULL, *rcol = NULL, *next = NULL;
  double *rval = NULL;
  int n;
  size_t nz;
  AB_CHECK(t != NULL && A != NULL, AB_E_USAGE, "ab_fem_matrix_from_triplet: bad arguments");
  *A = NULL;
  n = t->n;
  nz = t->nnz;
  AB_ALLOC(rowptr, (size_t)n + 1);
  AB_ALLOC(next, (size_t)n + 1);
  AB_ALLOC(rcol, nz);
  AB_ALLOC(rval, nz);
  AB_TRY(ab_fem_matrix_alloc_(ctx, n, nz, &m));
  /* rows */
  for (size_t k = 0; k < nz; k++) rowptr[t->i[k] + 1]++;
  for (int r = 0; r < n; r++) rowptr[r + 1] += rowptr[r];
  memcpy(next, rowptr, ((size_t)n + 1) * sizeof *next);
  for (size_t k = 0; k < nz; k++) {
    int p = next[t->i[k]]++;
    rcol[p] = t->j[k];
    rval[p] = t->x[k];
  }
  /* columns */
  for (size_t k = 0; k < nz; k++) m->colptr[t->j[k] + 1]++;
  for (int c = 0; c < n; c++) m->colptr[c + 1] += m->colptr[c];
  memcpy(next, m->colptr, ((size_t)n + 1) * sizeof *next);
  for (int r = 0; r < n; r++) {
    for (int p = rowptr[r]; p < rowptr[r + 1]; p++) {
      int q = next[rcol[p]]++;
      m->rowind[q] = r;
      m->val[q] = rval[p];
    }
  }
  /* sum duplicates (adjacent now) */
  {
    int out = 0;
    for (int c = 0; c < n; c++) {
      int start = out, p0 = m->colptr[c], p1 = m->colptr[c + 1];
      for (int p = p0; p < p1; p++) {
        if (out > start && m->rowind[out - 1] == m->rowind[p]) {
          m->val[out - 1] += m->val[p];
        } else {
          m->rowind[out] = m->rowind[p];
          m->val[out] = m->val[p];
          out++;
        }
      }
      m->colptr[c] = start;
    }
    m->colptr[n] = out;
    m->nnz = (size_t)out;
  }
  *A = m;
  m = NULL;
cleanup:
  ab_free(rowptr);
  ab_free(next);
  ab_free(rcol);
  ab_free(rval);
  ab_fem_matrix_destroy(&m);
  return st;
}

/* CSC structure checks shared by from_csc and from_csc_take */
static ab_status csc_check(ab_ctx *ctx, int n, const int *colptr, const int *rowind) {
  ab_status st = AB_OK;
  AB_CHECK(colptr[0] == 0, AB_E_USAGE, "CSC column pointer must start at 0, got %d", colptr[0]);
  for (int c = 0; c < n; c++) {
    AB_CHECK(colptr[c + 1] >= colptr[c], AB_E_USAGE, "CSC column pointer decreases at column %d", c);
    for (int p = colptr[c]; p < colptr[c + 1]; p++) {
      AB_CHECK(rowind[p] >= 0 && rowind[p] < n, AB_E_USAGE, "CSC row index %d in column %d outside 0..%d", rowind[p], c,
               n - 1);
      AB_CHECK(p == colptr[c] || rowind[p] > rowind[p - 1], AB_E_USAGE,
               "CSC rows must be strictly increasing in each column (column %d, row %d)", c, rowind[p]);
    }
  }
cleanup:
  return st;
}

ab_status ab_fem_matrix_from_csc(ab_ctx *ctx, int n, const int *colptr, const int *rowind, const double *val,
                                 ab_fem_matrix **A) {
  ab_status st = AB_OK;
  ab_fem_matrix *m = NULL;
  size_t nz;
  AB_CHECK(A != NULL && colptr != NULL && n >= 0, AB_E_USAGE, "ab_fem_matrix_from_csc: bad arguments");
  *A = NULL;
  AB_TRY(csc_check(ctx, n, colptr, rowind));
  nz = (size_t)colptr[n];
  AB_TRY(ab_fem_matrix_alloc_(ctx, n, nz, &m));
  memcpy(m->colptr, colptr, ((size_t)n + 1) * sizeof *colptr);
  if (nz) {
    memcpy(m->rowind, rowind, nz * sizeof *rowind);
    memcpy(m->val, val, nz * sizeof *val);
  }
  *A = m;
  m = NULL;
cleanup:
  ab_fem_matrix_destroy(&m);
  return st;
}

ab_status ab_fem_matrix_from_csc_take(ab_ctx *ctx, int n, const int *colptr, const int *rowind, double **val,
                                      ab_fem_matrix **A) {
  ab_status st = AB_OK;
  ab_fem_matrix *m = NULL;
  size_t nz;
  double *v;
  AB_CHECK(A != NULL && colptr != NULL && n >= 0 && val != NULL && *val != NULL, AB_E_USAGE,
           "ab_fem_matrix_from_csc_take: bad arguments");
  *A = NULL;
  AB_TRY(csc_check(ctx, n, colptr, rowind));
  nz = (size_t)colptr[n];
  AB_CHECK(nz <= (size_t)2147483647, AB_E_USAGE, "matrix with %zu non-zeros exceeds the int index range", nz);
  AB_ALLOC(m, 1);
  m->n = n;
  m->nnz = nz;
  AB_ALLOC(m->colptr, (size_t)n + 1);
  AB_ALLOC(m->rowind, nz);
  memcpy(m->colptr, colptr, ((size_t)n + 1) * sizeof *colptr);
  if (nz) memcpy(m->rowind, rowind, nz * sizeof *rowind);
  /* the values are adopted, trimmed to nz (in place: no new memory is touched). A shrink that fails keeps the
     larger block; it is not an error, so no context (nothing recorded, no fault injection) */
  v = ab_realloc(NULL, *val, (nz ? nz : 1) * sizeof *v);
  m->val = v ? v : *val;
  *val = NULL;
  *A = m;
  m = NULL;
cleanup:
  ab_fem_matrix_destroy(&m);
  return st;
}

ab_status ab_fem_matrix_copy(ab_ctx *ctx, const ab_fem_matrix *A, ab_fem_matrix **B) {
  ab_status st = AB_OK;
  AB_CHECK(A != NULL && B != NULL, AB_E_USAGE, "ab_fem_matrix_copy: bad arguments");
  AB_TRY(ab_fem_matrix_from_csc(ctx, A->n, A->colptr, A->rowind, A->val, B));
cleanup:
  return st;
}

ab_status ab_fem_matrix_copy_nonzero(ab_ctx *ctx, const ab_fem_matrix *A, ab_fem_matrix **B) {
  ab_status st = AB_OK;
  ab_fem_matrix *m = NULL;
  size_t nz = 0;
  AB_CHECK(A != NULL && B != NULL, AB_E_USAGE, "ab_fem_matrix_copy_nonzero: bad arguments");
  *B = NULL;
  for (int c = 0; c < A->n; c++)
    for (int p = A->colptr[c]; p < A->colptr[c + 1]; p++) nz += A->val[p] != 0.0 || A->rowind[p] == c;
  AB_TRY(ab_fem_matrix_alloc_(ctx, A->n, nz, &m));
  nz = 0;
  for (int c = 0; c < A->n; c++) {
    m->colptr[c] = (int)nz;
    for (int p = A->colptr[c]; p < A->colptr[c + 1]; p++)
      if (A->val[p] != 0.0 || A->rowind[p] == c) {
        m->rowind[nz] = A->rowind[p];
        m->val[nz] = A->val[p];
        nz++;
      }
  }
  m->colptr[A->n] = (int)nz;
  *B = m;
  m = NULL;
cleanup:
  ab_fem_matrix_destroy(&m);
  return st;
}

/* kept entries of column c of A (exact zeros dropped, diagonal kept) merged into the sorted list u (cnt
 * rows) through w; returns the new length, the result in w */
static int merge_nonzero(const ab_fem_matrix *A, int c, const int *u, int cnt, int *w) {
  int i = 0, k = 0, p = A->colptr[c];
  const int pe = A->colptr[c + 1];
  for (;;) {
    while (p < pe && A->val[p] == 0.0 && A->rowind[p] != c) p++; /* skip dropped entries */
    if (p >= pe) break;
    if (i < cnt && u[i] < A->rowind[p]) {
      w[k++] = u[i++];
    } else {
      if (i < cnt && u[i] == A->rowind[p]) i++;
      w[k++] = A->rowind[p++];
    }
  }
  while (i < cnt) w[k++] = u[i++];
  return k;
}

static int any_nonzero(const ab_fem_matrix *const *A, int k, int p) {
  for (int i = 0; i < k; i++)
    if (A[i]->val[p] != 0.0) return 1;
  return 0;
}

ab_status ab_fem_matrix_copy_nonzero_union(ab_ctx *ctx, int k, const ab_fem_matrix *const *A, ab_fem_matrix **B) {
  ab_status st = AB_OK;
  int n, *ua = NULL, *ub = NULL;
  size_t nz = 0;
  ab_fem_matrix *owner = NULL;
  AB_CHECK(k >= 1 && A != NULL && B != NULL, AB_E_USAGE, "ab_fem_matrix_copy_nonzero_union: bad arguments");
  for (int i = 0; i < k; i++) B[i] = NULL;
  for (int i = 0; i < k; i++)
    AB_CHECK(A[i] != NULL, AB_E_USAGE, "ab_fem_matrix_copy_nonzero_union: matrix %d is NULL", i);
  n = A[0]->n;
  for (int i = 1; i < k; i++)
    AB_CHECK(A[i]->n == n, AB_E_USAGE, "ab_fem_matrix_copy_nonzero_union: matrix %d is %d x %d, matrix 0 is %d x %d", i,
             A[i]->n, A[i]->n, n, n);
  {
    /* the usual case (the matrices of one assembly): one pattern; keep an entry where any value is non-zero */
    int same = 1;
    for (int i = 1; i < k && same; i++)
      same = A[i]->nnz == A[0]->nnz &&
             (A[i]->colptr == A[0]->colptr || !memcmp(A[i]->colptr, A[0]->colptr, ((size_t)n + 1) * sizeof(int))) &&
             (A[i]->rowind == A[0]->rowind || !memcmp(A[i]->rowind, A[0]->rowind, A[0]->nnz * sizeof(int)));
    if (same) {
      const int *cp = A[0]->colptr, *ri = A[0]->rowind;
#define AB_KEEP(p, c) (ri[p] == (c) || any_nonzero(A, k, p))
      for (int c = 0; c < n; c++)
        for (int p = cp[c]; p < cp[c + 1]; p++) nz += AB_KEEP(p, c);
      AB_TRY(ab_fem_matrix_alloc_(ctx, n, nz, &owner));
      B[0] = owner;
      owner = NULL;
      for (int i = 1; i < k; i++) {
        AB_ALLOC(B[i], 1);
        B[i]->n = n;
        B[i]->nnz = nz;
        B[i]->colptr = B[0]->colptr;
        B[i]->rowind = B[0]->rowind;
        B[i]->pattern_of = B[0];
        AB_ALLOC(B[i]->val, nz);
        ab_prefault(B[i]->val, nz * sizeof *B[i]->val);
      }
      nz = 0;
      for (int c = 0; c < n; c++) {
        B[0]->colptr[c] = (int)nz;
        for (int p = cp[c]; p < cp[c + 1]; p++)
          if (AB_KEEP(p, c)) {
            B[0]->rowind[nz] = ri[p];
            for (int i = 0; i < k; i++) B[i]->val[nz] = A[i]->val[p];
            nz++;
          }
      }
#undef AB_KEEP
      B[0]->colptr[n] = (int)nz;
      goto cleanup;
    }
  }
  AB_ALLOC(ua, (size_t)n + 1);
  AB_ALLOC(ub, (size_t)n + 1);
  /* general case. pass 1: union sizes */
  for (int c = 0; c < n; c++) {
    int cnt = 0, *u = ua, *w = ub, *t;
    for (int i = 0; i < k; i++) {
      cnt = merge_nonzero(A[i], c, u, cnt, w);
      t = u, u = w, w = t;
    }
    nz += (size_t)cnt;
  }
  AB_TRY(ab_fem_matrix_alloc_(ctx, n, nz, &owner));
  /* pass 2: the pattern */
  nz = 0;
  for (int c = 0; c < n; c++) {
    int cnt = 0, *u = ua, *w = ub, *t;
    for (int i = 0; i < k; i++) {
      cnt = merge_nonzero(A[i], c, u, cnt, w);
      t = u, u = w, w = t;
    }
    owner->colptr[c] = (int)nz;
    memcpy(owner->rowind + nz, u, (size_t)cnt * sizeof *u);
    nz += (size_t)cnt;
  }
  owner->colptr[n] = (int)nz;
  B[0] = owner;
  owner = NULL;
  for (int i = 1; i < k; i++) {
    AB_ALLOC(B[i], 1);
    B[i]->n = n;
    B[i]->nnz = nz;
    B[i]->colptr = B[0]->colptr;
    B[i]->rowind = B[0]->rowind;
    B[i]->pattern_of = B[0];
    AB_ALLOC(B[i]->val, nz);
  }
  /* values: both row lists sorted; union entries absent from A[i] (or exact zeros of it) are 0 */
  for (int i = 0; i < k; i++) {
    const ab_fem_matrix *a = A[i];
    double *v = B[i]->val;
    const int *cp = B[0]->colptr, *ri = B[0]->rowind;
    for (int c = 0; c < n; c++) {
      int p = a->colptr[c];
      const int pe = a->colptr[c + 1];
      for (int q = cp[c]; q < cp[c + 1]; q++) {
        while (p < pe && a->rowind[p] < ri[q]) p++;
        v[q] = p < pe && a->rowind[p] == ri[q] ? a->val[p] : 0.0;
      }
    }
  }
cleanup:
  if (st != AB_OK && B)
    for (int i = k - 1; i >= 0; i--) ab_fem_matrix_destroy(&B[i]); /* views first, then the owner */
  ab_fem_matrix_destroy(&owner);
  ab_free(ua);
  ab_free(ub);
  return st;
}

int ab_fem_matrix_n(const ab_fem_matrix *A) { return A ? A->n : 0; }
size_t ab_fem_matrix_nnz(const ab_fem_matrix *A) { return A ? A->nnz : 0; }

void ab_fem_matrix_csc(const ab_fem_matrix *A, const int **colptr, const int **rowind, const double **val) {
  if (colptr) *colptr = A->colptr;
  if (rowind) *rowind = A->rowind;
  if (val) *val = A->val;
}

double ab_fem_matrix_get(const ab_fem_matrix *A, int i, int j) {
  int lo, hi;
  if (!A || i < 0 || j < 0 || i >= A->n || j >= A->n) return 0.0;
  lo = A->colptr[j];
  hi = A->colptr[j + 1] - 1;
  while (lo <= hi) {
    int mid = lo + (hi - lo) / 2;
    if (A->rowind[mid] == i) return A->val[mid];
    if (A->rowind[mid] < i)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return 0.0;
}

void ab_fem_matrix_mult(const ab_fem_matrix *A, double alpha, const double *x, double beta, double *y) {
  int n = A->n;
  if (beta == 0.0)
    for (int i = 0; i < n; i++) y[i] = 0.0;
  else if (beta != 1.0)
    for (int i = 0; i < n; i++) y[i] *= beta;
  for (int c = 0; c < n; c++) {
    double ax = alpha * x[c];
    if (ax == 0.0) continue;
    for (int p = A->colptr[c]; p < A->colptr[c + 1]; p++) y[A->rowind[p]] += A->val[p] * ax;
  }
}

void ab_fem_matrix_mult_transpose(const ab_fem_matrix *A, double alpha, const double *x, double beta, double *y) {
  /* the arrays in locals: the stores to y cannot alias them then, so they stay in registers */
  const int *cp = A->colptr, *ri = A->rowind, n = A->n;
  const double *v = A->val;
  for (int c = 0, p = cp[0]; c < n; c++) {
    double t = 0.0;
    for (const int p1 = cp[c + 1]; p < p1; p++) t += v[p] * x[ri[p]];
    y[c] = beta == 0.0 ? alpha * t : alpha * t + beta * y[c];
  }
}

double ab_fem_matrix_inner(const ab_fem_matrix *A, const double *x, const double *y) {
  double s = 0.0;
  for (int c = 0; c < A->n; c++) {
    double t = 0.0;
    for (int p = A->colptr[c]; p < A->colptr[c + 1]; p++) t += x[A->rowind[p]] * A->val[p];
    s += t * y[c];
  }
  return s;
}

double ab_fem_matrix_max_abs(const ab_fem_matrix *A) {
  double m = 0.0;
  if (!A) return 0.0;
  for (size_t k = 0; k < A->nnz; k++)
    if (fabs(A->val[k]) > m) m = fabs(A->val[k]);
  return m;
}

double ab_fem_matrix_symmetry(const ab_fem_matrix *A, int sign) {
  double d = 0.0, mx = ab_fem_matrix_max_abs(A);
  double s = sign < 0 ? -1.0 : 1.0;
  if (mx == 0.0) return 0.0;
  for (int c = 0; c < A->n; c++) {
    for (int p = A->colptr[c]; p < A->colptr[c + 1]; p++) {
      double e = fabs(A->val[p] - s * ab_fem_matrix_get(A, c, A->rowind[p]));
      if (e > d) d = e;
    }
  }
  return d / mx;
}

void ab_fem_matrix_to_dense(const ab_fem_matrix *A, double *out) {
  size_t n = (size_t)A->n;
  memset(out, 0, n * n * sizeof *out);
  for (size_t c = 0; c < n; c++)
    for (int p = A->colptr[c]; p < A->colptr[c + 1]; p++) out[c * n + (size_t)A->rowind[p]] = A->val[p];
}

void ab_fem_matrix_scale(ab_fem_matrix *A, double s) {
  for (size_t k = 0; k < A->nnz; k++) A->val[k] *= s;
}

ab_status ab_fem_matrix_write_mm(ab_ctx *ctx, const ab_fem_matrix *A, const char *path, const char *comment) {
  ab_status st = AB_OK;
  ab_atomic_file *af = NULL;
  FILE *fp;
  AB_CHECK(A != NULL && path != NULL, AB_E_USAGE, "ab_fem_matrix_write_mm: bad arguments");
  AB_TRY(ab_atomic_file_open(ctx, path, &af));
  fp = ab_atomic_file_stream(af);
  fprintf(fp, "%%%%MatrixMarket matrix coordinate real general\n");
  if (comment) {
    /* one '%' line per line of the comment */
    const char *s = comment;
    while (*s) {
      size_t len = strcspn(s, "\n");
      fprintf(fp, "%% %.*s\n", (int)len, s);
      s += len;
      if (*s == '\n') s++;
    }
  }
  fprintf(fp, "%d %d %zu\n", A->n, A->n, A->nnz);
  for (int c = 0; c < A->n; c++)
    for (int p = A->colptr[c]; p < A->colptr[c + 1]; p++)
      fprintf(fp, "%d %d %.17g\n", A->rowind[p] + 1, c + 1, A->val[p]);
  AB_TRY(ab_atomic_file_commit(ctx, &af));
cleanup:
  ab_atomic_file_abort(&af);
  return st;
}
