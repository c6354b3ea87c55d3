/* Export and runtime (issue 7): JSON and MAT of one model carry identical numbers; the runtime loaded from
 * either reproduces the coupling loop `aeroblade simulate` integrates (in process, and the CLI's history CSV);
 * rotor-speed changes; no allocation per step; corrupt / truncated / wrong-typed exports give clear errors
 * (and the demo a non-zero exit), never a crash; SHA-256 against the FIPS 180-4 examples.
 * SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX declarations */
#include "ab_test_ctx.h"
// clang-format on

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "coupling/coupling_impl.h"
#include "export/ab_runtime.h"
#include "export/export_impl.h"

/* the runtime started at rest, as `simulate` starts (the comparisons with the loop's own runs) */
static const ab_coupling_runtime_opts *rest_opts(void) {
  static ab_coupling_runtime_opts o;
  ab_coupling_runtime_opts_default(&o);
  o.start = AB_COUPLING_RUNTIME_START_REST;
  return &o;
}

#define GHM AB_EXAMPLES_DIR "/ghm.yaml"

static char *slurp(const char *path, long *n) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)*n + 1);
  if (fread(b, 1, (size_t)*n, f) != (size_t)*n) *n = 0;
  b[*n] = 0;
  fclose(f);
  return b;
}

static void spit(const char *path, const char *b, long n) {
  FILE *f = fopen(path, "wb");
  if (!f) return;
  fwrite(b, 1, (size_t)n, f);
  fclose(f);
}

/* ---- SHA-256: FIPS 180-4 / NIST CSRC example values ------------------------------------------------- */
static void test_sha256(void) {
  char hex[65];
  ab_coupling_sha256_hex("abc", 3, hex);
  AB_TEST_CHECK(strcmp(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad") == 0, "sha256(abc) %s",
                hex);
  ab_coupling_sha256_hex("", 0, hex);
  AB_TEST_CHECK(strcmp(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855") == 0, "sha256('') %s",
                hex);
  const char *m2 = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"; /* 448 bits: two-block padding */
  ab_coupling_sha256_hex(m2, strlen(m2), hex);
  AB_TEST_CHECK(strcmp(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1") == 0,
                "sha256(448-bit message) %s", hex);
}

/* ---- JSON and MAT of one model: identical numbers --------------------------------------------------- */
static int same_exp(const ab_exp *a, const ab_exp *b) {
  int bad = 0;
  if (a->n != b->n || a->ns != b->ns || a->nn != b->nn || a->nl != b->nl || a->p != b->p || a->naf != b->naf)
    return 1000;
  bad += memcmp(a->num, b->num, sizeof a->num) != 0;
  for (int k = 0; k < EXS_NSTR; k++) bad += strcmp(a->str[k], b->str[k]) != 0;
  for (int k = 0; k < EXP_NARRAY; k++) {
    int r, c, v;
    ab_export_array_shape(a, k, &r, &c, &v);
    bad += memcmp(a->arr[k], b->arr[k], (size_t)r * (size_t)c * sizeof(double)) != 0;
  }
  for (int k = 0; k < a->ns; k++)
    bad += strcmp(a->st_airfoil[k], b->st_airfoil[k]) != 0 || strcmp(a->st_airfoil_out[k], b->st_airfoil_out[k]) != 0;
  for (int k = 0; k < a->p; k++) bad += strcmp(a->outputs[k], b->outputs[k]) != 0;
  for (int i = 0; i < a->naf; i++) {
    bad += strcmp(a->af[i].name, b->af[i].name) != 0;
    for (int t = 0; t < 3; t++) {
      const ab_exp_table *x = &a->af[i].t[t], *y = &b->af[i].t[t];
      if (x->n_alpha != y->n_alpha || x->n_mach != y->n_mach) {
        bad++;
        continue;
      }
      bad += memcmp(x->alpha, y->alpha, (size_t)x->n_alpha * sizeof(double)) != 0;
      bad += memcmp(x->mach, y->mach, (size_t)x->n_mach * sizeof(double)) != 0;
      bad += memcmp(x->val, y->val, (size_t)x->n_alpha * (size_t)x->n_mach * sizeof(double)) != 0;
    }
  }
  return bad;
}

static void test_identical(ab_ctx *ctx, const ab_input_model *model) {
  ab_exp e, ej, em;
  ab_coupling_export_opts o;
  ab_coupling_export_opts_default(&o);
  o.created = "2026-01-01T00:00:00Z";
  memset(&ej, 0, sizeof ej);
  memset(&em, 0, sizeof em);
  ab_status st = ab_export_build(ctx, model, &o, &e);
  AB_TEST_CHECK(st == AB_OK, "ab_export_build: %s", ab_test_first_error(ctx));
  if (st != AB_OK) return;
  AB_TEST_CHECK(ab_export_write_json(ctx, &e, "same.json") == AB_OK, "write json: %s", ab_test_first_error(ctx));
  AB_TEST_CHECK(ab_export_write_mat(ctx, &e, "same.mat") == AB_OK, "write mat: %s", ab_test_first_error(ctx));
  AB_TEST_CHECK(ab_export_read(ctx, "same.json", &ej) == AB_OK, "read json: %s", ab_test_first_error(ctx));
  AB_TEST_CHECK(ab_export_read(ctx, "same.mat", &em) == AB_OK, "read mat: %s", ab_test_first_error(ctx));
  /* the content digest is written by the writers (not in e): compare it between the files, the rest with e */
  AB_TEST_CHECK(ej.str[EXS_CONTENT_SHA256] && em.str[EXS_CONTENT_SHA256] &&
                    strcmp(ej.str[EXS_CONTENT_SHA256], em.str[EXS_CONTENT_SHA256]) == 0,
                "content_sha256 equal in JSON and MAT");
  ab_free(e.str[EXS_CONTENT_SHA256]);
  e.str[EXS_CONTENT_SHA256] = ab_strdup(ctx, ej.str[EXS_CONTENT_SHA256] ? ej.str[EXS_CONTENT_SHA256] : "");
  const int dj = same_exp(&e, &ej), dm = same_exp(&e, &em);
  AB_TEST_CHECK(dj == 0, "JSON read back bit-identical to the export in memory (%d differing items)", dj);
  AB_TEST_CHECK(dm == 0, "MAT read back bit-identical to the export in memory (%d differing items)", dm);
  AB_TEST_CHECK(same_exp(&ej, &em) == 0, "JSON and MAT of one model carry identical numbers");
  AB_TEST_CHECK(e.n == 8 && e.ns == 20 && e.nn == 13 && e.p == 6, "GHM export sizes n %d, s %d, N %d, p %d", e.n, e.ns,
                e.nn, e.p);
  ab_export_clear(&e);
  ab_export_clear(&ej);
  ab_export_clear(&em);
}

/* ---- the runtime against the coupling loop `aeroblade simulate` builds -------------------------------- */
typedef struct ref_rotor {
  ab_coupling_blade *bl;
  ab_coupling_rotor *rot;
} ref_rotor;

/* exactly the construction of cli/cmd_simulate.c (default options, flight from the model, init(0, 1)) */
static ab_status ref_create(ab_ctx *ctx, const ab_input_model *model, double omega, ref_rotor *r) {
  ab_status st = AB_OK;
  ab_coupling_opts o;
  memset(r, 0, sizeof *r);
  AB_TRY(ab_coupling_blade_build(ctx, model, NULL, 0, 0.0, 0.0, &r->bl));
  ab_coupling_opts_default(&o);
  o.integrator = AB_COUPLING_AUTO; /* as cmd_simulate.c */
  o.omega = omega;
  AB_TRY(ab_coupling_rotor_create(ctx, model, r->bl->red, &o, &r->rot));
  ab_coupling_rotor_set_flight(r->rot, model->operating.mu, ab_aero_flight_lambda_free(model->operating.mu, model->operating.shaft_tilt));
  AB_TRY(ab_coupling_rotor_init(ctx, r->rot, 0.0, 1));
cleanup:
  return st;
}

static void ref_destroy(ref_rotor *r) {
  ab_coupling_rotor_destroy(&r->rot);
  ab_coupling_blade_destroy(&r->bl);
}

/* inputs at step s: trim for one revolution, then collective +1 deg, a cyclic doublet and hub rates */
static void inputs(int s, int spr, const ab_coupling_controls *trim, ab_coupling_controls *c, ab_coupling_hub *h) {
  *c = *trim;
  memset(h, 0, sizeof *h);
  if (s >= spr) c->collective += 1.0 * AB_DEG;
  if (s >= spr + spr / 4 && s < spr + spr / 2) c->cyclic_s += 1.0 * AB_DEG;
  if (s >= spr + spr / 2 && s < spr + 3 * spr / 4) c->cyclic_s -= 1.0 * AB_DEG;
  if (s >= 2 * spr) {
    h->rate[0] = 0.03;
    h->rate[1] = -0.05;
    h->vel[0] = 1.0;
    h->acc[2] = 0.5;
  }
}

static double max_abs6(const double *a) {
  double m = 0;
  for (int d = 0; d < 6; d++) m = fmax(m, fabs(a[d]));
  return m;
}

static void test_reproduces(ab_ctx *ctx, const ab_input_model *model) {
  ref_rotor ref;
  ab_coupling_runtime *rj = NULL, *rm = NULL;
  ab_status st = ref_create(ctx, model, 0.0, &ref);
  AB_TEST_CHECK(st == AB_OK, "reference rotor: %s", ab_test_first_error(ctx));
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, "same.json", rest_opts(), &rj) == AB_OK, "runtime from JSON: %s",
                ab_test_first_error(ctx));
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, "same.mat", rest_opts(), &rm) == AB_OK, "runtime from MAT: %s",
                ab_test_first_error(ctx));
  if (st != AB_OK || !rj || !rm) goto done;
  const int spr = ab_coupling_rotor_steps_per_rev(ref.rot);
  AB_TEST_CHECK(ab_coupling_runtime_steps_per_rev(rj) == spr &&
                    ab_coupling_runtime_n_state(rj) == ab_coupling_rotor_n_state(ref.rot),
                "same step (%d per rev) and state size (%d)", spr, ab_coupling_rotor_n_state(ref.rot));
  ab_coupling_controls trim, c;
  ab_coupling_hub h;
  ab_coupling_rotor_get_controls(ref.rot, &trim);
  ab_coupling_controls tj;
  ab_coupling_runtime_get_controls(rj, &tj);
  AB_TEST_REL(tj.collective, trim.collective, 1e-15, "operating collective carried by the export (deg round trip)");
  double err_j = 0.0, err_m = 0.0, err_root = 0.0, scale = 0.0;
  ab_coupling_output oref, oj, om;
  const int nsteps = 3 * spr;
  int ok = 1;
  AB_TEST_CHECK(
      ab_coupling_rotor_integrator(ab_coupling_runtime_rotor(rj)) == ab_coupling_rotor_integrator(ref.rot) &&
          ab_coupling_rotor_integrator(ab_coupling_runtime_rotor(rm)) == ab_coupling_rotor_integrator(ref.rot),
      "the runtime integrates with the simulate loop's integrator (%s)",
      ab_coupling_integrator_name(ab_coupling_rotor_integrator(ref.rot)));
  ab_coupling_controls cprev;
  ab_coupling_hub hprev;
  memset(&hprev, 0, sizeof hprev);
  cprev = trim;
  for (int s = 0; s <= nsteps && ok; s++) {
    inputs(s, spr, &trim, &c, &h);
    /* inputs set when they change, as a simulator would (the ABM4 history continues: input_history KEEP) */
    if (memcmp(&c, &cprev, sizeof c) != 0) {
      ab_coupling_rotor_set_controls(ref.rot, &c);
      ab_coupling_runtime_set_controls(rj, &c);
      ab_coupling_runtime_set_controls(rm, &c);
      cprev = c;
    }
    if (memcmp(&h, &hprev, sizeof h) != 0) {
      ab_coupling_rotor_set_hub(ref.rot, &h);
      ab_coupling_runtime_set_hub(rj, &h);
      ab_coupling_runtime_set_hub(rm, &h);
      hprev = h;
    }
    ok = ab_coupling_rotor_get(ctx, ref.rot, &oref) == AB_OK && ab_coupling_runtime_get(ctx, rj, &oj) == AB_OK &&
         ab_coupling_runtime_get(ctx, rm, &om) == AB_OK;
    const double sc = fmax(max_abs6(oref.hub_fixed), 1e-300);
    scale = fmax(scale, sc);
    for (int d = 0; d < 6; d++) {
      err_j = fmax(err_j, fabs(oj.hub_fixed[d] - oref.hub_fixed[d]) / sc);
      err_m = fmax(err_m, fabs(om.hub_fixed[d] - oref.hub_fixed[d]) / sc);
      for (int b = 0; b < oref.n_blades; b++)
        err_root = fmax(err_root, fabs(oj.root[b][d] - oref.root[b][d]) / fmax(max_abs6(oref.root[b]), 1e-300));
    }
    if (s < nsteps)
      ok = ok && ab_coupling_rotor_step(ctx, ref.rot) == AB_OK && ab_coupling_runtime_step(ctx, rj) == AB_OK &&
           ab_coupling_runtime_step(ctx, rm) == AB_OK;
  }
  AB_TEST_CHECK(ok, "3 revolutions stepped: %s", ab_test_first_error(ctx));
  printf(
      "runtime vs simulate loop (%s) over %d steps (hub loads up to %.4g): max rel diff JSON %.3g, MAT %.3g, "
      "root %.3g\n",
      ab_coupling_integrator_name(ab_coupling_rotor_integrator(ref.rot)), nsteps, scale, err_j, err_m, err_root);
  /* issue 7 acceptance: 1e-9 relative (same integrator, step and aero on the same data) */
  AB_TEST_CHECK(err_j <= 1e-9, "runtime (JSON) hub loads vs the simulate loop: max rel %.3g <= 1e-9", err_j);
  AB_TEST_CHECK(err_m <= 1e-9, "runtime (MAT) hub loads vs the simulate loop: max rel %.3g <= 1e-9", err_m);
  AB_TEST_CHECK(err_root <= 1e-9, "runtime root loads vs the simulate loop: max rel %.3g <= 1e-9", err_root);
  AB_TEST_CHECK(scale > 1e3, "the hub loads are not trivially zero (max %.4g N / N m)", scale);

  /* no allocation per step (the runtime is stepped and read 50 times) */
  {
    const long a0 = ab_ctx_alloc_count(ctx);
    int okk = 1;
    for (int s = 0; s < 50; s++)
      okk = okk && ab_coupling_runtime_step(ctx, rj) == AB_OK && ab_coupling_runtime_get(ctx, rj, &oj) == AB_OK;
    AB_TEST_CHECK(okk && ab_coupling_runtime_set_omega(ctx, rj, 40.0) == AB_OK, "steps after the comparison");
    AB_TEST_CHECK(ab_ctx_alloc_count(ctx) == a0, "no allocation in step / get / set_omega (%ld allocations)",
                  ab_ctx_alloc_count(ctx) - a0);
  }
done:
  ab_coupling_runtime_destroy(&rj);
  ab_coupling_runtime_destroy(&rm);
  ref_destroy(&ref);
}

/* rotor speed set at run time = a loop created at that speed with the reference-speed reduced blade */
static void test_set_omega(ab_ctx *ctx, const ab_input_model *model) {
  const double W = 0.85 * model->rotor.omega;
  ref_rotor ref;
  ab_coupling_runtime *rt = NULL;
  ab_status st = ref_create(ctx, model, W, &ref);
  AB_TEST_CHECK(st == AB_OK, "reference rotor at 0.85 Omega: %s", ab_test_first_error(ctx));
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, "same.json", rest_opts(), &rt) == AB_OK, "runtime: %s",
                ab_test_first_error(ctx));
  if (st != AB_OK || !rt) goto done;
  AB_TEST_CHECK(ab_coupling_runtime_set_omega(ctx, rt, W) == AB_OK, "set_omega");
  AB_TEST_CHECK(ab_coupling_runtime_reset(ctx, rt, 0.0, 1) == AB_OK, "reset");
  AB_TEST_REL(ab_coupling_runtime_dt(rt), ab_coupling_rotor_dpsi(ref.rot) / W, 1e-15, "dt = dpsi / Omega");
  double err = 0.0;
  ab_coupling_output a, b;
  int ok = 1;
  for (int s = 0; s <= 180 && ok; s++) {
    ok = ab_coupling_rotor_get(ctx, ref.rot, &a) == AB_OK && ab_coupling_runtime_get(ctx, rt, &b) == AB_OK;
    for (int d = 0; d < 6; d++)
      err = fmax(err, fabs(a.hub_fixed[d] - b.hub_fixed[d]) / fmax(max_abs6(a.hub_fixed), 1e-300));
    ok = ok && ab_coupling_rotor_step(ctx, ref.rot) == AB_OK && ab_coupling_runtime_step(ctx, rt) == AB_OK;
  }
  AB_TEST_CHECK(ok, "stepping at 0.85 Omega");
  /* the same K~(Omega) = H Ke~ + Omega^2 Komega~ and C~ + Omega G~ built two ways: rounding only */
  AB_TEST_CHECK(err <= 1e-9, "set_omega(0.85 Omega) reproduces a loop created at 0.85 Omega: max rel %.3g", err);
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(
      ab_coupling_runtime_set_omega(ctx, rt, -1.0) == AB_E_USAGE && ab_test_has_message(ctx, "rotor speed must be > 0"),
      "set_omega(-1): %s", ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ab_coupling_runtime_set_H(ctx, rt, 0.0) == AB_E_USAGE &&
                    ab_test_has_message(ctx, "stiffness factor H must be > 0"),
                "set_H(0): %s", ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
done:
  ab_coupling_runtime_destroy(&rt);
  ref_destroy(&ref);
}

/* other models and options through the same comparison: export to var.json, runtime vs the loop, 1 rev
 * with a collective step and hub motion; kind 0 bo105.yaml, 1 GHM Peters-He (M = 4), 2 GHM uniform inflow,
 * 3 GHM with two airfoils (blended stations) in forward flight (mu 0.25, shaft tilt 5 deg) */
static void test_variant(ab_ctx *ctx, int kind) {
  static const char *const names[4] = {"bo105.yaml", "GHM peters-he M=4", "GHM uniform inflow",
                                       "GHM two airfoils, mu 0.25"};
  ab_input_model *model = NULL;
  ab_coupling_runtime *rt = NULL;
  ref_rotor ref;
  memset(&ref, 0, sizeof ref);
  ab_ctx_clear(ctx);
  ab_status st = ab_input_model_read(ctx, kind == 0 ? AB_EXAMPLES_DIR "/bo105.yaml" : GHM, &model);
  if (st == AB_OK && kind == 1) {
    model->aero.inflow = AB_INPUT_INFLOW_PETERS_HE;
    model->aero.harmonics = 4;
    model->aero.polynomials = 4;
  } else if (st == AB_OK && kind == 2) {
    model->aero.inflow = AB_INPUT_INFLOW_UNIFORM;
  } else if (st == AB_OK && kind == 3) {
    ab_input_airfoil_ref *a = ab_realloc(ctx, model->aero.airfoils, 2 * sizeof *a);
    if (a) {
      model->aero.airfoils = a;
      a[1].name = ab_strdup(ctx, "NACA0012");
      a[1].path = ab_strdup(ctx, AB_EXAMPLES_DIR "/naca0012.c81");
      a[1].loc = AB_SRCLOC_NONE;
      model->aero.n_airfoils = 2;
      for (int i = model->sections.n / 2; i < model->sections.n; i++) {
        ab_free(model->sections.airfoil[i]);
        model->sections.airfoil[i] = ab_strdup(ctx, "NACA0012");
      }
    }
    model->operating.mu = 0.25;
    model->operating.shaft_tilt = 5.0 * AB_DEG;
  }
  AB_TEST_CHECK(st == AB_OK, "%s: model: %s", names[kind], ab_test_first_error(ctx));
  if (st != AB_OK) goto done;
  ab_coupling_export_opts o;
  ab_coupling_export_opts_default(&o);
  o.format = kind % 2 ? AB_COUPLING_EXPORT_MAT : AB_COUPLING_EXPORT_JSON;
  const char *file = kind % 2 ? "var.mat" : "var.json";
  st = ab_coupling_export_write(ctx, model, &o, file, NULL);
  AB_TEST_CHECK(st == AB_OK, "%s: export: %s", names[kind], ab_test_first_error(ctx));
  if (st == AB_OK) st = ref_create(ctx, model, 0.0, &ref);
  if (st == AB_OK) st = ab_coupling_runtime_load(ctx, file, rest_opts(), &rt);
  AB_TEST_CHECK(st == AB_OK, "%s: loop and runtime: %s", names[kind], ab_test_first_error(ctx));
  if (st != AB_OK) goto done;
  if (kind == 3) {
    int blended = 0;
    for (int k = 0; k < ab_aero_be_station_count(ref.rot->be); k++) {
      const double w = ab_aero_be_station(ref.rot->be, k)->airfoil.w;
      blended += w > 0.0 && w < 1.0;
    }
    AB_TEST_CHECK(blended >= 1, "%s: %d stations blend two airfoils", names[kind], blended);
  }
  const int spr = ab_coupling_rotor_steps_per_rev(ref.rot);
  ab_coupling_controls trim, c;
  ab_coupling_hub h;
  ab_coupling_rotor_get_controls(ref.rot, &trim);
  double err = 0.0, scale = 0.0;
  int ok = 1;
  ab_coupling_controls cprev = trim;
  ab_coupling_hub hprev;
  memset(&hprev, 0, sizeof hprev);
  for (int s = 0; s <= spr && ok; s++) {
    ab_coupling_output a, b;
    inputs(s + spr, spr / 2, &trim, &c, &h);
    if (memcmp(&c, &cprev, sizeof c) != 0) {
      ab_coupling_rotor_set_controls(ref.rot, &c);
      ab_coupling_runtime_set_controls(rt, &c);
      cprev = c;
    }
    if (memcmp(&h, &hprev, sizeof h) != 0) {
      ab_coupling_rotor_set_hub(ref.rot, &h);
      ab_coupling_runtime_set_hub(rt, &h);
      hprev = h;
    }
    ok = ab_coupling_rotor_get(ctx, ref.rot, &a) == AB_OK && ab_coupling_runtime_get(ctx, rt, &b) == AB_OK;
    scale = fmax(scale, max_abs6(a.hub_fixed));
    for (int d = 0; d < 6; d++)
      err = fmax(err, fabs(a.hub_fixed[d] - b.hub_fixed[d]) / fmax(max_abs6(a.hub_fixed), 1e-300));
    if (ok) ok = ab_coupling_rotor_step(ctx, ref.rot) == AB_OK && ab_coupling_runtime_step(ctx, rt) == AB_OK;
  }
  AB_TEST_CHECK(ok, "%s: stepping: %s", names[kind], ab_test_first_error(ctx));
  printf("%-26s runtime vs loop (%s), 1 rev (hub loads up to %.4g): max rel diff %.3g\n", names[kind],
         ab_coupling_integrator_name(ab_coupling_rotor_integrator(ref.rot)), scale, err);
  /* issue 7 acceptance, 1e-9; blended stations are rebuilt from two section rows (w to rounding) */
  AB_TEST_CHECK(err <= 1e-9 && scale > 100.0, "%s: runtime reproduces the loop: max rel %.3g <= 1e-9", names[kind],
                err);
done:
  ab_coupling_runtime_destroy(&rt);
  ref_destroy(&ref);
  ab_input_model_destroy(&model);
  ab_ctx_clear(ctx);
}

/* the CLI's own history (aeroblade simulate --history), printed with 9 significant digits */
static void test_cli_history(ab_ctx *ctx) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "\"%s\" simulate \"%s\" --revs 2 --history cli_hist.csv > cli_sim.txt 2>&1", AB_CLI, GHM);
  int rc = system(cmd);
  AB_TEST_CHECK(rc == 0, "aeroblade simulate --history ran (rc %d)", rc);
  snprintf(cmd, sizeof cmd, "\"%s\" export \"%s\" --format json -o cli_ghm.json > cli_exp.txt 2>&1", AB_CLI, GHM);
  rc = system(cmd);
  AB_TEST_CHECK(rc == 0, "aeroblade export --format json ran (rc %d)", rc);
  int ncol = 0;
  char **hdr = NULL;
  double *v = NULL;
  const int nrow = ab_test_read_csv("cli_hist.csv", &ncol, &hdr, &v);
  AB_TEST_CHECK(nrow == 2 * 180 + 1, "history rows %d (2 revs of 180 steps + 1)", nrow);
  ab_coupling_runtime *rt = NULL;
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, "cli_ghm.json", rest_opts(), &rt) == AB_OK, "runtime: %s",
                ab_test_first_error(ctx));
  if (nrow > 0 && rt) {
    static const char *cols[6] = {"hub_Fx", "hub_Fy", "hub_Fz", "hub_Mx", "hub_My", "hub_Mz"};
    int ci[6], okc = 1;
    for (int d = 0; d < 6; d++) okc = okc && (ci[d] = ab_test_csv_col(ncol, hdr, cols[d])) >= 0;
    AB_TEST_CHECK(okc, "history has the hub load columns");
    double err = 0.0;
    ab_coupling_output o;
    for (int s = 0; okc && s < nrow; s++) {
      if (ab_coupling_runtime_get(ctx, rt, &o) != AB_OK) break;
      const double *row = v + (size_t)s * (size_t)ncol;
      for (int d = 0; d < 6; d++) {
        const double ref = row[ci[d]];
        /* %.9g printing: half a unit in the 9th digit, 5e-9 relative; near-zero entries against the step's scale */
        err = fmax(err, fabs(o.hub_fixed[d] - ref) / (fabs(ref) + 1e-6 * max_abs6(o.hub_fixed)));
      }
      if (s + 1 < nrow && ab_coupling_runtime_step(ctx, rt) != AB_OK) break;
    }
    printf("runtime vs `aeroblade simulate --history` (%d rows): max rel diff %.3g (CSV printed with %%.9g)\n", nrow,
           err);
    AB_TEST_CHECK(err <= 1e-8, "runtime vs the CLI history: max rel %.3g <= 1e-8 (print precision 5e-9)", err);
  }
  ab_coupling_runtime_destroy(&rt);
  if (nrow > 0) ab_test_free_csv(ncol, hdr, v);
}

/* ---- corrupt, truncated and wrong-typed exports ---------------------------------------------------- */
/* the load must fail with a message naming the file, or (a byte the reader never uses: MAT header text,
 * padding) succeed with the original content — checked through the first outputs */
static int load_outcome(ab_ctx *ctx, const char *path, const ab_coupling_output *good, int *failed) {
  ab_coupling_runtime *rt = NULL;
  ab_ctx_clear(ctx);
  const ab_status st = ab_coupling_runtime_load(ctx, path, rest_opts(), &rt);
  int ok;
  if (st != AB_OK) {
    *failed = 1;
    ok = rt == NULL && ab_ctx_error_count(ctx) > 0 && ab_test_has_message(ctx, path);
    if (!ok) printf("  %s: status %s, message \"%s\"\n", path, ab_status_name(st), ab_test_first_error(ctx));
  } else {
    ab_coupling_output o;
    *failed = 0;
    ok = ab_coupling_runtime_get(ctx, rt, &o) == AB_OK && memcmp(o.hub_fixed, good->hub_fixed, sizeof o.hub_fixed) == 0;
    if (!ok) printf("  %s: loaded with different numbers\n", path);
  }
  ab_coupling_runtime_destroy(&rt);
  ab_ctx_clear(ctx);
  return ok;
}

static int demo_rc(const char *file) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "\"%s\" \"%s\" demo_out.csv > demo_log.txt 2>&1", AB_DEMO, file);
  const int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0);
}

static void test_corrupt(ab_ctx *ctx, const char *good_path, int is_json) {
  long n = 0;
  char *b = slurp(good_path, &n);
  ab_coupling_output good;
  ab_coupling_runtime *rt = NULL;
  AB_TEST_CHECK(b && n > 1000, "read %s (%ld bytes)", good_path, n);
  if (!b) return;
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, good_path, rest_opts(), &rt) == AB_OK &&
                    ab_coupling_runtime_get(ctx, rt, &good) == AB_OK,
                "good export loads");
  ab_coupling_runtime_destroy(&rt);
  const char *bad = is_json ? "bad.json" : "bad.mat";
  /* truncations */
  /* the last bytes of either format carry no data (JSON: the final newline; MAT: element padding), so the
   shortest cut from the end is 16 bytes */
  const long cuts[] = {1, 10, 100, 127, 128, 200, 1000, n / 3, n / 2, n - 64, n - 24, n - 16};
  int tr_fail = 0, tr_ok = 1, demo_ok = 1;
  for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
    int failed = 0;
    spit(bad, b, cuts[i]);
    tr_ok = tr_ok && load_outcome(ctx, bad, &good, &failed);
    tr_fail += failed;
    if (i % 3 == 0) {
      remove("demo_out.csv");
      const int rc = demo_rc(bad);
      FILE *f = fopen("demo_out.csv", "r");
      demo_ok = demo_ok && rc == 1 && f == NULL;
      if (f) fclose(f);
    }
  }
  AB_TEST_CHECK(tr_ok && tr_fail == (int)(sizeof cuts / sizeof cuts[0]),
                "%s truncated at 12 lengths: every load fails with a message naming the file (%d failed)", bad,
                tr_fail);
  AB_TEST_CHECK(demo_ok, "flightmodel_demo exits 1 on truncated %s and writes no CSV", bad);
  /* flipped bytes at 60 positions (deterministic LCG) */
  unsigned long seed = 12345u;
  int fl_fail = 0, fl_ok = 1;
  for (int i = 0; i < 60; i++) {
    seed = seed * 6364136223846793005ul + 1442695040888963407ul;
    const long at = (long)((seed >> 17) % (unsigned long)n);
    char *c = malloc((size_t)n);
    memcpy(c, b, (size_t)n);
    c[at] = (char)(c[at] ^ (1 << (i % 8)));
    spit(bad, c, n);
    free(c);
    int failed = 0;
    fl_ok = fl_ok && load_outcome(ctx, bad, &good, &failed);
    fl_fail += failed;
  }
  printf("%s: 60 flipped bytes -> %d load errors, %d loads with the content intact (bytes the reader skips)\n", bad,
         fl_fail, 60 - fl_fail);
  AB_TEST_CHECK(fl_ok, "%s with flipped bytes: a clear error, or the original content (never other numbers)", bad);
  AB_TEST_CHECK(fl_fail >= 40, "%s: most flips detected (%d of 60)", bad, fl_fail);
  free(b);
}

/* wrong types and values in an otherwise valid JSON export, each with its expected message */
static void test_wrong_types(ab_ctx *ctx, const char *good_path) {
  long n = 0;
  char *b = slurp(good_path, &n);
  static const struct {
    const char *find, *repl, *msg;
  } cases[] = {
      {"\"M\":\t[[", "\"M\":\t\"M\",\"x\":[[", "item 'M' must be a 8 x 8 matrix"},
      {"\"modes\":\t8,", "\"modes\":\t1e9,", "meta.modes = 1e+09 is not a count in 1..64"},
      {"\"modes\":\t8,", "\"modes\":\t\"8\",", "meta.modes must be a number"},
      {"\"nodes\":\t13,", "\"nodes\":\t90000,", "numbers, more than the"},
      {"\"stations\":\t20,", "\"stations\":\t19,", "item 'station_r' must be an array of 19 numbers"},
      {"\"airfoils\":", "\"airfoilz\":", "missing item 'airfoils'"},
      {"\"format_version\":\t1", "\"format_version\":\t2", "export format version 2"},
      {"\"chord\":\t[0.3", "\"chord\":\t[0.4", "content check failed"},
      {"\"ss_outputs\":\t[\"tip_w\"", "\"ss_outputs\":\t[7", "item 'ss_outputs' entry 1 is not a string"},
  };
  for (size_t i = 0; b && i < sizeof cases / sizeof cases[0]; i++) {
    char *at = strstr(b, cases[i].find);
    AB_TEST_CHECK(at != NULL, "case %zu: pattern %s found in the export", i, cases[i].find);
    if (!at) continue;
    FILE *f = fopen("typed.json", "wb");
    fwrite(b, 1, (size_t)(at - b), f);
    fputs(cases[i].repl, f);
    fputs(at + strlen(cases[i].find), f);
    fclose(f);
    ab_coupling_runtime *rt = NULL;
    ab_ctx_clear(ctx);
    const ab_status st = ab_coupling_runtime_load(ctx, "typed.json", rest_opts(), &rt);
    AB_TEST_CHECK(st == AB_E_INPUT && rt == NULL && ab_test_has_message(ctx, cases[i].msg) &&
                      ab_test_has_message(ctx, "typed.json"),
                  "wrong type %zu: expected \"%s\", got %s \"%s\"", i, cases[i].msg, ab_status_name(st),
                  ab_test_first_error(ctx));
    ab_coupling_runtime_destroy(&rt);
  }
  ab_ctx_clear(ctx);
  ab_coupling_runtime *rt = NULL;
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, "no_such_export.json", rest_opts(), &rt) == AB_E_IO &&
                    ab_test_has_message(ctx, "no_such_export.json: cannot open the export file"),
                "missing file: %s", ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  spit("empty.json", "", 0);
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, "empty.json", rest_opts(), &rt) == AB_E_INPUT &&
                    ab_test_has_message(ctx, "empty.json: empty file: not an aeroblade export"),
                "empty file: %s", ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  spit("short.mat", "MATLAB 5.0", 10);
  AB_TEST_CHECK(ab_coupling_runtime_load(ctx, "short.mat", rest_opts(), &rt) == AB_E_INPUT &&
                    ab_test_has_message(ctx, "neither JSON nor a MAT v5 file"),
                "10-byte file: %s", ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(demo_rc("no_such_export.json") == 1, "demo exits 1 on a missing file");
  AB_TEST_CHECK(demo_rc(good_path) == 0, "demo exits 0 on the good export");
  free(b);
}

/* content checks behind the digest: the export is edited in memory and re-written (fresh digest), so each
 * load reaches the check it is meant for */
static void test_validate(ab_ctx *ctx) {
  static const char *const msg[] = {
      "station_r(2) = 0.1 m: stations must increase within the blade",
      "chord(3) = 0 m must be > 0",
      "airfoil_w(1) = 1.5 must lie in [0, 1]",
      "airfoils 'GHM_REP' alpha: alpha must increase (entry 2)",
      "airfoils 'GHM_REP' mach: Mach must increase (entry 2)",
      "meta.radius = 0.3 m and meta.root_offset = 0.4 m: expected 0 <= root_offset < radius",
      "meta.omega_ref = -1 rad/s and meta.H = 1 must be > 0",
      "station 5 names airfoil \"XYZ\" / \"GHM_REP\", not in the airfoils item",
      "meta.inflow = \"vortex\": expected uniform, peters-haquang or peters-he",
      "item 'M' (1, 1) is not a number",
      "is not the midpoint",
      NULL, /* case 11: loads (see there) */
  };
  const int ncase = (int)(sizeof msg / sizeof msg[0]);
  for (int c = 0; c < ncase; c++) {
    ab_exp e;
    ab_ctx_clear(ctx);
    if (ab_export_read(ctx, "same.json", &e) != AB_OK) {
      AB_TEST_CHECK(0, "re-read same.json: %s", ab_test_first_error(ctx));
      return;
    }
    ab_exp_table *cl = &e.af[0].t[0];
    switch (c) {
      case 0:
        e.arr[EXP_STATION_R][1] = 0.1;
        break;
      case 1:
        e.arr[EXP_CHORD][2] = 0.0;
        break;
      case 2:
        e.arr[EXP_AIRFOIL_W][0] = 1.5;
        break;
      case 3:
        cl->alpha[1] = cl->alpha[0];
        break;
      case 4:
        cl->mach[1] = cl->mach[0];
        break;
      case 5:
        e.num[EXM_RADIUS] = 0.3;
        break;
      case 6:
        e.num[EXM_OMEGA_REF] = -1.0;
        break;
      case 7:
        ab_free(e.st_airfoil[4]);
        e.st_airfoil[4] = ab_strdup(ctx, "XYZ");
        break;
      case 8:
        ab_free(e.str[EXS_INFLOW]);
        e.str[EXS_INFLOW] = ab_strdup(ctx, "vortex");
        break;
      case 9:
        e.arr[EXP_M][0] = NAN;
        break; /* written as null in JSON */
      case 10:
        e.arr[EXP_STATION_R][3] += 0.01;
        break;
      case 11: {
        /* a 120-angle CL table: legal in the export and, the tables going to aero in memory (ab_input_c81_create),
         * no longer stopped by the 99-entry limit of the C81 file layout the loader used to write */
        double *a = ab_calloc(ctx, 120, sizeof *a), *v = ab_calloc(ctx, 120 * (size_t)cl->n_mach, sizeof *v);
        for (int i = 0; i < 120; i++) a[i] = -180.0 + 3.0 * i;
        ab_free(cl->alpha);
        ab_free(cl->val);
        cl->alpha = a;
        cl->val = v;
        cl->n_alpha = 120;
        break;
      }
      default:
        break;
    }
    ab_status st = ab_export_write_json(ctx, &e, "edited.json");
    ab_export_clear(&e);
    ab_coupling_runtime *rt = NULL;
    if (st == AB_OK) st = ab_coupling_runtime_load(ctx, "edited.json", rest_opts(), &rt);
    if (msg[c])
      AB_TEST_CHECK(st == AB_E_INPUT && rt == NULL && ab_test_has_message(ctx, msg[c]),
                    "content check %d: expected \"%s\", got %s \"%s\"", c, msg[c], ab_status_name(st),
                    ab_test_first_error(ctx));
    else
      AB_TEST_CHECK(st == AB_OK && rt && ab_coupling_runtime_step(ctx, rt) == AB_OK,
                    "content check %d: a 120-angle CL table loads and steps: %s", c, ab_test_first_error(ctx));
    ab_coupling_runtime_destroy(&rt);
  }
  ab_ctx_clear(ctx);
}

/* export error paths */
static void test_export_errors(ab_ctx *ctx, const ab_input_model *ghm) {
  ab_input_model *beam_only = NULL;
  ab_ctx_clear(ctx);
  ab_status st = ab_input_model_read(ctx, AB_EXAMPLES_DIR "/uniform_beam.yaml", &beam_only);
  AB_TEST_CHECK(st == AB_OK, "read uniform_beam.yaml: %s", ab_test_first_error(ctx));
  if (beam_only) {
    st = ab_coupling_export_write(ctx, beam_only, NULL, "beam.mat", NULL);
    AB_TEST_CHECK(st == AB_E_INPUT && ab_test_has_message(ctx, "export: the model has no aero block"),
                  "export of a model without aero: %s", ab_test_first_error(ctx));
  }
  ab_ctx_clear(ctx);
  ab_coupling_export_opts o;
  ab_coupling_export_opts_default(&o);
  o.format = AB_COUPLING_EXPORT_JSON;
  st = ab_coupling_export_write(ctx, ghm, &o, "no_such_dir/x.json", NULL);
  AB_TEST_CHECK(st == AB_E_IO, "export into a missing directory: %s %s", ab_status_name(st), ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  o.format = AB_COUPLING_EXPORT_MAT;
  st = ab_coupling_export_write(ctx, ghm, &o, "no_such_dir/x.mat", NULL);
  AB_TEST_CHECK(st == AB_E_IO, "MAT export into a missing directory: %s %s", ab_status_name(st),
                ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  o.n_modes = 100;
  st = ab_coupling_export_write(ctx, ghm, &o, "x.mat", NULL);
  AB_TEST_CHECK(st != AB_OK && ab_ctx_error_count(ctx) > 0, "100 modes of a 72-DOF beam: %s", ab_test_first_error(ctx));
  ab_ctx_clear(ctx);
  ab_input_model_destroy(&beam_only);
}

/* allocation failures while loading: every one is a clean AB_E_NOMEM (no leak under ASan) */
static void test_alloc_fail(ab_ctx *ctx) {
  int ok = 1, k;
  for (k = 1; k < 100000; k++) {
    ab_coupling_runtime *rt = NULL;
    ab_ctx_clear(ctx);
    ab_ctx_set_alloc_fail(ctx, k, 0);
    const ab_status st = ab_coupling_runtime_load(ctx, "same.json", rest_opts(), &rt);
    ab_ctx_set_alloc_fail(ctx, 0, 0);
    ab_coupling_runtime_destroy(&rt);
    if (st == AB_OK) break;
    ok = ok && st == AB_E_NOMEM && rt == NULL;
  }
  ab_ctx_clear(ctx);
  AB_TEST_CHECK(ok && k > 10, "runtime load under %d injected allocation failures: AB_E_NOMEM each time", k - 1);
}

/* the loader writes no temporary files: nothing in $TMPDIR after all the loads, and an unusable TMPDIR is no
 * obstacle (the airfoil tables go to aero in memory; the strace check of tests/export/test_runtime.c shows that
 * loading opens the export file only) */
static int dir_entries(const char *dir) {
  char cmd[512];
  snprintf(cmd, sizeof cmd, "test -z \"$(ls -A '%s')\"", dir);
  return system(cmd) == 0 ? 0 : 1;
}

static void test_tmpdir(ab_ctx *ctx) {
  AB_TEST_CHECK(dir_entries("rt_tmp") == 0, "nothing left in $TMPDIR after all the loads");
  setenv("TMPDIR", "no_such_tmp_dir", 1);
  ab_coupling_runtime *rt = NULL;
  ab_ctx_clear(ctx);
  const ab_status st = ab_coupling_runtime_load(ctx, "same.json", rest_opts(), &rt);
  AB_TEST_CHECK(st == AB_OK && rt != NULL, "unusable TMPDIR: the load needs none: %s \"%s\"", ab_status_name(st),
                ab_test_first_error(ctx));
  ab_coupling_runtime_destroy(&rt);
  ab_ctx_clear(ctx);
  setenv("TMPDIR", "rt_tmp", 1);
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *model = NULL;
  ab_ctx_create(&ctx);
  (void)system("rm -rf rt_tmp && mkdir rt_tmp");
  setenv("TMPDIR", "rt_tmp", 1);
  test_sha256();
  AB_TEST_CHECK(ab_input_model_read(ctx, GHM, &model) == AB_OK, "read %s: %s", GHM, ab_test_first_error(ctx));
  if (model) {
    test_identical(ctx, model);
    test_reproduces(ctx, model);
    test_set_omega(ctx, model);
    for (int k = 0; k < 4; k++) test_variant(ctx, k);
    test_cli_history(ctx);
    test_corrupt(ctx, "same.json", 1);
    test_corrupt(ctx, "same.mat", 0);
    test_wrong_types(ctx, "same.json");
    test_validate(ctx);
    test_export_errors(ctx, model);
    test_alloc_fail(ctx);
    test_tmpdir(ctx);
  }
  ab_input_model_destroy(&model);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
