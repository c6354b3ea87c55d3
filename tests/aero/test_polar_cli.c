/* `aeroblade polar` (cli/cmd_polar.c) run as a user would: JSON contract of spec/cli.md, values equal
 * the library's interpolation, clamped flag, human output, and the usage / bad-input exits with their messages;
 * ranges and lists (--alpha FROM:TO:N, --mach M1,M2): every point equal to the single lookup, and the --plot file.
 * SPDX-License-Identifier: GPL-2.0-or-later */
/* clang-format off */
#include "ab_test.h" /* first: it sets the feature macros */
/* clang-format on */
#include <cjson/cJSON.h>
#include <sys/wait.h>

#include "aero/ab_aero.h"

#define REF AB_REFERENCE_DIR "/airfoils/"

static char out_buf[65536], err_buf[16384];

static void slurp(const char *path, char *buf, size_t n) {
  FILE *f = fopen(path, "r");
  size_t k = 0;
  if (f) {
    k = fread(buf, 1, n - 1, f);
    fclose(f);
  }
  buf[k] = '\0';
}

/* Run the CLI with `args`; returns its exit status, stdout/stderr in out_buf/err_buf. */
static int run(const char *args) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "'%s' polar %s >polar_out.txt 2>polar_err.txt", AB_CLI, args);
  int rc = system(cmd);
  slurp("polar_out.txt", out_buf, sizeof out_buf);
  slurp("polar_err.txt", err_buf, sizeof err_buf);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void check_json(const char *file, double alpha_deg, double mach, int expect_clamped) {
  char args[1024];
  snprintf(args, sizeof args, "%s%s --alpha %.17g --mach %.17g --json", REF, file, alpha_deg, mach);
  int rc = run(args);
  AB_TEST_CHECK(rc == 0, "polar %s %g %g: exit 0 (got %d, stderr: %s)", file, alpha_deg, mach, rc, err_buf);
  cJSON *o = cJSON_Parse(out_buf);
  AB_TEST_CHECK(o != NULL, "polar --json: one JSON object on stdout");
  if (!o) return;
  /* reference: the library's own interpolation of the same table */
  ab_ctx *ctx = NULL;
  ab_input_c81 *t = NULL;
  ab_aero_airfoil *af = NULL;
  ab_aero_coeffs c = {0, 0, 0, 0};
  char path[512];
  snprintf(path, sizeof path, "%s%s", REF, file);
  ab_ctx_create(&ctx);
  ab_input_c81_read(ctx, path, &t);
  ab_aero_airfoil_create_c81(ctx, t, &af);
  ab_aero_airfoil_eval(ctx, af, alpha_deg * AB_DEG, mach, NULL, &c);
  cJSON *cmd = cJSON_GetObjectItem(o, "command");
  AB_TEST_CHECK(cJSON_IsString(cmd) && strcmp(cmd->valuestring, "polar") == 0, "\"command\": \"polar\"");
  const char *keys[3] = {"cl", "cd", "cm"};
  const double vals[3] = {c.cl, c.cd, c.cm};
  for (int k = 0; k < 3; k++) {
    cJSON *v = cJSON_GetObjectItem(o, keys[k]);
    /* cJSON prints 15 significant digits (%1.15g, cJSON.c print_number): equal to 1e-14 relative */
    AB_TEST_CHECK(cJSON_IsNumber(v) && fabs(v->valuedouble - vals[k]) <= 1e-14 * fmax(fabs(vals[k]), 1e-300),
                  "polar %s: %s = %.17g (library %.17g)", file, keys[k], cJSON_IsNumber(v) ? v->valuedouble : NAN,
                  vals[k]);
  }
  cJSON *cl = cJSON_GetObjectItem(o, "clamped");
  AB_TEST_CHECK(cJSON_IsBool(cl) && cJSON_IsTrue(cl) == expect_clamped && c.clamped == expect_clamped,
                "polar %s alpha %g Mach %g: clamped = %d", file, alpha_deg, mach, expect_clamped);
  cJSON_Delete(o);
  ab_aero_airfoil_destroy(&af);
  ab_input_c81_destroy(&t);
  ab_ctx_destroy(&ctx);
}

static void check_fail(const char *args, int expect_rc, const char *expect_msg) {
  int rc = run(args);
  AB_TEST_CHECK(rc == expect_rc && strstr(err_buf, expect_msg) != NULL && out_buf[0] == '\0',
                "polar %s: exit %d (got %d) with \"%s\" on stderr (got \"%s\"), nothing on stdout", args, expect_rc, rc,
                expect_msg, err_buf);
}

static int count(const char *hay, const char *needle) {
  int n = 0;
  for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle)) n++;
  return n;
}

/* Point k of a --json points array: alpha, mach, cl, cd, cm (NAN where missing) and clamped. */
static void point_values(const cJSON *pts, int k, double v[5], int *clamped) {
  static const char *keys[5] = {"alpha", "mach", "cl", "cd", "cm"};
  const cJSON *p = cJSON_GetArrayItem(pts, k), *c = cJSON_GetObjectItem(p, "clamped");
  for (int i = 0; i < 5; i++) {
    const cJSON *x = cJSON_GetObjectItem(p, keys[i]);
    v[i] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
  }
  *clamped = cJSON_IsBool(c) ? cJSON_IsTrue(c) : -1;
}

/* --alpha FROM:TO:N --mach LIST: na * nm points, Mach outer and alpha inner, alpha_i = FROM + (TO - FROM) i / (N - 1),
 * and each point's numbers the very ones the single lookup `--alpha A --mach M --json` prints (exact equality). */
static void check_sweep(const char *file, double from, double to, int na, int nm, const double *mach) {
  char args[1024], ml[256] = "";
  size_t k = 0;
  for (int j = 0; j < nm; j++) k += (size_t)snprintf(ml + k, sizeof ml - k, "%s%.17g", j ? "," : "", mach[j]);
  snprintf(args, sizeof args, "%s%s --alpha %.17g:%.17g:%d --mach %s --json", REF, file, from, to, na, ml);
  int rc = run(args);
  cJSON *o = cJSON_Parse(out_buf), *pts = cJSON_GetObjectItem(o, "points");
  AB_TEST_CHECK(rc == 0 && cJSON_IsArray(pts) && cJSON_GetArraySize(pts) == na * nm,
                "polar %s: exit 0 (got %d, %s) and %d points (got %d)", args, rc, err_buf, na * nm,
                cJSON_IsArray(pts) ? cJSON_GetArraySize(pts) : -1);
  AB_TEST_CHECK(cJSON_GetObjectItem(o, "cl") == NULL, "points output: no single-point \"cl\" at the top level");
  int n_bad = 0, n_clamped = 0;
  for (int j = 0; cJSON_IsArray(pts) && j < nm; j++) {
    for (int i = 0; i < na && j * na + i < cJSON_GetArraySize(pts); i++) {
      double v[5], w[5] = {NAN, NAN, NAN, NAN, NAN}, alpha = i == na - 1 ? to : from + (to - from) * i / (na - 1);
      int cv, cw = -2;
      point_values(pts, j * na + i, v, &cv);
      snprintf(args, sizeof args, "%s%s --alpha %.17g --mach %.17g --json", REF, file, alpha, mach[j]);
      if (run(args) == 0) {
        cJSON *one = cJSON_Parse(out_buf);
        for (int q = 0; q < 5; q++) {
          const cJSON *x = cJSON_GetObjectItem(one, (const char *[]){"alpha", "mach", "cl", "cd", "cm"}[q]);
          w[q] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
        }
        cw = cJSON_IsTrue(cJSON_GetObjectItem(one, "clamped"));
        cJSON_Delete(one);
      }
      int same = v[0] == alpha && v[1] == mach[j] && cv == cw;
      for (int q = 2; q < 5; q++) same = same && v[q] == w[q];
      n_clamped += cv == 1;
      if (!same && n_bad++ < 5)
        AB_TEST_CHECK(0,
                      "%s point %d (Mach %g, alpha %g): cl %.17g cd %.17g cm %.17g clamped %d; single lookup %.17g "
                      "%.17g %.17g %d",
                      file, j * na + i, mach[j], alpha, v[2], v[3], v[4], cv, w[2], w[3], w[4], cw);
    }
  }
  AB_TEST_CHECK(n_bad == 0, "polar %s: all %d points equal the single lookup exactly (%d differ)", file, na * nm,
                n_bad);
  if (ab_test_verbose()) printf("  %s: %d points, %d clamped\n", file, na * nm, n_clamped);
  cJSON_Delete(o);
}

static long file_size(const char *path, unsigned char head[8]) {
  FILE *f = fopen(path, "rb");
  long n = -1;
  memset(head, 0, 8);
  if (f) {
    if (fread(head, 1, 8, f) == 8 && fseek(f, 0, SEEK_END) == 0) n = ftell(f);
    fclose(f);
  }
  return n;
}

int main(void) {
  check_json("naca0012.c81", 5.0, 0.45, 0);
  check_json("naca0012.c81", -175.3, 0.77, 0);
  check_json("naca0012.c81", 200.0, 0.3, 0); /* wraps to -160 deg */
  check_json("sample1.C81", 3.3, 0.72, 0);
  check_json("sample2.C81", 1.7, 0.95, 0);
  check_json("NACA23012.C81", 40.0, 0.3, 1); /* table ends at 30.5 deg */
  check_json("NACA23012.C81", 4.0, 1.2, 1);  /* and at Mach 0.9 */

  int rc = run(REF "naca0012.c81 --alpha 4 --mach 0.3");
  AB_TEST_CHECK(rc == 0 && strstr(out_buf, "CL       0.44") && strstr(out_buf, "PROFILO NACA 0012"),
                "human output: CL at the grid point 4 deg, Mach .3 = .44 (naca0012.c81 line 49)\n%s", out_buf);

  check_fail(REF "naca0012.c81 --mach 0.3", 1, "aeroblade: error: polar: --alpha DEG is required");
  check_fail(REF "naca0012.c81 --alpha 3", 1, "aeroblade: error: polar: --mach M is required");
  check_fail(REF "naca0012.c81 --alpha 3 --mach -0.1", 1, "aeroblade: error: polar: --mach must be >= 0, got -0.1");
  check_fail(REF "naca0012.c81 --alpha x --mach 0.1", 1, "aeroblade: error: --alpha expects a number, got \"x\"");
  check_fail("--alpha 3 --mach 0.1", 1, "aeroblade: error: polar: missing FILE.c81");
  check_fail(REF "naca0012.c81 --alpha 3 --mach 0.1 --foo", 1, "aeroblade: error: unknown option --foo");
  check_fail(REF "none.c81 --alpha 3 --mach 0.1", 1, "none.c81: error: cannot open C81 airfoil table");
  {
    FILE *f = fopen("bad.c81", "w");
    fputs(
        "BAD                           010201020102\n       0.0\n-10.   -1.x\n10.    1.0\n"
        "       0.0\n-10.   .01\n10.    .01\n       0.0\n-10.   0.\n10.    0.\n",
        f);
    fclose(f);
    check_fail("bad.c81 --alpha 3 --mach 0.1 --json", 1,
               "bad.c81:3:8: error: CL alpha row 1: non-numeric field \"-1.x\" in columns 8-14");
  }

  /* ranges and lists: the acceptance case of issue 18, and a table whose edges clamp (NACA 23012 ends at Mach 0.9) */
  {
    const double m2[2] = {0.3, 0.5}, m3[3] = {0.0, 0.72, 1.1};
    check_sweep("naca0012.c81", -4, 16, 21, 2, m2);
    check_sweep("NACA23012.C81", -10, 35, 4, 3, m3);
  }
  rc = run(REF "naca0012.c81 --alpha 0,4 --mach 0.3");
  AB_TEST_CHECK(rc == 0 && strstr(out_buf, " 0.3000       4.0000    0.440000") && !strstr(out_buf, "alpha    "),
                "human table of an alpha list: Mach, alpha, CL per row (CL .44 at 4 deg, Mach .3)\n%s", out_buf);
  rc = run(REF "naca0012.c81 --alpha 0,4 --mach 0.3 --json");
  {
    cJSON *o = cJSON_Parse(out_buf), *pts = cJSON_GetObjectItem(o, "points");
    double v[5];
    int cv = -1;
    if (cJSON_GetArraySize(pts) == 2) point_values(pts, 1, v, &cv);
    AB_TEST_CHECK(rc == 0 && cv == 0 && v[0] == 4 && v[1] == 0.3 && v[2] == 0.44,
                  "a list of two alphas at one Mach gives points (second: alpha 4, CL .44)");
    cJSON_Delete(o);
  }
  /* a range ends at TO exactly (0.9 * 18 / 18 is 0.8999999999999999): the last point is the lookup at Mach 0.9 */
  rc = run(REF "naca0012.c81 --alpha 5 --mach 0:0.9:19 --json");
  {
    cJSON *o = cJSON_Parse(out_buf), *pts = cJSON_GetObjectItem(o, "points");
    double v[5] = {NAN, NAN, NAN, NAN, NAN}, w = NAN;
    int cv = -1;
    if (cJSON_GetArraySize(pts) == 19) point_values(pts, 18, v, &cv);
    cJSON_Delete(o);
    if (run(REF "naca0012.c81 --alpha 5 --mach 0.9 --json") == 0) {
      o = cJSON_Parse(out_buf);
      w = cJSON_GetNumberValue(cJSON_GetObjectItem(o, "cl"));
      cJSON_Delete(o);
    }
    AB_TEST_CHECK(rc == 0 && v[1] == 0.9 && v[2] == w,
                  "--mach 0:0.9:19 ends at Mach 0.9 exactly (%.17g), CL %.17g = %.17g", v[1], v[2], w);
  }
  check_fail(REF "naca0012.c81 --alpha 0:10 --mach 0.3", 1,
             "aeroblade: error: --alpha expects FROM:TO:N (e.g. 0:10:11), got \"0:10\"");
  check_fail(REF "naca0012.c81 --alpha 10:0:5 --mach 0.3", 1,
             "aeroblade: error: --alpha 10:0:5: need FROM < TO and a whole N with 2 <= N <= 100000");
  check_fail(REF "naca0012.c81 --alpha 0:10:2.5 --mach 0.3", 1, "need FROM < TO and a whole N");
  check_fail(REF "naca0012.c81 --alpha 3 --mach 0.3,x", 1,
             "aeroblade: error: --mach expects a comma-separated list of numbers, got \"0.3,x\"");
  check_fail(REF "naca0012.c81 --alpha 3 --mach 0.3,", 1, "--mach expects a comma-separated list of numbers");
  check_fail(REF "naca0012.c81 --alpha 3 --mach 0.3,-0.2", 1, "aeroblade: error: polar: --mach must be >= 0, got -0.2");

  /* --plot: CL, CD, CM against alpha, a curve per Mach; a whole PNG / SVG of plausible size (a 1100 x 1260 picture
   * of three panels with axes, legend and 2 x 21 points is tens of kB; an empty frame or a stub is far smaller) */
  {
    unsigned char h[8];
    long n;
    remove("polar_sweep.png");
    rc = run(REF "naca0012.c81 --alpha -4:16:21 --mach 0.3,0.5 --plot polar_sweep.png --json");
    n = file_size("polar_sweep.png", h);
    AB_TEST_CHECK(rc == 0 && memcmp(h, "\x89PNG\r\n\x1a\n", 8) == 0 && n > 20000 && n < 2000000,
                  "polar --plot PNG written (exit %d, %ld bytes; %s)", rc, n, err_buf);
    {
      cJSON *o = cJSON_Parse(out_buf), *p = cJSON_GetObjectItem(o, "plot");
      AB_TEST_CHECK(cJSON_IsString(p) && strcmp(p->valuestring, "polar_sweep.png") == 0, "JSON names the plot file");
      cJSON_Delete(o);
    }
    remove("polar_sweep.svg");
    rc = run(REF "naca0012.c81 --alpha -4:16:21 --mach 0.3,0.5 --plot polar_sweep.svg");
    n = file_size("polar_sweep.svg", h);
    AB_TEST_CHECK(rc == 0 && n > 20000 && strstr(out_buf, "plot written to polar_sweep.svg"),
                  "polar --plot SVG written (exit %d, %ld bytes)", rc, n);
    /* an SVG is text: its axes and legend can be read (three panels against alpha, a legend entry per Mach) */
    {
      static char svg[1 << 20];
      slurp("polar_sweep.svg", svg, sizeof svg);
      AB_TEST_CHECK(count(svg, "angle of attack alpha [deg]") == 3 && count(svg, "lift coefficient CL [-]") == 1 &&
                        count(svg, "drag coefficient CD [-]") == 1 &&
                        count(svg, "pitching-moment coefficient CM [-]") == 1 && count(svg, ">M = 0.3</tspan>") == 3 &&
                        count(svg, ">M = 0.5</tspan>") == 3,
                    "SVG: alpha axis on 3 panels, CL/CD/CM labels with units, legend M = 0.3 and M = 0.5 on each");
      /* one alpha and a Mach range: against Mach instead, one curve */
      rc = run(REF "naca0012.c81 --alpha 5 --mach 0:0.9:19 --plot polar_mach.svg");
      slurp("polar_mach.svg", svg, sizeof svg);
      AB_TEST_CHECK(rc == 0 && count(svg, "Mach number M [-]") == 3 && count(svg, ">alpha = 5 deg</tspan>") == 3 &&
                        count(svg, "angle of attack") == 0,
                    "SVG of one alpha over Mach: Mach axis on 3 panels, legend alpha = 5 deg (exit %d)", rc);
    }
    check_fail(REF "naca0012.c81 --alpha -4:16:21 --mach 0.3 --plot polar.gif", 1,
               "expected a .png, .svg or .pdf name");
  }
  return ab_test_summary();
}
