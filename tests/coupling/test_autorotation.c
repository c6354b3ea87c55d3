/* Autorotation (coupling/autorotation.c) of the rigid flapping blade against the simple theory of Houston & Thomson
 * (seed 002, eqs 27 and 50): CL = a1 (theta + phi) (so a0 = a1 theta), CD = delta, a uniform flow m' through the disk
 * (here the flight's own, V sin(alpha): the induced inflow held at zero), forward speed Vf = V cos(alpha).
 *
 * Eq 27. The torque driving one blade, dQ = r (dL sin phi - dD cos phi) with phi = m' / U_T, small angles, U_T =
 * Omega r + Vf sin(psi) averaged over the azimuth, integrated over 0..R and summed over b blades:
 *   Q_drive = (rho b c a1 R^2 / 4) (m'^2 + 2 a0 Omega R m' / (3 a1) - delta ((Omega R)^2 + Vf^2) / (2 a1)),
 * zero at the upflow ratio lambda = m' / (Omega R) = -theta/3 + sqrt(theta^2/9 + delta (1 + mu^2) / (2 a1)).
 *
 * Eq 50. Its derivative by the rotor speed at constant m' and Vf (a constant airspeed, the flow through the disk
 * frozen: here exactly the case, m' = V sin(alpha)):
 *   d Q_drive / d Omega = (rho b c a1 R^2 / 4) (2 m' a0 R / (3 a1) - Omega R^2 delta / a1).
 * (The seed divides it by the rotor's inertia I_beta, giving Q_Omega in 1/s for the rotor-speed equation; its
 * extracted text carries a stray "Vf", dimensionally impossible, not in the derivative.) The loop's torque is the
 * one the shaft absorbs, Q = -Q_drive, so in the loop's sign and per rho A Omega R^3 (A = pi R^2, sigma = b c / (pi
 * R)): dQ/dOmega / (rho A Omega R^3) = (sigma / 4) (delta - 2 a1 theta lambda / 3)   (> 0: a stable autorotation).
 * Axial descent (alpha 90 deg, two collectives) and forward flight at the same descent rate with the disk at 30 deg.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ab_test.h"
#include "rigid_blade.h"

#define DELTA 0.01

/* rigid_blade.h's model with the profile drag delta: its "cd0: 0.0" made "cd0: 0.01" */
static void model_text(char *buf, size_t n) {
  const char *at = strstr(yaml_model, "cd0: 0.0}");
  snprintf(buf, n, "%.*scd0: 0.01}%s", at ? (int)(at - yaml_model) : 0, yaml_model, at ? at + 9 : "");
}

/* one fixed-point step of eq 27 for the rotor speed at the disk angle a */
static double eq27_omega(double th, double V, double a, double om) {
  const double mu = V * cos(a) / (om * RADIUS);
  const double lam = -th / 3.0 + sqrt(th * th / 9.0 + DELTA * (1.0 + mu * mu) / (2.0 * CLA));
  return V * sin(a) / (lam * RADIUS);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  AB_TEST_CHECK(ab_ctx_create(&ctx) == AB_OK, "context");
  char text[2048];
  model_text(text, sizeof text);
  AB_TEST_CHECK(strstr(text, "cd0: 0.01}") != NULL, "the model with profile drag");
  ab_status st = ab_input_model_read_string(ctx, "autorotation.yaml", text, strlen(text), &model);
  ab_modal_reduced *red = st == AB_OK ? rigid_blade(ctx, 0) : NULL;
  const struct {
    double theta, V, alpha; /* rad, m/s, rad */
  } cases[] = {{1.0 * AB_DEG, 8.0, 0.5 * AB_PI},
               {3.0 * AB_DEG, 8.0, 0.5 * AB_PI},
               {1.0 * AB_DEG, 16.0, AB_PI / 6.0},
               {3.0 * AB_DEG, 16.0, AB_PI / 6.0},
               {1.0 * AB_DEG, 30.0, 10.0 * AB_DEG}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0] && red; k++) {
    const double th = cases[k].theta, V = cases[k].V, al = cases[k].alpha;
    ab_coupling_rotor *rot = NULL;
    ab_coupling_opts o;
    ab_coupling_opts_default(&o);
    o.fixed_inflow = 1; /* the flow through the disk is the flight's: no induced inflow */
    o.lambda_fixed = 0.0;
    st = ab_coupling_rotor_create(ctx, model, red, &o, &rot);
    const ab_coupling_controls c = {th, 0.0, 0.0};
    if (st == AB_OK) {
      ab_coupling_rotor_set_controls(rot, &c);
      st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
    }
    ab_coupling_autorot_result ar;
    if (st == AB_OK) st = ab_coupling_autorotation(ctx, rot, V, al, NULL, &ar);
    AB_TEST_CHECK(st == AB_OK, "theta %.0f deg, alpha %.0f deg: autorotation found (%s)", th / AB_DEG, al / AB_DEG,
                  ab_status_name(st));
    if (st == AB_OK) {
      /* eq 27 solved for Omega by fixed point: lambda = V sin(a) / (Omega R), mu = V cos(a) / (Omega R), with the disk
       * angle a of the shaft plane, and of the tip-path plane (a = alpha - beta_1c, the loop's beta_1c < 0: tilted
       * back), the plane the simple theory's flow without flapping belongs to */
      double om_ref = OMEGA, om_tpp = OMEGA;
      for (int i = 0; i < 200; i++) {
        om_ref = eq27_omega(th, V, al, om_ref);
        om_tpp = eq27_omega(th, V, al - ar.rev.beta1c, om_tpp);
      }
      /* eq 50 at the loop's solution (its Omega and upflow ratio) */
      const double lam = -ar.lambda_free, sig = sigma_();
      const double qw_ref =
          0.25 * sig * (DELTA - 2.0 * CLA * th * lam / 3.0) * RHO * AB_PI * RADIUS * RADIUS * ar.omega * pow(RADIUS, 3);
      printf(
          "theta %.0f deg, V %.1f m/s at alpha %.0f deg: Omega %.4f rad/s (eq 27: %.4f, %+.3f %%), mu %.4f, upflow "
          "ratio %.5f, torque %.3g N m, beta_1c %.3f deg (eq 27 in the tip-path plane: %.4f, %+.3f %%); dQ/dOmega %.5g "
          "N m s (eq 50: %.5g, %+.3f %%), %d iterations\n",
          th / AB_DEG, V, al / AB_DEG, ar.omega, om_ref, 100.0 * (ar.omega / om_ref - 1.0), ar.mu, lam, ar.torque,
          ar.rev.beta1c / AB_DEG, om_tpp, 100.0 * (ar.omega / om_tpp - 1.0), ar.dQ_dOmega, qw_ref,
          100.0 * (ar.dQ_dOmega / qw_ref - 1.0), ar.iterations);
      /* the shaft-plane form where flapping tilts the disk by less than 0.1 deg (mu < 0.05), the tip-path-plane form
       * always */
      if (ar.mu < 0.05) AB_TEST_REL(ar.omega, om_ref, 0.02, "autorotation rotor speed against seed 002 eq 27 (2 %)");
      AB_TEST_REL(ar.omega, om_tpp, 0.02, "rotor speed against seed 002 eq 27 in the tip-path plane (2 %)");
      AB_TEST_REL(ar.dQ_dOmega, qw_ref, 0.10, "dQ/dOmega against seed 002 eq 50 (10 %, the issue's acceptance)");
      AB_TEST_CHECK(ar.dQ_dOmega > 0.0, "the torque grows with the rotor speed at autorotation (%g)", ar.dQ_dOmega);
    }
    ab_coupling_rotor_destroy(&rot);
  }
  ab_modal_reduced_destroy(&red);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
