/* aeroblade linearize: the quasi-static derivatives of the hub loads and shaft torque about the trimmed (or fixed
 * collective) periodic state (coupling/linearize.c).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/analysis.h"
#include "cli/cli.h"
#include "coupling/ab_coupling.h"
#include "export/ab_runtime.h"

/* units of the derivative of output k by input i (as text) */
static void deriv_unit(int k, int i, char *buf, size_t n) {
  const char *o = k < 3 ? "N" : "N m";
  const char *in = i < 3 ? "m/s" : (i < 6 || i == 9 ? "rad/s" : "rad");
  snprintf(buf, n, "%s/(%s)", o, in);
}

ab_status ab_cli_operating_point(ab_ctx *ctx, ab_cli_args *a, const char *cmd, const ab_input_model *model,
                                 const ab_coupling_blade *bl, ab_coupling_rotor **rot, ab_coupling_trim_result *tr,
                                 int *trimmed, double *ct_out, double *mu_out) {
  ab_status st = AB_OK;
  double ct = 0.0, coll = 0.0, mu = 0.0;
  const int rct = ab_cli_opt_double(ctx, a, "ct", &ct), rco = ab_cli_opt_double(ctx, a, "collective", &coll);
  const int rm = ab_cli_opt_double(ctx, a, "mu", &mu);
  ab_coupling_opts o;
  ab_coupling_opts_default(&o);
  memset(tr, 0, sizeof *tr);
  AB_CHECK(rct >= 0 && rco >= 0 && rm >= 0, AB_E_USAGE, "%s: bad --ct, --collective or --mu", cmd);
  AB_CHECK(!(rct && rco), AB_E_USAGE, "%s: give --ct or --collective, not both", cmd);
  AB_CHECK(rct == 0 || (ct > 0.0 && ct <= 0.1), AB_E_USAGE,
           "--ct %.15g: a thrust coefficient is typically 0.002-0.02; was a percentage or CT/sigma given?", ct);
  AB_CHECK(rm == 0 || mu >= 0.0, AB_E_USAGE, "%s: --mu must be >= 0, got %g", cmd, mu);
  AB_CHECK_AT(model->aero.present, AB_E_INPUT, model->rotor.loc,
              "%s: the model has no aero block: the rotor's linear model needs its aerodynamics", cmd);
  const int trim = rct || (!rco && model->operating.has_trim);
  if (trim && !rct) ct = model->operating.trim_ct;
  if (!rm) mu = model->operating.mu;
  if (trim) {
    AB_TRY(ab_cli_trim_point(ctx, model, bl, &o, ct, mu, rot, tr));
  } else {
    ab_coupling_rev rev;
    AB_TRY(ab_coupling_rotor_create(ctx, model, bl->red, &o, rot));
    ab_coupling_rotor_set_flight(*rot, mu, ab_aero_flight_lambda_free(mu, model->operating.shaft_tilt));
    ab_coupling_controls cc;
    ab_coupling_rotor_get_controls(*rot, &cc);
    cc.collective = rco ? coll * AB_DEG : model->operating.collective;
    ab_coupling_rotor_set_controls(*rot, &cc);
    AB_TRY(ab_coupling_rotor_init(ctx, *rot, 0.0, 1));
    AB_TRY(ab_coupling_rotor_periodic(ctx, *rot, NULL, &rev));
    tr->rev = rev;
    tr->controls = cc;
    tr->converged = 1;
  }
  *trimmed = trim;
  *ct_out = ct;
  *mu_out = mu;
cleanup:
  return st;
}

ab_status ab_cli_linear_model(ab_ctx *ctx, ab_coupling_rotor *rot, ab_coupling_derivs *dv, ab_coupling_lti **lti) {
  ab_status st = AB_OK;
  ab_coupling_lti_opts lo;
  AB_TRY(ab_coupling_derivatives(ctx, rot, NULL, dv));
  ab_coupling_lti_opts_default(&lo);
  lo.gain = dv; /* forward flight: the averaged model settles where the rotor does */
  AB_TRY(ab_coupling_lti_build(ctx, rot, &lo, lti));
cleanup:
  return st;
}

int ab_cli_linearize(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_lti *lti = NULL;
  ab_coupling_trim_result tr;
  ab_coupling_derivs dv;
  double ct = 0.0, mu = 0.0;
  int modes = 0, trim = 0;
  const char *file = NULL;
  char obuf[4096];
  const int rn = ab_cli_opt_int(ctx, a, "modes", &modes), ro = ab_cli_opt_str(a, "o", &file);
  const char *path = ab_cli_positional(a, 0);
  memset(&tr, 0, sizeof tr);
  AB_CHECK(rn >= 0, AB_E_USAGE, "linearize: bad --modes");
  AB_CHECK(path, AB_E_USAGE,
           "linearize: missing MODEL (usage: aeroblade linearize MODEL [--ct X | --collective DEG] [--mu X] "
           "[-o FILE.mat|.json])");
  AB_CHECK(rn == 0 || modes >= 1, AB_E_USAGE, "linearize: --modes must be >= 1, got %d", modes);
  AB_CHECK(ro == 0 || file, AB_E_USAGE, "linearize: -o needs a FILE.mat or FILE.json");
  AB_TRY(ab_input_model_read(ctx, path, &model));
  AB_TRY(ab_coupling_blade_build(ctx, model, NULL, modes, 0.0, 0.0, &bl));
  AB_TRY(ab_cli_operating_point(ctx, a, "linearize", model, bl, &rot, &tr, &trim, &ct, &mu));
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_cli_linear_model(ctx, rot, &dv, &lti));
  const char *out = file ? ab_cli_out_path(c, file, obuf, sizeof obuf) : NULL;
  if (out) {
    AB_TRY(ab_coupling_lti_write(ctx, lti, path, out));
    ab_cli_wrote(c, out);
  }
  const double omega = ab_coupling_rotor_omega(rot);
  if (c->json) {
    cJSON *j = cJSON_CreateObject(), *t = cJSON_CreateObject();
    cJSON *d = cJSON_CreateObject(), *ins = cJSON_CreateArray(), *outs = cJSON_CreateArray(),
          *vals = cJSON_CreateArray(), *base = cJSON_CreateArray();
    cJSON_AddStringToObject(j, "command", "linearize");
    cJSON_AddStringToObject(j, "model", path);
    cJSON_AddNumberToObject(j, "rotor_speed", omega);
    cJSON_AddNumberToObject(j, "mu", mu);
    cJSON_AddBoolToObject(t, "trimmed", trim);
    if (trim) cJSON_AddNumberToObject(t, "ct_target", ct);
    ab_cli_json_trim_state(t, &tr);
    cJSON_AddNumberToObject(t, "lambda_0", tr.rev.lambda_mean);
    cJSON_AddItemToObject(j, "trim", t);
    for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++)
      cJSON_AddItemToArray(ins, cJSON_CreateString(ab_coupling_deriv_input_name(i)));
    for (int k = 0; k < AB_COUPLING_DERIV_NOUT; k++) {
      cJSON *row = cJSON_CreateArray();
      cJSON_AddItemToArray(outs, cJSON_CreateString(ab_coupling_deriv_output_name(k)));
      for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++) cJSON_AddItemToArray(row, cJSON_CreateNumber(dv.d[k][i]));
      cJSON_AddItemToArray(vals, row);
      cJSON_AddItemToArray(base, cJSON_CreateNumber(dv.base[k]));
    }
    cJSON_AddItemToObject(d, "inputs", ins);
    cJSON_AddItemToObject(d, "outputs", outs);
    cJSON_AddItemToObject(d, "values", vals);
    cJSON_AddItemToObject(d, "outputs_at_trim", base);
    cJSON_AddItemToObject(j, "derivatives", d);
    cJSON_AddNumberToObject(j, "states", lti->nx);
    cJSON_AddBoolToObject(j, "time_averaged", lti->averaged);
    if (out)
      cJSON_AddStringToObject(j, "file", out);
    else
      cJSON_AddNullToObject(j, "file");
    ab_cli_json_print_model(c, path, model, j);
  } else {
    printf("linearize %s: %.4g rad/s, mu %g, %s; collective %.4f, cyclic_c %.4f, cyclic_s %.4f deg, CT %.6f\n", path,
           omega, mu, trim ? "trimmed" : "fixed collective", tr.controls.collective / AB_DEG,
           tr.controls.cyclic_c / AB_DEG, tr.controls.cyclic_s / AB_DEG, tr.rev.ct);
    printf(
        "hub loads (fixed hub frame: X aft, Y starboard, Z up, about the rotor centre) and shaft torque Q per\n"
        "hub velocity u, v, w [m/s], rate p, q, r [rad/s] (about X, Y, Z), controls [rad], rotor speed [rad/s]:\n");
    printf("%4s %13s", "", "at trim");
    for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++) printf(" %11s", ab_coupling_deriv_input_name(i));
    printf("\n");
    for (int k = 0; k < AB_COUPLING_DERIV_NOUT; k++) {
      printf("%4s %13.6g", ab_coupling_deriv_output_name(k), dv.base[k]);
      for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++) printf(" %11.4g", dv.d[k][i]);
      printf("\n");
    }
    char u0[32], u1[32];
    deriv_unit(2, 2, u0, sizeof u0);
    deriv_unit(6, 9, u1, sizeof u1);
    printf("units: forces N and %s, moments N m and %s etc. (blade and inflow states re-equilibrated)\n", u0, u1);
    printf("linear model: %d states (multiblade coordinates), %d inputs, %d outputs, %s%s%s\n", lti->nx, lti->nu,
           lti->no, lti->averaged ? "time-averaged over the periodic orbit" : "exact (hover, axisymmetric rotor)",
           out ? "; written to " : "", out ? out : "");
  }
cleanup:
  ab_coupling_lti_destroy(&lti);
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
