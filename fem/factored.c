/* aeroblade fem: a symmetric operator kept as its element factors, A = sum_e G_e^T D_e G_e.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Why: an assembled fourth-order stiffness stores entries ~ EI / h^3 whose combinations for a smooth field
 * cancel down to EI / L^3 per unit displacement, so its entry rounding costs eps (L/h)^4 in the lowest
 * eigenvalues (a 1 % error at 10,000 beam elements, beam/README.md). Kept as element deformations g = G_e x
 * (differences of nodal values, each with absolute error eps |x|, against g ~ (h/L)^2 |x|) times the element's
 * deformation stiffness D_e, the same operator loses only eps (L/h)^2, and its energy x^T A x = sum g^T D g is a
 * sum of positive terms. G_e is stored by its non-zeros. */
#include <string.h>

#include "fem/fem_impl.h"

struct ab_fem_factored {
  int n;
  int nb, cap;         /* blocks */
  int *k;              /* nb: rows of G_e (deformations) */
  size_t *gofs, *dofs; /* nb + 1: offsets into the G non-zeros and into D */
  size_t gnz, gcap, dnz, dcap;
  int *grow, *gcol; /* G non-zeros: row within the block, global column */
  double *gval, *D; /* G values; D_e row-major k x k */
};

ab_status ab_fem_factored_create(ab_ctx *ctx, int n, ab_fem_factored **F) {
  ab_status st = AB_OK;
  ab_fem_factored *f = NULL;
  AB_CHECK(F != NULL && n >= 0, AB_E_USAGE, "ab_fem_factored_create: bad arguments (n = %d)", n);
  *F = NULL;
  AB_ALLOC(f, 1);
  f->n = n;
  AB_ALLOC(f->gofs, 1);
  AB_ALLOC(f->dofs, 1);
  *F = f;
  f = NULL;
cleanup:
  ab_fem_factored_destroy(&f);
  return st;
}

void ab_fem_factored_destroy(ab_fem_factored **F) {
  ab_fem_factored *f;
  if (!F || !*F) return;
  f = *F;
  ab_free(f->k);
  ab_free(f->gofs);
  ab_free(f->dofs);
  ab_free(f->grow);
  ab_free(f->gcol);
  ab_free(f->gval);
  ab_free(f->D);
  ab_free(f);
  *F = NULL;
}

int ab_fem_factored_n(const ab_fem_factored *F) { return F ? F->n : 0; }

static ab_status grow(ab_ctx *ctx, void **p, size_t need, size_t *cap, size_t elsize) {
  size_t c = *cap ? *cap : 64;
  void *q;
  if (need <= *cap) return AB_OK;
  while (c < need) c *= 2;
  q = ab_realloc(ctx, *p, c * elsize);
  if (!q) return AB_E_NOMEM;
  *p = q;
  *cap = c;
  return AB_OK;
}

ab_status ab_fem_factored_add(ab_ctx *ctx, ab_fem_factored *F, int nd, const int *idx, int k, const double *G,
                              const double *D) {
  ab_status st = AB_OK;
  size_t gn = 0, c;
  AB_CHECK(F && idx && G && D && nd > 0 && k > 0 && k <= AB_FEM_FACTORED_KMAX, AB_E_USAGE,
           "ab_fem_factored_add: bad arguments (k = %d, at most %d)", k, AB_FEM_FACTORED_KMAX);
  for (int j = 0; j < nd; j++)
    AB_CHECK(idx[j] < F->n, AB_E_USAGE, "ab_fem_factored_add: index %d out of range (n = %d)", idx[j], F->n);
  for (int r = 0; r < k; r++)
    for (int j = 0; j < nd; j++) gn += idx[j] >= 0 && G[r * nd + j] != 0;
  if (F->nb == F->cap) {
    int nc = F->cap ? 2 * F->cap : 64;
    size_t cc = (size_t)F->cap;
    void *p = F->k;
    AB_TRY(grow(ctx, &p, (size_t)nc, &cc, sizeof *F->k));
    F->k = p;
    cc = (size_t)F->cap + 1, p = F->gofs;
    AB_TRY(grow(ctx, &p, (size_t)nc + 1, &cc, sizeof *F->gofs));
    F->gofs = p;
    cc = (size_t)F->cap + 1, p = F->dofs;
    AB_TRY(grow(ctx, &p, (size_t)nc + 1, &cc, sizeof *F->dofs));
    F->dofs = p;
    F->cap = nc;
  }
  c = F->gcap;
  {
    void *p = F->grow;
    AB_TRY(grow(ctx, &p, F->gnz + gn, &c, sizeof *F->grow));
    F->grow = p;
    c = F->gcap, p = F->gcol;
    AB_TRY(grow(ctx, &p, F->gnz + gn, &c, sizeof *F->gcol));
    F->gcol = p;
    c = F->gcap, p = F->gval;
    AB_TRY(grow(ctx, &p, F->gnz + gn, &c, sizeof *F->gval));
    F->gval = p;
    F->gcap = c;
    p = F->D;
    AB_TRY(grow(ctx, &p, F->dnz + (size_t)k * k, &F->dcap, sizeof *F->D));
    F->D = p;
  }
  for (int r = 0; r < k; r++)
    for (int j = 0; j < nd; j++)
      if (idx[j] >= 0 && G[r * nd + j] != 0) {
        F->grow[F->gnz] = r;
        F->gcol[F->gnz] = idx[j];
        F->gval[F->gnz++] = G[r * nd + j];
      }
  memcpy(F->D + F->dnz, D, sizeof *D * (size_t)k * k);
  F->dnz += (size_t)k * k;
  F->k[F->nb] = k;
  F->nb++;
  F->gofs[F->nb] = F->gnz;
  F->dofs[F->nb] = F->dnz;
cleanup:
  return st;
}

/* g = G_b x (k values) */
static void deform(const ab_fem_factored *F, int b, const double *x, double *g) {
  for (int r = 0; r < F->k[b]; r++) g[r] = 0.0;
  for (size_t p = F->gofs[b]; p < F->gofs[b + 1]; p++) g[F->grow[p]] += F->gval[p] * x[F->gcol[p]];
}

void ab_fem_factored_mult(const ab_fem_factored *F, double alpha, const double *x, double beta, double *y) {
  double g[AB_FEM_FACTORED_KMAX], f[AB_FEM_FACTORED_KMAX];
  if (beta == 0.0)
    memset(y, 0, sizeof *y * (size_t)F->n);
  else if (beta != 1.0)
    for (int i = 0; i < F->n; i++) y[i] *= beta;
  for (int b = 0; b < F->nb; b++) {
    const int k = F->k[b];
    const double *D = F->D + F->dofs[b];
    deform(F, b, x, g);
    for (int r = 0; r < k; r++) {
      double v = 0.0;
      for (int c = 0; c < k; c++) v += D[r * k + c] * g[c];
      f[r] = alpha * v;
    }
    for (size_t p = F->gofs[b]; p < F->gofs[b + 1]; p++) y[F->gcol[p]] += F->gval[p] * f[F->grow[p]];
  }
}

double ab_fem_factored_energy(const ab_fem_factored *F, const double *x) {
  double g[AB_FEM_FACTORED_KMAX], e = 0.0;
  for (int b = 0; b < F->nb; b++) {
    const int k = F->k[b];
    const double *D = F->D + F->dofs[b];
    deform(F, b, x, g);
    for (int r = 0; r < k; r++)
      for (int c = 0; c < k; c++) e += g[r] * D[r * k + c] * g[c];
  }
  return e;
}
