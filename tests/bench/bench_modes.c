/* Benchmark: assembly, factorisation and 10-mode extraction of a uniform cantilever (Timoshenko element,
 * shear-rigid) on 100, 1,000 and 10,000 elements; peak memory; the fundamental's error against the exact
 * Euler-Bernoulli value (beta_1 L)^2 = 3.5160152685001512 (Blevins 1979 table 8-1), L = 1, m = 1, EI = 1.
 * A second pass solves the same problem with the rotational DOFs scaled by the element length
 * (x_rot' = x_rot h, i.e. D K D and D M D with D = diag(1, ..., 1/h)) to show what scaling does to the digits.
 * Usage: bench_modes [max_elements [timoshenko|flt [once]]] (default 10000 timoshenko). "once" runs only
 * max_elements and skips the scaled pass (for callgrind: valgrind --tool=callgrind bench_modes 10000 timoshenko once).
 * Not a ctest.
 * SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#define _POSIX_C_SOURCE 200809L
#include "ab_test.h" /* first: it asks for the POSIX/BSD declarations */
// clang-format on
#include <sys/resource.h>
#include <time.h>

#include "beam/beam_fixture.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void user_sys(double *u, double *s) { /* process user and system (kernel: page faults) CPU seconds */
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  *u = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec;
  *s = (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static long minflt(void) { /* minor page faults so far (first touch of fresh memory) */
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

static double peak_mb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0; /* Linux: kB */
}

/* B = D A D for a diagonal D */
static ab_fem_matrix *scaled(ab_ctx *ctx, const ab_fem_matrix *A, const double *d) {
  const int *cp, *ri;
  const double *v;
  int n = ab_fem_matrix_n(A);
  size_t nnz = ab_fem_matrix_nnz(A);
  double *w = malloc(sizeof(double) * (nnz ? nnz : 1));
  ab_fem_matrix *B = NULL;
  ab_fem_matrix_csc(A, &cp, &ri, &v);
  for (int j = 0; j < n; j++)
    for (int p = cp[j]; p < cp[j + 1]; p++) w[p] = d[ri[p]] * v[p] * d[j];
  ab_fem_matrix_from_csc(ctx, n, cp, ri, w, &B);
  free(w);
  return B;
}

int main(int argc, char **argv) {
  const double exact = 3.5160152685001512;
  int sizes[3] = {100, 1000, 10000}, maxn = argc > 1 ? atoi(argv[1]) : 10000;
  int once = argc > 3 && strcmp(argv[3], "once") == 0;
  ab_ctx *ctx = NULL;
  double t_prev = 0;
  int n_prev = 0;
  ab_beam_element elem = AB_BEAM_TIMOSHENKO;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  if (argc > 2 && ab_beam_element_parse(ctx, argv[2], &elem) != AB_OK) {
    printf("%s\n", ab_ctx_error_get(ctx, 0)->msg);
    ab_ctx_destroy(&ctx);
    return 1;
  }
  printf("uniform cantilever, %s element (shear-rigid), 10 modes, ARPACK shift-invert + CHOLMOD\n",
         ab_beam_element_name(elem));
  printf("%8s %7s %10s %10s %10s %10s %8s %10s %9s %8s %8s %11s %11s %8s\n", "elements", "dofs", "assemble_s",
         "factor_s", "eigen_s", "total_s", "asm_cpu", "total_cpu", "peak_MB", "flt_asm", "flt_sol", "err_1F",
         "err_1F_scl", "growth");
  for (int c = 0; c < 3; c++) {
    int ne = sizes[c];
    bf_model f;
    ab_beam *b = NULL;
    ab_beam_opts o;
    ab_modal_opts mo;
    ab_modal_sym *s = NULL;
    ab_modal_result *r = NULL, *r2 = NULL;
    double t0, t1, t2, tf, te, err, err2 = NAN, mem, c0, c1, c2;
    long f0, f1, f2;
    double u0, k0, u1, k1, u2, k2; /* user, kernel */
    if (once) {
      if (c > 0) break;
      ne = maxn;
    }
    if (ne > maxn) break;
    bf_uniform(&f, 0.0, 1.0, 1.0, 1.0, 100.0, 1.0, 1e4, 0.0, 1e-6, ne);
    ab_beam_opts_default(&o);
    o.element = elem;
    o.roundoff_warn = 0;
    ab_modal_opts_default(&mo);
    mo.n_modes = 10;
    f0 = minflt();
    user_sys(&u0, &k0);
    c0 = cpu();
    t0 = now();
    if (ab_beam_create(ctx, &f.m, &o, &b) != AB_OK) break;
    t1 = now();
    c1 = cpu();
    f1 = minflt();
    user_sys(&u1, &k1);
    if (ab_modal_sym_create_beam(ctx, b, &mo, &s) != AB_OK ||
        ab_modal_result_create(ctx, ab_beam_n_dof(b), 10, &r) != AB_OK ||
        ab_modal_sym_solve(ctx, s, 1.0, 0.0, r) != AB_OK) {
      for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
      break;
    }
    t2 = now();
    c2 = cpu();
    f2 = minflt();
    user_sys(&u2, &k2);
    tf = r->stats.seconds_factor;
    te = r->stats.seconds_eigen;
    err = fabs(r->omega[0] - exact) / exact;
    mem = peak_mb(); /* before the scaled pass */
    if (!once) {     /* the same with rotations scaled by h */
      int n = ab_beam_n_dof(b);
      double *d = malloc(sizeof(double) * (size_t)n), h = 1.0 / ne;
      ab_fem_matrix *M2, *K2, *W2;
      ab_modal_sym *s2 = NULL;
      for (int i = 0; i < n; i++) {
        int full = ab_fem_dofmap_full(ab_beam_dofmap(b), i), slot = full % AB_BEAM_NODE_DOF;
        int internal = full >= AB_BEAM_NODE_DOF * ab_beam_n_nodes(b); /* flt's inner torsion/axial DOFs */
        d[i] = !internal && (slot == AB_BEAM_VS || slot == AB_BEAM_WS || slot == AB_BEAM_PHI) ? 1.0 / h : 1.0;
      }
      M2 = scaled(ctx, ab_beam_M(b), d);
      K2 = scaled(ctx, ab_beam_Ke(b), d);
      W2 = scaled(ctx, ab_beam_Komega(b), d);
      if (ab_modal_sym_create(ctx, M2, K2, W2, &mo, &s2) == AB_OK && ab_modal_result_create(ctx, n, 10, &r2) == AB_OK &&
          ab_modal_sym_solve(ctx, s2, 1.0, 0.0, r2) == AB_OK)
        err2 = fabs(r2->omega[0] - exact) / exact;
      ab_modal_sym_destroy(&s2);
      ab_modal_result_destroy(&r2);
      ab_fem_matrix_destroy(&M2);
      ab_fem_matrix_destroy(&K2);
      ab_fem_matrix_destroy(&W2);
      free(d);
    }
    printf("%8d %7d %10.4f %10.4f %10.4f %10.4f %8.4f %10.4f %9.1f %8ld %8ld %11.3e %11.3e", ne, ab_beam_n_dof(b),
           t1 - t0, tf, te, t2 - t0, c1 - c0, c2 - c0, mem, f1 - f0, f2 - f1, err, err2);
    if (n_prev) printf(" %8.2f", log((c2 - c0) / t_prev) / log((double)ne / n_prev));
    printf("\n%8s user/sys CPU s: assembly %.3f / %.3f, solve %.3f / %.3f\n", "", u1 - u0, k1 - k0, u2 - u1, k2 - k1);
    t_prev = c2 - c0;
    n_prev = ne;
    ab_modal_sym_destroy(&s);
    ab_modal_result_destroy(&r);
    ab_beam_destroy(&b);
  }
  printf(
      "wall seconds (factor/eigen: modal's statistics), total_cpu = process CPU seconds of assembly + solve;\n"
      "growth = log(total_cpu ratio) / log(size ratio) (target <= 1.2); err = |omega_1 - exact| / exact;\n"
      "err_1F_scl: same with the rotational DOFs scaled by the element length; flt_asm, flt_sol: minor page faults\n"
      "(first touch of fresh memory, 4 KiB each) in assembly and in create + solve. Run with "
      "OPENBLAS_NUM_THREADS=1.\n");
  ab_ctx_destroy(&ctx);
  return 0;
}
