/* Airfoil coefficients: function table over two implementations (C81 table, analytic seed 004
 * eqs 23-25), spanwise blending, the airfoil set of a model, lift-curve slope.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aero/ab_aero.h"

/* ---- function table ------------------------------------------------------------------------------ */
typedef struct airfoil_ops {
  void (*eval)(const ab_aero_airfoil *af, double alpha, double mach, ab_aero_lookup *hint, ab_aero_coeffs *out);
  const char *kind;
} airfoil_ops;

struct ab_aero_airfoil {
  const airfoil_ops *ops;
  char name[64];
  const ab_input_c81 *table; /* C81 */
  int same_grid;             /* C81: CD and CM share CL's alpha and Mach grids (one bracket for all three) */
  ab_aero_linear lin;        /* analytic */
};

/* Wrap to [-pi, pi). */
static double wrap_pi(double a) {
  double w = fmod(a + AB_PI, 2.0 * AB_PI);
  if (w < 0.0) w += 2.0 * AB_PI;
  return w - AB_PI;
}

/* Interval i (0 <= i <= n-2) with x[i] <= v <= x[i+1], starting from the cached *i. v must lie in
 * [x[0], x[n-1]] and n >= 2. */
static int bracket(const double *x, int n, double v, int i) {
  if (i < 0 || i > n - 2) i = 0;
  if (v >= x[i] && v <= x[i + 1]) return i;
  if (i + 2 <= n - 1 && v >= x[i + 1] && v <= x[i + 2]) return i + 1;
  if (i >= 1 && v >= x[i - 1] && v <= x[i]) return i - 1;
  int lo = 0, hi = n - 1; /* bisection: x[lo] <= v <= x[hi] */
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (v < x[mid])
      hi = mid;
    else
      lo = mid;
  }
  return lo;
}

/* Position of v on grid x: index and fraction t in [0, 1]; held at the edges (sets *clamped). */
static void locate(const double *x, int n, double v, int *idx, double *t, int *clamped) {
  if (n == 1) {
    *idx = 0;
    *t = 0.0;
    if (v != x[0]) *clamped = 1;
    return;
  }
  if (v <= x[0]) {
    if (v < x[0]) *clamped = 1;
    *idx = 0;
    *t = 0.0;
    return;
  }
  if (v >= x[n - 1]) {
    if (v > x[n - 1]) *clamped = 1;
    *idx = n - 2;
    *t = 1.0;
    return;
  }
  int i = bracket(x, n, v, *idx);
  *idx = i;
  *t = (v - x[i]) / (x[i + 1] - x[i]);
}

/* Cell (i, j) and fractions of (alpha, mach) on a block's grid; alpha wrapped when outside it. */
static void block_locate(const ab_input_c81_block *b, double alpha, double mach, int *ia, int *im, double *ta,
                         double *tm, int *clamped) {
  double a = alpha;
  if (a < b->alpha[0] || a > b->alpha[b->n_alpha - 1]) a = wrap_pi(a);
  locate(b->alpha, b->n_alpha, a, ia, ta, clamped);
  locate(b->mach, b->n_mach, mach, im, tm, clamped);
}

static double block_value(const ab_input_c81_block *b, int i, int j, double ta, double tm) {
  const int nm = b->n_mach;
  const int i1 = b->n_alpha > 1 ? i + 1 : i, j1 = nm > 1 ? j + 1 : j;
  const double f00 = b->val[i * nm + j], f01 = b->val[i * nm + j1];
  const double f10 = b->val[i1 * nm + j], f11 = b->val[i1 * nm + j1];
  /* bilinear; (1 - t) f0 + t f1 reproduces the grid values exactly at t = 0 and t = 1 */
  const double f0 = (1.0 - tm) * f00 + tm * f01;
  const double f1 = (1.0 - tm) * f10 + tm * f11;
  return (1.0 - ta) * f0 + ta * f1;
}

static void c81_eval(const ab_aero_airfoil *af, double alpha, double mach, ab_aero_lookup *hint, ab_aero_coeffs *out) {
  ab_aero_lookup local = {{0, 0, 0}, {0, 0, 0}};
  ab_aero_lookup *h = hint ? hint : &local;
  const ab_input_c81_block *b[3] = {&af->table->cl, &af->table->cd, &af->table->cm};
  double v[3], ta = 0.0, tm = 0.0;
  int clamped = 0;
  if (af->same_grid) {
    /* one cell for the three coefficients: its corners' offsets once, the same bilinear form as block_value */
    block_locate(b[0], alpha, mach, &h->ia[0], &h->im[0], &ta, &tm, &clamped);
    const int nm = b[0]->n_mach, i = h->ia[0], j = h->im[0];
    const int i1 = b[0]->n_alpha > 1 ? i + 1 : i, j1 = nm > 1 ? j + 1 : j;
    const int o00 = i * nm + j, o01 = i * nm + j1, o10 = i1 * nm + j, o11 = i1 * nm + j1;
    for (int k = 0; k < 3; k++) {
      const double *f = b[k]->val;
      const double f0 = (1.0 - tm) * f[o00] + tm * f[o01];
      const double f1 = (1.0 - tm) * f[o10] + tm * f[o11];
      v[k] = (1.0 - ta) * f0 + ta * f1;
    }
  } else {
    for (int k = 0; k < 3; k++) {
      block_locate(b[k], alpha, mach, &h->ia[k], &h->im[k], &ta, &tm, &clamped);
      v[k] = block_value(b[k], h->ia[k], h->im[k], ta, tm);
    }
  }
  out->cl = v[0];
  out->cd = v[1];
  out->cm = v[2];
  out->clamped = clamped;
}

static int same_grid(const ab_input_c81_block *a, const ab_input_c81_block *b) {
  if (a->n_alpha != b->n_alpha || a->n_mach != b->n_mach) return 0;
  for (int i = 0; i < a->n_alpha; i++)
    if (a->alpha[i] != b->alpha[i]) return 0;
  for (int j = 0; j < a->n_mach; j++)
    if (a->mach[j] != b->mach[j]) return 0;
  return 1;
}

static void linear_eval(const ab_aero_airfoil *af, double alpha, double mach, ab_aero_lookup *hint,
                        ab_aero_coeffs *out) {
  (void)mach;
  (void)hint;
  const ab_aero_linear *c = &af->lin;
  double a = (alpha < -AB_PI || alpha > AB_PI) ? wrap_pi(alpha) : alpha;
  /* a small-angle (thin-airfoil) model: in reverse flow it is evaluated at the angle to the reversed chord,
   * alpha -+ 180 deg, as a flat plate's lift repeats every 180 deg (at alpha = 180 deg it would otherwise give
   * CL = cl_alpha pi) */
  if (a >= 0.5 * AB_PI)
    a -= AB_PI;
  else if (a < -0.5 * AB_PI)
    a += AB_PI;
  out->cl = c->cl0 + c->cl_alpha * a;                          /* seed 004 eq 23 */
  out->cd = c->cd0 + (c->cd1 + c->cd2 * a) * a;                /* seed 004 eq 24 */
  out->cm = c->cm0 + (c->cm1 + (c->cm2 + c->cm3 * a) * a) * a; /* seed 004 eq 25 */
  out->clamped = 0;
}

static const airfoil_ops c81_ops = {c81_eval, "c81"};
static const airfoil_ops linear_ops = {linear_eval, "linear"};

ab_status ab_aero_airfoil_create_c81(ab_ctx *ctx, const ab_input_c81 *table, ab_aero_airfoil **af) {
  ab_status st = AB_OK;
  ab_aero_airfoil *a = NULL;
  AB_CHECK(table != NULL && af != NULL, AB_E_USAGE, "ab_aero_airfoil_create_c81: NULL argument");
  *af = NULL;
  const ab_input_c81_block *blk[3] = {&table->cl, &table->cd, &table->cm};
  for (int b = 0; b < 3; b++)
    AB_CHECK(blk[b]->n_alpha >= 1 && blk[b]->n_mach >= 1 && blk[b]->alpha && blk[b]->mach && blk[b]->val, AB_E_USAGE,
             "ab_aero_airfoil_create_c81: table \"%s\" has an empty block", table->name);
  AB_ALLOC(a, 1);
  a->ops = &c81_ops;
  a->table = table;
  a->same_grid = same_grid(&table->cl, &table->cd) && same_grid(&table->cl, &table->cm);
  snprintf(a->name, sizeof a->name, "%s", table->name);
  *af = a;
  a = NULL;
cleanup:
  ab_free(a);
  return st;
}

ab_status ab_aero_airfoil_create_linear(ab_ctx *ctx, const ab_aero_linear *coef, const char *name,
                                        ab_aero_airfoil **af) {
  ab_status st = AB_OK;
  ab_aero_airfoil *a = NULL;
  AB_CHECK(coef != NULL && af != NULL, AB_E_USAGE, "ab_aero_airfoil_create_linear: NULL argument");
  *af = NULL;
  const double c[9] = {coef->cl_alpha, coef->cl0, coef->cd0, coef->cd1, coef->cd2,
                       coef->cm0,      coef->cm1, coef->cm2, coef->cm3};
  for (int k = 0; k < 9; k++) AB_CHECK(isfinite(c[k]), AB_E_INPUT, "aero.linear: coefficient %d is not finite", k + 1);
  AB_ALLOC(a, 1);
  a->ops = &linear_ops;
  a->lin = *coef;
  snprintf(a->name, sizeof a->name, "%s", name ? name : "linear");
  *af = a;
  a = NULL;
cleanup:
  ab_free(a);
  return st;
}

void ab_aero_airfoil_destroy(ab_aero_airfoil **af) {
  if (!af || !*af) return;
  ab_free(*af);
  *af = NULL;
}

const char *ab_aero_airfoil_name(const ab_aero_airfoil *af) { return af ? af->name : ""; }

ab_status ab_aero_airfoil_eval(ab_ctx *ctx, const ab_aero_airfoil *af, double alpha, double mach, ab_aero_lookup *hint,
                               ab_aero_coeffs *out) {
  ab_status st = AB_OK;
  AB_CHECK(af != NULL && out != NULL, AB_E_USAGE, "ab_aero_airfoil_eval: NULL argument");
  AB_CHECK(isfinite(alpha) && isfinite(mach), AB_E_NUMERIC,
           "airfoil \"%s\": angle of attack %g rad or Mach number %g is not finite", af->name, alpha, mach);
  af->ops->eval(af, alpha, mach, hint, out);
cleanup:
  return st;
}

ab_status ab_aero_blend_eval(ab_ctx *ctx, const ab_aero_blend *b, double alpha, double mach, ab_aero_lookup hint[2],
                             ab_aero_coeffs *out) {
  ab_status st = AB_OK;
  ab_aero_coeffs ci, co;
  AB_CHECK(b != NULL && b->in != NULL && out != NULL, AB_E_USAGE, "ab_aero_blend_eval: NULL argument");
  AB_TRY(ab_aero_airfoil_eval(ctx, b->in, alpha, mach, hint ? &hint[0] : NULL, &ci));
  if (b->out == NULL || b->out == b->in || b->w == 0.0) {
    *out = ci;
    goto cleanup;
  }
  AB_TRY(ab_aero_airfoil_eval(ctx, b->out, alpha, mach, hint ? &hint[1] : NULL, &co));
  if (b->w == 1.0) {
    *out = co;
    goto cleanup;
  }
  out->cl = (1.0 - b->w) * ci.cl + b->w * co.cl;
  out->cd = (1.0 - b->w) * ci.cd + b->w * co.cd;
  out->cm = (1.0 - b->w) * ci.cm + b->w * co.cm;
  out->clamped = ci.clamped || co.clamped;
cleanup:
  return st;
}

/* ---- lift-curve slope ---------------------------------------------------------------------------- */
void ab_aero_slope_opts_default(ab_aero_slope_opts *o) {
  o->half_window = 2.0 * AB_DEG;
  o->alpha_search = 15.0 * AB_DEG;
}

ab_status ab_aero_airfoil_lift_slope(ab_ctx *ctx, const ab_aero_airfoil *af, const ab_aero_slope_opts *opts, double *a,
                                     double *alpha0) {
  ab_status st = AB_OK;
  ab_aero_slope_opts o;
  ab_aero_coeffs cp, cm;
  double a0 = 0.0;
  AB_CHECK(af != NULL && a != NULL, AB_E_USAGE, "ab_aero_airfoil_lift_slope: NULL argument");
  if (opts)
    o = *opts;
  else
    ab_aero_slope_opts_default(&o);
  AB_CHECK(o.half_window > 0.0 && o.alpha_search > 0.0, AB_E_USAGE,
           "lift slope: half_window and alpha_search must be > 0 rad");
  if (af->ops == &linear_ops) {
    AB_CHECK(af->lin.cl_alpha != 0.0, AB_E_INPUT, "airfoil \"%s\": cl_alpha is 0, no zero-lift angle", af->name);
    *a = af->lin.cl_alpha;
    if (alpha0) *alpha0 = -af->lin.cl0 / af->lin.cl_alpha;
    goto cleanup;
  }
  {
    /* zero-lift angle from the M = 0 (first) column of the CL block, nearest crossing to alpha = 0 */
    const ab_input_c81_block *b = &af->table->cl;
    const int nm = b->n_mach;
    double best = HUGE_VAL;
    int found = 0;
    for (int i = 0; i < b->n_alpha; i++) {
      double ai = b->alpha[i], ci = b->val[i * nm];
      if (fabs(ai) > o.alpha_search) continue;
      if (ci == 0.0 && fabs(ai) < fabs(best)) {
        best = ai;
        found = 1;
      }
      if (i + 1 < b->n_alpha && fabs(b->alpha[i + 1]) <= o.alpha_search) {
        double c1 = b->val[(i + 1) * nm];
        if ((ci < 0.0 && c1 > 0.0) || (ci > 0.0 && c1 < 0.0)) {
          double z = ai + (b->alpha[i + 1] - ai) * (0.0 - ci) / (c1 - ci);
          if (fabs(z) < fabs(best)) {
            best = z;
            found = 1;
          }
        }
      }
    }
    AB_CHECK(found, AB_E_INPUT,
             "airfoil \"%s\" (%s): CL at the first Mach number has no zero within +-%g deg, cannot find the "
             "lift-curve slope near zero lift",
             af->name, af->table->path ? af->table->path : "", o.alpha_search / AB_DEG);
    a0 = best;
  }
  af->ops->eval(af, a0 + o.half_window, 0.0, NULL, &cp);
  af->ops->eval(af, a0 - o.half_window, 0.0, NULL, &cm);
  *a = (cp.cl - cm.cl) / (2.0 * o.half_window);
  if (alpha0) *alpha0 = a0;
cleanup:
  return st;
}

/* ---- airfoil set of a model ---------------------------------------------------------------------- */
struct ab_aero_airfoil_set {
  int n;                   /* airfoils */
  ab_input_c81 **tables;   /* n (NULL entries for the analytic airfoil) */
  ab_aero_airfoil **foils; /* n */
  int n_st;                /* section stations */
  double *r;               /* n_st, m */
  int *foil_of;            /* n_st, index into foils */
};

void ab_aero_airfoil_set_destroy(ab_aero_airfoil_set **set) {
  if (!set || !*set) return;
  ab_aero_airfoil_set *s = *set;
  for (int i = 0; i < s->n; i++) {
    if (s->foils) ab_aero_airfoil_destroy(&s->foils[i]);
    if (s->tables) ab_input_c81_destroy(&s->tables[i]);
  }
  ab_free(s->foils);
  ab_free(s->tables);
  ab_free(s->r);
  ab_free(s->foil_of);
  ab_free(s);
  *set = NULL;
}

/* A table that does not span -180..180 deg is legal (held at its edge, flagged `clamped`), but a rotor
 * in forward flight or reverse flow will leave it: say so once, at the model line naming it. */
static void warn_coverage(ab_ctx *ctx, const ab_input_airfoil_ref *ref, const ab_input_c81 *t) {
  const ab_input_c81_block *b[3] = {&t->cl, &t->cd, &t->cm};
  static const char *const nm[3] = {"CL", "CD", "CM"};
  for (int k = 0; k < 3; k++) {
    double lo = b[k]->alpha[0], hi = b[k]->alpha[b[k]->n_alpha - 1];
    /* the reader converts with deg * AB_DEG: a file's -180 and 180 compare exactly */
    if (lo > -180.0 * AB_DEG || hi < 180.0 * AB_DEG) {
      ab_warn_set(ctx, ref->loc,
                  "airfoil \"%s\" (%s): the %s table covers alpha %g..%g deg only, not -180..180: outside it the "
                  "coefficients are held at the edge (reported as clamped)",
                  ref->name, ref->path, nm[k], lo / AB_DEG, hi / AB_DEG);
      return;
    }
  }
}

static ab_status set_tables(ab_ctx *ctx, const ab_input_model *model, ab_aero_airfoil_set *s);

ab_status ab_aero_airfoil_set_create(ab_ctx *ctx, const ab_input_model *model, ab_aero_airfoil_set **set) {
  ab_status st = AB_OK;
  ab_aero_airfoil_set *s = NULL;
  AB_CHECK(model != NULL && set != NULL, AB_E_USAGE, "ab_aero_airfoil_set_create: NULL argument");
  *set = NULL;
  const ab_input_aero *ae = &model->aero;
  const ab_input_sections *sec = &model->sections;
  AB_CHECK_AT(ae->present, AB_E_INPUT, model->rotor.loc, "the model has no aero block: aerodynamic commands need one");
  AB_CHECK_AT(sec->n >= 1 && sec->col[AB_INPUT_COL_R] != NULL, AB_E_INPUT, sec->loc,
              "sections table without stations (column r)");
  AB_ALLOC(s, 1);
  s->n_st = sec->n;
  AB_ALLOC(s->r, sec->n);
  AB_ALLOC(s->foil_of, sec->n);
  memcpy(s->r, sec->col[AB_INPUT_COL_R], (size_t)sec->n * sizeof *s->r);

  if (ae->has_linear) {
    ab_aero_linear lin = {0};
    lin.cl_alpha = ae->cl_alpha;
    lin.cl0 = ae->cl0;
    lin.cd0 = ae->cd0;
    lin.cd1 = ae->cd1;
    lin.cd2 = ae->cd2;
    lin.cm0 = ae->cm0;
    s->n = 1;
    AB_ALLOC(s->foils, 1);
    AB_ALLOC(s->tables, 1);
    AB_TRY(ab_aero_airfoil_create_linear(ctx, &lin, "linear", &s->foils[0]));
  } else {
    AB_TRY(set_tables(ctx, model, s));
  }
  *set = s;
  s = NULL;
cleanup:
  ab_aero_airfoil_set_destroy(&s);
  return st;
}

/* Tables of aero.airfoils and the airfoil of every section station. */
static ab_status set_tables(ab_ctx *ctx, const ab_input_model *model, ab_aero_airfoil_set *s) {
  ab_status st = AB_OK;
  const ab_input_aero *ae = &model->aero;
  const ab_input_sections *sec = &model->sections;
  AB_CHECK_AT(ae->n_airfoils > 0, AB_E_INPUT, ae->loc,
              "aero block names no airfoils: give aero.airfoils (name -> C81 file) or aero.linear");
  AB_CHECK_AT(sec->airfoil != NULL, AB_E_INPUT, sec->loc,
              "the sections table has no 'airfoil' column: each station must name an airfoil of aero.airfoils "
              "(or use aero.linear)");
  s->n = ae->n_airfoils;
  AB_ALLOC(s->foils, s->n);
  AB_ALLOC(s->tables, s->n);
  for (int i = 0; i < s->n; i++) {
    const ab_input_airfoil_ref *ref = &ae->airfoils[i];
    const ab_input_c81 *mem = ae->tables ? ae->tables[i] : NULL; /* in-memory table (borrowed) */
    if (!mem) {
      st = ab_input_c81_read(ctx, ref->path, &s->tables[i]);
      if (st != AB_OK) {
        (void)AB_ERR_AT(ctx, st, ref->loc, "airfoil \"%s\": its C81 table %s could not be read (see above)", ref->name,
                        ref->path);
        goto cleanup;
      }
    }
    AB_TRY(ab_aero_airfoil_create_c81(ctx, mem ? mem : s->tables[i], &s->foils[i]));
    snprintf(s->foils[i]->name, sizeof s->foils[i]->name, "%s", ref->name);
    warn_coverage(ctx, ref, mem ? mem : s->tables[i]);
  }
  {
    int bad = 0;
    for (int k = 0; k < sec->n; k++) {
      int found = -1;
      const char *nm = sec->airfoil[k] ? sec->airfoil[k] : "";
      for (int i = 0; i < s->n && found < 0; i++)
        if (strcmp(nm, ae->airfoils[i].name) == 0) found = i;
      if (found < 0) {
        ab_srcloc l = sec->row_loc ? sec->row_loc[k] : sec->loc;
        if (l.file == NULL) l = sec->airfoil_loc;
        bad++;
        (void)AB_ERR_AT(ctx, AB_E_INPUT, l,
                        "unknown airfoil \"%s\" in column 'airfoil' (station %d, r = %g m), expected one of the names "
                        "in aero.airfoils (first: \"%s\")",
                        nm, k + 1, s->r[k], ae->airfoils[0].name);
      }
      s->foil_of[k] = found < 0 ? 0 : found;
    }
    if (bad) st = AB_E_INPUT;
  }
cleanup:
  return st;
}

int ab_aero_airfoil_set_count(const ab_aero_airfoil_set *set) { return set ? set->n : 0; }

const ab_aero_airfoil *ab_aero_airfoil_set_get(const ab_aero_airfoil_set *set, int i) {
  return set && i >= 0 && i < set->n ? set->foils[i] : NULL;
}

void ab_aero_airfoil_set_blend(const ab_aero_airfoil_set *set, double r, ab_aero_blend *out) {
  const int n = set->n_st;
  if (n == 1 || r <= set->r[0]) {
    out->in = out->out = set->foils[set->foil_of[0]];
    out->w = 0.0;
    return;
  }
  if (r >= set->r[n - 1]) {
    out->in = out->out = set->foils[set->foil_of[n - 1]];
    out->w = 0.0;
    return;
  }
  int k = bracket(set->r, n, r, 0);
  out->in = set->foils[set->foil_of[k]];
  out->out = set->foils[set->foil_of[k + 1]];
  out->w = out->in == out->out ? 0.0 : (r - set->r[k]) / (set->r[k + 1] - set->r[k]);
}

ab_status ab_aero_airfoil_set_lift_slope(ab_ctx *ctx, const ab_aero_airfoil_set *set, double r,
                                         const ab_aero_slope_opts *opts, double *a) {
  ab_status st = AB_OK;
  ab_aero_blend b;
  double a_in = 0.0, a_out = 0.0;
  AB_CHECK(set != NULL && a != NULL, AB_E_USAGE, "ab_aero_airfoil_set_lift_slope: NULL argument");
  ab_aero_airfoil_set_blend(set, r, &b);
  AB_TRY(ab_aero_airfoil_lift_slope(ctx, b.in, opts, &a_in, NULL));
  a_out = a_in;
  if (b.out != b.in) AB_TRY(ab_aero_airfoil_lift_slope(ctx, b.out, opts, &a_out, NULL));
  *a = (1.0 - b.w) * a_in + b.w * a_out;
cleanup:
  return st;
}

ab_status ab_aero_lock_number_eval(ab_ctx *ctx, const ab_input_model *m, double I_beta, ab_aero_lock_number *out) {
  ab_status st = AB_OK;
  const ab_input_sections *s = &m->sections;
  const double *r = s->col[AB_INPUT_COL_R], *c = s->col[AB_INPUT_COL_CHORD];
  ab_aero_airfoil_set *set = NULL;
  double num = 0, den = 0, a = 0;
  memset(out, 0, sizeof *out);
  if (!m->aero.present || !c) return AB_OK;
  for (int i = 0; i + 1 < s->n; i++) { /* exact integrals of linear c(r) times r^2 */
    double r0 = r[i], r1 = r[i + 1], c0 = c[i], c1 = c[i + 1], h = r1 - r0;
    double k = (c1 - c0) / h; /* c = c0 + k (r - r0) */
    double I2 = (r1 * r1 * r1 - r0 * r0 * r0) / 3, I3 = (r1 * r1 * r1 * r1 - r0 * r0 * r0 * r0) / 4;
    num += (c0 - k * r0) * I2 + k * I3;
    den += I2;
  }
  out->chord_ref = num / den;
  if (m->aero.has_linear) {
    a = m->aero.cl_alpha;
  } else {
    AB_TRY(ab_aero_airfoil_set_create(ctx, m, &set));
    AB_TRY(ab_aero_airfoil_set_lift_slope(ctx, set, 0.75 * m->rotor.radius, NULL, &a));
  }
  out->lift_slope = a;
  out->solidity = m->rotor.blades * out->chord_ref / (AB_PI * m->rotor.radius);
  out->lock = m->operating.density * a * out->chord_ref * pow(m->rotor.radius, 4) / I_beta;
  out->have = 1;
cleanup:
  ab_aero_airfoil_set_destroy(&set);
  return st;
}
