/* Export of the reduced blade (docs/export-format.md), the writing side: the in-memory export built from a model
 * (blade build, first-order modes, stations, nodes, state space) and written as MAT v5 or JSON. The readers and the
 * runtime (export.c, runtime.c) do not use this file, so the runtime library carries no modal solver.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "export/export_impl.h"
/* SHA-256 of a file's bytes; "" when it cannot be read. */
static ab_status file_sha256(ab_ctx *ctx, const char *path, char hex[65]) {
  ab_status st = AB_OK;
  unsigned char *buf = NULL;
  FILE *f = path ? fopen(path, "rb") : NULL;
  hex[0] = 0;
  if (!f) goto cleanup;
  {
    struct stat sb;
    AB_CHECK(fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode), AB_E_IO, "%s: not a regular file (a directory?)", path);
  }
  AB_CHECK(fseek(f, 0, SEEK_END) == 0, AB_E_IO, "%s: cannot seek", path);
  const long n = ftell(f);
  AB_CHECK(n >= 0 && fseek(f, 0, SEEK_SET) == 0, AB_E_IO, "%s: cannot seek", path);
  AB_ALLOC(buf, (size_t)n + 1);
  AB_CHECK(fread(buf, 1, (size_t)n, f) == (size_t)n, AB_E_IO, "%s: read error", path);
  ab_coupling_sha256_hex(buf, (size_t)n, hex);
cleanup:
  if (f) fclose(f);
  ab_free(buf);
  return st;
}

/* ---- building the export of a model ------------------------------------------------------------------ */
void ab_coupling_export_opts_default(ab_coupling_export_opts *o) {
  o->format = AB_COUPLING_EXPORT_MAT;
  o->n_modes = 0;
  o->beam = NULL;
  o->created = NULL;
  o->structure_only = 0;
  o->linear = NULL;
}

static ab_status set_str(ab_ctx *ctx, ab_exp *e, int k, const char *s) {
  ab_free(e->str[k]);
  e->str[k] = ab_strdup(ctx, s ? s : "");
  return e->str[k] ? AB_OK : AB_E_NOMEM;
}

static ab_status copy_table(ab_ctx *ctx, const ab_input_c81_block *b, ab_exp_table *t) {
  ab_status st = AB_OK;
  t->n_alpha = b->n_alpha;
  t->n_mach = b->n_mach;
  AB_ALLOC(t->alpha, b->n_alpha);
  AB_ALLOC(t->mach, b->n_mach);
  AB_ALLOC(t->val, (size_t)b->n_alpha * (size_t)b->n_mach);
  for (int i = 0; i < b->n_alpha; i++) t->alpha[i] = b->alpha[i] / AB_DEG;
  memcpy(t->mach, b->mach, (size_t)b->n_mach * sizeof *t->mach);
  memcpy(t->val, b->val, (size_t)b->n_alpha * (size_t)b->n_mach * sizeof *t->val);
cleanup:
  return st;
}

/* Structural twist of the section table at r [m] (linear between stations, rad; 0 without a twist column). */
static double section_twist(const ab_input_sections *t, double r) {
  const double *x = t->col[AB_INPUT_COL_R], *y = t->col[AB_INPUT_COL_TWIST];
  if (!y) return 0.0;
  if (r <= x[0]) return y[0];
  for (int i = 1; i < t->n; i++)
    if (r <= x[i]) return y[i - 1] + (y[i] - y[i - 1]) * (r - x[i - 1]) / (x[i] - x[i - 1]);
  return y[t->n - 1];
}

static const char *const output_names[6] = {"tip_w", "tip_v", "tip_phi", "tip_w_dot", "tip_v_dot", "tip_phi_dot"};

ab_status ab_export_build(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_export_opts *opts, ab_exp *e) {
  ab_status st = AB_OK;
  ab_coupling_blade *bl = NULL;
  ab_aero_airfoil_set *afset = NULL;
  ab_aero_be *be = NULL;
  ab_modal_gyro *gyro = NULL;
  ab_modal_result *gres = NULL;
  ab_input_c81 *tab = NULL;
  double *Minv = NULL, *Mcopy = NULL;
  lapack_int *ipiv = NULL;
  char hex[65];
  memset(e, 0, sizeof *e);
  const int so = opts->structure_only;
  AB_CHECK_AT(so || model->aero.present, AB_E_INPUT, model->rotor.loc,
              "export: the model has no aero block: the export carries the aero stations, airfoils and inflow "
              "(--structure-only exports the structure alone)");
  AB_TRY(ab_coupling_blade_build(ctx, model, opts->beam, opts->n_modes, 0.0, 0.0, &bl));
  const ab_modal_reduced *red = bl->red;
  const ab_beam *beam = bl->beam;
  AB_CHECK(red->n <= AB_EXPORT_MAX_MODES, AB_E_USAGE, "export: at most %d modes (asked %d)", AB_EXPORT_MAX_MODES,
           red->n);
  if (!so) {
    AB_TRY(ab_aero_airfoil_set_create(ctx, model, &afset));
    ab_aero_be_opts bo;
    ab_aero_be_opts_from_model(model, &bo);
    if (bo.radius <= 0.0) bo.radius = model->rotor.radius;
    AB_TRY(ab_aero_be_create(ctx, model, afset, &bo, &be));
  }
  const int n = red->n;
  e->n = n;
  e->ns = red->n_st;
  e->nn = ab_beam_n_nodes(beam);
  e->nl = red->n_lq;
  e->p = 6;
  e->naf = so || model->aero.has_linear ? 0 : model->aero.n_airfoils;
  AB_CHECK(so || ab_aero_be_station_count(be) == e->ns, AB_E_INTERNAL, "export: %d blade-element stations, %d reduced",
           ab_aero_be_station_count(be), e->ns);
  AB_TRY(ab_export_alloc(ctx, e));

  /* meta */
  double *num = e->num;
  num[EXM_BLADES] = model->rotor.blades;
  num[EXM_RADIUS] = model->rotor.radius;
  num[EXM_ROOT_OFFSET] = model->root.offset;
  num[EXM_OMEGA_REF] = red->omega_ref;
  num[EXM_H] = red->H_ref;
  num[EXM_MODES] = n;
  num[EXM_STATIONS] = e->ns;
  num[EXM_NODES] = e->nn;
  num[EXM_LOAD_POINTS] = e->nl;
  num[EXM_OUTPUTS] = e->p;
  num[EXM_N_AIRFOILS] = e->naf;
  num[EXM_PRECONE_DEG] = model->rotor.precone / AB_DEG;
  num[EXM_DPSI_DEG] = (model->simulation.dpsi > 0.0 ? model->simulation.dpsi : 2.0 * AB_DEG) / AB_DEG;
  num[EXM_REVS] = model->simulation.revs;
  num[EXM_DENSITY] = model->operating.density;
  num[EXM_SOUND_SPEED] = model->operating.sound_speed;
  num[EXM_MU] = model->operating.mu;
  num[EXM_SHAFT_TILT_DEG] = model->operating.shaft_tilt / AB_DEG;
  num[EXM_COLLECTIVE_DEG] = model->operating.collective / AB_DEG;
  num[EXM_CYCLIC_C_DEG] = model->operating.cyclic_c / AB_DEG;
  num[EXM_CYCLIC_S_DEG] = model->operating.cyclic_s / AB_DEG;
  num[EXM_TIP_LOSS_B] = model->aero.tip_loss_B;
  num[EXM_TIP_LOSS_PRANDTL] = model->aero.tip_loss_prandtl;
  num[EXM_INFLOW_HARMONICS] = model->aero.harmonics;
  num[EXM_INFLOW_POLYNOMIALS] = model->aero.polynomials;
  num[EXM_GROUND_HEIGHT] = model->aero.ground_height;
  num[EXM_LINEAR] = model->aero.has_linear;
  num[EXM_CL_ALPHA] = model->aero.cl_alpha;
  num[EXM_CL0] = model->aero.cl0;
  num[EXM_CD0] = model->aero.cd0;
  num[EXM_CD1] = model->aero.cd1;
  num[EXM_CD2] = model->aero.cd2;
  num[EXM_CM0] = model->aero.cm0;
  num[EXM_FORMAT_VERSION] = AB_EXPORT_FORMAT_VERSION;
  num[EXM_ROTOR_INERTIA] = model->rotor.inertia;
  num[EXM_SPEED_DOF] = model->rotor.speed_dof;
  num[EXM_GOVERNOR_GAIN] = model->rotor.gov_gain;
  num[EXM_GOVERNOR_INTEGRAL] = model->rotor.gov_integral;
  num[EXM_GOVERNOR_TORQUE_MAX] = model->rotor.gov_torque_max;
  AB_TRY(file_sha256(ctx, model->path, hex));
  {
    char created[32];
    if (opts->created) {
      snprintf(created, sizeof created, "%s", opts->created);
    } else {
      time_t now = time(NULL);
      struct tm tmv;
      gmtime_r(&now, &tmv);
      strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", &tmv);
    }
    static const char *const inflow_names[3] = {"uniform", "peters-haquang", "peters-he"};
    const int ik = (int)model->aero.inflow;
    AB_TRY(set_str(ctx, e, EXS_VERSION, "aeroblade " AB_VERSION_STRING));
    AB_TRY(set_str(ctx, e, EXS_MODEL, model->path));
    AB_TRY(set_str(ctx, e, EXS_SHA256, hex));
    AB_TRY(set_str(ctx, e, EXS_CREATED, created));
    AB_TRY(set_str(ctx, e, EXS_UNITS, "SI; angles deg"));
    AB_TRY(set_str(ctx, e, EXS_FRAMES,
                   "rotating blade frame: x radially out, y toward the leading edge (lead), z up (thrust); w flap, v "
                   "lag, phi nose-up twist; hub frame X aft (psi = 0 over the tail), Y starboard, Z up"));
    AB_TRY(set_str(ctx, e, EXS_ROOT_TYPE, model->root.type == AB_INPUT_ROOT_HINGED ? "hinged" : "clamped"));
    AB_TRY(set_str(ctx, e, EXS_ELEMENT, ab_beam_element_name(ab_beam_element_type(beam))));
    AB_TRY(set_str(ctx, e, EXS_INFLOW, so ? "none" : ik >= 0 && ik < 3 ? inflow_names[ik] : "uniform"));
    AB_TRY(set_str(ctx, e, EXS_CONTENT_SHA256, ""));
  }

  /* modal matrices (n x n column-major in red -> row-major) */
  {
    const double *src[5] = {red->M, red->Ke, red->Komega, red->G, red->C};
    const int dst[5] = {EXP_M, EXP_KE, EXP_KOMEGA, EXP_G, EXP_C};
    for (int m = 0; m < 5; m++)
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) e->arr[dst[m]][i * n + j] = src[m][i + j * n];
  }
  for (int i = 0; i < n; i++) {
    e->arr[EXP_FREQ_UNDAMPED][i] = red->freq[i] / (2.0 * AB_PI);
    e->arr[EXP_TIP_W][i] = red->tip_w[i];
    e->arr[EXP_TIP_V][i] = red->tip_v[i];
    e->arr[EXP_TIP_PHI][i] = red->tip_phi[i];
  }
  /* frequencies and damping at the reference condition: first-order solve with Coriolis and damping */
  {
    ab_modal_opts mo;
    ab_modal_damping dp;
    ab_modal_opts_default(&mo);
    mo.n_modes = n;
    AB_TRY(ab_modal_damping_from_model(ctx, model, &dp, NULL)); /* as `modes --coriolis` */
    AB_TRY(ab_modal_gyro_create(ctx, ab_beam_M(beam), ab_beam_Ke(beam), ab_beam_Komega(beam), ab_beam_G(beam),
                                ab_beam_C(beam), &mo, &gyro));
    AB_TRY(ab_modal_result_create(ctx, ab_beam_n_dof(beam), n, &gres));
    AB_TRY(ab_modal_gyro_solve(ctx, gyro, red->H_ref, red->omega_ref, &dp, gres));
    AB_CHECK(gres->n >= n, AB_E_NO_CONVERGENCE,
             "export: the first-order (Coriolis, damping) solve found %d of %d modes", gres->n, n);
    for (int i = 0; i < n; i++) {
      e->arr[EXP_FREQ_HZ][i] = gres->omega[i] / (2.0 * AB_PI);
      e->arr[EXP_DAMPING][i] = gres->zeta[i];
    }
  }
  /* stations */
  for (int k = 0; k < e->ns; k++) {
    e->arr[EXP_STATION_R][k] = red->st_r[k];
    if (so) { /* structure only: equal annuli, structural twist; chord, ac offset, airfoil weight 0, no airfoils */
      e->arr[EXP_STATION_DR][k] = (model->rotor.radius - model->root.offset) / e->ns;
      e->arr[EXP_TWIST][k] = section_twist(&model->sections, red->st_r[k]) / AB_DEG;
      e->st_airfoil[k] = ab_strdup(ctx, "");
      e->st_airfoil_out[k] = ab_strdup(ctx, "");
    } else {
      const ab_aero_section *sec = ab_aero_be_station(be, k);
      e->arr[EXP_STATION_DR][k] = ab_aero_be_station_width(be, k);
      e->arr[EXP_CHORD][k] = sec->chord;
      e->arr[EXP_TWIST][k] = sec->twist / AB_DEG;
      e->arr[EXP_AC_OFFSET][k] = sec->ac_offset;
      e->arr[EXP_AIRFOIL_W][k] = sec->airfoil.w;
      e->st_airfoil[k] = ab_strdup(ctx, ab_aero_airfoil_name(sec->airfoil.in));
      e->st_airfoil_out[k] = ab_strdup(ctx, ab_aero_airfoil_name(sec->airfoil.out));
    }
    AB_CHECK(e->st_airfoil[k] && e->st_airfoil_out[k], AB_E_NOMEM, "out of memory");
    for (int i = 0; i < n; i++) {
      const size_t at = (size_t)k * (size_t)n + (size_t)i;
      e->arr[EXP_SHAPE_W][at] = red->shape_w[at];
      e->arr[EXP_SHAPE_V][at] = red->shape_v[at];
      e->arr[EXP_SHAPE_PHI][at] = red->shape_phi[at];
      e->arr[EXP_SLOPE_W][at] = red->slope_w[at];
      e->arr[EXP_SLOPE_V][at] = red->slope_v[at];
    }
  }
  /* nodes: mode shapes through the element shape functions (the kept modes are the first n of bl->modes) */
  {
    const double *nr = ab_beam_node_r(beam);
    const int nd = ab_beam_n_dof(beam);
    for (int j = 0; j < e->nn; j++) {
      e->arr[EXP_NODE_R][j] = nr[j];
      for (int i = 0; i < n; i++) {
        double out[8];
        AB_TRY(ab_beam_eval(ctx, beam, bl->modes->shape + (size_t)i * (size_t)nd, nr[j], out));
        e->arr[EXP_NODE_W][j * n + i] = out[AB_BEAM_W];
        e->arr[EXP_NODE_V][j * n + i] = out[AB_BEAM_V];
        e->arr[EXP_NODE_PHI][j * n + i] = out[AB_BEAM_PHI];
      }
    }
  }
  /* load-recovery points */
  for (int j = 0; j < e->nl; j++) {
    e->arr[EXP_LQ_R][j] = red->lq_r[j];
    e->arr[EXP_LQ_DM][j] = red->lq_dm[j];
    for (int i = 0; i < n; i++) {
      const size_t at = (size_t)j * (size_t)n + (size_t)i;
      e->arr[EXP_LQ_U][at] = red->lq_u[at];
      e->arr[EXP_LQ_V][at] = red->lq_v[at];
      e->arr[EXP_LQ_W][at] = red->lq_w[at];
    }
  }
  /* state space at (omega_ref, H_ref): x = [q; q'] */
  {
    const double W = red->omega_ref, H = red->H_ref;
    const int n2 = 2 * n;
    AB_ALLOC(Minv, (size_t)n * (size_t)n);
    AB_ALLOC(Mcopy, (size_t)n * (size_t)n);
    AB_ALLOC(ipiv, n);
    for (int i = 0; i < n * n; i++) Mcopy[i] = e->arr[EXP_M][i];
    for (int i = 0; i < n; i++) Minv[i * n + i] = 1.0;
    AB_CHECK(LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, n, Mcopy, n, ipiv, Minv, n) == 0, AB_E_SINGULAR,
             "export: the reduced modal mass matrix is singular");
    double *A = e->arr[EXP_SS_A], *B = e->arr[EXP_SS_B], *Cm = e->arr[EXP_SS_C];
    for (int i = 0; i < n; i++) {
      A[i * n2 + n + i] = 1.0;
      for (int j = 0; j < n; j++) {
        double kk = 0.0, cc = 0.0;
        for (int l = 0; l < n; l++) {
          const double Kl = H * e->arr[EXP_KE][l * n + j] + W * W * e->arr[EXP_KOMEGA][l * n + j];
          const double Cl = e->arr[EXP_C][l * n + j] + W * e->arr[EXP_G][l * n + j];
          kk += Minv[i * n + l] * Kl;
          cc += Minv[i * n + l] * Cl;
        }
        A[(n + i) * n2 + j] = -kk;
        A[(n + i) * n2 + n + j] = -cc;
        B[(n + i) * n + j] = Minv[i * n + j];
      }
    }
    for (int i = 0; i < n; i++) {
      Cm[0 * n2 + i] = red->tip_w[i];
      Cm[1 * n2 + i] = red->tip_v[i];
      Cm[2 * n2 + i] = red->tip_phi[i];
      Cm[3 * n2 + n + i] = red->tip_w[i];
      Cm[4 * n2 + n + i] = red->tip_v[i];
      Cm[5 * n2 + n + i] = red->tip_phi[i];
    }
    for (int k = 0; k < e->p; k++) {
      e->outputs[k] = ab_strdup(ctx, output_names[k]);
      AB_CHECK(e->outputs[k], AB_E_NOMEM, "out of memory");
    }
  }
  /* airfoil tables (as the aero module reads them) */
  for (int i = 0; i < e->naf; i++) {
    const ab_input_airfoil_ref *ref = &model->aero.airfoils[i];
    AB_CHECK_AT(strlen(ref->name) < AB_EXPORT_NAME_MAX, AB_E_INPUT, ref->loc,
                "export: airfoil name \"%s\" longer than %d characters", ref->name, AB_EXPORT_NAME_MAX - 1);
    snprintf(e->af[i].name, sizeof e->af[i].name, "%s", ref->name);
    AB_TRY(ab_input_c81_read(ctx, ref->path, &tab));
    AB_TRY(copy_table(ctx, &tab->cl, &e->af[i].t[0]));
    AB_TRY(copy_table(ctx, &tab->cd, &e->af[i].t[1]));
    AB_TRY(copy_table(ctx, &tab->cm, &e->af[i].t[2]));
    ab_input_c81_destroy(&tab);
  }
cleanup:
  ab_input_c81_destroy(&tab);
  ab_free(Minv);
  ab_free(Mcopy);
  ab_free(ipiv);
  ab_modal_result_destroy(&gres);
  ab_modal_gyro_destroy(&gyro);
  ab_aero_be_destroy(&be);
  ab_aero_airfoil_set_destroy(&afset);
  ab_coupling_blade_destroy(&bl);
  if (st != AB_OK) ab_export_clear(e);
  return st;
}

ab_status ab_coupling_export_write(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_export_opts *opts,
                                   const char *path, ab_coupling_export_info *info) {
  ab_status st = AB_OK;
  ab_exp e;
  ab_coupling_export_opts o;
  memset(&e, 0, sizeof e);
  AB_CHECK(model && path, AB_E_USAGE, "ab_coupling_export_write: NULL argument");
  if (opts)
    o = *opts;
  else
    ab_coupling_export_opts_default(&o);
  AB_TRY(ab_export_build(ctx, model, &o, &e));
  e.lti = o.linear;
  if (o.format == AB_COUPLING_EXPORT_JSON)
    AB_TRY(ab_export_write_json(ctx, &e, path));
  else
    AB_TRY(ab_export_write_mat(ctx, &e, path));
  if (info) {
    info->modes = e.n;
    info->states = 2 * e.n;
    info->stations = e.ns;
    info->nodes = e.nn;
    info->outputs = e.p;
  }
cleanup:
  ab_export_clear(&e);
  return st;
}
