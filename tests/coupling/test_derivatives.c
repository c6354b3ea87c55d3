/* Quasi-static rotor derivatives (coupling/linearize.c) of the rigid flapping blade in hover (linear lift, no drag,
 * uniform momentum inflow re-equilibrated, no tip loss) against blade-element momentum theory (Padfield, Helicopter
 * Flight Dynamics, 2nd ed., sec. 4.3: CT = (a sigma / 2)(theta_0 / 3 - lambda / 2), lambda_0 = sqrt(CT / 2)):
 *     heave damping   d CT / d mu_z     = 2 a sigma lambda_0 / (16 lambda_0 + a sigma)   (mu_z down, within 3 %),
 *     collective      d CT / d theta_0  = (8/3) a sigma lambda_0 / (16 lambda_0 + a sigma)   (within 3 %),
 * and the axisymmetry of hover: X_u = Y_v, M_u = -L_v (1e-3 of the larger).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ab_test.h"
#include "ab_test_ctx.h"
#include "rigid_blade.h"

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  ab_coupling_rotor *rot = NULL;
  AB_TEST_CHECK(ab_ctx_create(&ctx) == AB_OK, "context");
  ab_status st = ab_input_model_read_string(ctx, "rigid.yaml", yaml_model, strlen(yaml_model), &model);
  ab_modal_reduced *red = st == AB_OK ? rigid_blade(ctx, 0) : NULL;
  if (red) st = ab_coupling_rotor_create(ctx, model, red, NULL, &rot);
  if (st == AB_OK) st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  ab_coupling_trim_opts to;
  ab_coupling_trim_result tr;
  ab_coupling_trim_opts_default(&to);
  to.ct = 0.005;
  if (st == AB_OK) st = ab_coupling_trim(ctx, rot, &to, &tr);
  AB_TEST_CHECK(st == AB_OK, "rigid blade trimmed to CT 0.005 in hover (%s)", ab_status_name(st));
  ab_coupling_derivs dv;
  if (st == AB_OK) st = ab_coupling_derivatives(ctx, rot, NULL, &dv);
  AB_TEST_CHECK(st == AB_OK, "derivatives (%s)", ab_status_name(st));
  if (st != AB_OK) ab_test_print_errors(ctx);
  if (st == AB_OK) {
    const double a = CLA, sigma = sigma_(), lam = tr.rev.lambda_mean, VR = OMEGA * RADIUS;
    const double normT = RHO * AB_PI * RADIUS * RADIUS * VR * VR;
    printf("hover CT %.6f, lambda_0 %.6f (sqrt(CT/2) = %.6f), a sigma %.5f\n", tr.rev.ct, lam, sqrt(tr.rev.ct / 2.0),
           a * sigma);
    printf("%8s", "");
    for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++) printf(" %11s", ab_coupling_deriv_input_name(i));
    printf("\n");
    for (int k = 0; k < AB_COUPLING_DERIV_NOUT; k++) {
      printf("%8s", ab_coupling_deriv_output_name(k));
      for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++) printf(" %11.4g", dv.d[k][i]);
      printf("\n");
    }
    /* heave: w is up, mu_z of the formula down; Z is the thrust */
    const double heave = -dv.d[2][2] * VR / normT, heave_ref = 2.0 * a * sigma * lam / (16.0 * lam + a * sigma);
    const double coll = dv.d[2][6] / normT, coll_ref = (8.0 / 3.0) * a * sigma * lam / (16.0 * lam + a * sigma);
    printf("dCT/dmu_z %.6f (BEMT %.6f), dCT/dtheta_0 %.6f (BEMT %.6f)\n", heave, heave_ref, coll, coll_ref);
    AB_TEST_REL(heave, heave_ref, 0.03, "heave damping dCT/dmu_z against Padfield's (3 %)");
    AB_TEST_REL(coll, coll_ref, 0.03, "collective derivative dCT/dtheta_0 against BEMT (3 %)");
    /* hover axisymmetry: the in-plane force per in-plane velocity and the moments per velocity */
    const double xu = dv.d[0][0], yv = dv.d[1][1], mu_ = dv.d[4][0], lv = dv.d[3][1];
    AB_TEST_CHECK(fabs(xu - yv) <= 1e-3 * fmax(fabs(xu), fabs(yv)) && xu < 0.0,
                  "hover: X_u = Y_v < 0 (%.6g, %.6g N s/m)", xu, yv);
    AB_TEST_CHECK(fabs(mu_ + lv) <= 1e-3 * fmax(fabs(mu_), fabs(lv)) + 1e-9, "hover: M_u = -L_v (%.6g, %.6g N s)", mu_,
                  lv);
    AB_TEST_CHECK(dv.d[6][6] > 0.0 && dv.n_states == ab_coupling_rotor_n_state(rot),
                  "the torque grows with collective (%.4g N m/rad); %d states", dv.d[6][6], dv.n_states);
    /* a steady yaw rate r about the shaft turns the blades as a rotor-speed change does (at the same airspeed, here
     * none): Z_r = Z_Omega and the shaft torque N_r = N_Omega (Newton: the blades' rotation in inertial space) */
    AB_TEST_CHECK(fabs(dv.d[2][5] - dv.d[2][9]) <= 2e-3 * fabs(dv.d[2][9]) &&
                      fabs(dv.d[5][5] - dv.d[5][9]) <= 2e-3 * fabs(dv.d[5][9]),
                  "yaw rate = rotor speed: Z_r %.6g (Z_Omega %.6g), N_r %.6g (N_Omega %.6g)", dv.d[2][5], dv.d[2][9],
                  dv.d[5][5], dv.d[5][9]);
    /* the central differences converged in their step: every derivative above 1e-4 of its output's largest with a
     * 4 x larger and a 4 x smaller step within 2 % (issue 14: derivatives vs central differences of the loop's
     * one-revolution averages within 2 %) */
    ab_coupling_deriv_opts dop;
    ab_coupling_derivs dl, ds;
    ab_coupling_deriv_opts_default(&dop);
    dop.rel_step = 4e-3;
    st = ab_coupling_derivatives(ctx, rot, &dop, &dl);
    dop.rel_step = 2.5e-4;
    if (st == AB_OK) st = ab_coupling_derivatives(ctx, rot, &dop, &ds);
    AB_TEST_CHECK(st == AB_OK, "derivatives at steps 4e-3 and 2.5e-4 (%s)", ab_status_name(st));
    double worst = 0.0;
    for (int k = 0; st == AB_OK && k < AB_COUPLING_DERIV_NOUT; k++) {
      double mx = 0.0;
      for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++) mx = fmax(mx, fabs(dv.d[k][i]));
      for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++)
        if (fabs(dv.d[k][i]) >= 1e-4 * mx)
          worst = fmax(worst, fmax(fabs(dl.d[k][i] / dv.d[k][i] - 1.0), fabs(ds.d[k][i] / dv.d[k][i] - 1.0)));
    }
    printf("derivatives with 4 x larger and smaller steps: largest change %.3g %%\n", 100.0 * worst);
    AB_TEST_CHECK(st == AB_OK && worst <= 0.02, "converged in the step: %.3g %% <= 2 %%", 100.0 * worst);
  }
  ab_coupling_rotor_destroy(&rot);
  ab_modal_reduced_destroy(&red);
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
