/* Benchmark: a fan-diagram sweep without re-assembly (K(Omega) = H Ke + Omega^2 Komega, symbolic factorisation once).
 * Issue target: a 50-element blade, 100 rotor speeds, 12 modes: the whole sweep under 0.2 s on one core (process start
 * excluded); per-point cost at most 1/20 of a fresh single-speed solve (assembly + analysis + factorisation + eigen).
 * Usage: bench_fan [MODEL.yaml] [POINTS] [REPS] [nofull]  (defaults: examples/bo105.yaml, 100, 5; "nofull" skips the
 * comparison sweep with a full solve at every point, for profiling: valgrind --tool=callgrind bench_fan MODEL 20 1 nofull).
 * "One core" as the issue asks: OPENBLAS_NUM_THREADS=1 build/tests/bench_fan/bench_fan (with OpenBLAS's default
 * threads the small LAPACK calls of each point pay thread hand-offs, and helper-thread time is not in thread CPU).
 * Prints its figures. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "beam/ab_beam.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

/* Thread CPU time: on a shared machine it is the stable figure (wall time of a long run is stretched by other
 * processes, a short run often fits in one time slice). Wall times are printed too. */
static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double wall(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void print_err(ab_ctx *ctx) {
  char buf[1024];
  for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
    ab_err_format(ab_ctx_error_get(ctx, i), buf, sizeof buf);
    fprintf(stderr, "%s\n", buf);
  }
}

int main(int argc, char **argv) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  ab_beam *beam = NULL;
  ab_beam_opts bo;
  ab_modal_opts mo;
  ab_modal_sweep_opts so;
  ab_modal_sym *sym = NULL;
  ab_modal_sweep *sw = NULL;
  ab_modal_result *res = NULL;
  const int ne = 50, nm = 12;
  const int np = argc > 2 ? atoi(argv[2]) : 100, reps = argc > 3 ? atoi(argv[3]) : 5, cmp = !(argc > 4);
  double Om[1000], H[1000], t_fresh = 1e30, t_sweep = 1e30, w_fresh = 1e30, w_sweep = 1e30;
  const char *path = argc > 1 ? argv[1] : "examples/bo105.yaml";
  if (np < 3 || np > 1000 || reps < 1) {
    fprintf(stderr, "bench_fan: POINTS must be 3..1000 and REPS >= 1\n");
    return 1;
  }
  ab_ctx_create(&ctx);
  if (ab_input_model_read(ctx, path, &model) != AB_OK) {
    print_err(ctx);
    fprintf(stderr, "bench_fan: run from the repository root or give a model path\n");
    return 1;
  }
  ab_beam_opts_default(&bo);
  bo.n_elements = ne;
  for (int i = 0; i < np; i++) {
    Om[i] = 1.2 * model->rotor.omega * i / (np - 1);
    H[i] = 1.0;
  }
  ab_modal_opts_default(&mo);
  ab_modal_sweep_opts_default(&so);
  so.n_track = nm;
  mo.n_modes = nm + so.n_extra;
  /* a fresh single-speed solve: assembly, symbolic analysis, factorisation, eigen extraction */
  for (int r = 0; r < reps; r++) {
    double t0 = now(), w0 = wall();
    if (ab_beam_create(ctx, model, &bo, &beam) || ab_modal_sym_create(ctx, ab_beam_M(beam), ab_beam_Ke(beam), ab_beam_Komega(beam), &mo, &sym) ||
        ab_modal_result_create(ctx, ab_beam_n_dof(beam), mo.n_modes, &res) || ab_modal_sym_solve(ctx, sym, 1.0, model->rotor.omega, res)) {
      print_err(ctx);
      return 2;
    }
    double t = now() - t0, w = wall() - w0;
    if (t < t_fresh) t_fresh = t;
    if (w < w_fresh) w_fresh = w;
    if (r == reps - 1)
      printf("  (last fresh solve: factor %.3f ms, eigen %.3f ms, %d restarts, %d operator applications, %d factorisations)\n",
             1e3 * res->stats.seconds_factor, 1e3 * res->stats.seconds_eigen, res->stats.iterations, res->stats.n_op,
             res->stats.n_factor);
    ab_modal_result_destroy(&res);
    ab_modal_sym_destroy(&sym);
    if (r < reps - 1) ab_beam_destroy(&beam);
  }
  /* the sweep on the assembled blade: symbolic work once, then only numeric refactorisation per point */
  for (int r = 0; r < reps; r++) {
    double t0 = now(), w0 = wall();
    if (ab_modal_sym_create(ctx, ab_beam_M(beam), ab_beam_Ke(beam), ab_beam_Komega(beam), &mo, &sym) ||
        ab_modal_sweep_run(ctx, sym, ab_beam_M(beam), ab_beam_dof_kind(beam), np, H, Om, &so, &sw)) {
      print_err(ctx);
      return 2;
    }
    double t = now() - t0, w = wall() - w0;
    if (t < t_sweep) t_sweep = t;
    if (w < w_sweep) w_sweep = w;
    if (r < reps - 1) ab_modal_sweep_destroy(&sw);
    ab_modal_sym_destroy(&sym);
  }
  printf("bench_fan: %s, %d elements (%d DOF), %d rotor speeds, %d tracked modes (+%d for matching), best of %d\n", path, ne,
         ab_beam_n_dof(beam), np, nm, so.n_extra, reps);
  printf("  times are thread CPU (wall in brackets), best of %d\n", reps);
  printf("  fresh single-speed solve (assemble + analyse + factor + eigen): %8.3f ms  [%8.3f]\n", 1e3 * t_fresh, 1e3 * w_fresh);
  printf("  whole sweep (%d points, MAC tracking included):                 %8.3f ms  [%8.3f]  (target < 200 ms)\n", np,
         1e3 * t_sweep, 1e3 * w_sweep);
  printf("  per point:                                                     %8.3f ms = 1/%.1f of a fresh solve (target 1/20)\n",
         1e3 * t_sweep / np, t_fresh / (t_sweep / np));
  printf("  weak MAC steps: %d, crossings found: %d, full solves %d of %d points, basis %d vectors, max residual %.2e\n",
         sw->n_weak, sw->n_crossings, sw->n_full, np, sw->basis_size, sw->max_residual);
  /* accuracy of the fast path: the same sweep with a full solve at every point */
  if (cmp) {
    ab_modal_sweep *full = NULL;
    ab_modal_sweep_opts fo = so;
    double worst = 0, wmac = 1;
    double t0 = now();
    fo.fast = 0;
    ab_modal_sym_create(ctx, ab_beam_M(beam), ab_beam_Ke(beam), ab_beam_Komega(beam), &mo, &sym);
    if (ab_modal_sweep_run(ctx, sym, ab_beam_M(beam), ab_beam_dof_kind(beam), np, H, Om, &fo, &full)) {
      print_err(ctx);
      return 2;
    }
    double tf = now() - t0;
    for (int i = 0; i < np * nm; i++) worst = fmax(worst, fabs(sw->omega[i] - full->omega[i]) / full->omega[i]);
    for (int i = 0; i < np * nm; i++) wmac = fmin(wmac, sw->mac[i]);
    printf("  same sweep with a full ARPACK solve at every point:            %8.3f ms; largest frequency difference %.2e\n",
           1e3 * tf, worst);
    ab_modal_sweep_destroy(&full);
    ab_modal_sym_destroy(&sym);
  }
  ab_modal_sweep_destroy(&sw);
  ab_beam_destroy(&beam);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return 0;
}
