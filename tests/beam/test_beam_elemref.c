/* The optimised Timoshenko element (beam/timoshenko.c) against its reference: the element routine as it stood
 * before the assembly-speed work (tests/beam/timoshenko_ref.h, the straightforward dense products). Same
 * formulation, different operation order, so the matrices must agree to round-off, and exact zeros (the
 * structure of uncoupled sections, which sets the compacted global pattern) must stay exact zeros.
 * Random elements cover every term: pretwist and inertia twist, c.g., tension-centre and shear-centre offsets,
 * shear flexibility or none, kA2, precone, tables with stations and steps inside the element, 2..8 Gauss points,
 * and the uncoupled (untwisted, offset-free) sections of the benchmark.
 * SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX/BSD declarations */
// clang-format on
#include <math.h>

#include "beam/beam_impl.h"
#include "beam/timoshenko_ref.h"

/* Tolerance: both routines sum the same products of O(1)-conditioned 6x6 and 6x12 factors in a different order;
 * each entry carries a few ulp of the matrix's largest entry (the sums run over 12 terms x up to 32 x 8 points),
 * so 1e-13 of the largest entry is the round-off bound asked for by the speed task (task_assembly.md). */
#define REL_TOL 1e-13

static unsigned long long rng_state = 0x9e3779b97f4a7c15ull;
static double urand(void) { /* xorshift64*, uniform in [0, 1) */
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return (double)((rng_state * 0x2545f4914f6cdd1dull) >> 11) / 9007199254740992.0;
}
static double range(double a, double b) { return a + (b - a) * urand(); }

static void random_section(ab_beam_sec *s, int coupled, int shear) {
  memset(s, 0, sizeof *s);
  s->m = range(1, 100);
  s->EI_flap = range(1e3, 1e6);
  s->EI_lag = range(1e3, 1e6) * (coupled ? 10 : 1);
  s->GJ = range(1e3, 1e5);
  s->EA = range(1e6, 1e9);
  if (shear) {
    s->GA_flap = range(1e5, 1e8);
    s->GA_lag = range(1e5, 1e8);
  }
  s->I_flap = range(1e-3, 1e-1);
  s->I_lag = range(1e-2, 1);
  if (coupled) {
    s->theta = range(-0.6, 0.6);
    s->theta_I = s->theta + range(-0.1, 0.1);
    s->e_cg = range(-0.05, 0.05);
    s->e_tc = range(-0.05, 0.05);
    s->e_sc = urand() < 0.5 ? 0.0 : range(-0.03, 0.03);
    s->kA2 = urand() < 0.5 ? 0.0 : range(0, 1e-3);
    s->I_lag += s->m * s->e_cg * s->e_cg;
  }
}

/* max |a - b| over max |b| (n x n), and whether the exact zeros off the diagonal coincide (the diagonal is always
 * in the global pattern; G's diagonal is the round-off of a skew product, 1e-20 or an exact 0 by chance) */
static double rel_diff(const double *a, const double *b, int n, int *zeros_same) {
  double d = 0, big = 0;
  *zeros_same = 1;
  for (int k = 0; k < n * n; k++) {
    d = fmax(d, fabs(a[k] - b[k]));
    big = fmax(big, fabs(b[k]));
    if (k / n != k % n && (a[k] == 0) != (b[k] == 0)) *zeros_same = 0;
  }
  return big > 0 ? d / big : d;
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_beam_elem_out *o_new = calloc(1, sizeof *o_new), *o_ref = calloc(1, sizeof *o_ref);
  double worst[4] = {0}, worst_ri = 0;
  int n_cases = 0, zeros_ok = 1, status_ok = 1;
  const char *names[4] = {"M", "Ke", "Komega", "G"};
  if (ab_ctx_create(&ctx) != AB_OK || !o_new || !o_ref) return 1;
  for (int c = 0; c < 400; c++) {
    int coupled = c % 4 != 0, shear = c % 3 == 0, nst = 2 + c % 5;
    double rs[8];
    ab_beam_sec secs[8];
    ab_beam_table tab;
    ab_beam_elem_in in;
    memset(&in, 0, sizeof in);
    in.r0 = range(0, 5);
    in.r1 = in.r0 + range(0.05, 1.0);
    in.n_gauss = 2 + c % 7;
    in.precone = c % 5 == 0 ? range(-0.1, 0.1) : 0.0;
    in.T1_coef = range(0, 1e4);
    if (c % 6 == 5) { /* an element built by hand: sections linear between the ends */
      random_section(&in.s0, coupled, shear);
      random_section(&in.s1, coupled, shear);
      in.table = NULL;
    } else { /* a table from before r0 to after r1 with stations (and a step) inside */
      for (int k = 0; k < nst; k++) {
        rs[k] = in.r0 - 0.1 + (in.r1 - in.r0 + 0.2) * k / (nst - 1);
        random_section(&secs[k], coupled, shear);
      }
      if (nst >= 5) rs[2] = rs[1]; /* a step at rs[1] */
      tab.n = nst;
      tab.r = rs;
      tab.sec = secs;
      in.table = &tab;
      ab_beam_elem_end_sections(&in);
    }
    {
      ab_status s1 = ab_beam_elem_timoshenko(ctx, &in, o_new), s2 = ref_elem_timoshenko(ctx, &in, o_ref);
      if (s1 != AB_OK || s2 != AB_OK) {
        status_ok = 0;
        printf("case %d: status %s / %s\n", c, ab_status_name(s1), ab_status_name(s2));
        continue;
      }
    }
    {
      const double *a[4] = {o_new->M, o_new->Ke, o_new->Kw, o_new->G},
                   *b[4] = {o_ref->M, o_ref->Ke, o_ref->Kw, o_ref->G};
      for (int m = 0; m < 4; m++) {
        int zs;
        double d = rel_diff(a[m], b[m], 12, &zs);
        if (d > worst[m]) worst[m] = d;
        if (!zs) {
          zeros_ok = 0;
          printf("case %d (%s): exact zeros differ\n", c, names[m]);
        }
      }
    }
    n_cases++;
  }
  for (int c = 0; c < 200; c++) { /* the rigid-body inertia shared with flt.c and the point masses */
    double S[3], Q[9], R[9], M1[36], G1[36], K1[36], M2[36], G2[36], K2[36], m = range(0.1, 10), r = range(0, 10);
    double pc = c % 2 ? range(-0.2, 0.2) : 0.0;
    int zs;
    for (int i = 0; i < 3; i++) S[i] = c % 3 ? range(-1, 1) : 0.0;
    for (int i = 0; i < 9; i++) R[i] = range(-1, 1);
    for (int i = 0; i < 3; i++) /* Q = R R^T: a second moment (symmetric, positive semi-definite) */
      for (int j = 0; j < 3; j++)
        Q[i * 3 + j] = R[i * 3] * R[j * 3] + R[i * 3 + 1] * R[j * 3 + 1] + R[i * 3 + 2] * R[j * 3 + 2];
    ab_beam_rigid_inertia(m, S, Q, r, pc, M1, G1, K1);
    ref_rigid_inertia(m, S, Q, r, pc, M2, G2, K2);
    worst_ri = fmax(worst_ri, rel_diff(M1, M2, 6, &zs));
    worst_ri = fmax(worst_ri, rel_diff(G1, G2, 6, &zs));
    worst_ri = fmax(worst_ri, rel_diff(K1, K2, 6, &zs));
  }
  AB_TEST_CHECK(status_ok && n_cases == 400, "all %d random elements evaluated by both routines", n_cases);
  for (int m = 0; m < 4; m++)
    AB_TEST_CHECK(worst[m] <= REL_TOL, "%s: worst max|new - ref| / max|ref| = %.3g over %d elements (tol %.0e)",
                  names[m], worst[m], n_cases, REL_TOL);
  AB_TEST_CHECK(zeros_ok, "exact zeros of the element matrices unchanged (the compacted global pattern)");
  AB_TEST_CHECK(worst_ri <= REL_TOL, "rigid-section inertia: worst relative difference %.3g (tol %.0e)", worst_ri,
                REL_TOL);
  printf("worst relative differences: M %.2e, Ke %.2e, Komega %.2e, G %.2e, rigid inertia %.2e\n", worst[0], worst[1],
         worst[2], worst[3], worst_ri);
  free(o_new);
  free(o_ref);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
