/* aeroblade core: status strings, context, error records, allocation with fault injection,
 * growable vectors, atomic file output.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "ab_core.h"

struct ab_ctx {
  ab_err err[AB_CTX_MAX_ERRORS];
  int n_err;
  int n_dropped;
  ab_err warn[AB_CTX_MAX_ERRORS];
  int n_warn;
  long alloc_count;
  long alloc_fail_at; /* absolute count at which allocations start failing; 0 = never */
  int alloc_sticky;
  int write_fail_in; /* countdown of atomic commits until one fails; 0 = never */
};

static const struct {
  const char *name;
  int cls;
  const char *msg;
} status_table[] = {
#define AB_X_TABLE(name, cls, msg) {#name, cls, msg},
    AB_STATUS_LIST(AB_X_TABLE)
#undef AB_X_TABLE
};

const char *ab_status_string(ab_status st) {
  if ((int)st < 0 || st >= AB_STATUS_COUNT) return "unknown status";
  return status_table[st].msg;
}

const char *ab_status_name(ab_status st) {
  if ((int)st < 0 || st >= AB_STATUS_COUNT) return "AB_E_UNKNOWN";
  return status_table[st].name;
}

int ab_status_exit_code(ab_status st) {
  if ((int)st < 0 || st >= AB_STATUS_COUNT) return 3;
  return status_table[st].cls;
}

ab_status ab_ctx_create(ab_ctx **ctx) {
  if (!ctx) return AB_E_USAGE;
  *ctx = calloc(1, sizeof **ctx);
  return *ctx ? AB_OK : AB_E_NOMEM;
}

void ab_ctx_destroy(ab_ctx **ctx) {
  if (!ctx || !*ctx) return;
  free(*ctx);
  *ctx = NULL;
}

int ab_ctx_error_count(const ab_ctx *ctx) { return ctx ? ctx->n_err : 0; }
int ab_ctx_error_dropped(const ab_ctx *ctx) { return ctx ? ctx->n_dropped : 0; }
const ab_err *ab_ctx_error_get(const ab_ctx *ctx, int i) {
  return (ctx && i >= 0 && i < ctx->n_err) ? &ctx->err[i] : NULL;
}
ab_status ab_ctx_status(const ab_ctx *ctx) { return (ctx && ctx->n_err) ? ctx->err[0].code : AB_OK; }
int ab_ctx_warning_count(const ab_ctx *ctx) { return ctx ? ctx->n_warn : 0; }
const ab_err *ab_ctx_warning_get(const ab_ctx *ctx, int i) {
  return (ctx && i >= 0 && i < ctx->n_warn) ? &ctx->warn[i] : NULL;
}

void ab_ctx_clear(ab_ctx *ctx) {
  if (!ctx) return;
  ctx->n_err = 0;
  ctx->n_dropped = 0;
  ctx->n_warn = 0;
}

int ab_err_format(const ab_err *e, char *buf, size_t n) {
  const char *sev = e->severity == AB_SEV_WARNING ? "warning" : "error";
  if (e->where_file[0]) {
    if (e->where.line > 0 && e->where.col > 0)
      return snprintf(buf, n, "%s:%d:%d: %s: %s", e->where_file, e->where.line, e->where.col, sev, e->msg);
    if (e->where.line > 0) return snprintf(buf, n, "%s:%d: %s: %s", e->where_file, e->where.line, sev, e->msg);
    return snprintf(buf, n, "%s: %s: %s", e->where_file, sev, e->msg);
  }
  return snprintf(buf, n, "aeroblade: %s: %s", sev, e->msg);
}

static void fill_record(ab_err *e, ab_status code, ab_severity sev, ab_srcloc where, const char *c_file, int c_line,
                        const char *c_func, const char *fmt, va_list ap) {
  e->code = code;
  e->severity = sev;
  e->where = where;
  e->where_file[0] = '\0';
  if (where.file) {
    snprintf(e->where_file, sizeof e->where_file, "%s", where.file);
    e->where.file = e->where_file;
  }
  vsnprintf(e->msg, sizeof e->msg, fmt, ap);
  e->c_file = c_file;
  e->c_line = c_line;
  e->c_func = c_func;
}

ab_status ab_err_vset(ab_ctx *ctx, ab_status code, ab_srcloc where, const char *c_file, int c_line, const char *c_func,
                      const char *fmt, va_list ap) {
  if (!ctx) return code;
  if (ctx->n_err >= AB_CTX_MAX_ERRORS) {
    ctx->n_dropped++;
    return code;
  }
  fill_record(&ctx->err[ctx->n_err++], code, AB_SEV_ERROR, where, c_file, c_line, c_func, fmt, ap);
  return code;
}

ab_status ab_err_set(ab_ctx *ctx, ab_status code, ab_srcloc where, const char *c_file, int c_line, const char *c_func,
                     const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  ab_err_vset(ctx, code, where, c_file, c_line, c_func, fmt, ap);
  va_end(ap);
  return code;
}

void ab_warn_set(ab_ctx *ctx, ab_srcloc where, const char *fmt, ...) {
  va_list ap;
  if (!ctx || ctx->n_warn >= AB_CTX_MAX_ERRORS) return;
  va_start(ap, fmt);
  fill_record(&ctx->warn[ctx->n_warn++], AB_OK, AB_SEV_WARNING, where, NULL, 0, NULL, fmt, ap);
  va_end(ap);
}

/* ---------------------------------------------------------------------------------------------- */

static int alloc_should_fail(ab_ctx *ctx) {
  if (!ctx) return 0;
  ctx->alloc_count++;
  if (ctx->alloc_fail_at <= 0) return 0;
  if (ctx->alloc_count == ctx->alloc_fail_at) return 1;
  return ctx->alloc_sticky && ctx->alloc_count > ctx->alloc_fail_at;
}

static void *nomem(ab_ctx *ctx, size_t size) {
  if (ctx) AB_ERR(ctx, AB_E_NOMEM, "out of memory (allocating %zu bytes)", size);
  return NULL;
}

void *ab_malloc(ab_ctx *ctx, size_t size) {
  void *p;
  if (alloc_should_fail(ctx)) return nomem(ctx, size);
  p = malloc(size ? size : 1);
  return p ? p : nomem(ctx, size);
}

void *ab_calloc(ab_ctx *ctx, size_t n, size_t size) {
  void *p;
  if (size && n > (size_t)-1 / size) return nomem(ctx, (size_t)-1);
  if (alloc_should_fail(ctx)) return nomem(ctx, n * size);
  p = calloc(n ? n : 1, size ? size : 1);
  return p ? p : nomem(ctx, n * size);
}

void *ab_realloc(ab_ctx *ctx, void *p, size_t size) {
  void *q;
  if (alloc_should_fail(ctx)) return nomem(ctx, size);
  q = realloc(p, size ? size : 1);
  return q ? q : nomem(ctx, size);
}

char *ab_strdup(ab_ctx *ctx, const char *s) {
  size_t n;
  char *p;
  if (!s) return NULL;
  n = strlen(s) + 1;
  p = ab_malloc(ctx, n);
  if (p) memcpy(p, s, n);
  return p;
}

void ab_free(void *p) { free(p); }

void ab_ctx_set_alloc_fail(ab_ctx *ctx, long n, int sticky) {
  if (!ctx) return;
  ctx->alloc_fail_at = n > 0 ? ctx->alloc_count + n : 0;
  ctx->alloc_sticky = sticky;
}

long ab_ctx_alloc_count(const ab_ctx *ctx) { return ctx ? ctx->alloc_count : 0; }

void ab_ctx_set_write_fail(ab_ctx *ctx, int n) {
  if (ctx) ctx->write_fail_in = n > 0 ? n : 0;
}

/* ---------------------------------------------------------------------------------------------- */

ab_status ab_vec_push(ab_ctx *ctx, ab_vec *v, double x) {
  if (v->n == v->cap) {
    int cap = v->cap ? 2 * v->cap : 16;
    double *nx = ab_realloc(ctx, v->x, (size_t)cap * sizeof *nx);
    if (!nx) return AB_E_NOMEM;
    v->x = nx;
    v->cap = cap;
  }
  v->x[v->n++] = x;
  return AB_OK;
}

void ab_vec_clear(ab_vec *v) {
  if (!v) return;
  free(v->x);
  v->x = NULL;
  v->n = v->cap = 0;
}

/* ---------------------------------------------------------------------------------------------- */

struct ab_atomic_file {
  FILE *fp;
  char *path;
  char *tmp;
};

ab_status ab_atomic_tmpname(ab_ctx *ctx, const char *path, char *tmp_out, size_t n) {
  static const char *suffix = ".tmp.XXXXXX";
  int fd;
  if (strlen(path) + strlen(suffix) + 1 > n) return AB_ERR(ctx, AB_E_IO, "output path too long: %s", path);
  snprintf(tmp_out, n, "%s%s", path, suffix);
  fd = mkstemp(tmp_out);
  if (fd < 0) return AB_ERR(ctx, AB_E_IO, "cannot create a file next to %s: %s", path, strerror(errno));
  { /* mkstemp makes the file 0600; give it the mode a plain fopen would (0666 less the umask) */
    mode_t um = umask(0);
    umask(um);
    fchmod(fd, 0666 & ~um);
  }
  close(fd);
  return AB_OK;
}

ab_status ab_atomic_rename(ab_ctx *ctx, const char *tmp, const char *path) {
  if (ctx && ctx->write_fail_in > 0 && --ctx->write_fail_in == 0) {
    remove(tmp);
    return AB_ERR(ctx, AB_E_IO, "cannot write %s: no space left on device (simulated)", path);
  }
  if (rename(tmp, path) != 0) {
    int e = errno;
    remove(tmp);
    return AB_ERR(ctx, AB_E_IO, "cannot write %s: %s", path, strerror(e));
  }
  return AB_OK;
}

ab_status ab_atomic_file_open(ab_ctx *ctx, const char *path, ab_atomic_file **af) {
  ab_status st = AB_OK;
  ab_atomic_file *a = NULL;
  size_t n = strlen(path) + 16;
  *af = NULL;
  AB_ALLOC(a, 1);
  a->path = ab_strdup(ctx, path);
  AB_ALLOC(a->tmp, n);
  if (!a->path) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  AB_TRY(ab_atomic_tmpname(ctx, path, a->tmp, n));
  a->fp = fopen(a->tmp, "w");
  if (!a->fp) {
    st = AB_ERR(ctx, AB_E_IO, "cannot write %s: %s", path, strerror(errno));
    remove(a->tmp);
    goto cleanup;
  }
  *af = a;
  return AB_OK;
cleanup:
  if (a) {
    free(a->path);
    free(a->tmp);
    free(a);
  }
  return st;
}

FILE *ab_atomic_file_stream(ab_atomic_file *af) { return af ? af->fp : NULL; }

ab_status ab_atomic_file_commit(ab_ctx *ctx, ab_atomic_file **af) {
  ab_status st = AB_OK;
  ab_atomic_file *a;
  int bad;
  if (!af || !*af) return AB_E_USAGE;
  a = *af;
  bad = ferror(a->fp) != 0;
  if (fflush(a->fp) != 0) bad = 1;
  if (!bad) fsync(fileno(a->fp));
  if (fclose(a->fp) != 0) bad = 1;
  a->fp = NULL;
  if (bad) {
    remove(a->tmp);
    st = AB_ERR(ctx, AB_E_IO, "cannot write %s: %s", a->path, strerror(errno));
  } else {
    st = ab_atomic_rename(ctx, a->tmp, a->path);
  }
  free(a->path);
  free(a->tmp);
  free(a);
  *af = NULL;
  return st;
}

void ab_atomic_file_abort(ab_atomic_file **af) {
  ab_atomic_file *a;
  if (!af || !*af) return;
  a = *af;
  if (a->fp) fclose(a->fp);
  remove(a->tmp);
  free(a->path);
  free(a->tmp);
  free(a);
  *af = NULL;
}

const char *ab_fmt_double(char *buf, size_t n, double x) {
  if (x == 0.0) x = 0.0; /* no "-0" */
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, n, "%.*g", prec, x);
    if (strtod(buf, NULL) == x) break;
  }
  return buf;
}

double ab_clock_monotonic(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
