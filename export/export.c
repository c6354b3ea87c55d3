/* Export of the reduced blade (docs/export-format.md): the item names and shapes of the in-memory export, content
 * checks shared by the readers, SHA-256 (FIPS 180-4), the reader dispatch. Built from a model: export_build.c.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "export/export_impl.h"

const char *const ab_export_array_name[EXP_NARRAY] = {"freq_hz",
                                                      "damping_ratio",
                                                      "freq_undamped_hz",
                                                      "M",
                                                      "Ke",
                                                      "Komega",
                                                      "G",
                                                      "C",
                                                      "station_r",
                                                      "station_dr",
                                                      "chord",
                                                      "twist",
                                                      "ac_offset",
                                                      "airfoil_w",
                                                      "shape_w",
                                                      "shape_v",
                                                      "shape_phi",
                                                      "slope_w",
                                                      "slope_v",
                                                      "node_r",
                                                      "node_w",
                                                      "node_v",
                                                      "node_phi",
                                                      "ss_A",
                                                      "ss_B",
                                                      "ss_C",
                                                      "ss_D",
                                                      "lq_r",
                                                      "lq_dm",
                                                      "lq_u",
                                                      "lq_v",
                                                      "lq_w",
                                                      "tip_w",
                                                      "tip_v",
                                                      "tip_phi"};

const char *const ab_export_num_name[EXM_NNUM] = {"blades",
                                                  "radius",
                                                  "root_offset",
                                                  "omega_ref",
                                                  "H",
                                                  "modes",
                                                  "stations",
                                                  "nodes",
                                                  "load_points",
                                                  "outputs",
                                                  "n_airfoils",
                                                  "precone_deg",
                                                  "dpsi_deg",
                                                  "revs",
                                                  "density",
                                                  "sound_speed",
                                                  "mu",
                                                  "shaft_tilt_deg",
                                                  "collective_deg",
                                                  "cyclic_c_deg",
                                                  "cyclic_s_deg",
                                                  "tip_loss_B",
                                                  "tip_loss_prandtl",
                                                  "inflow_harmonics",
                                                  "inflow_polynomials",
                                                  "ground_height",
                                                  "linear",
                                                  "cl_alpha",
                                                  "cl0",
                                                  "cd0",
                                                  "cd1",
                                                  "cd2",
                                                  "cm0",
                                                  "format_version",
                                                  "rotor_inertia",
                                                  "speed_dof",
                                                  "governor_gain",
                                                  "governor_integral",
                                                  "governor_torque_max"};

const char *const ab_export_str_name[EXS_NSTR] = {"version", "model",     "model_sha256", "created", "units",
                                                  "frames",  "root_type", "element",      "inflow",  "content_sha256"};

const char *const ab_export_table_field[3][3] = {
    {"alpha", "mach", "CL"}, {"alpha_cd", "mach_cd", "CD"}, {"alpha_cm", "mach_cm", "CM"}};

void ab_export_array_shape(const ab_exp *e, int k, int *rows, int *cols, int *is_vec) {
  int r = 0, c = 1, v = 1;
  switch (k) {
    case EXP_FREQ_HZ:
    case EXP_DAMPING:
    case EXP_FREQ_UNDAMPED:
    case EXP_TIP_W:
    case EXP_TIP_V:
    case EXP_TIP_PHI:
      r = e->n;
      break;
    case EXP_M:
    case EXP_KE:
    case EXP_KOMEGA:
    case EXP_G:
    case EXP_C:
      r = c = e->n, v = 0;
      break;
    case EXP_STATION_R:
    case EXP_STATION_DR:
    case EXP_CHORD:
    case EXP_TWIST:
    case EXP_AC_OFFSET:
    case EXP_AIRFOIL_W:
      r = e->ns;
      break;
    case EXP_SHAPE_W:
    case EXP_SHAPE_V:
    case EXP_SHAPE_PHI:
    case EXP_SLOPE_W:
    case EXP_SLOPE_V:
      r = e->ns, c = e->n, v = 0;
      break;
    case EXP_NODE_R:
      r = e->nn;
      break;
    case EXP_NODE_W:
    case EXP_NODE_V:
    case EXP_NODE_PHI:
      r = e->nn, c = e->n, v = 0;
      break;
    case EXP_SS_A:
      r = c = 2 * e->n, v = 0;
      break;
    case EXP_SS_B:
      r = 2 * e->n, c = e->n, v = 0;
      break;
    case EXP_SS_C:
      r = e->p, c = 2 * e->n, v = 0;
      break;
    case EXP_SS_D:
      r = e->p, c = e->n, v = 0;
      break;
    case EXP_LQ_R:
    case EXP_LQ_DM:
      r = e->nl;
      break;
    case EXP_LQ_U:
    case EXP_LQ_V:
    case EXP_LQ_W:
      r = e->nl, c = e->n, v = 0;
      break;
    default:
      break;
  }
  *rows = r;
  *cols = c;
  *is_vec = v;
}

static void free_names(char **s, int n) {
  if (!s) return;
  for (int i = 0; i < n; i++) ab_free(s[i]);
  ab_free(s);
}

void ab_export_clear(ab_exp *e) {
  if (!e) return;
  for (int k = 0; k < EXP_NARRAY; k++) ab_free(e->arr[k]);
  for (int k = 0; k < EXS_NSTR; k++) ab_free(e->str[k]);
  free_names(e->st_airfoil, e->ns);
  free_names(e->st_airfoil_out, e->ns);
  free_names(e->outputs, e->p);
  if (e->af)
    for (int i = 0; i < e->naf; i++)
      for (int b = 0; b < 3; b++) {
        ab_free(e->af[i].t[b].alpha);
        ab_free(e->af[i].t[b].mach);
        ab_free(e->af[i].t[b].val);
      }
  ab_free(e->af);
  memset(e, 0, sizeof *e);
}

ab_status ab_export_alloc(ab_ctx *ctx, ab_exp *e) {
  ab_status st = AB_OK;
  for (int k = 0; k < EXP_NARRAY; k++) {
    int r, c, v;
    ab_export_array_shape(e, k, &r, &c, &v);
    AB_ALLOC(e->arr[k], (size_t)r * (size_t)c + 1);
  }
  AB_ALLOC(e->st_airfoil, e->ns);
  AB_ALLOC(e->st_airfoil_out, e->ns);
  AB_ALLOC(e->outputs, e->p);
  AB_ALLOC(e->af, e->naf + 1);
cleanup:
  return st;
}

static int count_ok(double v, int lo, int hi) { return isfinite(v) && v == floor(v) && v >= lo && v <= hi; }

ab_status ab_export_sizes_from_meta(ab_ctx *ctx, ab_exp *e, const char *path, int min_bytes) {
  ab_status st = AB_OK;
  static const struct {
    int k, lo, hi;
  } lim[] = {{EXM_MODES, 1, AB_EXPORT_MAX_MODES},
             {EXM_STATIONS, 1, AB_EXPORT_MAX_COUNT},
             {EXM_NODES, 2, AB_EXPORT_MAX_COUNT},
             {EXM_LOAD_POINTS, 0, AB_EXPORT_MAX_COUNT},
             {EXM_OUTPUTS, 0, 64},
             {EXM_N_AIRFOILS, 0, 1000},
             {EXM_BLADES, 1, AB_COUPLING_MAX_BLADES}};
  for (size_t i = 0; i < sizeof lim / sizeof lim[0]; i++)
    AB_CHECK(count_ok(e->num[lim[i].k], lim[i].lo, lim[i].hi), AB_E_INPUT,
             "%s: meta.%s = %g is not a count in %d..%d: not a valid aeroblade export (corrupt or truncated?)", path,
             ab_export_num_name[lim[i].k], e->num[lim[i].k], lim[i].lo, lim[i].hi);
  e->n = (int)e->num[EXM_MODES];
  e->ns = (int)e->num[EXM_STATIONS];
  e->nn = (int)e->num[EXM_NODES];
  e->nl = (int)e->num[EXM_LOAD_POINTS];
  e->p = (int)e->num[EXM_OUTPUTS];
  e->naf = (int)e->num[EXM_N_AIRFOILS];
  if (e->file_bytes > 0) {
    double total = 0.0;
    for (int k = 0; k < EXP_NARRAY; k++) {
      int r, c, v;
      ab_export_array_shape(e, k, &r, &c, &v);
      total += (double)r * (double)c;
    }
    AB_CHECK(total * min_bytes <= (double)e->file_bytes, AB_E_INPUT,
             "%s: meta sizes (modes %d, stations %d, nodes %d, load_points %d) call for %.0f numbers, more than the "
             "%zu-byte file can hold: corrupt or truncated export",
             path, e->n, e->ns, e->nn, e->nl, total, e->file_bytes);
  }
cleanup:
  return st;
}

ab_status ab_export_validate(ab_ctx *ctx, const ab_exp *e, const char *path) {
  ab_status st = AB_OK;
  for (int k = 0; k < EXM_NNUM; k++)
    AB_CHECK(isfinite(e->num[k]), AB_E_INPUT, "%s: meta.%s is not a finite number", path, ab_export_num_name[k]);
  for (int k = 0; k < EXP_NARRAY; k++) {
    int r, c, v;
    ab_export_array_shape(e, k, &r, &c, &v);
    for (size_t i = 0; i < (size_t)r * (size_t)c; i++)
      AB_CHECK(isfinite(e->arr[k][i]), AB_E_INPUT, "%s: item '%s' entry %zu is not a finite number", path,
               ab_export_array_name[k], i + 1);
  }
  const double R = e->num[EXM_RADIUS], r0 = e->num[EXM_ROOT_OFFSET];
  AB_CHECK(R > 0.0 && r0 >= 0.0 && r0 < R, AB_E_INPUT,
           "%s: meta.radius = %g m and meta.root_offset = %g m: expected 0 <= root_offset < radius", path, R, r0);
  AB_CHECK(e->num[EXM_OMEGA_REF] > 0.0 && e->num[EXM_H] > 0.0, AB_E_INPUT,
           "%s: meta.omega_ref = %g rad/s and meta.H = %g must be > 0", path, e->num[EXM_OMEGA_REF], e->num[EXM_H]);
  const int so = e->str[EXS_INFLOW] && strcmp(e->str[EXS_INFLOW], "none") == 0; /* a structure-only export */
  for (int k = 0; k < e->ns; k++) {
    const double r = e->arr[EXP_STATION_R][k];
    AB_CHECK(r >= r0 && r <= R && (k == 0 || r > e->arr[EXP_STATION_R][k - 1]), AB_E_INPUT,
             "%s: station_r(%d) = %g m: stations must increase within the blade (%g..%g m)", path, k + 1, r, r0, R);
    if (so) continue;
    AB_CHECK(e->arr[EXP_CHORD][k] > 0.0, AB_E_INPUT, "%s: chord(%d) = %g m must be > 0", path, k + 1,
             e->arr[EXP_CHORD][k]);
    AB_CHECK(e->arr[EXP_AIRFOIL_W][k] >= 0.0 && e->arr[EXP_AIRFOIL_W][k] <= 1.0, AB_E_INPUT,
             "%s: airfoil_w(%d) = %g must lie in [0, 1]", path, k + 1, e->arr[EXP_AIRFOIL_W][k]);
  }
  for (int i = 0; i < e->naf; i++)
    for (int b = 0; b < 3; b++) {
      const ab_exp_table *t = &e->af[i].t[b];
      for (int j = 1; j < t->n_alpha; j++)
        AB_CHECK(t->alpha[j] > t->alpha[j - 1], AB_E_INPUT, "%s: airfoils '%s' %s: alpha must increase (entry %d)",
                 path, e->af[i].name, ab_export_table_field[b][0], j + 1);
      for (int j = 1; j < t->n_mach; j++)
        AB_CHECK(t->mach[j] > t->mach[j - 1], AB_E_INPUT, "%s: airfoils '%s' %s: Mach must increase (entry %d)", path,
                 e->af[i].name, ab_export_table_field[b][1], j + 1);
      for (int j = 0; j < t->n_alpha * t->n_mach; j++)
        AB_CHECK(isfinite(t->val[j]), AB_E_INPUT, "%s: airfoils '%s' %s: entry %d is not finite", path, e->af[i].name,
                 ab_export_table_field[b][2], j + 1);
    }
  for (int k = 0; k < e->ns && !so; k++) {
    int in = e->num[EXM_LINEAR] != 0.0, out = in;
    for (int i = 0; i < e->naf; i++) {
      if (strcmp(e->st_airfoil[k], e->af[i].name) == 0) in = 1;
      if (strcmp(e->st_airfoil_out[k], e->af[i].name) == 0) out = 1;
    }
    AB_CHECK(in && out, AB_E_INPUT, "%s: station %d names airfoil \"%s\" / \"%s\", not in the airfoils item", path,
             k + 1, e->st_airfoil[k], e->st_airfoil_out[k]);
  }
cleanup:
  return st;
}

/* ---- SHA-256, FIPS 180-4 (section 6.2) -------------------------------------------------------------- */
static const uint32_t sha_k[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

static uint32_t rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

static void sha_block(uint32_t h[8], const unsigned char *p) {
  uint32_t w[64];
  for (int t = 0; t < 16; t++)
    w[t] =
        (uint32_t)p[4 * t] << 24 | (uint32_t)p[4 * t + 1] << 16 | (uint32_t)p[4 * t + 2] << 8 | (uint32_t)p[4 * t + 3];
  for (int t = 16; t < 64; t++) {
    const uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
    const uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
  for (int t = 0; t < 64; t++) {
    const uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + sha_k[t] + w[t];
    const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
    hh = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += hh;
}

void ab_coupling_sha256_hex(const void *data, size_t len, char hex[65]) {
  uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  const unsigned char *p = data;
  unsigned char last[128];
  size_t i = 0;
  for (; i + 64 <= len; i += 64) sha_block(h, p + i);
  const size_t rem = len - i;
  memset(last, 0, sizeof last);
  if (rem) memcpy(last, p + i, rem);
  last[rem] = 0x80;
  const size_t nb = rem + 1 + 8 <= 64 ? 64 : 128;
  const uint64_t bits = (uint64_t)len * 8u;
  for (int k = 0; k < 8; k++) last[nb - 1 - k] = (unsigned char)(bits >> (8 * k));
  sha_block(h, last);
  if (nb == 128) sha_block(h, last + 64);
  for (int k = 0; k < 8; k++) snprintf(hex + 8 * k, 9, "%08x", (unsigned)h[k]);
}

/* Content digest: a byte stream of the export (numbers as IEEE little-endian bytes, strings with lengths). */
typedef struct dbuf {
  unsigned char *p;
  size_t n, cap;
} dbuf;

static int dput(ab_ctx *ctx, dbuf *b, const void *src, size_t n) {
  if (b->n + n > b->cap) {
    size_t cap = 2 * (b->n + n) + 1024;
    unsigned char *q = ab_realloc(ctx, b->p, cap);
    if (!q) return 0;
    b->p = q;
    b->cap = cap;
  }
  memcpy(b->p + b->n, src, n);
  b->n += n;
  return 1;
}

static int dnum(ab_ctx *ctx, dbuf *b, const double *v, size_t n) {
  for (size_t i = 0; i < n; i++) {
    uint64_t u;
    unsigned char c[8];
    memcpy(&u, &v[i], 8);
    for (int k = 0; k < 8; k++) c[k] = (unsigned char)(u >> (8 * k));
    if (!dput(ctx, b, c, 8)) return 0;
  }
  return 1;
}

static int dstr(ab_ctx *ctx, dbuf *b, const char *s) {
  const double len = s ? (double)strlen(s) : -1.0;
  return dnum(ctx, b, &len, 1) && (!s || dput(ctx, b, s, strlen(s)));
}

ab_status ab_export_digest(ab_ctx *ctx, const ab_exp *e, char hex[65]) {
  ab_status st = AB_OK;
  dbuf b = {NULL, 0, 0};
  int ok = dnum(ctx, &b, e->num, EXM_NNUM);
  for (int k = 0; ok && k < EXS_NSTR; k++)
    if (k != EXS_CONTENT_SHA256) ok = dstr(ctx, &b, e->str[k]);
  for (int k = 0; ok && k < EXP_NARRAY; k++) {
    int r, c, v;
    ab_export_array_shape(e, k, &r, &c, &v);
    ok = dnum(ctx, &b, e->arr[k], (size_t)r * (size_t)c);
  }
  for (int k = 0; ok && k < e->ns; k++) ok = dstr(ctx, &b, e->st_airfoil[k]) && dstr(ctx, &b, e->st_airfoil_out[k]);
  for (int k = 0; ok && k < e->p; k++) ok = dstr(ctx, &b, e->outputs[k]);
  for (int i = 0; ok && i < e->naf; i++) {
    ok = dstr(ctx, &b, e->af[i].name);
    for (int t = 0; ok && t < 3; t++) {
      const ab_exp_table *tb = &e->af[i].t[t];
      ok = dnum(ctx, &b, tb->alpha, (size_t)tb->n_alpha) && dnum(ctx, &b, tb->mach, (size_t)tb->n_mach) &&
           dnum(ctx, &b, tb->val, (size_t)tb->n_alpha * (size_t)tb->n_mach);
    }
  }
  AB_CHECK(ok, AB_E_NOMEM, "out of memory (export digest)");
  ab_coupling_sha256_hex(b.p ? (const void *)b.p : (const void *)"", b.n, hex);
cleanup:
  ab_free(b.p);
  return st;
}

ab_status ab_export_check_digest(ab_ctx *ctx, const ab_exp *e, const char *path) {
  ab_status st = AB_OK;
  char hex[65];
  AB_TRY(ab_export_digest(ctx, e, hex));
  AB_CHECK(e->str[EXS_CONTENT_SHA256] && strcmp(hex, e->str[EXS_CONTENT_SHA256]) == 0, AB_E_INPUT,
           "%s: content check failed: meta.content_sha256 does not match the data (the file was modified or corrupted "
           "after export)",
           path);
cleanup:
  return st;
}

/* JSON when the first non-blank byte is '{', otherwise MAT v5 (whose 116-byte text header starts "MATLAB 5.0"). */
ab_status ab_export_read(ab_ctx *ctx, const char *path, ab_exp *e) {
  ab_status st = AB_OK;
  char *text = NULL;
  FILE *f = NULL;
  memset(e, 0, sizeof *e);
  AB_CHECK(path, AB_E_USAGE, "export reader: NULL path");
  f = fopen(path, "rb");
  AB_CHECK(f, AB_E_IO, "%s: cannot open the export file", path);
  {
    struct stat sb;
    AB_CHECK(fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode), AB_E_IO, "%s: not a regular file (a directory?)", path);
  }
  AB_CHECK(fseek(f, 0, SEEK_END) == 0, AB_E_IO, "%s: cannot seek", path);
  const long n = ftell(f);
  AB_CHECK(n >= 0 && fseek(f, 0, SEEK_SET) == 0, AB_E_IO, "%s: cannot seek", path);
  AB_CHECK(n > 0, AB_E_INPUT, "%s: empty file: not an aeroblade export", path);
  AB_ALLOC(text, (size_t)n + 1);
  AB_CHECK(fread(text, 1, (size_t)n, f) == (size_t)n, AB_E_IO, "%s: read error", path);
  fclose(f);
  f = NULL;
  e->file_bytes = (size_t)n;
  size_t i = 0;
  while (i < (size_t)n && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r')) i++;
  if (i < (size_t)n && text[i] == '{') {
    AB_TRY(ab_export_read_json(ctx, path, text, (size_t)n, e));
  } else {
    AB_CHECK(n >= 128, AB_E_INPUT,
             "%s: %ld bytes, neither JSON nor a MAT v5 file (truncated?): not an aeroblade export", path, n);
    AB_TRY(ab_export_read_mat(ctx, path, e));
  }
cleanup:
  if (f) fclose(f);
  ab_free(text);
  if (st != AB_OK) ab_export_clear(e);
  return st;
}

ab_status ab_coupling_lti_write(ab_ctx *ctx, const ab_coupling_lti *lti, const char *model_path, const char *path) {
  ab_status st = AB_OK;
  AB_CHECK(lti && path, AB_E_USAGE, "ab_coupling_lti_write: NULL argument");
  const size_t n = strlen(path);
  if (n > 4 && strcmp(path + n - 4, ".mat") == 0)
    AB_TRY(ab_export_lti_write_mat(ctx, lti, model_path, path));
  else
    AB_TRY(ab_export_lti_write_json(ctx, lti, model_path, path));
cleanup:
  return st;
}
