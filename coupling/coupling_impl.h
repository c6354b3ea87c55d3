/* aeroblade coupling: private rotor state shared by rotor.c, periodic.c, trim.c, simulate.c.
 * Not included outside coupling/ (tests may include it).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_COUPLING_IMPL_H
#define AB_COUPLING_IMPL_H

#include "coupling/ab_coupling.h"

#define AB_COUPLING_RRE_MAX 12
/* body dofs: the structural ones (x, y, pitch, roll) and the rotor speed */
#define AB_COUPLING_MAX_Z 5
#define AB_COUPLING_DOF_SPEED 4

struct ab_coupling_rotor {
  const ab_input_model *model;
  const ab_modal_reduced *red;
  ab_coupling_opts opts;
  ab_aero_airfoil_set *afset;
  ab_aero_be *be;
  int nb, n, ns, ni, ny; /* blades, modes, stations, inflow states, state size */
  int spr;               /* steps per revolution */
  double Omega, H, R, e, dpsi, dt, rho, area, norm_T;
  double *Minv, *Kt, *Ct; /* n x n: M~^-1, H Ke~ + Omega^2 Komega~, C~ + Omega G~ */
  double *A21, *A22;      /* n x n: -M~^-1 Kt, -M~^-1 Ct (q'' = A21 q + A22 q' + M~^-1 F) */
  double *gq;             /* nb x n: M~^-1 F (aerodynamic and hub forcing) of the last rhs */
  double *Jaq, *Jaqd;     /* n x n: d g / d q, d g / d q' of one blade (aerodynamic stiffness and damping,
                             azimuth average at set-up): the exponential integrators' linear part */
  /* exponential integrators (etd.c): per blade z = [q; q'], m = 2n; N = [g_0 .. g_{nb-1}, inflow x'] (nN entries) */
  int nN;
  double *etd_X, *etd_E, *etd_E2;            /* m x m: h A (work), e^{hA}, e^{hA/2} */
  double *etd_phi;                           /* 4 m x n: phi_k(hA) Bt, k = 1..4 */
  double *etd_F1, *etd_F2, *etd_F3, *etd_P2; /* m x n: ETDRK4 weights; (h/2) phi1(hA/2) Bt */
  /* the dynamic inflow's linear part Jx = d x' / d x (ni x ni, at the set-up point) and its exponential weights
   * (ex_on: PH / PHe; Re V diag(w(h lambda)) V^-1 from its eigenvalues): ex_E, ex_E2, ex_P2, ex_F1..3, ex_W (4) */
  int ex_on;
  double *Jx, *ex_E, *ex_E2, *ex_P2, *ex_F1, *ex_F2, *ex_F3, *ex_W;
  double *etd_EW, *etd_V; /* m x 3m: [e^{hA} W_0 W_1 W_2 W_3]; 3m x nb: its operands (ETD-AB4 step) */
  double *etd_work;       /* ab_coupling_etd_work_size(n) */
  int *etd_ipiv;
  int etd_ok;            /* the weights are those of the current dt, Omega and H */
  double *etd_N[4], *ya; /* ETDRK4 stage forcings (nN) and the first stage state (ny) */
  /* periodic shooting (periodic.c): monodromy of the last Newton solve and its key, work vectors */
  double *jac, *sh_lu, *sh_y0, *sh_f0, *sh_yp, *sh_fp, *sh_best;
  int *sh_ipiv;
  int jac_ok, jac_frac;
  double jac_omega, jac_H, jac_mu;
  int expl_mode;                  /* explicit integrator unstable for this kept mode (0-based), or -1 */
  double expl_per_rev, expl_dpsi; /* its frequency (per rev) and the largest stable dpsi (rad) */
  double *y, *y0, *k1, *k2, *k3, *k4, *yt, *yrev, *ytrim;
  double *fh[4];                /* ABM4 derivative history ring (slot 0 newest) */
  ab_coupling_integrator integ; /* resolved integrator */
  int nh, hcur;                 /* valid history entries; 1 when slot 0 is the derivative at the current state */
  double *rre;                  /* ny x (AB_COUPLING_RRE_MAX + 2) once-per-rev states for the extrapolation */
  double *qdd;                  /* nb x n modal accelerations of the last rhs */
  /* the reduced blade's station shapes packed for the products of the rhs (column-major): Pq (5 ns x n) rows 5k..
   * = (shape_w, shape_v, shape_phi, slope_w, slope_v) of station k, Pqd (2 ns x n) rows 2k.. = (shape_w, shape_v),
   * Pf (n x 3 ns) columns 3k.. = (shape_w, shape_v, shape_phi); kin (5 ns x nb), kind (2 ns x nb) their products with
   * q, q'; ld (3 ns x nb) the section loads times the station width (f_z, f_y, m_x); Fall (n x nb) the generalised
   * forces */
  double *Pq, *Pqd, *Pf, *kin, *kind, *ld, *Fall;
  double *st_fz, *st_fy, *st_mx;      /* nb x ns section loads of the last rhs (N/m, N m/m) */
  double *st_w, *st_v;                /* nb x ns flap / lag deflection of the last rhs (m) */
  double *hubv;                       /* 6 n: mass-weighted shape integrals (hub-motion loads) */
  double ct_aero, cmx_aero, cmy_aero; /* aerodynamic CT, CMx, CMy (inflow conventions) of the last rhs */
  ab_aero_inflow *inflow;             /* NULL with opts.fixed_inflow */
  int inflow_uniform;                 /* uniform momentum: algebraic, updated after each step */
  int inflow_frozen;                  /* 1: the uniform inflow is held at its current value (linear stability models) */
  int nforce;
  double *forcing, *xdot; /* inflow forcing of the last rhs, inflow state derivative */
  ab_aero_inflow_flight ifl;
  ab_aero_be_opts beo;  /* blade-element options (density, tip loss) */
  ab_aero_lookup *hint; /* nb x ns x 2 airfoil lookup caches */
  /* inflow tables at the stations (opts.inflow_cache): forcing component j = sum_k lift_k A[k nf + j] T_j(psi_k),
   * induced inflow = sum_i x_i B[k ni + i] T_i(psi), T = cos(m psi) or sin(m psi) */
  int cache_on, hmax;
  int *fm, *fs, *xm, *xs;
  double *A, *B;
  double hc[AB_COUPLING_MAX_INFLOW + 1], hs[AB_COUPLING_MAX_INFLOW + 1]; /* cos(m psi), sin(m psi) of one blade */
  double tf[AB_COUPLING_MAX_INFLOW], tx[AB_COUPLING_MAX_INFLOW], fblade[AB_COUPLING_MAX_INFLOW];
  ab_coupling_controls ctrl;
  double mu, lambda_free;
  ab_coupling_hub hub;
  int has_hub, aero_on;
  double time, psi;
  /* evaluation cache: 1 when the workspace of the last ab_coupling_rhs (section loads, positions, qdd, ct_aero,
   * cmx_aero, cmy_aero) and k1 = dy/dt hold the evaluation at the current (psi, y) with the current inputs;
   * cleared by every rhs call, set_*, state_set, init and a history reset */
  int eval_ok;
  int hstale; /* AB_COUPLING_INPUT_REFRESH: an input changed since the newest history entry was evaluated */
  /* load-recovery points in modal form (root loads by force summation without a loop over the points):
   * lqP[(3 a + b) n^2 + k + i n] = sum_j dm_j U_a,j[k] U_b,j[i] (a, b = 0 u, 1 v, 2 w), and sum dm, sum dm x,
   * sum dm x^2 */
  double *lqP;
  double lq_m, lq_s1, lq_s2;
  /* rigid-body degrees of freedom under the hub (the model's body block): nz active dofs zdof[] (ab_input_body_dof),
   * states [z; z'] after the inflow states (zoff = 2 n nb + ni); body mass (blades excluded), stiffness, damping per
   * dof, hub height zh; zMt the mass with the blades' rigid-body part (the integrator's linear part). zD (nb x nz x n):
   * M~^-1 times the modal hub forcing of a unit acceleration of each dof, zacc the body accelerations, both of the last
   * rhs. hubx: the hub motion the blades see in the last rhs (prescribed plus body). body_lock: rhs without the
   * body's reaction (the aerodynamic Jacobian about the undeflected rotor). */
  int nz, zoff, zdof[AB_COUPLING_MAX_Z], body_lock;
  double zM[AB_COUPLING_MAX_Z], zK[AB_COUPLING_MAX_Z], zC[AB_COUPLING_MAX_Z], zMt[AB_COUPLING_MAX_Z], zh,
      zacc[AB_COUPLING_MAX_Z];
  /* the rotor speed as a degree of freedom (docs/theory.md "Rotor speed"): with sp_on it is the last body dof
   * (index nz_body, kind AB_COUPLING_DOF_SPEED), its states the azimuth lead over the reference azimuth psi
   * (rad) and the speed change dW (rad/s) over the reference speed Omega, which the linear parts and dt keep;
   * every evaluation sees Wa = Omega + dW. sp_mode: the model's ab_input_speed_dof; sp_I the hub and drive-train
   * inertia (blades excluded); the governor's gains, torque limit and feed-forward torque sp_Qff (its integrator's
   * start); sp_Q the drive torque of the last rhs */
  int nz_body, sp_mode, sp_on;
  double Wa, sp_I, sp_Kp, sp_Ki, sp_Qmax, sp_Qff, sp_Q;
  double sp_Qin;      /* an external shaft torque added to the drive torque (the linear model's input), N m */
  double *zD, *mhubv; /* mhubv (6 n): M~^-1 times the hub-motion shape integrals hubv */
  double *zq;         /* nb x 8 n: the deflection products of root_loads at the state of the last hub-load sum */
  double zaero[AB_COUPLING_MAX_BLADES][6]; /* and the aerodynamic parts of the root loads there */
  ab_coupling_hub hubx;
  int hubx_on;
  /* the body's exponential weights (m = 2 nz): E, E2 (m x m), P2, F1..F3 (m x nz), W (4 m x nz) */
  double *bz_E, *bz_E2, *bz_P2, *bz_F1, *bz_F2, *bz_F3, *bz_W, *bz_work;
  int *bz_ipiv;
  /* per-blade lag dampers: damper_off[b] = 1 when blade b's damper is inoperative; blades_differ = 1 then (the
   * blades are not identical: no 1/Nb-revolution symmetry, no multiblade eigen-analysis) */
  int damper_off[AB_COUPLING_MAX_BLADES], blades_differ;
  /* the smallest modal displacement the convergence measures and difference steps resolve: a tip deflection of
   * 1e-9 R (a rotor at rest, e.g. without aerodynamics, has a periodic state of round-off size) */
  double q_floor;
};

/* Matrix exponential E = e^A of the m x m column-major A (overwritten), [13/13] Pade with scaling and squaring;
 * work of ab_coupling_expm_work_size(m) doubles, ipiv m entries. Returns non-zero on failure (non-finite). */
size_t ab_coupling_expm_work_size(int m);
int ab_coupling_expm(int m, double *A, double *E, double *work, int *ipiv);
/* Doubles of r->etd_work for n modes; build the ETD-AB4 / ETDRK4 weights of r (dt, A21, A22) and of the body states
 * (when r->nz > 0); non-zero on failure. */
size_t ab_coupling_etd_work_size(int n);
/* Doubles of r->bz_work for nz body dofs. */
size_t ab_coupling_etd_body_work_size(int nz);
int ab_coupling_etd_build(ab_coupling_rotor *r);
/* The inflow's exponential weights from Jx (r->ex_on set); non-zero on failure (a defective Jx). */
int ab_coupling_etd_inflow_build(ab_coupling_rotor *r);

/* Time step dt (s) instead of the model's dpsi / Omega: the azimuth step becomes Omega dt, the multistep history
 * restarts and the integrator's weights are rebuilt (no allocation; the aerodynamic part is kept). The revolution
 * functions (rev, periodic, simulate) need a step that divides the revolution: AB_E_USAGE there otherwise.
 * AB_E_USAGE for dt <= 0 or beyond 45 deg of azimuth. */
ab_status ab_coupling_rotor_set_step(ab_ctx *ctx, ab_coupling_rotor *r, double dt);

/* 1 for the hover of an axisymmetric rotor (identical blades, mu = 0, no free-stream inflow, no cyclic, no prescribed
 * hub motion): the rotating blades see steady conditions (periodic.c's equilibrium, stability.c's eigen method). */
int ab_coupling_axisym_hover(const ab_coupling_rotor *r);

/* Multiblade coordinates (stability.c): T (ny x ny, column-major) with rotating state z = T(psi) zhat, zhat = [per
 * group (collective, cyclic cos / sin pairs, differential): qhat, qhat'; inflow, body], and Td = dT/dt (Omega d/dpsi).
 */
void ab_coupling_mbc_matrices(const ab_coupling_rotor *r, double psi, double *T, double *Td);
/* 1 when the body looks the same from every azimuth: x with y and pitch with roll, of equal properties (no body: 1);
 * with the hover of an axisymmetric rotor, the multiblade system is then constant (stability.c's eigen method, the
 * linear model's single azimuth). */
int ab_coupling_body_isotropic(const ab_coupling_rotor *r);
/* Label of kept blade mode i ("1F", "2L", "1T": its dominant tip deflection, numbered by frequency). */
void ab_coupling_blade_label(const ab_coupling_rotor *r, int i, char *out, size_t len);

/* Difference steps of the states of y0: fd times each state's scale (displacements, rates, then the inflow, body and
 * speed states on the largest of them, at least 1e-4), into d (ny). */
void ab_coupling_fd_steps(const ab_coupling_rotor *r, const double *y0, double fd, double *d);

/* Forget the multistep history and the evaluation cache (after a change of state; ab_coupling_rotor_restart). */
void ab_coupling_rotor_history_reset(ab_coupling_rotor *r);
/* dy/dt at blade-0 azimuth psi (rad) and state y (stores the section loads of this evaluation). */
ab_status ab_coupling_rhs(ab_ctx *ctx, ab_coupling_rotor *r, double psi, const double *y, double *dydt);
/* Steady inflow state of the loads (CT, CMx, CMy) into x (ni entries). */
ab_status ab_coupling_inflow_steady(ab_ctx *ctx, ab_coupling_rotor *r, double ct, double cmx, double cmy, double *x);

#endif
