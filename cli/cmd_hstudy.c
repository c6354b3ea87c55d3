/* aeroblade hstudy: frequencies versus the stiffness factor H (seed 004 eqs 29-31: H scales the structural
 * stiffness only, K = H Ke + Omega^2 Komega), branches tracked across H by MAC; table, JSON, plot.
 * Per-direction factors (--H-flap, --H-lag, --H-torsion, --H-axial) and --mass-factor rebuild the blade once.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beam/ab_beam.h"
#include "cli/cli.h"
#include "cli/plot.h"
#include "cli/struct_common.h"
#include "coupling/ab_coupling.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

/* --H LIST (or a range FROM:TO:N) of stiffness factors > 0. */
static int parse_H(ab_ctx *ctx, ab_cli_args *a, double **H, int *nH) {
  int multi, r = ab_cli_opt_values(ctx, a, "H", H, nH, &multi);
  if (r == 0) AB_ERR(ctx, AB_E_USAGE, "hstudy needs --H LIST (e.g. --H 0.5,0.75,1,1.5,2)");
  for (int i = 0; r > 0 && i < *nH; i++)
    if (!((*H)[i] > 0)) {
      AB_ERR(ctx, AB_E_USAGE, "--H expects stiffness factors > 0 (e.g. 0.5,0.75,1,1.5,2), got %g", (*H)[i]);
      r = -1;
    }
  return r > 0 ? 0 : -1;
}

static int factor_opt(ab_ctx *ctx, ab_cli_args *a, const char *name, double *f) {
  int r = ab_cli_opt_double(ctx, a, name, f);
  if (r > 0 && !(*f > 0)) {
    AB_ERR(ctx, AB_E_USAGE, "--%s must be > 0, got %g", name, *f);
    return -1;
  }
  return r < 0 ? -1 : 0;
}

static ab_status hstudy_plot(ab_ctx *ctx, const ab_modal_sweep *sw, const char *path, const char *title, double Omega) {
  ab_status st = AB_OK;
  int nb = sw->n_branches, np = sw->n_points;
  ab_plot_series *se = NULL;
  double *y = NULL;
  char ttl[512];
  AB_ALLOC(se, nb);
  AB_ALLOC(y, (size_t)np * nb);
  for (int b = 0; b < nb; b++) {
    for (int i = 0; i < np; i++) {
      double w = sw->omega[(size_t)i * nb + b];
      y[(size_t)b * np + i] = Omega > 0 ? w / Omega : w / (2 * AB_PI);
    }
    se[b].title = sw->label[b];
    se[b].n = np;
    se[b].x = sw->H;
    se[b].y = y + (size_t)b * np;
    se[b].style = AB_PLOT_LINESPOINTS;
    ab_cli_plot_series_look(b, &se[b]); /* distinct beyond eight branches */
  }
  snprintf(ttl, sizeof ttl, "Stiffness-factor study: %s (%.4g rpm)", title, Omega / AB_RPM);
  {
    ab_plot p = {
        path, ttl, "stiffness factor H [-]", Omega > 0 ? "frequency [per rev]" : "frequency [Hz]", 0, 0, 0, 0, NULL,
        nb,   se};
    AB_TRY(ab_cli_plot(ctx, &p));
  }
cleanup:
  ab_free(se);
  ab_free(y);
  return st;
}

/* FILE -> FILE-stem_response.ext (tip flap displacement) and FILE-stem_velocity.ext (tip flap velocity) */
static ab_status response_plots(ab_ctx *ctx, const ab_cli_common *c, const char *plot, const char *title, int nH,
                                const double *H, int n_out, const int *n_resp, const double *t, const double *w,
                                const double *wd) {
  ab_status st = AB_OK;
  ab_plot_series *se = NULL;
  char(*names)[32] = NULL;
  char base[4096], file[4200], ttl[512];
  const char *dot;
  AB_ALLOC(se, nH);
  AB_ALLOC(names, nH);
  snprintf(base, sizeof base, "%s", plot);
  dot = strrchr(base, '.');
  for (int pass = 0; pass < 2; pass++) {
    snprintf(file, sizeof file, "%.*s_%s%s", (int)(dot ? dot - base : (long)strlen(base)), base,
             pass ? "velocity" : "response", dot ? dot : ".png");
    for (int i = 0; i < nH; i++) {
      snprintf(names[i], sizeof names[i], "H = %g", H[i]);
      se[i].title = names[i];
      se[i].n = n_resp[i];
      se[i].x = t + (size_t)i * n_out;
      se[i].y = (pass ? wd : w) + (size_t)i * n_out;
      se[i].style = AB_PLOT_LINES;
      ab_cli_plot_series_look(i, &se[i]);
    }
    snprintf(ttl, sizeof ttl, "Tip flap %s from rest, stiffness factor H: %s", pass ? "velocity" : "displacement",
             title);
    {
      char pbuf[4400];
      ab_plot p = {ab_cli_out_path(c, file, pbuf, sizeof pbuf),
                   ttl,
                   "time [s]",
                   pass ? "tip flap velocity [m/s]" : "tip flap displacement [m]",
                   0,
                   0,
                   0,
                   0,
                   NULL,
                   nH,
                   se};
      AB_TRY(ab_cli_plot(ctx, &p));
      ab_cli_wrote(c, p.path);
    }
  }
cleanup:
  ab_free(se);
  ab_free(names);
  return st;
}

/* Tip flap over the last revolution of a response (the last `per` of its n samples): mean, min, max of w and the
 * largest |w'| (the start-up transient left out, as the table's header says). */
typedef struct last_rev {
  double mean, min, max, vmax;
} last_rev;
static last_rev last_rev_of(int n, int per, const double *w, const double *wd) {
  last_rev s = {0, INFINITY, -INFINITY, 0};
  int k0 = n - per > 0 ? n - per : 0;
  for (int k = k0; k < n; k++) {
    s.mean += w[k] / (n - k0);
    s.min = fmin(s.min, w[k]);
    s.max = fmax(s.max, w[k]);
    s.vmax = fmax(s.vmax, fabs(wd[k]));
  }
  return s;
}

int ab_cli_hstudy(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  const char *path, *plot = NULL;
  ab_input_model *model = NULL;
  ab_beam *beam = NULL;
  ab_modal_sweep *sw = NULL;
  ab_modal_sweep_opts swo;
  ab_cli_struct_opts so;
  double *H = NULL, *rt = NULL, *rw = NULL, *rwd = NULL;
  int nH = 0, n_modes = 8, r, response = 0, revs = 10, n_out = 0, *n_resp = NULL, per = 0;
  double dpsi = 0;
  ab_coupling_blade *blade = NULL;
  char buf[4096];

  path = ab_cli_positional(a, 0);
  if (!path) {
    AB_ERR(ctx, AB_E_USAGE, "hstudy: missing MODEL (usage: aeroblade hstudy MODEL --H 0.5,0.75,1,1.5,2)");
    return 1;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  n_modes = ab_cli_default_modes(model, n_modes);
  if (parse_H(ctx, a, &H, &nH)) goto cleanup;
  if (ab_cli_struct_opts_parse(ctx, a, model, &so)) goto cleanup;
  if (factor_opt(ctx, a, "H-flap", &model->structure.f_flap) || factor_opt(ctx, a, "H-lag", &model->structure.f_lag) ||
      factor_opt(ctx, a, "H-torsion", &model->structure.f_torsion) ||
      factor_opt(ctx, a, "H-axial", &model->structure.f_axial) ||
      factor_opt(ctx, a, "mass-factor", &model->structure.f_mass))
    goto cleanup;
  r = ab_cli_opt_int(ctx, a, "modes", &n_modes);
  so.modes_given = r > 0;
  if (r < 0) goto cleanup;
  if (n_modes < 1) {
    AB_ERR(ctx, AB_E_USAGE, "--modes must be >= 1, got %d", n_modes);
    goto cleanup;
  }
  if (ab_cli_opt_str(a, "plot", &plot) && !plot) {
    AB_ERR(ctx, AB_E_USAGE, "--plot needs a file name (.png, .svg or .pdf)");
    goto cleanup;
  }
  response = ab_cli_flag(a, "response");
  revs = model->simulation.revs > 0 ? model->simulation.revs : 10;
  r = ab_cli_opt_int(ctx, a, "revs", &revs);
  if (r < 0) goto cleanup;
  if (revs < 1) {
    AB_ERR(ctx, AB_E_USAGE, "--revs must be >= 1, got %d", revs);
    goto cleanup;
  }
  if (ab_cli_unused(ctx, a)) goto cleanup;
  if (response && !model->aero.present) {
    AB_ERR_AT(
        ctx, AB_E_INPUT, model->rotor.loc,
        "hstudy --response flies the blade in the rotor's aerodynamics: the model needs an aero block (airfoils or "
        "aero.linear, chord column)");
    goto cleanup;
  }
  AB_TRY(ab_modal_torsion_inertia_check(ctx, model));

  AB_TRY(ab_cli_sweep(ctx, c, model, &so, n_modes, nH, H, NULL, &beam, &sw, &swo));
  ab_cli_warn_unresolved(ctx, so.beam.n_elements > 0 ? AB_SRCLOC_NONE : model->mesh_loc, beam, sw->n_branches,
                         (const char(*)[8])sw->label, sw->kind, NULL);
  if (plot) {
    AB_TRY(hstudy_plot(ctx, sw, ab_cli_out_path(c, plot, buf, sizeof buf),
                       model->name && model->name[0] ? model->name : path, so.omega));
    ab_cli_wrote(c, buf);
  }
  if (response) {
    /* tip flap response versus time for each H (seed 004 fig 9), from rest, on the reduced blade built once */
    dpsi = model->simulation.dpsi > 0 ? model->simulation.dpsi : 2.0 * AB_DEG;
    per = (int)lround(2 * AB_PI / dpsi); /* samples in one revolution */
    n_out = (int)ceil(revs * 2 * AB_PI / dpsi) + 2;
    rt = calloc((size_t)n_out * nH, sizeof *rt);
    rw = calloc((size_t)n_out * nH, sizeof *rw);
    rwd = calloc((size_t)n_out * nH, sizeof *rwd);
    n_resp = calloc((size_t)nH, sizeof *n_resp);
    if (!rt || !rw || !rwd || !n_resp) {
      st = AB_ERR(ctx, AB_E_NOMEM, "out of memory for the responses");
      goto cleanup;
    }
    AB_TRY(ab_coupling_blade_build(ctx, model, &so.beam, n_modes, -1.0, so.omega, &blade));
    for (int i = 0; i < nH; i++) {
      if (c->progress) fprintf(stderr, "aeroblade hstudy: response for H = %g (%d of %d) ...\n", H[i], i + 1, nH);
      AB_TRY(ab_coupling_h_response(ctx, model, blade->red, H[i], revs, n_out, rt + (size_t)i * n_out,
                                    rw + (size_t)i * n_out, rwd + (size_t)i * n_out, &n_resp[i]));
    }
    if (plot)
      AB_TRY(response_plots(ctx, c, plot, model->name && model->name[0] ? model->name : path, nH, H, n_out, n_resp, rt,
                            rw, rwd));
  }

  if (c->json) {
    cJSON *o = cJSON_CreateObject(), *cases = cJSON_CreateArray();
    int nb = sw->n_branches;
    cJSON_AddStringToObject(o, "command", "hstudy");
    cJSON_AddStringToObject(o, "model", path);
    cJSON_AddStringToObject(o, "element", ab_beam_element_name(ab_beam_element_type(beam)));
    cJSON_AddNumberToObject(o, "elements", ab_beam_n_elements(beam));
    cJSON_AddNumberToObject(o, "dofs", ab_beam_n_dof(beam));
    cJSON_AddNumberToObject(o, "rotor_speed", so.omega);
    cJSON_AddNumberToObject(o, "rpm", so.omega / AB_RPM);
    cJSON_AddNumberToObject(o, "branches", nb);
    cJSON_AddItemToObject(o, "factors", ab_cli_factors_json(model)); /* on the section table; H on top */
    if (response) {
      cJSON_AddNumberToObject(o, "revs", revs);
      cJSON_AddNumberToObject(o, "dpsi", dpsi / AB_DEG);
      cJSON_AddNumberToObject(o, "reduced_modes", n_modes);
    }
    for (int i = 0; i < nH; i++) {
      cJSON *cs = cJSON_CreateObject(), *ms = cJSON_CreateArray();
      cJSON_AddNumberToObject(cs, "H", H[i]);
      /* the case's own labels in increasing frequency (as `modes` at this H); each mode also names its branch */
      int order[256];
      ab_beam_kind kind[256];
      char lab[256][8];
      const int no = nb < 256 ? nb : 256;
      ab_cli_point_labels(no, sw->omega + (size_t)i * nb, sw->energy + (size_t)i * nb * AB_BEAM_NKIND, order, kind,
                          lab);
      for (int k = 0; k < no; k++) {
        const int b = order[k];
        cJSON *mj =
            ab_cli_mode_json(k + 1, lab[b], kind[b], sw->omega[(size_t)i * nb + b], sw->zeta[(size_t)i * nb + b],
                             sw->energy + ((size_t)i * nb + b) * AB_BEAM_NKIND, so.omega, -1);
        cJSON_AddStringToObject(mj, "branch", sw->label[b]);
        cJSON_AddBoolToObject(mj, "resolved", ab_cli_mode_resolved(beam, kind[b], atoi(lab[b])));
        cJSON_AddItemToArray(ms, mj);
      }
      cJSON_AddItemToObject(cs, "modes", ms);
      if (response) {
        cJSON *ro = cJSON_CreateObject();
        cJSON_AddItemToObject(ro, "time", cJSON_CreateDoubleArray(rt + (size_t)i * n_out, n_resp[i]));
        cJSON_AddItemToObject(ro, "tip_flap", cJSON_CreateDoubleArray(rw + (size_t)i * n_out, n_resp[i]));
        cJSON_AddItemToObject(ro, "tip_flap_velocity", cJSON_CreateDoubleArray(rwd + (size_t)i * n_out, n_resp[i]));
        cJSON_AddStringToObject(ro, "start", "rest");
        {
          last_rev s = last_rev_of(n_resp[i], per, rw + (size_t)i * n_out, rwd + (size_t)i * n_out);
          cJSON *lr = cJSON_CreateObject();
          cJSON_AddNumberToObject(lr, "mean_tip_flap", s.mean);
          cJSON_AddNumberToObject(lr, "min_tip_flap", s.min);
          cJSON_AddNumberToObject(lr, "max_tip_flap", s.max);
          cJSON_AddNumberToObject(lr, "max_abs_tip_flap_velocity", s.vmax);
          cJSON_AddItemToObject(ro, "last_revolution", lr);
        }
        cJSON_AddItemToObject(cs, "response", ro);
      }
      cJSON_AddItemToArray(cases, cs);
    }
    cJSON_AddItemToObject(o, "cases", cases);
    /* largest ||(H Ke + Omega^2 Komega) x - omega^2 M x|| / (||K x|| + omega^2 ||M x||) of any mode at any point */
    cJSON_AddNumberToObject(o, "max_residual", sw->max_residual);
    cJSON_AddNumberToObject(o, "full_solves", sw->n_full);
    if (plot) cJSON_AddStringToObject(o, "plot", ab_cli_out_path(c, plot, buf, sizeof buf));
    ab_cli_json_print_model(c, path, model, o);
  } else {
    int nb = sw->n_branches;
    printf("%s\nstiffness-factor study at %.4g rad/s (%.4g rpm): frequencies in %s, branches tracked by MAC\n\n",
           model->name && model->name[0] ? model->name : path, so.omega, so.omega / AB_RPM,
           so.omega > 0 ? "per rev" : "Hz");
    printf("      H  ");
    for (int b = 0; b < nb; b++) printf(" %9s", sw->label[b]);
    printf("\n");
    for (int i = 0; i < nH; i++) {
      printf(" %6.3f  ", H[i]);
      for (int b = 0; b < nb; b++) {
        double w = sw->omega[(size_t)i * nb + b];
        printf(" %9.4f", so.omega > 0 ? w / so.omega : w / (2 * AB_PI));
      }
      printf("\n");
    }
    if (response) {
      printf("\ntip flap response from rest over %d revolutions (blade 1; mean and range over the last revolution):\n",
             revs);
      printf("      H    mean tip flap [m]   min [m]      max [m]      max |velocity| [m/s]\n");
      for (int i = 0; i < nH; i++) {
        last_rev s = last_rev_of(n_resp[i], per, rw + (size_t)i * n_out, rwd + (size_t)i * n_out);
        printf(" %6.3f   %14.6g   %11.5g  %11.5g   %11.5g\n", H[i], s.mean, s.min, s.max, s.vmax);
      }
    }
    if (plot) printf("\nplot written to %s\n", ab_cli_out_path(c, plot, buf, sizeof buf));
  }

cleanup:
  ab_coupling_blade_destroy(&blade);
  free(rt);
  free(rw);
  free(rwd);
  free(n_resp);
  free(H);
  ab_modal_sweep_destroy(&sw);
  ab_beam_destroy(&beam);
  ab_input_model_destroy(&model);
  if (st != AB_OK || ab_ctx_error_count(ctx) > 0) {
    if (st == AB_OK) st = ab_ctx_status(ctx);
    return ab_status_exit_code(st);
  }
  return 0;
}
