/* Export in MAT v5 (libmatio, uncompressed so Octave reads the cell arrays): one top-level variable per
 * item, struct `meta`, cell arrays of strings, struct array `airfoils`; and its reader for the runtime.
 * MATLAB arrays are column-major: the row-major arrays of the export are transposed on the way.
 * matio reports problems through a log function; a silent one is installed (the library never prints),
 * and every failure is turned into a status and a message here.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <matio.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "export/export_impl.h"

/* ---- libmatio, opened at the first MAT read or write ---------------------------------------------------------
 * Not linked: loading libmatio pulls HDF5, curl, TLS and Kerberos (35 shared objects, most of a program's start-up,
 * issue 16), which only MAT files need. The functions used are looked up once (pthread_once); the Mat_* names
 * below call through this table, NULL until matio_load. AB_MATIO_SONAME comes from CMake (cmake/AerobladeDeps.cmake).
 */
// clang-format off
#define AB_MATIO_FUNCS(X) \
  X(Mat_Close) \
  X(Mat_CreateVer) \
  X(Mat_LogInitFunc) \
  X(Mat_Open) \
  X(Mat_VarCreate) \
  X(Mat_VarCreateStruct) \
  X(Mat_VarFree) \
  X(Mat_VarGetCell) \
  X(Mat_VarGetNumberOfFields) \
  X(Mat_VarGetStructFieldByName) \
  X(Mat_VarGetStructFieldnames) \
  X(Mat_VarRead) \
  X(Mat_VarReadInfo) \
  X(Mat_VarSetCell) \
  X(Mat_VarSetStructFieldByName) \
  X(Mat_VarWrite)
// clang-format on

static struct {
#define AB_MATIO_MEMBER(f) __typeof__(&f) f;
  AB_MATIO_FUNCS(AB_MATIO_MEMBER)
#undef AB_MATIO_MEMBER
  int ok;
  char why[256]; /* dlerror() of a failed load */
} matio;
static pthread_once_t matio_once = PTHREAD_ONCE_INIT;

static void silent_log(int level, char *msg) {
  (void)level;
  (void)msg;
}

static void matio_open(void) {
  void *h = dlopen(AB_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
  const char *err = h ? NULL : dlerror();
#define AB_MATIO_LOOKUP(f) \
  if (!err && !(*(void **)&matio.f = dlsym(h, #f))) err = dlerror();
  AB_MATIO_FUNCS(AB_MATIO_LOOKUP)
#undef AB_MATIO_LOOKUP
  if (err) {
    snprintf(matio.why, sizeof matio.why, "%s", err);
    return;
  }
  matio.Mat_LogInitFunc("aeroblade", silent_log);
  matio.ok = 1;
}

/* libmatio ready, or AB_E_IO naming the file that needed it */
static ab_status matio_load(ab_ctx *ctx, const char *path) {
  ab_status st = AB_OK;
  pthread_once(&matio_once, matio_open);
  AB_CHECK(matio.ok, AB_E_IO, "%s: MAT v5 files need libmatio (%s), which cannot be loaded: %s", path, AB_MATIO_SONAME,
           matio.why);
cleanup:
  return st;
}

#define AB_MATIO_CALL(f) (*matio.f)
#define Mat_Close AB_MATIO_CALL(Mat_Close)
#define Mat_CreateVer AB_MATIO_CALL(Mat_CreateVer)
#define Mat_Open AB_MATIO_CALL(Mat_Open)
#define Mat_VarCreate AB_MATIO_CALL(Mat_VarCreate)
#define Mat_VarCreateStruct AB_MATIO_CALL(Mat_VarCreateStruct)
#define Mat_VarFree AB_MATIO_CALL(Mat_VarFree)
#define Mat_VarGetCell AB_MATIO_CALL(Mat_VarGetCell)
#define Mat_VarGetNumberOfFields AB_MATIO_CALL(Mat_VarGetNumberOfFields)
#define Mat_VarGetStructFieldByName AB_MATIO_CALL(Mat_VarGetStructFieldByName)
#define Mat_VarGetStructFieldnames AB_MATIO_CALL(Mat_VarGetStructFieldnames)
#define Mat_VarRead AB_MATIO_CALL(Mat_VarRead)
#define Mat_VarReadInfo AB_MATIO_CALL(Mat_VarReadInfo)
#define Mat_VarSetCell AB_MATIO_CALL(Mat_VarSetCell)
#define Mat_VarSetStructFieldByName AB_MATIO_CALL(Mat_VarSetStructFieldByName)
#define Mat_VarWrite AB_MATIO_CALL(Mat_VarWrite)

/* ---- writer ---------------------------------------------------------------------------------------- */
/* Double matrix rows x cols from row-major v (vectors rows x 1). */
static matvar_t *mat_double(ab_ctx *ctx, const char *name, const double *v, int rows, int cols) {
  size_t dims[2] = {(size_t)rows, (size_t)cols};
  const size_t nn = (size_t)rows * (size_t)cols;
  double *cm = ab_calloc(ctx, nn + 1, sizeof *cm);
  if (!cm) return NULL;
  for (int i = 0; i < rows; i++)
    for (int j = 0; j < cols; j++) cm[(size_t)i + (size_t)j * (size_t)rows] = v[(size_t)i * (size_t)cols + (size_t)j];
  matvar_t *m = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, cm, 0);
  ab_free(cm);
  return m;
}

static matvar_t *mat_scalar(const char *name, double x) {
  size_t dims[2] = {1, 1};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &x, 0);
}

static matvar_t *mat_string(const char *name, const char *s) {
  const char *t = s ? s : "";
  size_t dims[2] = {1, strlen(t)};
  return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, (void *)t, 0);
}

static matvar_t *mat_cellstr(const char *name, char *const *s, int n) {
  size_t dims[2] = {(size_t)n, 1};
  matvar_t *c = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
  for (int i = 0; c && i < n; i++) {
    matvar_t *x = mat_string(NULL, s[i]);
    if (!x) {
      Mat_VarFree(c);
      return NULL;
    }
    Mat_VarSetCell(c, i, x);
  }
  return c;
}

/* Write and free var; 0 on failure. */
static int put(mat_t *mat, matvar_t *var) {
  if (!var) return 0;
  const int ok = Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE) == 0;
  Mat_VarFree(var);
  return ok;
}

/* Set struct field (takes var); 0 on failure. */
static int setf(matvar_t *s, const char *field, size_t index, matvar_t *var) {
  if (!var) return 0;
  Mat_VarSetStructFieldByName(s, field, index, var);
  return 1;
}

ab_status ab_export_write_mat(ab_ctx *ctx, const ab_exp *e, const char *path) {
  ab_status st = AB_OK;
  char tmp[4096];
  mat_t *mat = NULL;
  int have_tmp = 0;
  const char *fields[EXM_NNUM + EXS_NSTR];
  char hex[65];
  const int nerr0 = ab_ctx_error_count(ctx);
  AB_TRY(matio_load(ctx, path));
  AB_TRY(ab_export_digest(ctx, e, hex));
  AB_TRY(ab_atomic_tmpname(ctx, path, tmp, sizeof tmp));
  mat = Mat_CreateVer(tmp, "MATLAB 5.0 MAT-file, written by aeroblade (reduced blade export, docs/export-format.md)",
                      MAT_FT_MAT5);
  AB_CHECK(mat, AB_E_IO, "%s: cannot create the MAT file (temporary %s)", path, tmp);
  have_tmp = 1;
  int ok = 1;
  {
    size_t dims[2] = {1, 1};
    int nf = 0;
    for (int k = 0; k < EXS_NSTR; k++) fields[nf++] = ab_export_str_name[k];
    for (int k = 0; k < EXM_NNUM; k++) fields[nf++] = ab_export_num_name[k];
    matvar_t *meta = Mat_VarCreateStruct("meta", 2, dims, fields, (unsigned)nf);
    ok = meta != NULL;
    for (int k = 0; ok && k < EXS_NSTR; k++)
      ok = setf(meta, ab_export_str_name[k], 0, mat_string(NULL, k == EXS_CONTENT_SHA256 ? hex : e->str[k]));
    for (int k = 0; ok && k < EXM_NNUM; k++) ok = setf(meta, ab_export_num_name[k], 0, mat_scalar(NULL, e->num[k]));
    if (ok)
      ok = put(mat, meta);
    else
      Mat_VarFree(meta);
  }
  for (int k = 0; ok && k < EXP_NARRAY; k++) {
    int r, c, v;
    ab_export_array_shape(e, k, &r, &c, &v);
    ok = put(mat, mat_double(ctx, ab_export_array_name[k], e->arr[k], r, c));
    if (ok && k == EXP_AC_OFFSET)
      ok = put(mat, mat_cellstr("airfoil", e->st_airfoil, e->ns)) &&
           put(mat, mat_cellstr("airfoil_out", e->st_airfoil_out, e->ns));
  }
  ok = ok && put(mat, mat_cellstr("ss_outputs", e->outputs, e->p));
  if (ok && e->lti) ok = ab_export_lti_mat(ctx, mat, e->lti, "lti_", e->str[EXS_MODEL]);
  if (ok) {
    size_t dims[2] = {1, (size_t)e->naf};
    const char *af_fields[10] = {"name"};
    for (int b = 0; b < 3; b++)
      for (int f = 0; f < 3; f++) af_fields[1 + 3 * b + f] = ab_export_table_field[b][f];
    matvar_t *afs = Mat_VarCreateStruct("airfoils", 2, dims, af_fields, 10);
    ok = afs != NULL;
    for (int i = 0; ok && i < e->naf; i++) {
      ok = setf(afs, "name", (size_t)i, mat_string(NULL, e->af[i].name));
      for (int b = 0; ok && b < 3; b++) {
        const ab_exp_table *t = &e->af[i].t[b];
        ok = setf(afs, ab_export_table_field[b][0], (size_t)i, mat_double(ctx, NULL, t->alpha, t->n_alpha, 1)) &&
             setf(afs, ab_export_table_field[b][1], (size_t)i, mat_double(ctx, NULL, t->mach, t->n_mach, 1)) &&
             setf(afs, ab_export_table_field[b][2], (size_t)i, mat_double(ctx, NULL, t->val, t->n_alpha, t->n_mach));
      }
    }
    if (ok)
      ok = put(mat, afs);
    else
      Mat_VarFree(afs);
  }
  if (!ok) { /* an allocation of ours that failed has recorded AB_E_NOMEM: report that, not an I/O error */
    int nomem = 0;
    for (int i = nerr0; i < ab_ctx_error_count(ctx); i++) nomem |= ab_ctx_error_get(ctx, i)->code == AB_E_NOMEM;
    st = nomem ? AB_E_NOMEM
               : AB_ERR(ctx, AB_E_IO, "%s: writing the MAT file failed (disk full or out of memory?)", path);
    goto cleanup;
  }
  {
    const int rc = Mat_Close(mat);
    mat = NULL;
    AB_CHECK(rc == 0, AB_E_IO, "%s: closing the MAT file failed", path);
  }
  { /* libmatio does not always report a failed write (disk full): read the file back through the loader, whose
     * content digest covers every number and name, before it may replace the target */
    ab_exp back;
    ab_ctx *scratch = NULL;
    ab_status rs;
    memset(&back, 0, sizeof back);
    if (ab_ctx_create(&scratch) != AB_OK) {
      st = AB_ERR(ctx, AB_E_NOMEM, "out of memory");
      goto cleanup;
    }
    rs = ab_export_read_mat(scratch, tmp, &back);
    ab_export_clear(&back);
    ab_ctx_destroy(&scratch);
    AB_CHECK(rs != AB_E_NOMEM, AB_E_NOMEM, "out of memory while checking %s", path);
    AB_CHECK(rs == AB_OK, AB_E_IO, "cannot write %s: the MAT file written does not read back whole (disk full?)", path);
  }
  AB_TRY(ab_atomic_rename(ctx, tmp, path));
  have_tmp = 0;
cleanup:
  if (mat) Mat_Close(mat);
  if (have_tmp) remove(tmp);
  return st;
}

/* ---- reader ---------------------------------------------------------------------------------------- */
static const char *class_name(const matvar_t *v) {
  switch (v->class_type) {
    case MAT_C_DOUBLE:
      return "double";
    case MAT_C_CHAR:
      return "char";
    case MAT_C_CELL:
      return "cell";
    case MAT_C_STRUCT:
      return "struct";
    default:
      return "another class";
  }
}

/* matio trusts the element counts of a struct or cell it has read: check that the pointer array behind
 * them is really there (a corrupt file can declare more elements than it holds). */
static int struct_ok(matvar_t *v) {
  if (!v || v->class_type != MAT_C_STRUCT || v->rank != 2) return 0;
  const size_t nmemb = v->dims[0] * v->dims[1], nf = Mat_VarGetNumberOfFields(v);
  if (nmemb == 0) return 1;
  return nf > 0 && Mat_VarGetStructFieldnames(v) != NULL && v->data != NULL &&
         v->nbytes / sizeof(matvar_t *) >= nmemb * nf;
}

static int cell_ok(const matvar_t *v) {
  if (!v || v->class_type != MAT_C_CELL || v->rank != 2) return 0;
  const size_t nmemb = v->dims[0] * v->dims[1];
  return nmemb == 0 || (v->data != NULL && v->nbytes / sizeof(matvar_t *) >= nmemb);
}

/* A real double array of rows x cols (vectors: either orientation) into row-major v. */
static ab_status get_double(ab_ctx *ctx, const char *path, const char *name, const matvar_t *m, int rows, int cols,
                            int is_vec, double *v) {
  ab_status st = AB_OK;
  AB_CHECK(m, AB_E_INPUT, "%s: missing item '%s': not a complete aeroblade export (truncated?)", path, name);
  AB_CHECK(m->class_type == MAT_C_DOUBLE && m->data_type == MAT_T_DOUBLE && !m->isComplex && m->rank == 2, AB_E_INPUT,
           "%s: item '%s' must be a real double matrix (got %s)", path, name, class_name(m));
  const size_t r = m->dims[0], c = m->dims[1], want = (size_t)rows * (size_t)cols;
  const int shape_ok = is_vec ? r * c == want && (r == 1 || c == 1 || want == 0)
                              : (r == (size_t)rows && c == (size_t)cols) || (want == 0 && r * c == 0);
  AB_CHECK(shape_ok, AB_E_INPUT, "%s: item '%s' is %zu x %zu, expected %d x %d", path, name, r, c, rows, cols);
  if (want == 0) goto cleanup;
  AB_CHECK(m->data && m->nbytes >= want * sizeof(double), AB_E_INPUT, "%s: item '%s' has no data (truncated?)", path,
           name);
  const double *d = m->data;
  if (is_vec)
    memcpy(v, d, want * sizeof *v);
  else
    for (int i = 0; i < rows; i++)
      for (int j = 0; j < cols; j++) v[(size_t)i * (size_t)cols + (size_t)j] = d[(size_t)i + (size_t)j * (size_t)rows];
cleanup:
  return st;
}

/* A char row vector into a new string. */
static ab_status get_string(ab_ctx *ctx, const char *path, const char *name, const matvar_t *m, char **out) {
  ab_status st = AB_OK;
  *out = NULL;
  AB_CHECK(m, AB_E_INPUT, "%s: missing item '%s' (truncated?)", path, name);
  AB_CHECK(m->class_type == MAT_C_CHAR && m->rank == 2 && m->dims[0] <= 1, AB_E_INPUT,
           "%s: item '%s' must be a character string (got %s)", path, name, class_name(m));
  const size_t n = m->dims[0] * m->dims[1];
  AB_CHECK(n <= 65536, AB_E_INPUT, "%s: item '%s' is a string of %zu characters (corrupt?)", path, name, n);
  /* 8-bit codes (aeroblade, SciPy: UTF-8 bytes) or 16-bit ones (MATLAB and Octave -v6/-v7: UTF-16 code units of the
   * Basic Multilingual Plane, turned back into UTF-8 here) */
  const int wide = m->data_type == MAT_T_UINT16 || m->data_type == MAT_T_UTF16 || m->data_type == MAT_T_INT16;
  AB_CHECK(
      n == 0 || (m->data &&
                 (m->data_type == MAT_T_UTF8 || m->data_type == MAT_T_UINT8 || m->data_type == MAT_T_INT8 || wide) &&
                 m->nbytes >= (wide ? 2 * n : n)),
      AB_E_INPUT, "%s: item '%s': unsupported character encoding or no data", path, name);
  *out = ab_calloc(ctx, wide ? 3 * n + 1 : n + 1, 1);
  AB_CHECK(*out, AB_E_NOMEM, "out of memory");
  size_t len = n;
  if (wide) {
    const uint16_t *u = m->data;
    unsigned char *o = (unsigned char *)*out;
    len = 0;
    for (size_t i = 0; i < n; i++) {
      const unsigned c = u[i];
      AB_CHECK(c < 0xD800 || c > 0xDFFF, AB_E_INPUT, "%s: item '%s': a character outside the Basic Multilingual Plane",
               path, name);
      if (c < 0x80) {
        o[len++] = (unsigned char)c;
      } else if (c < 0x800) {
        o[len++] = (unsigned char)(0xC0 | c >> 6);
        o[len++] = (unsigned char)(0x80 | (c & 0x3F));
      } else {
        o[len++] = (unsigned char)(0xE0 | c >> 12);
        o[len++] = (unsigned char)(0x80 | (c >> 6 & 0x3F));
        o[len++] = (unsigned char)(0x80 | (c & 0x3F));
      }
    }
  } else if (n) {
    memcpy(*out, m->data, n);
  }
  AB_CHECK(strlen(*out) == len, AB_E_INPUT, "%s: item '%s' contains a NUL character", path, name);
cleanup:
  if (st != AB_OK) {
    ab_free(*out);
    *out = NULL;
  }
  return st;
}

static ab_status get_cellstr(ab_ctx *ctx, const char *path, const char *name, matvar_t *m, int n, char **s) {
  ab_status st = AB_OK;
  AB_CHECK(m, AB_E_INPUT, "%s: missing item '%s' (truncated?)", path, name);
  AB_CHECK(cell_ok(m) && m->dims[0] * m->dims[1] == (size_t)n, AB_E_INPUT,
           "%s: item '%s' must be a cell array of %d strings (got %s)", path, name, n, class_name(m));
  for (int i = 0; i < n; i++) AB_TRY(get_string(ctx, path, name, Mat_VarGetCell(m, i), &s[i]));
cleanup:
  return st;
}

static ab_status get_table(ab_ctx *ctx, const char *path, matvar_t *afs, int i, int b, ab_exp_table *t) {
  ab_status st = AB_OK;
  const char *fa = ab_export_table_field[b][0], *fm = ab_export_table_field[b][1], *fv = ab_export_table_field[b][2];
  matvar_t *a = Mat_VarGetStructFieldByName(afs, fa, (size_t)i), *m = Mat_VarGetStructFieldByName(afs, fm, (size_t)i);
  AB_CHECK(a && m && a->class_type == MAT_C_DOUBLE && m->class_type == MAT_C_DOUBLE && a->rank == 2 && m->rank == 2,
           AB_E_INPUT, "%s: airfoils(%d).%s / .%s missing or not double arrays", path, i + 1, fa, fm);
  const size_t na = a->dims[0] * a->dims[1], nm = m->dims[0] * m->dims[1];
  AB_CHECK(na >= 1 && nm >= 1 && na <= AB_EXPORT_MAX_COUNT && nm <= AB_EXPORT_MAX_COUNT, AB_E_INPUT,
           "%s: airfoils(%d).%s has %zu and .%s %zu entries (expected 1..%d)", path, i + 1, fa, na, fm, nm,
           AB_EXPORT_MAX_COUNT);
  t->n_alpha = (int)na;
  t->n_mach = (int)nm;
  AB_ALLOC(t->alpha, na);
  AB_ALLOC(t->mach, nm);
  AB_ALLOC(t->val, na * nm);
  AB_TRY(get_double(ctx, path, fa, a, t->n_alpha, 1, 1, t->alpha));
  AB_TRY(get_double(ctx, path, fm, m, t->n_mach, 1, 1, t->mach));
  AB_TRY(get_double(ctx, path, fv, Mat_VarGetStructFieldByName(afs, fv, (size_t)i), t->n_alpha, t->n_mach, 0, t->val));
cleanup:
  return st;
}

/* Declared size check before any data is read: Mat_VarRead allocates what the (possibly corrupt) dimensions say.
 * An uncompressed variable cannot hold more elements than the file has bytes; compressed ones (not written by
 * aeroblade) get a generous 64x allowance. Overflow-safe, recursive through struct fields and cells. */
static int declared_ok(const matvar_t *v, size_t limit, int depth) {
  size_t n = 1;
  if (!v || depth > 8 || v->rank < 0 || v->rank > 8) return 0;
  for (int i = 0; i < v->rank; i++) {
    if (v->dims[i] && n > limit / v->dims[i]) return 0;
    n *= v->dims[i];
  }
  if (n > limit) return 0;
  if ((v->class_type == MAT_C_STRUCT || v->class_type == MAT_C_CELL) && v->data) {
    size_t nf = v->class_type == MAT_C_STRUCT ? Mat_VarGetNumberOfFields((matvar_t *)v) : 1;
    matvar_t *const *f = v->data;
    if (nf && n > (size_t)-1 / nf) return 0;
    if (v->nbytes / sizeof(matvar_t *) < n * nf) return 0;
    for (size_t k = 0; k < n * nf; k++)
      if (f[k] && !declared_ok(f[k], limit, depth + 1)) return 0;
  }
  return 1;
}

/* Mat_VarRead of `name` after checking its declared dimensions against the file size (NULL if absent or absurd;
 * *absurd tells which). */
static matvar_t *read_checked(mat_t *mat, const char *name, size_t file_bytes, int *absurd) {
  matvar_t *info = Mat_VarReadInfo(mat, name);
  size_t limit = 64 * (file_bytes + 4096);
  *absurd = 0;
  if (!info) return NULL;
  if (!declared_ok(info, limit, 0)) {
    Mat_VarFree(info);
    *absurd = 1;
    return NULL;
  }
  Mat_VarFree(info);
  return Mat_VarRead(mat, name);
}

ab_status ab_export_read_mat(ab_ctx *ctx, const char *path, ab_exp *e) {
  ab_status st = AB_OK;
  mat_t *mat = NULL;
  matvar_t *meta = NULL, *v = NULL;
  size_t fbytes = 0;
  int absurd = 0;
  {
    struct stat sb;
    AB_CHECK(stat(path, &sb) == 0 && S_ISREG(sb.st_mode), AB_E_IO,
             "%s: cannot read the export file (missing or not a regular file)", path);
    fbytes = (size_t)sb.st_size;
  }
  /* libmatio trusts every count the file declares: the whole element tree is checked first */
  AB_TRY(ab_export_mat5_check(ctx, path));
  AB_TRY(matio_load(ctx, path));
  mat = Mat_Open(path, MAT_ACC_RDONLY);
  AB_CHECK(mat, AB_E_INPUT, "%s: not a readable MAT v5 file (corrupt or truncated?)", path);
  meta = read_checked(mat, "meta", fbytes, &absurd);
  AB_CHECK(!absurd, AB_E_INPUT, "%s: item 'meta' declares dimensions larger than the file (corrupt)", path);
  AB_CHECK(meta, AB_E_INPUT, "%s: missing item 'meta': not an aeroblade export (corrupt or truncated?)", path);
  AB_CHECK(struct_ok(meta) && meta->dims[0] * meta->dims[1] == 1, AB_E_INPUT,
           "%s: item 'meta' must be a 1 x 1 struct (got %s)", path, class_name(meta));
  for (int k = 0; k < EXM_NNUM; k++) {
    matvar_t *x = Mat_VarGetStructFieldByName(meta, ab_export_num_name[k], 0);
    if (k > EXM_FORMAT_VERSION && !x) {
      e->num[k] = 0.0; /* optional: an export written before the item existed */
      continue;
    }
    AB_CHECK(x && x->class_type == MAT_C_DOUBLE && x->data_type == MAT_T_DOUBLE && x->dims[0] * x->dims[1] == 1 &&
                 x->data && x->nbytes >= sizeof(double),
             AB_E_INPUT, "%s: meta.%s missing or not a number", path, ab_export_num_name[k]);
    e->num[k] = *(const double *)x->data;
  }
  AB_CHECK(e->num[EXM_FORMAT_VERSION] == AB_EXPORT_FORMAT_VERSION, AB_E_INPUT,
           "%s: export format version %g, this runtime reads version %d", path, e->num[EXM_FORMAT_VERSION],
           AB_EXPORT_FORMAT_VERSION);
  AB_TRY(ab_export_sizes_from_meta(ctx, e, path, 8));
  AB_TRY(ab_export_alloc(ctx, e));
  for (int k = 0; k < EXS_NSTR; k++)
    AB_TRY(get_string(ctx, path, ab_export_str_name[k], Mat_VarGetStructFieldByName(meta, ab_export_str_name[k], 0),
                      &e->str[k]));
  for (int k = 0; k < EXP_NARRAY; k++) {
    int r, c, isv;
    ab_export_array_shape(e, k, &r, &c, &isv);
    v = read_checked(mat, ab_export_array_name[k], fbytes, &absurd);
    AB_CHECK(!absurd, AB_E_INPUT, "%s: item '%s' declares dimensions larger than the file (corrupt)", path,
             ab_export_array_name[k]);
    AB_TRY(get_double(ctx, path, ab_export_array_name[k], v, r, c, isv, e->arr[k]));
    Mat_VarFree(v);
    v = NULL;
  }
  static const char *const cells[3] = {"airfoil", "airfoil_out", "ss_outputs"};
  for (int k = 0; k < 3; k++) {
    v = read_checked(mat, cells[k], fbytes, &absurd);
    AB_CHECK(!absurd, AB_E_INPUT, "%s: item '%s' declares dimensions larger than the file (corrupt)", path, cells[k]);
    AB_TRY(get_cellstr(ctx, path, cells[k], v, k == 2 ? e->p : e->ns,
                       k == 0   ? e->st_airfoil
                       : k == 1 ? e->st_airfoil_out
                                : e->outputs));
    Mat_VarFree(v);
    v = NULL;
  }
  v = read_checked(mat, "airfoils", fbytes, &absurd);
  AB_CHECK(!absurd, AB_E_INPUT, "%s: item 'airfoils' declares dimensions larger than the file (corrupt)", path);
  AB_CHECK(struct_ok(v) && v->dims[0] * v->dims[1] == (size_t)e->naf, AB_E_INPUT,
           "%s: item 'airfoils' must be a struct array of %d airfoil tables", path, e->naf);
  for (int i = 0; i < e->naf; i++) {
    char *name = NULL;
    AB_TRY(get_string(ctx, path, "airfoils.name", Mat_VarGetStructFieldByName(v, "name", (size_t)i), &name));
    const size_t len = strlen(name);
    if (len < AB_EXPORT_NAME_MAX) snprintf(e->af[i].name, sizeof e->af[i].name, "%s", name);
    ab_free(name);
    AB_CHECK(len < AB_EXPORT_NAME_MAX, AB_E_INPUT, "%s: airfoils(%d).name longer than %d characters", path, i + 1,
             AB_EXPORT_NAME_MAX - 1);
    for (int b = 0; b < 3; b++) AB_TRY(get_table(ctx, path, v, i, b, &e->af[i].t[b]));
  }
  AB_TRY(ab_export_check_digest(ctx, e, path));
  AB_TRY(ab_export_validate(ctx, e, path));
cleanup:
  if (v) Mat_VarFree(v); /* guarded: before matio_load the Mat_* pointers are NULL */
  if (meta) Mat_VarFree(meta);
  if (mat) Mat_Close(mat);
  return st;
}

/* ---- the aeroelastic linear model ----------------------------------------------------------------------------- */
/* column-major m x n as a MAT double */
static matvar_t *mat_cm(const char *name, const double *v, int m, int n) {
  size_t dims[2] = {(size_t)m, (size_t)n};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)v, 0);
}

int ab_export_lti_mat(ab_ctx *ctx, void *matp, const ab_coupling_lti *L, const char *prefix, const char *model_path) {
  mat_t *mat = (mat_t *)matp;
  char key[64];
  char *in[AB_COUPLING_LTI_NIN_MAX], *out[AB_COUPLING_LTI_NOUT],
      **states = ab_calloc(ctx, (size_t)L->nx + 1, sizeof *states);
  if (!states) return 0;
  for (int i = 0; i < L->nu; i++) in[i] = (char *)ab_coupling_lti_input_name(i);
  for (int i = 0; i < L->no; i++) out[i] = (char *)ab_coupling_lti_output_name(i);
  for (int i = 0; i < L->nx; i++) states[i] = L->state_names[i];
#define AB_KEY(name) (snprintf(key, sizeof key, "%s%s", prefix, name), key)
  int ok = put(mat, mat_cm(AB_KEY("A"), L->A, L->nx, L->nx)) && put(mat, mat_cm(AB_KEY("B"), L->B, L->nx, L->nu)) &&
           put(mat, mat_cm(AB_KEY("C"), L->C, L->no, L->nx)) && put(mat, mat_cm(AB_KEY("D"), L->D, L->no, L->nu)) &&
           put(mat, mat_cm(AB_KEY("y0"), L->y0, L->no, 1)) &&
           put(mat, mat_cellstr(AB_KEY("state_names"), states, L->nx)) &&
           put(mat, mat_cellstr(AB_KEY("input_names"), in, L->nu)) &&
           put(mat, mat_cellstr(AB_KEY("output_names"), out, L->no));
  ab_free(states);
  if (ok) {
    static const char *fields[12] = {"model",        "rotor_speed",  "mu",       "collective_deg",
                                     "cyclic_c_deg", "cyclic_s_deg", "averaged", "samples",
                                     "gain_matched", "gain_change",  "form",     "units"};
    size_t dims[2] = {1, 1};
    matvar_t *info = Mat_VarCreateStruct(AB_KEY("info"), 2, dims, fields, 12);
    ok = info && setf(info, "model", 0, mat_string(NULL, model_path)) &&
         setf(info, "rotor_speed", 0, mat_scalar(NULL, L->omega)) && setf(info, "mu", 0, mat_scalar(NULL, L->mu)) &&
         setf(info, "collective_deg", 0, mat_scalar(NULL, L->controls.collective / AB_DEG)) &&
         setf(info, "cyclic_c_deg", 0, mat_scalar(NULL, L->controls.cyclic_c / AB_DEG)) &&
         setf(info, "cyclic_s_deg", 0, mat_scalar(NULL, L->controls.cyclic_s / AB_DEG)) &&
         setf(info, "averaged", 0, mat_scalar(NULL, L->averaged)) &&
         setf(info, "samples", 0, mat_scalar(NULL, L->samples)) &&
         setf(info, "gain_matched", 0, mat_scalar(NULL, L->gain_matched)) &&
         setf(info, "gain_change", 0, mat_scalar(NULL, L->gain_change)) &&
         setf(info, "form", 0, mat_string(NULL, AB_LTI_FORM_TEXT)) &&
         setf(info, "units", 0, mat_string(NULL, AB_LTI_UNITS));
    if (ok)
      ok = put(mat, info);
    else if (info)
      Mat_VarFree(info);
  }
#undef AB_KEY
  return ok;
}

ab_status ab_export_lti_write_mat(ab_ctx *ctx, const ab_coupling_lti *L, const char *model_path, const char *path) {
  ab_status st = AB_OK;
  char tmp[4096];
  mat_t *mat = NULL;
  int have_tmp = 0;
  AB_TRY(matio_load(ctx, path));
  AB_TRY(ab_atomic_tmpname(ctx, path, tmp, sizeof tmp));
  mat = Mat_CreateVer(
      tmp, "MATLAB 5.0 MAT-file, written by aeroblade (aeroelastic linear model, docs/cli.md linearize)", MAT_FT_MAT5);
  AB_CHECK(mat, AB_E_IO, "%s: cannot create the MAT file (temporary %s)", path, tmp);
  have_tmp = 1;
  AB_CHECK(ab_export_lti_mat(ctx, mat, L, "", model_path), AB_E_IO,
           "%s: writing the MAT file failed (disk full or out of memory?)", path);
  {
    const int rc = Mat_Close(mat);
    mat = NULL;
    AB_CHECK(rc == 0, AB_E_IO, "%s: closing the MAT file failed", path);
  }
  AB_TRY(ab_atomic_rename(ctx, tmp, path));
  have_tmp = 0;
cleanup:
  if (mat) Mat_Close(mat);
  if (have_tmp) remove(tmp);
  return st;
}
