/* Airfoil coefficients (aero/airfoil.c): table values at grid points, bilinear in between, alpha
 * wrap-around, clamping flag, lookup cache, blending, the analytic model, the airfoil set of a model,
 * lift-curve slope, and every error path with its message.
 * SPDX-License-Identifier: GPL-2.0-or-later */
/* clang-format off */
#include "ab_test.h" /* first: it sets the feature macros */
/* clang-format on */
#include <float.h>

#include "aero/ab_aero.h"

#define REF AB_REFERENCE_DIR "/airfoils/"

static const char *tables[] = {"naca0012.c81", "NACA23012.C81", "sample1.C81", "sample2.C81"};

static int has_error(const ab_ctx *ctx, const char *expect) {
  char msg[1024];
  for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
    ab_err_format(ab_ctx_error_get(ctx, i), msg, sizeof msg);
    if (strstr(msg, expect)) return 1;
  }
  for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
    ab_err_format(ab_ctx_error_get(ctx, i), msg, sizeof msg);
    printf("   got: %s\n", msg);
  }
  return 0;
}

static double coef_of(const ab_aero_coeffs *c, int b) { return b == 0 ? c->cl : b == 1 ? c->cd : c->cm; }

static const ab_input_c81_block *block_of(const ab_input_c81 *t, int b) {
  return b == 0 ? &t->cl : b == 1 ? &t->cd : &t->cm;
}

/* Grid points equal the table; midpoints and random interior points equal the bilinear formula
 * written out here independently (acceptance, issue 5: 1e-6). */
static void test_table(ab_ctx *ctx, const char *file) {
  char path[512];
  ab_input_c81 *t = NULL;
  ab_aero_airfoil *af = NULL;
  snprintf(path, sizeof path, "%s%s", REF, file);
  AB_TEST_CHECK(ab_input_c81_read(ctx, path, &t) == AB_OK, "%s read", file);
  if (!t) return;
  AB_TEST_CHECK(ab_aero_airfoil_create_c81(ctx, t, &af) == AB_OK, "%s airfoil", file);
  ab_aero_lookup hint = {{0, 0, 0}, {0, 0, 0}};
  unsigned seed = 12345u;
  for (int b = 0; b < 3; b++) {
    const ab_input_c81_block *k = block_of(t, b);
    const int nm = k->n_mach;
    double worst_grid = 0.0, worst_mid = 0.0, worst_rand = 0.0;
    int clamped_inside = 0;
    for (int i = 0; i < k->n_alpha; i++)
      for (int j = 0; j < nm; j++) {
        ab_aero_coeffs c;
        ab_aero_airfoil_eval(ctx, af, k->alpha[i], k->mach[j], &hint, &c);
        worst_grid = fmax(worst_grid, fabs(coef_of(&c, b) - k->val[i * nm + j]));
        /* the flag ORs the three blocks, whose ranges may differ: only points inside all of them */
        int inside = 1;
        for (int q = 0; q < 3; q++) {
          const ab_input_c81_block *o = block_of(t, q);
          inside &= k->alpha[i] >= o->alpha[0] && k->alpha[i] <= o->alpha[o->n_alpha - 1] && k->mach[j] >= o->mach[0] &&
                    k->mach[j] <= o->mach[o->n_mach - 1];
        }
        if (inside) clamped_inside |= c.clamped;
        if (i + 1 < k->n_alpha && j + 1 < nm) {
          double f00 = k->val[i * nm + j], f01 = k->val[i * nm + j + 1];
          double f10 = k->val[(i + 1) * nm + j], f11 = k->val[(i + 1) * nm + j + 1];
          double am = 0.5 * (k->alpha[i] + k->alpha[i + 1]), mm = 0.5 * (k->mach[j] + k->mach[j + 1]);
          ab_aero_airfoil_eval(ctx, af, am, mm, &hint, &c);
          worst_mid = fmax(worst_mid, fabs(coef_of(&c, b) - 0.25 * (f00 + f01 + f10 + f11)));
          seed = seed * 1103515245u + 12345u;
          double s = (double)(seed >> 8 & 0xffff) / 65535.0;
          seed = seed * 1103515245u + 12345u;
          double u = (double)(seed >> 8 & 0xffff) / 65535.0;
          double a = k->alpha[i] + s * (k->alpha[i + 1] - k->alpha[i]);
          double m = k->mach[j] + u * (k->mach[j + 1] - k->mach[j]);
          /* weights from the point itself (not from s, u) */
          double ta = (a - k->alpha[i]) / (k->alpha[i + 1] - k->alpha[i]);
          double tm = (m - k->mach[j]) / (k->mach[j + 1] - k->mach[j]);
          double ref = (1 - ta) * (1 - tm) * f00 + (1 - ta) * tm * f01 + ta * (1 - tm) * f10 + ta * tm * f11;
          ab_aero_airfoil_eval(ctx, af, a, m, &hint, &c);
          worst_rand = fmax(worst_rand, fabs(coef_of(&c, b) - ref));
        }
      }
    /* acceptance (issue 5): values equal the tables at grid points and are bilinear between them, 1e-6 */
    AB_TEST_NEAR(worst_grid, 0.0, 1e-6, "grid points equal the table (max |diff|)");
    AB_TEST_NEAR(worst_mid, 0.0, 1e-6, "cell midpoints equal the mean of the 4 corners (max |diff|)");
    AB_TEST_NEAR(worst_rand, 0.0, 1e-6, "random interior points equal the bilinear formula (max |diff|)");
    AB_TEST_CHECK(!clamped_inside, "%s block %d: no clamping at grid points", file, b);
  }
  /* the cache gives the same answer as a cold lookup for a jumping sequence */
  {
    int same = 1;
    for (int n = 0; n < 500; n++) {
      double a = (-200.0 + 400.0 * ((n * 37) % 101) / 100.0) * AB_DEG;
      double m = 1.1 * ((n * 53) % 23) / 22.0;
      ab_aero_coeffs c1, c2;
      ab_aero_airfoil_eval(ctx, af, a, m, &hint, &c1);
      ab_aero_airfoil_eval(ctx, af, a, m, NULL, &c2);
      same &= c1.cl == c2.cl && c1.cd == c2.cd && c1.cm == c2.cm && c1.clamped == c2.clamped;
    }
    AB_TEST_CHECK(same, "%s: cached bracketing indices give the cold-lookup values", file);
  }
  ab_aero_airfoil_destroy(&af);
  ab_input_c81_destroy(&t);
}

static void test_wrap_clamp(ab_ctx *ctx) {
  ab_input_c81 *t0012 = NULL, *t23012 = NULL;
  ab_aero_airfoil *a0012 = NULL, *a23012 = NULL;
  ab_aero_coeffs c1, c2;
  ab_input_c81_read(ctx, REF "naca0012.c81", &t0012);
  ab_input_c81_read(ctx, REF "NACA23012.C81", &t23012);
  if (!t0012 || !t23012) {
    AB_TEST_CHECK(0, "tables for wrap/clamp");
    return;
  }
  ab_aero_airfoil_create_c81(ctx, t0012, &a0012);
  ab_aero_airfoil_create_c81(ctx, t23012, &a23012);
  /* naca0012 covers -180..180: alpha wraps by 360 deg (identity of angles) */
  const double pairs[][2] = {{190.0, -170.0}, {-190.0, 170.0}, {365.0, 5.0}, {-725.0, -5.0}, {530.0, 170.0}};
  for (int k = 0; k < 5; k++) {
    ab_aero_airfoil_eval(ctx, a0012, pairs[k][0] * AB_DEG, 0.45, NULL, &c1);
    ab_aero_airfoil_eval(ctx, a0012, pairs[k][1] * AB_DEG, 0.45, NULL, &c2);
    /* wrapping subtracts multiples of 2 pi in floating point: equal to rounding (1e-9) */
    AB_TEST_NEAR(c1.cl, c2.cl, 1e-9, "wrap-around CL");
    AB_TEST_NEAR(c1.cd, c2.cd, 1e-9, "wrap-around CD");
    AB_TEST_NEAR(c1.cm, c2.cm, 1e-9, "wrap-around CM");
    AB_TEST_CHECK(!c1.clamped, "wrap-around %g deg is not clamped", pairs[k][0]);
  }
  /* NACA23012 covers alpha -12..30.5 deg and Mach 0..0.9: held at the edge and flagged */
  ab_aero_airfoil_eval(ctx, a23012, 40.0 * AB_DEG, 0.3, NULL, &c1);
  ab_aero_airfoil_eval(ctx, a23012, t23012->cl.alpha[16], 0.3, NULL, &c2);
  AB_TEST_CHECK(c1.clamped && !c2.clamped, "alpha 40 deg beyond 30.5 deg: clamped flag (edge itself not clamped)");
  AB_TEST_NEAR(c1.cl, c2.cl, 0.0, "alpha beyond the table: held at the last row");
  ab_aero_airfoil_eval(ctx, a23012, 5.0 * AB_DEG, 1.2, NULL, &c1);
  ab_aero_airfoil_eval(ctx, a23012, 5.0 * AB_DEG, 0.9, NULL, &c2);
  AB_TEST_CHECK(c1.clamped && !c2.clamped, "Mach 1.2 beyond 0.9: clamped");
  AB_TEST_NEAR(c1.cl, c2.cl, 0.0, "Mach beyond the table: held at the last Mach");
  ab_aero_airfoil_eval(ctx, a23012, -30.0 * AB_DEG, 0.0, NULL, &c1);
  AB_TEST_CHECK(c1.clamped && c1.cl == t23012->cl.val[0], "alpha below the table: clamped, first row");
  ab_aero_airfoil_eval(ctx, a23012, 5.0 * AB_DEG, 0.3, NULL, &c1);
  AB_TEST_CHECK(!c1.clamped, "inside the table: not clamped");
  /* alpha outside the table by 360 deg wraps back inside before any clamping: 365 deg == 5 deg */
  ab_aero_airfoil_eval(ctx, a23012, 365.0 * AB_DEG, 0.3, NULL, &c2);
  AB_TEST_CHECK(!c2.clamped && fabs(c1.cl - c2.cl) < 1e-9, "NACA23012 365 deg = 5 deg, not clamped");

  /* blending: (1 - w) C_in + w C_out (linear in r between two tables) */
  {
    ab_aero_blend bl = {a0012, a23012, 0.3};
    ab_aero_lookup h2[2] = {{{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}};
    ab_aero_coeffs cb;
    const double al = 6.3 * AB_DEG, m = 0.42;
    ab_aero_airfoil_eval(ctx, a0012, al, m, NULL, &c1);
    ab_aero_airfoil_eval(ctx, a23012, al, m, NULL, &c2);
    ab_aero_blend_eval(ctx, &bl, al, m, h2, &cb);
    AB_TEST_NEAR(cb.cl, 0.7 * c1.cl + 0.3 * c2.cl, 1e-15, "blend CL (w = 0.3)");
    AB_TEST_NEAR(cb.cd, 0.7 * c1.cd + 0.3 * c2.cd, 1e-15, "blend CD (w = 0.3)");
    AB_TEST_NEAR(cb.cm, 0.7 * c1.cm + 0.3 * c2.cm, 1e-15, "blend CM (w = 0.3)");
    ab_aero_blend_eval(ctx, &bl, 35.0 * AB_DEG, m, h2, &cb);
    AB_TEST_CHECK(cb.clamped, "blend: clamped when one table clamps");
  }

  /* lift-curve slope near zero lift at M = 0: naca0012 CL(+-2 deg) = +-0.211 (file lines 41, 45), zero lift at 0 */
  {
    double a, a0;
    AB_TEST_CHECK(ab_aero_airfoil_lift_slope(ctx, a0012, NULL, &a, &a0) == AB_OK, "naca0012 lift slope");
    /* closed form from the table values: 0.422 / (4 deg in rad) = 6.0447 /rad */
    AB_TEST_NEAR(a, 0.422 / (4.0 * AB_DEG), 1e-12, "naca0012 lift slope [1/rad]");
    AB_TEST_NEAR(a0, 0.0, 1e-15, "naca0012 zero-lift angle");
    /* NACA23012: CL crosses zero between -2.02 deg (-0.065) and 0.01 deg (0.092), file lines 6-7 */
    AB_TEST_CHECK(ab_aero_airfoil_lift_slope(ctx, a23012, NULL, &a, &a0) == AB_OK, "NACA23012 lift slope");
    double z = -2.02 + 2.03 * 0.065 / 0.157; /* deg, linear interpolation of the two rows */
    AB_TEST_NEAR(a0 / AB_DEG, z, 1e-9, "NACA23012 zero-lift angle [deg]");
    /* alpha0 +- 2 deg lie in the rows (-4.02, -2.02) and (0.01, 2.12): slopes 0.150/2.00 and 0.153/2.11 per deg */
    double clp = 0.092 + (z + 2.0 - 0.01) * 0.153 / 2.11, clm = -0.065 + (z - 2.0 + 2.02) * 0.150 / 2.00;
    AB_TEST_NEAR(a, (clp - clm) / (4.0 * AB_DEG), 1e-9, "NACA23012 lift slope [1/rad]");
  }
  ab_aero_airfoil_destroy(&a0012);
  ab_aero_airfoil_destroy(&a23012);
  ab_input_c81_destroy(&t0012);
  ab_input_c81_destroy(&t23012);
}

static void test_linear(ab_ctx *ctx) {
  ab_aero_linear L = {5.73, 0.15, 0.008, 0.02, 0.5, -0.02, 0.01, -0.03, 0.004};
  ab_aero_airfoil *af = NULL;
  AB_TEST_CHECK(ab_aero_airfoil_create_linear(ctx, &L, NULL, &af) == AB_OK, "linear airfoil");
  AB_TEST_CHECK(strcmp(ab_aero_airfoil_name(af), "linear") == 0, "linear default name");
  const double al[] = {-0.3, -0.05, 0.0, 0.07, 0.25, 3.0};
  for (int k = 0; k < 6; k++) {
    ab_aero_coeffs c;
    ab_aero_airfoil_eval(ctx, af, al[k], 0.6, NULL, &c);
    /* seed 004 eqs 23-25 written out; exact to rounding (a few ulp). Reverse flow (3 rad = 172 deg): the
     * small-angle model at the angle to the reversed chord, 3 - pi (a flat plate's lift repeats every 180 deg) */
    const double a = fabs(al[k]) > 0.5 * AB_PI ? al[k] - AB_PI : al[k];
    double cl = L.cl_alpha * a + L.cl0;
    double cd = L.cd2 * a * a + L.cd1 * a + L.cd0;
    double cm = L.cm3 * a * a * a + L.cm2 * a * a + L.cm1 * a + L.cm0;
    AB_TEST_NEAR(c.cl, cl, 8 * DBL_EPSILON * (fabs(cl) + 1), "eq 23 CL");
    AB_TEST_NEAR(c.cd, cd, 8 * DBL_EPSILON * (fabs(cd) + 1), "eq 24 CD");
    AB_TEST_NEAR(c.cm, cm, 8 * DBL_EPSILON * (fabs(cm) + 1), "eq 25 CM");
    AB_TEST_CHECK(!c.clamped, "linear model never clamps");
  }
  ab_aero_coeffs c1, c2;
  ab_aero_airfoil_eval(ctx, af, 0.1 + 2 * AB_PI, 0.0, NULL, &c1);
  ab_aero_airfoil_eval(ctx, af, 0.1, 0.0, NULL, &c2);
  AB_TEST_NEAR(c1.cl, c2.cl, 1e-12, "linear model: alpha wrapped to [-pi, pi)");
  double a, a0;
  AB_TEST_CHECK(
      ab_aero_airfoil_lift_slope(ctx, af, NULL, &a, &a0) == AB_OK && a == L.cl_alpha && a0 == -L.cl0 / L.cl_alpha,
      "linear lift slope = cl_alpha, zero lift at -cl0/cl_alpha");
  ab_aero_airfoil_destroy(&af);
}

/* ---- model-built set ------------------------------------------------------------------------------ */
typedef struct fake_model {
  ab_input_model m;
  double r[4];
  char *names[4];
  ab_srcloc rows[4];
  ab_input_airfoil_ref refs[2];
} fake_model;

static void fake_init(fake_model *f, const char *name2) {
  memset(f, 0, sizeof *f);
  static const double r[4] = {1.0, 2.0, 3.0, 5.0};
  memcpy(f->r, r, sizeof r);
  f->names[0] = "root";
  f->names[1] = "root";
  f->names[2] = (char *)name2;
  f->names[3] = "tip";
  for (int i = 0; i < 4; i++) f->rows[i] = (ab_srcloc){"sec.csv", i + 2, 1};
  f->refs[0] = (ab_input_airfoil_ref){"root", REF "NACA23012.C81", {"model.yaml", 20, 5}};
  f->refs[1] = (ab_input_airfoil_ref){"tip", REF "naca0012.c81", {"model.yaml", 21, 5}};
  f->m.aero.present = 1;
  f->m.aero.n_airfoils = 2;
  f->m.aero.airfoils = f->refs;
  f->m.aero.loc = (ab_srcloc){"model.yaml", 18, 1};
  f->m.sections.n = 4;
  f->m.sections.col[AB_INPUT_COL_R] = f->r;
  f->m.sections.airfoil = f->names;
  f->m.sections.row_loc = f->rows;
  f->m.sections.airfoil_loc = (ab_srcloc){"sec.csv", 1, 20};
  f->m.sections.loc = (ab_srcloc){"model.yaml", 10, 3};
}

static void test_set(ab_ctx *ctx) {
  fake_model f;
  ab_aero_airfoil_set *set = NULL;
  fake_init(&f, "tip");
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_OK && ab_aero_airfoil_set_count(set) == 2,
                "set of 2 airfoils");
  {
    /* NACA23012.C81 spans -12..30.5 deg: one warning at the model line naming it; naca0012 spans -180..180: none */
    char msg[1024] = "";
    if (ab_ctx_warning_count(ctx) >= 1) ab_err_format(ab_ctx_warning_get(ctx, 0), msg, sizeof msg);
    AB_TEST_CHECK(ab_ctx_warning_count(ctx) == 1 && strstr(msg, "model.yaml:20:5: warning: airfoil \"root\"") &&
                      strstr(msg, "the CL table covers alpha -12..30.5 deg only, not -180..180"),
                  "partial-range table warning (got %d: %s)", ab_ctx_warning_count(ctx), msg);
    ab_ctx_clear(ctx);
  }
  if (set) {
    ab_aero_blend b;
    ab_aero_airfoil_set_blend(set, 2.4, &b);
    AB_TEST_CHECK(b.in == ab_aero_airfoil_set_get(set, 0) && b.out == ab_aero_airfoil_set_get(set, 1),
                  "r = 2.4 between root and tip stations");
    AB_TEST_NEAR(b.w, 0.4, 1e-15, "blend weight (r - r1)/(r2 - r1)");
    ab_aero_airfoil_set_blend(set, 1.5, &b);
    AB_TEST_CHECK(b.in == b.out && b.w == 0.0, "same airfoil both sides: no blend");
    ab_aero_airfoil_set_blend(set, 4.0, &b);
    AB_TEST_CHECK(b.in == b.out && b.in == ab_aero_airfoil_set_get(set, 1), "tip airfoil between two tip stations");
    ab_aero_airfoil_set_blend(set, 9.0, &b);
    AB_TEST_CHECK(b.in == ab_aero_airfoil_set_get(set, 1) && b.w == 0.0, "beyond the last station: held");
    AB_TEST_CHECK(strcmp(ab_aero_airfoil_name(ab_aero_airfoil_set_get(set, 1)), "tip") == 0,
                  "airfoil named as in the model");
  }
  ab_aero_airfoil_set_destroy(&set);
  ab_aero_airfoil_set_destroy(&set); /* NULL-safe */

  /* unknown airfoil name: the row of the sections table */
  ab_ctx_clear(ctx);
  fake_init(&f, "NACA9999");
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_E_INPUT && set == NULL, "unknown airfoil rejected");
  AB_TEST_CHECK(
      has_error(ctx, "sec.csv:4:1: error: unknown airfoil \"NACA9999\" in column 'airfoil' (station 3, r = 3 m)"),
      "unknown airfoil message at the row");
  /* missing airfoil column */
  ab_ctx_clear(ctx);
  fake_init(&f, "tip");
  f.m.sections.airfoil = NULL;
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_E_INPUT, "no airfoil column rejected");
  AB_TEST_CHECK(has_error(ctx, "model.yaml:10:3: error: the sections table has no 'airfoil' column"),
                "no airfoil column message");
  /* no airfoils and no linear model */
  ab_ctx_clear(ctx);
  fake_init(&f, "tip");
  f.m.aero.n_airfoils = 0;
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_E_INPUT, "no airfoils rejected");
  AB_TEST_CHECK(has_error(ctx, "model.yaml:18:1: error: aero block names no airfoils"), "no airfoils message");
  /* no stations */
  ab_ctx_clear(ctx);
  fake_init(&f, "tip");
  f.m.sections.col[AB_INPUT_COL_R] = NULL;
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_E_INPUT &&
                    has_error(ctx, "model.yaml:10:3: error: sections table without stations (column r)"),
                "no stations message");
  /* no aero block */
  ab_ctx_clear(ctx);
  fake_init(&f, "tip");
  f.m.aero.present = 0;
  f.m.rotor.loc = (ab_srcloc){"model.yaml", 2, 1};
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_E_INPUT, "no aero block rejected");
  AB_TEST_CHECK(has_error(ctx, "model.yaml:2:1: error: the model has no aero block"), "no aero block message");
  /* unreadable C81 file: the reader's message and the model line naming it */
  ab_ctx_clear(ctx);
  fake_init(&f, "tip");
  f.refs[1].path = REF "missing.c81";
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_E_IO, "missing table rejected");
  AB_TEST_CHECK(has_error(ctx, "missing.c81: error: cannot open C81 airfoil table") &&
                    has_error(ctx, "model.yaml:21:5: error: airfoil \"tip\": its C81 table"),
                "missing table messages");
  /* linear model instead of tables: no airfoil column needed */
  ab_ctx_clear(ctx);
  fake_init(&f, "tip");
  f.m.sections.airfoil = NULL;
  f.m.aero.n_airfoils = 0;
  f.m.aero.has_linear = 1;
  f.m.aero.cl_alpha = 6.0;
  f.m.aero.cd0 = 0.01;
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, &f.m, &set) == AB_OK && ab_aero_airfoil_set_count(set) == 1,
                "aero.linear set");
  if (set) {
    ab_aero_blend b;
    ab_aero_coeffs c;
    ab_aero_airfoil_set_blend(set, 2.5, &b);
    ab_aero_blend_eval(ctx, &b, 0.1, 0.3, NULL, &c);
    AB_TEST_NEAR(c.cl, 0.6, 1e-15, "aero.linear CL = 6.0 * 0.1");
    AB_TEST_NEAR(c.cd, 0.01, 1e-15, "aero.linear CD = cd0");
  }
  ab_aero_airfoil_set_destroy(&set);
  /* allocation failures while building the set: AB_E_NOMEM, no leak (ASan) */
  {
    int ok = 0, fails = 0, all_nomem = 1;
    fake_init(&f, "tip");
    for (long n = 1; n < 400 && !ok; n++) {
      ab_ctx *c2 = NULL;
      ab_ctx_create(&c2);
      ab_ctx_set_alloc_fail(c2, n, 0);
      ab_status st = ab_aero_airfoil_set_create(c2, &f.m, &set);
      if (st == AB_OK)
        ok = 1;
      else {
        fails++;
        all_nomem &= st == AB_E_NOMEM && set == NULL;
      }
      ab_aero_airfoil_set_destroy(&set);
      ab_ctx_destroy(&c2);
    }
    AB_TEST_CHECK(ok && fails > 10 && all_nomem, "set: %d allocation failures each give AB_E_NOMEM", fails);
  }
  ab_ctx_clear(ctx);
}

static void test_errors(ab_ctx *ctx) {
  ab_aero_linear L = {5.73, 0, 0.01, 0, 0, 0, 0, 0, 0};
  ab_aero_airfoil *af = NULL;
  ab_aero_coeffs c;
  ab_aero_airfoil_create_linear(ctx, &L, "lin", &af);
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_aero_airfoil_eval(ctx, af, NAN, 0.3, NULL, &c) == AB_E_NUMERIC &&
                    has_error(ctx, "airfoil \"lin\": angle of attack nan rad or Mach number 0.3 is not finite"),
                "non-finite alpha message");
  ab_ctx_clear(ctx);
  L.cl_alpha = 0.0;
  ab_aero_airfoil_destroy(&af);
  ab_aero_airfoil_create_linear(ctx, &L, "flat", &af);
  double a;
  AB_TEST_CHECK(ab_aero_airfoil_lift_slope(ctx, af, NULL, &a, NULL) == AB_E_INPUT &&
                    has_error(ctx, "airfoil \"flat\": cl_alpha is 0, no zero-lift angle"),
                "zero cl_alpha message");
  ab_aero_airfoil_destroy(&af);
  ab_ctx_clear(ctx);
  L.cd0 = INFINITY;
  AB_TEST_CHECK(ab_aero_airfoil_create_linear(ctx, &L, "inf", &af) == AB_E_INPUT && af == NULL &&
                    has_error(ctx, "aero.linear: coefficient 3 is not finite"),
                "non-finite coefficient message");
  ab_ctx_clear(ctx);
  /* table with no zero lift near alpha = 0 */
  {
    const char *txt =
        "ALL POSITIVE                  010201020102\n"
        "       0.0\n-10.   0.5\n10.    1.5\n"
        "       0.0\n-10.   .01\n10.    .01\n"
        "       0.0\n-10.   0.\n10.    0.\n";
    ab_input_c81 *t = NULL;
    ab_input_c81_read_string(ctx, "pos.c81", txt, strlen(txt), &t);
    ab_aero_airfoil_create_c81(ctx, t, &af);
    AB_TEST_CHECK(ab_aero_airfoil_lift_slope(ctx, af, NULL, &a, NULL) == AB_E_INPUT &&
                      has_error(ctx,
                                "airfoil \"ALL POSITIVE\" (pos.c81): CL at the first Mach number has no zero within "
                                "+-15 deg"),
                  "no zero-lift angle message");
    ab_aero_slope_opts o;
    ab_aero_slope_opts_default(&o);
    o.half_window = 0.0;
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_aero_airfoil_lift_slope(ctx, af, &o, &a, NULL) == AB_E_USAGE &&
                      has_error(ctx, "lift slope: half_window and alpha_search must be > 0 rad"),
                  "bad slope options message");
    ab_aero_airfoil_destroy(&af);
    ab_input_c81_destroy(&t);
  }
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_aero_airfoil_create_c81(ctx, NULL, &af) == AB_E_USAGE &&
                    has_error(ctx, "ab_aero_airfoil_create_c81: NULL argument"),
                "NULL table message");
  ab_ctx_clear(ctx);
  {
    ab_input_c81 empty;
    memset(&empty, 0, sizeof empty);
    strcpy(empty.name, "EMPTY");
    AB_TEST_CHECK(ab_aero_airfoil_create_c81(ctx, &empty, &af) == AB_E_USAGE &&
                      has_error(ctx, "ab_aero_airfoil_create_c81: table \"EMPTY\" has an empty block"),
                  "empty table message");
    ab_ctx_clear(ctx);
  }
  AB_TEST_CHECK(ab_aero_airfoil_create_linear(ctx, NULL, NULL, &af) == AB_E_USAGE &&
                    has_error(ctx, "ab_aero_airfoil_create_linear: NULL argument"),
                "NULL linear message");
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_aero_airfoil_eval(ctx, NULL, 0.0, 0.0, NULL, &c) == AB_E_USAGE &&
                    has_error(ctx, "ab_aero_airfoil_eval: NULL argument"),
                "NULL airfoil eval message");
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_aero_blend_eval(ctx, NULL, 0.0, 0.0, NULL, &c) == AB_E_USAGE &&
                    has_error(ctx, "ab_aero_blend_eval: NULL argument"),
                "NULL blend message");
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_aero_airfoil_lift_slope(ctx, NULL, NULL, &a, NULL) == AB_E_USAGE &&
                    has_error(ctx, "ab_aero_airfoil_lift_slope: NULL argument"),
                "NULL lift slope message");
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_aero_airfoil_set_lift_slope(ctx, NULL, 1.0, NULL, &a) == AB_E_USAGE &&
                    has_error(ctx, "ab_aero_airfoil_set_lift_slope: NULL argument"),
                "NULL set lift slope message");
  ab_ctx_clear(ctx);
  ab_aero_airfoil_set *set = NULL;
  AB_TEST_CHECK(ab_aero_airfoil_set_create(ctx, NULL, &set) == AB_E_USAGE &&
                    has_error(ctx, "ab_aero_airfoil_set_create: NULL argument"),
                "NULL model message");
  ab_ctx_clear(ctx);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_ctx_create(&ctx);
  for (int k = 0; k < 4; k++) test_table(ctx, tables[k]);
  test_wrap_clamp(ctx);
  test_linear(ctx);
  test_set(ctx);
  test_errors(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
