/* The rotor speed as a degree of freedom (ab_coupling_rotor_set_speed_free, docs/theory.md "Rotor speed"), on an
 * elastic hingeless rotor (beam -> modes -> loop):
 *   1. spin-up without aerodynamics under a constant drive torque Q (governor with zero gains, its feed-forward Q):
 *      the total angular momentum grows at Q, so Omega(t) = Omega_0 + Q t / (I_hub + Nb int m x^2 dx) (Newton's
 *      second law about the shaft); the blades' lag deflection under the acceleration holds a part of the momentum
 *      of order (omega_lag t)^-2, below 1e-4 here. Within 1e-4.
 *   2. autorotation in forward flight (airspeed 40 m/s, disk angle 8 deg): a free rotor released at 0.9 of the
 *      speed `trim --autorotation` finds (ab_coupling_autorotation) settles on that speed within 0.5 % (issue 14's
 *      acceptance); the approach is a first-order lag with time constant I_total / Q_Omega.
 *   3. governed: after a collective step the PI governor brings the speed back to its set speed (integral action:
 *      no steady error), within 1e-4 of it, with the drive torque equal to the new shaft torque (1 %).
 *   4. refusals: a fixed-speed model cannot free its speed; the periodic solution refuses a free speed.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ab_test.h"
#include "ab_test_ctx.h"
#include "coupling/ab_coupling.h"

#define IHUB 40.0
#define M_BLADE 10.0 /* kg/m */
#define R_TIP 5.0
#define E_ROOT 0.3

static const char *model_fmt =
    "name: hingeless rotor with free rotor speed\n"
    "rotor: {blades: 4, radius: 5.0, speed: 40.0, inertia: 40.0, speed_dof: %s%s}\n"
    "blade:\n"
    "  root: {type: clamped, offset: 0.3}\n"
    "  elements: 10\n"
    "  sections:\n"
    "    columns: [r, mass, EI_flap, EI_lag, GJ, EA, chord, I_flap, I_lag]\n"
    "    rows: [[0.3, 10.0, 2.0e5, 2.0e6, 5.0e4, 1.0e9, 0.3, 0.002, 0.02],\n"
    "           [5.0, 10.0, 2.0e5, 2.0e6, 5.0e4, 1.0e9, 0.3, 0.002, 0.02]]\n"
    "aero:\n"
    "  stations: 30\n"
    "  linear: {cl_alpha: 5.7, cl0: 0.0, cd0: 0.01}\n"
    "  inflow: {model: uniform}\n"
    "structure: {damping: {model: modal, ratio: 0.05}}\n"
    "operating: {density: 1.225, sound_speed: 1e6, collective: 3.0}\n"
    "simulation: {dpsi: 3.0}\n";

static ab_status make(ab_ctx *ctx, const char *dof, const char *gov, ab_input_model **model, ab_coupling_blade **bl,
                      ab_coupling_rotor **rot) {
  char text[2048];
  snprintf(text, sizeof text, model_fmt, dof, gov);
  ab_status st = ab_input_model_read_string(ctx, "speed.yaml", text, strlen(text), model);
  if (st == AB_OK) st = ab_coupling_blade_build(ctx, *model, NULL, 6, 0.0, 0.0, bl);
  if (st == AB_OK) st = ab_coupling_rotor_create(ctx, *model, (*bl)->red, NULL, rot);
  if (st == AB_OK) st = ab_coupling_rotor_init(ctx, *rot, 0.0, 1);
  if (st != AB_OK) ab_test_print_errors(ctx);
  return st;
}

static void destroy(ab_input_model **model, ab_coupling_blade **bl, ab_coupling_rotor **rot) {
  ab_coupling_rotor_destroy(rot);
  ab_coupling_blade_destroy(bl);
  ab_input_model_destroy(model);
}

/* the flight condition of airspeed V at disk angle alpha at rotor speed om */
static void set_airspeed(ab_coupling_rotor *rot, double V, double alpha, double om) {
  ab_coupling_rotor_set_flight(rot, V * cos(alpha) / (om * R_TIP), -V * sin(alpha) / (om * R_TIP));
}

static void spin_up(ab_ctx *ctx) {
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  const double Q = 2000.0;
  ab_status st = make(ctx, "governed", ", governor: {gain: 0, integral: 0, torque_max: 1.0e6}", &model, &bl, &rot);
  AB_TEST_CHECK(st == AB_OK, "spin-up model (%s)", ab_status_name(st));
  if (st != AB_OK) {
    destroy(&model, &bl, &rot);
    return;
  }
  ab_coupling_rotor_set_aero(rot, 0);
  const double om0 = ab_coupling_rotor_omega(rot);
  const int ny = ab_coupling_rotor_n_state(rot);
  st = ab_coupling_rotor_set_speed_free(ctx, rot, 1, Q);
  AB_TEST_CHECK(st == AB_OK && ab_coupling_rotor_n_state(rot) == ny + 2, "speed dof on: two more states (%s)",
                ab_status_name(st));
  ab_coupling_sim_summary sum;
  if (st == AB_OK) st = ab_coupling_simulate(ctx, rot, 30, NULL, &sum);
  AB_TEST_CHECK(st == AB_OK, "spin-up simulated (%s)", ab_status_name(st));
  if (st == AB_OK) {
    /* the blades' inertia about the shaft: uniform m from the root offset e to R */
    const double Ib = 4.0 * M_BLADE * (pow(R_TIP, 3) - pow(E_ROOT, 3)) / 3.0, t = sum.sim_seconds;
    const double ref = om0 + Q * t / (IHUB + Ib);
    ab_coupling_output out;
    st = ab_coupling_rotor_get(ctx, rot, &out);
    printf(
        "spin-up: %.4f s at %.0f N m: Omega %.8f rad/s, Newton %.8f (I_hub %g + blades %.4f kg m^2); rate %.6f "
        "rad/s^2 (%.6f)\n",
        t, Q, sum.omega_final, ref, IHUB, Ib, out.omega_dot, Q / (IHUB + Ib));
    AB_TEST_REL(sum.omega_final - om0, ref - om0, 1e-4, "speed gained under a constant torque (Newton, 1e-4)");
    AB_TEST_REL(out.omega_dot, Q / (IHUB + Ib), 1e-3, "its rate (1e-3: the lag mode's transient)");
    AB_TEST_REL(out.q_drive, Q, 1e-12, "the drive torque reported");
  }
  destroy(&model, &bl, &rot);
}

static void autorotation(ab_ctx *ctx) {
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  const double V = 40.0, alpha = 8.0 * AB_DEG;
  ab_status st = make(ctx, "free", "", &model, &bl, &rot);
  AB_TEST_CHECK(st == AB_OK, "autorotation model (%s)", ab_status_name(st));
  if (st != AB_OK) {
    destroy(&model, &bl, &rot);
    return;
  }
  ab_coupling_autorot_result ar;
  st = ab_coupling_autorotation(ctx, rot, V, alpha, NULL, &ar);
  AB_TEST_CHECK(st == AB_OK, "trim --autorotation (%s)", ab_status_name(st));
  if (st != AB_OK) {
    ab_test_print_errors(ctx);
    destroy(&model, &bl, &rot);
    return;
  }
  /* release at 0.9 of it, blades at rest, the airspeed held */
  const double om0 = 0.9 * ar.omega;
  st = ab_coupling_rotor_set_omega(ctx, rot, om0);
  set_airspeed(rot, V, alpha, om0);
  if (st == AB_OK) st = ab_coupling_rotor_init(ctx, rot, 0.0, 1);
  if (st == AB_OK) st = ab_coupling_rotor_set_speed_free(ctx, rot, 1, 0.0);
  /* 8 time constants of the first-order approach */
  const double Ib = 4.0 * M_BLADE * (pow(R_TIP, 3) - pow(E_ROOT, 3)) / 3.0, tau = (IHUB + Ib) / ar.dQ_dOmega;
  const int revs = (int)ceil(8.0 * tau * om0 / (2.0 * AB_PI));
  ab_coupling_sim_summary sum;
  if (st == AB_OK) st = ab_coupling_simulate(ctx, rot, revs, NULL, &sum);
  AB_TEST_CHECK(st == AB_OK, "free rotor simulated (%s)", ab_status_name(st));
  if (st == AB_OK) {
    printf(
        "autorotation at %.0f m/s, %.0f deg: trim %.6f rad/s (Q_Omega %.4g N m s, tau %.3f s); free rotor from "
        "%.4f rad/s after %d revolutions: %.6f rad/s (%+.3f %%)\n",
        V, alpha / AB_DEG, ar.omega, ar.dQ_dOmega, tau, om0, revs, sum.omega_final,
        100.0 * (sum.omega_final / ar.omega - 1.0));
    AB_TEST_REL(sum.omega_final, ar.omega, 5e-3, "free rotor settles on the autorotation speed (issue 14: 0.5 %)");
  }
  /* the periodic solution is at a fixed speed */
  ab_coupling_rev rev;
  ab_ctx_clear(ctx);
  st = ab_coupling_rotor_periodic(ctx, rot, NULL, &rev);
  AB_TEST_CHECK(st == AB_E_USAGE && ab_test_has_message(ctx, "fixed rotor speed"), "periodic refuses a free speed");
  ab_ctx_clear(ctx);
  st = ab_coupling_rotor_set_speed_free(ctx, rot, 0, 0.0);
  AB_TEST_CHECK(st == AB_OK && ab_coupling_rotor_speed_free(rot) == 0, "speed fixed again");
  destroy(&model, &bl, &rot);
}

static void governed(ab_ctx *ctx) {
  ab_input_model *model = NULL;
  ab_coupling_blade *bl = NULL;
  ab_coupling_rotor *rot = NULL;
  ab_status st =
      make(ctx, "governed", ", governor: {gain: 2000.0, integral: 1500.0, torque_max: 1.0e5}", &model, &bl, &rot);
  AB_TEST_CHECK(st == AB_OK, "governed model (%s)", ab_status_name(st));
  if (st != AB_OK) {
    destroy(&model, &bl, &rot);
    return;
  }
  ab_coupling_rev rev;
  st = ab_coupling_rotor_periodic(ctx, rot, NULL, &rev);
  const double om = ab_coupling_rotor_omega(rot);
  const double norm = 1.225 * AB_PI * pow(R_TIP, 2) * pow(om * R_TIP, 2) * R_TIP;
  if (st == AB_OK) st = ab_coupling_rotor_set_speed_free(ctx, rot, 1, rev.cq * norm);
  ab_coupling_controls c;
  ab_coupling_rotor_get_controls(rot, &c);
  c.collective += 2.0 * AB_DEG;
  ab_coupling_rotor_set_controls(rot, &c);
  ab_coupling_sim_summary sum;
  if (st == AB_OK) st = ab_coupling_simulate(ctx, rot, 150, NULL, &sum);
  AB_TEST_CHECK(st == AB_OK, "governed collective step simulated (%s)", ab_status_name(st));
  ab_coupling_output out;
  if (st == AB_OK) st = ab_coupling_rotor_get(ctx, rot, &out);
  if (st == AB_OK) {
    const double qs = sum.last.cq * norm * pow(out.omega / om, 2);
    printf(
        "governed: +2 deg collective: torque %.1f -> %.1f N m; speed %.6f rad/s (set %.6f), drive torque %.1f N m "
        "(shaft %.1f)\n",
        rev.cq * norm, qs, out.omega, om, out.q_drive, qs);
    AB_TEST_REL(out.omega, om, 1e-4, "the governor restores the set speed (integral action)");
    AB_TEST_REL(out.q_drive, qs, 1e-2, "the drive torque carries the new shaft torque");
  }
  destroy(&model, &bl, &rot);
  /* a fixed-speed model cannot free its speed */
  st = make(ctx, "fixed", "", &model, &bl, &rot);
  ab_ctx_clear(ctx);
  if (st == AB_OK) st = ab_coupling_rotor_set_speed_free(ctx, rot, 1, 0.0);
  AB_TEST_CHECK(st == AB_E_USAGE && ab_test_has_message(ctx, "speed_dof"), "a fixed-speed model refuses (%s)",
                ab_status_name(st));
  destroy(&model, &bl, &rot);
}

int main(void) {
  ab_ctx *ctx = NULL;
  AB_TEST_CHECK(ab_ctx_create(&ctx) == AB_OK, "context");
  spin_up(ctx);
  autorotation(ctx);
  governed(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
