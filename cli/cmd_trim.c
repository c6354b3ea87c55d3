/* aeroblade trim: hover or wind-tunnel trim of the modal-reduced aeroelastic rotor (coupling/).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/analysis.h"
#include "cli/cli.h"
#include "cli/struct_common.h"
#include "coupling/ab_coupling.h"

/* Largest plausible thrust coefficient on disk area and tip speed: blade stall bounds CT / sigma near 0.12-0.15
 * and rotor solidities stay below about 0.15, so real rotors give 0.002-0.02; 0.1 leaves a factor of five, and a
 * value above it is nearly always a percentage or CT / sigma given by mistake. */
#define CT_PLAUSIBLE_MAX 0.1

ab_status ab_cli_trim_point(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_blade *bl,
                            const ab_coupling_opts *o, double ct, double mu, ab_coupling_rotor **rot,
                            ab_coupling_trim_result *tr) {
  ab_status st = AB_OK;
  ab_coupling_trim_opts to;
  AB_TRY(ab_coupling_rotor_create(ctx, model, bl->red, o, rot));
  ab_coupling_rotor_set_flight(*rot, mu, ab_aero_flight_lambda_free(mu, model->operating.shaft_tilt));
  AB_TRY(ab_coupling_rotor_init(ctx, *rot, 0.0, 1));
  ab_coupling_trim_opts_default(&to);
  to.ct = ct;
  st = ab_coupling_trim(ctx, *rot, &to, tr);
cleanup:
  return st;
}

void ab_cli_json_trim_state(cJSON *j, const ab_coupling_trim_result *tr) {
  cJSON *ctl = cJSON_CreateObject();
  cJSON_AddNumberToObject(ctl, "collective", tr->controls.collective / AB_DEG);
  cJSON_AddNumberToObject(ctl, "cyclic_c", tr->controls.cyclic_c / AB_DEG);
  cJSON_AddNumberToObject(ctl, "cyclic_s", tr->controls.cyclic_s / AB_DEG);
  cJSON_AddItemToObject(j, "controls", ctl);
  cJSON_AddNumberToObject(j, "ct", tr->rev.ct);
  cJSON_AddNumberToObject(j, "cq", tr->rev.cq);
  cJSON_AddNumberToObject(j, "beta_0", tr->rev.beta0 / AB_DEG);
  cJSON_AddNumberToObject(j, "beta_1c", tr->rev.beta1c / AB_DEG);
  cJSON_AddNumberToObject(j, "beta_1s", tr->rev.beta1s / AB_DEG);
}

/* trim --autorotation: the rotor speed of zero shaft torque at the collective, airspeed and disk angle given */
static int trim_autorotation(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c, const char *path, int modes,
                             const ab_coupling_opts *o) {
  ab_status st = AB_OK;
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  double coll = 0.0, V = 0.0, alpha = 0.0, vd = 0.0;
  const int rco = ab_cli_opt_double(ctx, a, "collective", &coll), rv = ab_cli_opt_double(ctx, a, "airspeed", &V);
  const int ra = ab_cli_opt_double(ctx, a, "alpha-disk", &alpha), rd = ab_cli_opt_double(ctx, a, "descent", &vd);
  if (rco < 0 || rv < 0 || ra < 0 || rd < 0) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_CHECK(rco, AB_E_USAGE,
           "trim --autorotation: --collective DEG is required (the rotor speed is found for zero shaft torque at it)");
  AB_CHECK(rv || rd, AB_E_USAGE,
           "trim --autorotation: give --airspeed V [m/s] with --alpha-disk DEG (flow up through the disk positive), "
           "or --descent V [m/s] (vertical descent)");
  AB_CHECK(!(rd && (rv || ra)), AB_E_USAGE,
           "trim --autorotation: --descent is a vertical descent; give it alone, "
           "or --airspeed with --alpha-disk");
  if (rd) V = vd, alpha = 90.0;
  AB_CHECK(V > 0.0, AB_E_USAGE, "trim --autorotation: the airspeed (or descent rate) must be > 0 m/s, got %g", V);
  AB_CHECK(alpha > 0.0 && alpha <= 90.0, AB_E_USAGE,
           "trim --autorotation: --alpha-disk %g deg: autorotation needs flow up through the disk, 0 < alpha <= 90",
           alpha);
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  AB_TRY(ab_coupling_blade_build(ctx, model, NULL, modes, 0.0, 0.0, &bl));
  AB_TRY(ab_coupling_rotor_create(ctx, model, bl->red, o, &rot));
  ab_coupling_controls cc = {coll * AB_DEG, 0.0, 0.0};
  ab_coupling_rotor_set_controls(rot, &cc);
  AB_TRY(ab_coupling_rotor_init(ctx, rot, 0.0, 1));
  ab_coupling_autorot_result ar;
  AB_TRY(ab_coupling_autorotation(ctx, rot, V, alpha * AB_DEG, NULL, &ar));
  if (c->json) {
    cJSON *j = cJSON_CreateObject();
    ab_coupling_trim_result tr;
    memset(&tr, 0, sizeof tr);
    tr.controls = cc;
    tr.rev = ar.rev;
    cJSON_AddStringToObject(j, "command", "trim");
    cJSON_AddStringToObject(j, "model", path);
    cJSON_AddBoolToObject(j, "autorotation", 1);
    cJSON_AddBoolToObject(j, "converged", 1);
    cJSON_AddNumberToObject(j, "iterations", ar.iterations);
    cJSON_AddNumberToObject(j, "rotor_speed", ar.omega);
    cJSON_AddNumberToObject(j, "rpm", ar.omega * 60.0 / (2.0 * AB_PI));
    cJSON_AddNumberToObject(j, "mu", ar.mu);
    cJSON_AddNumberToObject(j, "lambda_free", ar.lambda_free);
    cJSON_AddNumberToObject(j, "airspeed", V);
    cJSON_AddNumberToObject(j, "alpha_disk", alpha);
    ab_cli_json_trim_state(j, &tr);
    cJSON_AddNumberToObject(j, "torque", ar.torque);
    cJSON_AddNumberToObject(j, "dQ_dOmega", ar.dQ_dOmega);
    {
      /* revolution means of the hub loads, fixed hub frame (X aft, Y starboard, Z up), about the rotor centre */
      static const char *names[6] = {"X", "Y", "Z", "L", "M", "N"};
      cJSON *hub = cJSON_CreateObject();
      for (int d = 0; d < 6; d++) cJSON_AddNumberToObject(hub, names[d], ar.rev.hub_mean[d]);
      cJSON_AddItemToObject(j, "hub_loads", hub);
    }
    ab_cli_json_print_model(c, path, model, j);
  } else {
    printf("trim --autorotation %s: collective %.4f deg, airspeed %g m/s at disk angle %g deg (flow up)\n", path, coll,
           V, alpha);
    printf(
        "rotor speed %.6g rad/s (%.5g rpm), mu %.5f, lambda %.5f; shaft torque %.3g N m, dQ/dOmega %.5g N m s "
        "(%d iterations)\n",
        ar.omega, ar.omega * 60.0 / (2.0 * AB_PI), ar.mu, ar.lambda_free, ar.torque, ar.dQ_dOmega, ar.iterations);
    printf("CT %.6f  CQ %.3e  beta_0 %.4f  beta_1c %.5f  beta_1s %.5f deg\n", ar.rev.ct, ar.rev.cq,
           ar.rev.beta0 / AB_DEG, ar.rev.beta1c / AB_DEG, ar.rev.beta1s / AB_DEG);
    printf("hub forces X %.6g  Y %.6g  Z %.6g N, moments L %.6g  M %.6g  N %.6g N m (hub frame: X aft, Z up)\n",
           ar.rev.hub_mean[0], ar.rev.hub_mean[1], ar.rev.hub_mean[2], ar.rev.hub_mean[3], ar.rev.hub_mean[4],
           ar.rev.hub_mean[5]);
  }
cleanup:
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}

int ab_cli_trim(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_trim_result tr;
  double ct = 0.0, mu = 0.0;
  int modes = 0;
  const int rct = ab_cli_opt_double(ctx, a, "ct", &ct), rm = ab_cli_opt_double(ctx, a, "mu", &mu);
  const int rn = ab_cli_opt_int(ctx, a, "modes", &modes);
  const char *integ_name = NULL;
  const int ri = ab_cli_opt_str(a, "integrator", &integ_name);
  ab_coupling_opts o;
  ab_coupling_opts_default(&o);
  o.integrator = AB_COUPLING_AUTO;
  const char *path = ab_cli_positional(a, 0);
  if (ab_cli_flag(a, "autorotation")) {
    if (rn < 0 || ri < 0) return ab_status_exit_code(AB_E_USAGE);
    AB_CHECK(path, AB_E_USAGE,
             "trim: missing MODEL (usage: aeroblade trim MODEL --autorotation --collective DEG "
             "--airspeed V [--alpha-disk DEG] | --descent V)");
    AB_CHECK(!rct && !rm, AB_E_USAGE,
             "trim --autorotation: --ct and --mu do not apply (the collective, airspeed and disk angle are given, the "
             "rotor speed is found)");
    if (ri) AB_TRY(ab_coupling_integrator_parse(ctx, integ_name, &o.integrator));
    return trim_autorotation(ctx, a, c, path, modes, &o);
  }
  if (rct < 0 || rm < 0 || rn < 0) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_CHECK(path, AB_E_USAGE, "trim: missing MODEL (usage: aeroblade trim MODEL --ct X [--mu X])");
  AB_CHECK(rct == 0 || (ct > 0.0 && ct <= CT_PLAUSIBLE_MAX), AB_E_USAGE,
           "--ct %.15g: a thrust coefficient is typically 0.002-0.02 (CT = T / (rho pi R^2 (Omega R)^2)); was a "
           "percentage or CT/sigma given?",
           ct);
  AB_CHECK(rm == 0 || mu >= 0.0, AB_E_USAGE, "trim: --mu must be >= 0, got %g", mu);
  AB_CHECK(rn == 0 || modes >= 1, AB_E_USAGE, "trim: --modes must be >= 1, got %d", modes);
  if (ri) AB_TRY(ab_coupling_integrator_parse(ctx, integ_name, &o.integrator));
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  if (!rct && model->operating.has_trim) ct = model->operating.trim_ct;
  AB_CHECK(ct > 0.0, AB_E_USAGE,
           "trim: --ct X is required (thrust coefficient > 0; or operating.trim.ct in the model)");
  AB_TRY(ab_coupling_blade_build(ctx, model, NULL, modes, 0.0, 0.0, &bl));
  st = ab_cli_trim_point(ctx, model, bl, &o, ct, rm ? mu : model->operating.mu, &rot, &tr);
  if (st != AB_OK && st != AB_E_NO_CONVERGENCE) goto cleanup;
  /* a trim that did not converge gives no table (the error on stderr says why); machines still get the JSON record
   * with "converged": false and the residuals, when iterations were made */
  if (st != AB_OK && (!c->json || tr.iterations == 0)) goto cleanup;
  if (c->json) {
    cJSON *j = cJSON_CreateObject(), *inf = cJSON_CreateObject(), *res = cJSON_CreateArray();
    cJSON_AddStringToObject(j, "command", "trim");
    cJSON_AddStringToObject(j, "model", path);
    cJSON_AddBoolToObject(j, "converged", tr.converged);
    cJSON_AddNumberToObject(j, "iterations", tr.iterations);
    for (int i = 0; i < 3; i++) cJSON_AddItemToArray(res, cJSON_CreateNumber(tr.residual[i]));
    cJSON_AddItemToObject(j, "residuals", res);
    ab_cli_json_trim_state(j, &tr);
    cJSON_AddNumberToObject(j, "cp", tr.rev.cp);
    cJSON_AddNumberToObject(inf, "lambda_0", tr.rev.lambda_mean);
    cJSON_AddNumberToObject(inf, "lambda_mean", tr.rev.lambda_mean);
    cJSON_AddNumberToObject(inf, "lambda_m", tr.rev.lambda_m);
    cJSON_AddItemToObject(j, "inflow", inf);
    {
      /* the periodic solve of the last trim evaluation: Newton shooting residuals (weighted state change) */
      cJSON *per = cJSON_CreateObject(), *pr = cJSON_CreateArray();
      cJSON_AddStringToObject(per, "integrator", ab_coupling_integrator_name(ab_coupling_rotor_integrator(rot)));
      cJSON_AddStringToObject(per, "method", tr.rev.equilibrium ? "equilibrium" : "shooting");
      cJSON_AddNumberToObject(per, "newton_iterations", tr.rev.newton);
      for (int i = 0; i < tr.rev.n_res; i++) cJSON_AddItemToArray(pr, cJSON_CreateNumber(tr.rev.res[i]));
      cJSON_AddItemToObject(per, "newton_residuals", pr);
      cJSON_AddNumberToObject(per, "revolutions", tr.rev.revs);
      cJSON_AddNumberToObject(per, "change", tr.rev.change);
      cJSON_AddItemToObject(j, "periodic", per);
    }
    ab_cli_json_print_model(c, path, model, j);
  } else {
    printf("trim %s: %s after %d iterations (CT target %.6f)\n", path, tr.converged ? "converged" : "NOT converged",
           tr.iterations, ct);
    printf("controls: collective %.4f  cyclic_c %.4f  cyclic_s %.4f deg\n", tr.controls.collective / AB_DEG,
           tr.controls.cyclic_c / AB_DEG, tr.controls.cyclic_s / AB_DEG);
    printf("CT %.6f  CQ %.6e  beta_0 %.4f  beta_1c %.5f  beta_1s %.5f deg  lambda %.5f\n", tr.rev.ct, tr.rev.cq,
           tr.rev.beta0 / AB_DEG, tr.rev.beta1c / AB_DEG, tr.rev.beta1s / AB_DEG, tr.rev.lambda_mean);
    printf("residuals: CT %.3e, beta_1c %.3e rad, beta_1s %.3e rad\n", tr.residual[0], tr.residual[1], tr.residual[2]);
    printf("periodic state (%s integrator) of the last evaluation: ",
           ab_coupling_integrator_name(ab_coupling_rotor_integrator(rot)));
    if (tr.rev.equilibrium) {
      printf("hover equilibrium (axisymmetric rotor), %d Newton iterations, once-per-rev change %.2e", tr.rev.newton,
             tr.rev.change);
    } else if (tr.rev.n_res > 0) {
      printf("Newton shooting, %d iterations, residuals", tr.rev.newton);
      for (int i = 0; i < tr.rev.n_res; i++) printf(" %.2e", tr.rev.res[i]);
    } else {
      printf("fixed-point iteration");
    }
    printf(" (%d revolutions)\n", tr.rev.revs);
  }
cleanup:
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
