/* aeroblade core: status codes, context and error records, allocation, source locations.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Every fallible library function returns an ab_status and records details in the caller-owned
 * context (ab_ctx). The library never prints, exits or aborts: the caller (cli/, a test, a simulator)
 * reads the records with ab_ctx_error_count()/ab_ctx_error_get() and decides what to show.
 *
 * Error records carry an optional *input* location (file:line:col of the model file that caused the
 * problem), never a C source location in the user-facing message; the C location is kept separately for
 * developers (ab_err.c_file/c_line).
 */
#ifndef AB_CORE_H
#define AB_CORE_H

#include <stdarg.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define AB_VERSION_MAJOR 0
#define AB_VERSION_MINOR 1
#define AB_VERSION_PATCH 0
#define AB_VERSION_STRING "0.1.0"

/* One X-macro list yields both the enum and the message strings (SUNDIALS style).
 * Exit codes of the CLI follow the class: input -> 1, numerical -> 2, internal -> 3. */
#define AB_STATUS_LIST(X)                                 \
  X(AB_OK, 0, "success")                                  \
  X(AB_E_INPUT, 1, "invalid input")                       \
  X(AB_E_USAGE, 1, "invalid usage or argument")           \
  X(AB_E_IO, 1, "file could not be read or written")      \
  X(AB_E_NOT_POSDEF, 2, "matrix not positive definite")   \
  X(AB_E_SINGULAR, 2, "matrix singular")                  \
  X(AB_E_NO_CONVERGENCE, 2, "iteration did not converge") \
  X(AB_E_DIVERGED, 2, "solution diverged")                \
  X(AB_E_NUMERIC, 2, "numerical failure")                 \
  X(AB_E_NOMEM, 3, "out of memory")                       \
  X(AB_E_INTERNAL, 3, "internal error")                   \
  X(AB_E_LIBRARY, 3, "third-party library failure")

typedef enum ab_status {
#define AB_X_ENUM(name, cls, msg) name,
  AB_STATUS_LIST(AB_X_ENUM)
#undef AB_X_ENUM
      AB_STATUS_COUNT
} ab_status;

/* Short English text of a status ("matrix not positive definite"). Never NULL. */
const char *ab_status_string(ab_status st);
/* x as the shortest of %.15g, %.16g, %.17g that strtod reads back to x exactly (never "-0"), for the files the
 * program writes (CSV tables, histories); buf of at least 32 bytes. Returns buf. */
const char *ab_fmt_double(char *buf, size_t n, double x);
/* Symbolic name of a status ("AB_E_NOT_POSDEF"). Never NULL. */
const char *ab_status_name(ab_status st);
/* Process exit code class of a status: 0 ok, 1 bad input/usage, 2 numerical failure, 3 internal. */
int ab_status_exit_code(ab_status st);

/* ------------------------------------------------------------------------------------------------
 * Source locations in *input* files. `file` points to a string owned by whoever produced the
 * location (normally a definition struct from input/, which keeps its file names alive).
 * line and col are 1-based; 0 means unknown. */
typedef struct ab_srcloc {
  const char *file;
  int line;
  int col;
} ab_srcloc;

#define AB_SRCLOC_NONE ((ab_srcloc){NULL, 0, 0})

/* ------------------------------------------------------------------------------------------------
 * Context: caller-owned, one per thread of work. Holds the error records (up to AB_CTX_MAX_ERRORS,
 * so that readers can report several problems at once) and the allocation fault-injection counter. */
#define AB_CTX_MAX_ERRORS 32
#define AB_ERR_MSG_MAX 512

typedef enum ab_severity { AB_SEV_ERROR = 0, AB_SEV_WARNING = 1 } ab_severity;

typedef struct ab_err {
  ab_status code;
  ab_severity severity;
  ab_srcloc where;      /* input location, file may be NULL */
  char where_file[256]; /* copy of where.file (so the record outlives the definition) */
  char msg[AB_ERR_MSG_MAX];
  const char *c_file; /* C source location, for developers only */
  int c_line;
  const char *c_func;
} ab_err;

typedef struct ab_ctx ab_ctx;

/* Create / destroy a context. ab_ctx_destroy is NULL-safe and sets *ctx to NULL. */
ab_status ab_ctx_create(ab_ctx **ctx);
void ab_ctx_destroy(ab_ctx **ctx);

/* Number of error (or warning) records stored; records beyond AB_CTX_MAX_ERRORS are counted in
 * ab_ctx_error_dropped() but not stored. */
int ab_ctx_error_count(const ab_ctx *ctx);
int ab_ctx_error_dropped(const ab_ctx *ctx);
const ab_err *ab_ctx_error_get(const ab_ctx *ctx, int i);
/* Status of the first stored error (AB_OK if none). */
ab_status ab_ctx_status(const ab_ctx *ctx);
/* Warnings are kept apart from errors (they do not stop a computation). */
int ab_ctx_warning_count(const ab_ctx *ctx);
const ab_err *ab_ctx_warning_get(const ab_ctx *ctx, int i);
void ab_ctx_clear(ab_ctx *ctx);

/* Format one record as the user sees it: "file:line:col: error: message" (or "aeroblade: error: message"
 * when there is no input location). Returns the number of characters that would have been written. */
int ab_err_format(const ab_err *e, char *buf, size_t n);

/* Record an error. Returns `code` so it can be used as `return ab_err_set(...)`.
 * `where` may be AB_SRCLOC_NONE. Use the AB_ERR / AB_ERR_AT macros below. */
ab_status ab_err_set(ab_ctx *ctx, ab_status code, ab_srcloc where, const char *c_file, int c_line, const char *c_func,
                     const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 7, 8)))
#endif
    ;
ab_status ab_err_vset(ab_ctx *ctx, ab_status code, ab_srcloc where, const char *c_file, int c_line, const char *c_func,
                      const char *fmt, va_list ap);
void ab_warn_set(ab_ctx *ctx, ab_srcloc where, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#define AB_ERR(ctx, code, ...) ab_err_set((ctx), (code), AB_SRCLOC_NONE, __FILE__, __LINE__, __func__, __VA_ARGS__)
#define AB_ERR_AT(ctx, code, loc, ...) ab_err_set((ctx), (code), (loc), __FILE__, __LINE__, __func__, __VA_ARGS__)

/* Error-handling macros: one `ab_status st = AB_OK;` and one `cleanup:` label per function.
 *   AB_TRY(expr)                    evaluate a status-returning call, jump to cleanup on failure
 *   AB_CHECK(cond, code, ...)       user/input check, always on: record an error and jump to cleanup
 *   AB_CHECK_AT(cond, code, loc,..) same with an input location
 *   AB_ALLOC(p, n)                  p = ab_calloc(ctx, n, sizeof *p), jump to cleanup on failure
 * Internal invariants use assert() (debug builds only). */
#define AB_TRY(expr)               \
  do {                             \
    st = (expr);                   \
    if (st != AB_OK) goto cleanup; \
  } while (0)
#define AB_CHECK(cond, code, ...)            \
  do {                                       \
    if (!(cond)) {                           \
      st = AB_ERR(ctx, (code), __VA_ARGS__); \
      goto cleanup;                          \
    }                                        \
  } while (0)
#define AB_CHECK_AT(cond, code, loc, ...)              \
  do {                                                 \
    if (!(cond)) {                                     \
      st = AB_ERR_AT(ctx, (code), (loc), __VA_ARGS__); \
      goto cleanup;                                    \
    }                                                  \
  } while (0)
#define AB_ALLOC(p, n)                              \
  do {                                              \
    (p) = ab_calloc(ctx, (size_t)(n), sizeof *(p)); \
    if (!(p)) {                                     \
      st = AB_E_NOMEM;                              \
      goto cleanup;                                 \
    }                                               \
  } while (0)

/* ------------------------------------------------------------------------------------------------
 * Allocation. All library allocations go through these so that tests can inject failures
 * (ab_ctx_set_alloc_fail). On failure they record AB_E_NOMEM in ctx (if ctx is not NULL) and
 * return NULL. ab_calloc(ctx, 0, s) returns a valid unique pointer. ab_free is NULL-safe. */
void *ab_malloc(ab_ctx *ctx, size_t size);
void *ab_calloc(ab_ctx *ctx, size_t n, size_t size);
void *ab_realloc(ab_ctx *ctx, void *p, size_t size);
char *ab_strdup(ab_ctx *ctx, const char *s);
void ab_free(void *p);

/* Fault injection for tests: the n-th allocation from now (1-based) through this context fails,
 * and every one after it too when `sticky` is non-zero. n = 0 disables. */
void ab_ctx_set_alloc_fail(ab_ctx *ctx, long n, int sticky);
/* Number of allocations made through this context so far (for fault-injection loops). */
long ab_ctx_alloc_count(const ab_ctx *ctx);

/* ------------------------------------------------------------------------------------------------
 * Small shared numeric helpers and constants. */
#define AB_PI 3.14159265358979323846
#define AB_DEG (AB_PI / 180.0)      /* multiply degrees by AB_DEG to get radians */
#define AB_RPM (2.0 * AB_PI / 60.0) /* multiply rpm by AB_RPM to get rad/s */

/* Growable array of doubles (used by readers and result objects). */
typedef struct ab_vec {
  double *x;
  int n;
  int cap;
} ab_vec;
ab_status ab_vec_push(ab_ctx *ctx, ab_vec *v, double x);
void ab_vec_clear(ab_vec *v);

/* Advise transparent huge pages for, and prefault, a large block the caller will write in full (Linux madvise
 * MADV_HUGEPAGE / MADV_POPULATE_WRITE; advisory, a no-op elsewhere and below 2 MiB). core/prefault.c */
void ab_prefault(void *p, size_t bytes);

/* Write a file atomically: the content is produced into `path.tmp.XXXXXX` by the caller through
 * ab_atomic_file_open()/ab_atomic_file_commit(); on failure ab_atomic_file_abort() removes it.
 * Nothing partial ever appears under `path`. */
typedef struct ab_atomic_file ab_atomic_file;
ab_status ab_atomic_file_open(ab_ctx *ctx, const char *path, ab_atomic_file **af);
/* The stdio stream to write into (valid until commit/abort). */
void *ab_atomic_file_stream(ab_atomic_file *af); /* returns FILE* */
/* Flush, fsync, close and rename onto the target. Frees af. */
ab_status ab_atomic_file_commit(ab_ctx *ctx, ab_atomic_file **af);
/* Close and remove the temporary file. NULL-safe. Frees af. */
void ab_atomic_file_abort(ab_atomic_file **af);
/* Rename an already written temporary file onto path (for libraries that write by name, e.g. matio).
 * Makes `tmp_out` (size n) a unique temporary name next to `path`. */
ab_status ab_atomic_tmpname(ab_ctx *ctx, const char *path, char *tmp_out, size_t n);
ab_status ab_atomic_rename(ab_ctx *ctx, const char *tmp, const char *path);

/* Test hook: the n-th atomic commit from now through this context fails as if the disk were full
 * (the temporary is removed, the target untouched). 0 disables. */
void ab_ctx_set_write_fail(ab_ctx *ctx, int n);

#ifdef __cplusplus
}
#endif
#endif /* AB_CORE_H */
