/* Regression runner for the inputs the fuzzers found (issue 8 item 2: "every crashing input becomes a
 * regression test"). Every file in tests/reliability/crashers/ is read through the reader of its extension
 * (.yaml model, .csv section table, .c81 airfoil table, .bmi BModes main file with its section file, .mat / .json
 * export loaded by the simulator runtime) exactly
 * as the harness in tests/fuzz/ did, and must give a clean answer: no crash or sanitizer report (this test runs
 * in the AB_SANITIZE build of scripts/sanitize.sh), AB_OK with no error record or a failure status with at least
 * one, never AB_E_INTERNAL, no object handed back on failure. The expected status of each file, when the file
 * must fail, is in crashers/README.md ("| `NAME` | STATUS |"): a crasher that starts to read as valid, or fails
 * differently, is noticed. A row marked **open** is a bug not fixed yet: a wrong status prints XFAIL, the right one
 * XPASS and fails (remove the mark); a bug only a sanitizer can see (an over-read) is marked **open-asan**: outside a
 * sanitizer build its input only has to give its status. In the sanitizer build, allocations too large to serve return
 * NULL (as in a plain build) instead of aborting, so that an open runaway allocation shows as its status.
 * SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX declarations */
// clang-format on
#include <dirent.h>
#include <sys/wait.h>
#include <unistd.h>

#include "export/ab_runtime.h"
#include "input/ab_input.h"

/* the runtime started at rest: the loader under test, without a periodic solve per input */
static const ab_coupling_runtime_opts *rest_opts(void) {
  static ab_coupling_runtime_opts o;
  ab_coupling_runtime_opts_default(&o);
  o.start = AB_COUPLING_RUNTIME_START_REST;
  return &o;
}

#define MAX_FILES 256

/* LeakSanitizer's check on demand (present in sanitizer builds only): the child ends with _exit(), which skips the
 * leak check at exit, so it asks for one itself. */
extern int __lsan_do_recoverable_leak_check(void) __attribute__((weak));

/* AddressSanitizer reads its defaults here (weak hook): a 2^63-byte calloc returns NULL instead of aborting. */
const char *__asan_default_options(void);
const char *__asan_default_options(void) { return "allocator_may_return_null=1"; }

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static const char *ext_of(const char *s) {
  const char *d = strrchr(s, '.');
  return d ? d + 1 : "";
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  char *buf = NULL;
  long n;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
      free(buf);
      buf = NULL;
    } else if (buf) {
      buf[n] = '\0';
      *len = (size_t)n;
    }
  }
  fclose(f);
  return buf;
}

/* Expected status from README.md: a row "| `NAME` | AB_E_... |". Returns AB_STATUS_COUNT when not listed;
 * *open = 1 when the row carries the mark **open**. */
static ab_status expected_status(const char *doc, const char *name, int *open) {
  char key[300];
  const char *p, *eol, *mark, *mark_asan;
  *open = 0;
  snprintf(key, sizeof key, "| `%s` | ", name);
  p = strstr(doc, key);
  if (!p) return AB_STATUS_COUNT;
  eol = strchr(p, '\n');
  mark = strstr(p, "**open**");
  mark_asan = strstr(p, "**open-asan**");
  *open = mark && (!eol || mark < eol);
#if defined(__SANITIZE_ADDRESS__)
  if (mark_asan && (!eol || mark_asan < eol)) *open = 1;
#else
  (void)mark_asan;
#endif
  p += strlen(key);
  for (int s = 0; s < AB_STATUS_COUNT; s++) {
    const char *nm = ab_status_name((ab_status)s);
    if (strncmp(p, nm, strlen(nm)) == 0 && (p[strlen(nm)] == ' ' || p[strlen(nm)] == '|')) return (ab_status)s;
  }
  return AB_STATUS_COUNT;
}

/* Read one input in the child process: returns 100 + status when the answer is consistent (no internal
 * failure, an error record exactly when failing, an object exactly when succeeding), 99 otherwise. */
static int read_one(const char *name) {
  const char *x = ext_of(name);
  ab_ctx *ctx = NULL;
  ab_status st = AB_OK;
  int object = 0, ok;
  if (ab_ctx_create(&ctx) != AB_OK) return 98;
  if (strcmp(x, "yaml") == 0 || strcmp(x, "c81") == 0) {
    size_t tl = 0;
    char *text = slurp(name, &tl);
    if (!text) return 97;
    if (x[0] == 'y') {
      ab_input_model *m = NULL;
      st = ab_input_model_read_string(ctx, name, text, tl, &m);
      object = m != NULL;
      ab_input_model_destroy(&m);
    } else {
      ab_input_c81 *t = NULL;
      st = ab_input_c81_read_string(ctx, name, text, tl, &t);
      object = t != NULL;
      ab_input_c81_destroy(&t);
    }
    free(text);
  } else if (strcmp(x, "csv") == 0) {
    ab_input_sections s;
    st = ab_input_sections_read(ctx, name, &s);
    object = s.n != 0 || s.row_loc != NULL || s.path != NULL;
    ab_input_sections_clear(&s);
  } else if (strcmp(x, "mat") == 0 || strcmp(x, "json") == 0) {
    ab_coupling_runtime *rt = NULL;
    st = ab_coupling_runtime_load(ctx, name, rest_opts(), &rt);
    object = rt != NULL;
    ab_coupling_runtime_destroy(&rt);
  } else {
    ab_input_model *m = NULL;
    st = ab_input_bmodes_read(ctx, name, &m);
    object = m != NULL;
    ab_input_model_destroy(&m);
  }
  ok = st != AB_E_INTERNAL && st != AB_E_LIBRARY && (st == AB_OK) == (ab_ctx_error_count(ctx) == 0) &&
       (st == AB_OK) == object;
  if (ab_test_verbose() || !ok) {
    char buf[1024];
    for (int i = 0; i < ab_ctx_error_count(ctx) && i < 3; i++) {
      ab_err_format(ab_ctx_error_get(ctx, i), buf, sizeof buf);
      printf("  %s: %s\n", name, buf);
    }
    if (!ok)
      printf("  %s: inconsistent answer: %s, %d records, object %d\n", name, ab_status_name(st),
             ab_ctx_error_count(ctx), object);
  }
  fflush(stdout);
  ab_ctx_destroy(&ctx);
  if (__lsan_do_recoverable_leak_check && __lsan_do_recoverable_leak_check() != 0) {
    printf("  %s: memory leaked (LeakSanitizer report above)\n", name);
    fflush(stdout);
    return 96;
  }
  return ok ? 100 + (int)st : 99;
}

int main(void) {
  static char *names[MAX_FILES];
  static char doc[1 << 16];
  int n = 0, i;
  DIR *dir;
  struct dirent *e;
  FILE *f;
  size_t len;
  if (chdir(AB_TESTS_DIR "/reliability/crashers") != 0) {
    printf("cannot enter %s\n", AB_TESTS_DIR "/reliability/crashers");
    return 1;
  }
  f = fopen("README.md", "r");
  len = f ? fread(doc, 1, sizeof doc - 1, f) : 0;
  if (f) fclose(f);
  doc[len] = '\0';
  dir = opendir(".");
  while (dir && (e = readdir(dir)) != NULL && n < MAX_FILES) {
    const char *x = ext_of(e->d_name);
    if (strcmp(x, "yaml") == 0 || strcmp(x, "csv") == 0 || strcmp(x, "c81") == 0 || strcmp(x, "bmi") == 0 ||
        strcmp(x, "mat") == 0 || strcmp(x, "json") == 0)
      names[n++] = strdup(e->d_name);
  }
  if (dir) closedir(dir);
  qsort(names, (size_t)n, sizeof names[0], cmp_str);
  for (i = 0; i < n; i++) {
    int open = 0, wst = 0, crashed;
    ab_status st, want = expected_status(doc, names[i], &open);
    pid_t pid;
    fflush(stdout);
    pid = fork(); /* each input in its own process: a crash (an open bug) is reported, not the end of the run */
    if (pid == 0) _exit(read_one(names[i]));
    crashed = pid < 0 || waitpid(pid, &wst, 0) != pid || !WIFEXITED(wst) || WEXITSTATUS(wst) < 100 ||
              WEXITSTATUS(wst) >= 100 + AB_STATUS_COUNT;
    st = crashed ? AB_STATUS_COUNT : (ab_status)(WEXITSTATUS(wst) - 100);
    AB_TEST_CHECK(want != AB_STATUS_COUNT, "%s: listed with its expected status in crashers/README.md", names[i]);
    if (!open) {
      AB_TEST_CHECK(!crashed, "%s: read without a crash, sanitizer report or inconsistent answer (wait status %d)",
                    names[i], wst);
      if (!crashed && want != AB_STATUS_COUNT)
        AB_TEST_CHECK(st == want, "%s: status %s, expected %s", names[i], ab_status_name(st), ab_status_name(want));
    } else {
      int fixed = !crashed && st == want;
      AB_TEST_CHECK(!fixed, "XPASS %s: status %s as expected: the bug is fixed, remove its **open** mark", names[i],
                    ab_status_name(st));
      if (!fixed)
        printf("XFAIL %s: %s, expected %s [open bug, crashers/README.md]\n", names[i],
               crashed ? "crashed or inconsistent" : ab_status_name(st), ab_status_name(want));
    }
    free(names[i]);
  }
  AB_TEST_CHECK(n >= 1, "%d crasher inputs", n);
  printf("%d crasher inputs\n", n);
  return ab_test_summary();
}
