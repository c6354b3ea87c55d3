/* The aeroelastic linear time-invariant model (ab_coupling_lti_build, docs/theory.md "Linear model") of the GHM rotor
 * (examples/ghm.yaml: 4 hingeless blades, 8 modes, Peters-HaQuang inflow) against the nonlinear loop:
 *   1. hover: its steady-state gain D - C A^-1 B equals the quasi-static derivatives of the periodic response
 *      (ab_coupling_derivatives, central differences of the loop's one-revolution averages) within 1 % (issue 14's
 *      acceptance) on every derivative larger than 1e-4 of its output's largest;
 *   2. hover: the response of the thrust and the torque to a 0.2 deg collective step, LTI (exact discretisation by
 *      the matrix exponential) against the nonlinear loop stepped from its periodic state: peak and settled values
 *      within 5 % (issue 14);
 *   3. forward flight mu 0.2: the time-averaged model's principal derivatives (Z and Q by theta_0 and w, Z by
 *      theta_1s) against the periodic response's: thrust within 3 %, torque within 6 % (measured 0.2-1.3 % and
 *      3.0-4.9 %: the averaged model drops the coupling of the blade harmonics, which the torque, a product of in-plane
 *      and out-of-plane harmonics, feels most); the largest error over all derivatives is reported.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ab_test.h"
#include "ab_test_ctx.h"
#include "coupling/coupling_impl.h"

#define GHM AB_EXAMPLES_DIR "/ghm.yaml"

/* G = D - C A^-1 B (no x nu, column-major) */
static int steady_gain(const ab_coupling_lti *L, double *G) {
  const int nx = L->nx, nu = L->nu, no = L->no;
  double *A = NULL, *X = NULL;
  lapack_int *ip = NULL;
  int ok = 0;
  ab_ctx *ctx = NULL;
  ab_status st = ab_ctx_create(&ctx);
  AB_ALLOC(A, (size_t)nx * nx);
  AB_ALLOC(X, (size_t)nx * nu);
  AB_ALLOC(ip, nx);
  memcpy(A, L->A, (size_t)nx * nx * sizeof *A);
  memcpy(X, L->B, (size_t)nx * nu * sizeof *X);
  ok = LAPACKE_dgesv(LAPACK_COL_MAJOR, nx, nu, A, nx, ip, X, nx) == 0;
  for (int k = 0; k < no; k++)
    for (int i = 0; i < nu; i++) {
      double g = L->D[k + (size_t)i * no];
      for (int j = 0; j < nx; j++) g -= L->C[k + (size_t)j * no] * X[j + (size_t)i * nx];
      G[k + (size_t)i * no] = g;
    }
cleanup:
  (void)st;
  ab_free(A);
  ab_free(X);
  ab_free(ip);
  ab_ctx_destroy(&ctx);
  return ok;
}

/* the largest relative error of the gain against the derivatives over the entries above 1e-4 of their output's
 * largest derivative (the rest is round-off of a zero by symmetry) */
static double gain_error(const double *G, int no, const ab_coupling_derivs *dv, int *kw, int *iw) {
  double e = 0.0;
  for (int k = 0; k < AB_COUPLING_DERIV_NOUT; k++) {
    double mx = 0.0;
    for (int i = 0; i < AB_COUPLING_LTI_NIN; i++) mx = fmax(mx, fabs(dv->d[k][i]));
    for (int i = 0; i < AB_COUPLING_LTI_NIN; i++) {
      if (fabs(dv->d[k][i]) < 1e-4 * mx) continue;
      const double r = fabs(G[k + (size_t)i * no] - dv->d[k][i]) / fabs(dv->d[k][i]);
      if (r > e) e = r, *kw = k, *iw = i;
    }
  }
  return e;
}

static ab_status make_rotor(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_blade *bl, double mu,
                            ab_coupling_rotor **rot) {
  ab_status st = ab_coupling_rotor_create(ctx, model, bl->red, NULL, rot);
  if (st == AB_OK) ab_coupling_rotor_set_flight(*rot, mu, 0.0);
  if (st == AB_OK) st = ab_coupling_rotor_init(ctx, *rot, 0.0, 1);
  return st;
}

/* the LTI's response y(t) - y0 to a step du of input iu at the sampling times t_k = k dt (k = 1..nt) into out
 * (nt x no): x_{k+1} = Phi x_k + Gam du with [Phi Gam] from the exponential of [[A, B du], [0, 0]] dt */
static int lti_step(const ab_coupling_lti *L, int iu, double du, double dt, int nt, double *out) {
  const int nx = L->nx, m = nx + 1, no = L->no;
  double M[200 * 200], E[200 * 200], x[200], xn[200], work[40 * 200 * 4];
  int ipiv[200];
  if (m > 200 || ab_coupling_expm_work_size(m) > sizeof work / sizeof work[0]) return 0;
  memset(M, 0, sizeof M);
  for (int c = 0; c < nx; c++)
    for (int k = 0; k < nx; k++) M[k + (size_t)c * m] = L->A[k + (size_t)c * nx] * dt;
  for (int k = 0; k < nx; k++) M[k + (size_t)nx * m] = L->B[k + (size_t)iu * nx] * du * dt;
  if (ab_coupling_expm(m, M, E, work, ipiv)) return 0;
  for (int k = 0; k < nx; k++) x[k] = 0.0;
  for (int t = 0; t < nt; t++) {
    for (int k = 0; k < nx; k++) {
      double s = E[k + (size_t)nx * m];
      for (int j = 0; j < nx; j++) s += E[k + (size_t)j * m] * x[j];
      xn[k] = s;
    }
    memcpy(x, xn, (size_t)nx * sizeof *x);
    for (int o = 0; o < no; o++) {
      double y = L->D[o + (size_t)iu * no] * du;
      for (int j = 0; j < nx; j++) y += L->C[o + (size_t)j * no] * x[j];
      out[(size_t)t * no + o] = y;
    }
  }
  return 1;
}

/* the rotor's collective changed by du (rad), a step: the multistep history restarted */
static void collective_step(ab_coupling_rotor *rot, double du) {
  ab_coupling_controls c;
  ab_coupling_rotor_get_controls(rot, &c);
  c.collective += du;
  ab_coupling_rotor_set_controls(rot, &c);
  ab_coupling_rotor_restart(rot);
}

static void hover(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_blade *bl) {
  ab_coupling_rotor *rot = NULL;
  ab_coupling_lti *L = NULL;
  ab_coupling_derivs dv;
  ab_status st = make_rotor(ctx, model, bl, 0.0, &rot);
  if (st == AB_OK) st = ab_coupling_lti_build(ctx, rot, NULL, &L);
  AB_TEST_CHECK(st == AB_OK, "hover LTI: %s", ab_test_first_error(ctx));
  if (st != AB_OK) goto done;
  AB_TEST_CHECK(!L->averaged && L->samples == 1, "hover of an axisymmetric rotor: exact, one azimuth");
  double G[AB_COUPLING_LTI_NOUT * AB_COUPLING_LTI_NIN];
  AB_TEST_CHECK(steady_gain(L, G), "steady gain");
  /* the step response first (the derivatives leave the rotor at its periodic state too) */
  {
    const double du = 0.2 * AB_DEG;
    const int spr = ab_coupling_rotor_steps_per_rev(rot), revs = 8, nt = revs * spr, no = L->no;
    const double dt = ab_coupling_rotor_dpsi(rot) / ab_coupling_rotor_omega(rot);
    static double lin[8 * 360 * AB_COUPLING_LTI_NOUT], non[8 * 360 * 2];
    AB_TEST_CHECK(nt <= 8 * 360 && lti_step(L, 6, du, dt, nt, lin), "LTI step response");
    collective_step(rot, du);
    ab_coupling_output o;
    for (int t = 0; t < nt && st == AB_OK; t++) {
      st = ab_coupling_rotor_step(ctx, rot);
      if (st == AB_OK) st = ab_coupling_rotor_get(ctx, rot, &o);
      non[2 * t] = o.hub_fixed[2] - L->y0[2];
      non[2 * t + 1] = -o.hub_fixed[5] - L->y0[6];
    }
    AB_TEST_CHECK(st == AB_OK, "nonlinear step response: %s", ab_test_first_error(ctx));
    const int outs[2] = {2, 6};
    for (int q = 0; q < 2 && st == AB_OK; q++) {
      double pl = 0.0, pn = 0.0;
      int tl = 0, tn = 0;
      for (int t = 0; t < nt; t++) {
        if (fabs(lin[(size_t)t * no + outs[q]]) > fabs(pl)) pl = lin[(size_t)t * no + outs[q]], tl = t;
        if (fabs(non[2 * t + q]) > fabs(pn)) pn = non[2 * t + q], tn = t;
      }
      const double sl = lin[(size_t)(nt - 1) * no + outs[q]], sn = non[2 * (nt - 1) + q];
      printf(
          "collective step %.1f deg, %s: peak LTI %.2f at %.3f s, loop %.2f at %.3f s; after %d revolutions LTI "
          "%.2f, loop %.2f\n",
          du / AB_DEG, q ? "torque Q [N m]" : "thrust Z [N]", pl, (tl + 1) * dt, pn, (tn + 1) * dt, revs, sl, sn);
      AB_TEST_REL(pl, pn, 0.05, "step response peak, LTI vs the loop (issue 14: 5 %)");
      AB_TEST_REL(sl, sn, 0.05, "step response settled value, LTI vs the loop (issue 14: 5 %)");
    }
    collective_step(rot, -du);
  }
  st = ab_coupling_derivatives(ctx, rot, NULL, &dv);
  AB_TEST_CHECK(st == AB_OK, "hover derivatives: %s", ab_test_first_error(ctx));
  if (st == AB_OK) {
    int kw = 0, iw = 0;
    const double e = gain_error(G, L->no, &dv, &kw, &iw);
    printf(
        "hover: %d states; steady gain vs the derivatives: largest error %.3f %% (%s by %s: %.6g vs %.6g); Z_w "
        "%.2f (%.2f) N s/m, Z_theta0 %.1f (%.1f) N/rad\n",
        L->nx, 100.0 * e, ab_coupling_deriv_output_name(kw), ab_coupling_deriv_input_name(iw),
        G[kw + (size_t)iw * L->no], dv.d[kw][iw], G[2 + 2 * L->no], dv.d[2][2], G[2 + 6 * L->no], dv.d[2][6]);
    AB_TEST_CHECK(e <= 0.01, "hover: D - C A^-1 B = the derivatives within 1 %% (issue 14): %.3f %%", 100.0 * e);
  }
done:
  ab_coupling_lti_destroy(&L);
  ab_coupling_rotor_destroy(&rot);
  ab_ctx_clear(ctx);
}

static void forward(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_blade *bl) {
  ab_coupling_rotor *rot = NULL;
  ab_coupling_lti *L = NULL;
  ab_coupling_derivs dv;
  ab_status st = make_rotor(ctx, model, bl, 0.2, &rot);
  if (st == AB_OK) st = ab_coupling_lti_build(ctx, rot, NULL, &L);
  if (st == AB_OK) st = ab_coupling_derivatives(ctx, rot, NULL, &dv);
  AB_TEST_CHECK(st == AB_OK, "mu 0.2 LTI and derivatives: %s", ab_test_first_error(ctx));
  if (st == AB_OK) {
    double G[AB_COUPLING_LTI_NOUT * AB_COUPLING_LTI_NIN];
    int kw = 0, iw = 0;
    AB_TEST_CHECK(L->averaged && steady_gain(L, G), "forward flight: time-averaged");
    const double e = gain_error(G, L->no, &dv, &kw, &iw);
    printf("mu 0.2: %d azimuths averaged; steady gain vs the derivatives: largest error %.1f %% (%s by %s)\n",
           L->samples, 100.0 * e, ab_coupling_deriv_output_name(kw), ab_coupling_deriv_input_name(iw));
    const int pk[5][2] = {{2, 6}, {2, 2}, {6, 6}, {6, 2}, {2, 8}};
    for (int p = 0; p < 5; p++) {
      const int k = pk[p][0], i = pk[p][1];
      printf("  %s_%s: time-averaged LTI %.6g, periodic response %.6g\n", ab_coupling_deriv_output_name(k),
             ab_coupling_deriv_input_name(i), G[k + (size_t)i * L->no], dv.d[k][i]);
      AB_TEST_REL(G[k + (size_t)i * L->no], dv.d[k][i], k == 6 ? 0.06 : 0.03,
                  "forward flight principal derivative (thrust 3 %, torque 6 %: the averaged model drops the harmonic "
                  "coupling)");
    }
    /* with the derivatives given, D is corrected: the model's steady gain is the rotor's; its response to a 0.2 deg
     * collective step settles where the loop's revolution mean does (5 %) */
    ab_coupling_lti *Lg = NULL;
    ab_coupling_lti_opts lo;
    ab_coupling_lti_opts_default(&lo);
    lo.gain = &dv;
    st = ab_coupling_lti_build(ctx, rot, &lo, &Lg);
    AB_TEST_CHECK(st == AB_OK && Lg->gain_matched && steady_gain(Lg, G), "gain-matched LTI: %s",
                  ab_test_first_error(ctx));
    if (st == AB_OK) {
      const double eg = gain_error(G, Lg->no, &dv, &kw, &iw);
      printf("mu 0.2 gain-matched: D changed by up to %.2f %% of an output's largest derivative; gain error %.2g\n",
             100.0 * Lg->gain_change, eg);
      AB_TEST_CHECK(eg <= 1e-8, "gain-matched steady gain = the derivatives (%.2g)", eg);
      const double du = 0.2 * AB_DEG;
      const int spr = ab_coupling_rotor_steps_per_rev(rot), revs = 8, nt = revs * spr, no = Lg->no;
      const double dt = ab_coupling_rotor_dpsi(rot) / ab_coupling_rotor_omega(rot);
      static double lin[8 * 360 * AB_COUPLING_LTI_NOUT];
      AB_TEST_CHECK(nt <= 8 * 360 && lti_step(Lg, 6, du, dt, nt, lin), "forward-flight LTI step");
      collective_step(rot, du);
      ab_coupling_output o;
      double mz = 0.0, ml = 0.0;
      for (int t = 0; t < nt && st == AB_OK; t++) {
        st = ab_coupling_rotor_step(ctx, rot);
        if (st == AB_OK) st = ab_coupling_rotor_get(ctx, rot, &o);
        if (t >= nt - spr) {
          mz += (o.hub_fixed[2] - Lg->y0[2]) / spr;
          ml += (o.hub_fixed[3] - Lg->y0[3]) / spr;
        }
      }
      AB_TEST_CHECK(st == AB_OK, "forward-flight loop step: %s", ab_test_first_error(ctx));
      const double lz = lin[(size_t)(nt - 1) * no + 2], ll = lin[(size_t)(nt - 1) * no + 3];
      printf(
          "mu 0.2 collective step, revolution 8: thrust LTI %.2f, loop %.2f N; roll moment LTI %.2f, loop %.2f N m "
          "(derivatives x step: %.2f N, %.2f N m)\n",
          lz, mz, ll, ml, dv.d[2][6] * du, dv.d[3][6] * du);
      AB_TEST_REL(lz, mz, 0.05, "forward flight: thrust after the step, gain-matched LTI vs the loop (5 %)");
    }
    ab_coupling_lti_destroy(&Lg);
  }
  ab_coupling_lti_destroy(&L);
  ab_coupling_rotor_destroy(&rot);
  ab_ctx_clear(ctx);
}

/* governed rotor speed: the speed joins the states and the drive torque the inputs; the governor's integral action
 * brings the speed back, so the steady gains by the controls are the fixed-speed derivatives' (1 %), and a collective
 * step of the governed loop matches the LTI's (5 %) */
static void governed(ab_ctx *ctx, ab_input_model *model, const ab_coupling_blade *bl) {
  ab_coupling_rotor *rot = NULL;
  ab_coupling_lti *L = NULL;
  ab_coupling_derivs dv;
  model->rotor.speed_dof = AB_INPUT_SPEED_GOVERNED;
  model->rotor.inertia = 2000.0;
  model->rotor.gov_gain = 2.0e4;
  model->rotor.gov_integral = 1.0e4;
  model->rotor.gov_torque_max = 1.0e6;
  ab_status st = make_rotor(ctx, model, bl, 0.0, &rot);
  if (st == AB_OK) st = ab_coupling_lti_build(ctx, rot, NULL, &L);
  if (st == AB_OK) st = ab_coupling_derivatives(ctx, rot, NULL, &dv);
  AB_TEST_CHECK(st == AB_OK, "governed LTI: %s", ab_test_first_error(ctx));
  if (st == AB_OK) {
    int has_speed = 0, has_lead = 0;
    for (int k = 0; k < L->nx; k++) {
      has_speed |= strcmp(L->state_names[k], "rotor speed") == 0;
      has_lead |= strcmp(L->state_names[k], "rotor azimuth lead") == 0;
    }
    AB_TEST_CHECK(
        L->speed_free && L->nu == 10 && has_speed && has_lead && strcmp(ab_coupling_lti_input_name(9), "Q_drive") == 0,
        "the speed states and the drive-torque input (%d states, %d inputs)", L->nx, L->nu);
    double G[AB_COUPLING_LTI_NOUT * AB_COUPLING_LTI_NIN_MAX];
    AB_TEST_CHECK(steady_gain(L, G), "governed steady gain");
    printf("governed: Z_theta0 %.1f (fixed speed %.1f), Q_theta0 %.1f (%.1f), Z_Qdrive %.3g N per N m\n", G[2 + 6 * 10],
           dv.d[2][6], G[6 + 6 * 10], dv.d[6][6], G[2 + 9 * 10]);
    AB_TEST_REL(G[2 + 6 * 10], dv.d[2][6], 0.01, "governed: steady thrust per collective = fixed-speed derivative");
    AB_TEST_REL(G[6 + 6 * 10], dv.d[6][6], 0.01, "governed: steady torque per collective = fixed-speed derivative");
    /* the governed loop's collective step */
    const double du = 0.2 * AB_DEG;
    const int spr = ab_coupling_rotor_steps_per_rev(rot), revs = 8, nt = revs * spr, no = L->no;
    const double dt = ab_coupling_rotor_dpsi(rot) / ab_coupling_rotor_omega(rot);
    static double lin[8 * 360 * AB_COUPLING_LTI_NOUT], non[8 * 360];
    AB_TEST_CHECK(nt <= 8 * 360 && lti_step(L, 6, du, dt, nt, lin), "governed LTI step response");
    st = ab_coupling_rotor_set_speed_free(ctx, rot, 1, L->y0[6]);
    collective_step(rot, du);
    ab_coupling_output o;
    for (int t = 0; t < nt && st == AB_OK; t++) {
      st = ab_coupling_rotor_step(ctx, rot);
      if (st == AB_OK) st = ab_coupling_rotor_get(ctx, rot, &o);
      non[t] = o.hub_fixed[2] - L->y0[2];
    }
    AB_TEST_CHECK(st == AB_OK, "governed loop step: %s", ab_test_first_error(ctx));
    double pl = 0.0, pn = 0.0;
    for (int t = 0; t < nt; t++) {
      if (fabs(lin[(size_t)t * no + 2]) > fabs(pl)) pl = lin[(size_t)t * no + 2];
      if (fabs(non[t]) > fabs(pn)) pn = non[t];
    }
    printf(
        "governed collective step: thrust peak LTI %.2f, loop %.2f N; after %d revolutions %.2f, %.2f N; speed %.5f "
        "rad/s\n",
        pl, pn, revs, lin[(size_t)(nt - 1) * no + 2], non[nt - 1], o.omega);
    AB_TEST_REL(pl, pn, 0.05, "governed step peak, LTI vs the loop (5 %)");
    AB_TEST_REL(lin[(size_t)(nt - 1) * no + 2], non[nt - 1], 0.05, "governed step after 8 revolutions (5 %)");
  }
  model->rotor.speed_dof = AB_INPUT_SPEED_FIXED;
  ab_coupling_lti_destroy(&L);
  ab_coupling_rotor_destroy(&rot);
  ab_ctx_clear(ctx);
}

/* a body that differs between x and y (pitch and roll) makes even the hover's multiblade system periodic: the model is
 * then averaged, and exact again once the body is made isotropic (as stability's eigen method requires) */
static void body(ab_ctx *ctx) {
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_status st = ab_input_model_read(ctx, AB_EXAMPLES_DIR "/ghm_body.yaml", &model);
  if (st == AB_OK) st = ab_coupling_blade_build(ctx, model, NULL, 0, 0.0, 0.0, &bl);
  for (int iso = 0; iso < 2 && st == AB_OK; iso++) {
    ab_coupling_rotor *rot = NULL;
    ab_coupling_lti *L = NULL;
    if (iso)
      for (int p = 0; p < 2; p++) {
        model->body.mass[2 * p + 1] = model->body.mass[2 * p];
        model->body.stiffness[2 * p + 1] = model->body.stiffness[2 * p];
        model->body.damping[2 * p + 1] = model->body.damping[2 * p];
      }
    st = make_rotor(ctx, model, bl, 0.0, &rot);
    if (st == AB_OK) st = ab_coupling_lti_build(ctx, rot, NULL, &L);
    AB_TEST_CHECK(st == AB_OK && L->averaged == !iso,
                  "GHM on a%s body in hover: the linear model is %s (averaged %d, %d azimuths)",
                  iso ? "n isotropic" : "n anisotropic", iso ? "exact" : "averaged", L ? L->averaged : -1,
                  L ? L->samples : 0);
    ab_coupling_lti_destroy(&L);
    ab_coupling_rotor_destroy(&rot);
  }
  AB_TEST_CHECK(st == AB_OK, "body models: %s", ab_test_first_error(ctx));
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  ab_ctx_clear(ctx);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_ctx_create(&ctx);
  ab_status st = ab_input_model_read(ctx, GHM, &model);
  if (st == AB_OK) st = ab_coupling_blade_build(ctx, model, NULL, 0, 0.0, 0.0, &bl);
  AB_TEST_CHECK(st == AB_OK, "GHM blade: %s", ab_test_first_error(ctx));
  if (st == AB_OK) {
    hover(ctx, model, bl);
    forward(ctx, model, bl);
    governed(ctx, model, bl);
  }
  body(ctx);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
