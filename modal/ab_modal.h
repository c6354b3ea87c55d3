/* aeroblade modal: eigen extraction over fem's factorisations, energy fractions and labels,
 * MAC tracking, (later) sweeps, gyroscopic/damped modes and modal reduction.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Undamped problem (modal/README.md): K x = omega^2 M x, K = H Ke + Omega^2 Komega,
 * solved with ARPACK dsaupd/dseupd in shift-invert mode (mode 3) with a CHOLMOD factorisation of
 * K - sigma M. The shift is chosen below the lowest eigenvalue so that K - sigma M is positive
 * definite even when K is singular or indefinite (rigid hinged-blade modes, spin softening).
 * The symmetric solver object does the symbolic analysis once and can be re-solved for any (H, Omega)
 * without re-assembly or re-analysis (sweeps).
 * Dense LAPACKE dsygvd on the same matrices is the cross-check path (small problems).
 */
#ifndef AB_MODAL_H
#define AB_MODAL_H

#include "beam/ab_beam.h"
#include "core/ab_core.h"
#include "fem/ab_fem.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ab_modal_method { AB_MODAL_ARPACK = 0, AB_MODAL_DENSE = 1 } ab_modal_method;

typedef struct ab_modal_opts {
  int n_modes;            /* modes wanted, lowest first (default 10) */
  ab_modal_method method; /* default AB_MODAL_ARPACK */
  double tol;             /* ARPACK relative tolerance (default 1e-13; never 0) */
  int max_iter;           /* ARPACK restarts (default 1000) */
  int ncv;                /* Lanczos vectors; 0 = automatic (max(2 n_modes + 1, 20), <= n) */
  int auto_shift;         /* 1 (default): sigma chosen automatically so that K - sigma M is positive definite */
  double sigma;           /* shift in (rad/s)^2 when auto_shift = 0 */
  /* automatic shift (auto_shift = 1): sigma = 0 is tried first; when K is singular or indefinite,
   * sigma_k = -shift_start * s_ref * shift_growth^(k-1), k = 1..max_shift_tries, with
   * s_ref = max_i K_ii / M_ii (the stiffness-to-mass scale of the model); a solver object first
   * retries the shift that worked in its previous solve (sweeps). */
  double shift_start;  /* default 1e-14 (~50 eps: about the smallest shift that survives rounding) */
  double shift_growth; /* default 10 */
  int max_shift_tries; /* default 20 (numeric factorisations after sigma = 0) */
  double sym_tol;      /* default 1e-10: M, Ke, Komega must satisfy max |A - A^T| <= sym_tol max |A| */
  int refine_max; /* default 50: conjugate-gradient steps per solve with a factored Ke (ab_modal_sym_set_Ke_factored) */
  double refine_above; /* default 1e-7: ab_modal_sym_create_beam uses the factored Ke when eps (L/h_min)^4 exceeds it
                          (about 150 uniform elements; below, the assembled Ke is accurate to ~1e-9) */
} ab_modal_opts;

void ab_modal_opts_default(ab_modal_opts *opts);

typedef struct ab_modal_stats {
  int iterations; /* ARPACK restarts (iparam[2]) */
  int n_op;       /* operator applications (solves) */
  int n_converged;
  int n_factor; /* numeric factorisations (shift retries included) */
  int n_refine; /* conjugate-gradient steps of the refined solves (factored Ke), all solves together */
  double sigma; /* shift used */
  double seconds_factor, seconds_eigen;
} ab_modal_stats;

/* One set of modes. Arrays have n entries; shape is n_dof x n, column-major, M-orthonormal. */
typedef struct ab_modal_result {
  int n; /* modes returned */
  int n_dof;
  double *omega2;     /* eigenvalues omega^2 (rad^2/s^2), increasing; may be negative (unstable) */
  double *omega;      /* rad/s: sqrt(omega2) (negative eigenvalues: -sqrt(-omega2)) */
  double *zeta;       /* damping ratio (0 for the undamped problem) */
  double *shape;      /* n_dof x n, x^T M x = 1 */
  double *shape_im;   /* n_dof x n or NULL: imaginary parts of complex shapes (gyroscopic/damped solve), kept only
                         after ab_modal_result_complex; shape + i shape_im is the eigenvector of the root
                         s = -zeta |s| + i omega (Im s >= 0) with the phase and scale of shape (largest component real) */
  double *energy;     /* AB_BEAM_NKIND x n, column-major: kinetic-energy fraction per kind (sum 1) */
  ab_beam_kind *kind; /* dominant kind per mode */
  int *order;         /* 1-based order within its kind (1F, 2F, ...) */
  char (*label)[8];   /* "1F", "2L", "1T", "1A" */
  double *residual;   /* ||K x - omega^2 M x|| / (||K x|| + |omega^2| ||M x||) */
  ab_modal_stats stats;
  int n_max;           /* capacity in modes (set by ab_modal_result_create) */
  double cluster_rtol; /* ab_modal_classify: consecutive modes with |omega2_j+1 - omega2_j| <= cluster_rtol |omega2_j+1|
                          form one degenerate eigenspace, whose shapes are rotated to separate the kinds
                          (default 1e-8, set by ab_modal_result_create; 0 disables) */
} ab_modal_result;

ab_status ab_modal_result_create(ab_ctx *ctx, int n_dof, int n_max, ab_modal_result **res);
void ab_modal_result_destroy(ab_modal_result **res);
/* Keep the imaginary parts of complex shapes in res->shape_im (allocated here, zero; written by ab_modal_gyro_solve,
 * rotated with the real parts by ab_modal_classify). AB_E_NOMEM. Call once, before the solves. */
ab_status ab_modal_result_complex(ab_ctx *ctx, ab_modal_result *res);

/* Symmetric solver for K(H, Omega) = H Ke + Omega^2 Komega against M. Symbolic work once.
 * The solver keeps its own copies of M, Ke, Komega (exact zeros dropped), so the caller's matrices
 * need not outlive it and later changes to them are not seen. Komega may be NULL. M, Ke, Komega must be
 * symmetric to opts->sym_tol (AB_E_USAGE otherwise). Statuses: AB_E_USAGE (sizes, options, n_modes > n),
 * AB_E_NOMEM. ab_modal_sym_solve: AB_E_NOT_POSDEF (no valid shift), AB_E_NO_CONVERGENCE (ARPACK),
 * AB_E_NUMERIC, AB_E_LIBRARY; shapes are not classified (call ab_modal_classify). */
typedef struct ab_modal_sym ab_modal_sym;

ab_status ab_modal_sym_create(ab_ctx *ctx, const ab_fem_matrix *M, const ab_fem_matrix *Ke, const ab_fem_matrix *Komega,
                              const ab_modal_opts *opts, ab_modal_sym **s);
void ab_modal_sym_destroy(ab_modal_sym **s);
/* Solve at (H, Omega [rad/s]) into res (created with n_max >= opts->n_modes). No re-analysis. */
ab_status ab_modal_sym_solve(ab_ctx *ctx, ab_modal_sym *s, double H, double Omega, ab_modal_result *res);
/* Give the solver Ke also as element factors (ab_beam_Ke_factored; same matrix as the Ke of create, referenced:
 * must outlive the solver). Each shift-invert solve (ARPACK path) is then refined by conjugate gradients on
 * H Kf + Omega^2 Komega - sigma M, preconditioned by the assembled factor, so the lowest frequencies of very fine
 * meshes keep their digits (the assembled Ke loses eps (L/h)^4, the factors eps (L/h)^2). NULL switches it off.
 * AB_E_USAGE on a size mismatch, AB_E_NOMEM. */
ab_status ab_modal_sym_set_Ke_factored(ab_ctx *ctx, ab_modal_sym *s, const ab_fem_factored *Kf);
/* ab_modal_sym_create on a blade's M, Ke, Komega, with its factored Ke (ab_beam_Ke_factored) set when the
 * assembled Ke's round-off bound (ab_beam_roundoff_bound) exceeds opts->refine_above. */
ab_status ab_modal_sym_create_beam(ab_ctx *ctx, const ab_beam *beam, const ab_modal_opts *opts, ab_modal_sym **s);

/* One-shot convenience: generalized problem K x = lambda M x (K, M symmetric). */
ab_status ab_modal_solve(ab_ctx *ctx, const ab_fem_matrix *K, const ab_fem_matrix *M, const ab_modal_opts *opts,
                         ab_modal_result **res);

/* Energy fractions, dominant kind, order and labels from the DOF kinds (beam). Modes must be sorted. */
ab_status ab_modal_classify(ab_ctx *ctx, ab_modal_result *res, const ab_fem_matrix *M, const ab_beam_kind *dof_kind);
/* The labelling rule of ab_modal_classify on given energy fractions: n modes visited in the order order[0..n-1]
 * (increasing frequency), mode j's kind the dominant fraction of energy[j * AB_BEAM_NKIND ..], numbered within its
 * kind ("1F", "2L", ...). kind, ord (may be NULL) and label are indexed by mode. */
void ab_modal_label_modes(int n, const int *order, const double *energy, ab_beam_kind *kind, int *ord,
                          char (*label)[8]);

/* Zero-frequency modes of res (solved at H, omega for model's beam; modal/check.c): for a clamped root a singular
 * stiffness, AB_E_SINGULAR located at the section table ("the stiffness is singular: mode N (label) has zero
 * frequency although the root is clamped ..."); for a hinged root a warning per rigid mode. Checked first: a
 * negative omega^2 below -10 eps of the same scale is a static instability (divergence: K(Omega) not positive
 * definite), AB_E_NUMERIC naming the speed [rad/s and rpm], H and up to three modes (number, label, type, omega^2). */
ab_status ab_modal_zero_modes(ab_ctx *ctx, const ab_input_model *model, const ab_beam *beam, const ab_modal_result *res,
                              double H, double omega);
/* A clamped blade's structural stiffness H Ke checked at rest (an undamped solve of mo->n_modes modes at Omega = 0,
 * then ab_modal_zero_modes): call before any solve that is not itself that one (rotating, gyroscopic, sweeps,
 * reduction), since rotation hides a zero-stiffness span or turns it into spurious roots. AB_OK for other roots. */
/* K(Omega) = H Ke + Omega^2 Komega checked at the rotor speed omega [rad/s] (an undamped solve of mo->n_modes modes in
 * a scratch context): a negative omega^2 is AB_E_NUMERIC with ab_modal_zero_modes' static-instability message. For
 * solves that do not give omega^2 themselves (gyroscopic, damped); AB_OK at omega = 0 or when that solve fails. */
ab_status ab_modal_static_check(ab_ctx *ctx, const ab_beam *beam, const ab_modal_opts *mo, double H, double omega);
ab_status ab_modal_structural_check(ab_ctx *ctx, const ab_input_model *model, const ab_beam *beam,
                                    const ab_modal_opts *mo, double H);
/* Torsion modes need torsional inertia (docs/input-format.md "Section table"): AB_E_INPUT located at the section
 * table when the columns I_flap and I_lag and the point masses' I_torsion are zero (or absent) everywhere. */
ab_status ab_modal_torsion_inertia_check(ab_ctx *ctx, const ab_input_model *m);

/* Modal assurance criterion between two shapes of length n, weighted by M (M may be NULL: plain). */
double ab_modal_mac(int n, const double *a, const double *b, const ab_fem_matrix *M);

/* ---- sweeps: rotor speed (fan / Campbell diagram) or stiffness factor (H study) ----------------
 * Each point is solved with ab_modal_sym_solve (no re-assembly, no re-analysis, no allocation per
 * point after the first). Branches follow one physical mode across the sweep: at each point the
 * modes are matched to the previous point's by the modal assurance criterion (mass-weighted MAC,
 * greedy by decreasing MAC), so a label never jumps at a crossing or a veering. n_extra more
 * modes than tracked are computed at each point so a branch can be followed when modes reorder. */
typedef struct ab_modal_sweep_opts {
  int n_track;               /* branches followed (default 8) */
  int n_extra;               /* extra modes computed per point for matching (default 4) */
  double mac_warn;           /* a branch whose neighbour MAC drops below this is flagged (default 0.5) */
  double southwell_fraction; /* Southwell fit over the points with Omega <= fraction * max Omega (default 0.35) */
  int max_per_rev;           /* per-rev lines 1..max_per_rev checked for crossings (default 8) */
  /* reduced-basis fast path: full (ARPACK) solves at the first and last points; at the others a Rayleigh-Ritz
   * projection of K(H, Omega) on the span of the modes solved so far and of the first point's modes' change along
   * the sweep, (K - sigma M)^{-1} (dH Ke + d(Omega^2) Komega) x (projections precomputed, so a point costs one
   * small dense eigenproblem and no work of the full size), accepted when every Ritz pair's full-space residual
   * ||K x - omega^2 M x|| / (||K x|| + omega^2 ||M x||) <= residual_tol, else a full solve there enriches the basis. */
  int fast;            /* 1 (default) or 0: a full solve at every point */
  double residual_tol; /* default 1e-4 (eigenvalue error ~ residual^2 / relative gap: about 1e-8 or less) */
  int basis_max;       /* cap on the basis size (default 8 x modes solved) */
  /* 1 (default): a point whose lowest eigenvalue omega^2 of K = H Ke + Omega^2 Komega is negative (below
   * -10 eps (H max Ke_ii/M_ii + Omega^2 max |Komega_ii|/M_ii), the rounding level of a zero) stops the sweep with
   * AB_E_NUMERIC: a static instability (divergence), not a mode; the message names the mode's type, omega^2, the
   * point and the onset, omega^2 interpolated linearly in Omega^2 (or H) between the last stable point and it.
   * 0: negative omega^2 come back as omega < 0 (generic pencils). */
  int static_check;
} ab_modal_sweep_opts;

void ab_modal_sweep_opts_default(ab_modal_sweep_opts *opts);

typedef struct ab_modal_crossing {
  int branch;   /* 0-based branch index */
  int per_rev;  /* the n of the n/rev line */
  double Omega; /* rad/s where omega_branch(Omega) = n Omega (linear between points) */
} ab_modal_crossing;

typedef struct ab_modal_sweep {
  int n_points, n_branches;
  double *Omega;      /* n_points rotor speeds (rad/s) */
  double *H;          /* n_points stiffness factors */
  double *omega;      /* n_points x n_branches (row per point): branch frequency, rad/s */
  double *zeta;       /* n_points x n_branches damping ratio */
  double *energy;     /* n_points x n_branches x AB_BEAM_NKIND */
  double *mac;        /* n_points x n_branches: MAC with the previous point (1 at the first point) */
  char (*label)[8];   /* n_branches: label of the branch at the first point */
  ab_beam_kind *kind; /* n_branches */
  double *southwell;  /* n_branches: K in omega^2 = omega_0^2 + K Omega^2 (small-speed fit; NAN if not fitted) */
  int n_crossings;
  ab_modal_crossing *crossings;
  int n_weak;                          /* branches whose MAC dropped below mac_warn somewhere */
  double seconds_total, seconds_first; /* wall time of the whole sweep and of its first point */
  int n_full;                          /* points solved in full (ARPACK or dense); the rest by the reduced basis */
  int basis_size;                      /* final reduced-basis size */
  double max_residual;                 /* largest residual of any tracked mode over the sweep */
} ab_modal_sweep;

/* Run a sweep over n_points (H[i], Omega[i]) pairs (H or Omega may be NULL: then 1 / 0 everywhere).
 * s must have been created with opts->n_modes >= n_track + n_extra; M and dof_kind as for classify. */
ab_status ab_modal_sweep_run(ab_ctx *ctx, ab_modal_sym *s, const ab_fem_matrix *M, const ab_beam_kind *dof_kind,
                             int n_points, const double *H, const double *Omega, const ab_modal_sweep_opts *opts,
                             ab_modal_sweep **sweep);
void ab_modal_sweep_destroy(ab_modal_sweep **sweep);

/* ---- gyroscopic and damped modes (first-order form; modal/gyro.c) ----------------------------------
 * (s^2 M + s D + K) x = 0, K = H Ke + Omega^2 Komega, D = factor (C + eta M + lambda H Ke + modal) + Omega G,
 * solved with ARPACK dnaupd/dneupd in real shift-invert mode on the first-order pencil, one UMFPACK
 * factorisation of K + sigma D + sigma^2 M per (H, Omega) (symbolic analysis once); dense LAPACKE dggev
 * with opts->method = AB_MODAL_DENSE. Results: omega = |Im s| (damped frequency, rad/s), zeta = -Re s / |s|,
 * omega2 = |s|^2, shapes = real part after a phase rotation that makes the largest component real, M-normalised;
 * residual of the quadratic problem with the complex vector. */
typedef struct ab_modal_damping {
  double factor;      /* multiplies all structural damping (model structure.factors.damping), default 1 */
  double eta, lambda; /* Rayleigh: eta M + lambda (H Ke) (seed 004 eq 3), default 0 */
  int n_zeta;         /* modal ratios: 0 none, 1 = one ratio for every mode, else per mode (lowest first) */
  const double *zeta;
} ab_modal_damping;
void ab_modal_damping_default(ab_modal_damping *d);
/* eta, lambda from two (frequency [Hz], ratio) pairs: zeta(omega) = eta/(2 omega) + lambda omega/2 (seed 004 eq 6). */
ab_status ab_modal_rayleigh_from_pairs(ab_ctx *ctx, double f1, double zeta1, double f2, double zeta2, double *eta,
                                       double *lambda);
/* The model's structural damping (structure.damping, factors.damping) for the gyroscopic/damped solve. *damped (may be
 * NULL) = 1 when the model has any. d->zeta borrows the model. */
ab_status ab_modal_damping_from_model(ab_ctx *ctx, const ab_input_model *m, ab_modal_damping *d, int *damped);

typedef struct ab_modal_gyro ab_modal_gyro;
/* C may be NULL (no discrete dampers). The matrices must outlive the solver. */
ab_status ab_modal_gyro_create(ab_ctx *ctx, const ab_fem_matrix *M, const ab_fem_matrix *Ke,
                               const ab_fem_matrix *Komega, const ab_fem_matrix *G, const ab_fem_matrix *C,
                               const ab_modal_opts *opts, ab_modal_gyro **g);
void ab_modal_gyro_destroy(ab_modal_gyro **g);
/* Whether the modes of beam need the first-order gyroscopic/damped solve (ab_modal_gyro) rather than the symmetric one
 * (ab_modal_sym): when Coriolis coupling is asked for (coriolis), when the model has structural damping (damped, from
 * ab_modal_damping_from_model) or when the beam has a damping matrix (a lag damper; docs/cli.md, docs/theory.md). */
int ab_modal_gyro_needed(const ab_beam *beam, int coriolis, int damped);
/* dp may be NULL (no structural damping besides C). res from ab_modal_result_create(n_dof, >= n_modes). */
ab_status ab_modal_gyro_solve(ab_ctx *ctx, ab_modal_gyro *g, double H, double Omega, const ab_modal_damping *dp,
                              ab_modal_result *res);

/* ---- modal reduction (modal/reduce.c; seed 004 eqs 3-6 and 11-13) -------------------------------
 * The first n modes U (n_dof x n, mass-normalised) of a beam give the reduced blade
 *     M~ q'' + (C~ + Omega G~) q' + (H Ke~ + Omega^2 Komega~) q = U^T F
 * with M~ = U^T M U, Ke~ = U^T Ke U (structural, H = 1), Komega~ = U^T Komega U, G~ = U^T G U (per unit
 * Omega) and C~ the damping (modal ratios: diag(2 zeta omega) at the reference condition; Rayleigh
 * eta M~ + lambda H Ke~ as in the damped modes above, eta and lambda from two (f, zeta) pairs by seed 004 eq 6;
 * plus U^T C U of the beam's discrete dampers; times the model's damping factor).
 * Mode shapes at the aero stations (ab_beam_eval, element shape functions) and load-recovery points
 * (Gauss points of the structural mesh with their mass, plus point masses) for root loads by force
 * summation. A plain struct: it can also be filled by hand (analytic blades in tests) or loaded from an
 * export (issue 7). Matrices n x n column-major; station/point arrays row-major (point k, mode i at
 * [k * n + i]). */
typedef struct ab_modal_reduced {
  int n;                           /* modes kept */
  int n_st;                        /* aero stations */
  int n_lq;                        /* load-recovery (mass) points */
  double omega_ref;                /* rad/s, rotor speed of the modes and of the modal damping */
  double H_ref;                    /* stiffness factor of the modes */
  double root_offset;              /* m, rotor centre to the clamp / hinge */
  double radius;                   /* m, tip */
  double *M, *Ke, *Komega, *G, *C; /* n x n */
  double *freq;                    /* n, rad/s natural frequencies of the kept modes at the reference condition */
  double *st_r;                    /* n_st station radii (m) */
  double *shape_w, *shape_v, *shape_phi, *slope_w, *slope_v; /* n_st x n: flap, lag (m), twist (rad), slopes (-) */
  double *lq_r, *lq_dm;                                      /* n_lq point radius (m) and mass (kg) */
  double *lq_u, *lq_v, *lq_w;                                /* n_lq x n: axial, lag, flap displacement (m) */
  double tip_r;                                              /* m, radius of the tip values below (= radius) */
  double *tip_w, *tip_v, *tip_phi;                           /* n: tip displacement of each mode */
  double *root_vs;   /* n: lag rotation at the root (the lag-hinge angle of a hinged blade) of each mode */
  double lag_damper; /* N m s/rad, the lag damper in C (hinged roots; damping factor applied), 0 = none */
} ab_modal_reduced;

/* Allocate a reduced model with all arrays zeroed; fields n, n_st, n_lq set. */
ab_status ab_modal_reduced_create(ab_ctx *ctx, int n, int n_st, int n_lq, ab_modal_reduced **red);
void ab_modal_reduced_destroy(ab_modal_reduced **red);

typedef struct ab_modal_reduce_opts {
  int n_modes;        /* modes kept; 0 = model reduction.modes, else max_per_rev, else all given */
  double max_per_rev; /* > 0: keep the modes with omega / Omega_ref <= max_per_rev (when n_modes = 0) */
  double H;           /* stiffness factor the modes were computed at (default 1) */
  double omega;       /* rad/s rotor speed the modes were computed at (reference condition) */
  int n_gauss;        /* Gauss points per structural element for load recovery (default 3) */
} ab_modal_reduce_opts;
/* Defaults; with a model: n_modes / max_per_rev from reduction, H from structure.stiffness_factor,
 * omega from rotor.omega (model may be NULL). */
void ab_modal_reduce_opts_default(ab_modal_reduce_opts *opts, const ab_input_model *model);

/* Reduce the beam on `modes` (mass-normalised, e.g. ab_modal_sym_solve at (opts->H, opts->omega)).
 * st_r: n_st aero station radii (m, root offset <= r <= tip). Damping from the model's structure block.
 * AB_E_USAGE when fewer modes are available than asked or a station lies off the blade; AB_E_INPUT
 * (at the damping block) for a Rayleigh pair that does not determine eta and lambda. */
ab_status ab_modal_reduce(ab_ctx *ctx, const ab_beam *beam, const ab_modal_result *modes,
                          const ab_modal_reduce_opts *opts, int n_st, const double *st_r, ab_modal_reduced **red);

#ifdef __cplusplus
}
#endif
#endif /* AB_MODAL_H */
