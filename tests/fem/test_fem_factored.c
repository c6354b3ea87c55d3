/* fem/factored.c: the factored symmetric operator sum_e G_e^T D_e G_e against its dense sum, its energy, eliminated
 * indices, argument errors and allocation failures.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include "ab_test.h"
#include "fem/ab_fem.h"

#define N 30
#define NB 40

static double rnd(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((*s >> 8) & 0xffff) / 32768.0 - 1.0;
}

/* NB random blocks (k 1..6 rows on nd 1..8 indices, one index in four eliminated), added to F and to the dense A */
static ab_status build(ab_ctx *ctx, ab_fem_factored **F, double *A) {
  ab_status st = AB_OK;
  unsigned seed = 7;
  AB_TRY(ab_fem_factored_create(ctx, N, F));
  if (A) memset(A, 0, sizeof(double) * N * N);
  for (int b = 0; b < NB; b++) {
    int nd = 1 + b % 8, k = 1 + b % 6, idx[8];
    double G[6 * 8], D[36], Rm[36];
    for (int j = 0; j < nd; j++) idx[j] = (b + 3 * j) % 4 == 0 ? -1 : (int)((b * 7 + j * 11) % N);
    for (int i = 0; i < k * nd; i++) G[i] = rnd(&seed);
    for (int i = 0; i < k * k; i++) Rm[i] = rnd(&seed);
    for (int i = 0; i < k; i++) /* D = R R^T + I: symmetric positive definite */
      for (int j = 0; j < k; j++) {
        double v = i == j;
        for (int l = 0; l < k; l++) v += Rm[i * k + l] * Rm[j * k + l];
        D[i * k + j] = v;
      }
    AB_TRY(ab_fem_factored_add(ctx, *F, nd, idx, k, G, D));
    if (A)
      for (int p = 0; p < nd; p++)
        for (int q = 0; q < nd; q++) {
          double v = 0;
          if (idx[p] < 0 || idx[q] < 0) continue;
          for (int r = 0; r < k; r++)
            for (int c = 0; c < k; c++) v += G[r * nd + p] * D[r * k + c] * G[c * nd + q];
          A[idx[p] * N + idx[q]] += v;
        }
  }
cleanup:
  return st;
}

static void test_values(ab_ctx *ctx) {
  ab_fem_factored *F = NULL;
  double A[N * N], x[N], y[N], yd[N], err = 0, mag = 0, e, ed = 0;
  unsigned seed = 3;
  AB_TEST_CHECK(build(ctx, &F, A) == AB_OK && ab_fem_factored_n(F) == N, "factored operator built");
  for (int i = 0; i < N; i++) x[i] = rnd(&seed), y[i] = 2.0;
  ab_fem_factored_mult(F, 0.5, x, 3.0, y);
  for (int i = 0; i < N; i++) {
    yd[i] = 6.0;
    for (int j = 0; j < N; j++) yd[i] += 0.5 * A[i * N + j] * x[j];
    err = fmax(err, fabs(y[i] - yd[i]));
    mag = fmax(mag, fabs(yd[i]));
    for (int j = 0; j < N; j++) ed += x[i] * A[i * N + j] * x[j];
  }
  /* the same sums in another order: round-off, 1e-13 of the magnitude */
  AB_TEST_CHECK(err <= 1e-13 * mag, "y = 0.5 A x + 3 y against the dense sum: %.2e of %.2e", err, mag);
  e = ab_fem_factored_energy(F, x);
  AB_TEST_REL(e, ed, 1e-13, "energy x^T A x against the dense sum");
  AB_TEST_CHECK(e > 0, "energy of positive definite blocks is positive (%g)", e);
  ab_fem_factored_destroy(&F);
  ab_fem_factored_destroy(&F); /* NULL-safe */
  AB_TEST_CHECK(F == NULL, "destroy sets NULL");
}

static void test_errors(ab_ctx *ctx) {
  ab_fem_factored *F = NULL;
  int idx[2] = {0, 5};
  double G[2 * AB_FEM_FACTORED_KMAX * 2] = {1, -1}, D[(AB_FEM_FACTORED_KMAX + 1) * (AB_FEM_FACTORED_KMAX + 1)] = {1};
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_fem_factored_create(ctx, -1, &F) == AB_E_USAGE && F == NULL, "negative size refused");
  AB_TEST_CHECK(ab_fem_factored_create(ctx, 4, &F) == AB_OK, "create");
  AB_TEST_CHECK(ab_fem_factored_add(ctx, F, 2, idx, 1, G, D) == AB_E_USAGE && ab_ctx_error_count(ctx) > 0 &&
                    strstr(ab_ctx_error_get(ctx, ab_ctx_error_count(ctx) - 1)->msg, "index 5 out of range (n = 4)"),
                "index out of range refused with its value");
  AB_TEST_CHECK(ab_fem_factored_add(ctx, F, 2, idx, AB_FEM_FACTORED_KMAX + 1, G, D) == AB_E_USAGE, "k > KMAX refused");
  ab_fem_factored_destroy(&F);
  ab_ctx_clear(ctx);
}

static void test_alloc_failure(ab_ctx *ctx) {
  int n_fail = 0, all_nomem = 1;
  for (long n = 1; n < 1000; n++) {
    ab_fem_factored *F = NULL;
    ab_status st;
    ab_ctx_clear(ctx);
    ab_ctx_set_alloc_fail(ctx, n, 1);
    st = build(ctx, &F, NULL);
    ab_ctx_set_alloc_fail(ctx, 0, 0);
    ab_fem_factored_destroy(&F);
    if (st == AB_OK) break;
    n_fail++;
    if (st != AB_E_NOMEM) all_nomem = 0;
  }
  AB_TEST_CHECK(n_fail >= 3, "allocation-failure loop covered %d failure points", n_fail);
  AB_TEST_CHECK(all_nomem, "every injected failure reported as AB_E_NOMEM");
  ab_ctx_clear(ctx);
}

int main(void) {
  ab_ctx *ctx = NULL;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  test_values(ctx);
  test_errors(ctx);
  test_alloc_failure(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
