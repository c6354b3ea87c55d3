/* aeroblade modal: energy fractions, dominant kind, labels (docs/cli.md), modal assurance criterion.
 *
 * Energy fraction of kind k (axial, lag, flap, torsion) in mode x: the kinetic energy of the DOFs of
 * that kind alone, E_k = x_k^T M_kk x_k (M_kk the block of M whose row and column DOFs are both of
 * kind k), normalised so that the four fractions sum to 1. Cross-kind mass terms (centre-of-mass
 * offsets, rotary-inertia coupling) belong to no single kind and are left out of the split; each
 * E_k >= 0 because M_kk is a principal submatrix of a positive semi-definite M.
 *
 * Degenerate eigenspaces (equal frequencies, e.g. flap and lag of a blade with EI_flap = EI_lag at rest,
 * or the two rigid modes of a hinged blade at rest): any M-orthonormal basis of the eigenspace is a valid
 * set of shapes, and the solver returns an arbitrary one, mixing kinds. For a cluster of consecutive
 * modes with |omega2_j+1 - omega2_j| <= cluster_rtol |omega2_j+1| (or both |omega2| <= cluster_rtol
 * max |omega2| of the result: rounding-level zeros), the shapes X are rotated, X <- X Q, by the
 * eigenvectors Q of S = sum_k w_k X^T M_kk X with distinct kind weights (flap 4, lag 3, torsion 2,
 * axial 1): when the eigenspace is spanned by single-kind shapes, S is diagonal in that basis and
 * the rotation recovers them. Q is orthogonal, so the shapes stay M-orthonormal; the omega2 values are
 * kept. Order within the cluster: for equal eigenvalues (relative test) the heaviest kind first (flap,
 * lag, torsion, axial: deterministic labels); when rounding-level zeros sit next to small but distinct
 * eigenvalues, each new shape takes the place of the old shape it overlaps most, so a shape never moves
 * to another eigenvalue.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "modal/modal_impl.h"

static const char kind_letter[AB_BEAM_NKIND] = {'A', 'L', 'F', 'T'};   /* AB_BEAM_KIND_* order */
static const double kind_weight[AB_BEAM_NKIND] = {1.0, 3.0, 4.0, 2.0}; /* A, L, F, T */

/* Eigen-decomposition of a small symmetric m x m matrix S (column-major, destroyed) by cyclic Jacobi
 * rotations: S = Q diag(w) Q^T. Converges quadratically; stops at rounding level. */
static void jacobi_eig(int m, double *S, double *Q, double *w) {
  for (int i = 0; i < m * m; i++) Q[i] = 0.0;
  for (int i = 0; i < m; i++) Q[i * m + i] = 1.0;
  for (int sweep = 0; sweep < 64; sweep++) {
    double off = 0.0, tot = 0.0;
    for (int a = 0; a < m; a++)
      for (int b = 0; b < m; b++) {
        tot += S[b * m + a] * S[b * m + a];
        if (a != b) off += S[b * m + a] * S[b * m + a];
      }
    if (off <= DBL_EPSILON * DBL_EPSILON * tot) break;
    for (int p = 0; p < m; p++)
      for (int q = p + 1; q < m; q++) {
        double apq = S[q * m + p], app, aqq, theta, t, c, sn;
        if (apq == 0.0) continue;
        app = S[p * m + p];
        aqq = S[q * m + q];
        theta = (aqq - app) / (2.0 * apq);
        t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        c = 1.0 / sqrt(t * t + 1.0);
        sn = t * c;
        for (int k = 0; k < m; k++) { /* S <- S J (columns p, q) */
          double skp = S[p * m + k], skq = S[q * m + k];
          S[p * m + k] = c * skp - sn * skq;
          S[q * m + k] = sn * skp + c * skq;
        }
        for (int k = 0; k < m; k++) { /* S <- J^T S (rows p, q) */
          double spk = S[k * m + p], sqk = S[k * m + q];
          S[k * m + p] = c * spk - sn * sqk;
          S[k * m + q] = sn * spk + c * sqk;
        }
        for (int k = 0; k < m; k++) { /* Q <- Q J */
          double qkp = Q[p * m + k], qkq = Q[q * m + k];
          Q[p * m + k] = c * qkp - sn * qkq;
          Q[q * m + k] = sn * qkp + c * qkq;
        }
      }
  }
  for (int i = 0; i < m; i++) w[i] = S[i * m + i];
}

/* Rotate the shapes of modes j0..j0+m-1 so that the kinds separate (see the file comment). */
static void split_cluster(ab_modal_result *res, const ab_fem_matrix *M, const ab_beam_kind *dof_kind, int j0, int m,
                          int equal) {
  double S[AB_MODAL_CLUSTER_MAX * AB_MODAL_CLUSTER_MAX] = {0}, Q[AB_MODAL_CLUSTER_MAX * AB_MODAL_CLUSTER_MAX];
  double w[AB_MODAL_CLUSTER_MAX], row[AB_MODAL_CLUSTER_MAX];
  int ord[AB_MODAL_CLUSTER_MAX];
  const int *cp, *ri;
  const double *v;
  int n = res->n_dof;
  double *X = res->shape + (size_t)j0 * n;
  ab_fem_matrix_csc(M, &cp, &ri, &v);
  for (int c = 0; c < n; c++)
    for (int p = cp[c]; p < cp[c + 1]; p++) {
      int r = ri[p];
      double t;
      if (dof_kind[r] != dof_kind[c]) continue;
      t = kind_weight[dof_kind[c]] * v[p];
      for (int b = 0; b < m; b++) {
        double tb = t * X[(size_t)b * n + c];
        for (int a = 0; a < m; a++) S[b * m + a] += X[(size_t)a * n + r] * tb;
      }
    }
  for (int a = 0; a < m; a++) /* exact symmetry of the small matrix */
    for (int b = a + 1; b < m; b++) S[b * m + a] = S[a * m + b] = 0.5 * (S[b * m + a] + S[a * m + b]);
  jacobi_eig(m, S, Q, w);
  for (int a = 0; a < m; a++) ord[a] = a;
  if (equal) {
    for (int a = 0; a < m; a++) /* equal eigenvalues: heaviest kind first (deterministic labels) */
      for (int b = a + 1; b < m; b++)
        if (w[ord[b]] > w[ord[a]]) {
          int t = ord[a];
          ord[a] = ord[b];
          ord[b] = t;
        }
  } else {
    /* rounding-level zeros next to small but distinct eigenvalues: each new shape takes the place of the
     * old shape it overlaps most, so no shape moves to another eigenvalue (greedy by overlap) */
    int used_old[AB_MODAL_CLUSTER_MAX] = {0}, used_new[AB_MODAL_CLUSTER_MAX] = {0};
    for (int k = 0; k < m; k++) {
      int ba = 0, bj = 0;
      double best = -1;
      for (int a = 0; a < m; a++)
        for (int j = 0; j < m; j++)
          if (!used_old[a] && !used_new[j] && fabs(Q[j * m + a]) > best) best = fabs(Q[j * m + a]), ba = a, bj = j;
      used_old[ba] = used_new[bj] = 1;
      ord[ba] = bj;
    }
  }
  for (int part = 0; part < (res->shape_im ? 2 : 1); part++) { /* imaginary parts (complex shapes) alike */
    double *Y = part ? res->shape_im + (size_t)j0 * n : X;
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < m; j++) {
        double t = 0.0;
        for (int a = 0; a < m; a++) t += Y[(size_t)a * n + i] * Q[ord[j] * m + a];
        row[j] = t;
      }
      for (int j = 0; j < m; j++) Y[(size_t)j * n + i] = row[j];
    }
  }
  for (int j = 0; j < m; j++) { /* sign convention: largest component positive */
    double *x = X + (size_t)j * n, big = 0;
    int ib = 0;
    for (int i = 0; i < n; i++)
      if (fabs(x[i]) > big) big = fabs(x[i]), ib = i;
    if (x[ib] < 0) {
      for (int i = 0; i < n; i++) x[i] = -x[i];
      if (res->shape_im)
        for (int i = 0; i < n; i++) res->shape_im[(size_t)(j0 + j) * n + i] *= -1;
    }
  }
}

ab_status ab_modal_classify(ab_ctx *ctx, ab_modal_result *res, const ab_fem_matrix *M, const ab_beam_kind *dof_kind) {
  ab_status st = AB_OK;
  const int *cp, *ri;
  const double *v;
  int n;
  AB_CHECK(res != NULL && M != NULL && dof_kind != NULL, AB_E_USAGE, "ab_modal_classify: bad arguments");
  n = res->n_dof;
  AB_CHECK(ab_fem_matrix_n(M) == n, AB_E_USAGE, "mass matrix (%d x %d) does not match the modes (%d DOFs)",
           ab_fem_matrix_n(M), ab_fem_matrix_n(M), n);
  for (int i = 0; i < n; i++)
    AB_CHECK((int)dof_kind[i] >= 0 && (int)dof_kind[i] < AB_BEAM_NKIND, AB_E_USAGE, "DOF %d has an invalid kind %d", i,
             (int)dof_kind[i]);
  for (int j = 1; j < res->n; j++)
    AB_CHECK(res->omega2[j] >= res->omega2[j - 1], AB_E_USAGE, "modes must be sorted by frequency before labelling");
  if (res->cluster_rtol > 0) {
    double lmax = 0;
    for (int j = 0; j < res->n; j++) lmax = fmax(lmax, fabs(res->omega2[j]));
    for (int j0 = 0; j0 < res->n;) {
      int j1 = j0 + 1, equal = 1;
      while (j1 < res->n) {
        double a = fabs(res->omega2[j1 - 1]), b = fabs(res->omega2[j1]);
        int rel = fabs(res->omega2[j1] - res->omega2[j1 - 1]) <= res->cluster_rtol * fmax(a, b);
        if (!rel && !(fmax(a, b) <= res->cluster_rtol * lmax)) break;
        equal &= rel;
        j1++;
      }
      if (j1 - j0 >= 2 && j1 - j0 <= AB_MODAL_CLUSTER_MAX) split_cluster(res, M, dof_kind, j0, j1 - j0, equal);
      j0 = j1;
    }
  }
  ab_fem_matrix_csc(M, &cp, &ri, &v);
  for (int j = 0; j < res->n; j++) {
    const double *x = res->shape + (size_t)j * n;
    double E[AB_BEAM_NKIND] = {0}, tot = 0;
    double *frac = res->energy + (size_t)j * AB_BEAM_NKIND;
    for (int c = 0; c < n; c++) {
      ab_beam_kind kc = dof_kind[c];
      for (int p = cp[c]; p < cp[c + 1]; p++)
        if (dof_kind[ri[p]] == kc) E[kc] += x[ri[p]] * v[p] * x[c];
    }
    for (int k = 0; k < AB_BEAM_NKIND; k++) {
      if (E[k] < 0) E[k] = 0; /* rounding only: M_kk is positive semi-definite */
      tot += E[k];
    }
    for (int k = 0; k < AB_BEAM_NKIND; k++) frac[k] = tot > 0 ? E[k] / tot : 0.0;
  }
  ab_modal_label_modes(res->n, NULL, res->energy, res->kind, res->order, res->label);
cleanup:
  return st;
}

void ab_modal_label_modes(int n, const int *order, const double *energy, ab_beam_kind *kind, int *ord,
                          char (*label)[8]) {
  int count[AB_BEAM_NKIND] = {0};
  for (int k = 0; k < n; k++) {
    const int j = order ? order[k] : k;
    const double *frac = energy + (size_t)j * AB_BEAM_NKIND;
    int kb = 0;
    for (int c = 1; c < AB_BEAM_NKIND; c++)
      if (frac[c] > frac[kb]) kb = c;
    kind[j] = (ab_beam_kind)kb;
    const int o = ++count[kb];
    if (ord) ord[j] = o;
    snprintf(label[j], 8, "%u%c", (unsigned)o % 1000000u, kind_letter[kb]);
  }
}

double ab_modal_mac(int n, const double *a, const double *b, const ab_fem_matrix *M) {
  double ab, aa, bb;
  if (M) {
    ab = ab_fem_matrix_inner(M, a, b);
    aa = ab_fem_matrix_inner(M, a, a);
    bb = ab_fem_matrix_inner(M, b, b);
  } else {
    ab = aa = bb = 0;
    for (int i = 0; i < n; i++) {
      ab += a[i] * b[i];
      aa += a[i] * a[i];
      bb += b[i] * b[i];
    }
  }
  if (aa <= 0 || bb <= 0) return 0.0;
  return ab * ab / (aa * bb);
}
