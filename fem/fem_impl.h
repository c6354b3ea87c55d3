/* aeroblade fem: private structures shared by the fem/ sources. Not included outside fem/
 * (tests of fem may include it).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_FEM_IMPL_H
#define AB_FEM_IMPL_H

#include "fem/ab_fem.h"

struct ab_fem_dofmap {
  int n_full;
  int n_free;
  int finalized;
  unsigned char *fixed; /* n_full flags */
  int *reduced;         /* n_full: reduced index or -1 */
  int *full;            /* n_free (after finalize): full index */
};

struct ab_fem_triplet {
  int n;
  size_t nnz, cap;
  int *i, *j;
  double *x;
};

/* Square CSC matrix, rows sorted in each column, no duplicates. */
struct ab_fem_matrix {
  int n;
  size_t nnz;
  int *colptr; /* n + 1 */
  int *rowind; /* nnz */
  double *val; /* nnz */
  /* non-NULL: colptr and rowind belong to that matrix (a pattern shared by several value arrays:
   * ab_fem_matrix_copy_nonzero_union, ab_fem_lincomb on such terms); destroy frees only val */
  const ab_fem_matrix *pattern_of;
};

/* Allocate an n x n matrix with room for nnz entries (colptr zeroed). */
ab_status ab_fem_matrix_alloc_(ab_ctx *ctx, int n, size_t nnz, ab_fem_matrix **A);

/* Monotonic wall clock in seconds (timing statistics). */
double ab_fem_clock_(void);

#endif /* AB_FEM_IMPL_H */
