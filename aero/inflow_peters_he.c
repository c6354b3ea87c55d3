/* aeroblade aero: Peters-He finite-state inflow (Peters & He 1991, "Correlation of measured induced
 * velocities with a finite-state wake model", JAHS 36(3); Peters & He 1995, J. Aircraft 32(2);
 * seed 001 eqs 1-10). SPDX-License-Identifier: GPL-2.0-or-later
 *
 *   lambda(r, psi) = sum_m sum_n phi_n^m(r) (alpha_n^m cos m psi + beta_n^m sin m psi)       (eq 1)
 *   phi_n^m(r) = sqrt((2n+1) H_n^m) sum_{q=m,m+2,..,n-1} r^q (-1)^((q-m)/2) (n+q)!!
 *                / ((q-m)!! (q+m)!! (n-q-1)!!)                                            (eq 2)
 *   H_n^m = (n+m-1)!! (n-m-1)!! / ((n+m)!! (n-m)!!)                                       (eq 3)
 *   K a' + V L^-1 a = k_G tau / 2,  K = (2/pi) H_n^m, V = V_T on (0,1), V elsewhere         (eq 4, 9)
 *   Gamma_jn^rm (eq 5), L^c_jn^0m = X^m Gamma, L^c_jn^rm = (X^|m-r| + (-1)^l X^(m+r)) Gamma,
 *   L^s_jn^rm = (X^|m-r| - (-1)^l X^(m+r)) Gamma, l = min(r, m), X = tan(chi/2)            (eq 6)
 *   tau_n^0 = 1/(2 pi) sum_blades int l phi_n^0 dr, tau_n^mc,s = 1/pi sum int l phi_n^m cos,sin(m psi) dr (eq 7)
 *   lambda_m = (2/sqrt 3) [L(chi)^-1 a]_(0,1) drives the mass flow V_T, V (AeroDyn 14 infdist, "xLambda_M";
 *   k_G: out-of-ground equivalent). The (0,1) row of eq 4 is then (2/sqrt 3) K_1^0 a_1^0' + V_T lambda_m =
 *   CT / 2 (tau_1^0 = (sqrt 3/2) CT for any load shape): steady lambda_m is momentum theory (seed 001 eq 10)
 *   for any number of states, and in the untruncated hover theory it is the disk average of the inflow
 *   (aero/README.md, Inflow). It is NOT sqrt(3) a_1^0 (9/8 of momentum with the (0,1) state alone).
 * States: cosine (m, n) ordered by m then n, then sine (m >= 1) in the same order. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "aero/aero_impl.h"

static double dfact(int n) {
  double r = 1.0;
  for (; n > 1; n -= 2) r *= (double)n;
  return r;
}

static double hnm(int m, int n) { return dfact(n + m - 1) * dfact(n - m - 1) / (dfact(n + m) * dfact(n - m)); }

/* Gamma_jn^rm: row (r, j), column (m, n) (seed 001 eq 5; Peters & He 1991 eq 20). */
static double gamma_rm(int r, int j, int m, int n) {
  double hh = sqrt(hnm(m, n) * hnm(r, j));
  if ((r + m) % 2 == 0) {
    int e = (n + j - 2 * r) / 2;
    double s = (e % 2 == 0) ? 1.0 : -1.0;
    double d = (double)(n + j) * (double)(n + j + 2) * ((double)(n - j) * (double)(n - j) - 1.0);
    return s * 2.0 * sqrt((2.0 * n + 1.0) * (2.0 * j + 1.0)) / (hh * d);
  }
  if (j == n + 1 || j == n - 1) {
    double sg = r > m ? 1.0 : (r < m ? -1.0 : 0.0);
    return sg * AB_PI / (2.0 * hh * sqrt((2.0 * n + 1.0) * (2.0 * j + 1.0)));
  }
  return 0.0;
}

double ab_aero_inflow_shape(int m, int n, double r) {
  double s = 0.0, c0, rp;
  if (m < 0 || n <= m || (n - m) % 2 == 0) return 0.0;
  c0 = sqrt((2.0 * n + 1.0) * hnm(m, n));
  rp = pow(r, m);
  for (int q = m; q <= n - 1; q += 2) {
    double sg = ((q - m) / 2) % 2 == 0 ? 1.0 : -1.0;
    s += sg * dfact(n + q) / (dfact(q - m) * dfact(q + m) * dfact(n - q - 1)) * rp;
    rp *= r * r;
  }
  return c0 * s;
}

static ab_status ph_setup(ab_ctx *ctx, ab_aero_inflow *f) {
  ab_status st = AB_OK;
  int M = f->o.harmonics, P = f->o.polynomials, nmax, ncos = 0, nsin = 0, k, ncoef = 0;
  AB_CHECK(M >= 0 && M <= AB_INFLOW_MAX_HARMONICS, AB_E_INPUT, "inflow: peters-he harmonics must be 0..%d, got %d",
           AB_INFLOW_MAX_HARMONICS, M);
  AB_CHECK(P >= 0 && 2 * P - 1 <= AB_INFLOW_MAX_NMAX, AB_E_INPUT,
           "inflow: peters-he polynomials must be 0..%d (0 = from the harmonics), got %d", (AB_INFLOW_MAX_NMAX + 1) / 2,
           P);
  nmax = M + 1 > 2 * P - 1 ? M + 1 : 2 * P - 1;
  f->M = M;
  f->nmax = nmax;
  for (int m = 0; m <= M; m++)
    for (int n = m + 1; n <= nmax; n += 2) {
      ncos++;
      if (m > 0) nsin++;
      ncoef += (n - m + 1) / 2;
    }
  f->ncos = ncos;
  f->nsin = nsin;
  f->ns = f->nf = ncos + nsin;
  AB_ALLOC(f->sm, f->ns);
  AB_ALLOC(f->sn, f->ns);
  AB_ALLOC(f->twin, f->ns);
  AB_ALLOC(f->coff, f->ns);
  AB_ALLOC(f->ccnt, f->ns);
  AB_ALLOC(f->coef, 2 * ncoef);
  AB_ALLOC(f->K, f->ns);
  AB_ALLOC(f->ir1, f->ns);
  AB_ALLOC(f->ir2, f->ns);
  AB_ALLOC(f->gam, ncos * ncos);
  AB_ALLOC(f->linv_c, ncos * ncos);
  AB_ALLOC(f->linv_s, nsin * nsin + 1);
  AB_ALLOC(f->lbuild, ncos * ncos);
  AB_ALLOC(f->lwork, ncos);
  AB_ALLOC(f->ipiv, ncos);
  AB_ALLOC(f->y, f->ns);
  AB_ALLOC(f->fws, f->ns);
  AB_ALLOC(f->xws, f->ns);
  AB_ALLOC(f->zws, ncos);
  k = 0;
  for (int pass = 0; pass < 2; pass++)
    for (int m = pass; m <= M; m++)
      for (int n = m + 1; n <= nmax; n += 2) {
        f->sm[k] = m;
        f->sn[k] = n;
        k++;
      }
  ncoef = 0;
  for (int i = 0; i < f->ns; i++) {
    int m = f->sm[i], n = f->sn[i];
    double c0 = sqrt((2.0 * n + 1.0) * hnm(m, n)), s1 = 0.0, s2 = 0.0;
    f->twin[i] = i;
    if (i >= ncos)
      for (int j = 0; j < ncos; j++)
        if (f->sm[j] == m && f->sn[j] == n) f->twin[i] = j;
    f->coff[i] = ncoef;
    f->ccnt[i] = 0;
    for (int q = m; q <= n - 1; q += 2) {
      double sg = ((q - m) / 2) % 2 == 0 ? 1.0 : -1.0;
      double c = c0 * sg * dfact(n + q) / (dfact(q - m) * dfact(q + m) * dfact(n - q - 1));
      f->coef[ncoef++] = c;
      f->ccnt[i]++;
      s1 += c / (q + 2.0);
      s2 += c / (q + 3.0);
    }
    f->ir1[i] = s1;
    f->ir2[i] = s2;
    f->K[i] = 2.0 / AB_PI * hnm(m, n);
  }
  for (int a = 0; a < ncos; a++)
    for (int b = 0; b < ncos; b++) f->gam[a * ncos + b] = gamma_rm(f->sm[a], f->sn[a], f->sm[b], f->sn[b]);
cleanup:
  return st;
}

/* L^c (sin_block = 0) or L^s (1) at X into dst, column-major (ld = block size) or row-major (rowmajor). */
static void ph_build(const ab_aero_inflow *f, double X, int sin_block, double *dst, int rowmajor) {
  double Xp[2 * AB_INFLOW_MAX_HARMONICS + 2];
  int nb = sin_block ? f->nsin : f->ncos, o = sin_block ? f->ncos : 0;
  Xp[0] = 1.0;
  for (int k = 1; k <= 2 * f->M + 1; k++) Xp[k] = Xp[k - 1] * X;
  for (int a = 0; a < nb; a++)
    for (int b = 0; b < nb; b++) {
      int ia = o + a, ib = o + b, r = f->sm[ia], m = f->sm[ib], l = r < m ? r : m;
      double g = f->gam[f->twin[ia] * f->ncos + f->twin[ib]], val, sg = l % 2 == 0 ? 1.0 : -1.0;
      int dm = m > r ? m - r : r - m;
      if (r == 0)
        val = Xp[m] * g;
      else if (!sin_block)
        val = (Xp[dm] + sg * Xp[m + r]) * g;
      else
        val = (Xp[dm] - sg * Xp[m + r]) * g;
      if (rowmajor)
        dst[a * nb + b] = val;
      else
        dst[a + b * nb] = val;
    }
}

/* Rebuild the cached inverses L^c(chi)^-1, L^s(chi)^-1 (column-major), LAPACK dgetrf/dgetri, no allocation. */
static ab_status ph_rebuild(ab_ctx *ctx, ab_aero_inflow *f, double chi) {
  ab_status st = AB_OK;
  double X = tan(0.5 * chi);
  for (int blk = 0; blk < 2; blk++) {
    int nb = blk ? f->nsin : f->ncos;
    double *A = blk ? f->linv_s : f->linv_c;
    lapack_int info;
    if (nb == 0) continue;
    ph_build(f, X, blk, A, 0);
    info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, nb, nb, A, nb, f->ipiv);
    AB_CHECK(info == 0, AB_E_SINGULAR,
             "inflow: peters-he L%s matrix singular at wake skew %.6g deg (LAPACK dgetrf info %d)", blk ? "^s" : "^c",
             chi / AB_DEG, (int)info);
    info = LAPACKE_dgetri_work(LAPACK_COL_MAJOR, nb, A, nb, f->ipiv, f->lwork, nb);
    AB_CHECK(info == 0, AB_E_SINGULAR, "inflow: peters-he L matrix inversion failed (LAPACK dgetri info %d)",
             (int)info);
  }
  f->chi_cache = chi;
  f->have_cache = 1;
  f->stats.rebuilds++;
cleanup:
  if (st != AB_OK) f->have_cache = 0;
  return st;
}

static void ph_forcing_add(const ab_aero_inflow *f, double r, double psi, double dr, double lift, double *F) {
  double rp[AB_INFLOW_MAX_NMAX + 1], wc[AB_INFLOW_MAX_HARMONICS + 1], ws[AB_INFLOW_MAX_HARMONICS + 1];
  double ph[(AB_INFLOW_MAX_HARMONICS + 1) * (AB_INFLOW_MAX_NMAX + 1)];
  double c1 = cos(psi), s1 = sin(psi), w = lift * dr / AB_PI, cm = 1.0, sm = 0.0;
  int nc = f->ncos;
  rp[0] = 1.0;
  for (int q = 1; q < f->nmax; q++) rp[q] = rp[q - 1] * r;
  wc[0] = 0.5 * w; /* tau^0 carries 1/(2 pi), the harmonics 1/pi (eq 7) */
  ws[0] = 0.0;
  for (int m = 1; m <= f->M; m++) { /* cos/sin(m psi) by angle addition */
    double c = cm * c1 - sm * s1;
    sm = sm * c1 + cm * s1;
    cm = c;
    wc[m] = w * cm;
    ws[m] = w * sm;
  }
  for (int i = 0; i < nc; i++) { /* shape functions once per cosine state, reused by the sine twin */
    const double *c = f->coef + f->coff[i];
    const double *p = rp + f->sm[i];
    double phi = 0.0;
    for (int k = 0; k < f->ccnt[i]; k++) phi += c[k] * p[2 * k];
    ph[i] = phi;
    F[i] += wc[f->sm[i]] * phi;
  }
  for (int i = nc; i < f->ns; i++) F[i] += ws[f->sm[i]] * ph[f->twin[i]];
}

static void ph_forcing_loads(const ab_aero_inflow *f, double ct, double cmx, double cmy, double *F) {
  /* pressure p = CT + 4 r (CMx sin psi - CMy cos psi) integrated in closed form:
   * tau_n^0 = CT int phi r dr, tau_n^1c = -4 CMy int phi r^2 dr, tau_n^1s = 4 CMx int phi r^2 dr */
  for (int i = 0; i < f->ns; i++) {
    int m = f->sm[i];
    if (m == 0)
      F[i] = ct * f->ir1[i];
    else if (m == 1)
      F[i] = (i < f->ncos ? -4.0 * cmy : 4.0 * cmx) * f->ir2[i];
    else
      F[i] = 0.0;
  }
}

/* chi changes below this (rad) count as converged when skew_tol = 0 (rounding of atan and of L^-1 x). */
#define SKEW_EXACT 1e-14

/* (2/sqrt 3) [L^-1 x]_(0,1) with the cached inverse (first row of the column-major cosine block). */
static double ph_lambda_m_cached(const ab_aero_inflow *f, const double *x) {
  double s = 0.0;
  for (int j = 0; j < f->ncos; j++) s += f->linv_c[(size_t)j * f->ncos] * x[j];
  return 2.0 / sqrt(3.0) * s;
}

static ab_status ph_deriv(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                          const double *F, double *xdot) {
  ab_status st = AB_OK;
  double vt, v, chi, u, thr = f->o.skew_tol > 0.0 ? f->o.skew_tol : SKEW_EXACT;
  int nc = f->ncos, nsn = f->nsin, it;
  if (!f->have_cache) { /* first call: start the skew from the (0,1) term */
    ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, sqrt(3.0) * x[0] / f->kg, &vt, &v, &chi);
    AB_TRY(ph_rebuild(ctx, f, chi));
  }
  /* lambda_m = (2/sqrt 3) [L(chi)^-1 x]_1 and chi = chi(lambda_m): fixed point on the cached inverse,
   * rebuilt only when chi moved by more than skew_tol (usually once, then the check passes) */
  for (it = 0;; it++) {
    u = ph_lambda_m_cached(f, x) / f->kg;
    ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, u, &vt, &v, &chi);
    if (fabs(chi - f->chi_cache) <= thr) break;
    if (it >= 8) break; /* not contracting: bracketed below */
    AB_TRY(ph_rebuild(ctx, f, chi));
  }
  if (fabs(chi - f->chi_cache) > thr) {
    /* g(c) = chi(lambda_m(c)) - c has g(0) >= 0 and g(pi/2) <= 0: regula falsi (Illinois) on [0, pi/2] */
    double a = 0.0, b = 0.5 * AB_PI, ga, gb;
    AB_TRY(ph_rebuild(ctx, f, a));
    ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, ph_lambda_m_cached(f, x) / f->kg, &vt, &v, &chi);
    ga = chi - a;
    AB_TRY(ph_rebuild(ctx, f, b));
    ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, ph_lambda_m_cached(f, x) / f->kg, &vt, &v, &chi);
    gb = chi - b;
    int side = 0;
    for (it = 0;; it++) {
      const double c = ga - gb != 0.0 ? (a * (-gb) + b * ga) / (ga - gb) : 0.5 * (a + b);
      AB_TRY(ph_rebuild(ctx, f, c));
      ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, ph_lambda_m_cached(f, x) / f->kg, &vt, &v, &chi);
      const double gc = chi - c;
      if (fabs(gc) <= thr || b - a <= thr) break;
      AB_CHECK(it < f->o.max_iter, AB_E_NO_CONVERGENCE,
               "inflow: peters-he mass-flow inflow and wake skew did not converge in %d rebuilds (chi in [%.9g, "
               "%.9g] deg)",
               f->o.max_iter, a / AB_DEG, b / AB_DEG);
      if (gc > 0.0) {
        a = c, ga = gc;
        if (side == -1) gb *= 0.5;
        side = -1;
      } else {
        b = c, gb = gc;
        if (side == 1) ga *= 0.5;
        side = 1;
      }
    }
    if (fabs(chi - f->chi_cache) > thr) AB_TRY(ph_rebuild(ctx, f, chi));
  }
  /* y = L^-1 x, column-major matrix-vector products per block */
  for (int i = 0; i < f->ns; i++) f->y[i] = 0.0;
  for (int j = 0; j < nc; j++) {
    const double *col = f->linv_c + (size_t)j * nc;
    double xj = x[j];
    for (int i = 0; i < nc; i++) f->y[i] += col[i] * xj;
  }
  for (int j = 0; j < nsn; j++) {
    const double *col = f->linv_s + (size_t)j * nsn;
    double xj = x[nc + j];
    for (int i = 0; i < nsn; i++) f->y[nc + i] += col[i] * xj;
  }
  for (int i = 0; i < f->ns; i++) {
    double Vi = i == 0 ? vt : v;
    xdot[i] = (0.5 * f->kg * F[i] - Vi * f->y[i]) / f->K[i];
  }
cleanup:
  return st;
}

/* alpha = L(chi(u)) V(u)^-1 tau / 2 (out of ground effect) into a, for the mass-flow inflow u. */
static void ph_steady_map(ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *F, double u, double *a) {
  double X, vt, v, chi;
  ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, u, &vt, &v, &chi);
  X = tan(0.5 * chi);
  for (int i = 0; i < f->ns; i++) {
    double Vi = i == 0 ? vt : v;
    f->y[i] = Vi > 0.0 ? 0.5 * F[i] / Vi : 0.0;
  }
  for (int blk = 0; blk < 2; blk++) {
    int nb = blk ? f->nsin : f->ncos, o = blk ? f->ncos : 0;
    if (nb == 0) continue;
    ph_build(f, X, blk, f->lbuild, 1);
    for (int i = 0; i < nb; i++) {
      double s = 0.0;
      for (int j = 0; j < nb; j++) s += f->lbuild[i * nb + j] * f->y[o + j];
      a[o + i] = s;
    }
  }
}

static void ph_fill(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x, double lambda_m,
                    ab_aero_inflow_result *res);

static ab_status ph_steady(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *F, double *x,
                           ab_aero_inflow_result *res) {
  ab_status st = AB_OK;
  double u = 0.0, ct_eq = 2.0 / sqrt(3.0) * F[0];
  int it0 = 0;
  AB_CHECK(F[0] >= 0.0, AB_E_INPUT, "inflow: peters-he steady state needs tau_1^0 >= 0 (CT >= 0), got %g", F[0]);
  /* steady (0,1) row: V_T [L^-1 a]_1 = tau_1^0 / 2, so lambda_m = (2/sqrt 3) [L^-1 a]_1 solves momentum theory
   * u = CT_eq / (2 V_T(u)) with CT_eq = (2/sqrt 3) tau_1^0 exactly (whatever the other states); then
   * a = L(chi(u)) V(u)^-1 tau / 2 at the exact skew. */
  AB_TRY(ab_aero_inflow_momentum(ctx, &f->o, fl->mu, fl->lambda_f, ct_eq, &u, &it0));
  ph_steady_map(f, fl, F, u, f->xws);
  for (int i = 0; i < f->ns; i++) x[i] = f->kg * f->xws[i];
  ph_fill(f, fl, x, f->kg * u, res);
  res->iterations = it0;
cleanup:
  return st;
}

static double ph_eval(const ab_aero_inflow *f, const double *x, double r, double psi) {
  double s = 0.0;
  for (int i = 0; i < f->ns; i++) {
    const double *c = f->coef + f->coff[i];
    int m = f->sm[i];
    double phi = 0.0, p = pow(r, m);
    for (int k = 0; k < f->ccnt[i]; k++, p *= r * r) phi += c[k] * p;
    s += x[i] * phi * (i < f->ncos ? cos(m * psi) : sin(m * psi));
  }
  return s;
}

static void ph_fill(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x, double lambda_m,
                    ab_aero_inflow_result *res) {
  double mean = 0.0, lc = 0.0, ls = 0.0;
  for (int i = 0; i < f->ns; i++) {
    if (f->sm[i] == 0) mean += 2.0 * x[i] * f->ir1[i];
    if (f->sm[i] == 1) {
      if (i < f->ncos)
        lc += 4.0 * x[i] * f->ir2[i];
      else
        ls += 4.0 * x[i] * f->ir2[i];
    }
  }
  res->lambda_0 = lambda_m;
  res->lambda_01 = sqrt(3.0) * x[0];
  res->lambda_mean = mean;
  res->lambda_c = lc;
  res->lambda_s = ls;
  res->lambda_m = lambda_m;
  res->lambda_total = fl->lambda_f + lambda_m / f->kg;
  ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, lambda_m / f->kg, &res->v_t, &res->v_mass, &res->chi);
  res->k_ground = f->kg;
}

/* Mass-flow inflow (2/sqrt 3) [L(chi)^-1 x]_1 of any state at the skew it implies: fixed point on chi with
 * L^c factored afresh (LAPACK dgetrf/dgetrs in the workspaces, the deriv cache untouched). */
static void ph_summary(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                       ab_aero_inflow_result *res) {
  int nc = f->ncos;
  double u = sqrt(3.0) * x[0] / f->kg, chi_prev = -1.0;
  for (int it = 0; it <= f->o.max_iter; it++) {
    double vt, v, chi;
    lapack_int info;
    ab_aero_inflow_mass_flow(fl->mu, fl->lambda_f, u, &vt, &v, &chi);
    if (fabs(chi - chi_prev) <= SKEW_EXACT) break;
    chi_prev = chi;
    ph_build(f, tan(0.5 * chi), 0, f->lbuild, 0);
    info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, nc, nc, f->lbuild, nc, f->ipiv);
    if (info != 0) break; /* L^c is regular for chi in [0, 90) deg; keep the last value otherwise */
    for (int i = 0; i < nc; i++) f->zws[i] = x[i];
    info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', nc, 1, f->lbuild, nc, f->ipiv, f->zws, nc);
    if (info != 0) break;
    u = 2.0 / sqrt(3.0) * f->zws[0] / f->kg;
  }
  ph_fill(f, fl, x, f->kg * u, res);
}

static ab_status ph_matrices(ab_ctx *ctx, const ab_aero_inflow *f, double chi, double *mass, double *gain) {
  ab_status st = AB_OK;
  double X = tan(0.5 * chi);
  int ns = f->ns, nc = f->ncos;
  (void)ctx;
  for (int i = 0; i < ns; i++) mass[i] = f->K[i];
  for (int i = 0; i < ns * ns; i++) gain[i] = 0.0;
  for (int blk = 0; blk < 2; blk++) {
    int nb = blk ? f->nsin : nc, o = blk ? nc : 0;
    if (nb == 0) continue;
    ph_build(f, X, blk, f->lbuild, 1);
    for (int i = 0; i < nb; i++)
      for (int j = 0; j < nb; j++) gain[(o + i) * ns + o + j] = f->lbuild[i * nb + j];
  }
  return st;
}

ab_status ab_aero_inflow_gamma(ab_ctx *ctx, const ab_aero_inflow *f, double *gamma, int *ncos) {
  ab_status st = AB_OK;
  AB_CHECK(f->o.model == AB_AERO_INFLOW_PETERS_HE, AB_E_USAGE,
           "inflow: the Gamma matrix exists for the peters-he model only (this one is %s)", f->ops->name);
  for (int i = 0; i < f->ncos * f->ncos; i++) gamma[i] = f->gam[i];
  *ncos = f->ncos;
cleanup:
  return st;
}

const ab_aero_inflow_ops ab_aero_inflow_ops_peters_he = {
    "peters-he", ph_setup, ph_forcing_add, ph_forcing_loads, ph_deriv, ph_steady, ph_eval, ph_summary, ph_matrices};
