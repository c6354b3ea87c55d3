/* Allocation-failure injection over every create/read path (issue 8 item 3).
 *
 * For each path, the n-th allocation through the context fails (ab_ctx_set_alloc_fail(ctx, n, 0)), for
 * n = 1, 2, ... until the path completes without reaching an n-th allocation. Every failing run must
 * return AB_E_NOMEM (not another status: an allocation failure is not bad input), hand back no object,
 * and record an "out of memory" message; the run that completes must return AB_OK. A second pass makes the
 * failure sticky (every allocation from the n-th on fails) at a few n. Leaks on the error paths are found by
 * LeakSanitizer when this test runs in the AB_SANITIZE=address build (scripts/sanitize.sh) and by valgrind.
 *
 * Not covered this way: allocations made inside CHOLMOD, UMFPACK, ARPACK, LAPACK, libfyaml, cJSON and libmatio
 * go through their own malloc, not through the context (see docs/reliability.md).
 * SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX declarations */
// clang-format on
#include <unistd.h>

#include "aero/ab_aero.h"
#include "beam/ab_beam.h"
#include "coupling/ab_coupling.h"
#include "export/ab_runtime.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

/* the runtime started at rest: the loader under test, without a periodic solve per input */
static const ab_coupling_runtime_opts *rest_opts(void) {
  static ab_coupling_runtime_opts o;
  ab_coupling_runtime_opts_default(&o);
  o.start = AB_COUPLING_RUNTIME_START_REST;
  return &o;
}

/* the loop gives up (and fails) beyond this many allocations in one path: a guard against a path that
 * allocates without bound, far above any path here (the largest, the sweep, makes a few hundred) */
#define MAX_ALLOCS 20000

typedef ab_status (*path_fn)(ab_ctx *ctx, void *arg);

/* fixtures shared by the paths (built once with a separate context) */
typedef struct fixture {
  ab_input_model *bo105;  /* examples/bo105.yaml: clamped, sections CSV, C81 airfoil, Peters-HaQuang */
  ab_input_model *hinged; /* examples/articulated.yaml */
  ab_beam *beam;          /* bo105 on 6 elements */
  ab_modal_result *modes; /* 6 modes of beam at the model speed */
  ab_modal_reduced *red;  /* reduced at the model's aero stations */
  ab_aero_airfoil_set *set;
} fixture;

static int has_nomem_message(ab_ctx *ctx) {
  for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
    const ab_err *e = ab_ctx_error_get(ctx, i);
    if (e->code == AB_E_NOMEM && strstr(e->msg, "out of memory")) return 1;
  }
  return 0;
}

static void print_errors(ab_ctx *ctx) {
  char buf[1024];
  for (int i = 0; i < ab_ctx_error_count(ctx) && i < 4; i++) {
    ab_err_format(ab_ctx_error_get(ctx, i), buf, sizeof buf);
    printf("    %s\n", buf);
  }
}

/* Paths with an open bug (docs/reliability.md "Open findings"): their wrong statuses print XFAIL instead of
 * failing; when such a path becomes clean the test fails (XPASS) so that the entry is removed. */
static const struct {
  const char *path, *bug;
} known[] = {
    /* none open; "export_write mat" (AB_E_IO instead of AB_E_NOMEM) was fixed in session 2 */
    {NULL, NULL},
};

static const char *known_bug(const char *name) {
  for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
    if (known[i].path && strcmp(known[i].path, name) == 0) return known[i].bug;
  return NULL;
}

/* Runs fn with the n-th allocation failing for n = 1..; returns the number of allocations of a clean run. */
static long alloc_loop(const char *name, path_fn fn, void *arg) {
  const char *bug = known_bug(name);
  long n, bad_status = 0, no_msg = 0, total = -1;
  ab_status st;
  for (n = 1; n <= MAX_ALLOCS; n++) {
    ab_ctx *ctx = NULL;
    if (ab_ctx_create(&ctx) != AB_OK) break;
    ab_ctx_set_alloc_fail(ctx, n, 0);
    st = fn(ctx, arg);
    if (ab_ctx_alloc_count(ctx) < n) { /* the n-th allocation never happened: a clean run */
      AB_TEST_CHECK(st == AB_OK, "%s: completes after %ld allocations (%s)", name, n - 1, ab_status_name(st));
      if (st != AB_OK) print_errors(ctx);
      total = n - 1;
      ab_ctx_destroy(&ctx);
      break;
    }
    if (st != AB_E_NOMEM) {
      if (bad_status++ < 3) {
        printf("  %s: allocation %ld failed -> %s\n", name, n, ab_status_name(st));
        print_errors(ctx);
      }
    } else if (!has_nomem_message(ctx)) {
      if (no_msg++ < 3) printf("  %s: allocation %ld failed without an out-of-memory record\n", name, n);
    }
    ab_ctx_destroy(&ctx);
  }
  AB_TEST_CHECK(total >= 1, "%s: the loop ends (clean run within %d allocations)", name, MAX_ALLOCS);
  if (bug) {
    AB_TEST_CHECK(bad_status > 0, "XPASS %s: clean now, remove it from the known bugs", name);
    if (bad_status > 0)
      printf("XFAIL %s: %ld of %ld failed allocations give another status [known: %s]\n", name, bad_status, total, bug);
  } else {
    AB_TEST_CHECK(bad_status == 0, "%s: every failed allocation returns AB_E_NOMEM (%ld of %ld did not)", name,
                  bad_status, total);
  }
  AB_TEST_CHECK(no_msg == 0, "%s: every failure records an out-of-memory message (%ld did not)", name, no_msg);
  /* sticky failures (everything from the n-th on fails): a few points across the path */
  if (total > 0) {
    long pts[4] = {1, total / 3 + 1, (2 * total) / 3 + 1, total};
    int sticky_bad = 0;
    for (int k = 0; k < 4; k++) {
      ab_ctx *ctx = NULL;
      if (ab_ctx_create(&ctx) != AB_OK) break;
      ab_ctx_set_alloc_fail(ctx, pts[k], 1);
      st = fn(ctx, arg);
      if (st != AB_E_NOMEM) {
        sticky_bad++;
        printf("  %s: sticky failure from allocation %ld -> %s\n", name, pts[k], ab_status_name(st));
      }
      ab_ctx_destroy(&ctx);
    }
    if (!bug) AB_TEST_CHECK(sticky_bad == 0, "%s: sticky failures return AB_E_NOMEM", name);
  }
  printf("%-28s %6ld allocations, each failed once\n", name, total);
  return total;
}

/* ---- paths ------------------------------------------------------------------------------------ */

static ab_status p_model_read(ab_ctx *ctx, void *arg) {
  ab_input_model *m = NULL;
  ab_status st = ab_input_model_read(ctx, (const char *)arg, &m);
  if (st != AB_OK && m) return AB_E_INTERNAL; /* no object on failure */
  ab_input_model_destroy(&m);
  return st;
}

static const char yaml_inline[] =
    "name: inline\n"
    "rotor: {blades: 3, radius: 5.0, speed_rpm: 300}\n"
    "blade:\n"
    "  root: {type: hinged, offset: 0.25, flap_spring: 100.0, lag_damper: 5.0}\n"
    "  elements: 4\n"
    "  sections:\n"
    "    columns: [r, mass, EI_flap, EI_lag, GJ, EA, chord, twist]\n"
    "    rows: [[0.25, 10.0, 1e5, 1e6, 1e5, 1e9, 0.3, 0.0], [5.0, 8.0, 1e5, 1e6, 1e5, 1e9, 0.3, -8.0]]\n"
    "  point_masses:\n"
    "    - {r: 5.0, mass: 1.0}\n"
    "structure:\n"
    "  damping: {model: rayleigh, f1: 2.0, zeta1: 0.01, f2: 20.0, zeta2: 0.02}\n"
    "aero:\n"
    "  stations: 10\n"
    "  linear: {cl_alpha: 5.7, cl0: 0.0, cd0: 0.01}\n"
    "  inflow: {model: peters-he, harmonics: 2}\n"
    "operating: {density: 1.225, collective: 6.0}\n"
    "simulation: {dpsi: 5.0, revs: 2}\n";

static ab_status p_model_read_string(ab_ctx *ctx, void *arg) {
  ab_input_model *m = NULL;
  ab_status st;
  (void)arg;
  st = ab_input_model_read_string(ctx, "inline.yaml", yaml_inline, sizeof yaml_inline - 1, &m);
  if (st != AB_OK && m) return AB_E_INTERNAL;
  ab_input_model_destroy(&m);
  return st;
}

static ab_status p_sections_read(ab_ctx *ctx, void *arg) {
  ab_input_sections s;
  ab_status st = ab_input_sections_read(ctx, (const char *)arg, &s);
  if (st != AB_OK && (s.n != 0 || s.row_loc || s.path)) return AB_E_INTERNAL;
  ab_input_sections_clear(&s);
  return st;
}

static ab_status p_c81_read(ab_ctx *ctx, void *arg) {
  ab_input_c81 *t = NULL;
  ab_status st = ab_input_c81_read(ctx, (const char *)arg, &t);
  if (st != AB_OK && t) return AB_E_INTERNAL;
  ab_input_c81_destroy(&t);
  return st;
}

static ab_status p_bmodes_read(ab_ctx *ctx, void *arg) {
  ab_input_model *m = NULL;
  ab_status st = ab_input_bmodes_read(ctx, (const char *)arg, &m);
  if (st != AB_OK && m) return AB_E_INTERNAL;
  ab_input_model_destroy(&m);
  return st;
}

typedef struct beam_arg {
  const ab_input_model *model;
  ab_beam_element element;
} beam_arg;

static ab_status p_beam_create(ab_ctx *ctx, void *arg) {
  const beam_arg *a = arg;
  ab_beam_opts o;
  ab_beam *b = NULL;
  ab_status st;
  ab_beam_opts_default(&o);
  o.element = a->element;
  o.n_elements = 6;
  st = ab_beam_create(ctx, a->model, &o, &b);
  if (st != AB_OK && b) return AB_E_INTERNAL;
  ab_beam_destroy(&b);
  return st;
}

static ab_status p_modal_sym(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_status st = AB_OK;
  ab_modal_opts o;
  ab_modal_sym *s = NULL;
  ab_modal_result *r = NULL;
  ab_modal_opts_default(&o);
  o.n_modes = 6;
  AB_TRY(ab_modal_sym_create(ctx, ab_beam_M(f->beam), ab_beam_Ke(f->beam), ab_beam_Komega(f->beam), &o, &s));
  AB_TRY(ab_modal_result_create(ctx, ab_beam_n_dof(f->beam), o.n_modes, &r));
  AB_TRY(ab_modal_sym_solve(ctx, s, 1.0, f->bo105->rotor.omega, r));
  AB_TRY(ab_modal_classify(ctx, r, ab_beam_M(f->beam), ab_beam_dof_kind(f->beam)));
cleanup:
  ab_modal_result_destroy(&r);
  ab_modal_sym_destroy(&s);
  return st;
}

static ab_status p_modal_dense(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_status st = AB_OK;
  ab_modal_opts o;
  ab_modal_sym *s = NULL;
  ab_modal_result *r = NULL;
  ab_modal_opts_default(&o);
  o.n_modes = 6;
  o.method = AB_MODAL_DENSE;
  AB_TRY(ab_modal_sym_create(ctx, ab_beam_M(f->beam), ab_beam_Ke(f->beam), ab_beam_Komega(f->beam), &o, &s));
  AB_TRY(ab_modal_result_create(ctx, ab_beam_n_dof(f->beam), o.n_modes, &r));
  AB_TRY(ab_modal_sym_solve(ctx, s, 1.0, f->bo105->rotor.omega, r));
cleanup:
  ab_modal_result_destroy(&r);
  ab_modal_sym_destroy(&s);
  return st;
}

static ab_status p_modal_gyro(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_status st = AB_OK;
  ab_modal_opts o;
  ab_modal_gyro *g = NULL;
  ab_modal_result *r = NULL;
  ab_modal_damping d;
  ab_modal_opts_default(&o);
  o.n_modes = 4;
  ab_modal_damping_default(&d);
  d.eta = 0.1;
  AB_TRY(ab_modal_gyro_create(ctx, ab_beam_M(f->beam), ab_beam_Ke(f->beam), ab_beam_Komega(f->beam), ab_beam_G(f->beam),
                              ab_beam_C(f->beam), &o, &g));
  AB_TRY(ab_modal_result_create(ctx, ab_beam_n_dof(f->beam), o.n_modes, &r));
  AB_TRY(ab_modal_gyro_solve(ctx, g, 1.0, f->bo105->rotor.omega, &d, r));
cleanup:
  ab_modal_result_destroy(&r);
  ab_modal_gyro_destroy(&g);
  return st;
}

static ab_status p_modal_sweep(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_status st = AB_OK;
  ab_modal_opts o;
  ab_modal_sweep_opts so;
  ab_modal_sym *s = NULL;
  ab_modal_sweep *sw = NULL;
  double Om[5];
  for (int i = 0; i < 5; i++) Om[i] = 0.25 * i * f->bo105->rotor.omega;
  ab_modal_sweep_opts_default(&so);
  so.n_track = 3;
  so.n_extra = 2;
  ab_modal_opts_default(&o);
  o.n_modes = so.n_track + so.n_extra;
  AB_TRY(ab_modal_sym_create(ctx, ab_beam_M(f->beam), ab_beam_Ke(f->beam), ab_beam_Komega(f->beam), &o, &s));
  AB_TRY(ab_modal_sweep_run(ctx, s, ab_beam_M(f->beam), ab_beam_dof_kind(f->beam), 5, NULL, Om, &so, &sw));
cleanup:
  if (st != AB_OK && sw) st = AB_E_INTERNAL;
  ab_modal_sweep_destroy(&sw);
  ab_modal_sym_destroy(&s);
  return st;
}

static ab_status p_modal_reduce(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_modal_reduce_opts o;
  ab_modal_reduced *red = NULL;
  double st_r[5];
  ab_status st;
  for (int i = 0; i < 5; i++) st_r[i] = f->bo105->rotor.radius * (0.1 + 0.2 * i);
  ab_modal_reduce_opts_default(&o, f->bo105);
  o.n_modes = 4;
  st = ab_modal_reduce(ctx, f->beam, f->modes, &o, 5, st_r, &red);
  if (st != AB_OK && red) return AB_E_INTERNAL;
  ab_modal_reduced_destroy(&red);
  return st;
}

static ab_status p_airfoil_set(ab_ctx *ctx, void *arg) {
  ab_aero_airfoil_set *set = NULL;
  ab_status st = ab_aero_airfoil_set_create(ctx, (const ab_input_model *)arg, &set);
  if (st != AB_OK && set) return AB_E_INTERNAL;
  ab_aero_airfoil_set_destroy(&set);
  return st;
}

static ab_status p_blade_element(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_aero_be_opts o;
  ab_aero_be *be = NULL;
  ab_status st;
  ab_aero_be_opts_from_model(f->bo105, &o);
  st = ab_aero_be_create(ctx, f->bo105, f->set, &o, &be);
  if (st != AB_OK && be) return AB_E_INTERNAL;
  ab_aero_be_destroy(&be);
  return st;
}

static ab_status p_inflow(ab_ctx *ctx, void *arg) {
  ab_aero_inflow_opts o;
  ab_aero_inflow *fl = NULL;
  ab_aero_inflow_flight fw = {0.2, 0.02};
  ab_aero_inflow_result res;
  double x[AB_COUPLING_MAX_INFLOW];
  ab_status st = AB_OK;
  ab_aero_inflow_opts_default(&o);
  o.model = (ab_aero_inflow_kind)(*(const int *)arg);
  o.harmonics = 3;
  AB_TRY(ab_aero_inflow_create(ctx, &o, &fl));
  AB_TRY(ab_aero_inflow_steady_loads(ctx, fl, &fw, 0.006, 0.0, 0.0, x, &res));
cleanup:
  ab_aero_inflow_destroy(&fl);
  return st;
}

static ab_status p_coupling_blade(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_beam_opts bo;
  ab_coupling_blade *b = NULL;
  ab_status st;
  (void)f;
  ab_beam_opts_default(&bo);
  bo.n_elements = 6;
  st = ab_coupling_blade_build(ctx, f->bo105, &bo, 4, 0.0, 0.0, &b);
  if (st != AB_OK && b) return AB_E_INTERNAL;
  ab_coupling_blade_destroy(&b);
  return st;
}

static ab_status p_coupling_rotor(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  ab_status st = AB_OK;
  ab_coupling_rotor *rot = NULL;
  AB_TRY(ab_coupling_rotor_create(ctx, f->bo105, f->red, NULL, &rot));
  AB_TRY(ab_coupling_rotor_init(ctx, rot, 0.0, 1));
  for (int i = 0; i < 3; i++) AB_TRY(ab_coupling_rotor_step(ctx, rot));
cleanup:
  ab_coupling_rotor_destroy(&rot);
  return st;
}

static ab_status p_model_write(ab_ctx *ctx, void *arg) {
  const fixture *f = arg;
  return ab_input_model_write(ctx, f->bo105, ".", "alloc_fail_written");
}

typedef struct export_arg {
  const fixture *f;
  ab_coupling_export_format format;
  const char *path;
} export_arg;

static ab_status p_export_write(ab_ctx *ctx, void *arg) {
  const export_arg *a = arg;
  ab_coupling_export_opts o;
  ab_beam_opts bo;
  ab_beam_opts_default(&bo);
  bo.n_elements = 6;
  ab_coupling_export_opts_default(&o);
  o.format = a->format;
  o.n_modes = 3;
  o.beam = &bo;
  o.created = "2026-01-01T00:00:00Z";
  return ab_coupling_export_write(ctx, a->f->bo105, &o, a->path, NULL);
}

static ab_status p_runtime_load(ab_ctx *ctx, void *arg) {
  ab_status st = AB_OK;
  ab_coupling_runtime *rt = NULL;
  AB_TRY(ab_coupling_runtime_load(ctx, (const char *)arg, rest_opts(), &rt));
  AB_TRY(ab_coupling_runtime_step(ctx, rt));
cleanup:
  ab_coupling_runtime_destroy(&rt);
  return st;
}

/* ---- fixture --------------------------------------------------------------------------------- */

static int fixture_build(fixture *f) {
  ab_ctx *ctx = NULL;
  ab_status st = AB_OK;
  ab_beam_opts bo;
  ab_modal_opts mo;
  ab_modal_sym *s = NULL;
  ab_modal_reduce_opts ro;
  ab_coupling_blade *cb = NULL;
  memset(f, 0, sizeof *f);
  AB_TRY(ab_ctx_create(&ctx));
  AB_TRY(ab_input_model_read(ctx, AB_EXAMPLES_DIR "/bo105.yaml", &f->bo105));
  AB_TRY(ab_input_model_read(ctx, AB_EXAMPLES_DIR "/articulated.yaml", &f->hinged));
  ab_beam_opts_default(&bo);
  bo.n_elements = 6;
  AB_TRY(ab_beam_create(ctx, f->bo105, &bo, &f->beam));
  ab_modal_opts_default(&mo);
  mo.n_modes = 6;
  AB_TRY(ab_modal_sym_create(ctx, ab_beam_M(f->beam), ab_beam_Ke(f->beam), ab_beam_Komega(f->beam), &mo, &s));
  AB_TRY(ab_modal_result_create(ctx, ab_beam_n_dof(f->beam), mo.n_modes, &f->modes));
  AB_TRY(ab_modal_sym_solve(ctx, s, 1.0, f->bo105->rotor.omega, f->modes));
  AB_TRY(ab_modal_classify(ctx, f->modes, ab_beam_M(f->beam), ab_beam_dof_kind(f->beam)));
  ab_modal_reduce_opts_default(&ro, f->bo105);
  AB_TRY(ab_coupling_blade_build(ctx, f->bo105, &bo, 4, 0.0, 0.0, &cb));
  f->red = cb->red; /* keep the reduced model, free the rest */
  cb->red = NULL;
  AB_TRY(ab_aero_airfoil_set_create(ctx, f->bo105, &f->set));
cleanup:
  if (st != AB_OK) print_errors(ctx);
  ab_coupling_blade_destroy(&cb);
  ab_modal_sym_destroy(&s);
  ab_ctx_destroy(&ctx);
  return st == AB_OK;
}

static void fixture_free(fixture *f) {
  ab_aero_airfoil_set_destroy(&f->set);
  ab_modal_reduced_destroy(&f->red);
  ab_modal_result_destroy(&f->modes);
  ab_beam_destroy(&f->beam);
  ab_input_model_destroy(&f->hinged);
  ab_input_model_destroy(&f->bo105);
}

int main(void) {
  fixture f;
  char tmpdir[] = "/tmp/ab_alloc_fail_XXXXXX";
  int kinds[3] = {AB_AERO_INFLOW_UNIFORM, AB_AERO_INFLOW_PETERS_HAQUANG, AB_AERO_INFLOW_PETERS_HE};
  if (!fixture_build(&f)) {
    AB_TEST_CHECK(0, "fixture (bo105 example, 6 elements) builds");
    return ab_test_summary();
  }
  /* readers */
  alloc_loop("model_read bo105.yaml", p_model_read, (void *)AB_EXAMPLES_DIR "/bo105.yaml");
  alloc_loop("model_read ghm.yaml", p_model_read, (void *)AB_EXAMPLES_DIR "/ghm.yaml");
  alloc_loop("model_read_string inline", p_model_read_string, NULL);
  alloc_loop("model_read .bmi", p_model_read, (void *)AB_REFERENCE_DIR "/bmodes/Test01_nonunif_blade.bmi");
  alloc_loop("sections_read", p_sections_read, (void *)AB_EXAMPLES_DIR "/nrel5mw_sections.csv");
  alloc_loop("c81_read sample1 (NPL 9615)", p_c81_read, (void *)AB_REFERENCE_DIR "/airfoils/sample1.C81");
  alloc_loop("c81_read NACA23012", p_c81_read, (void *)AB_REFERENCE_DIR "/airfoils/NACA23012.C81");
  alloc_loop("bmodes_read Test02", p_bmodes_read, (void *)AB_REFERENCE_DIR "/bmodes/Test02_blade_with_tip_mass.bmi");
  alloc_loop("bmodes_read nrel5mw", p_bmodes_read, (void *)AB_REFERENCE_DIR "/bmodes/nrel5mw_blade.bmi");
  /* structure */
  {
    beam_arg bt = {f.bo105, AB_BEAM_TIMOSHENKO}, bf = {f.bo105, AB_BEAM_FLT}, bh = {f.hinged, AB_BEAM_TIMOSHENKO},
             bhf = {f.hinged, AB_BEAM_FLT};
    alloc_loop("beam_create timoshenko", p_beam_create, &bt);
    alloc_loop("beam_create flt", p_beam_create, &bf);
    alloc_loop("beam_create hinged", p_beam_create, &bh);
    alloc_loop("beam_create hinged flt", p_beam_create, &bhf);
  }
  alloc_loop("modal_sym create+solve", p_modal_sym, &f);
  alloc_loop("modal_sym dense", p_modal_dense, &f);
  alloc_loop("modal_gyro create+solve", p_modal_gyro, &f);
  alloc_loop("modal_sweep_run", p_modal_sweep, &f);
  alloc_loop("modal_reduce", p_modal_reduce, &f);
  /* aero */
  alloc_loop("airfoil_set_create", p_airfoil_set, f.bo105);
  alloc_loop("aero_be_create", p_blade_element, &f);
  alloc_loop("inflow uniform", p_inflow, &kinds[0]);
  alloc_loop("inflow peters-haquang", p_inflow, &kinds[1]);
  alloc_loop("inflow peters-he", p_inflow, &kinds[2]);
  /* coupling */
  alloc_loop("coupling_blade_build", p_coupling_blade, &f);
  alloc_loop("coupling_rotor create+step", p_coupling_rotor, &f);
  /* writers (in a scratch directory) */
  if (mkdtemp(tmpdir) && chdir(tmpdir) == 0) {
    export_arg ej = {&f, AB_COUPLING_EXPORT_JSON, "alloc_fail.json"},
               em = {&f, AB_COUPLING_EXPORT_MAT, "alloc_fail.mat"};
    alloc_loop("model_write (convert)", p_model_write, &f);
    alloc_loop("export_write json", p_export_write, &ej);
    alloc_loop("export_write mat", p_export_write, &em);
    /* the exports just written (by the clean runs) are loaded back */
    alloc_loop("runtime_load json", p_runtime_load, (void *)"alloc_fail.json");
    alloc_loop("runtime_load mat", p_runtime_load, (void *)"alloc_fail.mat");
    remove("alloc_fail.json");
    remove("alloc_fail.mat");
    remove("alloc_fail_written.yaml");
    remove("alloc_fail_written_sections.csv");
    if (chdir("/") == 0) rmdir(tmpdir);
  }
  fixture_free(&f);
  return ab_test_summary();
}
