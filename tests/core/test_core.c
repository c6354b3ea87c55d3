/* core: status table, error records and formatting, allocation fault injection, atomic files. */
#include "ab_test.h"

#include <sys/stat.h>
#include <unistd.h>

#include "core/ab_core.h"

static int file_exists(const char *p) { return access(p, F_OK) == 0; }

int main(void) {
  ab_ctx *ctx = NULL;
  AB_TEST_CHECK(ab_ctx_create(&ctx) == AB_OK && ctx, "context created");

  /* status table: names, messages, exit classes (spec/cli.md exit codes) */
  AB_TEST_CHECK(strcmp(ab_status_name(AB_E_NOT_POSDEF), "AB_E_NOT_POSDEF") == 0, "status name");
  AB_TEST_CHECK(ab_status_exit_code(AB_OK) == 0, "ok -> 0");
  AB_TEST_CHECK(ab_status_exit_code(AB_E_INPUT) == 1, "input -> 1");
  AB_TEST_CHECK(ab_status_exit_code(AB_E_NO_CONVERGENCE) == 2, "no convergence -> 2");
  AB_TEST_CHECK(ab_status_exit_code(AB_E_NOMEM) == 3, "nomem -> 3");
  AB_TEST_CHECK(strcmp(ab_status_string((ab_status)999), "unknown status") == 0, "out of range status");

  /* error records with input location */
  {
    char buf[600];
    ab_srcloc loc = {"bo105.csv", 7, 14};
    ab_status st = AB_ERR_AT(ctx, AB_E_INPUT, loc, "EI_flap must be > 0 [N m^2], got \"%s\"", "-3.1e4");
    AB_TEST_CHECK(st == AB_E_INPUT, "AB_ERR_AT returns its code");
    AB_TEST_CHECK(ab_ctx_error_count(ctx) == 1, "one record");
    ab_err_format(ab_ctx_error_get(ctx, 0), buf, sizeof buf);
    AB_TEST_CHECK(strcmp(buf, "bo105.csv:7:14: error: EI_flap must be > 0 [N m^2], got \"-3.1e4\"") == 0, "format: %s", buf);
    AB_ERR(ctx, AB_E_USAGE, "unknown option --foo");
    ab_err_format(ab_ctx_error_get(ctx, 1), buf, sizeof buf);
    AB_TEST_CHECK(strcmp(buf, "aeroblade: error: unknown option --foo") == 0, "format without location: %s", buf);
    AB_TEST_CHECK(ab_ctx_status(ctx) == AB_E_INPUT, "first error's status");
    for (int i = 0; i < 40; i++) AB_ERR(ctx, AB_E_INPUT, "e%d", i);
    AB_TEST_CHECK(ab_ctx_error_count(ctx) == AB_CTX_MAX_ERRORS, "records capped at %d", AB_CTX_MAX_ERRORS);
    AB_TEST_CHECK(ab_ctx_error_dropped(ctx) == 42 - AB_CTX_MAX_ERRORS, "dropped counted");
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_ctx_error_count(ctx) == 0 && ab_ctx_status(ctx) == AB_OK, "cleared");
  }

  /* allocation fault injection: the 3rd allocation fails, the 4th succeeds (non-sticky) */
  {
    void *p[4];
    ab_ctx_set_alloc_fail(ctx, 3, 0);
    for (int i = 0; i < 4; i++) p[i] = ab_malloc(ctx, 16);
    AB_TEST_CHECK(p[0] && p[1] && !p[2] && p[3], "third allocation failed only");
    AB_TEST_CHECK(ab_ctx_status(ctx) == AB_E_NOMEM, "nomem recorded");
    for (int i = 0; i < 4; i++) ab_free(p[i]);
    ab_ctx_clear(ctx);
    ab_ctx_set_alloc_fail(ctx, 1, 1);
    p[0] = ab_calloc(ctx, 2, 8);
    p[1] = ab_strdup(ctx, "x");
    AB_TEST_CHECK(!p[0] && !p[1], "sticky failure");
    ab_ctx_set_alloc_fail(ctx, 0, 0);
    p[0] = ab_calloc(ctx, 0, 8);
    AB_TEST_CHECK(p[0] != NULL, "zero-size calloc gives a pointer");
    ab_free(p[0]);
    AB_TEST_CHECK(ab_calloc(ctx, (size_t)-1, 16) == NULL, "overflowing calloc refused");
    ab_ctx_clear(ctx);
  }

  /* growable vector */
  {
    ab_vec v = {0};
    for (int i = 0; i < 1000; i++) ab_vec_push(ctx, &v, i);
    AB_TEST_CHECK(v.n == 1000 && v.x[999] == 999.0, "vector push");
    ab_vec_clear(&v);
  }

  /* atomic files: committed content appears whole; an aborted or failed write leaves nothing */
  {
    const char *path = "atomic_test.txt";
    ab_atomic_file *af = NULL;
    remove(path);
    AB_TEST_CHECK(ab_atomic_file_open(ctx, path, &af) == AB_OK, "atomic open");
    fputs("hello\n", ab_atomic_file_stream(af));
    AB_TEST_CHECK(!file_exists(path), "target absent before commit");
    AB_TEST_CHECK(ab_atomic_file_commit(ctx, &af) == AB_OK && file_exists(path), "committed");
    {
      struct stat sb;
      mode_t um = umask(022);
      umask(um);
      (void)um;
      AB_TEST_CHECK(stat(path, &sb) == 0 && (sb.st_mode & 0044) == (0644 & ~um & 0044),
                    "committed file readable by group/others as umask allows (mode %o)", (unsigned)(sb.st_mode & 0777));
    }
    remove(path);
    ab_atomic_file_open(ctx, path, &af);
    fputs("partial", ab_atomic_file_stream(af));
    ab_atomic_file_abort(&af);
    AB_TEST_CHECK(!file_exists(path) && af == NULL, "aborted: nothing written");
    ab_ctx_set_write_fail(ctx, 1);
    ab_atomic_file_open(ctx, path, &af);
    fputs("doomed", ab_atomic_file_stream(af));
    AB_TEST_CHECK(ab_atomic_file_commit(ctx, &af) == AB_E_IO, "simulated disk-full reported");
    AB_TEST_CHECK(!file_exists(path), "failed write leaves no target");
    AB_TEST_CHECK(ab_atomic_file_open(ctx, "/nonexistent-dir/x.txt", &af) == AB_E_IO, "unwritable directory reported");
    ab_ctx_clear(ctx);
  }

  ab_ctx_destroy(&ctx);
  AB_TEST_CHECK(ctx == NULL, "destroy NULLs the handle");
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
