/* modal: ARPACK shift-invert and dense LAPACKE eigen-solutions against closed forms, automatic shift
 * (singular and indefinite K), sweeps without re-analysis or allocation, labels, MAC, error paths.
 * SPDX-License-Identifier: GPL-2.0-or-later */

// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX declarations */
// clang-format on
#include <stdint.h>

#include "modal/ab_modal.h"

static uint64_t rng_state = 0x243f6a8885a308d3ull;
static double urand(void) {
  uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return (double)(z >> 11) / 9007199254740992.0;
}

static int last_error_has(const ab_ctx *ctx, const char *needle) {
  int n = ab_ctx_error_count(ctx);
  const ab_err *e = n > 0 ? ab_ctx_error_get(ctx, n - 1) : NULL;
  if (!e) return 0;
  if (!strstr(e->msg, needle)) {
    printf("     message was: %s\n", e->msg);
    return 0;
  }
  return 1;
}

/* Chain of n masses m and springs k. fixed_free: spring 0 ties mass 0 to the ground; otherwise
 * free-free (n - 1 springs). Starting at DOF offset `off` inside an N x N triplet list. */
static void chain(ab_ctx *ctx, ab_fem_triplet *tK, ab_fem_triplet *tM, int off, int n, double k, double m,
                  int fixed_free) {
  double ke[4] = {k, -k, -k, k};
  for (int e = fixed_free ? 0 : 1; e < n; e++) {
    int idx[2] = {e == 0 ? -1 : off + e - 1, off + e};
    ab_fem_triplet_add_block(ctx, tK, 2, idx, ke);
  }
  for (int i = 0; i < n; i++) ab_fem_triplet_add(ctx, tM, off + i, off + i, m);
}

static void build_chain(ab_ctx *ctx, int n, double k, double m, int fixed_free, ab_fem_matrix **K, ab_fem_matrix **M) {
  ab_fem_triplet *tK = NULL, *tM = NULL;
  ab_fem_triplet_create(ctx, n, 0, &tK);
  ab_fem_triplet_create(ctx, n, 0, &tM);
  chain(ctx, tK, tM, 0, n, k, m, fixed_free);
  ab_fem_matrix_from_triplet(ctx, tK, K);
  ab_fem_matrix_from_triplet(ctx, tM, M);
  ab_fem_triplet_destroy(&tK);
  ab_fem_triplet_destroy(&tM);
}

/* Closed forms (eigenvalues of tridiag(-1, 2, -1) variants; W.-C. Yueh, "Eigenvalues of several
 * tridiagonal matrices", Appl. Math. E-Notes 5 (2005) 66-74; also Rao, Mechanical Vibrations, sec. 6.x):
 *   fixed-free, n masses:  omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2n + 1))), j = 1..n
 *   free-free,  n masses:  omega_j = 2 sqrt(k/m) sin((j - 1) pi / (2n)),          j = 1..n (j = 1 rigid) */
static double omega_fixed_free(int j, int n, double k, double m) {
  return 2.0 * sqrt(k / m) * sin((2.0 * j - 1.0) * AB_PI / (2.0 * (2.0 * n + 1.0)));
}
static double omega_free_free(int j, int n, double k, double m) {
  return 2.0 * sqrt(k / m) * sin((j - 1.0) * AB_PI / (2.0 * n));
}

static double m_orthonormality(const ab_modal_result *r, const ab_fem_matrix *M) {
  double e = 0;
  for (int a = 0; a < r->n; a++)
    for (int b = 0; b <= a; b++) {
      double v = ab_fem_matrix_inner(M, r->shape + (size_t)a * r->n_dof, r->shape + (size_t)b * r->n_dof);
      if (fabs(v - (a == b)) > e) e = fabs(v - (a == b));
    }
  return e;
}

static double max_residual(const ab_modal_result *r) {
  double e = 0;
  for (int j = 0; j < r->n; j++)
    if (r->residual[j] > e) e = r->residual[j];
  return e;
}

static void test_fixed_free_chain(ab_ctx *ctx) {
  const int n = 200;
  const double k = 4.0e6, m = 2.5;
  ab_fem_matrix *K = NULL, *M = NULL;
  ab_modal_opts o;
  ab_modal_result *r = NULL;
  double emax = 0;
  build_chain(ctx, n, k, m, 1, &K, &M);
  ab_modal_opts_default(&o);
  o.n_modes = 10;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &r) == AB_OK, "fixed-free chain solves");
  if (!r) return;
  AB_TEST_CHECK(r->n == 10, "10 modes returned");
  for (int j = 0; j < r->n; j++) {
    double ref = omega_fixed_free(j + 1, n, k, m);
    if (fabs(r->omega[j] - ref) / ref > emax) emax = fabs(r->omega[j] - ref) / ref;
  }
  /* the closed form is exact for the discrete matrix: only rounding (cond(K) ~ (4n/pi)^2 = 6.5e4) and the ARPACK
   * tolerance 1e-13 remain */
  AB_TEST_NEAR(emax, 0.0, 1e-10, "fixed-free chain, 10 lowest omega_j = 2 sqrt(k/m) sin((2j-1) pi/(2(2n+1)))");
  AB_TEST_NEAR(m_orthonormality(r, M), 0.0, 1e-12, "shapes M-orthonormal (x^T M x = 1, x_a^T M x_b = 0)");
  AB_TEST_NEAR(max_residual(r), 0.0, 1e-11, "residual ||K x - w^2 M x|| / (||K x|| + w^2 ||M x||)");
  AB_TEST_CHECK(r->stats.sigma == 0.0 && r->stats.n_factor == 1,
                "SPD K: sigma = 0 on the first try (sigma %g, %d factors)", r->stats.sigma, r->stats.n_factor);
  AB_TEST_CHECK(
      r->stats.n_op > 0 && r->stats.n_converged >= 10 && r->stats.seconds_factor >= 0 && r->stats.seconds_eigen > 0,
      "stats: %d operator applications, %d restarts, factor %.2e s, eigen %.2e s", r->stats.n_op, r->stats.iterations,
      r->stats.seconds_factor, r->stats.seconds_eigen);
  /* the mode shapes of the chain are sines: x_i ~ sin((2j-1)(i+1) pi / (2n+1)), compare j = 1 by MAC */
  {
    double *s1 = calloc((size_t)n, sizeof *s1);
    for (int i = 0; i < n; i++) s1[i] = sin((2.0 * 1 - 1.0) * (i + 1) * AB_PI / (2.0 * n + 1.0));
    AB_TEST_NEAR(ab_modal_mac(n, r->shape, s1, M), 1.0, 1e-12, "first shape equals the closed-form sine (MAC)");
    AB_TEST_CHECK(r->shape[n - 1] > 0, "sign convention: largest component positive");
    free(s1);
  }
  ab_modal_result_destroy(&r);
  ab_modal_result_destroy(&r);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_ctx_clear(ctx);
}

static void test_free_free_chain(ab_ctx *ctx) {
  const int n = 120;
  const double k = 1.0e5, m = 0.7;
  ab_fem_matrix *K = NULL, *M = NULL;
  ab_modal_opts o;
  ab_modal_result *r = NULL, *rd = NULL;
  double emax = 0;
  build_chain(ctx, n, k, m, 0, &K, &M);
  ab_modal_opts_default(&o);
  o.n_modes = 8;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &r) == AB_OK,
                "free-free chain (singular K) solves with the automatic shift");
  if (!r) return;
  for (int j = 1; j < r->n; j++) {
    double ref = omega_free_free(j + 1, n, k, m);
    if (fabs(r->omega[j] - ref) / ref > emax) emax = fabs(r->omega[j] - ref) / ref;
  }
  AB_TEST_NEAR(emax, 0.0, 1e-10, "free-free chain elastic modes omega_j = 2 sqrt(k/m) sin((j-1) pi/(2n))");
  /* rigid mode: |omega_1^2| at rounding level of K (eps ||K|| / ||M|| ~ 2e-16 * 4k/m) */
  AB_TEST_NEAR(r->omega2[0] / (4.0 * k / m), 0.0, 1e-12, "rigid mode omega^2 = 0");
  {
    double *one = calloc((size_t)n, sizeof *one);
    for (int i = 0; i < n; i++) one[i] = 1.0;
    AB_TEST_NEAR(ab_modal_mac(n, r->shape, one, M), 1.0, 1e-12, "rigid mode is a uniform translation");
    free(one);
  }
  AB_TEST_CHECK(r->stats.sigma <= 0.0, "shift at or below zero (sigma %g after %d factorisations)", r->stats.sigma,
                r->stats.n_factor);
  AB_TEST_NEAR(m_orthonormality(r, M), 0.0, 1e-11, "free-free shapes M-orthonormal");
  /* dense cross-check on the same matrices */
  o.method = AB_MODAL_DENSE;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &rd) == AB_OK, "dense solve");
  if (rd) {
    double d = 0;
    for (int j = 1; j < r->n; j++) d = fmax(d, fabs(r->omega2[j] - rd->omega2[j]) / rd->omega2[j]);
    AB_TEST_NEAR(d, 0.0, 1e-9, "ARPACK equals dsygvd on the free-free chain (issue 2 acceptance: 1e-9)");
  }
  ab_modal_result_destroy(&r);
  ab_modal_result_destroy(&rd);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  /* k = m = 1: the elimination (leaves first, no fill) runs in exact integer arithmetic and the last pivot
   * is exactly 0, so sigma = 0 fails for sure and the shift retry path is taken */
  build_chain(ctx, 40, 1.0, 1.0, 0, &K, &M);
  ab_modal_opts_default(&o);
  o.n_modes = 5;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &r) == AB_OK && r, "exactly singular K solves");
  if (r) {
    double d = 0;
    AB_TEST_CHECK(r->stats.n_factor >= 2 && r->stats.sigma < 0,
                  "sigma = 0 refused, retried below zero (%d factorisations, sigma %g)", r->stats.n_factor,
                  r->stats.sigma);
    for (int j = 1; j < r->n; j++)
      d = fmax(d, fabs(r->omega[j] - omega_free_free(j + 1, 40, 1.0, 1.0)) / omega_free_free(j + 1, 40, 1.0, 1.0));
    AB_TEST_NEAR(d, 0.0, 1e-10, "exactly singular chain: elastic modes against the closed form");
    AB_TEST_NEAR(r->omega2[0], 0.0, 1e-12, "exactly singular chain: rigid mode (4k/m = 4)");
    AB_TEST_CHECK(ab_ctx_error_count(ctx) == 0, "the failed tries leave no error record (%d)", ab_ctx_error_count(ctx));
  }
  ab_modal_result_destroy(&r);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_ctx_clear(ctx);
}

/* Sparse random SPD pencil of size 300 with fixed seed: K = L L^T (L banded, random, positive diagonal)
 * plus random long-range couplings kept SPD by diagonal dominance; M = diagonal + weak tridiagonal. */
static void random_pencil(ab_ctx *ctx, int n, ab_fem_matrix **K, ab_fem_matrix **M) {
  ab_fem_triplet *tK = NULL, *tM = NULL;
  const int bw = 4;
  double *L = calloc((size_t)n * (bw + 1), sizeof *L); /* L[i][d] = L(i, i - d) */
  ab_fem_triplet_create(ctx, n, 0, &tK);
  ab_fem_triplet_create(ctx, n, 0, &tM);
  for (int i = 0; i < n; i++)
    for (int d = 0; d <= bw && d <= i; d++) L[i * (bw + 1) + d] = d == 0 ? 0.5 + urand() : urand() - 0.5;
  for (int i = 0; i < n; i++)
    for (int j = (i - bw > 0 ? i - bw : 0); j <= i + bw && j < n; j++) {
      double s = 0; /* (L L^T)(i, j) = sum_l L(i, l) L(j, l) */
      for (int l = (i > j ? i : j) - bw; l <= (i < j ? i : j); l++)
        if (l >= 0) s += L[i * (bw + 1) + (i - l)] * L[j * (bw + 1) + (j - l)];
      ab_fem_triplet_add(ctx, tK, i, j, s);
    }
  for (int e = 0; e < n; e++) { /* random long-range springs: SPD rank-one updates */
    int a = (int)(urand() * n), b = (int)(urand() * n);
    double kk = 0.2 * urand(), blk[4] = {kk, -kk, -kk, kk};
    int idx[2] = {a, b};
    if (a != b) ab_fem_triplet_add_block(ctx, tK, 2, idx, blk);
  }
  for (int i = 0; i < n; i++) {
    ab_fem_triplet_add(ctx, tM, i, i, 1.0 + urand());
    if (i > 0) {
      double c = 0.2 * urand();
      ab_fem_triplet_add(ctx, tM, i, i - 1, c);
      ab_fem_triplet_add(ctx, tM, i - 1, i, c);
    }
  }
  ab_fem_matrix_from_triplet(ctx, tK, K);
  ab_fem_matrix_from_triplet(ctx, tM, M);
  ab_fem_triplet_destroy(&tK);
  ab_fem_triplet_destroy(&tM);
  free(L);
}

static void test_arpack_vs_dense(ab_ctx *ctx) {
  const int n = 300;
  ab_fem_matrix *K = NULL, *M = NULL;
  ab_modal_opts o;
  ab_modal_result *ra = NULL, *rd = NULL;
  double dl = 0, mac_min = 1;
  random_pencil(ctx, n, &K, &M);
  AB_TEST_CHECK(ab_fem_matrix_symmetry(K, 1) == 0 && ab_fem_matrix_symmetry(M, 1) == 0, "random pencil symmetric");
  ab_modal_opts_default(&o);
  o.n_modes = 12;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &ra) == AB_OK, "ARPACK on the random pencil");
  o.method = AB_MODAL_DENSE;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &rd) == AB_OK, "dense dsygvd on the random pencil");
  if (!ra || !rd) return;
  for (int j = 0; j < ra->n; j++) {
    double mac = ab_modal_mac(n, ra->shape + (size_t)j * n, rd->shape + (size_t)j * n, M);
    dl = fmax(dl, fabs(ra->omega2[j] - rd->omega2[j]) / fabs(rd->omega2[j]));
    mac_min = fmin(mac_min, mac);
  }
  /* issue 2 acceptance: ARPACK and dense LAPACKE agree to 1e-9 relative */
  AB_TEST_NEAR(dl, 0.0, 1e-9, "ARPACK vs dsygvd eigenvalues, 12 modes, n = 300");
  AB_TEST_NEAR(mac_min, 1.0, 1e-8, "ARPACK vs dsygvd shapes (min MAC)");
  AB_TEST_NEAR(m_orthonormality(ra, M), 0.0, 1e-11, "ARPACK shapes M-orthonormal");
  AB_TEST_NEAR(m_orthonormality(rd, M), 0.0, 1e-11, "dense shapes M-orthonormal");
  AB_TEST_NEAR(max_residual(ra), 0.0, 1e-11, "ARPACK residuals");
  AB_TEST_NEAR(max_residual(rd), 0.0, 1e-11, "dense residuals");
  AB_TEST_CHECK(rd->omega2[0] > 0 && ra->omega2[0] > 0, "SPD pencil: positive eigenvalues");
  ab_modal_result_destroy(&ra);
  ab_modal_result_destroy(&rd);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_ctx_clear(ctx);
}

/* K(H, Omega) = H Ke + Omega^2 Komega with Ke a fixed-free chain and Komega = c m I (a spring to the
 * ground of c m Omega^2 per mass): every eigenvalue is exactly H lambda_j + c Omega^2. c > 0 stiffens,
 * c < 0 softens (as spin softening does) and makes K indefinite for large Omega. */
static void test_sym_sweep(ab_ctx *ctx) {
  const int n = 150;
  const double k = 9.0e4, m = 1.3;
  ab_fem_matrix *Ke = NULL, *M = NULL, *Kw = NULL;
  ab_modal_sym *s = NULL;
  ab_modal_result *r = NULL;
  ab_modal_opts o;
  ab_fem_triplet *t = NULL;
  double emax = 0;
  long allocs_before = 0;
  int factors_ok = 1;
  build_chain(ctx, n, k, m, 1, &Ke, &M);
  ab_modal_opts_default(&o);
  o.n_modes = 6;
  for (int pass = 0; pass < 2; pass++) {
    const double c = pass == 0 ? 1.0 : -1.0;
    ab_fem_triplet_create(ctx, n, 0, &t);
    for (int i = 0; i < n; i++) ab_fem_triplet_add(ctx, t, i, i, c * m);
    ab_fem_matrix_from_triplet(ctx, t, &Kw);
    ab_fem_triplet_destroy(&t);
    AB_TEST_CHECK(ab_modal_sym_create(ctx, M, Ke, Kw, &o, &s) == AB_OK, "sym create (c = %g)", c);
    ab_modal_result_create(ctx, n, o.n_modes, &r);
    emax = 0;
    factors_ok = 1;
    for (int p = 0; p < 5; p++) {
      const double H = 0.5 + 0.25 * p, Omega = 30.0 * p;
      ab_status st = ab_modal_sym_solve(ctx, s, H, Omega, r);
      if (p == 1) allocs_before = ab_ctx_alloc_count(ctx);
      if (st != AB_OK) {
        AB_TEST_CHECK(0, "sym solve at H = %g, Omega = %g failed", H, Omega);
        break;
      }
      for (int j = 0; j < r->n; j++) {
        double lam = H * pow(omega_fixed_free(j + 1, n, k, m), 2) + c * Omega * Omega;
        emax = fmax(emax, fabs(r->omega2[j] - lam) / fabs(lam));
        if (lam < 0 && !(r->omega[j] < 0)) emax = 1;
      }
      if (c > 0 && r->stats.n_factor != 1) factors_ok = 0;
      if (c < 0 && p == 4) {
        /* lowest: 0.5.. H lambda_1 ~ 1.5 * 5.8 = 8.7 against Omega^2 = 14400: K is indefinite */
        AB_TEST_CHECK(r->omega2[0] < 0 && r->stats.n_factor > 1 && r->stats.sigma < r->omega2[0],
                      "spin-softened K indefinite: shift retried (%d factorisations, sigma %g < lambda_1 %g)",
                      r->stats.n_factor, r->stats.sigma, r->omega2[0]);
      }
    }
    /* closed form exact for the discrete problem; cond ~ 4n^2/pi^2 * ...: rounding well below 1e-9 */
    AB_TEST_NEAR(emax, 0.0, 1e-9,
                 c > 0 ? "sweep: lambda = H lambda_j + Omega^2 (stiffening)"
                       : "sweep: lambda = H lambda_j - Omega^2 (softening)");
    if (c > 0) AB_TEST_CHECK(factors_ok, "SPD at every point: one numeric factorisation per point");
    AB_TEST_CHECK(ab_ctx_alloc_count(ctx) == allocs_before, "no allocation per solve after the first (%ld allocations)",
                  ab_ctx_alloc_count(ctx) - allocs_before);
    ab_modal_result_destroy(&r);
    ab_modal_sym_destroy(&s);
    ab_modal_sym_destroy(&s);
    ab_fem_matrix_destroy(&Kw);
  }
  ab_fem_matrix_destroy(&Ke);
  ab_fem_matrix_destroy(&M);
  ab_ctx_clear(ctx);
}

/* Static instability in a sweep: Komega = -m I softens every eigenvalue to H lambda_j - Omega^2, so K loses
 * positive definiteness exactly at Omega_c = sqrt(H lambda_1) (closed form). The sweep stops there with AB_E_NUMERIC
 * and the onset (bisection to 1e-6 of the bracket in Omega^2: relative error <= 1e-6 here), and, H swept at a fixed
 * speed, at H_c = Omega^2 / lambda_1; with static_check = 0 the negative omega^2 come back as omega < 0. */
static void test_sweep_divergence(ab_ctx *ctx) {
  const int n = 60, np = 7;
  const double k = 9.0e4, m = 1.3;
  ab_fem_matrix *Ke = NULL, *M = NULL, *Kw = NULL;
  ab_fem_triplet *t = NULL;
  ab_modal_sym *s = NULL;
  ab_modal_sweep *sw = NULL;
  ab_modal_sweep_opts so;
  ab_modal_opts o;
  ab_beam_kind kind[60];
  double Om[7], Hs[7], lam1, Oc, got = 0;
  const ab_err *e;
  ab_status st;
  build_chain(ctx, n, k, m, 1, &Ke, &M);
  ab_fem_triplet_create(ctx, n, 0, &t);
  for (int i = 0; i < n; i++) ab_fem_triplet_add(ctx, t, i, i, -m), kind[i] = AB_BEAM_KIND_FLAP;
  ab_fem_matrix_from_triplet(ctx, t, &Kw);
  ab_fem_triplet_destroy(&t);
  lam1 = pow(omega_fixed_free(1, n, k, m), 2);
  Oc = sqrt(lam1);
  for (int i = 0; i < np; i++) Om[i] = 2.0 * Oc * i / (np - 1), Hs[i] = 1.0 - 0.15 * i;
  ab_modal_opts_default(&o);
  o.n_modes = 6;
  ab_modal_sweep_opts_default(&so);
  so.n_track = 3;
  so.n_extra = 3;
  AB_TEST_CHECK(so.static_check == 1, "static check on by default");
  ab_modal_sym_create(ctx, M, Ke, Kw, &o, &s);
  st = ab_modal_sweep_run(ctx, s, M, kind, np, NULL, Om, &so, &sw);
  e = ab_ctx_error_count(ctx) > 0 ? ab_ctx_error_get(ctx, ab_ctx_error_count(ctx) - 1) : NULL;
  AB_TEST_CHECK(
      st == AB_E_NUMERIC && sw == NULL && e && sscanf(e->msg, "static instability (divergence) from %lg", &got) == 1 &&
          last_error_has(ctx, " rad/s (") &&
          last_error_has(ctx,
                         " rpm), H = 1: there the lowest eigenvalue of K = H Ke + Omega^2 Komega crosses "
                         "zero (at the sweep's points ") &&
          last_error_has(ctx,
                         "type flap), K is no longer positive definite (spin softening exceeds the "
                         "stiffness) and there are no vibration modes beyond; end the sweep below that speed"),
      "speed sweep through the divergence: AB_E_NUMERIC with its onset");
  AB_TEST_REL(got, Oc, 2e-6, "onset Omega_c = sqrt(lambda_1)");
  ab_ctx_clear(ctx);
  /* H swept at Omega = 0.8 Omega_c: divergence below H_c = 0.64 */
  for (int i = 0; i < np; i++) Om[i] = 0.8 * Oc;
  st = ab_modal_sweep_run(ctx, s, M, kind, np, Hs, Om, &so, &sw);
  e = ab_ctx_error_count(ctx) > 0 ? ab_ctx_error_get(ctx, ab_ctx_error_count(ctx) - 1) : NULL;
  got = 0;
  AB_TEST_CHECK(st == AB_E_NUMERIC && e && sscanf(e->msg, "static instability (divergence) below H = %lg", &got) == 1 &&
                    last_error_has(ctx,
                                   "K is no longer positive definite and there are no vibration modes beyond; keep "
                                   "H above that value"),
                "H sweep through the divergence: AB_E_NUMERIC");
  AB_TEST_REL(got, 0.64, 2e-6, "onset H_c = Omega^2 / lambda_1");
  ab_ctx_clear(ctx);
  /* already unstable at the first point */
  for (int i = 0; i < np; i++) Om[i] = Oc * (1.1 + 0.1 * i);
  st = ab_modal_sweep_run(ctx, s, M, kind, np, NULL, Om, &so, &sw);
  AB_TEST_CHECK(st == AB_E_NUMERIC &&
                    last_error_has(ctx, "static instability (divergence) at the sweep's first point, rotor speed ") &&
                    last_error_has(ctx, "start the sweep at a lower speed (or a stiffer H)"),
                "sweep starting beyond the divergence refused");
  ab_ctx_clear(ctx);
  so.static_check = 0;
  st = ab_modal_sweep_run(ctx, s, M, kind, np, NULL, Om, &so, &sw);
  AB_TEST_CHECK(st == AB_OK && sw && sw->omega[0] < 0, "static_check = 0: omega < 0 returned (%g)",
                sw ? sw->omega[0] : 0.0);
  ab_modal_sweep_destroy(&sw);
  ab_modal_sym_destroy(&s);
  ab_fem_matrix_destroy(&Kw);
  ab_fem_matrix_destroy(&Ke);
  ab_fem_matrix_destroy(&M);
  ab_ctx_clear(ctx);
}

/* Four decoupled fixed-free chains, one per DOF kind, stiffnesses chosen so that no two of the lowest
 * eigenvalues coincide: each mode lives in one chain, so its energy fraction is 1 there and the
 * labels follow from the sorted closed-form eigenvalues. */
static void test_labels(ab_ctx *ctx) {
  enum { NC = 30, NT = 4 * NC, NM = 14 };
  const double kc[4] = {17.9, 2.3, 1.0, 7.1}; /* axial, lag, flap, torsion (AB_BEAM_KIND_* order) */
  const char letter[4] = {'A', 'L', 'F', 'T'};
  ab_beam_kind kind[NT];
  ab_fem_triplet *tK = NULL, *tM = NULL;
  ab_fem_matrix *K = NULL, *M = NULL;
  ab_modal_opts o;
  ab_modal_result *r = NULL;
  double lam[4 * NC];
  int lk[4 * NC], lorder[4 * NC];
  int labels_ok = 1, frac_ok = 1;
  ab_fem_triplet_create(ctx, NT, 0, &tK);
  ab_fem_triplet_create(ctx, NT, 0, &tM);
  for (int c = 0; c < 4; c++) {
    /* interleave the chains' DOFs (DOF 4 i + c belongs to chain c) to exercise the kind map */
    double ke[4] = {kc[c], -kc[c], -kc[c], kc[c]};
    for (int e = 0; e < NC; e++) {
      int idx[2] = {e == 0 ? -1 : 4 * (e - 1) + c, 4 * e + c};
      ab_fem_triplet_add_block(ctx, tK, 2, idx, ke);
      kind[4 * e + c] = (ab_beam_kind)c;
    }
    for (int i = 0; i < NC; i++) {
      ab_fem_triplet_add(ctx, tM, 4 * i + c, 4 * i + c, 1.0);
      lam[c * NC + i] = pow(omega_fixed_free(i + 1, NC, kc[c], 1.0), 2);
      lk[c * NC + i] = c;
      lorder[c * NC + i] = i + 1;
    }
  }
  ab_fem_matrix_from_triplet(ctx, tK, &K);
  ab_fem_matrix_from_triplet(ctx, tM, &M);
  for (int a = 0; a < 4 * NC; a++) /* sort the closed-form spectrum */
    for (int b = a + 1; b < 4 * NC; b++)
      if (lam[b] < lam[a]) {
        double t = lam[a];
        int u = lk[a], v = lorder[a];
        lam[a] = lam[b], lk[a] = lk[b], lorder[a] = lorder[b];
        lam[b] = t, lk[b] = u, lorder[b] = v;
      }
  ab_modal_opts_default(&o);
  o.n_modes = NM;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &r) == AB_OK, "four chains solve");
  AB_TEST_CHECK(r && ab_modal_classify(ctx, r, M, kind) == AB_OK, "classify");
  if (!r) return;
  for (int j = 0; j < NM; j++) {
    char want[8];
    snprintf(want, sizeof want, "%d%c", lorder[j], letter[lk[j]]);
    if (strcmp(r->label[j], want) != 0 || (int)r->kind[j] != lk[j] || r->order[j] != lorder[j]) {
      labels_ok = 0;
      printf("     mode %d: label %s, expected %s (lambda %g vs %g)\n", j + 1, r->label[j], want, r->omega2[j], lam[j]);
    }
    if (fabs(r->energy[(size_t)j * AB_BEAM_NKIND + lk[j]] - 1.0) > 1e-10) frac_ok = 0;
  }
  AB_TEST_CHECK(labels_ok, "labels 1F, 1L, 1T, 1A, 2F, ... from the sorted closed-form spectrum (first: %s %s %s)",
                r->label[0], r->label[1], r->label[2]);
  /* decoupled chains: the other kinds' amplitudes are rounding (ARPACK tol 1e-13): fraction 1 to 1e-10 */
  AB_TEST_CHECK(frac_ok, "energy fraction 1 in the mode's own chain");
  ab_modal_result_destroy(&r);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_fem_triplet_destroy(&tK);
  ab_fem_triplet_destroy(&tM);
  /* coupled 2-DOF flap-lag system, M = I, K = [[2, 1], [1, 3]]: lambda = (5 -+ sqrt 5)/2,
   * eigenvector (1, lambda - 2): fractions flap = 1/(1 + (lambda-2)^2), lag = the rest.
   * n_modes = n: the dense path is taken (ARPACK needs n_modes < n). */
  {
    int cp[3] = {0, 2, 4}, ri[4] = {0, 1, 0, 1};
    double kv[4] = {2, 1, 1, 3}, mv[4] = {1, 0, 0, 1};
    ab_beam_kind k2[2] = {AB_BEAM_KIND_FLAP, AB_BEAM_KIND_LAG};
    ab_fem_matrix *K2 = NULL, *M2 = NULL;
    ab_modal_result *r2 = NULL;
    ab_fem_matrix_from_csc(ctx, 2, cp, ri, kv, &K2);
    ab_fem_matrix_from_csc(ctx, 2, cp, ri, mv, &M2);
    o.n_modes = 2;
    AB_TEST_CHECK(ab_modal_solve(ctx, K2, M2, &o, &r2) == AB_OK && ab_modal_classify(ctx, r2, M2, k2) == AB_OK,
                  "2-DOF coupled system");
    if (r2) {
      for (int j = 0; j < 2; j++) {
        double l = (5.0 + (j ? 1 : -1) * sqrt(5.0)) / 2.0, ff = 1.0 / (1.0 + (l - 2) * (l - 2));
        AB_TEST_NEAR(r2->omega2[j], l, 1e-14, "2-DOF eigenvalue (5 -+ sqrt 5)/2");
        AB_TEST_NEAR(r2->energy[(size_t)j * AB_BEAM_NKIND + AB_BEAM_KIND_FLAP], ff, 1e-14, "flap energy fraction");
        AB_TEST_NEAR(r2->energy[(size_t)j * AB_BEAM_NKIND + AB_BEAM_KIND_LAG], 1 - ff, 1e-14, "lag energy fraction");
      }
      /* lambda_1: flap fraction 1/(1 + 0.382^2) = 0.873 -> 1F; lambda_2: flap 0.127 -> 1L */
      AB_TEST_CHECK(strcmp(r2->label[0], "1F") == 0 && strcmp(r2->label[1], "1L") == 0, "coupled labels %s %s",
                    r2->label[0], r2->label[1]);
    }
    ab_modal_result_destroy(&r2);
    ab_fem_matrix_destroy(&K2);
    ab_fem_matrix_destroy(&M2);
  }
  ab_ctx_clear(ctx);
}

/* Two identical decoupled chains, one flap and one lag (a blade with EI_flap = EI_lag at rest): every
 * eigenvalue is double and the solver returns an arbitrary basis of each eigenspace. classify rotates
 * each degenerate pair back to single-kind shapes: labels 1F 1L 2F 2L ..., fractions 1, shapes still
 * M-orthonormal eigenvectors. With cluster_rtol = 0 the rotation is off. */
static void test_degenerate(ab_ctx *ctx) {
  enum { NC = 60, N = 2 * NC, NM = 8 };
  ab_fem_triplet *tK = NULL, *tM = NULL;
  ab_fem_matrix *K = NULL, *M = NULL;
  ab_beam_kind kind[N];
  ab_modal_opts o;
  ab_modal_result *r = NULL;
  int ok = 1;
  double fr_min = 1, emax = 0;
  ab_fem_triplet_create(ctx, N, 0, &tK);
  ab_fem_triplet_create(ctx, N, 0, &tM);
  for (int c = 0; c < 2; c++) {
    for (int e = 0; e < NC; e++) {
      double ke[4] = {3.7, -3.7, -3.7, 3.7};
      int idx[2] = {e == 0 ? -1 : 2 * (e - 1) + c, 2 * e + c};
      ab_fem_triplet_add_block(ctx, tK, 2, idx, ke);
      ab_fem_triplet_add(ctx, tM, 2 * e + c, 2 * e + c, 1.3);
      kind[2 * e + c] = c ? AB_BEAM_KIND_LAG : AB_BEAM_KIND_FLAP;
    }
  }
  ab_fem_matrix_from_triplet(ctx, tK, &K);
  ab_fem_matrix_from_triplet(ctx, tM, &M);
  ab_modal_opts_default(&o);
  o.n_modes = NM;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &r) == AB_OK && r, "degenerate pencil solves");
  if (r) {
    for (int j = 0; j < NM; j++) {
      double ref = omega_fixed_free(j / 2 + 1, NC, 3.7, 1.3);
      emax = fmax(emax, fabs(r->omega[j] - ref) / ref);
    }
    AB_TEST_NEAR(emax, 0.0, 1e-10, "each closed-form eigenvalue found twice");
    AB_TEST_CHECK(ab_modal_classify(ctx, r, M, kind) == AB_OK, "classify degenerate modes");
    for (int j = 0; j < NM; j++) {
      char want[8];
      snprintf(want, sizeof want, "%d%c", j / 2 + 1, j % 2 ? 'L' : 'F');
      if (strcmp(r->label[j], want) != 0) ok = 0, printf("     mode %d: %s, expected %s\n", j + 1, r->label[j], want);
      fr_min = fmin(fr_min, r->energy[(size_t)j * AB_BEAM_NKIND + r->kind[j]]);
    }
    AB_TEST_CHECK(ok, "degenerate pairs separated: 1F 1L 2F 2L 3F 3L 4F 4L");
    /* the rotation is orthogonal (Jacobi, to rounding): single-kind shapes to rounding */
    AB_TEST_NEAR(fr_min, 1.0, 1e-12, "each separated shape is of one kind");
    AB_TEST_NEAR(m_orthonormality(r, M), 0.0, 1e-12, "rotated shapes still M-orthonormal");
    {
      double rmax = 0;
      for (int j = 0; j < NM; j++) { /* still eigenvectors: || K x - omega2 M x || small */
        double *x = r->shape + (size_t)j * N, kx[N], mx[N], nr = 0, nk = 0;
        ab_fem_matrix_mult(K, 1.0, x, 0.0, kx);
        ab_fem_matrix_mult(M, 1.0, x, 0.0, mx);
        for (int i = 0; i < N; i++) nr += pow(kx[i] - r->omega2[j] * mx[i], 2), nk += kx[i] * kx[i];
        rmax = fmax(rmax, sqrt(nr / nk));
      }
      AB_TEST_NEAR(rmax, 0.0, 1e-10, "rotated shapes are eigenvectors (relative residual)");
    }
  }
  ab_modal_result_destroy(&r);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_fem_triplet_destroy(&tK);
  ab_fem_triplet_destroy(&tM);
  ab_ctx_clear(ctx);
}

/* A rounding-level zero (rigid lag, omega2 = 0) next to a small but distinct flap eigenvalue (1e-3),
 * far below a stiff mode (1e6): the two low modes form a cluster by the zero test
 * (1e-3 <= cluster_rtol * 1e6), but neither shape may move to the other's eigenvalue. */
static void test_zero_cluster(ab_ctx *ctx) {
  int cp[4] = {0, 1, 2, 3}, ri[3] = {0, 1, 2};
  double kv[3] = {0.0, 1e-3, 1e6}, mv[3] = {1, 1, 1};
  ab_beam_kind kind[3] = {AB_BEAM_KIND_LAG, AB_BEAM_KIND_FLAP, AB_BEAM_KIND_TORSION};
  ab_fem_matrix *K = NULL, *M = NULL;
  ab_modal_opts o;
  ab_modal_result *r = NULL;
  ab_fem_matrix_from_csc(ctx, 3, cp, ri, kv, &K);
  ab_fem_matrix_from_csc(ctx, 3, cp, ri, mv, &M);
  ab_modal_opts_default(&o);
  o.n_modes = 3;
  AB_TEST_CHECK(ab_modal_solve(ctx, K, M, &o, &r) == AB_OK && r && ab_modal_classify(ctx, r, M, kind) == AB_OK,
                "3-DOF zero cluster solves");
  if (r) {
    AB_TEST_CHECK(strcmp(r->label[0], "1L") == 0 && strcmp(r->label[1], "1F") == 0 && strcmp(r->label[2], "1T") == 0,
                  "labels keep their eigenvalues: %s %s %s", r->label[0], r->label[1], r->label[2]);
    AB_TEST_NEAR(fabs(r->shape[1 * 3 + 1]), 1.0, 1e-15, "the flap shape stays with omega2 = 1e-3");
    AB_TEST_NEAR(r->omega2[1], 1e-3, 1e-18, "second eigenvalue");
  }
  ab_modal_result_destroy(&r);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_ctx_clear(ctx);
}

static void test_mac(void) {
  double a[4] = {1, 2, 3, 4}, b[4] = {-2, -4, -6, -8}, c[4] = {2, -1, 0, 0}, z[4] = {0};
  AB_TEST_NEAR(ab_modal_mac(4, a, b, NULL), 1.0, 1e-15, "MAC of parallel vectors = 1");
  AB_TEST_NEAR(ab_modal_mac(4, a, c, NULL), 0.0, 1e-15, "MAC of orthogonal vectors = 0");
  AB_TEST_NEAR(ab_modal_mac(4, a, z, NULL), 0.0, 0.0, "MAC with a zero vector = 0");
}

static void test_errors(ab_ctx *ctx) {
  ab_fem_matrix *K = NULL, *M = NULL;
  ab_modal_opts o;
  ab_modal_result *r = NULL;
  ab_modal_sym *s = NULL;
  ab_status st;
  {
    ab_fem_triplet *t0 = NULL;
    ab_fem_matrix *Z = NULL;
    ab_fem_triplet_create(ctx, 0, 0, &t0);
    ab_fem_matrix_from_triplet(ctx, t0, &Z);
    ab_modal_opts_default(&o);
    st = ab_modal_solve(ctx, Z, Z, &o, &r);
    AB_TEST_CHECK(st == AB_E_USAGE && r == NULL &&
                      last_error_has(ctx, "the eigenvalue problem is empty (0 free DOFs): check the constraints"),
                  "empty problem");
    ab_fem_matrix_destroy(&Z);
    ab_fem_triplet_destroy(&t0);
  }
  build_chain(ctx, 30, 1.0e3, 1.0, 1, &K, &M);
  ab_modal_opts_default(&o);
  o.n_modes = 31;
  st = ab_modal_solve(ctx, K, M, &o, &r);
  AB_TEST_CHECK(
      st == AB_E_USAGE && r == NULL && last_error_has(ctx, "31 modes requested but the model has only 30 free DOFs"),
      "n_modes > n");
  ab_modal_opts_default(&o);
  o.tol = 0.0;
  st = ab_modal_solve(ctx, K, M, &o, &r);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "ARPACK tolerance must be > 0 (got 0)"), "tol = 0 refused");
  ab_modal_opts_default(&o);
  o.n_modes = 5;
  o.ncv = 5;
  st = ab_modal_solve(ctx, K, M, &o, &r);
  /* dsaupd needs nev < ncv <= n (ARPACK dsaupd.f) */
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx,
                                                   "ncv = 5 is too small for 5 modes: ARPACK (dsaupd) needs n_modes "
                                                   "< ncv <= n, i.e. 6 .. 30 Lanczos vectors here: raise ncv or lower "
                                                   "the number of modes, or set ncv to 0 for the automatic choice"),
                "ncv too small");
  o.ncv = 31;
  st = ab_modal_solve(ctx, K, M, &o, &r);
  AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx,
                                                   "ncv = 31 is too large for 5 modes: ARPACK (dsaupd) needs "
                                                   "n_modes < ncv <= n, i.e. 6 .. 30 Lanczos vectors here: lower ncv, "
                                                   "or set ncv to 0 for the automatic choice"),
                "ncv too large");
  /* user shift above the lowest eigenvalue: K - sigma M indefinite */
  ab_modal_opts_default(&o);
  o.n_modes = 3;
  o.auto_shift = 0;
  o.sigma = 100.0; /* lambda_1 = 4 k/m sin^2(pi/122) ~ 2.65 */
  st = ab_modal_solve(ctx, K, M, &o, &r);
  AB_TEST_CHECK(st == AB_E_NOT_POSDEF && last_error_has(ctx, "K - sigma M is not positive definite for sigma = 100") &&
                    last_error_has(ctx, "choose sigma below the lowest eigenvalue"),
                "user shift above lambda_1");
  /* a strongly indefinite K with too few shift tries: actionable failure */
  ab_fem_matrix_scale(K, -1.0);
  ab_modal_opts_default(&o);
  o.n_modes = 3;
  o.max_shift_tries = 2;
  st = ab_modal_solve(ctx, K, M, &o, &r);
  AB_TEST_CHECK(st == AB_E_NOT_POSDEF && last_error_has(ctx, "no shift makes K - sigma M positive definite (3 tries") &&
                    last_error_has(ctx, "large negative eigenvalue"),
                "shift search exhausted");
  /* with the default number of tries the same negative-definite K is solved: lambda_j = -4k/m sin^2(...) */
  ab_modal_opts_default(&o);
  o.n_modes = 3;
  st = ab_modal_solve(ctx, K, M, &o, &r);
  AB_TEST_CHECK(st == AB_OK && r && r->omega2[0] < 0, "negative-definite K: auto shift reaches below the spectrum");
  if (r) {
    /* lowest of -K's spectrum = -(largest of K): -4 k/m sin^2((2n-1) pi/(2(2n+1))) */
    AB_TEST_REL(r->omega2[0], -pow(omega_fixed_free(30, 30, 1.0e3, 1.0), 2), 1e-10, "lowest eigenvalue of -K");
    AB_TEST_CHECK(r->omega[0] < 0, "negative eigenvalue reported as negative omega");
  }
  ab_modal_result_destroy(&r);
  ab_fem_matrix_scale(K, -1.0);
  /* ARPACK out of restarts */
  ab_modal_opts_default(&o);
  o.n_modes = 6;
  o.ncv = 7;
  o.max_iter = 1;
  o.auto_shift = 0;
  o.sigma = -1.0e5; /* far below the spectrum: slow convergence */
  st = ab_modal_solve(ctx, K, M, &o, &r);
  AB_TEST_CHECK(st == AB_E_NO_CONVERGENCE && last_error_has(ctx, "ARPACK did not converge after ") &&
                    last_error_has(ctx, " of 6 modes)") &&
                    last_error_has(ctx, "raise the number of modes (--modes) or ncv (now 7), or max_iter"),
                "ARPACK no convergence");
  /* dense path with a massless DOF */
  {
    ab_fem_matrix *M0 = NULL;
    ab_fem_matrix_copy(ctx, M, &M0);
    {
      const int *cp, *ri;
      const double *v;
      ab_fem_matrix_csc(M0, &cp, &ri, &v);
      ((double *)v)[cp[4]] = 0.0; /* M(4, 4) = 0 */
    }
    ab_modal_opts_default(&o);
    o.n_modes = 3;
    o.method = AB_MODAL_DENSE;
    st = ab_modal_solve(ctx, K, M0, &o, &r);
    AB_TEST_CHECK(st == AB_E_NOT_POSDEF &&
                      last_error_has(ctx, "mass matrix not positive definite (leading minor of order 5, DOF 4)"),
                  "dense solver: massless DOF");
    /* ARPACK mode 3 accepts a semi-definite M: the massless DOF is condensed implicitly */
    o.method = AB_MODAL_ARPACK;
    st = ab_modal_solve(ctx, K, M0, &o, &r);
    AB_TEST_CHECK(st == AB_OK && r && r->omega2[0] > 0, "ARPACK with a massless DOF");
    ab_modal_result_destroy(&r);
    ab_fem_matrix_destroy(&M0);
  }
  /* unsymmetric matrices are refused, with the worst DOF pair: a changed value, an upper-only and a lower-only entry */
  {
    const int cp[4] = {0, 2, 4, 5}, ri[5] = {0, 1, 0, 1, 2};
    const int cpu[4] = {0, 1, 3, 5}, riu[5] = {0, 0, 1, 1, 2};
    const int cpl[4] = {0, 1, 3, 4}, ril[4] = {0, 1, 2, 2};
    const double v[5] = {2, -1, -1.5, 2, 1}, vu[5] = {2, 0.5, 2, 0.25, 1}, vl[4] = {2, 2, 0.75, 1};
    ab_fem_matrix *A = NULL, *I3 = NULL;
    const int cpi[4] = {0, 1, 2, 3}, rii[3] = {0, 1, 2};
    const double vi[3] = {1, 1, 1};
    ab_fem_matrix_from_csc(ctx, 3, cpi, rii, vi, &I3);
    ab_modal_opts_default(&o);
    o.n_modes = 1;
    ab_fem_matrix_from_csc(ctx, 3, cp, ri, v, &A);
    st = ab_modal_sym_create(ctx, I3, A, NULL, &o, &s);
    AB_TEST_CHECK(st == AB_E_USAGE && s == NULL &&
                      last_error_has(ctx,
                                     "stiffness matrix Ke is not symmetric (max |A - A^T| / max |A| = 0.25 > 1e-10, "
                                     "worst at DOF pair (1, 0))"),
                  "unsymmetric Ke refused");
    ab_fem_matrix_destroy(&A);
    ab_fem_matrix_from_csc(ctx, 3, cpu, riu, vu, &A); /* A(0,1) = 0.5 and A(1,2) = 0.25 have no lower partner */
    st = ab_modal_sym_create(ctx, A, I3, NULL, &o, &s);
    AB_TEST_CHECK(st == AB_E_USAGE &&
                      last_error_has(ctx, "mass matrix M is not symmetric (max |A - A^T| / max |A| = 0.25") &&
                      last_error_has(ctx, "(0, 1)"),
                  "upper-only entry detected");
    ab_fem_matrix_destroy(&A);
    ab_fem_matrix_from_csc(ctx, 3, cpl, ril, vl, &A); /* A(2,1) = 0.75 has no upper partner */
    st = ab_modal_sym_create(ctx, I3, I3, A, &o, &s);
    AB_TEST_CHECK(
        st == AB_E_USAGE &&
            last_error_has(ctx, "stiffness matrix Komega is not symmetric (max |A - A^T| / max |A| = 0.375") &&
            last_error_has(ctx, "(2, 1)"),
        "lower-only entry detected");
    ab_fem_matrix_destroy(&A);
    ab_fem_matrix_destroy(&I3);
  }
  /* no mass anywhere */
  {
    ab_fem_matrix *M0 = NULL;
    ab_fem_matrix_copy(ctx, M, &M0);
    ab_fem_matrix_scale(M0, 0.0);
    ab_modal_opts_default(&o);
    o.n_modes = 3;
    st = ab_modal_solve(ctx, K, M0, &o, &r);
    AB_TEST_CHECK(st == AB_E_USAGE && r == NULL &&
                      last_error_has(ctx, "the mass matrix has no positive diagonal entry: no DOF carries mass"),
                  "massless model refused");
    ab_fem_matrix_destroy(&M0);
  }
  /* H = 0 without rotation: K = 0, every eigenvalue is 0; the shift scale falls back to the structure's */
  ab_modal_opts_default(&o);
  o.n_modes = 4;
  ab_modal_sym_create(ctx, M, K, NULL, &o, &s);
  ab_modal_result_create(ctx, 30, 4, &r);
  st = ab_modal_sym_solve(ctx, s, 0.0, 0.0, r);
  /* K = 0 exactly: what remains is rounding of sigma (|sigma| ~ 1e-14 s_ref ~ 1e-10, eps |sigma| ~ 1e-26) */
  AB_TEST_CHECK(st == AB_OK && r->n == 4 && r->stats.n_factor >= 2 && fabs(r->omega2[3]) < 1e-20,
                "H = 0: all eigenvalues 0 (omega2_4 = %g, %d factorisations)", r->omega2[3], r->stats.n_factor);
  ab_modal_result_destroy(&r);
  ab_modal_sym_destroy(&s);
  /* a NaN in the stiffness never reaches the factorisation */
  {
    ab_fem_matrix *Kn = NULL;
    const int *cp, *ri;
    const double *v;
    ab_fem_matrix_copy(ctx, K, &Kn);
    ab_fem_matrix_csc(Kn, &cp, &ri, &v);
    ((double *)v)[cp[7]] = NAN; /* first entry of column 7: row 6 */
    ab_modal_opts_default(&o);
    o.n_modes = 3;
    st = ab_modal_solve(ctx, Kn, M, &o, &r);
    AB_TEST_CHECK(st == AB_E_USAGE && r == NULL &&
                      last_error_has(ctx, "stiffness matrix Ke has a non-finite entry (nan) at DOF pair (6, 7)"),
                  "NaN stiffness refused");
    ab_fem_matrix_destroy(&Kn);
  }
  /* result that does not fit */
  ab_modal_opts_default(&o);
  o.n_modes = 4;
  ab_modal_sym_create(ctx, M, K, NULL, &o, &s);
  ab_modal_result_create(ctx, 30, 3, &r);
  st = ab_modal_sym_solve(ctx, s, 1.0, 0.0, r);
  AB_TEST_CHECK(
      st == AB_E_USAGE &&
          last_error_has(ctx, "modal result (30 DOFs, room for 3 modes) does not fit the problem (30 DOFs, 4 modes)"),
      "result too small");
  ab_modal_result_destroy(&r);
  ab_modal_sym_destroy(&s);
  /* unsorted modes refused by classify */
  {
    ab_beam_kind kd[30] = {AB_BEAM_KIND_FLAP};
    ab_modal_result_create(ctx, 30, 2, &r);
    r->n = 2;
    r->omega2[0] = 2.0;
    r->omega2[1] = 1.0;
    st = ab_modal_classify(ctx, r, M, kd);
    AB_TEST_CHECK(st == AB_E_USAGE && last_error_has(ctx, "modes must be sorted by frequency"),
                  "classify needs sorted modes");
    ab_modal_result_destroy(&r);
  }
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_ctx_clear(ctx);
}

/* Option and argument checks: each refused call with its message. */
static void test_option_errors(ab_ctx *ctx) {
  ab_fem_matrix *K = NULL, *M = NULL, *K29 = NULL, *M29 = NULL, *Kbig = NULL;
  ab_modal_sym *s = NULL;
  ab_modal_result *r = NULL, *r30 = NULL;
  ab_modal_opts o[8];
  ab_beam_kind kind[30] = {AB_BEAM_KIND_FLAP};
  struct {
    ab_status st;
    const char *msg;
  } c[32];
  int nc = 0;
#define EXPECT(call, text) (c[nc].st = (call), c[nc].msg = (text), nc++)
  build_chain(ctx, 30, 1.0e3, 1.0, 1, &K, &M);
  build_chain(ctx, 29, 1.0e3, 1.0, 1, &K29, &M29);
  for (int i = 0; i < 8; i++) ab_modal_opts_default(&o[i]);
  o[0].n_modes = 0;
  o[1].method = (ab_modal_method)7;
  o[2].max_iter = 0;
  o[3].auto_shift = 0;
  o[3].sigma = NAN;
  o[4].sym_tol = -1.0;
  o[5].shift_growth = 1.0;
  o[6].n_modes = 3;
  EXPECT(ab_modal_solve(ctx, K, M, &o[0], &r), "number of modes must be >= 1, got 0");
  EXPECT(ab_modal_solve(ctx, K, M, &o[1], &r), "unknown eigen-solver method 7");
  EXPECT(ab_modal_solve(ctx, K, M, &o[2], &r), "ARPACK max_iter must be >= 1, got 0");
  EXPECT(ab_modal_solve(ctx, K, M, &o[3], &r), "the shift sigma must be finite");
  EXPECT(ab_modal_solve(ctx, K, M, &o[4], &r), "the symmetry tolerance must be >= 0, got -1");
  EXPECT(ab_modal_solve(ctx, K, M, &o[5], &r),
         "automatic shift needs shift_start > 0, shift_growth > 1 and max_shift_tries >= 1 (got 1e-14, 1, 20)");
  EXPECT(ab_modal_solve(ctx, K29, M, &o[6], &r), "M (30 x 30), Ke (29 x 29) and Komega (30 x 30) differ in size");
  EXPECT(ab_modal_solve(ctx, K, M, &o[6], NULL), "ab_modal_solve: res is NULL");
  EXPECT(ab_modal_sym_create(ctx, NULL, K, NULL, &o[6], &s), "ab_modal_sym_create: M and Ke are required");
  EXPECT(ab_modal_sym_create(ctx, M, K, NULL, &o[6], NULL), "ab_modal_sym_create: s is NULL");
  EXPECT(ab_modal_result_create(ctx, 0, 3, &r), "a modal result needs n_dof > 0 and n_max > 0 (got 0, 3)");
  EXPECT(ab_modal_result_create(ctx, 30, 3, NULL), "ab_modal_result_create: res is NULL");
  ab_modal_sym_create(ctx, M, K, NULL, &o[6], &s);
  ab_modal_result_create(ctx, 30, 3, &r30);
  EXPECT(ab_modal_sym_solve(ctx, s, NAN, 0.0, r30), "stiffness factor H and rotor speed must be finite (got nan, 0)");
  EXPECT(ab_modal_sym_solve(ctx, NULL, 1.0, 0.0, r30), "ab_modal_sym_solve: bad arguments");
  EXPECT(ab_modal_classify(ctx, NULL, M, kind), "ab_modal_classify: bad arguments");
  EXPECT(ab_modal_classify(ctx, r30, M29, kind), "mass matrix (29 x 29) does not match the modes (30 DOFs)");
  kind[3] = (ab_beam_kind)9;
  EXPECT(ab_modal_classify(ctx, r30, M, kind), "DOF 3 has an invalid kind 9");
  {
    /* n > AB_MODAL_DENSE_MAX: the dense path refuses before allocating n^2 (diagonal pencil, cheap) */
    enum { NB = 4001 };
    ab_fem_triplet *t = NULL;
    ab_fem_triplet_create(ctx, NB, 0, &t);
    for (int i = 0; i < NB; i++) ab_fem_triplet_add(ctx, t, i, i, 1.0 + i);
    ab_fem_matrix_from_triplet(ctx, t, &Kbig);
    ab_fem_triplet_destroy(&t);
    o[7].method = AB_MODAL_DENSE;
    o[7].n_modes = 2;
    EXPECT(ab_modal_solve(ctx, Kbig, Kbig, &o[7], &r),
           "the dense eigen-solver is for small problems (4001 DOFs > 4000)");
    o[7].method = AB_MODAL_ARPACK;
    o[7].n_modes = NB;
    EXPECT(ab_modal_solve(ctx, Kbig, Kbig, &o[7], &r), "all 4001 modes requested: ARPACK needs fewer modes than DOFs");
  }
#undef EXPECT
  AB_TEST_CHECK(ab_ctx_error_count(ctx) == nc, "one error record per refused call (%d of %d)", ab_ctx_error_count(ctx),
                nc);
  for (int i = 0; i < nc && i < ab_ctx_error_count(ctx); i++) {
    const ab_err *e = ab_ctx_error_get(ctx, i);
    AB_TEST_CHECK(c[i].st == AB_E_USAGE && e->code == AB_E_USAGE && strstr(e->msg, c[i].msg) != NULL,
                  "refused with AB_E_USAGE: \"%s\" (got %s: \"%s\")", c[i].msg, ab_status_name(c[i].st), e->msg);
  }
  AB_TEST_CHECK(r == NULL, "no result handed back by a refused call");
  ab_modal_result_destroy(&r30);
  ab_modal_sym_destroy(&s);
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_fem_matrix_destroy(&K29);
  ab_fem_matrix_destroy(&M29);
  ab_fem_matrix_destroy(&Kbig);
  ab_ctx_clear(ctx);
}

static ab_status create_and_solve(ab_ctx *ctx, const ab_fem_matrix *K, const ab_fem_matrix *M, const ab_fem_matrix *Kw,
                                  const ab_beam_kind *kind, ab_modal_method method) {
  ab_status st = AB_OK;
  ab_modal_sym *s = NULL;
  ab_modal_result *r = NULL, *r1 = NULL;
  ab_modal_opts o;
  ab_modal_opts_default(&o);
  o.n_modes = 4;
  o.method = method;
  AB_TRY(ab_modal_sym_create(ctx, M, K, Kw, &o, &s));
  AB_TRY(ab_modal_result_create(ctx, ab_fem_matrix_n(M), 4, &r));
  AB_TRY(ab_modal_sym_solve(ctx, s, 1.0, 2.0, r));
  AB_TRY(ab_modal_classify(ctx, r, M, kind));
  AB_TRY(ab_modal_solve(ctx, K, M, &o, &r1));
cleanup:
  ab_modal_result_destroy(&r);
  ab_modal_result_destroy(&r1);
  ab_modal_sym_destroy(&s);
  return st;
}

static void test_alloc_failure(ab_ctx *ctx) {
  ab_fem_matrix *K = NULL, *M = NULL, *Kw = NULL;
  ab_beam_kind kind[40];
  for (int i = 0; i < 40; i++) kind[i] = (ab_beam_kind)(i % AB_BEAM_NKIND);
  build_chain(ctx, 40, 50.0, 1.0, 1, &K, &M);
  ab_fem_matrix_copy(ctx, M, &Kw);
  for (int method = 0; method < 2; method++) {
    int n_fail = 0, all_nomem = 1;
    for (long n = 1; n < 1000; n++) {
      ab_status st;
      ab_ctx_clear(ctx);
      ab_ctx_set_alloc_fail(ctx, n, 1);
      st = create_and_solve(ctx, K, M, Kw, kind, (ab_modal_method)method);
      ab_ctx_set_alloc_fail(ctx, 0, 0);
      if (st == AB_OK) break;
      n_fail++;
      if (st != AB_E_NOMEM) {
        all_nomem = 0;
        printf("     failure point %ld gave %s\n", n, ab_status_name(st));
      }
    }
    AB_TEST_CHECK(n_fail > 10, "%s: allocation-failure loop covered %d failure points", method ? "dense" : "ARPACK",
                  n_fail);
    AB_TEST_CHECK(all_nomem, "%s: every injected failure reported as AB_E_NOMEM", method ? "dense" : "ARPACK");
  }
  ab_fem_matrix_destroy(&K);
  ab_fem_matrix_destroy(&M);
  ab_fem_matrix_destroy(&Kw);
  ab_ctx_clear(ctx);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_ctx_create(&ctx);
  test_fixed_free_chain(ctx);
  test_free_free_chain(ctx);
  test_arpack_vs_dense(ctx);
  test_sym_sweep(ctx);
  test_sweep_divergence(ctx);
  test_labels(ctx);
  test_degenerate(ctx);
  test_zero_cluster(ctx);
  test_mac();
  test_errors(ctx);
  test_option_errors(ctx);
  test_alloc_failure(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
