/* Structural sanity of a blade's stiffness: zero-frequency modes are a mechanism. Legitimate for an unsprung hinge
 * (rigid modes: a warning); impossible for a clamped root, where they mean a singular stiffness (a span with ~zero
 * stiffness or a missing constraint): AB_E_SINGULAR, located at the section table.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <stdio.h>

#include "modal/ab_modal.h"

static const char *kind_name(ab_beam_kind k) {
  static const char *name[AB_BEAM_NKIND] = {"axial", "lag", "flap", "torsion"};
  return (int)k >= 0 && (int)k < AB_BEAM_NKIND ? name[k] : "unknown";
}

/* Negative omega^2 beyond rounding (below -10 eps sref): a static instability (divergence), not modes. */
static ab_status negative_modes(ab_ctx *ctx, const ab_modal_result *res, double H, double omega, double sref) {
  int nneg = 0, len = 0;
  char list[256];
  list[0] = '\0';
  for (int k = 0; k < res->n; k++) {
    if (!(res->omega2[k] < -10 * 2.220446049250313e-16 * sref)) continue;
    if (nneg < 3 && len < (int)sizeof list)
      len += snprintf(list + len, sizeof list - (size_t)len, "%smode %d (%s, %s) omega^2 = %.6g rad^2/s^2",
                      nneg ? "; " : "", k + 1, res->label[k], kind_name(res->kind[k]), res->omega2[k]);
    nneg++;
  }
  if (nneg == 0) return AB_OK;
  return AB_ERR(ctx, AB_E_NUMERIC,
                "static instability (divergence) at rotor speed %.6g rad/s (%.6g rpm), H = %g: K = H Ke + Omega^2 "
                "Komega is not positive definite, %d negative eigenvalue%s among the %d modes computed: %s%s; spin "
                "softening exceeds the stiffness there, so these are not vibration modes: lower the rotor speed (rpm "
                "or rad/s?)",
                omega, omega / AB_RPM, H, nneg, nneg > 1 ? "s" : "", res->n, list, nneg > 3 ? "; ..." : "");
}

ab_status ab_modal_zero_modes(ab_ctx *ctx, const ab_input_model *model, const ab_beam *beam, const ab_modal_result *res,
                              double H, double omega) {
  ab_status st = AB_OK;
  double sref = 0;
  const ab_fem_matrix *Ke = ab_beam_Ke(beam), *Kw = ab_beam_Komega(beam), *Mm = ab_beam_M(beam);
  /* rounding puts a true zero eigenvalue at ~ eps max_i K_ii / M_ii: below 10 eps of that scale, omega^2 is zero */
  for (int i = 0; i < ab_beam_n_dof(beam); i++) {
    double mii = ab_fem_matrix_get(Mm, i, i);
    double kii = H * ab_fem_matrix_get(Ke, i, i) + omega * omega * ab_fem_matrix_get(Kw, i, i);
    if (mii > 0) sref = fmax(sref, fabs(kii) / mii);
  }
  AB_TRY(negative_modes(ctx, res, H, omega, sref));
  /* solves refined on the factored Ke (stats.n_refine > 0) resolve the lowest eigenvalues to eps (L/h)^2 of the
     assembled scale instead of eps (L/h)^4 (fem/factored.c), so their rounding floor is (h/L)^2 lower */
  if (res->stats.n_refine > 0 && ab_beam_roundoff_bound(beam) > 0)
    sref *= sqrt(2.220446049250313e-16 / ab_beam_roundoff_bound(beam));
  for (int k = 0; k < res->n; k++) {
    if (!(fabs(res->omega2[k]) <= 10 * 2.220446049250313e-16 * sref)) continue;
    if (model->root.type == AB_INPUT_ROOT_CLAMPED) {
      st = AB_ERR_AT(
          ctx, AB_E_SINGULAR, model->sections.loc,
          "the stiffness is singular: mode %d (%s) has zero frequency although the root is clamped: look for a "
          "span with (near) zero EI_flap, EI_lag, GJ or EA in the section table, or a missing constraint",
          k + 1, res->label[k]);
      goto cleanup;
    }
    ab_warn_set(ctx, model->root.loc, "mode %d (%s) has zero frequency: a rigid-body mode of the unsprung hinge", k + 1,
                res->label[k]);
  }
cleanup:
  return st;
}

/* A clamped blade whose structural stiffness H Ke is singular (a span of ~zero stiffness) is a modelling error at any
 * rotor speed (issue 8): rotation hides it (centrifugal stiffening) or turns it into spurious roots (spin softening of
 * the free span: 0 Hz with damping -1 on the gyroscopic path, -Omega on the symmetric one). So the undamped problem at
 * rest is solved first with ab_modal_zero_modes' test and message. That solve runs in a scratch context: if it fails
 * for another reason, the caller's own solve goes on and reports its problems. */
ab_status ab_modal_structural_check(ab_ctx *ctx, const ab_input_model *model, const ab_beam *beam,
                                    const ab_modal_opts *mo, double H) {
  ab_status st = AB_OK;
  ab_ctx *scratch = NULL;
  ab_modal_sym *sym = NULL;
  ab_modal_result *res = NULL;
  if (model->root.type != AB_INPUT_ROOT_CLAMPED) return AB_OK;
  if (ab_ctx_create(&scratch) != AB_OK) goto cleanup;
  if (ab_modal_result_create(scratch, ab_beam_n_dof(beam), mo->n_modes, &res) != AB_OK) goto cleanup;
  if (ab_modal_sym_create_beam(scratch, beam, mo, &sym) != AB_OK) goto cleanup;
  if (ab_modal_sym_solve(scratch, sym, H, 0.0, res) != AB_OK) goto cleanup;
  if (ab_modal_classify(scratch, res, ab_beam_M(beam), ab_beam_dof_kind(beam)) != AB_OK) goto cleanup;
  st = ab_modal_zero_modes(ctx, model, beam, res, H, 0.0);
cleanup:
  ab_modal_result_destroy(&res);
  ab_modal_sym_destroy(&sym);
  ab_ctx_destroy(&scratch);
  return st;
}

/* K(Omega) = H Ke + Omega^2 Komega positive definite at the rotor speed: the undamped problem solved there (scratch
 * context; mo->n_modes modes) and its negative omega^2 refused as ab_modal_zero_modes does. For the gyroscopic and
 * damped solves, which would otherwise show a divergence as zero-frequency roots with damping -1. */
ab_status ab_modal_static_check(ab_ctx *ctx, const ab_beam *beam, const ab_modal_opts *mo, double H, double omega) {
  ab_status st = AB_OK;
  ab_ctx *scratch = NULL;
  ab_modal_sym *sym = NULL;
  ab_modal_result *res = NULL;
  double sref = 0;
  const ab_fem_matrix *Ke = ab_beam_Ke(beam), *Kw = ab_beam_Komega(beam), *Mm = ab_beam_M(beam);
  if (omega == 0.0) return AB_OK;
  if (ab_ctx_create(&scratch) != AB_OK) goto cleanup;
  if (ab_modal_result_create(scratch, ab_beam_n_dof(beam), mo->n_modes, &res) != AB_OK) goto cleanup;
  if (ab_modal_sym_create_beam(scratch, beam, mo, &sym) != AB_OK) goto cleanup;
  if (ab_modal_sym_solve(scratch, sym, H, omega, res) != AB_OK) goto cleanup;
  if (ab_modal_classify(scratch, res, Mm, ab_beam_dof_kind(beam)) != AB_OK) goto cleanup;
  for (int i = 0; i < ab_beam_n_dof(beam); i++) {
    double mii = ab_fem_matrix_get(Mm, i, i);
    double kii = H * ab_fem_matrix_get(Ke, i, i) + omega * omega * ab_fem_matrix_get(Kw, i, i);
    if (mii > 0) sref = fmax(sref, fabs(kii) / mii);
  }
  st = negative_modes(ctx, res, H, omega, sref);
cleanup:
  ab_modal_result_destroy(&res);
  ab_modal_sym_destroy(&sym);
  ab_ctx_destroy(&scratch);
  return st;
}

/* Torsion modes need torsional inertia (docs/input-format.md "Section table"). */
ab_status ab_modal_torsion_inertia_check(ab_ctx *ctx, const ab_input_model *m) {
  const ab_input_sections *s = &m->sections;
  double sum = 0;
  for (int i = 0; i < s->n; i++) {
    if (s->col[AB_INPUT_COL_I_FLAP]) sum += fabs(s->col[AB_INPUT_COL_I_FLAP][i]);
    if (s->col[AB_INPUT_COL_I_LAG]) sum += fabs(s->col[AB_INPUT_COL_I_LAG][i]);
  }
  for (int k = 0; k < m->n_point_masses; k++) sum += fabs(m->point_masses[k].I_torsion);
  if (sum > 0) return AB_OK;
  return AB_ERR_AT(ctx, AB_E_INPUT, s->loc,
                   "the torsional inertia is zero along the whole blade (columns I_flap and I_lag absent or zero): "
                   "give I_flap and/or I_lag [kg m] to compute modes");
}
