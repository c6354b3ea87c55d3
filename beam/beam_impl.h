/* aeroblade beam: private interface between the assembler (beam.c) and the element families
 * (timoshenko.c, flt.c). Not installed, not included outside beam/ (tests may include it).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_BEAM_IMPL_H
#define AB_BEAM_IMPL_H

#include "beam/ab_beam.h"

/* Section properties at one point along the blade, SI, already multiplied by the model's
 * per-direction stiffness factors and mass factor. Linear between the element's end sections. */
typedef struct ab_beam_sec {
  double m;                 /* kg/m */
  double EI_flap, EI_lag;   /* N m^2, principal bending stiffnesses (flap = about the chord line) */
  double GJ, EA;            /* N m^2, N */
  double GA_flap, GA_lag;   /* N; <= 0 means shear-rigid (Euler-Bernoulli limit) */
  double I_flap, I_lag;     /* kg m (per length); torsional inertia = I_flap + I_lag */
  double theta;             /* rad, principal elastic axes angle = structural twist + root pitch */
  double theta_I;           /* rad, principal mass axes angle = inertia twist + root pitch */
  double e_cg, e_tc, e_sc;  /* m, centre of mass / tension centre / shear centre ahead of the elastic axis */
  double kA2;               /* m^2, tension-torsion term T kA2 phi'' */
  /* Fully populated section (a BeamDyn 6x6 import; timoshenko element only): has6 = 1 and the stiffness K6 and the
   * inertia S6, Q6 replace the engineering properties above in the element (those keep the diagonal values for
   * checks and summaries; e_tc, e_sc, kA2 are 0). All in the section frame, i.e. before the rotation by theta:
   * K6 (6x6 row-major, N, N m, N m^2) in the strain order (eps, kappa_v, kappa_w, tau, gamma_v, gamma_w), the
   * axes of v and w being the chord c and normal n of the section; S6 (kg, first mass moment: m (0, y_cg, z_cg))
   * and Q6 (kg m, second mass moment int rho rho^T dm per length, 3x3) about the reference axis, components along
   * (x, c, n). Linear between stations like the rest. */
  int has6; /* 0: engineering properties; 1: 6x6 section; 2: 6x6 section taken shear-rigid (gamma = 0) */
  double K6[36], S6[3], Q6[9];
} ab_beam_sec;

/* The blade's section table as the elements see it: stations at radii r (m from the rotor centre,
 * non-decreasing; two equal radii make a step, the left and right limits of a discontinuity) with the
 * section at each (factors and pitch applied). Properties are linear in r between stations. Owned by
 * the beam (beam.c builds it once from the model's section table). */
typedef struct ab_beam_table {
  int n;                   /* stations, >= 2 */
  const double *r;         /* n radii */
  const ab_beam_sec *sec;  /* n sections */
} ab_beam_table;

typedef struct ab_beam_elem_in {
  double r0, r1;            /* radii of the element's nodes measured along the blade axis from the rotor centre (m) */
  ab_beam_sec s0, s1;       /* sections at r0 and r1 */
  double T1_coef;           /* centrifugal tension at r1 per unit Omega^2 (N s^2): everything outboard of r1,
                               blade and point masses; the element adds its own mass inboard of r1 */
  double precone;           /* rad, blade axis above the rotor plane */
  int n_gauss;              /* Gauss points (>= 2) per sub-interval (see ab_beam_quad) */
  const ab_beam_table *table; /* NULL: sections linear between s0 and s1 (elements built by hand);
                                 else every property is evaluated from the table at the quadrature
                                 points, and s0, s1 are the table's values at r0 and r1 */
} ab_beam_elem_in;

/* Element quadrature on the section table: the element [r0, r1] is split at every table station
 * strictly inside it (farther than 1e-9 L from its ends) into sub-intervals on which the properties
 * are linear, and each sub-interval gets n_gauss Gauss-Legendre points, so kinks and steps of the table
 * are integrated exactly like the smooth parts. Without a table: one sub-interval. */
#define AB_BEAM_QUAD_MAXSUB 32
#define AB_BEAM_GAUSS_MAX 8
#define AB_BEAM_QUAD_MAX (AB_BEAM_QUAD_MAXSUB * AB_BEAM_GAUSS_MAX)
typedef struct ab_beam_quad {
  int n, nsub, nq;                      /* points, sub-intervals, points per sub-interval (point k lies in
                                           sub-interval k / nq) */
  double xi[AB_BEAM_QUAD_MAX];          /* local fraction (x - r0) / L of each point */
  double w[AB_BEAM_QUAD_MAX];           /* weights on [0, 1] (sum 1) */
  int iv[AB_BEAM_QUAD_MAX];             /* table interval of each point (-1 without a table) */
  double sub[AB_BEAM_QUAD_MAXSUB + 1];  /* sub-interval bounds in xi: 0 = sub[0] < ... < sub[nsub] = 1 */
} ab_beam_quad;

/* Gauss-Legendre abscissae and weights on [-1, 1] for 2..8 points (Abramowitz & Stegun table 25.4). */
extern const double ab_beam_gauss_x[AB_BEAM_GAUSS_MAX + 1][AB_BEAM_GAUSS_MAX];
extern const double ab_beam_gauss_w[AB_BEAM_GAUSS_MAX + 1][AB_BEAM_GAUSS_MAX];

/* Number of table stations strictly inside the element (what ab_beam_quad_setup splits at). */
int ab_beam_elem_n_inner_stations(const ab_beam_elem_in *in);
/* Quadrature of the element with nq (2..8) points per sub-interval. Returns 1 when the element holds
 * more than AB_BEAM_QUAD_MAXSUB - 1 stations (the assembler refuses such meshes first), else 0. */
int ab_beam_quad_setup(const ab_beam_elem_in *in, int nq, ab_beam_quad *q);
/* Section at local fraction xi in [0, 1] and its x-derivative (ds may be NULL; per metre), from the table
 * (interval iv, or iv < 0: the interval holding xi, right limit at a step) or linear between s0 and s1.
 * A GA that is <= 0 at either end of the interval is 0 (shear-rigid) on the whole interval. */
void ab_beam_elem_section(const ab_beam_elem_in *in, double xi, int iv, ab_beam_sec *s, ab_beam_sec *ds);
/* Centrifugal tension per Omega^2 at radius x in [r0, r1]: T1_coef + int_x^{r1} m s ds, exact for the
 * piecewise-linear table (or the linear s0, s1 mass). */
double ab_beam_elem_tension(const ab_beam_elem_in *in, double x);
/* Set in->s0, in->s1 from in->table: the values at r0 and r1 seen from inside the element (a step at a
 * node belongs to both sides). No-op without a table. */
void ab_beam_elem_end_sections(ab_beam_elem_in *in);
/* Section at radius r (right limit at a step; the end values continue outside the table). */
void ab_beam_table_eval(const ab_beam_table *t, double r, ab_beam_sec *s);
/* int_a^b m(s) s ds over the table (exact, piecewise linear m; the table's end values continue outside). */
double ab_beam_table_moment1(const ab_beam_table *t, double a, double b);

#define AB_BEAM_ELEM_MAXDOF 16

typedef struct ab_beam_elem_out {
  int ndof;
  int node[AB_BEAM_ELEM_MAXDOF];   /* 0 or 1: DOF of the element's inboard/outboard node; -1: internal DOF */
  int slot[AB_BEAM_ELEM_MAXDOF];   /* node DOFs: AB_BEAM_U..AB_BEAM_WS; internal DOFs: 0, 1, ... (element-local numbering) */
  ab_beam_kind kind[AB_BEAM_ELEM_MAXDOF];
  double xi[AB_BEAM_ELEM_MAXDOF]; /* internal DOFs: their station (r - r0) / L along the element */
  /* row-major ndof x ndof */
  double M[AB_BEAM_ELEM_MAXDOF * AB_BEAM_ELEM_MAXDOF];
  double Ke[AB_BEAM_ELEM_MAXDOF * AB_BEAM_ELEM_MAXDOF];
  double Kw[AB_BEAM_ELEM_MAXDOF * AB_BEAM_ELEM_MAXDOF]; /* coefficient of Omega^2 */
  double G[AB_BEAM_ELEM_MAXDOF * AB_BEAM_ELEM_MAXDOF];  /* coefficient of Omega, skew */
  /* Ke = Gk^T Dk Gk (nk > 0): the element's deformations Gk q (nk x ndof, row-major) and their stiffness Dk
   * (nk x nk), for the factored operator (fem/factored.c); nk = 0: no such form (flt) */
  int nk;
  double Gk[6 * AB_BEAM_ELEM_MAXDOF], Dk[36];
} ab_beam_elem_out;

/* Element families: same signature. Return AB_E_INPUT for non-physical sections (checked by the
 * reader already; this is the last guard). */
ab_status ab_beam_elem_timoshenko(ab_ctx *ctx, const ab_beam_elem_in *in, ab_beam_elem_out *out);
ab_status ab_beam_elem_flt(ab_ctx *ctx, const ab_beam_elem_in *in, ab_beam_elem_out *out);

/* Interpolation inside an element: element DOF vector q (ndof, same order as out) at xi in [0, 1]
 * -> u, v, w, phi, lag rotation, flap rotation, v', w' (8 values). */
void ab_beam_elem_timoshenko_interp(const ab_beam_elem_in *in, const double *q, double xi, double out[8]);
void ab_beam_elem_flt_interp(const ab_beam_elem_in *in, const double *q, double xi, double out[8]);

/* Rigid-section (or point-mass) inertia in the rotating frame, shared by the element families and the
 * point masses (implemented in timoshenko.c). A rigid body of mass m with first moment S (3, kg m) and second
 * moment Q (3x3 row-major, kg m^2: integral of rho rho^T over the body) about a reference point on the
 * blade axis at distance r (m) from the rotor centre, in the blade frame (x along the coned axis); the
 * rotor axis in that frame is (sin precone, 0, cos precone). Generalised coordinates
 * z = (d_x, d_y, d_z, alpha_x, alpha_y, alpha_z): translation of the reference point and small rotation
 * vector. Outputs (6x6 row-major): Ms mass (T = 1/2 z'^T Ms z'), Gs gyroscopic per unit Omega (skew),
 * Ks centrifugal stiffness per Omega^2 (spin softening, propeller moment, offset couplings). Any output
 * may be NULL. The centrifugal tension's geometric stiffness is not included (the element adds it). */
void ab_beam_rigid_inertia(double m, const double S[3], const double Q[9], double r, double precone, double Ms[36],
                           double Gs[36], double Ks[36]);

#endif /* AB_BEAM_IMPL_H */
