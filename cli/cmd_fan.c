/* aeroblade fan: frequencies over a rotor-speed sweep (fan / Campbell diagram) with MAC-tracked branches,
 * Southwell coefficients, crossings with the per-rev lines, optional plot.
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
#include "input/ab_input.h"
#include "modal/ab_modal.h"

/* "FROM:TO:N" -> n values, FROM >= 0 (rad/s when scale = AB_RPM for rpm input). */
static int parse_range(ab_ctx *ctx, const char *opt, const char *s, double scale, double **out, int *n) {
  int multi;
  if (s && !strchr(s, ':')) {
    AB_ERR(ctx, AB_E_USAGE, "--%s expects FROM:TO:N (e.g. 0:500:51), got \"%s\"", opt, s);
    return -1;
  }
  if (ab_cli_parse_values(ctx, opt, s, out, n, &multi)) return -1;
  if (!((*out)[0] >= 0)) {
    AB_ERR(ctx, AB_E_USAGE, "--%s %s: need 0 <= FROM < TO and 2 <= N <= %d", opt, s, AB_CLI_MAX_VALUES);
    return -1;
  }
  for (int i = 0; i < *n; i++) (*out)[i] *= scale;
  return 0;
}

static ab_status fan_plot(ab_ctx *ctx, const ab_modal_sweep *sw, const char *path, const char *title, double Omega_op,
                          int per_rev_axis, int max_per_rev) {
  ab_status st = AB_OK;
  int nb = sw->n_branches, np = sw->n_points, ns = nb + max_per_rev;
  ab_plot_series *se = NULL;
  double *x = NULL, *y = NULL, *lx = NULL, *ly = NULL;
  char extra[4096], ttl[512];
  double ymax = 0;
  AB_ALLOC(se, ns);
  AB_ALLOC(x, np);
  AB_ALLOC(y, (size_t)np * nb);
  AB_ALLOC(lx, 2);
  AB_ALLOC(ly, 2 * max_per_rev);
  for (int i = 0; i < np; i++) x[i] = sw->Omega[i] / AB_RPM;
  for (int b = 0; b < nb; b++) {
    for (int i = 0; i < np; i++) {
      double w = sw->omega[(size_t)i * nb + b];
      y[(size_t)b * np + i] = per_rev_axis ? (sw->Omega[i] > 0 ? w / sw->Omega[i] : NAN) : w / (2 * AB_PI);
      if (isfinite(y[(size_t)b * np + i])) ymax = fmax(ymax, y[(size_t)b * np + i]);
    }
    se[b].title = sw->label[b];
    se[b].n = np;
    se[b].x = x;
    se[b].y = y + (size_t)b * np;
    se[b].style = AB_PLOT_LINESPOINTS;
    ab_cli_plot_series_look(b, &se[b]); /* distinct beyond eight branches */
  }
  lx[0] = x[0];
  lx[1] = x[np - 1];
  for (int r = 1; r <= max_per_rev; r++) {
    double *yy = ly + 2 * (r - 1);
    yy[0] = per_rev_axis ? r : r * sw->Omega[0] / (2 * AB_PI);
    yy[1] = per_rev_axis ? r : r * sw->Omega[np - 1] / (2 * AB_PI);
    se[nb + r - 1].title = r == 1 ? "1, 2, ... per rev" : "";
    se[nb + r - 1].n = 2;
    se[nb + r - 1].x = lx;
    se[nb + r - 1].y = yy;
    se[nb + r - 1].style = AB_PLOT_DASHED;
  }
  {
    size_t k = 0;
    double ytop = per_rev_axis ? fmin(1.08 * ymax, max_per_rev + 0.5) : 1.08 * ymax;
    if (Omega_op > 0)
      k += (size_t)snprintf(
          extra + k, sizeof extra - k,
          "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead dt 3 lw 2 lc rgb '#c00000' front\n"
          "set label 'operating %.4g rpm' at %.10g, graph 0.97 right offset -0.5,0 tc rgb '#c00000' front\n",
          Omega_op / AB_RPM, Omega_op / AB_RPM, Omega_op / AB_RPM, Omega_op / AB_RPM);
    /* name each n/rev line where it leaves the plot: through the top, along the line just above the box; through the
     * right edge, just outside the box below the key, the labels pushed apart to a text line each (a leader from the
     * line's end when pushed), and inside the box at the right edge where the key takes the margin */
    double yl[64], prev = -1;
    int rr[64], nl = 0;
    const double gap = 0.035, key_bottom = 1 - 0.028 * (nb + 2);
    for (int r = 1; r <= max_per_rev && r <= 64; r++) {
      double ye = per_rev_axis ? r : r * sw->Omega[np - 1] / (2 * AB_PI);
      if (ye > ytop) {
        if (per_rev_axis) continue;
        k += (size_t)snprintf(extra + k, sizeof extra - k,
                              "set label '%d/rev' at %.10g, %.10g center offset 0,0.6 tc rgb '#606060'\n", r,
                              ytop * 2 * AB_PI / r / AB_RPM, ytop);
      } else {
        rr[nl] = r;
        yl[nl] = fmax(ye / ytop, prev + gap);
        prev = yl[nl++];
      }
    }
    for (int i = nl - 1; i >= 0; i--) /* the highest below the top, the others below it */
      if (yl[i] > (i == nl - 1 ? 1.0 : yl[i + 1] - gap)) yl[i] = i == nl - 1 ? 1.0 : yl[i + 1] - gap;
    for (int i = 0; i < nl && k < sizeof extra - 400; i++) {
      double yt = (per_rev_axis ? rr[i] : rr[i] * sw->Omega[np - 1] / (2 * AB_PI)) / ytop;
      if (yl[i] > key_bottom) {
        k += (size_t)snprintf(
            extra + k, sizeof extra - k,
            "set label '%d/rev' at graph 0.995, graph %.6g right offset 0,0.6 tc rgb '#606060' front\n", rr[i], yt);
        continue;
      }
      k += (size_t)snprintf(extra + k, sizeof extra - k,
                            "set label '%d/rev' at graph 1.025, graph %.6g left tc rgb '#606060'\n"
                            "set arrow from graph 1, graph %.6g to graph 1.02, graph %.6g nohead lc rgb '#a0a0a0'\n",
                            rr[i], yl[i], yt, yl[i]);
    }
  }
  snprintf(ttl, sizeof ttl, "Fan diagram: %s", title);
  {
    ab_plot p = {path,
                 ttl,
                 "rotor speed [rpm]",
                 per_rev_axis ? "frequency [per rev]" : "frequency [Hz]",
                 x[0],
                 x[np - 1],
                 0,
                 1.08 * ymax,
                 extra,
                 ns,
                 se};
    if (per_rev_axis) p.ymax = fmin(1.08 * ymax, max_per_rev + 0.5);
    AB_TRY(ab_cli_plot(ctx, &p));
  }
cleanup:
  ab_free(se);
  ab_free(x);
  ab_free(y);
  ab_free(lx);
  ab_free(ly);
  return st;
}

int ab_cli_fan(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  const char *path, *rpm_s = NULL, *om_s = NULL, *plot = NULL;
  ab_input_model *model = NULL;
  ab_beam *beam = NULL;
  ab_modal_sweep *sw = NULL;
  ab_modal_sweep_opts swo;
  ab_cli_struct_opts so;
  double *Om = NULL;
  int np = 0, n_modes = 8, r, per_rev_axis;
  char buf[4096];

  path = ab_cli_positional(a, 0);
  if (!path) {
    AB_ERR(ctx, AB_E_USAGE, "fan: missing MODEL (usage: aeroblade fan MODEL --rpm FROM:TO:N)");
    return 1;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  n_modes = ab_cli_default_modes(model, n_modes);
  {
    int have_rpm = ab_cli_opt_str(a, "rpm", &rpm_s), have_om = ab_cli_opt_str(a, "omega", &om_s);
    if (have_rpm && have_om) {
      AB_ERR(ctx, AB_E_USAGE, "give either --rpm FROM:TO:N or --omega FROM:TO:N, not both");
      goto cleanup;
    }
    if (!have_rpm && !have_om) {
      AB_ERR(ctx, AB_E_USAGE, "fan needs --rpm FROM:TO:N (or --omega FROM:TO:N in rad/s)");
      goto cleanup;
    }
    if (parse_range(ctx, have_rpm ? "rpm" : "omega", have_rpm ? rpm_s : om_s, have_rpm ? AB_RPM : 1.0, &Om, &np))
      goto cleanup;
  }
  if (ab_cli_struct_opts_parse(ctx, a, model, &so)) goto cleanup;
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
  per_rev_axis = ab_cli_flag(a, "per-rev");
  if (ab_cli_unused(ctx, a)) goto cleanup;
  AB_TRY(ab_modal_torsion_inertia_check(ctx, model));

  AB_TRY(ab_cli_sweep(ctx, c, model, &so, n_modes, np, NULL, Om, &beam, &sw, &swo));
  ab_cli_warn_unresolved(ctx, so.beam.n_elements > 0 ? AB_SRCLOC_NONE : model->mesh_loc, beam, sw->n_branches,
                         (const char(*)[8])sw->label, sw->kind, NULL);
  if (sw->n_weak > 0)
    ab_warn_set(ctx, AB_SRCLOC_NONE,
                "branch tracking: %d steps with MAC below %.2f; refine the sweep (more points) near strong veerings",
                sw->n_weak, swo.mac_warn);
  if (plot) {
    const char *pp = ab_cli_out_path(c, plot, buf, sizeof buf);
    AB_TRY(fan_plot(ctx, sw, pp, model->name && model->name[0] ? model->name : path, model->rotor.omega, per_rev_axis,
                    swo.max_per_rev));
    ab_cli_wrote(c, pp);
  }

  if (c->json) {
    cJSON *o = cJSON_CreateObject(), *pts = cJSON_CreateArray(), *brs = cJSON_CreateArray(), *crs = cJSON_CreateArray();
    int nb = sw->n_branches;
    cJSON_AddStringToObject(o, "command", "fan");
    cJSON_AddStringToObject(o, "model", path);
    cJSON_AddStringToObject(o, "element", ab_beam_element_name(ab_beam_element_type(beam)));
    cJSON_AddNumberToObject(o, "elements", ab_beam_n_elements(beam));
    cJSON_AddNumberToObject(o, "dofs", ab_beam_n_dof(beam));
    cJSON_AddNumberToObject(o, "stiffness_factor", so.H);
    cJSON_AddNumberToObject(o, "operating_speed", model->rotor.omega);
    cJSON_AddBoolToObject(o, "per_rev_axis", per_rev_axis);
    for (int i = 0; i < np; i++) {
      cJSON *p = cJSON_CreateObject(), *ms = cJSON_CreateArray();
      /* the point's own labels (as `modes` at this speed); each mode also names its branch */
      int order[256], no = nb < 256 ? nb : 256;
      ab_beam_kind kind[256];
      char lab[256][8];
      ab_cli_point_labels(no, sw->omega + (size_t)i * nb, sw->energy + (size_t)i * nb * AB_BEAM_NKIND, order, kind,
                          lab);
      cJSON_AddNumberToObject(p, "rotor_speed", sw->Omega[i]);
      cJSON_AddNumberToObject(p, "rpm", sw->Omega[i] / AB_RPM);
      for (int k = 0; k < no; k++) {
        int b = order[k];
        cJSON *mj =
            ab_cli_mode_json(k + 1, lab[b], kind[b], sw->omega[(size_t)i * nb + b], sw->zeta[(size_t)i * nb + b],
                             sw->energy + ((size_t)i * nb + b) * AB_BEAM_NKIND, sw->Omega[i], -1);
        cJSON_AddStringToObject(mj, "branch", sw->label[b]);
        cJSON_AddBoolToObject(mj, "resolved", ab_cli_mode_resolved(beam, kind[b], atoi(lab[b])));
        cJSON_AddItemToArray(ms, mj);
      }
      cJSON_AddItemToObject(p, "modes", ms);
      cJSON_AddItemToArray(pts, p);
    }
    for (int b = 0; b < nb; b++) {
      cJSON *br = cJSON_CreateObject(), *rs = cJSON_CreateArray(), *fh = cJSON_CreateArray(), *pr = cJSON_CreateArray(),
            *mac = cJSON_CreateArray();
      for (int i = 0; i < np; i++) {
        double w = sw->omega[(size_t)i * nb + b];
        cJSON_AddItemToArray(rs, cJSON_CreateNumber(sw->Omega[i]));
        cJSON_AddItemToArray(fh, cJSON_CreateNumber(w / (2 * AB_PI)));
        cJSON_AddItemToArray(pr, sw->Omega[i] > 0 ? cJSON_CreateNumber(w / sw->Omega[i]) : cJSON_CreateNull());
        cJSON_AddItemToArray(mac, cJSON_CreateNumber(sw->mac[(size_t)i * nb + b]));
      }
      cJSON_AddStringToObject(br, "label", sw->label[b]);
      cJSON_AddStringToObject(br, "type", ab_cli_kind_name(sw->kind[b]));
      cJSON_AddBoolToObject(br, "resolved", ab_cli_mode_resolved(beam, sw->kind[b], atoi(sw->label[b])));
      cJSON_AddItemToObject(br, "rotor_speed", rs);
      cJSON_AddItemToObject(br, "freq_hz", fh);
      cJSON_AddItemToObject(br, "per_rev", pr);
      cJSON_AddItemToObject(br, "mac", mac);
      if (isfinite(sw->southwell[b]))
        cJSON_AddNumberToObject(br, "southwell", sw->southwell[b]);
      else
        cJSON_AddNullToObject(br, "southwell");
      cJSON_AddItemToArray(brs, br);
    }
    for (int k = 0; k < sw->n_crossings; k++) {
      cJSON *x = cJSON_CreateObject();
      cJSON_AddStringToObject(x, "branch", sw->label[sw->crossings[k].branch]);
      cJSON_AddNumberToObject(x, "per_rev_line", sw->crossings[k].per_rev);
      cJSON_AddNumberToObject(x, "rpm", sw->crossings[k].Omega / AB_RPM);
      cJSON_AddNumberToObject(x, "rotor_speed", sw->crossings[k].Omega);
      cJSON_AddItemToArray(crs, x);
    }
    cJSON_AddItemToObject(o, "points", pts);
    cJSON_AddItemToObject(o, "branches", brs);
    cJSON_AddItemToObject(o, "crossings", crs);
    cJSON_AddNumberToObject(o, "sweep_seconds", sw->seconds_total);
    /* largest ||(H Ke + Omega^2 Komega) x - omega^2 M x|| / (||K x|| + omega^2 ||M x||) of any mode at any point */
    cJSON_AddNumberToObject(o, "max_residual", sw->max_residual);
    cJSON_AddNumberToObject(o, "full_solves", sw->n_full);
    if (plot) cJSON_AddStringToObject(o, "plot", ab_cli_out_path(c, plot, buf, sizeof buf));
    ab_cli_json_print_model(c, path, model, o);
  } else {
    int nb = sw->n_branches;
    double op = model->rotor.omega;
    int iop = -1;
    for (int i = 0; i < np; i++)
      if (iop < 0 || fabs(sw->Omega[i] - op) < fabs(sw->Omega[iop] - op)) iop = i;
    printf("%s\nfan diagram: %s element, %d elements, H = %g; frequencies %s (* = nearest the operating %.4g rpm)\n\n",
           model->name && model->name[0] ? model->name : path, ab_beam_element_name(ab_beam_element_type(beam)),
           ab_beam_n_elements(beam), so.H, per_rev_axis ? "per rev (omega / rotor speed)" : "in Hz", op / AB_RPM);
    printf("     rpm  ");
    for (int b = 0; b < nb; b++) printf(" %9s", sw->label[b]);
    printf("\n");
    for (int i = 0; i < np; i++) {
      printf("%c%8.2f  ", i == iop && op > 0 ? '*' : ' ', sw->Omega[i] / AB_RPM);
      for (int b = 0; b < nb; b++) {
        double w = sw->omega[(size_t)i * nb + b];
        if (!per_rev_axis)
          printf(" %9.4f", w / (2 * AB_PI));
        else if (sw->Omega[i] > 0)
          printf(" %9.4f", w / sw->Omega[i]);
        else
          printf(" %9s", "-"); /* no per-rev value at rest */
      }
      printf("\n");
    }
    printf("\nSouthwell coefficients (omega^2 = omega_0^2 + K Omega^2, low-speed fit):\n ");
    for (int b = 0; b < nb; b++) {
      if (isfinite(sw->southwell[b]))
        printf(" %s %.4g", sw->label[b], sw->southwell[b]);
      else
        printf(" %s -", sw->label[b]);
    }
    printf("\n\ncrossings with the per-rev lines (resonance candidates):\n");
    if (sw->n_crossings == 0) printf("  none in this range\n");
    for (int k = 0; k < sw->n_crossings; k++)
      printf("  %-4s x %d/rev at %8.2f rpm (%.4g rad/s)\n", sw->label[sw->crossings[k].branch],
             sw->crossings[k].per_rev, sw->crossings[k].Omega / AB_RPM, sw->crossings[k].Omega);
    printf("\nsweep: %d points in %.3g s (first point %.3g s)\n", np, sw->seconds_total, sw->seconds_first);
    if (plot) printf("plot written to %s\n", ab_cli_out_path(c, plot, buf, sizeof buf));
  }

cleanup:
  free(Om);
  ab_modal_sweep_destroy(&sw);
  ab_beam_destroy(&beam);
  ab_input_model_destroy(&model);
  if (st != AB_OK || ab_ctx_error_count(ctx) > 0) {
    if (st == AB_OK) st = ab_ctx_status(ctx);
    return ab_status_exit_code(st);
  }
  return 0;
}
