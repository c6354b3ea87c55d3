/* Tests of the BModes importer (input/bmodes.c) and the model writer (input/model_write.c).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * References: the four BModes inputs in tests/reference/bmodes (the numbers are the files' own, converted with
 * BModes's conventions, BModes.f90 v3.00: r = hub_rad + s (radius - hub_rad), str_tw/bl_thp/offsets negated for a
 * wind-turbine blade); the NREL 5-MW blade against its independent listing tests/reference/nrel5mw/blade_structure.csv
 * (Jonkman et al. 2009, NREL/TP-500-38060, Table 2-1). Tolerances: a value that goes through one or two IEEE-754
 * operations (a product with a multiplier, deg -> rad, the station formula) is checked to 4 ulp (rel 1e-15), a value
 * copied unchanged exactly. Malformed inputs are written into the working directory and paired with their exact
 * first message. */
#define _DEFAULT_SOURCE /* ab_test.h's strsep/strdup and popen: set before any header (clang-format sorts includes) */
#include <stdarg.h>

#include "ab_test.h"
#include "input/ab_input.h"

#define REF AB_REFERENCE_DIR "/bmodes/"
#define ULP4 1e-15 /* 4.5 ulp: one or two roundings of IEEE-754 double arithmetic */

/* ------------------------------------------------------------------------------------------------ helpers */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  long n;
  char *s;
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fseek(f, 0, SEEK_SET);
  s = malloc((size_t)n + 1);
  if (fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
  s[n] = 0;
  fclose(f);
  return s;
}

static void spit(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) {
    printf("cannot write %s\n", path);
    exit(3);
  }
  fputs(text, f);
  fclose(f);
}

/* The file at `src` with line `no` (1-based) replaced by `repl` (NULL: deleted), written to `dst`. Up to 3 edits,
 * given as (no, repl) pairs, terminated by 0. Line numbers refer to the original file. */
static void edit_file(const char *src, const char *dst, ...) {
  char *text = slurp(src);
  FILE *f = fopen(dst, "wb");
  int eno[4] = {0}, n = 0;
  const char *erep[4] = {0};
  va_list ap;
  va_start(ap, dst);
  while (n < 4) {
    int no = va_arg(ap, int);
    if (no == 0) break;
    eno[n] = no;
    erep[n] = va_arg(ap, const char *);
    n++;
  }
  va_end(ap);
  if (!text || !f) {
    printf("cannot make %s from %s\n", dst, src);
    exit(3);
  }
  {
    char *p = text;
    int no = 1;
    while (*p) {
      char *e = strchr(p, '\n');
      size_t len = e ? (size_t)(e - p) : strlen(p);
      int k, hit = -1;
      for (k = 0; k < n; k++)
        if (eno[k] == no) hit = k;
      if (hit < 0) {
        fwrite(p, 1, len, f);
        fputc('\n', f);
      } else if (erep[hit]) {
        fputs(erep[hit], f);
        fputc('\n', f);
      }
      p += len + (e ? 1 : 0);
      no++;
    }
  }
  fclose(f);
  free(text);
}

static void copy_file(const char *src, const char *dst) {
  char *t = slurp(src);
  if (!t) {
    printf("cannot read %s\n", src);
    exit(3);
  }
  spit(dst, t);
  free(t);
}

static const char *first_msg(ab_ctx *ctx, char *buf, size_t n) {
  buf[0] = 0;
  if (ab_ctx_error_count(ctx) > 0) ab_err_format(ab_ctx_error_get(ctx, 0), buf, n);
  return buf;
}

static ab_input_model *read_ok(ab_ctx *ctx, const char *path) {
  ab_input_model *m = NULL;
  char buf[1024];
  ab_status st;
  ab_ctx_clear(ctx);
  st = ab_input_bmodes_read(ctx, path, &m);
  AB_TEST_CHECK(st == AB_OK && m, "read %s: %s (%s)", path, ab_status_name(st), first_msg(ctx, buf, sizeof buf));
  return m;
}

/* ------------------------------------------------------------------------------------------------ good files */
static void test_test01(ab_ctx *ctx) {
  ab_input_model *m = read_ok(ctx, REF "Test01_nonunif_blade.bmi");
  const double hub = 1.75, R = 35.0, L = R - hub;
  const ab_input_sections *s;
  if (!m) return;
  s = &m->sections;
  AB_TEST_CHECK(strcmp(m->format, "bmi") == 0, "format %s", m->format);
  AB_TEST_CHECK(m->modes_print == 20, "modepr 20 (line 14) -> modes_print %d", m->modes_print);
  AB_TEST_CHECK(strcmp(m->name, "Sample non-uniform blade") == 0, "title -> name: \"%s\"", m->name);
  AB_TEST_CHECK(m->rotor.blades == 1, "blades %d", m->rotor.blades);
  AB_TEST_NEAR(m->rotor.radius, 35.0, 0.0, "radius (line 9)");
  /* 60 rpm = 2 pi rad/s, one rounding */
  AB_TEST_REL(m->rotor.omega, 2.0 * AB_PI, ULP4, "rot_rpm 60 * rpm_mult 1 -> rad/s");
  AB_TEST_CHECK(m->root.type == AB_INPUT_ROOT_CLAMPED, "hub_conn 1 -> clamped");
  AB_TEST_NEAR(m->root.offset, 1.75, 0.0, "hub_rad -> root offset");
  AB_TEST_NEAR(m->rotor.precone, 0.0, 0.0, "precone");
  AB_TEST_NEAR(m->pitch, 0.0, 0.0, "bl_thp");
  AB_TEST_CHECK(m->n_elements == 0 && m->n_nodes == 13, "nselt 12 -> 13 nodes (%d, %d)", m->n_elements, m->n_nodes);
  if (m->n_nodes == 13) {
    AB_TEST_NEAR(m->nodes[0], hub, 0.0, "el_loc 0 -> hub radius");
    AB_TEST_REL(m->nodes[1], hub + 0.08 * L, ULP4, "el_loc 0.08");
    AB_TEST_REL(m->nodes[11], hub + 0.90 * L, ULP4, "el_loc 0.90");
    AB_TEST_NEAR(m->nodes[12], R, 0.0, "el_loc 1 -> tip");
  }
  AB_TEST_CHECK(s->n == 21, "n_secs %d", s->n);
  AB_TEST_CHECK(s->path && strstr(s->path, "blade_sec_props.dat"), "section path %s", s->path ? s->path : "(null)");
  AB_TEST_CHECK(s->row_loc && s->row_loc[0].line == 6 && s->row_loc[20].line == 26, "row locations (lines 6..26)");
  AB_TEST_CHECK(s->col_loc[AB_INPUT_COL_MASS].line == 4 && s->col_loc[AB_INPUT_COL_MASS].col == 27,
                "mass column comes from the mass_den title at 4:27 (%d:%d)", s->col_loc[AB_INPUT_COL_MASS].line,
                s->col_loc[AB_INPUT_COL_MASS].col);
  AB_TEST_CHECK(s->col[AB_INPUT_COL_GA_FLAP] == NULL && s->col[AB_INPUT_COL_INERTIA_TWIST] == NULL &&
                    s->col[AB_INPUT_COL_CHORD] == NULL,
                "no GA (BModes is shear-rigid), no inertia_twist (tw_iner == str_tw), no chord");
  if (s->n == 21) {
    AB_TEST_REL(s->col[AB_INPUT_COL_R][1], hub + 0.02105 * L, ULP4, "sec_loc 0.02105 -> r");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_R][20], R, 0.0, "sec_loc 1 -> r = radius");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_MASS][0], 1447.607, 0.0, "mass_den row 1");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_EI_FLAP][2], 1020.62e6, 0.0, "flp_stff row 3");
    /* edge_stff about BModes's beam axis -> EI_lag about the tension centre: minus EA e_A^2, e_A = tc - sc
     * = 0 - 0.005 m (docs/bmodes.md; BModes Struct.f90 strain energy) */
    AB_TEST_REL(s->col[AB_INPUT_COL_EI_LAG][2], 1092.28e6 - 2611.3e6 * 0.005 * 0.005, ULP4, "edge_stff row 3");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_GJ][2], 343.81e6, 0.0, "tor_stff row 3");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_EA][20], 118.5e6, 0.0, "axial_stff row 21");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_I_FLAP][2], 68.241, 0.0, "flp_iner row 3");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_I_LAG][2], 80.113, 0.0, "edge_iner row 3");
    /* wind-turbine signs (BModes.f90 id_form = 1): twist and offsets change sign */
    AB_TEST_REL(s->col[AB_INPUT_COL_TWIST][0], -11.1 * AB_DEG, ULP4, "str_tw 11.1 deg -> twist -11.1 deg (rad)");
    AB_TEST_REL(s->col[AB_INPUT_COL_TWIST][6], -9.5 * AB_DEG, ULP4, "str_tw 9.5 deg row 7");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_CG_OFFSET][2], -0.032, 0.0, "cg_offst +0.032 (toward TE) -> -0.032 (toward LE)");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_SC_OFFSET][2], 0.005, 0.0, "sc_offst -0.005 -> +0.005");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_SC_OFFSET][20], -0.098, 0.0, "sc_offst 0.098 row 21");
    AB_TEST_NEAR(s->col[AB_INPUT_COL_TC_OFFSET][5], 0.0, 0.0, "tc_offst 0");
  }
  AB_TEST_CHECK(m->n_point_masses == 0, "no tip mass (%d)", m->n_point_masses);
  /* defaults of everything a .bmi does not say (spec/input-format.md) */
  AB_TEST_CHECK(m->structure.stiffness_factor == 1.0 && m->structure.f_mass == 1.0 && !m->aero.present &&
                    m->operating.density == 1.225 && m->simulation.revs == 20,
                "defaults");
  ab_input_model_destroy(&m);
  AB_TEST_CHECK(m == NULL, "destroy sets NULL");
}

static void test_test02_tip_mass(ab_ctx *ctx) {
  ab_input_model *m = read_ok(ctx, REF "Test02_blade_with_tip_mass.bmi");
  if (!m) return;
  /* Test02 labels its speed lines romg / romg_mult: read by position, as BModes does */
  AB_TEST_REL(m->rotor.omega, 2.0 * AB_PI, ULP4, "romg 60 rpm");
  AB_TEST_CHECK(m->n_point_masses == 1, "tip mass -> one point mass (%d)", m->n_point_masses);
  if (m->n_point_masses == 1) {
    const ab_input_point_mass *p = &m->point_masses[0];
    AB_TEST_NEAR(p->r, 35.0, 0.0, "tip mass at the tip");
    AB_TEST_NEAR(p->mass, 40.0, 0.0, "tip_mass 40 kg");
    AB_TEST_NEAR(p->cg_offset, -0.05, 0.0, "cm_loc 0.05 (tip-section y, toward TE) -> cg_offset -0.05");
    AB_TEST_NEAR(p->I_flap, 1.75, 0.0, "iyy_tip (flap) -> I_flap");
    AB_TEST_NEAR(p->I_lag, 10.0, 0.0, "ixx_tip (lag) -> I_lag");
    AB_TEST_NEAR(p->I_torsion, 2.5, 0.0, "izz_tip (torsion) -> I_torsion");
    AB_TEST_CHECK(p->loc.line == 19, "point mass located at tip_mass line 19 (%d)", p->loc.line);
  }
  ab_input_model_destroy(&m);
}

static void test_wright(ab_ctx *ctx) {
  ab_input_model *m = read_ok(ctx, REF "wright_uniform.bmi");
  if (!m) return;
  /* Bir 2009 Sec III.C beam: m = 100 kg/m, EI_flap 1e8, EI_lag 1e9, GJ 1e5, EA 1e10, L = 31.623 m, no hub */
  AB_TEST_NEAR(m->rotor.omega, 0.0, 0.0, "0 rpm");
  AB_TEST_NEAR(m->root.offset, 0.0, 0.0, "hub_rad 0");
  AB_TEST_CHECK(m->n_nodes == 21, "20 elements (%d nodes)", m->n_nodes);
  if (m->n_nodes == 21) {
    AB_TEST_REL(m->nodes[10], 0.5 * 31.623, ULP4, "el_loc 0.5");
    AB_TEST_NEAR(m->nodes[20], 31.623, 0.0, "tip");
  }
  AB_TEST_CHECK(m->sections.n == 2, "2 sections");
  if (m->sections.n == 2) {
    for (int i = 0; i < 2; i++) {
      AB_TEST_NEAR(m->sections.col[AB_INPUT_COL_MASS][i], 100.0, 0.0, "mass");
      AB_TEST_NEAR(m->sections.col[AB_INPUT_COL_EI_FLAP][i], 1e8, 0.0, "EI_flap");
      AB_TEST_NEAR(m->sections.col[AB_INPUT_COL_EI_LAG][i], 1e9, 0.0, "EI_lag");
      AB_TEST_NEAR(m->sections.col[AB_INPUT_COL_GJ][i], 1e5, 0.0, "GJ");
      AB_TEST_NEAR(m->sections.col[AB_INPUT_COL_EA][i], 1e10, 0.0, "EA");
      AB_TEST_NEAR(m->sections.col[AB_INPUT_COL_I_FLAP][i], 0.01, 0.0, "I_flap");
    }
    AB_TEST_NEAR(m->sections.col[AB_INPUT_COL_R][1], 31.623, 0.0, "last station at the tip");
  }
  ab_input_model_destroy(&m);
}

static void test_nrel5mw(ab_ctx *ctx) {
  ab_input_model *m = read_ok(ctx, REF "nrel5mw_blade.bmi");
  int ncol = 0, nrow;
  char **hdr = NULL;
  double *v = NULL;
  if (!m) return;
  AB_TEST_REL(m->rotor.omega, 12.1 * 2.0 * AB_PI / 60.0, ULP4, "12.1 rpm");
  AB_TEST_NEAR(m->root.offset, 1.5, 0.0, "hub_rad 1.5");
  AB_TEST_NEAR(m->rotor.radius, 63.0, 0.0, "radius 63");
  AB_TEST_CHECK(m->n_nodes == 31, "30 elements (%d nodes)", m->n_nodes);
  AB_TEST_CHECK(m->sections.n == 49, "49 stations (%d)", m->sections.n);
  /* independent listing of the same blade (Jonkman 2009 Table 2-1 via OpenFAST, r_m = 1.5 + 61.5 BlFract printed
   * with 5 decimals -> 5e-6 m; properties printed with 6 significant digits -> rel 5e-6) */
  nrow = ab_test_read_csv(AB_REFERENCE_DIR "/nrel5mw/blade_structure.csv", &ncol, &hdr, &v);
  AB_TEST_CHECK(nrow == 49, "blade_structure.csv rows %d", nrow);
  if (nrow == 49 && m->sections.n == 49) {
    int cr = ab_test_csv_col(ncol, hdr, "r_m"), ct = ab_test_csv_col(ncol, hdr, "StrcTwst_deg"),
        cm = ab_test_csv_col(ncol, hdr, "BMassDen_kg_per_m"), cf = ab_test_csv_col(ncol, hdr, "FlpStff_Nm2"),
        ce = ab_test_csv_col(ncol, hdr, "EdgStff_Nm2"), cj = ab_test_csv_col(ncol, hdr, "GJStff_Nm2");
    double worst_r = 0, worst_p = 0, worst_t = 0;
    for (int i = 0; i < 49; i++) {
      const double *row = v + i * ncol;
      double dr = fabs(m->sections.col[AB_INPUT_COL_R][i] - row[cr]);
      double dt = fabs(m->sections.col[AB_INPUT_COL_TWIST][i] / AB_DEG + row[ct]); /* wind-turbine sign */
      double dp = fabs(m->sections.col[AB_INPUT_COL_MASS][i] / row[cm] - 1);
      dp = fmax(dp, fabs(m->sections.col[AB_INPUT_COL_EI_FLAP][i] / row[cf] - 1));
      dp = fmax(dp, fabs(m->sections.col[AB_INPUT_COL_EI_LAG][i] / row[ce] - 1));
      dp = fmax(dp, fabs(m->sections.col[AB_INPUT_COL_GJ][i] / row[cj] - 1));
      worst_r = fmax(worst_r, dr);
      worst_t = fmax(worst_t, dt);
      worst_p = fmax(worst_p, dp);
    }
    AB_TEST_NEAR(worst_r, 0.0, 5e-6 + 1e-12,
                 "max |r - r_m| over 49 stations [m] (half a unit of the csv's 5th decimal)");
    AB_TEST_NEAR(worst_t, 0.0, 5e-4, "max |twist + StrcTwst| [deg] (printed to 3 decimals)");
    AB_TEST_NEAR(worst_p, 0.0, 5e-6, "max relative difference of mass, EI_flap, EI_lag, GJ (6 significant digits)");
  }
  if (hdr) ab_test_free_csv(ncol, hdr, v);
  ab_input_model_destroy(&m);
}

/* Multipliers, speed factor, precone, pitch and a separate inertia twist: a variant of Test01 with its own
 * section file (3 stations, non-zero tension-centre offsets, tw_iner != str_tw). */
static const char *MULT_DAT =
    "Section properties for the multiplier test\n"
    "3         n_secs:\n"
    "\n"
    "sec_loc  str_tw  tw_iner  mass_den flp_iner  edge_iner  flp_stff    edge_stff     tor_stff    axial_stff  "
    "cg_offst  sc_offst tc_offst\n"
    "(-)      (deg)    (deg)   (kg/m)    (kg-m)    (kg-m)     (Nm^2)      (Nm^2)        (Nm^2)        (N)         (m)  "
    " "
    "    (m)     (m)\n"
    "0.0  10.0  8.0  200.0  5.0  40.0  1.0E+08  5.0E+08  2.0E+07  3.0E+09  0.10  0.02  0.03\n"
    "0.5   5.0  4.0  150.0  3.0  30.0  5.0D+07  3.0E+08  1.0E+07  2.0E+09  0.12 -0.01  0.04\n"
    "1.0   0.0  0.0  100.0  1.0  20.0  1.0E+07  1.0E+08  5.0E+06  1.0E+09  0.14 -0.02  0.05\n";

static void test_multipliers(ab_ctx *ctx) {
  ab_input_model *m;
  const ab_input_sections *s;
  spit("mult_secs.dat", MULT_DAT);
  edit_file(REF "Test01_nonunif_blade.bmi", "mult.bmi", 8, "1.5       rpm_mult:", 11, "3.0       precone:", 12,
            "2.5       bl_thp:", 0);
  {
    /* the ten multipliers (lines 34..43) and the section file (line 31) */
    char *t = slurp("mult.bmi");
    FILE *f = fopen("mult.bmi", "wb");
    const char *mult[10] = {"2.0", "3.0", "4.0", "5.0", "6.0", "7.0", "8.0", "0.5", "-1.0", "3.0"};
    char *p = t;
    int no = 1;
    while (*p) {
      char *e = strchr(p, '\n');
      size_t len = e ? (size_t)(e - p) : strlen(p);
      if (no == 31)
        fputs("'mult_secs.dat'   sec_props_file", f);
      else if (no >= 34 && no <= 43)
        fprintf(f, "%s  %.*s", mult[no - 34], (int)(len > 10 ? len - 10 : 0), p + 10);
      else
        fwrite(p, 1, len, f);
      fputc('\n', f);
      p += len + (e ? 1 : 0);
      no++;
    }
    fclose(f);
    free(t);
  }
  m = read_ok(ctx, "mult.bmi");
  if (!m) return;
  s = &m->sections;
  AB_TEST_REL(m->rotor.omega, 60.0 * 1.5 * 2.0 * AB_PI / 60.0, ULP4, "rot_rpm * rpm_mult = 90 rpm");
  AB_TEST_REL(m->rotor.precone, 3.0 * AB_DEG, ULP4, "precone 3 deg (same sign: toward the thrust side)");
  AB_TEST_REL(m->pitch, -2.5 * AB_DEG, ULP4, "bl_thp 2.5 deg toward feather -> pitch -2.5 deg (nose-down)");
  AB_TEST_CHECK(s->n == 3 && s->col[AB_INPUT_COL_INERTIA_TWIST] != NULL, "3 stations, inertia_twist present");
  if (s->n == 3 && s->col[AB_INPUT_COL_INERTIA_TWIST]) {
    AB_TEST_REL(s->col[AB_INPUT_COL_R][1], 1.75 + 0.5 * 33.25, ULP4, "sec_loc 0.5");
    AB_TEST_REL(s->col[AB_INPUT_COL_MASS][1], 2.0 * 150.0, ULP4, "sec_mass_mult 2");
    /* BModes scales k_m^2 = I/m by flp_iner_mult / sec_mass_mult and multiplies back by the scaled mass:
     * the inertia carries its own multiplier only (BModes.f90, sq_km1/sq_km2) */
    AB_TEST_REL(s->col[AB_INPUT_COL_I_FLAP][1], 3.0 * 3.0, ULP4, "flp_iner_mult 3 (not times sec_mass_mult)");
    AB_TEST_REL(s->col[AB_INPUT_COL_I_LAG][1], 4.0 * 30.0, ULP4, "lag_iner_mult 4");
    AB_TEST_REL(s->col[AB_INPUT_COL_EI_FLAP][1], 5.0 * 5.0e7, ULP4, "flp_stff_mult 5 (Fortran D exponent read)");
    /* edge_stff_mult 6, less EA e_A^2 with the scaled EA and offsets: e_A = -3 (0.04) - (-(-1)(-0.01)) = -0.11 m */
    AB_TEST_REL(s->col[AB_INPUT_COL_EI_LAG][1], 6.0 * 3.0e8 - 8.0 * 2.0e9 * 0.11 * 0.11, ULP4, "edge_stff_mult 6");
    AB_TEST_REL(s->col[AB_INPUT_COL_GJ][1], 7.0 * 1.0e7, ULP4, "tor_stff_mult 7");
    AB_TEST_REL(s->col[AB_INPUT_COL_EA][1], 8.0 * 2.0e9, ULP4, "axial_stff_mult 8");
    AB_TEST_REL(s->col[AB_INPUT_COL_CG_OFFSET][1], -0.5 * 0.12, ULP4, "cg_offst_mult 0.5, sign flipped");
    AB_TEST_REL(s->col[AB_INPUT_COL_SC_OFFSET][1], -(-1.0) * (-0.01), ULP4, "sc_offst_mult -1, sign flipped");
    AB_TEST_REL(s->col[AB_INPUT_COL_TC_OFFSET][1], -3.0 * 0.04, ULP4, "tc_offst_mult 3, sign flipped");
    AB_TEST_REL(s->col[AB_INPUT_COL_TWIST][0], -10.0 * AB_DEG, ULP4, "str_tw 10 -> -10 deg");
    AB_TEST_REL(s->col[AB_INPUT_COL_INERTIA_TWIST][0], -8.0 * AB_DEG, ULP4, "tw_iner 8 -> inertia_twist -8 deg");
  }
  ab_input_model_destroy(&m);
}

/* Windows line ends and tab separators read the same (the files travel between systems). */
static void test_crlf_tabs(ab_ctx *ctx) {
  char *t = slurp(REF "Test01_nonunif_blade.bmi"), *d = slurp(REF "blade_sec_props.dat");
  FILE *f;
  ab_input_model *a, *b;
  if (!t || !d) return;
  f = fopen("crlf.bmi", "wb");
  for (char *p = t; *p; p++) {
    if (*p == '\n')
      fputs("\r\n", f);
    else if (p[0] == ' ' && p[1] == ' ')
      fputc('\t', f), p++;
    else if (strncmp(p, "blade_sec_props.dat", 19) == 0)
      fputs("crlf_secs.dat", f), p += 18;
    else
      fputc(*p, f);
  }
  fclose(f);
  f = fopen("crlf_secs.dat", "wb");
  for (char *p = d; *p; p++) {
    if (*p == '\n')
      fputs("\r\n", f);
    else
      fputc(*p == ' ' ? '\t' : *p, f);
  }
  fclose(f);
  free(t);
  free(d);
  a = read_ok(ctx, REF "Test01_nonunif_blade.bmi");
  b = read_ok(ctx, "crlf.bmi");
  if (a && b) {
    int diff = strcmp(a->name, b->name) != 0 || a->n_nodes != b->n_nodes || a->sections.n != b->sections.n;
    for (int c = 0; !diff && c < AB_INPUT_NCOL; c++)
      for (int i = 0; a->sections.col[c] && b->sections.col[c] && i < a->sections.n; i++)
        diff += a->sections.col[c][i] != b->sections.col[c][i];
    AB_TEST_CHECK(diff == 0, "CRLF + tabs: same model as Test01 (name \"%s\")", b->name);
  }
  ab_input_model_destroy(&a);
  ab_input_model_destroy(&b);
}

/* ------------------------------------------------------------------------------------------------ bad files */
typedef struct bad_case {
  const char *file; /* written into the working directory */
  int is_dat;       /* 1: the edit applies to the section file (the .bmi names it) */
  int line1;
  const char *repl1;
  int line2;
  const char *repl2;
  const char *expect; /* first message, exactly */
  ab_status code;
  int cut_after; /* > 0: the file ends after this line */
} bad_case;

static void test_bad(ab_ctx *ctx) {
  static const bad_case cases[] = {
      {"bad_rpm.bmi", 0, 7, "sixty     rot_rpm:    rotor speed (rpm)", 0, NULL,
       "bad_rpm.bmi:7:1: error: rot_rpm must be a number [rpm], got \"sixty\"", AB_E_INPUT, 0},
      {"bad_tower.bmi", 0, 6, "2         beam_type   1: blade, 2: tower (-)", 0, NULL,
       "bad_tower.bmi:6:1: error: beam_type 2 (tower) is not supported: aeroblade models rotor blades, expected 1 "
       "(blade)",
       AB_E_INPUT, 0},
      {"bad_hubconn.bmi", 0, 13, "2         hub_conn:", 0, NULL,
       "bad_hubconn.bmi:13:1: error: hub_conn 2 (free-free) is not supported, expected 1 (cantilevered: the blade is "
       "clamped at hub_rad)",
       AB_E_INPUT, 0},
      {"bad_missing.bmi", 0, 9, "", 0, NULL,
       "bad_missing.bmi:9: error: missing value for radius (rotor tip radius along the coned blade axis)", AB_E_INPUT,
       0},
      {"bad_shifted.bmi", 0, 10, NULL, 0, NULL,
       "bad_shifted.bmi:10:11: error: expected hub_rad (hub radius along the coned blade axis) on this line, found "
       "the line of precone: a line is missing or repeated above",
       AB_E_INPUT, 0},
      {"bad_hub.bmi", 0, 10, "40.0      hub_rad:", 0, NULL,
       "bad_hub.bmi:10:1: error: hub_rad must be smaller than radius (35 m), got 40 m", AB_E_INPUT, 0},
      {"bad_elcount.bmi", 0, 48, "0.  0.08  0.16  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.80  1.0", 0, NULL,
       "bad_elcount.bmi:48: error: el_loc has 12 values, expected nselt + 1 = 13", AB_E_INPUT, 0},
      {"bad_elorder.bmi", 0, 48, "0.  0.08  0.16  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.70  0.90  1.0", 0, NULL,
       "bad_elorder.bmi:48:59: error: el_loc must increase strictly, got \"0.70\" after 0.72", AB_E_INPUT, 0},
      {"bad_elmore.bmi", 0, 46, "11        nselt:", 0, NULL,
       "bad_elmore.bmi:48: error: el_loc has 13 values, expected nselt + 1 = 12", AB_E_INPUT, 0},
      {"bad_nosec.bmi", 0, 31, "'nope.dat' sec_props_file", 0, NULL,
       "bad_nosec.bmi:31:1: error: cannot open section-properties file \"nope.dat\": No such file or directory",
       AB_E_IO, 0},
      {"bad_tipprod.bmi", 0, 25, "0.3       ixy_tip", 0, NULL,
       "bad_tipprod.bmi:25:1: error: ixy_tip = 0.3 kg m^2: tip-mass products of inertia are not "
       "supported, expected 0",
       AB_E_INPUT, 0},
      {"bad_cmaxial.bmi", 0, 21, "0.2       cm_axial", 0, NULL,
       "bad_cmaxial.bmi:21:1: error: cm_axial = 0.2 m is not supported for a blade (aeroblade has "
       "no rigid tip extension), expected 0",
       AB_E_INPUT, 0},
      {"bad_mult.bmi", 0, 37, "-1.0      flp_stff_mult:", 0, NULL,
       "bad_mult.bmi:37:1: error: flp_stff_mult must be > 0 [-], got \"-1.0\"", AB_E_INPUT, 0},
      {"bad_truncated.bmi", 0, 0, NULL, 0, NULL,
       "bad_truncated.bmi:40: error: unexpected end of file, expected cg_offst_mult (cg offset multiplier)", AB_E_INPUT,
       40},
      {"bad_text.dat", 1, 8,
       "0.05263  11.100   11.100  abc       68.241    80.113  1020.62E+06  1092.28E+06   343.81E+06   2611.3E+06    "
       "0.032    -0.005    0.0",
       0, NULL, "bad_text.dat:8:27: error: mass_den must be a number [kg/m], got \"abc\"", AB_E_INPUT, 0},
      {"bad_stiff.dat", 1, 7,
       "0.02105  11.100   11.100  180.333   80.480    80.480  -1169.87E+06  1169.87E+06   408.80E+06   2640.8E+06    "
       "0.000     0.000    0.0",
       0, NULL, "bad_stiff.dat:7:55: error: flp_stff must be > 0 [N m^2], got \"-1169.87E+06\"", AB_E_INPUT, 0},
      {"bad_ragged.dat", 1, 9,
       "0.10526  11.100   11.100  183.905   47.842    79.502   771.88E+06   962.97E+06   235.50E+06   2562.1E+06    "
       "0.086    -0.014",
       0, NULL, "bad_ragged.dat:9:124: error: section row has 12 values, expected 13 (sec_loc ... tc_offst)",
       AB_E_INPUT, 0},
      {"bad_nsecs.dat", 1, 2, "22        n_secs:", 0, NULL,
       "bad_nsecs.dat:27: error: n_secs = 22 but only 21 section rows found (expected a row of 13 numbers here)",
       AB_E_INPUT, 0},
      {"bad_order.dat", 1, 8,
       "0.01     11.100   11.100  181.672   68.241    80.113  1020.62E+06  1092.28E+06   343.81E+06   2611.3E+06    "
       "0.032    -0.005    0.0",
       0, NULL, "bad_order.dat:8:1: error: sec_loc must increase strictly, got \"0.01\" after 0.02105", AB_E_INPUT, 0},
      {"bad_tip.dat", 1, 26,
       "0.99     0.000    0.000   11.353    0.019     0.747     0.23E+06     7.87E+06     0.18E+06    118.5E+06    "
       "0.220     0.098    0.0",
       0, NULL, "bad_tip.dat:26:1: error: sec_loc of the last section must be 1 (the tip), got \"0.99\"", AB_E_INPUT,
       0},
      {"bad_echo.bmi", 0, 5, "maybe    Echo", 0, NULL,
       "bad_echo.bmi:5:1: error: Echo must be true or false (echo the input file), got \"maybe\"", AB_E_INPUT, 0},
      {"bad_beamtype.bmi", 0, 6, "3         beam_type", 0, NULL,
       "bad_beamtype.bmi:6:1: error: beam_type must be 1 (blade), got 3", AB_E_INPUT, 0},
      {"bad_int.bmi", 0, 14, "2.5       modepr:", 0, NULL,
       "bad_int.bmi:14:1: error: modepr must be an integer (number of modes to be printed), got \"2.5\"", AB_E_INPUT,
       0},
      {"bad_hubconn3.bmi", 0, 13, "3         hub_conn:", 0, NULL,
       "bad_hubconn3.bmi:13:1: error: hub_conn 3 (axial and torsion constraints only) is not supported, expected 1 "
       "(cantilevered: the blade is clamped at hub_rad)",
       AB_E_INPUT, 0},
      {"bad_modepr.bmi", 0, 14, "0         modepr:", 0, NULL,
       "bad_modepr.bmi:14:1: error: modepr must be a positive integer, got 0", AB_E_INPUT, 0},
      {"bad_idmat.bmi", 0, 30, "2         id_mat:", 0, NULL,
       "bad_idmat.bmi:30:1: error: id_mat must be 1 (isotropic), got 2", AB_E_INPUT, 0},
      {"bad_secempty.bmi", 0, 31, "'' sec_props_file", 0, NULL,
       "bad_secempty.bmi:31:1: error: sec_props_file is empty, expected a file name", AB_E_INPUT, 0},
      {"bad_nselt.bmi", 0, 46, "0         nselt:", 0, NULL, "bad_nselt.bmi:46:1: error: nselt must be >= 1, got 0",
       AB_E_INPUT, 0},
      {"bad_nselt_huge.bmi", 0, 46, "100000    nselt:", 0, NULL,
       "bad_nselt_huge.bmi:46:1: error: nselt = 100000 but the file holds fewer than nselt + 1 = 100001 el_loc values",
       AB_E_INPUT, 0},
      {"bad_elnum.bmi", 0, 48, "0.  0.08  x  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.80  0.90   1.0", 0, NULL,
       "bad_elnum.bmi:48:11: error: el_loc must be a number [-], got \"x\"", AB_E_INPUT, 0},
      {"bad_elfirst.bmi", 0, 48, "0.01  0.08  0.16  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.80  0.90   1.0", 0,
       NULL, "bad_elfirst.bmi:48:1: error: el_loc must start at 0 (the hub radius), got \"0.01\"", AB_E_INPUT, 0},
      {"bad_ellast.bmi", 0, 48, "0.  0.08  0.16  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.80  0.90   0.99", 0, NULL,
       "bad_ellast.bmi:48:72: error: el_loc must end at 1 (the tip), got \"0.99\"", AB_E_INPUT, 0},
      {"bad_tipneg.bmi", 0, 19, "-5        tip_mass", 0, NULL,
       "bad_tipneg.bmi:19:1: error: tip_mass must be >= 0 [kg], got \"-5\"", AB_E_INPUT, 0},
      {"bad_empty.bmi", 0, 0, NULL, 0, NULL,
       "bad_empty.bmi:1: error: unexpected end of file, expected the BModes header line", AB_E_INPUT, -1},
      {"bad_noblank.dat", 1, 3, NULL, 0, NULL,
       "bad_noblank.dat:5:1: error: expected the column-units line, found a number (\"0.00000\"): a line is missing "
       "above",
       AB_E_INPUT, 0},
      {"bad_nsecs1.dat", 1, 2, "1         n_secs:", 0, NULL, "bad_nsecs1.dat:2:1: error: n_secs must be >= 2, got 1",
       AB_E_INPUT, 0},
      {"bad_nsecs_huge.dat", 1, 2, "500       n_secs:", 0, NULL,
       "bad_nsecs_huge.dat:2:1: error: n_secs = 500 but the file has only 31 lines after the column titles", AB_E_INPUT,
       0},
      {"bad_extra.dat", 1, 6,
       "0.00000  11.100   11.100 1447.607  646.044   646.044  7681.46E+06  7681.46E+06  2655.23E+06  17152.7E+06    "
       "0.000     0.000    0.0  0.5",
       0, NULL, "bad_extra.dat:6:133: error: section row has more than 13 values (sec_loc ... tc_offst), got \"0.5\"",
       AB_E_INPUT, 0},
      {"bad_first.dat", 1, 6,
       "0.01     11.100   11.100 1447.607  646.044   646.044  7681.46E+06  7681.46E+06  2655.23E+06  17152.7E+06    "
       "0.000     0.000    0.0",
       0, NULL, "bad_first.dat:6:1: error: sec_loc of the first section must be 0 (the hub radius), got \"0.01\"",
       AB_E_INPUT, 0},
      {"bad_edge_tc.dat", 1, 26,
       "1.00000   0.000    0.000   11.353    0.019     0.747     0.23E+06     7.87E+06     0.18E+06    118.5E+06    "
       "0.220     0.098    0.5",
       0, NULL,
       "bad_edge_tc.dat:26:71: error: edge_stff 7.87e+06 N m^2 (x edge_stff_mult) must exceed axial_stff (tc_offst - "
       "sc_offst)^2 = 1.91501e+07 N m^2: BModes's edge stiffness is about the beam axis and includes the "
       "tension-centre offset term",
       AB_E_INPUT, 0},
      {"bad_iner.dat", 1, 6,
       "0.00000  11.100   11.100 1447.607  -1        646.044  7681.46E+06  7681.46E+06  2655.23E+06  17152.7E+06    "
       "0.000     0.000    0.0",
       0, NULL, "bad_iner.dat:6:36: error: flp_iner must be >= 0 [kg m], got \"-1\"", AB_E_INPUT, 0},
  };
  char buf[1024];
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    const bad_case *c = &cases[k];
    char bmi[256];
    ab_input_model *m = NULL;
    ab_status st;
    if (c->is_dat) {
      char line31[300];
      snprintf(bmi, sizeof bmi, "%s.bmi", c->file);
      snprintf(line31, sizeof line31, "'%s' sec_props_file", c->file);
      edit_file(REF "blade_sec_props.dat", c->file, c->line1, c->repl1, c->line2, c->repl2, 0);
      edit_file(REF "Test01_nonunif_blade.bmi", bmi, 31, line31, 0);
    } else {
      snprintf(bmi, sizeof bmi, "%s", c->file);
      edit_file(REF "Test01_nonunif_blade.bmi", bmi, c->line1, c->repl1, c->line2, c->repl2, 0);
      if (c->cut_after < 0) spit(bmi, "");
      if (c->cut_after > 0) {
        char *t = slurp(bmi), *p = t;
        for (int no = 0; no < c->cut_after && p; no++) p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL;
        if (p) *p = 0;
        spit(bmi, t);
        free(t);
      }
    }
    ab_ctx_clear(ctx);
    st = ab_input_bmodes_read(ctx, bmi, &m);
    first_msg(ctx, buf, sizeof buf);
    AB_TEST_CHECK(st == c->code && m == NULL, "%s: status %s, model %p", c->file, ab_status_name(st), (void *)m);
    AB_TEST_CHECK(strcmp(buf, c->expect) == 0, "%s:\n       got      %s\n       expected %s", c->file, buf, c->expect);
    ab_input_model_destroy(&m);
  }
  /* a shifted file is reported once, not on every line below the gap */
  {
    ab_input_model *m = NULL;
    ab_ctx_clear(ctx);
    ab_input_bmodes_read(ctx, "bad_shifted.bmi", &m);
    AB_TEST_CHECK(ab_ctx_error_count(ctx) == 1, "shifted file: %d messages, expected 1", ab_ctx_error_count(ctx));
    ab_input_model_destroy(&m);
  }
  /* several problems reported at once, in file order */
  {
    ab_input_model *m = NULL;
    ab_status st;
    edit_file(REF "Test01_nonunif_blade.bmi", "bad_two.bmi", 7, "x  rot_rpm", 37, "0  flp_stff_mult", 0);
    ab_ctx_clear(ctx);
    st = ab_input_bmodes_read(ctx, "bad_two.bmi", &m);
    AB_TEST_CHECK(st == AB_E_INPUT && ab_ctx_error_count(ctx) == 2, "two problems reported (%d)",
                  ab_ctx_error_count(ctx));
    if (ab_ctx_error_count(ctx) == 2) {
      ab_err_format(ab_ctx_error_get(ctx, 1), buf, sizeof buf);
      AB_TEST_CHECK(strcmp(buf, "bad_two.bmi:37:1: error: flp_stff_mult must be > 0 [-], got \"0\"") == 0,
                    "second message: %s", buf);
    }
  }
}

/* ------------------------------------------------------------------------------------------------ writer */
static int same(double a, double b, double rtol) { return a == b || fabs(a - b) <= rtol * fmax(fabs(a), fabs(b)); }

static void test_write_files(ab_ctx *ctx) {
  ab_input_model *m = read_ok(ctx, REF "Test02_blade_with_tip_mass.bmi");
  ab_input_sections back;
  ab_status st;
  char *y;
  char buf[1024];
  memset(&back, 0, sizeof back);
  if (!m) return;
  ab_ctx_clear(ctx);
  st = ab_input_model_write(ctx, m, ".", "t02");
  AB_TEST_CHECK(st == AB_OK, "write t02: %s", first_msg(ctx, buf, sizeof buf));
  y = slurp("t02.yaml");
  AB_TEST_CHECK(y && strstr(y, "speed_rpm: 60\n") && strstr(y, "  sections: \"t02_sections.csv\"\n") &&
                    strstr(y, "    - {r: 35, mass: 40, cg_offset: -0.05, I_flap: 1.75, I_lag: 10, I_torsion: 2.5}\n") &&
                    strstr(y, "# source: " REF "Test02_blade_with_tip_mass.bmi\n") &&
                    strstr(y, "name: \"Sample non-uniform blade with tip mass\"\n"),
                "t02.yaml content:\n%s", y ? y : "(none)");
  free(y);
  /* the CSV reads back through the section reader to the same numbers (angles via degrees: 4 ulp) */
  ab_ctx_clear(ctx);
  st = ab_input_sections_read(ctx, "t02_sections.csv", &back);
  AB_TEST_CHECK(st == AB_OK, "sections read back: %s", first_msg(ctx, buf, sizeof buf));
  if (st == AB_OK) {
    int bad = 0;
    AB_TEST_CHECK(back.n == m->sections.n, "rows %d", back.n);
    for (int c = 0; c < AB_INPUT_NCOL && back.n == m->sections.n; c++) {
      if ((back.col[c] == NULL) != (m->sections.col[c] == NULL)) bad++;
      if (!back.col[c] || !m->sections.col[c]) continue;
      for (int i = 0; i < back.n; i++) bad += !same(back.col[c][i], m->sections.col[c][i], ULP4);
    }
    AB_TEST_CHECK(bad == 0, "section table round trip: %d differences", bad);
  }
  ab_input_sections_clear(&back);
  /* a failing commit leaves no partial file under the target name */
  remove("t02f.yaml");
  remove("t02f_sections.csv");
  ab_ctx_clear(ctx);
  ab_ctx_set_write_fail(ctx, 2);
  st = ab_input_model_write(ctx, m, ".", "t02f");
  AB_TEST_CHECK(
      st == AB_E_IO && strcmp(first_msg(ctx, buf, sizeof buf),
                              "aeroblade: error: cannot write ./t02f.yaml: no space left on device (simulated)") == 0,
      "simulated full disk: %s", buf);
  {
    FILE *f = fopen("t02f.yaml", "r");
    AB_TEST_CHECK(f == NULL, "no t02f.yaml after the failed commit");
    if (f) fclose(f);
  }
  ab_ctx_set_write_fail(ctx, 0);
  ab_ctx_clear(ctx);
  st = ab_input_model_write(ctx, m, "no_such_dir", "x");
  AB_TEST_CHECK(st == AB_E_IO && strstr(first_msg(ctx, buf, sizeof buf),
                                        "no_such_dir/x_sections.csv: No such file or directory") != NULL,
                "missing directory: %s", buf);
  /* writer usage and a name the CSV cannot carry */
  ab_ctx_clear(ctx);
  st = ab_input_model_write(ctx, NULL, ".", "x");
  AB_TEST_CHECK(
      st == AB_E_USAGE && strcmp(first_msg(ctx, buf, sizeof buf),
                                 "aeroblade: error: ab_input_model_write: model, dir and stem are required") == 0,
      "no model: %s", buf);
  ab_ctx_clear(ctx);
  st = ab_input_bmodes_read(ctx, NULL, NULL);
  AB_TEST_CHECK(
      st == AB_E_USAGE && strcmp(first_msg(ctx, buf, sizeof buf),
                                 "aeroblade: error: ab_input_bmodes_read: path and model must not be NULL") == 0,
      "reader without arguments: %s", buf);
  ab_ctx_clear(ctx);
  st = ab_input_model_write(ctx, m, ".", "a/b");
  AB_TEST_CHECK(
      st == AB_E_USAGE && strcmp(first_msg(ctx, buf, sizeof buf),
                                 "aeroblade: error: ab_input_model_write: stem \"a/b\" must not contain '/'") == 0,
      "stem with a slash: %s", buf);
  {
    int n = m->sections.n;
    m->sections.n = 1;
    ab_ctx_clear(ctx);
    st = ab_input_model_write(ctx, m, ".", "nosec");
    m->sections.n = n;
    AB_TEST_CHECK(st == AB_E_USAGE &&
                      strcmp(first_msg(ctx, buf, sizeof buf),
                             "aeroblade: error: ab_input_model_write: the model has no section table to write") == 0,
                  "no section table: %s", buf);
  }
  m->sections.airfoil = ab_calloc(ctx, (size_t)m->sections.n, sizeof *m->sections.airfoil);
  for (int i = 0; m->sections.airfoil && i < m->sections.n; i++) m->sections.airfoil[i] = ab_strdup(ctx, "NACA,0012");
  ab_ctx_clear(ctx);
  st = ab_input_model_write(ctx, m, ".", "comma");
  AB_TEST_CHECK(st == AB_E_INPUT && strcmp(first_msg(ctx, buf, sizeof buf), REF
                                           "blade_sec_props.dat:6:1: error: airfoil name \"NACA,0012\" cannot be "
                                           "written to a CSV table (it holds a comma, quote, '#' or line end)") == 0,
                "airfoil name with a comma: %s", buf);
  ab_input_model_destroy(&m);
}

/* Fields of a and b that differ by more than t relative (t = 0: not bit-identical). */
static int model_diff(const ab_input_model *a, const ab_input_model *b, double t) {
  int d = 0;
  d += strcmp(a->name, b->name) != 0;
  d += a->rotor.blades != b->rotor.blades;
  d += !same(a->rotor.radius, b->rotor.radius, t) + !same(a->rotor.omega, b->rotor.omega, t);
  d += !same(a->rotor.precone, b->rotor.precone, t) + !same(a->pitch, b->pitch, t);
  d += a->root.type != b->root.type || !same(a->root.offset, b->root.offset, t);
  d += a->root.has_pitch_spring != b->root.has_pitch_spring;
  d += a->n_elements != b->n_elements || a->n_nodes != b->n_nodes;
  for (int i = 0; i < a->n_nodes && a->n_nodes == b->n_nodes; i++) d += !same(a->nodes[i], b->nodes[i], t);
  d += a->sections.n != b->sections.n;
  for (int c = 0; c < AB_INPUT_NCOL && a->sections.n == b->sections.n; c++) {
    if ((a->sections.col[c] == NULL) != (b->sections.col[c] == NULL)) {
      d++;
      continue;
    }
    if (!a->sections.col[c]) continue;
    for (int i = 0; i < a->sections.n; i++) d += !same(a->sections.col[c][i], b->sections.col[c][i], t);
  }
  d += a->n_point_masses != b->n_point_masses;
  for (int i = 0; i < a->n_point_masses && a->n_point_masses == b->n_point_masses; i++) {
    const ab_input_point_mass *p = &a->point_masses[i], *q = &b->point_masses[i];
    d += !same(p->r, q->r, t) + !same(p->mass, q->mass, t) + !same(p->cg_offset, q->cg_offset, t);
    d += !same(p->I_flap, q->I_flap, t) + !same(p->I_lag, q->I_lag, t) + !same(p->I_torsion, q->I_torsion, t);
  }
  d += !same(a->structure.stiffness_factor, b->structure.stiffness_factor, t);
  d += a->structure.damping.model != b->structure.damping.model;
  d += a->aero.present != b->aero.present;
  d += !same(a->operating.density, b->operating.density, t) + !same(a->simulation.dpsi, b->simulation.dpsi, t);
  d += a->simulation.revs != b->simulation.revs;
  return d;
}

static void test_round_trip(ab_ctx *ctx) {
  static const char *files[] = {"Test01_nonunif_blade.bmi", "Test02_blade_with_tip_mass.bmi", "wright_uniform.bmi",
                                "nrel5mw_blade.bmi"};
  char buf[1024];
  for (int k = 0; k < 5; k++) {
    char path[512], stem[32], yaml[64];
    ab_input_model *a, *b = NULL;
    ab_status st;
    if (k < 4)
      snprintf(path, sizeof path, "%s%s", REF, files[k]);
    else
      snprintf(path, sizeof path, "mult.bmi"); /* multipliers, pitch, precone, inertia twist */
    a = read_ok(ctx, path);
    if (!a) continue;
    snprintf(stem, sizeof stem, "rt%d", k);
    ab_ctx_clear(ctx);
    st = ab_input_model_write(ctx, a, ".", stem);
    AB_TEST_CHECK(st == AB_OK, "write %s: %s", stem, first_msg(ctx, buf, sizeof buf));
    snprintf(yaml, sizeof yaml, "%s.yaml", stem);
    ab_ctx_clear(ctx);
    st = ab_input_model_read(ctx, yaml, &b);
    AB_TEST_CHECK(st == AB_OK && b, "read back %s: %s", yaml, first_msg(ctx, buf, sizeof buf));
    if (b) {
      /* the writer prints the shortest decimal the reader turns back into the same double, angles and rpm
       * included (input/model_write.c num_in): bit-identical, not merely 1e-15 */
      int d = model_diff(a, b, 0.0);
      AB_TEST_CHECK(d == 0, "%s: bmi -> yaml -> model bit-identical (%d differences)", path, d);
      AB_TEST_CHECK(strcmp(b->format, "yaml") == 0, "read back as yaml");
    }
    ab_input_model_destroy(&a);
    ab_input_model_destroy(&b);
  }
  /* and the dispatch: ab_input_model_read on a .bmi path comes here */
  {
    ab_input_model *m = NULL;
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(
        ab_input_model_read(ctx, REF "Test01_nonunif_blade.bmi", &m) == AB_OK && m && strcmp(m->format, "bmi") == 0,
        "ab_input_model_read dispatches .bmi: %s", first_msg(ctx, buf, sizeof buf));
    ab_input_model_destroy(&m);
  }
}

/* A YAML model using every block the writer emits (hinged root with springs and damper, uniform mesh, inline
 * sections with chord and airfoil, two point masses, structure factors with Rayleigh pairs, reduction by per-rev,
 * aero with a C81 table, Prandtl tip loss, Peters-He inflow, ground effect, operating with trim, simulation):
 * YAML -> write -> YAML gives the same model. */
static const char *RICH_YAML =
    "name: \"rich: all blocks # not a comment\"\n"
    "rotor: {blades: 4, radius: 5.5, speed: 41.36, precone: 2.5}\n"
    "blade:\n"
    "  root: {type: hinged, offset: 0.3, pitch_spring: 1.5e5, flap_spring: 100.0, lag_spring: 2000.0, lag_damper: "
    "3500.0}\n"
    "  pitch: 1.25\n"
    "  elements: 13\n"
    "  sections:\n"
    "    columns: [r, mass, EI_flap, EI_lag, GJ, EA, GA_flap, GA_lag, I_flap, I_lag, twist, cg_offset, tc_offset,"
    " sc_offset, inertia_twist, kA2, chord, ac_offset, airfoil]\n"
    "    rows:\n"
    "      - [0.3, 12.1, 2.1e5, 4.2e6, 1.1e5, 9.0e8, 3.0e7, 2.0e7, 0.004, 0.21, 3.0, 0.01, 0.002, -0.003, 2.0, 1.0e-3,"
    " 0.35, 0.005, NACA0012]\n"
    "      - [5.5, 9.7, 1.9e5, 3.9e6, 0.9e5, 8.0e8, 2.5e7, 1.5e7, 0.003, 0.19, -8.0, 0.02, 0.001, -0.002, -7.0, 0.9e-3,"
    " 0.30, 0.004, NACA0012]\n"
    "  point_masses:\n"
    "    - {r: 5.4, mass: 1.2, cg_offset: 0.02, I_flap: 0.001, I_lag: 0.002, I_torsion: 0.003}\n"
    "    - {r: 2.0, mass: 0.7}\n"
    "structure:\n"
    "  stiffness_factor: 0.75\n"
    "  factors: {flap: 1.1, lag: 0.9, torsion: 1.2, axial: 1.0, mass: 1.05, damping: 2.0}\n"
    "  damping: {model: rayleigh, f1: 5.0, zeta1: 0.01, f2: 20.0, zeta2: 0.02}\n"
    "reduction: {max_per_rev: 12.5}\n"
    "aero:\n"
    "  stations: 24\n"
    "  airfoils: {NACA0012: " AB_REFERENCE_DIR
    "/airfoils/naca0012.c81}\n"
    "  tip_loss: prandtl\n"
    "  inflow: {model: peters-he, harmonics: 3, polynomials: 5}\n"
    "  ground_height: 0.8\n"
    "operating: {density: 1.1, sound_speed: 335.0, mu: 0.15, shaft_tilt: 3.0, collective: 8.5, cyclic_c: 0.5,"
    " cyclic_s: -4.0, trim: {ct: 0.0065}}\n"
    "simulation: {dpsi: 1.5, revs: 12}\n";

static int rich_diff(const ab_input_model *a, const ab_input_model *b) {
  int d = 0;
  const double t = 0.0; /* bit-identical: the writer's numbers read back to the same doubles */
  const ab_input_aero *x = &a->aero, *y = &b->aero;
  const ab_input_damping *p = &a->structure.damping, *q = &b->structure.damping;
  d += !same(a->root.pitch_spring, b->root.pitch_spring, t) + !same(a->root.flap_spring, b->root.flap_spring, t);
  d += !same(a->root.lag_spring, b->root.lag_spring, t) + !same(a->root.lag_damper, b->root.lag_damper, t);
  d += !same(a->structure.f_flap, b->structure.f_flap, t) + !same(a->structure.f_lag, b->structure.f_lag, t);
  d += !same(a->structure.f_torsion, b->structure.f_torsion, t) + !same(a->structure.f_mass, b->structure.f_mass, t);
  d += !same(a->structure.f_damping, b->structure.f_damping, t) + !same(a->structure.f_axial, b->structure.f_axial, t);
  d += p->rayleigh_from_pairs != q->rayleigh_from_pairs || !same(p->f1, q->f1, t) || !same(p->zeta2, q->zeta2, t);
  d += !same(p->eta, q->eta, t) + !same(p->lambda, q->lambda, t);
  d += a->reduction.modes != b->reduction.modes || !same(a->reduction.max_per_rev, b->reduction.max_per_rev, t);
  d += x->stations != y->stations || x->n_airfoils != y->n_airfoils || x->tip_loss_prandtl != y->tip_loss_prandtl;
  d += x->inflow != y->inflow || x->harmonics != y->harmonics || x->polynomials != y->polynomials;
  d += !same(x->ground_height, y->ground_height, t) + !same(x->tip_loss_B, y->tip_loss_B, t);
  d += x->n_airfoils == 1 && y->n_airfoils == 1 && strcmp(x->airfoils[0].name, y->airfoils[0].name) != 0;
  d += (a->sections.airfoil == NULL) != (b->sections.airfoil == NULL);
  for (int i = 0; a->sections.airfoil && b->sections.airfoil && i < a->sections.n; i++)
    d += strcmp(a->sections.airfoil[i], b->sections.airfoil[i]) != 0;
  d += !same(a->operating.sound_speed, b->operating.sound_speed, t) + !same(a->operating.mu, b->operating.mu, t);
  d += !same(a->operating.shaft_tilt, b->operating.shaft_tilt, t);
  d += !same(a->operating.collective, b->operating.collective, t);
  d += !same(a->operating.cyclic_c, b->operating.cyclic_c, t) + !same(a->operating.cyclic_s, b->operating.cyclic_s, t);
  d += a->operating.has_trim != b->operating.has_trim || !same(a->operating.trim_ct, b->operating.trim_ct, t);
  return d;
}

static void test_rich_round_trip(ab_ctx *ctx) {
  ab_input_model *a = NULL, *b = NULL;
  char buf[1024];
  ab_status st;
  spit("rich.yaml", RICH_YAML);
  ab_ctx_clear(ctx);
  st = ab_input_model_read(ctx, "rich.yaml", &a);
  AB_TEST_CHECK(st == AB_OK, "rich.yaml reads: %s", first_msg(ctx, buf, sizeof buf));
  if (!a) return;
  ab_ctx_clear(ctx);
  st = ab_input_model_write(ctx, a, ".", "rich_out");
  AB_TEST_CHECK(st == AB_OK, "rich.yaml written: %s", first_msg(ctx, buf, sizeof buf));
  ab_ctx_clear(ctx);
  st = ab_input_model_read(ctx, "rich_out.yaml", &b);
  AB_TEST_CHECK(st == AB_OK && b, "rich_out.yaml reads back: %s", first_msg(ctx, buf, sizeof buf));
  if (b) {
    int d = model_diff(a, b, 0.0), e = rich_diff(a, b);
    AB_TEST_CHECK(d == 0 && e == 0, "YAML -> write -> YAML: %d + %d differences (bit-identical)", d, e);
    AB_TEST_CHECK(b->root.type == AB_INPUT_ROOT_HINGED && b->n_elements == 13 && b->n_point_masses == 2 &&
                      b->aero.present && b->aero.inflow == AB_INPUT_INFLOW_PETERS_HE,
                  "hinged, 13 elements, 2 point masses, aero with Peters-He read back");
  }
  ab_input_model_destroy(&a);
  ab_input_model_destroy(&b);
}

/* ------------------------------------------------------------------------------------------------ allocation */
static void test_alloc_failures(ab_ctx *ctx) {
  long n_alloc;
  int clean = 1, n_ok = 0;
  ab_input_model *m = NULL;
  ab_ctx_clear(ctx);
  {
    long a0 = ab_ctx_alloc_count(ctx);
    if (ab_input_bmodes_read(ctx, REF "Test02_blade_with_tip_mass.bmi", &m) != AB_OK) clean = 0;
    n_alloc = ab_ctx_alloc_count(ctx) - a0;
    ab_input_model_destroy(&m);
  }
  AB_TEST_CHECK(clean && n_alloc > 5, "allocations in one read: %ld", n_alloc);
  for (long n = 1; n <= n_alloc + 1; n++) {
    ab_status st;
    ab_ctx_clear(ctx);
    ab_ctx_set_alloc_fail(ctx, n, 0);
    st = ab_input_bmodes_read(ctx, REF "Test02_blade_with_tip_mass.bmi", &m);
    if (n <= n_alloc && (st != AB_E_NOMEM || m != NULL)) clean = 0;
    if (st == AB_OK) n_ok++;
    ab_input_model_destroy(&m);
  }
  ab_ctx_set_alloc_fail(ctx, 0, 0);
  AB_TEST_CHECK(clean && n_ok == 1, "reader: every failed allocation returns AB_E_NOMEM and no model (%ld cases)",
                n_alloc);
  /* the writer */
  m = read_ok(ctx, REF "Test02_blade_with_tip_mass.bmi");
  if (m) {
    long a0, nw;
    ab_ctx_clear(ctx);
    a0 = ab_ctx_alloc_count(ctx);
    clean = ab_input_model_write(ctx, m, ".", "alloc") == AB_OK;
    nw = ab_ctx_alloc_count(ctx) - a0;
    for (long n = 1; n <= nw; n++) {
      ab_ctx_clear(ctx);
      ab_ctx_set_alloc_fail(ctx, n, 0);
      if (ab_input_model_write(ctx, m, ".", "alloc") != AB_E_NOMEM) clean = 0;
    }
    ab_ctx_set_alloc_fail(ctx, 0, 0);
    AB_TEST_CHECK(clean && nw > 0, "writer: every failed allocation returns AB_E_NOMEM (%ld cases)", nw);
    ab_input_model_destroy(&m);
  }
}

int main(void) {
  ab_ctx *ctx = NULL;
  if (ab_ctx_create(&ctx) != AB_OK) return 3;
  copy_file(REF "blade_sec_props.dat", "blade_sec_props.dat");
  test_test01(ctx);
  test_test02_tip_mass(ctx);
  test_wright(ctx);
  test_nrel5mw(ctx);
  test_multipliers(ctx);
  test_crlf_tabs(ctx);
  test_bad(ctx);
  test_write_files(ctx);
  test_round_trip(ctx);
  test_rich_round_trip(ctx);
  test_alloc_failures(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
