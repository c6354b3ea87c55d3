/* aeroblade polar: look up CL, CD, CM in a C81 airfoil table (docs/cli.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 *   aeroblade polar FILE.c81 --alpha DEG|FROM:TO:N|A1,A2,.. --mach M|FROM:TO:N|M1,M2,.. [--plot FILE] [--json]
 * Bilinear in (alpha, Mach), alpha wrapped to -180..180 deg; outside the table the value is held at
 * the edge and reported as clamped. One alpha and one Mach give the single-point output; a range or a
 * list in either gives a table of points, Mach outer, alpha inner, each the same lookup as the single point. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aero/ab_aero.h"
#include "cli/cli.h"
#include "cli/plot.h"
#include "input/ab_input.h"

/* The coefficients of point (Mach j, alpha i) are at co[j * na + i]. */
typedef struct polar_grid {
  int na, nm;
  const double *alpha_deg, *mach;
  const ab_aero_coeffs *co;
} polar_grid;

/* CL, CD, CM in three panels: against alpha, a curve per Mach (colour and dash pattern by Mach); or, with a single
 * alpha and several Mach numbers, against Mach. */
static ab_status polar_plot(ab_ctx *ctx, const polar_grid *g, const char *path, const char *title) {
  ab_status st = AB_OK;
  const int vs_mach = g->na == 1 && g->nm > 1;
  const int nc = vs_mach ? 1 : g->nm, np = vs_mach ? g->nm : g->na; /* curves, points per curve */
  const size_t cstride = vs_mach ? 0 : (size_t)g->na, pstride = vs_mach ? (size_t)g->na : 1; /* into g->co */
  const double *x = vs_mach ? g->mach : g->alpha_deg;
  ab_plot_series *se = NULL;
  double *y = NULL, x0 = x[0], x1 = x[0];
  char(*names)[48] = NULL;
  char ttl[600];
  AB_ALLOC(se, (size_t)3 * nc);
  AB_ALLOC(y, (size_t)3 * nc * np);
  AB_ALLOC(names, nc);
  for (int i = 1; i < np; i++) x0 = fmin(x0, x[i]), x1 = fmax(x1, x[i]);
  for (int j = 0; j < nc; j++) {
    if (vs_mach)
      snprintf(names[j], sizeof names[j], "alpha = %g deg", g->alpha_deg[0]);
    else
      snprintf(names[j], sizeof names[j], "M = %g", g->mach[j]);
    for (int c = 0; c < 3; c++) {
      ab_plot_series *e = &se[(size_t)c * nc + j];
      double *yc = y + ((size_t)c * nc + j) * np;
      for (int i = 0; i < np; i++) {
        const ab_aero_coeffs *p = &g->co[j * cstride + i * pstride];
        yc[i] = c == 0 ? p->cl : c == 1 ? p->cd : p->cm;
      }
      e->title = names[j];
      e->n = np;
      e->x = x;
      e->y = yc;
      e->style = np > 1 ? AB_PLOT_LINESPOINTS : AB_PLOT_POINTS;
      e->dash = 1 + j % 5; /* gnuplot's five dash types; with its eight colours no two of 40 curves alike */
    }
  }
  snprintf(ttl, sizeof ttl, "Airfoil polar: %s", title);
  {
    const char *xl = vs_mach ? "Mach number M [-]" : "angle of attack alpha [deg]";
    const char *zero = "set xzeroaxis lt -1 lw 1 lc rgb '#808080'";
    static const char *const what[3] = {"lift", "drag", "pitching moment"}, *const ylabel[3] = {
                                                                                "lift coefficient CL [-]",
                                                                                "drag coefficient CD [-]",
                                                                                "pitching-moment coefficient CM [-]"};
    ab_plot pan[3];
    for (int c = 0; c < 3; c++) pan[c] = (ab_plot){path, what[c], xl, ylabel[c], x0, x1, 0, 0, zero, nc, se + c * nc};
    AB_TRY(ab_cli_plot_panels(ctx, path, ttl, 3, pan));
  }
cleanup:
  ab_free(se);
  ab_free(y);
  ab_free(names);
  return st;
}

static cJSON *points_json(const polar_grid *g) {
  cJSON *pts = cJSON_CreateArray();
  for (int j = 0; pts && j < g->nm; j++) {
    for (int i = 0; i < g->na; i++) {
      const ab_aero_coeffs *co = &g->co[(size_t)j * g->na + i];
      cJSON *p = cJSON_CreateObject();
      if (!p || !cJSON_AddItemToArray(pts, p)) {
        cJSON_Delete(p);
        cJSON_Delete(pts);
        return NULL;
      }
      if (!cJSON_AddNumberToObject(p, "alpha", g->alpha_deg[i]) || !cJSON_AddNumberToObject(p, "mach", g->mach[j]) ||
          !cJSON_AddNumberToObject(p, "cl", co->cl) || !cJSON_AddNumberToObject(p, "cd", co->cd) ||
          !cJSON_AddNumberToObject(p, "cm", co->cm) || !cJSON_AddBoolToObject(p, "clamped", co->clamped)) {
        cJSON_Delete(pts); /* and p with it */
        return NULL;
      }
    }
  }
  return pts;
}

static void points_table(const polar_grid *g) {
  int n_clamped = 0;
  printf("   Mach  alpha [deg]          CL          CD          CM\n");
  for (int j = 0; j < g->nm; j++) {
    for (int i = 0; i < g->na; i++) {
      const ab_aero_coeffs *co = &g->co[(size_t)j * g->na + i];
      printf("%7.4f  %11.4f  %10.6f  %10.6f  %10.6f%s\n", g->mach[j], g->alpha_deg[i], co->cl, co->cd, co->cm,
             co->clamped ? "  *" : "");
      n_clamped += co->clamped;
    }
    if (j + 1 < g->nm) printf("\n");
  }
  if (n_clamped)
    printf("\n* %d point%s outside the table: held at the table edge (clamped)\n", n_clamped, n_clamped > 1 ? "s" : "");
}

int ab_cli_polar(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_c81 *table = NULL;
  ab_aero_airfoil *af = NULL;
  ab_aero_coeffs *co = NULL;
  double *alpha_deg = NULL, *mach = NULL;
  int na = 0, nm = 0, multi_a = 0, multi_m = 0, multi, ra, rm;
  const char *path, *plot = NULL;
  char buf[4096];

  /* options first, so that their values are not taken for the positional FILE */
  ra = ab_cli_opt_values(ctx, a, "alpha", &alpha_deg, &na, &multi_a);
  rm = ab_cli_opt_values(ctx, a, "mach", &mach, &nm, &multi_m);
  if (ab_cli_opt_str(a, "plot", &plot) && !plot) {
    st = AB_ERR(ctx, AB_E_USAGE, "--plot needs a file name (.png, .svg or .pdf)");
    goto cleanup;
  }
  path = ab_cli_positional(a, 0);
  if (ra < 0 || rm < 0) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_CHECK(path != NULL, AB_E_USAGE, "polar: missing FILE.c81 (usage: aeroblade polar FILE.c81 --alpha DEG --mach M)");
  AB_CHECK(ra == 1, AB_E_USAGE, "polar: --alpha DEG is required (angle of attack in degrees)");
  AB_CHECK(rm == 1, AB_E_USAGE, "polar: --mach M is required (Mach number >= 0)");
  for (int j = 0; j < nm; j++) AB_CHECK(mach[j] >= 0.0, AB_E_USAGE, "polar: --mach must be >= 0, got %g", mach[j]);
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  multi = multi_a || multi_m;
  AB_CHECK((double)na * nm <= AB_CLI_MAX_VALUES, AB_E_USAGE, "polar: %d alpha x %d Mach values: at most %d points", na,
           nm, AB_CLI_MAX_VALUES);
  AB_TRY(ab_input_c81_read(ctx, path, &table));
  AB_TRY(ab_aero_airfoil_create_c81(ctx, table, &af));
  AB_ALLOC(co, (size_t)na * nm);
  for (int j = 0; j < nm; j++)
    for (int i = 0; i < na; i++)
      AB_TRY(ab_aero_airfoil_eval(ctx, af, alpha_deg[i] * AB_DEG, mach[j], NULL, &co[(size_t)j * na + i]));
  {
    polar_grid g = {na, nm, alpha_deg, mach, co};
    if (plot) {
      char ttl[512];
      snprintf(ttl, sizeof ttl, "%s (%s)", table->name, path);
      AB_TRY(polar_plot(ctx, &g, ab_cli_out_path(c, plot, buf, sizeof buf), ttl));
      ab_cli_wrote(c, buf);
    }
    if (c->json) {
      cJSON *o = cJSON_CreateObject(), *pts = NULL;
      int ok =
          o && cJSON_AddStringToObject(o, "command", "polar") && cJSON_AddStringToObject(o, "airfoil", table->name);
      if (ok && multi) {
        ok = (pts = points_json(&g)) != NULL && cJSON_AddItemToObject(o, "points", pts);
        if (!ok) cJSON_Delete(pts);
      } else if (ok) {
        ok = cJSON_AddNumberToObject(o, "alpha", alpha_deg[0]) && cJSON_AddNumberToObject(o, "mach", mach[0]) &&
             cJSON_AddNumberToObject(o, "cl", co->cl) && cJSON_AddNumberToObject(o, "cd", co->cd) &&
             cJSON_AddNumberToObject(o, "cm", co->cm) && cJSON_AddBoolToObject(o, "clamped", co->clamped);
      }
      if (ok && plot) ok = cJSON_AddStringToObject(o, "plot", ab_cli_out_path(c, plot, buf, sizeof buf)) != NULL;
      if (!ok) {
        cJSON_Delete(o);
        st = AB_ERR(ctx, AB_E_NOMEM, "polar: out of memory building the JSON output");
        goto cleanup;
      }
      ab_cli_json_print(c, path, o);
    } else {
      printf("airfoil  %s (%s)\n", table->name, path);
      if (multi) {
        printf("\n");
        points_table(&g);
      } else {
        printf("alpha    %.4f deg\nmach     %.4f\n", alpha_deg[0], mach[0]);
        printf("CL       %.6f\nCD       %.6f\nCM       %.6f\n", co->cl, co->cd, co->cm);
        if (co->clamped) printf("note     alpha or Mach outside the table: held at the table edge (clamped)\n");
      }
      if (plot) printf("%splot written to %s\n", multi ? "\n" : "", ab_cli_out_path(c, plot, buf, sizeof buf));
    }
  }
cleanup:
  ab_free(co);
  free(alpha_deg);
  free(mach);
  ab_aero_airfoil_destroy(&af);
  ab_input_c81_destroy(&table);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
