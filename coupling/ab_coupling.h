/* aeroblade coupling: the modal-reduced aeroelastic rotor loop — time simulation, periodic steady
 * state, trim, hub loads, H-study response.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Equations per blade k at azimuth psi_k = psi + 2 pi k / Nb (coupling/README.md, docs/theory.md):
 *     M~ q'' + (C~ + Omega G~) q' + (H Ke~ + Omega^2 Komega~) q = U^T F_aero + U^T F_hub
 * with the reduced blade of modal/ (ab_modal_reduced), blade-element loads of aero/ at the reduced
 * model's stations (elastic motion from the mode shapes), inflow states, and optional prescribed hub
 * motion (angular rates and accelerations, linear accelerations: inertial loads; rates and velocities:
 * section velocities). Fixed azimuth step dpsi, classical fourth-order Runge-Kutta (or Adams-Bashforth-Moulton 4)
 * in time t = psi / Omega.
 *
 * Frames: rotating blade frame x out, y lead, z up; hub frame X aft (psi = 0 over the tail), Y starboard,
 * Z up; rotor turning about +Z. Root loads are the loads the blade exerts on the hub at the root point
 * (x = root offset): force = sum of aero and d'Alembert inertial forces over the blade, moment about the
 * root point (force summation). Hub loads (about the rotor centre): the sum over blades, in the hub
 * frame ("fixed") and in the frame rotating with blade 0 ("rotating"). Thrust = hub Z force,
 * torque Q = -hub Z moment (shaft torque that drives the rotor), CT, CQ, CP = CQ on disk area and tip speed.
 *
 * No allocation after create: step / get / periodic work in workspaces made once.
 */
#ifndef AB_COUPLING_H
#define AB_COUPLING_H

#include "aero/ab_aero.h"
#include "core/ab_core.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AB_COUPLING_MAX_BLADES 16
#define AB_COUPLING_MAX_INFLOW 128

/* Time integrators.
 *   ETD     (default, also what AUTO means) exponential Adams-Bashforth of order 4: per blade the linear structural
 *           system (modal mass, stiffness, damping and Coriolis at the current Omega and H, with the blade's
 *           azimuth-averaged aerodynamic stiffness and damping) is propagated exactly by
 *           its matrix exponential, the aerodynamic and hub forcing by the cubic through its last four values;
 *           one evaluation per step, stable for every kept mode whatever its frequency (coupling/README.md,
 *           docs/theory.md). The dynamic inflow's linear part is propagated exponentially the same way. History
 *           started by ETDRK4 steps.
 *   ETDRK4  the exponential Runge-Kutta scheme of Cox & Matthews (J. Comput. Phys. 176, 2002): order 4, one-step,
 *           4 evaluations per step; the starter of ETD and the map of the periodic shooting.
 *   RK4     classical Runge-Kutta (4 evaluations per step), ABM4 the Adams-Bashforth-Moulton predictor-corrector
 *           (PECE, 2 evaluations, RK4 starter). Explicit: stable only while every eigenvalue s of the linear modal
 *           system has h s in the method's stability region; create, set_omega and set_H check it and refuse
 *           (AB_E_USAGE naming the mode, its per-rev frequency and the largest stable dpsi) otherwise.
 * The multistep history (ETD, ABM4) restarts after a change of state (state_set, init), of the system (set_H,
 * set_omega, set_aero) or on ab_coupling_rotor_restart; what a change of a sampled input (set_controls, set_hub,
 * set_flight) does is ab_coupling_opts.input_history. */
typedef enum ab_coupling_integrator {
  AB_COUPLING_RK4 = 0,
  AB_COUPLING_ABM4 = 1,
  AB_COUPLING_AUTO = 2,
  AB_COUPLING_ETD = 3,
  AB_COUPLING_ETDRK4 = 4
} ab_coupling_integrator;
/* Name "rk4" / "abm4" / "auto" / "etd" / "etdrk4"; parse returns AB_E_USAGE for an unknown name. */
const char *ab_coupling_integrator_name(ab_coupling_integrator i);
ab_status ab_coupling_integrator_parse(ab_ctx *ctx, const char *name, ab_coupling_integrator *i);

/* The ABM4 history at a change of a sampled input (set_controls, set_hub, set_flight), coupling/README.md
 * "Inputs and the multistep history" for the measured errors:
 *   KEEP     (default) the history continues: the input is a zero-order-hold sample, as in a flight simulator
 *            that sets its inputs every frame; 2 evaluations per step. Call ab_coupling_rotor_restart at a real
 *            discontinuity (a step input) to restart it with one RK4 step.
 *   REFRESH  the history continues, its newest derivative re-evaluated at the new input before the next step
 *            (one more evaluation, none when get() ran after the set_*).
 *   RESTART  every change restarts the history (an RK4 step, 4 evaluations): the behaviour before this option. */
typedef enum ab_coupling_input_history {
  AB_COUPLING_INPUT_KEEP = 0,
  AB_COUPLING_INPUT_REFRESH = 1,
  AB_COUPLING_INPUT_RESTART = 2
} ab_coupling_input_history;

typedef struct ab_coupling_opts {
  double dpsi;         /* rad azimuth step; <= 0: model simulation.dpsi (default 2 deg) */
  double H;            /* stiffness factor at use (K = H Ke~ + Omega^2 Komega~); <= 0: the reduced model's H_ref */
  double omega;        /* rad/s rotor speed; <= 0: the model's rotor speed */
  double diverge_tip;  /* divergence bound on |tip flap| and |tip lag| deflection, in rotor radii (default 1) */
  int fixed_inflow;    /* 1: induced inflow held at lambda_fixed (no inflow states); 0: inflow dynamics */
  double lambda_fixed; /* induced inflow ratio used when fixed_inflow = 1 (+ down, on Omega R) */
  int inflow_cache;    /* 1 (default): the inflow's shape functions and forcing weights are tabulated at the
                          stations once (verified against the inflow interface at create; falls back to it when
                          they disagree); 0: every station calls the inflow interface */
  ab_coupling_integrator integrator;       /* default AB_COUPLING_AUTO (= ETD) */
  ab_coupling_input_history input_history; /* default AB_COUPLING_INPUT_KEEP */
} ab_coupling_opts;
void ab_coupling_opts_default(ab_coupling_opts *opts);

/* Controls at the blade root (rad): theta = collective + cyclic_c cos psi + cyclic_s sin psi. */
typedef struct ab_coupling_controls {
  double collective, cyclic_c, cyclic_s;
} ab_coupling_controls;

/* Prescribed hub motion in the hub frame (zero = none). */
typedef struct ab_coupling_hub {
  double rate[3];     /* rad/s angular velocity (about X aft, Y starboard, Z up; about Z it adds to the rotor speed the
                         blades see) */
  double rate_dot[3]; /* rad/s^2 angular acceleration */
  double vel[3];      /* m/s velocity perturbation (aerodynamic) */
  double acc[3];      /* m/s^2 linear acceleration (inertial) */
} ab_coupling_hub;

/* Outputs at the current state (ab_coupling_rotor_get). Angles rad, SI. */
typedef struct ab_coupling_output {
  double time;      /* s since init */
  double psi;       /* rad, azimuth of blade 0 */
  double omega;     /* rad/s, rotor speed */
  double omega_dot; /* rad/s^2, its rate (free or governed speed; 0 otherwise) */
  double q_drive;   /* N m, drive torque on the shaft (governed speed; 0 otherwise) */
  int n_blades;
  double tip_w[AB_COUPLING_MAX_BLADES], tip_v[AB_COUPLING_MAX_BLADES], tip_phi[AB_COUPLING_MAX_BLADES];
  double tip_w_dot[AB_COUPLING_MAX_BLADES], tip_v_dot[AB_COUPLING_MAX_BLADES], tip_phi_dot[AB_COUPLING_MAX_BLADES];
  double root[AB_COUPLING_MAX_BLADES][6]; /* Fx, Fy, Fz (N), Mx, My, Mz (N m): blade frame, about the root point */
  int n_body;                             /* body dofs (the model's body block) */
  int body_dof[4];                        /* their kinds (ab_input_body_dof: x, y, pitch, roll) */
  double body[4], body_dot[4];            /* their displacements (m, rad) and rates */
  double hub_fixed[6];                    /* hub frame, about the rotor centre */
  double hub_rot[6];                      /* same loads in the frame rotating with blade 0 */
  double ct, cq, cp;                      /* from the hub loads */
  double ct_aero;                         /* aerodynamic thrust coefficient (sum of section f_z) */
  double cmx_aero, cmy_aero;              /* aerodynamic roll / pitch moment coefficients (inflow conventions) */
  int n_inflow;
  double inflow[AB_COUPLING_MAX_INFLOW]; /* inflow states */
  double lambda_mean;                    /* disk-average induced inflow ratio */
  double lambda_m; /* the inflow model's mass-flow (momentum) induced inflow ratio: = lambda_mean for uniform and
                      Peters-HaQuang; Peters-He's truncated field averages to lambda_mean, which converges to
                      lambda_m with the harmonics */
} ab_coupling_output;

typedef struct ab_coupling_rotor ab_coupling_rotor;

/* Create the rotor loop from a model (aero block, operating conditions: mu, shaft tilt, controls,
 * density) and its reduced blade `red` (the model and red must outlive the rotor). The reduced model's
 * stations must be the blade-element stations of the model (aero.stations, equal annuli): AB_E_USAGE
 * otherwise. AB_E_INPUT (at the aero block) without an aero block. */
ab_status ab_coupling_rotor_create(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red,
                                   const ab_coupling_opts *opts, ab_coupling_rotor **rotor);
void ab_coupling_rotor_destroy(ab_coupling_rotor **rotor);

void ab_coupling_rotor_set_controls(ab_coupling_rotor *rotor, const ab_coupling_controls *c);
void ab_coupling_rotor_get_controls(const ab_coupling_rotor *rotor, ab_coupling_controls *c);
/* Advance ratio and free-stream inflow ratio (+ down: mu tan(shaft tilt) + climb / Omega R). */
void ab_coupling_rotor_set_flight(ab_coupling_rotor *rotor, double mu, double lambda_free);
/* Prescribed hub motion (NULL: none). */
void ab_coupling_rotor_set_hub(ab_coupling_rotor *rotor, const ab_coupling_hub *hub);
/* Stiffness factor at use (H > 0). */
void ab_coupling_rotor_set_H(ab_coupling_rotor *rotor, double H);
/* Rotor speed Omega (rad/s, > 0, finite; AB_E_USAGE otherwise): everything ab_coupling_rotor_create derives from
 * Omega is rebuilt: time step dt = dpsi / Omega, K~ = H Ke~ + Omega^2 Komega~ and C~ + Omega G~, the load
 * normalisation rho A (Omega R)^2, the automatic integrator choice; the multistep history restarts. The inflow time
 * scale (d/dt = Omega d/d(Omega t)) and the section velocities follow Omega at every evaluation. The modal damping
 * C~ is kept. No allocation. */
ab_status ab_coupling_rotor_set_omega(ab_ctx *ctx, ab_coupling_rotor *rotor, double omega);
/* The rotor speed as a degree of freedom (the model's rotor.speed_dof free or governed; docs/theory.md "Rotor
 * speed"): on = 1 adds two states at the end of the body states, the azimuth lead over the reference azimuth (rad) and
 * the speed change over the reference speed Omega (rad/s), both starting at 0 (n_state grows by 2: state buffers are
 * sized after this call); I dW/dt = Q_blades + Q_drive with the blades' inertial torque from their accelerations
 * (solved with the body's), Q_drive = 0 (free) or the governor's PI on the speed error from the feed-forward torque
 * q_ff (N m, the integrator's start; its set speed is Omega), limited to 0 .. torque_max. Every evaluation sees the
 * rotor speed Omega + dW (stiffening, Coriolis, section velocities, the inflow's time scale and normalisation) at the
 * airspeed of set_flight (mu and lambda hold at Omega). on = 0 removes the states (the speed returns to Omega): the
 * periodic solution, trim, stability and derivatives are at a fixed speed and refuse a free one (AB_E_USAGE).
 * AB_E_USAGE for on = 1 when the model's speed_dof is fixed. No allocation. */
ab_status ab_coupling_rotor_set_speed_free(ab_ctx *ctx, ab_coupling_rotor *rotor, int on, double q_ff);
/* ab_coupling_rotor_set_speed_free(on = 1) from the current state, the governor's integrator starting at its shaft
 * torque (at least 0): the start of `simulate` and of the runtime. */
ab_status ab_coupling_rotor_release_speed(ab_ctx *ctx, ab_coupling_rotor *rotor);
/* 1 while the rotor speed is a degree of freedom. */
int ab_coupling_rotor_speed_free(const ab_coupling_rotor *rotor);

/* Hold the uniform momentum inflow at its current value (1) or re-solve it after every step (0, default): the
 * linear stability models freeze it at the trim value. No effect on the dynamic inflow models. */
void ab_coupling_rotor_freeze_inflow(ab_coupling_rotor *rotor, int frozen);
/* Restart the multistep history (next step RK4): call it at a real discontinuity of an input with
 * input_history KEEP or REFRESH. No effect on RK4. */
void ab_coupling_rotor_restart(ab_coupling_rotor *rotor);

/* Start at azimuth psi0 (rad), time 0, blades at rest (q = q' = 0). inflow_from_momentum = 1: the
 * inflow states start at the momentum solution of the rigid rotor's thrust at the current controls;
 * 0: zero inflow. */
ab_status ab_coupling_rotor_init(ab_ctx *ctx, ab_coupling_rotor *rotor, double psi0, int inflow_from_momentum);
/* One azimuth step dpsi (RK4). AB_E_DIVERGED (with time, azimuth and blade) when a state becomes
 * non-finite or a tip deflection passes the bound; the state is then left at the last good step. */
ab_status ab_coupling_rotor_step(ab_ctx *ctx, ab_coupling_rotor *rotor);
/* Outputs at the current state. The load evaluation of the accepted state is cached: after an ABM4 step (its
 * final evaluation is at the accepted state) and after a previous get with no set_* / state_set since, get costs
 * no evaluation; otherwise one (which a following RK4 step reuses as its first stage). */
ab_status ab_coupling_rotor_get(ab_ctx *ctx, ab_coupling_rotor *rotor, ab_coupling_output *out);
/* Hub loads (hub frame, about the rotor centre) summed directly in the non-rotating frame: every aero
 * station and mass point of every blade placed and loaded in hub coordinates (a check on the
 * root-load transformation of ab_coupling_rotor_get). */
ab_status ab_coupling_rotor_hub_direct(ab_ctx *ctx, ab_coupling_rotor *rotor, double hub[6]);

/* State access: y = [q_0, q'_0, q_1, q'_1, ..., inflow states]; n_state entries. */
int ab_coupling_rotor_n_state(const ab_coupling_rotor *rotor);
int ab_coupling_rotor_n_modes(const ab_coupling_rotor *rotor);
int ab_coupling_rotor_n_blades(const ab_coupling_rotor *rotor);
void ab_coupling_rotor_state_get(const ab_coupling_rotor *rotor, double *y);
void ab_coupling_rotor_state_set(ab_coupling_rotor *rotor, const double *y);
double ab_coupling_rotor_time(const ab_coupling_rotor *rotor);
double ab_coupling_rotor_psi(const ab_coupling_rotor *rotor);
double ab_coupling_rotor_dpsi(const ab_coupling_rotor *rotor);
double ab_coupling_rotor_omega(const ab_coupling_rotor *rotor);
/* Steps per revolution (2 pi / dpsi rounded; dpsi is adjusted at create so that it divides 2 pi). */
int ab_coupling_rotor_steps_per_rev(const ab_coupling_rotor *rotor);
/* Integrator in use (AUTO resolved at create). */
ab_coupling_integrator ab_coupling_rotor_integrator(const ab_coupling_rotor *rotor);
/* Total mechanical energy of the blades' modal system, sum over blades of
 * 1/2 q'^T M~ q' + 1/2 q^T (H Ke~ + Omega^2 Komega~) q (J) — conserved when undamped and unforced. */
double ab_coupling_rotor_energy(const ab_coupling_rotor *rotor);
/* Switch the aerodynamic forcing off (1) or on (0): free vibration of the modal system. */
void ab_coupling_rotor_set_aero(ab_coupling_rotor *rotor, int aero_on);

/* ---- periodic steady state and one-revolution averages ------------------------------------------ */
/* How the periodic steady state is found.
 *   NEWTON  shooting: Newton's method on F(y0) = S Phi(y0) - y0, with Phi the map of the state over one revolution
 *           (or, when the steps per revolution divide by the blade count, over 1/Nb revolution, S the relabelling
 *           of blade k + 1 as blade k: identical blades make the rotor periodic with T / Nb in the fixed frame), its
 *           Jacobian (the monodromy) by forward differences, one map per state; the map restarts the multistep
 *           history, so that it is a function of y0 alone. Converges quadratically whatever the damping of the modes.
 *   FIXED   revolutions until the once-per-rev state repeats (with inflow resets and reduced-rank extrapolation).
 *   AUTO    (default) FIXED for `init_revs` revolutions, then NEWTON; FIXED again when Newton fails. */
typedef enum ab_coupling_periodic_method {
  AB_COUPLING_PERIODIC_AUTO = 0,
  AB_COUPLING_PERIODIC_NEWTON = 1,
  AB_COUPLING_PERIODIC_FIXED = 2
} ab_coupling_periodic_method;
#define AB_COUPLING_NEWTON_MAX 32

typedef struct ab_coupling_periodic_opts {
  int max_revs;    /* revolutions before giving up (default 200; fixed-point iteration) */
  double tol;      /* convergence: max change of the once-per-rev state relative to its scale: displacements on
                      max |q|, rates on max(max |q'|, Omega max |q|), inflow states on max(|x|, 1e-3 max |x|, 1e-6) (default
                      1e-8);      the Newton residual is measured the same way */
  int accelerate;  /* revolutions (default 4) after each of which a dynamic inflow state is reset to the
                      steady inflow of that revolution's mean loads (CT, CMx, CMy); 0 = none */
  int extrapolate; /* K (default 6, at most 12; 0 = off): after the acceleration revolutions, every K + 2
                      once-per-rev states are replaced by their reduced-rank extrapolation (RRE: the affine
                      combination with the smallest weighted one-revolution change), which removes the slow
                      transients of lightly damped modes (with ABM4 only while the change exceeds 1000 tol) */
  ab_coupling_periodic_method method; /* default AUTO */
  int init_revs;   /* AUTO: fixed-point revolutions before Newton (default 2, with the inflow resets) */
  int newton_max;  /* Newton iterations (default 16, at most AB_COUPLING_NEWTON_MAX) */
  double fd_step;  /* relative forward-difference step of the monodromy (default 1e-6 of each state's scale) */
  int symmetric;   /* 1 (default): the 1/Nb-revolution map when the steps per revolution divide by Nb */
  int equilibrium; /* AUTO: 1 (default) solves the hover of an axisymmetric rotor without Nb/rev inflow harmonics as an
                      equilibrium (Newton on the right-hand side, then one shot to measure it); 0: always shoot */
  int reuse_jacobian;  /* 1: keep the rotor's last monodromy when it is of the same map and Omega, and recompute it
                          only when an iteration does not reduce the residual tenfold (trim; default 0) */
  int approx_jacobian; /* with reuse_jacobian: N > 0 builds a monodromy as the product of the exponentials e^{A h} of
                          the right-hand side's Jacobian A (forward differences) at the middles of N segments per
                          revolution of the trajectory (N (n_state + 1) right-hand sides instead of a map per state);
                          an iteration that gains less than a factor 2 with it recomputes the monodromy by forward
                          differences. Not with an algebraic (unfrozen uniform) inflow. 0 (default): forward
                          differences always */
} ab_coupling_periodic_opts;
void ab_coupling_periodic_opts_default(ab_coupling_periodic_opts *o);

/* Revolution averages of blade 0 (flapping from the tip flap deflection / (R - e), docs/cli.md). */
typedef struct ab_coupling_rev {
  double ct, cq, cp, ct_aero, cmx_aero, cmy_aero;
  double beta0, beta1c, beta1s;                /* rad */
  double tip_w_mean, tip_v_mean, tip_phi_mean; /* m, m, rad */
  double lambda_mean;                          /* disk-average induced inflow, revolution mean */
  double lambda_m;                             /* mass-flow (momentum) induced inflow, revolution mean */
  double hub_1p[6];                            /* amplitude of the 1/rev harmonic of each fixed-frame hub load */
  double hub_mean[6];
  int revs;        /* revolutions used (periodic solve): fixed-point revolutions plus the shooting maps
                      expressed in revolutions */
  double change;   /* last once-per-rev relative state change */
  int newton;      /* Newton iterations (0: fixed point only) */
  int jacobians;   /* monodromy evaluations */
  int equilibrium; /* 1: hover of an axisymmetric rotor, solved as an equilibrium (newton: its iterations) */
  int n_res;       /* Newton residuals: res[0] at the initial state, res[k] after iteration k */
  double res[AB_COUPLING_NEWTON_MAX + 1];
} ab_coupling_rev;

/* Run one revolution from the current state and return its averages. */
ab_status ab_coupling_rotor_rev(ab_ctx *ctx, ab_coupling_rotor *rotor, ab_coupling_rev *rev);
/* Periodic steady state from the current state (opts->method), then one revolution from it: its averages. The rotor
 * is left one revolution after the periodic state (ETD / ABM4 history running). AB_E_NO_CONVERGENCE when neither
 * Newton nor max_revs revolutions reach tol. */
ab_status ab_coupling_rotor_periodic(ab_ctx *ctx, ab_coupling_rotor *rotor, const ab_coupling_periodic_opts *opts,
                                     ab_coupling_rev *rev);
/* The Jacobian J = d Phi / d y0 (n_state x n_state, column-major) of the map Phi of the state over 1/frac of a
 * revolution from the current state and azimuth, frac = 1 (one revolution: the monodromy matrix) or frac = Nb
 * (1/Nb revolution, followed by the relabelling of blade k + 1 as blade k; its Nb-th power is the monodromy of
 * identical blades); forward differences with the relative step fd_step (<= 0: 1e-6). The map restarts the multistep
 * history. The rotor's state and azimuth are restored. AB_E_USAGE when frac is neither or the steps per revolution
 * do not divide by it. */
ab_status ab_coupling_rotor_monodromy(ab_ctx *ctx, ab_coupling_rotor *rotor, int frac, double fd_step, double *J);

/* ---- trim ------------------------------------------------------------------------------------------ */
typedef struct ab_coupling_trim_opts {
  double ct;           /* thrust coefficient target */
  int wind_tunnel;     /* 1: also zero beta_1c and beta_1s with the cyclic (forward flight); -1: automatic (mu > 0) */
  int max_iter;        /* Newton / Broyden iterations (default 30) */
  double tol_ct;       /* |CT - target| (default 1e-7) */
  double tol_beta;     /* |beta_1c|, |beta_1s| in rad (default 1e-6) */
  double fd_step;      /* rad, finite-difference control step for the Jacobian (default 1e-4) */
  double max_step;     /* rad, largest control change per iteration (default 2 deg) */
  double continuation; /* wind-tunnel trim above this advance ratio (default 0.1; 0 = off) is reached through
                          trims at equal steps of mu no larger than it, each starting from the previous one */
  ab_coupling_periodic_opts periodic;
  int n_jacobian;     /* 1 (hover) or 3 (wind-tunnel trim): start from jacobian instead of a finite-difference one
                         when the trim has as many controls (a sweep's previous point: ab_coupling_trim_result's);
                         rebuilt by finite differences when an iteration does not reduce the residual; 0 (default) */
  double jacobian[9]; /* d(CT, beta_1c, beta_1s) / d(collective, cyclic_c, cyclic_s) [1/rad], row-major n x n */
} ab_coupling_trim_opts;
void ab_coupling_trim_opts_default(ab_coupling_trim_opts *o);

typedef struct ab_coupling_trim_result {
  int converged;
  int iterations;
  double residual[3];   /* CT - target, beta_1c, beta_1s (rad) of the last evaluation */
  double residual_norm; /* max of |residual_i| / tol_i */
  ab_coupling_controls controls;
  ab_coupling_rev rev; /* averages at the trimmed state */
  int n_jacobian;      /* the controls trimmed (1 or 3) and the Jacobian of the last iteration (finite differences,
                          Broyden-updated; row-major, 1/rad); n_jacobian 0 when none was made (trimmed at once) */
  double jacobian[9];
} ab_coupling_trim_result;

/* Trim from the rotor's current controls (hover: collective; wind-tunnel: collective and cyclic) by
 * Newton with a finite-difference Jacobian, updated by Broyden; each evaluation is the periodic steady
 * state (Newton shooting, the monodromy reused between evaluations). Forward flight above opts->continuation is
 * reached by continuation in mu. The rotor is left at the trimmed state. AB_E_NO_CONVERGENCE with the residuals when
 * max_iter pass; res is filled in either case. */
ab_status ab_coupling_trim(ab_ctx *ctx, ab_coupling_rotor *rotor, const ab_coupling_trim_opts *opts,
                           ab_coupling_trim_result *res);

/* ---- aeroelastic stability ----------------------------------------------------------------------
 * The rotor linearised about its current (periodic) state, the uniform momentum inflow frozen at its value there,
 * the dynamic inflow models with their states. EIGEN (axisymmetric: hover, no hub motion): the Jacobian of the
 * equations by central differences, turned to multiblade coordinates (collective, cyclic cos / sin pairs,
 * differential), its eigenvalues. FLOQUET: the map over 1/Nb revolution with the blade shift (identical blades; one
 * revolution otherwise) by ab_coupling_rotor_monodromy, in multiblade coordinates; exponents s = ln(z) / (T / Nb),
 * the frequency branch chosen by the eigenvector's content (dominant blade mode and multiblade harmonic, whirl
 * sense of the cyclic pair). AUTO: EIGEN when axisymmetric, else FLOQUET. Labels from the participation factors
 * (right times left eigenvector): "collective flap", "progressive lag", "regressing lag", "differential flap",
 * "inflow", higher blade modes with their blade label ("progressive flap 2F"). */
typedef enum ab_coupling_stab_method {
  AB_COUPLING_STAB_AUTO = 0,
  AB_COUPLING_STAB_EIGEN = 1,
  AB_COUPLING_STAB_FLOQUET = 2
} ab_coupling_stab_method;
const char *ab_coupling_stab_method_name(ab_coupling_stab_method m);

typedef struct ab_coupling_stab_opts {
  ab_coupling_stab_method method; /* default AUTO */
  double fd_step;                 /* relative difference step (default 1e-6 of each state's scale) */
  int symmetric;                  /* 1 (default): the 1/Nb-revolution map of identical blades (Floquet) */
} ab_coupling_stab_opts;
void ab_coupling_stab_opts_default(ab_coupling_stab_opts *o);

#define AB_COUPLING_STAB_SIG 74
/* A real part within this fraction of the rotor speed of zero is neutral, not unstable (the round-off of the
 * difference Jacobian of an undamped system). */
#define AB_COUPLING_STAB_NEUTRAL 1e-9
typedef struct ab_coupling_stab_mode {
  double real;                            /* 1/s, real part of the characteristic exponent (> 0: unstable) */
  double omega;                           /* rad/s, damped frequency >= 0 (fixed frame for multiblade modes) */
  double freq_hz, per_rev, damping_ratio; /* omega / 2 pi, omega / Omega, -real / |s| */
  int unstable;
  int blade_mode;       /* dominant kept mode (0-based), -1 for an inflow or body mode */
  int harmonic;         /* multiblade harmonic: 0 collective, m >= 1 cyclic, -1 differential, -2 inflow, -3 body */
  double participation; /* of the dominant blade mode and harmonic (or of the inflow states) */
  char label[80];
  /* participation by kept blade mode (sig[0 .. n-1], at most AB_COUPLING_STAB_SIG - 10 of them), by multiblade
   * harmonic class (sig[n ..]: collective, cyclic 1 .. 7, differential) and of the inflow (last used entry): the
   * mode's signature for following it along a sweep */
  double sig[AB_COUPLING_STAB_SIG];
  int n_sig;
  char blade_label[16]; /* "1F", "1L", "2F", "1T" ("-" for inflow) */
  char frame[10];       /* "fixed" (multiblade) or "rotating" (one blade) */
} ab_coupling_stab_mode;

typedef struct ab_coupling_stab_result {
  ab_coupling_stab_method method; /* the one used */
  int n;                          /* modes, by increasing frequency (one of each complex pair) */
  ab_coupling_stab_mode *modes;
} ab_coupling_stab_result;

/* Stability about the rotor's current state (call after ab_coupling_rotor_periodic or ab_coupling_trim). The rotor's
 * state is restored. AB_E_USAGE for EIGEN on a rotor that is not axisymmetric. */
ab_status ab_coupling_stability(ab_ctx *ctx, ab_coupling_rotor *rotor, const ab_coupling_stab_opts *opts,
                                ab_coupling_stab_result **res);
void ab_coupling_stab_result_destroy(ab_coupling_stab_result **res);

/* ---- simulation with history ------------------------------------------------------------------- */
typedef struct ab_coupling_sim_summary {
  int revs, steps;
  double dpsi;        /* rad */
  double sim_seconds; /* simulated time */
  double wall_seconds;
  double realtime_factor; /* sim_seconds / wall_seconds */
  int diverged;
  double diverged_time; /* s */
  int diverged_blade;
  ab_coupling_rev last; /* averages of the last complete revolution (with a free rotor speed: of the last steps
                           per revolution, one revolution at the reference speed) */
  double omega_final;   /* rad/s, the rotor speed at the end */
} ab_coupling_sim_summary;

/* Simulate `revs` revolutions from the current state (with a free rotor speed, revs times the steps of one revolution
 * at the reference speed). history_path (may be NULL): CSV of every step,
 * written atomically at the end (also after a divergence, up to the last good step): columns
 * time, psi, per blade tip_w/v/phi and their rates, root loads, hub loads fixed and rotating, ct, cq, cp,
 * inflow states, body dofs and rates (m, deg), with a free rotor speed: omega, omega_dot, q_drive. On divergence
 * returns AB_E_DIVERGED and summary->diverged = 1. */
ab_status ab_coupling_simulate(ab_ctx *ctx, ab_coupling_rotor *rotor, int revs, const char *history_path,
                               ab_coupling_sim_summary *summary);
/* As ab_coupling_simulate, and the history rows (the CSV's columns, ab_coupling_history_columns per row, one row per
 * step and the final state; allocated with ab_malloc, the caller frees them with ab_free) in *rows (may be NULL). */
ab_status ab_coupling_simulate_rows(ab_ctx *ctx, ab_coupling_rotor *rotor, int revs, const char *history_path,
                                    double **rows, int *nrow, ab_coupling_sim_summary *summary);
/* Columns of a history row: time, psi (deg), per blade tip w, v, phi (deg), their rates, root Fx..Mz, hub fixed
 * Fx..Mz, hub rotating Fx..Mz, ct, cq, cp, inflow states, per body dof its displacement and rate (m, deg). */
int ab_coupling_history_columns(const ab_coupling_rotor *rotor);

/* ---- H-study response (for `aeroblade hstudy --response`) ---------------------------------------
 * Tip flap displacement (m) and velocity (m/s) of blade 0 versus time for the stiffness factor H:
 * the reduced model `red` (modes of the beam at its H_ref) is flown with K = H Ke~ + Omega^2 Komega~,
 * STARTING FROM REST (q = q' = 0, inflow from momentum) at the model's operating controls, for `revs`
 * revolutions with the model's dpsi. time, tip_w, tip_w_dot: caller arrays of n_out entries; *n_written
 * samples written (one per step, at most n_out). */
ab_status ab_coupling_h_response(ab_ctx *ctx, const ab_input_model *model, const ab_modal_reduced *red, double H,
                                 int revs, int n_out, double *time, double *tip_w, double *tip_w_dot, int *n_written);

/* ---- reduced blade of a model (beam -> modes -> reduction) --------------------------------------- */
typedef struct ab_coupling_blade {
  ab_beam *beam;
  ab_modal_result *modes; /* at (H, Omega) of the model (or the overrides) */
  ab_modal_reduced *red;  /* stations = the model's blade-element stations */
} ab_coupling_blade;
/* Build the beam (bopts may be NULL), solve n_modes (0: model reduction.modes, default 8) undamped
 * rotating modes at stiffness factor H (<= 0: model) and rotor speed omega (<= 0: model) and reduce them at
 * the model's aero stations. The model must outlive the result. */
ab_status ab_coupling_blade_build(ab_ctx *ctx, const ab_input_model *model, const ab_beam_opts *bopts, int n_modes,
                                  double H, double omega, ab_coupling_blade **blade);
void ab_coupling_blade_destroy(ab_coupling_blade **blade);

/* ---- quasi-static derivatives (coupling/linearize.c) ------------------------------------------------------------
 * The change of the one-revolution averages of the periodic response (blade and inflow states re-equilibrated) to a
 * small steady change of each input, by central differences about the rotor's current operating point. Inputs (SI):
 * u, v, w the hub's velocity along the hub frame's X (aft), Y (starboard), Z (up) [m/s]; p, q, r its angular rate
 * about X, Y, Z [rad/s]; theta_0, theta_1c, theta_1s [rad]; omega the rotor speed [rad/s] at constant airspeed.
 * Outputs: the hub forces X, Y, Z [N] and moments L, M, N [N m] about the rotor centre in the fixed hub frame, and the
 * aerodynamic shaft torque Q [N m]. u in hover and v enter the blades' aerodynamics as the hub's velocity (the inflow
 * model's mass flow and skew do not see them; in forward flight u changes the advance ratio); w changes the free-stream
 * inflow ratio, seen by the blades and the inflow model. */
#define AB_COUPLING_DERIV_NIN 10
#define AB_COUPLING_DERIV_NOUT 7
const char *ab_coupling_deriv_input_name(int i);
const char *ab_coupling_deriv_output_name(int i);
typedef struct ab_coupling_deriv_opts {
  double rel_step;                    /* steps: rel_step (default 1e-3) of the tip speed, of Omega, or rad */
  ab_coupling_periodic_opts periodic; /* each periodic solve (default: as ab_coupling_rotor_periodic, Jacobian reuse) */
} ab_coupling_deriv_opts;
void ab_coupling_deriv_opts_default(ab_coupling_deriv_opts *o);
typedef struct ab_coupling_derivs {
  double d[AB_COUPLING_DERIV_NOUT][AB_COUPLING_DERIV_NIN]; /* d output / d input, SI */
  double base[AB_COUPLING_DERIV_NOUT];                     /* the outputs at the operating point */
  double step[AB_COUPLING_DERIV_NIN];                      /* the difference step of each input */
  int n_states;                                            /* the loop's states */
} ab_coupling_derivs;
/* The derivatives at the rotor's controls and flight condition; the rotor is left at its periodic state there.
 * AB_E_NO_CONVERGENCE (naming the input) when a perturbed point has no periodic state. */
ab_status ab_coupling_derivatives(ab_ctx *ctx, ab_coupling_rotor *rotor, const ab_coupling_deriv_opts *opts,
                                  ab_coupling_derivs *out);

/* ---- the aeroelastic linear time-invariant model (coupling/linearize.c) ---------------------------------------------
 * x' = A x + B u, y = C x + D u about the rotor's periodic state at its controls, flight condition and (fixed) rotor
 * speed (docs/theory.md "Linear model"): x the blade modal states in multiblade coordinates (per group: collective,
 * cos1, sin1, ..., differential; per kept mode its displacement, then the rates), the dynamic inflow states (the
 * uniform momentum inflow is algebraic: re-equilibrated with the loads, no state) and the body states; u the first nine
 * inputs of the derivatives (u, v, w, p, q, r, theta_0, theta_1c, theta_1s; SI, rad); y the hub loads X, Y, Z, L, M, N
 * (fixed hub frame, about the rotor centre), the shaft torque Q and the tip-path plane beta_0, beta_1c, beta_1s (rad:
 * the multiblade tip flap over the span). Jacobians by central differences (fd_step of each state class's scale,
 * input_step of the tip speed, Omega or 1 rad); the hover of an axisymmetric rotor on an isotropic body (or none)
 * gives a constant multiblade system (one azimuth: exact); otherwise the multiblade matrices are averaged over the
 * periodic orbit's steps of one period (1/Nb revolution for identical blades): time-averaged, `averaged` = 1. With the
 * model's rotor.speed_dof free or governed the rotor speed joins the states (about the orbit at the held speed, the
 * governor's integrator at its mean shaft torque) and the drive torque the inputs. The rotor is left at its periodic
 * state, the speed held. */
#define AB_COUPLING_LTI_NIN 9 /* the flight inputs; a free or governed speed adds the drive torque Q_drive [N m] */
#define AB_COUPLING_LTI_NIN_MAX 10
#define AB_COUPLING_LTI_NOUT 10
const char *ab_coupling_lti_input_name(int i);
const char *ab_coupling_lti_output_name(int i);
typedef struct ab_coupling_lti_opts {
  double fd_step;                     /* states (default 1e-6) */
  double input_step;                  /* inputs (default 1e-4) */
  ab_coupling_periodic_opts periodic; /* the periodic state */
  const ab_coupling_derivs *gain;     /* the quasi-static derivatives at the same point (ab_coupling_derivatives), or
                                         NULL (default): with them, a time-averaged model's D is corrected so that
                                         D - C A^-1 B equals them (outputs X .. Q by the flight inputs) */
} ab_coupling_lti_opts;
void ab_coupling_lti_opts_default(ab_coupling_lti_opts *o);
typedef struct ab_coupling_lti {
  int nx, nu, no;                  /* states, inputs, outputs */
  double *A, *B, *C, *D;           /* column-major nx x nx, nx x nu, no x nx, no x nu */
  char (*state_names)[48];         /* nx names */
  double y0[AB_COUPLING_LTI_NOUT]; /* the outputs at the operating point (orbit average) */
  double omega, mu;                /* rad/s, advance ratio */
  ab_coupling_controls controls;
  int averaged;     /* 1: time-averaged over the orbit (forward flight or not axisymmetric); 0: exact (hover) */
  int speed_free;   /* 1: the rotor speed is a state ("rotor speed"; governed: also "rotor azimuth lead", the governor's
                       integral) and the drive torque an input (nu = 10) */
  int samples;      /* azimuths of the average */
  int gain_matched; /* 1: D corrected to the derivatives' steady-state gain (time-averaged, opts.gain given) */
  double gain_change; /* the largest change of a steady-state gain by that correction, on its output's largest */
} ab_coupling_lti;
ab_status ab_coupling_lti_build(ab_ctx *ctx, ab_coupling_rotor *rotor, const ab_coupling_lti_opts *opts,
                                ab_coupling_lti **lti);
void ab_coupling_lti_destroy(ab_coupling_lti **lti);

/* ---- autorotation (coupling/autorotation.c) ----------------------------------------------------------------------
 * The rotor speed at which the mean aerodynamic shaft torque of the periodic state vanishes, at the rotor's controls,
 * airspeed V [m/s] and disk angle of attack alpha [rad] (positive: flow up through the disk; pi/2: vertical descent at
 * V): mu = V cos(alpha) / (Omega R), lambda = -V sin(alpha) / (Omega R). The stable zero (Q rising through it): secant
 * steps inside the bracket found so far, bisection when a step leaves it; speeds whose periodic state diverges count as
 * too slow. AB_E_NO_CONVERGENCE when the torque stays positive at every speed (no autorotation) or after max_iter
 * steps. The rotor is left at the solution. */
typedef struct ab_coupling_autorot_opts {
  double tol;                         /* relative change of Omega (default 1e-7) */
  int max_iter;                       /* default 40 */
  ab_coupling_periodic_opts periodic; /* each periodic solve */
} ab_coupling_autorot_opts;
void ab_coupling_autorot_opts_default(ab_coupling_autorot_opts *o);
typedef struct ab_coupling_autorot_result {
  double omega;           /* rad/s */
  double torque;          /* N m, the residual shaft torque */
  double mu, lambda_free; /* the flight condition at omega */
  double dQ_dOmega;       /* N m s/rad, at omega (central differences) */
  int iterations;
  ab_coupling_rev rev; /* the periodic state's averages at omega */
} ab_coupling_autorot_result;
ab_status ab_coupling_autorotation(ab_ctx *ctx, ab_coupling_rotor *rotor, double V, double alpha,
                                   const ab_coupling_autorot_opts *opts, ab_coupling_autorot_result *out);

#ifdef __cplusplus
}
#endif
#endif /* AB_COUPLING_H */
