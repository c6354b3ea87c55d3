/* aeroblade export: the reduced blade for a flight model (docs/export-format.md), MAT v5 or JSON.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/struct_common.h"
#include "export/ab_runtime.h"

/* --format elastodyn: the ElastoDyn blade file (docs/export-format.md "ElastoDyn blade file"). */
static ab_status export_elastodyn(ab_ctx *ctx, const ab_cli_common *c, const char *path, const char *file, double rpm,
                                  ab_input_model **model) {
  ab_status st = AB_OK;
  char buf[4096];
  ab_coupling_elastodyn_opts o;
  ab_coupling_elastodyn_info info;
  ab_coupling_elastodyn_opts_default(&o);
  o.omega = rpm * AB_PI / 30.0;
  AB_TRY(ab_input_model_read(ctx, path, model));
  const char *out = ab_cli_out_path(c, file, buf, sizeof buf);
  AB_TRY(ab_coupling_elastodyn_write(ctx, *model, &o, out, &info));
  ab_cli_wrote(c, out);
  static const char *const names[3] = {"flap_1", "flap_2", "edge_1"};
  if (c->json) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "command", "export");
    cJSON_AddStringToObject(j, "file", out);
    cJSON_AddStringToObject(j, "format", "elastodyn");
    cJSON_AddNumberToObject(j, "rpm", rpm);
    cJSON_AddNumberToObject(j, "stations", info.stations);
    cJSON *ms = cJSON_AddArrayToObject(j, "modes");
    for (int m = 0; m < 3; m++) {
      cJSON *o1 = cJSON_CreateObject();
      cJSON_AddStringToObject(o1, "name", names[m]);
      cJSON_AddNumberToObject(o1, "mode", info.mode[m] + 1);
      cJSON_AddNumberToObject(o1, "freq_hz", info.freq_hz[m]);
      cJSON_AddNumberToObject(o1, "damping_ratio", info.zeta[m]);
      cJSON_AddItemToObject(o1, "coefficients", cJSON_CreateDoubleArray(info.coef[m], 5));
      cJSON_AddNumberToObject(o1, "fit_rms", info.rms[m]);
      cJSON_AddItemToArray(ms, o1);
    }
    ab_cli_json_print_model(c, path, *model, j);
  } else {
    printf("export %s: ElastoDyn blade file, %d stations, modes at %g rpm written to %s\n", path, info.stations, rpm,
           out);
    for (int m = 0; m < 3; m++)
      printf("  %-6s mode %2d  %9.5f Hz  x^2..x^6: %9.4f %9.4f %9.4f %9.4f %9.4f  (fit rms %.2e)\n", names[m],
             info.mode[m] + 1, info.freq_hz[m], info.coef[m][0], info.coef[m][1], info.coef[m][2], info.coef[m][3],
             info.coef[m][4], info.rms[m]);
  }
cleanup:
  return st;
}

int ab_cli_export(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_lti *lti = NULL;
  ab_coupling_export_opts eo;
  const char *fmt = NULL, *file = NULL;
  char buf[4096];
  int modes = 0;
  ab_coupling_export_info info;
  ab_coupling_export_opts_default(&eo);
  const int rf = ab_cli_opt_str(a, "format", &fmt), ro = ab_cli_opt_str(a, "o", &file);
  const int rn = ab_cli_opt_int(ctx, a, "modes", &modes);
  const int so = ab_cli_flag(a, "structure-only"), lin = ab_cli_flag(a, "linear");
  double rpm = 0.0;
  const int rr = ab_cli_opt_double(ctx, a, "rpm", &rpm);
  const char *path = ab_cli_positional(a, 0);
  if (rn < 0 || rr < 0) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_CHECK(path, AB_E_USAGE,
           "export: missing MODEL (usage: aeroblade export MODEL --format mat|json|elastodyn -o FILE [--modes N] "
           "[--structure-only] [--rpm X] [--linear [--ct X | --collective DEG] [--mu X]])");
  AB_CHECK(ro && file, AB_E_USAGE, "export: missing -o FILE (the export file to write)");
  AB_CHECK(rf == 0 || (fmt && (strcmp(fmt, "mat") == 0 || strcmp(fmt, "json") == 0 || strcmp(fmt, "elastodyn") == 0)),
           AB_E_USAGE, "export: --format must be mat, json or elastodyn, got \"%s\"", fmt ? fmt : "");
  AB_CHECK(rn == 0 || modes >= 1, AB_E_USAGE, "export: --modes must be >= 1, got %d", modes);
  if (rf == 0) {
    /* from the file name, else MAT */
    const size_t n = strlen(file);
    fmt = n >= 5 && strcmp(file + n - 5, ".json") == 0 ? "json" : "mat";
  }
  AB_CHECK(!(lin && (so || strcmp(fmt, "elastodyn") == 0)), AB_E_USAGE,
           "export: --linear adds the aeroelastic linear model, which needs the aerodynamics: not with "
           "--structure-only or --format elastodyn");
  if (lin) {
    ab_coupling_trim_result tr;
    int trimmed = 0;
    double ct = 0.0, mu = 0.0;
    AB_TRY(ab_input_model_read(ctx, path, &model));
    AB_TRY(ab_coupling_blade_build(ctx, model, NULL, modes, 0.0, 0.0, &bl));
    AB_TRY(ab_cli_operating_point(ctx, a, "export --linear", model, bl, &rot, &tr, &trimmed, &ct, &mu));
    if (ab_cli_unused(ctx, a)) {
      st = AB_E_USAGE;
      goto cleanup;
    }
    ab_coupling_derivs dv;
    AB_TRY(ab_cli_linear_model(ctx, rot, &dv, &lti));
    eo.linear = lti;
  }
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  if (strcmp(fmt, "elastodyn") == 0) {
    AB_CHECK(rn == 0 && !so, AB_E_USAGE,
             "export: --format elastodyn writes the structure and three fitted modes: --modes and --structure-only do "
             "not apply");
    AB_CHECK(isfinite(rpm) && rpm >= 0.0, AB_E_USAGE, "export: --rpm must be >= 0 [rpm], got %g", rpm);
    st = export_elastodyn(ctx, c, path, file, rpm, &model);
    goto cleanup;
  }
  AB_CHECK(rr == 0, AB_E_USAGE,
           "export: --rpm applies to --format elastodyn only (the export's modes are at the "
           "model's rotor speed)");
  eo.format = strcmp(fmt, "json") == 0 ? AB_COUPLING_EXPORT_JSON : AB_COUPLING_EXPORT_MAT;
  eo.n_modes = modes;
  eo.structure_only = so;
  if (!model) AB_TRY(ab_input_model_read(ctx, path, &model));
  const char *out = ab_cli_out_path(c, file, buf, sizeof buf);
  AB_TRY(ab_coupling_export_write(ctx, model, &eo, out, &info));
  ab_cli_wrote(c, out);
  {
    const int n = info.modes;
    if (c->json) {
      cJSON *j = cJSON_CreateObject();
      cJSON_AddStringToObject(j, "command", "export");
      cJSON_AddStringToObject(j, "file", out);
      cJSON_AddStringToObject(j, "format", fmt);
      cJSON_AddNumberToObject(j, "modes", n);
      cJSON_AddNumberToObject(j, "states", 2 * n);
      cJSON_AddBoolToObject(j, "structure_only", so);
      if (lti) {
        cJSON_AddNumberToObject(j, "linear_states", lti->nx);
        cJSON_AddBoolToObject(j, "linear_time_averaged", lti->averaged);
      }
      ab_cli_json_print_model(c, path, model, j);
    } else {
      printf("export %s: %d modes, %d states (x = [q; q']), %s%s written to %s\n", path, n, 2 * n,
             eo.format == AB_COUPLING_EXPORT_JSON ? "JSON" : "MAT v5", so ? " (structure only)" : "", out);
      if (lti)
        printf("  with the aeroelastic linear model: %d states, %d inputs, %d outputs (lti_A .. lti_D), %s\n", lti->nx,
               lti->nu, lti->no, lti->averaged ? "time-averaged over the periodic orbit" : "exact (hover)");
    }
  }
cleanup:
  ab_coupling_lti_destroy(&lti);
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
