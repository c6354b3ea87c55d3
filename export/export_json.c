/* Export in JSON (cJSON): one key per item, matrices as arrays of rows; and its reader for the runtime.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "export/export_impl.h"

/* ---- writer ---------------------------------------------------------------------------------------- */
/* A number printed with the fewest digits (15..17) that read back exactly: cJSON's own printer accepts a
 * 15-digit form within one ulp, and the export must carry the same numbers as the MAT file. */
static cJSON *json_num(double v) {
  char b[40];
  if (!isfinite(v)) return cJSON_CreateNull();
  for (int p = 15; p <= 17; p++) {
    snprintf(b, sizeof b, "%.*g", p, v);
    if (strtod(b, NULL) == v) break;
  }
  return cJSON_CreateRaw(b);
}

static cJSON *json_vec(const double *v, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < n; i++) {
    cJSON *x = json_num(v[i]);
    if (!x || !cJSON_AddItemToArray(a, x)) {
      cJSON_Delete(x);
      cJSON_Delete(a);
      return NULL;
    }
  }
  return a;
}

static cJSON *json_mat(const double *v, int rows, int cols) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < rows; i++) {
    cJSON *r = json_vec(v + (size_t)i * (size_t)cols, cols);
    if (!r || !cJSON_AddItemToArray(a, r)) {
      cJSON_Delete(r);
      cJSON_Delete(a);
      return NULL;
    }
  }
  return a;
}

static cJSON *json_strs(char *const *s, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < n; i++) {
    cJSON *x = cJSON_CreateString(s[i] ? s[i] : "");
    if (!x || !cJSON_AddItemToArray(a, x)) {
      cJSON_Delete(x);
      cJSON_Delete(a);
      return NULL;
    }
  }
  return a;
}

/* Add item to obj under name; NULL item -> 0 (out of memory). */
static int add(cJSON *obj, const char *name, cJSON *item) {
  if (!item) return 0;
  if (!cJSON_AddItemToObject(obj, name, item)) {
    cJSON_Delete(item);
    return 0;
  }
  return 1;
}

/* The document printed to path, atomically. */
static ab_status write_doc(ab_ctx *ctx, const cJSON *root, const char *path) {
  ab_status st = AB_OK;
  ab_atomic_file *af = NULL;
  char *text = cJSON_Print(root);
  AB_CHECK(text, AB_E_NOMEM, "%s: out of memory printing the JSON document", path);
  AB_TRY(ab_atomic_file_open(ctx, path, &af));
  {
    FILE *f = ab_atomic_file_stream(af);
    AB_CHECK(fputs(text, f) >= 0 && fputc('\n', f) != EOF, AB_E_IO, "%s: write error", path);
  }
  AB_TRY(ab_atomic_file_commit(ctx, &af));
cleanup:
  ab_atomic_file_abort(&af);
  if (text) cJSON_free(text);
  return st;
}

ab_status ab_export_write_json(ab_ctx *ctx, const ab_exp *e, const char *path) {
  ab_status st = AB_OK;
  cJSON *root = cJSON_CreateObject(), *meta = cJSON_CreateObject(), *afs = cJSON_CreateObject();
  char hex[65];
  int ok = root && meta && afs;
  AB_TRY(ab_export_digest(ctx, e, hex));
  for (int k = 0; ok && k < EXS_NSTR; k++)
    ok = add(meta, ab_export_str_name[k], cJSON_CreateString(k == EXS_CONTENT_SHA256 ? hex : e->str[k]));
  for (int k = 0; ok && k < EXM_NNUM; k++) ok = add(meta, ab_export_num_name[k], json_num(e->num[k]));
  if (ok) {
    ok = add(root, "meta", meta);
    meta = NULL;
  }
  for (int k = 0; ok && k < EXP_NARRAY; k++) {
    int r, c, v;
    ab_export_array_shape(e, k, &r, &c, &v);
    ok = add(root, ab_export_array_name[k], v ? json_vec(e->arr[k], r) : json_mat(e->arr[k], r, c));
    if (ok && k == EXP_AC_OFFSET) {
      ok = add(root, "airfoil", json_strs(e->st_airfoil, e->ns)) &&
           add(root, "airfoil_out", json_strs(e->st_airfoil_out, e->ns));
    }
  }
  ok = ok && add(root, "ss_outputs", json_strs(e->outputs, e->p));
  if (ok && e->lti) ok = ab_export_lti_json(root, e->lti, "lti_", e->str[EXS_MODEL]);
  for (int i = 0; ok && i < e->naf; i++) {
    cJSON *a = cJSON_CreateObject();
    ok = a != NULL;
    for (int b = 0; ok && b < 3; b++) {
      const ab_exp_table *t = &e->af[i].t[b];
      ok = add(a, ab_export_table_field[b][0], json_vec(t->alpha, t->n_alpha)) &&
           add(a, ab_export_table_field[b][1], json_vec(t->mach, t->n_mach)) &&
           add(a, ab_export_table_field[b][2], json_mat(t->val, t->n_alpha, t->n_mach));
    }
    if (ok)
      ok = add(afs, e->af[i].name, a);
    else
      cJSON_Delete(a);
  }
  if (ok) {
    ok = add(root, "airfoils", afs);
    afs = NULL;
  }
  AB_CHECK(ok, AB_E_NOMEM, "export: out of memory building the JSON document");
  AB_TRY(write_doc(ctx, root, path));
cleanup:
  cJSON_Delete(meta);
  cJSON_Delete(afs);
  cJSON_Delete(root);
  return st;
}

/* ---- reader ---------------------------------------------------------------------------------------- */
static ab_status get_item(ab_ctx *ctx, const char *path, const cJSON *obj, const char *owner, const char *name,
                          const cJSON **out) {
  ab_status st = AB_OK;
  *out = cJSON_GetObjectItemCaseSensitive(obj, name);
  AB_CHECK(*out, AB_E_INPUT, "%s: missing item '%s%s%s': not a complete aeroblade export (truncated?)", path,
           owner ? owner : "", owner ? "." : "", name);
cleanup:
  return st;
}

static ab_status read_vec(ab_ctx *ctx, const char *path, const cJSON *obj, const char *owner, const char *name, int n,
                          double *v) {
  ab_status st = AB_OK;
  const cJSON *a;
  AB_TRY(get_item(ctx, path, obj, owner, name, &a));
  AB_CHECK(cJSON_IsArray(a) && cJSON_GetArraySize(a) == n, AB_E_INPUT,
           "%s: item '%s' must be an array of %d numbers (got %s of %d entries)", path, name, n,
           cJSON_IsArray(a) ? "an array" : "another type", cJSON_IsArray(a) ? cJSON_GetArraySize(a) : 0);
  int i = 0;
  const cJSON *x;
  cJSON_ArrayForEach(x, a) {
    AB_CHECK(cJSON_IsNumber(x), AB_E_INPUT, "%s: item '%s' entry %d is not a number", path, name, i + 1);
    v[i++] = x->valuedouble;
  }
cleanup:
  return st;
}

static ab_status read_mat(ab_ctx *ctx, const char *path, const cJSON *obj, const char *name, int rows, int cols,
                          double *v) {
  ab_status st = AB_OK;
  const cJSON *a, *row;
  AB_TRY(get_item(ctx, path, obj, NULL, name, &a));
  AB_CHECK(cJSON_IsArray(a) && cJSON_GetArraySize(a) == rows, AB_E_INPUT,
           "%s: item '%s' must be a %d x %d matrix (array of %d rows)", path, name, rows, cols, rows);
  int i = 0;
  cJSON_ArrayForEach(row, a) {
    AB_CHECK(cJSON_IsArray(row) && cJSON_GetArraySize(row) == cols, AB_E_INPUT,
             "%s: item '%s' must be a %d x %d matrix: row %d is not an array of %d numbers", path, name, rows, cols,
             i + 1, cols);
    int j = 0;
    const cJSON *x;
    cJSON_ArrayForEach(x, row) {
      AB_CHECK(cJSON_IsNumber(x), AB_E_INPUT, "%s: item '%s' (%d, %d) is not a number", path, name, i + 1, j + 1);
      v[(size_t)i * (size_t)cols + (size_t)j++] = x->valuedouble;
    }
    i++;
  }
cleanup:
  return st;
}

static ab_status read_strs(ab_ctx *ctx, const char *path, const cJSON *obj, const char *name, int n, char **s) {
  ab_status st = AB_OK;
  const cJSON *a, *x;
  AB_TRY(get_item(ctx, path, obj, NULL, name, &a));
  AB_CHECK(cJSON_IsArray(a) && cJSON_GetArraySize(a) == n, AB_E_INPUT, "%s: item '%s' must be an array of %d strings",
           path, name, n);
  int i = 0;
  cJSON_ArrayForEach(x, a) {
    AB_CHECK(cJSON_IsString(x) && x->valuestring, AB_E_INPUT, "%s: item '%s' entry %d is not a string", path, name,
             i + 1);
    s[i] = ab_strdup(ctx, x->valuestring);
    AB_CHECK(s[i], AB_E_NOMEM, "out of memory");
    i++;
  }
cleanup:
  return st;
}

/* Length of a numeric array item (for the airfoil tables, whose sizes are in the file only). */
static ab_status array_len(ab_ctx *ctx, const char *path, const cJSON *obj, const char *owner, const char *name,
                           int *n) {
  ab_status st = AB_OK;
  const cJSON *a;
  AB_TRY(get_item(ctx, path, obj, owner, name, &a));
  AB_CHECK(cJSON_IsArray(a), AB_E_INPUT, "%s: item '%s.%s' must be an array", path, owner, name);
  *n = cJSON_GetArraySize(a);
  AB_CHECK(*n >= 1 && *n <= AB_EXPORT_MAX_COUNT, AB_E_INPUT, "%s: item '%s.%s' has %d entries (expected 1..%d)", path,
           owner, name, *n, AB_EXPORT_MAX_COUNT);
cleanup:
  return st;
}

static ab_status read_table(ab_ctx *ctx, const char *path, const cJSON *a, const char *owner, int b, ab_exp_table *t) {
  ab_status st = AB_OK;
  const cJSON *m, *row;
  AB_TRY(array_len(ctx, path, a, owner, ab_export_table_field[b][0], &t->n_alpha));
  AB_TRY(array_len(ctx, path, a, owner, ab_export_table_field[b][1], &t->n_mach));
  AB_ALLOC(t->alpha, t->n_alpha);
  AB_ALLOC(t->mach, t->n_mach);
  AB_ALLOC(t->val, (size_t)t->n_alpha * (size_t)t->n_mach);
  AB_TRY(read_vec(ctx, path, a, owner, ab_export_table_field[b][0], t->n_alpha, t->alpha));
  AB_TRY(read_vec(ctx, path, a, owner, ab_export_table_field[b][1], t->n_mach, t->mach));
  AB_TRY(get_item(ctx, path, a, owner, ab_export_table_field[b][2], &m));
  AB_CHECK(cJSON_IsArray(m) && cJSON_GetArraySize(m) == t->n_alpha, AB_E_INPUT,
           "%s: item '%s.%s' must be a %d x %d table (alpha x Mach)", path, owner, ab_export_table_field[b][2],
           t->n_alpha, t->n_mach);
  int i = 0;
  cJSON_ArrayForEach(row, m) {
    AB_CHECK(cJSON_IsArray(row) && cJSON_GetArraySize(row) == t->n_mach, AB_E_INPUT,
             "%s: item '%s.%s' row %d must hold %d numbers", path, owner, ab_export_table_field[b][2], i + 1,
             t->n_mach);
    int j = 0;
    const cJSON *x;
    cJSON_ArrayForEach(x, row) {
      AB_CHECK(cJSON_IsNumber(x), AB_E_INPUT, "%s: item '%s.%s' (%d, %d) is not a number", path, owner,
               ab_export_table_field[b][2], i + 1, j + 1);
      t->val[(size_t)i * (size_t)t->n_mach + (size_t)j++] = x->valuedouble;
    }
    i++;
  }
cleanup:
  return st;
}

/* Line of byte offset `at` in text (for parse errors). */
static int line_of(const char *text, size_t at) {
  int line = 1;
  for (size_t i = 0; i < at; i++) line += text[i] == '\n';
  return line;
}

ab_status ab_export_read_json(ab_ctx *ctx, const char *path, const char *text, size_t len, ab_exp *e) {
  ab_status st = AB_OK;
  const char *end = NULL;
  cJSON *root = cJSON_ParseWithLengthOpts(text, len, &end, 0);
  const cJSON *meta, *afs;
  if (!root) {
    size_t at = end && end >= text && end <= text + len ? (size_t)(end - text) : 0;
    AB_CHECK(0, AB_E_INPUT,
             "%s:%d: not a valid aeroblade export: JSON syntax error near byte %zu of %zu (truncated or corrupt file?)",
             path, line_of(text, at), at, len);
  }
  AB_CHECK(cJSON_IsObject(root), AB_E_INPUT, "%s: not an aeroblade export: the top level must be a JSON object", path);
  AB_TRY(get_item(ctx, path, root, NULL, "meta", &meta));
  AB_CHECK(cJSON_IsObject(meta), AB_E_INPUT, "%s: item 'meta' must be an object", path);
  for (int k = 0; k < EXM_NNUM; k++) {
    const cJSON *x;
    if (k > EXM_FORMAT_VERSION && !cJSON_GetObjectItemCaseSensitive(meta, ab_export_num_name[k])) {
      e->num[k] = 0.0; /* optional: an export written before the item existed */
      continue;
    }
    AB_TRY(get_item(ctx, path, meta, "meta", ab_export_num_name[k], &x));
    AB_CHECK(cJSON_IsNumber(x), AB_E_INPUT, "%s: meta.%s must be a number", path, ab_export_num_name[k]);
    e->num[k] = x->valuedouble;
  }
  AB_CHECK(e->num[EXM_FORMAT_VERSION] == AB_EXPORT_FORMAT_VERSION, AB_E_INPUT,
           "%s: export format version %g, this runtime reads version %d", path, e->num[EXM_FORMAT_VERSION],
           AB_EXPORT_FORMAT_VERSION);
  AB_TRY(ab_export_sizes_from_meta(ctx, e, path, 2));
  AB_TRY(ab_export_alloc(ctx, e));
  for (int k = 0; k < EXS_NSTR; k++) {
    const cJSON *x;
    AB_TRY(get_item(ctx, path, meta, "meta", ab_export_str_name[k], &x));
    AB_CHECK(cJSON_IsString(x) && x->valuestring, AB_E_INPUT, "%s: meta.%s must be a string", path,
             ab_export_str_name[k]);
    e->str[k] = ab_strdup(ctx, x->valuestring);
    AB_CHECK(e->str[k], AB_E_NOMEM, "out of memory");
  }
  for (int k = 0; k < EXP_NARRAY; k++) {
    int r, c, v;
    ab_export_array_shape(e, k, &r, &c, &v);
    if (v)
      AB_TRY(read_vec(ctx, path, root, NULL, ab_export_array_name[k], r, e->arr[k]));
    else
      AB_TRY(read_mat(ctx, path, root, ab_export_array_name[k], r, c, e->arr[k]));
  }
  AB_TRY(read_strs(ctx, path, root, "airfoil", e->ns, e->st_airfoil));
  AB_TRY(read_strs(ctx, path, root, "airfoil_out", e->ns, e->st_airfoil_out));
  AB_TRY(read_strs(ctx, path, root, "ss_outputs", e->p, e->outputs));
  AB_TRY(get_item(ctx, path, root, NULL, "airfoils", &afs));
  AB_CHECK(cJSON_IsObject(afs) && cJSON_GetArraySize(afs) == e->naf, AB_E_INPUT,
           "%s: item 'airfoils' must be an object of %d airfoil tables", path, e->naf);
  {
    int i = 0;
    const cJSON *a;
    cJSON_ArrayForEach(a, afs) {
      AB_CHECK(cJSON_IsObject(a) && a->string && strlen(a->string) < AB_EXPORT_NAME_MAX, AB_E_INPUT,
               "%s: airfoils entry %d must be an object named by its airfoil (< %d characters)", path, i + 1,
               AB_EXPORT_NAME_MAX);
      snprintf(e->af[i].name, sizeof e->af[i].name, "%s", a->string);
      for (int b = 0; b < 3; b++) AB_TRY(read_table(ctx, path, a, e->af[i].name, b, &e->af[i].t[b]));
      i++;
    }
  }
  AB_TRY(ab_export_check_digest(ctx, e, path));
  AB_TRY(ab_export_validate(ctx, e, path));
cleanup:
  cJSON_Delete(root);
  return st;
}

/* ---- the aeroelastic linear model ----------------------------------------------------------------------------- */
/* column-major m x n into a JSON array of rows */
static cJSON *json_cm(const double *v, int m, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < m; i++) {
    cJSON *r = cJSON_CreateArray();
    for (int j = 0; r && j < n; j++) {
      cJSON *x = json_num(v[(size_t)i + (size_t)j * (size_t)m]);
      if (!x || !cJSON_AddItemToArray(r, x)) {
        cJSON_Delete(x);
        cJSON_Delete(r);
        r = NULL;
      }
    }
    if (!r || !cJSON_AddItemToArray(a, r)) {
      cJSON_Delete(r);
      cJSON_Delete(a);
      return NULL;
    }
  }
  return a;
}

int ab_export_lti_json(cJSON *obj, const ab_coupling_lti *L, const char *prefix, const char *model_path) {
  char key[64];
  const char *in[AB_COUPLING_LTI_NIN_MAX], *out[AB_COUPLING_LTI_NOUT];
  const char *states[512];
  if (L->nx > 512) return 0;
  for (int i = 0; i < L->nu; i++) in[i] = ab_coupling_lti_input_name(i);
  for (int i = 0; i < L->no; i++) out[i] = ab_coupling_lti_output_name(i);
  for (int i = 0; i < L->nx; i++) states[i] = L->state_names[i];
#define AB_KEY(name) (snprintf(key, sizeof key, "%s%s", prefix, name), key)
  int ok = add(obj, AB_KEY("A"), json_cm(L->A, L->nx, L->nx)) && add(obj, AB_KEY("B"), json_cm(L->B, L->nx, L->nu)) &&
           add(obj, AB_KEY("C"), json_cm(L->C, L->no, L->nx)) && add(obj, AB_KEY("D"), json_cm(L->D, L->no, L->nu)) &&
           add(obj, AB_KEY("y0"), json_vec(L->y0, L->no)) &&
           add(obj, AB_KEY("state_names"), json_strs((char *const *)states, L->nx)) &&
           add(obj, AB_KEY("input_names"), json_strs((char *const *)in, L->nu)) &&
           add(obj, AB_KEY("output_names"), json_strs((char *const *)out, L->no));
  cJSON *info = ok ? cJSON_CreateObject() : NULL;
  ok = ok && info && add(info, "model", cJSON_CreateString(model_path ? model_path : "")) &&
       add(info, "rotor_speed", json_num(L->omega)) && add(info, "mu", json_num(L->mu)) &&
       add(info, "collective_deg", json_num(L->controls.collective / AB_DEG)) &&
       add(info, "cyclic_c_deg", json_num(L->controls.cyclic_c / AB_DEG)) &&
       add(info, "cyclic_s_deg", json_num(L->controls.cyclic_s / AB_DEG)) &&
       add(info, "averaged", cJSON_CreateBool(L->averaged)) && add(info, "samples", json_num(L->samples)) &&
       add(info, "gain_matched", cJSON_CreateBool(L->gain_matched)) &&
       add(info, "gain_change", json_num(L->gain_change)) && add(info, "form", cJSON_CreateString(AB_LTI_FORM_TEXT)) &&
       add(info, "units", cJSON_CreateString(AB_LTI_UNITS));
  if (ok) {
    ok = add(obj, AB_KEY("info"), info);
    info = NULL;
  }
#undef AB_KEY
  cJSON_Delete(info);
  return ok;
}

ab_status ab_export_lti_write_json(ab_ctx *ctx, const ab_coupling_lti *L, const char *model_path, const char *path) {
  ab_status st = AB_OK;
  cJSON *root = cJSON_CreateObject();
  AB_CHECK(root && ab_export_lti_json(root, L, "", model_path), AB_E_NOMEM,
           "linearize: out of memory building the JSON document");
  AB_TRY(write_doc(ctx, root, path));
cleanup:
  cJSON_Delete(root);
  return st;
}
