/* Reduced blade of a model: beam assembly, rotating modes (ARPACK), modal reduction at the aero stations.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>

#include "coupling/ab_coupling.h"

void ab_coupling_blade_destroy(ab_coupling_blade **blade) {
  if (!blade || !*blade) return;
  ab_modal_reduced_destroy(&(*blade)->red);
  ab_modal_result_destroy(&(*blade)->modes);
  ab_beam_destroy(&(*blade)->beam);
  ab_free(*blade);
  *blade = NULL;
}

ab_status ab_coupling_blade_build(ab_ctx *ctx, const ab_input_model *model, const ab_beam_opts *bopts, int n_modes,
                                  double H, double omega, ab_coupling_blade **blade) {
  ab_status st = AB_OK;
  ab_coupling_blade *b = NULL;
  ab_modal_sym *sym = NULL;
  double *st_r = NULL;
  ab_beam_opts bo;
  ab_modal_opts mo;
  ab_modal_reduce_opts ro;
  AB_CHECK(model && blade, AB_E_USAGE, "ab_coupling_blade_build: NULL argument");
  *blade = NULL;
  AB_ALLOC(b, 1);
  if (bopts)
    bo = *bopts;
  else
    ab_beam_opts_default(&bo);
  AB_TRY(ab_beam_create(ctx, model, &bo, &b->beam));
  ab_modal_reduce_opts_default(&ro, model);
  if (n_modes > 0) ro.n_modes = n_modes;
  if (ro.n_modes <= 0 && ro.max_per_rev <= 0.0) ro.n_modes = 8;
  if (H > 0.0) ro.H = H;
  if (omega > 0.0) ro.omega = omega;
  const int n_dof = ab_beam_n_dof(b->beam);
  ab_modal_opts_default(&mo);
  mo.n_modes = ro.n_modes > 0 ? ro.n_modes : 30;
  if (mo.n_modes > n_dof) mo.n_modes = n_dof;
  AB_CHECK(ro.n_modes <= n_dof, AB_E_USAGE, "%d modes asked, the beam has %d DOFs", ro.n_modes, n_dof);
  AB_TRY(ab_modal_structural_check(ctx, model, b->beam, &mo, ro.H)); /* a zero-stiffness span: exit 2, not a model */
  AB_TRY(ab_modal_sym_create_beam(ctx, b->beam, &mo, &sym));
  AB_TRY(ab_modal_result_create(ctx, n_dof, mo.n_modes, &b->modes));
  AB_TRY(ab_modal_sym_solve(ctx, sym, ro.H, ro.omega, b->modes));
  /* the blade-element stations of aero/: midpoints of equal annuli from the root offset to the tip */
  const int ns = model->aero.stations > 0 ? model->aero.stations : 20;
  const double e = model->root.offset, R = model->rotor.radius;
  AB_ALLOC(st_r, ns);
  for (int k = 0; k < ns; k++) st_r[k] = e + (k + 0.5) * (R - e) / ns;
  AB_TRY(ab_modal_reduce(ctx, b->beam, b->modes, &ro, ns, st_r, &b->red));
  *blade = b;
  b = NULL;
cleanup:
  ab_free(st_r);
  ab_modal_sym_destroy(&sym);
  ab_coupling_blade_destroy(&b);
  return st;
}
