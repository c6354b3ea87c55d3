/* aeroblade input: write a model definition as aeroblade YAML + sections CSV (docs/input-format.md).
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * <dir>/<stem>.yaml and <dir>/<stem>_sections.csv, each written atomically (ab_atomic_file_*): nothing partial
 * ever appears under the target names. Numbers are printed with the fewest digits (15, 16 or 17) that read back
 * to the same double, so SI values round-trip exactly; angles go back to degrees and the rotor speed to speed_rpm
 * as the shortest decimal that the reader's multiplication (x * AB_DEG, x * AB_RPM) turns back into the same
 * double: exact, and free of the noise of a plain division (12.1 rpm, not 12.100000000000001). The speed goes
 * as `speed` (rad/s) instead when that is shorter or no rpm decimal is exact.
 * Blocks that only hold defaults (structure, operating, simulation) are left out. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input/ab_input.h"

/* Section-table column names: as in docs/input-format.md, in ab_input_col order. */
static const char *const COL_NAME[AB_INPUT_NCOL] = {"r",     "mass",      "EI_flap",   "EI_lag",    "GJ",
                                                    "EA",    "GA_flap",   "GA_lag",    "I_flap",    "I_lag",
                                                    "twist", "cg_offset", "tc_offset", "sc_offset", "inertia_twist",
                                                    "kA2",   "chord",     "ac_offset"};
static const char *const COL_UNIT[AB_INPUT_NCOL] = {"m", "kg/m", "N m^2", "N m^2", "N m^2", "N",
                                                    "N", "N",    "kg m",  "kg m",  "deg",   "m",
                                                    "m", "m",    "deg",   "m^2",   "m",     "m"};

static int col_is_angle(int c) { return c == AB_INPUT_COL_TWIST || c == AB_INPUT_COL_INERTIA_TWIST; }

/* The SI value x written in the unit `unit` (AB_DEG, AB_RPM; 1 for SI): the shortest of %.15g, %.16g, %.17g of
 * x / unit, or of a neighbour of it one unit in the last place away, that the reader's strtod(s) * unit (input/model.c,
 * input/sections.c) turns back into x exactly, never "-0". Not simply x / unit: 12.1 rpm read as 12.1 * AB_RPM
 * and divided back gives 12.100000000000001, the noise a converted model would otherwise carry. When no decimal
 * reproduces x (no double times unit rounds to it), the nearest: 17 digits of x / unit, and put_num returns 0. */
static int put_num(char *buf, size_t n, double x, double unit) {
  double v = x / unit, cand[3];
  if (x == 0.0) x = v = 0.0;
  cand[0] = v;
  cand[1] = nextafter(v, INFINITY);
  cand[2] = nextafter(v, -INFINITY);
  for (int prec = 15; prec <= 17; prec++) {
    for (int k = 0; k < 3; k++) {
      snprintf(buf, n, "%.*g", prec, cand[k]);
      if (strtod(buf, NULL) * unit == x) return 1;
    }
  }
  snprintf(buf, n, "%.17g", v);
  return 0;
}

static const char *num_in(char *buf, size_t n, double x, double unit) {
  put_num(buf, n, x, unit);
  return buf;
}

/* Shortest of %.15g, %.16g, %.17g that reads back to x (never "-0"). */
static const char *num(char *buf, size_t n, double x) { return num_in(buf, n, x, 1.0); }

/* A YAML double-quoted scalar. */
static void put_quoted(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
    if (*p == '"' || *p == '\\')
      fprintf(f, "\\%c", *p);
    else if (*p == '\n')
      fputs("\\n", f);
    else if (*p == '\t')
      fputs("\\t", f);
    else if (*p < 0x20)
      fprintf(f, "\\x%02x", *p);
    else
      fputc(*p, f);
  }
  fputc('"', f);
}

/* One comment line per line of free text (a title may hold anything). */
static void put_comment_text(FILE *f, const char *prefix, const char *s) {
  fputs(prefix, f);
  for (const char *p = s ? s : ""; *p; p++) {
    if (*p == '\n' || *p == '\r')
      fputc(' ', f);
    else
      fputc(*p, f);
  }
  fputc('\n', f);
}

static char *join(ab_ctx *ctx, const char *dir, const char *stem, const char *suffix) {
  size_t nd = strlen(dir), ns = strlen(stem), nx = strlen(suffix);
  char *p = ab_malloc(ctx, nd + ns + nx + 2);
  if (!p) return NULL;
  memcpy(p, dir, nd);
  p[nd] = '/';
  memcpy(p + nd + 1, stem, ns);
  memcpy(p + nd + 1 + ns, suffix, nx + 1);
  return p;
}

static int structure_is_default(const ab_input_structure *s) {
  return s->stiffness_factor == 1.0 && s->f_flap == 1.0 && s->f_lag == 1.0 && s->f_torsion == 1.0 &&
         s->f_axial == 1.0 && s->f_mass == 1.0 && s->f_damping == 1.0 && s->damping.model == AB_INPUT_DAMPING_NONE;
}

static int operating_is_default(const ab_input_operating *o) {
  return o->density == 1.225 && o->sound_speed == 340.3 && o->mu == 0.0 && o->shaft_tilt == 0.0 &&
         o->collective == 0.0 && o->cyclic_c == 0.0 && o->cyclic_s == 0.0 && !o->has_trim;
}

static ab_status write_csv(ab_ctx *ctx, const ab_input_model *m, FILE *f) {
  ab_status st = AB_OK;
  const ab_input_sections *s = &m->sections;
  char b[40];
  int first = 1;
  fprintf(f, "# aeroblade %s section table, written with the model file next to it\n", AB_VERSION_STRING);
  put_comment_text(f, "# source: ", m->path);
  fputs("# units:", f);
  for (int c = 0; c < AB_INPUT_NCOL; c++)
    if (s->col[c]) fprintf(f, " %s [%s]", COL_NAME[c], COL_UNIT[c]);
  fputs(s->airfoil ? " airfoil [name]\n" : "\n", f);
  if (m->format && strcmp(m->format, "bmi") == 0)
    fputs(
        "# from BModes (docs/bmodes.md): r = hub_rad + sec_loc (radius - hub_rad); multipliers applied;\n"
        "# twist = -str_tw, inertia_twist = -tw_iner, cg/sc/tc_offset = -cg/sc/tc_offst (wind-turbine signs\n"
        "# to the rotorcraft frame: x out, y toward the leading edge, z up = thrust)\n",
        f);
  for (int c = 0; c < AB_INPUT_NCOL; c++) {
    if (!s->col[c]) continue;
    fprintf(f, "%s%s", first ? "" : ",", COL_NAME[c]);
    first = 0;
  }
  if (s->airfoil) fputs(",airfoil", f);
  fputc('\n', f);
  for (int i = 0; i < s->n; i++) {
    first = 1;
    for (int c = 0; c < AB_INPUT_NCOL; c++) {
      double v;
      if (!s->col[c]) continue;
      v = s->col[c][i];
      fprintf(f, "%s%s", first ? "" : ",", num_in(b, sizeof b, v, col_is_angle(c) ? AB_DEG : 1.0));
      first = 0;
    }
    if (s->airfoil) {
      const char *a = s->airfoil[i] ? s->airfoil[i] : "";
      AB_CHECK_AT(strpbrk(a, ",\"\n\r#") == NULL, AB_E_INPUT, s->row_loc ? s->row_loc[i] : AB_SRCLOC_NONE,
                  "airfoil name \"%s\" cannot be written to a CSV table (it holds a comma, quote, '#' or line end)", a);
      fprintf(f, ",%s", a);
    }
    fputc('\n', f);
  }
cleanup:
  return st;
}

static ab_status write_yaml(ab_ctx *ctx, const ab_input_model *m, const char *csv_name, FILE *f) {
  ab_status st = AB_OK;
  char b[40];
  const ab_input_structure *s = &m->structure;
  const ab_input_aero *a = &m->aero;
  const ab_input_operating *o = &m->operating;
  int is_bmi = m->format && strcmp(m->format, "bmi") == 0;

  fprintf(f, "# aeroblade %s model (docs/input-format.md), written by ab_input_model_write\n", AB_VERSION_STRING);
  put_comment_text(f, "# source: ", m->path);
  fprintf(f, "# source format: %s\n", m->format ? m->format : "unknown");
  if (is_bmi)
    fputs(
        "# Imported from an NREL BModes v3.00 input with BModes's conventions (docs/bmodes.md): radius and\n"
        "# hub_rad along the coned blade axis; the blade clamped at hub_rad (hub_conn = 1); rot_rpm * rpm_mult;\n"
        "# pitch = -bl_thp and twist = -str_tw (toward feather = nose-down); offsets negated (BModes measures them\n"
        "# toward the trailing edge); the ten property multipliers applied; el_loc -> nodes; the tip mass -> a\n"
        "# point mass at the tip. BModes has no blade count: blades = 1 (one blade analysed).\n",
        f);
  fputs("name: ", f);
  put_quoted(f, m->name);
  fputs("\nrotor:\n", f);
  fprintf(f, "  blades: %d\n", m->rotor.blades);
  fprintf(f, "  radius: %s\n", num(b, sizeof b, m->rotor.radius));
  { /* rpm, unless rad/s is exact with fewer digits (a model given in rad/s) or no rpm gives this speed exactly */
    char rad[40];
    if (put_num(b, sizeof b, m->rotor.omega, AB_RPM) && strlen(b) <= strlen(num(rad, sizeof rad, m->rotor.omega)))
      fprintf(f, "  speed_rpm: %s\n", b);
    else
      fprintf(f, "  speed: %s\n", num(rad, sizeof rad, m->rotor.omega));
  }
  fprintf(f, "  precone: %s\n", num_in(b, sizeof b, m->rotor.precone, AB_DEG));

  fputs("blade:\n  root:\n", f);
  fprintf(f, "    type: %s\n", m->root.type == AB_INPUT_ROOT_HINGED ? "hinged" : "clamped");
  fprintf(f, "    offset: %s\n", num(b, sizeof b, m->root.offset));
  if (m->root.has_pitch_spring) fprintf(f, "    pitch_spring: %s\n", num(b, sizeof b, m->root.pitch_spring));
  if (m->root.type == AB_INPUT_ROOT_HINGED) {
    fprintf(f, "    flap_spring: %s\n", num(b, sizeof b, m->root.flap_spring));
    fprintf(f, "    lag_spring: %s\n", num(b, sizeof b, m->root.lag_spring));
    fprintf(f, "    lag_damper: %s\n", num(b, sizeof b, m->root.lag_damper));
  }
  fprintf(f, "  pitch: %s\n", num_in(b, sizeof b, m->pitch, AB_DEG));
  if (m->n_nodes > 0 && m->nodes) {
    fputs("  nodes: [", f);
    for (int i = 0; i < m->n_nodes; i++) fprintf(f, "%s%s", i ? ", " : "", num(b, sizeof b, m->nodes[i]));
    fputs("]\n", f);
  } else {
    fprintf(f, "  elements: %d\n", m->n_elements);
  }
  fputs("  sections: ", f);
  put_quoted(f, csv_name);
  fputc('\n', f);
  if (m->n_point_masses > 0) {
    fputs("  point_masses:\n", f);
    for (int i = 0; i < m->n_point_masses; i++) {
      const ab_input_point_mass *p = &m->point_masses[i];
      fprintf(f, "    - {r: %s", num(b, sizeof b, p->r));
      fprintf(f, ", mass: %s", num(b, sizeof b, p->mass));
      fprintf(f, ", cg_offset: %s", num(b, sizeof b, p->cg_offset));
      fprintf(f, ", I_flap: %s", num(b, sizeof b, p->I_flap));
      fprintf(f, ", I_lag: %s", num(b, sizeof b, p->I_lag));
      fprintf(f, ", I_torsion: %s}\n", num(b, sizeof b, p->I_torsion));
    }
  }

  if (!structure_is_default(s)) {
    const ab_input_damping *d = &s->damping;
    fputs("structure:\n", f);
    fprintf(f, "  stiffness_factor: %s\n", num(b, sizeof b, s->stiffness_factor));
    fprintf(f, "  factors: {flap: %s", num(b, sizeof b, s->f_flap));
    fprintf(f, ", lag: %s", num(b, sizeof b, s->f_lag));
    fprintf(f, ", torsion: %s", num(b, sizeof b, s->f_torsion));
    fprintf(f, ", axial: %s", num(b, sizeof b, s->f_axial));
    fprintf(f, ", mass: %s", num(b, sizeof b, s->f_mass));
    fprintf(f, ", damping: %s}\n", num(b, sizeof b, s->f_damping));
    if (d->model == AB_INPUT_DAMPING_MODAL) {
      fputs("  damping:\n    model: modal\n    ratio: ", f);
      if (d->n_ratio == 1 && d->ratio) {
        fputs(num(b, sizeof b, d->ratio[0]), f);
      } else {
        fputc('[', f);
        for (int i = 0; i < d->n_ratio && d->ratio; i++)
          fprintf(f, "%s%s", i ? ", " : "", num(b, sizeof b, d->ratio[i]));
        fputc(']', f);
      }
      fputc('\n', f);
    } else if (d->model == AB_INPUT_DAMPING_RAYLEIGH) {
      fputs("  damping:\n    model: rayleigh\n", f);
      if (d->rayleigh_from_pairs) {
        fprintf(f, "    f1: %s\n", num(b, sizeof b, d->f1));
        fprintf(f, "    zeta1: %s\n", num(b, sizeof b, d->zeta1));
        fprintf(f, "    f2: %s\n", num(b, sizeof b, d->f2));
        fprintf(f, "    zeta2: %s\n", num(b, sizeof b, d->zeta2));
      } else {
        fprintf(f, "    eta: %s\n", num(b, sizeof b, d->eta));
        fprintf(f, "    lambda: %s\n", num(b, sizeof b, d->lambda));
      }
    }
  }

  if (m->reduction.modes > 0 || m->reduction.max_per_rev > 0.0) {
    fputs("reduction:\n", f);
    if (m->reduction.modes > 0)
      fprintf(f, "  modes: %d\n", m->reduction.modes);
    else
      fprintf(f, "  max_per_rev: %s\n", num(b, sizeof b, m->reduction.max_per_rev));
  }

  if (a->present) {
    fputs("aero:\n", f);
    fprintf(f, "  stations: %d\n", a->stations);
    if (a->n_airfoils > 0) {
      fputs("  airfoils:\n", f);
      for (int i = 0; i < a->n_airfoils; i++) {
        const ab_input_airfoil_ref *ar = &a->airfoils[i];
        char full[PATH_MAX];
        /* the stored path is resolved against the original model's directory: write it absolute */
        const char *p = ar->path && ar->path[0] != '/' && realpath(ar->path, full) ? full : ar->path;
        fputs("    ", f);
        put_quoted(f, ar->name);
        fputs(": ", f);
        put_quoted(f, p);
        fputc('\n', f);
      }
    }
    if (a->has_linear) {
      fprintf(f, "  linear: {cl_alpha: %s", num(b, sizeof b, a->cl_alpha));
      fprintf(f, ", cl0: %s", num(b, sizeof b, a->cl0));
      fprintf(f, ", cd0: %s", num(b, sizeof b, a->cd0));
      fprintf(f, ", cd1: %s", num(b, sizeof b, a->cd1));
      fprintf(f, ", cd2: %s", num(b, sizeof b, a->cd2));
      fprintf(f, ", cm0: %s}\n", num(b, sizeof b, a->cm0));
    }
    if (a->tip_loss_prandtl)
      fputs("  tip_loss: prandtl\n", f);
    else
      fprintf(f, "  tip_loss: %s\n", num(b, sizeof b, a->tip_loss_B));
    fputs("  inflow:\n", f);
    fprintf(f, "    model: %s\n",
            a->inflow == AB_INPUT_INFLOW_UNIFORM          ? "uniform"
            : a->inflow == AB_INPUT_INFLOW_PETERS_HAQUANG ? "peters-haquang"
                                                          : "peters-he");
    if (a->inflow == AB_INPUT_INFLOW_PETERS_HE) {
      fprintf(f, "    harmonics: %d\n", a->harmonics);
      fprintf(f, "    polynomials: %d\n", a->polynomials);
    }
    if (a->ground_height != 0.0) fprintf(f, "  ground_height: %s\n", num(b, sizeof b, a->ground_height));
  }

  if (!operating_is_default(o)) {
    fputs("operating:\n", f);
    fprintf(f, "  density: %s\n", num(b, sizeof b, o->density));
    fprintf(f, "  sound_speed: %s\n", num(b, sizeof b, o->sound_speed));
    fprintf(f, "  mu: %s\n", num(b, sizeof b, o->mu));
    fprintf(f, "  shaft_tilt: %s\n", num_in(b, sizeof b, o->shaft_tilt, AB_DEG));
    fprintf(f, "  collective: %s\n", num_in(b, sizeof b, o->collective, AB_DEG));
    fprintf(f, "  cyclic_c: %s\n", num_in(b, sizeof b, o->cyclic_c, AB_DEG));
    fprintf(f, "  cyclic_s: %s\n", num_in(b, sizeof b, o->cyclic_s, AB_DEG));
    if (o->has_trim) fprintf(f, "  trim: {ct: %s}\n", num(b, sizeof b, o->trim_ct));
  }

  if (m->simulation.dpsi != 2.0 * AB_DEG || m->simulation.revs != 20) {
    fputs("simulation:\n", f);
    fprintf(f, "  dpsi: %s\n", num_in(b, sizeof b, m->simulation.dpsi, AB_DEG));
    fprintf(f, "  revs: %d\n", m->simulation.revs);
  }
  (void)ctx;
  return st;
}

ab_status ab_input_model_write(ab_ctx *ctx, const ab_input_model *model, const char *dir, const char *stem) {
  ab_status st = AB_OK;
  char *yaml_path = NULL, *csv_path = NULL, *csv_name = NULL;
  ab_atomic_file *yf = NULL, *cf = NULL;
  AB_CHECK(model && dir && stem && stem[0], AB_E_USAGE, "ab_input_model_write: model, dir and stem are required");
  AB_CHECK(strchr(stem, '/') == NULL, AB_E_USAGE, "ab_input_model_write: stem \"%s\" must not contain '/'", stem);
  AB_CHECK(model->sections.n >= 2 && model->sections.col[AB_INPUT_COL_R], AB_E_USAGE,
           "ab_input_model_write: the model has no section table to write");
  yaml_path = join(ctx, dir, stem, ".yaml");
  csv_path = join(ctx, dir, stem, "_sections.csv");
  csv_name = ab_malloc(ctx, strlen(stem) + sizeof "_sections.csv");
  if (csv_name) {
    strcpy(csv_name, stem);
    strcat(csv_name, "_sections.csv");
  }
  if (!yaml_path || !csv_path || !csv_name) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  /* the section table first: the YAML file names it */
  AB_TRY(ab_atomic_file_open(ctx, csv_path, &cf));
  AB_TRY(write_csv(ctx, model, ab_atomic_file_stream(cf)));
  AB_TRY(ab_atomic_file_commit(ctx, &cf));
  AB_TRY(ab_atomic_file_open(ctx, yaml_path, &yf));
  AB_TRY(write_yaml(ctx, model, csv_name, ab_atomic_file_stream(yf)));
  AB_TRY(ab_atomic_file_commit(ctx, &yf));
cleanup:
  ab_atomic_file_abort(&cf);
  ab_atomic_file_abort(&yf);
  ab_free(yaml_path);
  ab_free(csv_path);
  ab_free(csv_name);
  return st;
}
