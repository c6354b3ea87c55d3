/* Section properties at the quadrature points (beam/quad.c) against the earlier nodal sampling, and
 * BModes' per-element midpoint sampling reproduced, on the two strongly non-uniform blades we have:
 * the NREL 5-MW example (49 stations) and BModes Test01 (21 stations, a 1448 kg/m root station over the
 * first 2 % of the span).
 *
 * The two older schemes are emulated by rewriting the section table, so the same element code runs all three:
 *  - nodal:    a table with one row per mesh node holding the table's value there (linear between nodes):
 *              exactly the earlier scheme (properties sampled at the nodes, linear inside each element);
 *  - midpoint: per element, every property constant at its value at the element midpoint (a step at each
 *              node), except the twist, kept linear from the original table at each station - what BModes
 *              and pybmodes do (pybmodes src/pybmodes/fem/assembly.py compute_element_props: np.interp at
 *              xmid for mass, EI, GJ, EA, inertias, offsets; element.py: twist np.interp at the Gauss points).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include "ab_test.h" /* first (feature macros) */

#include "beam/beam_fixture.h"
#include "beam/beam_impl.h"

#include <stdlib.h>

#define NMODES 6
#define MAXROWS 2048

enum { SCHEME_GAUSS = 0, SCHEME_NODAL = 1, SCHEME_MIDPOINT = 2 };
static const char *scheme_name[] = {"gauss", "nodal", "midpoint"};

/* linear interpolation of column c of the original table at r */
static double tab_at(const ab_input_sections *t, int c, double r) {
  const double *R = t->col[AB_INPUT_COL_R], *v = t->col[c];
  int i = 0;
  if (r <= R[0]) return v[0];
  if (r >= R[t->n - 1]) return v[t->n - 1];
  while (i + 2 < t->n && R[i + 1] <= r) i++;
  return v[i] + (v[i + 1] - v[i]) * (r - R[i]) / (R[i + 1] - R[i]);
}

typedef struct alt_table {
  ab_input_sections saved;
  double *col[AB_INPUT_NCOL];
} alt_table;

/* Replace m's section table by the scheme's rewrite for the mesh nodes[0..nn-1]; restore with alt_restore. */
static void alt_make(ab_input_model *m, const double *nodes, int nn, int scheme, alt_table *a) {
  const ab_input_sections *t = &a->saved;
  double *r = calloc(MAXROWS, sizeof *r);
  int n = 0;
  a->saved = m->sections;
  if (scheme == SCHEME_NODAL) {
    for (int i = 0; i < nn; i++) r[n++] = nodes[i];
  } else { /* midpoint: rows at both ends of every element and at the original stations inside it */
    for (int e = 0; e + 1 < nn; e++) {
      r[n++] = nodes[e];
      for (int i = 0; i < t->n; i++)
        if (t->col[AB_INPUT_COL_R][i] > nodes[e] + 1e-9 && t->col[AB_INPUT_COL_R][i] < nodes[e + 1] - 1e-9)
          r[n++] = t->col[AB_INPUT_COL_R][i];
      r[n++] = nodes[e + 1];
    }
  }
  for (int c = 0; c < AB_INPUT_NCOL; c++) {
    a->col[c] = NULL;
    if (!t->col[c]) continue;
    a->col[c] = calloc((size_t)n, sizeof(double));
    for (int i = 0, e = 0; i < n; i++) {
      double x = r[i];
      if (c == AB_INPUT_COL_R) {
        a->col[c][i] = x;
        continue;
      }
      if (scheme >= SCHEME_MIDPOINT && c != AB_INPUT_COL_TWIST && c != AB_INPUT_COL_INERTIA_TWIST) {
        while (e + 2 < nn && (x > nodes[e + 1] || (x == nodes[e + 1] && i > 0 && r[i - 1] == x))) e++;
        x = 0.5 * (nodes[e] + nodes[e + 1]);
      }
      a->col[c][i] = tab_at(t, c, x);
    }
  }
  m->sections.n = n;
  memcpy(m->sections.col, a->col, sizeof a->col);
  m->sections.airfoil = NULL;
  m->sections.row_loc = NULL;
  free(r);
}

static void alt_restore(ab_input_model *m, alt_table *a) {
  m->sections = a->saved;
  for (int c = 0; c < AB_INPUT_NCOL; c++) free(a->col[c]);
}

/* First NMODES frequencies (Hz, ascending) of model m at its speed, nel uniform elements (0 = the model's
 * mesh), element family el, with the scheme. Returns 0 on success. */
static int freqs(ab_ctx *ctx, ab_input_model *m, int nel, ab_beam_element el, int scheme, double f[NMODES],
                 char lab[NMODES][8]) {
  ab_beam_opts o;
  ab_beam *b = NULL;
  ab_modal_result *res = NULL;
  alt_table a;
  double nodes[512];
  int nn, ok = 1;
  ab_beam_opts_default(&o);
  o.element = el;
  o.n_elements = nel;
  if (nel > 0) {
    nn = nel + 1;
    for (int i = 0; i < nn; i++) nodes[i] = m->root.offset + (m->rotor.radius - m->root.offset) * i / nel;
    nodes[nel] = m->rotor.radius;
  } else {
    nn = m->n_nodes;
    for (int i = 0; i < nn; i++) nodes[i] = m->nodes[i];
  }
  if (scheme != SCHEME_GAUSS) alt_make(m, nodes, nn, scheme, &a);
  if (ab_beam_create(ctx, m, &o, &b) == AB_OK && (res = bf_modes(ctx, b, m->rotor.omega, NMODES)) != NULL) {
    for (int k = 0; k < NMODES; k++) {
      f[k] = res->omega[k] / (2 * AB_PI);
      snprintf(lab[k], 8, "%s", res->label[k]);
    }
    ok = 0;
  } else
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
  ab_modal_result_destroy(&res);
  ab_beam_destroy(&b);
  if (scheme != SCHEME_GAUSS) alt_restore(m, &a);
  return ok;
}

/* Convergence study on model m: error of the first NMODES frequencies against the 256-element Gauss
 * solution (the table-defined blade; 256 vs 384 elements agree to 4e-8 on Test01), for 6, 12, 24, 48 uniform
 * elements, Gauss and nodal schemes; observed order log2(e_n / e_2n). Checks on the bending modes (the first
 * n_bend): the Gauss scheme is at least 5x closer than the nodal one at 12 and 24 elements (the nodal chord of
 * a kinked table is an O(h^2) error with a large constant), its error at 12 elements is below max_err12, and
 * its order fitted from 6 to 24 elements is at least min_order. Expected orders: O(h^4) eigenvalue error for
 * cubic Hermite / exact-flexibility elements with exactly integrated data (Strang & Fix 1973, "An Analysis of
 * the Finite Element Method", sec 6.3); less where the solution is not yet resolved (Test01's root, EI falling
 * 6.5x within 0.7 m, and the 4-point rule on its rational 1/EI flexibility in the Timoshenko element, see
 * beam/README.md). The thresholds sit below the measured values (printed) with some margin. */
static void study(ab_ctx *ctx, ab_input_model *m, const char *name, ab_beam_element el, int n_bend, double min_order,
                  double max_err12) {
  static const int ns[4] = {6, 12, 24, 48};
  double ref[NMODES], f[2][4][NMODES], err[2][4][NMODES];
  char lab[NMODES][8], l2[NMODES][8];
  if (freqs(ctx, m, 256, el, SCHEME_GAUSS, ref, lab)) {
    AB_TEST_CHECK(0, "%s: reference solve", name);
    return;
  }
  printf("%s (%s), reference 256 elements (Gauss):", name, ab_beam_element_name(el));
  for (int k = 0; k < NMODES; k++) printf(" %s %.6f", lab[k], ref[k]);
  printf(" Hz\n");
  for (int s = 0; s < 2; s++)
    for (int i = 0; i < 4; i++) {
      int rc = freqs(ctx, m, ns[i], el, s, f[s][i], l2);
      AB_TEST_CHECK(rc == 0, "%s %s %d elements solved", name, scheme_name[s], ns[i]);
      for (int k = 0; k < NMODES; k++) err[s][i][k] = rc ? NAN : fabs(f[s][i][k] - ref[k]) / ref[k];
    }
  for (int s = 0; s < 2; s++) {
    printf("  %-6s rel. error    ", scheme_name[s]);
    for (int k = 0; k < NMODES; k++) printf(" %-9s", lab[k]);
    printf("\n");
    for (int i = 0; i < 4; i++) {
      printf("    %3d elements     ", ns[i]);
      for (int k = 0; k < NMODES; k++) printf(" %.2e ", err[s][i][k]);
      printf("\n");
    }
    for (int i = 0; i + 1 < 4; i++) {
      printf("    order %2d->%-2d    ", ns[i], ns[i + 1]);
      for (int k = 0; k < NMODES; k++) printf(" %-9.2f", log2(err[s][i][k] / err[s][i + 1][k]));
      printf("\n");
    }
  }
  for (int k = 0; k < n_bend; k++) {
    double pg = log2(err[0][0][k] / err[0][2][k]) / 2;
    for (int i = 1; i <= 2; i++)
      AB_TEST_CHECK(err[0][i][k] * 5 < err[1][i][k], "%s %s %s, %d el.: Gauss error %.2e 5x below nodal %.2e", name,
                    ab_beam_element_name(el), lab[k], ns[i], err[0][i][k], err[1][i][k]);
    AB_TEST_CHECK(err[0][1][k] < max_err12, "%s %s %s: Gauss error at 12 elements %.2e < %.0e", name,
                  ab_beam_element_name(el), lab[k], err[0][1][k], max_err12);
    AB_TEST_CHECK(pg >= min_order, "%s %s %s: Gauss order 6->24 elements %.2f >= %.1f", name, ab_beam_element_name(el),
                  lab[k], pg, min_order);
  }
}

/* first error message containing want */
static int has_msg(const ab_ctx *ctx, const char *want) {
  for (int i = 0; i < ab_ctx_error_count(ctx); i++)
    if (strstr(ab_ctx_error_get(ctx, i)->msg, want)) return 1;
  return 0;
}

/* Rigid flap rotation about a hinged root, w = r - r0, w' = 1 (exact in both element families): its mass and
 * centrifugal-stiffness products are integrals of the table, exact for any property steps, kinks or point masses
 * inside elements: x^T M x = int m (r - r0)^2 dr + sum M_p (r_p - r0)^2 and, with no rotary inertia, offsets or
 * precone, x^T Komega x = int T dr = int m s (s - r0) ds + sum M_p r_p (r_p - r0) (T = int_r^R m s ds per
 * Omega^2, swapping the order of integration). */
static void rigid_rotation(const ab_beam *b, double r0, double *x) {
  const ab_fem_dofmap *map = ab_beam_dofmap(b);
  const double *nr = ab_beam_node_r(b);
  memset(x, 0, sizeof(double) * (size_t)ab_beam_n_dof(b));
  for (int i = 0; i < ab_beam_n_nodes(b); i++) {
    int dw = ab_fem_dofmap_reduced(map, ab_beam_node_dof(b, i, AB_BEAM_W));
    int ds = ab_fem_dofmap_reduced(map, ab_beam_node_dof(b, i, AB_BEAM_WS));
    if (dw >= 0) x[dw] = nr[i] - r0;
    if (ds >= 0) x[ds] = 1.0;
  }
}

/* Steps (a repeated radius) and point masses inside elements; the errors of the table splitting. */
static void test_steps(ab_ctx *ctx) {
  /* root at 1 m, tip 11 m; mass 10 kg/m up to 4 m, 4 kg/m beyond (a step at r = 4 m), EI steps too */
  static const double R[4] = {1.0, 4.0, 4.0, 11.0}, mass[4] = {10.0, 10.0, 4.0, 4.0};
  static const double EIf[4] = {3e6, 3e6, 1e6, 1e6}, EIl[4] = {2e7, 2e7, 8e6, 8e6}, GJ[4] = {2e5, 2e5, 1e5, 1e5};
  static const double EA[4] = {1e9, 1e9, 5e8, 5e8}, zero[4] = {0, 0, 0, 0};
  const double rp = 6.3, Mp = 7.5; /* a point mass inside element 2 of 3 */
  double M_exact = 0, K_exact = 0;
  for (int k = 0; k < 3; k += 2) { /* segments [R0, R1] and [R2, R3] */
    double a = R[k], c = R[k + 1], m = mass[k], r0 = R[0];
    M_exact += m * (pow(c - r0, 3) - pow(a - r0, 3)) / 3.0;
    K_exact += m * ((c * c * c - a * a * a) / 3.0 - r0 * (c * c - a * a) / 2.0);
  }
  M_exact += Mp * (rp - R[0]) * (rp - R[0]);
  K_exact += Mp * rp * (rp - R[0]);
  for (int el = 0; el < 2; el++) {
    bf_model f;
    ab_beam_opts o;
    ab_beam *b = NULL;
    bf_uniform(&f, 1.0, 10.0, 1, 1, 1, 1, 1, 0, 0, 3);
    f.m.sections.n = 4;
    bf_col(&f, AB_INPUT_COL_R, R);
    bf_col(&f, AB_INPUT_COL_MASS, mass);
    bf_col(&f, AB_INPUT_COL_EI_FLAP, EIf);
    bf_col(&f, AB_INPUT_COL_EI_LAG, EIl);
    bf_col(&f, AB_INPUT_COL_GJ, GJ);
    bf_col(&f, AB_INPUT_COL_EA, EA);
    bf_col(&f, AB_INPUT_COL_I_FLAP, zero);
    bf_col(&f, AB_INPUT_COL_I_LAG, zero);
    f.m.n_point_masses = 1;
    f.pm[0] = (ab_input_point_mass){rp, Mp, 0, 0, 0, 0, AB_SRCLOC_NONE};
    f.m.root.type = AB_INPUT_ROOT_HINGED; /* the rigid rotation is admissible */
    ab_beam_opts_default(&o);
    o.element = (ab_beam_element)el;
    ab_ctx_clear(ctx);
    if (ab_beam_create(ctx, &f.m, &o, &b) == AB_OK) {
      double *x = calloc((size_t)ab_beam_n_dof(b), sizeof *x), xm, xk;
      ab_beam_summary sm;
      rigid_rotation(b, 1.0, x);
      xm = ab_fem_matrix_inner(ab_beam_M(b), x, x);
      xk = ab_fem_matrix_inner(ab_beam_Komega(b), x, x);
      /* exact integrals of the stepped table: round-off only (1e-12) */
      AB_TEST_REL(xm, M_exact, 1e-12, "step at 4 m inside element 1 of 3: rigid-rotation mass = int m (r - r0)^2");
      AB_TEST_REL(xk, K_exact, 1e-12, "step inside an element: rigid-rotation centrifugal stiffness = int T dr");
      AB_TEST_CHECK(ab_beam_summary_get(ctx, b, &sm) == AB_OK, "summary of the stepped blade");
      AB_TEST_REL(sm.mass, 10.0 * 3.0 + 4.0 * 7.0 + Mp, 1e-14, "summary mass with the step");
      printf("stepped table (%s): x'Mx %.15g (exact %.15g), x'Kw x %.15g (exact %.15g)\n",
             ab_beam_element_name(o.element), xm, M_exact, xk, K_exact);
      free(x);
    } else
      AB_TEST_CHECK(0, "stepped table accepted (%s)", ab_ctx_error_count(ctx) ? ab_ctx_error_get(ctx, 0)->msg : "");
    ab_beam_destroy(&b);
  }

  { /* a step between equal values is no step: the same matrices (frequencies) as the plain table */
    static const double R3[3] = {1.0, 4.0, 11.0}, R4[4] = {1.0, 4.0, 4.0, 11.0};
    double w[2][4];
    for (int v = 0; v < 2; v++) {
      bf_model f;
      ab_beam *b = NULL;
      bf_uniform(&f, 1.0, 10.0, 5.0, 1e6, 1e8, 1e6, 1e12, 0.0, 1e-3, 5);
      f.m.sections.n = v ? 4 : 3;
      {
        double c[6][4];
        int cols[6] = {AB_INPUT_COL_MASS, AB_INPUT_COL_EI_FLAP, AB_INPUT_COL_EI_LAG,
                       AB_INPUT_COL_GJ,   AB_INPUT_COL_EA,      AB_INPUT_COL_I_LAG};
        for (int k = 0; k < 6; k++)
          for (int i = 0; i < 4; i++) c[k][i] = f.col[cols[k]][0];
        for (int k = 0; k < 6; k++) bf_col(&f, cols[k], c[k]);
        bf_col(&f, AB_INPUT_COL_I_FLAP, (const double[4]){0, 0, 0, 0});
        bf_col(&f, AB_INPUT_COL_R, v ? R4 : R3);
      }
      ab_ctx_clear(ctx);
      if (ab_beam_create(ctx, &f.m, NULL, &b) == AB_OK) {
        ab_modal_result *r = bf_modes(ctx, b, 6.0, 4);
        for (int k = 0; k < 4; k++) w[v][k] = r ? r->omega[k] : NAN;
        ab_modal_result_destroy(&r);
      }
      ab_beam_destroy(&b);
    }
    for (int k = 0; k < 4; k++) /* same integrals split differently: round-off */
      AB_TEST_CHECK(fabs(w[1][k] / w[0][k] - 1) < 1e-10,
                    "uniform table with a repeated station = plain table, mode %d: "
                    "%.12g vs %.12g rad/s",
                    k + 1, w[1][k], w[0][k]);
  }

  { /* errors: a radius three times; more stations inside one element than the quadrature holds */
    bf_model f;
    ab_beam *b = NULL;
    ab_beam_opts o;
    static double r40[40], v40[6][40];
    bf_uniform(&f, 1.0, 10.0, 5.0, 1e6, 1e8, 1e6, 1e12, 0.0, 1e-3, 3);
    f.m.sections.n = 5;
    bf_col(&f, AB_INPUT_COL_R, (const double[5]){1.0, 4.0, 4.0, 4.0, 11.0});
    for (int c = 1; c < AB_INPUT_NCOL; c++)
      if (f.m.sections.col[c])
        for (int i = 1; i < 5; i++) f.col[c][i] = f.col[c][0];
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_beam_create(ctx, &f.m, NULL, &b) == AB_E_INPUT && !b &&
                      has_msg(ctx,
                              "section stations must increase: r = 4 m after 4 m (a radius may repeat once, "
                              "inside the table, to make a step)"),
                  "a radius three times: refused (%s)", ab_ctx_error_count(ctx) ? ab_ctx_error_get(ctx, 0)->msg : "");
    bf_uniform(&f, 1.0, 10.0, 5.0, 1e6, 1e8, 1e6, 1e12, 0.0, 1e-3, 1);
    for (int i = 0; i < 40; i++) r40[i] = 1.0 + 10.0 * i / 39.0;
    f.m.sections.n = 40;
    f.m.sections.col[AB_INPUT_COL_R] = r40;
    {
      int cols[6] = {AB_INPUT_COL_MASS, AB_INPUT_COL_EI_FLAP, AB_INPUT_COL_EI_LAG,
                     AB_INPUT_COL_GJ,   AB_INPUT_COL_EA,      AB_INPUT_COL_I_LAG};
      for (int k = 0; k < 6; k++) {
        for (int i = 0; i < 40; i++) v40[k][i] = f.col[cols[k]][0];
        f.m.sections.col[cols[k]] = v40[k];
      }
      f.m.sections.col[AB_INPUT_COL_I_FLAP] = NULL;
    }
    for (int el = 0; el < 2; el++) {
      ab_beam_opts_default(&o);
      o.element = (ab_beam_element)el;
      ab_ctx_clear(ctx);
      AB_TEST_CHECK(ab_beam_create(ctx, &f.m, &o, &b) == AB_E_INPUT && !b &&
                        has_msg(ctx,
                                "blade element 1 (r = 1 .. 11 m) holds 38 section stations, at most 31 per "
                                "element: use more elements (blade.elements or --elements)"),
                    "40 stations in one element: refused (%s)",
                    ab_ctx_error_count(ctx) ? ab_ctx_error_get(ctx, 0)->msg : "");
    }
    o.n_elements = 2; /* 19 stations per element: fine */
    ab_ctx_clear(ctx);
    AB_TEST_CHECK(ab_beam_create(ctx, &f.m, &o, &b) == AB_OK, "40 stations over 2 elements: accepted");
    ab_beam_destroy(&b);
    { /* the elements' own guard (the assembler refuses first) */
      ab_beam_table tab;
      ab_beam_sec secs[40];
      ab_beam_elem_in in;
      ab_beam_elem_out *out = calloc(1, sizeof *out);
      memset(&in, 0, sizeof in);
      memset(secs, 0, sizeof secs);
      for (int i = 0; i < 40; i++)
        secs[i] = (ab_beam_sec){.m = 5, .EI_flap = 1e6, .EI_lag = 1e8, .GJ = 1e6, .EA = 1e12, .I_lag = 1e-3};
      tab.n = 40;
      tab.r = r40;
      tab.sec = secs;
      in.r0 = 1.0;
      in.r1 = 11.0;
      in.s0 = in.s1 = secs[0];
      in.n_gauss = 4;
      in.table = &tab;
      ab_ctx_clear(ctx);
      AB_TEST_CHECK(ab_beam_elem_timoshenko(ctx, &in, out) == AB_E_USAGE &&
                        has_msg(ctx, "beam element [1, 11] m holds 38 section stations, at most 31: use more elements"),
                    "timoshenko element guard (%s)", ab_ctx_error_count(ctx) ? ab_ctx_error_get(ctx, 0)->msg : "");
      ab_ctx_clear(ctx);
      AB_TEST_CHECK(ab_beam_elem_flt(ctx, &in, out) == AB_E_USAGE &&
                        has_msg(ctx, "flt element [1, 11] m holds 38 section stations, at most 31: use more elements"),
                    "flt element guard (%s)", ab_ctx_error_count(ctx) ? ab_ctx_error_get(ctx, 0)->msg : "");
      free(out);
    }
  }
}

/* Issue 15 acceptance: BModes Test01 on the file's own 12-element mesh (el_loc: 0.08 steps, then 0.1) within 0.5 %
 * of the converged frequencies (256 uniform elements, the table-defined blade), first NMODES modes (5 bending, 1T),
 * sections integrated at the Gauss points. The Timoshenko element meets it; flt, whose Hermite cubics carry a
 * linear curvature across the root element where EI_lag falls 6.5x, is 0.6 % high in the lag modes there
 * (measured 6.0e-3 on 2L), so its check is the measured level with a margin, not the acceptance. */
static void own_mesh(ab_ctx *ctx, ab_input_model *t01) {
  static const ab_beam_element els[2] = {AB_BEAM_TIMOSHENKO, AB_BEAM_FLT};
  static const double tol[2] = {5e-3, 7e-3};
  for (int e = 0; e < 2; e++) {
    double ref[NMODES], f[NMODES], worst = 0;
    char lab[NMODES][8], l2[NMODES][8];
    int rc = freqs(ctx, t01, 256, els[e], SCHEME_GAUSS, ref, lab) || freqs(ctx, t01, 0, els[e], SCHEME_GAUSS, f, l2);
    AB_TEST_CHECK(rc == 0, "Test01 %s: own mesh and 256 elements solved", ab_beam_element_name(els[e]));
    if (rc) continue;
    printf("Test01 %s, own 12-element mesh vs 256 elements:", ab_beam_element_name(els[e]));
    for (int k = 0; k < NMODES; k++) {
      printf(" %s %+.2e", lab[k], f[k] / ref[k] - 1);
      worst = fmax(worst, fabs(f[k] / ref[k] - 1));
    }
    printf(" (worst %.2e)\n", worst);
    AB_TEST_CHECK(worst < tol[e], "Test01 %s, own 12-element mesh: worst error %.2e < %.1e",
                  ab_beam_element_name(els[e]), worst, tol[e]);
  }
}

static ab_input_model *load(ab_ctx *ctx, const char *path) {
  ab_input_model *m = NULL;
  if (ab_input_model_read(ctx, path, &m) != AB_OK)
    for (int i = 0; i < ab_ctx_error_count(ctx); i++) printf("error: %s\n", ab_ctx_error_get(ctx, i)->msg);
  AB_TEST_CHECK(m != NULL, "read %s", path);
  return m;
}

int main(void) {
  ab_ctx *ctx = NULL;
  ab_input_model *t01 = NULL, *nrel = NULL;
  if (ab_ctx_create(&ctx) != AB_OK) return 1;
  test_steps(ctx);
  ab_ctx_clear(ctx);
  t01 = load(ctx, AB_REFERENCE_DIR "/bmodes/Test01_nonunif_blade.bmi");
  nrel = load(ctx, AB_EXAMPLES_DIR "/nrel5mw.yaml");
  if (t01) own_mesh(ctx, t01);
  if (t01) {
    /* measured (Gauss): orders 6->24 1.2..2.6 (Timoshenko, lag modes held by the root quadrature), 1.6..1.9
       (flt); error at 12 elements <= 9.9e-4 (Timoshenko), 6.4e-3 (flt) */
    study(ctx, t01, "BModes Test01", AB_BEAM_TIMOSHENKO, 5, 1.0, 2e-3);
    study(ctx, t01, "BModes Test01", AB_BEAM_FLT, 5, 1.4, 1e-2);
  }
  if (nrel) {
    /* measured (Gauss): orders 6->24 3.6..4.1 (Timoshenko), 2.1..2.9 (flt); error at 12 elements <= 8.8e-4
       (Timoshenko), 1.4e-3 (flt) */
    study(ctx, nrel, "NREL 5-MW", AB_BEAM_TIMOSHENKO, 5, 3.4, 2e-3);
    study(ctx, nrel, "NREL 5-MW", AB_BEAM_FLT, 5, 2.0, 3e-3);
  }

  /* BModes Test01 against pybmodes' reference output (SMI-Lab-Inha/pybmodes
   * tests/data/certtest/expected/Test01_nonunif_blade.out, the file's own 12-element mesh, 60 rpm):
   * 1F 1.7517, 1L 1.9444, 2F 4.1912, 2L 6.3492, 3F 8.2913, 1T 10.250 Hz (5 digits printed). */
  if (t01) {
    static const double peer[NMODES] = {1.7517, 1.9444, 4.1912, 6.3492, 8.2913, 10.250};
    double f[3][NMODES];
    char lab[NMODES][8];
    for (int s = 0; s < 3; s++) {
      int rc = freqs(ctx, t01, 0, AB_BEAM_FLT, s, f[s], lab);
      AB_TEST_CHECK(rc == 0, "Test01 flt, own 12-element mesh, %s scheme", scheme_name[s]);
      printf("Test01 flt, file mesh (12 el.), %-8s:", scheme_name[s]);
      for (int k = 0; k < NMODES; k++) printf(" %s %.4f (%+.2f %%)", lab[k], f[s][k], 100 * (f[s][k] / peer[k] - 1));
      printf("\n");
    }
    /* midpoint sampling reproduces the peer: 0.5 % (measured: 1F +0.01, 1L -0.07, 2F +0.09, 2L -0.25, 3F +0.31,
       1T -0.02 %). What is left is BModes's own section model (docs/bmodes.md): no bending rotary inertia, the
       c.g. offset taken from the beam axis, not the shear centre. The Gauss scheme on the same mesh is the
       table-defined blade, 1.8-5.2 % above the peer; the nodal scheme (the earlier one) 2.8-9.8 %. */
    { /* BModes v1.03's own certification output of this section file at 120 rpm (old-NWTC/BModes
         CertTest/TestFiles/Test01_nonunif_blade.out, published with BModes): 2.2119 Hz (lag-dominated), 2.7626 Hz
         (flap). Midpoint sampling reproduces the two to 0.3 % (measured -0.07 %, -0.02 %); its higher modes are
         torsion-dominated at 5.15 and 6.10 Hz, which neither v3.00 (pybmodes: 1T 10.25 Hz at 60 rpm) nor we
         reproduce, so only the first two are checked */
      double w0 = t01->rotor.omega, g[3][NMODES];
      char l3[NMODES][8];
      t01->rotor.omega = 120.0 * AB_PI / 30.0;
      for (int s = 0; s < 3; s++) {
        if (freqs(ctx, t01, 0, AB_BEAM_FLT, s, g[s], l3)) continue;
        printf("Test01 flt, file mesh, 120 rpm, %-8s:", scheme_name[s]);
        for (int k = 0; k < 3; k++) printf(" %s %.4f", l3[k], g[s][k]);
        printf(" Hz (BModes v1.03: 2.2119, 2.7626)\n");
        if (s == SCHEME_MIDPOINT)
          AB_TEST_CHECK(fabs(g[s][0] / 2.2119 - 1) < 3e-3 && fabs(g[s][1] / 2.7626 - 1) < 3e-3,
                        "Test01 at 120 rpm, midpoint sampling vs BModes v1.03: %.4f, %.4f vs 2.2119, 2.7626 Hz",
                        g[s][0], g[s][1]);
      }
      t01->rotor.omega = w0;
    }
    { /* midpoint sampling is a consistent discretisation of the same table: refined, it meets ours. 120 uniform
         elements: the midpoint rule's O(h^2) error, measured <= 0.14 % (2L); tolerance 0.3 % */
      double gm[NMODES], gg[NMODES];
      char l4[NMODES][8];
      if (!freqs(ctx, t01, 120, AB_BEAM_FLT, SCHEME_MIDPOINT, gm, l4) &&
          !freqs(ctx, t01, 120, AB_BEAM_FLT, SCHEME_GAUSS, gg, l4)) {
        printf("Test01 flt, 120 elements, midpoint vs gauss:");
        for (int k = 0; k < NMODES; k++) printf(" %s %.4f/%.4f", l4[k], gm[k], gg[k]);
        printf(" Hz\n");
        for (int k = 0; k < NMODES; k++)
          AB_TEST_CHECK(fabs(gm[k] / gg[k] - 1) < 3e-3,
                        "Test01, 120 elements: midpoint sampling %.4f meets Gauss %.4f Hz", gm[k], gg[k]);
      }
    }
    for (int k = 0; k < NMODES; k++)
      AB_TEST_CHECK(fabs(f[SCHEME_MIDPOINT][k] / peer[k] - 1) < 5e-3,
                    "Test01 midpoint sampling vs pybmodes, %s: %.4f vs %.4f Hz", lab[k], f[SCHEME_MIDPOINT][k],
                    peer[k]);
  }
  ab_input_model_destroy(&t01);
  ab_input_model_destroy(&nrel);
  ab_ctx_destroy(&ctx);
  return ab_test_summary();
}
