/* aeroblade modes / check: rotating natural frequencies and mode shapes; model summary.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "aero/ab_aero.h"
#include "beam/ab_beam.h"
#include "cli/analysis.h"
#include "cli/cli.h"
#include "cli/plot.h"
#include "cli/struct_common.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

/* Mode shapes at the nodes; complex shapes (res->shape_im, the gyroscopic/damped solve) add the imaginary parts in
 * the same order as *_im columns after the real ones, whose names stay as for real modes. */
static ab_status write_shapes(ab_ctx *ctx, const ab_beam *b, const ab_modal_result *res, const char *path) {
  ab_status st = AB_OK;
  ab_atomic_file *af = NULL;
  FILE *f;
  const double *r = ab_beam_node_r(b);
  AB_TRY(ab_atomic_file_open(ctx, path, &af));
  f = ab_atomic_file_stream(af);
  fprintf(f, "# aeroblade %s mode shapes at the structural nodes (mass-normalised, SI; phi in rad)%s\n",
          AB_VERSION_STRING,
          res->shape_im ? "; complex modes: shape = real + i imaginary (_im) parts, of the root with Im s > 0" : "");
  fprintf(f, "mode,label,freq_hz,r,u,v,w,phi,v_slope,w_slope%s\n",
          res->shape_im ? ",u_im,v_im,w_im,phi_im,v_slope_im,w_slope_im" : "");
  for (int k = 0; k < res->n; k++) {
    for (int i = 0; i < ab_beam_n_nodes(b); i++) {
      double q[8];
      AB_TRY(ab_beam_eval(ctx, b, res->shape + (size_t)k * res->n_dof, r[i], q));
      /* the shortest decimals that read back as the computed doubles */
      char nb[32];
      fprintf(f, "%d,%s,%s", k + 1, res->label[k], ab_fmt_double(nb, sizeof nb, res->omega[k] / (2 * AB_PI)));
      const double v[7] = {r[i], q[AB_BEAM_U], q[AB_BEAM_V], q[AB_BEAM_W], q[AB_BEAM_PHI], q[6], q[7]};
      for (int c = 0; c < 7; c++) fprintf(f, ",%s", ab_fmt_double(nb, sizeof nb, v[c]));
      if (res->shape_im) {
        AB_TRY(ab_beam_eval(ctx, b, res->shape_im + (size_t)k * res->n_dof, r[i], q));
        const double vi[6] = {q[AB_BEAM_U], q[AB_BEAM_V], q[AB_BEAM_W], q[AB_BEAM_PHI], q[6], q[7]};
        for (int c = 0; c < 6; c++) fprintf(f, ",%s", ab_fmt_double(nb, sizeof nb, vi[c]));
      }
      fprintf(f, "\n");
    }
  }
  AB_TRY(ab_atomic_file_commit(ctx, &af));
cleanup:
  ab_atomic_file_abort(&af);
  return st;
}

/* Plot samples: every node and n_in points inside each element (at least ~400 in all), in increasing radius. */
static ab_status shape_samples(ab_ctx *ctx, const ab_beam *b, double **r_out, int *n_out) {
  ab_status st = AB_OK;
  const double *nr = ab_beam_node_r(b);
  int ne = ab_beam_n_nodes(b) - 1, n_in = ne >= 400 ? 1 : 400 / ne, n = ne * (n_in + 1) + 1, k = 0;
  double *r = NULL;
  AB_ALLOC(r, n);
  for (int e = 0; e < ne; e++)
    for (int j = 0; j <= n_in; j++) r[k++] = nr[e] + (nr[e + 1] - nr[e]) * j / (n_in + 1);
  r[k++] = nr[ne];
  *r_out = r;
  *n_out = n;
  r = NULL;
cleanup:
  ab_free(r);
  return st;
}

/* Mode k's flap w, lag v and torsion phi at the samples r (val: 3 x np). w and v are the element interpolation
 * (C1); phi, only C0 in both elements (linear in timoshenko, quadratic in flt), gets nodal slopes recovered as the
 * mean of the two elements' end slopes and, inside each element, the cubic Hermite correction that turns its end
 * slopes into those: the nodal values and the element's own shape are kept, and the kinks at the nodes go. */
static ab_status shape_values(ab_ctx *ctx, const ab_beam *b, const double *x, const double *r, int np, double *val,
                              double *s_node, double *s_elem) {
  ab_status st = AB_OK;
  const double *nr = ab_beam_node_r(b);
  int nn = ab_beam_n_nodes(b), e = 0;
  double q[8], qa[8];
  for (int i = 0; i + 1 < nn; i++) { /* one-sided slopes of phi at both ends of element i */
    double h = nr[i + 1] - nr[i], d = 1e-6 * h;
    AB_TRY(ab_beam_eval(ctx, b, x, nr[i], q));
    AB_TRY(ab_beam_eval(ctx, b, x, nr[i] + d, qa));
    s_elem[2 * i] = (qa[AB_BEAM_PHI] - q[AB_BEAM_PHI]) / d;
    AB_TRY(ab_beam_eval(ctx, b, x, nr[i + 1], q));
    AB_TRY(ab_beam_eval(ctx, b, x, nr[i + 1] - d, qa));
    s_elem[2 * i + 1] = (q[AB_BEAM_PHI] - qa[AB_BEAM_PHI]) / d;
  }
  for (int i = 0; i < nn; i++)
    s_node[i] = i == 0 ? s_elem[0] : i == nn - 1 ? s_elem[2 * i - 1] : 0.5 * (s_elem[2 * i - 1] + s_elem[2 * i]);
  for (int i = 0; i < np; i++) {
    double h, t;
    while (e + 2 < nn && r[i] > nr[e + 1]) e++;
    h = nr[e + 1] - nr[e];
    t = (r[i] - nr[e]) / h;
    AB_TRY(ab_beam_eval(ctx, b, x, r[i], q));
    val[i] = q[AB_BEAM_W];
    val[np + i] = q[AB_BEAM_V];
    val[2 * np + i] = q[AB_BEAM_PHI] + h * (t * (1 - t) * (1 - t) * (s_node[e] - s_elem[2 * e]) -
                                            t * t * (1 - t) * (s_node[e + 1] - s_elem[2 * e + 1]));
  }
cleanup:
  return st;
}

/* Largest |y| over the n samples; *sgn the sign of y there. */
static double peak_abs(int n, const double *y, double *sgn) {
  double big = 0;
  *sgn = 1;
  for (int i = 0; i < n; i++)
    if (fabs(y[i]) > big) big = fabs(y[i]), *sgn = y[i] >= 0 ? 1 : -1;
  return big;
}

/* Mode shapes versus radius in three panels (flap w, lag v, torsion phi). In each panel a mode's curve is scaled so
 * that its peak magnitude over the plotted samples is exactly 1, with one sign per mode (its dominant component
 * peaks at +1; the others keep their sign relative to it); a component with less than AB_CLI_SHAPE_MIN_ENERGY
 * of the mode's kinetic energy is left out of its panel (rounding noise scaled to 1 would look like a mode), and a
 * secondary component's legend gives its energy share. Every mode keeps one colour and dash in all panels. */
#define AB_CLI_SHAPE_MIN_ENERGY 1e-3
static ab_status plot_shapes(ab_ctx *ctx, const ab_beam *b, const ab_modal_result *res, const char *path,
                             const char *title) {
  ab_status st = AB_OK;
  const int nm = res->n, nn = ab_beam_n_nodes(b);
  const double *nr = ab_beam_node_r(b);
  int np = 0, ns[3] = {0, 0, 0};
  double *r = NULL, *val = NULL, *s_node = NULL, *s_elem = NULL;
  ab_plot_series *se = NULL;
  char(*leg)[64] = NULL;
  char ttl[512], hz[32];
  /* fixed margins: the three panels share one radius axis whatever their legends' widths */
  const char *margins = "set lmargin at screen 0.08\nset rmargin at screen 0.73";
  static const ab_beam_kind kind[3] = {AB_BEAM_KIND_FLAP, AB_BEAM_KIND_LAG, AB_BEAM_KIND_TORSION};
  AB_TRY(shape_samples(ctx, b, &r, &np));
  AB_ALLOC(val, (size_t)3 * nm * np);
  AB_ALLOC(s_node, nn);
  AB_ALLOC(s_elem, 2 * nn);
  AB_ALLOC(se, (size_t)3 * nm);
  AB_ALLOC(leg, (size_t)3 * nm);
  for (int k = 0; k < nm; k++) {
    double *v = val + (size_t)3 * k * np;
    const double *en = res->energy + (size_t)k * AB_BEAM_NKIND;
    int cd = 0; /* the dominant component: the mode's kind, else (axial) the plotted one with most energy */
    double sd, sc, big;
    AB_TRY(shape_values(ctx, b, res->shape + (size_t)k * res->n_dof, r, np, v, s_node, s_elem));
    for (int c = 1; c < 3; c++)
      if (kind[c] == res->kind[k] || (kind[cd] != res->kind[k] && en[kind[c]] > en[kind[cd]])) cd = c;
    peak_abs(np, v + (size_t)cd * np, &sd);
    for (int c = 0; c < 3; c++) {
      ab_plot_series *e;
      double *y = v + (size_t)c * np;
      big = peak_abs(np, y, &sc);
      if (en[kind[c]] < AB_CLI_SHAPE_MIN_ENERGY || big == 0) continue;
      for (int i = 0; i < np; i++) y[i] = y[i] / big * sd; /* divided first: exactly +-1 at the peak */
      e = &se[(size_t)c * nm + ns[c]++];
      snprintf(hz, sizeof hz, "%#.3g", res->omega[k] / (2 * AB_PI));
      if (hz[strlen(hz) - 1] == '.') hz[strlen(hz) - 1] = 0; /* 3 digits: "54.0", "107" */
      if (res->kind[k] == kind[c])
        snprintf(leg[(size_t)c * nm + k], sizeof leg[0], "%s %s Hz", res->label[k], hz);
      else
        snprintf(leg[(size_t)c * nm + k], sizeof leg[0], "%s %s Hz (%.2g %% %s)", res->label[k], hz, 100 * en[kind[c]],
                 ab_cli_kind_name(kind[c]));
      e->title = leg[(size_t)c * nm + k];
      e->n = np;
      e->x = r;
      e->y = v + (size_t)c * np;
      e->style = AB_PLOT_LINES;
      ab_cli_plot_series_look(k, e);
    }
  }
  snprintf(ttl, sizeof ttl, "Mode shapes: %s (each curve scaled to peak magnitude 1)", title);
  {
    ab_plot pan[3] = {
        {path, "flap w", "radius [m]", "flap w [-]", nr[0], nr[nn - 1], -1.05, 1.05, margins, ns[0], se},
        {path, "lag v", "radius [m]", "lag v [-]", nr[0], nr[nn - 1], -1.05, 1.05, margins, ns[1], se + nm},
        {path, "torsion phi", "radius [m]", "elastic twist phi [-]", nr[0], nr[nn - 1], -1.05, 1.05, margins, ns[2],
         se + 2 * nm}};
    AB_TRY(ab_cli_plot_panels(ctx, path, ttl, 3, pan));
  }
cleanup:
  ab_free(r);
  ab_free(val);
  ab_free(s_node);
  ab_free(s_elem);
  ab_free(se);
  ab_free(leg);
  return st;
}

void ab_cli_modes_clear(ab_cli_modes_solver *s) {
  ab_modal_result_destroy(&s->res);
  ab_modal_sym_destroy(&s->sym);
  ab_modal_gyro_destroy(&s->gyro);
  ab_beam_destroy(&s->beam);
}

ab_status ab_cli_modes_setup(ab_ctx *ctx, const ab_input_model *model, const ab_cli_struct_opts *so, int n_modes,
                             const ab_modal_opts *mo, int coriolis, int complex_shapes, ab_cli_modes_solver *s) {
  ab_status st = AB_OK;
  int damped = 0;
  s->mo = *mo;
  AB_TRY(ab_modal_damping_from_model(ctx, model, &s->damp, &damped));
  AB_TRY(ab_beam_create(ctx, model, &so->beam, &s->beam));
  if (so->modes_given) AB_TRY(ab_cli_check_modes(ctx, n_modes, s->beam));
  if (n_modes > ab_beam_n_dof(s->beam)) n_modes = ab_beam_n_dof(s->beam);
  s->mo.n_modes = n_modes;
  AB_TRY(ab_modal_result_create(ctx, ab_beam_n_dof(s->beam), n_modes, &s->res));
  /* gyroscopic/damped first-order solve with --coriolis, and automatically when the model has a lag damper
   * or structural damping (docs/cli.md, docs/theory.md) */
  s->coriolis = ab_modal_gyro_needed(s->beam, coriolis, damped);
  if (s->coriolis) {
    AB_TRY(ab_modal_gyro_create(ctx, ab_beam_M(s->beam), ab_beam_Ke(s->beam), ab_beam_Komega(s->beam),
                                ab_beam_G(s->beam), ab_beam_C(s->beam), &s->mo, &s->gyro));
    if (complex_shapes) AB_TRY(ab_modal_result_complex(ctx, s->res)); /* complex shapes: real and imaginary columns */
  } else {
    AB_TRY(ab_modal_sym_create_beam(ctx, s->beam, &s->mo, &s->sym));
  }
cleanup:
  return st;
}

ab_status ab_cli_modes_solve(ab_ctx *ctx, const ab_input_model *model, ab_cli_modes_solver *s, double H, double omega) {
  ab_status st = AB_OK;
  if (s->coriolis || omega != 0.0) AB_TRY(ab_modal_structural_check(ctx, model, s->beam, &s->mo, H));
  if (s->coriolis) {
    AB_TRY(ab_modal_static_check(ctx, s->beam, &s->mo, H, omega)); /* a divergence is not a gyroscopic mode */
    AB_TRY(ab_modal_gyro_solve(ctx, s->gyro, H, omega, &s->damp, s->res));
  } else {
    AB_TRY(ab_modal_sym_solve(ctx, s->sym, H, omega, s->res));
  }
  AB_TRY(ab_modal_classify(ctx, s->res, ab_beam_M(s->beam), ab_beam_dof_kind(s->beam)));
  AB_TRY(ab_modal_zero_modes(ctx, model, s->beam, s->res, H, omega));
cleanup:
  return st;
}

int ab_cli_modes(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  const char *path, *shapes = NULL, *method = NULL, *plot = NULL;
  ab_input_model *model = NULL;
  ab_cli_modes_solver ms = {0};
  const ab_beam *beam = NULL;
  int coriolis = 0;
  const ab_modal_result *res = NULL;
  ab_modal_opts mo;
  ab_cli_struct_opts so;
  int n_modes = 10, r;
  char buf[4096];

  path = ab_cli_positional(a, 0);
  if (!path) {
    AB_ERR(ctx, AB_E_USAGE, "modes: missing MODEL (usage: aeroblade modes MODEL [options])");
    return 1;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  n_modes = ab_cli_default_modes(model, n_modes);
  if (ab_cli_struct_opts_parse(ctx, a, model, &so)) goto cleanup;
  r = ab_cli_opt_int(ctx, a, "modes", &n_modes);
  if (r < 0) goto cleanup;
  if (n_modes < 1) {
    AB_ERR(ctx, AB_E_USAGE, "--modes must be >= 1, got %d", n_modes);
    goto cleanup;
  }
  if (ab_cli_opt_str(a, "shapes", &shapes) && !shapes) {
    AB_ERR(ctx, AB_E_USAGE, "--shapes needs a file name (CSV)");
    goto cleanup;
  }
  ab_modal_opts_default(&mo);
  if (ab_cli_opt_str(a, "method", &method)) {
    if (method && strcmp(method, "dense") == 0)
      mo.method = AB_MODAL_DENSE;
    else if (!method || strcmp(method, "arpack") != 0) {
      AB_ERR(ctx, AB_E_USAGE, "--method expects arpack or dense, got \"%s\"", method ? method : "");
      goto cleanup;
    }
  }
  coriolis = ab_cli_flag(a, "coriolis");
  if (ab_cli_opt_str(a, "plot", &plot) && !plot) {
    AB_ERR(ctx, AB_E_USAGE, "--plot needs a file name (.png, .svg or .pdf)");
    goto cleanup;
  }
  if (ab_cli_unused(ctx, a)) goto cleanup;
  AB_TRY(ab_modal_torsion_inertia_check(ctx, model));
  so.modes_given = r > 0; /* asked for: refused beyond the DOFs, not clamped */
  AB_TRY(ab_cli_modes_setup(ctx, model, &so, n_modes, &mo, coriolis, shapes != NULL, &ms));
  beam = ms.beam;
  if (c->dump_dir) AB_TRY(ab_cli_dump_matrices(ctx, c, beam, ab_cli_out_path(c, c->dump_dir, buf, sizeof buf)));
  AB_TRY(ab_cli_modes_solve(ctx, model, &ms, so.H, so.omega));
  res = ms.res;
  coriolis = ms.coriolis;
  ab_cli_warn_unresolved(ctx, so.beam.n_elements > 0 ? AB_SRCLOC_NONE : model->mesh_loc, beam, res->n,
                         (const char(*)[8])res->label, res->kind, res->order);
  if (shapes) {
    AB_TRY(write_shapes(ctx, beam, res, ab_cli_out_path(c, shapes, buf, sizeof buf)));
    ab_cli_wrote(c, buf);
  }
  if (plot) {
    AB_TRY(plot_shapes(ctx, beam, res, ab_cli_out_path(c, plot, buf, sizeof buf),
                       model->name && model->name[0] ? model->name : path));
    ab_cli_wrote(c, buf);
  }

  if (c->json) {
    cJSON *o = cJSON_CreateObject(), *arr = cJSON_CreateArray();
    cJSON_AddStringToObject(o, "command", "modes");
    cJSON_AddStringToObject(o, "model", path);
    cJSON_AddStringToObject(o, "element", ab_beam_element_name(ab_beam_element_type(beam)));
    cJSON_AddNumberToObject(o, "elements", ab_beam_n_elements(beam));
    cJSON_AddNumberToObject(o, "dofs", ab_beam_n_dof(beam));
    cJSON_AddNumberToObject(o, "rotor_speed", so.omega);
    cJSON_AddNumberToObject(o, "rpm", so.omega / AB_RPM);
    cJSON_AddNumberToObject(o, "stiffness_factor", so.H);
    cJSON_AddBoolToObject(o, "coriolis", coriolis);
    for (int k = 0; k < res->n; k++) {
      cJSON *mj = ab_cli_mode_json(k + 1, res->label[k], res->kind[k], res->omega[k], res->zeta ? res->zeta[k] : 0.0,
                                   res->energy + (size_t)k * AB_BEAM_NKIND, so.omega, res->residual[k]);
      cJSON_AddBoolToObject(mj, "resolved", ab_cli_mode_resolved(beam, res->kind[k], res->order[k]));
      cJSON_AddItemToArray(arr, mj);
    }
    cJSON_AddItemToObject(o, "modes", arr);
    if (shapes) cJSON_AddStringToObject(o, "shapes", ab_cli_out_path(c, shapes, buf, sizeof buf));
    if (plot) cJSON_AddStringToObject(o, "plot", ab_cli_out_path(c, plot, buf, sizeof buf));
    ab_cli_json_print_model(c, path, model, o);
  } else {
    printf("%s\n", model->name && model->name[0] ? model->name : path);
    if (coriolis)
      printf("gyroscopic/damped modes (first-order form): frequency = |Im s|, damping ratio = -Re s / |s|\n");
    printf("%s element, %d elements, %d DOF, rotor speed %.4g rad/s (%.4g rpm), H = %g\n\n",
           ab_beam_element_name(ab_beam_element_type(beam)), ab_beam_n_elements(beam), ab_beam_n_dof(beam), so.omega,
           so.omega / AB_RPM, so.H);
    printf("  mode  label  type       freq [Hz]   omega [rad/s]   per rev    flap   lag    tors   axial%s\n",
           coriolis ? "   damping" : "");
    for (int k = 0; k < res->n; k++) {
      const double *e = res->energy + (size_t)k * AB_BEAM_NKIND;
      char pr[32];
      if (so.omega > 0)
        snprintf(pr, sizeof pr, "%9.4f", res->omega[k] / so.omega);
      else
        snprintf(pr, sizeof pr, "%9s", "-");
      printf("  %4d  %-5s  %-8s %11.5g  %14.6g  %s   %5.3f  %5.3f  %5.3f  %5.3f", k + 1, res->label[k],
             ab_cli_kind_name(res->kind[k]), res->omega[k] / (2 * AB_PI), res->omega[k], pr, e[AB_BEAM_KIND_FLAP],
             e[AB_BEAM_KIND_LAG], e[AB_BEAM_KIND_TORSION], e[AB_BEAM_KIND_AXIAL]);
      if (coriolis) printf("  %8.5f", res->zeta[k]);
      printf("\n");
    }
    if (shapes) printf("\nmode shapes written to %s\n", ab_cli_out_path(c, shapes, buf, sizeof buf));
    if (plot) printf("mode-shape plot written to %s\n", ab_cli_out_path(c, plot, buf, sizeof buf));
  }

cleanup:
  ab_cli_modes_clear(&ms);
  ab_input_model_destroy(&model);
  if (st != AB_OK || ab_ctx_error_count(ctx) > 0) {
    if (st == AB_OK) st = ab_ctx_status(ctx);
    return ab_status_exit_code(st);
  }
  return 0;
}

/* Plausible Lock numbers: articulated and hingeless rotors lie at about 3-15 (Johnson, Rotorcraft Aeromechanics,
 * 2013, ch. 5); outside 1-20 a unit slip in the mass or chord column is likelier than a real blade. */
#define AB_CLI_LOCK_MIN 1.0
#define AB_CLI_LOCK_MAX 20.0

/* ---- check ------------------------------------------------------------------------------------- */

int ab_cli_check(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  const char *path;
  ab_input_model *model = NULL;
  ab_beam *beam = NULL;
  ab_beam_summary sum;
  ab_cli_struct_opts so;
  (void)c;

  path = ab_cli_positional(a, 0);
  if (!path) {
    AB_ERR(ctx, AB_E_USAGE, "check: missing MODEL (usage: aeroblade check MODEL)");
    return 1;
  }
  AB_TRY(ab_input_model_read(ctx, path, &model));
  if (ab_cli_struct_opts_parse(ctx, a, model, &so)) goto cleanup;
  if (ab_cli_unused(ctx, a)) goto cleanup;
  AB_TRY(ab_beam_create(ctx, model, &so.beam, &beam));
  AB_TRY(ab_beam_summary_get(ctx, beam, &sum));
  {
    double cf = sum.root_cf_coef * so.omega * so.omega;
    double R = model->rotor.radius;
    double e = model->root.offset;
    ab_aero_lock_number ln;
    AB_TRY(ab_aero_lock_number_eval(ctx, model, sum.flap_inertia, &ln));
    if (ln.have && !(ln.lock >= AB_CLI_LOCK_MIN && ln.lock <= AB_CLI_LOCK_MAX)) /* rotors: about 3-15 */
      ab_warn_set(ctx, model->aero.loc,
                  "Lock number gamma = rho a c R^4 / I_beta = %.4g is outside the usual %g-%g (density %.4g kg/m^3, "
                  "lift slope %.4g 1/rad, chord %.4g m, R = %.4g m, flap inertia %.4g kg m^2): check the section "
                  "table's mass [kg/m] and chord [m] units and operating.density",
                  ln.lock, AB_CLI_LOCK_MIN, AB_CLI_LOCK_MAX, model->operating.density, ln.lift_slope, ln.chord_ref, R,
                  sum.flap_inertia);
    if (c->json) {
      cJSON *o = cJSON_CreateObject(), *w = cJSON_CreateArray();
      cJSON_AddStringToObject(o, "command", "check");
      cJSON_AddStringToObject(o, "model", path);
      cJSON_AddNumberToObject(o, "blades", model->rotor.blades);
      cJSON_AddNumberToObject(o, "radius", R);
      cJSON_AddNumberToObject(o, "root_offset", e);
      cJSON_AddNumberToObject(o, "rotor_speed", so.omega);
      cJSON_AddNumberToObject(o, "blade_mass", sum.mass);
      cJSON_AddNumberToObject(o, "first_moment", sum.first_moment);
      cJSON_AddNumberToObject(o, "flap_inertia", sum.flap_inertia);
      if (ln.have) {
        cJSON_AddNumberToObject(o, "lock_number", ln.lock);
        cJSON_AddNumberToObject(o, "solidity", ln.solidity);
        cJSON_AddNumberToObject(o, "lift_slope", ln.lift_slope);
        cJSON_AddNumberToObject(o, "chord_ref", ln.chord_ref);
      } else {
        cJSON_AddNullToObject(o, "lock_number");
        cJSON_AddNullToObject(o, "solidity");
      }
      cJSON_AddNumberToObject(o, "root_centrifugal_force", cf);
      for (int i = 0; i < ab_ctx_warning_count(ctx); i++)
        cJSON_AddItemToArray(w, cJSON_CreateString(ab_ctx_warning_get(ctx, i)->msg));
      cJSON_AddItemToObject(o, "warnings", w);
      ab_cli_json_print_model(c, path, model, o);
    } else {
      printf("%s: model is valid\n", path);
      printf("  blades                    %d\n", model->rotor.blades);
      printf("  radius                    %.6g m (root %s at %.6g m, %.4g %% R)\n", R,
             model->root.type == AB_INPUT_ROOT_HINGED ? "hinge" : "clamp", e, 100 * e / R);
      printf("  rotor speed               %.6g rad/s (%.6g rpm), tip speed %.6g m/s\n", so.omega, so.omega / AB_RPM,
             so.omega * R);
      printf("  blade mass                %.6g kg\n", sum.mass);
      printf("  first moment about root   %.6g kg m\n", sum.first_moment);
      printf("  flap inertia about root   %.6g kg m^2\n", sum.flap_inertia);
      printf("  root centrifugal force    %.6g N\n", cf);
      if (ln.have) {
        printf("  thrust-weighted chord     %.6g m\n", ln.chord_ref);
        printf("  lift-curve slope (0.75R)  %.6g 1/rad (M = 0, near zero lift)\n", ln.lift_slope);
        printf("  solidity                  %.6g\n", ln.solidity);
        printf("  Lock number               %.6g (density %.6g kg/m^3)\n", ln.lock, model->operating.density);
      } else {
        printf("  Lock number, solidity     need an aero block and a chord column: not computed\n");
      }
    }
  }
cleanup:
  ab_beam_destroy(&beam);
  ab_input_model_destroy(&model);
  if (st != AB_OK || ab_ctx_error_count(ctx) > 0) {
    if (st == AB_OK) st = ab_ctx_status(ctx);
    return ab_status_exit_code(st);
  }
  return 0;
}
