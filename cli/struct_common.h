/* aeroblade CLI: helpers shared by the structural commands (modes, check, fan, hstudy).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_CLI_STRUCT_COMMON_H
#define AB_CLI_STRUCT_COMMON_H

#include "beam/ab_beam.h"
#include "cli/cli.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

typedef struct ab_cli_struct_opts {
  double omega;      /* rad/s: the model's rotor speed unless --rpm / --omega */
  double H;          /* the model's stiffness factor unless --H */
  ab_beam_opts beam; /* --element, --elements */
  int modes_given;   /* set by the command when --modes was given (refused beyond the DOF count, not clamped) */
} ab_cli_struct_opts;

/* Parse --rpm/--omega, --H, --element, --elements. Returns the number of problems (recorded in ctx). */
int ab_cli_struct_opts_parse(ab_ctx *ctx, ab_cli_args *a, const ab_input_model *m, ab_cli_struct_opts *o);
/* --dump-matrices DIR: M.mtx, Ke.mtx, Komega.mtx, G.mtx (C.mtx when damping exists) and dofs.csv (row, node, element,
 * r, dof, kind of every row of the matrices), each announced (ab_cli_wrote). */
ab_status ab_cli_dump_matrices(ab_ctx *ctx, const ab_cli_common *c, const ab_beam *b, const char *dir);
const char *ab_cli_kind_name(int kind);
/* Default number of modes of a modal command (before --modes): the model's reduction.modes, else a .bmi's modepr
 * (the modes BModes prints), else fallback. */
int ab_cli_default_modes(const ab_input_model *m, int fallback);
/* The model's per-direction stiffness, mass and damping factors (after command-line overrides) as a cJSON object
 * {"flap", "lag", "torsion", "axial", "mass", "damping"}. */
void *ab_cli_factors_json(const ab_input_model *m);
/* ab_cli_json_print for a command on a model: adds, unless the command set them, "stiffness_factor" (the model's H)
 * and "factors" (ab_cli_factors_json), then the provenance. */
void ab_cli_json_print_model(const ab_cli_common *c, const char *path, const ab_input_model *m, void *cjson_object);
/* The labels of one sweep point by the rule of ab_modal_classify (ab_modal_label_modes: the dominant energy kind,
 * numbered in increasing frequency within it), so that fan and hstudy name a mode as `modes` does at the same speed and
 * H: for nb branches with frequencies omega[b] and energy fractions energy[b * AB_BEAM_NKIND ..], order (out) the
 * branches by frequency, kind[b] and label[b] (out). */
void ab_cli_point_labels(int nb, const double *omega, const double *energy, int *order, ab_beam_kind *kind,
                         char (*label)[8]);
/* One mode as a cJSON object (docs/cli.md "modes" entry); energy has AB_BEAM_NKIND fractions; residual < 0 omitted. */
void *ab_cli_mode_json(int n, const char *label, int kind, double omega, double zeta, const double *energy,
                       double Omega, double residual);

/* --modes N given explicitly: N > the free DOF count of b is refused (AB_E_USAGE) naming the DOFs and the largest
 * valid N (every free DOF gives one mode, a hinged blade's rigid modes included). */
ab_status ab_cli_check_modes(ab_ctx *ctx, int n_modes, const ab_beam *b);
/* Whether the mesh resolves mode `order` (1-based within its kind) of kind `kind`: order <= f n_elements with
 * f = 1/2 for bending (flap, lag: cubic Hermite in both elements) and for flt's torsion and axial (quadratic), and
 * f = 1/6 for the Timoshenko element's torsion and axial (linear): measured on BO-105 at 40 against 320 elements,
 * the frequency error reaches 1 % at order 27 (0.67 n) in bending and flt torsion, at order 7 (0.17 n) in linear
 * torsion and axial; the rule keeps resolved modes below about 0.4 % (docs/cli.md "Resolved modes"). */
int ab_cli_mode_resolved(const ab_beam *b, int kind, int order);
/* The largest resolved order of kind on b's mesh (the rule of ab_cli_mode_resolved). */
int ab_cli_resolved_max_order(const ab_beam *b, int kind);
/* One warning (ctx, at loc) listing the n modes (label, kind, order; order NULL: read from the label's number, as
 * for sweep branches) the mesh does not resolve; none when all are resolved. */
void ab_cli_warn_unresolved(ab_ctx *ctx, ab_srcloc loc, const ab_beam *b, int n, const char (*label)[8],
                            const ab_beam_kind *kind, const int *order);

/* Build the blade (writing its matrices with --dump-matrices) and run a MAC-tracked sweep over np points
 * (H[i], Omega[i]); either array may be NULL: then so->H or so->omega at every point. n_modes branches.
 * *beam and *sw are the caller's to destroy (also on failure); swo receives the sweep options used. */
ab_status ab_cli_sweep(ab_ctx *ctx, const ab_cli_common *c, const ab_input_model *m, const ab_cli_struct_opts *so,
                       int n_modes, int np, const double *H, const double *Omega, ab_beam **beam, ab_modal_sweep **sw,
                       ab_modal_sweep_opts *swo);

#endif
