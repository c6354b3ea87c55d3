/* ElastoDyn blade file of a model (docs/export-format.md "ElastoDyn blade file"): the distributed properties of the
 * section table and the mode-shape polynomials of the blade's first two flap modes and first edge mode.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * ElastoDyn (OpenFAST) describes each blade mode by phi(x) = sum_{k=2..6} c_k x^k over the flexible length
 * x = (r - r_root) / (R - r_root), with sum c_k = 1 (phi(1) = 1). The coefficients are fitted here to aeroblade's
 * own cantilevered modes, in the least-squares sense with that constraint: c_6 = 1 - sum_{k<6} c_k is eliminated and
 * min || sum_{k=2..5} c_k (x_i^k - x_i^6) - (phi_i - x_i^6) || solved by QR (LAPACKE dgels) over equally spaced,
 * equally weighted points x_i = i / n (i = 1..n): the unweighted fit of NREL's ModeShapePolyFitting spreadsheet
 * (Excel LINEST on the tabulated shape), with the constraint imposed exactly rather than by rescaling afterwards. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "export/ab_runtime.h"
#include "modal/ab_modal.h"

void ab_coupling_elastodyn_opts_default(ab_coupling_elastodyn_opts *o) {
  o->beam = NULL;
  o->omega = 0.0;
  o->n_fit = 100;
  o->n_modes = 12;
}

ab_status ab_coupling_elastodyn_fit(ab_ctx *ctx, int n, const double *x, const double *phi, double c[5]) {
  ab_status st = AB_OK;
  double *A = NULL, *b = NULL;
  AB_CHECK(n >= 4 && x && phi && c, AB_E_USAGE, "ab_coupling_elastodyn_fit: at least 4 points needed, got %d", n);
  AB_ALLOC(A, (size_t)n * 4);
  AB_ALLOC(b, n);
  for (int i = 0; i < n; i++) {
    const double x6 = pow(x[i], 6);
    for (int k = 0; k < 4; k++) A[i * 4 + k] = pow(x[i], k + 2) - x6;
    b[i] = phi[i] - x6;
  }
  const lapack_int info = LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', n, 4, 1, A, 4, b, 1);
  AB_CHECK(info == 0, AB_E_NUMERIC, "ElastoDyn polynomial fit: the %d fit points do not determine x^2..x^6 (dgels %d)",
           n, (int)info);
  c[4] = 1.0;
  for (int k = 0; k < 4; k++) {
    c[k] = b[k];
    c[4] -= b[k];
  }
cleanup:
  ab_free(A);
  ab_free(b);
  return st;
}

/* Modal damping ratio of sorted mode j at omega [rad/s] from the model (as ab_modal_reduce's C~), times the factor. */
static double mode_zeta(const ab_input_model *m, int j, double omega) {
  const ab_input_damping *d = &m->structure.damping;
  double z = 0.0;
  if (d->model == AB_INPUT_DAMPING_MODAL && d->n_ratio > 0)
    z = d->ratio[j < d->n_ratio ? j : (d->n_ratio == 1 ? 0 : d->n_ratio - 1)];
  else if (d->model == AB_INPUT_DAMPING_RAYLEIGH && omega > 0.0)
    z = d->eta / (2.0 * omega) + d->lambda * omega / 2.0;
  return z * m->structure.f_damping;
}

static double col(const ab_input_sections *s, ab_input_col c, int i, double dflt) {
  return s->col[c] ? s->col[c][i] : dflt;
}

ab_status ab_coupling_elastodyn_write(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_elastodyn_opts *opts,
                                      const char *path, ab_coupling_elastodyn_info *info) {
  ab_status st = AB_OK;
  ab_beam *beam = NULL;
  ab_modal_sym *sym = NULL;
  ab_modal_result *res = NULL;
  ab_atomic_file *af = NULL;
  double *x = NULL, *phi = NULL;
  ab_coupling_elastodyn_opts o;
  ab_coupling_elastodyn_info inf;
  memset(&inf, 0, sizeof inf);
  AB_CHECK(model && path, AB_E_USAGE, "ab_coupling_elastodyn_write: NULL argument");
  if (opts)
    o = *opts;
  else
    ab_coupling_elastodyn_opts_default(&o);
  AB_CHECK(o.n_fit >= 4 && o.n_modes >= 3 && o.omega >= 0.0 && isfinite(o.omega), AB_E_USAGE,
           "ElastoDyn export: n_fit >= 4, n_modes >= 3 and omega >= 0 needed (got %d, %d, %g)", o.n_fit, o.n_modes,
           o.omega);
  AB_CHECK_AT(
      model->root.type == AB_INPUT_ROOT_CLAMPED, AB_E_INPUT, model->root.loc,
      "ElastoDyn export: blade.root.type must be clamped (ElastoDyn's blade modes are cantilevered), got hinged");
  const ab_input_sections *s = &model->sections;
  const double e = model->root.offset, R = model->rotor.radius, L = R - e;
  {
    const double tol = 1e-9 * R;
    AB_CHECK_AT(fabs(s->col[AB_INPUT_COL_R][0] - e) <= tol && fabs(s->col[AB_INPUT_COL_R][s->n - 1] - R) <= tol,
                AB_E_INPUT, s->loc,
                "ElastoDyn export: the section table must run from the root offset %g m to the tip %g m (BlFract 0 "
                "to 1), got %g to %g m",
                e, R, s->col[AB_INPUT_COL_R][0], s->col[AB_INPUT_COL_R][s->n - 1]);
  }
  if (model->n_point_masses > 0)
    ab_warn_set(ctx, model->point_masses[0].loc,
                "ElastoDyn export: %d point mass(es) are in the modes but not in the blade file (ElastoDyn takes a "
                "tip mass in its main file, TipMass)",
                model->n_point_masses);

  /* the cantilevered modes at o.omega, at the model's stiffness factor */
  {
    ab_beam_opts bo;
    ab_modal_opts mo;
    if (o.beam)
      bo = *o.beam;
    else
      ab_beam_opts_default(&bo);
    AB_TRY(ab_beam_create(ctx, model, &bo, &beam));
    const double H = model->structure.stiffness_factor > 0.0 ? model->structure.stiffness_factor : 1.0;
    const int nd = ab_beam_n_dof(beam);
    ab_modal_opts_default(&mo);
    mo.n_modes = o.n_modes < nd ? o.n_modes : nd;
    AB_TRY(ab_modal_structural_check(ctx, model, beam, &mo, H));
    AB_TRY(ab_modal_sym_create_beam(ctx, beam, &mo, &sym));
    AB_TRY(ab_modal_result_create(ctx, nd, mo.n_modes, &res));
    AB_TRY(ab_modal_sym_solve(ctx, sym, H, o.omega, res));
    AB_TRY(ab_modal_classify(ctx, res, ab_beam_M(beam), ab_beam_dof_kind(beam)));
  }
  /* flap 1, flap 2, edge 1: the modes the classification labels 1F, 2F, 1L; the fitted component is the flap
   * displacement w for flap modes and the lag (edgewise) displacement v for the edge mode, in the blade frame */
  AB_ALLOC(x, o.n_fit);
  AB_ALLOC(phi, o.n_fit);
  for (int i = 0; i < o.n_fit; i++) x[i] = (double)(i + 1) / o.n_fit;
  {
    static const ab_beam_kind want_kind[3] = {AB_BEAM_KIND_FLAP, AB_BEAM_KIND_FLAP, AB_BEAM_KIND_LAG};
    static const int want_order[3] = {1, 2, 1};
    static const char *const names[3] = {"flap 1", "flap 2", "edge 1"};
    for (int m = 0; m < 3; m++) {
      int j = -1;
      for (int k = 0; k < res->n && j < 0; k++)
        if (res->kind[k] == want_kind[m] && res->order[k] == want_order[m]) j = k;
      AB_CHECK(j >= 0, AB_E_NUMERIC,
               "ElastoDyn export: no %s mode among the lowest %d modes (raise the number of modes searched)", names[m],
               res->n);
      const double *q = res->shape + (size_t)j * (size_t)ab_beam_n_dof(beam);
      const int comp = want_kind[m] == AB_BEAM_KIND_FLAP ? AB_BEAM_W : AB_BEAM_V;
      for (int i = 0; i < o.n_fit; i++) {
        double out[8];
        AB_TRY(ab_beam_eval(ctx, beam, q, e + x[i] * L, out));
        phi[i] = out[comp];
      }
      const double tip = phi[o.n_fit - 1];
      AB_CHECK(fabs(tip) > 0.0, AB_E_NUMERIC, "ElastoDyn export: the %s mode has no tip displacement to normalise by",
               names[m]);
      for (int i = 0; i < o.n_fit; i++) phi[i] /= tip;
      AB_TRY(ab_coupling_elastodyn_fit(ctx, o.n_fit, x, phi, inf.coef[m]));
      double rms = 0.0;
      for (int i = 0; i < o.n_fit; i++) {
        double p = 0.0;
        for (int k = 0; k < 5; k++) p += inf.coef[m][k] * pow(x[i], k + 2);
        rms += (p - phi[i]) * (p - phi[i]);
      }
      inf.rms[m] = sqrt(rms / o.n_fit);
      inf.freq_hz[m] = res->omega[j] / (2.0 * AB_PI);
      inf.zeta[m] = mode_zeta(model, j, res->omega[j]);
      inf.mode[m] = j;
    }
  }
  inf.omega = o.omega;
  inf.stations = s->n;

  /* the file, in ElastoDyn's current layout (no PitchAxis column) */
  AB_TRY(ab_atomic_file_open(ctx, path, &af));
  {
    FILE *f = ab_atomic_file_stream(af);
    const double Hs = model->structure.stiffness_factor > 0.0 ? model->structure.stiffness_factor : 1.0;
    const double ffl = Hs * model->structure.f_flap, fed = Hs * model->structure.f_lag, fm = model->structure.f_mass;
    fprintf(f, "------- ELASTODYN V1.00.* INDIVIDUAL BLADE INPUT FILE --------------------------\n");
    fprintf(f,
            "aeroblade %s: %s (%s); modes at %g rpm, cantilevered at BlFract 0: flap 1 %.6g Hz, flap 2 %.6g Hz, "
            "edge 1 %.6g Hz\n",
            AB_VERSION_STRING, model->name && model->name[0] ? model->name : "blade", model->path ? model->path : "",
            o.omega * 30.0 / AB_PI, inf.freq_hz[0], inf.freq_hz[1], inf.freq_hz[2]);
    fprintf(f, "---------------------- BLADE PARAMETERS ----------------------------------------\n");
    fprintf(f, "%11d   NBlInpSt    - Number of blade input stations (-)\n", s->n);
    fprintf(f, "%11.6g   BldFlDmp(1) - Blade flap mode #1 structural damping in percent of critical (%%)\n",
            100.0 * inf.zeta[0]);
    fprintf(f, "%11.6g   BldFlDmp(2) - Blade flap mode #2 structural damping in percent of critical (%%)\n",
            100.0 * inf.zeta[1]);
    fprintf(f, "%11.6g   BldEdDmp(1) - Blade edge mode #1 structural damping in percent of critical (%%)\n",
            100.0 * inf.zeta[2]);
    fprintf(f, "---------------------- BLADE ADJUSTMENT FACTORS --------------------------------\n");
    fprintf(f, "%11d   FlStTunr(1) - Blade flapwise modal stiffness tuner, 1st mode (-)\n", 1);
    fprintf(f, "%11d   FlStTunr(2) - Blade flapwise modal stiffness tuner, 2nd mode (-)\n", 1);
    fprintf(f, "%11d   AdjBlMs     - Factor to adjust blade mass density (-)\n", 1);
    fprintf(f, "%11d   AdjFlSt     - Factor to adjust blade flap stiffness (-)\n", 1);
    fprintf(f, "%11d   AdjEdSt     - Factor to adjust blade edge stiffness (-)\n", 1);
    fprintf(f, "---------------------- DISTRIBUTED BLADE PROPERTIES ----------------------------\n");
    fprintf(f, "%15s %22s %22s %22s %23s\n", "BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff");
    fprintf(f, "%14s %22s %22s %22s %23s\n", "(-)", "(deg)", "(kg/m)", "(Nm^2)", "(Nm^2)");
    for (int i = 0; i < s->n; i++) {
      double bf = (s->col[AB_INPUT_COL_R][i] - e) / L;
      if (i == 0) bf = 0.0;
      if (i == s->n - 1) bf = 1.0;
      /* aeroblade's twist is nose-up positive; ElastoDyn's StrcTwst is positive toward feather (docs/bmodes.md) */
      const double tw = -col(s, AB_INPUT_COL_TWIST, i, 0.0) / AB_DEG;
      fprintf(f, " %.15E  %.15E  %.15E  %.15E  %.15E\n", bf, tw == 0.0 ? 0.0 : tw, fm * s->col[AB_INPUT_COL_MASS][i],
              ffl * s->col[AB_INPUT_COL_EI_FLAP][i], fed * s->col[AB_INPUT_COL_EI_LAG][i]);
    }
    fprintf(f, "---------------------- BLADE MODE SHAPES ---------------------------------------\n");
    static const char *const sh[3] = {"BldFl1Sh", "BldFl2Sh", "BldEdgSh"};
    static const char *const what[3] = {"Flap mode 1,", "Flap mode 2,", "Edge mode 1,"};
    for (int m = 0; m < 3; m++)
      for (int k = 0; k < 5; k++)
        fprintf(f, "%14.7g   %s(%d) - %-12s coeff of x^%d\n", inf.coef[m][k], sh[m], k + 2, k == 0 ? what[m] : "",
                k + 2);
  }
  AB_TRY(ab_atomic_file_commit(ctx, &af));
  if (info) *info = inf;
cleanup:
  ab_atomic_file_abort(&af);
  ab_free(x);
  ab_free(phi);
  ab_modal_result_destroy(&res);
  ab_modal_sym_destroy(&sym);
  ab_beam_destroy(&beam);
  return st;
}
