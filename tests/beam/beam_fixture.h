/* Test fixture: blade models built directly in C (no reader), and mode helpers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 * Include after ab_test.h. */
#ifndef BEAM_FIXTURE_H
#define BEAM_FIXTURE_H

#include <lapacke.h>

#include "beam/ab_beam.h"
#include "modal/ab_modal.h"

#define BF_MAXST 8

typedef struct bf_model {
  ab_input_model m;
  double col[AB_INPUT_NCOL][BF_MAXST];
  ab_input_point_mass pm[4];
  double nodes[64];
} bf_model;

/* Uniform blade from `offset` to `offset + L` (2 stations), clamped root, factors 1. */
AB_TEST_MAYBE_UNUSED static void bf_uniform(bf_model *f, double offset, double L, double mass, double EIf, double EIl,
                                            double GJ, double EA, double If, double Il, int nel) {
  memset(f, 0, sizeof *f);
  f->m.name = (char *)"fixture";
  f->m.format = "yaml";
  f->m.rotor.blades = 1;
  f->m.rotor.radius = offset + L;
  f->m.root.type = AB_INPUT_ROOT_CLAMPED;
  f->m.root.offset = offset;
  f->m.n_elements = nel;
  f->m.sections.n = 2;
  f->m.structure.stiffness_factor = 1;
  f->m.structure.f_flap = f->m.structure.f_lag = f->m.structure.f_torsion = f->m.structure.f_axial = 1;
  f->m.structure.f_mass = f->m.structure.f_damping = 1;
  f->m.point_masses = f->pm;
  {
    double v[] = {offset, mass, EIf, EIl, GJ, EA};
    int c[] = {AB_INPUT_COL_R,      AB_INPUT_COL_MASS, AB_INPUT_COL_EI_FLAP,
               AB_INPUT_COL_EI_LAG, AB_INPUT_COL_GJ,   AB_INPUT_COL_EA};
    for (int k = 0; k < 6; k++) {
      f->m.sections.col[c[k]] = f->col[c[k]];
      f->col[c[k]][0] = f->col[c[k]][1] = v[k];
    }
    f->col[AB_INPUT_COL_R][1] = offset + L;
  }
  f->m.sections.col[AB_INPUT_COL_I_FLAP] = f->col[AB_INPUT_COL_I_FLAP];
  f->m.sections.col[AB_INPUT_COL_I_LAG] = f->col[AB_INPUT_COL_I_LAG];
  f->col[AB_INPUT_COL_I_FLAP][0] = f->col[AB_INPUT_COL_I_FLAP][1] = If;
  f->col[AB_INPUT_COL_I_LAG][0] = f->col[AB_INPUT_COL_I_LAG][1] = Il;
}

/* Set a column to the given station values (n = m.sections.n). */
AB_TEST_MAYBE_UNUSED static void bf_col(bf_model *f, int c, const double *v) {
  f->m.sections.col[c] = f->col[c];
  for (int i = 0; i < f->m.sections.n; i++) f->col[c][i] = v[i];
}

/* BModes CertTest01's mid-span section (blade_sec_props.dat, sec_loc 0.47368) as a uniform blade: hub 1.75 m,
 * R 35 m, 60 rpm, clamped, signs as the BModes import makes them (twist -3.1 deg, c.g. 0.164 m aft), sc = tc = 0
 * (the c.g.-offset blade of issue 15). */
AB_TEST_MAYBE_UNUSED static void bf_test01_midspan(bf_model *f, int nel) {
  const double tw[2] = {-3.1 * AB_DEG, -3.1 * AB_DEG}, cg[2] = {-0.164, -0.164};
  bf_uniform(f, 1.75, 35.0 - 1.75, 138.123, 75.23e6, 255.87e6, 8.48e6, 1809.6e6, 1.635, 28.387, nel);
  f->m.name = (char *)"Test01 mid-span section, uniform";
  f->m.rotor.omega = 2 * AB_PI;
  bf_col(f, AB_INPUT_COL_TWIST, tw);
  bf_col(f, AB_INPUT_COL_CG_OFFSET, cg);
}

/* Lowest n modes at (H = 1, Omega) by ARPACK (ab_modal), classified. */
AB_TEST_MAYBE_UNUSED static ab_modal_result *bf_modes(ab_ctx *ctx, const ab_beam *b, double Omega, int n) {
  ab_modal_opts o;
  ab_modal_sym *s = NULL;
  ab_modal_result *res = NULL;
  ab_modal_opts_default(&o);
  o.n_modes = n;
  if (ab_modal_sym_create(ctx, ab_beam_M(b), ab_beam_Ke(b), ab_beam_Komega(b), &o, &s) != AB_OK ||
      ab_modal_result_create(ctx, ab_beam_n_dof(b), n, &res) != AB_OK ||
      ab_modal_sym_solve(ctx, s, 1.0, Omega, res) != AB_OK ||
      ab_modal_classify(ctx, res, ab_beam_M(b), ab_beam_dof_kind(b)) != AB_OK) {
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
    ab_modal_result_destroy(&res);
  }
  ab_modal_sym_destroy(&s);
  return res;
}

/* omega (rad/s) of the k-th (1-based) mode of a kind; NAN if absent */
AB_TEST_MAYBE_UNUSED static double bf_kind_omega(const ab_modal_result *r, ab_beam_kind kind, int k) {
  if (!r) return NAN;
  for (int i = 0; i < r->n; i++)
    if (r->kind[i] == kind && r->order[i] == k) return r->omega[i];
  return NAN;
}

/* Dense generalized eigenvalues of (Ke + Omega^2 Kw, M) by LAPACKE dsygvd, ascending, into w (n_dof);
 * vectors (column-major n x n) into V when not NULL. Returns 0 on success. */
AB_TEST_MAYBE_UNUSED static int bf_dense(const ab_beam *b, double Omega, double *w, double *V) {
  int n = ab_beam_n_dof(b), info;
  double *K = malloc(sizeof(double) * (size_t)n * (size_t)n), *M = malloc(sizeof(double) * (size_t)n * (size_t)n);
  double *W = malloc(sizeof(double) * (size_t)n * (size_t)n);
  ab_fem_matrix_to_dense(ab_beam_Ke(b), K);
  ab_fem_matrix_to_dense(ab_beam_Komega(b), W);
  for (long i = 0; i < (long)n * n; i++) K[i] += Omega * Omega * W[i];
  ab_fem_matrix_to_dense(ab_beam_M(b), M);
  info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, V ? 'V' : 'N', 'U', n, K, n, M, n, w);
  if (V && info == 0) memcpy(V, K, sizeof(double) * (size_t)n * (size_t)n);
  free(K);
  free(M);
  free(W);
  return info;
}

#endif
