/* aeroblade export of the reduced blade (docs/export-format.md) and the simulator runtime.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * EXPORT. ab_coupling_export_write() builds the reduced blade of a model exactly as `aeroblade simulate`
 * does (ab_coupling_blade_build: beam, undamped rotating modes at (H, Omega_ref), reduction at the aero
 * stations) and writes one file, MAT v5 (libmatio, uncompressed, one top-level variable per item) or JSON
 * (cJSON, one key per item, matrices as arrays of rows), through a temporary name renamed at the end:
 * a half-written export never appears under the target name. Items and meanings: docs/export-format.md;
 * additional items carried so that the runtime needs nothing else (all SI, angles deg unless noted):
 *   damping_ratio (n)          damping ratio of each mode of freq_hz (first-order solve, as `modes --coriolis`)
 *   freq_undamped_hz (n)       undamped rotating frequencies of the kept modes (the reduction basis)
 *   airfoil_out, airfoil_w (s) spanwise blend of each station: C = (1 - w) C[airfoil] + w C[airfoil_out]
 *   lq_r, lq_dm (L); lq_u, lq_v, lq_w (L x n)   load-recovery mass points (radius m, mass kg) and their
 *                              axial / lag / flap mode displacements (root and hub loads by force summation)
 *   tip_w, tip_v, tip_phi (n)  mode values at the tip (m, m, rad)
 *   meta: nodes, load_points, outputs, n_airfoils, dpsi_deg, revs, density, sound_speed, mu, shaft_tilt_deg,
 *         collective_deg, cyclic_c_deg, cyclic_s_deg, tip_loss_B, tip_loss_prandtl, inflow (name),
 *         inflow_harmonics, inflow_polynomials, ground_height, linear (+ cl_alpha, cl0, cd0, cd1, cd2, cm0 per rad),
 *         precone_deg, format_version, content_sha256 (SHA-256 of every number and name, checked at load).
 *   airfoils: per airfoil name, alpha (deg) and mach lists with the CL table (n_alpha x n_mach), and the CD and
 *         CM tables with their own lists (alpha_cd, mach_cd, CD, alpha_cm, mach_cm, CM). JSON: an object keyed by
 *         name; MAT: a 1 x n_airfoils struct array with a `name` field (airfoil names need not be identifiers).
 * Angles: twist, controls, alpha in deg; modal torsion values (shape_phi, node_phi, tip_phi, output tip_phi) in rad
 * as the contract's shape_phi. Frames: rotating blade frame x radially out, y toward the leading edge (lead),
 * z up (thrust); w flap (z), v lag (y), phi nose-up twist about x.
 * State space at omega_ref and H: x = [q; q'] (2n), u = generalised modal forces (n),
 *   A = [0 I; -M~^-1 K~  -M~^-1 (C~ + Omega G~)], B = [0; M~^-1], K~ = H Ke~ + Omega^2 Komega~
 * (M~ = I for the mass-normalised modes, so B = [0; I] to rounding), outputs y = C x + D u:
 * tip_w, tip_v (m), tip_phi (rad), tip_w_dot, tip_v_dot (m/s), tip_phi_dot (rad/s); D = 0.
 *
 * RUNTIME. ab_coupling_runtime_load() reads an export (JSON or .mat, told apart by content) and rebuilds the
 * same coupling rotor objects `aeroblade simulate` integrates (ab_coupling_rotor of coupling/ab_coupling.h:
 * RK4 or ABM4 at a fixed azimuth step, blade-element aero at the stations, the exported inflow model), so a runtime
 * step is bit-for-bit the simulate step on the same data. The airfoil tables go from the export to the aero
 * module in memory (ab_input_c81_create): loading opens the export file and nothing else (the first MAT load or write
 * in a process also opens libmatio, which is not linked: export/export_mat.c). After the load nothing
 * allocates: set_*, step and get work in the rotor's workspaces.
 * Per frame (coupling/README.md for the figures): set_* of sampled inputs keep the ABM4 history (input_history
 * KEEP, as `aeroblade simulate`), so a simulator that sets its inputs every frame pays 2 load evaluations per
 * step; get() after step reuses the step's final evaluation at the accepted state (no evaluation). Several runtimes may
 * live in one process (no global state; one ab_ctx per thread; libmatio is opened once and its log function set
 * to a silent one, and cJSON keeps its last parse-error position in a library global: load from one thread at a time,
 * step and get from any). Units: SI; angles rad in this C API (the file's deg are converted at load). Hub frame: X aft
 * (psi = 0 over the tail), Y starboard, Z up; hub loads about the rotor centre. Statuses: AB_E_IO (file cannot be
 * opened or read), AB_E_INPUT (not an export, truncated, corrupt, wrong type or size of an item: the message names the
 * file and the item), AB_E_NOMEM, AB_E_USAGE (bad argument), AB_E_DIVERGED (step: the response diverged; the state
 * stays at the last good step).
 */
#ifndef AB_RUNTIME_H
#define AB_RUNTIME_H

#include "core/ab_core.h"
#include "coupling/ab_coupling.h"
#include "input/ab_input.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- export ------------------------------------------------------------------------------------- */
typedef enum ab_coupling_export_format {
  AB_COUPLING_EXPORT_MAT = 0,
  AB_COUPLING_EXPORT_JSON = 1
} ab_coupling_export_format;

typedef struct ab_coupling_export_opts {
  ab_coupling_export_format format; /* default MAT */
  int n_modes;                      /* modes kept; 0 = the model's reduction.modes (default 8) */
  const ab_beam_opts *beam;         /* beam options (element family ...); NULL = defaults */
  const char *created;              /* ISO 8601 time stamp to record; NULL = now (UTC) */
  int structure_only;               /* 1: no aero block needed; stations are equal annuli (aero.stations, else 20),
                                       chord, ac_offset, airfoil_w 0, no airfoils, meta inflow "none" (the runtime
                                       refuses such a file: it cannot fly). Default 0 */
  const ab_coupling_lti *linear;    /* `export --linear`: the aeroelastic linear model (ab_coupling_lti_build) written
                                       with the blade as lti_A, lti_B, lti_C, lti_D, lti_y0, lti_state_names,
                                       lti_input_names, lti_output_names, lti_info; NULL (default): none */
} ab_coupling_export_opts;
void ab_coupling_export_opts_default(ab_coupling_export_opts *opts);

/* The aeroelastic linear model alone (`aeroblade linearize -o FILE`): A, B, C, D, y0 (the outputs at the operating
 * point), state_names, input_names, output_names and info (rotor speed, mu, controls, averaged, units), MAT v5 for a
 * path ending in .mat, JSON otherwise (matrices as arrays of rows); written atomically. model_path is recorded. */
ab_status ab_coupling_lti_write(ab_ctx *ctx, const ab_coupling_lti *lti, const char *model_path, const char *path);

/* What was written. */
typedef struct ab_coupling_export_info {
  int modes, states, stations, nodes, outputs; /* n, 2 n, s, N, p */
} ab_coupling_export_info;

/* Export the reduced blade of `model` to `path` (atomically); info may be NULL. AB_E_INPUT when the model has
 * no aero block (the export carries the aero stations) and structure_only is 0; AB_E_IO when the file cannot be
 * written. */
ab_status ab_coupling_export_write(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_export_opts *opts,
                                   const char *path, ab_coupling_export_info *info);

/* ---- ElastoDyn blade file (coupling/elastodyn.c; docs/export-format.md "ElastoDyn blade file") ------------------
 * The model's distributed properties (BlFract, StrcTwst, BMassDen, FlpStff, EdgStff, with the model's mass and
 * stiffness factors applied; adjustment factors written as 1) and the polynomials phi(x) = sum_{k=2..6} c_k x^k,
 * sum c_k = 1, of the first two flap modes and the first edge mode of the cantilevered blade at rotor speed `omega`
 * (default 0: ElastoDyn adds the centrifugal stiffening itself, so its shapes are the non-rotating ones). */
typedef struct ab_coupling_elastodyn_opts {
  const ab_beam_opts *beam; /* beam options (element family, mesh); NULL = defaults */
  double omega;             /* rad/s, rotor speed of the fitted modes (default 0) */
  int n_fit;                /* fit points x = i / n_fit, i = 1..n_fit, equally weighted (default 100) */
  int n_modes;              /* lowest modes searched for flap 1, flap 2, edge 1 (default 12) */
} ab_coupling_elastodyn_opts;
void ab_coupling_elastodyn_opts_default(ab_coupling_elastodyn_opts *opts);

typedef struct ab_coupling_elastodyn_info {
  double coef[3][5]; /* flap 1, flap 2, edge 1: coefficients of x^2..x^6 (each set sums to 1) */
  double freq_hz[3]; /* their frequencies, Hz */
  double zeta[3];    /* their damping ratios (-), from structure.damping (written in percent) */
  double rms[3];     /* rms of polynomial minus tip-normalised shape over the fit points */
  int mode[3];       /* 0-based index among the modes sorted by frequency */
  double omega;      /* rad/s */
  int stations;      /* NBlInpSt */
} ab_coupling_elastodyn_info;

/* Write the ElastoDyn blade file of `model` to `path` (atomically); info may be NULL. AB_E_INPUT for a hinged root or
 * a section table not running from the root offset to the tip; AB_E_NUMERIC when flap 1, flap 2 or edge 1 is not
 * among the lowest opts->n_modes modes; AB_E_IO when the file cannot be written. A point mass is a warning (in the
 * modes, not in the file). */
ab_status ab_coupling_elastodyn_write(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_elastodyn_opts *opts,
                                      const char *path, ab_coupling_elastodyn_info *info);
/* The constrained least-squares fit: c[0..4] (x^2..x^6, summing to 1) minimising sum_i (phi(x_i) - phi_i)^2 over
 * n >= 4 points x_i in (0, 1] of a shape phi_i normalised to 1 at x = 1. AB_E_USAGE, AB_E_NUMERIC, AB_E_NOMEM. */
ab_status ab_coupling_elastodyn_fit(ab_ctx *ctx, int n, const double *x, const double *phi, double c[5]);

/* SHA-256 (FIPS 180-4) of a byte buffer into 65 characters of lower-case hex (NUL-terminated). */
void ab_coupling_sha256_hex(const void *data, size_t len, char hex[65]);

/* ---- runtime ------------------------------------------------------------------------------------ */
typedef struct ab_coupling_runtime ab_coupling_runtime;

/* Where the runtime starts (ab_coupling_runtime_opts.start). */
typedef enum ab_coupling_runtime_start {
  AB_COUPLING_RUNTIME_START_PERIODIC = 0, /* (default) the periodic steady state at the export's controls and flight
                                             condition (ab_coupling_rotor_periodic): no start-up transient */
  AB_COUPLING_RUNTIME_START_REST = 1      /* blades at rest, inflow at the momentum solution (as `simulate`) */
} ab_coupling_runtime_start;

typedef struct ab_coupling_runtime_opts {
  ab_coupling_runtime_start start;   /* default AB_COUPLING_RUNTIME_START_PERIODIC */
  double dpsi;                       /* rad azimuth step; <= 0: the export's dpsi_deg (the model's simulation.dpsi) */
  double diverge_tip;                /* divergence bound on |tip flap|, |tip lag| in rotor radii (default 1) */
  ab_coupling_integrator integrator; /* default AB_COUPLING_AUTO, as `aeroblade simulate` (ABM4 when all kept
                                        modes lie in its stability region at the step, else RK4) */
  ab_coupling_input_history input_history; /* ABM4 history at set_controls / set_hub / set_flight (coupling/
                                              ab_coupling.h; default AB_COUPLING_INPUT_KEEP, as simulate) */
} ab_coupling_runtime_opts;
void ab_coupling_runtime_opts_default(ab_coupling_runtime_opts *opts);

/* Load an export (JSON or MAT v5) with the export's operating controls and flight state (the model's `operating`
 * block). opts->start PERIODIC (default): the rotor starts at its periodic steady state there (time 0, the azimuth of
 * that state), so that the hub loads are steady before the first input; AB_E_NO_CONVERGENCE when it has none. REST:
 * at rest at azimuth 0 with the inflow at the momentum solution (as `aeroblade simulate`). An export whose rotor speed
 * is free or governed (rotor.speed_dof) runs with the speed as a degree of freedom from that state (the governor's
 * integrator starting at the state's shaft torque). Errors: see the header comment; a partial load never leaks. */
ab_status ab_coupling_runtime_load(ab_ctx *ctx, const char *path, const ab_coupling_runtime_opts *opts,
                                   ab_coupling_runtime **rt);
void ab_coupling_runtime_destroy(ab_coupling_runtime **rt);

/* Rotor speed Omega (rad/s, > 0): K~ = H Ke~ + Omega^2 Komega~ and C~ + Omega G~ rebuilt, time step
 * dt = dpsi / Omega, load normalisation and inflow time scale updated, the automatic integrator choice redone
 * and the multistep history restarted (ab_coupling_rotor_set_omega). The modal damping C~ stays the
 * export's (diag(2 zeta omega) at omega_ref). AB_E_USAGE for Omega <= 0 or not finite. No allocation. */
ab_status ab_coupling_runtime_set_omega(ab_ctx *ctx, ab_coupling_runtime *rt, double omega);
/* Stiffness factor at use (H > 0). AB_E_USAGE otherwise. */
ab_status ab_coupling_runtime_set_H(ab_ctx *ctx, ab_coupling_runtime *rt, double H);
/* Controls at the blade root (rad): theta = collective + cyclic_c cos psi + cyclic_s sin psi, held until the next
 * call (zero-order hold). set_controls, set_flight and set_hub may be called every frame: with the default
 * input_history KEEP the ABM4 history continues (no extra cost); call ab_coupling_runtime_restart after a real
 * discontinuity (a step input) for a one-step RK4 restart. */
void ab_coupling_runtime_set_controls(ab_coupling_runtime *rt, const ab_coupling_controls *c);
void ab_coupling_runtime_get_controls(const ab_coupling_runtime *rt, ab_coupling_controls *c);
/* Advance ratio and free-stream inflow ratio through the disk (+ down, on Omega R). */
void ab_coupling_runtime_set_flight(ab_coupling_runtime *rt, double mu, double lambda_free);
/* Hub motion in the hub frame (rates rad/s, rate_dot rad/s^2, vel m/s, acc m/s^2); NULL = none. */
void ab_coupling_runtime_set_hub(ab_coupling_runtime *rt, const ab_coupling_hub *hub);
/* Restart the ABM4 history (the next step is an RK4 step, 4 evaluations): after a step change of an input. */
void ab_coupling_runtime_restart(ab_coupling_runtime *rt);
/* Trim to the thrust coefficient ct (ab_coupling_trim: collective in hover, collective and cyclic for zero
 * flapping in forward flight) at the current flight condition and rotor speed, and continue from the trimmed periodic
 * state (time 0); a free or governed rotor speed is held for the trim and free again after it (the governor's
 * integrator at the trimmed torque). AB_E_NO_CONVERGENCE as ab_coupling_trim. */
ab_status ab_coupling_runtime_trim(ab_ctx *ctx, ab_coupling_runtime *rt, double ct);
/* Restart at azimuth psi0 (rad), blades at rest, inflow at the momentum solution (1) or zero (0). */
ab_status ab_coupling_runtime_reset(ab_ctx *ctx, ab_coupling_runtime *rt, double psi0, int inflow_from_momentum);
/* One azimuth step dpsi (time dt = dpsi / Omega) with the rotor's integrator. AB_E_DIVERGED as
 * ab_coupling_rotor_step. */
ab_status ab_coupling_runtime_step(ab_ctx *ctx, ab_coupling_runtime *rt);
/* Advance by the host's frame time dt (s, > 0; e.g. 1/60, 1/100, 1e-3): ceil(dt / h0) sub-steps of equal length
 * dt / n, h0 = the export's azimuth step / Omega (h0 itself when dt is a multiple of it). A sub-step length other
 * than the current one rebuilds the integrator's weights once (ETD: two matrix exponentials of size 2n + 4n, ~0.1 ms
 * for 8 modes) and restarts the multistep history; the same frame time again costs nothing extra. After advance,
 * step() takes the sub-step. AB_E_USAGE for dt <= 0; AB_E_DIVERGED as step. */
ab_status ab_coupling_runtime_advance(ab_ctx *ctx, ab_coupling_runtime *rt, double dt);
/* Outputs at the current state: hub_fixed[6] = hub forces (N) and moments (N m) in the hub frame about the
 * rotor centre, root loads, tip deflections, CT, CQ, inflow states (ab_coupling_output). Reuses the load
 * evaluation of the accepted state (the ABM4 step's last one, or a previous get) unless a set_* or state_set
 * came since; otherwise one evaluation, which a following RK4 step reuses. */
ab_status ab_coupling_runtime_get(ab_ctx *ctx, ab_coupling_runtime *rt, ab_coupling_output *out);
/* Blade states y = [q_0, q'_0, ..., q_{Nb-1}, q'_{Nb-1}, inflow] (n_state entries; q in the mass-normalised
 * modal coordinates of the export). */
int ab_coupling_runtime_n_state(const ab_coupling_runtime *rt);
void ab_coupling_runtime_state_get(const ab_coupling_runtime *rt, double *y);
void ab_coupling_runtime_state_set(ab_coupling_runtime *rt, const double *y);
int ab_coupling_runtime_n_modes(const ab_coupling_runtime *rt);
int ab_coupling_runtime_n_blades(const ab_coupling_runtime *rt);
double ab_coupling_runtime_time(const ab_coupling_runtime *rt);   /* s */
double ab_coupling_runtime_dt(const ab_coupling_runtime *rt);     /* s, dpsi / Omega */
double ab_coupling_runtime_omega(const ab_coupling_runtime *rt);  /* rad/s */
double ab_coupling_runtime_radius(const ab_coupling_runtime *rt); /* m */
int ab_coupling_runtime_steps_per_rev(const ab_coupling_runtime *rt);
/* The rotor object the runtime integrates (for the coupling API: periodic, trim, energy, ...). */
ab_coupling_rotor *ab_coupling_runtime_rotor(ab_coupling_runtime *rt);

#ifdef __cplusplus
}
#endif
#endif /* AB_RUNTIME_H */
