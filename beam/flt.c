/* aeroblade beam: the flap-lag-torsion (flt) element of moderate-deflection rotor-blade theory,
 * linearised about the undeformed blade.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Sources
 *   [HD]  D. H. Hodges, E. H. Dowell, "Nonlinear equations of motion for the elastic bending and torsion
 *         of twisted nonuniform rotor blades", NASA TN D-7818, 1974: the kinematics (lag-flap-twist
 *         rotation sequence zeta, beta, theta+phi with sin zeta = v', sin beta = w', its transformation
 *         matrix to second order), the axial strain of a section point, the strain energy and the linear
 *         parts of the u, v, w, phi equations: flap-lag coupling (EI_lag - EI_flap) sin(theta) cos(theta),
 *         EA e_A coupling, centrifugal flap-torsion coupling m Omega^2 x e_g (w' cos theta - v' sin theta) phi,
 *         propeller moment m Omega^2 (k_m2^2 - k_m1^2) cos(2 theta) phi, tension-torsion T k_A^2 phi'.
 *   [SF]  F. K. Straub, P. P. Friedmann, Vertica 5 (1981), and N. T. Sivaneri, I. Chopra, AIAA J. 20(5)
 *         (1982): the finite element with Hermite cubic v, w, quadratic phi on three nodes and cubic u
 *         on four nodes (15 DOF);
 *         seed 001 (Shahmiri & Saghafi 2009, fig 4) and seed 003 (Theodore & Celi 2002) use its
 *         11-DOF inextensible variant.
 *
 * Degrees of freedom (15, in out->node/out->slot order)
 *   0..5   node 0: u, v, w, phi, v' (slot AB_BEAM_VS), w' (slot AB_BEAM_WS)
 *   6..11  node 1: same
 *   12     internal 0: phi at the element mid-point (xi = 1/2)
 *   13, 14 internal 1, 2: u at xi = 1/3 and 2/3
 * Shape functions on xi = (x - r0)/L: Hermite cubics for v and w, quadratic Lagrange for phi, cubic
 * Lagrange for u. The two end-node u slots are element DOFs (the element is extensible), so no
 * constraint on node u is needed beyond the root's.
 *
 * Frame (ab_beam.h): x radial out along the (preconed) blade axis, y toward the leading edge, z up;
 * v lag (positive lead), w flap (positive up), phi nose-up; Omega about the rotor axis
 * n = (sin beta_p, 0, cos beta_p) in blade axes (beta_p = precone).
 *
 * Section model (all terms per unit length; evaluated from the section table at every quadrature point,
 * beam/quad.c, or linear between the end sections for an element built without a table)
 *   theta     principal elastic axes angle; the tension-centre and shear-centre offsets e_tc, e_sc lie
 *             along c = (cos theta, sin theta) in (y, z);
 *   theta_I   principal mass axes angle: the centre of mass lies at e_cg along c_I = (cos theta_I,
 *             sin theta_I), and the mass second moments about the reference axis are
 *             J = I_lag c_I c_I^T + I_flap n_I n_I^T, so the torsional inertia about the reference axis
 *             is I_flap + I_lag (docs/input-format.md) - this includes m e_cg^2, and I_lag >= m e_cg^2
 *             is required (checked). Same section model as timoshenko.c;
 *   e_sc      the element's v, w, u DOFs are those of the shear-centre axis (the flexural axis of a
 *             shear-rigid beam with free warping; the reference axis is then not the flexural axis).
 *             All offsets are re-measured from it: e_g = e_cg - e_sc, e_A = e_tc - e_sc, and the mass
 *             moments J by the parallel-axis rule. That axis is the blade axis through the rotor centre
 *             (R0 = (r, p) in the centrifugal potential, as in timoshenko.c), so the reference axis only
 *             locates the offsets: a section described from two reference axes gives the same matrices
 *             (tests/beam/test_beam_refaxis.c). _interp returns reference-axis values.
 * Energies (primes d/dx; kappa_c = v'' cos theta + w'' sin theta, kappa_n = w'' cos theta - v'' sin theta):
 *   Ke:  U = 1/2 [ EA (u' - e_A kappa_c)^2 + EI_lag kappa_c^2 + EI_flap kappa_n^2 + GJ phi'^2 ]
 *        ([HD] strain energy about the tension centre; EI_flap, EI_lag principal stiffnesses about it)
 *   Kw:  U_T = tau [ (v'^2 + w'^2)/2 - e_A phi kappa_n + kA2 phi'^2/2 ]   (prestress T times the
 *        second-order part of the [HD] axial strain at the tension centre)
 *        tau(x) = T1_coef + integral_x^{r1} m s ds  (T = tau Omega^2, s from the rotor centre)
 *        U_c = -1/2 integral_A |P (R0 + d)|^2 dm, quadratic part, P = I - n n^T (centrifugal potential:
 *        spin softening -m v^2, axial -m cos^2 beta_p u^2, propeller moment (J_yy - J_zz) phi^2,
 *        centrifugal flap/lag-torsion r m e_g (w' cos theta - v' sin theta) phi of [HD], rotary
 *        inertia terms), with the section point displacement d of the [HD] rotation sequence expanded
 *        to second order. timoshenko.c (ab_beam_rigid_inertia) expands the same sequence, so the two
 *        elements share this potential (docs/theory.md, "Centrifugal c.g.-offset couplings";
 *        tests/beam/test_beam_cgoffset.c).
 *   M:   T = 1/2 integral_A |d_dot|^2 dm (translation, rotary inertia J, offset coupling m e_g).
 *   G:   Coriolis, from integral_A d_dot . (n x d) dm = q_dot^T A q per unit Omega: G = A - A^T, so that
 *        M q'' + Omega G q' + (Ke + Omega^2 Kw) q = 0.
 * The coefficient tables below were derived symbolically from these expressions (second-order
 * expansion of the rotation sequence; the sympy script is tests/beam_flt/derive_flt.py).
 *
 * Quadrature: Gauss-Legendre with max(n_gauss, 4) points (4 integrate the mass, stiffness and the cubic
 * tension times v'^2 exactly for linear properties and constant theta), at most 8, on each sub-interval
 * between the section-table stations inside the element (ab_beam_quad), so kinks and steps of the table are
 * integrated exactly too; tau is the exact integral of the table's m s.
 * Not modelled: pretwist-rate couplings (EA kA2 theta' u' phi', EB1 theta'^2 phi' of [HD]), warping,
 * the cos^2 beta_p reduction of the tension by precone (tau follows the beam_impl.h contract).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "beam/beam_impl.h"

#define NDOF 15
#define NG 10 /* generalised quantities: u u' v v' v'' w w' w'' phi phi' */
#define FLT_MIN_GAUSS 4
#define FLT_MAX_GAUSS 8

enum { G_U = 0, G_U1, G_V, G_V1, G_V2, G_W, G_W1, G_W2, G_P, G_P1 };

/* Element DOF indices. */
enum {
  D_U0 = 0,
  D_V0 = 1,
  D_W0 = 2,
  D_P0 = 3,
  D_VS0 = 4,
  D_WS0 = 5,
  D_U1 = 6,
  D_V1 = 7,
  D_W1 = 8,
  D_P1 = 9,
  D_VS1 = 10,
  D_WS1 = 11,
  D_PM = 12,
  D_UA = 13,
  D_UB = 14
};

/* Section quantities at one point, offsets and second moments relative to the DOF (shear-centre) axis. */
typedef struct flt_pt {
  double m, EI_flap, EI_lag, GJ, EA, kA2;
  double ct, st;        /* cos, sin theta */
  double eA;            /* tension centre ahead of the DOF axis */
  double ay, az;        /* DOF axis position from the reference axis */
  double cy, cz;        /* centre of mass from the DOF axis */
  double Jyy, Jyz, Jzz; /* mass second moments about the DOF axis */
} flt_pt;

/* Section quantities at local fraction t (table interval iv, or -1: found; beam_impl.h); ds: d/dx (may be NULL). */
static void section_at(const ab_beam_elem_in *in, double t, int iv, flt_pt *p, ab_beam_sec *ds) {
  ab_beam_sec s;
  ab_beam_elem_section(in, t, iv, &s, ds);
  const double m = s.m, th = s.theta, thI = s.theta_I, e_cg = s.e_cg, e_tc = s.e_tc, e_sc = s.e_sc;
  const double I_flap = s.I_flap, I_lag = s.I_lag;
  double ci = cos(thI), si = sin(thI);
  double Jyy = I_lag * ci * ci + I_flap * si * si, Jzz = I_lag * si * si + I_flap * ci * ci;
  double Jyz = (I_lag - I_flap) * si * ci;
  double gy, gz; /* centre of mass from the reference axis */
  p->m = m;
  p->EI_flap = s.EI_flap;
  p->EI_lag = s.EI_lag;
  p->GJ = s.GJ;
  p->EA = s.EA;
  p->kA2 = s.kA2;
  p->ct = cos(th);
  p->st = sin(th);
  p->eA = e_tc - e_sc;
  p->ay = e_sc * p->ct;
  p->az = e_sc * p->st;
  gy = e_cg * ci;
  gz = e_cg * si;
  p->cy = gy - p->ay;
  p->cz = gz - p->az;
  /* parallel-axis shift of J from the reference axis to the DOF axis: J_a = J - a g^T - g a^T + a a^T (times m) */
  p->Jyy = Jyy - 2.0 * m * p->ay * gy + m * p->ay * p->ay;
  p->Jzz = Jzz - 2.0 * m * p->az * gz + m * p->az * p->az;
  p->Jyz = Jyz - m * (p->ay * gz + gy * p->az) + m * p->ay * p->az;
}

/* Symmetric coefficient tables D (NG x NG, row-major): energy density 1/2 g^T D g.
 * Dm: kinetic (g = rates), Dk: structural strain, Dw: per Omega^2 (tension tau + centrifugal),
 * Dg: skew gyroscopic per Omega (A - A^T). sp, cp: sin, cos of the precone; r: radius of the point. */
static void coefficients(const flt_pt *p, double tau, double r, double sp, double cp, double *Dm, double *Dk,
                         double *Dw, double *Dg) {
  const double m = p->m, cy = p->cy, cz = p->cz;
  const double Jyy = p->Jyy, Jyz = p->Jyz, Jzz = p->Jzz, c = p->ct, s = p->st, sp2 = sp * sp;
  memset(Dm, 0, sizeof(double) * NG * NG);
  memset(Dk, 0, sizeof(double) * NG * NG);
  memset(Dw, 0, sizeof(double) * NG * NG);
  memset(Dg, 0, sizeof(double) * NG * NG);
#define SYM(D, i, j, val)                    \
  do {                                       \
    double v_ = (val);                       \
    (D)[(i)*NG + (j)] += v_;                 \
    if ((i) != (j)) (D)[(j)*NG + (i)] += v_; \
  } while (0)
#define SKEW(D, i, j, val)   \
  do {                       \
    double v_ = (val);       \
    (D)[(i)*NG + (j)] += v_; \
    (D)[(j)*NG + (i)] -= v_; \
  } while (0)
  /* kinetic energy: d1 = (u - v' p_y - w' p_z, v - phi p_z, w + phi p_y) integrated over the section */
  SYM(Dm, G_U, G_U, m);
  SYM(Dm, G_U, G_V1, -m * cy);
  SYM(Dm, G_U, G_W1, -m * cz);
  SYM(Dm, G_V, G_V, m);
  SYM(Dm, G_V, G_P, -m * cz);
  SYM(Dm, G_V1, G_V1, Jyy);
  SYM(Dm, G_V1, G_W1, Jyz);
  SYM(Dm, G_W, G_W, m);
  SYM(Dm, G_W, G_P, m * cy);
  SYM(Dm, G_W1, G_W1, Jzz);
  SYM(Dm, G_P, G_P, Jyy + Jzz);

  /* structural strain energy ([HD] eq 27) */
  {
    const double kc_v = c, kc_w = s, kn_v = -s, kn_w = c; /* kappa_c, kappa_n in terms of v'', w'' */
    const double EA = p->EA, eA = p->eA;
    SYM(Dk, G_U1, G_U1, EA);
    SYM(Dk, G_U1, G_V2, -EA * eA * kc_v);
    SYM(Dk, G_U1, G_W2, -EA * eA * kc_w);
    SYM(Dk, G_V2, G_V2, (EA * eA * eA + p->EI_lag) * kc_v * kc_v + p->EI_flap * kn_v * kn_v);
    SYM(Dk, G_W2, G_W2, (EA * eA * eA + p->EI_lag) * kc_w * kc_w + p->EI_flap * kn_w * kn_w);
    SYM(Dk, G_V2, G_W2, (EA * eA * eA + p->EI_lag) * kc_v * kc_w + p->EI_flap * kn_v * kn_w);
    SYM(Dk, G_P1, G_P1, p->GJ);

    /* prestress (tension) per Omega^2 ([HD] eq 29): tau [(v'^2 + w'^2)/2 - e_A phi kappa_n + kA2 phi'^2/2] */
    SYM(Dw, G_V1, G_V1, tau);
    SYM(Dw, G_W1, G_W1, tau);
    SYM(Dw, G_P1, G_P1, tau * p->kA2);
    SYM(Dw, G_P, G_V2, -tau * eA * kn_v);
    SYM(Dw, G_P, G_W2, -tau * eA * kn_w);
  }

  /* centrifugal potential per Omega^2 (quadratic part of -1/2 |P R|^2, [HD] rotation sequence) */
  SYM(Dw, G_U, G_U, -m * (1.0 - sp2));
  SYM(Dw, G_U, G_V1, m * cy * (1.0 - sp2));
  SYM(Dw, G_U, G_W, m * cp * sp);
  SYM(Dw, G_U, G_W1, m * cz * (1.0 - sp2));
  SYM(Dw, G_U, G_P, m * cp * cy * sp);
  SYM(Dw, G_V, G_V, -m);
  SYM(Dw, G_V, G_P, m * cz);
  SYM(Dw, G_V1, G_V1, Jyy * sp2);
  SYM(Dw, G_V1, G_W, -m * cp * cy * sp);
  SYM(Dw, G_V1, G_W1, Jyz * sp2);
  SYM(Dw, G_V1, G_P, (Jzz - Jyy) * cp * sp - m * cz * r * (1.0 - sp2));
  SYM(Dw, G_W, G_W, -m * sp2);
  SYM(Dw, G_W, G_W1, -m * cp * cz * sp);
  SYM(Dw, G_W, G_P, -m * cy * sp2);
  SYM(Dw, G_W1, G_W1, Jzz * (2.0 * sp2 - 1.0) - m * cz * sp * cp * r);
  SYM(Dw, G_W1, G_P, -2.0 * Jyz * cp * sp + m * cy * r * (1.0 - sp2));
  SYM(Dw, G_P, G_P, (Jyy - Jzz) * (1.0 - sp2) - m * cp * cz * r * sp);

  /* gyroscopic, per Omega: G = A - A^T from integral d_dot . (n x d) dm */
  SKEW(Dg, G_U, G_V, -2.0 * m * cp);
  SKEW(Dg, G_U, G_P, 2.0 * m * cp * cz);
  SKEW(Dg, G_V, G_V1, -2.0 * m * cp * cy);
  SKEW(Dg, G_V, G_W, -2.0 * m * sp);
  SKEW(Dg, G_V, G_W1, -2.0 * m * cp * cz);
  SKEW(Dg, G_V, G_P, -2.0 * m * cy * sp);
  SKEW(Dg, G_V1, G_P, -2.0 * Jyz * cp);
  SKEW(Dg, G_W, G_P, -2.0 * m * cz * sp);
  SKEW(Dg, G_W1, G_P, -2.0 * Jzz * cp);
#undef SYM
#undef SKEW
}

/* Shape-function rows: B[k * NDOF + dof] = d(generalised quantity k)/d(dof) at xi. */
static void shape_rows(double xi, double L, double *B) {
  const double x2 = xi * xi, x3 = x2 * xi;
  memset(B, 0, sizeof(double) * NG * NDOF);
  /* Hermite cubics: H1 = 1 - 3 xi^2 + 2 xi^3, H2 = L (xi - 2 xi^2 + xi^3), H3 = 3 xi^2 - 2 xi^3, H4 = L (xi^3 - xi^2)
   */
  const double H[4] = {1.0 - 3.0 * x2 + 2.0 * x3, L * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, L * (x3 - x2)};
  const double H1[4] = {(-6.0 * xi + 6.0 * x2) / L, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / L,
                        3.0 * x2 - 2.0 * xi};
  const double H2[4] = {(-6.0 + 12.0 * xi) / (L * L), (-4.0 + 6.0 * xi) / L, (6.0 - 12.0 * xi) / (L * L),
                        (6.0 * xi - 2.0) / L};
  const int vd[4] = {D_V0, D_VS0, D_V1, D_VS1}, wd[4] = {D_W0, D_WS0, D_W1, D_WS1};
  for (int k = 0; k < 4; k++) {
    B[G_V * NDOF + vd[k]] = H[k];
    B[G_V1 * NDOF + vd[k]] = H1[k];
    B[G_V2 * NDOF + vd[k]] = H2[k];
    B[G_W * NDOF + wd[k]] = H[k];
    B[G_W1 * NDOF + wd[k]] = H1[k];
    B[G_W2 * NDOF + wd[k]] = H2[k];
  }
  /* quadratic Lagrange on xi = 0, 1/2, 1 */
  B[G_P * NDOF + D_P0] = (1.0 - xi) * (1.0 - 2.0 * xi);
  B[G_P * NDOF + D_PM] = 4.0 * xi * (1.0 - xi);
  B[G_P * NDOF + D_P1] = xi * (2.0 * xi - 1.0);
  B[G_P1 * NDOF + D_P0] = (4.0 * xi - 3.0) / L;
  B[G_P1 * NDOF + D_PM] = (4.0 - 8.0 * xi) / L;
  B[G_P1 * NDOF + D_P1] = (4.0 * xi - 1.0) / L;
  /* cubic Lagrange on xi = 0, 1/3, 2/3, 1 */
  {
    const double a = xi, b = xi - 1.0 / 3.0, c = xi - 2.0 / 3.0, d = xi - 1.0;
    B[G_U * NDOF + D_U0] = -4.5 * b * c * d;
    B[G_U * NDOF + D_UA] = 13.5 * a * c * d;
    B[G_U * NDOF + D_UB] = -13.5 * a * b * d;
    B[G_U * NDOF + D_U1] = 4.5 * a * b * c;
    B[G_U1 * NDOF + D_U0] = -4.5 * (c * d + b * d + b * c) / L;
    B[G_U1 * NDOF + D_UA] = 13.5 * (c * d + a * d + a * c) / L;
    B[G_U1 * NDOF + D_UB] = -13.5 * (b * d + a * d + a * b) / L;
    B[G_U1 * NDOF + D_U1] = 4.5 * (b * c + a * c + a * b) / L;
  }
}

/* Element DOFs on which each generalised quantity depends (the non-zero columns of its B row). */
static const int q_cols[NG][4] = {
    {D_U0, D_UA, D_UB, D_U1},   {D_U0, D_UA, D_UB, D_U1},                               /* u, u' */
    {D_V0, D_VS0, D_V1, D_VS1}, {D_V0, D_VS0, D_V1, D_VS1}, {D_V0, D_VS0, D_V1, D_VS1}, /* v, v', v'' */
    {D_W0, D_WS0, D_W1, D_WS1}, {D_W0, D_WS0, D_W1, D_WS1}, {D_W0, D_WS0, D_W1, D_WS1}, /* w, w', w'' */
    {D_P0, D_PM, D_P1, -1},     {D_P0, D_PM, D_P1, -1}};                                /* phi, phi' */

/* out += w B^T D B (B: NG x NDOF, D: NG x NG; out row-major ndof x ndof as beam_impl.h says), using the
 * sparsity of B (each row has at most 4 non-zero columns) and of D. */
static void add_btdb(const double *B, const double *D, double w, double *out) {
  for (int k = 0; k < NG; k++)
    for (int l = 0; l < NG; l++) {
      const double d = D[k * NG + l] * w;
      if (d == 0.0) continue;
      for (int ia = 0; ia < 4 && q_cols[k][ia] >= 0; ia++) {
        const int i = q_cols[k][ia];
        const double bi = B[k * NDOF + i] * d;
        for (int ib = 0; ib < 4 && q_cols[l][ib] >= 0; ib++) {
          const int j = q_cols[l][ib];
          out[i * NDOF + j] += bi * B[l * NDOF + j];
        }
      }
    }
}

/* Last guard on a section (the reader validates first). which = "inboard"/"outboard". */
static ab_status check_section(ab_ctx *ctx, const ab_beam_sec *s, const char *which, double r) {
  ab_status st = AB_OK;
  const double v[] = {s->m,     s->EI_flap, s->EI_lag, s->GJ,   s->EA,   s->I_flap, s->I_lag,
                      s->theta, s->theta_I, s->e_cg,   s->e_tc, s->e_sc, s->kA2};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
    AB_CHECK(isfinite(v[i]), AB_E_INPUT, "flt element: %s section at r = %g m has a non-finite property", which, r);
  AB_CHECK(s->m > 0.0, AB_E_INPUT, "flt element: mass must be > 0 [kg/m] at r = %g m, got %g", r, s->m);
  AB_CHECK(s->EI_flap > 0.0, AB_E_INPUT, "flt element: EI_flap must be > 0 [N m^2] at r = %g m, got %g", r, s->EI_flap);
  AB_CHECK(s->EI_lag > 0.0, AB_E_INPUT, "flt element: EI_lag must be > 0 [N m^2] at r = %g m, got %g", r, s->EI_lag);
  AB_CHECK(s->GJ > 0.0, AB_E_INPUT, "flt element: GJ must be > 0 [N m^2] at r = %g m, got %g", r, s->GJ);
  AB_CHECK(s->EA > 0.0, AB_E_INPUT, "flt element: EA must be > 0 [N] at r = %g m, got %g", r, s->EA);
  AB_CHECK(s->I_flap >= 0.0 && s->I_lag >= 0.0, AB_E_INPUT,
           "flt element: I_flap and I_lag must be >= 0 [kg m] at r = %g m, got %g and %g", r, s->I_flap, s->I_lag);
  AB_CHECK(s->kA2 >= 0.0, AB_E_INPUT, "flt element: kA2 must be >= 0 [m^2] at r = %g m, got %g", r, s->kA2);
  {
    /* J - m e_cg^2 c_I c_I^T = (I_lag - m e_cg^2) c_I c_I^T + I_flap n_I n_I^T must be positive semi-definite
     * (J about the elastic axis includes the offset): I_lag >= m e_cg^2, up to round-off. */
    const double me2 = s->m * s->e_cg * s->e_cg;
    AB_CHECK(s->I_lag - me2 >= -64.0 * DBL_EPSILON * (s->I_lag + me2), AB_E_INPUT,
             "flt element: section at r = %g m: I_lag = %g kg m is below m e_cg^2 = %g kg m; I_flap and I_lag are "
             "about the elastic axis and include the centre-of-mass offset",
             r, s->I_lag, me2);
  }
cleanup:
  return st;
}

ab_status ab_beam_elem_flt(ab_ctx *ctx, const ab_beam_elem_in *in, ab_beam_elem_out *out) {
  ab_status st = AB_OK;
  double L, sp, cp;
  int ng;
  ab_beam_quad quad; /* 5 kB */
  AB_CHECK(in && out, AB_E_USAGE, "flt element: NULL argument");
  AB_CHECK(isfinite(in->r0) && isfinite(in->r1) && in->r1 > in->r0, AB_E_INPUT,
           "flt element: node radii must increase, got r0 = %g m, r1 = %g m", in->r0, in->r1);
  AB_CHECK(in->n_gauss >= 2 && in->n_gauss <= FLT_MAX_GAUSS, AB_E_USAGE, "flt element: n_gauss must be 2..%d, got %d",
           FLT_MAX_GAUSS, in->n_gauss);
  AB_CHECK(ab_beam_elem_n_inner_stations(in) < AB_BEAM_QUAD_MAXSUB, AB_E_USAGE,
           "flt element [%g, %g] m holds %d section stations, at most %d: use more elements", in->r0, in->r1,
           ab_beam_elem_n_inner_stations(in), AB_BEAM_QUAD_MAXSUB - 1);
  AB_CHECK(isfinite(in->T1_coef) && in->T1_coef >= 0.0, AB_E_INPUT,
           "flt element: tip tension coefficient T1_coef must be >= 0 [N s^2], got %g", in->T1_coef);
  AB_CHECK(isfinite(in->precone), AB_E_INPUT, "flt element: precone is not finite");
  AB_TRY(check_section(ctx, &in->s0, "inboard", in->r0));
  AB_TRY(check_section(ctx, &in->s1, "outboard", in->r1));

  memset(out, 0, sizeof *out);
  out->ndof = NDOF;
  for (int nd = 0; nd < 2; nd++) {
    const int slots[6] = {AB_BEAM_U, AB_BEAM_V, AB_BEAM_W, AB_BEAM_PHI, AB_BEAM_VS, AB_BEAM_WS};
    const ab_beam_kind kinds[6] = {AB_BEAM_KIND_AXIAL,   AB_BEAM_KIND_LAG, AB_BEAM_KIND_FLAP,
                                   AB_BEAM_KIND_TORSION, AB_BEAM_KIND_LAG, AB_BEAM_KIND_FLAP};
    for (int k = 0; k < 6; k++) {
      out->node[6 * nd + k] = nd;
      out->slot[6 * nd + k] = slots[k];
      out->kind[6 * nd + k] = kinds[k];
    }
  }
  out->node[D_PM] = -1, out->slot[D_PM] = 0, out->kind[D_PM] = AB_BEAM_KIND_TORSION, out->xi[D_PM] = 0.5;
  out->node[D_UA] = -1, out->slot[D_UA] = 1, out->kind[D_UA] = AB_BEAM_KIND_AXIAL, out->xi[D_UA] = 1.0 / 3;
  out->node[D_UB] = -1, out->slot[D_UB] = 2, out->kind[D_UB] = AB_BEAM_KIND_AXIAL, out->xi[D_UB] = 2.0 / 3;

  L = in->r1 - in->r0;
  sp = sin(in->precone);
  cp = cos(in->precone);
  ng = in->n_gauss < FLT_MIN_GAUSS ? FLT_MIN_GAUSS : in->n_gauss;
  {
    ab_beam_quad *qd = &quad;
    (void)ab_beam_quad_setup(in, ng, qd); /* station count checked above */
    for (int g = 0; g < qd->n; g++) {
      const double xi = qd->xi[g], wt = qd->w[g] * L;
      double B[NG * NDOF], Dm[NG * NG], Dk[NG * NG], Dw[NG * NG], Dg[NG * NG];
      flt_pt p;
      /* tau = T1_coef + integral_{x}^{r1} m(s) s ds, exact on the section table */
      double tau = ab_beam_elem_tension(in, in->r0 + L * xi);
      section_at(in, xi, qd->iv[g], &p, NULL);
      coefficients(&p, tau, in->r0 + L * xi, sp, cp, Dm, Dk, Dw, Dg);
      shape_rows(xi, L, B);
      add_btdb(B, Dm, wt, out->M);
      add_btdb(B, Dk, wt, out->Ke);
      add_btdb(B, Dw, wt, out->Kw);
      add_btdb(B, Dg, wt, out->G);
    }
  }
cleanup:
  return st;
}

void ab_beam_elem_flt_interp(const ab_beam_elem_in *in, const double *q, double xi, double out[8]) {
  double B[NG * NDOF], gv[NG];
  const double L = in->r1 - in->r0;
  flt_pt p;
  shape_rows(xi, L, B);
  for (int k = 0; k < NG; k++) {
    double acc = 0.0;
    for (int j = 0; j < NDOF; j++) acc += B[k * NDOF + j] * q[j];
    gv[k] = acc;
  }
  ab_beam_sec sc, ds;
  ab_beam_elem_section(in, xi, -1, &sc, &ds);
  section_at(in, xi, -1, &p, NULL);
  {
    /* reference axis = DOF (shear-centre) axis - a: d = (u + v' a_y + w' a_z, v + phi a_z, w - phi a_y) */
    const double esc = sc.e_sc, desc = ds.e_sc, dth = ds.theta;
    const double dayx = desc * p.ct - esc * p.st * dth, dazx = desc * p.st + esc * p.ct * dth; /* d a / dx */
    out[AB_BEAM_U] = gv[G_U] + gv[G_V1] * p.ay + gv[G_W1] * p.az;
    out[AB_BEAM_V] = gv[G_V] + gv[G_P] * p.az;
    out[AB_BEAM_W] = gv[G_W] - gv[G_P] * p.ay;
    out[AB_BEAM_PHI] = gv[G_P];
    out[AB_BEAM_VS] = gv[G_V1]; /* section rotations (shear-rigid: those of the flexural axis) */
    out[AB_BEAM_WS] = gv[G_W1];
    out[6] = gv[G_V1] + gv[G_P1] * p.az + gv[G_P] * dazx;
    out[7] = gv[G_W1] - gv[G_P1] * p.ay - gv[G_P] * dayx;
  }
}
