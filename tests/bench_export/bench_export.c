/* Benchmark: one runtime step of the examples/ghm.yaml export (4 blades, 8 modes, 20 stations, Peters-HaQuang;
 * issue 7 target: under 15 us on one core). The export is written to a temporary JSON file and loaded with
 * ab_coupling_runtime_load; each case is stepped as a simulator would and timed in CPU time per step (the one-core
 * figure: the machine is shared), best of 5 runs of STEPS steps, with the wall time of that run:
 *   const        constant controls: step
 *   set          set_controls + set_hub every step, then step (input_history KEEP, the default)
 *   set_refresh  the same with input_history REFRESH (newest derivative re-evaluated at the new input)
 *   set_restart  the same with input_history RESTART (every set restarts ABM4 with an RK4 step: the old behaviour)
 *   frame        set_controls + set_hub + step + get (hub loads): a simulator frame, KEEP
 *   frame_sgs    set_controls + set_hub + get + step: the frame in the other order, REFRESH (get's evaluation
 *                serves the refresh)
 *   get          get after step (cached evaluation) and get after a set (one evaluation), per call
 *   speed        the rotor speed governed (a degree of freedom) against the fixed-speed step
 * Usage: bench_export [STEPS [CASE]] (default 20000 steps, all cases). Instructions per step: run one case under
 * callgrind at two step counts and difference the totals (the load cancels):
 *   valgrind --tool=callgrind --callgrind-out-file=/dev/null bench_export 1000 set 2>&1 | grep refs
 *   valgrind --tool=callgrind --callgrind-out-file=/dev/null bench_export 3000 set 2>&1 | grep refs
 *   -> (I refs(3000) - I refs(1000)) / 2000 / (the 5 repetitions) instructions per step.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "export/ab_runtime.h"

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum { C_CONST, C_SET, C_SET_REFRESH, C_SET_RESTART, C_FRAME, C_FRAME_SGS, C_GET, C_N };
static const char *const case_name[C_N] = {"const", "set", "set_refresh", "set_restart", "frame", "frame_sgs", "get"};
static const char *const case_what[C_N] = {"constant controls: step",
                                           "set_controls + set_hub every step, then step (KEEP)",
                                           "set_controls + set_hub every step, then step (REFRESH)",
                                           "set_controls + set_hub every step, then step (RESTART)",
                                           "frame set + step + get (KEEP)",
                                           "frame set + get + step (REFRESH)",
                                           "get after step (cached)"};

/* one timed run of a case: CPU and wall seconds per step */
static int run_case(ab_ctx *ctx, ab_coupling_runtime *rt, int c, long steps, double *cpu, double *wall, double *cpu2,
                    double *sink) {
  ab_coupling_controls c0, cc;
  ab_coupling_hub h;
  ab_coupling_output out;
  memset(&h, 0, sizeof h);
  ab_coupling_runtime_get_controls(rt, &c0);
  cc = c0;
  *cpu2 = 0.0;
  const double w0 = clock_s(CLOCK_MONOTONIC), t0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  for (long s = 0; s < steps; s++) {
    if (c != C_CONST && c != C_GET) {
      /* a pilot's input and a hub pitch rate, new every frame */
      const double x = 1e-3 * (double)(s % 64);
      cc.collective = c0.collective + 0.5 * x * (3.14159265358979 / 180.0);
      h.rate[1] = 0.01 * x;
      ab_coupling_runtime_set_controls(rt, &cc);
      ab_coupling_runtime_set_hub(rt, &h);
    }
    if (c == C_FRAME_SGS) {
      if (ab_coupling_runtime_get(ctx, rt, &out) != AB_OK) return 0;
      *sink += out.hub_fixed[2];
    }
    if (ab_coupling_runtime_step(ctx, rt) != AB_OK) return 0;
    if (c == C_FRAME || c == C_GET) {
      if (ab_coupling_runtime_get(ctx, rt, &out) != AB_OK) return 0;
      *sink += out.hub_fixed[2];
    }
  }
  const double t1 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  *cpu = (t1 - t0) / (double)steps;
  *wall = (clock_s(CLOCK_MONOTONIC) - w0) / (double)steps;
  if (c == C_GET) {
    /* get alone: cached (repeated after the last step) and after a set (one evaluation each) */
    const long n = steps / 10 > 0 ? steps / 10 : 1;
    const double g0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    for (long s = 0; s < n; s++) {
      if (ab_coupling_runtime_get(ctx, rt, &out) != AB_OK) return 0;
      *sink += out.hub_fixed[2];
    }
    const double g1 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    for (long s = 0; s < n; s++) {
      ab_coupling_runtime_set_controls(rt, &c0);
      if (ab_coupling_runtime_get(ctx, rt, &out) != AB_OK) return 0;
      *sink += out.hub_fixed[2];
    }
    const double g2 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    *cpu = (g1 - g0) / (double)n;
    *cpu2 = (g2 - g1) / (double)n;
  }
  ab_coupling_runtime_set_controls(rt, &c0);
  ab_coupling_runtime_set_hub(rt, NULL);
  return 1;
}

int main(int argc, char **argv) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  ab_coupling_runtime *rt[3] = {NULL, NULL, NULL}; /* KEEP, REFRESH, RESTART */
  ab_coupling_export_opts eo;
  char path[] = "/tmp/bench_export_XXXXXX";
  const long steps = argc > 1 ? atol(argv[1]) : 20000;
  const char *only = argc > 2 ? argv[2] : NULL;
  int rc = 1;
  double sink = 0.0;
  ab_ctx_create(&ctx);
  ab_coupling_export_opts_default(&eo);
  eo.format = AB_COUPLING_EXPORT_JSON;
  int fd = mkstemp(path);
  if (fd < 0 || steps < 10) goto done;
  close(fd);
  if (ab_input_model_read(ctx, AB_EXAMPLES_DIR "/ghm.yaml", &model) != AB_OK) goto done;
  if (ab_coupling_export_write(ctx, model, &eo, path, NULL) != AB_OK) goto done;
  for (int p = 0; p < 3; p++) {
    ab_coupling_runtime_opts ro;
    ab_coupling_runtime_opts_default(&ro);
    ro.input_history =
        p == 0 ? AB_COUPLING_INPUT_KEEP : (p == 1 ? AB_COUPLING_INPUT_REFRESH : AB_COUPLING_INPUT_RESTART);
    if (ab_coupling_runtime_load(ctx, path, &ro, &rt[p]) != AB_OK) goto done;
  }
  printf(
      "runtime per step, ghm export (4 blades, 8 modes, 20 stations, peters-haquang, %s), CPU time best of 5 x %ld "
      "steps (wall of that run):\n",
      ab_coupling_integrator_name(ab_coupling_rotor_integrator(ab_coupling_runtime_rotor(rt[0]))), steps);
  double best_const = INFINITY, best_frame = INFINITY;
  for (int c = 0; c < C_N; c++) {
    if (only && strcmp(only, case_name[c]) != 0) continue;
    ab_coupling_runtime *r = rt[c == C_SET_REFRESH || c == C_FRAME_SGS ? 1 : (c == C_SET_RESTART ? 2 : 0)];
    double best = INFINITY, best_wall = 0.0, best2 = INFINITY;
    for (int rep = 0; rep < 5; rep++) {
      double cpu, wall, cpu2;
      if (!run_case(ctx, r, c, steps, &cpu, &wall, &cpu2, &sink)) goto done;
      if (cpu < best) best = cpu, best_wall = wall;
      if (cpu2 < best2) best2 = cpu2;
    }
    if (c == C_GET)
      printf("  %-12s %-56s %6.2f us per call; get after a set (one evaluation) %.2f us\n", case_name[c], case_what[c],
             1e6 * best, 1e6 * best2);
    else
      printf("  %-12s %-56s %6.2f us CPU (wall %.2f us)\n", case_name[c], case_what[c], 1e6 * best, 1e6 * best_wall);
    if (c == C_CONST) best_const = best;
    if (c == C_FRAME) best_frame = best;
  }
  if (!only) {
    printf("targets: step <= 8 us at constant controls (%s), <= 10 us with new controls every step (%s)  [%g]\n",
           1e6 * best_const <= 8.0 ? "met" : "NOT met", 1e6 * best_frame <= 10.0 ? "met" : "NOT met",
           sink != 0.0 ? 1.0 : 0.0);
    /* host frames: advance(1/f) with set_controls every frame, then get */
    const double hz[3] = {60.0, 100.0, 1000.0};
    for (int k = 0; k < 3; k++) {
      ab_coupling_runtime *r = rt[0];
      ab_coupling_output o;
      ab_coupling_controls c;
      ab_coupling_runtime_get_controls(r, &c);
      if (ab_coupling_runtime_reset(ctx, r, 0.0, 1) != AB_OK) goto done;
      const long frames = (long)(steps * ab_coupling_runtime_dt(r) * hz[k]) + 1;
      const double c0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
      for (long f = 0; f < frames; f++) {
        c.collective += 1e-7;
        ab_coupling_runtime_set_controls(r, &c);
        if (ab_coupling_runtime_advance(ctx, r, 1.0 / hz[k]) != AB_OK || ab_coupling_runtime_get(ctx, r, &o) != AB_OK)
          goto done;
        sink += o.hub_fixed[2];
      }
      const double cpu = clock_s(CLOCK_THREAD_CPUTIME_ID) - c0, sim = frames / hz[k];
      printf(
          "  advance at %4g Hz: %ld frames (set_controls + advance + get), %.2f us per frame, %.2f us per "
          "sub-step of %.3f ms, real-time factor %.0f\n",
          hz[k], frames, 1e6 * cpu / frames, 1e6 * cpu / (sim / ab_coupling_runtime_dt(r)),
          1e3 * ab_coupling_runtime_dt(r), sim / cpu);
    }
  }
  if (!only || strcmp(only, "speed") == 0) {
    /* the rotor speed as a degree of freedom (governed, the GHM's drive-train inertia assumed 2000 kg m^2): its step
     * against the fixed-speed step, with the default integrator (ETD-AB4; ETDRK4 with the speed free) and with
     * ETDRK4 for both (the speed dof's own cost) */
    ab_coupling_runtime *rg = NULL, *r4 = NULL, *re = NULL;
    model->rotor.speed_dof = AB_INPUT_SPEED_GOVERNED;
    model->rotor.inertia = 2000.0;
    model->rotor.gov_gain = 2.0e4;
    model->rotor.gov_integral = 1.0e4;
    model->rotor.gov_torque_max = 1.0e5;
    ab_coupling_runtime_opts ro;
    ab_coupling_runtime_opts_default(&ro);
    if (ab_coupling_export_write(ctx, model, &eo, path, NULL) != AB_OK || ab_coupling_runtime_load(ctx, path, &ro, &rg))
      goto done;
    /* the same with ETD-AB4 asked for (stable when the drive train's inertia is not small against the blades') */
    ro.integrator = AB_COUPLING_ETD;
    if (ab_coupling_runtime_load(ctx, path, &ro, &re) != AB_OK) {
      ab_coupling_runtime_destroy(&rg);
      goto done;
    }
    ro.integrator = AB_COUPLING_ETDRK4;
    model->rotor.speed_dof = AB_INPUT_SPEED_FIXED;
    if (ab_coupling_export_write(ctx, model, &eo, path, NULL) != AB_OK ||
        ab_coupling_runtime_load(ctx, path, &ro, &r4) != AB_OK) {
      ab_coupling_runtime_destroy(&rg);
      goto done;
    }
    double t[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    ab_coupling_runtime *rr[4] = {rt[0], r4, rg, re};
    for (int k = 0; k < 4; k++)
      for (int rep = 0; rep < 5; rep++) {
        double cpu, wall, cpu2;
        if (!run_case(ctx, rr[k], C_CONST, steps, &cpu, &wall, &cpu2, &sink)) {
          ab_coupling_runtime_destroy(&rg);
          ab_coupling_runtime_destroy(&r4);
          ab_coupling_runtime_destroy(&re);
          goto done;
        }
        t[k] = fmin(t[k], cpu);
      }
    printf(
        "  rotor speed free (governed, %s): %.2f us per step; fixed speed %.2f us (%s), %.2f us (etdrk4): %.2f x "
        "the fixed-speed step, %.2f x at the same integrator; target within 10 %% of the fixed-speed step: %s\n",
        ab_coupling_integrator_name(ab_coupling_rotor_integrator(ab_coupling_runtime_rotor(rg))), 1e6 * t[2],
        1e6 * t[0], ab_coupling_integrator_name(ab_coupling_rotor_integrator(ab_coupling_runtime_rotor(rt[0]))),
        1e6 * t[1], t[2] / t[0], t[2] / t[1], t[2] <= 1.1 * t[0] ? "met" : "NOT met");
    ab_coupling_output go;
    const int ok_e = ab_coupling_runtime_get(ctx, re, &go) == AB_OK && isfinite(go.omega);
    printf(
        "  rotor speed governed with etd asked for: %.2f us per step, %.2f x the fixed-speed step (%s; speed %.4f "
        "rad/s "
        "after the runs)\n",
        1e6 * t[3], t[3] / t[0], t[3] <= 1.1 * t[0] ? "within 10 %" : "NOT within 10 %", ok_e ? go.omega : NAN);
    ab_coupling_runtime_destroy(&rg);
    ab_coupling_runtime_destroy(&r4);
    ab_coupling_runtime_destroy(&re);
  }
  rc = 0;
done:
  if (rc) {
    char b[1024];
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
      ab_err_format(ab_ctx_error_get(ctx, i), b, sizeof b);
      fprintf(stderr, "%s\n", b);
    }
  }
  if (fd >= 0) remove(path);
  for (int p = 0; p < 3; p++) ab_coupling_runtime_destroy(&rt[p]);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return rc;
}
