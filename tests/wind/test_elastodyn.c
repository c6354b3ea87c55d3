/* Wind-energy formats (issue 15): export --structure-only and the ElastoDyn blade file with its mode-shape
 * polynomials, checked against the published NREL 5-MW ElastoDyn blade file.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "ab_test.h" /* first: it asks for the POSIX declarations */
#include "ab_test_ctx.h"
#include "export/ab_runtime.h"
#include "export/export_impl.h"

#define NREL5MW AB_EXAMPLES_DIR "/nrel5mw.yaml"
#define ED_REF AB_REFERENCE_DIR "/openfast/NRELOffshrBsline5MW_Blade.dat"

/* An ElastoDyn blade file as numbers: the distributed-property rows (5 columns: the current layout; the
 * PitchAxis column of the older one is dropped) and the 15 mode-shape coefficients, in file order. */
typedef struct ed_file {
  int n, ncoef;
  double row[64][5];
  double coef[15];
} ed_file;

static int ed_read(const char *path, ed_file *ed) {
  FILE *f = fopen(path, "r");
  char line[512];
  int in_table = 0, nst = -1;
  memset(ed, 0, sizeof *ed);
  if (!f) return 0;
  while (fgets(line, sizeof line, f)) {
    double v[6];
    if (strstr(line, "NBlInpSt")) nst = atoi(line);
    if (strstr(line, "DISTRIBUTED BLADE PROPERTIES")) {
      in_table = 1;
      continue;
    }
    if (strstr(line, "BLADE MODE SHAPES")) in_table = 0;
    if (in_table) {
      const int k = sscanf(line, "%lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]);
      if (k >= 5 && ed->n < 64) {
        for (int j = 0; j < 5; j++) ed->row[ed->n][j] = v[j < 1 || k == 5 ? j : j + 1];
        ed->n++;
      }
    }
    if ((strstr(line, "BldFl1Sh(") || strstr(line, "BldFl2Sh(") || strstr(line, "BldEdgSh(")) && ed->ncoef < 15)
      ed->coef[ed->ncoef++] = atof(line);
  }
  fclose(f);
  return ed->ncoef == 15 && ed->n == nst && nst > 0;
}

static double poly(const double *c, double x) {
  double p = 0.0;
  for (int k = 0; k < 5; k++) p += c[k] * pow(x, k + 2);
  return p;
}

/* the constrained fit reproduces a polynomial it can represent and always sums to 1 */
static void test_fit(ab_ctx *ctx) {
  const double c0[5] = {0.3, 1.9, -2.7, 1.1, 0.4}; /* sums to 1 */
  double x[40], phi[40], c[5];
  for (int i = 0; i < 40; i++) {
    x[i] = (i + 1) / 40.0;
    phi[i] = poly(c0, x[i]);
  }
  AB_TEST_CHECK(ab_coupling_elastodyn_fit(ctx, 40, x, phi, c) == AB_OK, "fit: %s", ab_test_first_error(ctx));
  for (int k = 0; k < 5; k++) AB_TEST_NEAR(c[k], c0[k], 1e-9, "exact polynomial recovered (rounding of QR)");
  /* a shape it cannot represent (x^1.5 + a ripple): still sums to 1 exactly */
  for (int i = 0; i < 40; i++) phi[i] = pow(x[i], 1.5) + 0.01 * sin(20.0 * x[i]) - 0.01 * sin(20.0) * x[i];
  AB_TEST_CHECK(ab_coupling_elastodyn_fit(ctx, 40, x, phi, c) == AB_OK, "fit: %s", ab_test_first_error(ctx));
  AB_TEST_NEAR(c[0] + c[1] + c[2] + c[3] + c[4], 1.0, 1e-14, "coefficients sum to 1 (the constraint, exactly)");
  AB_TEST_CHECK(ab_coupling_elastodyn_fit(ctx, 3, x, phi, c) == AB_E_USAGE, "3 points: usage error");
  ab_ctx_clear(ctx);
}

/* The NREL 5-MW blade (examples/nrel5mw.yaml) against the published ElastoDyn blade file. */
static void test_nrel5mw(ab_ctx *ctx) {
  ab_input_model *m = NULL;
  ed_file ours, ref;
  ab_coupling_elastodyn_info info;
  AB_TEST_CHECK(ab_input_model_read(ctx, NREL5MW, &m) == AB_OK, "read %s: %s", NREL5MW, ab_test_first_error(ctx));
  if (!m) return;
  AB_TEST_CHECK(ab_coupling_elastodyn_write(ctx, m, NULL, "nrel5mw_ed.dat", &info) == AB_OK, "write: %s",
                ab_test_first_error(ctx));
  AB_TEST_CHECK(ed_read("nrel5mw_ed.dat", &ours), "our file parses as an ElastoDyn blade file (%d rows, %d coefs)",
                ours.n, ours.ncoef);
  AB_TEST_CHECK(ed_read(ED_REF, &ref), "reference %s parses (%d rows, %d coefs)", ED_REF, ref.n, ref.ncoef);
  AB_TEST_CHECK(info.mode[0] == 0 && info.mode[2] == 1 && info.mode[1] == 2,
                "flap 1, edge 1, flap 2 are modes 1, 2, 3 (got %d %d %d)", info.mode[0] + 1, info.mode[2] + 1,
                info.mode[1] + 1);
  for (int s = 0; s < 3; s++) {
    double sum = 0.0;
    for (int k = 0; k < 5; k++) {
      sum += info.coef[s][k];
      /* the file carries 7 significant digits */
      AB_TEST_NEAR(ours.coef[5 * s + k], info.coef[s][k], 1e-6 * (1.0 + fabs(info.coef[s][k])), "coefficient printed");
    }
    AB_TEST_NEAR(sum, 1.0, 1e-12, "each coefficient set sums to 1 (phi(1) = 1)");
  }
  /* distributed properties: the example's section table is the reference's table (nrel5mw_sections.csv header),
   * with the twist negated back to ElastoDyn's StrcTwst; the reference prints 16 digits, the CSV 6 (its radii
   * to 1e-5 m: BlFract to 1e-6) */
  AB_TEST_CHECK(ours.n == 49 && ref.n == 49, "49 stations (got %d, reference %d)", ours.n, ref.n);
  for (int i = 0; i < ours.n && i < ref.n; i++)
    for (int j = 0; j < 5; j++)
      AB_TEST_CHECK(fabs(ours.row[i][j] - ref.row[i][j]) <= (j == 0 ? 1e-6 : 1e-5 * fabs(ref.row[i][j]) + 1e-12),
                    "station %d column %d: %.9g vs the reference's %.9g", i + 1, j + 1, ours.row[i][j], ref.row[i][j]);
  /* The shapes the polynomials describe, at x = 0.05 .. 1 (20 stations), both normalised to 1 at the tip.
   * Tolerance 5 % (issue 15 acceptance): the reference's origin and rotor speed are not stated (an ADAMS model per
   * forums.nrel.gov/t/blade-mode-shapes-with-bmodes/1441; tests/reference/openfast/README.md), so it is a loose
   * reference; flap 2 is reported and held to the same 5 %. */
  static const char *const names[3] = {"flap 1", "flap 2", "edge 1"};
  for (int s = 0; s < 3; s++) {
    double dmax = 0.0;
    for (int i = 1; i <= 20; i++) {
      const double x = i / 20.0, d = fabs(poly(ours.coef + 5 * s, x) - poly(ref.coef + 5 * s, x));
      if (d > dmax) dmax = d;
    }
    printf("NREL 5-MW %s (%.4f Hz, non-rotating): max |phi - phi_ref| over 20 stations = %.4f (fit rms %.1e)\n",
           names[s], info.freq_hz[s], dmax, info.rms[s]);
    AB_TEST_CHECK(dmax <= 0.05, "%s shape within 5 %% of the published ElastoDyn polynomial: %.4f", names[s], dmax);
  }
  ab_input_model_destroy(&m);
}

/* From BeamDyn to ElastoDyn: the IEA-15-240-RWT BeamDyn blade (6x6 sections) exported as an ElastoDyn blade file,
 * its shapes against the published IEA-15 ElastoDyn polynomials (refitted in 2024, "fixing mode shapes again", from
 * a source and at a rotor speed not stated: a loose reference, held to the 5-MW's 5 % bound). */
static void test_iea15(ab_ctx *ctx) {
  char yaml[512];
  ab_input_model *m = NULL;
  ed_file ours, ref;
  ab_coupling_elastodyn_info info;
  snprintf(yaml, sizeof yaml,
           "rotor: {blades: 3, radius: 120.0, speed_rpm: 0.0}\n"
           "blade:\n  root: {type: clamped, offset: 3.0}\n  elements: 60\n"
           "  sections: {beamdyn: %s/openfast/IEA-15-240-RWT_BeamDyn.dat}\n",
           AB_REFERENCE_DIR);
  AB_TEST_CHECK(ab_input_model_read_string(ctx, "iea15.yaml", yaml, strlen(yaml), &m) == AB_OK, "read: %s",
                ab_test_first_error(ctx));
  if (!m) return;
  AB_TEST_CHECK(ab_coupling_elastodyn_write(ctx, m, NULL, "iea15_ed.dat", &info) == AB_OK, "write: %s",
                ab_test_first_error(ctx));
  AB_TEST_CHECK(
      ed_read("iea15_ed.dat", &ours) && ed_read(AB_REFERENCE_DIR "/openfast/IEA-15-240-RWT_ElastoDyn_blade.dat", &ref),
      "both files parse (%d and %d stations)", ours.n, ref.n);
  static const char *const names[3] = {"flap 1", "flap 2", "edge 1"};
  for (int s = 0; s < 3; s++) {
    double dmax = 0.0;
    for (int i = 1; i <= 20; i++) {
      const double x = i / 20.0, d = fabs(poly(ours.coef + 5 * s, x) - poly(ref.coef + 5 * s, x));
      if (d > dmax) dmax = d;
    }
    printf("IEA-15 %s (%.4f Hz, from BeamDyn, non-rotating): max |phi - phi_ref| over 20 stations = %.4f\n", names[s],
           info.freq_hz[s], dmax);
    AB_TEST_CHECK(dmax <= 0.05, "IEA-15 %s shape within 5 %% of the published polynomial: %.4f", names[s], dmax);
  }
  ab_input_model_destroy(&m);
}

/* export --structure-only: a model without aero block exports; the file reads back; the runtime refuses it */
static void test_structure_only(ab_ctx *ctx) {
  ab_input_model *m = NULL;
  ab_coupling_export_opts o;
  ab_exp e;
  ab_coupling_runtime *rt = NULL;
  memset(&e, 0, sizeof e);
  AB_TEST_CHECK(ab_input_model_read(ctx, NREL5MW, &m) == AB_OK, "read: %s", ab_test_first_error(ctx));
  if (!m) return;
  ab_coupling_export_opts_default(&o);
  AB_TEST_CHECK(ab_coupling_export_write(ctx, m, &o, "so.json", NULL) == AB_E_INPUT &&
                    ab_test_has_message(ctx, "--structure-only"),
                "no aero block without --structure-only: %s", ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  o.structure_only = 1;
  for (int fmt = 0; fmt < 2; fmt++) {
    const char *file = fmt ? "so.json" : "so.mat";
    o.format = fmt ? AB_COUPLING_EXPORT_JSON : AB_COUPLING_EXPORT_MAT;
    AB_TEST_CHECK(ab_coupling_export_write(ctx, m, &o, file, NULL) == AB_OK, "structure-only %s: %s", file,
                  ab_test_first_error(ctx));
    AB_TEST_CHECK(ab_export_read(ctx, file, &e) == AB_OK, "read back %s: %s", file, ab_test_first_error(ctx));
    if (ab_ctx_error_count(ctx) == 0) {
      AB_TEST_CHECK(strcmp(e.str[EXS_INFLOW], "none") == 0 && e.naf == 0 && e.ns == 20, "inflow none, no airfoils");
      /* the first mode of the 5-MW blade at the model's 12.1 rpm: flap, about 0.7 Hz (Jonkman et al. 2009: 0.67 Hz
       * with ElastoDyn's 4.5 % heavier blade) */
      AB_TEST_CHECK(e.n == 8 && e.arr[EXP_FREQ_UNDAMPED][0] > 0.6 && e.arr[EXP_FREQ_UNDAMPED][0] < 0.8,
                    "8 modes, first %.4f Hz", e.n ? e.arr[EXP_FREQ_UNDAMPED][0] : 0.0);
      AB_TEST_NEAR(e.arr[EXP_TWIST][0], m->sections.col[AB_INPUT_COL_TWIST][0] / AB_DEG, 1e-9,
                   "station twist from the section table");
    }
    ab_export_clear(&e);
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(
        ab_coupling_runtime_load(ctx, file, NULL, &rt) == AB_E_INPUT && ab_test_has_message(ctx, "structure-only"),
        "runtime refuses a structure-only export: %s", ab_test_first_error(ctx));
    ab_coupling_runtime_destroy(&rt);
    ab_ctx_clear(ctx);
  }
  ab_input_model_destroy(&m);
}

static void test_errors(ab_ctx *ctx) {
  ab_input_model *m = NULL;
  AB_TEST_CHECK(ab_input_model_read(ctx, AB_EXAMPLES_DIR "/articulated.yaml", &m) == AB_OK, "read: %s",
                ab_test_first_error(ctx));
  if (m) {
    AB_TEST_CHECK(ab_coupling_elastodyn_write(ctx, m, NULL, "hinged_ed.dat", NULL) == AB_E_INPUT &&
                      ab_test_has_message(ctx, "must be clamped"),
                  "hinged root refused: %s", ab_test_first_error(ctx));
    ab_ctx_clear(ctx);
    FILE *f = fopen("hinged_ed.dat", "r");
    AB_TEST_CHECK(f == NULL, "no file written on error");
    if (f) fclose(f);
  }
  ab_input_model_destroy(&m);
  AB_TEST_CHECK(ab_input_model_read(ctx, NREL5MW, &m) == AB_OK, "read: %s", ab_test_first_error(ctx));
  if (m) {
    AB_TEST_CHECK(ab_coupling_elastodyn_write(ctx, m, NULL, "no_such_dir/ed.dat", NULL) == AB_E_IO,
                  "unwritable path: %s", ab_test_first_error(ctx));
    ab_ctx_clear(ctx);
  }
  ab_input_model_destroy(&m);
}

/* every allocation of the ElastoDyn export failing in turn: AB_E_NOMEM each time and no file, then a clean write */
static void test_alloc_fail(void) {
  ab_ctx *ctx0 = NULL;
  ab_input_model *m = NULL;
  long n, bad = 0;
  ab_ctx_create(&ctx0);
  if (ab_input_model_read(ctx0, NREL5MW, &m) != AB_OK) {
    AB_TEST_CHECK(0, "read: %s", ab_test_first_error(ctx0));
    ab_ctx_destroy(&ctx0);
    return;
  }
  (void)remove("af_ed.dat");
  for (n = 1; n < 100000; n++) {
    ab_ctx *ctx = NULL;
    if (ab_ctx_create(&ctx) != AB_OK) break;
    ab_ctx_set_alloc_fail(ctx, n, 0);
    const ab_status st = ab_coupling_elastodyn_write(ctx, m, NULL, "af_ed.dat", NULL);
    const int clean = ab_ctx_alloc_count(ctx) < n;
    ab_ctx_destroy(&ctx);
    if (clean) {
      AB_TEST_CHECK(st == AB_OK, "the export completes after %ld allocations", n - 1);
      break;
    }
    FILE *f = fopen("af_ed.dat", "r");
    if ((st != AB_E_NOMEM || f) && bad++ < 3)
      printf("allocation %ld failed -> %s%s\n", n, ab_status_name(st), f ? ", file left" : "");
    if (f) fclose(f);
  }
  AB_TEST_CHECK(bad == 0 && n > 1 && n < 100000, "every failed allocation gives AB_E_NOMEM and no file (%ld did not)",
                bad);
  ab_input_model_destroy(&m);
  ab_ctx_destroy(&ctx0);
}

/* the command line: text and --json, and the usage errors */
static void test_cli(void) {
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "%s export %s --format elastodyn -o cli_ed.dat --json --quiet > cli_ed.json", AB_CLI,
           NREL5MW);
  AB_TEST_CHECK(system(cmd) == 0, "%s", cmd);
  FILE *f = fopen("cli_ed.json", "r");
  char buf[8192] = {0};
  if (f) {
    (void)!fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
  }
  AB_TEST_CHECK(strstr(buf, "\"format\":\t\"elastodyn\"") && strstr(buf, "\"coefficients\""), "--json: %.200s", buf);
  snprintf(cmd, sizeof cmd, "%s export %s --format elastodyn --modes 4 -o x.dat 2>/dev/null", AB_CLI, NREL5MW);
  AB_TEST_CHECK(WEXITSTATUS(system(cmd)) == 1, "--modes with elastodyn: usage error");
  snprintf(cmd, sizeof cmd, "%s export %s --structure-only --rpm 3 -o x.mat 2>/dev/null", AB_CLI, NREL5MW);
  AB_TEST_CHECK(WEXITSTATUS(system(cmd)) == 1, "--rpm without elastodyn: usage error");
  snprintf(cmd, sizeof cmd, "%s export %s --structure-only -o cli_so.mat --quiet > /dev/null", AB_CLI, NREL5MW);
  AB_TEST_CHECK(system(cmd) == 0, "%s", cmd);
  /* from a BModes .bmi to OpenFAST (the user story): the 5-MW .bmi's ElastoDyn file describes the shapes of
   * the YAML model's (the same blade data, to the .bmi's digits: 1e-3 of the tip value) */
  {
    ed_file a, b;
    snprintf(cmd, sizeof cmd,
             "%s export %s/bmodes/nrel5mw_blade.bmi --format elastodyn -o cli_bmi_ed.dat --quiet > /dev/null", AB_CLI,
             AB_REFERENCE_DIR);
    AB_TEST_CHECK(system(cmd) == 0, "%s", cmd);
    AB_TEST_CHECK(ed_read("cli_bmi_ed.dat", &a) && ed_read("cli_ed.dat", &b), "both ElastoDyn files parse");
    for (int s = 0; s < 3; s++)
      for (int i = 1; i <= 20; i++)
        AB_TEST_NEAR(poly(a.coef + 5 * s, i / 20.0), poly(b.coef + 5 * s, i / 20.0), 1e-3, ".bmi vs YAML shape");
  }
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_ctx_create(&ctx);
  test_fit(ctx);
  test_nrel5mw(ctx);
  test_iea15(ctx);
  test_structure_only(ctx);
  test_errors(ctx);
  test_alloc_fail();
  test_cli();
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
