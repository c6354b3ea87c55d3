/* modal/gyro.c: gyroscopic and damped modes, first-order ARPACK/UMFPACK against closed forms and dense dggev.
 *
 * 1. Point mass m on a radial spring k_r and a tangential spring k_t in a frame rotating at Omega (the classical
 *    rotating-frame oscillator, e.g. Meirovitch, "Methods of Analytical Dynamics", 1970, sec. 3.9; Genta,
 *    "Dynamics of Rotating Systems", 2005, sec. 2.3):  m(u'' - 2 Omega v' - Omega^2 u) + k_r u = 0,
 *    m(v'' + 2 Omega u' - Omega^2 v) + k_t v = 0. With a = k_r - m Omega^2, b = k_t - m Omega^2 the frequencies solve
 *    m^2 w^4 - (m (a + b) + 4 m^2 Omega^2) w^2 + a b = 0: the Coriolis coupling splits the two frequencies apart.
 *    Fifty such oscillators with different springs make a block-diagonal problem of 100 DOF.
 * 2. Modal damping zeta on the undamped modes (Omega = 0): each mode has damping ratio zeta exactly and damped
 *    frequency omega sqrt(1 - zeta^2) (single-DOF result, e.g. Meirovitch, "Fundamentals of Vibrations", 2001, eq 2.52).
 * 3. ARPACK (dnaupd, shift-invert, UMFPACK) equals dense LAPACKE dggev on the same matrices (1e-8), with Rayleigh
 *    damping and Coriolis.
 * 4. Complex shapes (ab_modal_result_complex): x = shape + i shape_im solves (-omega^2 M + i omega Omega G + K) x = 0
 *    (the undamped gyroscopic case of 1: u and v in quadrature, so shape_im is not small), the largest component real.
 */
#include "ab_test.h"

#include "fem/ab_fem.h"
#include "modal/ab_modal.h"

#define NB 50

static void build(ab_ctx *ctx, double m, ab_fem_matrix **M, ab_fem_matrix **Ke, ab_fem_matrix **Kw, ab_fem_matrix **G,
                  double *kr, double *kt) {
  ab_fem_triplet *tm, *tk, *tw, *tg;
  int n = 2 * NB;
  ab_fem_triplet_create(ctx, n, 4 * n, &tm);
  ab_fem_triplet_create(ctx, n, 4 * n, &tk);
  ab_fem_triplet_create(ctx, n, 4 * n, &tw);
  ab_fem_triplet_create(ctx, n, 4 * n, &tg);
  for (int b = 0; b < NB; b++) {
    int u = 2 * b, v = 2 * b + 1;
    kr[b] = 400.0 * (1 + b) * (1 + 0.37 * b);
    kt[b] = 300.0 * (1 + b) * (1 + 0.11 * b); /* > m Omega^2: every oscillator stable */
    ab_fem_triplet_add(ctx, tm, u, u, m);
    ab_fem_triplet_add(ctx, tm, v, v, m);
    ab_fem_triplet_add(ctx, tk, u, u, kr[b]);
    ab_fem_triplet_add(ctx, tk, v, v, kt[b]);
    ab_fem_triplet_add(ctx, tw, u, u, -m);
    ab_fem_triplet_add(ctx, tw, v, v, -m);
    ab_fem_triplet_add(ctx, tg, u, v, -2 * m);
    ab_fem_triplet_add(ctx, tg, v, u, 2 * m);
  }
  ab_fem_matrix_from_triplet(ctx, tm, M);
  ab_fem_matrix_from_triplet(ctx, tk, Ke);
  ab_fem_matrix_from_triplet(ctx, tw, Kw);
  ab_fem_matrix_from_triplet(ctx, tg, G);
  ab_fem_triplet_destroy(&tm);
  ab_fem_triplet_destroy(&tk);
  ab_fem_triplet_destroy(&tw);
  ab_fem_triplet_destroy(&tg);
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_fem_matrix *M = NULL, *Ke = NULL, *Kw = NULL, *G = NULL;
  double kr[NB], kt[NB], m = 2.5, Omega = 7.0, exact[2 * NB];
  ab_modal_opts o;
  ab_modal_gyro *g = NULL, *gd = NULL;
  ab_modal_result *ra = NULL, *rd = NULL;
  const int nm = 10;
  ab_ctx_create(&ctx);
  build(ctx, m, &M, &Ke, &Kw, &G, kr, kt);
  AB_TEST_CHECK(ab_ctx_error_count(ctx) == 0, "matrices built");

  /* 1. Coriolis-coupled point masses: closed form */
  for (int b = 0; b < NB; b++) {
    double a = kr[b] - m * Omega * Omega, c = kt[b] - m * Omega * Omega;
    double B = m * (a + c) + 4 * m * m * Omega * Omega, disc = sqrt(B * B - 4 * m * m * a * c);
    exact[2 * b] = sqrt((B - disc) / (2 * m * m));
    exact[2 * b + 1] = sqrt((B + disc) / (2 * m * m));
  }
  qsort(exact, 2 * NB, sizeof exact[0], cmp);
  ab_modal_opts_default(&o);
  o.n_modes = nm;
  AB_TEST_CHECK(ab_modal_gyro_create(ctx, M, Ke, Kw, G, NULL, &o, &g) == AB_OK, "gyro solver created");
  ab_modal_result_create(ctx, 2 * NB, nm, &ra);
  AB_TEST_CHECK(ab_modal_gyro_solve(ctx, g, 1.0, Omega, NULL, ra) == AB_OK, "ARPACK gyroscopic solve");
  AB_TEST_CHECK(ra->n == nm, "%d modes", ra->n);
  for (int k = 0; k < ra->n; k++) {
    /* exact quartic roots: agreement to the ARPACK tolerance (1e-13) times conditioning, 1e-9 */
    AB_TEST_REL(ra->omega[k], exact[k], 1e-9, "Coriolis-coupled frequency vs closed form");
    AB_TEST_NEAR(ra->zeta[k], 0.0, 1e-9, "undamped gyroscopic system: zero damping");
    AB_TEST_CHECK(ra->residual[k] < 1e-10, "residual %.2e", ra->residual[k]);
  }
  /* without Coriolis the lowest pair would be sqrt(b/m): the coupling moves it, check the effect is real */
  {
    double a0 = kt[0] - m * Omega * Omega;
    AB_TEST_CHECK(fabs(ra->omega[0] - sqrt(a0 / m)) > 1e-3 * ra->omega[0], "Coriolis changes the lowest frequency (%.6f vs %.6f)",
                  ra->omega[0], sqrt(a0 / m));
  }

  /* 4. complex shapes of 1: residual of the quadratic problem with the complex vector, computed here from the
   *    matrices (1e-10, as the solver's own residual above); a rotating-frame oscillator's mode is elliptic, so the
   *    imaginary part is of the order of the real part (> 0.1 of its norm) */
  AB_TEST_CHECK(ra->shape_im == NULL, "no imaginary parts unless asked for");
  AB_TEST_CHECK(ab_modal_result_complex(ctx, ra) == AB_OK && ra->shape_im, "complex shapes enabled");
  AB_TEST_CHECK(ab_modal_gyro_solve(ctx, g, 1.0, Omega, NULL, ra) == AB_OK, "gyroscopic solve, complex shapes");
  {
    int n = 2 * NB;
    double mr[2 * NB], mi[2 * NB], kr_[2 * NB], ki[2 * NB], gr[2 * NB], gi[2 * NB];
    for (int k = 0; k < ra->n; k++) {
      const double *xr = ra->shape + (size_t)k * n, *xi = ra->shape_im + (size_t)k * n;
      double w = ra->omega[k], rr = 0, nk = 0, nr = 0, ni = 0, big = 0;
      int ib = 0;
      ab_fem_matrix_mult(M, 1.0, xr, 0.0, mr);
      ab_fem_matrix_mult(M, 1.0, xi, 0.0, mi);
      ab_fem_matrix_mult(Ke, 1.0, xr, 0.0, kr_);
      ab_fem_matrix_mult(Kw, Omega * Omega, xr, 1.0, kr_);
      ab_fem_matrix_mult(Ke, 1.0, xi, 0.0, ki);
      ab_fem_matrix_mult(Kw, Omega * Omega, xi, 1.0, ki);
      ab_fem_matrix_mult(G, Omega, xr, 0.0, gr);
      ab_fem_matrix_mult(G, Omega, xi, 0.0, gi);
      for (int i = 0; i < n; i++) {
        double re = -w * w * mr[i] - w * gi[i] + kr_[i], im = -w * w * mi[i] + w * gr[i] + ki[i];
        rr += re * re + im * im;
        nk += kr_[i] * kr_[i] + ki[i] * ki[i];
        nr += xr[i] * xr[i];
        ni += xi[i] * xi[i];
        if (hypot(xr[i], xi[i]) > big) big = hypot(xr[i], xi[i]), ib = i;
      }
      AB_TEST_CHECK(sqrt(rr) <= 1e-10 * sqrt(nk), "mode %d: complex residual %.2e of |K x|", k + 1, sqrt(rr / nk));
      AB_TEST_CHECK(sqrt(ni) > 0.1 * sqrt(nr), "mode %d: imaginary part %.3g of the real part", k + 1, sqrt(ni / nr));
      AB_TEST_CHECK(fabs(xi[ib]) <= 1e-14 * big, "mode %d: largest component real (%.2e)", k + 1, xi[ib]);
    }
  }

  /* 2. modal damping at Omega = 0: zeta exactly, damped frequency omega sqrt(1 - zeta^2) */
  {
    ab_modal_damping dp;
    double z = 0.05;
    ab_modal_damping_default(&dp);
    dp.n_zeta = 1;
    dp.zeta = &z;
    AB_TEST_CHECK(ab_modal_gyro_solve(ctx, g, 1.0, 0.0, &dp, ra) == AB_OK, "modal-damping solve");
    for (int k = 0; k < ra->n; k++) {
      double w0 = 0;
      /* undamped frequencies at Omega = 0 are sqrt(k/m) sorted */
      double all[2 * NB];
      for (int b = 0; b < NB; b++) {
        all[2 * b] = sqrt(kr[b] / m);
        all[2 * b + 1] = sqrt(kt[b] / m);
      }
      qsort(all, 2 * NB, sizeof all[0], cmp);
      w0 = all[k];
      AB_TEST_REL(ra->zeta[k], z, 1e-8, "modal damping ratio recovered (Woodbury path)");
      AB_TEST_REL(ra->omega[k], w0 * sqrt(1 - z * z), 1e-8, "damped frequency omega sqrt(1 - zeta^2)");
    }
  }

  /* 3. ARPACK vs dense dggev with Rayleigh damping and Coriolis */
  {
    ab_modal_damping dp;
    ab_modal_opts od = o;
    ab_modal_damping_default(&dp);
    AB_TEST_CHECK(ab_modal_rayleigh_from_pairs(ctx, 2.0, 0.02, 8.0, 0.04, &dp.eta, &dp.lambda) == AB_OK, "Rayleigh pairs");
    /* seed 004 eq 6: zeta(omega) = eta/(2 omega) + lambda omega/2 reproduces both pairs */
    AB_TEST_REL(dp.eta / (2 * 2 * AB_PI * 2.0) + dp.lambda * 2 * AB_PI * 2.0 / 2, 0.02, 1e-12, "Rayleigh pair 1");
    AB_TEST_REL(dp.eta / (2 * 2 * AB_PI * 8.0) + dp.lambda * 2 * AB_PI * 8.0 / 2, 0.04, 1e-12, "Rayleigh pair 2");
    od.method = AB_MODAL_DENSE;
    ab_modal_gyro_create(ctx, M, Ke, Kw, G, NULL, &od, &gd);
    ab_modal_result_create(ctx, 2 * NB, nm, &rd);
    AB_TEST_CHECK(ab_modal_gyro_solve(ctx, g, 1.0, Omega, &dp, ra) == AB_OK, "ARPACK damped gyroscopic");
    AB_TEST_CHECK(ab_modal_gyro_solve(ctx, gd, 1.0, Omega, &dp, rd) == AB_OK, "dense dggev damped gyroscopic");
    for (int k = 0; k < nm && k < ra->n && k < rd->n; k++) {
      /* issue acceptance: ARPACK/UMFPACK equals dense dggev within 1e-8 */
      AB_TEST_REL(ra->omega[k], rd->omega[k], 1e-8, "ARPACK vs dggev frequency");
      AB_TEST_NEAR(ra->zeta[k], rd->zeta[k], 1e-8, "ARPACK vs dggev damping ratio");
    }
  }
  /* errors: ask for too many modes in the result */
  {
    ab_modal_result *small = NULL;
    ab_modal_result_create(ctx, 2 * NB, 2, &small);
    AB_TEST_CHECK(ab_modal_gyro_solve(ctx, g, 1.0, Omega, NULL, small) == AB_E_USAGE, "undersized result refused");
    ab_modal_result_destroy(&small);
    ab_ctx_clear(ctx);
  }
  /* errors: an explicit ncv below what dnaupd needs (ncv >= nev + 2, ARPACK dnaupd.f; nev = 2 n_modes + 2 = 34 for
   * 16 modes) is refused at create with the range, not left to fail with "info -3" at the solve; ncv = nev + 2 = 36,
   * the boundary, is accepted and its solve gives the closed-form frequencies of part 1 */
  {
    ab_modal_gyro *gn = NULL;
    ab_modal_result *rn = NULL;
    ab_modal_opts on;
    char buf[512];
    ab_modal_opts_default(&on);
    on.n_modes = 16;
    on.ncv = 35;
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_modal_gyro_create(ctx, M, Ke, Kw, G, NULL, &on, &gn) == AB_E_USAGE && gn == NULL,
                  "ncv = nev + 1 refused");
    buf[0] = '\0';
    if (ab_ctx_error_count(ctx) > 0) ab_err_format(ab_ctx_error_get(ctx, ab_ctx_error_count(ctx) - 1), buf, sizeof buf);
    AB_TEST_CHECK(
        strcmp(buf,
               "aeroblade: error: ncv = 35 is too small for 16 gyroscopic modes: ARPACK (dnaupd) is asked for nev = "
               "2 n_modes + 2 = 34 eigenvalues of the first-order system and needs nev + 2 .. 2 n (36 .. 200) "
               "Arnoldi vectors: raise ncv, or set it to 0 for the automatic choice") == 0,
        "ncv message: %s", buf);
    on.ncv = 20; /* raised to 30, still < 36: the message says so */
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_modal_gyro_create(ctx, M, Ke, Kw, G, NULL, &on, &gn) == AB_E_USAGE && gn == NULL,
                  "ncv = 20 refused");
    buf[0] = '\0';
    if (ab_ctx_error_count(ctx) > 0) ab_err_format(ab_ctx_error_get(ctx, ab_ctx_error_count(ctx) - 1), buf, sizeof buf);
    AB_TEST_CHECK(strstr(buf, "error: ncv = 20 is too small for 16 gyroscopic modes: ") &&
                      strstr(buf, "(36 .. 200) Arnoldi vectors (values below 30 are raised to 30): raise ncv"),
                  "ncv message (raised): %s", buf);
    on.ncv = 36;
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_modal_gyro_create(ctx, M, Ke, Kw, G, NULL, &on, &gn) == AB_OK, "ncv = nev + 2 accepted");
    ab_modal_result_create(ctx, 2 * NB, on.n_modes, &rn);
    AB_TEST_CHECK(gn && rn && ab_modal_gyro_solve(ctx, gn, 1.0, Omega, NULL, rn) == AB_OK, "solve with ncv = nev + 2");
    for (int k = 0; rn && k < rn->n; k++) /* closed form of part 1, same 1e-9 */
      AB_TEST_REL(rn->omega[k], exact[k], 1e-9, "ncv = nev + 2: Coriolis-coupled frequency vs closed form");
    ab_modal_result_destroy(&rn);
    ab_modal_gyro_destroy(&gn);
    ab_ctx_clear(ctx);
  }
  ab_modal_result_destroy(&ra);
  ab_modal_result_destroy(&rd);
  ab_modal_gyro_destroy(&g);
  ab_modal_gyro_destroy(&gd);
  ab_fem_matrix_destroy(&M);
  ab_fem_matrix_destroy(&Ke);
  ab_fem_matrix_destroy(&Kw);
  ab_fem_matrix_destroy(&G);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
