/* Reference Timoshenko element for tests/beam/test_beam_speed.c: the element routine of beam/timoshenko.c as it
 * stood before the assembly-speed work (session 2, commit c1e6b00), kept verbatim apart from the names (ref_ prefix,
 * static) and the interpolation routine, which is not needed. The optimised element must reproduce it to round-off.
 * Formulation, sources and equations: see beam/timoshenko.c.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <string.h>

#include "beam/beam_impl.h"

#define NQ_MAX AB_BEAM_QUAD_MAX /* quadrature points of an element (all sub-intervals) */

enum { ND = 12 }; /* element DOFs */

static void ref_rigid_inertia(double m, const double S[3], const double Q[9], double r, double precone, double Ms[36],
                              double Gs[36], double Ks[36]);

/* Section compliance: C4 (4x4, (eps, kv, kw, tau) per (N, mv, mw, T)) and shear compliance Sinv (2x2).
 * Returns 0, or 1 when the section stiffness is not positive definite. */
static int section_compliance(const ab_beam_sec *s, double C4[16], double Sinv[4]) {
  double c = cos(s->theta), sn = sin(s->theta);
  double Dvv = s->EI_lag * c * c + s->EI_flap * sn * sn;
  double Dww = s->EI_lag * sn * sn + s->EI_flap * c * c;
  double Dvw = (s->EI_lag - s->EI_flap) * sn * c;
  double eA = s->e_tc - s->e_sc, EAe = s->EA * eA, EAe2 = s->EA * eA * eA;
  double K3[9] = {s->EA,
                  -EAe * c,
                  -EAe * sn,
                  -EAe * c,
                  Dvv + EAe2 * c * c,
                  Dvw + EAe2 * c * sn,
                  -EAe * sn,
                  Dvw + EAe2 * c * sn,
                  Dww + EAe2 * sn * sn};
  double det, inv[9];
  if (!(s->EA > 0) || !(s->GJ > 0) || !(s->EI_flap > 0) || !(s->EI_lag > 0)) return 1;
  /* 3x3 symmetric inverse by cofactors (positive definite checked through the leading minors) */
  if (!(K3[0] > 0) || !(K3[0] * K3[4] - K3[1] * K3[3] > 0)) return 1;
  inv[0] = K3[4] * K3[8] - K3[5] * K3[7];
  inv[1] = K3[2] * K3[7] - K3[1] * K3[8];
  inv[2] = K3[1] * K3[5] - K3[2] * K3[4];
  inv[4] = K3[0] * K3[8] - K3[2] * K3[6];
  inv[5] = K3[2] * K3[3] - K3[0] * K3[5];
  inv[8] = K3[0] * K3[4] - K3[1] * K3[3];
  det = K3[0] * inv[0] + K3[1] * (K3[5] * K3[6] - K3[3] * K3[8]) + K3[2] * (K3[3] * K3[7] - K3[4] * K3[6]);
  if (!(det > 0)) return 1;
  memset(C4, 0, 16 * sizeof *C4);
  C4[0] = inv[0] / det;
  C4[1] = C4[4] = inv[1] / det;
  C4[2] = C4[8] = inv[2] / det;
  C4[5] = inv[4] / det;
  C4[6] = C4[9] = inv[5] / det;
  C4[10] = inv[8] / det;
  C4[15] = 1.0 / s->GJ;
  {
    double fl = s->GA_lag > 0 ? 1.0 / s->GA_lag : 0.0, ff = s->GA_flap > 0 ? 1.0 / s->GA_flap : 0.0;
    Sinv[0] = fl * c * c + ff * sn * sn;
    Sinv[3] = fl * sn * sn + ff * c * c;
    Sinv[1] = Sinv[2] = (fl - ff) * sn * c;
  }
  return 0;
}

/* Strains per unit end load at local coordinate s: E (4x6) = C4 Phi(s), G2 (2x6) = Sinv Gamma.
 * End-load order (N, Fv, Fw, T, Mv, Mw) = slot order. */
static int strains_at(const ab_beam_elem_in *in, double L, double s, int iv, double E[24], double G2[12]) {
  ab_beam_sec sec;
  double C4[16], Si[4];
  ab_beam_elem_section(in, s / L, iv, &sec, NULL);
  if (section_compliance(&sec, C4, Si)) return 1;
  /* Phi: sigma = (N, mv, mw, T); N = P0; mv = P4 + (L-s) P1; mw = P5 + (L-s) P2; T = P3 */
  for (int i = 0; i < 4; i++) {
    double *e = E + 6 * i;
    e[0] = C4[4 * i + 0];
    e[4] = C4[4 * i + 1];
    e[5] = C4[4 * i + 2];
    e[3] = C4[4 * i + 3];
    e[1] = C4[4 * i + 1] * (L - s);
    e[2] = C4[4 * i + 2] * (L - s);
  }
  memset(G2, 0, 12 * sizeof *G2);
  G2[0 * 6 + 1] = Si[0];
  G2[0 * 6 + 2] = Si[1];
  G2[1 * 6 + 1] = Si[2];
  G2[1 * 6 + 2] = Si[3];
  return 0;
}

/* In-place inverse of a symmetric positive definite 6x6 by Cholesky. Returns 1 if not SPD. */
static int spd_inverse6(double A[36]) {
  double Lc[36] = {0}, X[36] = {0};
  for (int j = 0; j < 6; j++) {
    double d = A[j * 6 + j];
    for (int k = 0; k < j; k++) d -= Lc[j * 6 + k] * Lc[j * 6 + k];
    if (!(d > 0)) return 1;
    Lc[j * 6 + j] = sqrt(d);
    for (int i = j + 1; i < 6; i++) {
      double v = A[i * 6 + j];
      for (int k = 0; k < j; k++) v -= Lc[i * 6 + k] * Lc[j * 6 + k];
      Lc[i * 6 + j] = v / Lc[j * 6 + j];
    }
  }
  for (int c = 0; c < 6; c++) { /* solve L L^T x = e_c */
    double y[6];
    for (int i = 0; i < 6; i++) {
      double v = i == c ? 1.0 : 0.0;
      for (int k = 0; k < i; k++) v -= Lc[i * 6 + k] * y[k];
      y[i] = v / Lc[i * 6 + i];
    }
    for (int i = 5; i >= 0; i--) {
      double v = y[i];
      for (int k = i + 1; k < 6; k++) v -= Lc[k * 6 + i] * X[k * 6 + c];
      X[i * 6 + c] = v / Lc[i * 6 + i];
    }
  }
  for (int i = 0; i < 6; i++) /* symmetrise */
    for (int j = 0; j < 6; j++) A[i * 6 + j] = 0.5 * (X[i * 6 + j] + X[j * 6 + i]);
  return 0;
}

/* Strains per unit end load at the element's Gauss points (the only section evaluations of an element). */
typedef struct elem_pts {
  int nq;             /* points (all sub-intervals) */
  double L, *xi, *wq; /* points on [0, 1], weights summing to 1 (the quadrature's) */
  ab_beam_quad quad;  /* sub-intervals of the section table (beam_impl.h) */
  double E[NQ_MAX][24], G2[NQ_MAX][12];
} elem_pts;

/* Returns 1 when a section is not positive definite, 2 when the element holds too many table stations. */
static int pts_setup(const ab_beam_elem_in *in, int nq, elem_pts *p) {
  if (ab_beam_quad_setup(in, nq, &p->quad)) return 2;
  p->nq = p->quad.n;
  p->xi = p->quad.xi;
  p->wq = p->quad.w;
  p->L = in->r1 - in->r0;
  for (int k = 0; k < p->nq; k++)
    if (strains_at(in, p->L, p->xi[k] * p->L, p->quad.iv[k], p->E[k], p->G2[k])) return 1;
  return 0;
}

/* Spectral integration weights on the Gauss points, sub-interval by sub-interval: for f interpolated
 * through the points of each sub-interval (degree nq - 1 there), int_0^xi f = sum_k w1[k] f_k and
 * int_0^xi (xi - t) f(t) dt = sum_k w2[k] f_k (t in [0, 1]). Sub-intervals wholly below xi contribute
 * their Gauss weights, the one holding xi its interpolant integrated on [a, xi]. */
static void int_weights(const elem_pts *p, double xi, double w1[NQ_MAX], double w2[NQ_MAX]) {
  const ab_beam_quad *qd = &p->quad;
  int nq = qd->nq;
  for (int k = 0; k < p->nq; k++) w1[k] = w2[k] = 0;
  for (int j = 0; j < qd->nsub; j++) {
    double a = qd->sub[j], b = qd->sub[j + 1];
    const double *xs = qd->xi + j * nq, *ws = qd->w + j * nq;
    if (a >= xi) break;
    if (b <= xi) {
      for (int k = 0; k < nq; k++) {
        w1[j * nq + k] += ws[k];
        w2[j * nq + k] += ws[k] * (xi - xs[k]);
      }
      continue;
    }
    for (int q = 0; q < nq; q++) { /* Gauss on [a, xi]: exact for the degree-nq integrands */
      double t = a + 0.5 * (xi - a) * (1.0 + ab_beam_gauss_x[nq][q]), wt = 0.5 * (xi - a) * ab_beam_gauss_w[nq][q];
      for (int k = 0; k < nq; k++) {
        double l = 1.0;
        for (int i = 0; i < nq; i++)
          if (i != k) l *= (t - xs[i]) / (xs[k] - xs[i]);
        w1[j * nq + k] += wt * l;
        w2[j * nq + k] += wt * (xi - t) * l;
      }
    }
  }
}

/* Field of the cantilever (clamped at 0) under unit end loads at local fraction xi: H (6x6, slot rows per
 * load) and, when xi is Gauss point g (>= 0), Hs (2x6): slopes v', w' relative to the rigid motion. */
static void field(const elem_pts *p, const double w1[NQ_MAX], const double w2[NQ_MAX], int g, double H[36],
                  double Hs[12]) {
  double L = p->L, L2 = L * L;
  memset(H, 0, 36 * sizeof *H);
  for (int k = 0; k < p->nq; k++) {
    const double *E = p->E[k], *G2 = p->G2[k];
    double a = L * w1[k], b = L2 * w2[k];
    for (int j = 0; j < 6; j++) {
      H[AB_BEAM_U * 6 + j] += a * E[0 * 6 + j];
      H[AB_BEAM_VS * 6 + j] += a * E[1 * 6 + j];
      H[AB_BEAM_WS * 6 + j] += a * E[2 * 6 + j];
      H[AB_BEAM_PHI * 6 + j] += a * E[3 * 6 + j];
      H[AB_BEAM_V * 6 + j] += b * E[1 * 6 + j] + a * G2[0 * 6 + j];
      H[AB_BEAM_W * 6 + j] += b * E[2 * 6 + j] + a * G2[1 * 6 + j];
    }
  }
  if (Hs)
    for (int j = 0; j < 6; j++) {
      Hs[0 * 6 + j] = H[AB_BEAM_VS * 6 + j] + p->G2[g][0 * 6 + j];
      Hs[1 * 6 + j] = H[AB_BEAM_WS * 6 + j] + p->G2[g][1 * 6 + j];
    }
}

/* KB = K11 B^T (6x12): end loads per nodal DOF. Returns 1 when the flexibility is not positive definite. */
static int end_loads(const elem_pts *p, double K11[36], double KB[72]) {
  double w1[NQ_MAX], w2[NQ_MAX], L = p->L;
  for (int k = 0; k < p->nq; k++) {
    w1[k] = p->wq[k];
    w2[k] = p->wq[k] * (1.0 - p->xi[k]);
  }
  field(p, w1, w2, -1, K11, NULL); /* F6 = H(L) */
  for (int i = 0; i < 6; i++)      /* symmetrise the quadrature result */
    for (int j = i + 1; j < 6; j++) K11[i * 6 + j] = K11[j * 6 + i] = 0.5 * (K11[i * 6 + j] + K11[j * 6 + i]);
  if (spd_inverse6(K11)) return 1;
  /* B^T rows: d_k = q[6+k] - q[k] (k = 0..5), minus L q[4] for d_v and L q[5] for d_w */
  for (int i = 0; i < 6; i++) {
    double *row = KB + i * ND;
    for (int k = 0; k < 6; k++) {
      row[6 + k] = K11[i * 6 + k];
      row[k] = -K11[i * 6 + k];
    }
    row[AB_BEAM_VS] -= L * K11[i * 6 + AB_BEAM_V];
    row[AB_BEAM_WS] -= L * K11[i * 6 + AB_BEAM_W];
  }
  return 0;
}

/* Shape functions at local fraction xi (Gauss point g, or g < 0 for any xi without slopes):
 * N (6x12, slot values), Ns (2x12, slopes v', w'; only for g >= 0). */
static void shape_at(const elem_pts *p, const double KB[72], double xi, int g, double N[72], double Ns[24]) {
  double H[36], Hs[12], w1[NQ_MAX], w2[NQ_MAX], x = xi * p->L;
  int_weights(p, xi, w1, w2);
  field(p, w1, w2, g, H, g >= 0 ? Hs : NULL);
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < ND; j++) {
      double v = 0;
      for (int k = 0; k < 6; k++) v += H[i * 6 + k] * KB[k * ND + j];
      N[i * ND + j] = v;
    }
  for (int k = 0; k < 6; k++) N[k * ND + k] += 1.0; /* rigid motion of the inboard node */
  N[AB_BEAM_V * ND + AB_BEAM_VS] += x;
  N[AB_BEAM_W * ND + AB_BEAM_WS] += x;
  if (g < 0) return;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < ND; j++) {
      double v = 0;
      for (int k = 0; k < 6; k++) v += Hs[i * 6 + k] * KB[k * ND + j];
      Ns[i * ND + j] = v;
    }
  Ns[0 * ND + AB_BEAM_VS] += 1.0;
  Ns[1 * ND + AB_BEAM_WS] += 1.0;
}

/* out += w A^T X A for A (6x12), X (6x6); exact zeros of X and A are skipped (uncoupled sections) */
static void add_atxa(double *out, const double *A, const double *X, double w) {
  double XA[72] = {0};
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 6; k++) {
      double x = w * X[i * 6 + k];
      if (x == 0) continue;
      for (int j = 0; j < ND; j++) XA[i * ND + j] += x * A[k * ND + j];
    }
  for (int k = 0; k < 6; k++)
    for (int i = 0; i < ND; i++) {
      double a = A[k * ND + i];
      if (a == 0) continue;
      for (int j = 0; j < ND; j++) out[i * ND + j] += a * XA[k * ND + j];
    }
}

/* First and second mass moments of the section about the shear-centre axis (the DOF axis):
 * about the elastic (reference) axis S = m e_cg c_I, Q = I_lag c_I c_I^T + I_flap n_I n_I^T; moved by
 * b = e_sc c (parallel-axis rule Q_b = Q - S b^T - b S^T + m b b^T). */
static void section_inertia(const ab_beam_sec *sec, double S[3], double Q[9]) {
  double ci = cos(sec->theta_I), si = sin(sec->theta_I),
         b[3] = {0, sec->e_sc * cos(sec->theta), sec->e_sc * sin(sec->theta)};
  S[0] = 0;
  S[1] = sec->m * sec->e_cg * ci;
  S[2] = sec->m * sec->e_cg * si;
  Q[0] = Q[1] = Q[2] = Q[3] = Q[6] = 0;
  Q[4] = sec->I_lag * ci * ci + sec->I_flap * si * si;
  Q[8] = sec->I_lag * si * si + sec->I_flap * ci * ci;
  Q[5] = Q[7] = (sec->I_lag - sec->I_flap) * si * ci;
  if (sec->e_sc != 0) {
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) Q[i * 3 + j] += -S[i] * b[j] - b[i] * S[j] + sec->m * b[i] * b[j];
    for (int i = 0; i < 3; i++) S[i] -= sec->m * b[i];
  }
}

static ab_status check_section(ab_ctx *ctx, const ab_beam_elem_in *in, const ab_beam_sec *s, double r) {
  ab_status st = AB_OK;
  (void)in;
  AB_CHECK(s->m > 0 && isfinite(s->m), AB_E_INPUT, "beam section at r = %g m: mass %g kg/m, expected > 0", r, s->m);
  AB_CHECK(s->EI_flap > 0 && isfinite(s->EI_flap), AB_E_INPUT,
           "beam section at r = %g m: EI_flap %g N m^2, expected > 0", r, s->EI_flap);
  AB_CHECK(s->EI_lag > 0 && isfinite(s->EI_lag), AB_E_INPUT, "beam section at r = %g m: EI_lag %g N m^2, expected > 0",
           r, s->EI_lag);
  AB_CHECK(s->GJ > 0 && isfinite(s->GJ), AB_E_INPUT, "beam section at r = %g m: GJ %g N m^2, expected > 0", r, s->GJ);
  AB_CHECK(s->EA > 0 && isfinite(s->EA), AB_E_INPUT, "beam section at r = %g m: EA %g N, expected > 0", r, s->EA);
  AB_CHECK(s->I_flap >= 0 && s->I_lag >= 0 && isfinite(s->I_flap) && isfinite(s->I_lag), AB_E_INPUT,
           "beam section at r = %g m: I_flap %g, I_lag %g kg m, expected >= 0", r, s->I_flap, s->I_lag);
  AB_CHECK(isfinite(s->theta) && isfinite(s->theta_I) && isfinite(s->e_cg) && isfinite(s->e_tc) && isfinite(s->e_sc) &&
               isfinite(s->kA2) && s->kA2 >= 0 && isfinite(s->GA_flap) && isfinite(s->GA_lag),
           AB_E_INPUT,
           "beam section at r = %g m: twist, offsets, GA and kA2 must be finite (kA2 >= 0): theta %g rad, theta_I %g "
           "rad, e_cg %g, e_tc %g, e_sc %g m, GA %g, %g N, kA2 %g m^2",
           r, s->theta, s->theta_I, s->e_cg, s->e_tc, s->e_sc, s->GA_flap, s->GA_lag, s->kA2);
  AB_CHECK(s->I_lag >= s->m * s->e_cg * s->e_cg, AB_E_INPUT,
           "beam section at r = %g m: I_lag %g kg m is below m e_cg^2 = %g kg m (the section inertia about the "
           "elastic axis includes the centre-of-mass offset); give I_lag >= m cg_offset^2",
           r, s->I_lag, s->m * s->e_cg * s->e_cg);
cleanup:
  return st;
}

static ab_status ref_elem_timoshenko(ab_ctx *ctx, const ab_beam_elem_in *in, ab_beam_elem_out *out) {
  ab_status st = AB_OK;
  double L, K11[36], KB[72];
  int nq;
  elem_pts p;
  AB_CHECK(in && out, AB_E_INTERNAL, "timoshenko element: NULL argument");
  L = in->r1 - in->r0;
  nq = in->n_gauss;
  AB_CHECK(L > 0 && isfinite(L), AB_E_INPUT, "beam element [%g, %g] m: length must be positive", in->r0, in->r1);
  AB_CHECK(nq >= 2 && nq <= AB_BEAM_GAUSS_MAX, AB_E_USAGE, "timoshenko element: %d Gauss points, expected 2..%d", nq,
           AB_BEAM_GAUSS_MAX);
  AB_TRY(check_section(ctx, in, &in->s0, in->r0));
  AB_TRY(check_section(ctx, in, &in->s1, in->r1));
  AB_CHECK(ab_beam_elem_n_inner_stations(in) < AB_BEAM_QUAD_MAXSUB, AB_E_USAGE,
           "beam element [%g, %g] m holds %d section stations, at most %d: use more elements", in->r0, in->r1,
           ab_beam_elem_n_inner_stations(in), AB_BEAM_QUAD_MAXSUB - 1);
  AB_CHECK(
      !pts_setup(in, nq, &p) && !end_loads(&p, K11, KB), AB_E_SINGULAR,
      "beam element [%g, %g] m: the stiffness is singular there: the section stiffnesses (EI_flap, EI_lag, GJ, EA) "
      "are too small to be represented (a zero-stiffness span); check the section table between these radii",
      in->r0, in->r1);

  memset(out, 0, sizeof *out);
  out->ndof = ND;
  for (int n = 0; n < 2; n++)
    for (int k = 0; k < 6; k++) {
      static const ab_beam_kind kinds[6] = {AB_BEAM_KIND_AXIAL,   AB_BEAM_KIND_LAG, AB_BEAM_KIND_FLAP,
                                            AB_BEAM_KIND_TORSION, AB_BEAM_KIND_LAG, AB_BEAM_KIND_FLAP};
      out->node[6 * n + k] = n;
      out->slot[6 * n + k] = k;
      out->kind[6 * n + k] = kinds[k];
    }

  /* Ke = B K11 B^T = (K11 B^T)^T ... : rows of B are columns of B^T; Ke_ij = sum_k B^T_ki KB_kj */
  {
    double Bt[72] = {0};
    for (int k = 0; k < 6; k++) {
      Bt[k * ND + 6 + k] = 1.0;
      Bt[k * ND + k] = -1.0;
    }
    Bt[AB_BEAM_V * ND + AB_BEAM_VS] = -L;
    Bt[AB_BEAM_W * ND + AB_BEAM_WS] = -L;
    for (int i = 0; i < ND; i++)
      for (int j = 0; j < ND; j++) {
        double v = 0;
        for (int k = 0; k < 6; k++) v += Bt[k * ND + i] * KB[k * ND + j];
        out->Ke[i * ND + j] = v;
      }
  }

  for (int g = 0; g < p.nq; g++) {
    double x = L * p.xi[g], wg = L * p.wq[g];
    double N[72], Ns[24], A[72], Ms[36], Gs[36], Ks[36], S[3], Q[9];
    double r = in->r0 + x, T, phip[ND], kap[2][ND];
    const double *E = p.E[g];
    ab_beam_sec sec;
    ab_beam_elem_section(in, p.xi[g], p.quad.iv[g], &sec, NULL);
    shape_at(&p, KB, p.xi[g], g, N, Ns);
    /* z = (u, v, w, phi, -beta_w, beta_v) */
    memcpy(A, N, 4 * ND * sizeof *A);
    for (int j = 0; j < ND; j++) {
      A[4 * ND + j] = -N[AB_BEAM_WS * ND + j];
      A[5 * ND + j] = N[AB_BEAM_VS * ND + j];
    }
    section_inertia(&sec, S, Q);
    ref_rigid_inertia(sec.m, S, Q, r, in->precone, Ms, Gs, Ks);
    add_atxa(out->M, A, Ms, wg);
    add_atxa(out->G, A, Gs, wg);
    add_atxa(out->Kw, A, Ks, wg);
    /* geometric stiffness of the centrifugal tension (per Omega^2) */
    T = ab_beam_elem_tension(in, r);
    for (int i = 0; i < ND; i++)
      for (int j = 0; j < ND; j++) out->Kw[i * ND + j] += wg * T * (Ns[i] * Ns[j] + Ns[ND + i] * Ns[ND + j]);
    /* strain fields per nodal DOF: phi' = tau, curvatures kappa_v, kappa_w (= beta') */
    for (int j = 0; j < ND; j++) {
      double vt = 0, vv = 0, vw = 0;
      for (int k = 0; k < 6; k++) {
        vt += E[3 * 6 + k] * KB[k * ND + j];
        vv += E[1 * 6 + k] * KB[k * ND + j];
        vw += E[2 * 6 + k] * KB[k * ND + j];
      }
      phip[j] = vt;
      kap[0][j] = vv;
      kap[1][j] = vw;
    }
    if (sec.kA2 != 0) /* tension-torsion (trapeze) T kA2 phi'^2 / 2 */
      for (int i = 0; i < ND; i++)
        for (int j = 0; j < ND; j++) out->Kw[i * ND + j] += wg * T * sec.kA2 * phip[i] * phip[j];
    if (sec.e_tc - sec.e_sc != 0) { /* - T e_A phi kappa_n, kappa_n = kappa_w cos theta - kappa_v sin theta */
      double eA = sec.e_tc - sec.e_sc, ct = cos(sec.theta), st_ = sin(sec.theta);
      for (int i = 0; i < ND; i++)
        for (int j = 0; j < ND; j++) {
          double kni = kap[1][i] * ct - kap[0][i] * st_, knj = kap[1][j] * ct - kap[0][j] * st_;
          out->Kw[i * ND + j] -= wg * T * eA * (N[AB_BEAM_PHI * ND + i] * knj + kni * N[AB_BEAM_PHI * ND + j]);
        }
    }
  }
cleanup:
  return st;
}

/* ------------------------------------------------------------------------------------------------
 * Rigid-section inertia in the rotating frame (declared in beam_impl.h; shared with flt.c and the point
 * masses). Kinetic energy of the body's particles p = r e_x + d + R(alpha) rho in the frame rotating
 * at Omega about w = (sin bp, 0, cos bp):  T = 1/2 int |p' + Omega w x p|^2 dm.
 *   mass          Ms = int E^T E dm,            E = [I, -[rho]x]  (p1 = E z)
 *   gyroscopic    Gs = 2 int E^T [w]x E dm      (Lagrange: d/dt dT/dz' - dT/dz  ->  Omega Gs z')
 *   centrifugal   Ks = -(int E^T P E dm) - 1/2 Hess_alpha g,   P = I - w w^T,
 *                 g = (r P e_x)^T (a a^T - |a|^2 I) S + int rho^T P (a a^T - |a|^2 I) rho dm
 * (the second-order rotation terms p2 = 1/2 a x (a x rho)). Integrals over rho follow from m, S, Q. */
static void crossmat(const double v[3], double X[9]) {
  X[0] = 0;
  X[1] = -v[2];
  X[2] = v[1];
  X[3] = v[2];
  X[4] = 0;
  X[5] = -v[0];
  X[6] = -v[1];
  X[7] = v[0];
  X[8] = 0;
}

static void mat3mul(const double *A, const double *B, double *C) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) C[i * 3 + j] = A[i * 3] * B[j] + A[i * 3 + 1] * B[3 + j] + A[i * 3 + 2] * B[6 + j];
}

/* sum_ij Q_ij [e_i]x X [e_j]x */
static void qsandwich(const double Q[9], const double X[9], double out[9]) {
  memset(out, 0, 9 * sizeof *out);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double ei[3] = {0}, ej[3] = {0}, Ci[9], Cj[9], T1[9], T2[9];
      if (Q[i * 3 + j] == 0) continue;
      ei[i] = 1;
      ej[j] = 1;
      crossmat(ei, Ci);
      crossmat(ej, Cj);
      mat3mul(Ci, X, T1);
      mat3mul(T1, Cj, T2);
      for (int k = 0; k < 9; k++) out[k] += Q[i * 3 + j] * T2[k];
    }
}

static void put_block(double *A6, int bi, int bj, const double *B, double s) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) A6[(3 * bi + i) * 6 + 3 * bj + j] = s * B[i * 3 + j];
}

static void ref_rigid_inertia(double m, const double S[3], const double Q[9], double r, double precone, double Ms[36],
                              double Gs[36], double Ks[36]) {
  double w[3] = {sin(precone), 0.0, cos(precone)}, W[9], P[9], Sx[9], I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double T1[9], T2[9], B[9], trQ = Q[0] + Q[4] + Q[8];
  crossmat(w, W);
  crossmat(S, Sx);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) P[i * 3 + j] = I3[i * 3 + j] - w[i] * w[j];
  if (Ms) {
    for (int k = 0; k < 9; k++) B[k] = m * I3[k];
    put_block(Ms, 0, 0, B, 1.0);
    put_block(Ms, 0, 1, Sx, -1.0);
    put_block(Ms, 1, 0, Sx, 1.0);
    for (int k = 0; k < 9; k++) B[k] = trQ * I3[k] - Q[k];
    put_block(Ms, 1, 1, B, 1.0);
  }
  if (Gs) {
    for (int k = 0; k < 9; k++) B[k] = m * W[k];
    put_block(Gs, 0, 0, B, 2.0);
    mat3mul(W, Sx, T1);
    put_block(Gs, 0, 1, T1, -2.0);
    mat3mul(Sx, W, T1);
    put_block(Gs, 1, 0, T1, 2.0);
    qsandwich(Q, W, T1);
    put_block(Gs, 1, 1, T1, -2.0);
  }
  if (Ks) {
    double a[3], aS, trPQ = 0, H[9];
    for (int k = 0; k < 9; k++) B[k] = m * P[k];
    put_block(Ks, 0, 0, B, -1.0);
    mat3mul(P, Sx, T1);
    put_block(Ks, 0, 1, T1, 1.0);
    mat3mul(Sx, P, T1);
    put_block(Ks, 1, 0, T1, -1.0);
    qsandwich(Q, P, T1); /* Y_aa = -sum Q_ij [e_i]x P [e_j]x, Ks_aa = -Y_aa - 1/2 H */
    for (int i = 0; i < 3; i++) a[i] = r * P[i * 3 + 0];
    aS = a[0] * S[0] + a[1] * S[1] + a[2] * S[2];
    mat3mul(Q, P, T2);
    for (int k = 0; k < 3; k++) trPQ += T2[k * 3 + k];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        H[i * 3 + j] = S[i] * a[j] + a[i] * S[j] - 2.0 * aS * I3[i * 3 + j] + T2[i * 3 + j] + T2[j * 3 + i] -
                       2.0 * trPQ * I3[i * 3 + j];
    for (int k = 0; k < 9; k++) B[k] = T1[k] - 0.5 * H[k];
    { /* Hodges-Dowell sequence (lag z, flap y, twist x): the second-order rotation adds
         1/2 sum_{i before j} alpha_i alpha_j e_i x e_j; its potential is -h . that, h = [S]x a + [w]x Q w */
      const int seq[3] = {2, 1, 0};
      double Qw[3], h[3], hx[3], hq[3];
      for (int i = 0; i < 3; i++) Qw[i] = Q[i * 3 + 0] * w[0] + Q[i * 3 + 1] * w[1] + Q[i * 3 + 2] * w[2];
      for (int i = 0; i < 3; i++) {
        hx[i] = Sx[i * 3 + 0] * a[0] + Sx[i * 3 + 1] * a[1] + Sx[i * 3 + 2] * a[2];
        hq[i] = W[i * 3 + 0] * Qw[0] + W[i * 3 + 1] * Qw[1] + W[i * 3 + 2] * Qw[2];
        h[i] = hx[i] + hq[i];
      }
      for (int p = 0; p < 3; p++)
        for (int q = p + 1; q < 3; q++) {
          int i = seq[p], j = seq[q];
          double ei[3] = {0}, ej[3] = {0}, c[3], v;
          ei[i] = 1, ej[j] = 1;
          c[0] = ei[1] * ej[2] - ei[2] * ej[1];
          c[1] = ei[2] * ej[0] - ei[0] * ej[2];
          c[2] = ei[0] * ej[1] - ei[1] * ej[0];
          v = -0.5 * (h[0] * c[0] + h[1] * c[1] + h[2] * c[2]);
          B[i * 3 + j] += v;
          B[j * 3 + i] += v;
        }
    }
    put_block(Ks, 1, 1, B, 1.0);
  }
}
