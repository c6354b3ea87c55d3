/* aeroblade beam: 3D Timoshenko element in the rotating blade frame (2 nodes x 6 DOF).
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * DOFs per node (beam/ab_beam.h): u, v, w, phi, beta_v (lag rotation), beta_w (flap rotation); the
 * rotations are the section rotations, equal to the slopes v', w' when shear-rigid. Local x in [0, L]
 * from the inboard node, L = r1 - r0.
 *
 * Stiffness: flexibility ("exact stiffness") formulation, locking-free for any slenderness and any
 * property variation (Przemieniecki 1968, "Theory of Matrix Structural Analysis", ch. 5 and 11, the
 * stiffness of a non-uniform beam from its flexibility; Neuenhofer & Filippou 1997 J. Struct. Eng.
 * 123(7) for the force-interpolation form). With end loads P = (N, F_v, F_w, T, M_v, M_w) at the
 * outboard node of a cantilever clamped at the inboard node, the section resultants are exact:
 *     N(s) = N, T(s) = T, shear Q(s) = F, bending m(s) = M + (L - s) F.
 * Section compliance: generalized strains (eps, kappa_v, kappa_w, tau) = C4(s) (N, m_v, m_w, T) from
 *     D = EI_lag c c^T + EI_flap n n^T,
 * K4 = [ EA, -EA e_A c^T, 0 ; -EA e_A c, D + EA e_A^2 c c^T, 0 ; 0, 0, GJ ],
 * c = (cos theta, sin theta) the chord and n = (-sin theta, cos theta) the normal in the (v, w) plane
 * (Hodges & Dowell 1974, NASA TN D-7818, eq 27: U = 1/2 [EA (u' - e_A kappa_c)^2 + EI_lag kappa_c^2 +
 * EI_flap kappa_n^2 + GJ phi'^2], EI principal about the tension centre, e_A its offset; the bending tensor
 * rotates with the pretwist theta(s); same section model as flt.c), and shear strains
 * gamma = S^{-1} F with S^{-1} = c c^T / GA_lag + n n^T / GA_flap (a term is dropped when GA <= 0:
 * shear-rigid). The element flexibility F6 = int_0^L Phi^T C4 Phi + Gamma^T S^{-1} Gamma ds and the
 * stiffness Ke = B F6^{-1} B^T, B^T the map from nodal DOFs to the deformations of the outboard node
 * relative to the rigid motion of the inboard one. For uniform sections this is exactly the
 * interdependent-interpolation Timoshenko element with phi_s = 12 EI/(GA L^2) (Przemieniecki eq 5.116;
 * Reddy 1997, Comm. Numer. Meth. Eng. 13), and for GA <= 0 exactly the Hermite Euler-Bernoulli element.
 *
 * Shape functions: the exact static displacement field of the element under its nodal loads (the same
 * flexibility integrals evaluated on [0, x]): beta(x) = beta_0 + int_0^x kappa, v(x) = v_0 + x beta_0 +
 * int_0^x ((x - s) kappa + gamma) ds, u, phi likewise. They give the consistent mass, gyroscopic and
 * geometric-stiffness matrices; for uniform sections they are the Timoshenko IIE functions, for GA <= 0 the
 * Hermite cubics.
 *
 * Inertia (consistent): each section is a rigid body with mass m, first moment S = m e_cg c_I and second
 * moment Q = I_lag c_I c_I^T + I_flap n_I n_I^T about the elastic axis (principal mass axes at theta_I;
 * I_flap, I_lag include the offset m e_cg^2, so the torsional inertia about the elastic axis is
 * I_flap + I_lag as in docs/input-format.md). Its kinetic energy in the frame rotating at Omega
 * (rotor axis (sin beta_p, 0, cos beta_p) in the coned blade frame) yields, through ab_beam_rigid_inertia:
 * mass (translation, rotary inertia, offset coupling of flap/lag with torsion), the Coriolis matrix
 * G = 2 int E^T [omega]x E dm, and the centrifugal potential -1/2 Omega^2 int |omega x p|^2 dm
 * (spin softening -m Omega^2 on v and u, the propeller moment Omega^2 (I_lag - I_flap) cos 2 theta_I in
 * torsion, cf. Bir 2009 AIAA 2009-1035 / Hodges & Dowell 1974 eqs 17-19; offset couplings
 * m Omega^2 x e_cg (w' cos theta - v' sin theta) phi), the section rotation taken to second order as the
 * Hodges-Dowell lag-flap-twist sequence, as in flt.c (docs/theory.md, "Centrifugal c.g.-offset couplings").
 * Geometric stiffness of the centrifugal tension (Hodges & Dowell 1974 eq 29):
 *     U_T = int T(x) [ (v'^2 + w'^2)/2 - e_A phi kappa_n + kA2 phi'^2/2 ] dx,
 * T(x) = T1_coef + int_x^{r1} m s ds per Omega^2 (s from the rotor centre; the cos^2 reduction of the
 * tension by precone is not modelled, as in flt.c and the beam_impl.h contract).
 *
 * Shear-centre offset e_sc: the element's v, w, u DOFs are those of the shear-centre axis (flexural axis),
 * all offsets are re-measured from it (e_A = e_tc - e_sc, first and second mass moments moved to it),
 * exactly as flt.c does; _interp returns reference-axis values. For e_sc = 0 nothing changes.
 *
 * Quadrature: Gauss-Legendre with in->n_gauss points (2..8; the assembler's default is 4) on each
 * sub-interval of the element between the section-table stations inside it (ab_beam_quad, beam/quad.c), so
 * every property is evaluated from the table at the points and kinks or steps of the table fall on
 * sub-interval ends. The sections are evaluated at these points only: the flexibility integrals on [0, x]
 * that give the shape functions use spectral integration of the interpolant through the points of each
 * sub-interval (whole sub-intervals below x by their Gauss weights; exact for uniform sections, whose
 * integrands are linear in s). 4 points integrate the uniform-section mass (degree 6) and the geometric
 * stiffness with linear mass (cubic tension x quartic slope products, degree 7) exactly; on a twisted,
 * tapered blade 4 and 8 points agree to 5e-8 in the first 10 frequencies (tests/beam/test_beam_assembly.c).
 * The compliance 1/EI of a steeply tapered interval is not polynomial: on BModes Test01 (EI falling 6.5x over
 * the first 0.7 m) the 4-point rule leaves ~1e-5 in the lag frequencies until the mesh splits that interval
 * (8 points: 7e-8; tests/beam/test_beam_gauss.c).
 * Convergence: eigenvalue error O(h^4) shear-rigid, O(h^2) shear-flexible (constant shear strain per
 * element), see tests/beam/test_beam_timoshenko.c.
 *
 * Implementation (speed, 10^4-element blades): each section is evaluated once per Gauss point; products with
 * KB = K11 B^T use B's structure (times_kb), A^T X A runs over the non-zeros of the shape-function rows
 * (sparse_rows: 2-4 per row for an uncoupled section) and keeps the dense products' summation order.
 * tests/beam/test_beam_elemref.c compares the element with the previous dense implementation
 * (tests/beam/timoshenko_ref.h) to 1e-13.
 */
#include <math.h>
#include <string.h>

#include "beam/beam_impl.h"

#define NQ_MAX AB_BEAM_QUAD_MAX /* quadrature points of an element (all sub-intervals) */

enum { ND = 12 }; /* element DOFs */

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

static int spd_inverse_n(double A[36], int n);

/* Fully populated section (has6): the compliance C6 (6x6, strains (eps, kv, kw, tau, gv, gw) per resultants
 * (N, mv, mw, T, Qv, Qw)) of the stiffness K6 rotated from the section frame (c, n) to the blade frame (v, w) by
 * theta: strains_section = R strains_blade with R = diag(1, R2, 1, R2), R2 = [c^T; n^T], so K_blade = R^T K6 R.
 * Shear-rigid (has6 == 2): gamma_v = gamma_w = 0, the compliance is the inverse of the (eps, kv, kw, tau) block
 * with zero shear rows and columns. Returns 1 when K6 (that block) is not positive definite. */
static int section_compliance6(const ab_beam_sec *s, double C6[36]) {
  const double c = cos(s->theta), sn = sin(s->theta);
  double R[36] = {0};
  R[0 * 6 + 0] = R[3 * 6 + 3] = 1.0;
  for (int b = 0; b < 2; b++) { /* blocks (kv, kw) at 1 and (gv, gw) at 4 */
    const int o = b ? 4 : 1;
    R[o * 6 + o] = c;
    R[o * 6 + o + 1] = sn;
    R[(o + 1) * 6 + o] = -sn;
    R[(o + 1) * 6 + o + 1] = c;
  }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double v = 0.0;
      for (int a = 0; a < 6; a++) {
        if (R[a * 6 + i] == 0.0) continue;
        for (int b = 0; b < 6; b++) v += R[a * 6 + i] * s->K6[a * 6 + b] * R[b * 6 + j];
      }
      C6[i * 6 + j] = v;
    }
  return spd_inverse_n(C6, s->has6 == 2 ? 4 : 6);
}

/* Strains per unit end load at local coordinate s: E (4x6) = C4 Phi(s), G2 (2x6) = Sinv Gamma.
 * End-load order (N, Fv, Fw, T, Mv, Mw) = slot order. A fully populated section couples every strain to every
 * resultant: (E; G2) = C6 Phi6 with the resultants (N, mv, mw, T, Qv, Qw) = Phi6 P, Qv = P1, Qw = P2. */
static int strains_at(const ab_beam_elem_in *in, double L, double s, int iv, double E[24], double G2[12],
                      ab_beam_sec *sec_out) {
  ab_beam_sec sec;
  double C4[16], Si[4];
  ab_beam_elem_section(in, s / L, iv, &sec, NULL);
  if (sec_out) *sec_out = sec;
  if (sec.has6) {
    double C6[36];
    if (section_compliance6(&sec, C6)) return 1;
    for (int i = 0; i < 6; i++) {
      const double *ci = C6 + 6 * i;
      double *e = i < 4 ? E + 6 * i : G2 + 6 * (i - 4);
      e[0] = ci[0];
      e[1] = ci[1] * (L - s) + ci[4];
      e[2] = ci[2] * (L - s) + ci[5];
      e[3] = ci[3];
      e[4] = ci[1];
      e[5] = ci[2];
    }
    return 0;
  }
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

/* In-place inverse of the leading n x n block (n <= 6) of a symmetric positive definite 6x6 (row stride 6) by
 * Cholesky; the rest of A is set to 0. Returns 1 if not SPD. */
static int spd_inverse_n(double A[36], int n) {
  double Lc[36] = {0}, X[36] = {0};
  for (int j = 0; j < n; j++) {
    double d = A[j * 6 + j];
    for (int k = 0; k < j; k++) d -= Lc[j * 6 + k] * Lc[j * 6 + k];
    if (!(d > 0)) return 1;
    Lc[j * 6 + j] = sqrt(d);
    for (int i = j + 1; i < n; i++) {
      double v = A[i * 6 + j];
      for (int k = 0; k < j; k++) v -= Lc[i * 6 + k] * Lc[j * 6 + k];
      Lc[i * 6 + j] = v / Lc[j * 6 + j];
    }
  }
  for (int c = 0; c < n; c++) { /* solve L L^T x = e_c */
    double y[6];
    for (int i = 0; i < n; i++) {
      double v = i == c ? 1.0 : 0.0;
      for (int k = 0; k < i; k++) v -= Lc[i * 6 + k] * y[k];
      y[i] = v / Lc[i * 6 + i];
    }
    for (int i = n - 1; i >= 0; i--) {
      double v = y[i];
      for (int k = i + 1; k < n; k++) v -= Lc[k * 6 + i] * X[k * 6 + c];
      X[i * 6 + c] = v / Lc[i * 6 + i];
    }
  }
  for (int i = 0; i < 6; i++) /* symmetrise */
    for (int j = 0; j < 6; j++) A[i * 6 + j] = 0.5 * (X[i * 6 + j] + X[j * 6 + i]);
  return 0;
}

static int spd_inverse6(double A[36]) { return spd_inverse_n(A, 6); }

/* Strains per unit end load at the element's Gauss points (the only section evaluations of an element). */
typedef struct elem_pts {
  int nq;             /* points (all sub-intervals) */
  double L, *xi, *wq; /* points on [0, 1], weights summing to 1 (the quadrature's) */
  ab_beam_quad quad;  /* sub-intervals of the section table (beam_impl.h) */
  double E[NQ_MAX][24], G2[NQ_MAX][12];
  ab_beam_sec sec[NQ_MAX]; /* the section at each point */
} elem_pts;

/* Returns 1 when a section is not positive definite, 2 when the element holds too many table stations. */
static int pts_setup(const ab_beam_elem_in *in, int nq, elem_pts *p) {
  if (ab_beam_quad_setup(in, nq, &p->quad)) return 2;
  p->nq = p->quad.n;
  p->xi = p->quad.xi;
  p->wq = p->quad.w;
  p->L = in->r1 - in->r0;
  for (int k = 0; k < p->nq; k++)
    if (strains_at(in, p->L, p->xi[k] * p->L, p->quad.iv[k], p->E[k], p->G2[k], &p->sec[k])) return 1;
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

/* Y (rows x 12) = X (rows x 6) KB with KB = K11 B^T (end_loads), using the structure of B^T: with Z = X K11,
 * Y[:, 6 + k] = Z[:, k] and Y[:, k] = -Z[:, k], less L Z[:, v] (L Z[:, w]) in the lag (flap) rotation column.
 * Exact zeros of X (uncoupled sections) are skipped. */
static void times_kb(int rows, const double *X, const double K11[36], double L, double *Y) {
  for (int i = 0; i < rows; i++) {
    const double *x = X + 6 * i;
    double z[6] = {0}, *y = Y + ND * i;
    for (int k = 0; k < 6; k++) {
      if (x[k] == 0) continue;
      for (int j = 0; j < 6; j++) z[j] += x[k] * K11[k * 6 + j];
    }
    for (int k = 0; k < 6; k++) {
      y[6 + k] = z[k];
      y[k] = -z[k];
    }
    y[AB_BEAM_VS] -= L * z[AB_BEAM_V];
    y[AB_BEAM_WS] -= L * z[AB_BEAM_W];
  }
}

/* Shape functions at local fraction xi (Gauss point g, or g < 0 for any xi without slopes):
 * N (6x12, slot values) = H KB + the rigid motion of the inboard node, Ns (2x12, slopes v', w'; only for g >= 0). */
static void shape_at(const elem_pts *p, const double K11[36], double xi, int g, double N[72], double Ns[24]) {
  double H[36], Hs[12], w1[NQ_MAX], w2[NQ_MAX], x = xi * p->L;
  int_weights(p, xi, w1, w2);
  field(p, w1, w2, g, H, g >= 0 ? Hs : NULL);
  times_kb(6, H, K11, p->L, N);
  for (int k = 0; k < 6; k++) N[k * ND + k] += 1.0; /* rigid motion of the inboard node */
  N[AB_BEAM_V * ND + AB_BEAM_VS] += x;
  N[AB_BEAM_W * ND + AB_BEAM_WS] += x;
  if (g < 0) return;
  times_kb(2, Hs, K11, p->L, Ns);
  Ns[0 * ND + AB_BEAM_VS] += 1.0;
  Ns[1 * ND + AB_BEAM_WS] += 1.0;
}

/* A (rows x 12) by rows, its non-zeros only (an uncoupled section has 2-4 per row of the shape functions) */
typedef struct sparse_rows {
  int n[6];
  int col[6][ND];
  double val[6][ND];
} sparse_rows;

static void sparse_rows_set(const double *A, int rows, sparse_rows *s) {
  for (int k = 0; k < rows; k++) {
    int n = 0;
    for (int j = 0; j < ND; j++)
      if (A[k * ND + j] != 0) {
        s->col[k][n] = j;
        s->val[k][n++] = A[k * ND + j];
      }
    s->n[k] = n;
  }
}

/* out += w A^T X A for A (6x12, by rows) and X (6x6): row i of XA = w X A, then out += A_i^T (XA)_i. The
 * sums are those of the dense products in the same order (the skipped terms are exact zeros). */
static void add_atxa(double *out, const sparse_rows *A, const double *X, double w) {
  for (int i = 0; i < 6; i++) {
    double xa[ND] = {0};
    int any = 0;
    for (int k = 0; k < 6; k++) {
      double x = w * X[i * 6 + k];
      if (x == 0) continue;
      any = 1;
      for (int q = 0; q < A->n[k]; q++) xa[A->col[k][q]] += x * A->val[k][q];
    }
    if (!any) continue;
    for (int q = 0; q < A->n[i]; q++) {
      double a = A->val[i][q], *o = out + A->col[i][q] * ND;
      for (int j = 0; j < ND; j++) o[j] += a * xa[j];
    }
  }
}

/* out += w (a a^T) for the sparse row a */
static void add_outer(double *out, const sparse_rows *A, int k, double w) {
  for (int p = 0; p < A->n[k]; p++) {
    double a = w * A->val[k][p], *o = out + A->col[k][p] * ND;
    for (int q = 0; q < A->n[k]; q++) o[A->col[k][q]] += a * A->val[k][q];
  }
}

/* First and second mass moments of the section about the shear-centre axis (the DOF axis):
 * about the elastic (reference) axis S = m e_cg c_I, Q = I_lag c_I c_I^T + I_flap n_I n_I^T; moved by
 * b = e_sc c (parallel-axis rule Q_b = Q - S b^T - b S^T + m b b^T). */
static void section_inertia(const ab_beam_sec *sec, double S[3], double Q[9]) {
  if (sec->has6) { /* S6, Q6 about the reference axis in (x, c, n), rotated by theta to (x, v, w) */
    const double c = cos(sec->theta), sn = sin(sec->theta), R[9] = {1, 0, 0, 0, c, -sn, 0, sn, c};
    for (int i = 0; i < 3; i++) {
      S[i] = 0.0;
      for (int a = 0; a < 3; a++) S[i] += R[i * 3 + a] * sec->S6[a];
    }
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double v = 0.0;
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++) v += R[i * 3 + a] * sec->Q6[a * 3 + b] * R[j * 3 + b];
        Q[i * 3 + j] = v;
      }
    return;
  }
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
  AB_CHECK(s->has6 || s->I_lag >= s->m * s->e_cg * s->e_cg, AB_E_INPUT,
           "beam section at r = %g m: I_lag %g kg m is below m e_cg^2 = %g kg m (the section inertia about the "
           "elastic axis includes the centre-of-mass offset); give I_lag >= m cg_offset^2",
           r, s->I_lag, s->m * s->e_cg * s->e_cg);
cleanup:
  return st;
}

ab_status ab_beam_elem_timoshenko(ab_ctx *ctx, const ab_beam_elem_in *in, ab_beam_elem_out *out) {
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

  /* only the ND x ND leading parts of the matrices are used (beam_impl.h: row-major ndof x ndof) */
  out->ndof = ND;
  out->nk = 0;
  memset(out->M, 0, ND * ND * sizeof *out->M);
  memset(out->Ke, 0, ND * ND * sizeof *out->Ke);
  memset(out->Kw, 0, ND * ND * sizeof *out->Kw);
  memset(out->G, 0, ND * ND * sizeof *out->G);
  for (int n = 0; n < 2; n++)
    for (int k = 0; k < 6; k++) {
      static const ab_beam_kind kinds[6] = {AB_BEAM_KIND_AXIAL,   AB_BEAM_KIND_LAG, AB_BEAM_KIND_FLAP,
                                            AB_BEAM_KIND_TORSION, AB_BEAM_KIND_LAG, AB_BEAM_KIND_FLAP};
      out->node[6 * n + k] = n;
      out->slot[6 * n + k] = k;
      out->kind[6 * n + k] = kinds[k];
    }

  /* Ke = B K11 B^T = B KB: the outboard rows of B are the identity, the inboard ones minus the identity and
     -L in (lag rotation, v) and (flap rotation, w) */
  for (int k = 0; k < 6; k++)
    for (int j = 0; j < ND; j++) {
      out->Ke[(6 + k) * ND + j] = KB[k * ND + j];
      out->Ke[k * ND + j] = -KB[k * ND + j];
    }
  for (int j = 0; j < ND; j++) {
    out->Ke[AB_BEAM_VS * ND + j] -= L * KB[AB_BEAM_V * ND + j];
    out->Ke[AB_BEAM_WS * ND + j] -= L * KB[AB_BEAM_W * ND + j];
  }
  /* the same Ke as Gk^T K11 Gk, Gk = B^T: outboard minus inboard DOFs, less L times the inboard rotation in the
     v and w rows */
  out->nk = 6;
  memcpy(out->Dk, K11, sizeof K11);
  memset(out->Gk, 0, sizeof(double) * 6 * ND);
  for (int k = 0; k < 6; k++) {
    out->Gk[k * ND + 6 + k] = 1.0;
    out->Gk[k * ND + k] = -1.0;
  }
  out->Gk[AB_BEAM_V * ND + AB_BEAM_VS] = -L;
  out->Gk[AB_BEAM_W * ND + AB_BEAM_WS] = -L;

  /* one pass over the Gauss points: the section there (evaluated once, in pts_setup), its shape functions,
     and every inertial and geometric term of M, G and Kw from them */
  for (int g = 0; g < p.nq; g++) {
    double x = L * p.xi[g], wg = L * p.wq[g];
    double N[72], Ns[24], A[72], Ms[36], Gs[36], Ks[36], S[3], Q[9];
    double r = in->r0 + x, T, eA, kap[3 * ND]; /* kappa_v, kappa_w, phi' = tau per nodal DOF */
    const ab_beam_sec *sec = &p.sec[g];
    sparse_rows As, Nss;
    shape_at(&p, K11, p.xi[g], g, N, Ns);
    /* z = (u, v, w, phi, -beta_w, beta_v) */
    memcpy(A, N, 4 * ND * sizeof *A);
    for (int j = 0; j < ND; j++) {
      A[4 * ND + j] = -N[AB_BEAM_WS * ND + j];
      A[5 * ND + j] = N[AB_BEAM_VS * ND + j];
    }
    sparse_rows_set(A, 6, &As);
    section_inertia(sec, S, Q);
    ab_beam_rigid_inertia(sec->m, S, Q, r, in->precone, Ms, Gs, Ks);
    add_atxa(out->M, &As, Ms, wg);
    add_atxa(out->G, &As, Gs, wg);
    add_atxa(out->Kw, &As, Ks, wg);
    /* geometric stiffness of the centrifugal tension (per Omega^2): T (v'^2 + w'^2) / 2 */
    T = ab_beam_elem_tension(in, r);
    sparse_rows_set(Ns, 2, &Nss);
    add_outer(out->Kw, &Nss, 0, wg * T);
    add_outer(out->Kw, &Nss, 1, wg * T);
    eA = sec->e_tc - sec->e_sc;
    if (sec->kA2 == 0 && eA == 0) continue;
    /* strain fields per nodal DOF: curvatures kappa_v, kappa_w (= beta') and phi' = tau (rows 1..3 of E) */
    times_kb(3, p.E[g] + 6, K11, L, kap);
    if (sec->kA2 != 0) /* tension-torsion (trapeze) T kA2 phi'^2 / 2 */
      for (int i = 0; i < ND; i++)
        for (int j = 0; j < ND; j++) out->Kw[i * ND + j] += wg * T * sec->kA2 * kap[2 * ND + i] * kap[2 * ND + j];
    if (eA != 0) { /* - T e_A phi kappa_n, kappa_n = kappa_w cos theta - kappa_v sin theta */
      double ct = cos(sec->theta), st_ = sin(sec->theta);
      for (int i = 0; i < ND; i++)
        for (int j = 0; j < ND; j++) {
          double kni = kap[ND + i] * ct - kap[i] * st_, knj = kap[ND + j] * ct - kap[j] * st_;
          out->Kw[i * ND + j] -= wg * T * eA * (N[AB_BEAM_PHI * ND + i] * knj + kni * N[AB_BEAM_PHI * ND + j]);
        }
    }
  }
cleanup:
  return st;
}

void ab_beam_elem_timoshenko_interp(const ab_beam_elem_in *in, const double *q, double xi, double out[8]) {
  double L = in->r1 - in->r0, K11[36], KB[72], N[72], Ns[24], E[24], G2[12], w1[NQ_MAX], w2[NQ_MAX], H[36];
  int nq = in->n_gauss < 2 ? 2 : in->n_gauss > AB_BEAM_GAUSS_MAX ? AB_BEAM_GAUSS_MAX : in->n_gauss;
  elem_pts p;
  if (!(L > 0) || pts_setup(in, nq, &p) || end_loads(&p, K11, KB) || strains_at(in, L, xi * L, -1, E, G2, NULL)) {
    for (int i = 0; i < 8; i++) out[i] = NAN;
    return;
  }
  shape_at(&p, K11, xi, -1, N, NULL);
  /* slopes: beta(x) + gamma(x), gamma from the shear compliance at x */
  int_weights(&p, xi, w1, w2);
  field(&p, w1, w2, -1, H, NULL);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < ND; j++) {
      double v = 0;
      for (int k = 0; k < 6; k++) v += (H[(AB_BEAM_VS + i) * 6 + k] + G2[i * 6 + k]) * KB[k * ND + j];
      Ns[i * ND + j] = v + (j == AB_BEAM_VS + i ? 1.0 : 0.0);
    }
  for (int i = 0; i < 6; i++) {
    double v = 0;
    for (int j = 0; j < ND; j++) v += N[i * ND + j] * q[j];
    out[i] = v;
  }
  for (int i = 0; i < 2; i++) {
    double v = 0;
    for (int j = 0; j < ND; j++) v += Ns[i * ND + j] * q[j];
    out[6 + i] = v;
  }
  { /* DOFs are shear-centre values: the reference axis lies at -e_sc c from it; values and slopes moved there
       (d/dx of e_sc sin(theta) phi with e_sc, theta linear in the element and phi' = tau) */
    ab_beam_sec sec, dsec;
    ab_beam_elem_section(in, xi, -1, &sec, &dsec);
    if (sec.e_sc != 0 || dsec.e_sc != 0) {
      double phi = out[AB_BEAM_PHI], dphi = 0, de = dsec.e_sc;
      double dth = dsec.theta, sn = sin(sec.theta), cs = cos(sec.theta);
      for (int j = 0; j < ND; j++) {
        double v = 0;
        for (int k = 0; k < 6; k++) v += E[3 * 6 + k] * KB[k * ND + j];
        dphi += v * q[j];
      }
      out[AB_BEAM_V] += sec.e_sc * sn * phi;
      out[AB_BEAM_W] -= sec.e_sc * cs * phi;
      out[6] += de * sn * phi + sec.e_sc * cs * dth * phi + sec.e_sc * sn * dphi;
      out[7] -= de * cs * phi - sec.e_sc * sn * dth * phi + sec.e_sc * cs * dphi;
    }
  }
}

/* ------------------------------------------------------------------------------------------------
 * Rigid-section inertia in the rotating frame (declared in beam_impl.h; shared with flt.c and the point
 * masses). Kinetic energy of the body's particles p = r e_x + d + R(alpha) rho in the frame rotating
 * at Omega about w = (sin bp, 0, cos bp):  T = 1/2 int |p' + Omega w x p|^2 dm.
 *   mass          Ms = int E^T E dm,            E = [I, -[rho]x]  (p1 = E z)
 *   gyroscopic    Gs = 2 int E^T [w]x E dm      (Lagrange: d/dt dT/dz' - dT/dz  ->  Omega Gs z')
 *   centrifugal   Ks = -(int E^T P E dm) - 1/2 Hess_alpha g,   P = I - w w^T,
 *                 g = (r P e_x)^T (a a^T - |a|^2 I) S + int rho^T P (a a^T - |a|^2 I) rho dm
 * (the second-order rotation terms p2 = 1/2 a x (a x rho) of the rotation vector), plus the second-order part of
 * the Hodges-Dowell sequence Rz(a_z) Ry(a_y) Rx(a_x) beyond it, da x rho with da = 1/2 (-a_y a_z, a_x a_z,
 * -a_x a_y), whose potential is -Omega^2 da . h, h = S x (r P e_x) + w x (Q w). Integrals over rho follow from m,
 * S, Q. */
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

/* sum_ij Q_ij [e_i]x X [e_j]x. With ([e_i]x)_ac = -eps_aci: out_ab = sum eps_aci eps_dbj Q_ij X_cd, and for each a
 * (b) only two (c, i) ((d, j)) pairs are non-zero: (a+1, a+2) with +1 and (a+2, a+1) with -1 (indices mod 3). */
static void qsandwich(const double Q[9], const double X[9], double out[9]) {
  for (int a = 0; a < 3; a++) {
    int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
    for (int b = 0; b < 3; b++) {
      int b1 = (b + 1) % 3, b2 = (b + 2) % 3; /* (d, j) = (b2, b1) with +1, (b1, b2) with -1 */
      out[a * 3 + b] = Q[a2 * 3 + b1] * X[a1 * 3 + b2] - Q[a2 * 3 + b2] * X[a1 * 3 + b1] -
                       Q[a1 * 3 + b1] * X[a2 * 3 + b2] + Q[a1 * 3 + b2] * X[a2 * 3 + b1];
    }
  }
}

static void put_block(double *A6, int bi, int bj, const double *B, double s) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) A6[(3 * bi + i) * 6 + 3 * bj + j] = s * B[i * 3 + j];
}

void ab_beam_rigid_inertia(double m, const double S[3], const double Q[9], double r, double precone, double Ms[36],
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
    { /* Hodges-Dowell rotation sequence instead of the rotation vector: its second-order rotation is
         alpha + da, da = 1/2 (-a_y a_z, a_x a_z, -a_x a_y); the potential gains -da . h per Omega^2 with
         h = S x a + w x (Q w) (h = int rho x P (r e_x + rho) dm, the gradient of -V_c / Omega^2) */
      double Qw[3], h[3];
      for (int i = 0; i < 3; i++) Qw[i] = Q[i * 3 + 0] * w[0] + Q[i * 3 + 1] * w[1] + Q[i * 3 + 2] * w[2];
      h[0] = S[1] * a[2] - S[2] * a[1] + w[1] * Qw[2] - w[2] * Qw[1];
      h[1] = S[2] * a[0] - S[0] * a[2] + w[2] * Qw[0] - w[0] * Qw[2];
      h[2] = S[0] * a[1] - S[1] * a[0] + w[0] * Qw[1] - w[1] * Qw[0];
      B[1 * 3 + 2] += 0.5 * h[0], B[2 * 3 + 1] += 0.5 * h[0];
      B[0 * 3 + 2] -= 0.5 * h[1], B[2 * 3 + 0] -= 0.5 * h[1];
      B[0 * 3 + 1] += 0.5 * h[2], B[1 * 3 + 0] += 0.5 * h[2];
    }
    put_block(Ks, 1, 1, B, 1.0);
  }
}
