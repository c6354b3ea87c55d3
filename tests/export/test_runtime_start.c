/* The runtime's start (export/ab_runtime.h): from the periodic steady state by default, so that a simulator sees
 * steady hub loads before its first input (issue 14: within 1 % of the periodic revolution's means; from rest the
 * GHM's start-up transient is tens of per cent), a trim call on the loaded export, and a free rotor speed that runs
 * as `simulate` runs it (the same loop from the same export: equal to 1e-9).
 * SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX declarations */
#include "ab_test_ctx.h"
// clang-format on

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "coupling/ab_coupling.h"
#include "export/ab_runtime.h"

#define GHM AB_EXAMPLES_DIR "/ghm.yaml"

/* The means of the hub loads (hub frame) over each of `revs` revolutions of rt from its current state. */
static int rev_means(ab_ctx *ctx, ab_coupling_runtime *rt, int revs, double (*mean)[6]) {
  const int N = ab_coupling_runtime_steps_per_rev(rt);
  ab_coupling_output o;
  for (int k = 0; k < revs; k++) {
    for (int d = 0; d < 6; d++) mean[k][d] = 0.0;
    for (int s = 0; s < N; s++) {
      if (ab_coupling_runtime_get(ctx, rt, &o) != AB_OK || ab_coupling_runtime_step(ctx, rt) != AB_OK) return 0;
      for (int d = 0; d < 6; d++) mean[k][d] += o.hub_fixed[d] / N;
    }
  }
  return 1;
}

/* the largest change of the revolution means from those of the periodic revolution, forces on the thrust T,
 * moments on T R */
static double drift(const double *m, const double *ref, double T, double R) {
  double e = 0.0;
  for (int d = 0; d < 6; d++) e = fmax(e, fabs(m[d] - ref[d]) / (d < 3 ? T : T * R));
  return e;
}

static void test_periodic_start(ab_ctx *ctx, const char *exp, double R) {
  ab_coupling_runtime *rt = NULL, *rest = NULL;
  ab_coupling_runtime_opts o;
  ab_coupling_runtime_opts_default(&o);
  AB_TEST_CHECK(o.start == AB_COUPLING_RUNTIME_START_PERIODIC, "the runtime starts periodic by default");
  ab_status st = ab_coupling_runtime_load(ctx, exp, NULL, &rt);
  AB_TEST_CHECK(st == AB_OK, "runtime load (periodic start): %s", ab_test_first_error(ctx));
  o.start = AB_COUPLING_RUNTIME_START_REST;
  if (st == AB_OK) st = ab_coupling_runtime_load(ctx, exp, &o, &rest);
  double m[5][6], mr[5][6];
  if (st == AB_OK && rev_means(ctx, rt, 5, m) && rev_means(ctx, rest, 5, mr)) {
    const double T = fabs(m[0][2]);
    double e = 0.0, er = 0.0;
    for (int k = 1; k < 5; k++) e = fmax(e, drift(m[k], m[0], T, R));
    for (int k = 0; k < 5; k++) er = fmax(er, drift(mr[k], m[0], T, R));
    printf(
        "periodic start: thrust %.1f N; revolution means over 5 revolutions within %.2e of the first; from rest "
        "the means differ by up to %.3f (thrust of the first revolution %.1f N)\n",
        T, e, er, mr[0][2]);
    AB_TEST_CHECK(e <= 0.01, "hub loads steady before the first input: %.2e <= 1 %% (issue 14)", e);
    AB_TEST_CHECK(er > 0.02, "from rest a start-up transient the periodic start avoids (%.3f > 2 %%)", er);
    ab_coupling_output out;
    st = ab_coupling_runtime_get(ctx, rt, &out);
    const double t5 = 5.0 * 2.0 * AB_PI / ab_coupling_runtime_omega(rt);
    AB_TEST_CHECK(st == AB_OK && fabs(out.time - t5) < 1e-9, "time counts from the start (%.9g s after 5 revolutions)",
                  out.time);
  } else {
    AB_TEST_CHECK(0, "runtime revolutions: %s", ab_test_first_error(ctx));
  }
  /* a trim call on the loaded export */
  if (st == AB_OK) st = ab_coupling_runtime_trim(ctx, rt, 0.0055);
  AB_TEST_CHECK(st == AB_OK, "runtime trim to CT 0.0055: %s", ab_test_first_error(ctx));
  if (st == AB_OK) {
    double mt[2][6];
    const double om = ab_coupling_runtime_omega(rt), rho = 1.225;
    const int ok = rev_means(ctx, rt, 2, mt);
    const double ct = mt[0][2] / (rho * AB_PI * R * R * pow(om * R, 2));
    printf("runtime trim: CT of the next revolution %.7f (target 0.0055); drift %.2e\n", ct,
           drift(mt[1], mt[0], fabs(mt[0][2]), R));
    /* the hub Z force's mean is the thrust (the trim's CT), the density the GHM model's */
    AB_TEST_CHECK(ok && fabs(ct - 0.0055) <= 1e-6, "trimmed CT %.7f within 1e-6 of the target", ct);
    AB_TEST_CHECK(ok && drift(mt[1], mt[0], fabs(mt[0][2]), R) <= 0.01, "steady after the trim");
  }
  ab_coupling_runtime_destroy(&rt);
  ab_coupling_runtime_destroy(&rest);
  ab_ctx_clear(ctx);
}

static const char *free_model =
    "name: hingeless rotor with free rotor speed\n"
    "rotor: {blades: 4, radius: 5.0, speed: 40.0, inertia: 40.0, speed_dof: free}\n"
    "blade:\n"
    "  root: {type: clamped, offset: 0.3}\n"
    "  elements: 10\n"
    "  sections:\n"
    "    columns: [r, mass, EI_flap, EI_lag, GJ, EA, chord, I_flap, I_lag]\n"
    "    rows: [[0.3, 10.0, 2.0e5, 2.0e6, 5.0e4, 1.0e9, 0.3, 0.002, 0.02],\n"
    "           [5.0, 10.0, 2.0e5, 2.0e6, 5.0e4, 1.0e9, 0.3, 0.002, 0.02]]\n"
    "aero:\n"
    "  stations: 30\n"
    "  linear: {cl_alpha: 5.7, cl0: 0.0, cd0: 0.01}\n"
    "  inflow: {model: uniform}\n"
    "structure: {damping: {model: modal, ratio: 0.02}}\n"
    "operating: {density: 1.225, sound_speed: 1e6, collective: 3.0, mu: 0.2, shaft_tilt: -8.0}\n"
    "simulation: {dpsi: 3.0}\n";

static void test_free_speed(ab_ctx *ctx) {
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_runtime *rt = NULL;
  FILE *f = fopen("rt_free.yaml", "w");
  if (f) {
    fputs(free_model, f);
    fclose(f);
  }
  ab_status st = ab_input_model_read(ctx, "rt_free.yaml", &model);
  ab_coupling_export_opts eo;
  ab_coupling_export_opts_default(&eo);
  eo.format = AB_COUPLING_EXPORT_MAT;
  if (st == AB_OK) st = ab_coupling_export_write(ctx, model, &eo, "rt_free.mat", NULL);
  ab_coupling_runtime_opts o;
  ab_coupling_runtime_opts_default(&o);
  o.start = AB_COUPLING_RUNTIME_START_REST;
  if (st == AB_OK) st = ab_coupling_runtime_load(ctx, "rt_free.mat", &o, &rt);
  AB_TEST_CHECK(st == AB_OK, "free-speed export and runtime: %s", ab_test_first_error(ctx));
  /* the loop as `simulate` builds it from the model */
  if (st == AB_OK) st = ab_coupling_blade_build(ctx, model, NULL, 0, 0.0, 0.0, &bl);
  if (st == AB_OK) st = ab_coupling_rotor_create(ctx, model, bl->red, NULL, &rot);
  if (st == AB_OK) st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  ab_coupling_output a, b;
  if (st == AB_OK) st = ab_coupling_rotor_get(ctx, rot, &a);
  if (st == AB_OK) st = ab_coupling_rotor_set_speed_free(ctx, rot, 1, 0.0);
  AB_TEST_CHECK(st == AB_OK, "the loop with a free speed: %s", ab_test_first_error(ctx));
  AB_TEST_CHECK(rt && ab_coupling_rotor_speed_free(ab_coupling_runtime_rotor(rt)),
                "the runtime of a free-speed export has a free speed");
  if (st == AB_OK && rt) {
    const int steps = 10 * ab_coupling_runtime_steps_per_rev(rt);
    for (int k = 0; k < steps && st == AB_OK; k++) {
      st = ab_coupling_runtime_step(ctx, rt);
      if (st == AB_OK) st = ab_coupling_rotor_step(ctx, rot);
    }
    if (st == AB_OK) st = ab_coupling_runtime_get(ctx, rt, &a);
    if (st == AB_OK) st = ab_coupling_rotor_get(ctx, rot, &b);
    AB_TEST_CHECK(st == AB_OK, "10 revolutions: %s", ab_test_first_error(ctx));
    if (st == AB_OK) {
      double e = fabs(a.omega - b.omega) / b.omega;
      for (int d = 0; d < 6; d++) e = fmax(e, fabs(a.hub_fixed[d] - b.hub_fixed[d]) / fabs(b.hub_fixed[2]));
      printf("free rotor speed: runtime %.9f rad/s, loop %.9f rad/s after 10 revolutions from %.1f (max rel %.2e)\n",
             a.omega, b.omega, ab_coupling_runtime_omega(rt), e);
      AB_TEST_CHECK(e <= 1e-9, "free-rotor runtime equals the free-rotor loop (%.2e <= 1e-9)", e);
      AB_TEST_CHECK(fabs(a.omega - 40.0) > 1e-3, "the rotor speed moved (%.6f rad/s)", a.omega);
    }
  }
  ab_coupling_runtime_destroy(&rt);
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  ab_ctx_clear(ctx);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  ab_ctx_create(&ctx);
  AB_TEST_CHECK(ab_input_model_read(ctx, GHM, &model) == AB_OK, "read %s: %s", GHM, ab_test_first_error(ctx));
  if (model) {
    ab_coupling_export_opts eo;
    ab_coupling_export_opts_default(&eo);
    eo.format = AB_COUPLING_EXPORT_JSON;
    AB_TEST_CHECK(ab_coupling_export_write(ctx, model, &eo, "rt_start_ghm.json", NULL) == AB_OK, "export: %s",
                  ab_test_first_error(ctx));
    test_periodic_start(ctx, "rt_start_ghm.json", model->rotor.radius);
  }
  test_free_speed(ctx);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
