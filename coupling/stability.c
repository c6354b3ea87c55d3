/* Aeroelastic stability of the rotor linearised about its periodic state: the constant-coefficient system in
 * multiblade coordinates (hover, axisymmetric) and Floquet theory on the one-revolution (or 1/Nb-revolution,
 * blade-shifted) map, with labels from the multiblade content of each eigenvector. docs/theory.md "Stability".
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "coupling/coupling_impl.h"

void ab_coupling_stab_opts_default(ab_coupling_stab_opts *o) {
  o->method = AB_COUPLING_STAB_AUTO;
  o->fd_step = 1e-6;
  o->symmetric = 1;
}

const char *ab_coupling_stab_method_name(ab_coupling_stab_method m) {
  return m == AB_COUPLING_STAB_EIGEN ? "eigen" : (m == AB_COUPLING_STAB_FLOQUET ? "floquet" : "auto");
}

void ab_coupling_stab_result_destroy(ab_coupling_stab_result **res) {
  if (!res || !*res) return;
  ab_free((*res)->modes);
  ab_free(*res);
  *res = NULL;
}

/* Multiblade groups of Nb blades: 0 collective, then (cos, sin) pairs of the harmonics m = 1..(Nb-1)/2, then the
 * differential (Nb even). Group g of blade b at azimuth psi_b: basis value, its first and second psi derivatives. */
static int n_cyclic(int nb) { return (nb - 1) / 2; }
static int group_harmonic(int nb, int g) {
  if (g == 0) return 0;
  if (g <= 2 * n_cyclic(nb)) return (g + 1) / 2;
  return nb / 2; /* differential */
}
static void group_basis(int nb, int g, int b, double psib, double *t, double *dt, double *ddt) {
  if (g == 0) {
    *t = 1.0, *dt = 0.0, *ddt = 0.0;
  } else if (g <= 2 * n_cyclic(nb)) {
    const int m = (g + 1) / 2;
    const double c = cos(m * psib), s = sin(m * psib);
    if (g % 2) { /* cos */
      *t = c, *dt = -m * s, *ddt = -m * m * c;
    } else {
      *t = s, *dt = m * c, *ddt = -m * m * s;
    }
  } else {
    *t = (b % 2) ? -1.0 : 1.0, *dt = 0.0, *ddt = 0.0;
  }
}

void ab_coupling_mbc_matrices(const ab_coupling_rotor *r, double psi, double *T, double *Td) {
  const int n = r->n, nb = r->nb, ny = r->ny;
  const double Om = r->Omega;
  memset(T, 0, (size_t)ny * ny * sizeof *T);
  memset(Td, 0, (size_t)ny * ny * sizeof *Td);
  for (int b = 0; b < nb; b++) {
    const double psib = psi + 2.0 * AB_PI * b / nb;
    for (int g = 0; g < nb; g++) {
      double t, d, dd;
      group_basis(nb, g, b, psib, &t, &d, &dd);
      for (int i = 0; i < n; i++) {
        const size_t rq = (size_t)b * 2 * n + i, rv = rq + n, cq = (size_t)g * 2 * n + i, cv = cq + n;
        T[rq + cq * ny] = t;
        T[rv + cv * ny] = t;
        T[rv + cq * ny] = Om * d;
        Td[rq + cq * ny] = Om * d;
        Td[rv + cv * ny] = Om * d;
        Td[rv + cq * ny] = Om * Om * dd;
      }
    }
  }
  for (int i = 2 * n * nb; i < ny; i++) T[i + (size_t)i * ny] = 1.0;
}

/* Blade-mode type of kept mode i from its tip deflections (0 flap, 1 lag, 2 torsion; twist on a tenth of R). */
static int mode_type(const ab_coupling_rotor *r, int i) {
  const double w = fabs(r->red->tip_w[i]), v = fabs(r->red->tip_v[i]), p = 0.1 * r->R * fabs(r->red->tip_phi[i]);
  return w >= v && w >= p ? 0 : (v >= p ? 1 : 2);
}

void ab_coupling_blade_label(const ab_coupling_rotor *r, int i, char *out, size_t len) {
  static const char L[3] = {'F', 'L', 'T'};
  const int t = mode_type(r, i);
  int order = 1;
  for (int k = 0; k < r->n; k++)
    if (k != i && mode_type(r, k) == t && r->red->freq[k] < r->red->freq[i]) order++;
  snprintf(out, len, "%d%c", order, L[t]);
}

typedef struct cand {
  double omega; /* rad/s >= 0 */
  int branch;   /* 0 collective/differential, +1 progressive, -1 regressing, 2 inflow/none */
} cand;

/* Label and fixed-frame frequency of one eigenpair. s0: exponent (1/s) in the principal range; period: the frequency
 * ambiguity (rad/s; 0 = none, the eigen method); vr, vl: right and left eigenvectors in multiblade coordinates. */
static void classify(const ab_coupling_rotor *r, double complex s0, double period, const double complex *vr,
                     const double complex *vl, ab_coupling_stab_mode *md) {
  const int n = r->n, nb = r->nb, ny = r->ny, nq = 2 * n * nb, nz = r->nz;
  double ptot = 0.0, pin = 0.0, best = -1.0, pz[4] = {0, 0, 0, 0}, pzmax = 0.0;
  int bg = 0, bi = 0, bz = -1;
  for (int k = 0; k < ny; k++) ptot += cabs(vr[k] * vl[k]);
  if (!(ptot > 0.0)) ptot = 1.0;
  for (int k = nq; k < r->zoff; k++) pin += cabs(vr[k] * vl[k]) / ptot;
  for (int k = 0; k < nz; k++) {
    const int a = r->zoff + k, b = a + nz;
    pz[k] = (cabs(vr[a] * vl[a]) + cabs(vr[b] * vl[b])) / ptot;
    if (pz[k] > pzmax) pzmax = pz[k], bz = k;
  }
  for (int g = 0; g < nb; g++)
    for (int i = 0; i < n; i++) {
      const size_t a = (size_t)g * 2 * n + i;
      const double p = (cabs(vr[a] * vl[a]) + cabs(vr[a + n] * vl[a + n])) / ptot;
      if (p > best) best = p, bg = g, bi = i;
    }
  /* the signature: participation by blade mode, by harmonic class, of the inflow */
  {
    const int nmode = n < AB_COUPLING_STAB_SIG - 14 ? n : AB_COUPLING_STAB_SIG - 14;
    for (int k = 0; k < AB_COUPLING_STAB_SIG; k++) md->sig[k] = 0.0;
    for (int g = 0; g < nb; g++)
      for (int i = 0; i < n; i++) {
        const size_t a2 = (size_t)g * 2 * n + i;
        const double p = (cabs(vr[a2] * vl[a2]) + cabs(vr[a2 + n] * vl[a2 + n])) / ptot;
        const int hm = g == 0 ? 0 : (g <= 2 * n_cyclic(nb) ? (g + 1) / 2 : 8);
        if (i < nmode) md->sig[i] += p;
        md->sig[nmode + (hm < 8 ? hm : 8)] += p;
      }
    md->sig[nmode + 9] = pin;
    for (int k = 0; k < nz; k++) md->sig[nmode + 10 + k] = pz[k];
    md->n_sig = nmode + 10 + nz;
  }
  if (bz >= 0 && pzmax > best && pzmax > pin) {
    /* a body mode: fixed frame, its frequency the branch nearest the body's undamped one on its total mass */
    const double wb = sqrt(r->zK[bz] / r->zMt[bz]);
    double omega = fabs(cimag(s0)), err = fabs(omega - wb);
    for (int k = -4; period > 0.0 && k <= 4; k++) {
      const double wk = fabs(cimag(s0) + k * period);
      if (fabs(wk - wb) < err) err = fabs(wk - wb), omega = wk;
    }
    md->real = creal(s0);
    md->omega = omega;
    md->freq_hz = omega / (2.0 * AB_PI);
    md->per_rev = omega / r->Omega;
    const double mag = hypot(md->real, omega);
    md->damping_ratio = mag > 0.0 ? -md->real / mag : 0.0;
    md->unstable = md->real > AB_COUPLING_STAB_NEUTRAL * r->Omega;
    md->blade_mode = -1;
    md->harmonic = -3;
    md->participation = pzmax;
    snprintf(md->frame, sizeof md->frame, "fixed");
    snprintf(md->blade_label, sizeof md->blade_label, "-");
    snprintf(md->label, sizeof md->label, "body %s", ab_input_body_dof_name(r->zdof[bz]));
    return;
  }
  const int inflow = pin > best;
  const int m = inflow ? 0 : group_harmonic(nb, bg);
  const int cyclic = !inflow && bg > 0 && bg <= 2 * n_cyclic(nb);
  const double Om = r->Omega;
  /* the blade mode's damped rotating frequency (per rev): its undamped one with this exponent's decay rate */
  const double nu0 = sqrt(fmax(r->Kt[bi + bi * n] / r->red->M[bi + bi * n], 0.0)) / Om, sg = creal(s0) / Om;
  const double nu = sqrt(fmax(nu0 * nu0 - sg * sg, 0.0));
  /* the differential coordinate changes sign under the blade shift: its branches sit half a period over */
  const double shift = !inflow && bg > 2 * n_cyclic(nb) && nb > 1 ? 0.5 * period : 0.0;
  /* whirl sense of the cyclic pair for the exponent with Im s0 >= 0: +1 progressive (with the rotor) */
  double complex s = s0;
  if (cimag(s) < 0.0) s = conj(s);
  int w0 = 0;
  if (cyclic) {
    const int gc = bg % 2 ? bg : bg - 1, gs = gc + 1;
    double complex c = vr[(size_t)gc * 2 * n + bi], sn = vr[(size_t)gs * 2 * n + bi];
    if (cimag(s0) < 0.0) c = conj(c), sn = conj(sn);
    w0 = cimag(conj(c) * sn) < 0.0 ? 1 : -1;
  }
  /* the frequency: the branch k of the principal value that fits the content (Floquet), or the value itself */
  double omega = cimag(s), err = INFINITY;
  int branch = inflow ? 2 : (cyclic ? 1 : 0);
  const int kmax = period > 0.0 ? 4 : 0;
  if (period == 0.0 && cyclic) {
    /* the frequency is exact (eigen): a whirl with the rotor above m/rev is the progressive branch, below it (and
     * every whirl against the rotor) the regressing one */
    omega = cimag(s);
    branch = w0 > 0 && omega > m * Om ? 1 : -1;
    err = 0.0;
  }
  for (int k = -kmax; k <= kmax && err > 0.0; k++) {
    const double wk = cimag(s) + k * period + shift, aw = fabs(wk);
    if (!cyclic) {
      const double e = inflow ? aw : fabs(aw - nu * Om);
      if (e < err) err = e, omega = aw, branch = inflow ? 2 : 0;
      continue;
    }
    const int wsense = wk >= 0.0 ? w0 : -w0;
    if (wsense > 0) {
      const double e1 = fabs(aw - (nu + m) * Om);
      if (e1 < err) err = e1, omega = aw, branch = 1;
      if (nu < m) {
        const double e2 = fabs(aw - (m - nu) * Om);
        if (e2 < err) err = e2, omega = aw, branch = -1;
      }
    } else if (nu > m) {
      const double e3 = fabs(aw - (nu - m) * Om);
      if (e3 < err) err = e3, omega = aw, branch = -1;
    }
  }
  md->real = creal(s0);
  md->omega = omega;
  md->freq_hz = omega / (2.0 * AB_PI);
  md->per_rev = omega / Om;
  const double mag = hypot(md->real, omega);
  md->damping_ratio = mag > 0.0 ? -md->real / mag : 0.0;
  md->unstable = md->real > AB_COUPLING_STAB_NEUTRAL * r->Omega;
  md->blade_mode = inflow ? -1 : bi;
  md->harmonic = inflow ? -2 : (bg > 2 * n_cyclic(nb) ? -1 : m);
  md->participation = inflow ? pin : best;
  snprintf(md->frame, sizeof md->frame, "%s", nb > 1 ? "fixed" : "rotating");
  if (inflow) {
    snprintf(md->blade_label, sizeof md->blade_label, "-");
    snprintf(md->label, sizeof md->label, "inflow");
    return;
  }
  ab_coupling_blade_label(r, bi, md->blade_label, sizeof md->blade_label);
  static const char *const type[3] = {"flap", "lag", "torsion"};
  const char *t = type[mode_type(r, bi)];
  char tn[32];
  /* the first mode of its type keeps the plain name; higher ones carry their blade label */
  if (md->blade_label[0] == '1')
    snprintf(tn, sizeof tn, "%s", t);
  else
    snprintf(tn, sizeof tn, "%s %s", t, md->blade_label);
  if (nb == 1)
    snprintf(md->label, sizeof md->label, "%s", tn);
  else if (bg == 0)
    snprintf(md->label, sizeof md->label, "collective %s", tn);
  else if (!cyclic)
    snprintf(md->label, sizeof md->label, "differential %s", tn);
  else if (m == 1)
    snprintf(md->label, sizeof md->label, "%s %s", branch > 0 ? "progressive" : "regressing", tn);
  else
    snprintf(md->label, sizeof md->label, "%s %s (cyclic %d)", branch > 0 ? "progressive" : "regressing", tn, m);
}

int ab_coupling_body_isotropic(const ab_coupling_rotor *r) {
  int at[AB_INPUT_BODY_NDOF] = {-1, -1, -1, -1};
  for (int k = 0; k < r->nz; k++)
    if (r->zdof[k] < AB_INPUT_BODY_NDOF) at[r->zdof[k]] = k;
  for (int p = 0; p < 2; p++) {
    const int a = at[2 * p], b = at[2 * p + 1];
    if ((a < 0) != (b < 0)) return 0;
    if (a >= 0 && (r->zM[a] != r->zM[b] || r->zK[a] != r->zK[b] || r->zC[a] != r->zC[b])) return 0;
  }
  return 1;
}

static int cmp_mode(const void *a, const void *b) {
  const ab_coupling_stab_mode *x = a, *y = b;
  if (x->omega != y->omega) return x->omega < y->omega ? -1 : 1;
  return x->real < y->real ? -1 : (x->real > y->real);
}

/* eigenpairs of the real ny x ny matrix A (overwritten) with right and left eigenvectors; w (ny), VR, VL (ny x ny
 * complex, column-major). Returns non-zero on failure. */
static int eig_lr(int ny, double *A, double complex *w, double complex *VR, double complex *VL, double *work) {
  double *wr = work, *wi = wr + ny, *vr = wi + ny, *vl = vr + (size_t)ny * ny;
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'V', 'V', ny, A, ny, wr, wi, vl, ny, vr, ny) != 0) return 1;
  for (int j = 0; j < ny; j++) {
    w[j] = wr[j] + I * wi[j];
    for (int k = 0; k < ny; k++) {
      const size_t a = k + (size_t)j * ny;
      if (wi[j] > 0.0 && j + 1 < ny) {
        const size_t b = k + (size_t)(j + 1) * ny;
        VR[a] = vr[a] + I * vr[b];
        VL[a] = vl[a] + I * vl[b];
      } else if (wi[j] < 0.0 && j > 0) {
        const size_t b = k + (size_t)(j - 1) * ny;
        VR[a] = vr[b] - I * vr[a];
        VL[a] = vl[b] - I * vl[a];
      } else {
        VR[a] = vr[a];
        VL[a] = vl[a];
      }
    }
  }
  return 0;
}

ab_status ab_coupling_stability(ab_ctx *ctx, ab_coupling_rotor *r, const ab_coupling_stab_opts *opts,
                                ab_coupling_stab_result **out) {
  ab_status st = AB_OK;
  ab_coupling_stab_opts o;
  ab_coupling_stab_result *res = NULL;
  double *T = NULL, *Td = NULL, *J = NULL, *A2 = NULL, *work = NULL, *y0 = NULL, *fp = NULL, *fm = NULL;
  double complex *w = NULL, *VR = NULL, *VL = NULL, *vr = NULL, *vl = NULL;
  int *ipiv = NULL;
  AB_CHECK(r && out, AB_E_USAGE, "ab_coupling_stability: NULL argument");
  AB_CHECK(!r->sp_on, AB_E_USAGE, "stability is analysed at a fixed rotor speed: the rotor speed is free");
  *out = NULL;
  if (opts)
    o = *opts;
  else
    ab_coupling_stab_opts_default(&o);
  const int ny = r->ny;
  const size_t nn = (size_t)ny * (size_t)ny;
  const int axisym = ab_coupling_axisym_hover(r) && ab_coupling_body_isotropic(r);
  ab_coupling_stab_method method = o.method;
  if (method == AB_COUPLING_STAB_AUTO) method = axisym ? AB_COUPLING_STAB_EIGEN : AB_COUPLING_STAB_FLOQUET;
  AB_CHECK(method != AB_COUPLING_STAB_EIGEN || axisym, AB_E_USAGE,
           "stability: the eigen method needs an axisymmetric rotor (hover without cyclic, identical blades, no "
           "prescribed hub "
           "motion, an isotropic body); mu = %g%s%s: use floquet",
           r->mu, r->blades_differ ? ", the blades' lag dampers differ" : "",
           ab_coupling_body_isotropic(r) ? "" : ", the body is not isotropic (x and y, pitch and roll differ)");
  AB_ALLOC(T, nn);
  AB_ALLOC(Td, nn);
  AB_ALLOC(J, nn);
  AB_ALLOC(A2, nn);
  AB_ALLOC(work, 2 * nn + 2 * (size_t)ny);
  AB_ALLOC(y0, ny);
  AB_ALLOC(fp, ny);
  AB_ALLOC(fm, ny);
  AB_ALLOC(w, ny);
  AB_ALLOC(VR, nn);
  AB_ALLOC(VL, nn);
  AB_ALLOC(vr, ny);
  AB_ALLOC(vl, ny);
  AB_ALLOC(ipiv, ny);
  AB_ALLOC(res, 1);
  AB_ALLOC(res->modes, ny);
  res->method = method;
  ab_coupling_rotor_freeze_inflow(r, 1);
  memcpy(y0, r->y, (size_t)ny * sizeof *y0);
  const double psi0 = r->psi, fd = o.fd_step > 0.0 ? o.fd_step : 1e-6;
  double period = 0.0;
  ab_coupling_mbc_matrices(r, psi0, T, Td);
  if (method == AB_COUPLING_STAB_EIGEN) {
    /* A = d(rhs)/dy at the steady state by central differences (steps as the monodromy's) */
    ab_coupling_fd_steps(r, y0, fd, r->sh_best);
    for (int j = 0; j < ny; j++) {
      const double d = r->sh_best[j];
      memcpy(r->sh_yp, y0, (size_t)ny * sizeof *y0);
      r->sh_yp[j] = y0[j] + d;
      AB_TRY(ab_coupling_rhs(ctx, r, psi0, r->sh_yp, fp));
      r->sh_yp[j] = y0[j] - d;
      AB_TRY(ab_coupling_rhs(ctx, r, psi0, r->sh_yp, fm));
      for (int i = 0; i < ny; i++) J[i + (size_t)j * ny] = (fp[i] - fm[i]) / (2.0 * d);
    }
    /* Ahat = T^-1 (A T - Td) */
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < ny; i++) {
        double s = -Td[i + (size_t)j * ny];
        for (int k = 0; k < ny; k++) s += J[i + (size_t)k * ny] * T[k + (size_t)j * ny];
        A2[i + (size_t)j * ny] = s;
      }
  } else {
    const int frac = o.symmetric && r->nb > 1 && r->spr % r->nb == 0 && !r->blades_differ ? r->nb : 1;
    AB_TRY(ab_coupling_rotor_monodromy(ctx, r, frac, fd, J));
    period = frac * r->Omega;
    /* Jhat = T^-1 J T (after the blade shift the azimuths are the initial ones) */
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < ny; i++) {
        double s = 0.0;
        for (int k = 0; k < ny; k++) s += J[i + (size_t)k * ny] * T[k + (size_t)j * ny];
        A2[i + (size_t)j * ny] = s;
      }
  }
  /* T^-1 applied on the left */
  memcpy(J, T, nn * sizeof *T);
  AB_CHECK(LAPACKE_dgesv(LAPACK_COL_MAJOR, ny, ny, J, ny, ipiv, A2, ny) == 0, AB_E_NUMERIC,
           "stability: the multiblade transformation is singular");
  AB_CHECK(eig_lr(ny, A2, w, VR, VL, work) == 0, AB_E_NUMERIC,
           "stability: the eigenvalue problem failed (LAPACK dgeev)");
  int nm = 0;
  for (int j = 0; j < ny; j++) {
    double complex s0 = w[j];
    if (method == AB_COUPLING_STAB_FLOQUET) {
      if (!(cabs(w[j]) > 0.0)) continue;
      s0 = clog(w[j]) * period / (2.0 * AB_PI);
    }
    if (cimag(s0) < 0.0 && method == AB_COUPLING_STAB_EIGEN) continue; /* one of each conjugate pair */
    if (method == AB_COUPLING_STAB_FLOQUET && cimag(w[j]) < 0.0) continue;
    for (int k = 0; k < ny; k++) {
      vr[k] = VR[k + (size_t)j * ny];
      vl[k] = VL[k + (size_t)j * ny];
    }
    ab_coupling_stab_mode md;
    memset(&md, 0, sizeof md);
    classify(r, s0, period, vr, vl, &md);
    /* the frozen uniform inflow: a multiplier 1 (exponent 0) carried by the inflow states alone */
    if (r->inflow_uniform && md.blade_mode < 0 && cabs(s0) <= 1e-9 * r->Omega) continue;
    res->modes[nm++] = md;
  }
  res->n = nm;
  qsort(res->modes, (size_t)nm, sizeof *res->modes, cmp_mode);
  *out = res;
  res = NULL;
cleanup:
  if (r) {
    ab_coupling_rotor_freeze_inflow(r, 0);
    if (y0) ab_coupling_rotor_state_set(r, y0);
  }
  ab_coupling_stab_result_destroy(&res);
  ab_free(T);
  ab_free(Td);
  ab_free(J);
  ab_free(A2);
  ab_free(work);
  ab_free(y0);
  ab_free(fp);
  ab_free(fm);
  ab_free(w);
  ab_free(VR);
  ab_free(VL);
  ab_free(vr);
  ab_free(vl);
  ab_free(ipiv);
  return st;
}
