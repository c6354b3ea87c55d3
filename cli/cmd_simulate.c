/* aeroblade simulate: time simulation of the modal-reduced aeroelastic rotor (coupling/).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>

#include "cli/cli.h"
#include "cli/plot.h"
#include "cli/struct_common.h"
#include "coupling/ab_coupling.h"

/* --plot: blade 0's tip flap and lag (m) and torsion (deg), the hub forces (N) and moments (N m) in the hub frame
 * against revolutions; the averaged last revolution marked. */
static ab_status plot_history(ab_ctx *ctx, const ab_cli_common *c, const char *file, const ab_coupling_rotor *rot,
                              const double *rows, int nrow, double omega, const char *title) {
  ab_status st = AB_OK;
  double *x = NULL, *col = NULL;
  const int nc = ab_coupling_history_columns(rot), nb = ab_coupling_rotor_n_blades(rot);
  const int hub = 2 + 12 * nb;
  /* panels: tip flap + lag, tip torsion, hub forces, hub moments */
  static const char *tnames[3] = {"tip flap w (blade 1)", "tip lag v (blade 1)", "tip torsion (blade 1)"};
  static const char *fn[3] = {"X (aft)", "Y (starboard)", "Z (thrust)"},
                    *mn[3] = {"L (roll, about X)", "M (pitch, about Y)", "N (about Z, -torque)"};
  const int speed = ab_coupling_rotor_speed_free(rot); /* the history's last columns: omega, its rate, q_drive */
  AB_ALLOC(x, nrow);
  AB_ALLOC(col, (size_t)10 * nrow);
  for (int i = 0; i < nrow; i++) {
    const double *rw = rows + (size_t)i * nc;
    x[i] = rw[0] * omega / (2.0 * AB_PI);
    col[i] = rw[2];
    col[nrow + i] = rw[3];
    col[2 * nrow + i] = rw[4];
    for (int d = 0; d < 6; d++) col[(size_t)(3 + d) * nrow + i] = rw[hub + d];
    if (speed) col[(size_t)9 * nrow + i] = rw[nc - 3] / AB_RPM;
  }
  ab_plot_series s0[2], s1[1], s2[3], s3[3];
  for (int k = 0; k < 2; k++) s0[k] = (ab_plot_series){tnames[k], nrow, x, col + (size_t)k * nrow, AB_PLOT_LINES, 0, 0};
  s1[0] = (ab_plot_series){tnames[2], nrow, x, col + 2 * (size_t)nrow, AB_PLOT_LINES, 0, 0};
  for (int k = 0; k < 3; k++) {
    s2[k] = (ab_plot_series){fn[k], nrow, x, col + (size_t)(3 + k) * nrow, AB_PLOT_LINES, 0, 0};
    s3[k] = (ab_plot_series){mn[k], nrow, x, col + (size_t)(6 + k) * nrow, AB_PLOT_LINES, 0, 0};
    ab_cli_plot_series_look(k, &s2[k]);
    ab_cli_plot_series_look(k, &s3[k]);
  }
  for (int k = 0; k < 2; k++) ab_cli_plot_series_look(k, &s0[k]);
  ab_cli_plot_series_look(2, &s1[0]);
  char mark[256];
  const double last = x[nrow - 1] - 1.0;
  snprintf(mark, sizeof mark,
           "set arrow from first %.17g, graph 0 to first %.17g, graph 1 nohead dt 2 lc rgb 'gray40'\n"
           "set label 'averaged revolution' at first %.17g, graph 0.93 right offset -0.5,0 tc rgb 'gray40'",
           last, last, last);
  ab_plot_series s4[1] = {{"rotor speed", nrow, x, col + (size_t)9 * nrow, AB_PLOT_LINES, 0, 0}};
  ab_cli_plot_series_look(0, &s4[0]);
  const char *xl = speed ? "revolutions (at the starting speed)" : "revolutions";
  const ab_plot pan[5] = {{NULL, "", xl, "tip deflection [m]", 0, 0, 0, 0, mark, 2, s0},
                          {NULL, "", xl, "tip torsion [deg]", 0, 0, 0, 0, mark, 1, s1},
                          {NULL, "", xl, "hub force [N]", 0, 0, 0, 0, mark, 3, s2},
                          {NULL, "", xl, "hub moment [N m]", 0, 0, 0, 0, mark, 3, s3},
                          {NULL, "", xl, "rotor speed [rpm]", 0, 0, 0, 0, mark, 1, s4}};
  char buf[4096];
  AB_TRY(ab_cli_plot_panels(ctx, ab_cli_out_path(c, file, buf, sizeof buf), title, speed ? 5 : 4, pan));
  ab_cli_wrote(c, buf);
cleanup:
  ab_free(x);
  ab_free(col);
  return st;
}

int ab_cli_simulate(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_opts o;
  ab_coupling_sim_summary sum;
  double dpsi = 0.0, coll = 0.0, mu = 0.0, V = 0.0, alpha = 0.0, rpm = 0.0;
  int revs = 0, modes = 0;
  const char *hist = NULL, *plot = NULL;
  double *rows = NULL;
  int nrow = 0;
  char hbuf[4096];
  const int rr = ab_cli_opt_int(ctx, a, "revs", &revs), rd = ab_cli_opt_double(ctx, a, "dpsi", &dpsi);
  const int rc = ab_cli_opt_double(ctx, a, "collective", &coll), rm = ab_cli_opt_double(ctx, a, "mu", &mu);
  const int rn = ab_cli_opt_int(ctx, a, "modes", &modes);
  const int rv = ab_cli_opt_double(ctx, a, "airspeed", &V), ra = ab_cli_opt_double(ctx, a, "alpha-disk", &alpha);
  const int rw = ab_cli_opt_double(ctx, a, "rpm", &rpm);
  const int rh = ab_cli_opt_str(a, "history", &hist), rp = ab_cli_opt_str(a, "plot", &plot);
  const char *integ_name = NULL;
  const int ri = ab_cli_opt_str(a, "integrator", &integ_name);
  const char *path = ab_cli_positional(a, 0);
  if (rr < 0 || rd < 0 || rc < 0 || rm < 0 || rn < 0 || rv < 0 || ra < 0 || rw < 0) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_CHECK(path, AB_E_USAGE, "simulate: missing MODEL (usage: aeroblade simulate MODEL [--revs N] [--dpsi DEG] ...)");
  AB_CHECK(rr == 0 || revs >= 1, AB_E_USAGE, "simulate: --revs must be >= 1, got %d", revs);
  AB_CHECK(rd == 0 || (dpsi > 0.0 && dpsi <= 45.0), AB_E_USAGE, "simulate: --dpsi must be in (0, 45] deg, got %g",
           dpsi);
  AB_CHECK(rm == 0 || mu >= 0.0, AB_E_USAGE, "simulate: --mu must be >= 0, got %g", mu);
  AB_CHECK(rn == 0 || modes >= 1, AB_E_USAGE, "simulate: --modes must be >= 1, got %d", modes);
  AB_CHECK(rv == 0 || (isfinite(V) && V >= 0.0), AB_E_USAGE, "simulate: --airspeed must be >= 0 m/s, got %g", V);
  AB_CHECK(!(rv && rm), AB_E_USAGE, "simulate: give the flight condition by --mu or by --airspeed, not both");
  AB_CHECK(ra == 0 || rv, AB_E_USAGE, "simulate: --alpha-disk DEG goes with --airspeed V [m/s]");
  AB_CHECK(ra == 0 || fabs(alpha) <= 90.0, AB_E_USAGE, "simulate: --alpha-disk must lie in [-90, 90] deg, got %g",
           alpha);
  AB_CHECK(rw == 0 || (isfinite(rpm) && rpm > 0.0), AB_E_USAGE, "simulate: --rpm must be > 0, got %g", rpm);
  AB_CHECK(rh == 0 || hist, AB_E_USAGE, "simulate: --history needs a FILE.csv");
  AB_CHECK(rp == 0 || plot, AB_E_USAGE, "simulate: --plot needs a FILE.png, .svg or .pdf");
  ab_coupling_opts_default(&o);
  o.integrator = AB_COUPLING_AUTO;
  if (ri) AB_TRY(ab_coupling_integrator_parse(ctx, integ_name, &o.integrator));
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  if (rr == 0) revs = model->simulation.revs > 0 ? model->simulation.revs : 20;
  AB_TRY(ab_coupling_blade_build(ctx, model, NULL, modes, 0.0, 0.0, &bl));
  if (rd) o.dpsi = dpsi * AB_DEG;
  if (rw) o.omega = rpm * AB_RPM;
  AB_TRY(ab_coupling_rotor_create(ctx, model, bl->red, &o, &rot));
  const int free_speed = model->rotor.speed_dof != AB_INPUT_SPEED_FIXED;
  {
    ab_coupling_controls ctl;
    ab_coupling_rotor_get_controls(rot, &ctl);
    if (rc) ctl.collective = coll * AB_DEG;
    ab_coupling_rotor_set_controls(rot, &ctl);
    if (rv) { /* airspeed V at disk angle alpha (flow up through the disk positive), at the starting speed */
      const double VR = ab_coupling_rotor_omega(rot) * model->rotor.radius;
      ab_coupling_rotor_set_flight(rot, V * cos(alpha * AB_DEG) / VR, -V * sin(alpha * AB_DEG) / VR);
    } else {
      const double m = rm ? mu : model->operating.mu;
      ab_coupling_rotor_set_flight(rot, m, ab_aero_flight_lambda_free(m, model->operating.shaft_tilt));
    }
  }
  AB_TRY(ab_coupling_rotor_init(ctx, rot, 0.0, 1));
  if (free_speed) AB_TRY(ab_coupling_rotor_release_speed(ctx, rot));
  const char *hpath = hist ? ab_cli_out_path(c, hist, hbuf, sizeof hbuf) : NULL;
  st = ab_coupling_simulate_rows(ctx, rot, revs, hpath, plot ? &rows : NULL, &nrow, &sum);
  if (st != AB_OK && st != AB_E_DIVERGED) goto cleanup;
  if (hpath) ab_cli_wrote(c, hpath);
  if (plot && nrow > 1) {
    char title[256];
    snprintf(title, sizeof title, "simulate %s: %d revolutions, %s", path, revs,
             ab_coupling_integrator_name(ab_coupling_rotor_integrator(rot)));
    const ab_status ps = plot_history(ctx, c, plot, rot, rows, nrow, ab_coupling_rotor_omega(rot), title);
    if (ps != AB_OK) {
      st = ps;
      goto cleanup;
    }
  }
  if (c->json) {
    cJSON *j = cJSON_CreateObject(), *mean = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "command", "simulate");
    cJSON_AddStringToObject(j, "model", path);
    cJSON_AddNumberToObject(j, "revs", revs);
    cJSON_AddNumberToObject(j, "dpsi", sum.dpsi / AB_DEG);
    cJSON_AddNumberToObject(j, "steps", sum.steps);
    cJSON_AddNumberToObject(j, "modes", bl->red->n);
    cJSON_AddStringToObject(j, "integrator", ab_coupling_integrator_name(ab_coupling_rotor_integrator(rot)));
    cJSON_AddNumberToObject(j, "sim_seconds", sum.sim_seconds);
    cJSON_AddNumberToObject(j, "wall_seconds", sum.wall_seconds);
    cJSON_AddNumberToObject(j, "realtime_factor", sum.realtime_factor);
    cJSON_AddBoolToObject(j, "diverged", sum.diverged);
    if (free_speed) {
      cJSON_AddStringToObject(j, "speed_dof", ab_input_speed_dof_name(model->rotor.speed_dof));
      cJSON_AddNumberToObject(j, "rotor_speed_final", sum.omega_final);
    }
    if (sum.diverged) {
      cJSON_AddNumberToObject(j, "diverged_time", sum.diverged_time);
      cJSON_AddNullToObject(j, "mean");
    } else {
      cJSON_AddNumberToObject(mean, "ct", sum.last.ct);
      cJSON_AddNumberToObject(mean, "cq", sum.last.cq);
      cJSON_AddNumberToObject(mean, "cp", sum.last.cp);
      cJSON_AddNumberToObject(mean, "tip_flap", sum.last.tip_w_mean);
      cJSON_AddNumberToObject(mean, "tip_lag", sum.last.tip_v_mean);
      cJSON_AddNumberToObject(mean, "tip_torsion", sum.last.tip_phi_mean / AB_DEG);
      cJSON_AddNumberToObject(mean, "beta_0", sum.last.beta0 / AB_DEG);
      cJSON_AddNumberToObject(mean, "beta_1c", sum.last.beta1c / AB_DEG);
      cJSON_AddNumberToObject(mean, "beta_1s", sum.last.beta1s / AB_DEG);
      cJSON_AddNumberToObject(mean, "lambda_mean", sum.last.lambda_mean);
      cJSON_AddNumberToObject(mean, "lambda_m", sum.last.lambda_m);
      cJSON_AddItemToObject(j, "mean", mean);
      mean = NULL;
    }
    cJSON_Delete(mean);
    if (hpath)
      cJSON_AddStringToObject(j, "history", hpath);
    else
      cJSON_AddNullToObject(j, "history");
    ab_cli_json_print_model(c, path, model, j);
  } else {
    printf("simulate %s: %d revolutions, dpsi %.3f deg, %d steps, %d modes per blade, %s\n", path, revs,
           sum.dpsi / AB_DEG, sum.steps, bl->red->n, ab_coupling_integrator_name(ab_coupling_rotor_integrator(rot)));
    printf("wall %.3f s for %.3f s simulated: real-time factor %.1f\n", sum.wall_seconds, sum.sim_seconds,
           sum.realtime_factor);
    if (free_speed)
      printf("rotor speed (%s): %.6g rad/s (%.5g rpm) at the start, %.6g rad/s (%.5g rpm) at the end\n",
             ab_input_speed_dof_name(model->rotor.speed_dof), ab_coupling_rotor_omega(rot),
             ab_coupling_rotor_omega(rot) / AB_RPM, sum.omega_final, sum.omega_final / AB_RPM);
    if (sum.diverged) {
      printf("DIVERGED at t = %.4f s\n", sum.diverged_time);
    } else {
      printf("last revolution means: CT %.6f  CQ %.6e  tip flap %.5f m  lag %.5f m  torsion %.4f deg\n", sum.last.ct,
             sum.last.cq, sum.last.tip_w_mean, sum.last.tip_v_mean, sum.last.tip_phi_mean / AB_DEG);
      printf("flapping: beta_0 %.4f  beta_1c %.4f  beta_1s %.4f deg; mean induced inflow %.5f\n",
             sum.last.beta0 / AB_DEG, sum.last.beta1c / AB_DEG, sum.last.beta1s / AB_DEG, sum.last.lambda_mean);
    }
    if (hpath) printf("history  %s\n", hpath);
  }
cleanup:
  ab_free(rows);
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
