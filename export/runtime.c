/* The simulator runtime: an export (JSON or MAT) turned back into the coupling rotor `aeroblade simulate`
 * integrates (export/ab_runtime.h). The loader rebuilds a definition (ab_input_model: rotor, root offset,
 * aero block, operating and simulation settings, a sections table whose rows sit at the aero stations so that
 * the blade element's interpolation returns the exported chord, twist, ac_offset and airfoil blend) and the
 * reduced blade (ab_modal_reduced), then calls ab_coupling_rotor_create: one code path integrates both.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coupling/coupling_impl.h"
#include "export/export_impl.h"

struct ab_coupling_runtime {
  ab_input_model *model;
  ab_modal_reduced *red;
  ab_coupling_rotor *rot;
  double dpsi0; /* rad, the loaded rotor's azimuth step (the export's, adjusted to divide the revolution) */
  int n_tables;
  ab_input_c81 **tables; /* the export's airfoil tables (model->aero.tables borrows them) */
};

void ab_coupling_runtime_opts_default(ab_coupling_runtime_opts *o) {
  o->start = AB_COUPLING_RUNTIME_START_PERIODIC;
  o->dpsi = 0.0;
  o->diverge_tip = 1.0;
  o->integrator = AB_COUPLING_AUTO;
  o->input_history = AB_COUPLING_INPUT_KEEP;
}

void ab_coupling_runtime_destroy(ab_coupling_runtime **rt) {
  if (!rt || !*rt) return;
  ab_coupling_rotor_destroy(&(*rt)->rot);
  ab_modal_reduced_destroy(&(*rt)->red);
  ab_input_model_destroy(&(*rt)->model);
  for (int i = 0; i < (*rt)->n_tables; i++) ab_input_c81_destroy(&(*rt)->tables[i]);
  ab_free((*rt)->tables);
  ab_free(*rt);
  *rt = NULL;
}

/* ---- airfoil tables in memory (ab_input_c81_create; no file) --------------------------------------- */
/* The export lists angles in deg, alpha_rad / AB_DEG of the C81 reader's angles (deg * AB_DEG of a file's decimal
 * field); deg * AB_DEG of the listed value gives the reader's angle back bit for bit (tests/export/test_runtime.c:
 * the example tables and two-decimal angles over -180..180). */
static ab_status build_table(ab_ctx *ctx, const ab_exp_airfoil *a, const char *src, ab_input_c81 **out) {
  ab_status st = AB_OK;
  ab_input_c81_block b[3];
  memset(b, 0, sizeof b);
  for (int k = 0; k < 3; k++) {
    const ab_exp_table *t = &a->t[k];
    b[k].n_alpha = t->n_alpha;
    b[k].n_mach = t->n_mach;
    b[k].mach = t->mach;
    b[k].val = t->val;
    AB_ALLOC(b[k].alpha, t->n_alpha > 0 ? t->n_alpha : 1);
    for (int i = 0; i < t->n_alpha; i++) b[k].alpha[i] = t->alpha[i] * AB_DEG;
  }
  AB_TRY(ab_input_c81_create(ctx, src, a->name, b, out));
cleanup:
  for (int k = 0; k < 3; k++) ab_free(b[k].alpha);
  return st;
}

/* directory part of path ("." without one) */
static char *dir_of(ab_ctx *ctx, const char *path) {
  const char *sl = strrchr(path, '/');
  if (!sl) return ab_strdup(ctx, ".");
  char *d = ab_strdup(ctx, path);
  if (d) d[sl == path ? 1 : sl - path] = '\0';
  return d;
}

/* The rotor's current (periodic) state as the start: time 0, the azimuth brought into [0, 2 pi). */
static void start_here(ab_coupling_rotor *r) {
  r->time = 0.0;
  r->psi = fmod(r->psi, 2.0 * AB_PI);
  ab_coupling_rotor_history_reset(r);
}

/* A free or governed rotor speed becomes a degree of freedom from the current state, the governor's integrator at
 * the state's shaft torque. */
static ab_status speed_release(ab_ctx *ctx, ab_coupling_runtime *rt) {
  ab_status st = AB_OK;
  if (rt->model->rotor.speed_dof != AB_INPUT_SPEED_FIXED) AB_TRY(ab_coupling_rotor_release_speed(ctx, rt->rot));
cleanup:
  return st;
}

/* ---- definition and reduced blade from the export ---------------------------------------------------- */
static ab_status build_sections(ab_ctx *ctx, const ab_exp *e, ab_input_sections *s) {
  ab_status st = AB_OK;
  const double *r = e->arr[EXP_STATION_R], *w = e->arr[EXP_AIRFOIL_W];
  const double R = e->num[EXM_RADIUS], r0 = e->num[EXM_ROOT_OFFSET];
  int nrow = 0;
  for (int k = 0; k < e->ns; k++)
    nrow += (w[k] > 0.0 && w[k] < 1.0 && strcmp(e->st_airfoil[k], e->st_airfoil_out[k])) ? 2 : 1;
  /* the blade element's own station radii (aero/blade_element.c: midpoints of equal annuli) */
  const double h = (R - r0) / e->ns, d = 0.25 * h;
  s->n = nrow;
  const ab_input_col cols[4] = {AB_INPUT_COL_R, AB_INPUT_COL_CHORD, AB_INPUT_COL_TWIST, AB_INPUT_COL_AC_OFFSET};
  for (int c = 0; c < 4; c++) AB_ALLOC(s->col[cols[c]], nrow);
  AB_ALLOC(s->airfoil, nrow);
  int j = 0;
  for (int k = 0; k < e->ns; k++) {
    const double rk = r0 + (k + 0.5) * h;
    AB_CHECK(fabs(rk - r[k]) <= 1e-9 * R, AB_E_INPUT,
             "export station %d at r = %.9g m is not the midpoint %.9g m of %d equal annuli from the root offset to "
             "the tip (the blade element's stations)",
             k + 1, r[k], rk, e->ns);
    const int blend = w[k] > 0.0 && w[k] < 1.0 && strcmp(e->st_airfoil[k], e->st_airfoil_out[k]);
    for (int q = 0; q < (blend ? 2 : 1); q++, j++) {
      /* blended station: rows at rk - w d and rk + (1 - w) d carry the two airfoils, linear blend w at rk */
      s->col[AB_INPUT_COL_R][j] = blend ? (q == 0 ? rk - w[k] * d : rk + (1.0 - w[k]) * d) : rk;
      s->col[AB_INPUT_COL_CHORD][j] = e->arr[EXP_CHORD][k];
      s->col[AB_INPUT_COL_TWIST][j] = e->arr[EXP_TWIST][k] * AB_DEG;
      s->col[AB_INPUT_COL_AC_OFFSET][j] = e->arr[EXP_AC_OFFSET][k];
      const char *nm = blend ? (q == 0 ? e->st_airfoil[k] : e->st_airfoil_out[k])
                             : (w[k] >= 1.0 ? e->st_airfoil_out[k] : e->st_airfoil[k]);
      s->airfoil[j] = ab_strdup(ctx, nm);
      AB_CHECK(s->airfoil[j], AB_E_NOMEM, "out of memory");
    }
  }
cleanup:
  return st;
}

static ab_status build_model(ab_ctx *ctx, const ab_exp *e, const char *path, ab_coupling_runtime *rt,
                             ab_input_model **out) {
  ab_status st = AB_OK;
  ab_input_model *m = NULL;
  const double *num = e->num;
  AB_ALLOC(m, 1);
  m->format = "export";
  m->path = ab_strdup(ctx, path);
  m->dir = dir_of(ctx, path);
  m->name = ab_strdup(ctx, e->str[EXS_MODEL]);
  AB_CHECK(m->path && m->dir && m->name, AB_E_NOMEM, "out of memory");
  const ab_srcloc here = {m->path, 0, 0};
  m->rotor.blades = (int)num[EXM_BLADES];
  m->rotor.radius = num[EXM_RADIUS];
  m->rotor.omega = num[EXM_OMEGA_REF];
  m->rotor.precone = num[EXM_PRECONE_DEG] * AB_DEG;
  m->rotor.loc = m->rotor.omega_loc = m->rotor.speed_dof_loc = here;
  m->rotor.inertia = num[EXM_ROTOR_INERTIA];
  m->rotor.gov_gain = num[EXM_GOVERNOR_GAIN];
  m->rotor.gov_integral = num[EXM_GOVERNOR_INTEGRAL];
  m->rotor.gov_torque_max = num[EXM_GOVERNOR_TORQUE_MAX];
  {
    const double sd = num[EXM_SPEED_DOF];
    AB_CHECK(sd == AB_INPUT_SPEED_FIXED || sd == AB_INPUT_SPEED_FREE || sd == AB_INPUT_SPEED_GOVERNED, AB_E_INPUT,
             "%s: meta.speed_dof = %g: expected 0 (fixed), 1 (free) or 2 (governed)", path, sd);
    m->rotor.speed_dof = (int)sd;
    AB_CHECK(sd != AB_INPUT_SPEED_GOVERNED ||
                 (m->rotor.gov_torque_max > 0.0 && m->rotor.gov_gain >= 0.0 && m->rotor.gov_integral >= 0.0),
             AB_E_INPUT, "%s: a governed rotor speed needs governor gains >= 0 and governor_torque_max > 0 N m", path);
  }
  m->root.type = strcmp(e->str[EXS_ROOT_TYPE], "hinged") == 0 ? AB_INPUT_ROOT_HINGED : AB_INPUT_ROOT_CLAMPED;
  m->root.offset = num[EXM_ROOT_OFFSET];
  m->root.loc = here;
  m->structure.stiffness_factor = num[EXM_H];
  m->structure.f_flap = m->structure.f_lag = m->structure.f_torsion = m->structure.f_axial = 1.0;
  m->structure.f_mass = m->structure.f_damping = 1.0;
  m->reduction.modes = e->n;
  m->operating.density = num[EXM_DENSITY];
  m->operating.sound_speed = num[EXM_SOUND_SPEED];
  m->operating.mu = num[EXM_MU];
  m->operating.shaft_tilt = num[EXM_SHAFT_TILT_DEG] * AB_DEG;
  m->operating.collective = num[EXM_COLLECTIVE_DEG] * AB_DEG;
  m->operating.cyclic_c = num[EXM_CYCLIC_C_DEG] * AB_DEG;
  m->operating.cyclic_s = num[EXM_CYCLIC_S_DEG] * AB_DEG;
  m->operating.loc = here;
  m->simulation.dpsi = num[EXM_DPSI_DEG] * AB_DEG;
  m->simulation.revs = (int)num[EXM_REVS];
  m->simulation.loc = here;
  ab_input_aero *a = &m->aero;
  a->present = 1;
  a->stations = e->ns;
  a->tip_loss_B = num[EXM_TIP_LOSS_B];
  a->tip_loss_prandtl = num[EXM_TIP_LOSS_PRANDTL] != 0.0;
  const char *inf = e->str[EXS_INFLOW];
  AB_CHECK(strcmp(inf, "none") != 0, AB_E_INPUT,
           "%s: a structure-only export (meta.inflow = \"none\", written by export --structure-only) has no aero "
           "stations or airfoils to fly: export the model with its aero block",
           path);
  if (strcmp(inf, "peters-haquang") == 0)
    a->inflow = AB_INPUT_INFLOW_PETERS_HAQUANG;
  else if (strcmp(inf, "peters-he") == 0)
    a->inflow = AB_INPUT_INFLOW_PETERS_HE;
  else
    AB_CHECK(strcmp(inf, "uniform") == 0, AB_E_INPUT,
             "%s: meta.inflow = \"%s\": expected uniform, peters-haquang or peters-he", path, inf);
  a->harmonics = (int)num[EXM_INFLOW_HARMONICS];
  a->polynomials = (int)num[EXM_INFLOW_POLYNOMIALS];
  a->ground_height = num[EXM_GROUND_HEIGHT];
  a->has_linear = num[EXM_LINEAR] != 0.0;
  a->cl_alpha = num[EXM_CL_ALPHA];
  a->cl0 = num[EXM_CL0];
  a->cd0 = num[EXM_CD0];
  a->cd1 = num[EXM_CD1];
  a->cd2 = num[EXM_CD2];
  a->cm0 = num[EXM_CM0];
  a->loc = a->inflow_loc = here;
  if (!a->has_linear) {
    AB_CHECK(e->naf >= 1, AB_E_INPUT, "%s: the export has neither airfoil tables nor the linear airfoil model", path);
    AB_ALLOC(a->airfoils, e->naf);
    a->n_airfoils = e->naf;
    AB_ALLOC(rt->tables, e->naf);
    rt->n_tables = e->naf;
    for (int i = 0; i < e->naf; i++) {
      a->airfoils[i].name = ab_strdup(ctx, e->af[i].name);
      a->airfoils[i].path = ab_strdup(ctx, path); /* names the source: the table comes from memory */
      a->airfoils[i].loc = here;
      AB_CHECK(a->airfoils[i].name && a->airfoils[i].path, AB_E_NOMEM, "out of memory");
      AB_TRY(build_table(ctx, &e->af[i], path, &rt->tables[i]));
    }
    a->tables = (const struct ab_input_c81 *const *)rt->tables;
  }
  m->sections.loc = here;
  AB_TRY(build_sections(ctx, e, &m->sections));
  *out = m;
  m = NULL;
cleanup:
  ab_input_model_destroy(&m);
  return st;
}

static ab_status build_reduced(ab_ctx *ctx, const ab_exp *e, ab_modal_reduced **out) {
  ab_status st = AB_OK;
  ab_modal_reduced *red = NULL;
  const int n = e->n;
  AB_TRY(ab_modal_reduced_create(ctx, n, e->ns, e->nl, &red));
  red->omega_ref = e->num[EXM_OMEGA_REF];
  red->H_ref = e->num[EXM_H];
  red->root_offset = e->num[EXM_ROOT_OFFSET];
  red->radius = e->num[EXM_RADIUS];
  red->tip_r = red->radius;
  double *dst[5] = {red->M, red->Ke, red->Komega, red->G, red->C};
  const int src[5] = {EXP_M, EXP_KE, EXP_KOMEGA, EXP_G, EXP_C};
  for (int m = 0; m < 5; m++)
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) dst[m][i + j * n] = e->arr[src[m]][i * n + j];
  for (int i = 0; i < n; i++) {
    red->freq[i] = 2.0 * AB_PI * e->arr[EXP_FREQ_UNDAMPED][i];
    red->tip_w[i] = e->arr[EXP_TIP_W][i];
    red->tip_v[i] = e->arr[EXP_TIP_V][i];
    red->tip_phi[i] = e->arr[EXP_TIP_PHI][i];
  }
  const size_t sn = (size_t)e->ns * (size_t)n, ln = (size_t)e->nl * (size_t)n;
  memcpy(red->st_r, e->arr[EXP_STATION_R], (size_t)e->ns * sizeof(double));
  memcpy(red->shape_w, e->arr[EXP_SHAPE_W], sn * sizeof(double));
  memcpy(red->shape_v, e->arr[EXP_SHAPE_V], sn * sizeof(double));
  memcpy(red->shape_phi, e->arr[EXP_SHAPE_PHI], sn * sizeof(double));
  memcpy(red->slope_w, e->arr[EXP_SLOPE_W], sn * sizeof(double));
  memcpy(red->slope_v, e->arr[EXP_SLOPE_V], sn * sizeof(double));
  memcpy(red->lq_r, e->arr[EXP_LQ_R], (size_t)e->nl * sizeof(double));
  memcpy(red->lq_dm, e->arr[EXP_LQ_DM], (size_t)e->nl * sizeof(double));
  memcpy(red->lq_u, e->arr[EXP_LQ_U], ln * sizeof(double));
  memcpy(red->lq_v, e->arr[EXP_LQ_V], ln * sizeof(double));
  memcpy(red->lq_w, e->arr[EXP_LQ_W], ln * sizeof(double));
  *out = red;
  red = NULL;
cleanup:
  ab_modal_reduced_destroy(&red);
  return st;
}

ab_status ab_coupling_runtime_load(ab_ctx *ctx, const char *path, const ab_coupling_runtime_opts *opts,
                                   ab_coupling_runtime **out) {
  ab_status st = AB_OK;
  ab_coupling_runtime *rt = NULL;
  ab_exp e;
  ab_coupling_runtime_opts o;
  memset(&e, 0, sizeof e);
  AB_CHECK(path && out, AB_E_USAGE, "ab_coupling_runtime_load: NULL argument");
  *out = NULL;
  if (opts)
    o = *opts;
  else
    ab_coupling_runtime_opts_default(&o);
  AB_TRY(ab_export_read(ctx, path, &e));
  AB_ALLOC(rt, 1);
  AB_TRY(build_model(ctx, &e, path, rt, &rt->model));
  AB_TRY(build_reduced(ctx, &e, &rt->red));
  {
    ab_coupling_opts co;
    ab_coupling_opts_default(&co);
    co.dpsi = o.dpsi;
    if (o.diverge_tip > 0.0) co.diverge_tip = o.diverge_tip;
    co.integrator = o.integrator;
    co.input_history = o.input_history;
    AB_TRY(ab_coupling_rotor_create(ctx, rt->model, rt->red, &co, &rt->rot));
    rt->dpsi0 = rt->rot->dpsi;
  }
  ab_coupling_rotor_set_flight(rt->rot, rt->model->operating.mu,
                               ab_aero_flight_lambda_free(rt->model->operating.mu, rt->model->operating.shaft_tilt));
  AB_TRY(ab_coupling_rotor_init(ctx, rt->rot, 0.0, 1));
  if (o.start == AB_COUPLING_RUNTIME_START_PERIODIC) {
    ab_coupling_rev rev;
    AB_TRY(ab_coupling_rotor_periodic(ctx, rt->rot, NULL, &rev));
    start_here(rt->rot);
  }
  AB_TRY(speed_release(ctx, rt));
  *out = rt;
  rt = NULL;
cleanup:
  ab_export_clear(&e);
  ab_coupling_runtime_destroy(&rt);
  return st;
}

/* ---- runtime API --------------------------------------------------------------------------------- */
ab_status ab_coupling_runtime_trim(ab_ctx *ctx, ab_coupling_runtime *rt, double ct) {
  ab_status st = AB_OK;
  AB_CHECK(rt && isfinite(ct) && ct > 0.0, AB_E_USAGE, "runtime trim: the thrust coefficient must be > 0 (got %g)", ct);
  AB_TRY(ab_coupling_rotor_set_speed_free(ctx, rt->rot, 0, 0.0));
  ab_coupling_trim_opts to;
  ab_coupling_trim_result tr;
  ab_coupling_trim_opts_default(&to);
  to.ct = ct;
  AB_TRY(ab_coupling_trim(ctx, rt->rot, &to, &tr));
  start_here(rt->rot);
  AB_TRY(speed_release(ctx, rt));
cleanup:
  return st;
}

ab_status ab_coupling_runtime_set_omega(ab_ctx *ctx, ab_coupling_runtime *rt, double omega) {
  ab_status st = AB_OK;
  AB_CHECK(rt && isfinite(omega) && omega > 0.0, AB_E_USAGE, "runtime: rotor speed must be > 0 rad/s (got %g)", omega);
  AB_TRY(ab_coupling_rotor_set_omega(ctx, rt->rot, omega));
cleanup:
  return st;
}

ab_status ab_coupling_runtime_set_H(ab_ctx *ctx, ab_coupling_runtime *rt, double H) {
  ab_status st = AB_OK;
  AB_CHECK(rt && isfinite(H) && H > 0.0, AB_E_USAGE, "runtime: stiffness factor H must be > 0 (got %g)", H);
  ab_coupling_rotor_set_H(rt->rot, H);
cleanup:
  return st;
}

void ab_coupling_runtime_set_controls(ab_coupling_runtime *rt, const ab_coupling_controls *c) {
  ab_coupling_rotor_set_controls(rt->rot, c);
}
void ab_coupling_runtime_get_controls(const ab_coupling_runtime *rt, ab_coupling_controls *c) {
  ab_coupling_rotor_get_controls(rt->rot, c);
}
void ab_coupling_runtime_set_flight(ab_coupling_runtime *rt, double mu, double lambda_free) {
  ab_coupling_rotor_set_flight(rt->rot, mu, lambda_free);
}
void ab_coupling_runtime_set_hub(ab_coupling_runtime *rt, const ab_coupling_hub *hub) {
  ab_coupling_rotor_set_hub(rt->rot, hub);
}
void ab_coupling_runtime_restart(ab_coupling_runtime *rt) { ab_coupling_rotor_restart(rt->rot); }
ab_status ab_coupling_runtime_reset(ab_ctx *ctx, ab_coupling_runtime *rt, double psi0, int inflow_from_momentum) {
  return ab_coupling_rotor_init(ctx, rt->rot, psi0, inflow_from_momentum);
}
ab_status ab_coupling_runtime_step(ab_ctx *ctx, ab_coupling_runtime *rt) {
  return ab_coupling_rotor_step(ctx, rt->rot);
}

ab_status ab_coupling_runtime_advance(ab_ctx *ctx, ab_coupling_runtime *rt, double dt) {
  ab_status st = AB_OK;
  AB_CHECK(rt && isfinite(dt) && dt > 0.0, AB_E_USAGE, "advance: the frame time must be > 0 s (got %g)", dt);
  ab_coupling_rotor *r = rt->rot;
  const double h0 = rt->dpsi0 / r->Omega; /* the export's azimuth step at the current rotor speed */
  /* sub-steps of equal length, none longer than the export's step (that step exactly when dt is a multiple) */
  const double nf = ceil(dt / h0 * (1.0 - 1e-12));
  AB_CHECK(nf <= 1e7, AB_E_USAGE, "advance: frame time %g s is %g steps of %g s; expected at most 1e7", dt, nf, h0);
  const int ns = nf < 1.0 ? 1 : (int)nf;
  const double h = fabs(ns * h0 - dt) <= 1e-12 * dt ? h0 : dt / ns;
  AB_TRY(ab_coupling_rotor_set_step(ctx, r, h));
  for (int k = 0; k < ns; k++) AB_TRY(ab_coupling_rotor_step(ctx, r));
cleanup:
  return st;
}
ab_status ab_coupling_runtime_get(ab_ctx *ctx, ab_coupling_runtime *rt, ab_coupling_output *out) {
  return ab_coupling_rotor_get(ctx, rt->rot, out);
}
int ab_coupling_runtime_n_state(const ab_coupling_runtime *rt) { return ab_coupling_rotor_n_state(rt->rot); }
void ab_coupling_runtime_state_get(const ab_coupling_runtime *rt, double *y) {
  ab_coupling_rotor_state_get(rt->rot, y);
}
void ab_coupling_runtime_state_set(ab_coupling_runtime *rt, const double *y) {
  ab_coupling_rotor_state_set(rt->rot, y);
}
int ab_coupling_runtime_n_modes(const ab_coupling_runtime *rt) { return ab_coupling_rotor_n_modes(rt->rot); }
int ab_coupling_runtime_n_blades(const ab_coupling_runtime *rt) { return ab_coupling_rotor_n_blades(rt->rot); }
double ab_coupling_runtime_time(const ab_coupling_runtime *rt) { return ab_coupling_rotor_time(rt->rot); }
double ab_coupling_runtime_dt(const ab_coupling_runtime *rt) {
  return ab_coupling_rotor_dpsi(rt->rot) / ab_coupling_rotor_omega(rt->rot);
}
double ab_coupling_runtime_omega(const ab_coupling_runtime *rt) { return ab_coupling_rotor_omega(rt->rot); }
double ab_coupling_runtime_radius(const ab_coupling_runtime *rt) { return rt->model->rotor.radius; }
int ab_coupling_runtime_steps_per_rev(const ab_coupling_runtime *rt) {
  return ab_coupling_rotor_steps_per_rev(rt->rot);
}
ab_coupling_rotor *ab_coupling_runtime_rotor(ab_coupling_runtime *rt) { return rt->rot; }
