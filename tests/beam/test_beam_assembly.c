/* Blade assembly (beam/beam.c): ARPACK vs dense on a coupled blade, residuals and M-orthonormality,
 * global matrix properties, point masses, roots, factors, summary, eval, every error path, allocation failures.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include "ab_test.h"
#include "beam/beam_fixture.h"

static int has_msg(ab_ctx *ctx, const char *needle) {
  for (int i = 0; i < ab_ctx_error_count(ctx); i++)
    if (strstr(ab_ctx_error_get(ctx, i)->msg, needle)) return 1;
  printf("  (messages:");
  for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf(" [%s]", ab_ctx_error_get(ctx, i)->msg);
  printf(")\n");
  return 0;
}

static ab_beam *make(ab_ctx *ctx, bf_model *f, int nel) {
  ab_beam *b = NULL;
  ab_beam_opts o;
  ab_beam_opts_default(&o);
  o.n_elements = nel;
  if (ab_beam_create(ctx, &f->m, &o, &b) != AB_OK)
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
  return b;
}

/* A twisted, tapered blade with centre-of-mass, tension-centre and shear-centre offsets, shear flexibility,
 * precone and root pitch, a tip mass with offset and inertias and a tuning mass inside an element. */
static void twisted_blade(bf_model *f) {
  double r[3] = {0.5, 3.0, 5.5}, m[3] = {14.0, 10.0, 7.0}, ef[3] = {2.0e5, 1.4e5, 0.8e5}, el[3] = {5e6, 3.5e6, 2e6};
  double gj[3] = {8e4, 6e4, 4e4}, ea[3] = {3e8, 2.5e8, 2e8}, If[3] = {0.004, 0.003, 0.002}, Il[3] = {0.08, 0.06, 0.04};
  double tw[3] = {12 * AB_DEG, 4 * AB_DEG, -6 * AB_DEG}, cg[3] = {0.03, 0.02, 0.035}, tc[3] = {0.01, 0.0, -0.01};
  double sc[3] = {-0.005, 0.0, 0.004}, ga[3] = {3e7, 2.5e7, 2e7}, gl[3] = {5e7, 4e7, 3e7},
         ka[3] = {0.004, 0.003, 0.002};
  bf_uniform(f, 0.5, 5.0, 1, 1, 1, 1, 1, 1, 1, 40);
  f->m.sections.n = 3;
  bf_col(f, AB_INPUT_COL_R, r);
  bf_col(f, AB_INPUT_COL_MASS, m);
  bf_col(f, AB_INPUT_COL_EI_FLAP, ef);
  bf_col(f, AB_INPUT_COL_EI_LAG, el);
  bf_col(f, AB_INPUT_COL_GJ, gj);
  bf_col(f, AB_INPUT_COL_EA, ea);
  bf_col(f, AB_INPUT_COL_I_FLAP, If);
  bf_col(f, AB_INPUT_COL_I_LAG, Il);
  bf_col(f, AB_INPUT_COL_TWIST, tw);
  bf_col(f, AB_INPUT_COL_CG_OFFSET, cg);
  bf_col(f, AB_INPUT_COL_TC_OFFSET, tc);
  bf_col(f, AB_INPUT_COL_SC_OFFSET, sc);
  bf_col(f, AB_INPUT_COL_GA_FLAP, ga);
  bf_col(f, AB_INPUT_COL_GA_LAG, gl);
  bf_col(f, AB_INPUT_COL_KA2, ka);
  f->m.rotor.precone = 2.5 * AB_DEG;
  f->m.pitch = 6 * AB_DEG;
  f->m.n_point_masses = 2;
  f->pm[0] = (ab_input_point_mass){5.5, 1.5, 0.02, 0.001, 0.004, 0.005, AB_SRCLOC_NONE};
  f->pm[1] = (ab_input_point_mass){3.3, 0.8, -0.01, 0.0, 0.0, 0.0, AB_SRCLOC_NONE};
}

static void test_arpack_vs_dense(ab_ctx *ctx) {
  bf_model f;
  ab_beam *b;
  double Omega = 40.0, *w = NULL, *V = NULL, worst = 0, worst_res = 0, worst_orth = 0;
  ab_modal_result *r;
  int n;
  twisted_blade(&f);
  b = make(ctx, &f, 40);
  AB_TEST_CHECK(b != NULL, "twisted blade assembles");
  if (!b) return;
  n = ab_beam_n_dof(b);
  AB_TEST_CHECK(n == 240, "40 elements x 6 free DOFs: %d", n);
  /* global matrix properties (fem measure: max |A - s A^T| / max |A|) */
  AB_TEST_CHECK(ab_fem_matrix_symmetry(ab_beam_M(b), 1) < 1e-14, "M symmetric: %.2g",
                ab_fem_matrix_symmetry(ab_beam_M(b), 1));
  AB_TEST_CHECK(ab_fem_matrix_symmetry(ab_beam_Ke(b), 1) < 1e-13, "Ke symmetric: %.2g",
                ab_fem_matrix_symmetry(ab_beam_Ke(b), 1));
  AB_TEST_CHECK(ab_fem_matrix_symmetry(ab_beam_Komega(b), 1) < 1e-13, "Komega symmetric: %.2g",
                ab_fem_matrix_symmetry(ab_beam_Komega(b), 1));
  AB_TEST_CHECK(ab_fem_matrix_symmetry(ab_beam_G(b), -1) < 1e-14 && ab_fem_matrix_max_abs(ab_beam_G(b)) > 0,
                "G skew-symmetric: %.2g", ab_fem_matrix_symmetry(ab_beam_G(b), -1));
  AB_TEST_CHECK(ab_beam_C(b) == NULL, "no damper, no C");
  /* ARPACK shift-invert vs LAPACKE dsygvd on the same matrices: 1e-9 relative (issue 2 acceptance) */
  r = bf_modes(ctx, b, Omega, 10);
  w = malloc(sizeof(double) * (size_t)n);
  V = malloc(sizeof(double) * (size_t)n * (size_t)n);
  AB_TEST_CHECK(r && bf_dense(b, Omega, w, V) == 0, "both solvers ran");
  if (r) {
    /* the dense eigenvalues refined by their Rayleigh quotients on the same matrices (dsygvd's own eigenvalues carry
     * eps ||K|| ||M^-1|| ~ 1e-10 here; the quotient's error is quadratic in the eigenvector's) */
    for (int k = 0; k < 10; k++) {
      const double *x = V + (size_t)k * n;
      double kx =
          ab_fem_matrix_inner(ab_beam_Ke(b), x, x) + Omega * Omega * ab_fem_matrix_inner(ab_beam_Komega(b), x, x);
      double dsy = w[k];
      w[k] = kx / ab_fem_matrix_inner(ab_beam_M(b), x, x);
      if (k == 0) printf("dense 1F: dsygvd %.15g, Rayleigh quotient %.15g\n", dsy, w[k]);
    }
    for (int k = 0; k < 10; k++) {
      worst = fmax(worst, fabs(r->omega2[k] - w[k]) / fabs(w[k]));
      AB_TEST_REL(r->omega2[k], w[k], 1e-9, "ARPACK vs dense omega^2");
      worst_res = fmax(worst_res, r->residual[k]);
    }
    /* residual ||K x - w^2 M x|| / (||K x|| + w^2 ||M x||) and M-orthonormality of the shapes */
    for (int i = 0; i < 10; i++)
      for (int j = 0; j <= i; j++) {
        double d = ab_fem_matrix_inner(ab_beam_M(b), r->shape + (size_t)i * n, r->shape + (size_t)j * n);
        worst_orth = fmax(worst_orth, fabs(d - (i == j)));
      }
    {
      /* own residual check, independent of modal's */
      double *Kx = malloc(sizeof(double) * (size_t)n), *Mx = malloc(sizeof(double) * (size_t)n),
             *tmp = malloc(sizeof(double) * (size_t)n);
      double wr = 0;
      for (int k = 0; k < 10; k++) {
        const double *x = r->shape + (size_t)k * n;
        double nr = 0, nk = 0, nm = 0;
        ab_fem_matrix_mult(ab_beam_Ke(b), 1.0, x, 0.0, Kx);
        ab_fem_matrix_mult(ab_beam_Komega(b), Omega * Omega, x, 1.0, Kx);
        ab_fem_matrix_mult(ab_beam_M(b), 1.0, x, 0.0, Mx);
        for (int i = 0; i < n; i++) {
          tmp[i] = Kx[i] - r->omega2[k] * Mx[i];
          nr += tmp[i] * tmp[i];
          nk += Kx[i] * Kx[i];
          nm += Mx[i] * Mx[i];
        }
        wr = fmax(wr, sqrt(nr) / (sqrt(nk) + fabs(r->omega2[k]) * sqrt(nm)));
      }
      AB_TEST_CHECK(wr < 1e-10, "residual ||K x - w^2 M x|| / (||Kx|| + w^2 ||Mx||) = %.2e", wr);
      free(Kx);
      free(Mx);
      free(tmp);
    }
    AB_TEST_CHECK(worst_orth < 1e-10, "M-orthonormal shapes: max |x_i^T M x_j - delta_ij| = %.2e", worst_orth);
    printf("twisted blade, 40 elements, Omega %g: ARPACK vs dense worst %.2e, residual %.2e, orthonormality %.2e\n",
           Omega, worst, worst_res, worst_orth);
    printf("  modes:");
    for (int k = 0; k < 10; k++) printf(" %s %.3f Hz", r->label[k], r->omega[k] / (2 * AB_PI));
    printf("\n");
  }
  /* eval: at a node the interpolation returns the nodal DOFs (w, v, phi of the shear-centre axis corrected
   * to the reference axis: v_ref = v + e_sc sin(theta) phi, w_ref = w - e_sc cos(theta) phi) */
  if (r) {
    double out[8];
    const double *x = r->shape;
    int node = 40, dw = ab_fem_dofmap_reduced(ab_beam_dofmap(b), ab_beam_node_dof(b, node, AB_BEAM_W));
    int dp = ab_fem_dofmap_reduced(ab_beam_dofmap(b), ab_beam_node_dof(b, node, AB_BEAM_PHI));
    double th = -6 * AB_DEG + 6 * AB_DEG;
    AB_TEST_CHECK(ab_beam_eval(ctx, b, x, 5.5, out) == AB_OK, "eval at the tip");
    AB_TEST_NEAR(out[AB_BEAM_W], x[dw] - 0.004 * cos(th) * x[dp], 1e-12 * fabs(x[dw]) + 1e-15, "eval: tip w");
    AB_TEST_NEAR(out[AB_BEAM_PHI], x[dp], 1e-12 * fabs(x[dp]) + 1e-15, "eval: tip phi");
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_beam_eval(ctx, b, x, 5.6, out) == AB_E_USAGE &&
                      has_msg(ctx, "radius 5.6 m outside the blade (0.5 .. 5.5 m)"),
                  "eval outside the blade rejected");
    ab_ctx_clear(ctx);
  }
  /* DOF info: the tip's w and phi rows found by the node map come back as node 40, r = 5.5 m, "w" / "phi" */
  {
    ab_beam_dof_info di;
    int dw = ab_fem_dofmap_reduced(ab_beam_dofmap(b), ab_beam_node_dof(b, 40, AB_BEAM_W));
    int dv = ab_fem_dofmap_reduced(ab_beam_dofmap(b), ab_beam_node_dof(b, 40, AB_BEAM_VS));
    AB_TEST_CHECK(ab_beam_dof_info_get(ctx, b, dw, &di) == AB_OK && di.node == 40 && di.element == -1 && di.r == 5.5 &&
                      strcmp(di.name, "w") == 0 && di.kind == AB_BEAM_KIND_FLAP,
                  "dof info of the tip w: node %d, r %g, %s", di.node, di.r, di.name);
    AB_TEST_CHECK(
        ab_beam_dof_info_get(ctx, b, dv, &di) == AB_OK && strcmp(di.name, "v'") == 0 && di.kind == AB_BEAM_KIND_LAG,
        "dof info of the tip lag rotation: %s", di.name);
    AB_TEST_CHECK(
        ab_beam_dof_info_get(ctx, b, ab_beam_n_dof(b), &di) == AB_E_USAGE && has_msg(ctx, "ab_beam_dof_info_get: DOF"),
        "dof info outside the DOFs rejected");
    ab_ctx_clear(ctx);
  }
  /* eval slopes are the derivative of eval values (central difference, step 1e-4 m, error O(step^2)) */
  if (r) {
    double o0[8], om[8], op[8], h = 1e-4, rr = 2.37, scale = 0;
    const double *x = r->shape + (size_t)2 * n; /* 2F, coupled */
    ab_beam_eval(ctx, b, x, rr, o0);
    ab_beam_eval(ctx, b, x, rr - h, om);
    ab_beam_eval(ctx, b, x, rr + h, op);
    scale = fmax(fabs(o0[6]), fabs(o0[7]));
    AB_TEST_NEAR(o0[7], (op[AB_BEAM_W] - om[AB_BEAM_W]) / (2 * h), 1e-5 * scale, "eval: w' = d w / dr");
    AB_TEST_NEAR(o0[6], (op[AB_BEAM_V] - om[AB_BEAM_V]) / (2 * h), 1e-5 * scale, "eval: v' = d v / dr");
  }
  /* quadrature adequacy: 4 (default) vs 8 Gauss points on the twisted, tapered blade */
  if (r) {
    ab_beam_opts o;
    ab_beam *b8 = NULL;
    ab_modal_result *r8;
    double worst8 = 0;
    ab_beam_opts_default(&o);
    o.n_elements = 40;
    o.n_gauss = 8;
    AB_TEST_CHECK(ab_beam_create(ctx, &f.m, &o, &b8) == AB_OK, "8 Gauss points");
    r8 = bf_modes(ctx, b8, Omega, 10);
    for (int k = 0; r8 && k < 10; k++) worst8 = fmax(worst8, fabs(r8->omega[k] - r->omega[k]) / r->omega[k]);
    printf("4 vs 8 Gauss points: worst relative difference %.2e over 10 modes\n", worst8);
    AB_TEST_CHECK(r8 && worst8 < 1e-6, "4 vs 8 Gauss points agree to 1e-6: %.2e", worst8);
    ab_modal_result_destroy(&r8);
    ab_beam_destroy(&b8);
  }
  free(w);
  free(V);
  ab_modal_result_destroy(&r);
  ab_beam_destroy(&b);
}

/* A point mass inside an element (tension step through the element's slopes) must give the same modes as
 * the same mass on a node: uniform Bir beam with M = m L at 0.55 L, rotating (lambda = 10). */
static void test_point_mass_inside(ab_ctx *ctx) {
  bf_model a, c;
  ab_beam *ba, *bc;
  ab_modal_result *ra, *rc;
  double L = 31.623;
  bf_uniform(&a, 0.0, L, 100, 1e8, 1e9, 1e5, 1e12, 0, 1e-4, 10);
  a.m.n_point_masses = 1;
  a.pm[0] = (ab_input_point_mass){0.55 * L, 100 * L, 0, 0, 0, 0, AB_SRCLOC_NONE};
  c = a;
  c.m.sections.col[AB_INPUT_COL_R] = c.col[AB_INPUT_COL_R];
  c.m.sections.col[AB_INPUT_COL_MASS] = c.col[AB_INPUT_COL_MASS];
  c.m.sections.col[AB_INPUT_COL_EI_FLAP] = c.col[AB_INPUT_COL_EI_FLAP];
  c.m.sections.col[AB_INPUT_COL_EI_LAG] = c.col[AB_INPUT_COL_EI_LAG];
  c.m.sections.col[AB_INPUT_COL_GJ] = c.col[AB_INPUT_COL_GJ];
  c.m.sections.col[AB_INPUT_COL_EA] = c.col[AB_INPUT_COL_EA];
  c.m.sections.col[AB_INPUT_COL_I_FLAP] = c.col[AB_INPUT_COL_I_FLAP];
  c.m.sections.col[AB_INPUT_COL_I_LAG] = c.col[AB_INPUT_COL_I_LAG];
  c.m.point_masses = c.pm;
  c.m.nodes = c.nodes;
  c.m.n_nodes = 12;
  for (int i = 0, k = 0; i <= 10; i++) {
    c.nodes[k++] = L * i / 10.0;
    if (i == 5) c.nodes[k++] = 0.55 * L;
  }
  c.m.n_elements = 0;
  ba = make(ctx, &a, 0);
  bc = make(ctx, &c, 0);
  AB_TEST_CHECK(ba && bc && ab_beam_n_elements(bc) == 11, "both meshes assemble");
  if (!ba || !bc) return;
  ra = bf_modes(ctx, ba, 10.0, 8);
  rc = bf_modes(ctx, bc, 10.0, 8);
  for (int k = 1; k <= 2; k++) {
    double wa = bf_kind_omega(ra, AB_BEAM_KIND_FLAP, k), wc = bf_kind_omega(rc, AB_BEAM_KIND_FLAP, k);
    printf("point mass inside an element vs on a node: flap %d %.6f vs %.6f rad/s\n", k, wa, wc);
    /* 1F: mesh difference only (10 vs 11 elements); 2F: the cubic element cannot follow the shear jump at a mass
     * inside it (0.06 %). Leaving the tension step out makes 1F 2.9 % and 2F 0.4 % low (measured). */
    AB_TEST_REL(wa, wc, k == 1 ? 2e-4 : 1.5e-3, "point mass inside an element = on a node");
  }
  ab_modal_result_destroy(&ra);
  ab_modal_result_destroy(&rc);
  ab_beam_destroy(&ba);
  ab_beam_destroy(&bc);
}

static void test_roots_factors_summary(ab_ctx *ctx) {
  bf_model f;
  ab_beam *b;
  ab_modal_result *r;
  double L = 10.0, m = 5.0, GJ = 2e4, Ith = 0.02;
  /* pitch spring k = GJ/L: first torsion mode beta L tan(beta L) = k L / GJ = 1 -> beta L = 0.8603335890193798
   * (elastic-root torsion, Blevins 1979 table 8-19 form), 20 linear elements: (beta h)^2/24 = 8e-5 -> 0.1 % */
  bf_uniform(&f, 1.0, L, m, 1e7, 1e8, GJ, 1e10, 0.005, Ith - 0.005, 20);
  f.m.root.has_pitch_spring = 1;
  f.m.root.pitch_spring = GJ / L;
  b = make(ctx, &f, 0);
  r = bf_modes(ctx, b, 0.0, 10);
  AB_TEST_REL(bf_kind_omega(r, AB_BEAM_KIND_TORSION, 1), 0.8603335890193798 / L * sqrt(GJ / Ith), 1e-3,
              "pitch spring: first torsion mode");
  AB_TEST_CHECK(ab_beam_n_dof(b) == 121, "pitch spring frees the root torsion DOF: %d", ab_beam_n_dof(b));
  ab_modal_result_destroy(&r);
  ab_beam_destroy(&b);

  /* hinged, flap spring, very stiff blade at rest: omega^2 = k / I_beta, I_beta = m L^3/3 (+ rotary inertia
   * I_flap L), 1e-5 (flexibility correction ~ (omega / omega_elastic)^2 ~ 4e-7 for EI = 1e10) */
  bf_uniform(&f, 1.0, L, m, 1e10, 1e10, 1e7, 1e10, 0.001, 0.001, 20);
  f.m.root.type = AB_INPUT_ROOT_HINGED;
  f.m.root.flap_spring = 3e4;
  f.m.root.lag_spring = 6e4;
  f.m.root.lag_damper = 250.0;
  f.m.structure.f_damping = 2.0;
  b = make(ctx, &f, 0);
  r = bf_modes(ctx, b, 0.0, 6);
  {
    double Ib = m * L * L * L / 3;
    AB_TEST_REL(bf_kind_omega(r, AB_BEAM_KIND_FLAP, 1), sqrt(3e4 / (Ib + 0.001 * L)), 1e-5, "flap hinge spring");
    AB_TEST_REL(bf_kind_omega(r, AB_BEAM_KIND_LAG, 1), sqrt(6e4 / (Ib + 0.001 * L)), 1e-5, "lag hinge spring");
    {
      double *wd = malloc(sizeof(double) * (size_t)ab_beam_n_dof(b));
      bf_dense(b, 0.0, wd, NULL);
      printf("hinge springs: ARPACK %.9f %.9f, dense %.9f %.9f, closed form %.9f %.9f rad/s\n", r->omega[0],
             r->omega[1], sqrt(wd[0]), sqrt(wd[1]), sqrt(3e4 / (Ib + 0.001 * L)), sqrt(6e4 / (Ib + 0.001 * L)));
      free(wd);
    }
  }
  {
    int d = ab_fem_dofmap_reduced(ab_beam_dofmap(b), ab_beam_node_dof(b, 0, AB_BEAM_VS));
    AB_TEST_CHECK(ab_beam_C(b) != NULL && d >= 0, "lag damper gives C");
    if (ab_beam_C(b)) {
      AB_TEST_REL(ab_fem_matrix_get(ab_beam_C(b), d, d), 500.0, 1e-15,
                  "lag damper x damping factor on the lag rotation");
      AB_TEST_REL(ab_fem_matrix_max_abs(ab_beam_C(b)), 500.0, 1e-15, "C has nothing else");
    }
    AB_TEST_CHECK(ab_beam_n_dof(b) == 122, "hinged: both root rotations free: %d", ab_beam_n_dof(b));
  }
  ab_modal_result_destroy(&r);
  ab_beam_destroy(&b);

  /* per-direction factors at rest: f_flap = 2 scales flap frequencies by sqrt 2, f_mass = 4 halves all */
  {
    double w1[3], w2[3], w3[3];
    for (int c = 0; c < 3; c++) {
      double *w = c == 0 ? w1 : c == 1 ? w2 : w3;
      bf_uniform(&f, 1.0, L, m, 1e6, 1e8, 1e6, 1e12, 0.0, 1e-3, 12);
      if (c == 1) f.m.structure.f_flap = 2.0;
      if (c == 2) f.m.structure.f_mass = 4.0;
      b = make(ctx, &f, 0);
      r = bf_modes(ctx, b, 0.0, 6);
      w[0] = bf_kind_omega(r, AB_BEAM_KIND_FLAP, 1);
      w[1] = bf_kind_omega(r, AB_BEAM_KIND_FLAP, 2);
      w[2] = bf_kind_omega(r, AB_BEAM_KIND_LAG, 1);
      ab_modal_result_destroy(&r);
      ab_beam_destroy(&b);
    }
    AB_TEST_REL(w2[0] / w1[0], sqrt(2.0), 1e-9, "f_flap = 2: 1F x sqrt 2");
    AB_TEST_REL(w2[1] / w1[1], sqrt(2.0), 1e-9, "f_flap = 2: 2F x sqrt 2");
    AB_TEST_REL(w2[2] / w1[2], 1.0, 1e-9, "f_flap = 2: 1L unchanged");
    AB_TEST_REL(w3[0] / w1[0], 0.5, 1e-9, "f_mass = 4: 1F halved");
    AB_TEST_REL(w3[2] / w1[2], 0.5, 1e-9, "f_mass = 4: 1L halved");
  }

  /* root pitch at rest: a uniform blade turned as a whole about its axis has the same frequencies (bending tensor,
   * rotary inertia and shear all rotate together); 1e-9 (round-off) */
  {
    double w0[8], w1[8];
    for (int c = 0; c < 2; c++) {
      double *w = c ? w1 : w0, ga[2] = {2e7, 2e7}, gl[2] = {6e7, 6e7};
      bf_uniform(&f, 1.0, L, m, 1e6, 1e7, 1e6, 1e10, 0.004, 0.05, 12);
      bf_col(&f, AB_INPUT_COL_GA_FLAP, ga);
      bf_col(&f, AB_INPUT_COL_GA_LAG, gl);
      f.m.pitch = c ? 35 * AB_DEG : 0.0;
      b = make(ctx, &f, 0);
      r = bf_modes(ctx, b, 0.0, 8);
      for (int k = 0; k < 8; k++) w[k] = r ? r->omega[k] : NAN;
      ab_modal_result_destroy(&r);
      ab_beam_destroy(&b);
    }
    for (int k = 0; k < 8; k++) AB_TEST_REL(w1[k], w0[k], 1e-9, "root pitch 35 deg at rest: frequencies unchanged");
  }

  /* summary: uniform blade e = 1 m, L = 10 m, m = 5 kg/m, tip mass 2 kg (closed-form integrals) */
  {
    ab_beam_summary s;
    double e = 1.0, R = 11.0, Mt = 2.0;
    bf_uniform(&f, e, L, m, 1e6, 1e8, 1e6, 1e12, 0.0, 1e-3, 7);
    f.m.n_point_masses = 1;
    f.pm[0] = (ab_input_point_mass){R, Mt, 0, 0, 0, 0, AB_SRCLOC_NONE};
    b = make(ctx, &f, 0);
    AB_TEST_CHECK(ab_beam_summary_get(ctx, b, &s) == AB_OK, "summary");
    AB_TEST_REL(s.mass, m * L + Mt, 1e-14, "summary: mass");
    AB_TEST_REL(s.first_moment, m * L * L / 2 + Mt * L, 1e-14, "summary: first moment about the root");
    AB_TEST_REL(s.flap_inertia, m * L * L * L / 3 + Mt * L * L, 1e-14, "summary: flap inertia about the root");
    AB_TEST_REL(s.first_moment_centre, m * (R * R - e * e) / 2 + Mt * R, 1e-14,
                "summary: first moment about the centre");
    AB_TEST_REL(s.root_cf_coef, m * (R * R - e * e) / 2 + Mt * R, 1e-14, "summary: root centrifugal force / Omega^2");
    /* kinds: clamped, 7 elements: 7 nodes x (u, v, w, phi, beta_v, beta_w) */
    {
      int cnt[AB_BEAM_NKIND] = {0};
      for (int i = 0; i < ab_beam_n_dof(b); i++) cnt[ab_beam_dof_kind(b)[i]]++;
      AB_TEST_CHECK(cnt[AB_BEAM_KIND_AXIAL] == 7 && cnt[AB_BEAM_KIND_LAG] == 14 && cnt[AB_BEAM_KIND_FLAP] == 14 &&
                        cnt[AB_BEAM_KIND_TORSION] == 7,
                    "DOF kinds: axial %d lag %d flap %d torsion %d", cnt[0], cnt[1], cnt[2], cnt[3]);
    }
    AB_TEST_CHECK(ab_beam_n_nodes(b) == 8 && fabs(ab_beam_node_r(b)[7] - R) == 0 && ab_beam_node_r(b)[0] == e,
                  "uniform mesh from the root offset to the tip");
    AB_TEST_CHECK(ab_beam_element_type(b) == AB_BEAM_TIMOSHENKO && ab_beam_model(b) == &f.m, "accessors");
    ab_beam_destroy(&b);
  }
}

typedef void (*mutate_fn)(bf_model *f, ab_beam_opts *o);
static void m_one_station(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.sections.n = 1;
}
static void m_no_gj(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.sections.col[AB_INPUT_COL_GJ] = NULL;
}
static void m_stations(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->col[AB_INPUT_COL_R][1] = f->col[AB_INPUT_COL_R][0];
}
static void m_radius(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.rotor.radius = 0.5;
}
static void m_factor(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.structure.f_lag = 0;
}
static void m_element(bf_model *f, ab_beam_opts *o) {
  (void)f;
  o->element = (ab_beam_element)7;
}
static void m_nel(bf_model *f, ab_beam_opts *o) {
  (void)f;
  o->n_elements = -3;
}
static void m_gauss(bf_model *f, ab_beam_opts *o) {
  (void)f;
  o->n_gauss = 9;
}
static void m_span(bf_model *f, ab_beam_opts *o) {
  (void)f;
  o->span_rtol = -1;
}
static void m_root(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.root.type = (ab_input_root_type)5;
}
static void m_spring(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.root.type = AB_INPUT_ROOT_HINGED;
  f->m.root.lag_spring = -1;
}
static void m_clamp_spring(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.root.flap_spring = 10;
}
static void m_no_mesh(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.n_elements = 0;
}
static void m_nodes(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.n_elements = 0;
  f->m.n_nodes = 3;
  f->m.nodes = f->nodes;
  f->nodes[0] = 1.0, f->nodes[1] = 4.0, f->nodes[2] = 3.0;
}
static void m_node_out(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.n_elements = 0;
  f->m.n_nodes = 3;
  f->m.nodes = f->nodes;
  f->nodes[0] = 1.0, f->nodes[1] = 4.0, f->nodes[2] = 11.5;
}
static void m_pm_out(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.n_point_masses = 1;
  f->pm[0] = (ab_input_point_mass){12.0, 1.0, 0, 0, 0, 0, AB_SRCLOC_NONE};
}
static void m_pm_neg(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->m.n_point_masses = 1;
  f->pm[0] = (ab_input_point_mass){5.0, -1.0, 0, 0, 0, 0, AB_SRCLOC_NONE};
}
static void m_section(bf_model *f, ab_beam_opts *o) {
  (void)o;
  f->col[AB_INPUT_COL_EI_FLAP][1] = -5;
}

static void test_errors(ab_ctx *ctx) {
  struct {
    mutate_fn fn;
    ab_status st;
    const char *msg;
  } cases[] = {
      {m_one_station, AB_E_INPUT, "the section table has 1 station(s), expected at least 2"},
      {m_no_gj, AB_E_INPUT, "the section table has no 'GJ' column (N m^2), required"},
      {m_stations, AB_E_INPUT, "section stations must increase: r = 1 m after 1 m"},
      {m_radius, AB_E_INPUT, "rotor radius 0.5 m must exceed the root offset 1 m (>= 0)"},
      {m_factor, AB_E_INPUT, "structure factors must be positive (flap 1, lag 0, torsion 1"},
      {m_element, AB_E_USAGE, "unknown element type 7"},
      {m_nel, AB_E_USAGE, "number of elements -3, expected > 0"},
      {m_gauss, AB_E_USAGE, "9 Gauss points per element, expected 2..8"},
      {m_span, AB_E_USAGE, "span tolerance -1, expected >= 0"},
      {m_root, AB_E_INPUT, "unknown root type 5"},
      {m_spring, AB_E_INPUT, "root springs and damper must be >= 0"},
      {m_clamp_spring, AB_E_INPUT, "flap/lag springs and the lag damper need a hinged root"},
      {m_no_mesh, AB_E_INPUT, "the blade has no mesh: give blade.elements (> 0) or blade.nodes, or --elements"},
      {m_nodes, AB_E_INPUT, "blade nodes must increase: 3 m after 4 m"},
      {m_node_out, AB_E_INPUT, "blade node at r = 11.5 m is outside the section table (r = 1 .. 11 m)"},
      {m_pm_out, AB_E_INPUT, "point mass at r = 12 m lies outside the blade (1 .. 11 m)"},
      {m_pm_neg, AB_E_INPUT, "point mass at r = 5 m: mass -1 kg and inertias (0, 0, 0 kg m^2) must be >= 0"},
      {m_section, AB_E_INPUT, "beam section at r = 11 m: EI_flap -5 N m^2, expected > 0"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    bf_model f;
    ab_beam_opts o;
    ab_beam *b = NULL;
    ab_status st;
    bf_uniform(&f, 1.0, 10.0, 5.0, 1e6, 1e8, 1e6, 1e12, 0.0, 1e-3, 6);
    ab_beam_opts_default(&o);
    cases[i].fn(&f, &o);
    ab_ctx_clear(ctx);
    st = ab_beam_create(ctx, &f.m, &o, &b);
    AB_TEST_CHECK(st == cases[i].st && b == NULL && has_msg(ctx, cases[i].msg), "error case %zu: %s (got %s)", i,
                  cases[i].msg, ab_status_name(st));
  }
  { /* round-off warning on very fine meshes (a warning, the beam is still built) */
    bf_model f;
    ab_beam *b = NULL;
    ab_beam_opts o;
    ab_beam_opts_default(&o);
    bf_uniform(&f, 1.0, 10.0, 5.0, 1e6, 1e8, 1e6, 1e12, 0.0, 1e-3, 20);
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_beam_create(ctx, &f.m, &o, &b) == AB_OK && ab_ctx_warning_count(ctx) == 0,
                  "20 elements: no warning");
    ab_beam_destroy(&b);
    o.n_elements = 400; /* eps 400^4 = 5.7e-6 */
    AB_TEST_CHECK(ab_beam_create(ctx, &f.m, &o, &b) == AB_OK && ab_ctx_warning_count(ctx) == 0 &&
                      ab_beam_Ke_factored(b) != NULL && fabs(ab_beam_roundoff_bound(b) / 5.7e-6 - 1) < 1e-2,
                  "400 Timoshenko elements: factored Ke, round-off bound %.2e, no warning", ab_beam_roundoff_bound(b));
    ab_beam_destroy(&b);
    o.element = AB_BEAM_FLT; /* no factored form: warned */
    AB_TEST_CHECK(
        ab_beam_create(ctx, &f.m, &o, &b) == AB_OK && ab_ctx_warning_count(ctx) == 1 && !ab_beam_Ke_factored(b) &&
            strstr(ab_ctx_warning_get(ctx, 0)->msg,
                   "fine mesh (400 elements, shortest 0.025 m): round-off can spoil the lowest bending frequencies "
                   "of the flt element (relative error bound eps (L/h)^4 = 5.7e-06)") != NULL,
        "400 flt elements: round-off warning (%s)",
        ab_ctx_warning_count(ctx) ? ab_ctx_warning_get(ctx, 0)->msg : "none");
    ab_beam_destroy(&b);
    o.element = AB_BEAM_TIMOSHENKO;
    o.roundoff_warn = -1;
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(
        ab_beam_create(ctx, &f.m, &o, &b) == AB_E_USAGE && has_msg(ctx, "round-off warning level -1, expected >= 0"),
        "negative warning level rejected");
    ab_ctx_clear(ctx);
  }
  {
    ab_beam_element e;
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_beam_element_parse(ctx, "flt", &e) == AB_OK && e == AB_BEAM_FLT, "parse flt");
    AB_TEST_CHECK(ab_beam_element_parse(ctx, "timoshenko", &e) == AB_OK && e == AB_BEAM_TIMOSHENKO, "parse timoshenko");
    AB_TEST_CHECK(ab_beam_element_parse(ctx, "euler", &e) == AB_E_USAGE &&
                      has_msg(ctx, "unknown element 'euler', expected timoshenko or flt"),
                  "unknown element name rejected");
    AB_TEST_CHECK(strcmp(ab_beam_element_name(AB_BEAM_FLT), "flt") == 0 &&
                      strcmp(ab_beam_element_name(AB_BEAM_TIMOSHENKO), "timoshenko") == 0,
                  "element names");
  }
  ab_ctx_clear(ctx);
}

/* every allocation of ab_beam_create failing in turn: AB_E_NOMEM, nothing returned (leaks: run under ASan) */
static void test_alloc_failures(ab_ctx *ctx) {
  bf_model f;
  int ok = 1, n;
  long total;
  ab_beam *b = NULL;
  twisted_blade(&f);
  ab_ctx_clear(ctx);
  total = ab_ctx_alloc_count(ctx);
  b = make(ctx, &f, 5);
  total = ab_ctx_alloc_count(ctx) - total;
  ab_beam_destroy(&b);
  for (n = 1; n <= total; n++) {
    ab_status st;
    ab_beam_opts o;
    ab_beam_opts_default(&o);
    o.n_elements = 5;
    ab_ctx_clear(ctx);
    ab_ctx_set_alloc_fail(ctx, n, 0);
    st = ab_beam_create(ctx, &f.m, &o, &b);
    ab_ctx_set_alloc_fail(ctx, 0, 0);
    if (st != AB_E_NOMEM || b != NULL) {
      ok = 0;
      printf("allocation %d: status %s\n", n, ab_status_name(st));
      ab_beam_destroy(&b);
    }
  }
  AB_TEST_CHECK(ok && total > 5, "each of the %ld allocations failing gives AB_E_NOMEM and no beam", total);
  ab_ctx_clear(ctx);
}

int main(void) {
  ab_ctx *ctx = NULL;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  test_arpack_vs_dense(ctx);
  test_point_mass_inside(ctx);
  test_roots_factors_summary(ctx);
  test_errors(ctx);
  test_alloc_failures(ctx);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
