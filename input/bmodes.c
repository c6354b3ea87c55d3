/* aeroblade input: import of an NREL BModes v3.00 main input file (.bmi) and its section-properties file.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The files are read the way BModes reads them (BModes.f90, v3.00: NWTC ReadCom/ReadVar/ReadAry): line by line
 * in a fixed order, the value being the first token of its line and the rest a free comment; the labels are not
 * required, but a label that names a *different* BModes input (a line missing or repeated above) is an error, so a
 * shifted file never imports silently. Conventions (docs/bmodes.md):
 *   - stations and element boundaries are normalised over the flexible length from the hub radius:
 *     r = hub_rad + s (radius - hub_rad)                                 (BModes.f90: el_loc, sec_loc)
 *   - wind-turbine signs: BModes's blade section frame is x flapwise (downwind), y toward the trailing edge,
 *     z along the span, with twist and pitch positive toward feather (leading edge into the wind). Its solver core
 *     (UMARC, a rotorcraft code) works in the rotorcraft frame, and BModes converts with str_tw -> -str_tw,
 *     bl_thp -> -bl_thp, cg/sc/tc_offst -> -offst, cm_loc -> -cm_loc (BModes.f90, id_form = 1). aeroblade's frame is
 *     that rotorcraft frame (x out, y lead, z up = thrust), so we apply exactly those sign changes.
 *   - the ten property multipliers are applied here (the model holds the scaled properties).
 * Every problem is reported as file:line[:col]: with the offending token quoted; several at once. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "input/ab_input.h"

/* ---------------------------------------------------------------------------------------------
 * A file held in memory, split into lines. */
typedef struct line {
  char *s; /* NUL-terminated, line end removed */
  int no;  /* 1-based */
} line;

typedef struct text {
  char *buf;
  line *lines;
  int n;
} text;

static void text_clear(text *t) {
  ab_free(t->buf);
  ab_free(t->lines);
  t->buf = NULL;
  t->lines = NULL;
  t->n = 0;
}

/* Read `path` into t. `named_at` is where the file was named (for the message when it cannot be opened). */
static ab_status text_read(ab_ctx *ctx, const char *path, ab_srcloc named_at, const char *what, text *t) {
  ab_status st = AB_OK;
  FILE *f = NULL;
  long size;
  size_t got;
  int nl = 0;
  f = fopen(path, "rb");
  if (!f) {
    st = AB_ERR_AT(ctx, AB_E_IO, named_at, "cannot open %s \"%s\": %s", what, path, strerror(errno));
    goto cleanup;
  }
  {
    struct stat sb;
    if (fstat(fileno(f), &sb) == 0 && !S_ISREG(sb.st_mode)) { /* a directory opens, but its "size" is nonsense */
      st = AB_ERR_AT(ctx, AB_E_IO, named_at, "cannot read %s \"%s\": %s", what, path,
                     S_ISDIR(sb.st_mode) ? "Is a directory" : "not a regular file");
      goto cleanup;
    }
  }
  if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
    st = AB_ERR_AT(ctx, AB_E_IO, named_at, "cannot read %s \"%s\": %s", what, path, strerror(errno));
    goto cleanup;
  }
  AB_ALLOC(t->buf, (size_t)size + 1);
  got = fread(t->buf, 1, (size_t)size, f);
  if (got != (size_t)size) {
    st = AB_ERR_AT(ctx, AB_E_IO, named_at, "cannot read %s \"%s\": short read", what, path);
    goto cleanup;
  }
  t->buf[size] = '\0';
  for (long i = 0; i < size; i++) nl += t->buf[i] == '\n';
  AB_ALLOC(t->lines, nl + 1);
  {
    char *p = t->buf, *end = t->buf + size;
    int no = 0;
    while (p < end) {
      char *e = memchr(p, '\n', (size_t)(end - p));
      size_t len;
      if (!e) e = end;
      len = (size_t)(e - p);
      if (len > 0 && p[len - 1] == '\r') len--;
      p[len] = '\0';
      t->lines[t->n].s = p;
      t->lines[t->n].no = ++no;
      t->n++;
      p = e + 1;
    }
  }
cleanup:
  if (f) fclose(f);
  if (st != AB_OK) text_clear(t);
  return st;
}

/* ---------------------------------------------------------------------------------------------
 * Tokens: separated by blanks, tabs or commas (Fortran list-directed input); '...' or "..." quote a string. */
typedef struct tok {
  const char *s; /* start (inside the quotes for a quoted string) */
  int len;
  int col; /* 1-based column of the token's first character */
  int quoted;
} tok;

static int tok_next(const char *s, int *pos, tok *t) {
  int i = *pos;
  while (s[i] == ' ' || s[i] == '\t' || s[i] == ',') i++;
  if (!s[i]) {
    *pos = i;
    return 0;
  }
  t->col = i + 1;
  t->quoted = 0;
  if (s[i] == '\'' || s[i] == '"') {
    char q = s[i];
    int j = i + 1;
    while (s[j] && s[j] != q) j++;
    t->s = s + i + 1;
    t->len = j - i - 1;
    t->quoted = 1;
    *pos = s[j] ? j + 1 : j;
    return 1;
  }
  t->s = s + i;
  while (s[i] && s[i] != ' ' && s[i] != '\t' && s[i] != ',') i++;
  t->len = i - (int)(t->s - s);
  *pos = i;
  return 1;
}

/* A Fortran real: strtod syntax, plus the D exponent ("1.0D+08"). Finite only. */
static int tok_double(const tok *t, double *v) {
  char buf[64];
  char *end;
  if (t->quoted || t->len <= 0 || t->len >= (int)sizeof buf) return 0;
  memcpy(buf, t->s, (size_t)t->len);
  buf[t->len] = '\0';
  for (int i = 0; i < t->len; i++)
    if (buf[i] == 'd' || buf[i] == 'D') buf[i] = 'E';
  for (int i = 0; i < t->len; i++) /* no hex floats, inf or nan */
    if (!(isdigit((unsigned char)buf[i]) || buf[i] == '.' || buf[i] == '+' || buf[i] == '-' || buf[i] == 'E' ||
          buf[i] == 'e'))
      return 0;
  errno = 0;
  *v = strtod(buf, &end);
  return end == buf + t->len && *end == '\0' && errno != ERANGE && isfinite(*v);
}

static int tok_int(const tok *t, int *v) {
  char buf[32];
  char *end;
  long x;
  if (t->quoted || t->len <= 0 || t->len >= (int)sizeof buf) return 0;
  memcpy(buf, t->s, (size_t)t->len);
  buf[t->len] = '\0';
  errno = 0;
  x = strtol(buf, &end, 10);
  if (end != buf + t->len || errno == ERANGE || x < -1000000000L || x > 1000000000L) return 0;
  *v = (int)x;
  return 1;
}

static int tok_is(const tok *t, const char *word) {
  size_t n = strlen(word);
  if ((size_t)t->len != n) return 0;
  for (size_t i = 0; i < n; i++)
    if (tolower((unsigned char)t->s[i]) != tolower((unsigned char)word[i])) return 0;
  return 1;
}

/* ---------------------------------------------------------------------------------------------
 * Reader state over one file. Value problems are recorded and counted (reading goes on, so that
 * several are reported at once); structural problems (end of file) stop the reader. */
typedef struct rd {
  ab_ctx *ctx;
  const char *file; /* name used in locations: owned by the model */
  text t;
  int cur; /* index of the next line */
  int nerr;
} rd;

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static void
rd_err(rd *r, int line_no, int col, const char *fmt, ...) {
  va_list ap;
  ab_srcloc loc;
  loc.file = r->file;
  loc.line = line_no;
  loc.col = col;
  va_start(ap, fmt);
  ab_err_vset(r->ctx, AB_E_INPUT, loc, __FILE__, __LINE__, __func__, fmt, ap);
  va_end(ap);
  r->nerr++;
}

static ab_srcloc rd_loc(const rd *r, int line_no, int col) {
  ab_srcloc l;
  l.file = r->file;
  l.line = line_no;
  l.col = col;
  return l;
}

/* Line number to quote at the end of the file. */
static int rd_eof_line(const rd *r) { return r->t.n > 0 ? r->t.lines[r->t.n - 1].no : 1; }

/* Characters left from the next line on (an upper bound on the number of values still to come). */
static int rest_chars(const rd *r) {
  long n = 0;
  for (int i = r->cur; i < r->t.n && n < 2000000000L; i++) n += (long)strlen(r->t.lines[i].s) + 1;
  return (int)(n > 2000000000L ? 2000000000L : n);
}

/* ReadCom: skip one line, whatever it holds. */
static ab_status rd_skip(rd *r, const char *what) {
  if (r->cur >= r->t.n) {
    rd_err(r, rd_eof_line(r), 0, "unexpected end of file, expected %s", what);
    return AB_E_INPUT;
  }
  r->cur++;
  return AB_OK;
}

/* ReadCom for a header line that must not be a row of numbers (a line missing above would shift a data row here,
 * where it would be skipped silently). */
static ab_status rd_skip_text(rd *r, const char *what) {
  tok t;
  double v;
  int pos = 0;
  if (r->cur < r->t.n && tok_next(r->t.lines[r->cur].s, &pos, &t) && tok_double(&t, &v)) {
    rd_err(r, r->t.lines[r->cur].no, t.col, "expected %s, found a number (\"%.*s\"): a line is missing above", what,
           t.len, t.s);
    return AB_E_INPUT;
  }
  return rd_skip(r, what);
}

/* Every label BModes v3.00 writes in a main input file (for the shifted-line check). */
static const char *const BMI_LABELS[] = {"Echo",
                                         "beam_type",
                                         "rot_rpm",
                                         "romg",
                                         "rpm_mult",
                                         "romg_mult",
                                         "radius",
                                         "hub_rad",
                                         "rroot",
                                         "precone",
                                         "btp",
                                         "bl_thp",
                                         "hub_conn",
                                         "modepr",
                                         "TabDelim",
                                         "mid_node_tw",
                                         "tip_mass",
                                         "cm_loc",
                                         "cm_axial",
                                         "ixx_tip",
                                         "iyy_tip",
                                         "izz_tip",
                                         "ixy_tip",
                                         "izx_tip",
                                         "iyz_tip",
                                         "id_mat",
                                         "sec_props_file",
                                         "sec_mass_mult",
                                         "flp_iner_mult",
                                         "lag_iner_mult",
                                         "flp_stff_mult",
                                         "edge_stff_mult",
                                         "tor_stff_mult",
                                         "axial_stff_mult",
                                         "cg_offst_mult",
                                         "sc_offst_mult",
                                         "tc_offst_mult",
                                         "cg_lag_mult",
                                         "sc_lag_mult",
                                         "tc_lag_mult",
                                         "nselt"};

/* One input of the main file: its names (first = the one we quote; '|' separates aliases). */
static int names_has(const char *names, const tok *t) {
  const char *p = names;
  while (*p) {
    const char *e = strchr(p, '|');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    if ((size_t)t->len == n) {
      size_t i = 0;
      while (i < n && tolower((unsigned char)p[i]) == tolower((unsigned char)t->s[i])) i++;
      if (i == n) return 1;
    }
    if (!e) break;
    p = e + 1;
  }
  return 0;
}

static int name_len(const char *names) {
  const char *e = strchr(names, '|');
  return e ? (int)(e - names) : (int)strlen(names);
}

/* ReadVar: the next line must carry a value as its first token. Returns AB_E_INPUT (error recorded) at the end of
 * the file and when the line's label names another input (the file is shifted); *ok = 0 (error recorded) when the
 * line is blank. */
static ab_status rd_value(rd *r, const char *names, const char *desc, const line **ln, tok *value, int *ok) {
  tok label;
  int pos = 0;
  *ok = 0;
  if (r->cur >= r->t.n) {
    rd_err(r, rd_eof_line(r), 0, "unexpected end of file, expected %.*s (%s)", name_len(names), names, desc);
    return AB_E_INPUT;
  }
  *ln = &r->t.lines[r->cur++];
  if (!tok_next((*ln)->s, &pos, value)) {
    rd_err(r, (*ln)->no, 0, "missing value for %.*s (%s)", name_len(names), names, desc);
    return AB_OK;
  }
  if (tok_next((*ln)->s, &pos, &label)) {
    if (label.len > 1 && label.s[label.len - 1] == ':') label.len--;
    if (!names_has(names, &label)) {
      for (size_t i = 0; i < sizeof BMI_LABELS / sizeof BMI_LABELS[0]; i++) {
        if (tok_is(&label, BMI_LABELS[i])) {
          rd_err(r, (*ln)->no, label.col,
                 "expected %.*s (%s) on this line, found the line of %.*s: a line is missing or repeated above",
                 name_len(names), names, desc, label.len, label.s);
          return AB_E_INPUT; /* every line below is shifted too: stop here rather than report each */
        }
      }
    }
  }
  *ok = 1;
  return AB_OK;
}

static ab_status rd_double(rd *r, const char *names, const char *unit, const char *desc, double *v, int *line_no) {
  const line *ln = NULL;
  tok t;
  int ok;
  ab_status st = rd_value(r, names, desc, &ln, &t, &ok);
  *v = 0.0;
  if (ln && line_no) *line_no = ln->no;
  if (st != AB_OK || !ok) return st;
  if (!tok_double(&t, v))
    rd_err(r, ln->no, t.col, "%.*s must be a number [%s], got \"%.*s\"", name_len(names), names, unit, t.len, t.s);
  return AB_OK;
}

/* *valid = 1 when an integer was read (else an error is already recorded). */
static ab_status rd_int(rd *r, const char *names, const char *desc, int *v, int *valid, int *line_no, int *col) {
  const line *ln = NULL;
  tok t;
  int ok;
  ab_status st = rd_value(r, names, desc, &ln, &t, &ok);
  *v = 0;
  *valid = 0;
  if (ln && line_no) *line_no = ln->no;
  if (col) *col = 1;
  if (st != AB_OK || !ok) return st;
  if (col) *col = t.col;
  if (!tok_int(&t, v))
    rd_err(r, ln->no, t.col, "%.*s must be an integer (%s), got \"%.*s\"", name_len(names), names, desc, t.len, t.s);
  else
    *valid = 1;
  return AB_OK;
}

/* Fortran logical: t, f, true, false, .true., .false. (any case). */
static ab_status rd_bool(rd *r, const char *names, const char *desc) {
  const line *ln = NULL;
  tok t;
  int ok;
  ab_status st = rd_value(r, names, desc, &ln, &t, &ok);
  if (st != AB_OK || !ok) return st;
  if (!(tok_is(&t, "t") || tok_is(&t, "f") || tok_is(&t, "true") || tok_is(&t, "false") || tok_is(&t, ".true.") ||
        tok_is(&t, ".false.")))
    rd_err(r, ln->no, t.col, "%.*s must be true or false (%s), got \"%.*s\"", name_len(names), names, desc, t.len, t.s);
  return AB_OK;
}

/* ---------------------------------------------------------------------------------------------
 * The raw contents of a .bmi (BModes units and signs). */
enum {
  M_SEC_MASS = 0,
  M_FLP_INER,
  M_LAG_INER,
  M_FLP_STFF,
  M_EDGE_STFF,
  M_TOR_STFF,
  M_AXIAL_STFF,
  M_CG_OFFST,
  M_SC_OFFST,
  M_TC_OFFST,
  N_MULT
};

static const struct {
  const char *names;
  const char *desc;
  int positive; /* 1: must be > 0, 2: must be >= 0, 0: any finite value */
} MULTS[N_MULT] = {
    {"sec_mass_mult", "mass density multiplier", 1},
    {"flp_iner_mult", "flap inertia multiplier", 2},
    {"lag_iner_mult", "lag inertia multiplier", 2},
    {"flp_stff_mult", "flap bending stiffness multiplier", 1},
    {"edge_stff_mult", "edge bending stiffness multiplier", 1},
    {"tor_stff_mult", "torsion stiffness multiplier", 1},
    {"axial_stff_mult", "axial stiffness multiplier", 1},
    {"cg_offst_mult|cg_lag_mult", "cg offset multiplier", 0},
    {"sc_offst_mult|sc_lag_mult", "shear centre offset multiplier", 0},
    {"tc_offst_mult|tc_lag_mult", "tension centre offset multiplier", 0},
};

typedef struct bmi {
  char *title;
  int beam_type, hub_conn, id_mat, nselt, modepr;
  double rot_rpm, rpm_mult, radius, hub_rad, precone, bl_thp;
  double tip_mass, cm_loc, cm_axial, ixx, iyy, izz, ixy, izx, iyz;
  double mult[N_MULT];
  char *sec_file; /* as written in the .bmi */
  double *el_loc; /* nselt + 1 */
  int l_rpm, l_radius, l_hub, l_conn, l_tip, l_sec, c_sec, l_el;
} bmi;

/* Section file columns, in BModes order. check: 1 > 0, 2 >= 0, 0 any. */
enum {
  S_LOC = 0,
  S_STR_TW,
  S_TW_INER,
  S_MASS,
  S_FLP_INER,
  S_EDGE_INER,
  S_FLP_STFF,
  S_EDGE_STFF,
  S_TOR_STFF,
  S_AXIAL_STFF,
  S_CG,
  S_SC,
  S_TC,
  N_SEC
};
static const struct {
  const char *name;
  const char *unit;
  int check;
} SEC_COLS[N_SEC] = {
    {"sec_loc", "-", 0},      {"str_tw", "deg", 0},     {"tw_iner", "deg", 0},    {"mass_den", "kg/m", 1},
    {"flp_iner", "kg m", 2},  {"edge_iner", "kg m", 2}, {"flp_stff", "N m^2", 1}, {"edge_stff", "N m^2", 1},
    {"tor_stff", "N m^2", 1}, {"axial_stff", "N", 1},   {"cg_offst", "m", 0},     {"sc_offst", "m", 0},
    {"tc_offst", "m", 0},
};

typedef struct secs {
  int n;
  double *v;     /* n x N_SEC, row-major */
  int *row_line; /* n */
  int *edge_col; /* n: column of each row's edge_stff value (0 if missing) */
  int hdr_line;  /* line of the column titles */
  int hdr_col[N_SEC];
} secs;

static void check_range(rd *r, int line_no, int col, const char *name, const char *unit, int kind, double v,
                        const tok *t) {
  if (kind == 1 && !(v > 0.0))
    rd_err(r, line_no, col, "%s must be > 0 [%s], got \"%.*s\"", name, unit, t->len, t->s);
  else if (kind == 2 && !(v >= 0.0))
    rd_err(r, line_no, col, "%s must be >= 0 [%s], got \"%.*s\"", name, unit, t->len, t->s);
}

/* A scalar with a range check. */
static ab_status rd_checked(rd *r, const char *names, const char *unit, const char *desc, int kind, double *v,
                            int *line_no) {
  int e0 = r->nerr, ln = 0;
  ab_status st = rd_double(r, names, unit, desc, v, &ln);
  if (line_no) *line_no = ln;
  if (st == AB_OK && r->nerr == e0 && kind) {
    /* re-tokenise for the quote */
    const char *s = r->t.lines[r->cur - 1].s;
    int pos = 0;
    tok t;
    char nm[64];
    snprintf(nm, sizeof nm, "%.*s", name_len(names), names);
    if (tok_next(s, &pos, &t)) check_range(r, ln, t.col, nm, unit, kind, *v, &t);
  }
  return st;
}

static ab_status parse_main(rd *r, bmi *b) {
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  int col = 0, ln = 0, ok = 0;
  /* header and title */
  AB_TRY(rd_skip(r, "the BModes header line"));
  if (r->cur >= r->t.n) {
    rd_err(r, rd_eof_line(r), 0, "unexpected end of file, expected the title line");
    st = AB_E_INPUT;
    goto cleanup;
  }
  {
    const char *s = r->t.lines[r->cur++].s;
    size_t n;
    while (*s == ' ' || *s == '\t') s++;
    n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t')) n--;
    AB_ALLOC(b->title, n + 1);
    memcpy(b->title, s, n);
  }
  /* general parameters */
  AB_TRY(rd_skip(r, "a blank line"));
  AB_TRY(rd_skip(r, "the general-parameters comment line"));
  AB_TRY(rd_bool(r, "Echo", "echo the input file"));
  AB_TRY(rd_int(r, "beam_type", "1: blade, 2: tower", &b->beam_type, &ok, &ln, &col));
  if (ok && b->beam_type == 2)
    rd_err(r, ln, col, "beam_type 2 (tower) is not supported: aeroblade models rotor blades, expected 1 (blade)");
  else if (ok && b->beam_type != 1)
    rd_err(r, ln, col, "beam_type must be 1 (blade), got %d", b->beam_type);
  AB_TRY(rd_checked(r, "rot_rpm|romg", "rpm", "rotor speed", 2, &b->rot_rpm, &b->l_rpm));
  AB_TRY(rd_checked(r, "rpm_mult|romg_mult", "-", "rotor speed multiplicative factor", 2, &b->rpm_mult, NULL));
  AB_TRY(rd_checked(r, "radius", "m", "rotor tip radius along the coned blade axis", 1, &b->radius, &b->l_radius));
  AB_TRY(rd_checked(r, "hub_rad|rroot", "m", "hub radius along the coned blade axis", 2, &b->hub_rad, &b->l_hub));
  if (b->radius > 0.0 && b->hub_rad >= b->radius)
    rd_err(r, b->l_hub, 1, "hub_rad must be smaller than radius (%.15g m), got %.15g m", b->radius, b->hub_rad);
  AB_TRY(rd_double(r, "precone|btp", "deg", "built-in precone angle", &b->precone, NULL));
  AB_TRY(rd_double(r, "bl_thp", "deg", "blade pitch setting", &b->bl_thp, NULL));
  AB_TRY(rd_int(r, "hub_conn", "hub-to-blade boundary condition", &b->hub_conn, &ok, &b->l_conn, &col));
  if (ok && (b->hub_conn == 2 || b->hub_conn == 3))
    rd_err(r, b->l_conn, col,
           "hub_conn %d (%s) is not supported, expected 1 (cantilevered: the blade is clamped at hub_rad)", b->hub_conn,
           b->hub_conn == 2 ? "free-free" : "axial and torsion constraints only");
  else if (ok && b->hub_conn != 1)
    rd_err(r, b->l_conn, col, "hub_conn must be 1 (cantilevered), got %d", b->hub_conn);
  AB_TRY(rd_int(r, "modepr", "number of modes to be printed", &b->modepr, &ok, &ln, &col));
  if (ok && b->modepr < 1) rd_err(r, ln, col, "modepr must be a positive integer, got %d", b->modepr);
  AB_TRY(rd_bool(r, "TabDelim", "tab-delimited output tables"));
  AB_TRY(rd_bool(r, "mid_node_tw", "output twist at mid-nodes"));
  /* tip mass */
  AB_TRY(rd_skip(r, "a blank line"));
  AB_TRY(rd_skip(r, "the tip-mass comment line"));
  AB_TRY(rd_checked(r, "tip_mass", "kg", "blade-tip mass", 2, &b->tip_mass, &b->l_tip));
  AB_TRY(rd_double(r, "cm_loc", "m", "tip-mass c.m. offset along the tip-section y axis", &b->cm_loc, NULL));
  AB_TRY(rd_double(r, "cm_axial", "m", "tip-mass c.m. axial offset", &b->cm_axial, &ln));
  if (b->cm_axial != 0.0)
    rd_err(r, ln, 1,
           "cm_axial = %.15g m is not supported for a blade (aeroblade has no rigid tip extension), expected 0",
           b->cm_axial);
  AB_TRY(rd_checked(r, "ixx_tip", "kg m^2", "tip-mass lag inertia", 2, &b->ixx, NULL));
  AB_TRY(rd_checked(r, "iyy_tip", "kg m^2", "tip-mass flap inertia", 2, &b->iyy, NULL));
  AB_TRY(rd_checked(r, "izz_tip", "kg m^2", "tip-mass torsion inertia", 2, &b->izz, NULL));
  {
    double *prod[3] = {&b->ixy, &b->izx, &b->iyz};
    const char *nm[3] = {"ixy_tip", "izx_tip", "iyz_tip"};
    for (int k = 0; k < 3; k++) {
      int e0 = r->nerr;
      AB_TRY(rd_double(r, nm[k], "kg m^2", "tip-mass product of inertia", prod[k], &ln));
      if (r->nerr == e0 && *prod[k] != 0.0)
        rd_err(r, ln, 1, "%s = %.15g kg m^2: tip-mass products of inertia are not supported, expected 0", nm[k],
               *prod[k]);
    }
  }
  /* distributed properties */
  AB_TRY(rd_skip(r, "a blank line"));
  AB_TRY(rd_skip(r, "the distributed-property comment line"));
  AB_TRY(rd_int(r, "id_mat", "material type", &b->id_mat, &ok, &ln, &col));
  if (ok && b->id_mat != 1) rd_err(r, ln, col, "id_mat must be 1 (isotropic), got %d", b->id_mat);
  {
    const line *l = NULL;
    tok t;
    AB_TRY(rd_value(r, "sec_props_file", "name of the section-properties file", &l, &t, &ok));
    b->l_sec = l->no;
    b->c_sec = ok ? t.col : 1;
    if (ok) {
      AB_ALLOC(b->sec_file, (size_t)t.len + 1);
      memcpy(b->sec_file, t.s, (size_t)t.len);
      if (t.len == 0) rd_err(r, l->no, t.col, "sec_props_file is empty, expected a file name");
    }
  }
  AB_TRY(rd_skip(r, "a blank line"));
  AB_TRY(rd_skip(r, "the property-scaling comment line"));
  for (int k = 0; k < N_MULT; k++)
    AB_TRY(rd_checked(r, MULTS[k].names, "-", MULTS[k].desc, MULTS[k].positive, &b->mult[k], NULL));
  /* finite elements */
  AB_TRY(rd_skip(r, "a blank line"));
  AB_TRY(rd_skip(r, "the finite-element comment line"));
  AB_TRY(rd_int(r, "nselt", "number of blade elements", &b->nselt, &ok, &ln, &col));
  if (!ok || b->nselt < 1) {
    if (ok) rd_err(r, ln, col, "nselt must be >= 1, got %d", b->nselt);
    goto cleanup; /* cannot read el_loc without a count */
  }
  AB_TRY(rd_skip(r, "the el_loc comment line"));
  if (b->nselt + 1 > rest_chars(r)) { /* each value takes at least one character and a separator */
    rd_err(r, ln, col, "nselt = %d but the file holds fewer than nselt + 1 = %d el_loc values", b->nselt, b->nselt + 1);
    goto cleanup;
  }
  AB_ALLOC(b->el_loc, b->nselt + 1);
  {
    /* ReadAry: nselt + 1 values, continued on further lines if needed (list-directed input). A count
     * mismatch is reported on the (last) line that holds the values. */
    int need = b->nselt + 1, got = 0, last_line = 0, prev_ok = 0;
    double prev = 0.0, probe = 0.0;
    while (got < need) {
      const line *l;
      int pos = 0;
      tok t;
      if (r->cur >= r->t.n) {
        rd_err(r, last_line ? last_line : rd_eof_line(r), 0, "el_loc has %d values, expected nselt + 1 = %d", got,
               need);
        goto cleanup;
      }
      l = &r->t.lines[r->cur];
      if (!tok_next(l->s, &pos, &t) || (got > 0 && !tok_double(&t, &probe))) {
        if (got == 0)
          rd_err(r, l->no, 0, "missing values for el_loc (nselt + 1 = %d element boundaries over the flexible length)",
                 need);
        else
          rd_err(r, last_line, 0, "el_loc has %d values, expected nselt + 1 = %d", got, need);
        goto cleanup;
      }
      r->cur++;
      last_line = l->no;
      if (!b->l_el) b->l_el = l->no;
      {
        int count = 0;
        pos = 0;
        while (tok_next(l->s, &pos, &t)) count++;
        if (got + count > need) {
          rd_err(r, l->no, 0, "el_loc has %d values, expected nselt + 1 = %d", got + count, need);
          goto cleanup;
        }
      }
      pos = 0;
      while (tok_next(l->s, &pos, &t)) {
        double v;
        if (!tok_double(&t, &v)) {
          rd_err(r, l->no, t.col, "el_loc must be a number [-], got \"%.*s\"", t.len, t.s);
          goto cleanup;
        }
        if (got == 0 && v != 0.0)
          rd_err(r, l->no, t.col, "el_loc must start at 0 (the hub radius), got \"%.*s\"", t.len, t.s);
        if (got > 0 && prev_ok && !(v > prev))
          rd_err(r, l->no, t.col, "el_loc must increase strictly, got \"%.*s\" after %.15g", t.len, t.s, prev);
        if (got == need - 1 && v != 1.0)
          rd_err(r, l->no, t.col, "el_loc must end at 1 (the tip), got \"%.*s\"", t.len, t.s);
        b->el_loc[got++] = v;
        prev = v;
        prev_ok = 1;
      }
    }
  }
cleanup:
  return st;
}

/* ---------------------------------------------------------------------------------------------
 * The section-properties file. */
static ab_status parse_secs(rd *r, secs *s) {
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  int ln = 0, col = 0, ok = 0;
  AB_TRY(rd_skip(r, "the section-properties header line"));
  AB_TRY(rd_int(r, "n_secs", "number of blade sections", &s->n, &ok, &ln, &col));
  if (!ok || s->n < 2) {
    if (ok) rd_err(r, ln, col, "n_secs must be >= 2, got %d", s->n);
    goto cleanup;
  }
  AB_TRY(rd_skip(r, "a blank line"));
  if (r->cur < r->t.n) { /* column titles: remember where each one is (for the column locations) */
    const line *l = &r->t.lines[r->cur];
    int pos = 0, k = 0;
    tok t;
    s->hdr_line = l->no;
    while (k < N_SEC && tok_next(l->s, &pos, &t)) s->hdr_col[k++] = t.col;
  }
  AB_TRY(rd_skip_text(r, "the column-titles line (sec_loc str_tw ... tc_offst)"));
  AB_TRY(rd_skip_text(r, "the column-units line"));
  if (s->n > r->t.n - r->cur) {
    rd_err(r, ln, col, "n_secs = %d but the file has only %d lines after the column titles", s->n, r->t.n - r->cur);
    goto cleanup;
  }
  AB_ALLOC(s->v, (size_t)s->n * N_SEC);
  AB_ALLOC(s->row_line, s->n);
  AB_ALLOC(s->edge_col, s->n);
  for (int i = 0; i < s->n; i++) {
    const line *l;
    int pos = 0, k = 0;
    tok t;
    double *row = s->v + (size_t)i * N_SEC;
    if (r->cur >= r->t.n) {
      rd_err(r, rd_eof_line(r), 0, "n_secs = %d but the file ends after %d section rows", s->n, i);
      goto cleanup;
    }
    l = &r->t.lines[r->cur++];
    s->row_line[i] = l->no;
    if (!tok_next(l->s, &pos, &t) || !tok_double(&t, &row[0])) {
      rd_err(r, l->no, 0, "n_secs = %d but only %d section rows found (expected a row of %d numbers here)", s->n, i,
             N_SEC);
      goto cleanup;
    }
    do {
      if (k >= N_SEC) {
        rd_err(r, l->no, t.col, "section row has more than %d values (sec_loc ... tc_offst), got \"%.*s\"", N_SEC,
               t.len, t.s);
        break;
      }
      if (k == S_EDGE_STFF) s->edge_col[i] = t.col;
      if (!tok_double(&t, &row[k])) {
        rd_err(r, l->no, t.col, "%s must be a number [%s], got \"%.*s\"", SEC_COLS[k].name, SEC_COLS[k].unit, t.len,
               t.s);
      } else {
        check_range(r, l->no, t.col, SEC_COLS[k].name, SEC_COLS[k].unit, SEC_COLS[k].check, row[k], &t);
        if (k == S_LOC) {
          if (i == 0 && row[0] != 0.0)
            rd_err(r, l->no, t.col, "sec_loc of the first section must be 0 (the hub radius), got \"%.*s\"", t.len,
                   t.s);
          if (i > 0 && !(row[0] > s->v[(size_t)(i - 1) * N_SEC]))
            rd_err(r, l->no, t.col, "sec_loc must increase strictly, got \"%.*s\" after %.15g", t.len, t.s,
                   s->v[(size_t)(i - 1) * N_SEC]);
          if (i == s->n - 1 && row[0] != 1.0)
            rd_err(r, l->no, t.col, "sec_loc of the last section must be 1 (the tip), got \"%.*s\"", t.len, t.s);
        }
      }
      k++;
    } while (tok_next(l->s, &pos, &t));
    if (k < N_SEC)
      rd_err(r, l->no, (int)strlen(l->s) + 1, "section row has %d values, expected %d (sec_loc ... tc_offst)", k,
             N_SEC);
  }
cleanup:
  return st;
}

/* ---------------------------------------------------------------------------------------------
 * Model assembly. */

/* r = hub_rad + s (radius - hub_rad); exact at both ends; snapped to 15 significant digits (the input's decimals
 * carry no more), so that the binary noise of the product (31.500104999999998 for 31.500105) never reaches a
 * converted model, whose shortest decimals then read back to the same radii. */
static double station_r(double hub, double radius, double s) {
  if (s == 1.0) return radius;
  char buf[32];
  snprintf(buf, sizeof buf, "%.15g", hub + s * (radius - hub));
  return strtod(buf, NULL);
}

/* Directory of a path ("." when it has none) and a file named relative to it. */
static char *dir_of(ab_ctx *ctx, const char *path) {
  const char *slash = strrchr(path, '/');
  char *d;
  size_t n;
  if (!slash) return ab_strdup(ctx, ".");
  n = slash == path ? 1 : (size_t)(slash - path);
  d = ab_malloc(ctx, n + 1);
  if (!d) return NULL;
  memcpy(d, path, n);
  d[n] = '\0';
  return d;
}

static char *relative_to(ab_ctx *ctx, const char *base_path, const char *name) {
  const char *slash = strrchr(base_path, '/');
  size_t nd, nn = strlen(name);
  char *p;
  if (name[0] == '/' || !slash) return ab_strdup(ctx, name);
  nd = (size_t)(slash - base_path) + 1;
  p = ab_malloc(ctx, nd + nn + 1);
  if (!p) return NULL;
  memcpy(p, base_path, nd);
  memcpy(p + nd, name, nn + 1);
  return p;
}

static void model_defaults(ab_input_model *m) {
  /* the YAML reader's defaults (docs/input-format.md) for everything a .bmi does not say */
  m->structure.stiffness_factor = 1.0;
  m->structure.f_flap = m->structure.f_lag = m->structure.f_torsion = m->structure.f_axial = 1.0;
  m->structure.f_mass = m->structure.f_damping = 1.0;
  m->structure.damping.model = AB_INPUT_DAMPING_NONE;
  m->aero.present = 0;
  m->aero.stations = 20;
  m->aero.tip_loss_B = 1.0;
  m->aero.harmonics = 4;
  m->aero.polynomials = 4;
  m->operating.density = 1.225;
  m->operating.sound_speed = 340.3;
  m->simulation.dpsi = 2.0 * AB_DEG;
  m->simulation.revs = 20;
}

static ab_status build_sections(ab_ctx *ctx, const bmi *b, const secs *s, rd *sr, ab_input_sections *out) {
  ab_status st = AB_OK;
  static const int cols[] = {AB_INPUT_COL_R,         AB_INPUT_COL_MASS,      AB_INPUT_COL_EI_FLAP,
                             AB_INPUT_COL_EI_LAG,    AB_INPUT_COL_GJ,        AB_INPUT_COL_EA,
                             AB_INPUT_COL_I_FLAP,    AB_INPUT_COL_I_LAG,     AB_INPUT_COL_TWIST,
                             AB_INPUT_COL_CG_OFFSET, AB_INPUT_COL_TC_OFFSET, AB_INPUT_COL_SC_OFFSET};
  /* BModes column each of ours comes from (for the column locations) */
  static const int from[] = {S_LOC,      S_MASS,      S_FLP_STFF, S_EDGE_STFF, S_TOR_STFF, S_AXIAL_STFF,
                             S_FLP_INER, S_EDGE_INER, S_STR_TW,   S_CG,        S_TC,       S_SC};
  const int ncols = (int)(sizeof cols / sizeof cols[0]);
  int n = s->n, inertia_twist = 0;
  for (int i = 0; i < n; i++)
    if (s->v[(size_t)i * N_SEC + S_TW_INER] != s->v[(size_t)i * N_SEC + S_STR_TW]) inertia_twist = 1;
  out->n = n;
  for (int c = 0; c < ncols; c++) {
    AB_ALLOC(out->col[cols[c]], n);
    out->col_loc[cols[c]] = rd_loc(sr, s->hdr_line, s->hdr_col[from[c]]);
  }
  if (inertia_twist) {
    AB_ALLOC(out->col[AB_INPUT_COL_INERTIA_TWIST], n);
    out->col_loc[AB_INPUT_COL_INERTIA_TWIST] = rd_loc(sr, s->hdr_line, s->hdr_col[S_TW_INER]);
  }
  AB_ALLOC(out->row_loc, n);
  for (int i = 0; i < n; i++) {
    const double *v = s->v + (size_t)i * N_SEC;
    const double *mu = b->mult;
    out->row_loc[i] = rd_loc(sr, s->row_line[i], 1);
    out->col[AB_INPUT_COL_R][i] = station_r(b->hub_rad, b->radius, v[S_LOC]);
    out->col[AB_INPUT_COL_MASS][i] = mu[M_SEC_MASS] * v[S_MASS];
    out->col[AB_INPUT_COL_EI_FLAP][i] = mu[M_FLP_STFF] * v[S_FLP_STFF];
    out->col[AB_INPUT_COL_EI_LAG][i] = mu[M_EDGE_STFF] * v[S_EDGE_STFF];
    out->col[AB_INPUT_COL_GJ][i] = mu[M_TOR_STFF] * v[S_TOR_STFF];
    out->col[AB_INPUT_COL_EA][i] = mu[M_AXIAL_STFF] * v[S_AXIAL_STFF];
    /* BModes scales the inertias by their own multipliers only (sec_mass_mult cancels in its k_m^2 = I/m) */
    out->col[AB_INPUT_COL_I_FLAP][i] = mu[M_FLP_INER] * v[S_FLP_INER];
    out->col[AB_INPUT_COL_I_LAG][i] = mu[M_LAG_INER] * v[S_EDGE_INER];
    /* wind-turbine signs -> rotorcraft frame (BModes.f90, id_form = 1) */
    out->col[AB_INPUT_COL_TWIST][i] = -v[S_STR_TW] * AB_DEG;
    out->col[AB_INPUT_COL_CG_OFFSET][i] = -mu[M_CG_OFFST] * v[S_CG];
    out->col[AB_INPUT_COL_TC_OFFSET][i] = -mu[M_TC_OFFST] * v[S_TC];
    out->col[AB_INPUT_COL_SC_OFFSET][i] = -mu[M_SC_OFFST] * v[S_SC];
    if (inertia_twist) out->col[AB_INPUT_COL_INERTIA_TWIST][i] = -v[S_TW_INER] * AB_DEG;
    { /* BModes's edge_stff is the whole chordwise bending stiffness about its beam axis: its strain energy is
         EA u'^2 - 2 EA e_A u' kc + edge_stff kc^2 (Struct.f90: ek(i4,j4) += hshs*ceicss with ceicss = eiz cos^2 +
         eiy sin^2, ek(i,j4) -= huphs*eac*ea*cos; e_A = tc_offst - sc_offst, BModes.f90). Ours is
         EA (u' - e_A kc)^2 + EI_lag kc^2 (beam/flt.c, timoshenko.c: EI about the tension centre), so the same
         energy needs EI_lag = edge_stff - EA e_A^2 (docs/bmodes.md). */
      double eA = out->col[AB_INPUT_COL_TC_OFFSET][i] - out->col[AB_INPUT_COL_SC_OFFSET][i];
      double EAe2 = out->col[AB_INPUT_COL_EA][i] * eA * eA, EIb = out->col[AB_INPUT_COL_EI_LAG][i];
      if (EAe2 > 0 && !(EIb - EAe2 > 0))
        rd_err(sr, s->row_line[i], s->edge_col[i],
               "edge_stff %g N m^2 (x edge_stff_mult) must exceed axial_stff (tc_offst - sc_offst)^2 = %g N m^2: "
               "BModes's edge stiffness is about the beam axis and includes the tension-centre offset term",
               EIb, EAe2);
      out->col[AB_INPUT_COL_EI_LAG][i] = EIb - EAe2;
    }
  }
  if (sr->nerr > 0) st = AB_E_INPUT;
cleanup:
  return st;
}

ab_status ab_input_bmodes_read(ab_ctx *ctx, const char *path, ab_input_model **model) {
  ab_status st = AB_OK;
  ab_input_model *m = NULL;
  rd r, sr;
  bmi b;
  secs s;
  memset(&r, 0, sizeof r);
  memset(&sr, 0, sizeof sr);
  memset(&b, 0, sizeof b);
  memset(&s, 0, sizeof s);
  if (!model || !path) return AB_ERR(ctx, AB_E_USAGE, "ab_input_bmodes_read: path and model must not be NULL");
  *model = NULL;
  AB_ALLOC(m, 1);
  m->format = "bmi";
  model_defaults(m);
  m->path = ab_strdup(ctx, path);
  m->dir = m->path ? dir_of(ctx, path) : NULL;
  if (!m->path || !m->dir) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  r.ctx = ctx;
  r.file = m->path;
  AB_TRY(text_read(ctx, path, AB_SRCLOC_NONE, "BModes input file", &r.t));
  st = parse_main(&r, &b);
  if (st == AB_E_NOMEM) goto cleanup;
  if (b.sec_file && b.sec_file[0]) {
    ab_status st2;
    m->sections.path = relative_to(ctx, path, b.sec_file);
    if (!m->sections.path) {
      st = AB_E_NOMEM;
      goto cleanup;
    }
    sr.ctx = ctx;
    sr.file = m->sections.path;
    st2 = text_read(ctx, m->sections.path, rd_loc(&r, b.l_sec, b.c_sec), "section-properties file", &sr.t);
    if (st2 == AB_OK) st2 = parse_secs(&sr, &s);
    if (st2 == AB_E_NOMEM || st2 == AB_E_IO) {
      st = st2;
      goto cleanup;
    }
    if (st == AB_OK) st = st2;
  }
  if (st != AB_OK || r.nerr + sr.nerr > 0 || !b.sec_file || !b.sec_file[0] || s.n < 2 || b.nselt < 1) {
    if (st == AB_OK && r.nerr + sr.nerr == 0) /* nothing recorded yet (cannot happen; keep the contract) */
      AB_ERR_AT(ctx, AB_E_INPUT, rd_loc(&r, b.l_sec, 0), "incomplete BModes input");
    st = AB_E_INPUT;
    goto cleanup;
  }

  /* ---- the model (SI, radians, rotorcraft frame) */
  m->name = ab_strdup(ctx, b.title);
  if (!m->name) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  m->rotor.blades = 1; /* a .bmi describes one blade; BModes has no blade count */
  m->rotor.radius = b.radius;
  m->rotor.omega = b.rot_rpm * b.rpm_mult * AB_RPM;
  m->modes_print = b.modepr;             /* BModes prints modepr modes: the modal commands' default count */
  m->rotor.precone = b.precone * AB_DEG; /* positive toward the thrust (downwind) side in both codes */
  m->rotor.loc = rd_loc(&r, b.l_radius, 1);
  m->rotor.omega_loc = rd_loc(&r, b.l_rpm, 1);
  m->root.type = AB_INPUT_ROOT_CLAMPED; /* hub_conn = 1: cantilevered */
  m->root.offset = b.hub_rad;
  m->root.loc = rd_loc(&r, b.l_conn, 1);
  m->pitch = -b.bl_thp * AB_DEG; /* toward feather -> nose-down */
  m->n_elements = 0;
  m->n_nodes = b.nselt + 1;
  AB_ALLOC(m->nodes, m->n_nodes);
  for (int i = 0; i < m->n_nodes; i++) m->nodes[i] = station_r(b.hub_rad, b.radius, b.el_loc[i]);
  m->mesh_loc = rd_loc(&r, b.l_el, 1);
  AB_TRY(build_sections(ctx, &b, &s, &sr, &m->sections));
  m->sections.loc = rd_loc(&r, b.l_sec, b.c_sec);
  if (b.tip_mass != 0.0 || b.ixx != 0.0 || b.iyy != 0.0 || b.izz != 0.0) {
    ab_input_point_mass *p;
    AB_ALLOC(m->point_masses, 1);
    m->n_point_masses = 1;
    p = &m->point_masses[0];
    p->r = b.radius;
    p->mass = b.tip_mass;
    p->cg_offset = -b.cm_loc; /* tip-section y axis points to the trailing edge */
    /* about the tip mass's own centre: BModes adds m cm_loc^2 itself (BldVib.f90), as beam/ does */
    p->I_flap = b.iyy;    /* rotation about the tip-section y (chordwise) axis */
    p->I_lag = b.ixx;     /* about the tip-section x (flapwise) axis */
    p->I_torsion = b.izz; /* about the tip-section z (spanwise) axis */
    p->loc = rd_loc(&r, b.l_tip, 1);
  }
  *model = m;
  m = NULL;
cleanup:
  ab_input_model_destroy(&m);
  text_clear(&r.t);
  text_clear(&sr.t);
  ab_free(b.title);
  ab_free(b.sec_file);
  ab_free(b.el_loc);
  ab_free(s.v);
  ab_free(s.row_line);
  ab_free(s.edge_col);
  return st;
}
