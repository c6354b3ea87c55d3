/* The aeroelastic loop on rotors that break explicit integration and plain fixed-point iteration: the exponential
 * integrator (any kept mode at the model's step), Newton shooting for the periodic state, trim on top of it.
 * Model A (tests/coupling/data/model_a.yaml): a rigid, centrally hinged blade on a lag spring, linear lift, no drag,
 * uniform inflow; its kept elastic modes at ~545 and ~1760 /rev stop RK4 and ABM4 at dpsi = 2 deg.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ab_test.h"
#include "ab_test_ctx.h"
#include "coupling/ab_coupling.h"
#include "coupling/coupling_impl.h"

#define DATA_DIR AB_EXAMPLES_DIR "/../tests/coupling/data"

static void print_res(const char *what, const ab_coupling_rev *rv) {
  printf("%s: Newton residuals", what);
  for (int k = 0; k < rv->n_res; k++) printf(" %.3e", rv->res[k]);
  printf(" (%d iterations, %d monodromy evaluations, %d revolutions in all)\n", rv->newton, rv->jacobians, rv->revs);
}

/* Newton shooting on the GHM (examples/ghm.yaml): hover at the model's collective and mu = 0.3 at its wind-tunnel
 * trim (CT 0.0065); Newton's local convergence shown by the residual sequence */
static void test_shooting_ghm(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red) {
  const double mus[2] = {0.0, 0.3};
  const ab_coupling_controls ctl[2] = {{8.0 * AB_DEG, 0.0, 0.0}, {8.5827 * AB_DEG, 2.0469 * AB_DEG, -4.6923 * AB_DEG}};
  for (int k = 0; k < 2; k++) {
    ab_coupling_rotor *rot = NULL;
    ab_coupling_rev rv;
    ab_coupling_periodic_opts po;
    ab_coupling_periodic_opts_default(&po);
    po.tol = 1e-10;
    po.equilibrium = 0; /* shooting also in hover */
    memset(&rv, 0, sizeof rv);
    ab_status st = ab_coupling_rotor_create(ctx, model, red, NULL, &rot);
    if (st == AB_OK) {
      ab_coupling_rotor_set_flight(rot, mus[k], 0.0);
      ab_coupling_rotor_set_controls(rot, &ctl[k]);
      st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
    }
    if (st == AB_OK) st = ab_coupling_rotor_periodic(ctx, rot, &po, &rv);
    char what[64];
    snprintf(what, sizeof what, "GHM mu %.1f periodic", mus[k]);
    AB_TEST_CHECK(st == AB_OK, "%s by Newton shooting (%s)", what, ab_status_name(st));
    if (st != AB_OK) ab_test_print_errors(ctx);
    print_res(what, &rv);
    AB_TEST_CHECK(rv.newton >= 1 && rv.newton <= 10, "%s: %d Newton iterations (at most 10)", what, rv.newton);
    /* the last two steps (above round-off, 1e-13): order >= 1.5, res_{k+1} <= res_k^1.5 (the global phase at mu 0.3
     * crosses the non-smooth stall and reverse-flow loads and is slower) */
    for (int i = rv.n_res - 3; i + 1 < rv.n_res; i++)
      if (i >= 0 && rv.res[i + 1] > 1e-13)
        AB_TEST_CHECK(rv.res[i + 1] <= pow(rv.res[i], 1.5), "%s: superlinear step %d: %.3e <= %.3e^1.5", what, i,
                      rv.res[i + 1], rv.res[i]);
    /* the averaging revolution after Newton returns to the periodic state */
    AB_TEST_CHECK(rv.change <= 1e-8, "%s: change over the averaging revolution %.3e", what, rv.change);
    if (k == 0 && st == AB_OK) {
      /* hover as an equilibrium (AUTO): the same state as the shooting's, in 1/20 of the right-hand sides */
      ab_coupling_rotor *r2 = NULL;
      ab_coupling_rev r2v;
      const int ny = ab_coupling_rotor_n_state(rot);
      double ys[512], ye[512];
      ab_coupling_rotor_state_get(rot, ys);
      po.equilibrium = 1;
      st = ab_coupling_rotor_create(ctx, model, red, NULL, &r2);
      if (st == AB_OK) {
        ab_coupling_rotor_set_controls(r2, &ctl[k]);
        st = ab_coupling_rotor_init(ctx, r2, 0.0, 1);
      }
      if (st == AB_OK) st = ab_coupling_rotor_periodic(ctx, r2, &po, &r2v);
      AB_TEST_CHECK(st == AB_OK && r2v.equilibrium, "GHM hover: AUTO solves the equilibrium (%s)", ab_status_name(st));
      if (st == AB_OK && ny <= 512) {
        ab_coupling_rotor_state_get(r2, ye);
        double d = 0.0, sc = 0.0;
        for (int i = 0; i < ny; i++) {
          d = fmax(d, fabs(ye[i] - ys[i]));
          sc = fmax(sc, fabs(ys[i]));
        }
        printf(
            "GHM hover: equilibrium (%d Newton iterations, change %.2e) against shooting: max |dy| %.3e (max |y| "
            "%.3g)\n",
            r2v.newton, r2v.change, d, sc);
        AB_TEST_CHECK(d <= 1e-7 * sc, "GHM hover: equilibrium state = shooting state (1e-7 of max |y|: %.3e)", d);
      }
      ab_coupling_rotor_destroy(&r2);
    }
    ab_coupling_rotor_destroy(&rot);
  }
}

/* Periodic hover state of the GHM with integrator integ at dpsi (deg) */
static ab_status ghm_periodic(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red,
                              ab_coupling_integrator integ, double dpsi, double mu, ab_coupling_rev *rv) {
  ab_coupling_rotor *rot = NULL;
  ab_coupling_opts o;
  ab_coupling_periodic_opts po;
  ab_coupling_opts_default(&o);
  o.integrator = integ;
  o.dpsi = dpsi * AB_DEG;
  ab_coupling_periodic_opts_default(&po);
  po.tol = 1e-10;
  const ab_coupling_controls c = {8.0 * AB_DEG, mu > 0.0 ? 2.0 * AB_DEG : 0.0, mu > 0.0 ? -3.0 * AB_DEG : 0.0};
  ab_status st = ab_coupling_rotor_create(ctx, model, red, &o, &rot);
  if (st == AB_OK) {
    ab_coupling_rotor_set_flight(rot, mu, 0.0);
    ab_coupling_rotor_set_controls(rot, &c);
    st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  }
  if (st == AB_OK) st = ab_coupling_rotor_periodic(ctx, rot, &po, rv);
  if (st != AB_OK) ab_test_print_errors(ctx);
  ab_coupling_rotor_destroy(&rot);
  return st;
}

/* GHM periodic results of the exponential integrator against RK4 at dpsi = 0.25 deg (a converged reference: RK4's
 * error there is ~(1/8)^4 of its 2-deg error, < 1e-8 relative) */
static void test_etd_vs_rk4(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red) {
  const double mus[2] = {0.0, 0.2};
  for (int k = 0; k < 2; k++) {
    ab_coupling_rev ref, e025, e2;
    ab_status st = ghm_periodic(ctx, model, red, AB_COUPLING_RK4, 0.25, mus[k], &ref);
    if (st == AB_OK) st = ghm_periodic(ctx, model, red, AB_COUPLING_ETD, 0.25, mus[k], &e025);
    if (st == AB_OK) st = ghm_periodic(ctx, model, red, AB_COUPLING_ETD, 2.0, mus[k], &e2);
    AB_TEST_CHECK(st == AB_OK, "GHM mu %.1f periodic states (%s)", mus[k], ab_status_name(st));
    if (st != AB_OK) continue;
    const double b = fabs(ref.beta0);
    printf(
        "GHM mu %.1f: RK4 0.25 deg CT %.10f beta0 %.8f beta1c %.8f beta1s %.8f deg\n"
        "             ETD 0.25 deg CT %.10f beta0 %.8f beta1c %.8f beta1s %.8f deg\n"
        "             ETD 2 deg    CT %.10f beta0 %.8f beta1c %.8f beta1s %.8f deg (CT rel. error %.2e)\n",
        mus[k], ref.ct, ref.beta0 / AB_DEG, ref.beta1c / AB_DEG, ref.beta1s / AB_DEG, e025.ct, e025.beta0 / AB_DEG,
        e025.beta1c / AB_DEG, e025.beta1s / AB_DEG, e2.ct, e2.beta0 / AB_DEG, e2.beta1c / AB_DEG, e2.beta1s / AB_DEG,
        fabs(e2.ct - ref.ct) / ref.ct);
    /* issue acceptance: steady results equal to 1e-6 (relative; flapping harmonics relative to beta_0) */
    AB_TEST_CHECK(fabs((e025.ct) - (ref.ct)) <= (1e-6) * fabs(ref.ct),
                  "GHM mu %.1f: ETD = RK4 at 0.25 deg, CT: %.10g vs %.10g", mus[k], (double)(e025.ct),
                  (double)(ref.ct));
    AB_TEST_CHECK(fabs((e025.beta0) - (ref.beta0)) <= (1e-6) * fabs(ref.beta0),
                  "GHM mu %.1f: ETD = RK4 at 0.25 deg, beta_0: %.10g vs %.10g", mus[k], (double)(e025.beta0),
                  (double)(ref.beta0));
    AB_TEST_CHECK(fabs((e025.beta1c) - (ref.beta1c)) <= (1e-6 * b),
                  "GHM mu %.1f: ETD = RK4 at 0.25 deg, beta_1c: %.10g vs %.10g", mus[k], (double)(e025.beta1c),
                  (double)(ref.beta1c));
    AB_TEST_CHECK(fabs((e025.beta1s) - (ref.beta1s)) <= (1e-6 * b),
                  "GHM mu %.1f: ETD = RK4 at 0.25 deg, beta_1s: %.10g vs %.10g", mus[k], (double)(e025.beta1s),
                  (double)(ref.beta1s));
  }
}

static ab_status model_a(ab_ctx *ctx, const char *file, int n_modes, ab_input_model **m, ab_coupling_blade **bl) {
  ab_status st = ab_input_model_read(ctx, file, m);
  if (st == AB_OK) st = ab_coupling_blade_build(ctx, *m, NULL, n_modes, 0.0, 0.0, bl);
  if (st != AB_OK) ab_test_print_errors(ctx);
  return st;
}

/* The model A files of the trim tests: 2 modes undamped and with 2 % damping, 4 and 6 modes */
static const char *const model_a_files[4] = {DATA_DIR "/model_a.yaml", DATA_DIR "/model_a_damped.yaml",
                                             DATA_DIR "/model_a.yaml", DATA_DIR "/model_a.yaml"};
static const int model_a_modes[4] = {2, 2, 4, 6};

/* Model A case k trimmed to CT ct at advance ratio mu (errors printed). */
static ab_status trim_model_a(ab_ctx *ctx, int k, double ct, double mu, ab_coupling_trim_result *tr) {
  ab_input_model *mod = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_trim_opts to;
  ab_status st = model_a(ctx, model_a_files[k], model_a_modes[k], &mod, &bl);
  if (st == AB_OK) st = ab_coupling_rotor_create(ctx, mod, bl->red, NULL, &rot);
  if (st == AB_OK) {
    ab_coupling_rotor_set_flight(rot, mu, 0.0);
    st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  }
  ab_coupling_trim_opts_default(&to);
  to.ct = ct;
  if (st == AB_OK) st = ab_coupling_trim(ctx, rot, &to, tr);
  if (st != AB_OK) ab_test_print_errors(ctx);
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&mod);
  return st;
}

/* Model A hover trim to CT 0.005 with 2 (undamped, 2 % damped), 4 and 6 kept modes: blade-element momentum theory of
 * the rigid, centrally hinged blade (linear lift, uniform inflow, no tip loss; Johnson, Helicopter Theory, 1980,
 * sec. 2.4 and 5.4): theta_0 = 6 CT / (sigma a) + (3/2) sqrt(CT / 2), beta_0 = gamma (theta_0 / 8 - lambda / 6) with
 * nu = 1. The 40-station midpoint quadrature of the blade element and the discrete azimuth leave ~0.2 % on
 * theta_0: 1 % and 2 % (issue acceptance) */
static void test_model_a_trim(ab_ctx *ctx) {
  const int *nm = model_a_modes;
  double theta2 = 0.0;
  const double ct = 0.005, R = 5.0, c = 0.3, a = 5.73, rho = 1.225, m = 8.0, Nb = 4.0;
  const double sigma = Nb * c / (AB_PI * R), lam = sqrt(ct / 2.0), Ib = m * R * R * R / 3.0;
  const double gamma = rho * a * c * R * R * R * R / Ib;
  const double theta_cf = 6.0 * ct / (sigma * a) + 1.5 * lam, beta_cf = gamma * (theta_cf / 8.0 - lam / 6.0);
  for (int k = 0; k < 4; k++) {
    ab_coupling_trim_result tr;
    const ab_status st = trim_model_a(ctx, k, ct, 0.0, &tr);
    AB_TEST_CHECK(st == AB_OK, "model A, %d modes%s: hover trim (%s)", nm[k], k == 1 ? ", 2 %% damping" : "",
                  ab_status_name(st));
    if (st == AB_OK) {
      const double th = tr.controls.collective, b0 = tr.rev.beta0;
      printf(
          "model A, %d modes%s: theta_0 %.5f deg (closed form %.5f, %+.3f %%), beta_0 %.5f deg (closed form %.5f, "
          "%+.3f %%), %d iterations\n",
          nm[k], k == 1 ? " (2 % damping)" : "", th / AB_DEG, theta_cf / AB_DEG, 100.0 * (th / theta_cf - 1.0),
          b0 / AB_DEG, beta_cf / AB_DEG, 100.0 * (b0 / beta_cf - 1.0), tr.iterations);
      AB_TEST_CHECK(fabs((th) - (theta_cf)) <= (0.01) * fabs(theta_cf),
                    "model A, %d modes: collective vs blade-element momentum theory: %.10g vs %.10g", nm[k],
                    (double)(th), (double)(theta_cf));
      AB_TEST_CHECK(fabs((b0) - (beta_cf)) <= (0.02) * fabs(beta_cf),
                    "model A, %d modes: coning vs gamma (theta_0/8 - lambda/6): %.10g vs %.10g", nm[k], (double)(b0),
                    (double)(beta_cf));
      if (k == 0) theta2 = th;
      if (k >= 2)
        AB_TEST_CHECK(fabs((th) - (theta2)) <= (0.002) * fabs(theta2),
                      "model A: %d-mode collective = 2-mode collective within 0.2 %%: %.10g vs %.10g", nm[k],
                      (double)(th), (double)(theta2));
    }
  }
}

/* Model A wind-tunnel trim at mu = 0.2 (CT 0.005, zero 1/rev flapping) with 2 (undamped, 2 % damped), 4 and 6 modes:
 * the rigid-blade closed forms with uniform momentum inflow lambda = CT / (2 sqrt(mu^2 + lambda^2)) (Johnson,
 * Helicopter Theory, 1980, sec. 5.4; nu = 1, no twist, no shaft tilt): theta_1s = -((8/3) mu theta_0 - 2 mu lambda) /
 * (1 + 3/2 mu^2); beta_0 = gamma (theta_0 (1 + mu^2) / 8 + mu theta_1s / 6 - lambda / 6), theta_1c = (4/3) mu beta_0 /
 * (1 + mu^2 / 2); CT / (sigma a) = (theta_0 (1/3 + mu^2/2) + mu theta_1s / 2 - lambda / 2) / 2 solved for theta_0.
 * Measured: theta_0 +1.0 %, theta_1s +1.4 % (+0.3 % at the trim's own theta_0), theta_1c +2.8 % (the 40-station
 * quadrature, the physical reverse-flow lift and the exact inflow angles against the small-angle forms; hover:
 * -0.2 %): tolerances 1.5 %, 2 % (1 %), 4 % (3 %). */
static void test_model_a_forward(ab_ctx *ctx) {
  const int *nm = model_a_modes;
  const double ct = 0.005, mu = 0.2, R = 5.0, c = 0.3, a = 5.73, rho = 1.225, m = 8.0;
  const double sigma = 4.0 * c / (AB_PI * R), gamma = rho * a * c * pow(R, 4) / (m * pow(R, 3) / 3.0);
  double lam = 0.01;
  for (int it = 0; it < 50; it++) lam = ct / (2.0 * sqrt(mu * mu + lam * lam));
  /* theta_0 and theta_1s from the thrust and the sine balance together (linear in theta_0) */
  const double k1s = 1.0 + 1.5 * mu * mu;
  const double th0 = (2.0 * ct / (sigma * a) + lam / 2.0 - mu * (2.0 * mu * lam) / (2.0 * k1s)) /
                     (1.0 / 3.0 + mu * mu / 2.0 - mu * (8.0 / 3.0 * mu) / (2.0 * k1s));
  const double th1s = -(8.0 / 3.0 * mu * th0 - 2.0 * mu * lam) / k1s;
  const double b0 = gamma * (th0 * (1.0 + mu * mu) / 8.0 + mu * th1s / 6.0 - lam / 6.0);
  const double th1c = 4.0 / 3.0 * mu * b0 / (1.0 + mu * mu / 2.0);
  for (int k = 0; k < 4; k++) {
    ab_coupling_trim_result tr;
    const ab_status st = trim_model_a(ctx, k, ct, mu, &tr);
    AB_TEST_CHECK(st == AB_OK, "model A, %d modes%s: wind-tunnel trim at mu 0.2 (%s)", nm[k], k == 1 ? ", damped" : "",
                  ab_status_name(st));
    if (st == AB_OK) {
      const ab_coupling_controls *x = &tr.controls;
      printf(
          "model A, %d modes%s, mu 0.2: theta_0 %.4f (%.4f), theta_1c %.4f (%.4f), theta_1s %.4f (%.4f) deg "
          "(closed forms in brackets), %d iterations\n",
          nm[k], k == 1 ? " (2 % damping)" : "", x->collective / AB_DEG, th0 / AB_DEG, x->cyclic_c / AB_DEG,
          th1c / AB_DEG, x->cyclic_s / AB_DEG, th1s / AB_DEG, tr.iterations);
      /* each relation also at the trim's own controls: the sine balance and the coning-cosine balance */
      const double s_own = -(8.0 / 3.0 * mu * x->collective - 2.0 * mu * lam) / k1s;
      const double b_own = gamma * (x->collective * (1.0 + mu * mu) / 8.0 + mu * x->cyclic_s / 6.0 - lam / 6.0);
      const double c_own = 4.0 / 3.0 * mu * b_own / (1.0 + mu * mu / 2.0);
      printf("  at the trim's own controls: theta_1s %.4f, theta_1c %.4f deg\n", s_own / AB_DEG, c_own / AB_DEG);
      AB_TEST_CHECK(fabs(x->collective / th0 - 1.0) <= 0.015, "model A %d modes mu 0.2: theta_0 %.5f vs %.5f", nm[k],
                    x->collective, th0);
      AB_TEST_CHECK(fabs(x->cyclic_s / th1s - 1.0) <= 0.02 && fabs(x->cyclic_s / s_own - 1.0) <= 0.01,
                    "model A %d modes mu 0.2: theta_1s %.5f vs %.5f (closed form), %.5f (at its theta_0)", nm[k],
                    x->cyclic_s, th1s, s_own);
      AB_TEST_CHECK(fabs(x->cyclic_c / th1c - 1.0) <= 0.04 && fabs(x->cyclic_c / c_own - 1.0) <= 0.03,
                    "model A %d modes mu 0.2: theta_1c %.5f vs %.5f (closed form), %.5f (at its controls)", nm[k],
                    x->cyclic_c, th1c, c_own);
    }
  }
}

/* Model A, 6 modes, collective 8 deg from rest, 20 revolutions at dpsi 2 and 0.5 deg: no divergence, the same mean
 * CT over the last revolution (1e-3, issue acceptance). RK4 at 2 deg is refused before running, naming the mode
 * and its largest stable step (RK4 on the imaginary axis: |omega h| <= 2 sqrt(2)). */
static void test_model_a_sim(ab_ctx *ctx) {
  ab_input_model *mod = NULL;
  ab_coupling_blade *bl = NULL;
  double ct[2] = {0.0, 0.0};
  ab_status st = model_a(ctx, DATA_DIR "/model_a.yaml", 6, &mod, &bl);
  AB_TEST_CHECK(st == AB_OK, "model A, 6 modes");
  if (st != AB_OK) return;
  const double dps[2] = {2.0, 0.5};
  for (int k = 0; k < 2 && st == AB_OK; k++) {
    ab_coupling_rotor *rot = NULL;
    ab_coupling_opts o;
    ab_coupling_sim_summary sum;
    ab_coupling_opts_default(&o);
    o.dpsi = dps[k] * AB_DEG;
    st = ab_coupling_rotor_create(ctx, mod, bl->red, &o, &rot);
    const ab_coupling_controls c = {8.0 * AB_DEG, 0.0, 0.0};
    if (st == AB_OK) {
      ab_coupling_rotor_set_controls(rot, &c);
      st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
    }
    if (st == AB_OK) st = ab_coupling_simulate(ctx, rot, 20, NULL, &sum);
    AB_TEST_CHECK(st == AB_OK && !sum.diverged, "model A, 6 modes, simulate at dpsi %g deg (%s)", dps[k],
                  ab_status_name(st));
    if (st == AB_OK)
      ct[k] = sum.last.ct;
    else
      ab_test_print_errors(ctx);
    ab_coupling_rotor_destroy(&rot);
  }
  printf("model A, 6 modes, collective 8 deg: mean CT %.8f at dpsi 2 deg, %.8f at 0.5 deg\n", ct[0], ct[1]);
  AB_TEST_CHECK(fabs((ct[0]) - (ct[1])) <= (1e-3) * fabs(ct[1]),
                "model A, 6 modes: mean CT at dpsi 2 and 0.5 deg: %.10g vs %.10g", (double)(ct[0]), (double)(ct[1]));
  /* RK4 refused */
  ab_ctx_clear(ctx);
  ab_coupling_rotor *rot = NULL;
  ab_coupling_opts o;
  ab_coupling_opts_default(&o);
  o.integrator = AB_COUPLING_RK4;
  st = ab_coupling_rotor_create(ctx, mod, bl->red, &o, &rot);
  char buf[1024] = "";
  if (ab_ctx_error_count(ctx) > 0) ab_err_format(ab_ctx_error_get(ctx, 0), buf, sizeof buf);
  printf("RK4 with 6 modes at 2 deg: %s\n", buf);
  AB_TEST_CHECK(st == AB_E_USAGE && !rot, "RK4 with modes at 1760/rev refused before running (%s)", ab_status_name(st));
  const char *p = strstr(buf, "largest stable step is dpsi = ");
  double dmax = p ? atof(p + strlen("largest stable step is dpsi = ")) : 0.0;
  const double nu_max = bl->red->freq[5] / bl->red->omega_ref;
  AB_TEST_CHECK(strstr(buf, "kept mode 6") != NULL, "the message names the highest mode");
  /* the undamped 1766/rev mode: RK4's imaginary-axis limit 2 sqrt(2) (the 0.1 %/rev growth allowance adds ~0.1 %) */
  AB_TEST_CHECK(fabs((dmax) - (2.0 * sqrt(2.0) / nu_max / AB_DEG)) <= (3e-3) * fabs(2.0 * sqrt(2.0) / nu_max / AB_DEG),
                "largest stable RK4 dpsi vs 2 sqrt(2) / nu: %.10g vs %.10g", (double)(dmax),
                (double)(2.0 * sqrt(2.0) / nu_max / AB_DEG));
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&mod);
  ab_ctx_clear(ctx);
}

/* GHM wind-tunnel trim to CT 0.0065 up to mu = 0.35 (issue acceptance) */
static void test_ghm_trim(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red) {
  const double mus[4] = {0.1, 0.2, 0.3, 0.35};
  for (int k = 0; k < 4; k++) {
    ab_coupling_rotor *rot = NULL;
    ab_coupling_trim_opts to;
    ab_coupling_trim_result tr;
    ab_status st = ab_coupling_rotor_create(ctx, model, red, NULL, &rot);
    if (st == AB_OK) {
      ab_coupling_rotor_set_flight(rot, mus[k], 0.0);
      st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
    }
    ab_coupling_trim_opts_default(&to);
    to.ct = 0.0065;
    if (st == AB_OK) st = ab_coupling_trim(ctx, rot, &to, &tr);
    AB_TEST_CHECK(st == AB_OK && tr.converged, "GHM wind-tunnel trim at mu %.2f (%s)", mus[k], ab_status_name(st));
    if (st == AB_OK)
      printf(
          "GHM trim mu %.2f: theta_0 %.4f theta_1c %.4f theta_1s %.4f deg, %d iterations, residuals %.2e %.2e %.2e\n",
          mus[k], tr.controls.collective / AB_DEG, tr.controls.cyclic_c / AB_DEG, tr.controls.cyclic_s / AB_DEG,
          tr.iterations, tr.residual[0], tr.residual[1], tr.residual[2]);
    else
      ab_test_print_errors(ctx);
    ab_coupling_rotor_destroy(&rot);
  }
}

/* A GHM rotor at advance ratio mu and controls c, at rest (inflow from momentum). */
static ab_status ghm_rotor_at(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red, double mu,
                              const ab_coupling_controls *c, ab_coupling_rotor **rot) {
  ab_status st = ab_coupling_rotor_create(ctx, model, red, NULL, rot);
  if (st == AB_OK) {
    ab_coupling_rotor_set_flight(*rot, mu, 0.0);
    ab_coupling_rotor_set_controls(*rot, c);
    st = ab_coupling_rotor_init(ctx, *rot, 0.0, 1);
  }
  return st;
}

/* The linearised Newton Jacobian (periodic opts approx_jacobian, as `aeroblade stability` runs it) on the GHM at
 * mu = 0.2 (ghm_periodic's controls): the periodic state of forward-difference Newton (both to 1e-10) in fewer
 * revolutions; and a wind-tunnel trim started from a previous trim's Jacobian (trim opts n_jacobian) reaches its
 * controls. (At mu = 0.3 and test_shooting_ghm's controls, deep in retreating-blade stall, the two Newton paths
 * end on periodic states 3e-4 apart, each with a residual below 1e-11: the map is not smooth there.) */
static void test_ghm_linearised(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red) {
  const ab_coupling_controls ctl = {8.0 * AB_DEG, 2.0 * AB_DEG, -3.0 * AB_DEG};
  double ys[2][512];
  ab_coupling_rev rv[2];
  int ny = 0;
  for (int k = 0; k < 2; k++) {
    ab_coupling_rotor *rot = NULL;
    ab_coupling_periodic_opts po;
    ab_coupling_periodic_opts_default(&po);
    po.tol = 1e-10;
    po.reuse_jacobian = k;
    po.approx_jacobian = k ? 16 : 0;
    ab_status st = ghm_rotor_at(ctx, model, red, 0.2, &ctl, &rot);
    if (st == AB_OK) st = ab_coupling_rotor_periodic(ctx, rot, &po, &rv[k]);
    AB_TEST_CHECK(st == AB_OK, "GHM mu 0.2 periodic, %s Jacobian (%s)", k ? "linearised" : "forward-difference",
                  ab_status_name(st));
    if (st != AB_OK) ab_test_print_errors(ctx);
    ny = rot ? ab_coupling_rotor_n_state(rot) : 0;
    if (st == AB_OK && ny <= 512) ab_coupling_rotor_state_get(rot, ys[k]);
    print_res(k ? "GHM mu 0.2, linearised Jacobian" : "GHM mu 0.2, forward differences", &rv[k]);
    ab_coupling_rotor_destroy(&rot);
  }
  if (ny > 0 && ny <= 512) {
    double d = 0.0, sc = 0.0;
    for (int i = 0; i < ny; i++) {
      d = fmax(d, fabs(ys[1][i] - ys[0][i]));
      sc = fmax(sc, fabs(ys[0][i]));
    }
    printf("GHM mu 0.2: linearised-Jacobian state against forward differences' max |dy| %.3e (max |y| %.3g)\n", d, sc);
    AB_TEST_CHECK(d <= 1e-7 * sc, "GHM mu 0.2: linearised Jacobian, the same periodic state (1e-7 of max |y|: %.3e)",
                  d);
  }
  AB_TEST_CHECK(rv[1].revs < rv[0].revs, "GHM mu 0.2: the linearised Jacobian saves revolutions (%d < %d)", rv[1].revs,
                rv[0].revs);
  /* trim twice: the second from the first's Jacobian, a degree of collective off */
  ab_coupling_trim_result tr[2];
  for (int k = 0; k < 2; k++) {
    ab_coupling_rotor *rot = NULL;
    ab_coupling_trim_opts to;
    ab_coupling_trim_opts_default(&to);
    to.ct = 0.0065;
    to.continuation = 0.0;
    to.periodic.approx_jacobian = 16;
    ab_coupling_controls c = ctl;
    if (k == 1) {
      to.n_jacobian = tr[0].n_jacobian;
      memcpy(to.jacobian, tr[0].jacobian, sizeof to.jacobian);
      c = tr[0].controls;
      c.collective += 1.0 * AB_DEG;
    }
    ab_status st = ghm_rotor_at(ctx, model, red, 0.2, &c, &rot);
    if (st == AB_OK) st = ab_coupling_trim(ctx, rot, &to, &tr[k]);
    AB_TEST_CHECK(st == AB_OK && tr[k].converged && tr[k].n_jacobian == 3, "GHM mu 0.2 trim %d (%s), its Jacobian", k,
                  ab_status_name(st));
    if (st != AB_OK) ab_test_print_errors(ctx);
    ab_coupling_rotor_destroy(&rot);
    if (st != AB_OK) return;
  }
  const double dc = fmax(fabs(tr[1].controls.collective - tr[0].controls.collective),
                         fmax(fabs(tr[1].controls.cyclic_c - tr[0].controls.cyclic_c),
                              fabs(tr[1].controls.cyclic_s - tr[0].controls.cyclic_s)));
  printf("GHM mu 0.2 trim from the previous Jacobian: %d iterations (first trim %d), controls %.2e deg apart\n",
         tr[1].iterations, tr[0].iterations, dc / AB_DEG);
  /* both within the trim's tolerances (CT 1e-7, beta 1e-6 rad): controls to about 1e-5 rad */
  AB_TEST_CHECK(dc <= 1e-3 * AB_DEG, "GHM mu 0.2: the trim from the previous Jacobian, the same controls (%.2e deg)",
                dc / AB_DEG);
}

/* Model A, 2 undamped modes (no drag: the lag mode has no damping at all): Newton shooting from rest. */
static void test_model_a_periodic(ab_ctx *ctx) {
  ab_input_model *mod = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_coupling_rev rv;
  ab_coupling_periodic_opts po;
  memset(&rv, 0, sizeof rv);
  ab_status st = model_a(ctx, DATA_DIR "/model_a.yaml", 2, &mod, &bl);
  if (st == AB_OK) st = ab_coupling_rotor_create(ctx, mod, bl->red, NULL, &rot);
  if (st == AB_OK) st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  ab_coupling_periodic_opts_default(&po);
  if (st == AB_OK) st = ab_coupling_rotor_periodic(ctx, rot, &po, &rv);
  AB_TEST_CHECK(st == AB_OK, "model A, undamped lag: periodic state (%s)", ab_status_name(st));
  if (st != AB_OK) ab_test_print_errors(ctx);
  print_res("model A undamped periodic", &rv);
  AB_TEST_CHECK(rv.newton >= 1 && rv.newton <= 10, "model A: %d Newton iterations", rv.newton);
  ab_coupling_rotor_destroy(&rot);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&mod);
}

/* Peters-He with 8 harmonics and 8 polynomials (96 inflow states, the fastest decaying in a fraction of a step at
 * dpsi 2 deg): the inflow's linear part is propagated exponentially too, so ETD at 2 deg gives ETDRK4's and the
 * 0.5-deg answer (without it the AB4 inflow weights were unstable: CQ -1.3e-4 against 2.56e-4). 5 revolutions from
 * rest, mean CT and CQ of the last: 1e-3 */
static void test_peters_he_88(ab_ctx *ctx, ab_input_model *model) {
  const ab_input_inflow_model k0 = model->aero.inflow;
  const int h0 = model->aero.harmonics, p0 = model->aero.polynomials;
  model->aero.inflow = AB_INPUT_INFLOW_PETERS_HE;
  model->aero.harmonics = 8;
  model->aero.polynomials = 8;
  ab_coupling_blade *bl = NULL;
  double ct[3] = {0, 0, 0}, cq[3] = {0, 0, 0};
  ab_status st = ab_coupling_blade_build(ctx, model, NULL, 0, 0.0, 0.0, &bl);
  const ab_coupling_integrator ig[3] = {AB_COUPLING_ETD, AB_COUPLING_ETDRK4, AB_COUPLING_ETD};
  const double dp[3] = {2.0, 2.0, 0.5};
  for (int k = 0; k < 3 && st == AB_OK; k++) {
    ab_coupling_rotor *rot = NULL;
    ab_coupling_opts o;
    ab_coupling_sim_summary sum;
    ab_coupling_opts_default(&o);
    o.integrator = ig[k];
    o.dpsi = dp[k] * AB_DEG;
    st = ab_coupling_rotor_create(ctx, model, bl->red, &o, &rot);
    if (st == AB_OK) st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
    if (st == AB_OK) st = ab_coupling_simulate(ctx, rot, 5, NULL, &sum);
    if (st == AB_OK) ct[k] = sum.last.ct, cq[k] = sum.last.cq;
    ab_coupling_rotor_destroy(&rot);
  }
  AB_TEST_CHECK(st == AB_OK, "Peters-He 8 x 8 runs (%s)", ab_status_name(st));
  if (st != AB_OK) ab_test_print_errors(ctx);
  printf(
      "Peters-He 8 x 8, 96 states: CT %.7f / %.7f / %.7f, CQ %.6e / %.6e / %.6e (ETD 2 deg, ETDRK4 2 deg, ETD 0.5 "
      "deg)\n",
      ct[0], ct[1], ct[2], cq[0], cq[1], cq[2]);
  for (int k = 1; k < 3; k++)
    AB_TEST_CHECK(fabs(ct[0] - ct[k]) <= 1e-3 * ct[k] && fabs(cq[0] - cq[k]) <= 1e-3 * cq[k],
                  "Peters-He 8 x 8: ETD at 2 deg = %s (CT %.3g, CQ %.3g relative)",
                  k == 1 ? "ETDRK4" : "ETD at 0.5 deg", fabs(ct[0] - ct[k]) / ct[k], fabs(cq[0] - cq[k]) / cq[k]);
  ab_coupling_blade_destroy(&bl);
  model->aero.inflow = k0;
  model->aero.harmonics = h0;
  model->aero.polynomials = p0;
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_ctx_create(&ctx);
  ab_status st = ab_input_model_read(ctx, AB_EXAMPLES_DIR "/ghm.yaml", &model);
  if (st == AB_OK) st = ab_coupling_blade_build(ctx, model, NULL, 0, 0.0, 0.0, &bl);
  AB_TEST_CHECK(st == AB_OK, "GHM reduced blade (%s)", ab_status_name(st));
  if (st == AB_OK) {
    test_shooting_ghm(ctx, model, bl->red);
    test_etd_vs_rk4(ctx, model, bl->red);
    test_ghm_trim(ctx, model, bl->red);
    test_ghm_linearised(ctx, model, bl->red);
    test_peters_he_88(ctx, model);
  }
  test_model_a_trim(ctx);
  test_model_a_sim(ctx);
  test_model_a_forward(ctx);
  test_model_a_periodic(ctx);
  ab_coupling_blade_destroy(&bl);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
