/* aeroblade stability: the rotor linearised about its periodic state (trimmed to --ct, or at a fixed collective) at
 * one rotor speed or over a sweep: multiblade eigenvalues in hover, Floquet exponents otherwise (coupling/).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/analysis.h"
#include "cli/cli.h"
#include "cli/plot.h"
#include "cli/struct_common.h"
#include "coupling/ab_coupling.h"

#define MAX_TRACKS 64
/* The periodic solves' Newton Jacobian: the linearised rotor's exponentials over 16 segments per revolution (4 per
 * 1/Nb-revolution map of 4 blades) */
#define AB_CLI_STAB_LIN_SEGMENTS 16

ab_status ab_cli_stability_point(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_blade *bl, double omega,
                                 double mu, int trim, double ct, double coll, const ab_coupling_stab_opts *so,
                                 ab_cli_warm *w, double *coll_out, ab_coupling_stab_result **res) {
  ab_status st = AB_OK;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_opts o;
  ab_coupling_opts_default(&o);
  o.omega = omega;
  AB_TRY(ab_coupling_rotor_create(ctx, model, bl->red, &o, &rot));
  ab_coupling_rotor_set_flight(rot, mu, ab_aero_flight_lambda_free(mu, model->operating.shaft_tilt));
  ab_coupling_controls c;
  ab_coupling_rotor_get_controls(rot, &c);
  if (!trim) c.collective = coll;
  ab_coupling_rotor_set_controls(rot, &c);
  AB_TRY(ab_coupling_rotor_init(ctx, rot, 0.0, 1));
  const int ny = ab_coupling_rotor_n_state(rot);
  /* warm: from the previous point's periodic state, Newton at once (no fixed-point revolutions, whose inflow resets
   * would undo the start) */
  const int warm = w && w->have && w->ny == ny;
  if (warm) {
    ab_coupling_rotor_state_set(rot, w->y);
    if (trim) ab_coupling_rotor_set_controls(rot, &w->c);
  }
  if (trim) {
    ab_coupling_trim_opts to;
    ab_coupling_trim_result tr;
    ab_coupling_trim_opts_default(&to);
    to.ct = ct;
    to.periodic.approx_jacobian = AB_CLI_STAB_LIN_SEGMENTS;
    if (warm) to.periodic.init_revs = 0;
    if (warm && w->nj > 0) {
      to.n_jacobian = w->nj;
      memcpy(to.jacobian, w->J, sizeof to.jacobian);
    }
    AB_TRY(ab_coupling_trim(ctx, rot, &to, &tr));
    if (w && tr.n_jacobian > 0) {
      w->nj = tr.n_jacobian;
      memcpy(w->J, tr.jacobian, sizeof w->J);
    }
  } else {
    ab_coupling_periodic_opts po;
    ab_coupling_rev rev;
    ab_coupling_periodic_opts_default(&po);
    po.reuse_jacobian = 1;
    po.approx_jacobian = AB_CLI_STAB_LIN_SEGMENTS;
    if (warm) po.init_revs = 0;
    AB_TRY(ab_coupling_rotor_periodic(ctx, rot, &po, &rev));
  }
  ab_coupling_rotor_get_controls(rot, &c);
  *coll_out = c.collective;
  if (w) {
    if (w->ny != ny) {
      ab_free(w->y);
      w->y = NULL;
      w->ny = 0;
      AB_ALLOC(w->y, ny);
      w->ny = ny;
    }
    ab_coupling_rotor_state_get(rot, w->y);
    w->c = c;
    w->have = 1;
  }
  AB_TRY(ab_coupling_stability(ctx, rot, so, res));
cleanup:
  ab_coupling_rotor_destroy(&rot);
  return st;
}

/* One point of the command: the reduced blade at omega, then ab_cli_stability_point. */
static ab_status point(ab_ctx *ctx, const ab_input_model *model, int n_modes, double omega, double mu, int trim,
                       double ct, double coll, const ab_coupling_stab_opts *so, ab_cli_warm *w, double *coll_out,
                       ab_coupling_stab_result **res) {
  ab_status st = AB_OK;
  ab_coupling_blade *bl = NULL;
  AB_TRY(ab_coupling_blade_build(ctx, model, NULL, n_modes, 0.0, omega, &bl));
  AB_TRY(ab_cli_stability_point(ctx, model, bl, omega, mu, trim, ct, coll, so, w, coll_out, res));
cleanup:
  ab_coupling_blade_destroy(&bl);
  return st;
}

int ab_cli_stability(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_model *model = NULL;
  ab_coupling_stab_result **res = NULL;
  double *rpm = NULL, *coll_used = NULL, ct = 0.0, coll = 0.0, mu = 0.0, zg = 0.0;
  ab_cli_warm warm = {0, 0, NULL, {0.0, 0.0, 0.0}, 0, {0.0}};
  char **fail = NULL;
  int n_fail = 0;
  int n_rpm = 0, multi = 0, modes = 0;
  const char *method = NULL, *plot = NULL;
  const int rct = ab_cli_opt_double(ctx, a, "ct", &ct), rco = ab_cli_opt_double(ctx, a, "collective", &coll);
  const int rmu = ab_cli_opt_double(ctx, a, "mu", &mu), rn = ab_cli_opt_int(ctx, a, "modes", &modes);
  const int rg = ab_cli_opt_double(ctx, a, "ground-height", &zg);
  const int rr = ab_cli_opt_values(ctx, a, "rpm", &rpm, &n_rpm, &multi);
  const int rme = ab_cli_opt_str(a, "method", &method), rp = ab_cli_opt_str(a, "plot", &plot);
  const char *pm = NULL;
  const int rpm_opt = ab_cli_opt_str(a, "plot-modes", &pm);
  int plot_modes = 10; /* the least-damped modes drawn (0: all) */
  if (rpm_opt) {
    char *end = NULL;
    const long v = strcmp(pm, "all") == 0 ? 0 : strtol(pm, &end, 10);
    AB_CHECK(strcmp(pm, "all") == 0 || (end && *end == '\0' && v >= 1 && v <= MAX_TRACKS), AB_E_USAGE,
             "stability: --plot-modes expects a count of modes 1..%d or \"all\", got \"%s\"", MAX_TRACKS, pm);
    plot_modes = (int)v;
  }
  const char *path = ab_cli_positional(a, 0);
  ab_coupling_stab_opts so;
  ab_coupling_stab_opts_default(&so);
  if (rct < 0 || rco < 0 || rmu < 0 || rn < 0 || rr < 0 || rg < 0) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_CHECK(path, AB_E_USAGE,
           "stability: missing MODEL (usage: aeroblade stability MODEL [--ct X | --collective DEG] [--mu X] [--rpm X "
           "| --rpm FROM:TO:N] [--method auto|eigen|floquet])");
  AB_CHECK(!(rct && rco), AB_E_USAGE, "stability: give --ct or --collective, not both");
  AB_CHECK(rct == 0 || (ct > 0.0 && ct <= 0.1), AB_E_USAGE,
           "stability: --ct %g: a thrust coefficient is typically 0.002-0.02", ct);
  AB_CHECK(rmu == 0 || mu >= 0.0, AB_E_USAGE, "stability: --mu must be >= 0, got %g", mu);
  AB_CHECK(
      rg == 0 || (isfinite(zg) && zg >= 0.0), AB_E_USAGE,
      "stability: --ground-height must be >= 0 [hub height above the ground / R; 0 = out of ground effect], got %g",
      zg);
  AB_CHECK(rn == 0 || modes >= 1, AB_E_USAGE, "stability: --modes must be >= 1, got %d", modes);
  for (int i = 0; i < n_rpm; i++)
    AB_CHECK(rpm[i] > 0.0, AB_E_USAGE, "stability: --rpm must be > 0 (the loop needs a turning rotor), got %g", rpm[i]);
  if (rme) {
    if (strcmp(method, "auto") == 0)
      so.method = AB_COUPLING_STAB_AUTO;
    else if (strcmp(method, "eigen") == 0)
      so.method = AB_COUPLING_STAB_EIGEN;
    else if (strcmp(method, "floquet") == 0)
      so.method = AB_COUPLING_STAB_FLOQUET;
    else
      AB_CHECK(0, AB_E_USAGE, "stability: unknown --method \"%s\": expected auto, eigen or floquet", method);
  }
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  if (!rmu) mu = model->operating.mu;
  if (rg) model->aero.ground_height = zg; /* Hayden's factor on the mass-flow parameter (aero/inflow.c) */
  const int trim = rct || (!rco && model->operating.has_trim);
  if (trim && !rct) ct = model->operating.trim_ct;
  if (!rco)
    coll = model->operating.collective;
  else
    coll *= AB_DEG;
  if (!rr) {
    rpm = malloc(sizeof *rpm); /* as ab_cli_opt_values' array: freed with free() */
    AB_CHECK(rpm, AB_E_NOMEM, "stability: out of memory");
    rpm[0] = model->rotor.omega * 60.0 / (2.0 * AB_PI);
    n_rpm = 1;
  }
  AB_ALLOC(res, n_rpm);
  AB_ALLOC(coll_used, n_rpm);
  AB_ALLOC(fail, n_rpm);
  for (int i = 0; i < n_rpm; i++) {
    /* from the previous point's periodic state, else (and after a failure from it) from rest; a point that fails
     * both ways is reported and the sweep goes on */
    const double om = rpm[i] * 2.0 * AB_PI / 60.0;
    ab_status ps = point(ctx, model, modes, om, mu, trim, ct, coll, &so, &warm, &coll_used[i], &res[i]);
    if (ps != AB_OK && warm.have) {
      ab_ctx_clear(ctx);
      warm.have = 0;
      ps = point(ctx, model, modes, om, mu, trim, ct, coll, &so, &warm, &coll_used[i], &res[i]);
    }
    if (ps != AB_OK) {
      if (ps != AB_E_NO_CONVERGENCE && ps != AB_E_DIVERGED && ps != AB_E_NUMERIC) AB_TRY(ps);
      char buf[1024] = "";
      if (ab_ctx_error_count(ctx) > 0) snprintf(buf, sizeof buf, "%s", ab_ctx_error_get(ctx, 0)->msg);
      AB_ALLOC(fail[i], strlen(buf) + 1);
      memcpy(fail[i], buf, strlen(buf) + 1);
      n_fail++;
      ab_ctx_clear(ctx);
      warm.have = 0;
      AB_ALLOC(res[i], 1); /* an empty result for the failed point */
      res[i]->n = 0;
    }
    if (!c->quiet && n_rpm > 1)
      fprintf(stderr, "stability: %d / %d (%.4g rpm)%s\n", i + 1, n_rpm, rpm[i], fail[i] ? " failed" : "");
  }
  /* the least stable mode over all points */
  int li = -1, lj = 0;
  for (int i = 0; i < n_rpm; i++)
    for (int j = 0; j < res[i]->n; j++)
      if (li < 0 || res[i]->modes[j].real > res[li]->modes[lj].real) li = i, lj = j;
  if (plot && rp) {
    /* real part and frequency versus rotor speed: each mode followed from speed to speed by its signature
     * (participation by blade mode, harmonic and inflow) and frequency, the legend naming it at the first speed */
    static ab_plot_series sr[MAX_TRACKS], sf[MAX_TRACKS];
    static char names[MAX_TRACKS][96];
    static int tip[MAX_TRACKS];
    double *x = NULL, *yr = NULL, *yf = NULL;
    int *used = NULL, nt = 0, maxm = 0;
    for (int i = 0; i < n_rpm; i++) maxm = res[i]->n > maxm ? res[i]->n : maxm;
    AB_ALLOC(x, n_rpm);
    AB_ALLOC(yr, (size_t)MAX_TRACKS * n_rpm);
    AB_ALLOC(yf, (size_t)MAX_TRACKS * n_rpm);
    AB_ALLOC(used, maxm > 0 ? maxm : 1);
    for (size_t k = 0; k < (size_t)MAX_TRACKS * n_rpm; k++) yr[k] = yf[k] = NAN;
    for (int i = 0; i < n_rpm; i++) {
      x[i] = rpm[i];
      const ab_coupling_stab_result *R = res[i];
      for (int j = 0; j < R->n; j++) used[j] = 0;
      if (i > 0) {
        /* greedy assignment of the branches' last modes to this point's modes, cheapest pair first */
        const ab_coupling_stab_result *P = res[i - 1];
        const double Om = rpm[i] * 2.0 * AB_PI / 60.0;
        for (int pass = 0; pass < nt; pass++) {
          int bk = -1, bj = -1;
          double bc = INFINITY;
          for (int k = 0; k < nt; k++) {
            if (tip[k] < 0 || !isnan(yr[(size_t)k * n_rpm + i])) continue;
            const ab_coupling_stab_mode *mp = &P->modes[tip[k]];
            for (int j = 0; j < R->n; j++) {
              if (used[j]) continue;
              const ab_coupling_stab_mode *mj = &R->modes[j];
              double d = 0.0, na = 0.0, nb2 = 0.0;
              for (int q = 0; q < mj->n_sig && q < mp->n_sig; q++) {
                d += mj->sig[q] * mp->sig[q];
                na += mj->sig[q] * mj->sig[q];
                nb2 += mp->sig[q] * mp->sig[q];
              }
              const double cosv = na > 0.0 && nb2 > 0.0 ? d / sqrt(na * nb2) : 0.0;
              const double cost = (fabs(mj->omega - mp->omega) + fabs(mj->real - mp->real)) / Om + (1.0 - cosv);
              if (cost < bc) bc = cost, bk = k, bj = j;
            }
          }
          if (bk < 0) break;
          used[bj] = 1;
          tip[bk] = bj;
          yr[(size_t)bk * n_rpm + i] = R->modes[bj].real;
          yf[(size_t)bk * n_rpm + i] = R->modes[bj].freq_hz;
        }
        for (int k = 0; k < nt; k++)
          if (isnan(yr[(size_t)k * n_rpm + i])) tip[k] = -1; /* a branch that found no mode here ends */
      }
      for (int j = 0; j < R->n && nt < MAX_TRACKS; j++)
        if (!used[j]) {
          snprintf(names[nt], sizeof names[0], "%s", R->modes[j].label);
          tip[nt] = j;
          yr[(size_t)nt * n_rpm + i] = R->modes[j].real;
          yf[(size_t)nt * n_rpm + i] = R->modes[j].freq_hz;
          nt++;
        }
    }
    /* the curves drawn: the plot_modes least damped (largest real part over the sweep), least damped first */
    int order[MAX_TRACKS], ns = 0;
    double peak[MAX_TRACKS];
    for (int k = 0; k < nt; k++) {
      peak[k] = -INFINITY;
      for (int i = 0; i < n_rpm; i++)
        if (!isnan(yr[(size_t)k * n_rpm + i])) peak[k] = fmax(peak[k], yr[(size_t)k * n_rpm + i]);
      order[k] = k;
    }
    for (int k = 1; k < nt; k++) /* insertion sort by peak, descending */
      for (int m = k; m > 0 && peak[order[m]] > peak[order[m - 1]]; m--) {
        const int t = order[m];
        order[m] = order[m - 1];
        order[m - 1] = t;
      }
    ns = plot_modes > 0 && plot_modes < nt ? plot_modes : nt;
    for (int q = 0; q < ns; q++) {
      const int k = order[q];
      sr[q] = (ab_plot_series){names[k], n_rpm, x, yr + (size_t)k * n_rpm, AB_PLOT_LINESPOINTS, 0, 0};
      ab_cli_plot_series_look(q, &sr[q]);
      sf[q] = sr[q];
      sf[q].y = yf + (size_t)k * n_rpm;
    }
    /* the unstable range: where the largest real part is > 0, its ends interpolated linearly between points, shaded
     * in both panels behind the curves */
    char extra[4096];
    int len =
        snprintf(extra, sizeof extra, "set arrow from graph 0, first 0 to graph 1, first 0 nohead lw 2 lc rgb 'red'\n");
    double lo = NAN, prev = NAN;
    for (int i = 0; i <= n_rpm && len < (int)sizeof extra - 200; i++) {
      double mx = -INFINITY;
      if (i < n_rpm)
        for (int j = 0; j < res[i]->n; j++) mx = fmax(mx, res[i]->modes[j].real);
      const int uns = i < n_rpm && mx > AB_COUPLING_STAB_NEUTRAL * rpm[i] * AB_RPM;
      if (uns && isnan(lo)) lo = i == 0 ? rpm[0] : rpm[i - 1] + (rpm[i] - rpm[i - 1]) * (0.0 - prev) / (mx - prev);
      if (!uns && !isnan(lo)) {
        const double hi = i == n_rpm ? rpm[n_rpm - 1] : rpm[i - 1] + (rpm[i] - rpm[i - 1]) * prev / (prev - mx);
        len += snprintf(extra + len, sizeof extra - (size_t)len,
                        "set object rect from first %.17g, graph 0 to first %.17g, graph 1 behind fc rgb '#ffd8d8' "
                        "fs solid noborder\nset label 'unstable' at first %.17g, graph 0.96 center tc rgb '#c00000'\n",
                        lo, hi, 0.5 * (lo + hi));
        lo = NAN;
      }
      prev = mx;
    }
    ab_plot pan[2] = {{NULL, "", "rotor speed [rpm]", "real part [1/s] (> 0 unstable)", 0, 0, 0, 0, extra, ns, sr},
                      {NULL, "", "rotor speed [rpm]", "frequency [Hz]", 0, 0, 0, 0, extra, ns, sf}};
    char buf[4096];
    st = ab_cli_plot_panels(ctx, ab_cli_out_path(c, plot, buf, sizeof buf), "aeroelastic stability", 2, pan);
    ab_free(x);
    ab_free(yr);
    ab_free(yf);
    ab_free(used);
    AB_TRY(st);
    ab_cli_wrote(c, buf);
  }
  if (c->json) {
    cJSON *j = cJSON_CreateObject(), *pts = cJSON_CreateArray(), *ls = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "command", "stability");
    cJSON_AddStringToObject(j, "model", path);
    for (int i = 0; i < n_rpm; i++) {
      cJSON *p = cJSON_CreateObject(), *ms = cJSON_CreateArray();
      cJSON_AddNumberToObject(p, "rotor_speed", rpm[i] * 2.0 * AB_PI / 60.0);
      cJSON_AddNumberToObject(p, "rpm", rpm[i]);
      cJSON_AddNumberToObject(p, "mu", mu);
      cJSON_AddStringToObject(p, "method", ab_coupling_stab_method_name(res[i]->method));
      if (fail[i]) cJSON_AddStringToObject(p, "error", fail[i]);
      cJSON_AddNumberToObject(p, "collective", coll_used[i] / AB_DEG);
      for (int k = 0; k < res[i]->n; k++) {
        const ab_coupling_stab_mode *m = &res[i]->modes[k];
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "label", m->label);
        cJSON_AddStringToObject(e, "frame", m->frame);
        cJSON_AddStringToObject(e, "blade_mode", m->blade_label);
        cJSON_AddNumberToObject(e, "freq_hz", m->freq_hz);
        cJSON_AddNumberToObject(e, "per_rev", m->per_rev);
        cJSON_AddNumberToObject(e, "real", m->real);
        cJSON_AddNumberToObject(e, "damping_ratio", m->damping_ratio);
        cJSON_AddBoolToObject(e, "unstable", m->unstable);
        cJSON_AddNumberToObject(e, "participation", m->participation);
        cJSON_AddItemToArray(ms, e);
      }
      cJSON_AddItemToObject(p, "modes", ms);
      cJSON_AddItemToArray(pts, p);
    }
    cJSON_AddItemToObject(j, "points", pts);
    if (li >= 0) {
      cJSON_AddNumberToObject(ls, "rpm", rpm[li]);
      cJSON_AddStringToObject(ls, "label", res[li]->modes[lj].label);
      cJSON_AddNumberToObject(ls, "real", res[li]->modes[lj].real);
    }
    cJSON_AddItemToObject(j, "least_stable", ls);
    ab_cli_json_print_model(c, path, model, j);
  } else {
    for (int i = 0; i < n_rpm; i++) {
      printf("%s: %.4g rpm (%.4g rad/s), mu %.3g, collective %.4f deg, %s\n", path, rpm[i], rpm[i] * 2.0 * AB_PI / 60.0,
             mu, coll_used[i] / AB_DEG, ab_coupling_stab_method_name(res[i]->method));
      if (fail[i]) {
        printf("  FAILED: %s\n", fail[i]);
        continue;
      }
      printf("  %-28s %-5s %-8s %10s %9s %12s %9s\n", "mode", "blade", "frame", "freq [Hz]", "per rev", "real [1/s]",
             "zeta");
      for (int k = 0; k < res[i]->n; k++) {
        const ab_coupling_stab_mode *m = &res[i]->modes[k];
        printf("  %-28s %-5s %-8s %10.4f %9.4f %12.5g %9.4f%s\n", m->label, m->blade_label, m->frame, m->freq_hz,
               m->per_rev, m->real, m->damping_ratio, m->unstable ? "  UNSTABLE" : "");
      }
    }
    if (li >= 0)
      printf("least stable: %s at %.4g rpm, real part %.5g 1/s%s\n", res[li]->modes[lj].label, rpm[li],
             res[li]->modes[lj].real, res[li]->modes[lj].unstable ? " (unstable)" : "");
  }
  /* points without an answer make the run a numerical failure, after the others were shown */
  AB_CHECK(n_fail == 0, AB_E_NO_CONVERGENCE,
           "stability: %d of %d rotor speeds have no periodic state to linearise about (listed with their errors)",
           n_fail, n_rpm);
cleanup:
  if (fail)
    for (int i = 0; i < n_rpm; i++) ab_free(fail[i]);
  ab_free(fail);
  ab_free(warm.y);
  if (res)
    for (int i = 0; i < n_rpm; i++) ab_coupling_stab_result_destroy(&res[i]);
  ab_free(res);
  ab_free(coll_used);
  free(rpm);
  ab_input_model_destroy(&model);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
