/* aeroblade inflow: steady inflow of the model's inflow model under given loads (docs/cli.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 *   aeroblade inflow MODEL --ct X [--mu X] [--cmx X --cmy X] [--alpha-disk DEG] [--model NAME]
 *                    [--harmonics N] [--polynomials N] [--ground-height H] [--json]
 * The inflow model comes from the model file's aero.inflow block (uniform when absent); options override it.
 * --mu is edgewise flow at zero disk angle unless --alpha-disk (deg, positive when the free stream crosses
 * the disk downward) is given; mu defaults to the model's operating.mu. Inflow ratios on the tip speed,
 * positive down; chi (deg) is the wake skew angle from the disk normal. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aero/ab_aero.h"
#include "cli/cli.h"
#include "cli/struct_common.h"
#include "input/ab_input.h"

static int model_from_name(const char *s, ab_aero_inflow_kind *k) {
  if (strcmp(s, "uniform") == 0)
    *k = AB_AERO_INFLOW_UNIFORM;
  else if (strcmp(s, "peters-haquang") == 0)
    *k = AB_AERO_INFLOW_PETERS_HAQUANG;
  else if (strcmp(s, "peters-he") == 0)
    *k = AB_AERO_INFLOW_PETERS_HE;
  else
    return 0;
  return 1;
}

int ab_cli_inflow(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_model *model = NULL;
  ab_aero_inflow *f = NULL;
  ab_aero_inflow_opts o;
  ab_aero_inflow_flight fl = {0.0, 0.0};
  ab_aero_inflow_result r;
  double ct = 0.0, mu = 0.0, cmx = 0.0, cmy = 0.0, alpha_deg = 0.0, gh = 0.0, x[1024];
  int rct, rmu, rcx, rcy, ral, rgh, rh, rp, harm = 0, poly = 0, ns;
  const char *mname = NULL, *path = NULL;
  cJSON *o_json = NULL;

  rct = ab_cli_opt_double(ctx, a, "ct", &ct);
  rmu = ab_cli_opt_double(ctx, a, "mu", &mu);
  rcx = ab_cli_opt_double(ctx, a, "cmx", &cmx);
  rcy = ab_cli_opt_double(ctx, a, "cmy", &cmy);
  ral = ab_cli_opt_double(ctx, a, "alpha-disk", &alpha_deg);
  rgh = ab_cli_opt_double(ctx, a, "ground-height", &gh);
  rh = ab_cli_opt_int(ctx, a, "harmonics", &harm);
  rp = ab_cli_opt_int(ctx, a, "polynomials", &poly);
  ab_cli_opt_str(a, "model", &mname);
  path = ab_cli_positional(a, 0); /* after the options have consumed their values */
  if (rct < 0 || rmu < 0 || rcx < 0 || rcy < 0 || ral < 0 || rgh < 0 || rh < 0 || rp < 0) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_CHECK(path != NULL, AB_E_USAGE, "inflow: missing MODEL (usage: aeroblade inflow MODEL --ct X [--mu X])");
  AB_CHECK(rct == 1, AB_E_USAGE, "inflow: --ct X is required (thrust coefficient T / (rho pi R^2 (Omega R)^2))");
  AB_CHECK(ct >= 0.0, AB_E_USAGE, "inflow: --ct must be >= 0 (momentum theory), got %g", ct);
  AB_CHECK(rmu != 1 || mu >= 0.0, AB_E_USAGE, "inflow: --mu must be >= 0, got %g", mu);
  AB_CHECK(ral != 1 || fabs(alpha_deg) < 90.0, AB_E_USAGE, "inflow: --alpha-disk must lie in (-90, 90) deg, got %g",
           alpha_deg);
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  AB_TRY(ab_aero_inflow_opts_from_input(ctx, &model->aero, &o));
  if (mname)
    AB_CHECK(model_from_name(mname, &o.model), AB_E_USAGE,
             "inflow: --model must be uniform, peters-haquang or peters-he, got \"%s\"", mname);
  if (rh == 1) o.harmonics = harm;
  if (rp == 1) o.polynomials = poly;
  if (rgh == 1) o.ground_height = gh;
  if (rmu != 1) mu = model->operating.mu;
  fl.mu = mu;
  fl.lambda_f = mu * tan(alpha_deg * AB_DEG);
  AB_TRY(ab_aero_inflow_create(ctx, &o, &f));
  ns = ab_aero_inflow_nstates(f);
  AB_CHECK(ns <= (int)(sizeof x / sizeof x[0]), AB_E_INTERNAL, "inflow: %d states exceed the command's buffer", ns);
  AB_TRY(ab_aero_inflow_steady_loads(ctx, f, &fl, ct, cmx, cmy, x, &r));
  if (c->json) {
    cJSON *arr;
    int ok;
    o_json = cJSON_CreateObject();
    ok = o_json && cJSON_AddStringToObject(o_json, "command", "inflow") &&
         cJSON_AddStringToObject(o_json, "model", ab_aero_inflow_name(f)) &&
         cJSON_AddStringToObject(o_json, "file", path) && cJSON_AddNumberToObject(o_json, "ct", ct) &&
         cJSON_AddNumberToObject(o_json, "cmx", cmx) && cJSON_AddNumberToObject(o_json, "cmy", cmy) &&
         cJSON_AddNumberToObject(o_json, "mu", mu) && cJSON_AddNumberToObject(o_json, "alpha_disk", alpha_deg) &&
         cJSON_AddNumberToObject(o_json, "chi", r.chi / AB_DEG) &&
         cJSON_AddNumberToObject(o_json, "lambda_0", r.lambda_0) &&
         cJSON_AddNumberToObject(o_json, "lambda_s", r.lambda_s) &&
         cJSON_AddNumberToObject(o_json, "lambda_c", r.lambda_c) &&
         cJSON_AddNumberToObject(o_json, "lambda_mean", r.lambda_mean) &&
         cJSON_AddNumberToObject(o_json, "lambda_m", r.lambda_m) &&
         cJSON_AddNumberToObject(o_json, "lambda_total", r.lambda_total) &&
         cJSON_AddNumberToObject(o_json, "v_t", r.v_t) && cJSON_AddNumberToObject(o_json, "v_mass", r.v_mass) &&
         cJSON_AddNumberToObject(o_json, "k_ground", r.k_ground) &&
         cJSON_AddNumberToObject(o_json, "ground_height", o.ground_height) &&
         cJSON_AddNumberToObject(o_json, "iterations", r.iterations);
    if (ok && o.model == AB_AERO_INFLOW_PETERS_HE) /* lambda_0 is the mass-flow inflow; lambda_01 the (0,1) term */
      ok = cJSON_AddNumberToObject(o_json, "harmonics", o.harmonics) != NULL &&
           cJSON_AddNumberToObject(o_json, "lambda_01", r.lambda_01) != NULL;
    arr = ok ? cJSON_AddArrayToObject(o_json, "states") : NULL;
    ok = ok && arr;
    for (int i = 0; ok && i < ns; i++) {
      cJSON *s = cJSON_CreateObject();
      int m, n, is_sin;
      ab_aero_inflow_state_label(ctx, f, i, &m, &n, &is_sin);
      ok = s && cJSON_AddItemToArray(arr, s) && cJSON_AddNumberToObject(s, "m", m) &&
           cJSON_AddNumberToObject(s, "n", n) && cJSON_AddStringToObject(s, "type", is_sin ? "sin" : "cos") &&
           cJSON_AddNumberToObject(s, "value", x[i]);
    }
    AB_CHECK(ok, AB_E_NOMEM, "inflow: out of memory building the JSON output");
    ab_cli_json_print_model(c, path, model, o_json);
    o_json = NULL;
  } else {
    printf("model        %s (%s)\n", ab_aero_inflow_name(f), path);
    printf("loads        CT %.6g  CMx %.6g  CMy %.6g\n", ct, cmx, cmy);
    printf("flight       mu %.4f  alpha_disk %.3f deg  lambda_f %.6f\n", mu, alpha_deg, fl.lambda_f);
    printf("wake skew    chi %.4f deg   V_T %.6f   V %.6f\n", r.chi / AB_DEG, r.v_t, r.v_mass);
    if (r.k_ground < 1.0) printf("ground       h/R %.3f  Hayden k_G %.6f\n", o.ground_height, r.k_ground);
    printf("inflow       lambda_0 %.8f  lambda_s %.8f  lambda_c %.8f\n", r.lambda_0, r.lambda_s, r.lambda_c);
    printf("             lambda_mean %.8f  lambda_total %.8f  (ratios on Omega R, positive down)\n", r.lambda_mean,
           r.lambda_total);
    if (o.model == AB_AERO_INFLOW_PETERS_HE)
      printf("             lambda_0 = mass-flow inflow (2/sqrt 3) [L^-1 a]_(0,1); (0,1) term sqrt(3) a_1^0 %.8f\n",
             r.lambda_01);
    printf("states (%d)\n   i   m   n  type  value\n", ns);
    for (int i = 0; i < ns; i++) {
      int m, n, is_sin;
      ab_aero_inflow_state_label(ctx, f, i, &m, &n, &is_sin);
      printf("%4d %3d %3d  %-4s  % .10e\n", i, m, n, is_sin ? "sin" : "cos", x[i]);
    }
  }
cleanup:
  cJSON_Delete(o_json);
  ab_aero_inflow_destroy(&f);
  ab_input_model_destroy(&model);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
