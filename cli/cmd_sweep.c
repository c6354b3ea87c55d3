/* aeroblade sweep: one analysis (modes, trim, stability, simulate) over the points of a study file, one CSV row per
 * point in the study's order; serially, or under mpirun / srun with the points handed out to the ranks as they
 * finish (dynamic load balancing) and the rows gathered on rank 0, so the file is the same whatever the number of
 * ranks. The rows are appended, in order and flushed, to FILE.csv.partial; the finished file is renamed to FILE.csv
 * (written whole or not at all), and --resume continues a partial file.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#ifdef AB_HAVE_MPI
#include <mpi.h>
#endif

#include "cli/analysis.h"
#include "cli/cli.h"
#include "cli/struct_common.h"
#include "cli/sweep.h"
#include "coupling/ab_coupling.h"

/* ---- a growing text ------------------------------------------------------------------------------------------- */
typedef struct text {
  char *s;
  size_t n, cap;
} text;

static int put(text *t, const char *s, size_t n) {
  if (t->n + n + 1 > t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 256;
    char *ns;
    while (cap < t->n + n + 1) cap *= 2;
    if (!(ns = realloc(t->s, cap))) return -1;
    t->s = ns;
    t->cap = cap;
  }
  memcpy(t->s + t->n, s, n);
  t->n += n;
  t->s[t->n] = '\0';
  return 0;
}
static int puts_(text *t, const char *s) { return put(t, s, strlen(s)); }
static int put_num(text *t, double x) {
  char nb[32];
  return puts_(t, ",") || puts_(t, ab_fmt_double(nb, sizeof nb, x));
}
/* a CSV field: quoted when it holds a comma, a quote or a line break (quotes doubled, line breaks as spaces) */
static int put_field(text *t, const char *s) {
  if (puts_(t, ",")) return -1;
  if (!strpbrk(s, ",\"\n\r")) return puts_(t, s);
  if (puts_(t, "\"")) return -1;
  for (; *s; s++) {
    const char c = *s == '\n' || *s == '\r' ? ' ' : *s;
    if ((c == '"' && puts_(t, "\"")) || put(t, &c, 1)) return -1;
  }
  return puts_(t, "\"");
}

/* ---- columns ---------------------------------------------------------------------------------------------------- */

static const char *trim_cols[] = {"converged", "iterations", "collective", "cyclic_c", "cyclic_s", "ct_trimmed",
                                  "cq",        "cp",         "beta_0",     "beta_1c",  "beta_1s",  "lambda_0"};
static const char *stab_cols[] = {"method",
                                  "collective_used",
                                  "least_stable_label",
                                  "least_stable_real",
                                  "least_stable_freq_hz",
                                  "least_stable_damping_ratio",
                                  "unstable_modes"};
static const char *sim_cols[] = {"diverged", "steps",       "ct",     "cq",      "cp",      "tip_flap",
                                 "tip_lag",  "tip_torsion", "beta_0", "beta_1c", "beta_1s", "lambda_mean"};
#define NCOLS(a) ((int)(sizeof a / sizeof a[0]))

/* The file's first two lines: a comment naming the study, then the column names. */
/* The comment names what the rows depend on beyond their keys: the model (and its bytes' SHA-256) and the options
 * given, so that --resume refuses a partial file of another model or other options. */
static int header(text *t, const ab_cli_sweep_study *s, int n_modes) {
  char b[128], hex[65];
  int bad = puts_(t, "# aeroblade ") || puts_(t, AB_VERSION_STRING) || puts_(t, " sweep: ") ||
            puts_(t, ab_cli_sweep_analysis_name(s->analysis)) || puts_(t, " of ") || puts_(t, s->model_given);
  if (ab_cli_file_sha256(s->model, hex)) bad |= puts_(t, " (sha256 ") || puts_(t, hex) || puts_(t, ")");
  {
    const char *name[] = {"element", "method", "integrator"}, *val[] = {s->element, s->method, s->integrator};
    const char *iname[] = {"modes", "elements", "coriolis", "revs"};
    const int ival[] = {s->modes, s->elements, s->coriolis, s->revs};
    for (int k = 0; k < 4; k++)
      if (ival[k]) snprintf(b, sizeof b, " %s=%d", iname[k], ival[k]), bad |= puts_(t, b);
    for (int k = 0; k < 3; k++)
      if (val[k]) bad |= puts_(t, " ") || puts_(t, name[k]) || puts_(t, "=") || puts_(t, val[k]);
    if (s->dpsi > 0) bad |= puts_(t, " dpsi=") || puts_(t, ab_fmt_double(b, sizeof b, s->dpsi));
  }
  bad |= puts_(t, "\n");
  for (int k = 0; k < s->n_keys; k++) bad |= (k ? put_field(t, s->key[k].name) : puts_(t, s->key[k].name));
  if (s->analysis == AB_CLI_SWEEP_MODES) {
    for (int w = 0; w < 3; w++)
      for (int k = 1; k <= n_modes; k++) {
        snprintf(b, sizeof b, w == 0 ? "f%d_hz" : w == 1 ? "label%d" : "zeta%d", k);
        bad |= put_field(t, b);
      }
  } else {
    const char **c = s->analysis == AB_CLI_SWEEP_TRIM        ? trim_cols
                     : s->analysis == AB_CLI_SWEEP_STABILITY ? stab_cols
                                                             : sim_cols;
    const int nc = s->analysis == AB_CLI_SWEEP_TRIM        ? NCOLS(trim_cols)
                   : s->analysis == AB_CLI_SWEEP_STABILITY ? NCOLS(stab_cols)
                                                           : NCOLS(sim_cols);
    for (int k = 0; k < nc; k++) bad |= put_field(t, c[k]);
  }
  return bad || puts_(t, ",status,error\n");
}

static int result_columns(const ab_cli_sweep_study *s, int n_modes) {
  switch (s->analysis) {
    case AB_CLI_SWEEP_MODES:
      return 3 * n_modes;
    case AB_CLI_SWEEP_TRIM:
      return NCOLS(trim_cols);
    case AB_CLI_SWEEP_STABILITY:
      return NCOLS(stab_cols);
    default:
      return NCOLS(sim_cols);
  }
}

/* ---- one point -------------------------------------------------------------------------------------------------- */

/* Per-rank state kept from point to point: the model and, while the structure stays the same (every key that is
 * not an operating-point key unchanged), the blade (trim, stability, simulate) or the beam and its eigensolver with
 * their symbolic factorisation (modes). */
typedef struct worker {
  const ab_cli_sweep_study *s;
  ab_ctx *ctx; /* the points' own context: a point's errors become its row */
  ab_input_model *base, *model;
  ab_cli_sweep_doc *doc; /* with model keys by path */
  int n_modes;           /* modes: columns */
  double *last;          /* the structural values the cache was built for */
  int have;
  ab_cli_modes_solver ms;
  int have_ms;
  ab_coupling_blade *bl;
  double analysis_seconds; /* wall time inside the analyses (setup of the point's model included) */
  int n_done;              /* points computed on this rank */
} worker;

static void worker_drop(worker *w) {
  ab_cli_modes_clear(&w->ms);
  memset(&w->ms, 0, sizeof w->ms);
  w->have_ms = 0;
  ab_coupling_blade_destroy(&w->bl);
}

static void worker_clear(worker *w) {
  worker_drop(w);
  if (w->model != w->base) ab_input_model_destroy(&w->model);
  ab_input_model_destroy(&w->base);
  ab_cli_sweep_doc_destroy(&w->doc);
  free(w->last);
  ab_ctx_destroy(&w->ctx);
}

/* Whether key k leaves the blade / eigensolver as it is: the operating point, and for modes also the rotor speed and
 * H, at which the eigensolver is solved. */
static int keeps_structure(const ab_cli_sweep_study *s, int k) {
  const ab_cli_sweep_target t = s->key[k].target;
  return s->key[k].operating || (s->analysis == AB_CLI_SWEEP_MODES &&
                                 (t == AB_CLI_SWEEP_RPM || t == AB_CLI_SWEEP_OMEGA || t == AB_CLI_SWEEP_H));
}

/* The operating point of a point, as the single command's options would give it (NAN: not in the study). */
typedef struct op {
  double rpm, omega, H, collective, ct, mu;
} op;

/* Point i's model (with its structural keys set) and operating point; the cache dropped when the structure changed. */
static ab_status point_setup(worker *w, int i, op *o) {
  ab_ctx *const ctx = w->ctx;
  ab_status st = AB_OK;
  const ab_cli_sweep_study *s = w->s;
  const double *v = s->val + (size_t)i * s->n_keys;
  int same = w->have;
  for (int k = 0; k < s->n_keys; k++) {
    AB_TRY(ab_cli_sweep_key_check(ctx, &s->key[k], v[k]));
    if (!keeps_structure(s, k) && memcmp(&w->last[k], &v[k], sizeof v[k]) != 0) same = 0;
  }
  if (!same) {
    worker_drop(w);
    w->have = 0;
    if (w->doc) {
      if (w->model != w->base) ab_input_model_destroy(&w->model);
      w->model = w->base;
      AB_TRY(ab_cli_sweep_doc_model(ctx, w->doc, s, i, &w->model));
    }
    memcpy(w->last, v, (size_t)s->n_keys * sizeof *v);
    w->have = 1;
  }
  *o = (op){NAN, NAN, NAN, NAN, NAN, NAN};
  {
    ab_input_model *m = w->model;
    for (int k = 0; k < s->n_keys; k++) switch (s->key[k].target) {
        case AB_CLI_SWEEP_RPM:
          o->rpm = v[k];
          break;
        case AB_CLI_SWEEP_OMEGA:
          o->omega = v[k];
          break;
        case AB_CLI_SWEEP_H:
          o->H = v[k];
          break;
        case AB_CLI_SWEEP_H_FLAP:
          m->structure.f_flap = v[k];
          break;
        case AB_CLI_SWEEP_H_LAG:
          m->structure.f_lag = v[k];
          break;
        case AB_CLI_SWEEP_H_TORSION:
          m->structure.f_torsion = v[k];
          break;
        case AB_CLI_SWEEP_H_AXIAL:
          m->structure.f_axial = v[k];
          break;
        case AB_CLI_SWEEP_MASS_FACTOR:
          m->structure.f_mass = v[k];
          break;
        case AB_CLI_SWEEP_DAMPING_FACTOR:
          m->structure.f_damping = v[k];
          break;
        case AB_CLI_SWEEP_LAG_DAMPER:
          m->root.lag_damper = v[k];
          break;
        case AB_CLI_SWEEP_COLLECTIVE:
          o->collective = v[k];
          break;
        case AB_CLI_SWEEP_CT:
          o->ct = v[k];
          break;
        case AB_CLI_SWEEP_MU:
          o->mu = v[k];
          break;
        case AB_CLI_SWEEP_GROUND_HEIGHT:
          m->aero.ground_height = v[k]; /* as stability --ground-height */
          break;
        default:
          break;
      }
    /* the commands without a rotor-speed or H option (trim, simulate) take them from the model */
    if (s->analysis == AB_CLI_SWEEP_TRIM || s->analysis == AB_CLI_SWEEP_SIMULATE) {
      if (!isnan(o->rpm)) m->rotor.omega = o->rpm * AB_RPM;
      if (!isnan(o->omega)) m->rotor.omega = o->omega;
    }
    if (s->analysis != AB_CLI_SWEEP_MODES && !isnan(o->H)) m->structure.stiffness_factor = o->H;
  }
cleanup:
  return st;
}

/* modes: as `aeroblade modes MODEL [--rpm X | --omega X] [--H X] [--modes N] [--element E] [--elements N]
 * [--method M] [--coriolis]` */
static ab_status point_modes(worker *w, const op *o, text *row) {
  ab_ctx *const ctx = w->ctx;
  ab_status st = AB_OK;
  const ab_cli_sweep_study *s = w->s;
  ab_cli_struct_opts so;
  const ab_modal_result *res;
  if (!w->have_ms) {
    ab_modal_opts mo;
    ab_beam_opts_default(&so.beam);
    if (s->element) AB_TRY(ab_beam_element_parse(ctx, s->element, &so.beam.element));
    so.beam.n_elements = s->elements;
    so.modes_given = s->modes > 0;
    ab_modal_opts_default(&mo);
    if (s->method && strcmp(s->method, "dense") == 0) mo.method = AB_MODAL_DENSE;
    AB_CHECK_AT(!s->method || !strcmp(s->method, "dense") || !strcmp(s->method, "arpack"), AB_E_INPUT, s->options_loc,
                "options.method expects arpack or dense, got \"%s\"", s->method);
    AB_TRY(ab_modal_torsion_inertia_check(ctx, w->model));
    w->have_ms = 1;
    AB_TRY(ab_cli_modes_setup(ctx, w->model, &so, w->n_modes, &mo, s->coriolis, 0, &w->ms));
  }
  so.omega = !isnan(o->rpm) ? o->rpm * AB_RPM : !isnan(o->omega) ? o->omega : w->model->rotor.omega;
  so.H = !isnan(o->H) ? o->H : w->model->structure.stiffness_factor;
  AB_TRY(ab_cli_modes_solve(ctx, w->model, &w->ms, so.H, so.omega));
  res = w->ms.res;
  for (int k = 0; k < w->n_modes; k++)
    if (k < res->n ? put_num(row, res->omega[k] / (2 * AB_PI)) : puts_(row, ",")) goto nomem;
  for (int k = 0; k < w->n_modes; k++)
    if (put_field(row, k < res->n ? res->label[k] : "")) goto nomem;
  for (int k = 0; k < w->n_modes; k++)
    if (k < res->n ? put_num(row, res->zeta ? res->zeta[k] : 0.0) : puts_(row, ",")) goto nomem;
cleanup:
  return st;
nomem:
  return AB_ERR(ctx, AB_E_NOMEM, "out of memory for a row");
}

static ab_status coupling_opts(worker *w, ab_coupling_opts *o) {
  ab_ctx *const ctx = w->ctx;
  ab_status st = AB_OK;
  ab_coupling_opts_default(o);
  o->integrator = AB_COUPLING_AUTO;
  if (w->s->integrator) AB_TRY(ab_coupling_integrator_parse(ctx, w->s->integrator, &o->integrator));
cleanup:
  return st;
}

/* trim: as `aeroblade trim MODEL --ct X [--mu X] [--modes N] [--integrator I]` (rotor speed and structure from the
 * model, with the study's keys set in it) */
static ab_status point_trim(worker *w, const op *p, text *row) {
  ab_ctx *const ctx = w->ctx;
  ab_status st = AB_OK;
  const ab_input_model *m = w->model;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_trim_result tr;
  ab_coupling_opts o;
  const double ct = !isnan(p->ct) ? p->ct : m->operating.has_trim ? m->operating.trim_ct : 0.0;
  AB_TRY(coupling_opts(w, &o));
  AB_CHECK(ct > 0.0, AB_E_INPUT, "trim needs ct (a study key, or operating.trim.ct in the model)");
  if (!w->bl) AB_TRY(ab_coupling_blade_build(ctx, m, NULL, w->s->modes, 0.0, 0.0, &w->bl));
  memset(&tr, 0, sizeof tr);
  st = ab_cli_trim_point(ctx, m, w->bl, &o, ct, !isnan(p->mu) ? p->mu : m->operating.mu, &rot, &tr);
  if (st == AB_OK || (st == AB_E_NO_CONVERGENCE && tr.iterations > 0)) {
    /* a trim that did not converge keeps its last values, as trim --json does */
    const double v[] = {tr.controls.collective / AB_DEG,
                        tr.controls.cyclic_c / AB_DEG,
                        tr.controls.cyclic_s / AB_DEG,
                        tr.rev.ct,
                        tr.rev.cq,
                        tr.rev.cp,
                        tr.rev.beta0 / AB_DEG,
                        tr.rev.beta1c / AB_DEG,
                        tr.rev.beta1s / AB_DEG,
                        tr.rev.lambda_mean};
    int bad = put_field(row, tr.converged ? "true" : "false") || put_num(row, tr.iterations);
    for (int k = 0; k < NCOLS(v); k++) bad |= put_num(row, v[k]);
    if (bad) st = AB_ERR(ctx, AB_E_NOMEM, "out of memory for a row");
  }
cleanup:
  ab_coupling_rotor_destroy(&rot);
  return st;
}

/* stability: as `aeroblade stability MODEL [--ct X | --collective DEG] [--mu X] [--rpm X] [--ground-height X]
 * [--modes N] [--method M]` at one rotor speed (cmd_stability.c's point, from rest) */
static ab_status point_stability(worker *w, const op *p, text *row) {
  ab_ctx *const ctx = w->ctx;
  ab_status st = AB_OK;
  const ab_input_model *m = w->model;
  ab_coupling_stab_result *res = NULL;
  ab_coupling_stab_opts so;
  const int trim = !isnan(p->ct) || (isnan(p->collective) && m->operating.has_trim);
  const double ct = !isnan(p->ct) ? p->ct : m->operating.trim_ct;
  const double mu = !isnan(p->mu) ? p->mu : m->operating.mu;
  const double rpm = !isnan(p->rpm)     ? p->rpm
                     : !isnan(p->omega) ? p->omega * 60.0 / (2.0 * AB_PI)
                                        : m->rotor.omega * 60.0 / (2.0 * AB_PI);
  const double om = rpm * 2.0 * AB_PI / 60.0;
  AB_CHECK(rpm > 0.0, AB_E_INPUT, "stability needs a turning rotor (rpm > 0), got %g", rpm);
  AB_CHECK(!(!isnan(p->ct) && !isnan(p->collective)), AB_E_INPUT, "stability: give ct or collective, not both");
  ab_coupling_stab_opts_default(&so);
  if (w->s->method) {
    const char *me = w->s->method;
    AB_CHECK_AT(!strcmp(me, "auto") || !strcmp(me, "eigen") || !strcmp(me, "floquet"), AB_E_INPUT, w->s->options_loc,
                "options.method expects auto, eigen or floquet, got \"%s\"", me);
    so.method = !strcmp(me, "eigen")     ? AB_COUPLING_STAB_EIGEN
                : !strcmp(me, "floquet") ? AB_COUPLING_STAB_FLOQUET
                                         : AB_COUPLING_STAB_AUTO;
  }
  if (!w->bl) AB_TRY(ab_coupling_blade_build(ctx, m, NULL, w->s->modes, 0.0, om, &w->bl));
  double coll_used = 0.0;
  AB_TRY(ab_cli_stability_point(ctx, m, w->bl, om, mu, trim, ct,
                                !isnan(p->collective) ? p->collective * AB_DEG : m->operating.collective, &so, NULL,
                                &coll_used, &res));
  {
    int li = -1, nu = 0, bad;
    for (int j = 0; j < res->n; j++) {
      if (li < 0 || res->modes[j].real > res->modes[li].real) li = j;
      nu += res->modes[j].unstable != 0;
    }
    bad = put_field(row, ab_coupling_stab_method_name(res->method)) || put_num(row, coll_used / AB_DEG);
    if (li >= 0)
      bad |= put_field(row, res->modes[li].label) || put_num(row, res->modes[li].real) ||
             put_num(row, res->modes[li].freq_hz) || put_num(row, res->modes[li].damping_ratio);
    else
      bad |= puts_(row, ",,,,");
    bad |= put_num(row, nu);
    if (bad) st = AB_ERR(ctx, AB_E_NOMEM, "out of memory for a row");
  }
cleanup:
  ab_coupling_stab_result_destroy(&res);
  return st;
}

/* simulate: as `aeroblade simulate MODEL [--revs N] [--dpsi DEG] [--collective DEG] [--mu X] [--modes N]
 * [--integrator I]` */
static ab_status point_simulate(worker *w, const op *p, text *row) {
  ab_ctx *const ctx = w->ctx;
  ab_status st = AB_OK;
  const ab_input_model *m = w->model;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_opts o;
  ab_coupling_sim_summary sum;
  ab_coupling_controls ctl;
  int nrow = 0;
  const int revs = w->s->revs > 0 ? w->s->revs : m->simulation.revs > 0 ? m->simulation.revs : 20;
  const double mu = !isnan(p->mu) ? p->mu : m->operating.mu;
  AB_TRY(coupling_opts(w, &o));
  if (!w->bl) AB_TRY(ab_coupling_blade_build(ctx, m, NULL, w->s->modes, 0.0, 0.0, &w->bl));
  if (w->s->dpsi > 0) o.dpsi = w->s->dpsi * AB_DEG;
  AB_TRY(ab_coupling_rotor_create(ctx, m, w->bl->red, &o, &rot));
  ab_coupling_rotor_get_controls(rot, &ctl);
  if (!isnan(p->collective)) ctl.collective = p->collective * AB_DEG;
  ab_coupling_rotor_set_controls(rot, &ctl);
  ab_coupling_rotor_set_flight(rot, mu, ab_aero_flight_lambda_free(mu, m->operating.shaft_tilt));
  AB_TRY(ab_coupling_rotor_init(ctx, rot, 0.0, 1));
  memset(&sum, 0, sizeof sum);
  st = ab_coupling_simulate_rows(ctx, rot, revs, NULL, NULL, &nrow, &sum);
  if (st == AB_E_DIVERGED) { /* as simulate --json: diverged, no means */
    int bad = put_field(row, "true") || put_num(row, sum.steps);
    for (int k = 2; k < NCOLS(sim_cols); k++) bad |= puts_(row, ",");
    if (bad) st = AB_ERR(ctx, AB_E_NOMEM, "out of memory for a row");
  } else if (st == AB_OK) {
    const double v[] = {sum.last.ct,
                        sum.last.cq,
                        sum.last.cp,
                        sum.last.tip_w_mean,
                        sum.last.tip_v_mean,
                        sum.last.tip_phi_mean / AB_DEG,
                        sum.last.beta0 / AB_DEG,
                        sum.last.beta1c / AB_DEG,
                        sum.last.beta1s / AB_DEG,
                        sum.last.lambda_mean};
    int bad = put_field(row, "false") || put_num(row, sum.steps);
    for (int k = 0; k < NCOLS(v); k++) bad |= put_num(row, v[k]);
    if (bad) st = AB_ERR(ctx, AB_E_NOMEM, "out of memory for a row");
  }
cleanup:
  ab_coupling_rotor_destroy(&rot);
  return st;
}

/* Point i's row (with its newline) into row; *failed = 1 when its status is not ok. A point's failure is its row;
 * only running out of memory for the row itself is returned. */
static ab_status point_row(worker *w, int i, text *row, int *failed) {
  const ab_cli_sweep_study *s = w->s;
  ab_status st;
  op o;
  char name[64];
  row->n = 0;
  for (int k = 0; k < s->n_keys; k++)
    if (k ? put_num(row, s->val[(size_t)i * s->n_keys + k])
          : puts_(row, ab_fmt_double(name, sizeof name, s->val[(size_t)i * s->n_keys])))
      return AB_E_NOMEM;
  {
    const size_t keys_end = row->n;
    const double t0 = ab_clock_monotonic();
    st = point_setup(w, i, &o);
    if (st == AB_OK) switch (s->analysis) {
        case AB_CLI_SWEEP_MODES:
          st = point_modes(w, &o, row);
          break;
        case AB_CLI_SWEEP_TRIM:
          st = point_trim(w, &o, row);
          break;
        case AB_CLI_SWEEP_STABILITY:
          st = point_stability(w, &o, row);
          break;
        default:
          st = point_simulate(w, &o, row);
          break;
      }
    w->analysis_seconds += ab_clock_monotonic() - t0;
    w->n_done++;
    if (st != AB_OK && st != AB_E_NO_CONVERGENCE && st != AB_E_DIVERGED) {
      /* no values (a trim that did not converge and a diverged simulation keep theirs) */
      row->n = keys_end;
      row->s[row->n] = '\0';
    }
    if (st != AB_OK && row->n == keys_end)
      for (int k = 0; k < result_columns(s, w->n_modes); k++)
        if (puts_(row, ",")) return AB_E_NOMEM;
  }
  *failed = st != AB_OK;
  if (st == AB_OK) {
    if (puts_(row, ",ok,\n")) return AB_E_NOMEM;
  } else {
    char msg[AB_ERR_MSG_MAX + 300] = "";
    const char *sn = ab_status_name(st);
    size_t l = 0;
    const char *m = msg;
    if (ab_ctx_error_count(w->ctx) > 0) ab_err_format(ab_ctx_error_get(w->ctx, 0), msg, sizeof msg);
    if (!msg[0]) snprintf(msg, sizeof msg, "%s", ab_status_string(st));
    if (strncmp(m, "aeroblade: error: ", 18) == 0) m += 18; /* a message without an input location */
    if (strncmp(sn, "AB_E_", 5) == 0) sn += 5;
    for (; sn[l] && l < sizeof name - 1; l++)
      name[l] = (char)(sn[l] >= 'A' && sn[l] <= 'Z' ? sn[l] - 'A' + 'a' : sn[l]);
    name[l] = '\0';
    if (put_field(row, name) || put_field(row, m) || puts_(row, "\n")) return AB_E_NOMEM;
    /* the cache may hold a half-built object: start the next point afresh */
    worker_drop(w);
    w->have = 0;
  }
  ab_ctx_clear(w->ctx);
  return AB_OK;
}

static ab_status worker_init(ab_ctx *ctx, const ab_cli_sweep_study *s, worker *w) {
  ab_status st = AB_OK;
  int is_path = 0;
  memset(w, 0, sizeof *w);
  w->s = s;
  AB_TRY(ab_ctx_create(&w->ctx));
  AB_TRY(ab_input_model_read(ctx, s->model, &w->base));
  w->model = w->base;
  w->n_modes = s->modes > 0 ? s->modes : ab_cli_default_modes(w->base, 10);
  AB_ALLOC(w->last, s->n_keys > 0 ? s->n_keys : 1);
  for (int k = 0; k < s->n_keys; k++) is_path |= s->key[k].target == AB_CLI_SWEEP_PATH;
  if (is_path) AB_TRY(ab_cli_sweep_doc_create(ctx, s, &w->doc));
cleanup:
  return st;
}

/* ---- the output file ------------------------------------------------------------------------------------------- */

/* How many complete rows of the study (in order, their key values those of the points) a file holds after the
 * expected header: *rows and the byte length *len of the header and those rows. 0, or -1 when the file cannot be
 * read or its header differs. */
static int valid_prefix(const char *path, const char *head, const ab_cli_sweep_study *s, int *rows, long *len) {
  FILE *f = fopen(path, "rb");
  text line = {0}, want = {0};
  long off = 0;
  int c, ok = 0;
  size_t hl = strlen(head);
  *rows = 0;
  *len = 0;
  if (!f) return -1;
  /* header */
  for (size_t i = 0; i < hl; i++)
    if ((c = fgetc(f)) != (unsigned char)head[i]) goto done;
  off = (long)hl;
  ok = 1;
  while (*rows < s->n_points) {
    line.n = 0;
    while ((c = fgetc(f)) != EOF && c != '\n') {
      const char ch = (char)c;
      if (put(&line, &ch, 1)) goto done;
    }
    if (c != '\n') break; /* an incomplete last line (the run was interrupted while writing it) */
    want.n = 0;
    {
      char nb[32];
      const double *v = s->val + (size_t)*rows * s->n_keys;
      for (int k = 0; k < s->n_keys; k++)
        if ((k ? put_num(&want, v[k]) : puts_(&want, ab_fmt_double(nb, sizeof nb, v[0])))) goto done;
      if (puts_(&want, ",")) goto done;
    }
    if (line.n < want.n || memcmp(line.s, want.s, want.n) != 0) break;
    off += (long)line.n + 1;
    (*rows)++;
  }
  *len = off;
done:
  free(line.s);
  free(want.s);
  fclose(f);
  return ok ? 0 : -1;
}

/* Copy the first len bytes of src into a new file dst. */
static ab_status copy_prefix(ab_ctx *ctx, const char *src, const char *dst, long len) {
  ab_status st = AB_OK;
  FILE *in = fopen(src, "rb"), *out = in ? fopen(dst, "wb") : NULL;
  char buf[65536];
  AB_CHECK(in && out, AB_E_IO, "sweep --resume: cannot copy %s to %s: %s", src, dst, strerror(errno));
  while (len > 0) {
    size_t n = fread(buf, 1, len < (long)sizeof buf ? (size_t)len : sizeof buf, in);
    AB_CHECK(n > 0 && fwrite(buf, 1, n, out) == n, AB_E_IO, "sweep --resume: cannot copy %s to %s", src, dst);
    len -= (long)n;
  }
cleanup:
  if (in) fclose(in);
  if (out && fclose(out) != 0 && st == AB_OK) st = AB_ERR(ctx, AB_E_IO, "sweep: cannot write %s", dst);
  return st;
}

/* Rank 0's output: the rows come in any order and go to the partial file in the study's order, each flushed. */
typedef struct output {
  FILE *f;
  char **rows; /* held until every earlier row is written */
  int next;    /* the first row not yet written */
  int n, failed, done, resumed;
  double t0, last_print;
  int progress, tty;
} output;

static ab_status output_row(ab_ctx *ctx, output *out, int i, char *row, int failed, const char *partial) {
  ab_status st = AB_OK;
  out->rows[i] = row;
  out->failed += failed;
  out->done++;
  while (out->next < out->n && out->rows[out->next]) {
    AB_CHECK(fputs(out->rows[out->next], out->f) >= 0, AB_E_IO, "sweep: cannot write %s: %s", partial, strerror(errno));
    free(out->rows[out->next]);
    out->rows[out->next] = NULL;
    out->next++;
  }
  AB_CHECK(fflush(out->f) == 0, AB_E_IO, "sweep: cannot write %s: %s", partial, strerror(errno));
  if (out->progress) {
    const double t = ab_clock_monotonic(), el = t - out->t0;
    const int to_run = out->n - out->resumed, got = out->done;
    /* on a terminal one line updated in place; else a line at every tenth of the study */
    if (out->tty ? (t - out->last_print > 0.2 || got == to_run) : (got * 10 / to_run != (got - 1) * 10 / to_run)) {
      fprintf(stderr, "%ssweep: %d / %d points, %d failed, %.1f s, about %.0f s left%s", out->tty ? "\r" : "",
              got + out->resumed, out->n, out->failed, el, got ? el / got * (to_run - got) : 0.0,
              out->tty && got < to_run ? "" : "\n");
      out->last_print = t;
    }
  }
cleanup:
  return st;
}

/* ---- scheduling ------------------------------------------------------------------------------------------------- */

static ab_status run_serial(ab_ctx *ctx, worker *w, output *out, const char *partial) {
  ab_status st = AB_OK;
  text row = {0};
  for (int i = out->next; i < out->n; i++) {
    int failed = 0;
    char *r;
    AB_TRY(point_row(w, i, &row, &failed));
    r = row.s; /* the row is output's from here, also on failure */
    row = (text){0};
    AB_TRY(output_row(ctx, out, i, r, failed, partial));
  }
cleanup:
  free(row.s);
  return st;
}

#ifdef AB_HAVE_MPI
#define TAG_RESULT 17
/* Rank 0 computes points too when there are at most this many ranks (on a workstation every core then works); with
 * more it only gathers, so that rows from many ranks do not wait in its queue while it computes. */
#define RANK0_COMPUTES_MAX_RANKS 16
#define POLL_SLEEP_NS 200000 /* a rank with nothing to do sleeps this long between polls instead of spinning */

static void nap(void) {
  struct timespec t = {0, POLL_SLEEP_NS};
  nanosleep(&t, NULL);
}

/* The next point: a counter on rank 0 advanced by an atomic fetch-and-add (MPI-3 one-sided; in shared memory on one
 * node, network atomics across nodes), so a rank takes a point the moment it is free and no rank waits for another
 * (dynamic load balancing without a master loop). */
static int take(MPI_Win win, int first) {
  const int one = 1;
  int got = 0;
  MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
  MPI_Fetch_and_op(&one, &got, MPI_INT, 0, 0, MPI_SUM, win);
  MPI_Win_unlock(0, win);
  return first + got;
}

/* Rows sent to rank 0: [int point][int failed][row text]. Rank 0 takes them whenever it is between points and
 * writes them in order (output_row); the file is the serial one whatever the ranks and the order of arrival.
 * all = 0: the rows that have arrived; all = 1: until every row of the study is in. */
static ab_status receive_rows(ab_ctx *ctx, output *out, const char *partial, int all) {
  ab_status st = AB_OK;
  while (!all || out->done < out->n - out->resumed) {
    int flag = 0, nb = 0, i, failed;
    MPI_Status ms;
    char *buf;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &ms);
    if (!flag) {
      if (!all) break;
      nap();
      continue;
    }
    MPI_Get_count(&ms, MPI_BYTE, &nb);
    AB_CHECK(nb >= (int)(2 * sizeof(int)), AB_E_INTERNAL, "sweep: short message from rank %d", ms.MPI_SOURCE);
    buf = malloc((size_t)nb + 1);
    AB_CHECK(buf, AB_E_NOMEM, "sweep: out of memory for a row");
    MPI_Recv(buf, nb, MPI_BYTE, ms.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    memcpy(&i, buf, sizeof i);
    memcpy(&failed, buf + sizeof i, sizeof failed);
    if (i < 0 || i >= out->n || out->rows[i]) {
      free(buf);
      AB_CHECK(0, AB_E_INTERNAL, "sweep: bad point %d from rank %d", i, ms.MPI_SOURCE);
    }
    memmove(buf, buf + 2 * sizeof(int), (size_t)nb - 2 * sizeof(int)); /* the row text to the front */
    buf[(size_t)nb - 2 * sizeof(int)] = '\0';
    AB_TRY(output_row(ctx, out, i, buf, failed, partial));
  }
cleanup:
  return st;
}

/* Every rank takes points from the shared counter until none is left; rank 0 also gathers and writes the rows. */
static ab_status run_mpi(ab_ctx *ctx, worker *w, output *out, const char *partial, int rank, int size, int n,
                         int first) {
  ab_status st = AB_OK;
  MPI_Win win;
  int *counter = NULL, i, failed, n_send = 0, cap = 0, done_flag = 0;
  MPI_Request *req = NULL, bar;
  char **sent = NULL;
  text row = {0};
  const int computes = rank > 0 || size <= RANK0_COMPUTES_MAX_RANKS;
  MPI_Win_allocate(rank == 0 ? (MPI_Aint)sizeof(int) : 0, (int)sizeof(int), MPI_INFO_NULL, MPI_COMM_WORLD, &counter,
                   &win);
  if (rank == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
    *counter = 0;
    MPI_Win_unlock(0, win);
  }
  MPI_Barrier(MPI_COMM_WORLD); /* the counter is set before anyone takes from it */
  while (computes && (i = take(win, first)) < n) {
    AB_TRY(point_row(w, i, &row, &failed));
    if (rank == 0) {
      char *r = row.s; /* the row is output's from here, also on failure */
      row = (text){0};
      AB_TRY(output_row(ctx, out, i, r, failed, partial));
      AB_TRY(receive_rows(ctx, out, partial, 0));
      continue;
    }
    if (n_send == cap) { /* the sends stay alive until done (rank 0 may take them later) */
      MPI_Request *nr = realloc(req, (size_t)(cap = cap ? 2 * cap : 64) * sizeof *nr);
      char **ns = nr ? realloc(sent, (size_t)cap * sizeof *ns) : NULL;
      if (nr) req = nr;
      if (ns) sent = ns;
      AB_CHECK(nr && ns, AB_E_NOMEM, "sweep: out of memory");
    }
    {
      text msg = {0};
      if (put(&msg, (const char *)&i, sizeof i) || put(&msg, (const char *)&failed, sizeof failed) ||
          put(&msg, row.s, row.n)) {
        free(msg.s);
        AB_CHECK(0, AB_E_NOMEM, "sweep: out of memory for a row");
      }
      sent[n_send] = msg.s;
      MPI_Isend(msg.s, (int)msg.n, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD, &req[n_send++]);
    }
  }
  if (rank == 0) AB_TRY(receive_rows(ctx, out, partial, 1));
  for (int k = 0; k < n_send; k++) /* rank 0 has them all when its loop ends; sleep rather than spin until then */
    for (int flag = 0; !flag;) {
      MPI_Test(&req[k], &flag, MPI_STATUS_IGNORE);
      if (!flag) nap();
    }
  MPI_Ibarrier(MPI_COMM_WORLD, &bar);
  while (!done_flag) {
    MPI_Test(&bar, &done_flag, MPI_STATUS_IGNORE);
    if (!done_flag) nap();
  }
cleanup:
  if (st != AB_OK) { /* out of memory or a broken message: the other ranks would wait for this one forever */
    char msg[AB_ERR_MSG_MAX + 300] = "sweep: internal failure";
    if (ab_ctx_error_count(ctx) > 0) ab_err_format(ab_ctx_error_get(ctx, 0), msg, sizeof msg);
    fprintf(stderr, "%s (rank %d of %d: stopping all ranks)\n", msg, rank, size);
    MPI_Abort(MPI_COMM_WORLD, ab_status_exit_code(st));
  }
  MPI_Win_free(&win);
  for (int k = 0; k < n_send; k++) free(sent[k]);
  free(sent);
  free(req);
  free(row.s);
  return st;
}

/* Launched by mpirun / srun (or another process manager): MPI is started only then, so a plain run never touches it. */
static int launched_by_mpi(void) {
  static const char *vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"};
  for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++)
    if (getenv(vars[i])) return 1;
  return 0;
}
#endif

/* ---- the command ------------------------------------------------------------------------------------------------ */

int ab_cli_sweep_command(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_cli_sweep_study *s = NULL;
  worker w;
  output out;
  text head = {0};
  const char *path = ab_cli_positional(a, 0), *ofile = NULL;
  char opath[4096], partial[4200];
  int rank = 0, size = 1, resume, ok = 1, resumed = 0;
#ifdef AB_HAVE_MPI
  int mpi = 0, first = 0;
#endif
  long plen = 0;
  double t0 = ab_clock_monotonic();
  memset(&w, 0, sizeof w);
  memset(&out, 0, sizeof out);
#ifdef AB_HAVE_MPI
  if (launched_by_mpi()) {
    int inited = 0;
    MPI_Initialized(&inited);
    if (!inited) MPI_Init(NULL, NULL);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    mpi = 1;
    t0 = ab_clock_monotonic(); /* wall_seconds: from here (the launch and MPI_Init left out) */
  }
#endif
  {
    /* srun without an MPI plugin: every task would be a one-rank run of the whole study, all writing one file */
    const char *nt = getenv("SLURM_STEP_NUM_TASKS");
    AB_CHECK(!nt || atoi(nt) <= 1 || size > 1, AB_E_USAGE,
             "sweep: srun started %s tasks but MPI sees one rank (each would run the whole study): launch with srun "
             "--mpi=pmix (or pmi2), mpirun inside the allocation, or one task",
             nt);
  }
  const int ro = ab_cli_opt_str(a, "o", &ofile) || ab_cli_opt_str(a, "output", &ofile);
  resume = ab_cli_flag(a, "resume");
  AB_CHECK(path, AB_E_USAGE, "sweep: missing STUDY (usage: aeroblade sweep STUDY.yaml [-o FILE.csv] [--resume])");
  AB_CHECK(!ro || ofile, AB_E_USAGE, "sweep: -o needs a file name (FILE.csv)");
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_cli_sweep_study_read(ctx, path, &s));
  if (!ofile) ofile = s->output;
  AB_CHECK_AT(ofile, AB_E_INPUT, ((ab_srcloc){s->path, 1, 1}),
              "the study names no output: give output: FILE.csv in the study or -o FILE.csv");
  ab_cli_out_path(c, ofile, opath, sizeof opath);
  snprintf(partial, sizeof partial, "%s.partial", opath);
  AB_TRY(worker_init(ctx, s, &w));
  AB_CHECK(header(&head, s, w.n_modes) == 0, AB_E_NOMEM, "sweep: out of memory");

  out.n = s->n_points;
  if (rank == 0) {
    struct stat sb;
    AB_ALLOC(out.rows, out.n > 0 ? out.n : 1);
    memset(out.rows, 0, (size_t)(out.n > 0 ? out.n : 1) * sizeof *out.rows);
    if (resume && stat(partial, &sb) == 0) {
      AB_CHECK(valid_prefix(partial, head.s, s, &resumed, &plen) == 0, AB_E_INPUT,
               "sweep --resume: %s was written by another study or version (its first lines differ): remove it or run "
               "without --resume",
               partial);
      AB_CHECK(truncate(partial, plen) == 0, AB_E_IO, "sweep --resume: cannot truncate %s: %s", partial,
               strerror(errno));
    } else if (resume && stat(opath, &sb) == 0 && valid_prefix(opath, head.s, s, &resumed, &plen) == 0) {
      AB_TRY(copy_prefix(ctx, opath, partial, plen));
    } else {
      resumed = 0;
    }
    out.f = fopen(partial, resume && resumed > 0 ? "ab" : "wb");
    AB_CHECK(out.f, AB_E_IO, "sweep: cannot write %s: %s", partial, strerror(errno));
    if (!(resume && resumed > 0))
      AB_CHECK(fputs(head.s, out.f) >= 0 && fflush(out.f) == 0, AB_E_IO, "sweep: cannot write %s: %s", partial,
               strerror(errno));
    out.next = out.resumed = resumed;
    out.t0 = t0;
    out.progress = !c->quiet;
    out.tty = c->progress;
    if (!c->quiet)
      fprintf(stderr, "sweep: %s: %d points (%s), %d rank%s%s\n", path, out.n, ab_cli_sweep_analysis_name(s->analysis),
              size, size > 1 ? "s" : "", resumed ? (resumed == out.n ? ", all done already" : ", resumed") : "");
  }
cleanup:
#ifdef AB_HAVE_MPI
  if (mpi) { /* every rank goes on only when all got this far */
    int mine = st == AB_OK && ab_ctx_error_count(ctx) == 0;
    MPI_Allreduce(&mine, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    first = out.next; /* the first point not in the file (resumed), rank 0's to tell */
    if (ok) MPI_Bcast(&first, 1, MPI_INT, 0, MPI_COMM_WORLD);
  }
#endif
  if (st == AB_OK && ab_ctx_error_count(ctx) == 0 && ok) {
    double t_loop = ab_clock_monotonic();
    if (rank == 0) {
#ifdef AB_HAVE_MPI
      if (mpi && size > 1)
        st = run_mpi(ctx, &w, &out, partial, rank, size, out.n, out.next);
      else
#endif
        st = run_serial(ctx, &w, &out, partial);
    }
#ifdef AB_HAVE_MPI
    else
      st = run_mpi(ctx, &w, &out, partial, rank, size, s->n_points, first);
#endif
    t_loop = ab_clock_monotonic() - t_loop;
    if (rank == 0 && st == AB_OK) {
      AB_CHECK(fclose(out.f) == 0, AB_E_IO, "sweep: cannot write %s: %s", partial, strerror(errno));
      out.f = NULL;
      AB_TRY(ab_atomic_rename(ctx, partial, opath));
      ab_cli_wrote(c, opath);
      if (c->json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "command", "sweep");
        cJSON_AddStringToObject(o, "study", path);
        cJSON_AddStringToObject(o, "analysis", ab_cli_sweep_analysis_name(s->analysis));
        cJSON_AddNumberToObject(o, "points", out.n);
        cJSON_AddNumberToObject(o, "ranks", size);
        cJSON_AddNumberToObject(o, "wall_seconds", ab_clock_monotonic() - t0);
        cJSON_AddStringToObject(o, "output", opath);
        cJSON_AddNumberToObject(o, "failed", out.failed);
        cJSON_AddNumberToObject(o, "resumed", out.resumed);
        /* rank 0's share: its points, the wall time of its loop and of the analyses in it (the rest is the sweep's
         * own work: rows, file, messages) */
        cJSON_AddNumberToObject(o, "rank0_points", w.n_done);
        cJSON_AddNumberToObject(o, "rank0_loop_seconds", t_loop);
        cJSON_AddNumberToObject(o, "rank0_analysis_seconds", w.analysis_seconds);
        ab_cli_json_print(c, path, o);
      } else if (!c->quiet) {
        printf("sweep %s: %d points (%s) on %d rank%s in %.3f s%s, %d failed: %s\n", path, out.n,
               ab_cli_sweep_analysis_name(s->analysis), size, size > 1 ? "s" : "", ab_clock_monotonic() - t0,
               out.resumed ? " (resumed)" : "", out.failed, opath);
      }
      if (out.failed)
        AB_ERR(ctx, AB_E_NO_CONVERGENCE, "sweep: %d of %d points failed (their status and error columns in %s)",
               out.failed, out.n, opath);
    }
  }
  if (out.f) fclose(out.f);
  for (int i = 0; out.rows && i < out.n; i++) free(out.rows[i]);
  ab_free(out.rows);
  free(head.s);
  worker_clear(&w);
  ab_cli_sweep_study_destroy(&s);
#ifdef AB_HAVE_MPI
  if (mpi) {
    if (rank > 0) ab_ctx_clear(ctx); /* rank 0 reports; the same messages once */
    MPI_Finalize();
  }
#endif
  if (st == AB_OK && ab_ctx_error_count(ctx) > 0) st = ab_ctx_status(ctx);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
