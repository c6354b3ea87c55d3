/* aeroblade aero: private structures shared by the aero sources (not installed, not for other modules).
 * SPDX-License-Identifier: GPL-2.0-or-later
 * Sections are owned by the airfoil/blade-element work and the inflow work: add, never rename. */
#ifndef AB_AERO_IMPL_H
#define AB_AERO_IMPL_H

#include "aero/ab_aero.h"

/* ==== INFLOW MODELS (private; inflow*.c) ========================================================= */

/* Limits of the Peters-He expansion (stack workspaces in the forcing accumulation; shape-function
 * coefficients stay well conditioned in double precision below these). */
#define AB_INFLOW_MAX_HARMONICS 24
#define AB_INFLOW_MAX_NMAX 49

/* Function table: one per model (inflow_uniform.c, inflow_peters_haquang.c, inflow_peters_he.c). */
typedef struct ab_aero_inflow_ops {
  const char *name;
  ab_status (*setup)(ab_ctx *ctx, ab_aero_inflow *f);
  void (*forcing_add)(const ab_aero_inflow *f, double r, double psi, double dr, double lift, double *F);
  void (*forcing_loads)(const ab_aero_inflow *f, double ct, double cmx, double cmy, double *F);
  ab_status (*deriv)(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                     const double *F, double *xdot);
  ab_status (*steady)(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *F, double *x,
                      ab_aero_inflow_result *res);
  double (*eval)(const ab_aero_inflow *f, const double *x, double r, double psi);
  void (*summary)(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x, ab_aero_inflow_result *res);
  ab_status (*matrices)(ab_ctx *ctx, const ab_aero_inflow *f, double chi, double *mass, double *gain);
} ab_aero_inflow_ops;

struct ab_aero_inflow {
  const ab_aero_inflow_ops *ops;
  ab_aero_inflow_opts o;
  int ns, nf;     /* states, forcing entries */
  double kg;      /* Hayden ground factor */
  int have_cache; /* skew cache of the deriv matrices */
  double chi_cache;
  double l3inv[9]; /* peters-haquang L(chi_cache)^-1, row-major (l0, ls, lc) */
  /* peters-he */
  int M, nmax, ncos, nsin;
  int *sm, *sn, *twin;  /* per state: m, n, index of the cosine twin (itself for cosine states) */
  int *coff, *ccnt;     /* per state: offset into coef, number of terms (powers m, m+2, ...) */
  double *coef;         /* shape-function coefficients */
  double *K;            /* apparent mass (2/pi) H_n^m per state */
  double *ir1, *ir2;    /* int_0^1 phi r dr, int_0^1 phi r^2 dr per state */
  double *gam;          /* Gamma over the cosine states, row-major ncos x ncos */
  double *linv_c, *linv_s; /* L^c, L^s inverses at chi_cache, column-major */
  double *lbuild;       /* workspace: L block being built / factored (ncos^2) */
  double *lwork;        /* dgetri workspace (ncos) */
  int *ipiv;            /* ncos */
  double *y, *fws, *xws; /* workspaces (ns) */
  ab_aero_inflow_stats stats;
  double *zws; /* peters-he workspace (ncos): L^c z = x solves of the mass-flow inflow in summary */
};

/* Shared helpers (inflow.c). */
/* Momentum inflow u solving u = CT / (2 sqrt(mu^2 + (lambda_f + u)^2)) by Newton. */
ab_status ab_aero_inflow_momentum(ab_ctx *ctx, const ab_aero_inflow_opts *o, double mu, double lambda_f, double ct,
                             double *u, int *iters);
/* Mass-flow parameters for the out-of-ground-equivalent momentum inflow u: V_T, V (seed 004 eqs 15-16), chi. */
void ab_aero_inflow_mass_flow(double mu, double lambda_f, double u, double *vt, double *v, double *chi);

extern const ab_aero_inflow_ops ab_aero_inflow_ops_uniform;
extern const ab_aero_inflow_ops ab_aero_inflow_ops_peters_haquang;
extern const ab_aero_inflow_ops ab_aero_inflow_ops_peters_he;

/* Forcing {CT, CMx, CMy} shared by the uniform and Peters-HaQuang models (inflow.c). */
void ab_aero_inflow_loads3_forcing_add(const ab_aero_inflow *f, double r, double psi, double dr, double lift, double *F);
void ab_aero_inflow_loads3_forcing_loads(const ab_aero_inflow *f, double ct, double cmx, double cmy, double *F);

/* ==== END INFLOW MODELS ========================================================================== */

#endif /* AB_AERO_IMPL_H */
