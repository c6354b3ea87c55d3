/* aeroblade input: the YAML model reader (docs/input-format.md) on libfyaml.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The document is parsed by libfyaml (its own diagnostics are collected, never printed, and come out as
 * file:line:col: records); then every block is walked against a table of known keys. Each problem is
 * recorded with the location of the offending token and reading goes on, so one run reports all it can.
 * Units are converted here: degrees -> radians, rpm -> rad/s. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <libfyaml.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "input/input_impl.h"

#define MAX_KEYS 16

typedef struct rd {
  ab_input_diag d;
  ab_ctx *ctx;
  const char *file; /* model->path: the name every YAML location points to */
  ab_input_model *m;
  ab_input_opts opts;
  int radius_ok, offset_ok, type_ok, aero_linear;
  int speed_unit;   /* rotor speed given as 1: speed_rpm, 2: speed (rad/s); 0: not read */
  double speed_num; /* that number as written */
  /* keys suggested for unknown ones ("did you mean"), as "path/name": a missing-key message for them
   * would say the same thing twice */
  char suggested[16][96];
  int n_suggested;
} rd;

static void speed_plausibility(rd *r);

/* One known key of a mapping and what the document holds for it. */
typedef struct kv {
  const char *name;
  struct fy_node *key, *val; /* val: aliases resolved */
  struct fy_node *raw;       /* the value as written (an alias points here, where it is used) */
} kv;

static void parse_lag_dampers(rd *r, const kv *k);

typedef enum numrule {
  NUM_ANY = 0,
  NUM_GT0,  /* > 0 */
  NUM_GE0,  /* >= 0 */
  NUM_RATIO /* [0, 1) */
} numrule;

/* ---------------------------------------------------------------------------------------------
 * Nodes */

static ab_srcloc node_loc(const rd *r, struct fy_node *n, ab_srcloc fallback);

/* Follow aliases. An alias without an anchor before it is reported and returned as it is (a scalar
 * holding the alias name), so the walk goes on and the read fails. */
static struct fy_node *resolve(rd *r, struct fy_node *n) {
  int guard = 0;
  while (n && fy_node_is_alias(n)) {
    struct fy_node *t = guard++ < 64 ? fy_node_resolve_alias(n) : NULL;
    if (!t) {
      size_t len = 0;
      const char *name = fy_node_get_scalar(n, &len);
      char q[96];
      ab_input_diag_add(&r->d, node_loc(r, n, (ab_srcloc){r->file, 1, 1}),
                        "alias \"*%s\" has no anchor \"&%s\" before it", ab_input_quote(name, len, q, sizeof q), q);
      return n;
    }
    n = t;
  }
  return n;
}

static ab_srcloc node_loc(const rd *r, struct fy_node *n, ab_srcloc fallback) {
  void *it = NULL;
  if (!n) return fallback;
  switch (fy_node_get_type(n)) {
    case FYNT_SCALAR: {
      struct fy_token *t = fy_node_get_scalar_token(n);
      const struct fy_mark *mk = t ? fy_token_start_mark(t) : NULL;
      enum fy_node_style sty = fy_node_get_style(n);
      int col;
      if (!mk) return fallback;
      col = mk->column + 1;
      /* the mark is at the content: point at the opening quote */
      if ((sty == FYNS_SINGLE_QUOTED || sty == FYNS_DOUBLE_QUOTED || sty == FYNS_ALIAS) && col > 1) col--;
      return (ab_srcloc){r->file, mk->line + 1, col};
    }
    case FYNT_MAPPING: {
      struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
      return p ? node_loc(r, fy_node_pair_key(p), fallback) : fallback;
    }
    case FYNT_SEQUENCE:
      return node_loc(r, fy_node_sequence_iterate(n, &it), fallback);
  }
  return fallback;
}

static int is_null(struct fy_node *n) {
  size_t len = 0;
  const char *s;
  if (!n) return 1;
  if (fy_node_get_type(n) != FYNT_SCALAR) return 0;
  if (fy_node_get_style(n) != FYNS_PLAIN) return 0;
  s = fy_node_get_scalar(n, &len);
  if (!s || len == 0) return 1;
  return (len == 1 && s[0] == '~') ||
         (len == 4 && (!memcmp(s, "null", 4) || !memcmp(s, "Null", 4) || !memcmp(s, "NULL", 4)));
}

static const char *kind_of(struct fy_node *n) {
  if (is_null(n)) return "an empty value";
  switch (fy_node_get_type(n)) {
    case FYNT_MAPPING:
      return "a mapping";
    case FYNT_SEQUENCE:
      return "a list";
    default:
      return "a scalar";
  }
}

static const char *scalar(struct fy_node *n, size_t *len) {
  const char *s;
  *len = 0;
  if (!n || fy_node_get_type(n) != FYNT_SCALAR) return NULL;
  s = fy_node_get_scalar(n, len);
  if (!s) *len = 0;
  return s ? s : "";
}

static int scalar_is(struct fy_node *n, const char *word) {
  size_t len;
  const char *s = scalar(n, &len);
  return s && strlen(word) == len && memcmp(s, word, len) == 0;
}

/* "rotor.radius" from a parent path and a key name */
static const char *full_name(char *buf, size_t n, const char *parent, const char *name) {
  if (parent && parent[0])
    snprintf(buf, n, "%s.%s", parent, name);
  else
    snprintf(buf, n, "%s", name);
  return buf;
}

static const char *where_text(char *buf, size_t n, const char *parent) {
  if (parent && parent[0])
    snprintf(buf, n, "in %s", parent);
  else
    snprintf(buf, n, "at the top level");
  return buf;
}

static ab_srcloc key_loc(const rd *r, const kv *k, ab_srcloc fallback) { return node_loc(r, k->key, fallback); }
static ab_srcloc val_loc(const rd *r, const kv *k) {
  return node_loc(r, k->raw ? k->raw : k->val, key_loc(r, k, AB_SRCLOC_NONE));
}

static void list_keys(char *buf, size_t n, const kv *s, int ns) {
  size_t o = 0;
  int i;
  buf[0] = '\0';
  for (i = 0; i < ns && o + 1 < n; i++) {
    int w = snprintf(buf + o, n - o, "%s%s", i ? ", " : "", s[i].name);
    if (w < 0) break;
    o += (size_t)w;
  }
}

/* Collect the pairs of mapping n into the known-key slots s. Unknown and duplicate keys are reported.
 * An empty value counts as an empty mapping. Returns 1 when n is a mapping (or empty). */
static int map_collect(rd *r, struct fy_node *n, const char *path, ab_srcloc where, kv *s, int ns) {
  const char *names[MAX_KEYS];
  struct fy_node_pair *p;
  void *it = NULL;
  char q[96], w[96], list[256];
  int i;
  for (i = 0; i < ns; i++) {
    s[i].key = s[i].val = s[i].raw = NULL;
    names[i] = s[i].name;
  }
  if (is_null(n)) return 1;
  if (fy_node_get_type(n) != FYNT_MAPPING) {
    size_t len;
    const char *t = scalar(n, &len);
    if (t)
      ab_input_diag_add(&r->d, node_loc(r, n, where), "%s must be a mapping of keys, got \"%s\"",
                        path[0] ? path : "the model file", ab_input_quote(t, len, q, sizeof q));
    else
      ab_input_diag_add(&r->d, node_loc(r, n, where), "%s must be a mapping of keys, got %s",
                        path[0] ? path : "the model file", kind_of(n));
    return 0;
  }
  while ((p = fy_node_mapping_iterate(n, &it)) != NULL) {
    struct fy_node *k = fy_node_pair_key(p);
    size_t len;
    const char *t = scalar(k, &len);
    int found = -1;
    if (!t) {
      ab_input_diag_add(&r->d, node_loc(r, k, where), "keys %s must be plain names, got %s",
                        where_text(w, sizeof w, path), kind_of(k));
      continue;
    }
    for (i = 0; i < ns; i++)
      if (strlen(s[i].name) == len && memcmp(s[i].name, t, len) == 0) found = i;
    ab_input_quote(t, len, q, sizeof q);
    if (found < 0) {
      const char *sug = ab_input_suggest(t, len, names, ns);
      if (sug) {
        ab_input_diag_add(&r->d, node_loc(r, k, where), "unknown key \"%s\" %s (did you mean \"%s\"?)", q,
                          where_text(w, sizeof w, path), sug);
        if (r->n_suggested < (int)(sizeof r->suggested / sizeof r->suggested[0]))
          snprintf(r->suggested[r->n_suggested++], sizeof r->suggested[0], "%s/%s", path, sug);
      } else {
        list_keys(list, sizeof list, s, ns);
        ab_input_diag_add(&r->d, node_loc(r, k, where), "unknown key \"%s\" %s, expected one of %s", q,
                          where_text(w, sizeof w, path), list);
      }
      continue;
    }
    if (s[found].key) {
      ab_input_diag_add(&r->d, node_loc(r, k, where), "duplicate key \"%s\" %s (first at line %d)", q,
                        where_text(w, sizeof w, path), node_loc(r, s[found].key, where).line);
      continue;
    }
    s[found].key = k;
    s[found].raw = fy_node_pair_value(p);
    s[found].val = resolve(r, s[found].raw);
  }
  return 1;
}

static void missing(rd *r, ab_srcloc where, const char *path, const char *name, const char *expect) {
  char w[96], key[96];
  int i;
  snprintf(key, sizeof key, "%s/%s", path, name);
  for (i = 0; i < r->n_suggested; i++)
    if (strcmp(r->suggested[i], key) == 0) return; /* "did you mean" said it already */
  ab_input_diag_add(&r->d, where, "missing required key \"%s\" %s, expected %s", name, where_text(w, sizeof w, path),
                    expect);
}

static const char *rule_text(numrule rule) {
  switch (rule) {
    case NUM_GT0:
      return " > 0";
    case NUM_GE0:
      return " >= 0";
    case NUM_RATIO:
      return " in [0, 1)";
    default:
      return "";
  }
}

/* A number from node n named `what`, reported at `loc`. Returns 1 (value in *out) or -1 (reported). */
static int node_num(rd *r, struct fy_node *n, ab_srcloc loc, const char *what, const char *unit, numrule rule,
                    double *out) {
  char q[96];
  size_t len;
  const char *t;
  double x = 0.0;
  ab_input_num_status ns;
  t = scalar(n, &len);
  if (!t || is_null(n)) {
    ab_input_diag_add(&r->d, loc, "%s must be a number%s [%s], got %s", what, rule_text(rule), unit, kind_of(n));
    return -1;
  }
  ab_input_quote(t, len, q, sizeof q);
  ns = ab_input_parse_double(t, len, &x);
  if (ns == AB_INPUT_NUM_BAD) {
    ab_input_diag_add(&r->d, loc, "%s must be a number%s [%s], got \"%s\"", what, rule_text(rule), unit, q);
    return -1;
  }
  if (ns == AB_INPUT_NUM_NONFINITE) {
    ab_input_diag_add(&r->d, loc, "%s must be a finite number [%s], got \"%s\"", what, unit, q);
    return -1;
  }
  if ((rule == NUM_GT0 && !(x > 0)) || (rule == NUM_GE0 && !(x >= 0)) || (rule == NUM_RATIO && !(x >= 0 && x < 1))) {
    ab_input_diag_add(&r->d, loc, "%s must be%s [%s], got \"%s\"", what, rule_text(rule), unit, q);
    return -1;
  }
  *out = x;
  return 1;
}

static int get_num(rd *r, const kv *k, const char *parent, const char *unit, numrule rule, double *out) {
  char fn[128];
  if (!k->key) return 0;
  return node_num(r, k->val, val_loc(r, k), full_name(fn, sizeof fn, parent, k->name), unit, rule, out);
}

/* Same, required: reports a missing key at `where`. */
static int req_num(rd *r, const kv *k, const char *parent, ab_srcloc where, const char *unit, numrule rule,
                   double *out) {
  char exp[96];
  if (!k->key) {
    snprintf(exp, sizeof exp, "a number%s [%s]", rule_text(rule), unit);
    missing(r, where, parent, k->name, exp);
    return -1;
  }
  return get_num(r, k, parent, unit, rule, out);
}

static int get_int(rd *r, const kv *k, const char *parent, int min, int *out) {
  char fn[128], q[96];
  size_t len;
  const char *t;
  int x = 0;
  if (!k->key) return 0;
  full_name(fn, sizeof fn, parent, k->name);
  t = scalar(k->val, &len);
  if (!t || is_null(k->val)) {
    ab_input_diag_add(&r->d, val_loc(r, k), "%s must be an integer >= %d, got %s", fn, min, kind_of(k->val));
    return -1;
  }
  if (!ab_input_parse_int(t, len, &x) || x < min) {
    ab_input_diag_add(&r->d, val_loc(r, k), "%s must be an integer >= %d, got \"%s\"", fn, min,
                      ab_input_quote(t, len, q, sizeof q));
    return -1;
  }
  *out = x;
  return 1;
}

/* One of names[]; returns the index, -1 when absent, -2 when reported. */
static int get_enum(rd *r, const kv *k, const char *parent, const char *const *names, int n) {
  char fn[128], q[96], list[256];
  size_t len, o = 0;
  const char *t, *sug;
  int i;
  if (!k->key) return -1;
  full_name(fn, sizeof fn, parent, k->name);
  list[0] = '\0';
  for (i = 0; i < n && o + 1 < sizeof list; i++) {
    int w = snprintf(list + o, sizeof list - o, "%s%s", i ? ", " : "", names[i]);
    if (w < 0) break;
    o += (size_t)w;
  }
  t = scalar(k->val, &len);
  if (!t || is_null(k->val)) {
    ab_input_diag_add(&r->d, val_loc(r, k), "%s must be one of %s, got %s", fn, list, kind_of(k->val));
    return -2;
  }
  for (i = 0; i < n; i++)
    if (strlen(names[i]) == len && memcmp(names[i], t, len) == 0) return i;
  ab_input_quote(t, len, q, sizeof q);
  sug = ab_input_suggest(t, len, names, n);
  if (sug)
    ab_input_diag_add(&r->d, val_loc(r, k), "%s must be one of %s, got \"%s\" (did you mean \"%s\"?)", fn, list, q,
                      sug);
  else
    ab_input_diag_add(&r->d, val_loc(r, k), "%s must be one of %s, got \"%s\"", fn, list, q);
  return -2;
}

/* Both of two alternative keys given: report at the later one. */
static void not_both(rd *r, const kv *a, const kv *b, const char *parent, const char *a_what, const char *b_what) {
  ab_srcloc la = key_loc(r, a, AB_SRCLOC_NONE), lb = key_loc(r, b, AB_SRCLOC_NONE);
  int b_later = lb.line > la.line || (lb.line == la.line && lb.col > la.col);
  char w[96];
  ab_input_diag_add(&r->d, b_later ? lb : la, "give either %s %s or %s %s %s, not both", a->name, a_what, b->name,
                    b_what, where_text(w, sizeof w, parent));
}

/* ---------------------------------------------------------------------------------------------
 * Blocks */

static const char *const speed_dof_names[3] = {"fixed", "free", "governed"};
const char *ab_input_speed_dof_name(int d) { return d >= 0 && d < 3 ? speed_dof_names[d] : "?"; }

static void parse_rotor(rd *r, const kv *top) {
  enum { BLADES, RADIUS, RPM, SPEED, PRECONE, INERTIA, SPEED_DOF, GOVERNOR, N };
  kv s[N] = {{.name = "blades"},  {.name = "radius"},  {.name = "speed_rpm"}, {.name = "speed"},
             {.name = "precone"}, {.name = "inertia"}, {.name = "speed_dof"}, {.name = "governor"}};
  ab_input_model *m = r->m;
  ab_srcloc where = key_loc(r, top, (ab_srcloc){r->file, 1, 1});
  double x;
  if (!top->key) {
    missing(r, where, "", "rotor", "a mapping with blades, radius and speed_rpm or speed");
    return;
  }
  m->rotor.loc = where;
  if (!map_collect(r, top->val, "rotor", where, s, N)) return;
  if (!s[BLADES].key)
    missing(r, where, "rotor", "blades", "an integer >= 1");
  else
    get_int(r, &s[BLADES], "rotor", 1, &m->rotor.blades);
  if (req_num(r, &s[RADIUS], "rotor", where, "m", NUM_GT0, &m->rotor.radius) == 1) r->radius_ok = 1;
  if (s[RPM].key && s[SPEED].key) {
    not_both(r, &s[RPM], &s[SPEED], "rotor", "[rpm]", "[rad/s]");
  } else if (s[RPM].key) {
    if (get_num(r, &s[RPM], "rotor", "rpm", NUM_GE0, &x) == 1)
      m->rotor.omega = x * AB_RPM, r->speed_unit = 1, r->speed_num = x;
    m->rotor.omega_loc = val_loc(r, &s[RPM]);
  } else if (s[SPEED].key) {
    if (get_num(r, &s[SPEED], "rotor", "rad/s", NUM_GE0, &x) == 1)
      m->rotor.omega = x, r->speed_unit = 2, r->speed_num = x;
    m->rotor.omega_loc = val_loc(r, &s[SPEED]);
  } else {
    ab_input_diag_add(&r->d, where, "missing rotor speed in rotor, expected speed_rpm [rpm] or speed [rad/s]");
  }
  if (get_num(r, &s[PRECONE], "rotor", "deg", NUM_ANY, &x) == 1) m->rotor.precone = x * AB_DEG;
  get_num(r, &s[INERTIA], "rotor", "kg m^2", NUM_GE0, &m->rotor.inertia);
  if (s[SPEED_DOF].key) {
    int d = get_enum(r, &s[SPEED_DOF], "rotor", speed_dof_names, 3);
    if (d >= 0) m->rotor.speed_dof = d;
    m->rotor.speed_dof_loc = val_loc(r, &s[SPEED_DOF]);
  }
  if (s[GOVERNOR].key) {
    enum { GAIN, INTEGRAL, TORQUE_MAX, NG };
    kv g[NG] = {{.name = "gain"}, {.name = "integral"}, {.name = "torque_max"}};
    ab_srcloc gw = key_loc(r, &s[GOVERNOR], where);
    if (m->rotor.speed_dof != AB_INPUT_SPEED_GOVERNED)
      ab_warn_set(r->ctx, gw, "rotor.governor has no effect unless rotor.speed_dof is governed");
    if (map_collect(r, s[GOVERNOR].val, "rotor.governor", gw, g, NG)) {
      req_num(r, &g[GAIN], "rotor.governor", gw, "N m per rad/s", NUM_GE0, &m->rotor.gov_gain);
      req_num(r, &g[INTEGRAL], "rotor.governor", gw, "N m per rad", NUM_GE0, &m->rotor.gov_integral);
      req_num(r, &g[TORQUE_MAX], "rotor.governor", gw, "N m", NUM_GT0, &m->rotor.gov_torque_max);
    }
  } else if (m->rotor.speed_dof == AB_INPUT_SPEED_GOVERNED) {
    missing(r, where, "rotor", "governor",
            "a mapping with gain [N m per rad/s], integral [N m per rad], torque_max [N m]");
  }
}

static void parse_root(rd *r, const kv *top) {
  enum { TYPE, OFFSET, PITCH_SPRING, FLAP_SPRING, LAG_SPRING, LAG_DAMPER, LAG_DAMPERS, N };
  static const char *const types[] = {"clamped", "hinged"};
  kv s[N] = {{.name = "type"},       {.name = "offset"},     {.name = "pitch_spring"}, {.name = "flap_spring"},
             {.name = "lag_spring"}, {.name = "lag_damper"}, {.name = "lag_dampers"}};
  ab_input_root *root = &r->m->root;
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  const char *P = "blade.root";
  double *hinge_vals[3] = {&root->flap_spring, &root->lag_spring, &root->lag_damper};
  const char *hinge_units[3] = {"N m/rad", "N m/rad", "N m s/rad"};
  char q[96];
  int i, t;
  root->loc = where;
  if (!map_collect(r, top->val, P, where, s, N)) return;
  if (!s[TYPE].key) {
    missing(r, where, P, "type", "clamped or hinged");
  } else if ((t = get_enum(r, &s[TYPE], P, types, 2)) >= 0) {
    root->type = t == 0 ? AB_INPUT_ROOT_CLAMPED : AB_INPUT_ROOT_HINGED;
    r->type_ok = 1;
  }
  if (req_num(r, &s[OFFSET], P, where, "m", NUM_GE0, &root->offset) == 1) {
    if (r->radius_ok && !(root->offset < r->m->rotor.radius)) {
      size_t len;
      const char *tx = scalar(s[OFFSET].val, &len);
      ab_input_diag_add(&r->d, val_loc(r, &s[OFFSET]), "blade.root.offset must be < rotor.radius = %g [m], got \"%s\"",
                        r->m->rotor.radius, ab_input_quote(tx, len, q, sizeof q));
    } else {
      r->offset_ok = 1;
    }
  }
  if (get_num(r, &s[PITCH_SPRING], P, "N m/rad", NUM_GT0, &root->pitch_spring) == 1) root->has_pitch_spring = 1;
  for (i = 0; i < 3; i++) {
    const kv *k = &s[FLAP_SPRING + i];
    if (get_num(r, k, P, hinge_units[i], NUM_GE0, hinge_vals[i]) != 1) continue;
    /* a zero spring on a clamped root is harmless (templates carry `lag_spring: 0.0`); anything else is a mistake */
    if (r->type_ok && root->type == AB_INPUT_ROOT_CLAMPED && *hinge_vals[i] != 0.0) {
      size_t len;
      const char *tx = scalar(k->val, &len);
      ab_input_diag_add(&r->d, key_loc(r, k, where),
                        "blade.root.%s applies to a hinged root only (blade.root.type is clamped), got \"%s\"", k->name,
                        ab_input_quote(tx, len, q, sizeof q));
      *hinge_vals[i] = 0.0;
    }
  }
  if (s[LAG_DAMPERS].key) parse_lag_dampers(r, &s[LAG_DAMPERS]);
}

/* blade.root.lag_dampers: one 0 (inoperative) or 1 (working) per blade. */
static void parse_lag_dampers(rd *r, const kv *k) {
  ab_input_root *root = &r->m->root;
  const int nb = r->m->rotor.blades;
  struct fy_node *raw;
  void *it = NULL;
  char q[96];
  int i = 0;
  root->dampers_loc = val_loc(r, k);
  if (fy_node_get_type(k->val) != FYNT_SEQUENCE) {
    ab_input_diag_add(&r->d, val_loc(r, k),
                      "blade.root.lag_dampers must be a list of 0 (inoperative) or 1 (working), one per blade, got %s",
                      kind_of(k->val));
    return;
  }
  const int n = fy_node_sequence_item_count(k->val);
  if (nb >= 1 && n != nb) {
    ab_input_diag_add(&r->d, val_loc(r, k),
                      "blade.root.lag_dampers must have one entry per blade (rotor.blades = %d), got %d entries", nb,
                      n);
    return;
  }
  if (n > AB_INPUT_MAX_BLADES) {
    ab_input_diag_add(&r->d, val_loc(r, k), "blade.root.lag_dampers: at most %d blades, got %d entries",
                      AB_INPUT_MAX_BLADES, n);
    return;
  }
  while ((raw = fy_node_sequence_iterate(k->val, &it)) != NULL && i < n) {
    struct fy_node *item = resolve(r, raw);
    size_t len;
    const char *t = scalar(item, &len);
    int x = -1;
    if (!t || is_null(item) || !ab_input_parse_int(t, len, &x) || (x != 0 && x != 1)) {
      if (t && !is_null(item))
        ab_input_diag_add(&r->d, node_loc(r, item, root->dampers_loc),
                          "blade.root.lag_dampers[%d] must be 0 (inoperative) or 1 (working), got \"%s\"", i,
                          ab_input_quote(t, len, q, sizeof q));
      else
        ab_input_diag_add(&r->d, node_loc(r, item, root->dampers_loc),
                          "blade.root.lag_dampers[%d] must be 0 (inoperative) or 1 (working), got %s", i,
                          kind_of(item));
      x = 1;
    }
    root->lag_dampers[i++] = x;
  }
  root->n_lag_dampers = n;
  if (r->type_ok && root->type == AB_INPUT_ROOT_CLAMPED)
    ab_input_diag_add(&r->d, key_loc(r, k, root->dampers_loc),
                      "blade.root.lag_dampers applies to a hinged root with a lag_damper (blade.root.type is clamped)");
}

static const char *const body_names[AB_INPUT_BODY_NDOF] = {"x", "y", "pitch", "roll"};
const char *ab_input_body_dof_name(ab_input_body_dof d) {
  return d >= 0 && d < AB_INPUT_BODY_NDOF ? body_names[d] : "?";
}

/* One per-dof mapping of the body block (mass, inertia, stiffness, damping): keys among the dofs `allowed`
 * (a bit mask), each for a listed dof; required = 1: every listed dof of the mask must appear. */
static void parse_body_map(rd *r, const kv *k, ab_srcloc where, const char *name, unsigned allowed,
                           const char *const units[AB_INPUT_BODY_NDOF], int required, double *vals) {
  ab_input_body *b = &r->m->body;
  kv s[AB_INPUT_BODY_NDOF];
  kv sel[AB_INPUT_BODY_NDOF];
  int idx[AB_INPUT_BODY_NDOF], ns = 0;
  char path[32], q[96];
  snprintf(path, sizeof path, "body.%s", name);
  for (int d = 0; d < AB_INPUT_BODY_NDOF; d++)
    if (allowed & (1u << d)) {
      sel[ns] = (kv){.name = body_names[d]};
      idx[ns++] = d;
    }
  if (!k->key) {
    if (!required) return;
    for (int j = 0; j < ns; j++)
      if (b->active[idx[j]]) {
        char exp[96];
        snprintf(exp, sizeof exp, "a mapping with %s: a number >= 0 [%s]", body_names[idx[j]], units[idx[j]]);
        missing(r, where, "body", name, exp);
        return;
      }
    return;
  }
  if (!map_collect(r, k->val, path, val_loc(r, k), sel, ns)) return;
  for (int j = 0; j < ns; j++) {
    const int d = idx[j];
    s[j] = sel[j];
    if (!sel[j].key) {
      if (required && b->active[d]) {
        char exp[96];
        snprintf(exp, sizeof exp, "a number >= 0 [%s]", units[d]);
        missing(r, val_loc(r, k), path, body_names[d], exp);
      }
      continue;
    }
    if (!b->active[d]) {
      size_t len;
      const char *t = scalar(sel[j].val, &len);
      ab_input_diag_add(&r->d, key_loc(r, &sel[j], where), "%s.%s = \"%s\" is given but %s is not in body.dofs", path,
                        body_names[d], t ? ab_input_quote(t, len, q, sizeof q) : "", body_names[d]);
      continue;
    }
    get_num(r, &s[j], path, units[d], NUM_GE0, &vals[d]);
  }
}

static ab_status parse_body(rd *r, const kv *top) {
  enum { DOFS, MASS, INERTIA, STIFFNESS, DAMPING, HUB_HEIGHT, N };
  kv s[N] = {{.name = "dofs"},      {.name = "mass"},    {.name = "inertia"},
             {.name = "stiffness"}, {.name = "damping"}, {.name = "hub_height"}};
  static const char *const kunits[AB_INPUT_BODY_NDOF] = {"N/m", "N/m", "N m/rad", "N m/rad"};
  static const char *const cunits[AB_INPUT_BODY_NDOF] = {"N s/m", "N s/m", "N m s/rad", "N m s/rad"};
  static const char *const munits[AB_INPUT_BODY_NDOF] = {"kg", "kg", "kg m^2", "kg m^2"};
  ab_input_body *b = &r->m->body;
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  char q[96];
  b->loc = where;
  if (!map_collect(r, top->val, "body", where, s, N)) return AB_OK;
  b->present = 1;
  if (!s[DOFS].key) {
    missing(r, where, "body", "dofs", "a list of x, y, pitch, roll");
    return AB_OK;
  }
  if (fy_node_get_type(s[DOFS].val) != FYNT_SEQUENCE || fy_node_sequence_item_count(s[DOFS].val) == 0) {
    ab_input_diag_add(&r->d, val_loc(r, &s[DOFS]), "body.dofs must be a non-empty list of x, y, pitch, roll, got %s",
                      kind_of(s[DOFS].val));
    return AB_OK;
  }
  {
    struct fy_node *raw;
    void *it = NULL;
    int i = 0;
    while ((raw = fy_node_sequence_iterate(s[DOFS].val, &it)) != NULL) {
      struct fy_node *item = resolve(r, raw);
      size_t len;
      const char *t = scalar(item, &len);
      int d = -1;
      for (int j = 0; t && j < AB_INPUT_BODY_NDOF; j++)
        if (strlen(body_names[j]) == len && memcmp(body_names[j], t, len) == 0) d = j;
      if (d < 0) {
        const char *sug = t ? ab_input_suggest(t, len, body_names, AB_INPUT_BODY_NDOF) : NULL;
        ab_input_diag_add(&r->d, node_loc(r, item, val_loc(r, &s[DOFS])),
                          "body.dofs[%d] must be one of x, y, pitch, roll, got \"%s\"%s%s%s", i,
                          t ? ab_input_quote(t, len, q, sizeof q) : kind_of(item), sug ? " (did you mean \"" : "",
                          sug ? sug : "", sug ? "\"?)" : "");
      } else if (b->active[d]) {
        ab_input_diag_add(&r->d, node_loc(r, item, val_loc(r, &s[DOFS])), "body.dofs lists %s twice", body_names[d]);
      } else {
        b->active[d] = 1;
      }
      i++;
    }
  }
  parse_body_map(r, &s[MASS], where, "mass", 0x3u, munits, 1, b->mass);
  parse_body_map(r, &s[INERTIA], where, "inertia", 0xcu, munits, 1, b->mass);
  parse_body_map(r, &s[STIFFNESS], where, "stiffness", 0xfu, kunits, 0, b->stiffness);
  parse_body_map(r, &s[DAMPING], where, "damping", 0xfu, cunits, 0, b->damping);
  if (get_num(r, &s[HUB_HEIGHT], "body", "m", NUM_ANY, &b->hub_height) == 1 && b->hub_height != 0.0 &&
      !b->active[AB_INPUT_BODY_PITCH] && !b->active[AB_INPUT_BODY_ROLL])
    ab_warn_set(r->ctx, val_loc(r, &s[HUB_HEIGHT]), "body.hub_height has no effect without pitch or roll in body.dofs");
  return AB_OK;
}

static ab_status parse_nodes(rd *r, const kv *k) {
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  ab_input_model *m = r->m;
  struct fy_node *it_n, *raw;
  void *it = NULL;
  int n, i = 0, prev = -1, all_ok = 1;
  char what[64], q[96], q2[96];
  struct fy_node **items = NULL;
  double tol;
  if (fy_node_get_type(k->val) != FYNT_SEQUENCE || is_null(k->val)) {
    ab_input_diag_add(&r->d, val_loc(r, k), "blade.nodes must be a list of radii [m], got %s", kind_of(k->val));
    return AB_OK;
  }
  n = fy_node_sequence_item_count(k->val);
  if (n < 2) {
    ab_input_diag_add(&r->d, val_loc(r, k), "blade.nodes must have at least 2 radii (root and tip) [m], got %d", n);
    return AB_OK;
  }
  AB_ALLOC(m->nodes, n);
  AB_ALLOC(items, n);
  m->n_nodes = n;
  while ((raw = fy_node_sequence_iterate(k->val, &it)) != NULL && i < n) {
    it_n = resolve(r, raw);
    items[i] = it_n;
    snprintf(what, sizeof what, "blade.nodes[%d]", i);
    if (node_num(r, it_n, node_loc(r, it_n, val_loc(r, k)), what, "m", NUM_GE0, &m->nodes[i]) == 1) {
      if (prev >= 0 && !(m->nodes[i] > m->nodes[prev])) {
        size_t l1, l2;
        const char *t1 = scalar(it_n, &l1), *t2 = scalar(items[prev], &l2);
        ab_input_diag_add(&r->d, node_loc(r, it_n, val_loc(r, k)),
                          "%s must be strictly increasing [m], got \"%s\" after \"%s\"", what,
                          ab_input_quote(t1, l1, q, sizeof q), ab_input_quote(t2, l2, q2, sizeof q2));
        all_ok = 0;
      }
      prev = i;
    } else {
      all_ok = 0;
    }
    i++;
  }
  if (all_ok && r->radius_ok && r->offset_ok) {
    size_t len;
    const char *t;
    tol = r->opts.span_rtol * m->rotor.radius;
    if (fabs(m->nodes[0] - m->root.offset) > tol) {
      t = scalar(items[0], &len);
      ab_input_diag_add(&r->d, node_loc(r, items[0], val_loc(r, k)),
                        "blade.nodes[0] must equal the root offset %g [m], got \"%s\"", m->root.offset,
                        ab_input_quote(t, len, q, sizeof q));
    } else {
      m->nodes[0] = m->root.offset;
    }
    if (fabs(m->nodes[n - 1] - m->rotor.radius) > tol) {
      t = scalar(items[n - 1], &len);
      ab_input_diag_add(&r->d, node_loc(r, items[n - 1], val_loc(r, k)),
                        "blade.nodes[%d] must equal the rotor radius %g [m], got \"%s\"", n - 1, m->rotor.radius,
                        ab_input_quote(t, len, q, sizeof q));
    } else {
      m->nodes[n - 1] = m->rotor.radius;
    }
  }
cleanup:
  ab_free(items);
  return st;
}

static ab_status parse_point_masses(rd *r, const kv *k) {
  enum { R, MASS, CG, IF, IL, IT, N };
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  ab_input_model *m = r->m;
  struct fy_node *item, *raw;
  void *it = NULL;
  int n, i = 0;
  char path[64], q[96];
  if (is_null(k->val)) return AB_OK;
  if (fy_node_get_type(k->val) != FYNT_SEQUENCE) {
    ab_input_diag_add(&r->d, val_loc(r, k), "blade.point_masses must be a list of {r, mass, ...} mappings, got %s",
                      kind_of(k->val));
    return AB_OK;
  }
  n = fy_node_sequence_item_count(k->val);
  if (n == 0) return AB_OK;
  AB_ALLOC(m->point_masses, n);
  m->n_point_masses = n;
  while ((raw = fy_node_sequence_iterate(k->val, &it)) != NULL && i < n) {
    item = resolve(r, raw);
    kv s[N] = {{.name = "r"},      {.name = "mass"},  {.name = "cg_offset"},
               {.name = "I_flap"}, {.name = "I_lag"}, {.name = "I_torsion"}};
    ab_input_point_mass *pm = &m->point_masses[i];
    ab_srcloc where = node_loc(r, item, val_loc(r, k));
    snprintf(path, sizeof path, "blade.point_masses[%d]", i);
    pm->loc = where;
    i++;
    if (!map_collect(r, item, path, where, s, N)) continue;
    if (req_num(r, &s[R], path, where, "m", NUM_ANY, &pm->r) == 1 && r->radius_ok && r->offset_ok) {
      double tol = r->opts.span_rtol * m->rotor.radius;
      if (pm->r < m->root.offset - tol || pm->r > m->rotor.radius + tol) {
        size_t len;
        const char *t = scalar(s[R].val, &len);
        ab_input_diag_add(
            &r->d, val_loc(r, &s[R]),
            "%s.r must lie on the blade, between the root offset %g and the rotor radius %g [m], got \"%s\"", path,
            m->root.offset, m->rotor.radius, ab_input_quote(t, len, q, sizeof q));
      }
    }
    req_num(r, &s[MASS], path, where, "kg", NUM_GT0, &pm->mass);
    get_num(r, &s[CG], path, "m", NUM_ANY, &pm->cg_offset);
    get_num(r, &s[IF], path, "kg m^2", NUM_GE0, &pm->I_flap);
    get_num(r, &s[IL], path, "kg m^2", NUM_GE0, &pm->I_lag);
    get_num(r, &s[IT], path, "kg m^2", NUM_GE0, &pm->I_torsion);
  }
cleanup:
  return st;
}

static ab_status parse_damping(rd *r, const kv *top) {
  enum { MODEL, RATIO, ETA, LAMBDA, F1, Z1, F2, Z2, N };
  static const char *const models[] = {"none", "modal", "rayleigh"};
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  kv s[N] = {{.name = "model"}, {.name = "ratio"}, {.name = "eta"}, {.name = "lambda"},
             {.name = "f1"},    {.name = "zeta1"}, {.name = "f2"},  {.name = "zeta2"}};
  ab_input_damping *dm = &r->m->structure.damping;
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  const char *P = "structure.damping";
  int model, i;
  dm->loc = where;
  if (!map_collect(r, top->val, P, where, s, N)) return AB_OK;
  if (!s[MODEL].key) {
    missing(r, where, P, "model", "none, modal or rayleigh");
    return AB_OK;
  }
  model = get_enum(r, &s[MODEL], P, models, 3);
  if (model < 0) return AB_OK;
  dm->model = model == 0 ? AB_INPUT_DAMPING_NONE : model == 1 ? AB_INPUT_DAMPING_MODAL : AB_INPUT_DAMPING_RAYLEIGH;
  for (i = RATIO; i < N; i++) { /* keys that belong to another model */
    int mine = (i == RATIO) ? (model == 1) : (model == 2);
    if (s[i].key && !mine)
      ab_input_diag_add(&r->d, key_loc(r, &s[i], where), "%s.%s is for model %s, not %s", P, s[i].name,
                        i == RATIO ? "modal" : "rayleigh", models[model]);
  }
  if (model == 1) {
    struct fy_node *v = s[RATIO].val;
    if (!s[RATIO].key) {
      missing(r, where, P, "ratio", "a damping ratio in [0, 1) [-] or a list of them, one per mode");
    } else if (fy_node_get_type(v) == FYNT_SEQUENCE && !is_null(v)) {
      struct fy_node *item, *raw;
      void *it = NULL;
      int n = fy_node_sequence_item_count(v), j = 0;
      char what[64];
      if (n < 1) {
        ab_input_diag_add(&r->d, val_loc(r, &s[RATIO]), "%s.ratio must list at least one damping ratio [-]", P);
        return AB_OK;
      }
      AB_ALLOC(dm->ratio, n);
      dm->n_ratio = n;
      while ((raw = fy_node_sequence_iterate(v, &it)) != NULL && j < n) {
        item = resolve(r, raw);
        snprintf(what, sizeof what, "%s.ratio[%d]", P, j);
        node_num(r, item, node_loc(r, item, val_loc(r, &s[RATIO])), what, "-", NUM_RATIO, &dm->ratio[j]);
        j++;
      }
    } else {
      double x;
      if (get_num(r, &s[RATIO], P, "-", NUM_RATIO, &x) == 1) {
        AB_ALLOC(dm->ratio, 1);
        dm->ratio[0] = x;
        dm->n_ratio = 1;
      }
    }
  } else if (model == 2) {
    int direct = s[ETA].key || s[LAMBDA].key;
    int pairs = s[F1].key || s[Z1].key || s[F2].key || s[Z2].key;
    if (direct && pairs) {
      ab_input_diag_add(&r->d, where, "%s: give eta and lambda, or f1, zeta1, f2 and zeta2, not both", P);
    } else if (!direct && !pairs) {
      ab_input_diag_add(&r->d, where,
                        "%s: rayleigh needs eta [1/s] and lambda [s], or f1 [Hz], zeta1, f2 [Hz] and zeta2", P);
    } else if (direct) {
      req_num(r, &s[ETA], P, where, "1/s", NUM_GE0, &dm->eta);
      req_num(r, &s[LAMBDA], P, where, "s", NUM_GE0, &dm->lambda);
    } else {
      int ok = 0;
      ok += req_num(r, &s[F1], P, where, "Hz", NUM_GT0, &dm->f1) == 1;
      ok += req_num(r, &s[Z1], P, where, "-", NUM_RATIO, &dm->zeta1) == 1;
      ok += req_num(r, &s[F2], P, where, "Hz", NUM_GT0, &dm->f2) == 1;
      ok += req_num(r, &s[Z2], P, where, "-", NUM_RATIO, &dm->zeta2) == 1;
      dm->rayleigh_from_pairs = 1;
      if (ok == 4 && dm->f1 == dm->f2) {
        size_t len;
        char q[96];
        const char *t = scalar(s[F2].val, &len);
        ab_input_diag_add(&r->d, val_loc(r, &s[F2]), "%s.f2 must differ from f1 = %g [Hz], got \"%s\"", P, dm->f1,
                          ab_input_quote(t, len, q, sizeof q));
      } else if (ok == 4) {
        /* seed 004 eq 6: zeta = eta / (2 w) + lambda w / 2 at w1 = 2 pi f1 and w2 = 2 pi f2 */
        double w1 = 2.0 * AB_PI * dm->f1, w2 = 2.0 * AB_PI * dm->f2, den = w2 * w2 - w1 * w1;
        dm->lambda = 2.0 * (dm->zeta2 * w2 - dm->zeta1 * w1) / den;
        dm->eta = 2.0 * w1 * w2 * (dm->zeta1 * w2 - dm->zeta2 * w1) / den;
        if (dm->eta < 0 || dm->lambda < 0)
          ab_input_diag_add(&r->d, where,
                            "%s: the pairs (f1, zeta1) and (f2, zeta2) give a negative Rayleigh coefficient "
                            "(eta = %g 1/s, lambda = %g s), expected zeta2/zeta1 between f1/f2 and f2/f1",
                            P, dm->eta, dm->lambda);
      }
    }
  }
cleanup:
  return st;
}

static ab_status parse_structure(rd *r, const kv *top) {
  enum { H, FACTORS, DAMPING, N };
  enum { FL, LG, TO, AX, MA, DA, NF };
  kv s[N] = {{.name = "stiffness_factor"}, {.name = "factors"}, {.name = "damping"}};
  kv f[NF] = {{.name = "flap"},  {.name = "lag"},  {.name = "torsion"},
              {.name = "axial"}, {.name = "mass"}, {.name = "damping"}};
  ab_input_structure *S = &r->m->structure;
  double *fv[NF] = {&S->f_flap, &S->f_lag, &S->f_torsion, &S->f_axial, &S->f_mass, &S->f_damping};
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  int i;
  S->loc = where;
  if (!map_collect(r, top->val, "structure", where, s, N)) return AB_OK;
  get_num(r, &s[H], "structure", "-", NUM_GT0, &S->stiffness_factor);
  if (s[FACTORS].key && map_collect(r, s[FACTORS].val, "structure.factors", key_loc(r, &s[FACTORS], where), f, NF)) {
    for (i = 0; i < NF; i++) get_num(r, &f[i], "structure.factors", "-", i == DA ? NUM_GE0 : NUM_GT0, fv[i]);
  }
  if (s[DAMPING].key) return parse_damping(r, &s[DAMPING]);
  return AB_OK;
}

static void parse_reduction(rd *r, const kv *top) {
  enum { MODES, MAXPR, N };
  kv s[N] = {{.name = "modes"}, {.name = "max_per_rev"}};
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  r->m->reduction.loc = where;
  if (!map_collect(r, top->val, "reduction", where, s, N)) return;
  if (s[MODES].key && s[MAXPR].key)
    not_both(r, &s[MODES], &s[MAXPR], "reduction", "(a mode count)", "(a per-rev cut-off)");
  else if (s[MODES].key)
    get_int(r, &s[MODES], "reduction", 1, &r->m->reduction.modes);
  else if (s[MAXPR].key)
    get_num(r, &s[MAXPR], "reduction", "per rev", NUM_GT0, &r->m->reduction.max_per_rev);
  else
    ab_input_diag_add(&r->d, where,
                      "missing modes in reduction, expected modes (an integer >= 1) or max_per_rev (> 0)");
}

static ab_status parse_airfoils(rd *r, const kv *k) {
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  ab_input_aero *a = &r->m->aero;
  struct fy_node_pair *p;
  void *it = NULL;
  int n, i = 0, j;
  char q[96];
  if (is_null(k->val) || fy_node_get_type(k->val) != FYNT_MAPPING) {
    ab_input_diag_add(&r->d, val_loc(r, k), "aero.airfoils must be a mapping of airfoil names to C81 files, got %s",
                      kind_of(k->val));
    return AB_OK;
  }
  n = fy_node_mapping_item_count(k->val);
  if (n < 1) {
    ab_input_diag_add(&r->d, val_loc(r, k), "aero.airfoils must name at least one airfoil (name: file.c81)");
    return AB_OK;
  }
  AB_ALLOC(a->airfoils, n);
  while ((p = fy_node_mapping_iterate(k->val, &it)) != NULL && i < n) {
    struct fy_node *key = fy_node_pair_key(p), *val = resolve(r, fy_node_pair_value(p));
    ab_srcloc kl = node_loc(r, key, val_loc(r, k));
    size_t kl_len, vl;
    const char *kt = scalar(key, &kl_len), *vt = scalar(val, &vl);
    int dup = -1, e = 0;
    if (!kt || kl_len == 0) {
      ab_input_diag_add(&r->d, kl, "aero.airfoils keys must be airfoil names, got %s", kind_of(key));
      continue;
    }
    ab_input_quote(kt, kl_len, q, sizeof q);
    for (j = 0; j < a->n_airfoils; j++)
      if (strlen(a->airfoils[j].name) == kl_len && memcmp(a->airfoils[j].name, kt, kl_len) == 0) dup = j;
    if (dup >= 0) {
      ab_input_diag_add(&r->d, kl, "duplicate key \"%s\" in aero.airfoils (first at line %d)", q,
                        a->airfoils[dup].loc.line);
      continue;
    }
    if (!vt || is_null(val) || vl == 0) {
      ab_input_diag_add(&r->d, node_loc(r, val, kl), "aero.airfoils.%s must be a C81 file name, got %s", q,
                        kind_of(val));
      continue;
    }
    {
      ab_input_airfoil_ref *af = &a->airfoils[a->n_airfoils];
      char *rel;
      AB_ALLOC(af->name, kl_len + 1);
      memcpy(af->name, kt, kl_len);
      a->n_airfoils++; /* counted now so that destroy frees the name */
      af->loc = kl;
      AB_ALLOC(rel, vl + 1);
      memcpy(rel, vt, vl);
      af->path = ab_input_path_join(ctx, r->m->dir, rel);
      ab_free(rel);
      if (!af->path) {
        st = AB_E_NOMEM;
        goto cleanup;
      }
      if (access(af->path, R_OK) != 0) {
        e = errno;
        ab_input_diag_add_code(&r->d, AB_E_IO, node_loc(r, val, kl), "cannot read airfoil table \"%s\": %s", af->path,
                               strerror(e));
      }
    }
    i++;
  }
cleanup:
  return st;
}

static ab_status parse_aero(rd *r, const kv *top) {
  enum { STATIONS, AIRFOILS, LINEAR, TIP_LOSS, INFLOW, GROUND, N };
  enum { CLA, CL0, CD0, CD1, CD2, CM0, NL };
  enum { MODEL, HARM, POLY, NI };
  static const char *const models[] = {"uniform", "peters-haquang", "peters-he"};
  ab_status st = AB_OK;
  kv s[N] = {{.name = "stations"}, {.name = "airfoils"}, {.name = "linear"},
             {.name = "tip_loss"}, {.name = "inflow"},   {.name = "ground_height"}};
  ab_input_aero *a = &r->m->aero;
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  a->present = 1;
  a->loc = where;
  if (!map_collect(r, top->val, "aero", where, s, N)) return AB_OK;
  get_int(r, &s[STATIONS], "aero", 1, &a->stations);
  if (s[AIRFOILS].key && s[LINEAR].key) {
    not_both(r, &s[AIRFOILS], &s[LINEAR], "aero", "(C81 tables)", "(analytic coefficients)");
  } else if (s[AIRFOILS].key) {
    AB_TRY(parse_airfoils(r, &s[AIRFOILS]));
  } else if (s[LINEAR].key) {
    kv l[NL] = {{.name = "cl_alpha"}, {.name = "cl0"}, {.name = "cd0"},
                {.name = "cd1"},      {.name = "cd2"}, {.name = "cm0"}};
    ab_srcloc lw = key_loc(r, &s[LINEAR], where);
    const char *P = "aero.linear";
    if (map_collect(r, s[LINEAR].val, P, lw, l, NL)) {
      a->has_linear = 1;
      r->aero_linear = 1;
      req_num(r, &l[CLA], P, lw, "1/rad", NUM_GT0, &a->cl_alpha);
      get_num(r, &l[CL0], P, "-", NUM_ANY, &a->cl0);
      get_num(r, &l[CD0], P, "-", NUM_GE0, &a->cd0);
      get_num(r, &l[CD1], P, "1/rad", NUM_ANY, &a->cd1);
      get_num(r, &l[CD2], P, "1/rad^2", NUM_GE0, &a->cd2);
      get_num(r, &l[CM0], P, "-", NUM_ANY, &a->cm0);
    }
  }
  if (s[TIP_LOSS].key) {
    if (scalar_is(s[TIP_LOSS].val, "prandtl")) {
      a->tip_loss_prandtl = 1;
    } else {
      size_t len;
      const char *t = scalar(s[TIP_LOSS].val, &len);
      double x;
      char q[96];
      if (t && !is_null(s[TIP_LOSS].val) && ab_input_parse_double(t, len, &x) == AB_INPUT_NUM_OK && x > 0 && x <= 1)
        a->tip_loss_B = x;
      else if (t && !is_null(s[TIP_LOSS].val))
        ab_input_diag_add(&r->d, val_loc(r, &s[TIP_LOSS]),
                          "aero.tip_loss must be a factor B in (0, 1] [-] or \"prandtl\", got \"%s\"",
                          ab_input_quote(t, len, q, sizeof q));
      else
        ab_input_diag_add(&r->d, val_loc(r, &s[TIP_LOSS]),
                          "aero.tip_loss must be a factor B in (0, 1] [-] or \"prandtl\", got %s",
                          kind_of(s[TIP_LOSS].val));
    }
  }
  if (s[INFLOW].key) {
    kv in[NI] = {{.name = "model"}, {.name = "harmonics"}, {.name = "polynomials"}};
    ab_srcloc iw = key_loc(r, &s[INFLOW], where);
    a->inflow_loc = iw;
    if (map_collect(r, s[INFLOW].val, "aero.inflow", iw, in, NI)) {
      int model = -1, i;
      if (!in[MODEL].key)
        missing(r, iw, "aero.inflow", "model", "uniform, peters-haquang or peters-he");
      else
        model = get_enum(r, &in[MODEL], "aero.inflow", models, 3);
      if (model >= 0)
        a->inflow = model == 0   ? AB_INPUT_INFLOW_UNIFORM
                    : model == 1 ? AB_INPUT_INFLOW_PETERS_HAQUANG
                                 : AB_INPUT_INFLOW_PETERS_HE;
      get_int(r, &in[HARM], "aero.inflow", 0, &a->harmonics);
      get_int(r, &in[POLY], "aero.inflow", 1, &a->polynomials);
      /* a value other than the default on another model is likely a mistake (the default is template text,
       * as in many model files): say it is ignored */
      for (i = HARM; i <= POLY; i++)
        if (in[i].key && model >= 0 && model != 2 && (i == HARM ? a->harmonics : a->polynomials) != 4)
          ab_warn_set(r->ctx, key_loc(r, &in[i], iw), "aero.inflow.%s applies to peters-he only; ignored for %s",
                      in[i].name, models[model]);
    }
  }
  get_num(r, &s[GROUND], "aero", "R", NUM_GE0, &a->ground_height);
cleanup:
  return st;
}

static void parse_operating(rd *r, const kv *top) {
  enum { RHO, A, MU, TILT, COLL, CC, CS, TRIM, N };
  kv s[N] = {{.name = "density"},    {.name = "sound_speed"}, {.name = "mu"},       {.name = "shaft_tilt"},
             {.name = "collective"}, {.name = "cyclic_c"},    {.name = "cyclic_s"}, {.name = "trim"}};
  ab_input_operating *o = &r->m->operating;
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  const char *P = "operating";
  double *ang[4] = {&o->shaft_tilt, &o->collective, &o->cyclic_c, &o->cyclic_s};
  double x;
  int i;
  o->loc = where;
  if (!map_collect(r, top->val, P, where, s, N)) return;
  get_num(r, &s[RHO], P, "kg/m^3", NUM_GT0, &o->density);
  get_num(r, &s[A], P, "m/s", NUM_GT0, &o->sound_speed);
  get_num(r, &s[MU], P, "-", NUM_GE0, &o->mu);
  for (i = 0; i < 4; i++)
    if (get_num(r, &s[TILT + i], P, "deg", NUM_ANY, &x) == 1) *ang[i] = x * AB_DEG;
  if (s[TRIM].key) {
    kv t[1] = {{.name = "ct"}};
    ab_srcloc tw = key_loc(r, &s[TRIM], where);
    if (map_collect(r, s[TRIM].val, "operating.trim", tw, t, 1) &&
        req_num(r, &t[0], "operating.trim", tw, "-", NUM_GT0, &o->trim_ct) == 1)
      o->has_trim = 1;
  }
}

static void parse_simulation(rd *r, const kv *top) {
  enum { DPSI, REVS, N };
  kv s[N] = {{.name = "dpsi"}, {.name = "revs"}};
  ab_srcloc where = key_loc(r, top, AB_SRCLOC_NONE);
  double x;
  r->m->simulation.loc = where;
  if (!map_collect(r, top->val, "simulation", where, s, N)) return;
  if (get_num(r, &s[DPSI], "simulation", "deg", NUM_GT0, &x) == 1) r->m->simulation.dpsi = x * AB_DEG;
  get_int(r, &s[REVS], "simulation", 1, &r->m->simulation.revs);
}

/* Inline table: {columns: [...], rows: [[...], ...]} */
static ab_status parse_inline_sections(rd *r, const kv *k, const ab_input_sec_rules *rules) {
  enum { COLS, ROWS, N };
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  kv s[N] = {{.name = "columns"}, {.name = "rows"}};
  ab_srcloc where = key_loc(r, k, AB_SRCLOC_NONE);
  const char *P = "blade.sections";
  ab_input_cell *head = NULL, *cells = NULL;
  int *row_start = NULL;
  ab_srcloc *row_loc = NULL;
  ab_input_table t = {0};
  struct fy_node *item, *row, *raw;
  void *it = NULL;
  int ncol, nrow, j, i, nc = 0;
  if (!map_collect(r, k->val, P, where, s, N)) return AB_OK;
  if (!s[COLS].key) missing(r, where, P, "columns", "a list of column names (r, mass, EI_flap, ...)");
  if (!s[ROWS].key) missing(r, where, P, "rows", "a list of rows, one list of values per station");
  if (!s[COLS].key || !s[ROWS].key) return AB_OK;
  if (fy_node_get_type(s[COLS].val) != FYNT_SEQUENCE || is_null(s[COLS].val)) {
    ab_input_diag_add(&r->d, val_loc(r, &s[COLS]), "%s.columns must be a list of column names, got %s", P,
                      kind_of(s[COLS].val));
    return AB_OK;
  }
  if (fy_node_get_type(s[ROWS].val) != FYNT_SEQUENCE || is_null(s[ROWS].val)) {
    ab_input_diag_add(&r->d, val_loc(r, &s[ROWS]), "%s.rows must be a list of rows, got %s", P, kind_of(s[ROWS].val));
    return AB_OK;
  }
  ncol = fy_node_sequence_item_count(s[COLS].val);
  nrow = fy_node_sequence_item_count(s[ROWS].val);
  AB_ALLOC(head, ncol > 0 ? ncol : 1);
  j = 0;
  while ((raw = fy_node_sequence_iterate(s[COLS].val, &it)) != NULL && j < ncol) {
    item = resolve(r, raw);
    ab_input_cell *c = &head[j++];
    c->loc = node_loc(r, item, val_loc(r, &s[COLS]));
    c->text = scalar(item, &c->len);
    if (!c->text) {
      ab_input_diag_add(&r->d, c->loc, "%s.columns[%d] must be a column name, got %s", P, j - 1, kind_of(item));
      c->reported = 1;
    }
  }
  /* cells: at most ncol per row are kept (a longer row is reported from its count) */
  {
    size_t total = 0;
    it = NULL;
    while ((raw = fy_node_sequence_iterate(s[ROWS].val, &it)) != NULL) {
      row = fy_node_is_alias(raw) ? fy_node_resolve_alias(raw) : raw; /* counted only: reported below */
      if (!row) row = raw;
      total += fy_node_get_type(row) == FYNT_SEQUENCE && !is_null(row) ? (size_t)fy_node_sequence_item_count(row)
                                                                       : (size_t)ncol;
    }
    AB_ALLOC(cells, total > 0 ? total : 1);
  }
  AB_ALLOC(row_start, nrow + 1);
  AB_ALLOC(row_loc, nrow > 0 ? nrow : 1);
  it = NULL;
  i = 0;
  while ((raw = fy_node_sequence_iterate(s[ROWS].val, &it)) != NULL && i < nrow) {
    row = resolve(r, raw);
    row_start[i] = nc;
    row_loc[i] = node_loc(r, row, val_loc(r, &s[ROWS]));
    if (fy_node_get_type(row) != FYNT_SEQUENCE || is_null(row)) {
      ab_input_diag_add(&r->d, row_loc[i], "%s.rows[%d] must be a list of values, one per column, got %s", P, i,
                        kind_of(row));
      for (j = 0; j < ncol; j++) cells[nc++].reported = 1;
    } else {
      void *it2 = NULL;
      struct fy_node *cn;
      j = 0;
      while ((cn = fy_node_sequence_iterate(row, &it2)) != NULL) {
        cn = resolve(r, cn);
        ab_input_cell *c = &cells[nc++];
        c->loc = node_loc(r, cn, row_loc[i]);
        c->text = scalar(cn, &c->len);
        if (!c->text || is_null(cn)) {
          if (j < ncol && !head[j].reported)
            ab_input_diag_add(&r->d, c->loc, "%s.rows[%d][%d] (column %.*s) must be a single value, got %s", P, i, j,
                              (int)head[j].len, head[j].text, kind_of(cn));
          else
            ab_input_diag_add(&r->d, c->loc, "%s.rows[%d][%d] must be a single value, got %s", P, i, j, kind_of(cn));
          c->reported = 1;
        }
        j++;
      }
    }
    i++;
  }
  row_start[i] = nc;
  t.ncol = ncol;
  t.head = head;
  t.head_loc = val_loc(r, &s[COLS]);
  t.nrow = i;
  t.row_start = row_start;
  t.cells = cells;
  t.row_loc = row_loc;
  st = ab_input_sections_build(&r->d, &t, rules, &r->m->sections);
  if (st == AB_E_INPUT) st = AB_OK; /* reported */
cleanup:
  ab_free(head);
  ab_free(cells);
  ab_free(row_start);
  ab_free(row_loc);
  return st;
}

/* {beamdyn: FILE, shear: elastic|rigid}: a BeamDyn primary or blade file (input/beamdyn.c), relative to the model
 * file (issue 15) */
static ab_status parse_beamdyn_sections(rd *r, const kv *k, const ab_input_sec_rules *rules) {
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  kv s[2] = {{.name = "beamdyn"}, {.name = "shear"}};
  char *rel = NULL, *path = NULL;
  int rigid = 0;
  if (!map_collect(r, k->val, "blade.sections", key_loc(r, k, AB_SRCLOC_NONE), s, 2)) return AB_OK;
  if (s[1].key) {
    size_t n;
    const char *w = fy_node_get_type(s[1].val) == FYNT_SCALAR ? scalar(s[1].val, &n) : NULL;
    if (w && n == 5 && memcmp(w, "rigid", 5) == 0)
      rigid = 1;
    else if (!(w && n == 7 && memcmp(w, "elastic", 7) == 0)) {
      char q[64];
      ab_input_diag_add(&r->d, val_loc(r, &s[1]), "blade.sections.shear must be elastic or rigid, got %s%s%s",
                        w ? "\"" : "", w ? ab_input_quote(w, n, q, sizeof q) : kind_of(s[1].val), w ? "\"" : "");
      return AB_OK;
    }
  }
  if (fy_node_get_type(s[0].val) != FYNT_SCALAR || is_null(s[0].val)) {
    ab_input_diag_add(&r->d, val_loc(r, &s[0]), "blade.sections.beamdyn must be a BeamDyn file name, got %s",
                      kind_of(s[0].val));
    return AB_OK;
  }
  if (!rules->have_span) return AB_OK; /* rotor.radius or blade.root.offset is wrong: reported already */
  size_t len;
  const char *t = scalar(s[0].val, &len);
  AB_ALLOC(rel, len + 1);
  memcpy(rel, t, len);
  path = ab_input_path_join(ctx, r->m->dir, rel);
  AB_CHECK(path, AB_E_NOMEM, "out of memory");
  st = ab_input_beamdyn_read_sections(&r->d, path, val_loc(r, &s[0]), rules, &r->m->sections);
  r->m->sections.shear_rigid = rigid;
  if (st == AB_E_INPUT || st == AB_E_IO) st = AB_OK; /* reported */
cleanup:
  ab_free(rel);
  ab_free(path);
  return st;
}

static ab_status parse_sections(rd *r, const kv *k) {
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  ab_input_model *m = r->m;
  ab_input_sec_rules rules = {0};
  const char **names = NULL;
  char *rel = NULL, *path = NULL;
  int i;
  m->sections.loc = key_loc(r, k, AB_SRCLOC_NONE);
  if (r->radius_ok && r->offset_ok) {
    rules.have_span = 1;
    rules.root = m->root.offset;
    rules.tip = m->rotor.radius;
    rules.rtol = r->opts.span_rtol;
  }
  if (m->aero.n_airfoils > 0) {
    AB_ALLOC(names, m->aero.n_airfoils);
    for (i = 0; i < m->aero.n_airfoils; i++) names[i] = m->aero.airfoils[i].name;
    rules.check_airfoils = 1;
    rules.n_airfoils = m->aero.n_airfoils;
    rules.airfoil_names = names;
    rules.need_chord = 1;
    rules.chord_why = "aero.airfoils";
  } else if (r->aero_linear) {
    rules.need_chord = 1;
    rules.chord_why = "aero.linear";
  }
  if (fy_node_get_type(k->val) == FYNT_MAPPING && !is_null(k->val) &&
      fy_node_mapping_lookup_by_string(k->val, "beamdyn", FY_NT)) {
    AB_TRY(parse_beamdyn_sections(r, k, &rules));
  } else if (fy_node_get_type(k->val) == FYNT_MAPPING && !is_null(k->val)) {
    AB_TRY(parse_inline_sections(r, k, &rules));
  } else if (fy_node_get_type(k->val) == FYNT_SCALAR && !is_null(k->val)) {
    size_t len;
    const char *t = scalar(k->val, &len);
    AB_ALLOC(rel, len + 1);
    memcpy(rel, t, len);
    path = ab_input_path_join(ctx, m->dir, rel);
    if (!path) {
      st = AB_E_NOMEM;
      goto cleanup;
    }
    st = ab_input_sections_read_csv(&r->d, path, val_loc(r, k), &rules, &m->sections);
    if (st == AB_E_INPUT || st == AB_E_IO) st = AB_OK; /* reported */
    AB_TRY(st);
  } else {
    ab_input_diag_add(&r->d, val_loc(r, k),
                      "blade.sections must be a CSV file name or {columns: [...], rows: [[...], ...]}, got %s",
                      kind_of(k->val));
  }
cleanup:
  ab_free(names);
  ab_free(rel);
  ab_free(path);
  return st;
}

static ab_status parse_blade(rd *r, const kv *top, kv *sections_out) {
  enum { ROOT, PITCH, ELEMENTS, NODES, SECTIONS, POINT_MASSES, N };
  ab_status st = AB_OK;
  kv s[N] = {{.name = "root"},  {.name = "pitch"},    {.name = "elements"},
             {.name = "nodes"}, {.name = "sections"}, {.name = "point_masses"}};
  ab_srcloc where = key_loc(r, top, (ab_srcloc){r->file, 1, 1});
  double x;
  if (!top->key) {
    missing(r, where, "", "blade", "a mapping with root, elements or nodes, and sections");
    return AB_OK;
  }
  if (!map_collect(r, top->val, "blade", where, s, N)) return AB_OK;
  if (!s[ROOT].key)
    missing(r, where, "blade", "root", "a mapping with type and offset");
  else
    parse_root(r, &s[ROOT]);
  if (get_num(r, &s[PITCH], "blade", "deg", NUM_ANY, &x) == 1) r->m->pitch = x * AB_DEG;
  if (s[ELEMENTS].key && s[NODES].key) {
    not_both(r, &s[ELEMENTS], &s[NODES], "blade", "(a uniform mesh)", "(explicit node radii [m])");
  } else if (s[ELEMENTS].key) {
    r->m->mesh_loc = key_loc(r, &s[ELEMENTS], where);
    get_int(r, &s[ELEMENTS], "blade", 1, &r->m->n_elements);
  } else if (s[NODES].key) {
    r->m->mesh_loc = key_loc(r, &s[NODES], where);
    AB_TRY(parse_nodes(r, &s[NODES]));
  } else {
    ab_input_diag_add(
        &r->d, where,
        "missing blade mesh in blade, expected elements (an integer >= 1) or nodes (a list of radii [m])");
  }
  if (!s[SECTIONS].key) missing(r, where, "blade", "sections", "a CSV file name or an inline table");
  *sections_out = s[SECTIONS];
  if (s[POINT_MASSES].key) AB_TRY(parse_point_masses(r, &s[POINT_MASSES]));
cleanup:
  return st;
}

static ab_status parse_model(rd *r, struct fy_node *root) {
  enum { NAME, ROTOR, BLADE, STRUCTURE, REDUCTION, AERO, OPERATING, SIMULATION, BODY, N };
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  kv s[N] = {{.name = "name"},      {.name = "rotor"},      {.name = "blade"},
             {.name = "structure"}, {.name = "reduction"},  {.name = "aero"},
             {.name = "operating"}, {.name = "simulation"}, {.name = "body"}};
  kv sections = {.name = "sections"};
  ab_srcloc top = {r->file, 1, 1};
  if (is_null(root)) {
    ab_input_diag_add(&r->d, top, "the model file is empty, expected a mapping with rotor, blade, ...");
    return AB_OK;
  }
  if (!map_collect(r, root, "", top, s, N)) return AB_OK;
  if (s[NAME].key) {
    size_t len;
    const char *t = scalar(s[NAME].val, &len);
    if (!t)
      ab_input_diag_add(&r->d, val_loc(r, &s[NAME]), "name must be a text, got %s", kind_of(s[NAME].val));
    else if (!is_null(s[NAME].val)) {
      ab_free(r->m->name);
      r->m->name = NULL;
      AB_ALLOC(r->m->name, len + 1);
      memcpy(r->m->name, t, len);
    }
  }
  parse_rotor(r, &s[ROTOR]);
  AB_TRY(parse_blade(r, &s[BLADE], &sections));
  if (s[STRUCTURE].key) AB_TRY(parse_structure(r, &s[STRUCTURE]));
  if (s[REDUCTION].key) parse_reduction(r, &s[REDUCTION]);
  if (s[AERO].key) AB_TRY(parse_aero(r, &s[AERO]));
  if (s[OPERATING].key) parse_operating(r, &s[OPERATING]);
  if (s[SIMULATION].key) parse_simulation(r, &s[SIMULATION]);
  if (s[BODY].key) AB_TRY(parse_body(r, &s[BODY]));
  if (sections.key) AB_TRY(parse_sections(r, &sections)); /* last: needs the span and aero.airfoils */
  if (r->d.n_err == 0) speed_plausibility(r);
cleanup:
  return st;
}

/* Plausibility of the rotor speed (warnings, on a model read without errors; docs/input-format.md "Plausibility"):
 * hover tip Mach M = Omega R / sound_speed. M > 1: supersonic tips; M < 0.1 (below ~34 m/s) at a non-zero speed is
 * flagged only when the number read in the other unit gives 0.3 <= M <= 1 (a helicopter-like tip speed). Either
 * way, when the number read in the other unit (rpm for `speed`, rad/s for `speed_rpm`) gives 0.05 <= M <= 1, the
 * warning suggests that key: `speed: 424` for a 4.912 m rotor is 2083 m/s, `speed_rpm: 424` 218 m/s. */
#define AB_INPUT_MACH_LOW 0.1
static void speed_plausibility(rd *r) {
  const ab_input_model *m = r->m;
  const double R = m->rotor.radius, a = m->operating.sound_speed, V = m->rotor.omega * R, M = V / a;
  double Vo, Mo;
  const char *key, *other, *unit, *ounit;
  char hint[160] = "";
  if (r->speed_unit == 0 || !(m->rotor.omega > 0) || !(R > 0) || !(a > 0)) return;
  key = r->speed_unit == 1 ? "speed_rpm" : "speed";
  unit = r->speed_unit == 1 ? "rpm" : "rad/s";
  other = r->speed_unit == 1 ? "speed" : "speed_rpm";
  ounit = r->speed_unit == 1 ? "rad/s" : "rpm";
  Vo = r->speed_unit == 1 ? r->speed_num * R : r->speed_num * AB_RPM * R; /* the number in the other unit */
  Mo = Vo / a;
  if (Mo >= 0.05 && Mo <= 1.0)
    snprintf(hint, sizeof hint, ": did you mean %s: %.6g (%s; tip speed %.4g m/s, Mach %.3g)?", other, r->speed_num,
             ounit, Vo, Mo);
  if (M > 1.0) {
    ab_warn_set(r->ctx, m->rotor.omega_loc,
                "rotor %s %.6g [%s] gives a tip speed Omega R = %.4g m/s, tip Mach number %.3g at sound speed %.4g "
                "m/s (supersonic tips)%s",
                key, r->speed_num, unit, V, M, a, hint[0] ? hint : ": check the rotor speed and radius");
  } else if (M < AB_INPUT_MACH_LOW && Mo >= 0.3 && Mo <= 1.0) {
    ab_warn_set(r->ctx, m->rotor.omega_loc,
                "rotor %s %.6g [%s] gives a tip speed Omega R = %.4g m/s, tip Mach number %.3g, unusually slow%s", key,
                r->speed_num, unit, V, M, hint);
  }
}

/* ---------------------------------------------------------------------------------------------
 * Entry points */

void ab_input_opts_default(ab_input_opts *opts) {
  if (!opts) return;
  memset(opts, 0, sizeof *opts);
  opts->span_rtol = 1e-9;
}

void ab_input_model_destroy(ab_input_model **model) {
  ab_input_model *m;
  int i;
  if (!model || !*model) return;
  m = *model;
  ab_free(m->path);
  ab_free(m->dir);
  ab_free(m->name);
  ab_free(m->nodes);
  ab_input_sections_clear(&m->sections);
  ab_free(m->point_masses);
  ab_free(m->structure.damping.ratio);
  if (m->aero.airfoils) {
    for (i = 0; i < m->aero.n_airfoils; i++) {
      ab_free(m->aero.airfoils[i].name);
      ab_free(m->aero.airfoils[i].path);
    }
    ab_free(m->aero.airfoils);
  }
  ab_free(m);
  *model = NULL;
}

static ab_status model_new(ab_ctx *ctx, const char *name, ab_input_model **out) {
  ab_status st = AB_OK;
  ab_input_model *m = NULL;
  AB_ALLOC(m, 1);
  m->format = "yaml";
  m->path = ab_strdup(ctx, name);
  if (!m->path) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  m->dir = ab_input_path_dir(ctx, name);
  if (!m->dir) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  AB_ALLOC(m->name, 1);
  /* defaults of docs/input-format.md */
  m->structure.stiffness_factor = 1.0;
  m->structure.f_flap = m->structure.f_lag = m->structure.f_torsion = m->structure.f_axial = 1.0;
  m->structure.f_mass = m->structure.f_damping = 1.0;
  m->structure.damping.model = AB_INPUT_DAMPING_NONE;
  m->aero.stations = 20;
  m->aero.tip_loss_B = 1.0;
  m->aero.inflow = AB_INPUT_INFLOW_UNIFORM;
  m->aero.harmonics = 4;
  m->aero.polynomials = 4;
  m->operating.density = 1.225;
  m->operating.sound_speed = 340.3;
  m->simulation.dpsi = 2.0 * AB_DEG;
  m->simulation.revs = 20;
  *out = m;
  m = NULL;
cleanup:
  ab_input_model_destroy(&m);
  return st;
}

static int blank_text(const char *text, size_t len) {
  size_t i = 0;
  while (i < len) {
    if (text[i] == '#') {
      while (i < len && text[i] != '\n') i++;
    } else if (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n') {
      i++;
    } else {
      return 0;
    }
  }
  return 1;
}

/* YAML is UTF-8 text. Invalid bytes and control characters are refused here with their position, before
 * libfyaml sees them (libfyaml 0.7.12 loops forever on a directive line holding invalid UTF-8, found by
 * fuzzing: "%\x93\x93"). Directive lines ("%YAML 1.2") must be printable ASCII. Returns 1 when the text is fine. */
static int text_ok(rd *r, const char *text, size_t len) {
  const unsigned char *u = (const unsigned char *)text;
  size_t i = 0, line_start = 0;
  int line = 1;
  while (i < len) {
    unsigned c = u[i];
    int need = 0, k;
    ab_srcloc at = {r->file, line, (int)(i - line_start) + 1};
    if (c == '\n') {
      line++;
      line_start = ++i;
      continue;
    }
    if (i == line_start) { /* explicit mapping keys ("? key") at block level: libfyaml 0.7.12 crashes (SIGSEGV in
                            * fy_parser_destroy) on "? e:<TAB>?" and relatives, found by fuzzing; model files never
                            * need them */
      size_t j = i;
      for (;;) {
        while (j < len && (u[j] == ' ' || u[j] == '\t')) j++;
        if (j + 1 < len && u[j] == '-' && (u[j + 1] == ' ' || u[j + 1] == '\t')) {
          j += 2; /* "- " sequence entries may nest: "- - ? a" */
          continue;
        }
        break;
      }
      if (j < len && u[j] == '?' &&
          (j + 1 == len || u[j + 1] == ' ' || u[j + 1] == '\t' || u[j + 1] == '\n' || u[j + 1] == '\r')) {
        ab_input_diag_add(
            &r->d, (ab_srcloc){r->file, line, (int)(j - line_start) + 1},
            "explicit mapping keys (\"? key\") are not supported in a model file, expected \"key: value\"");
        return 0;
      }
    }
    if (i == line_start && c == '%') { /* a directive: printable ASCII to the end of the line */
      size_t j = i;
      while (j < len && u[j] != '\n') {
        if ((u[j] < 0x20 && u[j] != '\t' && u[j] != '\r') || u[j] > 0x7e) {
          ab_input_diag_add(&r->d, (ab_srcloc){r->file, line, (int)(j - line_start) + 1},
                            "YAML directive lines must be plain ASCII, got byte 0x%02x", u[j]);
          return 0;
        }
        j++;
      }
      i = j;
      continue;
    }
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\r') {
        ab_input_diag_add(&r->d, at, "control character 0x%02x is not allowed in a YAML file", c);
        return 0;
      }
      i++;
      continue;
    }
    if (c >= 0xc2 && c <= 0xdf)
      need = 1;
    else if (c >= 0xe0 && c <= 0xef)
      need = 2;
    else if (c >= 0xf0 && c <= 0xf4)
      need = 3;
    else
      need = -1;
    for (k = 1; need > 0 && k <= need; k++)
      if (i + (size_t)k >= len || (u[i + (size_t)k] & 0xc0) != 0x80) need = -1;
    if (need < 0) {
      ab_input_diag_add(&r->d, at, "invalid UTF-8 byte 0x%02x, expected UTF-8 text", c);
      return 0;
    }
    i += (size_t)need + 1;
  }
  return 1;
}

static void no_output(struct fy_diag *diag, void *user, const char *buf, size_t len) {
  (void)diag;
  (void)user;
  (void)buf;
  (void)len;
}

struct fy_diag *ab_input_yaml_diag_create(void) {
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;
  dcfg.output_fn = no_output;
  dcfg.colorize = false;
  struct fy_diag *diag = fy_diag_create(&dcfg);
  if (diag) fy_diag_set_collect_errors(diag, true); /* errors are kept for us, never printed */
  return diag;
}

/* libfyaml 0.7.12 formats some scalars wrongly, found by fuzzing: its atom iterator re-reads the second quote of a
 * '' escape (so two escapes in a row give three quotes), adds line breaks around lines holding only '' and counts
 * some CR line breaks twice, while its scanner's length of the same text is right. fy_node_get_scalar then returns
 * the first <scanner length> bytes of the wrong text, and when the text does not fit its buffer,
 * fy_atom_format_text returns without fy_atom_iter_finish and leaks the iterator's chunk array (512 bytes). So
 * before anything reads a scalar, its text is run through a token iterator (which is always finished) and compared
 * in length with the scanner's; a scalar where they differ is refused here and never read. Returns 1 when it differs.
 */
static int misread(struct fy_node *n) {
  struct fy_token *t = fy_node_get_scalar_token(n);
  struct fy_token_iter *it;
  const struct fy_iter_chunk *ic = NULL;
  size_t want, got = 0;
  int err = 0;
  if (!t) return 0;
  want = fy_token_get_text_length(t);
  it = fy_token_iter_create(t);
  if (!it) return 0; /* out of memory inside libfyaml: not checked (the read goes on as before) */
  while ((ic = fy_token_iter_chunk_next(it, ic, &err)) != NULL) got += ic->len;
  fy_token_iter_destroy(it);
  return err != 0 || got != want;
}

/* Check every scalar of the document (keys and values) for misread(); report each one. Nesting deeper than any
 * model block (64 levels) is not walked: the reader never looks that deep. Returns the number reported. */
static int check_texts(rd *r, struct fy_node *n, int depth) {
  void *it = NULL;
  int bad = 0;
  if (!n || depth > 64) return 0;
  switch (fy_node_get_type(n)) {
    case FYNT_SCALAR:
      if (misread(n)) {
        enum fy_node_style sty = fy_node_get_style(n);
        ab_input_diag_add(&r->d, node_loc(r, n, (ab_srcloc){r->file, 1, 1}),
                          "the YAML library (libfyaml 0.7.12) misreads this %s (two '' escapes in a row, a line "
                          "holding only '', or CR line breaks inside it), expected the value on one line, e.g. in "
                          "double quotes",
                          sty == FYNS_SINGLE_QUOTED                   ? "single-quoted scalar"
                          : sty == FYNS_DOUBLE_QUOTED                 ? "double-quoted scalar"
                          : sty == FYNS_LITERAL || sty == FYNS_FOLDED ? "block scalar"
                                                                      : "scalar");
        return 1;
      }
      return 0;
    case FYNT_SEQUENCE: {
      struct fy_node *c;
      while ((c = fy_node_sequence_iterate(n, &it)) != NULL) bad += check_texts(r, c, depth + 1);
      return bad;
    }
    case FYNT_MAPPING: {
      struct fy_node_pair *p;
      while ((p = fy_node_mapping_iterate(n, &it)) != NULL) {
        bad += check_texts(r, fy_node_pair_key(p), depth + 1);
        bad += check_texts(r, fy_node_pair_value(p), depth + 1);
      }
      return bad;
    }
  }
  return 0;
}

/* Parse text with libfyaml and walk the document into r->m. Input problems go to r->d; the status is
 * AB_OK unless an allocation or libfyaml itself failed. */
static ab_status parse_text(rd *r, const char *text, size_t len) {
  ab_status st = AB_OK;
  ab_ctx *ctx = r->ctx;
  struct fy_diag *diag = NULL;
  struct fy_parse_cfg pcfg;
  struct fy_parser *fyp = NULL;
  struct fy_document *fyd = NULL, *more = NULL;
  struct fy_diag_error *e;
  void *it = NULL;
  int n = 0;

  diag = ab_input_yaml_diag_create();
  AB_CHECK(diag, AB_E_LIBRARY, "libfyaml: cannot create a diagnostic object");
  memset(&pcfg, 0, sizeof pcfg);
  pcfg.flags = FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS; /* duplicates are reported by map_collect, with both lines */
  pcfg.diag = diag;
  fyp = fy_parser_create(&pcfg);
  AB_CHECK(fyp && fy_parser_set_string(fyp, text, len) == 0, AB_E_LIBRARY, "libfyaml: cannot create a parser");
  fyd = fy_parse_load_document(fyp);
  if (fyd) {
    if (!check_texts(r, fy_document_root(fyd), 0)) AB_TRY(parse_model(r, fy_document_root(fyd)));
    more = fy_parse_load_document(fyp); /* a model file holds one document */
    if (more)
      ab_input_diag_add(&r->d, node_loc(r, fy_document_root(more), (ab_srcloc){r->file, 1, 1}),
                        "a second YAML document starts here, expected one document per model file");
  }
  if (!fyd || fy_diag_got_error(diag)) {
    while ((e = fy_diag_errors_iterate(diag, &it)) != NULL) {
      if (e->type < FYET_ERROR) continue;
      ab_input_diag_add(&r->d, (ab_srcloc){r->file, e->line > 0 ? e->line : 1, e->column > 0 ? e->column : 1},
                        "YAML syntax error: %s", e->msg ? e->msg : "(no detail)");
      n++;
    }
    if (!n && !fyd) ab_input_diag_add(&r->d, (ab_srcloc){r->file, 1, 1}, "not a YAML document");
  }
cleanup:
  if (more) fy_parse_document_destroy(fyp, more);
  if (fyd) fy_parse_document_destroy(fyp, fyd);
  if (fyp) fy_parser_destroy(fyp);
  if (diag) fy_diag_destroy(diag);
  return st;
}

ab_status ab_input_model_read_string_opts(ab_ctx *ctx, const char *name, const char *text, size_t len,
                                          const ab_input_opts *opts, ab_input_model **model) {
  ab_status st = AB_OK;
  ab_input_model *m = NULL;
  rd *r = NULL;

  AB_CHECK(model, AB_E_USAGE, "ab_input_model_read_string: no output");
  *model = NULL;
  AB_CHECK(name && (text || !len), AB_E_USAGE, "ab_input_model_read_string: no name or text");
  AB_TRY(model_new(ctx, name, &m));
  AB_ALLOC(r, 1);
  ab_input_diag_init(&r->d, ctx);
  r->ctx = ctx;
  r->m = m;
  r->file = m->path;
  if (opts)
    r->opts = *opts;
  else
    ab_input_opts_default(&r->opts);
  if (!text || blank_text(text, len))
    ab_input_diag_add(&r->d, (ab_srcloc){r->file, 1, 1},
                      "the model file is empty, expected a mapping with rotor, blade, ...");
  else if (text_ok(r, text, len))
    AB_TRY(parse_text(r, text, len));
  st = ab_input_diag_flush(&r->d);
cleanup:
  ab_free(r);
  if (st == AB_OK)
    *model = m;
  else
    ab_input_model_destroy(&m);
  return st;
}

ab_status ab_input_model_read_string(ab_ctx *ctx, const char *name, const char *text, size_t len,
                                     ab_input_model **model) {
  return ab_input_model_read_string_opts(ctx, name, text, len, NULL, model);
}

static int ends_with(const char *s, const char *suffix) {
  size_t n = strlen(s), k = strlen(suffix);
  return n >= k && strcmp(s + n - k, suffix) == 0;
}

ab_status ab_input_model_read_opts(ab_ctx *ctx, const char *path, const ab_input_opts *opts, ab_input_model **model) {
  ab_status st = AB_OK;
  char *text = NULL;
  size_t len = 0;
  int err = 0;
  AB_CHECK(model, AB_E_USAGE, "ab_input_model_read: no output");
  *model = NULL;
  AB_CHECK(path, AB_E_USAGE, "ab_input_model_read: no path");
  if (ends_with(path, ".bmi") || ends_with(path, ".BMI")) { /* BModes main input file (input/bmodes.c) */
    st = ab_input_bmodes_read(ctx, path, model);
    goto cleanup;
  }
  st = ab_input_file_slurp(ctx, path, &text, &len, &err);
  AB_CHECK_AT(st != AB_E_IO, AB_E_IO, ((ab_srcloc){path, 0, 0}), "cannot read model file: %s", strerror(err));
  AB_TRY(st);
  st = ab_input_model_read_string_opts(ctx, path, text, len, opts, model);
cleanup:
  ab_free(text);
  return st;
}

ab_status ab_input_model_read(ab_ctx *ctx, const char *path, ab_input_model **model) {
  return ab_input_model_read_opts(ctx, path, NULL, model);
}
