/* aeroblade fem: generic sparse finite-element machinery. Knows nothing of blades.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Objects
 *   ab_fem_dofmap   full DOF numbering -> reduced (free) numbering; constraints by elimination
 *   ab_fem_triplet  growable (i, j, x) list; element blocks scattered through a DOF map
 *   ab_fem_matrix   square sparse matrix, compressed column (CHOLMOD storage, both triangles,
 *                   sorted, duplicates summed). Symmetric matrices are stored in full.
 *   ab_fem_lincomb  out = sum_k c_k A_k on the union pattern, set up once, evaluated without allocation
 *                   (K(Omega) = H Ke + Omega^2 Komega, K - sigma M, ...)
 *   ab_fem_chol     CHOLMOD Cholesky: analyze (pattern, once) / factor (values, repeated) / solve
 *   ab_fem_lu       UMFPACK LU of a general square matrix: analyze / factor / solve
 * SuiteSparse is linked PRIVATE to this module only; no SuiteSparse type appears here.
 * Indices are 0-based ints. All functions return ab_status and record details in ctx.
 */
#ifndef AB_FEM_H
#define AB_FEM_H

#include <stddef.h>

#include "core/ab_core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- DOF map ----------------------------------------------------------------------------------- */
typedef struct ab_fem_dofmap ab_fem_dofmap;

ab_status ab_fem_dofmap_create(ab_ctx *ctx, int n_full, ab_fem_dofmap **map);
void ab_fem_dofmap_destroy(ab_fem_dofmap **map);
/* Mark a full DOF as eliminated (fixed to zero). Must precede ab_fem_dofmap_finalize. */
ab_status ab_fem_dofmap_fix(ab_ctx *ctx, ab_fem_dofmap *map, int dof);
/* Number the free DOFs in increasing full order. */
ab_status ab_fem_dofmap_finalize(ab_ctx *ctx, ab_fem_dofmap *map);
int ab_fem_dofmap_n_full(const ab_fem_dofmap *map);
int ab_fem_dofmap_n_free(const ab_fem_dofmap *map);
/* Reduced index of a full DOF, -1 when eliminated. */
int ab_fem_dofmap_reduced(const ab_fem_dofmap *map, int full);
/* Full index of a reduced DOF. */
int ab_fem_dofmap_full(const ab_fem_dofmap *map, int reduced);
/* x_full[i] = x_red[reduced(i)] or 0 for eliminated DOFs. */
void ab_fem_dofmap_expand(const ab_fem_dofmap *map, const double *x_red, double *x_full);

/* ---- triplets ---------------------------------------------------------------------------------- */
typedef struct ab_fem_triplet ab_fem_triplet;

ab_status ab_fem_triplet_create(ab_ctx *ctx, int n, size_t nnz_hint, ab_fem_triplet **t);
void ab_fem_triplet_destroy(ab_fem_triplet **t);
ab_status ab_fem_triplet_add(ab_ctx *ctx, ab_fem_triplet *t, int i, int j, double x);
/* Scatter a dense nb x nb block (row-major) with row/column indices idx[]; entries whose index is
 * negative are dropped (eliminated DOFs). Exact zeros are kept (the pattern must not depend on values). */
ab_status ab_fem_triplet_add_block(ab_ctx *ctx, ab_fem_triplet *t, int nb, const int *idx, const double *A);
/* Forget all entries, keep the capacity. */
void ab_fem_triplet_reset(ab_fem_triplet *t);
int ab_fem_triplet_n(const ab_fem_triplet *t);
size_t ab_fem_triplet_nnz(const ab_fem_triplet *t);

/* ---- sparse matrices --------------------------------------------------------------------------- */
typedef struct ab_fem_matrix ab_fem_matrix;

/* Compress a triplet list (duplicates summed, rows sorted in each column). */
ab_status ab_fem_matrix_from_triplet(ab_ctx *ctx, const ab_fem_triplet *t, ab_fem_matrix **A);
/* Build directly from CSC arrays (copied). */
ab_status ab_fem_matrix_from_csc(ab_ctx *ctx, int n, const int *colptr, const int *rowind, const double *val,
                                 ab_fem_matrix **A);
ab_status ab_fem_matrix_copy(ab_ctx *ctx, const ab_fem_matrix *A, ab_fem_matrix **B);
/* As ab_fem_matrix_from_csc, but the values are adopted, not copied: *val (allocated with ab_malloc/ab_calloc,
 * at least colptr[n] entries; a longer block is trimmed) belongs to the matrix on success and *val is set to
 * NULL; on failure the caller still owns it. Saves the copy and its fresh memory on large assemblies. */
ab_status ab_fem_matrix_from_csc_take(ab_ctx *ctx, int n, const int *colptr, const int *rowind, double **val,
                                      ab_fem_matrix **A);
/* Copy without the exact zeros of A (diagonal entries are always kept). For work on fixed values:
 * assembled matrices keep their zeros so that patterns do not depend on values. */
ab_status ab_fem_matrix_copy_nonzero(ab_ctx *ctx, const ab_fem_matrix *A, ab_fem_matrix **B);
/* Copies B[0..k-1] of A[0..k-1] (same size) on one shared pattern: the union of their entries without the
 * exact zeros (diagonal entries kept); a union entry a matrix lacks is stored as 0. B[0] owns the pattern,
 * B[1..] refer to it (B[0] must outlive them; each is destroyed with ab_fem_matrix_destroy). Products and
 * combinations on the copies have the sums of ab_fem_matrix_copy_nonzero's, plus exact zero terms; an
 * ab_fem_lincomb over them needs no position maps and its result shares the pattern. */
ab_status ab_fem_matrix_copy_nonzero_union(ab_ctx *ctx, int k, const ab_fem_matrix *const *A, ab_fem_matrix **B);
void ab_fem_matrix_destroy(ab_fem_matrix **A);
int ab_fem_matrix_n(const ab_fem_matrix *A);
size_t ab_fem_matrix_nnz(const ab_fem_matrix *A);
/* Read-only CSC view (colptr has n+1 entries). */
void ab_fem_matrix_csc(const ab_fem_matrix *A, const int **colptr, const int **rowind, const double **val);
/* Value A(i, j) (0 when not in the pattern). O(log nnz per column). */
double ab_fem_matrix_get(const ab_fem_matrix *A, int i, int j);
/* y = alpha A x + beta y. No allocation. */
void ab_fem_matrix_mult(const ab_fem_matrix *A, double alpha, const double *x, double beta, double *y);
/* y = alpha A^T x + beta y (x and y must not alias). No allocation. Column-gather loop: for a symmetric
 * matrix this is the faster way to compute A x. */
void ab_fem_matrix_mult_transpose(const ab_fem_matrix *A, double alpha, const double *x, double beta, double *y);
/* x^T A y */
double ab_fem_matrix_inner(const ab_fem_matrix *A, const double *x, const double *y);
/* max |A - A^T| / max |A| (0 for an exactly symmetric matrix; skew-symmetry is measured by
 * ab_fem_matrix_symmetry(A, -1)). sign = +1 symmetric, -1 skew. */
double ab_fem_matrix_symmetry(const ab_fem_matrix *A, int sign);
double ab_fem_matrix_max_abs(const ab_fem_matrix *A);
/* Dense copy, column-major n x n (caller allocates n*n doubles). */
void ab_fem_matrix_to_dense(const ab_fem_matrix *A, double *out);
/* Scale all values by s (in place). */
void ab_fem_matrix_scale(ab_fem_matrix *A, double s);
/* Matrix Market coordinate real general, written atomically. `comment` may be NULL. */
ab_status ab_fem_matrix_write_mm(ab_ctx *ctx, const ab_fem_matrix *A, const char *path, const char *comment);

/* ---- linear combinations on a fixed pattern ---------------------------------------------------- */
/* ---- Factored symmetric operator A = sum_e G_e^T D_e G_e (fem/factored.c): an element stiffness kept as its
 * deformation map G_e (k x nd on nd global indices; negative indices are eliminated DOFs, dropped) and its
 * deformation stiffness D_e (k x k, row-major, k <= AB_FEM_FACTORED_KMAX). Applied without forming the sum, so
 * the cancellation of large assembled entries on smooth fields does not happen (see the file header). */
#define AB_FEM_FACTORED_KMAX 16
typedef struct ab_fem_factored ab_fem_factored;
ab_status ab_fem_factored_create(ab_ctx *ctx, int n, ab_fem_factored **F);
void ab_fem_factored_destroy(ab_fem_factored **F);
/* append one block (G copied by its non-zeros, D copied) */
ab_status ab_fem_factored_add(ab_ctx *ctx, ab_fem_factored *F, int nd, const int *idx, int k, const double *G,
                              const double *D);
int ab_fem_factored_n(const ab_fem_factored *F);
/* y = alpha A x + beta y */
void ab_fem_factored_mult(const ab_fem_factored *F, double alpha, const double *x, double beta, double *y);
/* x^T A x = sum_e (G_e x)^T D_e (G_e x) */
double ab_fem_factored_energy(const ab_fem_factored *F, const double *x);

typedef struct ab_fem_lincomb ab_fem_lincomb;

/* Set up out = sum_k c_k A_k for nterms matrices of the same size (pattern = union). */
ab_status ab_fem_lincomb_create(ab_ctx *ctx, int nterms, const ab_fem_matrix *const *A, ab_fem_lincomb **lc);
void ab_fem_lincomb_destroy(ab_fem_lincomb **lc);
/* Evaluate with coefficients c[nterms]; no allocation. Returns the internal matrix (owned by lc). */
const ab_fem_matrix *ab_fem_lincomb_eval(ab_fem_lincomb *lc, const double *c);

/* ---- Cholesky (CHOLMOD) ------------------------------------------------------------------------ */
typedef struct ab_fem_chol ab_fem_chol;

ab_status ab_fem_chol_create(ab_ctx *ctx, ab_fem_chol **ch);
void ab_fem_chol_destroy(ab_fem_chol **ch);
/* Symbolic analysis (fill-reducing ordering) of A's pattern; once per pattern. */
ab_status ab_fem_chol_analyze(ab_ctx *ctx, ab_fem_chol *ch, const ab_fem_matrix *A);
/* Numeric factorisation of A (same pattern as analysed). AB_E_NOT_POSDEF when A is not positive
 * definite; ab_fem_chol_failed_column() then gives the reduced DOF where it failed. */
ab_status ab_fem_chol_factor(ab_ctx *ctx, ab_fem_chol *ch, const ab_fem_matrix *A);
int ab_fem_chol_failed_column(const ab_fem_chol *ch);
/* x = A^{-1} b; b and x of length n (may alias). Uses workspace kept in ch (no allocation after the first call). */
ab_status ab_fem_chol_solve(ab_ctx *ctx, ab_fem_chol *ch, const double *b, double *x);
/* Statistics of the last factorisation. */
typedef struct ab_fem_chol_stats {
  double analyze_seconds, factor_seconds;
  double nnz_L;   /* non-zeros in the factor */
  double flops;   /* floating-point operations of the numeric factorisation */
  int supernodal; /* 1 if CHOLMOD chose the supernodal method */
} ab_fem_chol_stats;
void ab_fem_chol_get_stats(const ab_fem_chol *ch, ab_fem_chol_stats *stats);

/* ---- LU (UMFPACK) ------------------------------------------------------------------------------ */
typedef struct ab_fem_lu ab_fem_lu;

ab_status ab_fem_lu_create(ab_ctx *ctx, ab_fem_lu **lu);
void ab_fem_lu_destroy(ab_fem_lu **lu);
ab_status ab_fem_lu_analyze(ab_ctx *ctx, ab_fem_lu *lu, const ab_fem_matrix *A);
/* AB_E_SINGULAR when A is singular. */
ab_status ab_fem_lu_factor(ab_ctx *ctx, ab_fem_lu *lu, const ab_fem_matrix *A);
/* x = A^{-1} b (transpose = 1: x = A^{-T} b). */
ab_status ab_fem_lu_solve(ab_ctx *ctx, ab_fem_lu *lu, const double *b, double *x, int transpose);

#ifdef __cplusplus
}
#endif
#endif /* AB_FEM_H */
