/* One blade, one answer (issue 15): a section described from two reference axes gives one set of frequencies, with
 * either element family.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include "ab_test.h"
#include "beam_fixture.h"

static void set2(bf_model *f, int c, double v) {
  const double x[2] = {v, v};
  bf_col(f, c, x);
}

/* Lowest n frequencies (rad/s) at the model's speed, dense. Returns 0 on success. */
static int freqs(ab_ctx *ctx, const bf_model *f, ab_beam_element el, int n, double *om) {
  ab_beam_opts o;
  ab_beam *b = NULL;
  double *w;
  int info;
  ab_beam_opts_default(&o);
  o.element = el;
  if (ab_beam_create(ctx, &f->m, &o, &b) != AB_OK) {
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
    return -1;
  }
  w = malloc(sizeof(double) * (size_t)ab_beam_n_dof(b));
  info = bf_dense(b, f->m.rotor.omega, w, NULL);
  for (int i = 0; i < n; i++) om[i] = sqrt(w[i]);
  free(w);
  ab_beam_destroy(&b);
  return info;
}

static const char *elname(ab_beam_element el) { return el == AB_BEAM_FLT ? "flt" : "timoshenko"; }

/* The same physical section seen from its shear centre (A) and from an axis d behind it (B): every offset
 * (c.g., tension centre, shear centre, aerodynamic centre) d larger, I_lag about the new axis by the parallel-axis
 * rule (I_lag is about the reference axis, docs/input-format.md), I_flap unchanged (the shift lies along the chord,
 * inertia twist = twist). The physical blade is the same, so the frequencies must be (issue 15 acceptance 1e-6;
 * both descriptions assemble the same matrices up to round-off, measured ~1e-9). */
static void refaxis_invariance(ab_ctx *ctx, double precone) {
  const ab_beam_element els[2] = {AB_BEAM_TIMOSHENKO, AB_BEAM_FLT};
  const double g = -0.164, t = 0.05, ac = 0.2, d = 0.3, m = 138.123, IA = 28.387;
  for (int e = 0; e < 2; e++) {
    bf_model a, b;
    double fa[10], fb[10], worst = 0;
    bf_test01_midspan(&a, 40);
    bf_test01_midspan(&b, 40);
    a.m.rotor.precone = b.m.rotor.precone = precone;
    set2(&a, AB_INPUT_COL_TC_OFFSET, t);
    set2(&a, AB_INPUT_COL_AC_OFFSET, ac);
    set2(&a, AB_INPUT_COL_KA2, 0.01);
    set2(&b, AB_INPUT_COL_KA2, 0.01);
    set2(&b, AB_INPUT_COL_CG_OFFSET, g + d);
    set2(&b, AB_INPUT_COL_TC_OFFSET, t + d);
    set2(&b, AB_INPUT_COL_AC_OFFSET, ac + d);
    set2(&b, AB_INPUT_COL_SC_OFFSET, d);
    set2(&b, AB_INPUT_COL_I_LAG, IA + m * ((g + d) * (g + d) - g * g));
    AB_TEST_CHECK(freqs(ctx, &a, els[e], 10, fa) == 0, "%s: axis A solves", elname(els[e]));
    AB_TEST_CHECK(freqs(ctx, &b, els[e], 10, fb) == 0, "%s: axis B solves", elname(els[e]));
    for (int k = 0; k < 10; k++) worst = fmax(worst, fabs(fb[k] / fa[k] - 1));
    printf(
        "%s, precone %g deg: reference axis at the shear centre vs %g m behind it, first 10 modes: worst "
        "relative difference %.2e (1F %.6f / %.6f rad/s)\n",
        elname(els[e]), precone / AB_DEG, d, worst, fa[1], fb[1]);
    AB_TEST_CHECK(worst <= 1e-6, "%s, precone %g deg: reference-axis invariance %.2e <= 1e-6 (issue 15)",
                  elname(els[e]), precone / AB_DEG, worst);
  }
}

int main(void) {
  ab_ctx *ctx = NULL;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  refaxis_invariance(ctx, 0.0);
  refaxis_invariance(ctx, 2.5 * AB_DEG);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
