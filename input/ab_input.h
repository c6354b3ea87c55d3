/* aeroblade input: readers of the model file (YAML), the section table (CSV), C81 airfoil tables and
 * NREL BModes files, producing plain validated definition structs in SI units.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * File format: docs/input-format.md. Everything here is *definition*: plain data, no solver
 * state. Units are converted at this boundary: angles are stored in radians, rotor speed in rad/s.
 * Every item remembers where it came from (ab_srcloc: file:line:col) so that later modules can
 * point a user at the offending line. The file-name strings the locations point to are owned by
 * the definition and live until it is destroyed.
 *
 * Readers report every problem they find (up to the context's limit), each as
 * `file:line:col: error: <what is wrong>, expected <value and unit>`, and return AB_E_INPUT.
 * A definition is returned only when there is no error.
 */
#ifndef AB_INPUT_H
#define AB_INPUT_H

#include "core/ab_core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------
 * Section table (docs/input-format.md "Section table"). Columns indexed by ab_input_col. */
typedef enum ab_input_col {
  AB_INPUT_COL_R = 0,         /* m, radius from the rotor centre (required) */
  AB_INPUT_COL_MASS,          /* kg/m (required) */
  AB_INPUT_COL_EI_FLAP,       /* N m^2 (required) */
  AB_INPUT_COL_EI_LAG,        /* N m^2 (required) */
  AB_INPUT_COL_GJ,            /* N m^2 (required) */
  AB_INPUT_COL_EA,            /* N (required) */
  AB_INPUT_COL_GA_FLAP,       /* N, kappa G A for flap bending; absent = shear rigid */
  AB_INPUT_COL_GA_LAG,        /* N, kappa G A for lag bending; absent = shear rigid */
  AB_INPUT_COL_I_FLAP,        /* kg m, mass moment of inertia per length for flap rotation */
  AB_INPUT_COL_I_LAG,         /* kg m, same for lag rotation; torsional inertia = I_flap + I_lag */
  AB_INPUT_COL_TWIST,         /* rad (file: deg), structural twist, nose-up positive */
  AB_INPUT_COL_CG_OFFSET,     /* m, centre of mass ahead of the elastic axis */
  AB_INPUT_COL_TC_OFFSET,     /* m, tension centre ahead of the elastic axis */
  AB_INPUT_COL_SC_OFFSET,     /* m, shear centre ahead of the reference axis */
  AB_INPUT_COL_INERTIA_TWIST, /* rad (file: deg), principal mass-axis angle; absent = twist */
  AB_INPUT_COL_KA2,           /* m^2, area polar radius of gyration squared about the tension centre */
  AB_INPUT_COL_CHORD,         /* m (aero only) */
  AB_INPUT_COL_AC_OFFSET,     /* m, aerodynamic centre ahead of the elastic axis */
  AB_INPUT_NCOL
} ab_input_col;

/* Column name as in the file ("EI_flap"), unit text ("N m^2") for messages. */
const char *ab_input_col_name(ab_input_col c);
const char *ab_input_col_unit(ab_input_col c);

typedef struct ab_input_sections {
  int n;                            /* number of stations (>= 2) */
  double *col[AB_INPUT_NCOL];       /* col[c][i]: value at station i, SI (angles rad); NULL = column absent */
  char **airfoil;                   /* airfoil name per station, or NULL when the column is absent */
  ab_srcloc *row_loc;               /* location of each station's row (n entries) */
  ab_srcloc col_loc[AB_INPUT_NCOL]; /* location of each column header (line 0 when absent) */
  ab_srcloc airfoil_loc;            /* location of the airfoil column header */
  ab_srcloc loc;                    /* where the table was named (the `sections:` key) */
  char *path;                       /* file the table was read from (ab_strdup'ed; the row/column locations
                                       point into it), NULL for an inline table; freed by ab_input_sections_clear */
  /* Fully populated 6x6 section matrices (a BeamDyn blade import, docs/input-format.md "BeamDyn blade"), or NULL:
   * n x 36 row-major each, in BeamDyn's order and section frame (1, 2 shear along the section x (flapwise) and y
   * (edgewise, toward the trailing edge), 3 axial, 4, 5 bending about x and y, 6 torsion; x, y rotated by the
   * structural twist). K6: N, N m, N m^2; M6: kg/m, kg, kg m. When present the Timoshenko element uses them in place
   * of the stiffness and inertia columns, which then hold their diagonal values (mass, EA, EI_lag = K44, EI_flap =
   * K55, GJ, I_flap, I_lag) for checks and summaries. Freed by ab_input_sections_clear. */
  double *K6, *M6;
  int shear_rigid; /* 1: the 6x6 sections are taken shear-rigid (gamma = 0: the Euler-Bernoulli limit of ElastoDyn and
                      BModes; blade.sections.shear: rigid); 0 (default): their shear stiffness K11, K22 is used */
} ab_input_sections;

/* ---------------------------------------------------------------------------------------------
 * Model definition. */
#define AB_INPUT_MAX_BLADES 16

typedef enum ab_input_root_type { AB_INPUT_ROOT_CLAMPED = 0, AB_INPUT_ROOT_HINGED = 1 } ab_input_root_type;

typedef struct ab_input_root {
  ab_input_root_type type;
  double offset;                        /* m, rotor centre to clamp / hinge */
  int has_pitch_spring;                 /* clamped: torsion spring at the root instead of a torsion clamp */
  double pitch_spring;                  /* N m/rad */
  double flap_spring;                   /* N m/rad, hinged only */
  double lag_spring;                    /* N m/rad, hinged only */
  double lag_damper;                    /* N m s/rad, hinged only */
  int n_lag_dampers;                    /* entries of lag_dampers given (0: not given, every damper working) */
  int lag_dampers[AB_INPUT_MAX_BLADES]; /* per blade: 1 working, 0 inoperative */
  ab_srcloc loc, dampers_loc;
} ab_input_root;

typedef struct ab_input_point_mass {
  double r;         /* m from the rotor centre */
  double mass;      /* kg */
  double cg_offset; /* m, ahead of the elastic axis */
  double I_flap;    /* kg m^2 */
  double I_lag;     /* kg m^2 */
  double I_torsion; /* kg m^2 */
  ab_srcloc loc;
} ab_input_point_mass;

typedef enum ab_input_damping_model {
  AB_INPUT_DAMPING_NONE = 0,
  AB_INPUT_DAMPING_MODAL = 1,
  AB_INPUT_DAMPING_RAYLEIGH = 2
} ab_input_damping_model;

typedef struct ab_input_damping {
  ab_input_damping_model model;
  int n_ratio;                 /* modal: number of ratios given (1 = same for all modes) */
  double *ratio;               /* modal: damping ratios (-) */
  int rayleigh_from_pairs;     /* rayleigh: 1 when f1/zeta1/f2/zeta2 were given, 0 when eta/lambda */
  double eta;                  /* rayleigh: 1/s, C = eta M + lambda K (seed 004 eq 3) */
  double lambda;               /* rayleigh: s */
  double f1, zeta1, f2, zeta2; /* rayleigh pairs (Hz, -) as given */
  ab_srcloc loc;
} ab_input_damping;

typedef struct ab_input_structure {
  double stiffness_factor;                  /* H (default 1): multiplies structural stiffness only */
  double f_flap, f_lag, f_torsion, f_axial; /* per-direction stiffness factors (default 1) */
  double f_mass, f_damping;                 /* mass and damping factors (default 1) */
  ab_input_damping damping;
  ab_srcloc loc;
} ab_input_structure;

typedef enum ab_input_inflow_model {
  AB_INPUT_INFLOW_UNIFORM = 0,
  AB_INPUT_INFLOW_PETERS_HAQUANG = 1,
  AB_INPUT_INFLOW_PETERS_HE = 2
} ab_input_inflow_model;

typedef struct ab_input_airfoil_ref {
  char *name; /* name used in the sections' airfoil column */
  char *path; /* C81 file path, resolved relative to the model file */
  ab_srcloc loc;
} ab_input_airfoil_ref;

typedef struct ab_input_aero {
  int present;  /* 1 when the aero block exists */
  int stations; /* blade-element stations per blade (default 20) */
  int n_airfoils;
  ab_input_airfoil_ref *airfoils;
  int has_linear;                           /* 1: analytic coefficients instead of tables (seed 004 eqs 23-25) */
  double cl_alpha, cl0, cd0, cd1, cd2, cm0; /* per rad */
  int tip_loss_prandtl;                     /* 1: Prandtl tip loss; 0: B factor */
  double tip_loss_B;                        /* B factor (default 1 = none) */
  ab_input_inflow_model inflow;
  int harmonics;        /* peters-he: highest harmonic (default 4) */
  int polynomials;      /* peters-he: radial shape functions in the zeroth harmonic (default 4) */
  double ground_height; /* hub height above ground / R; 0 = out of ground effect */
  ab_srcloc loc, inflow_loc;
  /* in-memory airfoil tables (NULL: none): tables[i], when not NULL, is airfoils[i]'s table, used by the airfoil
   * set instead of reading airfoils[i].path (which then only names the source). Borrowed (ab_input_c81_create;
   * the owner frees them after the model and every object made from it); ab_input_model_destroy ignores them. */
  const struct ab_input_c81 *const *tables;
} ab_input_aero;

typedef struct ab_input_operating {
  double density;     /* kg/m^3 (default 1.225) */
  double sound_speed; /* m/s (default 340.3) */
  double mu;          /* advance ratio (default 0) */
  double shaft_tilt;  /* rad, positive nose-down */
  double collective;  /* rad, at the blade root */
  double cyclic_c;    /* rad, theta_1c */
  double cyclic_s;    /* rad, theta_1s */
  int has_trim;
  double trim_ct; /* trim target thrust coefficient */
  ab_srcloc loc;
} ab_input_operating;

/* Rigid-body degrees of freedom under the hub (the `body:` block): hub in-plane translation x (aft), y (starboard),
 * fuselage pitch (about y) and roll (about x) about the centre of mass, the hub hub_height above it. */
typedef enum ab_input_body_dof {
  AB_INPUT_BODY_X = 0,
  AB_INPUT_BODY_Y = 1,
  AB_INPUT_BODY_PITCH = 2,
  AB_INPUT_BODY_ROLL = 3,
  AB_INPUT_BODY_NDOF = 4
} ab_input_body_dof;

/* How the rotor speed behaves in the loop (rotor.speed_dof). */
typedef enum ab_input_speed_dof {
  AB_INPUT_SPEED_FIXED = 0,   /* prescribed (default) */
  AB_INPUT_SPEED_FREE = 1,    /* autorotation: no drive torque */
  AB_INPUT_SPEED_GOVERNED = 2 /* PI governor on the speed error, torque limited */
} ab_input_speed_dof;
/* Name "fixed" / "free" / "governed". */
const char *ab_input_speed_dof_name(int d);

typedef struct ab_input_body {
  int present;                          /* 1 when the block exists */
  int active[AB_INPUT_BODY_NDOF];       /* 1 for the dofs listed */
  double mass[AB_INPUT_BODY_NDOF];      /* x, y: kg (blades excluded); pitch, roll: kg m^2 about the c.m. */
  double stiffness[AB_INPUT_BODY_NDOF]; /* N/m (x, y), N m/rad (pitch, roll) */
  double damping[AB_INPUT_BODY_NDOF];   /* N s/m, N m s/rad */
  double hub_height;                    /* m, hub above the centre of mass */
  ab_srcloc loc;
} ab_input_body;

/* Name of a body dof ("x", "y", "pitch", "roll"). */
const char *ab_input_body_dof_name(ab_input_body_dof d);

typedef struct ab_input_model {
  char *path; /* the model file as given */
  char *dir;  /* its directory (for relative paths) */
  char *name; /* free text (may be empty) */

  struct {
    int blades;     /* >= 1 */
    double radius;  /* m */
    double omega;   /* rad/s (from speed_rpm or speed) */
    double precone; /* rad */
    /* rotor speed as a degree of freedom: inertia of hub and drive train about the shaft without the blades
     * (kg m^2), speed_dof (ab_input_speed_dof), the governor's PI gains (N m per rad/s, N m per rad) and torque
     * limit (N m) */
    double inertia;
    int speed_dof;
    double gov_gain, gov_integral, gov_torque_max;
    ab_srcloc loc, omega_loc, speed_dof_loc;
  } rotor;

  ab_input_root root;
  double pitch; /* rad, root geometric pitch used for the structural modes */

  int n_elements; /* uniform mesh from root offset to tip (0 when explicit nodes are given) */
  int n_nodes;    /* explicit nodes: count and radii (m), else 0 / NULL */
  double *nodes;
  ab_srcloc mesh_loc;

  ab_input_sections sections;

  int n_point_masses;
  ab_input_point_mass *point_masses;

  ab_input_structure structure;

  int modes_print; /* BModes modepr (.bmi only; 0 = not given): the number of modes BModes prints, the default
                      number of modes of the modal commands (modes, fan, hstudy) when neither --modes nor a
                      reduction block gives one */

  struct {
    int modes;          /* modes kept (0 = not given) */
    double max_per_rev; /* or a per-rev cut-off (0 = not given) */
    ab_srcloc loc;
  } reduction;

  ab_input_aero aero;
  ab_input_operating operating;
  ab_input_body body;

  struct {
    double dpsi; /* rad (default 2 deg) */
    int revs;    /* default 20 */
    ab_srcloc loc;
  } simulation;

  /* Name of the source format: "yaml" or "bmi" (an imported BModes file). */
  const char *format;
} ab_input_model;

/* Read a model: a YAML file (docs/input-format.md) or, when the name ends in .bmi, an NREL BModes
 * main input file with its section-properties file (read with BModes conventions). On AB_E_INPUT
 * the context holds one record per problem found, each with its location. */
ab_status ab_input_model_read(ab_ctx *ctx, const char *path, ab_input_model **model);
/* Parse a YAML model held in memory (`name` is used in locations and to resolve relative paths). */
ab_status ab_input_model_read_string(ab_ctx *ctx, const char *name, const char *text, size_t len,
                                     ab_input_model **model);
void ab_input_model_destroy(ab_input_model **model);

/* Reader options (defaults from ab_input_opts_default). */
typedef struct ab_input_opts {
  double span_rtol; /* relative tolerance (of the rotor radius) within which the first station / node must
                       equal the root offset and the last the radius (default 1e-9) */
} ab_input_opts;
void ab_input_opts_default(ab_input_opts *opts);
/* As ab_input_model_read / _read_string with explicit options (opts NULL = defaults). */
ab_status ab_input_model_read_opts(ab_ctx *ctx, const char *path, const ab_input_opts *opts, ab_input_model **model);
ab_status ab_input_model_read_string_opts(ab_ctx *ctx, const char *name, const char *text, size_t len,
                                          const ab_input_opts *opts, ab_input_model **model);

/* Read a section table CSV on its own (used by the model reader; public for tools and tests).
 * Unknown columns are an error. Validates: required columns present, stations strictly increasing,
 * positive mass and stiffnesses, finite numbers. */
ab_status ab_input_sections_read(ab_ctx *ctx, const char *path, ab_input_sections *out);
void ab_input_sections_clear(ab_input_sections *s);

/* Read a BeamDyn primary input file (key points, BldFile) or blade file (6x6 matrices per station) as a section table
 * from root to tip [m from the rotor centre] (docs/input-format.md "BeamDyn blade"): out->K6, out->M6 and the
 * diagonal engineering columns. AB_E_INPUT (every problem reported with its file:line:col), AB_E_USAGE, AB_E_NOMEM. */
ab_status ab_input_beamdyn_read(ab_ctx *ctx, const char *path, double root, double tip, ab_input_sections *out);

/* A libfyaml diagnostic object that collects the parser's errors (for file:line:col records) and prints nothing, for
 * readers of other YAML files (study files); NULL when libfyaml cannot make one. The caller destroys it
 * (fy_diag_destroy). */
struct fy_diag;
struct fy_diag *ab_input_yaml_diag_create(void);

/* Import an NREL BModes .bmi (and its section file) into a model definition. */
ab_status ab_input_bmodes_read(ab_ctx *ctx, const char *path, ab_input_model **model);

/* Write a model definition as aeroblade YAML + sections CSV into directory `dir`
 * (files <stem>.yaml and <stem>_sections.csv, written atomically). */
ab_status ab_input_model_write(ab_ctx *ctx, const ab_input_model *model, const char *dir, const char *stem);

/* ---------------------------------------------------------------------------------------------
 * C81 airfoil tables (docs/input-format.md "C81 airfoil tables"). Plain data; interpolation is in aero/. */
typedef struct ab_input_c81_block {
  int n_mach, n_alpha;
  double *mach;  /* n_mach, increasing */
  double *alpha; /* n_alpha, rad (file: deg), increasing */
  double *val;   /* n_alpha x n_mach, row-major: val[i * n_mach + j] at alpha[i], mach[j] */
} ab_input_c81_block;

typedef struct ab_input_c81 {
  char name[31]; /* the 30-character name, trailing blanks removed */
  ab_input_c81_block cl, cd, cm;
  char *path;
} ab_input_c81;

ab_status ab_input_c81_read(ab_ctx *ctx, const char *path, ab_input_c81 **table);
ab_status ab_input_c81_read_string(ab_ctx *ctx, const char *name, const char *text, size_t len, ab_input_c81 **table);
void ab_input_c81_destroy(ab_input_c81 **table);
/* An in-memory table from the numbers a C81 file holds (no file, no text): name (at most 30 characters) and the
 * CL, CD, CM blocks (src[0..2]: n_mach >= 1 increasing Mach numbers, n_alpha >= 1 increasing angles in rad,
 * n_alpha x n_mach finite values, row-major), all copied. `source` names the origin in messages and is kept as
 * table->path (NULL: "<memory>"). No C81 layout limit applies (more than 99 angles or Mach numbers are fine).
 * AB_E_INPUT (message names the source, table, block and entry) for an empty block, a non-finite or non-increasing
 * Mach number or angle, a non-finite value or a long name; AB_E_USAGE for NULL arguments; AB_E_NOMEM. */
ab_status ab_input_c81_create(ab_ctx *ctx, const char *source, const char *name, const ab_input_c81_block src[3],
                              ab_input_c81 **table);

#ifdef __cplusplus
}
#endif
#endif /* AB_INPUT_H */
