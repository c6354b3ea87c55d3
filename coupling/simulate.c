/* Time simulation with history (CSV, atomic write) and the H-study response.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "coupling/coupling_impl.h"

/* columns: time, psi, per blade 12 (tip w v phi, rates, root Fx..Mz), hub fixed 6, hub rotating 6, ct cq cp, inflow,
 * per body dof its displacement and rate, with the rotor speed free: the speed, its rate and the drive torque */
static int n_columns(const ab_coupling_rotor *r) {
  return 2 + 12 * r->nb + 12 + 3 + r->ni + 2 * r->nz_body + (r->sp_on ? 3 : 0);
}

static void fill_row(const ab_coupling_output *o, int ni, int speed, double *row) {
  int c = 0;
  row[c++] = o->time;
  row[c++] = o->psi / AB_DEG;
  for (int b = 0; b < o->n_blades; b++) {
    row[c++] = o->tip_w[b];
    row[c++] = o->tip_v[b];
    row[c++] = o->tip_phi[b] / AB_DEG;
    row[c++] = o->tip_w_dot[b];
    row[c++] = o->tip_v_dot[b];
    row[c++] = o->tip_phi_dot[b] / AB_DEG;
    for (int d = 0; d < 6; d++) row[c++] = o->root[b][d];
  }
  for (int d = 0; d < 6; d++) row[c++] = o->hub_fixed[d];
  for (int d = 0; d < 6; d++) row[c++] = o->hub_rot[d];
  row[c++] = o->ct;
  row[c++] = o->cq;
  row[c++] = o->cp;
  for (int i = 0; i < ni; i++) row[c++] = o->inflow[i];
  for (int k = 0; k < o->n_body; k++) {
    const int ang = o->body_dof[k] == AB_INPUT_BODY_PITCH || o->body_dof[k] == AB_INPUT_BODY_ROLL;
    row[c++] = ang ? o->body[k] / AB_DEG : o->body[k];
    row[c++] = ang ? o->body_dot[k] / AB_DEG : o->body_dot[k];
  }
  if (speed) {
    row[c++] = o->omega;
    row[c++] = o->omega_dot;
    row[c++] = o->q_drive;
  }
}

static ab_status write_history(ab_ctx *ctx, const ab_coupling_rotor *r, const char *path, int nrow,
                               const double *rows) {
  ab_status st = AB_OK;
  ab_atomic_file *af = NULL;
  static const char *load[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
  AB_TRY(ab_atomic_file_open(ctx, path, &af));
  FILE *f = ab_atomic_file_stream(af);
  fprintf(f,
          "# aeroblade simulate: SI units, angles deg; root loads blade frame about the root point; hub loads "
          "about the rotor centre (fixed: X aft, Y starboard, Z up; rot: rotating with blade 0)\n");
  fprintf(f, "time,psi");
  for (int b = 0; b < r->nb; b++) {
    fprintf(f, ",b%d_tip_w,b%d_tip_v,b%d_tip_phi,b%d_tip_w_dot,b%d_tip_v_dot,b%d_tip_phi_dot", b, b, b, b, b, b);
    for (int d = 0; d < 6; d++) fprintf(f, ",b%d_root_%s", b, load[d]);
  }
  for (int d = 0; d < 6; d++) fprintf(f, ",hub_%s", load[d]);
  for (int d = 0; d < 6; d++) fprintf(f, ",hubrot_%s", load[d]);
  fprintf(f, ",ct,cq,cp");
  for (int i = 0; i < r->ni; i++) fprintf(f, ",inflow_%d", i);
  for (int k = 0; k < r->nz_body; k++)
    fprintf(f, ",body_%s,body_%s_dot", ab_input_body_dof_name(r->zdof[k]), ab_input_body_dof_name(r->zdof[k]));
  if (r->sp_on) fprintf(f, ",omega,omega_dot,q_drive");
  fprintf(f, "\n");
  const int nc = n_columns(r);
  for (int i = 0; i < nrow; i++) {
    /* the shortest decimals that read back as the computed doubles */
    char nb[32];
    for (int c = 0; c < nc; c++)
      fprintf(f, c ? ",%s" : "%s", ab_fmt_double(nb, sizeof nb, rows[(size_t)i * (size_t)nc + (size_t)c]));
    fprintf(f, "\n");
  }
  AB_TRY(ab_atomic_file_commit(ctx, &af));
cleanup:
  ab_atomic_file_abort(&af);
  return st;
}

int ab_coupling_history_columns(const ab_coupling_rotor *r) { return n_columns(r); }

ab_status ab_coupling_simulate(ab_ctx *ctx, ab_coupling_rotor *r, int revs, const char *history_path,
                               ab_coupling_sim_summary *sum) {
  return ab_coupling_simulate_rows(ctx, r, revs, history_path, NULL, NULL, sum);
}

ab_status ab_coupling_simulate_rows(ab_ctx *ctx, ab_coupling_rotor *r, int revs, const char *history_path,
                                    double **rows_out, int *nrow_out, ab_coupling_sim_summary *sum) {
  ab_status st = AB_OK, run = AB_OK;
  double *rows = NULL;
  if (rows_out) *rows_out = NULL;
  if (nrow_out) *nrow_out = 0;
  ab_coupling_output o;
  AB_CHECK(r && sum && revs >= 1, AB_E_USAGE, "simulate: need at least 1 revolution (got %d)", revs);
  memset(sum, 0, sizeof *sum);
  const int N = r->spr, nsteps = revs * N, nc = n_columns(r);
  if (history_path || rows_out) AB_ALLOC(rows, (size_t)(nsteps + 1) * (size_t)nc);
  int nrow = 0, steps = 0;
  const double t0 = ab_clock_monotonic(), time0 = r->time;
  /* all but the last revolution: plain steps (history rows when asked) */
  for (int s = 0; s < nsteps - N && run == AB_OK; s++) {
    if (rows) {
      run = ab_coupling_rotor_get(ctx, r, &o);
      if (run != AB_OK) break;
      fill_row(&o, r->ni, r->sp_on, rows + (size_t)nrow++ * (size_t)nc);
    }
    run = ab_coupling_rotor_step(ctx, r);
    if (run == AB_OK) steps++;
  }
  /* last revolution: averages (and rows) */
  if (run == AB_OK) {
    ab_coupling_rev *rev = &sum->last;
    const double span = r->R - r->e;
    memset(rev, 0, sizeof *rev);
    for (int s = 0; s < N && run == AB_OK; s++) {
      run = ab_coupling_rotor_get(ctx, r, &o);
      if (run != AB_OK) break;
      if (rows) fill_row(&o, r->ni, r->sp_on, rows + (size_t)nrow++ * (size_t)nc);
      const double beta = o.tip_w[0] / span;
      rev->ct += o.ct / N;
      rev->cq += o.cq / N;
      rev->ct_aero += o.ct_aero / N;
      rev->beta0 += beta / N;
      rev->beta1c += 2.0 * beta * cos(o.psi) / N;
      rev->beta1s += 2.0 * beta * sin(o.psi) / N;
      rev->tip_w_mean += o.tip_w[0] / N;
      rev->tip_v_mean += o.tip_v[0] / N;
      rev->tip_phi_mean += o.tip_phi[0] / N;
      rev->lambda_mean += o.lambda_mean / N;
      rev->lambda_m += o.lambda_m / N;
      for (int d = 0; d < 6; d++) rev->hub_mean[d] += o.hub_fixed[d] / N;
      run = ab_coupling_rotor_step(ctx, r);
      if (run == AB_OK) steps++;
    }
    rev->cp = rev->cq;
    rev->revs = 1;
  }
  if (run == AB_OK && rows) {
    run = ab_coupling_rotor_get(ctx, r, &o);
    if (run == AB_OK) fill_row(&o, r->ni, r->sp_on, rows + (size_t)nrow++ * (size_t)nc);
  }
  sum->wall_seconds = ab_clock_monotonic() - t0;
  sum->omega_final = r->sp_on ? r->Omega + r->y[r->zoff + 2 * r->nz - 1] : r->Omega;
  sum->revs = revs;
  sum->steps = steps;
  sum->dpsi = r->dpsi;
  sum->sim_seconds = r->time - time0;
  sum->realtime_factor = sum->wall_seconds > 0.0 ? sum->sim_seconds / sum->wall_seconds : 0.0;
  if (run == AB_E_DIVERGED) {
    sum->diverged = 1;
    sum->diverged_time = r->time;
  }
  if (rows && history_path) {
    /* the history up to the last good step is written even after a divergence */
    ab_status wst = write_history(ctx, r, history_path, nrow, rows);
    if (run == AB_OK) run = wst;
  }
  if (rows_out) {
    *rows_out = rows;
    *nrow_out = nrow;
    rows = NULL;
  }
  st = run;
cleanup:
  ab_free(rows);
  return st;
}

ab_status ab_coupling_h_response(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red, double H,
                                 int revs, int n_out, double *time, double *tip_w, double *tip_w_dot, int *n_written) {
  ab_status st = AB_OK;
  ab_coupling_rotor *r = NULL;
  ab_coupling_opts o;
  ab_coupling_output out;
  AB_CHECK(model && red && time && tip_w && tip_w_dot && n_written && H > 0.0 && revs >= 1, AB_E_USAGE,
           "ab_coupling_h_response: bad argument (H = %g, revs = %d)", H, revs);
  *n_written = 0;
  ab_coupling_opts_default(&o);
  o.H = H;
  AB_TRY(ab_coupling_rotor_create(ctx, model, red, &o, &r));
  AB_TRY(ab_coupling_rotor_init(ctx, r, 0.0, 1));
  const int nsteps = revs * r->spr;
  for (int s = 0; s <= nsteps && *n_written < n_out; s++) {
    AB_TRY(ab_coupling_rotor_get(ctx, r, &out));
    time[*n_written] = out.time;
    tip_w[*n_written] = out.tip_w[0];
    tip_w_dot[*n_written] = out.tip_w_dot[0];
    (*n_written)++;
    if (s < nsteps) AB_TRY(ab_coupling_rotor_step(ctx, r));
  }
cleanup:
  ab_coupling_rotor_destroy(&r);
  return st;
}
