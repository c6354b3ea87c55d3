/* Cross-formulation through the blade assembler (ab_beam_create): the shear-rigid Timoshenko element and the flt
 * element on the same blade. Issue 3 acceptance: within 0.3 % for the first 8 modes of a twisted blade with
 * centre-of-mass and shear-centre offsets. Also the uniform rotating beam through the assembler with --element flt
 * (issue 3: "every uniform-beam check of the modes issue passes with --element flt at the same tolerances").
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <lapacke.h>

#include "ab_test.h"
#include "beam/ab_beam.h"
#include "modal/ab_modal.h"

#define NST 3

typedef struct cmodel {
  ab_input_model m;
  double col[AB_INPUT_NCOL][NST];
} cmodel;

static void set_col(cmodel *c, int k, double a, double b, double d) {
  c->m.sections.col[k] = c->col[k];
  c->col[k][0] = a, c->col[k][1] = b, c->col[k][2] = d;
}

/* Twisted, tapered blade, R = 5 m, root offset 0.4 m, clamped, 8 deg pitch, -16 deg linear twist, centre of mass
 * 2-4 cm ahead of the elastic axis, shear centre 1-2 cm behind/ahead, inertia twist distinct from the structural
 * twist. Shear-rigid (no GA columns). */
static void twisted_model(cmodel *c, int nel, double precone) {
  memset(c, 0, sizeof *c);
  c->m.name = (char *)"twisted offset blade";
  c->m.format = "yaml";
  c->m.rotor.blades = 1;
  c->m.rotor.radius = 5.0;
  c->m.rotor.omega = 40.0;
  c->m.rotor.precone = precone;
  c->m.root.type = AB_INPUT_ROOT_CLAMPED;
  c->m.root.offset = 0.4;
  c->m.pitch = 8 * AB_DEG;
  c->m.n_elements = nel;
  c->m.sections.n = NST;
  c->m.structure.stiffness_factor = 1;
  c->m.structure.f_flap = c->m.structure.f_lag = c->m.structure.f_torsion = c->m.structure.f_axial = 1;
  c->m.structure.f_mass = c->m.structure.f_damping = 1;
  set_col(c, AB_INPUT_COL_R, 0.4, 2.7, 5.0);
  set_col(c, AB_INPUT_COL_MASS, 10.0, 7.5, 6.0);
  set_col(c, AB_INPUT_COL_EI_FLAP, 2.5e5, 1.6e5, 1.1e5);
  set_col(c, AB_INPUT_COL_EI_LAG, 1.2e6, 9.0e5, 6.5e5);
  set_col(c, AB_INPUT_COL_GJ, 5.0e4, 3.5e4, 2.8e4);
  set_col(c, AB_INPUT_COL_EA, 3.0e8, 2.2e8, 1.8e8);
  set_col(c, AB_INPUT_COL_I_FLAP, 0.003, 0.0022, 0.0016);
  set_col(c, AB_INPUT_COL_I_LAG, 0.08, 0.06, 0.045);
  set_col(c, AB_INPUT_COL_TWIST, 0.0, -8 * AB_DEG, -16 * AB_DEG);
  set_col(c, AB_INPUT_COL_INERTIA_TWIST, 2 * AB_DEG, -7 * AB_DEG, -13 * AB_DEG);
  set_col(c, AB_INPUT_COL_CG_OFFSET, 0.04, 0.03, 0.02);
  set_col(c, AB_INPUT_COL_SC_OFFSET, -0.01, 0.005, 0.02);
}

/* Lowest n frequencies (rad/s) of (H Ke + Omega^2 Komega) x = omega^2 M x by dense dsygvd. */
static int beam_freqs(ab_ctx *ctx, const ab_input_model *m, ab_beam_element el, double Omega, int n, double *om) {
  ab_beam_opts o;
  ab_beam *b = NULL;
  int info = -1;
  ab_beam_opts_default(&o);
  o.element = el;
  if (ab_beam_create(ctx, m, &o, &b) != AB_OK) {
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
    return -1;
  }
  {
    const int N = ab_beam_n_dof(b);
    double *K = malloc(sizeof(double) * N * N), *W = malloc(sizeof(double) * N * N),
           *M = malloc(sizeof(double) * N * N);
    double *ev = malloc(sizeof(double) * N);
    ab_fem_matrix_to_dense(ab_beam_Ke(b), K);
    ab_fem_matrix_to_dense(ab_beam_Komega(b), W);
    ab_fem_matrix_to_dense(ab_beam_M(b), M);
    for (int i = 0; i < N * N; i++) K[i] += Omega * Omega * W[i];
    info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'N', 'U', N, K, N, M, N, ev);
    for (int i = 0; i < n && i < N; i++) om[i] = sqrt(ev[i]);
    free(K), free(W), free(M), free(ev);
  }
  ab_beam_destroy(&b);
  return info;
}

/* First nwant frequencies of modes whose kinetic energy is mostly of `kind` (uncoupled blades: all of it). */
static int beam_kind_freqs(ab_ctx *ctx, const ab_input_model *m, ab_beam_element el, double Omega, ab_beam_kind kind,
                           int nwant, double *out) {
  ab_beam_opts o;
  ab_beam *b = NULL;
  int found = 0;
  ab_beam_opts_default(&o);
  o.element = el;
  if (ab_beam_create(ctx, m, &o, &b) != AB_OK) return -1;
  {
    const int N = ab_beam_n_dof(b);
    const ab_beam_kind *kd = ab_beam_dof_kind(b);
    double *K = malloc(sizeof(double) * N * N), *W = malloc(sizeof(double) * N * N),
           *M = malloc(sizeof(double) * N * N);
    double *M0 = malloc(sizeof(double) * N * N), *ev = malloc(sizeof(double) * N);
    ab_fem_matrix_to_dense(ab_beam_Ke(b), K);
    ab_fem_matrix_to_dense(ab_beam_Komega(b), W);
    ab_fem_matrix_to_dense(ab_beam_M(b), M);
    memcpy(M0, M, sizeof(double) * N * N);
    for (int i = 0; i < N * N; i++) K[i] += Omega * Omega * W[i];
    if (LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', N, K, N, M, N, ev) == 0)
      for (int k = 0; k < N && found < nwant; k++) {
        const double *x = K + (size_t)k * N;
        double f = 0;
        for (int i = 0; i < N; i++)
          if (kd[i] == kind)
            for (int j = 0; j < N; j++)
              if (kd[j] == kind) f += x[i] * M0[i + (size_t)j * N] * x[j];
        if (f > 0.5) out[found++] = sqrt(ev[k]);
      }
    free(K), free(W), free(M), free(M0), free(ev);
  }
  ab_beam_destroy(&b);
  return found;
}

static void print_table(const char *what, double Omega, const double *ft, const double *ff, int n) {
  printf("%s, Omega = %g rad/s\n  mode  timoshenko [rad/s]  flt [rad/s]  rel diff\n", what, Omega);
  for (int k = 0; k < n; k++) printf("  %4d  %18.6f  %11.6f  %+.2e\n", k + 1, ft[k], ff[k], ff[k] / ft[k] - 1);
}

/* flt (nel elements) against Timoshenko Richardson-extrapolated from nel/2 and nel elements. The Timoshenko
 * element's torsion (linear-in-x static field) converges as O(h^2), the flt's quadratic torsion as O(h^4): at 80
 * elements the flt value is converged to < 1e-6 and the extrapolation T_nel + (T_nel - T_nel/2)/3 removes the
 * Timoshenko h^2 error (its bending modes, O(h^4), change by < 1e-6 under it). */
static void compare_converged(ab_ctx *ctx, const char *what, cmodel *c, int nel, double Omega, double tol) {
  double t1[8], t2[8], te[8], ff[8], worst = 0;
  c->m.n_elements = nel / 2;
  AB_TEST_CHECK(beam_freqs(ctx, &c->m, AB_BEAM_TIMOSHENKO, Omega, 8, t1) == 0, "%s: timoshenko modes", what);
  c->m.n_elements = nel;
  AB_TEST_CHECK(beam_freqs(ctx, &c->m, AB_BEAM_TIMOSHENKO, Omega, 8, t2) == 0, "%s: timoshenko modes", what);
  AB_TEST_CHECK(beam_freqs(ctx, &c->m, AB_BEAM_FLT, Omega, 8, ff) == 0, "%s: flt modes", what);
  for (int k = 0; k < 8; k++) te[k] = t2[k] + (t2[k] - t1[k]) / 3.0;
  print_table(what, Omega, te, ff, 8);
  for (int k = 0; k < 8; k++) {
    char msg[160];
    snprintf(msg, sizeof msg, "%s Omega %g: mode %d flt vs timoshenko (extrapolated)", what, Omega, k + 1);
    AB_TEST_REL(ff[k], te[k], tol, msg);
    worst = fmax(worst, fabs(ff[k] / te[k] - 1));
  }
  printf("  worst %.2e (tolerance %.1e)\n", worst, tol);
}

/* Uniform Bir beam through the assembler with --element flt (issue 3: the uniform-beam checks of the modes issue
 * pass with flt at the same tolerances): flap modes vs Wright et al. 1982 (0.05 %), tip mass M_tip = m L as a
 * model point mass (its tension added by beam.c) vs Bir 2010 Table 5 (0.3 %). */
static void uniform_through_assembler(ab_ctx *ctx) {
  cmodel c;
  ab_input_point_mass pm;
  const double L = 31.623;
  int nrow, ncol, nrow2, ncol2;
  char **hdr, **hdr2, path[1024];
  double *ref = NULL, *ref2 = NULL, worst = 0, worst2 = 0;
  memset(&c, 0, sizeof c);
  c.m.format = "yaml";
  c.m.rotor.blades = 1;
  c.m.rotor.radius = L;
  c.m.root.type = AB_INPUT_ROOT_CLAMPED;
  c.m.n_elements = 20;
  c.m.sections.n = NST;
  c.m.structure.stiffness_factor = 1;
  c.m.structure.f_flap = c.m.structure.f_lag = c.m.structure.f_torsion = c.m.structure.f_axial = 1;
  c.m.structure.f_mass = c.m.structure.f_damping = 1;
  set_col(&c, AB_INPUT_COL_R, 0, L / 2, L);
  set_col(&c, AB_INPUT_COL_MASS, 100, 100, 100);
  set_col(&c, AB_INPUT_COL_EI_FLAP, 1e8, 1e8, 1e8);
  set_col(&c, AB_INPUT_COL_EI_LAG, 1e9, 1e9, 1e9);
  set_col(&c, AB_INPUT_COL_GJ, 1e5, 1e5, 1e5);
  set_col(&c, AB_INPUT_COL_EA, 1e11, 1e11, 1e11);
  set_col(&c, AB_INPUT_COL_I_FLAP, 1e-4, 1e-4, 1e-4);
  set_col(&c, AB_INPUT_COL_I_LAG, 1e-4, 1e-4, 1e-4);
  snprintf(path, sizeof path, "%s/rotating_beam_wright1982.csv", AB_REFERENCE_DIR);
  nrow = ab_test_read_csv(path, &ncol, &hdr, &ref);
  snprintf(path, sizeof path, "%s/rotating_beam_tipmass_bir2010.csv", AB_REFERENCE_DIR);
  nrow2 = ab_test_read_csv(path, &ncol2, &hdr2, &ref2);
  AB_TEST_CHECK(nrow == 13 && nrow2 == 13, "reference tables read (%d, %d rows)", nrow, nrow2);
  for (int r = 0; r < nrow; r++) {
    double f[3];
    int nf = beam_kind_freqs(ctx, &c.m, AB_BEAM_FLT, ref[r * ncol], AB_BEAM_KIND_FLAP, 3, f);
    AB_TEST_CHECK(nf == 3, "assembler flt: 3 flap modes at lambda %g (%d)", ref[r * ncol], nf);
    for (int k = 0; k < nf; k++) {
      char msg[96];
      snprintf(msg, sizeof msg, "assembler flt, Wright 1982 lambda %g mode %d", ref[r * ncol], k + 1);
      AB_TEST_REL(f[k], ref[r * ncol + 1 + k], 5e-4, msg); /* 0.05 %, issue 2 acceptance */
      worst = fmax(worst, fabs(f[k] / ref[r * ncol + 1 + k] - 1));
    }
  }
  memset(&pm, 0, sizeof pm);
  pm.r = L;
  pm.mass = 100 * L;
  c.m.point_masses = &pm;
  c.m.n_point_masses = 1;
  for (int r = 0; r < nrow2; r++) {
    double f[2];
    int nf = beam_kind_freqs(ctx, &c.m, AB_BEAM_FLT, ref2[r * ncol2], AB_BEAM_KIND_FLAP, 2, f);
    AB_TEST_CHECK(nf == 2, "assembler flt tip mass: 2 flap modes (%d)", nf);
    for (int k = 0; k < nf; k++) {
      char msg[96];
      snprintf(msg, sizeof msg, "assembler flt, tip mass (Bir 2010) lambda %g mode %d", ref2[r * ncol2], k + 1);
      AB_TEST_REL(f[k], ref2[r * ncol2 + 1 + k], 3e-3, msg); /* 0.3 %, brief; table printed to 4 digits */
      worst2 = fmax(worst2, fabs(f[k] / ref2[r * ncol2 + 1 + k] - 1));
    }
  }
  printf("assembler + flt, uniform Bir beam 20 elements: Wright flap worst %.2e, tip mass worst %.2e\n", worst, worst2);
  ab_test_free_csv(ncol, hdr, ref);
  ab_test_free_csv(ncol2, hdr2, ref2);
}

/* Lowest n gyroscopic (Coriolis) frequencies |Im s| of M s^2 + Omega G s + K (ab_modal, ARPACK shift-invert);
 * with_G = 0 solves the same pencil without G (undamped frequencies). */
static int gyro_freqs(ab_ctx *ctx, const ab_input_model *m, ab_beam_element el, double Omega, int with_G, int n,
                      double *om) {
  ab_beam_opts o;
  ab_beam *b = NULL;
  ab_modal_opts mo;
  ab_modal_gyro *g = NULL;
  ab_modal_result *res = NULL;
  ab_fem_matrix *G0 = NULL;
  int ok = 0;
  ab_beam_opts_default(&o);
  o.element = el;
  ab_modal_opts_default(&mo);
  mo.n_modes = n;
  if (ab_beam_create(ctx, m, &o, &b) == AB_OK && ab_fem_matrix_copy(ctx, ab_beam_G(b), &G0) == AB_OK) {
    if (!with_G) ab_fem_matrix_scale(G0, 0.0);
    if (ab_modal_gyro_create(ctx, ab_beam_M(b), ab_beam_Ke(b), ab_beam_Komega(b), G0, NULL, &mo, &g) == AB_OK &&
        ab_modal_result_create(ctx, ab_beam_n_dof(b), n, &res) == AB_OK &&
        ab_modal_gyro_solve(ctx, g, 1.0, Omega, NULL, res) == AB_OK && res->n >= n) {
      for (int k = 0; k < n; k++) om[k] = res->omega[k];
      ok = 1;
    }
  }
  for (int i = 0; !ok && i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
  ab_modal_result_destroy(&res);
  ab_modal_gyro_destroy(&g);
  ab_fem_matrix_destroy(&G0);
  ab_beam_destroy(&b);
  return ok;
}

/* Coriolis matrix G of flt against timoshenko's: gyroscopic frequencies of a preconed blade with a soft axial
 * stiffness (EA lowered so that the lag-axial Coriolis coupling 2 m Omega (u' v - v' u) and the precone flap-lag
 * coupling move the lag modes visibly), Timoshenko extrapolated from 40/80 elements as above. */
static void compare_gyro(ab_ctx *ctx) {
  cmodel c;
  const int n = 6;
  double f0[6], ff[6], t1[6], t2[6], te[6], worst = 0, shift = 0;
  twisted_model(&c, 80, 3 * AB_DEG);
  set_col(&c, AB_INPUT_COL_CG_OFFSET, 0, 0, 0);
  set_col(&c, AB_INPUT_COL_SC_OFFSET, 0, 0, 0);
  set_col(&c, AB_INPUT_COL_EA, 3.0e6, 2.2e6, 1.8e6);
  AB_TEST_CHECK(gyro_freqs(ctx, &c.m, AB_BEAM_FLT, 40.0, 0, n, f0), "flt modes without G");
  AB_TEST_CHECK(gyro_freqs(ctx, &c.m, AB_BEAM_FLT, 40.0, 1, n, ff), "flt gyroscopic modes");
  c.m.n_elements = 40;
  AB_TEST_CHECK(gyro_freqs(ctx, &c.m, AB_BEAM_TIMOSHENKO, 40.0, 1, n, t1), "timoshenko gyroscopic modes (40)");
  c.m.n_elements = 80;
  AB_TEST_CHECK(gyro_freqs(ctx, &c.m, AB_BEAM_TIMOSHENKO, 40.0, 1, n, t2), "timoshenko gyroscopic modes (80)");
  printf(
      "gyroscopic modes, soft-axial preconed blade, Omega = 40 rad/s\n  mode  flt without G  flt with G  timoshenko "
      "with G  rel diff\n");
  for (int k = 0; k < n; k++) {
    char msg[96];
    te[k] = t2[k] + (t2[k] - t1[k]) / 3.0;
    printf("  %4d  %12.6f  %10.6f  %17.6f  %+.2e\n", k + 1, f0[k], ff[k], te[k], ff[k] / te[k] - 1);
    snprintf(msg, sizeof msg, "gyroscopic mode %d flt vs timoshenko", k + 1);
    AB_TEST_REL(ff[k], te[k], 1e-5, msg); /* same physics, converged discretisations (see case 1) */
    worst = fmax(worst, fabs(ff[k] / te[k] - 1));
    shift = fmax(shift, fabs(ff[k] / f0[k] - 1));
  }
  /* the comparison must be able to fail: the Coriolis terms move some mode by much more than the tolerance */
  AB_TEST_CHECK(shift > 1e-3, "Coriolis shift of the frequencies %.2e, expected > 1e-3", shift);
  printf("  worst %.2e, largest Coriolis shift %.2e\n", worst, shift);
}

/* Rigid articulated uniform blade through the assembler's hinged root with flt elements: flap and lag per-rev
 * within 0.05 % (issue 2 acceptance) of nu_beta^2 = 1 + 3e/(2(1-e)), nu_zeta^2 = 3e/(2(1-e)) (reference README;
 * e.g. Johnson, Helicopter Theory, 1980, sec. 9.2/12.1), hinge at e R = 0.05 R. Very stiff blade: the first
 * elastic flap mode is ~5400 rad/s, so its effect on the rigid modes at Omega = 10 rad/s is ~(10/5400)^2 ~ 3e-6. */
static void hinged_rigid(ab_ctx *ctx) {
  cmodel c;
  const double R = 10.0, e = 0.05, Omega = 10.0;
  double f[1], l[1];
  memset(&c, 0, sizeof c);
  c.m.format = "yaml";
  c.m.rotor.blades = 1;
  c.m.rotor.radius = R;
  c.m.root.type = AB_INPUT_ROOT_HINGED;
  c.m.root.offset = e * R;
  c.m.n_elements = 10;
  c.m.sections.n = NST;
  c.m.structure.stiffness_factor = 1;
  c.m.structure.f_flap = c.m.structure.f_lag = c.m.structure.f_torsion = c.m.structure.f_axial = 1;
  c.m.structure.f_mass = c.m.structure.f_damping = 1;
  set_col(&c, AB_INPUT_COL_R, e * R, 5.0, R);
  set_col(&c, AB_INPUT_COL_MASS, 10, 10, 10);
  set_col(&c, AB_INPUT_COL_EI_FLAP, 1e10, 1e10, 1e10);
  set_col(&c, AB_INPUT_COL_EI_LAG, 2e10, 2e10, 2e10);
  set_col(&c, AB_INPUT_COL_GJ, 1e8, 1e8, 1e8);
  set_col(&c, AB_INPUT_COL_EA, 1e11, 1e11, 1e11);
  set_col(&c, AB_INPUT_COL_I_FLAP, 1e-4, 1e-4, 1e-4);
  set_col(&c, AB_INPUT_COL_I_LAG, 1e-4, 1e-4, 1e-4);
  AB_TEST_CHECK(beam_kind_freqs(ctx, &c.m, AB_BEAM_FLT, Omega, AB_BEAM_KIND_FLAP, 1, f) == 1, "hinged: flap mode");
  AB_TEST_CHECK(beam_kind_freqs(ctx, &c.m, AB_BEAM_FLT, Omega, AB_BEAM_KIND_LAG, 1, l) == 1, "hinged: lag mode");
  {
    double nb = sqrt(1 + 1.5 * e / (1 - e)), nz = sqrt(1.5 * e / (1 - e));
    printf("hinged rigid blade (flt via assembler), e = %g: flap %.6f /rev (exact %.6f), lag %.6f /rev (exact %.6f)\n",
           e, f[0] / Omega, nb, l[0] / Omega, nz);
    AB_TEST_REL(f[0] / Omega, nb, 5e-4, "hinged rigid flap per rev");
    AB_TEST_REL(l[0] / Omega, nz, 5e-4, "hinged rigid lag per rev");
  }
}

int main(void) {
  ab_ctx *ctx = NULL;
  cmodel c;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  uniform_through_assembler(ctx);
  hinged_rigid(ctx);

  /* 1. Non-rotating: the two elements implement the same energy functional (section model of beam/flt.c and
   *    beam/timoshenko.c: EI about the tension centre, shear-centre DOF axis, mass moments about the elastic axis
   *    along theta_I); only the discretisation differs, so the converged frequencies agree to round-off level. */
  twisted_model(&c, 80, 0.0);
  compare_converged(ctx, "twisted offset blade (flt 80 el., timoshenko 40/80 el. extrapolated)", &c, 80, 0.0, 1e-5);
  /* 2. Rotating, centre of mass on the flexural (shear-centre) axis: cg and shear-centre offsets zeroed, twist,
   *    inertia twist, pitch, taper and precone kept, a tension-centre offset and kA2 added. The rotating terms
   *    (tension, spin softening, propeller moment with theta_I, rotary-inertia terms, T e_A phi kappa_n,
   *    T kA2 phi'^2) agree to the same level. */
  twisted_model(&c, 80, 3 * AB_DEG);
  set_col(&c, AB_INPUT_COL_CG_OFFSET, 0, 0, 0);
  set_col(&c, AB_INPUT_COL_SC_OFFSET, 0, 0, 0);
  set_col(&c, AB_INPUT_COL_TC_OFFSET, 0.015, 0.01, 0.005); /* EA e_A coupling and tension term -T e_A phi kappa_n */
  set_col(&c, AB_INPUT_COL_KA2, 3e-3, 2e-3, 1e-3);         /* tension-torsion T kA2 phi'^2 */
  compare_converged(ctx,
                    "same blade, cg and shear centre on the elastic axis, tension centre offset, kA2, precone 3 deg",
                    &c, 80, 40.0, 1e-5);
  /* 3. Rotating with the centre-of-mass offset (issue 3 acceptance 0.3 %, issue 15: one answer). Both elements
   *    expand the section rotation as the Hodges-Dowell lag-flap-twist sequence (docs/theory.md, "Centrifugal
   *    c.g.-offset couplings"), so they share the centrifugal potential with its full coupling
   *    m Omega^2 r e_g (w' cos - v' sin) phi; measured 7e-7 (a rotation-vector expansion in one element, half that
   *    coupling, would leave 6e-4). */
  twisted_model(&c, 80, 0.0);
  compare_converged(ctx, "twisted offset blade", &c, 80, 40.0, 1e-5);
  twisted_model(&c, 80, 3 * AB_DEG);
  compare_converged(ctx, "twisted offset blade, precone 3 deg", &c, 80, 40.0, 1e-5);
  compare_gyro(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
