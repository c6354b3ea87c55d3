/* `aeroblade convert FILE.bmi -o DIR` end to end (spec/cli.md), and the converted model against the .bmi itself:
 * `aeroblade modes` on both must give bit-identical frequencies (the YAML and CSV hold numbers that read back to the
 * very doubles of the .bmi read directly), and the files hold no float noise.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _DEFAULT_SOURCE /* ab_test.h's strsep/strdup and popen: set before any header (clang-format sorts includes) */
#include <cjson/cJSON.h>
#include <ctype.h>
#include <sys/wait.h>

#include "ab_test.h"
#include "core/ab_core.h" /* AB_DEG, AB_RPM: the units the readers multiply by */

#define REF AB_REFERENCE_DIR "/bmodes/"

/* Run a shell command; stdout into *out (malloc'ed), stderr into the file err.txt. Returns the exit status. */
static int run(const char *cmd, char **out) {
  char full[4096];
  FILE *p;
  size_t n = 0, cap = 1 << 16;
  int rc;
  snprintf(full, sizeof full, "%s 2> err.txt", cmd);
  p = popen(full, "r");
  *out = calloc(cap, 1);
  if (!p) return -1;
  while (n + 1 < cap) {
    size_t got = fread(*out + n, 1, cap - 1 - n, p);
    if (got == 0) break;
    n += got;
  }
  rc = pclose(p);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  long n;
  char *s;
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fseek(f, 0, SEEK_SET);
  s = calloc((size_t)n + 1, 1);
  if (fread(s, 1, (size_t)n, f) != (size_t)n) s[0] = 0;
  fclose(f);
  return s;
}

static int modes_freqs(const char *model, double *f, int max) {
  char cmd[2048], *out = NULL;
  int rc, n = 0;
  cJSON *o, *modes, *m;
  snprintf(cmd, sizeof cmd, "%s modes %s --modes 6 --json --quiet", AB_CLI, model);
  rc = run(cmd, &out);
  o = rc == 0 ? cJSON_Parse(out) : NULL;
  modes = o ? cJSON_GetObjectItem(o, "modes") : NULL;
  cJSON_ArrayForEach(m, modes) {
    cJSON *fz = cJSON_GetObjectItem(m, "freq_hz");
    if (n < max && cJSON_IsNumber(fz)) f[n++] = fz->valuedouble;
  }
  if (rc != 0) {
    char *e = slurp("err.txt");
    printf("  %s: exit %d: %s\n", cmd, rc, e ? e : "");
    free(e);
  }
  cJSON_Delete(o);
  free(out);
  return n;
}

/* ---- float noise: a token with more than 15 significant digits where 15 give the same value ---------------- */

static int sig_digits(const char *t, const char *end) {
  int n = 0, lead = 1;
  for (; t < end && *t != 'e' && *t != 'E'; t++) {
    if (*t < '0' || *t > '9' || (lead && *t == '0')) continue;
    lead = 0;
    n++;
  }
  return n;
}

/* The token [t, end) holds noise when it has 16 or 17 significant digits though its 15-digit rounding reads to the
 * same value in SI (the reader multiplies the token by `unit`: AB_DEG for angles, AB_RPM for speed_rpm, else 1). */
static int noisy(const char *t, const char *end, double unit, char *report, size_t n) {
  char b[64];
  double v = strtod(t, NULL);
  if (sig_digits(t, end) <= 15) return 0;
  snprintf(b, sizeof b, "%.15g", v);
  if (strtod(b, NULL) * unit != v * unit) return 0;
  snprintf(report, n, "\"%.*s\" where \"%s\" gives the same value", (int)(end - t), t, b);
  return 1;
}

/* Keys of the YAML writer whose value is in degrees or rpm (spec/input-format.md). */
static double yaml_unit(const char *key, size_t n) {
  static const char *const deg[] = {"precone", "pitch", "shaft_tilt", "collective", "cyclic_c", "cyclic_s", "dpsi"};
  if (n == 9 && strncmp(key, "speed_rpm", n) == 0) return AB_RPM;
  for (size_t k = 0; k < sizeof deg / sizeof deg[0]; k++)
    if (strlen(deg[k]) == n && strncmp(key, deg[k], n) == 0) return AB_DEG;
  return 1.0;
}

/* Noisy numbers of a written YAML model (outside comments and quoted strings); the first is described in report. */
static int yaml_noise(const char *text, char *report, size_t nr) {
  int bad = 0, quoted = 0;
  for (const char *p = text; *p; p++) {
    const char *key, *e;
    if (*p == '#' && !quoted) p += strcspn(p, "\n");
    if (*p == '"') quoted = !quoted;
    if (*p == '\n') quoted = 0;
    if (quoted || !*p || !strchr("-+.0123456789", *p) || (p > text && !strchr(" [{,", p[-1]))) continue;
    strtod(p, (char **)&e);
    if (e == p || !strchr(",]} \n", *e)) continue;
    for (key = p - 1; key > text && *key == ' '; key--) {
    }
    if (*key == ':') { /* `key: value`: the unit goes by the key */
      const char *k0 = key;
      while (k0 > text && (isalnum((unsigned char)k0[-1]) || k0[-1] == '_')) k0--;
      bad += noisy(p, e, yaml_unit(k0, (size_t)(key - k0)), bad ? (char[256]){0} : report, bad ? 256 : nr);
    } else {
      bad += noisy(p, e, 1.0, bad ? (char[256]){0} : report, bad ? 256 : nr);
    }
    p = e - 1;
  }
  return bad;
}

/* Noisy numbers of a written section table (twist and inertia_twist in degrees). */
static int csv_noise(char *text, char *report, size_t nr) {
  double unit[64];
  int ncol = -1, bad = 0;
  for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    int c = 0;
    if (line[0] == '#') continue;
    for (char *f = line, *next; f; f = next, c++) {
      char *end = f + strcspn(f, ",");
      next = *end ? end + 1 : NULL;
      if (ncol < 0) { /* the header */
        size_t n = (size_t)(end - f);
        if (c < 64)
          unit[c] = (n == 5 && strncmp(f, "twist", n) == 0) || (n == 13 && strncmp(f, "inertia_twist", n) == 0) ? AB_DEG
                                                                                                                : 1.0;
      } else if (c < 64 && c < ncol) {
        char *e;
        strtod(f, &e);
        if (e == end) bad += noisy(f, end, unit[c], bad ? (char[256]){0} : report, bad ? 256 : nr);
      }
    }
    if (ncol < 0) ncol = c;
  }
  return bad;
}

int main(void) {
  char cmd[2048], *out = NULL, *err;
  int rc;

  /* convert: files written, human summary */
  snprintf(cmd, sizeof cmd, "%s convert %sTest02_blade_with_tip_mass.bmi -o conv_out", AB_CLI, REF);
  rc = run(cmd, &out);
  AB_TEST_CHECK(rc == 0, "convert exit %d", rc);
  AB_TEST_CHECK(strstr(out, "wrote     conv_out/Test02_blade_with_tip_mass.yaml\n") &&
                    strstr(out, "wrote     conv_out/Test02_blade_with_tip_mass_sections.csv\n") &&
                    strstr(out, "stations  21, nodes 13, point masses 1\n"),
                "convert output:\n%s", out);
  free(out);
  {
    char *y = slurp("conv_out/Test02_blade_with_tip_mass.yaml");
    AB_TEST_CHECK(y && strstr(y, "# source format: bmi\n"), "YAML written with its source header");
    free(y);
  }
  /* --json */
  snprintf(cmd, sizeof cmd, "%s convert %snrel5mw_blade.bmi -o conv_out --json", AB_CLI, REF);
  rc = run(cmd, &out);
  {
    cJSON *o = cJSON_Parse(out);
    cJSON *c = o ? cJSON_GetObjectItem(o, "command") : NULL, *st = o ? cJSON_GetObjectItem(o, "stations") : NULL;
    AB_TEST_CHECK(rc == 0 && cJSON_IsString(c) && strcmp(c->valuestring, "convert") == 0 && cJSON_IsNumber(st) &&
                      st->valueint == 49,
                  "convert --json: exit %d, %s", rc, out);
    cJSON_Delete(o);
  }
  free(out);

  /* errors: bad input -> exit 1 with file:line:col; usage -> exit 1 */
  {
    FILE *f = fopen("cli_tower.bmi", "w");
    char *t = slurp(REF "Test01_nonunif_blade.bmi"), *p6;
    /* line 6 is beam_type: make it a tower */
    p6 = t;
    for (int i = 0; i < 5; i++) p6 = strchr(p6, '\n') + 1;
    p6[0] = '2';
    fputs(t, f);
    fclose(f);
    free(t);
  }
  snprintf(cmd, sizeof cmd, "%s convert cli_tower.bmi -o conv_out", AB_CLI);
  rc = run(cmd, &out);
  err = slurp("err.txt");
  AB_TEST_CHECK(rc == 1 && err &&
                    strstr(err,
                           "cli_tower.bmi:6:1: error: beam_type 2 (tower) is not supported: aeroblade models rotor "
                           "blades, expected 1 (blade)\n"),
                "tower: exit %d, stderr %s", rc, err ? err : "");
  free(out);
  free(err);
  snprintf(cmd, sizeof cmd, "%s convert %sTest01_nonunif_blade.bmi", AB_CLI, REF);
  rc = run(cmd, &out);
  err = slurp("err.txt");
  AB_TEST_CHECK(rc == 1 && err &&
                    strstr(err,
                           "aeroblade: error: convert: -o DIR is required (the directory for the YAML and CSV "
                           "files)\n"),
                "no -o: exit %d, stderr %s", rc, err ? err : "");
  free(out);
  free(err);

  {
    static const struct {
      const char *args, *expect;
    } usage[] = {
        {"convert", "aeroblade: error: convert: missing FILE.bmi (usage: aeroblade convert FILE.bmi -o DIR)\n"},
        {"convert x.bmi -o", "aeroblade: error: convert: -o needs a directory\n"},
        {"convert " REF "Test01_nonunif_blade.bmi -o conv_out/Test02_blade_with_tip_mass.yaml/sub",
         "aeroblade: error: convert: cannot create directory conv_out/Test02_blade_with_tip_mass.yaml/sub: Not a "
         "directory\n"},
        {"convert " REF "Test01_nonunif_blade.bmi -o conv_out --frobnicate",
         "aeroblade: error: unknown option --frobnicate (see --help)\n"},
    };
    for (size_t k = 0; k < sizeof usage / sizeof usage[0]; k++) {
      snprintf(cmd, sizeof cmd, "%s %s", AB_CLI, usage[k].args);
      rc = run(cmd, &out);
      err = slurp("err.txt");
      AB_TEST_CHECK(rc == 1 && err && strcmp(err, usage[k].expect) == 0, "%s: exit %d, stderr %s", usage[k].args, rc,
                    err ? err : "");
      free(out);
      free(err);
    }
  }

  /* the converted model is the same model: bit-identical frequencies from `modes` (the writer prints numbers that
   * read back to the same doubles, rpm and degrees included); and its files hold no float noise (12.1 rpm, not
   * 12.100000000000001: a token of 16-17 digits only where 15 would change the value) */
  {
    static const char *const stems[] = {"Test01_nonunif_blade", "Test02_blade_with_tip_mass", "wright_uniform",
                                        "nrel5mw_blade"};
    for (int k = 0; k < 4; k++) {
      double fa[6], fb[6];
      int na, nb, n_diff = 0, noise;
      char yaml[256], csv[256], report[256] = "";
      char *y, *t;
      snprintf(cmd, sizeof cmd, "%s convert %s%s.bmi -o conv_out", AB_CLI, REF, stems[k]);
      rc = run(cmd, &out);
      free(out);
      AB_TEST_CHECK(rc == 0, "convert %s: exit %d", stems[k], rc);
      snprintf(cmd, sizeof cmd, "%s%s.bmi", REF, stems[k]);
      snprintf(yaml, sizeof yaml, "conv_out/%s.yaml", stems[k]);
      snprintf(csv, sizeof csv, "conv_out/%s_sections.csv", stems[k]);
      na = modes_freqs(cmd, fa, 6);
      nb = modes_freqs(yaml, fb, 6);
      AB_TEST_CHECK(na == 6 && nb == 6, "modes on %s.bmi and its converted .yaml: %d and %d modes", stems[k], na, nb);
      for (int i = 0; i < na && i < nb; i++) n_diff += fa[i] != fb[i];
      AB_TEST_CHECK(n_diff == 0, "%s: freq_hz of the converted model bit-identical (%d of 6 differ; f1 %.17g vs %.17g)",
                    stems[k], n_diff, fb[0], fa[0]);
      y = slurp(yaml);
      noise = y ? yaml_noise(y, report, sizeof report) : -1;
      AB_TEST_CHECK(noise == 0, "%s: no float noise (%d tokens; first %s)", yaml, noise, report);
      if (k == 3)
        AB_TEST_CHECK(y && strstr(y, "\n  speed_rpm: 12.1\n"), "nrel5mw: rot_rpm 12.1 written as speed_rpm: 12.1");
      free(y);
      t = slurp(csv);
      if (k == 3) /* nrel5mw_blade_sections.dat: str_tw 13.308 at the root */
        AB_TEST_CHECK(
            t && strstr(t, "\n1.5,678.935,18110000000,18113600000,5564400000,9729480000,972.86,973.04,-13.308,"),
            "nrel5mw: root row with twist -13.308");
      noise = t ? csv_noise(t, /* cuts t into lines */ report, sizeof report) : -1;
      AB_TEST_CHECK(noise == 0, "%s: no float noise (%d tokens; first %s)", csv, noise, report);
      free(t);
    }
  }
  return ab_test_summary();
}
