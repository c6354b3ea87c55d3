/* aeroblade CLI: one analysis point of `modes` and `trim`, shared by those commands and by `sweep`, so that a sweep
 * row is the single command's result (the same library calls with the same options).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_CLI_ANALYSIS_H
#define AB_CLI_ANALYSIS_H

#include "beam/ab_beam.h"
#include "cli/cli.h"
#include "cli/struct_common.h"
#include "coupling/ab_coupling.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

/* The modes of one structure at any (H, Omega): the beam, its eigensolver (symmetric, or the first-order
 * gyroscopic/damped one when asked for or when the model has damping) and the result; set up once, solved per point
 * (the solver keeps its symbolic factorisation). */
typedef struct ab_cli_modes_solver {
  ab_beam *beam;
  ab_modal_sym *sym;
  ab_modal_gyro *gyro;
  ab_modal_result *res;
  ab_modal_damping damp;
  ab_modal_opts mo;
  int coriolis; /* 1: the gyroscopic/damped solve */
} ab_cli_modes_solver;

/* Build the beam of model (so->beam) and the solver of n_modes modes (clamped to the DOFs unless modes_given: then
 * refused beyond them) with method mo->method; coriolis forces the gyroscopic solve; complex_shapes keeps the
 * imaginary parts of complex shapes. The solver is the caller's to clear (also on failure). */
ab_status ab_cli_modes_setup(ab_ctx *ctx, const ab_input_model *model, const ab_cli_struct_opts *so, int n_modes,
                             const ab_modal_opts *mo, int coriolis, int complex_shapes, ab_cli_modes_solver *s);
/* Solve at stiffness factor H and rotor speed omega [rad/s] as `modes` does (structural and static checks,
 * classification, zero-mode check): s->res holds the modes. */
ab_status ab_cli_modes_solve(ab_ctx *ctx, const ab_input_model *model, ab_cli_modes_solver *s, double H, double omega);
void ab_cli_modes_clear(ab_cli_modes_solver *s);

/* Trim as `trim` does: a rotor on blade bl (built from model) with options o, at advance ratio mu, trimmed to the
 * thrust coefficient ct. *rot is the caller's to destroy (also on failure). Returns the trim's status
 * (AB_E_NO_CONVERGENCE with tr filled when iterations were made). */
ab_status ab_cli_trim_point(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_blade *bl,
                            const ab_coupling_opts *o, double ct, double mu, ab_coupling_rotor **rot,
                            ab_coupling_trim_result *tr);

/* The trimmed state's JSON keys as `trim` writes them into j: controls (collective, cyclic_c, cyclic_s [deg]), ct, cq,
 * beta_0, beta_1c, beta_1s [deg]. */
struct cJSON;
void ab_cli_json_trim_state(struct cJSON *j, const ab_coupling_trim_result *tr);

/* A sweep's previous point: its periodic state and controls, the next point's first guess (have = 0: none), and its
 * trim's Jacobian (nj controls, 0: none; ab_coupling_trim_result), the next trim's first. */
typedef struct ab_cli_warm {
  int ny, have;
  double *y;
  ab_coupling_controls c;
  int nj;
  double J[9];
} ab_cli_warm;

/* One point of `stability`: a rotor on blade bl (built from model at omega) at rotor speed omega [rad/s] and advance
 * ratio mu, trimmed to the thrust coefficient ct (trim = 1) or at the collective coll [rad], its periodic state from
 * the warm start w when it has one of the same size (NULL: from rest; w is updated with this point's), then its
 * stability (options so) into *res (the caller's to destroy); *coll_out the collective used [rad]. */
ab_status ab_cli_stability_point(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_blade *bl, double omega,
                                 double mu, int trim, double ct, double coll, const ab_coupling_stab_opts *so,
                                 ab_cli_warm *w, double *coll_out, ab_coupling_stab_result **res);

#endif
