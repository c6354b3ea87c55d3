/* aeroblade beam: blade assembly (mesh, section interpolation, centrifugal tension, point masses,
 * root constraints, global matrices, interpolation, mass summary).
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Mesh: uniform from the root (clamp or hinge at root.offset) to the tip (rotor.radius) with
 * opts->n_elements or model->n_elements elements, or the model's explicit nodes. Section properties are
 * evaluated from the section table (linear between stations; a repeated radius is a step) at every
 * quadrature point of every element: the elements split themselves at the stations inside them
 * (beam/quad.c), so kinks and steps inside an element are integrated exactly, as is the centrifugal
 * tension (exact integral of m s over the table).
 * Per-direction factors of the structure block: f_flap multiplies EI_flap and GA_flap, f_lag EI_lag and
 * GA_lag, f_torsion GJ, f_axial EA, f_mass m, I_flap, I_lag and the point masses (mass and inertias),
 * f_damping the lag damper. H is applied by the caller (K = H Ke + Omega^2 Komega); root springs are
 * part of Ke (scaled by H, not by the per-direction factors).
 * Centrifugal tension (per Omega^2) at the outboard node of element e: T1 = int_{r1}^{R} m s ds (table) +
 * sum of M_p r_p over point masses at r_p >= r1 (s from the rotor centre, so the root offset counts).
 * A point mass strictly inside an element adds the step M_p r_p on [r0, r_p] to the element's tension
 * through its own geometric-stiffness term (slopes from the element's shape functions).
 * Point masses add mass, rotary inertia, cg offset (and their Coriolis and centrifugal terms) through the
 * element shape functions at their radius (ab_beam_rigid_inertia); their inertias are about their own
 * centre of mass (moved to the elastic axis by the parallel-axis rule).
 * Root (node 0): clamped fixes u, v, w, phi, both rotations (phi stays free with a pitch spring);
 * hinged fixes u, v, w (and phi unless a pitch spring), leaves both rotations free with the optional
 * flap / lag hinge springs in Ke and the lag damper in C. The hub segment from the rotor centre to the
 * root is rigid: it only enters through the radii. Node DOFs that no element uses are eliminated too.
 * Conditioning: the DOFs are physical (rotations in rad, not scaled). Cholesky (CHOLMOD) and the
 * shift-invert Lanczos are invariant to a diagonal scaling of the DOFs up to round-off (van der Sluis), so
 * scaling rotations by the element length changes no digit of the eigenvalues. The assembled Ke's entries lose
 * eps (L/h)^4 of the lowest bending energies on very fine meshes; the Timoshenko element therefore also keeps Ke
 * as element factors (b->Kf, fem/factored.c), which modal/ refines its solves on (beam/README.md).
 */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "beam/beam_impl.h"

struct ab_beam {
  const ab_input_model *model;
  ab_beam_element element;
  int n_el, n_nodes, n_int, ndof_el, n_full;
  double span_tol; /* m, opts->span_rtol * radius */
  double *node_r;
  ab_beam_elem_in *el; /* per element input (for eval) */
  int el_node[AB_BEAM_ELEM_MAXDOF], el_slot[AB_BEAM_ELEM_MAXDOF];
  ab_beam_kind el_kind[AB_BEAM_ELEM_MAXDOF];
  double el_xi[AB_BEAM_ELEM_MAXDOF]; /* internal DOFs: station along the element */
  ab_fem_dofmap *map;
  ab_fem_matrix *M, *Ke, *Kw, *G, *C;
  ab_fem_factored *Kf; /* Ke as element factors (Timoshenko; NULL for flt), fem/factored.c */
  double roundoff;     /* eps (L / h_min)^4: round-off bound of the assembled Ke's lowest bending eigenvalues */
  ab_beam_kind *kind;
  ab_beam_table table; /* the section table as the elements evaluate it (beam_impl.h) */
  double *tab_r;
  ab_beam_sec *tab_sec;
};

const char *ab_beam_element_name(ab_beam_element e) {
  switch (e) {
    case AB_BEAM_TIMOSHENKO:
      return "timoshenko";
    case AB_BEAM_FLT:
      return "flt";
  }
  return "unknown";
}

ab_status ab_beam_element_parse(ab_ctx *ctx, const char *name, ab_beam_element *e) {
  ab_status st = AB_OK;
  AB_CHECK(name && e, AB_E_USAGE, "element name: NULL argument");
  if (strcmp(name, "timoshenko") == 0)
    *e = AB_BEAM_TIMOSHENKO;
  else if (strcmp(name, "flt") == 0)
    *e = AB_BEAM_FLT;
  else
    AB_CHECK(0, AB_E_USAGE, "unknown element '%s', expected timoshenko or flt", name);
cleanup:
  return st;
}

void ab_beam_opts_default(ab_beam_opts *opts) {
  memset(opts, 0, sizeof *opts);
  opts->element = AB_BEAM_TIMOSHENKO;
  opts->n_elements = 0;
  opts->n_gauss = 0;
  opts->span_rtol = 1e-9;
  opts->roundoff_warn = 1e-6;
}

/* ---- sections ---------------------------------------------------------------------------------- */
static double col_at(const ab_input_sections *t, int c, int i, double f, double dflt) {
  const double *v = t->col[c];
  if (!v) return dflt;
  return v[i] + f * (v[i + 1] - v[i]);
}

/* A BeamDyn 6x6 row (input/ab_input.h: BeamDyn order and section axes x (flapwise), y (edgewise, toward the trailing
 * edge), z along the span) in the element's order and section frame (beam_impl.h: strains (eps, kv, kw, tau, gv, gw),
 * axes (x, c, n)): x_ab = z, c = -y, n = x, a proper rotation, so strains e = P e_BD with kv = kappa_x (bending about
 * the normal: edgewise, K44), kw = kappa_y (K55, flapwise), tau = kappa_z, gv = -gamma_y, gw = gamma_x, and
 * K = P K_BD P^T. Direction factors scale K_ij by sqrt(f_i f_j) (positive definiteness kept). Mass: m = M11, the
 * first moment m (X_cm, Y_cm) from M26 = m X_cm, M16 = -m Y_cm, the rotational inertia J (M44..M66) turned into
 * the second moment Q = tr(J)/2 I - J (so M66 is kept even when it differs from M44 + M55). */
static void section6_row(const ab_input_model *mo, int k, ab_beam_sec *s) {
  static const int p[6] = {2, 3, 4, 5, 1, 0};
  static const double sg[6] = {1, 1, 1, 1, -1, 1};
  static const int q[3] = {2, 1, 0};
  static const double sq[3] = {1, -1, 1};
  const ab_input_sections *t = &mo->sections;
  const ab_input_structure *fs = &mo->structure;
  const double fd[6] = {fs->f_axial, fs->f_lag, fs->f_flap, fs->f_torsion, fs->f_lag, fs->f_flap};
  const double *K = t->K6 + 36 * (size_t)k, *M = t->M6 + 36 * (size_t)k;
  double J[9], trJ = 0.0;
  s->has6 = t->shear_rigid ? 2 : 1;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) s->K6[i * 6 + j] = sqrt(fd[i] * fd[j]) * sg[i] * sg[j] * K[p[i] * 6 + p[j]];
  s->S6[0] = 0.0;
  s->S6[1] = fs->f_mass * M[0 * 6 + 5]; /* -(-m Y_cm): c = -y */
  s->S6[2] = fs->f_mass * M[1 * 6 + 5]; /* m X_cm: n = x */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) J[i * 3 + j] = fs->f_mass * sq[i] * sq[j] * M[(3 + q[i]) * 6 + 3 + q[j]];
  for (int i = 0; i < 3; i++) trJ += J[i * 3 + i];
  for (int i = 0; i < 9; i++) s->Q6[i] = (i % 4 == 0 ? 0.5 * trJ : 0.0) - J[i];
  s->e_cg = s->e_tc = s->e_sc = s->kA2 = 0.0;
}

/* Section at table row k, factors applied, pitch added. */
static void section_row(const ab_input_model *mo, int k, ab_beam_sec *s) {
  const ab_input_sections *t = &mo->sections;
  const ab_input_structure *fs = &mo->structure;
  int i = k < t->n - 1 ? k : t->n - 2;
  double f = k < t->n - 1 ? 0.0 : 1.0, tw;
  memset(s, 0, sizeof *s);
  s->m = fs->f_mass * col_at(t, AB_INPUT_COL_MASS, i, f, 0);
  s->EI_flap = fs->f_flap * col_at(t, AB_INPUT_COL_EI_FLAP, i, f, 0);
  s->EI_lag = fs->f_lag * col_at(t, AB_INPUT_COL_EI_LAG, i, f, 0);
  s->GJ = fs->f_torsion * col_at(t, AB_INPUT_COL_GJ, i, f, 0);
  s->EA = fs->f_axial * col_at(t, AB_INPUT_COL_EA, i, f, 0);
  s->GA_flap = fs->f_flap * col_at(t, AB_INPUT_COL_GA_FLAP, i, f, 0);
  s->GA_lag = fs->f_lag * col_at(t, AB_INPUT_COL_GA_LAG, i, f, 0);
  s->I_flap = fs->f_mass * col_at(t, AB_INPUT_COL_I_FLAP, i, f, 0);
  s->I_lag = fs->f_mass * col_at(t, AB_INPUT_COL_I_LAG, i, f, 0);
  tw = col_at(t, AB_INPUT_COL_TWIST, i, f, 0);
  s->theta = tw + mo->pitch;
  s->theta_I = col_at(t, AB_INPUT_COL_INERTIA_TWIST, i, f, tw) + mo->pitch;
  s->e_cg = col_at(t, AB_INPUT_COL_CG_OFFSET, i, f, 0);
  s->e_tc = col_at(t, AB_INPUT_COL_TC_OFFSET, i, f, 0);
  s->e_sc = col_at(t, AB_INPUT_COL_SC_OFFSET, i, f, 0);
  s->kA2 = col_at(t, AB_INPUT_COL_KA2, i, f, 0);
  if (t->K6 && t->M6) section6_row(mo, k, s);
}

/* Section at radius r from the beam's table (linear between stations, right limit at a step). */
static ab_status section_interp(ab_ctx *ctx, const ab_beam *b, double r, ab_beam_sec *s) {
  ab_status st = AB_OK;
  const ab_beam_table *t = &b->table;
  AB_CHECK(r >= t->r[0] - b->span_tol && r <= t->r[t->n - 1] + b->span_tol, AB_E_INPUT,
           "blade node at r = %.9g m is outside the section table (r = %.9g .. %.9g m)", r, t->r[0], t->r[t->n - 1]);
  ab_beam_table_eval(t, r, s);
cleanup:
  return st;
}

static ab_status elem_eval(ab_ctx *ctx, ab_beam_element e, const ab_beam_elem_in *in, ab_beam_elem_out *out) {
  return e == AB_BEAM_FLT ? ab_beam_elem_flt(ctx, in, out) : ab_beam_elem_timoshenko(ctx, in, out);
}

static void elem_interp(ab_beam_element e, const ab_beam_elem_in *in, const double *q, double xi, double o[8]) {
  if (e == AB_BEAM_FLT)
    ab_beam_elem_flt_interp(in, q, xi, o);
  else
    ab_beam_elem_timoshenko_interp(in, q, xi, o);
}

/* full DOF index of element e's local DOF k */
static int full_dof(const ab_beam *b, int e, int k) {
  if (b->el_node[k] >= 0) return AB_BEAM_NODE_DOF * (e + b->el_node[k]) + b->el_slot[k];
  return AB_BEAM_NODE_DOF * b->n_nodes + b->n_int * e + b->el_slot[k];
}

static int find_element(const ab_beam *b, double r) {
  int lo = 0, hi = b->n_nodes - 1;
  if (r <= b->node_r[0]) return 0;
  if (r >= b->node_r[hi]) return b->n_el - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (b->node_r[mid] <= r)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/* Point mass: shape-function rows A (6 x ndof, z = (u, v, w, phi, -beta_w, beta_v)) and slopes at xi. */
static void point_rows(const ab_beam *b, int e, double xi, double *A, double *slope) {
  int nd = b->ndof_el;
  double q[AB_BEAM_ELEM_MAXDOF] = {0}, o[8];
  for (int j = 0; j < nd; j++) {
    q[j] = 1.0;
    elem_interp(b->element, &b->el[e], q, xi, o);
    q[j] = 0.0;
    A[0 * nd + j] = o[AB_BEAM_U];
    A[1 * nd + j] = o[AB_BEAM_V];
    A[2 * nd + j] = o[AB_BEAM_W];
    A[3 * nd + j] = o[AB_BEAM_PHI];
    A[4 * nd + j] = -o[AB_BEAM_WS];
    A[5 * nd + j] = o[AB_BEAM_VS];
    if (slope) {
      slope[j] = o[6];
      slope[nd + j] = o[7];
    }
  }
}

/* out (nd x nd) += A^T X A */
static void add_atxa(int nd, double *out, const double *A, const double *X) {
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++) {
      double v = 0;
      for (int a = 0; a < 6; a++)
        for (int c = 0; c < 6; c++) v += A[a * nd + i] * X[a * 6 + c] * A[c * nd + j];
      out[i * nd + j] += v;
    }
}

/* Direct compressed-column assembly on the chain pattern (faster than triplets for 10^4 elements): the
 * pattern is the union of the element blocks; element (a, b) entries are summed at pos[e][a * nd + b]; each
 * column is compacted to the union of the four matrices' non-zeros as soon as its last element is in
 * (chain_window). */
typedef struct chain_pattern {
  int n;
  int *colptr, *rowind;
  int *pos;    /* n_el x nd x nd, -1 for eliminated DOFs */
  int *last;   /* n: the last element holding each column */
  size_t span; /* most positions live at once (from the first column not complete to the highest written) */
} chain_pattern;

static void chain_pattern_clear(chain_pattern *cp) {
  ab_free(cp->colptr);
  ab_free(cp->rowind);
  ab_free(cp->pos);
  ab_free(cp->last);
  memset(cp, 0, sizeof *cp);
}

static ab_status chain_pattern_build(ab_ctx *ctx, const ab_beam *b, chain_pattern *cp) {
  ab_status st = AB_OK;
  int nd = b->ndof_el, n = ab_fem_dofmap_n_free(b->map), ne = b->n_el;
  int *first = NULL, *last = NULL, *idx = NULL, *mark = NULL, *at = NULL;
  memset(cp, 0, sizeof *cp);
  cp->n = n;
  AB_ALLOC(idx, (size_t)ne * nd);
  AB_ALLOC(first, n);
  AB_ALLOC(cp->last, n);
  last = cp->last;
  AB_ALLOC(mark, n);
  AB_ALLOC(at, n);
  for (int j = 0; j < n; j++) first[j] = mark[j] = -1;
  for (int e = 0; e < ne; e++)
    for (int k = 0; k < nd; k++) {
      int r = ab_fem_dofmap_reduced(b->map, full_dof(b, e, k));
      idx[e * nd + k] = r;
      if (r >= 0) {
        if (first[r] < 0) first[r] = e;
        last[r] = e;
      }
    }
  /* column j: rows of the elements first[j]..last[j] (consecutive on the chain), each once (mark[r] = the
     column that took it: 2 j in the counting pass, 2 j + 1 in the filling pass), sorted */
  AB_ALLOC(cp->colptr, (size_t)n + 1);
  for (int pass = 0; pass < 2; pass++) {
    for (int j = 0; j < n; j++) {
      int buf[4 * AB_BEAM_ELEM_MAXDOF], nb = 0, stamp = 2 * j + pass;
      assert(first[j] >= 0 && last[j] - first[j] <= 3); /* unused DOFs are eliminated; a DOF joins <= 2 elements */
      for (int e = first[j]; e <= last[j]; e++)
        for (int k = 0; k < nd; k++) {
          int r = idx[e * nd + k];
          if (r < 0 || mark[r] == stamp) continue;
          mark[r] = stamp;
          buf[nb++] = r;
        }
      if (pass == 0) {
        cp->colptr[j + 1] = cp->colptr[j] + nb;
        continue;
      }
      for (int a = 1; a < nb; a++) /* insertion sort */
        for (int c = a; c > 0 && buf[c - 1] > buf[c]; c--) {
          int t = buf[c];
          buf[c] = buf[c - 1];
          buf[c - 1] = t;
        }
      memcpy(cp->rowind + cp->colptr[j], buf, (size_t)nb * sizeof *buf);
    }
    if (pass == 0) AB_ALLOC(cp->rowind, (size_t)cp->colptr[n]);
  }
  /* element positions, column by column: at[r] = position of row r in column c */
  AB_ALLOC(cp->pos, (size_t)ne * nd * nd);
  for (size_t k = 0; k < (size_t)ne * nd * nd; k++) cp->pos[k] = -1; /* eliminated rows and columns */
  for (int c = 0; c < n; c++) {
    for (int p = cp->colptr[c]; p < cp->colptr[c + 1]; p++) at[cp->rowind[p]] = p;
    for (int e = first[c]; e <= last[c]; e++)
      for (int bcol = 0; bcol < nd; bcol++) {
        if (idx[e * nd + bcol] != c) continue;
        for (int a = 0; a < nd; a++) {
          int r = idx[e * nd + a];
          if (r >= 0) cp->pos[((size_t)e * nd + a) * nd + bcol] = at[r];
        }
      }
  }
  /* the live window while the elements go in order: the columns before `done` are complete */
  cp->span = 1;
  for (int e = 0, done = 0; e < ne; e++) {
    int hi = -1;
    for (int k = 0; k < nd * nd; k++)
      hi = cp->pos[(size_t)e * nd * nd + k] > hi ? cp->pos[(size_t)e * nd * nd + k] : hi;
    if (hi >= 0 && (size_t)(hi + 1 - cp->colptr[done]) > cp->span) cp->span = (size_t)(hi + 1 - cp->colptr[done]);
    while (done < n && last[done] <= e) done++;
  }
cleanup:
  ab_free(idx);
  ab_free(first);
  ab_free(mark);
  ab_free(at);
  if (st != AB_OK) chain_pattern_clear(cp);
  return st;
}

/* position of (r, c) in the pattern, -1 if absent */
static int chain_find(const chain_pattern *cp, int r, int c) {
  for (int p = cp->colptr[c]; p < cp->colptr[c + 1]; p++)
    if (cp->rowind[p] == r) return p;
  return -1;
}

/* The values while the elements go in (in order along the chain): a ring of chain positions (size a power of
 * two above the pattern's span, index p & mask) for M, Ke, Komega, G. Column j is compacted once its last
 * element is in: entries that are zero in all four matrices are dropped (the diagonal is kept), rows and
 * colptr are compacted in place in the chain pattern, values go to `out` and the ring slots are cleared. Only
 * the ring and the compacted values are ever touched, not the 18-per-column chain. When the span is most of
 * the pattern (flt's inner DOFs are numbered after all nodes) the ring is the chain itself and `out` = ring
 * (in place, as q <= p). */
typedef struct chain_window {
  int inplace;
  size_t mask;
  double *v[4];   /* ring (or the whole chain when inplace) */
  double *out[4]; /* compacted values (= v when inplace) */
  int next, p0;   /* first column not compacted, its first chain position */
  size_t q;       /* compacted entries so far */
} chain_window;

static void chain_window_clear(chain_window *w) {
  for (int m = 0; m < 4; m++) {
    if (w->out[m] != w->v[m]) ab_free(w->out[m]);
    ab_free(w->v[m]);
  }
  memset(w, 0, sizeof *w);
}

static ab_status chain_window_init(ab_ctx *ctx, const chain_pattern *cp, chain_window *w) {
  ab_status st = AB_OK;
  size_t nnz = (size_t)cp->colptr[cp->n], R = 1;
  memset(w, 0, sizeof *w);
  while (R < cp->span) R *= 2;
  w->inplace = 2 * R >= nnz;
  w->mask = R - 1;
  for (int m = 0; m < 4; m++) {
    AB_ALLOC(w->v[m], w->inplace ? nnz : R);
    if (w->inplace)
      w->out[m] = w->v[m];
    else {
      w->out[m] = ab_malloc(ctx, (nnz ? nnz : 1) * sizeof *w->out[m]); /* written (touched) only as compacted */
      if (!w->out[m]) {
        st = AB_E_NOMEM;
        goto cleanup;
      }
    }
  }
cleanup:
  if (st != AB_OK) chain_window_clear(w);
  return st;
}

/* the slot of chain position p */
static size_t chain_slot(const chain_window *w, int p) { return w->inplace ? (size_t)p : ((size_t)p & w->mask); }

/* matrix m += A (row-major nd x nd) for element e */
static void chain_add(const chain_pattern *cp, chain_window *w, int nd, int e, const double *A, int m) {
  const int *pos = cp->pos + (size_t)e * nd * nd;
  for (int k = 0; k < nd * nd; k++)
    if (pos[k] >= 0) w->v[m][chain_slot(w, pos[k])] += A[k];
}

/* the four element matrices in one pass over the positions */
static void chain_add4(const chain_pattern *cp, chain_window *w, int nd, int e, const ab_beam_elem_out *eo) {
  const int *pos = cp->pos + (size_t)e * nd * nd;
  for (int a = 0; a < nd; a++)
    for (int c = 0; c < nd; c++) {
      int k = a * nd + c;
      size_t s;
      if (pos[k] < 0) continue;
      s = chain_slot(w, pos[k]);
      w->v[0][s] += eo->M[k];
      w->v[1][s] += eo->Ke[k];
      w->v[2][s] += eo->Kw[k];
      w->v[3][s] += eo->G[k];
    }
}

/* compact every column whose last element is at most e (structural zeros of all four matrices leave the
   pattern: an untwisted, offset-free section has no coupling; the pattern depends on the model only) */
static void chain_flush(chain_pattern *cp, chain_window *w, int e) {
  while (w->next < cp->n && cp->last[w->next] <= e) {
    int j = w->next, p1 = cp->colptr[j + 1];
    for (int p = w->p0; p < p1; p++) {
      size_t s = chain_slot(w, p);
      if (w->v[0][s] != 0 || w->v[1][s] != 0 || w->v[2][s] != 0 || w->v[3][s] != 0 || cp->rowind[p] == j) {
        cp->rowind[w->q] = cp->rowind[p];
        for (int m = 0; m < 4; m++) w->out[m][w->q] = w->v[m][s];
        w->q++;
      }
      if (!w->inplace)
        for (int m = 0; m < 4; m++) w->v[m][s] = 0.0;
    }
    w->p0 = p1;
    cp->colptr[j + 1] = (int)w->q;
    w->next++;
  }
}

/* Point mass p (inside or at the ends of element e = find_element): mass, rotary inertia, c.g. offset and their
 * Coriolis and centrifugal terms through the element's shape functions; a mass strictly inside the element adds
 * its tension step through the element's slopes. A (6 nd), slope (2 nd), blk (3 nd nd): workspace. */
static ab_status point_mass_add(ab_ctx *ctx, const ab_beam *b, int p, double *A, double *slope, double *blk,
                                const chain_pattern *cp, chain_window *w) {
  ab_status st = AB_OK;
  const ab_input_model *model = b->model;
  int nd = b->ndof_el;
  const ab_input_point_mass *pm = &model->point_masses[p];
  double fm = model->structure.f_mass, mp = fm * pm->mass, S[3], Q[9], J[9], Ms[36], Gs[36], Ks[36], trJ;
  double c[3], n[3], rho[3], ci, si, xi, L;
  ab_beam_sec sp;
  int e = find_element(b, pm->r);
  L = b->el[e].r1 - b->el[e].r0;
  xi = (pm->r - b->el[e].r0) / L;
  xi = xi < 0 ? 0 : xi > 1 ? 1 : xi;
  AB_TRY(section_interp(ctx, b, pm->r, &sp));
  ci = cos(sp.theta_I);
  si = sin(sp.theta_I);
  c[0] = 0, c[1] = ci, c[2] = si;
  n[0] = 0, n[1] = -si, n[2] = ci;
  /* J about the point mass's centre: torsion about x, flap about the chord, lag about the normal */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      J[i * 3 + j] = fm * (pm->I_torsion * (i == 0) * (j == 0) + pm->I_flap * c[i] * c[j] + pm->I_lag * n[i] * n[j]);
  trJ = J[0] + J[4] + J[8];
  for (int i = 0; i < 3; i++) {
    rho[i] = pm->cg_offset * c[i] - sp.e_sc * cos(sp.theta) * (i == 1) - sp.e_sc * sin(sp.theta) * (i == 2);
    S[i] = mp * rho[i];
  }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Q[i * 3 + j] = 0.5 * trJ * (i == j) - J[i * 3 + j] + mp * rho[i] * rho[j];
  ab_beam_rigid_inertia(mp, S, Q, pm->r, model->rotor.precone, Ms, Gs, Ks);
  point_rows(b, e, xi, A, slope);
  memset(blk, 0, sizeof(double) * (size_t)(3 * nd * nd));
  add_atxa(nd, blk, A, Ms);
  add_atxa(nd, blk + nd * nd, A, Gs);
  add_atxa(nd, blk + 2 * nd * nd, A, Ks);
  if (xi > 0 && xi < 1) { /* tension step M r_p on [r0, r_p] inside this element */
    static const double gx[3] = {-0.7745966692414833770, 0.0, 0.7745966692414833770};
    static const double gw[3] = {0.5555555555555555556, 0.8888888888888888889, 0.5555555555555555556};
    double Tp = mp * pm->r, *Kp = blk + 2 * nd * nd;
    for (int g = 0; g < 3; g++) { /* slopes are at most quadratic: 3 points are exact */
      double xg = 0.5 * xi * (1 + gx[g]), wg = 0.5 * xi * L * gw[g];
      point_rows(b, e, xg, A, slope);
      for (int i = 0; i < nd; i++)
        for (int j = 0; j < nd; j++) Kp[i * nd + j] += wg * Tp * (slope[i] * slope[j] + slope[nd + i] * slope[nd + j]);
    }
  }
  chain_add(cp, w, nd, e, blk, 0);
  chain_add(cp, w, nd, e, blk + nd * nd, 3);
  chain_add(cp, w, nd, e, blk + 2 * nd * nd, 2);
cleanup:
  return st;
}

/* Root springs (in Ke) at their diagonal positions, and the lag damper as the triplet list of C */
static ab_status root_springs_add(ab_ctx *ctx, const ab_beam *b, const chain_pattern *cp, chain_window *w,
                                  ab_fem_triplet **tC) {
  ab_status st = AB_OK;
  const ab_input_root *rt = &b->model->root;
  int root = 0;
  int dphi = ab_fem_dofmap_reduced(b->map, root + AB_BEAM_PHI);
  int dvs = ab_fem_dofmap_reduced(b->map, root + AB_BEAM_VS);
  int dws = ab_fem_dofmap_reduced(b->map, root + AB_BEAM_WS);
  double *vK = w->v[1], one = 1.0;
  if (rt->has_pitch_spring && dphi >= 0) {
    vK[chain_slot(w, chain_find(cp, dphi, dphi))] += rt->pitch_spring;
    if (b->Kf) AB_TRY(ab_fem_factored_add(ctx, b->Kf, 1, &dphi, 1, &one, &rt->pitch_spring));
  }
  if (rt->type == AB_INPUT_ROOT_HINGED) {
    if (dws >= 0 && rt->flap_spring > 0) {
      vK[chain_slot(w, chain_find(cp, dws, dws))] += rt->flap_spring;
      if (b->Kf) AB_TRY(ab_fem_factored_add(ctx, b->Kf, 1, &dws, 1, &one, &rt->flap_spring));
    }
    if (dvs >= 0 && rt->lag_spring > 0) {
      vK[chain_slot(w, chain_find(cp, dvs, dvs))] += rt->lag_spring;
      if (b->Kf) AB_TRY(ab_fem_factored_add(ctx, b->Kf, 1, &dvs, 1, &one, &rt->lag_spring));
    }
    if (dvs >= 0 && rt->lag_damper > 0) {
      AB_TRY(ab_fem_triplet_create(ctx, ab_fem_dofmap_n_free(b->map), 1, tC));
      AB_TRY(ab_fem_triplet_add(ctx, *tC, dvs, dvs, b->model->structure.f_damping * rt->lag_damper));
    }
  }
cleanup:
  return st;
}

static ab_status check_model(ab_ctx *ctx, const ab_input_model *mo, const ab_beam_opts *o) {
  ab_status st = AB_OK;
  const ab_input_sections *t = &mo->sections;
  const ab_input_structure *fs = &mo->structure;
  static const int req[] = {AB_INPUT_COL_R,      AB_INPUT_COL_MASS, AB_INPUT_COL_EI_FLAP,
                            AB_INPUT_COL_EI_LAG, AB_INPUT_COL_GJ,   AB_INPUT_COL_EA};
  AB_CHECK_AT(t->n >= 2, AB_E_INPUT, t->loc, "the section table has %d station(s), expected at least 2", t->n);
  for (size_t k = 0; k < sizeof req / sizeof *req; k++)
    AB_CHECK_AT(t->col[req[k]] != NULL, AB_E_INPUT, t->loc, "the section table has no '%s' column (%s), required",
                ab_input_col_name((ab_input_col)req[k]), ab_input_col_unit((ab_input_col)req[k]));
  for (int i = 0; i + 1 < t->n; i++) { /* a radius may repeat once inside the table: a step (beam_impl.h) */
    const double *R = t->col[AB_INPUT_COL_R];
    int step_ok = R[i + 1] == R[i] && i > 0 && i + 2 < t->n && R[i] > R[i - 1];
    AB_CHECK_AT(R[i + 1] > R[i] || step_ok, AB_E_INPUT, t->row_loc ? t->row_loc[i + 1] : t->loc,
                "section stations must increase: r = %g m after %g m (a radius may repeat once, inside the table, to "
                "make a step)",
                R[i + 1], R[i]);
  }
  AB_CHECK_AT(mo->rotor.radius > mo->root.offset && mo->root.offset >= 0, AB_E_INPUT, mo->rotor.loc,
              "rotor radius %g m must exceed the root offset %g m (>= 0)", mo->rotor.radius, mo->root.offset);
  AB_CHECK_AT(
      fs->f_flap > 0 && fs->f_lag > 0 && fs->f_torsion > 0 && fs->f_axial > 0 && fs->f_mass > 0 && fs->f_damping >= 0,
      AB_E_INPUT, fs->loc,
      "structure factors must be positive (flap %g, lag %g, torsion %g, axial %g, mass %g; damping %g >= 0)",
      fs->f_flap, fs->f_lag, fs->f_torsion, fs->f_axial, fs->f_mass, fs->f_damping);
  AB_CHECK(o->element == AB_BEAM_TIMOSHENKO || o->element == AB_BEAM_FLT, AB_E_USAGE, "unknown element type %d",
           (int)o->element);
  AB_CHECK_AT(!(t->K6 || t->M6) || (t->K6 && t->M6 && o->element == AB_BEAM_TIMOSHENKO), AB_E_INPUT, t->loc,
              "the section table holds 6x6 section matrices (a BeamDyn blade): they need the timoshenko element (the "
              "flt element has no full section coupling), got %s",
              ab_beam_element_name(o->element));
  AB_CHECK(o->n_elements >= 0, AB_E_USAGE, "number of elements %d, expected > 0 (or 0 for the model's mesh)",
           o->n_elements);
  AB_CHECK(o->n_gauss == 0 || (o->n_gauss >= 2 && o->n_gauss <= 8), AB_E_USAGE,
           "%d Gauss points per element, expected 2..8 (0 = automatic)", o->n_gauss);
  AB_CHECK(o->span_rtol >= 0, AB_E_USAGE, "span tolerance %g, expected >= 0", o->span_rtol);
  AB_CHECK(o->roundoff_warn >= 0, AB_E_USAGE, "round-off warning level %g, expected >= 0", o->roundoff_warn);
  AB_CHECK_AT(mo->root.type == AB_INPUT_ROOT_CLAMPED || mo->root.type == AB_INPUT_ROOT_HINGED, AB_E_INPUT, mo->root.loc,
              "unknown root type %d", (int)mo->root.type);
  AB_CHECK_AT(mo->root.flap_spring >= 0 && mo->root.lag_spring >= 0 && mo->root.lag_damper >= 0 &&
                  (!mo->root.has_pitch_spring || mo->root.pitch_spring > 0),
              AB_E_INPUT, mo->root.loc,
              "root springs and damper must be >= 0 (pitch spring > 0): pitch %g, flap %g, lag %g N m/rad, damper "
              "%g N m s/rad",
              mo->root.pitch_spring, mo->root.flap_spring, mo->root.lag_spring, mo->root.lag_damper);
  AB_CHECK_AT(mo->root.type == AB_INPUT_ROOT_HINGED ||
                  (mo->root.flap_spring == 0 && mo->root.lag_spring == 0 && mo->root.lag_damper == 0),
              AB_E_INPUT, mo->root.loc, "flap/lag springs and the lag damper need a hinged root");
cleanup:
  return st;
}

ab_status ab_beam_create(ab_ctx *ctx, const ab_input_model *model, const ab_beam_opts *opts, ab_beam **beam) {
  ab_status st = AB_OK;
  ab_beam *b = NULL;
  ab_beam_opts o;
  ab_beam_sec nsec_dummy;
  ab_fem_triplet *tC = NULL;
  chain_pattern cp;
  chain_window win;
  ab_beam_elem_out *eo = NULL;
  double *tail = NULL, span_tol, *A = NULL, *slope = NULL, *blk = NULL;
  int nd, root = 0;
  const ab_input_root *rt;

  memset(&cp, 0, sizeof cp);
  memset(&win, 0, sizeof win);
  AB_CHECK(beam != NULL && model != NULL, AB_E_USAGE, "ab_beam_create: NULL argument");
  *beam = NULL;
  if (opts)
    o = *opts;
  else
    ab_beam_opts_default(&o);
  AB_TRY(check_model(ctx, model, &o));
  rt = &model->root;
  span_tol = o.span_rtol * model->rotor.radius;
  AB_ALLOC(b, 1);
  b->model = model;
  b->element = o.element;
  b->span_tol = span_tol;

  /* ---- mesh */
  if (o.n_elements > 0 || model->n_nodes < 2) {
    int ne = o.n_elements > 0 ? o.n_elements : model->n_elements;
    double r0 = rt->offset, R = model->rotor.radius;
    AB_CHECK_AT(ne > 0, AB_E_INPUT, model->mesh_loc,
                "the blade has no mesh: give blade.elements (> 0) or blade.nodes, or --elements");
    b->n_el = ne;
    b->n_nodes = ne + 1;
    AB_ALLOC(b->node_r, b->n_nodes);
    for (int i = 0; i <= ne; i++) b->node_r[i] = r0 + (R - r0) * (double)i / ne;
    b->node_r[ne] = R;
  } else {
    b->n_nodes = model->n_nodes;
    b->n_el = model->n_nodes - 1;
    AB_ALLOC(b->node_r, b->n_nodes);
    for (int i = 0; i < b->n_nodes; i++) {
      b->node_r[i] = model->nodes[i];
      AB_CHECK_AT(i == 0 || b->node_r[i] > b->node_r[i - 1], AB_E_INPUT, model->mesh_loc,
                  "blade nodes must increase: %g m after %g m", b->node_r[i], i ? b->node_r[i - 1] : 0.0);
    }
  }
  { /* stored stiffness entries carry eps |K|: the smooth low modes' energy is ~ (h/L)^4 of |K| (tests/bench) */
    double hmin = b->node_r[1] - b->node_r[0], Lb = b->node_r[b->n_el] - b->node_r[0], est;
    for (int e = 1; e < b->n_el; e++) hmin = fmin(hmin, b->node_r[e + 1] - b->node_r[e]);
    est = DBL_EPSILON * pow(Lb / hmin, 4);
    b->roundoff = est;
    /* the Timoshenko element keeps Ke as element factors too (ab_beam_Ke_factored), which the modal solves
       use on such meshes (ab_modal_sym_create_beam): only flt is left with the assembled matrix's round-off */
    if (o.roundoff_warn > 0 && est > o.roundoff_warn && b->element == AB_BEAM_FLT)
      ab_warn_set(ctx, model->mesh_loc,
                  "fine mesh (%d elements, shortest %.3g m): round-off can spoil the lowest bending frequencies "
                  "of the flt element (relative error bound eps (L/h)^4 = %.1e); 100-200 elements are accurate to "
                  "about 1e-9, or use --element timoshenko",
                  b->n_el, hmin, est);
  }
  /* ---- the section table as the elements evaluate it: every property at every quadrature point */
  {
    const ab_input_sections *t = &model->sections;
    AB_ALLOC(b->tab_r, t->n);
    AB_ALLOC(b->tab_sec, t->n);
    for (int k = 0; k < t->n; k++) {
      b->tab_r[k] = t->col[AB_INPUT_COL_R][k];
      section_row(model, k, &b->tab_sec[k]);
    }
    b->table.n = t->n;
    b->table.r = b->tab_r;
    b->table.sec = b->tab_sec;
  }
  for (int i = 0; i < b->n_nodes; i++) AB_TRY(section_interp(ctx, b, b->node_r[i], &nsec_dummy));

  /* ---- centrifugal tension per Omega^2 at every node (blade outboard + point masses at or outboard),
          exact integral of the piecewise-linear table */
  AB_ALLOC(tail, b->n_nodes);
  for (int e = b->n_el - 1; e >= 0; e--)
    tail[e] = tail[e + 1] + ab_beam_table_moment1(&b->table, b->node_r[e], b->node_r[e + 1]);
  for (int p = 0; p < model->n_point_masses; p++) {
    const ab_input_point_mass *pm = &model->point_masses[p];
    AB_CHECK_AT(pm->r >= b->node_r[0] - span_tol && pm->r <= b->node_r[b->n_el] + span_tol, AB_E_INPUT, pm->loc,
                "point mass at r = %g m lies outside the blade (%g .. %g m)", pm->r, b->node_r[0], b->node_r[b->n_el]);
    AB_CHECK_AT(pm->mass >= 0 && pm->I_flap >= 0 && pm->I_lag >= 0 && pm->I_torsion >= 0, AB_E_INPUT, pm->loc,
                "point mass at r = %g m: mass %g kg and inertias (%g, %g, %g kg m^2) must be >= 0", pm->r, pm->mass,
                pm->I_flap, pm->I_lag, pm->I_torsion);
    for (int i = 0; i < b->n_nodes; i++)
      if (pm->r >= b->node_r[i]) tail[i] += model->structure.f_mass * pm->mass * pm->r;
  }

  /* ---- element inputs */
  AB_ALLOC(b->el, b->n_el);
  for (int e = 0; e < b->n_el; e++) {
    ab_beam_elem_in *in = &b->el[e];
    int ns;
    in->r0 = b->node_r[e];
    in->r1 = b->node_r[e + 1];
    in->table = &b->table;
    ab_beam_elem_end_sections(in);
    in->T1_coef = tail[e + 1];
    in->precone = model->rotor.precone;
    in->n_gauss = o.n_gauss > 0 ? o.n_gauss : 4;
    ns = ab_beam_elem_n_inner_stations(in);
    AB_CHECK_AT(ns < AB_BEAM_QUAD_MAXSUB, AB_E_INPUT, model->mesh_loc,
                "blade element %d (r = %g .. %g m) holds %d section stations, at most %d per element: use more "
                "elements (blade.elements or --elements)",
                e + 1, in->r0, in->r1, ns, AB_BEAM_QUAD_MAXSUB - 1);
  }

  /* ---- layout from the first element */
  AB_ALLOC(eo, 1);
  AB_TRY(elem_eval(ctx, b->element, &b->el[0], eo));
  nd = b->ndof_el = eo->ndof;
  assert(nd > 0 && nd <= AB_BEAM_ELEM_MAXDOF);
  b->n_int = 0;
  for (int k = 0; k < nd; k++) {
    b->el_node[k] = eo->node[k];
    b->el_slot[k] = eo->slot[k];
    b->el_kind[k] = eo->kind[k];
    b->el_xi[k] = eo->xi[k];
    if (eo->node[k] < 0 && eo->slot[k] + 1 > b->n_int) b->n_int = eo->slot[k] + 1;
  }
  b->n_full = AB_BEAM_NODE_DOF * b->n_nodes + b->n_int * b->n_el;

  /* ---- constraints */
  {
    char *used = NULL;
    AB_TRY(ab_fem_dofmap_create(ctx, b->n_full, &b->map));
    used = ab_calloc(ctx, (size_t)b->n_full, 1);
    if (!used) {
      st = AB_E_NOMEM;
      goto cleanup;
    }
    for (int e = 0; e < b->n_el; e++)
      for (int k = 0; k < nd; k++) used[full_dof(b, e, k)] = 1;
    for (int i = 0; i < b->n_full && st == AB_OK; i++)
      if (!used[i]) st = ab_fem_dofmap_fix(ctx, b->map, i);
    ab_free(used);
    if (st != AB_OK) goto cleanup;
    AB_TRY(ab_fem_dofmap_fix(ctx, b->map, root + AB_BEAM_U));
    AB_TRY(ab_fem_dofmap_fix(ctx, b->map, root + AB_BEAM_V));
    AB_TRY(ab_fem_dofmap_fix(ctx, b->map, root + AB_BEAM_W));
    if (!rt->has_pitch_spring) AB_TRY(ab_fem_dofmap_fix(ctx, b->map, root + AB_BEAM_PHI));
    if (rt->type == AB_INPUT_ROOT_CLAMPED) {
      AB_TRY(ab_fem_dofmap_fix(ctx, b->map, root + AB_BEAM_VS));
      AB_TRY(ab_fem_dofmap_fix(ctx, b->map, root + AB_BEAM_WS));
    }
    AB_TRY(ab_fem_dofmap_finalize(ctx, b->map));
  }
  {
    int nf = ab_fem_dofmap_n_free(b->map);
    AB_CHECK(nf > 0, AB_E_INPUT, "the blade has no free degree of freedom");
    AB_ALLOC(b->kind, nf);
    for (int e = 0; e < b->n_el; e++)
      for (int k = 0; k < nd; k++) {
        int red = ab_fem_dofmap_reduced(b->map, full_dof(b, e, k));
        if (red >= 0) b->kind[red] = b->el_kind[k];
      }
    AB_TRY(chain_pattern_build(ctx, b, &cp));
    AB_TRY(chain_window_init(ctx, &cp, &win));
  }

  /* ---- elements in order along the chain, each with the point masses it holds (and, in the first, the
          root springs); the columns they complete are compacted at once */
  if (model->n_point_masses > 0) {
    AB_ALLOC(A, 6 * nd);
    AB_ALLOC(slope, 2 * nd);
    AB_ALLOC(blk, 3 * nd * nd);
  }
  if (eo->nk > 0) AB_TRY(ab_fem_factored_create(ctx, ab_fem_dofmap_n_free(b->map), &b->Kf));
  for (int e = 0; e < b->n_el; e++) {
    if (e > 0) AB_TRY(elem_eval(ctx, b->element, &b->el[e], eo));
    assert(eo->ndof == nd);
    chain_add4(&cp, &win, nd, e, eo);
    if (b->Kf) {
      int idx[AB_BEAM_ELEM_MAXDOF];
      assert(eo->nk > 0);
      for (int k = 0; k < nd; k++) idx[k] = ab_fem_dofmap_reduced(b->map, full_dof(b, e, k));
      AB_TRY(ab_fem_factored_add(ctx, b->Kf, nd, idx, eo->nk, eo->Gk, eo->Dk));
    }
    for (int p = 0; p < model->n_point_masses; p++)
      if (find_element(b, model->point_masses[p].r) == e) AB_TRY(point_mass_add(ctx, b, p, A, slope, blk, &cp, &win));
    if (e == 0) AB_TRY(root_springs_add(ctx, b, &cp, &win, &tC));
    chain_flush(&cp, &win, e);
  }
  assert(win.next == cp.n);
  /* the matrices adopt the compacted value arrays, trimmed (no copy, no fresh memory) */
  {
    ab_fem_matrix **mats[4] = {&b->M, &b->Ke, &b->Kw, &b->G};
    for (int m = 0; m < 4; m++) {
      AB_TRY(ab_fem_matrix_from_csc_take(ctx, cp.n, cp.colptr, cp.rowind, &win.out[m], mats[m]));
      if (win.inplace) win.v[m] = NULL; /* adopted (the ring was the output) */
    }
  }
  if (tC) AB_TRY(ab_fem_matrix_from_triplet(ctx, tC, &b->C));
  *beam = b;
  b = NULL;
cleanup:
  ab_fem_triplet_destroy(&tC);
  chain_pattern_clear(&cp);
  chain_window_clear(&win);
  ab_free(tail);
  ab_free(eo);
  ab_free(A);
  ab_free(slope);
  ab_free(blk);
  ab_beam_destroy(&b);
  return st;
}

void ab_beam_destroy(ab_beam **beam) {
  ab_beam *b;
  if (!beam || !*beam) return;
  b = *beam;
  ab_fem_matrix_destroy(&b->M);
  ab_fem_matrix_destroy(&b->Ke);
  ab_fem_factored_destroy(&b->Kf);
  ab_fem_matrix_destroy(&b->Kw);
  ab_fem_matrix_destroy(&b->G);
  ab_fem_matrix_destroy(&b->C);
  ab_fem_dofmap_destroy(&b->map);
  ab_free(b->kind);
  ab_free(b->tab_r);
  ab_free(b->tab_sec);
  ab_free(b->el);
  ab_free(b->node_r);
  ab_free(b);
  *beam = NULL;
}

const ab_fem_matrix *ab_beam_M(const ab_beam *b) { return b->M; }
const ab_fem_matrix *ab_beam_Ke(const ab_beam *b) { return b->Ke; }
const ab_fem_factored *ab_beam_Ke_factored(const ab_beam *b) { return b ? b->Kf : NULL; }
double ab_beam_roundoff_bound(const ab_beam *b) { return b ? b->roundoff : 0.0; }
const ab_fem_matrix *ab_beam_Komega(const ab_beam *b) { return b->Kw; }
const ab_fem_matrix *ab_beam_G(const ab_beam *b) { return b->G; }
const ab_fem_matrix *ab_beam_C(const ab_beam *b) { return b->C; }
const ab_input_model *ab_beam_model(const ab_beam *b) { return b->model; }
ab_beam_element ab_beam_element_type(const ab_beam *b) { return b->element; }
int ab_beam_n_elements(const ab_beam *b) { return b->n_el; }
int ab_beam_n_nodes(const ab_beam *b) { return b->n_nodes; }
const double *ab_beam_node_r(const ab_beam *b) { return b->node_r; }
int ab_beam_n_dof(const ab_beam *b) { return ab_fem_dofmap_n_free(b->map); }
const ab_beam_kind *ab_beam_dof_kind(const ab_beam *b) { return b->kind; }
const ab_fem_dofmap *ab_beam_dofmap(const ab_beam *b) { return b->map; }

int ab_beam_node_dof(const ab_beam *b, int node, int slot) {
  if (!b || node < 0 || node >= b->n_nodes || slot < 0 || slot >= AB_BEAM_NODE_DOF) return -1;
  return AB_BEAM_NODE_DOF * node + slot;
}

ab_status ab_beam_dof_info_get(ab_ctx *ctx, const ab_beam *b, int reduced, ab_beam_dof_info *info) {
  ab_status st = AB_OK;
  static const char *node_name[AB_BEAM_NODE_DOF] = {"u", "v", "w", "phi", "v'", "w'"};
  static const char *kind_name[AB_BEAM_NKIND] = {"u", "v", "w", "phi"}; /* by ab_beam_kind */
  int full;
  AB_CHECK(b && info, AB_E_USAGE, "ab_beam_dof_info_get: NULL argument");
  AB_CHECK(reduced >= 0 && reduced < ab_fem_dofmap_n_free(b->map), AB_E_USAGE,
           "ab_beam_dof_info_get: DOF %d outside 0 .. %d", reduced, ab_fem_dofmap_n_free(b->map) - 1);
  full = ab_fem_dofmap_full(b->map, reduced);
  info->kind = b->kind[reduced];
  if (full < AB_BEAM_NODE_DOF * b->n_nodes) {
    info->node = full / AB_BEAM_NODE_DOF;
    info->element = -1;
    info->r = b->node_r[info->node];
    info->name = node_name[full % AB_BEAM_NODE_DOF];
  } else {
    int j = full - AB_BEAM_NODE_DOF * b->n_nodes, e = j / b->n_int, s = j % b->n_int, k = 0;
    while (k < b->ndof_el && !(b->el_node[k] < 0 && b->el_slot[k] == s)) k++;
    AB_CHECK(k < b->ndof_el, AB_E_INTERNAL, "internal DOF %d of element %d not in the element layout", s, e + 1);
    info->node = -1;
    info->element = e;
    info->r = b->el[e].r0 + b->el_xi[k] * (b->el[e].r1 - b->el[e].r0);
    info->name = kind_name[b->el_kind[k]];
  }
cleanup:
  return st;
}

ab_status ab_beam_eval(ab_ctx *ctx, const ab_beam *b, const double *x, double r, double out[8]) {
  ab_status st = AB_OK;
  double q[AB_BEAM_ELEM_MAXDOF], tol;
  int e;
  AB_CHECK(b && x && out, AB_E_USAGE, "ab_beam_eval: NULL argument");
  tol = b->span_tol;
  AB_CHECK(r >= b->node_r[0] - tol && r <= b->node_r[b->n_el] + tol, AB_E_USAGE,
           "radius %g m outside the blade (%g .. %g m)", r, b->node_r[0], b->node_r[b->n_el]);
  e = find_element(b, r);
  for (int k = 0; k < b->ndof_el; k++) {
    int red = ab_fem_dofmap_reduced(b->map, full_dof(b, e, k));
    q[k] = red >= 0 ? x[red] : 0.0;
  }
  {
    double xi = (r - b->el[e].r0) / (b->el[e].r1 - b->el[e].r0);
    xi = xi < 0 ? 0 : xi > 1 ? 1 : xi;
    elem_interp(b->element, &b->el[e], q, xi, out);
  }
cleanup:
  return st;
}

ab_status ab_beam_summary_get(ab_ctx *ctx, const ab_beam *b, ab_beam_summary *s) {
  ab_status st = AB_OK;
  const ab_input_model *mo;
  const ab_input_sections *t;
  const double *R, *m;
  double a, z, e, fm;
  AB_CHECK(b && s, AB_E_USAGE, "ab_beam_summary_get: NULL argument");
  mo = b->model;
  t = &mo->sections;
  R = t->col[AB_INPUT_COL_R];
  m = t->col[AB_INPUT_COL_MASS];
  a = b->node_r[0];
  z = b->node_r[b->n_el];
  e = a; /* moments about the root (clamp or hinge) */
  fm = mo->structure.f_mass;
  memset(s, 0, sizeof *s);
  /* exact integrals of the piecewise-linear table over [root, tip] (Simpson is exact for the cubic m (r-e)^2) */
  for (int i = 0; i + 1 < t->n; i++) {
    double lo = fmax(R[i], a), hi = fmin(R[i + 1], z);
    if (hi <= lo) continue;
    {
      double rs[3] = {lo, 0.5 * (lo + hi), hi}, w[3] = {1.0 / 6, 4.0 / 6, 1.0 / 6};
      for (int k = 0; k < 3; k++) {
        double mr = fm * (m[i] + (m[i + 1] - m[i]) * (rs[k] - R[i]) / (R[i + 1] - R[i])), d = hi - lo;
        s->mass += w[k] * d * mr;
        s->first_moment += w[k] * d * mr * (rs[k] - e);
        s->flap_inertia += w[k] * d * mr * (rs[k] - e) * (rs[k] - e);
        s->first_moment_centre += w[k] * d * mr * rs[k];
      }
    }
  }
  for (int p = 0; p < mo->n_point_masses; p++) {
    const ab_input_point_mass *pm = &mo->point_masses[p];
    double mp = fm * pm->mass;
    s->mass += mp;
    s->first_moment += mp * (pm->r - e);
    s->flap_inertia += mp * (pm->r - e) * (pm->r - e);
    s->first_moment_centre += mp * pm->r;
  }
  s->root_cf_coef = s->first_moment_centre;
cleanup:
  return st;
}
