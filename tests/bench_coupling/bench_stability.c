/* Benchmark: stability of the GHM rotor (examples/ghm.yaml, 4 blades, 8 modes): the hover eigen-analysis per rotor
 * speed (Peters-HaQuang and Peters-He with 4 harmonics; target <= 20 ms), the forward-flight Floquet analysis at
 * mu = 0.3 (target <= 0.2 s), a 31-point rotor-speed sweep with the blade's modes, the trim and the eigen-analysis
 * at every point (target <= 3 s). CPU time of this thread; the trims are timed apart.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "coupling/ab_coupling.h"

static double cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A sweep's previous point, as `aeroblade stability --rpm` keeps it (cli/cmd_stability.c): periodic state,
 * controls and the trim's Jacobian */
typedef struct warm {
  int have, ny, nj;
  double y[512], J[9];
  ab_coupling_controls c;
} warm;

/* trim at (omega, mu) then stability, with the periodic solves' options of `aeroblade stability` (the linearised
 * Newton Jacobian, 16 segments per revolution) and, given w, from its state and controls (w then takes this
 * point's); times of the stability call and of the whole point */
static int point(ab_ctx *ctx, const ab_input_model *m, double omega, double mu, ab_coupling_stab_method meth, warm *w,
                 double *t_stab, double *t_all, int *nmodes, double *least) {
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_stab_result *res = NULL;
  ab_coupling_opts o;
  ab_coupling_trim_opts to;
  ab_coupling_trim_result tr;
  ab_coupling_stab_opts so;
  ab_coupling_opts_default(&o);
  o.omega = omega;
  ab_coupling_trim_opts_default(&to);
  to.ct = 0.0065;
  to.periodic.approx_jacobian = 16;
  ab_coupling_stab_opts_default(&so);
  so.method = meth;
  const double c0 = cpu();
  ab_status st = ab_coupling_blade_build(ctx, m, NULL, 8, 0.0, omega, &bl);
  if (st == AB_OK) st = ab_coupling_rotor_create(ctx, m, bl->red, &o, &rot);
  if (st == AB_OK) {
    ab_coupling_rotor_set_flight(rot, mu, 0.0);
    st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  }
  if (st == AB_OK && w && w->have && w->ny == ab_coupling_rotor_n_state(rot)) {
    ab_coupling_rotor_state_set(rot, w->y);
    ab_coupling_rotor_set_controls(rot, &w->c);
    to.periodic.init_revs = 0;
    to.n_jacobian = w->nj;
    memcpy(to.jacobian, w->J, sizeof to.jacobian);
  }
  if (st == AB_OK) st = ab_coupling_trim(ctx, rot, &to, &tr);
  if (st == AB_OK && w && ab_coupling_rotor_n_state(rot) <= (int)(sizeof w->y / sizeof w->y[0])) {
    w->ny = ab_coupling_rotor_n_state(rot);
    ab_coupling_rotor_state_get(rot, w->y);
    ab_coupling_rotor_get_controls(rot, &w->c);
    w->have = 1;
    if (tr.n_jacobian > 0) {
      w->nj = tr.n_jacobian;
      memcpy(w->J, tr.jacobian, sizeof w->J);
    }
  }
  const double c1 = cpu();
  if (st == AB_OK) st = ab_coupling_stability(ctx, rot, &so, &res);
  const double c2 = cpu();
  *t_stab = c2 - c1;
  *t_all = c2 - c0;
  *nmodes = res ? res->n : 0;
  *least = -1e300;
  for (int i = 0; res && i < res->n; i++)
    if (res->modes[i].real > *least) *least = res->modes[i].real;
  if (st != AB_OK) {
    char b[1024];
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
      ab_err_format(ab_ctx_error_get(ctx, i), b, sizeof b);
      fprintf(stderr, "%s\n", b);
    }
  }
  ab_coupling_stab_result_destroy(&res);
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  return st == AB_OK ? 0 : 1;
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *m = NULL;
  int bad = 0, n = 0;
  double ts, ta, least;
  ab_ctx_create(&ctx);
  if (ab_input_model_read(ctx, AB_EXAMPLES_DIR "/ghm.yaml", &m) != AB_OK) return 1;
  const double W = m->rotor.omega;
  bad += point(ctx, m, W, 0.0, AB_COUPLING_STAB_EIGEN, NULL, &ts, &ta, &n, &least);
  printf("hover eigen, Peters-HaQuang: %d modes, stability %.1f ms (target <= 20 ms), point with trim %.1f ms\n", n,
         1e3 * ts, 1e3 * ta);
  bad += point(ctx, m, W, 0.0, AB_COUPLING_STAB_FLOQUET, NULL, &ts, &ta, &n, &least);
  printf("hover Floquet, Peters-HaQuang: %d modes, stability %.1f ms\n", n, 1e3 * ts);
  bad += point(ctx, m, W, 0.3, AB_COUPLING_STAB_FLOQUET, NULL, &ts, &ta, &n, &least);
  printf("mu 0.3 Floquet, Peters-HaQuang: %d modes, stability %.1f ms (target <= 200 ms), point with trim %.1f ms\n", n,
         1e3 * ts, 1e3 * ta);
  m->aero.inflow = AB_INPUT_INFLOW_PETERS_HE;
  m->aero.harmonics = 4;
  m->aero.polynomials = 4;
  bad += point(ctx, m, W, 0.0, AB_COUPLING_STAB_EIGEN, NULL, &ts, &ta, &n, &least);
  printf("hover eigen, Peters-He M = 4: %d modes, stability %.1f ms (target <= 20 ms), point with trim %.1f ms\n", n,
         1e3 * ts, 1e3 * ta);
  bad += point(ctx, m, W, 0.3, AB_COUPLING_STAB_FLOQUET, NULL, &ts, &ta, &n, &least);
  printf("mu 0.3 Floquet, Peters-He M = 4: %d modes, stability %.1f ms (target <= 200 ms), point with trim %.1f ms\n",
         n, 1e3 * ts, 1e3 * ta);
  /* the GHM rotor on the representative fuselage of examples/ghm_body.yaml (pitch and roll on the landing gear, hub
   * 1.2 m above the centre of mass), Peters-He M = 4: Floquet with the anisotropic fuselage as given, the
   * eigen-analysis with pitch made equal to roll (an isotropic body) */
  ab_input_model *mb = NULL;
  if (ab_input_model_read(ctx, AB_EXAMPLES_DIR "/ghm_body.yaml", &mb) != AB_OK) return 1;
  m->body = mb->body;
  bad += point(ctx, m, W, 0.0, AB_COUPLING_STAB_FLOQUET, NULL, &ts, &ta, &n, &least);
  printf(
      "GHM on a pitch/roll body, hover Floquet, Peters-He M = 4: %d modes, stability %.1f ms, point with trim %.1f "
      "ms\n",
      n, 1e3 * ts, 1e3 * ta);
  bad += point(ctx, m, W, 0.3, AB_COUPLING_STAB_FLOQUET, NULL, &ts, &ta, &n, &least);
  printf(
      "GHM on a pitch/roll body, mu 0.3 Floquet, Peters-He M = 4: %d modes, stability %.1f ms (target <= 200 ms), "
      "point with trim %.1f ms\n",
      n, 1e3 * ts, 1e3 * ta);
  m->body.mass[AB_INPUT_BODY_PITCH] = m->body.mass[AB_INPUT_BODY_ROLL];
  m->body.stiffness[AB_INPUT_BODY_PITCH] = m->body.stiffness[AB_INPUT_BODY_ROLL];
  m->body.damping[AB_INPUT_BODY_PITCH] = m->body.damping[AB_INPUT_BODY_ROLL];
  bad += point(ctx, m, W, 0.0, AB_COUPLING_STAB_EIGEN, NULL, &ts, &ta, &n, &least);
  printf(
      "GHM on an isotropic pitch/roll body, hover eigen, Peters-He M = 4: %d modes, stability %.1f ms (target <= 20 "
      "ms), point with trim %.1f ms\n",
      n, 1e3 * ts, 1e3 * ta);
  double bsweep = 0.0, bsweep_stab = 0.0;
  warm wb = {0};
  for (int k = 0; k < 31; k++) {
    bad += point(ctx, m, W * (0.8 + 0.4 * k / 30.0), 0.0, AB_COUPLING_STAB_EIGEN, &wb, &ts, &ta, &n, &least);
    bsweep += ta;
    bsweep_stab += ts;
  }
  printf(
      "GHM on an isotropic pitch/roll body, 31-point hover sweep, Peters-He M = 4, modes + trim + eigen: %.2f s "
      "(target <= 3 s), of which stability %.3f s\n",
      bsweep, bsweep_stab);
  memset(&m->body, 0, sizeof m->body);
  ab_input_model_destroy(&mb);
  m->aero.inflow = AB_INPUT_INFLOW_PETERS_HAQUANG;
  double sweep = 0.0, sweep_stab = 0.0;
  warm ws = {0};
  for (int k = 0; k < 31; k++) {
    bad += point(ctx, m, W * (0.8 + 0.4 * k / 30.0), 0.0, AB_COUPLING_STAB_EIGEN, &ws, &ts, &ta, &n, &least);
    sweep += ta;
    sweep_stab += ts;
  }
  printf(
      "31-point rotor-speed sweep (0.8-1.2 Omega, hover, modes + trim + eigen): %.2f s (target <= 3 s), of which "
      "stability %.3f s\n",
      sweep, sweep_stab);
  ab_input_model_destroy(&m);
  ab_ctx_destroy(&ctx);
  return bad;
}
