/* aeroblade modal: private structures of the symmetric eigen-solver. Not included outside modal/
 * (tests of modal may include it).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_MODAL_IMPL_H
#define AB_MODAL_IMPL_H

#include "modal/ab_modal.h"

/* Largest problem the dense (LAPACKE dsygvd) path accepts: it stores two n x n matrices. */
#define AB_MODAL_DENSE_MAX 4000
/* Largest degenerate cluster whose shapes ab_modal_classify separates by kind (larger: left as is). */
#define AB_MODAL_CLUSTER_MAX 16

struct ab_modal_sym {
  int n;
  ab_modal_opts opts;
  const ab_fem_matrix *M, *Ke, *Komega; /* = Mc, Kec, Kwc (Komega NULL when absent) */
  ab_fem_matrix *Mc, *Kec, *Kwc;        /* copies taken at create with the exact zeros dropped */
  int dense;                            /* 1: LAPACKE path (method DENSE, or n_modes = n) */
  /* A = H Ke + Omega^2 Komega - sigma M on the union pattern; evaluated with sigma = 0 it is
   * K(H, Omega) itself (explicit zeros where only M has entries) */
  ab_fem_lincomb *lcA;
  ab_fem_chol *chol;
  ab_ctx *scratch;   /* records the expected failures of shift retries */
  double last_sigma; /* negative shift of the last successful automatic solve (0: sigma >= 0 worked) */
  double s_ref0;     /* max_i Ke_ii / M_ii: stiffness-to-mass scale of the structure */
  double warm_sigma; /* > 0: shift just below the previous solve's clustered spectrum, tried first */
  /* ARPACK workspace (nev = opts.n_modes, ncv) */
  int nev, ncv, lworkl;
  double *resid, *V, *workd, *workl, *d; /* dseupd writes the Ritz vectors into the result's shapes */
  int *select;
  /* residual workspace (K X, M X) of the dense path; the ARPACK path uses V once dseupd is done */
  double *Kx;
  /* Ke as element factors (ab_modal_sym_set_Ke_factored; referenced, NULL without): every shift-invert solve is
   * refined by preconditioned conjugate gradients on the factored operator, the assembled factor the
   * preconditioner; workspace 5 n (r, z, p, q, right-hand side) */
  const ab_fem_factored *Kf;
  double *pcg;
  int skip_zero; /* refined solves: sigma = 0 factorised but K is (near-)singular; the solve is redone below 0 */
  /* dense path */
  double *Kd, *Md, *w, *work;
  int *iwork, lwork, liwork;
};

#endif /* AB_MODAL_IMPL_H */
