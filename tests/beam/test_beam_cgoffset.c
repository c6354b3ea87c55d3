/* The two element families on a chordwise centre-of-mass offset in rotation (issue 15): the Timoshenko element and
 * the flap-lag-torsion element give one answer, both converging to it under mesh refinement. Their centrifugal
 * c.g.-offset couplings come from one energy expression (the centrifugal potential with the Hodges-Dowell rotation
 * sequence to second order, beam/timoshenko.c ab_beam_rigid_inertia and beam/flt.c; docs/theory.md).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include "ab_test.h"
#include "beam_fixture.h"

#define NM 8

static const char *elname(ab_beam_element el) { return el == AB_BEAM_FLT ? "flt" : "timoshenko"; }

/* First NM frequencies (Hz) of model m with nel elements (0: the model's mesh). Returns 0 on success. */
static int freqs(ab_ctx *ctx, const ab_input_model *m, ab_beam_element el, int nel, double f[NM]) {
  ab_beam_opts o;
  ab_beam *b = NULL;
  ab_modal_result *res = NULL;
  int rc = 1;
  ab_beam_opts_default(&o);
  o.element = el;
  o.n_elements = nel;
  if (ab_beam_create(ctx, m, &o, &b) == AB_OK && (res = bf_modes(ctx, b, m->rotor.omega, NM)) != NULL) {
    for (int k = 0; k < NM; k++) f[k] = res->omega[k] / (2 * AB_PI);
    rc = 0;
  } else
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
  ab_modal_result_destroy(&res);
  ab_beam_destroy(&b);
  return rc;
}

/* The uniform c.g.-offset blade at 25, 50, 100, 200 elements with both elements. */
static void uniform_cg_blade(ab_ctx *ctx) {
  static const int nels[4] = {25, 50, 100, 200};
  const ab_beam_element els[2] = {AB_BEAM_TIMOSHENKO, AB_BEAM_FLT};
  double f[2][4][NM], worst100 = 0, worstx = 0;
  bf_model bm;
  bf_test01_midspan(&bm, 100);
  for (int e = 0; e < 2; e++)
    for (int i = 0; i < 4; i++)
      AB_TEST_CHECK(freqs(ctx, &bm.m, els[e], nels[i], f[e][i]) == 0, "%s, %d elements: modes", elname(els[e]),
                    nels[i]);
  printf(
      "c.g.-offset blade (Test01 mid-span section, cg 0.164 m, 60 rpm), Hz:\n"
      "  mode  timoshenko 100   flt 100     rel diff   timoshenko extrap.  flt 200    rel diff\n");
  for (int k = 0; k < NM; k++) {
    /* Timoshenko: torsion linear in x, eigenvalue error O(h^2) (order checked below): Richardson 100/200 */
    double tx = f[0][3][k] + (f[0][3][k] - f[0][2][k]) / 3.0, d100 = f[0][2][k] / f[1][2][k] - 1,
           dx = tx / f[1][3][k] - 1;
    printf("  %4d  %13.7f  %11.7f  %+.2e  %17.7f  %11.7f  %+.2e\n", k + 1, f[0][2][k], f[1][2][k], d100, tx, f[1][3][k],
           dx);
    worst100 = fmax(worst100, fabs(d100));
    worstx = fmax(worstx, fabs(dx));
  }
  printf("  worst at 100 elements %.2e (acceptance 1e-3), converged %.2e\n", worst100, worstx);
  /* issue 15 acceptance: both elements within 1e-3 of each other at 100 elements */
  AB_TEST_CHECK(worst100 <= 1e-3, "c.g.-offset blade, 100 elements: timoshenko vs flt %.2e <= 1e-3", worst100);
  /* what is left is discretisation: the converged values agree to the round-off that the extrapolation amplifies
     (a 200-element blade carries ~1e-8, beam/README.md; measured 1.1e-7 on 1L, 1e-9 on the coupled modes) */
  AB_TEST_CHECK(worstx <= 1e-6, "c.g.-offset blade, converged: timoshenko (extrapolated) vs flt 200 %.2e <= 1e-6",
                worstx);
  /* observed order of the changes 25 -> 50 -> 100 where the second is well above round-off (2e-8 relative):
     Timoshenko O(h^2) (linear torsion field), flt O(h^4) (Hermite bending, quadratic torsion; Strang & Fix,
     "An Analysis of the Finite Element Method", sec 6.3) */
  for (int e = 0; e < 2; e++) {
    double pmin = 1e9;
    int nused = 0;
    for (int k = 0; k < NM; k++) {
      double d1 = fabs(f[e][0][k] - f[e][1][k]), d2 = fabs(f[e][1][k] - f[e][2][k]);
      if (d2 > 2e-8 * f[e][2][k]) pmin = fmin(pmin, log2(d1 / d2)), nused++;
    }
    printf("  %s: lowest observed order %.2f (%d modes above round-off)\n", elname(els[e]), pmin, nused);
    AB_TEST_CHECK(nused >= 3 && pmin >= (e ? 3.5 : 1.8), "%s: observed order %.2f >= %.1f over %d modes",
                  elname(els[e]), pmin, e ? 3.5 : 1.8, nused);
  }
}

/* BModes CertTest01 (non-uniform, twisted, c.g., shear- and tension-centre offsets) on a fine mesh. */
static void certtest01(ab_ctx *ctx) {
  ab_input_model *m = NULL;
  double ft[NM], ff[NM], worst = 0;
  if (ab_input_model_read(ctx, AB_REFERENCE_DIR "/bmodes/Test01_nonunif_blade.bmi", &m) != AB_OK)
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
  AB_TEST_CHECK(m != NULL, "Test01 read");
  if (!m) return;
  AB_TEST_CHECK(freqs(ctx, m, AB_BEAM_TIMOSHENKO, 120, ft) == 0, "Test01 timoshenko 120 elements");
  AB_TEST_CHECK(freqs(ctx, m, AB_BEAM_FLT, 120, ff) == 0, "Test01 flt 120 elements");
  printf("BModes Test01, 120 elements, Hz: timoshenko / flt\n");
  for (int k = 0; k < NM; k++) {
    printf("  %d  %.6f  %.6f  %+.2e\n", k + 1, ft[k], ff[k], ft[k] / ff[k] - 1);
    worst = fmax(worst, fabs(ft[k] / ff[k] - 1));
  }
  printf("  worst %.2e (acceptance 1e-3)\n", worst);
  AB_TEST_CHECK(worst <= 1e-3, "Test01, 120 elements: timoshenko vs flt %.2e <= 1e-3 (issue 15)", worst);
  ab_input_model_destroy(&m);
}

int main(void) {
  ab_ctx *ctx = NULL;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  uniform_cg_blade(ctx);
  certtest01(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
