/* Autorotation: the rotor speed at which the periodic state's mean aerodynamic shaft torque vanishes, at fixed
 * controls and a given airspeed and disk angle of attack (docs/theory.md "Autorotation").
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <string.h>

#include "coupling/coupling_impl.h"

void ab_coupling_autorot_opts_default(ab_coupling_autorot_opts *o) {
  o->tol = 1e-7;
  o->max_iter = 40;
  ab_coupling_periodic_opts_default(&o->periodic);
}

/* The flight condition of airspeed V at disk angle alpha (positive: flow up through the disk) at rotor speed om:
 * mu = V cos(alpha) / (om R), lambda = -V sin(alpha) / (om R) (lambda positive down through the disk). */
static void flight_at(ab_coupling_rotor *r, double V, double alpha, double om, double *mu, double *lf) {
  *mu = V * cos(alpha) / (om * r->R);
  *lf = -V * sin(alpha) / (om * r->R);
  ab_coupling_rotor_set_flight(r, *mu, *lf);
}

/* Mean shaft torque (N m) of the periodic state at rotor speed om, from the rotor's current state. */
static ab_status torque_at(ab_ctx *ctx, ab_coupling_rotor *r, double V, double alpha, double om,
                           const ab_coupling_periodic_opts *po, ab_coupling_rev *rev, double *Q) {
  ab_status st = AB_OK;
  double mu, lf;
  AB_TRY(ab_coupling_rotor_set_omega(ctx, r, om));
  flight_at(r, V, alpha, om, &mu, &lf);
  AB_TRY(ab_coupling_rotor_periodic(ctx, r, po, rev));
  *Q = rev->cq * r->norm_T * r->R;
cleanup:
  return st;
}

/* torque_at without recording an error: *ok = 0 when the periodic state at om diverges or is not found (the rotor is
 * then restarted from rest); other failures are returned. */
static ab_status trial(ab_coupling_rotor *r, double V, double alpha, double om, const ab_coupling_periodic_opts *po,
                       ab_coupling_rev *rev, double *Q, int *ok) {
  const ab_status st = torque_at(NULL, r, V, alpha, om, po, rev, Q);
  *ok = st == AB_OK;
  if (st == AB_E_DIVERGED || st == AB_E_NO_CONVERGENCE) return ab_coupling_rotor_init(NULL, r, 0.0, 1);
  return st;
}

/* Sort a trial speed into the search's bounds (ab_coupling_autorotation). */
static void classify(double w, double q, int ok, double *lo, double *hi, double *floor_w) {
  if (!ok)
    *floor_w = fmax(*floor_w, w);
  else if (q < 0.0)
    *lo = fmax(*lo, w);
  else if (q > 0.0 && w > fmax(*lo, *floor_w))
    *hi = fmin(*hi, w);
}

ab_status ab_coupling_autorotation(ab_ctx *ctx, ab_coupling_rotor *r, double V, double alpha,
                                   const ab_coupling_autorot_opts *opts, ab_coupling_autorot_result *out) {
  ab_status st = AB_OK;
  ab_coupling_autorot_opts o;
  AB_CHECK(r && out, AB_E_USAGE, "ab_coupling_autorotation: NULL argument");
  AB_CHECK(isfinite(V) && V > 0.0 && isfinite(alpha), AB_E_USAGE,
           "autorotation: the airspeed must be > 0 m/s (got %g) and the disk angle finite", V);
  if (opts)
    o = *opts;
  else
    ab_coupling_autorot_opts_default(&o);
  o.periodic.reuse_jacobian = 0;
  memset(out, 0, sizeof *out);
  /* The stable autorotation is a zero of Q(Omega) through which Q rises (below it the air drives the rotor, Q < 0).
   * At high mu Q(Omega) may also fall through zero at a lower speed (an unstable equilibrium: Q > 0 and falling below
   * it), and a speed far too low may have no periodic state (flapping diverges). Search: lo = the highest speed seen
   * with Q < 0, hi = the lowest speed above the floor with Q > 0, the floor = the highest speed known to be on the
   * low-speed side (diverged, or Q > 0 and falling); secant steps when the secant slope is positive and the step stays
   * inside (max(lo, floor), hi) and within a factor 1.5 of the last speed, else bisection of a finite bracket, else 1.5
   * times up from its low end (or down from hi). Converged when the step is below tol with a positive secant slope and
   * a speed with Q < 0 seen, or when |CQ| <= 1e-10. */
  double w0 = r->Omega, w1 = 1.05 * r->Omega, q0 = NAN, q1 = NAN, lo = 0.0, hi = INFINITY, floor_w = 0.0;
  double q_min = INFINITY, w_min = NAN; /* the least torque found, for the message when there is no autorotation */
  int ok0 = 0, ok1 = 0, it = 0, done = 0;
  AB_TRY(trial(r, V, alpha, w0, &o.periodic, &out->rev, &q0, &ok0));
  classify(w0, q0, ok0, &lo, &hi, &floor_w);
  for (; it < o.max_iter && !done; it++) {
    AB_TRY(trial(r, V, alpha, w1, &o.periodic, &out->rev, &q1, &ok1));
    classify(w1, q1, ok1, &lo, &hi, &floor_w);
    if (ok1 && q1 < q_min) q_min = q1, w_min = w1;
    const double slope = ok0 && ok1 ? (q1 - q0) / (w1 - w0) : NAN;
    /* torque at the solution's level of CQ (1e-10, against 1e-4 for a rotor's profile torque): zero to the loop's
     * accuracy, too small for its sign or slope to tell the side */
    const double q_tiny = 1e-10 * r->norm_T * r->R;
    if (ok1 && fabs(q1) <= q_tiny) {
      done = 1;
      break;
    }
    if (q0 > q_tiny && q1 > q_tiny && slope < 0.0) floor_w = fmax(floor_w, fmax(w0, w1));
    const double a = fmax(lo, floor_w);
    if (!(hi > a)) hi = INFINITY; /* that speed with Q > 0 was on the low-speed side */
    done = lo > 0.0 && slope > 0.0 && fabs(w1 - w0) <= o.tol * w1;
    if (done) break;
    /* no speed with Q < 0 and the low-speed side closing on the lowest Q > 0: Q has a positive minimum */
    if (lo == 0.0 && isfinite(hi) && hi - floor_w <= o.tol * hi) break;
    double w2 = slope > 0.0 ? w1 - q1 / slope : NAN;
    if (!(w2 > a && w2 < hi && w2 < 1.5 * w1 && w2 > w1 / 1.5)) {
      if (isfinite(hi) && a > 0.0)
        w2 = 0.5 * (a + hi);
      else if (isfinite(hi))
        w2 = hi / 1.5;
      else
        w2 = 1.5 * fmax(a, w1);
    }
    w0 = w1, q0 = q1, ok0 = ok1, w1 = w2;
  }
  AB_CHECK(done || lo > 0.0, AB_E_NO_CONVERGENCE,
           "autorotation: the shaft torque stays positive (the rotor absorbs power at every speed tried, least %g N m "
           "at %g rad/s; airspeed %g m/s, disk angle %g deg): this collective does not autorotate at this flight "
           "condition",
           q_min, w_min, V, alpha / AB_DEG);
  AB_CHECK(done, AB_E_NO_CONVERGENCE,
           "autorotation: no rotor speed with zero shaft torque after %d iterations (airspeed %g m/s, disk angle %g "
           "deg; last %g rad/s, torque %g N m): the collective may not autorotate at this flight condition",
           o.max_iter, V, alpha / AB_DEG, w1, q1);
  out->omega = w1;
  out->torque = q1;
  out->mu = r->mu;
  out->lambda_free = r->lambda_free;
  out->iterations = it + 1;
  /* Q_Omega by central differences at the solution (the torque's stiffness that sets the rotor-speed dynamics) */
  {
    const double d = 1e-3 * w1;
    double qp, qm;
    ab_coupling_rev rv;
    AB_TRY(torque_at(ctx, r, V, alpha, w1 + d, &o.periodic, &rv, &qp));
    AB_TRY(torque_at(ctx, r, V, alpha, w1 - d, &o.periodic, &rv, &qm));
    out->dQ_dOmega = (qp - qm) / (2.0 * d);
    AB_TRY(torque_at(ctx, r, V, alpha, w1, &o.periodic, &out->rev, &out->torque));
  }
cleanup:
  return st;
}
