/* Benchmark: `simulate examples/ghm.yaml --revs 50` (4 blades, 8 modes, 20 stations, dpsi = 2 deg) with
 * Peters-HaQuang (target real-time factor >= 100 on one core with the default exponential integrator) and Peters-He
 * at 4 harmonics (target >= 50), for each integrator; then GHM trim to CT 0.0065 in hover and at mu = 0.3 (targets
 * 0.1 s and 0.3 s), and `linearize` about each trim (derivatives and the linear model; targets 0.5 s and 2 s).
 * Prints wall-clock and CPU-time real-time factors (the machine is shared: CPU time is the one-core figure).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "coupling/ab_coupling.h"

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID,
                &ts); /* this thread: an idle BLAS pool spinning after set-up is not the loop */
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run(ab_ctx *ctx, ab_input_model *model, const char *label, double target, ab_coupling_integrator integ) {
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_sim_summary sum;
  ab_status st = ab_coupling_blade_build(ctx, model, NULL, 8, 0.0, 0.0, &bl);
  ab_coupling_opts o;
  ab_coupling_opts_default(&o);
  o.integrator = integ;
  if (st == AB_OK) st = ab_coupling_rotor_create(ctx, model, bl->red, &o, &rot);
  if (st == AB_OK) st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  const double c0 = cpu_seconds();
  if (st == AB_OK) st = ab_coupling_simulate(ctx, rot, 50, NULL, &sum);
  const double cpu = cpu_seconds() - c0;
  if (st != AB_OK) {
    char b[1024];
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
      ab_err_format(ab_ctx_error_get(ctx, i), b, sizeof b);
      fprintf(stderr, "%s\n", b);
    }
  } else {
    printf(
        "%-4s %-15s 50 revs, %d steps, %d inflow states: simulated %.3f s, wall %.3f s (RTF %.1f), CPU %.3f s (RTF "
        "%.1f), "
        "%.2f us/step; target RTF >= %.0f: %s; last rev CT %.7f tip flap %.6f m\n",
        ab_coupling_integrator_name(integ), label, sum.steps, ab_coupling_rotor_n_state(rot) - 2 * 8 * 4,
        sum.sim_seconds, sum.wall_seconds, sum.realtime_factor, cpu, sum.sim_seconds / cpu, 1e6 * cpu / sum.steps,
        target, sum.sim_seconds / cpu >= target ? "met" : "NOT met", sum.last.ct, sum.last.tip_w_mean);
  }
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  return st == AB_OK ? 0 : 1;
}

static int trim(ab_ctx *ctx, ab_input_model *model, double mu, double target) {
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_trim_opts to;
  ab_coupling_trim_result tr;
  ab_status st = ab_coupling_blade_build(ctx, model, NULL, 8, 0.0, 0.0, &bl);
  const double c0 = cpu_seconds();
  if (st == AB_OK) st = ab_coupling_rotor_create(ctx, model, bl->red, NULL, &rot);
  if (st == AB_OK) {
    ab_coupling_rotor_set_flight(rot, mu, 0.0);
    st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  }
  ab_coupling_trim_opts_default(&to);
  to.ct = 0.0065;
  if (st == AB_OK) st = ab_coupling_trim(ctx, rot, &to, &tr);
  const double cpu = cpu_seconds() - c0;
  printf("trim GHM CT 0.0065 mu %.2f (create + trim): %s, %d iterations, CPU %.3f s; target <= %.2f s: %s\n", mu,
         st == AB_OK ? "converged" : ab_status_name(st), st == AB_OK ? tr.iterations : 0, cpu, target,
         cpu <= target ? "met" : "NOT met");
  /* `linearize` about the trimmed state: the derivatives (20 periodic solves) and the linear model */
  if (st == AB_OK) {
    ab_coupling_derivs dv;
    ab_coupling_lti *L = NULL;
    const double c1 = cpu_seconds();
    st = ab_coupling_derivatives(ctx, rot, NULL, &dv);
    const double c2 = cpu_seconds();
    if (st == AB_OK) st = ab_coupling_lti_build(ctx, rot, NULL, &L);
    const double c3 = cpu_seconds(), lin = cpu + c3 - c1, lt = mu > 0.0 ? 2.0 : 0.5;
    printf(
        "linearize GHM mu %.2f: derivatives %.3f s, linear model %.3f s (%d states, %d azimuths); with the trim "
        "%.3f s; target <= %.1f s: %s\n",
        mu, c2 - c1, c3 - c2, L ? L->nx : 0, L ? L->samples : 0, lin, lt, lin <= lt && st == AB_OK ? "met" : "NOT met");
    ab_coupling_lti_destroy(&L);
  }
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  return st == AB_OK ? 0 : 1;
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  int bad = 0;
  ab_ctx_create(&ctx);
  if (ab_input_model_read(ctx, AB_EXAMPLES_DIR "/ghm.yaml", &model) != AB_OK) return 1;
  const ab_coupling_integrator integ[4] = {AB_COUPLING_ETD, AB_COUPLING_ETDRK4, AB_COUPLING_ABM4, AB_COUPLING_RK4};
  for (int k = 0; k < 4; k++) {
    model->aero.inflow = AB_INPUT_INFLOW_PETERS_HAQUANG;
    bad += run(ctx, model, "peters-haquang", 100.0, integ[k]);
    model->aero.inflow = AB_INPUT_INFLOW_PETERS_HE;
    model->aero.harmonics = 4;
    model->aero.polynomials = 4;
    bad += run(ctx, model, "peters-he M=4", 50.0, integ[k]);
  }
  model->aero.inflow = AB_INPUT_INFLOW_PETERS_HAQUANG;
  bad += trim(ctx, model, 0.0, 0.1);
  bad += trim(ctx, model, 0.3, 0.3);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return bad;
}
