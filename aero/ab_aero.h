/* aeroblade aero: airfoil coefficients over the tables input/ reads, blade-element section loads,
 * inflow models (uniform momentum, Peters-HaQuang, Peters-He), ground effect.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Nondimensionalisation, signs and frames: aero/README.md (written once, used everywhere).
 * Depends on core/ and input/ only; never on fem/, beam/ or modal/.
 */
#ifndef AB_AERO_H
#define AB_AERO_H

#include "core/ab_core.h"
#include "input/ab_input.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ==== AIRFOILS AND BLADE ELEMENT (section owned by the airfoil/blade-element work) ============== */

/* Frames, signs and units: aero/README.md. Rotating blade frame x radial out, y toward the leading
 * edge, z up; hub frame X aft (psi = 0 over the tail), Y starboard, Z up; Omega > 0 counter-clockwise
 * seen from above; inflow ratios positive down through the disk, on the tip speed Omega R.
 * Velocities and loads SI (m/s, N/m, N m/m); angles rad. */

/* ---- Airfoil coefficients (function table: C81 table or the analytic model) ------------------- */

/* Section coefficients: lift, drag, pitching moment about the quarter chord (nose-up positive). */
typedef struct ab_aero_coeffs {
  double cl, cd, cm;
  int clamped; /* 1 when alpha or Mach lay outside the table and was held at its edge */
} ab_aero_coeffs;

/* Analytic coefficient model, seed 004 eqs 23-25 (alpha in rad, no Mach dependence):
 *   CL = cl0 + cl_alpha a,  CD = cd0 + cd1 a + cd2 a^2,  CM = cm0 + cm1 a + cm2 a^2 + cm3 a^3,
 * a = alpha in [-90, 90) deg; in reverse flow a = alpha -+ 180 deg, the angle to the reversed chord (small-angle
 * thin-airfoil behaviour, a flat plate's lift repeating every 180 deg).
 * (The model file's `aero.linear` gives cl_alpha, cl0, cd0, cd1, cd2, cm0; cm1..cm3 default 0.) */
typedef struct ab_aero_linear {
  double cl_alpha, cl0;
  double cd0, cd1, cd2;
  double cm0, cm1, cm2, cm3;
} ab_aero_linear;

/* Bracketing-index cache for one evaluation point (one blade station): zero-initialise, keep it
 * between calls. Owned by the caller, so airfoil objects stay read-only and shareable. */
typedef struct ab_aero_lookup {
  int ia[3], im[3]; /* alpha / Mach interval last used for CL, CD, CM */
} ab_aero_lookup;

typedef struct ab_aero_airfoil ab_aero_airfoil;

/* C81 table airfoil. Borrows `table` (it must outlive the airfoil). */
ab_status ab_aero_airfoil_create_c81(ab_ctx *ctx, const ab_input_c81 *table, ab_aero_airfoil **af);
/* Analytic airfoil (seed 004 eqs 23-25). `name` may be NULL ("linear"). */
ab_status ab_aero_airfoil_create_linear(ab_ctx *ctx, const ab_aero_linear *coef, const char *name,
                                        ab_aero_airfoil **af);
void ab_aero_airfoil_destroy(ab_aero_airfoil **af);
const char *ab_aero_airfoil_name(const ab_aero_airfoil *af);

/* Coefficients at angle of attack alpha (rad, any value) and Mach number mach (>= 0).
 * C81: bilinear in (alpha, Mach). alpha is used as given when inside the table's alpha range, else
 * wrapped to [-pi, pi); a value still outside the table (or a Mach outside its Mach range) is held at
 * the edge and out->clamped is set. `hint` may be NULL (no cache). Analytic model: eqs 23-25 at the
 * wrapped alpha, never clamped. AB_E_NUMERIC for non-finite alpha or Mach. No allocation. */
ab_status ab_aero_airfoil_eval(ab_ctx *ctx, const ab_aero_airfoil *af, double alpha, double mach,
                               ab_aero_lookup *hint, ab_aero_coeffs *out);

/* Lift-curve slope near zero lift at M = 0 (for the Lock number, docs/cli.md):
 * zero-lift angle alpha0 = first CL sign change of the M = 0 column nearest alpha = 0 within
 * +-alpha_search, a = (CL(alpha0 + h) - CL(alpha0 - h)) / (2 h), h = half_window. */
typedef struct ab_aero_slope_opts {
  double half_window;  /* rad, default 2 deg */
  double alpha_search; /* rad, default 15 deg */
} ab_aero_slope_opts;
void ab_aero_slope_opts_default(ab_aero_slope_opts *o);
/* a: 1/rad; alpha0: rad (may be NULL). AB_E_INPUT when CL has no zero within the search range. */
ab_status ab_aero_airfoil_lift_slope(ab_ctx *ctx, const ab_aero_airfoil *af, const ab_aero_slope_opts *opts,
                                     double *a, double *alpha0);

/* Spanwise blending between two airfoils: C = (1 - w) C_in + w C_out (linear in r between stations). */
typedef struct ab_aero_blend {
  const ab_aero_airfoil *in, *out; /* out may equal in (then w is irrelevant) */
  double w;                        /* 0..1 */
} ab_aero_blend;
/* hint: two caches (one per airfoil), may be NULL. clamped is the OR of both. */
ab_status ab_aero_blend_eval(ab_ctx *ctx, const ab_aero_blend *b, double alpha, double mach, ab_aero_lookup hint[2],
                             ab_aero_coeffs *out);

/* Airfoil set of a model's aero block: one airfoil per `aero.airfoils` entry (its C81 table read with
 * ab_input_c81_read, or the in-memory table aero.tables[i] when given: no file is read, the table must outlive
 * the set), or the single analytic airfoil of `aero.linear`. Each section station names an
 * airfoil; an unknown name is AB_E_INPUT at that row of the sections table. */
typedef struct ab_aero_airfoil_set ab_aero_airfoil_set;
ab_status ab_aero_airfoil_set_create(ab_ctx *ctx, const ab_input_model *model, ab_aero_airfoil_set **set);
void ab_aero_airfoil_set_destroy(ab_aero_airfoil_set **set);
int ab_aero_airfoil_set_count(const ab_aero_airfoil_set *set);
const ab_aero_airfoil *ab_aero_airfoil_set_get(const ab_aero_airfoil_set *set, int i);
/* Blend at radius r (m): linear in r between the two section stations bracketing r (held at the
 * first/last station outside them). */
void ab_aero_airfoil_set_blend(const ab_aero_airfoil_set *set, double r, ab_aero_blend *out);
/* Lift-curve slope (1/rad) of the blend at radius r (m): (1 - w) a_in + w a_out (for the Lock number
 * use r = 0.75 R). opts may be NULL (defaults). */
ab_status ab_aero_airfoil_set_lift_slope(ab_ctx *ctx, const ab_aero_airfoil_set *set, double r,
                                         const ab_aero_slope_opts *opts, double *a);

/* Lock number and solidity of a model's rotor (docs/cli.md "Conventions"). */
typedef struct ab_aero_lock_number {
  int have;          /* 0: the model has no aero block or no chord column (nothing below computed) */
  double chord_ref;  /* m, thrust-weighted chord c_ref = int c r^2 dr / int r^2 dr over the blade (c linear in r) */
  double lift_slope; /* 1/rad, a: ab_aero_airfoil_set_lift_slope at 0.75 R (default options) */
  double solidity;   /* sigma = Nb c_ref / (pi R) */
  double lock;       /* gamma = rho a c_ref R^4 / I_beta (rho: operating.density) */
} ab_aero_lock_number;
/* For the blade's flap inertia about the root I_beta [kg m^2] (ab_beam_summary). Opens the model's airfoils
 * (ab_aero_airfoil_set_create) unless aero.linear gives the slope; its statuses. */
ab_status ab_aero_lock_number_eval(ab_ctx *ctx, const ab_input_model *m, double I_beta, ab_aero_lock_number *out);

/* ---- Blade element (seed 004 eqs 26-28) ---------------------------------------------------------- */

/* Rotor operating state seen by every section. */
typedef struct ab_aero_flight {
  double omega;       /* rad/s, rotor speed (> 0, counter-clockwise from above) */
  double radius;      /* m, R */
  double mu;          /* advance ratio: in-plane free stream / (Omega R), flowing from psi = 180 to psi = 0 */
  double lambda_free; /* free-stream inflow ratio through the disk (+ down): mu tan(shaft tilt) + climb / (Omega R) */
  double hub_rate[3]; /* rad/s, hub angular velocity in the hub frame (X aft, Y starboard, Z up) */
  double hub_vel[3];  /* m/s, hub velocity perturbation in the hub frame (moves the section with it) */
} ab_aero_flight;

/* Flight state from rotor speed (rad/s), radius (m), advance ratio and shaft tilt (rad, nose-down
 * positive, docs/input-format.md `operating.shaft_tilt`): lambda_free = mu tan(shaft_tilt); rates zero. */
void ab_aero_flight_init(ab_aero_flight *fl, double omega, double radius, double mu, double shaft_tilt);
/* Free-stream inflow ratio through the disk (+ down) of level flight at advance ratio mu with the shaft tilted
 * shaft_tilt (rad, nose-down positive): mu tan(shaft_tilt). */
double ab_aero_flight_lambda_free(double mu, double shaft_tilt);

/* Motion of one section (elastic blade and induced inflow). */
typedef struct ab_aero_motion {
  double lambda_i;       /* induced inflow ratio at the section (+ down, on Omega R) */
  double w_dot, v_dot;   /* m/s, flap (z, up) and lag (y, lead) velocities */
  double w_slope;        /* dw/dr (-) */
  double v_slope;        /* dv/dr (-) */
  double phi;            /* rad, elastic twist (nose-up) */
} ab_aero_motion;

/* Section velocities of the air relative to the section, blade frame:
 *   UT  tangential, positive when the air meets the leading edge (U_T = Omega r + mu Omega R sin psi + ...)
 *   UP  perpendicular, positive down through the disk (U_P = lambda Omega R + w_dot + U_R w' + ...)
 *   UR  radial, positive outward (U_R = mu Omega R cos psi + ...) */
typedef struct ab_aero_velocity {
  double UT, UP, UR;
} ab_aero_velocity;

/* Velocities at radius r (m) and azimuth psi (rad); m may be NULL (rigid, no induced inflow). */
void ab_aero_section_velocity(const ab_aero_flight *fl, double r, double psi, const ab_aero_motion *m,
                              ab_aero_velocity *vel);
/* The same with c = cos(psi), s = sin(psi) given (a rotor loop computes them once per blade and step). */
void ab_aero_section_velocity_cs(const ab_aero_flight *fl, double r, double c, double s, const ab_aero_motion *m,
                                 ab_aero_velocity *vel);

typedef enum ab_aero_tip_loss {
  AB_AERO_TIP_LOSS_NONE = 0,
  AB_AERO_TIP_LOSS_B = 1,      /* no lift outboard of r = B R */
  AB_AERO_TIP_LOSS_PRANDTL = 2 /* lift times F = (2/pi) acos(exp(-(Nb/2)(1 - r/R)/((r/R) |phi|))) */
} ab_aero_tip_loss;

typedef struct ab_aero_be_opts {
  double density;      /* kg/m^3 (default 1.225) */
  double sound_speed;  /* m/s (default 340.3) */
  ab_aero_tip_loss tip_loss; /* default none */
  double tip_B;        /* B factor (default 0.97, used with AB_AERO_TIP_LOSS_B) */
  int n_blades;        /* for Prandtl (default 4) */
  double radius;       /* m, for the tip loss (0 = take it from the flight state) */
  double phi_min;      /* rad, Prandtl: |inflow angle| below which F = 1 (default 1e-6) */
} ab_aero_be_opts;
void ab_aero_be_opts_default(ab_aero_be_opts *o);
/* Options from a model: density and sound speed from `operating`, tip loss from `aero`, blades and radius from `rotor`. */
void ab_aero_be_opts_from_model(const ab_input_model *model, ab_aero_be_opts *o);

/* One blade-element section (geometry at its radius). */
typedef struct ab_aero_section {
  double r;         /* m from the rotor centre */
  double chord;     /* m */
  double ac_offset; /* m, aerodynamic centre ahead of the elastic axis */
  double twist;     /* rad, built-in twist (nose-up), added to the control pitch */
  ab_aero_blend airfoil;
} ab_aero_section;

/* Section loads per unit span. */
typedef struct ab_aero_section_loads {
  double U;            /* m/s, sqrt(UT^2 + UP^2) */
  double phi;          /* rad, inflow angle atan2(UP, UT) (reverse flow: |phi| > pi/2) */
  double alpha;        /* rad, angle of attack theta - phi wrapped to [-pi, pi) */
  double mach;         /* U / sound speed */
  double cl, cd, cm;
  double lift, drag;   /* N/m, eqs 26-27 (lift after tip loss) */
  double moment;       /* N m/m, eq 28 about the aerodynamic centre, nose-up */
  double f_z;          /* N/m, flap force (z up)  = (L UT - D UP) / U */
  double f_y;          /* N/m, lag force (y toward the leading edge) = -(L UP + D UT) / U */
  double m_x;          /* N m/m, torsion about the elastic axis (nose-up) = M_ac + ac_offset f_z */
  double tip_factor;   /* lift factor applied (1 = none) */
  int clamped;         /* table edge held */
  int reverse;         /* UT < 0 */
} ab_aero_section_loads;

/* Loads of one section at total geometric pitch theta (rad: control + twist + elastic twist).
 * No division by U (loads vanish smoothly as U -> 0); reverse flow goes through the table's
 * +-180 deg range. hint: two caches (see ab_aero_blend_eval), may be NULL. No allocation. */
ab_status ab_aero_section_loads_eval(ab_ctx *ctx, const ab_aero_be_opts *opts, const ab_aero_section *sec,
                                     const ab_aero_velocity *vel, double theta, ab_aero_lookup hint[2],
                                     ab_aero_section_loads *out);

/* Blade-element workspace of a rotor: the aero stations of a model (aero.stations, default 20, at the
 * midpoints of equal annuli from the root offset to the tip), chord / ac_offset / twist interpolated
 * from the sections table, the airfoil blend at each station, and one lookup cache per blade and
 * station. Created once; ab_aero_be_eval never allocates. Borrows `set` (must outlive it). */
typedef struct ab_aero_be ab_aero_be;
ab_status ab_aero_be_create(ab_ctx *ctx, const ab_input_model *model, const ab_aero_airfoil_set *set,
                            const ab_aero_be_opts *opts, ab_aero_be **be);
void ab_aero_be_destroy(ab_aero_be **be);
int ab_aero_be_station_count(const ab_aero_be *be);
int ab_aero_be_blade_count(const ab_aero_be *be);
const ab_aero_section *ab_aero_be_station(const ab_aero_be *be, int k);
double ab_aero_be_station_width(const ab_aero_be *be, int k); /* m, annulus width dr */
/* Loads at station k of blade b (0-based) at azimuth psi (rad) with root control pitch theta_control
 * (rad: collective + cyclic at this azimuth). Twist and m->phi are added. AB_E_USAGE on a bad index. */
ab_status ab_aero_be_eval(ab_ctx *ctx, ab_aero_be *be, int b, int k, const ab_aero_flight *fl, double psi,
                          double theta_control, const ab_aero_motion *m, ab_aero_section_loads *out);

/* ==== END AIRFOILS AND BLADE ELEMENT ============================================================= */

/* ==== INFLOW MODELS (section owned by the inflow work) ============================================ */

/* Inflow models behind one interface (a function table; implementations: uniform momentum,
 * Peters-HaQuang 3-state, Peters-He finite-state). Conventions (aero/README.md, "Inflow"):
 *  - inflow ratios on the tip speed Omega R, positive DOWN through the disk; time is Omega t
 *    (derivatives are d/d(Omega t), i.e. per radian of azimuth);
 *  - r = radius / R in [0, 1]; psi = azimuth, 0 over the tail, increasing with rotation (hub frame
 *    X aft, Y starboard, Z up), the wake skewed toward psi = 0;
 *  - loads: CT = T / (rho pi R^2 (Omega R)^2); CMx = (1/pi) sum_blades int l r sin(psi) dr (roll, about
 *    hub X, starboard side up positive); CMy = -(1/pi) sum int l r cos(psi) dr (pitch, about hub Y,
 *    nose up positive); section lift l = L' / (rho Omega^2 R^3) (L' in N/m, normal to the disk, up);
 *  - chi: wake skew angle from the disk normal, chi = atan(mu / lambda), lambda = lambda_f + lambda_m.
 * State vectors:
 *  - uniform:        1 state  {lambda_0} (algebraic: call ab_aero_inflow_steady each step; deriv = 0);
 *  - peters-haquang: 3 states {lambda_0, lambda_s, lambda_c}, lambda = l0 + r (ls sin psi + lc cos psi);
 *  - peters-he:      cosine states (m, n), m = 0..M, n = m+1, m+3, .. <= nmax, ordered by m then n
 *                    (tests/reference/inflow/petershe_matrices.txt), then the sine states (m >= 1) in the
 *                    same order; lambda = sum phi_n^m(r) (alpha cos m psi + beta sin m psi).
 * Forcing vectors: {CT, CMx, CMy} for uniform and peters-haquang; the pressure coefficients tau_n^m
 * (one per state, same order) for peters-he. */

typedef enum ab_aero_inflow_kind {
  AB_AERO_INFLOW_UNIFORM = 0,        /* values equal ab_input_inflow_model */
  AB_AERO_INFLOW_PETERS_HAQUANG = 1,
  AB_AERO_INFLOW_PETERS_HE = 2
} ab_aero_inflow_kind;

typedef struct ab_aero_inflow_opts {
  ab_aero_inflow_kind model;
  int harmonics;        /* peters-he: highest harmonic M >= 0 (default 4) */
  int polynomials;      /* peters-he: radial functions wanted in harmonic 0 (0 = from M); the highest
                         * radial index is nmax = max(M + 1, 2 polynomials - 1) */
  double ground_height; /* hub height above the ground / R; 0 = out of ground effect */
  double tol;           /* steady solve: converged when the inflow update is <= tol (default 1e-14) */
  int max_iter;         /* steady solve iteration limit (default 100) */
  double skew_tol;      /* rad: deriv rebuilds the skew-dependent matrices when chi moved by more than
                         * this since the last build (default 1e-3 rad); steady always uses the exact chi */
} ab_aero_inflow_opts;

/* Flight condition seen by the disk. */
typedef struct ab_aero_inflow_flight {
  double mu;       /* in-plane free stream / (Omega R), >= 0 (wind from psi = 180 toward psi = 0) */
  double lambda_f; /* free stream through the disk / (Omega R), positive down: mu tan(alpha_disk) with
                    * alpha_disk positive when the flow crosses the disk downward */
} ab_aero_inflow_flight;

/* Summary of an inflow state (steady solve or any state). */
typedef struct ab_aero_inflow_result {
  double lambda_0, lambda_s, lambda_c; /* uniform part and first-harmonic linear moments: for any model
                                        * lambda_c = (4/pi) int int lambda r^2 cos psi dr dpsi (and sin) ;
                                        * peters-he lambda_0 = its mass-flow (momentum) inflow lambda_m =
                                        * (2/sqrt 3) [L(chi)^-1 alpha]_(0,1) (aero/README.md, Inflow) */
  double lambda_mean;                  /* disk average (1/pi) int int lambda r dr dpsi */
  double lambda_m;                     /* momentum (mass-flow) induced inflow used in V_T, V */
  double lambda_total;                 /* lambda_f + lambda_m / k_G (out-of-ground equivalent) */
  double chi;                          /* wake skew angle from the disk normal, rad */
  double v_t, v_mass;                  /* mass-flow parameters V_T and V (seed 004 eqs 15-16) */
  double k_ground;                     /* Hayden ground-effect factor applied (1 out of ground effect) */
  int iterations;                      /* steady solve iterations */
  double lambda_01;                    /* peters-he: the (0,1) term phi_1^0 alpha_1^0 = sqrt(3) alpha_1^0 of the
                                        * inflow field (others: lambda_0) */
} ab_aero_inflow_result;

typedef struct ab_aero_inflow ab_aero_inflow;

void ab_aero_inflow_opts_default(ab_aero_inflow_opts *o);
/* Options from a model's aero block (inflow model, harmonics, polynomials, ground height). */
ab_status ab_aero_inflow_opts_from_input(ab_ctx *ctx, const ab_input_aero *aero, ab_aero_inflow_opts *o);
/* Build the model: state layout, shape functions, Gamma and apparent-mass matrices, workspaces (all
 * allocation happens here). AB_E_INPUT for bad options (negative harmonics, ground height < 0, ...). */
ab_status ab_aero_inflow_create(ab_ctx *ctx, const ab_aero_inflow_opts *opts, ab_aero_inflow **out);
void ab_aero_inflow_destroy(ab_aero_inflow **f);

ab_aero_inflow_kind ab_aero_inflow_kind_get(const ab_aero_inflow *f);
const char *ab_aero_inflow_name(const ab_aero_inflow *f); /* "uniform", "peters-haquang", "peters-he" */
int ab_aero_inflow_nstates(const ab_aero_inflow *f);
int ab_aero_inflow_nforcing(const ab_aero_inflow *f);
/* Peters-he state i: harmonic m, radial index n, is_sin (0 cosine). 3-state: (0,1,0), (1,2,1), (1,2,0). */
ab_status ab_aero_inflow_state_label(ab_ctx *ctx, const ab_aero_inflow *f, int i, int *m, int *n, int *is_sin);

/* Hayden's ground-effect factor k_G = lambda_IGE / lambda_OGE at equal thrust (seed 000 eq 8),
 * k_G = 1 / (0.9926 + 0.03794 (2 / h)^2), h = hub height / R, limited to <= 1 (out-of-ground value
 * where the fit exceeds it, h > 4.53); h = 0 means out of ground effect (1). */
double ab_aero_inflow_ground_factor(double h);

/* Forcing accumulation for the coupling loop (no allocation): zero, then add every blade station:
 * r = radius / R, psi azimuth (rad), dr = station width / R (quadrature weight), lift = section lift
 * per unit span / (rho Omega^2 R^3), positive up. Sums over blades (do not divide by the blade count). */
void ab_aero_inflow_forcing_zero(const ab_aero_inflow *f, double *forcing);
void ab_aero_inflow_forcing_add(const ab_aero_inflow *f, double r, double psi, double dr, double lift,
                                double *forcing);
/* Forcing of a disk loading with uniform pressure CT plus a pressure linear in r for the moments,
 * p = CT + 4 r (CMx sin psi - CMy cos psi) (closed-form quadrature of the shape functions). */
void ab_aero_inflow_forcing_loads(const ab_aero_inflow *f, double ct, double cmx, double cmy, double *forcing);

/* State derivative dx/d(Omega t) for the state x under the forcing (ab_aero_inflow_forcing_*):
 * peters-haquang M x' + V L(chi)^-1 x = k_G F (seed 004 eq 22); peters-he K a' + V L(chi)^-1 a = k_G tau / 2
 * (Peters & He 1991, seed 001 eq 4). No allocation; rebuilds L only when chi moved by > skew_tol.
 * AB_E_NUMERIC if the state is not finite or L is singular; peters-he: AB_E_NO_CONVERGENCE when the
 * mass-flow inflow / wake skew fixed point needs more than max_iter rebuilds of L. */
ab_status ab_aero_inflow_deriv(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                               const double *forcing, double *xdot);
/* Steady state under a forcing: x (nstates) and a summary (res may be NULL). The mass flow is solved
 * nonlinearly (Newton on the momentum inflow). AB_E_INPUT for mu < 0 or CT < 0 (momentum theory),
 * AB_E_NO_CONVERGENCE when the iteration limit is reached. */
ab_status ab_aero_inflow_steady(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl,
                                const double *forcing, double *x, ab_aero_inflow_result *res);
/* Same from the loads (CT, CMx, CMy) through ab_aero_inflow_forcing_loads (workspace, no allocation). */
ab_status ab_aero_inflow_steady_loads(ab_ctx *ctx, ab_aero_inflow *f, const ab_aero_inflow_flight *fl, double ct,
                                      double cmx, double cmy, double *x, ab_aero_inflow_result *res);
/* Induced inflow at (r, psi), positive down. */
double ab_aero_inflow_eval(const ab_aero_inflow *f, const double *x, double r, double psi);
/* Summary of any state (lambda_0, _s, _c, _mean, mass flow, chi) at a flight condition. */
void ab_aero_inflow_summary(const ab_aero_inflow *f, const ab_aero_inflow_flight *fl, const double *x,
                            ab_aero_inflow_result *res);

/* Work statistics (named fields): state derivatives evaluated and skew-matrix rebuilds (L(chi) and its
 * inverse; the cache is refreshed only when chi moved by more than skew_tol). */
typedef struct ab_aero_inflow_stats {
  long derivs;
  long rebuilds;
} ab_aero_inflow_stats;
void ab_aero_inflow_stats_get(const ab_aero_inflow *f, ab_aero_inflow_stats *stats);

/* Model matrices at skew chi (for checks and exports): mass = apparent-mass diagonal (nstates),
 * gain = L(chi) (nstates x nstates, row-major). 3-state: M and L of seed 004 eq 19 (states l0, ls, lc);
 * peters-he: K = (2/pi) H and [L^c 0; 0 L^s]. Uniform: M = 0, L = 1/2. */
ab_status ab_aero_inflow_matrices(ab_ctx *ctx, const ab_aero_inflow *f, double chi, double *mass, double *gain);
/* Peters-he Gamma matrix over the cosine states (ncos x ncos, row-major); *ncos receives its size. */
ab_status ab_aero_inflow_gamma(ab_ctx *ctx, const ab_aero_inflow *f, double *gamma, int *ncos);
/* Peters-he radial shape function phi_n^m(r) (normalised, Peters & He 1991), any m < n, n - m odd. */
double ab_aero_inflow_shape(int m, int n, double r);

/* ==== END INFLOW MODELS ========================================================================== */

#ifdef __cplusplus
}
#endif
#endif /* AB_AERO_H */
