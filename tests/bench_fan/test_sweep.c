/* Sweep fast path (reduced basis) against a full ARPACK solve at every point, on the BO-105 example at the issue's
 * benchmark size (50 elements, 300 DOF, 12 tracked + 4 matching modes): a rotor-speed sweep (fan) and a
 * stiffness-factor sweep (H study), each point cross-checked; the residual bound; the number of full solves;
 * no allocation per sweep step. Prints "N passed, N failed". */
#include "ab_test.h"

#include <math.h>

#include "beam/ab_beam.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

#define NP_MAX 100

typedef struct fixture {
  ab_input_model *model;
  ab_beam *beam;
  ab_modal_opts mo;
  ab_modal_sweep_opts so;
} fixture;

static ab_status run_sweep(ab_ctx *ctx, fixture *f, int np, const double *H, const double *Om, int fast,
                           ab_modal_sweep **sw, long *allocs) {
  ab_status st = AB_OK;
  ab_modal_sym *sym = NULL;
  ab_modal_sweep_opts so = f->so;
  long a0;
  so.fast = fast;
  AB_TRY(ab_modal_sym_create(ctx, ab_beam_M(f->beam), ab_beam_Ke(f->beam), ab_beam_Komega(f->beam), &f->mo, &sym));
  a0 = ab_ctx_alloc_count(ctx);
  AB_TRY(ab_modal_sweep_run(ctx, sym, ab_beam_M(f->beam), ab_beam_dof_kind(f->beam), np, H, Om, &so, sw));
  if (allocs) *allocs = ab_ctx_alloc_count(ctx) - a0;
cleanup:
  ab_modal_sym_destroy(&sym);
  return st;
}

/* fast vs full at every point of one sweep */
static void compare(ab_ctx *ctx, fixture *f, int np, const double *H, const double *Om, const char *what) {
  ab_modal_sweep *fast = NULL, *full = NULL;
  double worst = 0, wmac = 0;
  int same_kind = 1;
  if (run_sweep(ctx, f, np, H, Om, 1, &fast, NULL) != AB_OK || run_sweep(ctx, f, np, H, Om, 0, &full, NULL) != AB_OK) {
    AB_TEST_CHECK(0, "%s: sweeps ran", what);
    goto done;
  }
  for (int i = 0; i < np * fast->n_branches; i++) {
    worst = fmax(worst, fabs(fast->omega[i] - full->omega[i]) / full->omega[i]);
    wmac = fmax(wmac, fabs(fast->mac[i] - full->mac[i]));
  }
  for (int b = 0; b < fast->n_branches; b++) same_kind &= fast->kind[b] == full->kind[b];
  /* Ritz values are upper bounds within ||r||^2 / gap of the eigenvalues (Kato-Temple inequality; Parlett, The
   * Symmetric Eigenvalue Problem, SIAM 1998); accepted points have relative residual <= residual_tol = 1e-4, so the
   * relative eigenvalue error is <~ 1e-8 for gaps of the order of the eigenvalue (frequency: half of it); the full
   * solves themselves agree with each other to ARPACK's tolerance. Measured: 3.1e-10 (fan). */
  AB_TEST_NEAR(worst, 0.0, 1e-8, what);
  /* MAC between neighbours from the coefficients equals the full-space MAC of the same shapes; the shapes differ by
   * the Ritz error (eigenvector error ~ residual / gap <= 1e-4), MAC by its square: 1e-6 */
  AB_TEST_CHECK(wmac <= 1e-6, "%s: MAC of every branch step, fast - full: %.2e (tol 1e-6)", what, wmac);
  AB_TEST_CHECK(same_kind, "%s: every branch has the same kind as with full solves", what);
  AB_TEST_CHECK(fast->max_residual > 0 && fast->max_residual <= f->so.residual_tol,
                "%s: largest accepted residual %.2e in (0, residual_tol = %.0e]", what, fast->max_residual,
                f->so.residual_tol);
  AB_TEST_CHECK(full->n_full == np && fast->n_full < np, "%s: full solves %d (fast path) vs %d (all points)", what,
                fast->n_full, full->n_full);
done:
  ab_modal_sweep_destroy(&fast);
  ab_modal_sweep_destroy(&full);
}

int main(void) {
  ab_ctx *ctx = NULL;
  fixture f = {0};
  ab_beam_opts bo;
  double Om[NP_MAX], H[NP_MAX], Hs[NP_MAX], Oc[NP_MAX];
  const int np = NP_MAX;
  ab_ctx_create(&ctx);
  if (ab_input_model_read(ctx, AB_EXAMPLES_DIR "/bo105.yaml", &f.model) != AB_OK) {
    AB_TEST_CHECK(0, "read bo105.yaml");
    return ab_test_summary();
  }
  ab_beam_opts_default(&bo);
  bo.n_elements = 50;
  AB_TEST_CHECK(ab_beam_create(ctx, f.model, &bo, &f.beam) == AB_OK && ab_beam_n_dof(f.beam) == 300, "bo105 at 50 elements: 300 DOF");
  ab_modal_opts_default(&f.mo);
  ab_modal_sweep_opts_default(&f.so);
  f.so.n_track = 12;
  f.mo.n_modes = f.so.n_track + f.so.n_extra;
  for (int i = 0; i < np; i++) {
    Om[i] = 1.2 * f.model->rotor.omega * i / (np - 1); /* 0 .. 120 % of the operating speed (bench_fan) */
    H[i] = 1.0;
    Hs[i] = 0.5 + 1.5 * i / (np - 1); /* H study 0.5 .. 2 at the operating speed */
    Oc[i] = f.model->rotor.omega;
  }
  compare(ctx, &f, np, H, Om, "fan 0..1.2 Omega: fast vs full frequency at every point");
  compare(ctx, &f, np, Hs, Oc, "H study 0.5..2: fast vs full frequency at every point");

  /* the enrichment of the first point's modes by their change along the sweep keeps the whole fan on the reduced
   * basis: full solves only at the two ends (without it the residual grows as Omega^2 from the first point and a
   * third solve is needed near 6 % of the range) */
  {
    ab_modal_sweep *a = NULL, *b = NULL;
    long na = -1, nb = -2;
    f.so.max_per_rev = 0;
    if (run_sweep(ctx, &f, np, H, Om, 1, &a, &na) == AB_OK && run_sweep(ctx, &f, np / 2, H, Om, 1, &b, &nb) == AB_OK) {
      /* Om[0..49] is the first half of the range: the ends of that sweep differ, but both need no fallback */
      AB_TEST_CHECK(a->n_full == 2, "fan, 100 points: %d full solves (2: first and last point)", a->n_full);
      AB_TEST_CHECK(b->n_full == 2, "fan, 50 points: %d full solves", b->n_full);
      /* crossings are not listed (max_per_rev = 0), so the crossing list never grows: any difference between the
       * two counts would be an allocation per point */
      AB_TEST_CHECK(a->n_crossings == 0 && b->n_crossings == 0 && na > 0 && na == nb,
                    "allocations of a sweep independent of its length: %ld (100 points) vs %ld (50)", na, nb);
    } else {
      AB_TEST_CHECK(0, "fan sweeps ran");
    }
    ab_modal_sweep_destroy(&a);
    ab_modal_sweep_destroy(&b);
  }
  ab_beam_destroy(&f.beam);
  ab_input_model_destroy(&f.model);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
