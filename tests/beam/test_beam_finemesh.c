/* Fine meshes keep their digits (issue 15): the uniform rotating Bir beam with 10,000 Timoshenko elements gives the
 * 1,000-element frequencies to 1e-6 and passes the structural check, through the factored stiffness
 * (ab_beam_Ke_factored, fem/factored.c) and the refined shift-invert solves (ab_modal_sym_create_beam).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include "ab_test.h"
#include "beam_fixture.h"

#define NM 4

/* Bir beam (Bir 2009, AIAA 2009-1035; the reference README): L 31.623 m, m 100 kg/m, EI_flap 1e8, EI_lag 1e9 N m^2,
 * EA 1e10 N, GJ 1e5 N m^2, I_flap = I_lag = 0.01 kg m (BModes wright_uniform.bmi), clamped at the rotor centre,
 * Omega 6 rad/s (lambda = 6). */
static void bir_beam(bf_model *f, int nel) {
  bf_uniform(f, 0.0, 31.623, 100.0, 1e8, 1e9, 1e5, 1e10, 0.01, 0.01, nel);
  f->m.rotor.omega = 6.0;
}

/* First NM frequencies (rad/s), after the structural check at rest; refine_above < 0: the assembled Ke only. */
static int freqs(ab_ctx *ctx, int nel, double refine_above, double om[NM], int *n_refine, ab_status *check) {
  bf_model f;
  ab_beam_opts o;
  ab_modal_opts mo;
  ab_beam *b = NULL;
  ab_modal_sym *s = NULL;
  ab_modal_result *res = NULL;
  int rc = 1;
  bir_beam(&f, nel);
  ab_beam_opts_default(&o);
  ab_modal_opts_default(&mo);
  mo.n_modes = NM;
  if (refine_above >= 0)
    mo.refine_above = refine_above;
  else
    mo.refine_above = 1e300;
  if (ab_beam_create(ctx, &f.m, &o, &b) != AB_OK) goto done;
  *check = ab_modal_structural_check(ctx, &f.m, b, &mo, 1.0);
  if (ab_modal_sym_create_beam(ctx, b, &mo, &s) == AB_OK &&
      ab_modal_result_create(ctx, ab_beam_n_dof(b), NM, &res) == AB_OK &&
      ab_modal_sym_solve(ctx, s, 1.0, f.m.rotor.omega, res) == AB_OK &&
      ab_modal_classify(ctx, res, ab_beam_M(b), ab_beam_dof_kind(b)) == AB_OK) {
    for (int k = 0; k < NM; k++) om[k] = res->omega[k];
    *n_refine = res->stats.n_refine;
    rc = 0;
  }
done:
  if (rc)
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
  ab_modal_result_destroy(&res);
  ab_modal_sym_destroy(&s);
  ab_beam_destroy(&b);
  return rc;
}

/* The articulated example (examples/articulated.yaml: hinged, pitch spring, no hinge springs) at rest: two rigid
 * modes (K singular), so the refined solve must not stay at sigma = 0, where the assembled factor of a fine mesh
 * exists by round-off (staying there puts 2F 2 % off at 3,000 elements). Elastic modes at 3,000 elements against 300
 * (shear-rigid bending, O(h^4): 300 elements converged to ~1e-10); the rigid modes reported as zero (warnings, no
 * error). */
static void hinged_at_rest(ab_ctx *ctx) {
  const int nels[2] = {300, 3000};
  double om[2][NM];
  int nwarn[2] = {0, 0};
  ab_input_model *m = NULL;
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_input_model_read(ctx, AB_EXAMPLES_DIR "/articulated.yaml", &m) == AB_OK, "articulated.yaml read");
  if (!m) return;
  m->rotor.omega = 0.0;
  for (int i = 0; i < 2; i++) {
    ab_beam_opts o;
    ab_modal_opts mo;
    ab_beam *b = NULL;
    ab_modal_sym *s = NULL;
    ab_modal_result *res = NULL;
    ab_beam_opts_default(&o);
    o.n_elements = nels[i];
    ab_modal_opts_default(&mo);
    mo.n_modes = NM;
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_beam_create(ctx, m, &o, &b) == AB_OK && ab_modal_sym_create_beam(ctx, b, &mo, &s) == AB_OK &&
                      ab_modal_result_create(ctx, ab_beam_n_dof(b), NM, &res) == AB_OK &&
                      ab_modal_sym_solve(ctx, s, 1.0, 0.0, res) == AB_OK &&
                      ab_modal_classify(ctx, res, ab_beam_M(b), ab_beam_dof_kind(b)) == AB_OK &&
                      ab_modal_zero_modes(ctx, m, b, res, 1.0, 0.0) == AB_OK,
                  "articulated at rest, %d elements: solved and checked", nels[i]);
    for (int k = 0; k < NM; k++) om[i][k] = res ? res->omega[k] : NAN;
    nwarn[i] = ab_ctx_warning_count(ctx);
    ab_modal_result_destroy(&res);
    ab_modal_sym_destroy(&s);
    ab_beam_destroy(&b);
  }
  printf("articulated blade at rest, rad/s: 300 el. %.3e %.3e %.10f %.10f, 3,000 el. %.3e %.3e %.10f %.10f\n", om[0][0],
         om[0][1], om[0][2], om[0][3], om[1][0], om[1][1], om[1][2], om[1][3]);
  AB_TEST_CHECK(nwarn[0] == 2 && nwarn[1] == 2, "two rigid modes reported as zero (%d, %d warnings)", nwarn[0],
                nwarn[1]);
  for (int k = 2; k < NM; k++)
    AB_TEST_REL(om[1][k], om[0][k], 1e-6, "articulated at rest: 3,000 vs 300 elements, elastic mode"); /* issue 15 */
  ab_input_model_destroy(&m);
  ab_ctx_clear(ctx);
}

/* The same through the program (`aeroblade modes` on BModes's wright_uniform.bmi, the same beam): exit 0, no
 * singular verdict, 1F equal to the library's 1,000-element value om1 to 1e-6. */
static void through_cli(double om1) {
  char cmd[2048], buf[65536];
  const char *p;
  size_t n;
  int rc;
  FILE *f;
  snprintf(cmd, sizeof cmd,
           "'%s' modes '%s/bmodes/wright_uniform.bmi' --elements 10000 --rpm 57.29577951308232 --modes 2 --json "
           ">finemesh_cli.json 2>finemesh_cli.err",
           AB_CLI, AB_REFERENCE_DIR);
  rc = system(cmd);
  AB_TEST_CHECK(rc == 0, "aeroblade modes, 10,000 elements: exit 0 (got %d)", rc);
  f = fopen("finemesh_cli.json", "r");
  n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  if (f) fclose(f);
  buf[n] = '\0';
  p = strstr(buf, "\"omega\":");
  AB_TEST_CHECK(p != NULL, "aeroblade modes --json: an omega");
  if (p) AB_TEST_REL(strtod(p + 8, NULL), om1, 1e-6, "aeroblade modes, 10,000 elements: 1F vs 1,000 (library)");
}

int main(void) {
  ab_ctx *ctx = NULL;
  double f1[NM], f10[NM], fa[NM], worst = 0;
  int r1 = 0, r10 = 0, ra = 0;
  ab_status c1 = AB_E_INTERNAL, c10 = AB_E_INTERNAL, ca = AB_E_INTERNAL;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  AB_TEST_CHECK(freqs(ctx, 1000, 0, f1, &r1, &c1) == 0, "1,000 elements solve");
  AB_TEST_CHECK(freqs(ctx, 10000, 0, f10, &r10, &c10) == 0, "10,000 elements solve");
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(freqs(ctx, 10000, -1, fa, &ra, &ca) == 0, "10,000 elements, assembled Ke only, solve");
  ab_ctx_clear(ctx);
  printf("Bir beam, lambda 6: mode  1,000 el.  10,000 el.  rel diff   10,000 el. assembled Ke only\n");
  for (int k = 0; k < NM; k++) {
    printf("  %d  %.10f  %.10f  %+.2e  %.10f (%+.2e)\n", k + 1, f1[k], f10[k], f10[k] / f1[k] - 1, fa[k],
           fa[k] / f1[k] - 1);
    worst = fmax(worst, fabs(f10[k] / f1[k] - 1));
  }
  printf("  conjugate-gradient steps: %d (1,000 el.), %d (10,000 el.)\n", r1, r10);
  /* issue 15 acceptance: 10,000 elements give the 1,000-element frequencies to 1e-6 (measured 1e-11 on 1F,
     1.1e-10 worst) */
  AB_TEST_CHECK(worst <= 1e-6, "10,000 vs 1,000 elements: worst %.2e <= 1e-6", worst);
  AB_TEST_CHECK(r1 > 0 && r10 > 0, "both solves refined on the factored Ke");
  /* no round-off "singular" verdict at rest (the assembled Ke alone put 1F at round-off level there) */
  AB_TEST_CHECK(c1 == AB_OK && c10 == AB_OK, "structural check passes (%s, %s)", ab_status_name(c1),
                ab_status_name(c10));
  /* Wright et al. 1982 (Bir 2009 Table 3a), lambda 6: 1F 7.360 rad/s, printed to 4 digits */
  AB_TEST_REL(f10[0], 7.360, 1e-4, "10,000 elements, 1F vs Wright 1982");
  /* what the refinement removes: the assembled Ke alone is off by far more than 1e-6 here (measured 1e-2 .. 1) */
  printf("  assembled Ke only: structural check %s\n", ab_status_name(ca));
  AB_TEST_CHECK(ca != AB_OK || fabs(fa[0] / f1[0] - 1) > 1e-5, "the assembled Ke alone loses the digits (%.2e)",
                fabs(fa[0] / f1[0] - 1));
  through_cli(f1[0]);
  hinged_at_rest(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
