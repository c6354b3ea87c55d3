/* aeroblade beam: the blade as a finite-element beam in the rotating frame.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * From a model definition (input/) build the mesh, element matrices (Timoshenko or flap-lag-torsion)
 * and assemble, through fem/, the constrained global matrices
 *     M        mass
 *     Ke       structural stiffness at H = 1 (per-direction factors of the model applied)
 *     Komega   coefficient of Omega^2: centrifugal (geometric) stiffening, spin softening, propeller moment
 *     G        gyroscopic (Coriolis) matrix per unit Omega, skew-symmetric
 *     C        discrete dampers (lag damper), NULL when there is none
 * so that M q'' + (C + Omega G) q' + (H Ke + Omega^2 Komega) q = f for any Omega and H without re-assembly.
 *
 * Frame (docs/input-format.md): x radial outward, y in the rotor plane toward the leading edge, z up.
 * Node DOFs, in this order: u (axial, x), v (lag, y), w (flap, z), phi (elastic twist about x, nose-up),
 * the lag bending rotation (= v' when shear-rigid) and the flap bending rotation (= w' when shear-rigid).
 * Elements may add internal DOFs (flt: torsion mid-node, axial inner nodes).
 */
#ifndef AB_BEAM_H
#define AB_BEAM_H

#include "core/ab_core.h"
#include "fem/ab_fem.h"
#include "input/ab_input.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Node DOF slots. */
enum { AB_BEAM_U = 0, AB_BEAM_V = 1, AB_BEAM_W = 2, AB_BEAM_PHI = 3, AB_BEAM_VS = 4, AB_BEAM_WS = 5, AB_BEAM_NODE_DOF = 6 };

/* Physical kind of a DOF, for energy fractions and labels (modal/). */
typedef enum ab_beam_kind {
  AB_BEAM_KIND_AXIAL = 0,
  AB_BEAM_KIND_LAG = 1,
  AB_BEAM_KIND_FLAP = 2,
  AB_BEAM_KIND_TORSION = 3,
  AB_BEAM_NKIND = 4
} ab_beam_kind;

typedef enum ab_beam_element { AB_BEAM_TIMOSHENKO = 0, AB_BEAM_FLT = 1 } ab_beam_element;

/* Name "timoshenko" / "flt"; parse returns AB_E_USAGE for an unknown name. */
const char *ab_beam_element_name(ab_beam_element e);
ab_status ab_beam_element_parse(ab_ctx *ctx, const char *name, ab_beam_element *e);

typedef struct ab_beam_opts {
  ab_beam_element element; /* default AB_BEAM_TIMOSHENKO */
  int n_elements;          /* > 0 overrides the model's mesh with a uniform one; 0 = model's mesh */
  int n_gauss;             /* Gauss points per element; 0 = automatic (adequate for linear properties) */
  double span_rtol;        /* nodes / point masses may lie this fraction of the radius outside the section
                              table (rounding) before it is an error (default 1e-9, as the reader's) */
  double roundoff_warn;    /* warn (ctx warning) when the round-off bound of the lowest bending eigenvalues,
                              eps (L / h_min)^4, exceeds this relative accuracy (default 1e-6; 0 = never);
                              flt only: the Timoshenko element's factored Ke avoids it */
} ab_beam_opts;

void ab_beam_opts_default(ab_beam_opts *opts);

typedef struct ab_beam ab_beam;

/* Build mesh, assemble M, Ke, Komega, G (and C) once. The model must outlive the beam. */
ab_status ab_beam_create(ab_ctx *ctx, const ab_input_model *model, const ab_beam_opts *opts, ab_beam **beam);
void ab_beam_destroy(ab_beam **beam);

/* Assembled constrained matrices (owned by the beam). C is NULL without discrete dampers. */
const ab_fem_matrix *ab_beam_M(const ab_beam *b);
const ab_fem_matrix *ab_beam_Ke(const ab_beam *b);
/* The same Ke kept as element factors (fem/factored.c; Timoshenko element, NULL for flt): applied without the
 * cancellation of the assembled entries, for fine meshes (ab_modal_sym_set_Ke_factored). */
const ab_fem_factored *ab_beam_Ke_factored(const ab_beam *b);
/* eps (L / h_min)^4 (L the blade's length, h_min its shortest element): the relative round-off bound of the
 * assembled Ke's lowest bending eigenvalues (measured errors are 10-100x below it). */
double ab_beam_roundoff_bound(const ab_beam *b);
const ab_fem_matrix *ab_beam_Komega(const ab_beam *b);
const ab_fem_matrix *ab_beam_G(const ab_beam *b);
const ab_fem_matrix *ab_beam_C(const ab_beam *b);

const ab_input_model *ab_beam_model(const ab_beam *b);
ab_beam_element ab_beam_element_type(const ab_beam *b);
int ab_beam_n_elements(const ab_beam *b);
int ab_beam_n_nodes(const ab_beam *b);
const double *ab_beam_node_r(const ab_beam *b); /* m from the rotor centre */
/* Number of free (reduced) DOFs = size of the global matrices. */
int ab_beam_n_dof(const ab_beam *b);
/* Kind of each free DOF (n_dof entries). */
const ab_beam_kind *ab_beam_dof_kind(const ab_beam *b);
/* The DOF map (full <-> reduced). */
const ab_fem_dofmap *ab_beam_dofmap(const ab_beam *b);
/* Full DOF index of (node, slot), -1 if none. */
int ab_beam_node_dof(const ab_beam *b, int node, int slot);

/* Where reduced DOF i (a row of the global matrices, 0-based) sits and what it is: a node DOF (node 0-based from the
 * root, element -1) named u, v, w, phi, v', w' (v', w': the lag and flap rotations, slopes when shear-rigid), or an
 * element's internal DOF (flt: phi at the midpoint, u at 1/3 and 2/3; node -1, element 0-based) named by its kind.
 * r in m from the rotor centre. AB_E_USAGE for i outside 0 .. n_dof - 1. */
typedef struct ab_beam_dof_info {
  int node, element;
  double r;
  const char *name; /* static string */
  ab_beam_kind kind;
} ab_beam_dof_info;
ab_status ab_beam_dof_info_get(ab_ctx *ctx, const ab_beam *b, int reduced, ab_beam_dof_info *info);

/* Interpolate a reduced DOF vector x at radius r (root offset <= r <= tip) with the element shape
 * functions: out[AB_BEAM_U..AB_BEAM_WS] = u, v, w, phi, lag rotation, flap rotation, and
 * out[6] = v' , out[7] = w' (slopes dv/dx, dw/dx). */
ab_status ab_beam_eval(ab_ctx *ctx, const ab_beam *b, const double *x, double r, double out[8]);

/* Mass summary for `check` (with the model's mass factor). */
typedef struct ab_beam_summary {
  double mass;          /* kg, blade plus point masses */
  double first_moment;  /* kg m about the root (hinge or clamp) */
  double flap_inertia;  /* kg m^2 about the root: integral m (r - e)^2 dr + point masses */
  double first_moment_centre; /* kg m about the rotor centre: integral m r dr (+ point masses) */
  double root_cf_coef;  /* N s^2: root centrifugal force = root_cf_coef * Omega^2 */
} ab_beam_summary;
ab_status ab_beam_summary_get(ab_ctx *ctx, const ab_beam *b, ab_beam_summary *s);

#ifdef __cplusplus
}
#endif
#endif /* AB_BEAM_H */
