/* aeroblade fem: out = sum_k c_k A_k on the union pattern. Setup builds the pattern and, for every
 * entry of every term, its position in the output; eval only scatters (no allocation).
 * The term matrices are referenced, not copied: they must outlive the lincomb, and eval reads
 * their current values.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <string.h>

#include "fem/fem_impl.h"

struct ab_fem_lincomb {
  int nterms;
  const ab_fem_matrix **A; /* nterms, referenced */
  int **pos;               /* nterms arrays of A[k]->nnz output positions */
  int shared;              /* 1: all terms and out on one pattern (pos unused) */
  ab_fem_matrix *out;
};

/* union of two sorted row lists a (na) and b (nb) into out; returns the length */
static int merge_rows(const int *a, int na, const int *b, int nb, int *out) {
  int i = 0, j = 0, k = 0;
  while (i < na && j < nb) {
    if (a[i] < b[j])
      out[k++] = a[i++];
    else if (b[j] < a[i])
      out[k++] = b[j++];
    else
      out[k++] = a[i++], j++;
  }
  while (i < na) out[k++] = a[i++];
  while (j < nb) out[k++] = b[j++];
  return k;
}

ab_status ab_fem_lincomb_create(ab_ctx *ctx, int nterms, const ab_fem_matrix *const *A, ab_fem_lincomb **lc) {
  ab_status st = AB_OK;
  ab_fem_lincomb *l = NULL;
  int *ua = NULL, *ub = NULL, *colptr = NULL, *rowind = NULL;
  int n;
  size_t cap = 0, nz = 0;
  AB_CHECK(lc != NULL, AB_E_USAGE, "ab_fem_lincomb_create: lc is NULL");
  *lc = NULL;
  AB_CHECK(nterms >= 1 && A != NULL, AB_E_USAGE, "a linear combination needs at least one matrix, got %d", nterms);
  for (int k = 0; k < nterms; k++) AB_CHECK(A[k] != NULL, AB_E_USAGE, "linear combination term %d is NULL", k);
  n = A[0]->n;
  for (int k = 1; k < nterms; k++)
    AB_CHECK(A[k]->n == n, AB_E_USAGE, "linear combination terms differ in size: term 0 is %d x %d, term %d is %d x %d",
             n, n, k, A[k]->n, A[k]->n);
  for (int k = 0; k < nterms; k++) cap += A[k]->nnz;
  AB_ALLOC(l, 1);
  l->nterms = nterms;
  AB_ALLOC(l->A, nterms);
  AB_ALLOC(l->pos, nterms);
  for (int k = 0; k < nterms; k++) l->A[k] = A[k];
  {
    /* terms on one shared pattern (ab_fem_matrix_copy_nonzero_union): the result shares it too, no maps */
    int shared = 1;
    for (int k = 1; k < nterms; k++)
      shared &= A[k]->colptr == A[0]->colptr && A[k]->rowind == A[0]->rowind && A[k]->nnz == A[0]->nnz;
    if (shared) {
      AB_ALLOC(l->out, 1);
      l->out->n = n;
      l->out->nnz = A[0]->nnz;
      l->out->colptr = A[0]->colptr;
      l->out->rowind = A[0]->rowind;
      l->out->pattern_of = A[0]->pattern_of ? A[0]->pattern_of : A[0];
      AB_ALLOC(l->out->val, A[0]->nnz);
      ab_prefault(l->out->val, A[0]->nnz * sizeof *l->out->val);
      l->shared = 1;
      *lc = l;
      l = NULL;
      goto cleanup;
    }
  }
  for (int k = 0; k < nterms; k++) AB_ALLOC(l->pos[k], A[k]->nnz);
  AB_ALLOC(ua, n);
  AB_ALLOC(ub, n);
  AB_ALLOC(colptr, (size_t)n + 1);
  AB_ALLOC(rowind, cap);
  /* union pattern, column by column: merge the sorted row lists of the terms */
  for (int c = 0; c < n; c++) {
    int cnt = 0;
    int *u = ua, *w = ub;
    for (int k = 0; k < nterms; k++) {
      const int *r = A[k]->rowind + A[k]->colptr[c];
      int nr = A[k]->colptr[c + 1] - A[k]->colptr[c];
      int *t;
      cnt = merge_rows(u, cnt, r, nr, w);
      t = u, u = w, w = t;
    }
    colptr[c] = (int)nz;
    memcpy(rowind + nz, u, (size_t)cnt * sizeof *u);
    nz += (size_t)cnt;
  }
  colptr[n] = (int)nz;
  AB_TRY(ab_fem_matrix_alloc_(ctx, n, nz, &l->out));
  memcpy(l->out->colptr, colptr, ((size_t)n + 1) * sizeof *colptr);
  memcpy(l->out->rowind, rowind, nz * sizeof *rowind);
  /* positions: both row lists sorted, merge */
  for (int k = 0; k < nterms; k++)
    for (int c = 0; c < n; c++) {
      int q = colptr[c];
      for (int p = A[k]->colptr[c]; p < A[k]->colptr[c + 1]; p++) {
        while (rowind[q] != A[k]->rowind[p]) q++;
        l->pos[k][p] = q;
      }
    }
  *lc = l;
  l = NULL;
cleanup:
  ab_free(ua);
  ab_free(ub);
  ab_free(colptr);
  ab_free(rowind);
  ab_fem_lincomb_destroy(&l);
  return st;
}

void ab_fem_lincomb_destroy(ab_fem_lincomb **lc) {
  ab_fem_lincomb *l;
  if (!lc || !*lc) return;
  l = *lc;
  if (l->pos)
    for (int k = 0; k < l->nterms; k++) ab_free(l->pos[k]);
  ab_free(l->pos);
  ab_free(l->A);
  ab_fem_matrix_destroy(&l->out);
  ab_free(l);
  *lc = NULL;
}

const ab_fem_matrix *ab_fem_lincomb_eval(ab_fem_lincomb *lc, const double *c) {
  ab_fem_matrix *o = lc->out;
  if (lc->shared) { /* one pass; the same sums in the same order as the scatter below: 0 + c_0 a_0 + c_1 a_1 ... */
    double *ov = o->val;
    const size_t nz = o->nnz;
    const double *a0 = lc->A[0]->val, c0 = c[0];
    if (lc->nterms == 1) {
      for (size_t p = 0; p < nz; p++) ov[p] = 0.0 + c0 * a0[p];
    } else if (lc->nterms == 2) {
      const double *a1 = lc->A[1]->val, c1 = c[1];
      for (size_t p = 0; p < nz; p++) ov[p] = (0.0 + c0 * a0[p]) + c1 * a1[p];
    } else if (lc->nterms == 3) {
      const double *a1 = lc->A[1]->val, *a2 = lc->A[2]->val, c1 = c[1], c2 = c[2];
      for (size_t p = 0; p < nz; p++) ov[p] = ((0.0 + c0 * a0[p]) + c1 * a1[p]) + c2 * a2[p];
    } else {
      for (size_t p = 0; p < nz; p++) {
        double t = 0.0;
        for (int k = 0; k < lc->nterms; k++) t += c[k] * lc->A[k]->val[p];
        ov[p] = t;
      }
    }
    return o;
  }
  memset(o->val, 0, o->nnz * sizeof *o->val);
  for (int k = 0; k < lc->nterms; k++) {
    const ab_fem_matrix *a = lc->A[k];
    const int *pos = lc->pos[k];
    double ck = c[k];
    for (size_t p = 0; p < a->nnz; p++) o->val[pos[p]] += ck * a->val[p];
  }
  return o;
}
