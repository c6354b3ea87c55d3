/* C81 airfoil table reader (docs/input-format.md "C81 airfoil tables").
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Layout (Fortran formats):
 *   line 1          A30,6I2      name, then Mach and alpha counts of CL, CD, CM packed without blanks
 *   per coefficient (CL, CD, CM in turn):
 *     Mach row      7X,9F7.0     continued on further lines of the same form when > 9 Mach numbers
 *     alpha rows    10F7.0/(7X,9F7.0)  alpha (deg) in columns 1-7, then the coefficients, continued
 * Fields are cut by column, never by white space (values may touch). CRLF line ends, trailing blanks,
 * short lines (trailing blanks stripped) and a missing final newline are accepted; text after the CM
 * table is ignored unless it reads as one more alpha row. A required field
 * that is blank is an error (no silent Fortran blank-as-zero), so truncated rows are reported.
 * Angles are stored in radians.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input/ab_input.h"

#define C81_FIELD 7         /* F7.0 / 7X field width */
#define C81_PER_LINE 9      /* coefficient (or Mach) fields per line after the 7-column lead */
#define C81_NAME 30         /* A30 */
#define C81_FIELD_ERRORS 16 /* field-level errors reported before giving up */

typedef struct c81_line {
  const char *s;
  int len; /* without the line end and without trailing blanks */
} c81_line;

typedef struct c81_parser {
  ab_ctx *ctx;
  const char *file;
  c81_line *lines;
  int n_lines;
  int next;     /* index of the next line to read (0-based) */
  int n_errors; /* field-level errors so far */
} c81_parser;

static const char *const block_names[3] = {"CL", "CD", "CM"};

/* Split text into lines (LF or CRLF), trailing blanks and CRs removed. */
static ab_status split_lines(c81_parser *p, const char *text, size_t len) {
  ab_ctx *ctx = p->ctx;
  ab_status st = AB_OK;
  int n = 0;
  size_t i = 0;
  for (size_t k = 0; k < len; k++)
    if (text[k] == '\n') n++;
  n++; /* the last line may have no newline */
  AB_ALLOC(p->lines, n);
  p->n_lines = 0;
  while (i < len) {
    size_t j = i;
    while (j < len && text[j] != '\n') j++;
    size_t e = j;
    while (e > i && (text[e - 1] == '\r' || text[e - 1] == ' ' || text[e - 1] == '\t')) e--;
    p->lines[p->n_lines].s = text + i;
    p->lines[p->n_lines].len = (int)(e - i);
    p->n_lines++;
    i = j + 1;
  }
  /* drop trailing blank lines (they are not content) */
  while (p->n_lines > 0 && p->lines[p->n_lines - 1].len == 0) p->n_lines--;
cleanup:
  return st;
}

static ab_srcloc loc_at(const c81_parser *p, int line_index, int col) {
  ab_srcloc l = {p->file, line_index + 1, col};
  return l;
}

/* Copy the field [col0, col0 + width) of a line (0-based col0), blanks trimmed, into buf.
 * Returns the trimmed length (0 = blank or beyond the end of the line). */
static int get_field(const c81_line *ln, int col0, int width, char *buf, size_t n) {
  int a = col0, b = col0 + width;
  if (b > ln->len) b = ln->len;
  while (a < b && (ln->s[a] == ' ' || ln->s[a] == '\t')) a++;
  while (b > a && (ln->s[b - 1] == ' ' || ln->s[b - 1] == '\t')) b--;
  int k = b > a ? b - a : 0;
  if ((size_t)k >= n) k = (int)n - 1;
  memcpy(buf, ln->s + (a < b ? a : 0), (size_t)k);
  buf[k] = '\0';
  return k;
}

/* Parse an F7.0 field: a Fortran real (a 'D' exponent is accepted). Returns 1 on success. */
static int parse_real(const char *tok, double *out) {
  char tmp[32];
  size_t k = strlen(tok);
  char *end = NULL;
  if (k == 0 || k >= sizeof tmp) return 0;
  for (size_t i = 0; i <= k; i++) tmp[i] = (tok[i] == 'D' || tok[i] == 'd') ? 'E' : tok[i];
  /* reject things strtod would take but Fortran would not (hex, inf, nan) */
  for (size_t i = 0; i < k; i++) {
    char c = tmp[i];
    if (!(isdigit((unsigned char)c) || c == '.' || c == '+' || c == '-' || c == 'E' || c == 'e')) return 0;
  }
  errno = 0;
  double v = strtod(tmp, &end);
  if (end != tmp + k || errno == ERANGE || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

/* Field-level error: recorded, parsing continues (several problems reported at once). */
static void field_error(c81_parser *p, int li, int col0, const char *what, const char *tok) {
  p->n_errors++;
  (void)AB_ERR_AT(p->ctx, AB_E_INPUT, loc_at(p, li, col0 + 1),
                  "%s: non-numeric field \"%s\" in columns %d-%d, expected a number (F7.0)", what, tok, col0 + 1,
                  col0 + C81_FIELD);
}

/* Read one required numeric field. Returns AB_OK (value possibly unset after a recorded field
 * error, the caller checks p->n_errors), or AB_E_INPUT for a blank field (structural). */
static ab_status read_value(c81_parser *p, int li, int col0, const char *what, double *out) {
  ab_ctx *ctx = p->ctx;
  ab_status st = AB_OK;
  char tok[C81_FIELD + 1];
  AB_CHECK_AT(get_field(&p->lines[li], col0, C81_FIELD, tok, sizeof tok) > 0, AB_E_INPUT, loc_at(p, li, col0 + 1),
              "%s: blank field in columns %d-%d, expected a number (F7.0): row shorter than the header's "
              "counts say (count mismatch or truncated row)",
              what, col0 + 1, col0 + C81_FIELD);
  if (!parse_real(tok, out)) {
    field_error(p, li, col0, what, tok);
    *out = 0.0;
  }
cleanup:
  return st;
}

/* Take the next line, or report the end of the file. */
static ab_status next_line(c81_parser *p, const char *expect, int *li) {
  ab_ctx *ctx = p->ctx;
  ab_status st = AB_OK;
  AB_CHECK_AT(p->next < p->n_lines, AB_E_INPUT, loc_at(p, p->n_lines > 0 ? p->n_lines - 1 : 0, 0),
              "unexpected end of file: expected %s (truncated file or a block missing)", expect);
  *li = p->next++;
cleanup:
  return st;
}

/* n values from the lead line li (columns 8-70) and continuation lines (7X,9F7.0). Checks that the
 * lead columns 1-7 of continuation lines are blank and that no value follows the last expected one. */
static ab_status read_row_values(c81_parser *p, int li, int n, double *vals, const char *what, const char *row_what) {
  ab_ctx *ctx = p->ctx;
  ab_status st = AB_OK;
  char tok[C81_FIELD + 1];
  int k = 0;
  int line = li;
  for (;;) {
    int on_line = n - k < C81_PER_LINE ? n - k : C81_PER_LINE;
    for (int f = 0; f < on_line; f++) AB_TRY(read_value(p, line, C81_FIELD * (f + 1), what, &vals[k + f]));
    k += on_line;
    /* anything after the last field expected on this line */
    int end_col = C81_FIELD * (on_line + 1);
    if (p->lines[line].len > end_col) {
      get_field(&p->lines[line], end_col, p->lines[line].len - end_col, tok, sizeof tok);
      AB_CHECK_AT(tok[0] == '\0', AB_E_INPUT, loc_at(p, line, end_col + 1),
                  "%s: unexpected value \"%s\" after the %d expected by the header's Mach count (count mismatch)", what,
                  tok, n);
    }
    if (k >= n) break;
    char expect[96];
    snprintf(expect, sizeof expect, "a continuation line of the %s (values %d-%d of %d)", row_what, k + 1,
             k + (n - k < C81_PER_LINE ? n - k : C81_PER_LINE), n);
    AB_TRY(next_line(p, expect, &line));
    AB_CHECK_AT(get_field(&p->lines[line], 0, C81_FIELD, tok, sizeof tok) == 0, AB_E_INPUT, loc_at(p, line, 1),
                "%s: expected %s with columns 1-7 blank, found \"%s\" (count mismatch)", what, expect, tok);
  }
cleanup:
  return st;
}

static ab_status read_block(c81_parser *p, int b, int n_mach, int n_alpha, ab_input_c81_block *blk) {
  ab_ctx *ctx = p->ctx;
  ab_status st = AB_OK;
  char what[96], tok[C81_FIELD + 1], expect[96];
  const char *bn = block_names[b];
  int li = 0;
  int *alpha_line = NULL;

  blk->n_mach = n_mach;
  blk->n_alpha = n_alpha;
  AB_ALLOC(blk->mach, n_mach);
  AB_ALLOC(blk->alpha, n_alpha);
  AB_ALLOC(blk->val, (size_t)n_mach * (size_t)n_alpha);
  AB_ALLOC(alpha_line, n_alpha);

  /* Mach row */
  snprintf(expect, sizeof expect, "the %s Mach row (7X,9F7.0)", bn);
  AB_TRY(next_line(p, expect, &li));
  AB_CHECK_AT(get_field(&p->lines[li], 0, C81_FIELD, tok, sizeof tok) == 0, AB_E_INPUT, loc_at(p, li, 1),
              "expected %s with columns 1-7 blank, found \"%s\"%s", expect, tok,
              b > 0 ? ": the previous table has more alpha rows than the header (line 1) counts (count mismatch)" : "");
  snprintf(what, sizeof what, "%s Mach row", bn);
  int err0 = p->n_errors;
  AB_TRY(read_row_values(p, li, n_mach, blk->mach, what, what));
  if (p->n_errors == err0) {
    for (int j = 1; j < n_mach; j++)
      if (!(blk->mach[j] > blk->mach[j - 1])) {
        p->n_errors++;
        (void)AB_ERR_AT(ctx, AB_E_INPUT, loc_at(p, li, 0), "%s: Mach numbers must increase, Mach %d = %g follows %g",
                        what, j + 1, blk->mach[j], blk->mach[j - 1]);
      }
  }

  /* alpha rows */
  for (int i = 0; i < n_alpha; i++) {
    snprintf(expect, sizeof expect, "%s alpha row %d of %d", bn, i + 1, n_alpha);
    AB_TRY(next_line(p, expect, &li));
    alpha_line[i] = li;
    AB_CHECK_AT(get_field(&p->lines[li], 0, C81_FIELD, tok, sizeof tok) > 0, AB_E_INPUT, loc_at(p, li, 1),
                "expected %s (alpha in columns 1-7), found a line with columns 1-7 blank: the header (line 1) "
                "counts %d alpha rows for %s (count mismatch)",
                expect, n_alpha, bn);
    snprintf(what, sizeof what, "%s alpha row %d", bn, i + 1);
    double a_deg = 0.0;
    if (!parse_real(tok, &a_deg)) field_error(p, li, 0, what, tok);
    blk->alpha[i] = a_deg * AB_DEG;
    AB_TRY(read_row_values(p, li, n_mach, blk->val + (size_t)i * (size_t)n_mach, what, what));
    if (p->n_errors >= C81_FIELD_ERRORS) {
      st = AB_E_INPUT;
      goto cleanup;
    }
  }
  for (int i = 1; i < n_alpha && p->n_errors == err0; i++) /* (unparsed angles would compare as 0) */
    if (!(blk->alpha[i] > blk->alpha[i - 1])) {
      p->n_errors++;
      (void)AB_ERR_AT(ctx, AB_E_INPUT, loc_at(p, alpha_line[i], 1),
                      "%s alpha row %d: angles of attack must increase, %g deg follows %g deg", bn, i + 1,
                      blk->alpha[i] / AB_DEG, blk->alpha[i - 1] / AB_DEG);
    }
cleanup:
  ab_free(alpha_line);
  return st;
}

static void block_clear(ab_input_c81_block *b) {
  ab_free(b->mach);
  ab_free(b->alpha);
  ab_free(b->val);
  memset(b, 0, sizeof *b);
}

void ab_input_c81_destroy(ab_input_c81 **table) {
  if (!table || !*table) return;
  block_clear(&(*table)->cl);
  block_clear(&(*table)->cd);
  block_clear(&(*table)->cm);
  ab_free((*table)->path);
  ab_free(*table);
  *table = NULL;
}

ab_status ab_input_c81_read_string(ab_ctx *ctx, const char *name, const char *text, size_t len, ab_input_c81 **table) {
  ab_status st = AB_OK;
  ab_input_c81 *t = NULL;
  c81_parser p = {0};
  int counts[6] = {0};
  char tok[8];

  AB_CHECK(table != NULL && (text != NULL || len == 0), AB_E_USAGE, "ab_input_c81_read_string: NULL argument");
  *table = NULL;
  AB_ALLOC(t, 1);
  t->path = ab_strdup(ctx, name ? name : "<c81>");
  if (!t->path) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  p.ctx = ctx;
  p.file = t->path;
  AB_TRY(split_lines(&p, text ? text : "", len));

  /* header: A30,6I2 */
  AB_CHECK_AT(p.n_lines > 0, AB_E_INPUT, loc_at(&p, 0, 0), "empty file, expected a C81 header line (A30,6I2)");
  {
    const c81_line *h = &p.lines[0];
    int nl = h->len < C81_NAME ? h->len : C81_NAME;
    memcpy(t->name, h->s, (size_t)nl);
    t->name[nl] = '\0';
    while (nl > 0 && (t->name[nl - 1] == ' ' || t->name[nl - 1] == '\t')) t->name[--nl] = '\0';
    for (int k = 0; k < 6; k++) {
      int col0 = C81_NAME + 2 * k;
      const char *what = k % 2 == 0 ? "Mach" : "alpha";
      int n = get_field(h, col0, 2, tok, sizeof tok);
      AB_CHECK_AT(n > 0, AB_E_INPUT, loc_at(&p, 0, col0 + 1),
                  "header: %s count of %s missing in columns %d-%d, expected six 2-digit counts after the "
                  "30-character name (A30,6I2)",
                  what, block_names[k / 2], col0 + 1, col0 + 2);
      char *end = NULL;
      long v = strtol(tok, &end, 10);
      AB_CHECK_AT(*end == '\0' && v >= 1, AB_E_INPUT, loc_at(&p, 0, col0 + 1),
                  "header: %s count of %s is \"%s\" in columns %d-%d, expected a positive integer (I2)", what,
                  block_names[k / 2], tok, col0 + 1, col0 + 2);
      counts[k] = (int)v;
    }
  }
  p.next = 1;
  AB_TRY(read_block(&p, 0, counts[0], counts[1], &t->cl));
  AB_TRY(read_block(&p, 1, counts[2], counts[3], &t->cd));
  AB_TRY(read_block(&p, 2, counts[4], counts[5], &t->cm));
  /* Text after the CM table is a trailer (some tools write "END" and a second header there); a line
   * that reads as one more CM alpha row means the CM alpha count is short. */
  if (p.next < p.n_lines) {
    char f0[C81_FIELD + 1], f1[C81_FIELD + 1];
    double x;
    const c81_line *ln = &p.lines[p.next];
    int numeric = get_field(ln, 0, C81_FIELD, f0, sizeof f0) > 0 && parse_real(f0, &x) &&
                  get_field(ln, C81_FIELD, C81_FIELD, f1, sizeof f1) > 0 && parse_real(f1, &x);
    AB_CHECK_AT(!numeric, AB_E_INPUT, loc_at(&p, p.next, 1),
                "another alpha row after the CM table: the header (line 1) counts %d CM alpha rows (count mismatch)",
                counts[5]);
  }
  if (p.n_errors > 0) st = AB_E_INPUT;
cleanup:
  ab_free(p.lines);
  if (st != AB_OK) ab_input_c81_destroy(&t);
  if (table) *table = t;
  return st;
}

ab_status ab_input_c81_read(ab_ctx *ctx, const char *path, ab_input_c81 **table) {
  ab_status st = AB_OK;
  FILE *f = NULL;
  char *buf = NULL;
  size_t cap = 0, len = 0;

  AB_CHECK(path != NULL && table != NULL, AB_E_USAGE, "ab_input_c81_read: NULL argument");
  *table = NULL;
  f = fopen(path, "rb");
  if (!f) {
    ab_srcloc l = {path, 0, 0};
    st = AB_ERR_AT(ctx, AB_E_IO, l, "cannot open C81 airfoil table: %s", strerror(errno));
    goto cleanup;
  }
  for (;;) {
    if (len + 4096 > cap) {
      size_t ncap = cap ? 2 * cap : 65536;
      char *nb = ab_realloc(ctx, buf, ncap);
      if (!nb) {
        st = AB_E_NOMEM;
        goto cleanup;
      }
      buf = nb;
      cap = ncap;
    }
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (got == 0) break;
  }
  if (ferror(f)) {
    ab_srcloc l = {path, 0, 0};
    st = AB_ERR_AT(ctx, AB_E_IO, l, "read error in C81 airfoil table");
    goto cleanup;
  }
  AB_TRY(ab_input_c81_read_string(ctx, path, buf, len, table));
cleanup:
  if (f) fclose(f);
  ab_free(buf);
  return st;
}

/* ---- in-memory table ------------------------------------------------------------------------------ */
static ab_status block_copy(ab_ctx *ctx, const char *src_name, const char *name, int b, const ab_input_c81_block *s,
                            ab_input_c81_block *d) {
  ab_status st = AB_OK;
  const char *bn = block_names[b];
  AB_CHECK(s->n_mach >= 1 && s->n_alpha >= 1 && s->mach && s->alpha && s->val, AB_E_INPUT,
           "%s: airfoil table \"%s\": the %s block is empty (%d Mach numbers, %d angles of attack)", src_name, name, bn,
           s->n_mach, s->n_alpha);
  for (int j = 0; j < s->n_mach; j++)
    AB_CHECK(isfinite(s->mach[j]) && (j == 0 || s->mach[j] > s->mach[j - 1]), AB_E_INPUT,
             "%s: airfoil table \"%s\": %s Mach %d = %g: Mach numbers must be finite and increase", src_name, name, bn,
             j + 1, s->mach[j]);
  for (int i = 0; i < s->n_alpha; i++)
    AB_CHECK(isfinite(s->alpha[i]) && (i == 0 || s->alpha[i] > s->alpha[i - 1]), AB_E_INPUT,
             "%s: airfoil table \"%s\": %s alpha %d = %g deg: angles of attack must be finite and increase", src_name,
             name, bn, i + 1, s->alpha[i] / AB_DEG);
  const size_t nv = (size_t)s->n_alpha * (size_t)s->n_mach;
  for (size_t k = 0; k < nv; k++)
    AB_CHECK(isfinite(s->val[k]), AB_E_INPUT, "%s: airfoil table \"%s\": %s value at alpha %d, Mach %d is not finite",
             src_name, name, bn, (int)(k / (size_t)s->n_mach) + 1, (int)(k % (size_t)s->n_mach) + 1);
  d->n_mach = s->n_mach;
  d->n_alpha = s->n_alpha;
  AB_ALLOC(d->mach, s->n_mach);
  AB_ALLOC(d->alpha, s->n_alpha);
  AB_ALLOC(d->val, nv);
  memcpy(d->mach, s->mach, (size_t)s->n_mach * sizeof *d->mach);
  memcpy(d->alpha, s->alpha, (size_t)s->n_alpha * sizeof *d->alpha);
  memcpy(d->val, s->val, nv * sizeof *d->val);
cleanup:
  return st;
}

ab_status ab_input_c81_create(ab_ctx *ctx, const char *source, const char *name, const ab_input_c81_block src[3],
                              ab_input_c81 **table) {
  ab_status st = AB_OK;
  ab_input_c81 *t = NULL;
  AB_CHECK(name && src && table, AB_E_USAGE, "ab_input_c81_create: NULL argument");
  *table = NULL;
  const char *sn = source ? source : "<memory>";
  AB_CHECK(strlen(name) <= C81_NAME, AB_E_INPUT, "%s: airfoil table name \"%s\" is longer than %d characters", sn, name,
           C81_NAME);
  AB_ALLOC(t, 1);
  snprintf(t->name, sizeof t->name, "%s", name);
  t->path = ab_strdup(ctx, sn);
  AB_CHECK(t->path, AB_E_NOMEM, "out of memory");
  ab_input_c81_block *dst[3] = {&t->cl, &t->cd, &t->cm};
  for (int b = 0; b < 3; b++) AB_TRY(block_copy(ctx, sn, name, b, &src[b], dst[b]));
  *table = t;
  t = NULL;
cleanup:
  ab_input_c81_destroy(&t);
  return st;
}
