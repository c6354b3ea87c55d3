/* aeroblade export: the in-memory export (one struct, written and read by export_json.c and export_mat.c,
 * built by export.c from a model and turned back into a rotor by runtime.c). Private to coupling/.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_EXPORT_IMPL_H
#define AB_EXPORT_IMPL_H

#include "export/ab_runtime.h"

/* Numeric arrays of the export, in file order. Matrices are row-major (row i, column j at [i * cols + j]). */
enum {
  EXP_FREQ_HZ,
  EXP_DAMPING,
  EXP_FREQ_UNDAMPED,
  EXP_M,
  EXP_KE,
  EXP_KOMEGA,
  EXP_G,
  EXP_C,
  EXP_STATION_R,
  EXP_STATION_DR,
  EXP_CHORD,
  EXP_TWIST,
  EXP_AC_OFFSET,
  EXP_AIRFOIL_W,
  EXP_SHAPE_W,
  EXP_SHAPE_V,
  EXP_SHAPE_PHI,
  EXP_SLOPE_W,
  EXP_SLOPE_V,
  EXP_NODE_R,
  EXP_NODE_W,
  EXP_NODE_V,
  EXP_NODE_PHI,
  EXP_SS_A,
  EXP_SS_B,
  EXP_SS_C,
  EXP_SS_D,
  EXP_LQ_R,
  EXP_LQ_DM,
  EXP_LQ_U,
  EXP_LQ_V,
  EXP_LQ_W,
  EXP_TIP_W,
  EXP_TIP_V,
  EXP_TIP_PHI,
  EXP_NARRAY
};

/* Numeric meta fields. */
enum {
  EXM_BLADES,
  EXM_RADIUS,
  EXM_ROOT_OFFSET,
  EXM_OMEGA_REF,
  EXM_H,
  EXM_MODES,
  EXM_STATIONS,
  EXM_NODES,
  EXM_LOAD_POINTS,
  EXM_OUTPUTS,
  EXM_N_AIRFOILS,
  EXM_PRECONE_DEG,
  EXM_DPSI_DEG,
  EXM_REVS,
  EXM_DENSITY,
  EXM_SOUND_SPEED,
  EXM_MU,
  EXM_SHAFT_TILT_DEG,
  EXM_COLLECTIVE_DEG,
  EXM_CYCLIC_C_DEG,
  EXM_CYCLIC_S_DEG,
  EXM_TIP_LOSS_B,
  EXM_TIP_LOSS_PRANDTL,
  EXM_INFLOW_HARMONICS,
  EXM_INFLOW_POLYNOMIALS,
  EXM_GROUND_HEIGHT,
  EXM_LINEAR,
  EXM_CL_ALPHA,
  EXM_CL0,
  EXM_CD0,
  EXM_CD1,
  EXM_CD2,
  EXM_CM0,
  EXM_FORMAT_VERSION,
  /* optional (0 when an export lacks them): the rotor speed as a degree of freedom */
  EXM_ROTOR_INERTIA,
  EXM_SPEED_DOF,
  EXM_GOVERNOR_GAIN,
  EXM_GOVERNOR_INTEGRAL,
  EXM_GOVERNOR_TORQUE_MAX,
  EXM_NNUM
};

/* String meta fields. */
enum {
  EXS_VERSION,
  EXS_MODEL,
  EXS_SHA256,
  EXS_CREATED,
  EXS_UNITS,
  EXS_FRAMES,
  EXS_ROOT_TYPE,
  EXS_ELEMENT,
  EXS_INFLOW,
  EXS_CONTENT_SHA256,
  EXS_NSTR
};

#define AB_EXPORT_FORMAT_VERSION 1
#define AB_EXPORT_MAX_MODES 64
#define AB_EXPORT_MAX_COUNT 100000 /* stations, nodes, load points, table sizes: bound on a corrupt file */
#define AB_EXPORT_NAME_MAX 64

typedef struct ab_exp_table {
  int n_alpha, n_mach;
  double *alpha; /* deg */
  double *mach;
  double *val; /* n_alpha x n_mach row-major */
} ab_exp_table;

typedef struct ab_exp_airfoil {
  char name[AB_EXPORT_NAME_MAX];
  ab_exp_table t[3]; /* CL, CD, CM */
} ab_exp_airfoil;

typedef struct ab_exp {
  int n, ns, nn, nl, p, naf; /* modes, stations, nodes, load points, outputs, airfoils */
  double num[EXM_NNUM];
  char *str[EXS_NSTR];
  double *arr[EXP_NARRAY];
  char **st_airfoil, **st_airfoil_out; /* ns names each */
  char **outputs;                      /* p names */
  ab_exp_airfoil *af;                  /* naf */
  size_t file_bytes;                   /* size of the file read (readers: bound on the sizes in meta) */
  const ab_coupling_lti *lti;          /* writers: the linear model to add (lti_* items), or NULL; not read back */
} ab_exp;

/* Names (file keys) and shapes. */
extern const char *const ab_export_array_name[EXP_NARRAY];
extern const char *const ab_export_num_name[EXM_NNUM];
extern const char *const ab_export_str_name[EXS_NSTR];
extern const char *const ab_export_table_field[3][3]; /* [CL/CD/CM][alpha, mach, values] */
/* rows / cols of array k for the sizes in e; *is_vec = 1 for a vector (cols = 1). */
void ab_export_array_shape(const ab_exp *e, int k, int *rows, int *cols, int *is_vec);

/* Allocate all arrays and name lists for the sizes e->n, ns, nn, nl, p, naf (zeroed). */
ab_status ab_export_alloc(ab_ctx *ctx, ab_exp *e);
void ab_export_clear(ab_exp *e);
/* Sizes from the numeric meta (validated: bounds of a sane export, and no more numbers than the file can hold
 * at min_bytes bytes per number when e->file_bytes is set); `path` for messages. */
ab_status ab_export_sizes_from_meta(ab_ctx *ctx, ab_exp *e, const char *path, int min_bytes);
/* Content checks after reading (finite numbers, increasing stations, table grids): `path` for messages. */
ab_status ab_export_validate(ab_ctx *ctx, const ab_exp *e, const char *path);

/* The linear model's items under names prefixed by `prefix` ("lti_" in an export, "" in a linearize file): add them
 * to the JSON object (0: out of memory) / write them to the open MAT file (0: failure). */
#define AB_LTI_FORM_TEXT                                                                                        \
  "x' = A x + B u, y = C x + D u: deviations from the operating point (y0); states in multiblade coordinates; " \
  "time-averaged over the periodic orbit when averaged is true, exact (hover of an axisymmetric rotor) otherwise"
#define AB_LTI_UNITS "SI: inputs u v w m/s, p q r rad/s, controls rad; outputs N, N m, rad; states modal, 1/s"
struct cJSON;
int ab_export_lti_json(struct cJSON *obj, const ab_coupling_lti *L, const char *prefix, const char *model_path);
int ab_export_lti_mat(ab_ctx *ctx, void *mat, const ab_coupling_lti *L, const char *prefix, const char *model_path);
ab_status ab_export_lti_write_json(ab_ctx *ctx, const ab_coupling_lti *L, const char *model_path, const char *path);
ab_status ab_export_lti_write_mat(ab_ctx *ctx, const ab_coupling_lti *L, const char *model_path, const char *path);

/* SHA-256 over the whole content (every number as its 8 IEEE bytes, every string with its length, in file
 * order; meta.content_sha256 itself excluded): the writers store it, the readers check it, so a flipped byte
 * in a number or a name is reported instead of loaded. */
ab_status ab_export_digest(ab_ctx *ctx, const ab_exp *e, char hex[65]);
/* Reader side: compare the stored digest with the content's (AB_E_INPUT on mismatch). */
ab_status ab_export_check_digest(ab_ctx *ctx, const ab_exp *e, const char *path);

ab_status ab_export_write_json(ab_ctx *ctx, const ab_exp *e, const char *path);
ab_status ab_export_read_json(ab_ctx *ctx, const char *path, const char *text, size_t len, ab_exp *e);
ab_status ab_export_write_mat(ab_ctx *ctx, const ab_exp *e, const char *path);
ab_status ab_export_read_mat(ab_ctx *ctx, const char *path, ab_exp *e);
/* Structural check of a MAT v5 file (export/mat5_check.c): every element self-consistent, so that libmatio
 * can read it without trusting a corrupt count. AB_E_INPUT with the byte offset of the first problem. */
ab_status ab_export_mat5_check(ab_ctx *ctx, const char *path);
ab_status ab_export_mat5_check_buffer(ab_ctx *ctx, const char *path, const unsigned char *b, size_t n);
/* Read any export (JSON or MAT by content). */
ab_status ab_export_read(ab_ctx *ctx, const char *path, ab_exp *e);
/* Build the export of a model (export.c). */
ab_status ab_export_build(ab_ctx *ctx, const ab_input_model *model, const ab_coupling_export_opts *opts, ab_exp *e);

#endif
