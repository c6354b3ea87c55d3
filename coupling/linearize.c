/* Quasi-static derivatives of the rotor's hub loads: the change of the one-revolution averages of the periodic
 * response to a small steady change of each input, blade and inflow states re-equilibrated (docs/theory.md
 * "Rotor derivatives").
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "coupling/coupling_impl.h"

static const char *const in_names[AB_COUPLING_DERIV_NIN] = {"u", "v",       "w",        "p",        "q",
                                                            "r", "theta_0", "theta_1c", "theta_1s", "omega"};
static const char *const out_names[AB_COUPLING_DERIV_NOUT] = {"X", "Y", "Z", "L", "M", "N", "Q"};
const char *ab_coupling_deriv_input_name(int i) { return i >= 0 && i < AB_COUPLING_DERIV_NIN ? in_names[i] : "?"; }
const char *ab_coupling_deriv_output_name(int i) { return i >= 0 && i < AB_COUPLING_DERIV_NOUT ? out_names[i] : "?"; }

void ab_coupling_deriv_opts_default(ab_coupling_deriv_opts *o) {
  o->rel_step = 1e-3;
  ab_coupling_periodic_opts_default(&o->periodic);
  o->periodic.reuse_jacobian = 1;
}

/* The base operating point, restored after every perturbation. */
typedef struct base_point {
  ab_coupling_controls c;
  ab_coupling_hub hub;
  int has_hub;
  double mu, lambda_free, omega;
} base_point;

/* The rotor's current inputs as the base point. */
static void base_get(const ab_coupling_rotor *r, base_point *b) {
  ab_coupling_rotor_get_controls(r, &b->c);
  b->hub = r->hub;
  b->has_hub = r->has_hub;
  b->mu = r->mu;
  b->lambda_free = r->lambda_free;
  b->omega = r->Omega;
}

static void restore_inputs(ab_ctx *ctx, ab_coupling_rotor *r, const base_point *b) {
  ab_coupling_rotor_set_controls(r, &b->c);
  ab_coupling_rotor_set_hub(r, b->has_hub ? &b->hub : NULL);
  ab_coupling_rotor_set_flight(r, b->mu, b->lambda_free);
  if (r->Omega != b->omega) (void)ab_coupling_rotor_set_omega(ctx, r, b->omega);
}
static void restore(ab_ctx *ctx, ab_coupling_rotor *r, const base_point *b, const double *y0) {
  restore_inputs(ctx, r, b);
  ab_coupling_rotor_state_set(r, y0);
}

/* Apply input i changed by d (SI) to the base point. u, v along the hub's X (aft) and Y (starboard): the hub's
 * velocity, which the blades' aerodynamics see (in forward flight u changes the advance ratio instead, so that the
 * inflow's mass flow and wake skew follow); w up along Z: the free-stream inflow ratio (lambda += w / Omega R, which
 * the blades and the inflow model both see); p, q, r the hub's steady angular rates about X, Y, Z (inertial and
 * aerodynamic); the controls; Omega at constant airspeed (mu and lambda scaled by Omega_0 / Omega). */
static ab_status apply(ab_ctx *ctx, ab_coupling_rotor *r, const base_point *b, int i, double d) {
  ab_status st = AB_OK;
  ab_coupling_hub h;
  if (b->has_hub)
    h = b->hub;
  else
    memset(&h, 0, sizeof h);
  ab_coupling_controls c = b->c;
  const double VR = b->omega * r->R;
  switch (i) {
    case 0:
      if (b->mu > 2.0 * fabs(d) / VR)
        ab_coupling_rotor_set_flight(r, b->mu - d / VR, b->lambda_free);
      else {
        h.vel[0] += d;
        ab_coupling_rotor_set_hub(r, &h);
      }
      break;
    case 1:
      h.vel[1] += d;
      ab_coupling_rotor_set_hub(r, &h);
      break;
    case 2:
      ab_coupling_rotor_set_flight(r, b->mu, b->lambda_free + d / VR);
      break;
    case 3:
    case 4:
    case 5:
      h.rate[i - 3] += d;
      ab_coupling_rotor_set_hub(r, &h);
      break;
    case 6:
      c.collective += d;
      ab_coupling_rotor_set_controls(r, &c);
      break;
    case 7:
      c.cyclic_c += d;
      ab_coupling_rotor_set_controls(r, &c);
      break;
    case 8:
      c.cyclic_s += d;
      ab_coupling_rotor_set_controls(r, &c);
      break;
    default: {
      const double om = b->omega + d;
      AB_TRY(ab_coupling_rotor_set_omega(ctx, r, om));
      ab_coupling_rotor_set_flight(r, b->mu * b->omega / om, b->lambda_free * b->omega / om);
      break;
    }
  }
cleanup:
  return st;
}

/* The outputs of a periodic state's revolution averages: hub forces and moments (fixed hub frame), shaft torque. */
static void outputs(const ab_coupling_rev *rev, double out[AB_COUPLING_DERIV_NOUT]) {
  for (int d = 0; d < 6; d++) out[d] = rev->hub_mean[d];
  out[6] = -rev->hub_mean[5]; /* the shaft torque, N m (CQ is on the tip speed the blades see) */
}

ab_status ab_coupling_derivatives(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_deriv_opts *opts,
                                  ab_coupling_derivs *out) {
  ab_status st = AB_OK;
  ab_coupling_deriv_opts o;
  base_point b;
  double *y0 = NULL;
  AB_CHECK(r && out, AB_E_USAGE, "ab_coupling_derivatives: NULL argument");
  if (opts)
    o = *opts;
  else
    ab_coupling_deriv_opts_default(&o);
  memset(out, 0, sizeof *out);
  base_get(r, &b);
  AB_ALLOC(y0, r->ny);
  /* the base periodic state and its averages */
  {
    ab_coupling_rev rev;
    AB_TRY(ab_coupling_rotor_periodic(ctx, r, &o.periodic, &rev));
    outputs(&rev, out->base);
    ab_coupling_rotor_state_get(r, y0);
  }
  const double VR = b.omega * r->R, h = o.rel_step > 0.0 ? o.rel_step : 1e-3;
  for (int i = 0; i < AB_COUPLING_DERIV_NIN; i++) {
    /* steps: velocities 1e-3 of the tip speed, rates and Omega 1e-3 of Omega, angles 1e-3 rad (rel_step scales them) */
    const double d = i < 3 ? h * VR : (i < 6 || i == 9 ? h * b.omega : h);
    double v[2][AB_COUPLING_DERIV_NOUT];
    for (int s = 0; s < 2; s++) {
      ab_coupling_rev rev;
      AB_TRY(apply(ctx, r, &b, i, s ? -d : d));
      ab_status ps = ab_coupling_rotor_periodic(ctx, r, &o.periodic, &rev);
      AB_CHECK(ps == AB_OK, ps,
               "derivatives: no periodic state with %s changed by %+.3g (%s) from the operating point (Omega %g rad/s, "
               "mu %g)",
               in_names[i], s ? -d : d, i < 3 ? "m/s" : (i < 6 || i == 9 ? "rad/s" : "rad"), b.omega, b.mu);
      outputs(&rev, v[s]);
      restore(ctx, r, &b, y0);
    }
    for (int k = 0; k < AB_COUPLING_DERIV_NOUT; k++) out->d[k][i] = (v[0][k] - v[1][k]) / (2.0 * d);
    out->step[i] = d;
  }
  out->n_states = r->ny;
cleanup:
  if (r && y0) restore(ctx, r, &b, y0);
  ab_free(y0);
  return st;
}

/* ---- the aeroelastic linear time-invariant model ----------------------------------------------------------------- */
static const char *const lti_out_names[AB_COUPLING_LTI_NOUT] = {"X", "Y", "Z",      "L",       "M",
                                                                "N", "Q", "beta_0", "beta_1c", "beta_1s"};
const char *ab_coupling_lti_input_name(int i) {
  return i >= 0 && i < AB_COUPLING_LTI_NIN ? in_names[i] : (i == AB_COUPLING_LTI_NIN ? "Q_drive" : "?");
}
const char *ab_coupling_lti_output_name(int i) { return i >= 0 && i < AB_COUPLING_LTI_NOUT ? lti_out_names[i] : "?"; }

void ab_coupling_lti_opts_default(ab_coupling_lti_opts *o) {
  o->gain = NULL;
  o->fd_step = 1e-6;
  o->input_step = 1e-4;
  ab_coupling_periodic_opts_default(&o->periodic);
}

void ab_coupling_lti_destroy(ab_coupling_lti **m) {
  if (!m || !*m) return;
  ab_free((*m)->A);
  ab_free((*m)->B);
  ab_free((*m)->C);
  ab_free((*m)->D);
  ab_free((*m)->state_names);
  ab_free(*m);
  *m = NULL;
}

/* The outputs of the lti model at the rotor's current state and inputs: hub loads (fixed frame), the shaft torque and
 * the tip-path plane (multiblade flap of the tip over the span). */
static void lti_outputs(const ab_coupling_rotor *r, const ab_coupling_output *o, double *g) {
  const double span = r->R - r->e;
  for (int d = 0; d < 6; d++) g[d] = o->hub_fixed[d];
  g[6] = -o->hub_fixed[5];
  g[7] = g[8] = g[9] = 0.0;
  for (int b = 0; b < r->nb; b++) {
    const double psib = o->psi + 2.0 * AB_PI * b / r->nb, beta = o->tip_w[b] / span;
    g[7] += beta / r->nb;
    g[8] += 2.0 * beta * cos(psib) / r->nb;
    g[9] += 2.0 * beta * sin(psib) / r->nb;
  }
  if (r->nb == 1) g[8] = g[9] = 0.0; /* one blade: no tip-path plane */
}

/* One evaluation at azimuth psi, state y and input i changed by d (i < 0: none): the state derivative into f (ny), the
 * outputs into g, and for the algebraic uniform inflow the residual of its momentum balance into a (ni; NULL without
 * it). The rotor's inputs are restored by the caller. */
static ab_status lti_eval(ab_ctx *ctx, ab_coupling_rotor *r, const base_point *bp, double psi, const double *y, int i,
                          double d, double *f, double *g, double *a) {
  ab_status st = AB_OK;
  ab_coupling_output o;
  if (i >= 0) AB_TRY(apply(ctx, r, bp, i, d));
  ab_coupling_rotor_state_set(r, y);
  r->psi = psi;
  AB_TRY(ab_coupling_rotor_get(ctx, r, &o));
  memcpy(f, r->k1, (size_t)r->ny * sizeof *f);
  lti_outputs(r, &o, g);
  if (a) {
    const int pos = r->ct_aero > 0.0;
    AB_TRY(
        ab_coupling_inflow_steady(ctx, r, pos ? r->ct_aero : 0.0, pos ? r->cmx_aero : 0.0, pos ? r->cmy_aero : 0.0, a));
    for (int k = 0; k < r->ni; k++) a[k] -= y[2 * r->n * r->nb + k];
  }
  if (i >= 0) restore_inputs(ctx, r, bp);
cleanup:
  return st;
}

ab_status ab_coupling_lti_build(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_lti_opts *opts,
                                ab_coupling_lti **out) {
  ab_status st = AB_OK;
  ab_coupling_lti_opts o;
  ab_coupling_lti *m = NULL;
  base_point bp;
  ab_coupling_rev rev;
  double *orbit = NULL, *psis = NULL, *J = NULL, *T = NULL, *Td = NULL, *W = NULL, *X = NULL, *fp = NULL, *fm = NULL;
  double *y = NULL, *yx = NULL, *hs = NULL;
  lapack_int *ipiv = NULL;
  int *keep = NULL;
  AB_CHECK(r && out, AB_E_USAGE, "ab_coupling_lti_build: NULL argument");
  AB_CHECK(!r->sp_on, AB_E_USAGE, "ab_coupling_lti_build: call it with the rotor speed held (it frees it itself)");
  *out = NULL;
  if (opts)
    o = *opts;
  else
    ab_coupling_lti_opts_default(&o);
  base_get(r, &bp);
  /* the periodic orbit at the held speed, sampled at every step of one period in the fixed frame: 1/Nb revolution for
   * identical blades, a single azimuth in the hover of an axisymmetric rotor (the multiblade system is constant) */
  AB_TRY(ab_coupling_rotor_periodic(ctx, r, &o.periodic, &rev));
  const int ny0 = r->ny, nq = 2 * r->n * r->nb, ni = r->ni, alg = r->inflow_uniform ? ni : 0, nzb = r->nz_body;
  const int axisym = ab_coupling_axisym_hover(r) && ab_coupling_body_isotropic(r);
  const int ns = axisym ? 1 : (!r->blades_differ && r->spr % r->nb == 0 ? r->spr / r->nb : r->spr);
  AB_ALLOC(orbit, (size_t)ns * (size_t)ny0);
  AB_ALLOC(psis, ns);
  for (int j = 0; j < ns; j++) {
    psis[j] = r->psi;
    ab_coupling_rotor_state_get(r, orbit + (size_t)j * ny0);
    if (j + 1 < ns) AB_TRY(ab_coupling_rotor_step(ctx, r));
  }
  /* a free or governed speed: its states join (the drive torque's integrator at the orbit's mean shaft torque) and the
   * drive torque is an input; a free rotor's azimuth lead is dropped (no force depends on it: a neutral phase) */
  const int spd = r->sp_mode != AB_INPUT_SPEED_FIXED;
  if (spd) AB_TRY(ab_coupling_rotor_set_speed_free(ctx, r, 1, -rev.hub_mean[5]));
  const int ny = r->ny, lead = spd ? r->zoff + r->nz - 1 : -1;
  const int nu = AB_COUPLING_LTI_NIN + spd, no = AB_COUPLING_LTI_NOUT;
  AB_ALLOC(keep, ny);
  int nx = 0;
  for (int k = 0; k < ny; k++) {
    keep[k] = !(alg && k >= nq && k < nq + alg) && !(k == lead && r->sp_mode == AB_INPUT_SPEED_FREE);
    nx += keep[k];
  }
  /* columns of J: the ny states then the nu inputs; rows: f (ny), g (no), the algebraic residual (alg) */
  const int nr = ny + no + alg, nc = ny + nu;
  AB_ALLOC(m, 1);
  m->nx = nx;
  m->nu = nu;
  m->no = no;
  m->samples = ns;
  m->averaged = !axisym;
  m->speed_free = spd;
  AB_ALLOC(m->A, (size_t)nx * nx);
  AB_ALLOC(m->B, (size_t)nx * nu);
  AB_ALLOC(m->C, (size_t)no * nx);
  AB_ALLOC(m->D, (size_t)no * nu);
  AB_ALLOC(m->state_names, nx);
  AB_ALLOC(J, (size_t)nr * nc);
  AB_ALLOC(T, (size_t)ny * ny);
  AB_ALLOC(Td, (size_t)ny * ny);
  AB_ALLOC(W, (size_t)ny * (ny + nu));
  AB_ALLOC(X, (size_t)ny * ny);
  AB_ALLOC(y, ny);
  AB_ALLOC(yx, ny);
  AB_ALLOC(hs, ny);
  AB_ALLOC(fp, nr);
  AB_ALLOC(fm, nr);
  AB_ALLOC(ipiv, ny);
  /* difference steps: the states' as the loop's other Jacobians take them (ab_coupling_fd_steps), the inputs'
   * input_step of the tip speed (velocities), of Omega (rates), in rad (controls) or of the rotor's aerodynamic torque
   * scale rho A (Omega R)^2 R (drive torque) */
  for (int j = 0; j < ns; j++) {
    /* the orbit's state in the layout with the speed states (lead and speed change 0) */
    const double *yj = orbit + (size_t)j * ny0;
    memcpy(yx, yj, (size_t)r->zoff * sizeof *yx);
    for (int k = 0; k < 2; k++) {
      memcpy(yx + r->zoff + k * r->nz, yj + r->zoff + k * nzb, (size_t)nzb * sizeof *yx);
      if (spd) yx[r->zoff + k * r->nz + nzb] = 0.0;
    }
    const double *y0 = yx;
    ab_coupling_fd_steps(r, y0, o.fd_step, hs);
    for (int c = 0; c < nc; c++) {
      const int in = c - ny;
      double h;
      if (c < ny) {
        h = hs[c];
      } else if (in == AB_COUPLING_LTI_NIN) {
        h = o.input_step * r->norm_T * r->R;
      } else {
        h = o.input_step * (in < 3 ? r->Omega * r->R : (in < 6 ? r->Omega : 1.0));
      }
      for (int sgn = 0; sgn < 2; sgn++) {
        double *v = sgn ? fm : fp;
        const double dd = sgn ? -h : h;
        memcpy(y, y0, (size_t)ny * sizeof *y);
        if (c < ny) y[c] += dd;
        if (in == AB_COUPLING_LTI_NIN) r->sp_Qin = dd;
        st = lti_eval(ctx, r, &bp, psis[j], y, c < ny || in == AB_COUPLING_LTI_NIN ? -1 : in, dd, v, v + ny,
                      alg ? v + ny + no : NULL);
        r->sp_Qin = 0.0;
        AB_TRY(st);
      }
      for (int k = 0; k < nr; k++) J[k + (size_t)c * nr] = (fp[k] - fm[k]) / (2.0 * h);
    }
    /* the algebraic inflow condensed: dy_a = -R_a^-1 (R_d dy_d + R_u du), its columns folded into the others */
    if (alg) {
      const int a0 = nq; /* the inflow states' columns */
      double Ra[64];
      AB_CHECK(alg * alg <= 64, AB_E_USAGE, "linear model: %d algebraic inflow states (at most 8)", alg);
      for (int p = 0; p < alg; p++)
        for (int q = 0; q < alg; q++) Ra[p + q * alg] = J[(ny + no + p) + (size_t)(a0 + q) * nr];
      double *Xa = W; /* alg x nc: -R_a^-1 R (the residual's rows) */
      for (int c = 0; c < nc; c++)
        for (int p = 0; p < alg; p++) Xa[p + (size_t)c * alg] = -J[(ny + no + p) + (size_t)c * nr];
      AB_CHECK(LAPACKE_dgesv(LAPACK_COL_MAJOR, alg, nc, Ra, alg, ipiv, Xa, alg) == 0, AB_E_NUMERIC,
               "linear model: the uniform inflow's momentum balance has no derivative at psi = %g deg",
               psis[j] / AB_DEG);
      for (int c = 0; c < nc; c++) {
        if (c >= a0 && c < a0 + alg) continue;
        for (int k = 0; k < ny + no; k++) {
          double s = 0.0;
          for (int p = 0; p < alg; p++) s += J[k + (size_t)(a0 + p) * nr] * Xa[p + (size_t)c * alg];
          J[k + (size_t)c * nr] += s;
        }
      }
    }
    /* multiblade coordinates over the kept states: A_m = T^-1 (A T - Td), B_m = T^-1 B, C_m = C T */
    ab_coupling_mbc_matrices(r, psis[j], T, Td);
    double *AT = W, *Tk = X; /* [A T - Td, B] (nx x (nx + nu)); T over the kept states */
    for (int k = 0, kr = 0; k < ny; k++) {
      if (!keep[k]) continue;
      for (int c = 0, kc = 0; c < ny; c++) {
        if (!keep[c]) continue;
        double s = -Td[k + (size_t)c * ny];
        for (int l = 0; l < ny; l++)
          if (keep[l]) s += J[k + (size_t)l * nr] * T[l + (size_t)c * ny];
        AT[kr + (size_t)kc * nx] = s;
        Tk[kr + (size_t)kc * nx] = T[k + (size_t)c * ny];
        kc++;
      }
      for (int i = 0; i < nu; i++) AT[kr + (size_t)(nx + i) * nx] = J[k + (size_t)(ny + i) * nr];
      kr++;
    }
    AB_CHECK(LAPACKE_dgesv(LAPACK_COL_MAJOR, nx, nx + nu, Tk, nx, ipiv, AT, nx) == 0, AB_E_NUMERIC,
             "linear model: singular multiblade transform at psi = %g deg", psis[j] / AB_DEG);
    for (size_t k = 0; k < (size_t)nx * nx; k++) m->A[k] += AT[k] / ns;
    for (size_t k = 0; k < (size_t)nx * nu; k++) m->B[k] += AT[(size_t)nx * nx + k] / ns;
    for (int k = 0; k < no; k++) {
      for (int c = 0, kc = 0; c < ny; c++) {
        if (!keep[c]) continue;
        double s = 0.0;
        for (int l = 0; l < ny; l++)
          if (keep[l]) s += J[(ny + k) + (size_t)l * nr] * T[l + (size_t)c * ny];
        m->C[k + (size_t)kc * no] += s / ns;
        kc++;
      }
      for (int i = 0; i < nu; i++) m->D[k + (size_t)i * no] += J[(ny + k) + (size_t)(ny + i) * nr] / ns;
    }
    /* the outputs at the operating point: the orbit's average */
    AB_TRY(lti_eval(ctx, r, &bp, psis[j], y0, -1, 0.0, fp, fp + ny, alg ? fp + ny + no : NULL));
    for (int k = 0; k < no; k++) m->y0[k] += fp[ny + k] / ns;
  }
  /* names: per multiblade group and kept mode its displacement and rate, the inflow states, the body dofs, the speed */
  {
    int k = 0;
    for (int g = 0; g < r->nb; g++) {
      char grp[16];
      const int nc1 = (r->nb - 1) / 2;
      if (g == 0)
        snprintf(grp, sizeof grp, r->nb == 1 ? "blade" : "collective");
      else if (g <= 2 * nc1)
        snprintf(grp, sizeof grp, "%s%d", g % 2 ? "cos" : "sin", (g + 1) / 2);
      else
        snprintf(grp, sizeof grp, "differential");
      for (int d = 0; d < 2; d++)
        for (int i = 0; i < r->n; i++) {
          char lab[8];
          ab_coupling_blade_label(r, i, lab, sizeof lab);
          snprintf(m->state_names[k++], sizeof m->state_names[0], "%s %s%s", lab, grp, d ? " rate" : "");
        }
    }
    if (!alg)
      for (int i = 0; i < ni; i++) snprintf(m->state_names[k++], sizeof m->state_names[0], "inflow %d", i + 1);
    for (int d = 0; d < 2; d++)
      for (int z = 0; z < r->nz; z++) {
        if (!keep[r->zoff + d * r->nz + z]) continue;
        if (r->zdof[z] == AB_COUPLING_DOF_SPEED)
          snprintf(m->state_names[k++], sizeof m->state_names[0], "%s", d ? "rotor speed" : "rotor azimuth lead");
        else
          snprintf(m->state_names[k++], sizeof m->state_names[0], "body %s%s", ab_input_body_dof_name(r->zdof[z]),
                   d ? " rate" : "");
      }
  }
  m->omega = r->Omega;
  m->mu = r->mu;
  m->controls = bp.c;
  /* a time-averaged model misses the harmonic coupling's share of the quasi-static response: D takes the difference
   * to the periodic response's derivatives, so that the model settles where the rotor does */
  if (o.gain && m->averaged) {
    double *Xs = W; /* A^-1 B (nx x nu), A factorised in X */
    memcpy(X, m->A, (size_t)nx * nx * sizeof *X);
    memcpy(Xs, m->B, (size_t)nx * nu * sizeof *Xs);
    AB_CHECK(LAPACKE_dgesv(LAPACK_COL_MAJOR, nx, nu, X, nx, ipiv, Xs, nx) == 0, AB_E_NUMERIC,
             "linear model: singular A (a neutral mode): no steady-state gain to match");
    for (int k = 0; k < AB_COUPLING_DERIV_NOUT; k++) {
      double big = 0.0;
      for (int i = 0; i < AB_COUPLING_LTI_NIN; i++) big = fmax(big, fabs(o.gain->d[k][i]));
      for (int i = 0; i < AB_COUPLING_LTI_NIN; i++) {
        double g = m->D[k + (size_t)i * no];
        for (int j = 0; j < nx; j++) g -= m->C[k + (size_t)j * no] * Xs[j + (size_t)i * nx];
        const double dd = o.gain->d[k][i] - g;
        m->D[k + (size_t)i * no] += dd;
        if (big > 0.0) m->gain_change = fmax(m->gain_change, fabs(dd) / big);
      }
    }
    m->gain_matched = 1;
  }
  *out = m;
  m = NULL;
cleanup:
  if (r) {
    r->sp_Qin = 0.0;
    (void)ab_coupling_rotor_set_speed_free(ctx, r, 0, 0.0);
  }
  if (r && orbit) {
    restore(ctx, r, &bp, orbit);
    r->psi = psis[0];
  }
  ab_coupling_lti_destroy(&m);
  ab_free(orbit);
  ab_free(psis);
  ab_free(J);
  ab_free(T);
  ab_free(Td);
  ab_free(W);
  ab_free(X);
  ab_free(y);
  ab_free(yx);
  ab_free(hs);
  ab_free(fp);
  ab_free(fm);
  ab_free(ipiv);
  ab_free(keep);
  return st;
}
