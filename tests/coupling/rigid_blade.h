/* The rigid flapping blade of the loop's tests: hinge at the rotor centre, uniform mass, one mode w = x beta
 * (mass-normalised q = sqrt(I_beta) beta: M~ = 1, Komega~ = 1, nu_beta = 1 at e = 0), Lock number LOCK, and its
 * aero model (linear lift, no drag, uniform inflow, no tip loss). Shared by test_coupling.c and test_stability.c.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_TESTS_RIGID_BLADE_H
#define AB_TESTS_RIGID_BLADE_H

#include <math.h>

#include "coupling/ab_coupling.h"

#define NB 4
#define RADIUS 5.0
#define CHORD 0.3
#define OMEGA 40.0
#define CLA 5.7
#define RHO 1.225
#define LOCK 8.0
#define NST 40

/* uniform blade, hinge at the centre, linear lift, no drag, uniform inflow, no tip loss */
AB_TEST_MAYBE_UNUSED static const char *yaml_model =
    "name: stiff hinged blade\n"
    "rotor: {blades: 4, radius: 5.0, speed: 40.0}\n"
    "blade:\n"
    "  root: {type: hinged, offset: 0.0}\n"
    "  elements: 4\n"
    "  sections:\n"
    "    columns: [r, mass, EI_flap, EI_lag, GJ, EA, chord]\n"
    "    rows: [[0.0, 10.0, 1e9, 1e9, 1e9, 1e12, 0.3], [5.0, 10.0, 1e9, 1e9, 1e9, 1e12, 0.3]]\n"
    "aero:\n"
    "  stations: 40\n"
    "  linear: {cl_alpha: 5.7, cl0: 0.0, cd0: 0.0}\n"
    "  inflow: {model: uniform}\n"
    "operating: {density: 1.225, sound_speed: 1e6}\n"
    "simulation: {dpsi: 2.0}\n";

AB_TEST_MAYBE_UNUSED static double sigma_(void) { return NB * CHORD / (AB_PI * RADIUS); }

/* Rigid flap blade with Lock number LOCK: I_beta = rho a c R^4 / gamma, uniform m = 3 I_beta / R^3. */
AB_TEST_MAYBE_UNUSED static ab_modal_reduced *rigid_blade(ab_ctx *ctx, int with_lag) {
  ab_modal_reduced *red = NULL;
  const int n = with_lag ? 2 : 1, nlq = 60;
  if (ab_modal_reduced_create(ctx, n, NST, nlq, &red) != AB_OK) return NULL;
  const double Ib = RHO * CLA * CHORD * pow(RADIUS, 4) / LOCK, m = 3.0 * Ib / pow(RADIUS, 3);
  const double s = 1.0 / sqrt(Ib);
  red->omega_ref = OMEGA;
  red->radius = RADIUS;
  red->tip_r = RADIUS;
  red->M[0] = 1.0;
  red->Komega[0] = 1.0;
  red->freq[0] = OMEGA;
  red->tip_w[0] = RADIUS * s;
  if (with_lag) {
    /* second mode: a lag mode at 0.3/rev, coupled gyroscopically to the flap mode (energy test only) */
    red->M[3] = 1.0;
    red->Komega[3] = 0.09;
    red->G[2] = 0.4;  /* G(0,1) */
    red->G[1] = -0.4; /* G(1,0): skew */
    red->tip_v[1] = RADIUS * s;
  }
  const double h = RADIUS / NST;
  for (int k = 0; k < NST; k++) {
    red->st_r[k] = (k + 0.5) * h;
    red->shape_w[k * n] = red->st_r[k] * s;
    red->slope_w[k * n] = s;
    if (with_lag) {
      red->shape_v[k * n + 1] = red->st_r[k] * s;
      red->slope_v[k * n + 1] = s;
    }
  }
  /* load points: 2-point Gauss on 30 segments (the blade's mass, first and second moments exactly) */
  const double hl = 2.0 * RADIUS / nlq, g2 = 0.5 / sqrt(3.0);
  for (int j = 0; j < nlq; j++) {
    red->lq_r[j] = (j / 2 + 0.5 + (j % 2 ? g2 : -g2)) * hl;
    red->lq_dm[j] = 0.5 * m * hl;
    red->lq_w[j * n] = red->lq_r[j] * s;
    if (with_lag) red->lq_v[j * n + 1] = red->lq_r[j] * s;
  }
  return red;
}

#endif
