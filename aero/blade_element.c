/* Blade-element section velocities and loads (seed 004 eqs 26-28), tip loss, rotor station workspace.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Frames and signs: aero/README.md.
 */
#include <math.h>
#include <string.h>

#include "aero/ab_aero.h"

void ab_aero_section_velocity(const ab_aero_flight *fl, double r, double psi, const ab_aero_motion *m,
                              ab_aero_velocity *vel) {
  ab_aero_section_velocity_cs(fl, r, cos(psi), sin(psi), m, vel);
}

void ab_aero_section_velocity_cs(const ab_aero_flight *fl, double r, double c, double s, const ab_aero_motion *m,
                                 ab_aero_velocity *vel) {
  const double OR = fl->omega * fl->radius;
  const double lambda = fl->lambda_free + (m ? m->lambda_i : 0.0);
  /* Hub frame (X aft, Y starboard, Z up); blade frame e_x = (c, s, 0), e_y = (-s, c, 0), e_z = Z.
   * Air velocity relative to the hub: mu Omega R along +X, lambda Omega R down, minus the hub velocity. */
  const double ax = fl->mu * OR - fl->hub_vel[0];
  const double ay = -fl->hub_vel[1];
  const double az = -lambda * OR - fl->hub_vel[2];
  /* Hub angular velocity in blade components; section velocity omega_hub x (r e_x) = r (0, wz, -wy). */
  const double wy = -fl->hub_rate[0] * s + fl->hub_rate[1] * c;
  const double wz = fl->hub_rate[2];
  /* air relative to the section, blade frame */
  const double rel_x = ax * c + ay * s;
  const double rel_y = -ax * s + ay * c - (fl->omega + wz) * r;
  const double rel_z = az + wy * r;
  double UT = -rel_y, UP = -rel_z, UR = rel_x;
  if (m) {
    /* elastic velocities move the section; slopes tilt the local axis into the radial flow */
    UT += m->v_dot + m->v_slope * UR;
    UP += m->w_dot + m->w_slope * UR;
  }
  vel->UT = UT;
  vel->UP = UP;
  vel->UR = UR;
}

void ab_aero_flight_init(ab_aero_flight *fl, double omega, double radius, double mu, double shaft_tilt) {
  memset(fl, 0, sizeof *fl);
  fl->omega = omega;
  fl->radius = radius;
  fl->mu = mu;
  fl->lambda_free = ab_aero_flight_lambda_free(mu, shaft_tilt);
}

double ab_aero_flight_lambda_free(double mu, double shaft_tilt) {
  return mu * tan(shaft_tilt); /* nose-down tilt: the free stream crosses the disk downward */
}

void ab_aero_be_opts_default(ab_aero_be_opts *o) {
  o->density = 1.225;
  o->sound_speed = 340.3;
  o->tip_loss = AB_AERO_TIP_LOSS_NONE;
  o->tip_B = 0.97;
  o->n_blades = 4;
  o->radius = 0.0;
  o->phi_min = 1e-6;
}

void ab_aero_be_opts_from_model(const ab_input_model *model, ab_aero_be_opts *o) {
  ab_aero_be_opts_default(o);
  if (model->operating.density > 0.0) o->density = model->operating.density;
  if (model->operating.sound_speed > 0.0) o->sound_speed = model->operating.sound_speed;
  if (model->rotor.blades > 0) o->n_blades = model->rotor.blades;
  o->radius = model->rotor.radius;
  if (model->aero.tip_loss_prandtl) {
    o->tip_loss = AB_AERO_TIP_LOSS_PRANDTL;
  } else if (model->aero.tip_loss_B > 0.0 && model->aero.tip_loss_B < 1.0) {
    o->tip_loss = AB_AERO_TIP_LOSS_B;
    o->tip_B = model->aero.tip_loss_B;
  }
}

/* Lift factor of the tip-loss model at radius r with inflow angle phi. */
static double tip_factor(const ab_aero_be_opts *o, double r, double R, double phi) {
  if (o->tip_loss == AB_AERO_TIP_LOSS_B) return r > o->tip_B * R ? 0.0 : 1.0;
  if (o->tip_loss == AB_AERO_TIP_LOSS_PRANDTL) {
    double x = r / R, ap = fabs(phi);
    if (x >= 1.0) return 0.0;
    if (x <= 0.0 || ap < o->phi_min) return 1.0;
    if (ap > 0.5 * AB_PI) ap = AB_PI - ap; /* reverse flow: the angle to the rotor plane */
    if (ap < o->phi_min) return 1.0;
    double f = 0.5 * o->n_blades * (1.0 - x) / (x * ap);
    return 2.0 / AB_PI * acos(exp(-f));
  }
  return 1.0;
}

ab_status ab_aero_section_loads_eval(ab_ctx *ctx, const ab_aero_be_opts *opts, const ab_aero_section *sec,
                                     const ab_aero_velocity *vel, double theta, ab_aero_lookup hint[2],
                                     ab_aero_section_loads *out) {
  ab_status st = AB_OK;
  ab_aero_coeffs c;
  AB_CHECK(opts && sec && vel && out, AB_E_USAGE, "ab_aero_section_loads_eval: NULL argument");
  AB_CHECK(isfinite(vel->UT) && isfinite(vel->UP) && isfinite(theta), AB_E_NUMERIC,
           "blade element at r = %g m: non-finite section velocity (UT %g, UP %g m/s) or pitch %g rad", sec->r, vel->UT,
           vel->UP, theta);
  const double UT = vel->UT, UP = vel->UP;
  const double U = sqrt(UT * UT + UP * UP); /* physical speeds: no overflow; underflow gives U = 0 safely */
  const double phi = atan2(UP, UT);         /* atan2(0, 0) = 0: no NaN at rest */
  double alpha = theta - phi;
  if (alpha < -AB_PI || alpha >= AB_PI) { /* wrap to [-pi, pi) */
    double w = fmod(alpha + AB_PI, 2.0 * AB_PI);
    alpha = (w < 0.0 ? w + 2.0 * AB_PI : w) - AB_PI;
  }
  const double mach = U / opts->sound_speed;
  AB_TRY(ab_aero_blend_eval(ctx, &sec->airfoil, alpha, mach, hint, &c));
  const double R = opts->radius > 0.0 ? opts->radius : sec->r;
  const double F = tip_factor(opts, sec->r, R, phi);
  const double qc = 0.5 * opts->density * U * U * sec->chord; /* dynamic pressure times chord */
  out->U = U;
  out->phi = phi;
  out->alpha = alpha;
  out->mach = mach;
  out->cl = c.cl;
  out->cd = c.cd;
  out->cm = c.cm;
  out->lift = qc * c.cl * F;            /* seed 004 eq 26 (per unit span, l = 1) */
  out->drag = qc * c.cd;                /* eq 27 */
  out->moment = qc * sec->chord * c.cm; /* eq 28, about the aerodynamic centre */
  /* resolve without dividing by U: L UT / U = 0.5 rho c U CL UT */
  const double hc = 0.5 * opts->density * U * sec->chord;
  out->f_z = hc * (c.cl * F * UT - c.cd * UP);
  out->f_y = -hc * (c.cl * F * UP + c.cd * UT);
  out->m_x = out->moment + sec->ac_offset * out->f_z;
  out->tip_factor = F;
  out->clamped = c.clamped;
  out->reverse = UT < 0.0;
cleanup:
  return st;
}

/* ---- rotor workspace ----------------------------------------------------------------------------- */
struct ab_aero_be {
  int n_st, n_blades;
  ab_aero_section *st;
  double *dr;
  ab_aero_lookup *hint; /* n_blades x n_st x 2 */
  ab_aero_be_opts opts;
};

void ab_aero_be_destroy(ab_aero_be **be) {
  if (!be || !*be) return;
  ab_free((*be)->st);
  ab_free((*be)->dr);
  ab_free((*be)->hint);
  ab_free(*be);
  *be = NULL;
}

/* Linear interpolation of a section column at r (held at the ends); 0 when the column is absent. */
static double sec_interp(const ab_input_sections *s, ab_input_col col, double r) {
  const double *x = s->col[AB_INPUT_COL_R], *y = s->col[col];
  if (!y) return 0.0;
  if (s->n == 1 || r <= x[0]) return y[0];
  if (r >= x[s->n - 1]) return y[s->n - 1];
  int k = 0;
  while (k < s->n - 2 && r > x[k + 1]) k++;
  double t = (r - x[k]) / (x[k + 1] - x[k]);
  return (1.0 - t) * y[k] + t * y[k + 1];
}

ab_status ab_aero_be_create(ab_ctx *ctx, const ab_input_model *model, const ab_aero_airfoil_set *set,
                            const ab_aero_be_opts *opts, ab_aero_be **be) {
  ab_status st = AB_OK;
  ab_aero_be *b = NULL;
  AB_CHECK(model && set && be, AB_E_USAGE, "ab_aero_be_create: NULL argument");
  *be = NULL;
  const ab_input_sections *s = &model->sections;
  AB_CHECK_AT(s->col[AB_INPUT_COL_R] && s->col[AB_INPUT_COL_CHORD], AB_E_INPUT, s->loc,
              "the sections table has no 'chord' column [m]: aerodynamic commands need the chord");
  AB_CHECK_AT(model->rotor.blades >= 1 && model->rotor.radius > model->root.offset, AB_E_INPUT, model->rotor.loc,
              "rotor: need blades >= 1 and radius > root offset for the blade-element stations");
  AB_ALLOC(b, 1);
  if (opts)
    b->opts = *opts;
  else
    ab_aero_be_opts_from_model(model, &b->opts);
  AB_CHECK(b->opts.density > 0.0 && b->opts.sound_speed > 0.0, AB_E_INPUT,
           "blade element: density (%g kg/m^3) and sound speed (%g m/s) must be > 0", b->opts.density,
           b->opts.sound_speed);
  if (b->opts.radius <= 0.0) b->opts.radius = model->rotor.radius;
  b->n_st = model->aero.stations > 0 ? model->aero.stations : 20;
  b->n_blades = model->rotor.blades;
  AB_ALLOC(b->st, b->n_st);
  AB_ALLOC(b->dr, b->n_st);
  AB_ALLOC(b->hint, (size_t)b->n_st * (size_t)b->n_blades * 2);
  {
    const double e = model->root.offset, R = model->rotor.radius;
    const double h = (R - e) / b->n_st;
    for (int k = 0; k < b->n_st; k++) {
      ab_aero_section *q = &b->st[k];
      q->r = e + (k + 0.5) * h;
      q->chord = sec_interp(s, AB_INPUT_COL_CHORD, q->r);
      q->ac_offset = sec_interp(s, AB_INPUT_COL_AC_OFFSET, q->r);
      q->twist = sec_interp(s, AB_INPUT_COL_TWIST, q->r);
      ab_aero_airfoil_set_blend(set, q->r, &q->airfoil);
      b->dr[k] = h;
      AB_CHECK_AT(q->chord > 0.0, AB_E_INPUT, s->col_loc[AB_INPUT_COL_CHORD],
                  "chord must be > 0 [m] along the blade, got %g m at r = %g m", q->chord, q->r);
    }
  }
  *be = b;
  b = NULL;
cleanup:
  ab_aero_be_destroy(&b);
  return st;
}

int ab_aero_be_station_count(const ab_aero_be *be) { return be ? be->n_st : 0; }
int ab_aero_be_blade_count(const ab_aero_be *be) { return be ? be->n_blades : 0; }
const ab_aero_section *ab_aero_be_station(const ab_aero_be *be, int k) {
  return be && k >= 0 && k < be->n_st ? &be->st[k] : NULL;
}
double ab_aero_be_station_width(const ab_aero_be *be, int k) { return be && k >= 0 && k < be->n_st ? be->dr[k] : 0.0; }

ab_status ab_aero_be_eval(ab_ctx *ctx, ab_aero_be *be, int b, int k, const ab_aero_flight *fl, double psi,
                          double theta_control, const ab_aero_motion *m, ab_aero_section_loads *out) {
  ab_status st = AB_OK;
  ab_aero_velocity vel;
  AB_CHECK(be && fl && out, AB_E_USAGE, "ab_aero_be_eval: NULL argument");
  AB_CHECK(b >= 0 && b < be->n_blades && k >= 0 && k < be->n_st, AB_E_USAGE,
           "ab_aero_be_eval: blade %d / station %d out of range (%d blades, %d stations)", b, k, be->n_blades,
           be->n_st);
  const ab_aero_section *q = &be->st[k];
  ab_aero_section_velocity(fl, q->r, psi, m, &vel);
  const double theta = theta_control + q->twist + (m ? m->phi : 0.0);
  AB_TRY(ab_aero_section_loads_eval(ctx, &be->opts, q, &vel, theta,
                                    &be->hint[((size_t)b * (size_t)be->n_st + (size_t)k) * 2], out));
cleanup:
  return st;
}
