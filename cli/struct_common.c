/* aeroblade CLI: helpers shared by the structural commands (modes, check, fan, hstudy).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include "cli/struct_common.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beam/ab_beam.h"
#include "cli/cli.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

static const char *kind_type[AB_BEAM_NKIND] = {"axial", "lag", "flap", "torsion"};

const char *ab_cli_kind_name(int kind) { return (kind >= 0 && kind < AB_BEAM_NKIND) ? kind_type[kind] : "unknown"; }

/* Options shared by the structural commands: rotor speed, element, mesh, H. */
int ab_cli_struct_opts_parse(ab_ctx *ctx, ab_cli_args *a, const ab_input_model *m, ab_cli_struct_opts *o) {
  double rpm = 0, om = 0;
  int have_rpm, have_om, r;
  const char *el = NULL;
  int bad = 0;
  ab_beam_opts_default(&o->beam);
  o->modes_given = 0;
  o->omega = m->rotor.omega;
  o->H = m->structure.stiffness_factor;
  have_rpm = ab_cli_opt_double(ctx, a, "rpm", &rpm);
  have_om = ab_cli_opt_double(ctx, a, "omega", &om);
  if (have_rpm < 0 || have_om < 0) bad++;
  if (have_rpm > 0 && have_om > 0) {
    AB_ERR(ctx, AB_E_USAGE, "give either --rpm or --omega, not both");
    bad++;
  } else if (have_rpm > 0) {
    o->omega = rpm * AB_RPM;
  } else if (have_om > 0) {
    o->omega = om;
  }
  if (o->omega < 0) {
    AB_ERR(ctx, AB_E_USAGE, "rotor speed must be >= 0 [rad/s or rpm], got %g", have_rpm > 0 ? rpm : om);
    bad++;
  }
  r = ab_cli_opt_double(ctx, a, "H", &o->H);
  if (r < 0) bad++;
  if (r > 0 && !(o->H > 0)) {
    AB_ERR(ctx, AB_E_USAGE, "--H (stiffness factor) must be > 0, got %g", o->H);
    bad++;
  }
  if (ab_cli_opt_str(a, "element", &el)) {
    if (!el) {
      AB_ERR(ctx, AB_E_USAGE, "--element needs timoshenko or flt");
      bad++;
    } else if (ab_beam_element_parse(ctx, el, &o->beam.element) != AB_OK) {
      bad++;
    }
  }
  r = ab_cli_opt_int(ctx, a, "elements", &o->beam.n_elements);
  if (r < 0) bad++;
  if (r > 0 && o->beam.n_elements < 1) {
    AB_ERR(ctx, AB_E_USAGE, "--elements must be >= 1, got %d", o->beam.n_elements);
    bad++;
  }
  return bad;
}

/* dofs.csv beside the matrices: what each row/column of the .mtx files is (beam DOF map). */
static ab_status write_dofs(ab_ctx *ctx, const ab_beam *b, const char *path) {
  ab_status st = AB_OK;
  ab_atomic_file *af = NULL;
  FILE *f;
  AB_TRY(ab_atomic_file_open(ctx, path, &af));
  f = ab_atomic_file_stream(af);
  fprintf(f,
          "# aeroblade %s DOFs of the .mtx files: row = their 1-based index; node 1 = the root (blank for an "
          "element's internal DOF, whose element is given); r in m from the rotor centre; v', w' rotations [rad]\n",
          AB_VERSION_STRING);
  fprintf(f, "row,node,element,r,dof,kind\n");
  for (int i = 0; i < ab_beam_n_dof(b); i++) {
    ab_beam_dof_info d;
    AB_TRY(ab_beam_dof_info_get(ctx, b, i, &d));
    fprintf(f, "%d,", i + 1);
    if (d.node >= 0)
      fprintf(f, "%d,,", d.node + 1);
    else
      fprintf(f, ",%d,", d.element + 1);
    fprintf(f, "%.15g,%s,%s\n", d.r, d.name, ab_cli_kind_name(d.kind)); /* 15 digits: no binary noise */
  }
  AB_TRY(ab_atomic_file_commit(ctx, &af));
cleanup:
  ab_atomic_file_abort(&af);
  return st;
}

ab_status ab_cli_dump_matrices(ab_ctx *ctx, const ab_cli_common *c, const ab_beam *b, const char *dir) {
  ab_status st = AB_OK;
  char path[4096];
  struct {
    const char *name;
    const ab_fem_matrix *A;
    const char *what;
  } mats[] = {{"M.mtx", ab_beam_M(b), "aeroblade mass matrix M [kg, kg m, kg m^2]"},
              {"Ke.mtx", ab_beam_Ke(b), "aeroblade structural stiffness Ke at H = 1"},
              {"Komega.mtx", ab_beam_Komega(b), "aeroblade coefficient of Omega^2: K(Omega) = H Ke + Omega^2 Komega"},
              {"G.mtx", ab_beam_G(b), "aeroblade gyroscopic matrix per unit Omega (term Omega G q')"},
              {"C.mtx", ab_beam_C(b), "aeroblade damping matrix C"}};
  AB_TRY(ab_cli_mkdir_p(ctx, "--dump-matrices", dir));
  for (size_t i = 0; i < sizeof mats / sizeof mats[0]; i++) {
    if (!mats[i].A) continue;
    snprintf(path, sizeof path, "%s/%s", dir, mats[i].name);
    AB_TRY(ab_fem_matrix_write_mm(ctx, mats[i].A, path, mats[i].what));
    ab_cli_wrote(c, path);
  }
  snprintf(path, sizeof path, "%s/dofs.csv", dir);
  AB_TRY(write_dofs(ctx, b, path));
  ab_cli_wrote(c, path);
cleanup:
  return st;
}

int ab_cli_default_modes(const ab_input_model *m, int fallback) {
  return m->reduction.modes > 0 ? m->reduction.modes : m->modes_print > 0 ? m->modes_print : fallback;
}

void *ab_cli_factors_json(const ab_input_model *m) {
  cJSON *f = cJSON_CreateObject();
  cJSON_AddNumberToObject(f, "flap", m->structure.f_flap);
  cJSON_AddNumberToObject(f, "lag", m->structure.f_lag);
  cJSON_AddNumberToObject(f, "torsion", m->structure.f_torsion);
  cJSON_AddNumberToObject(f, "axial", m->structure.f_axial);
  cJSON_AddNumberToObject(f, "mass", m->structure.f_mass);
  cJSON_AddNumberToObject(f, "damping", m->structure.f_damping);
  return f;
}

void ab_cli_json_print_model(const ab_cli_common *c, const char *path, const ab_input_model *m, void *obj) {
  cJSON *o = obj;
  if (!cJSON_HasObjectItem(o, "stiffness_factor"))
    cJSON_AddNumberToObject(o, "stiffness_factor", m->structure.stiffness_factor);
  if (!cJSON_HasObjectItem(o, "factors")) cJSON_AddItemToObject(o, "factors", ab_cli_factors_json(m));
  if (m->sections.path && strcmp(m->sections.path, path) != 0) { /* the section table's own file shaped it too */
    char hex[65];
    cJSON_AddStringToObject(o, "sections_file", m->sections.path);
    if (ab_cli_file_sha256(m->sections.path, hex))
      cJSON_AddStringToObject(o, "sections_sha256", hex);
    else
      cJSON_AddNullToObject(o, "sections_sha256");
  }
  ab_cli_json_print(c, path, o);
}

void *ab_cli_mode_json(int n, const char *label, int kind, double omega, double zeta, const double *energy,
                       double Omega, double residual) {
  cJSON *o = cJSON_CreateObject(), *e = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "n", n);
  cJSON_AddStringToObject(o, "label", label);
  cJSON_AddStringToObject(o, "type", ab_cli_kind_name(kind));
  cJSON_AddNumberToObject(o, "freq_hz", omega / (2 * AB_PI));
  cJSON_AddNumberToObject(o, "omega", omega);
  if (Omega > 0)
    cJSON_AddNumberToObject(o, "per_rev", omega / Omega);
  else
    cJSON_AddNullToObject(o, "per_rev");
  cJSON_AddNumberToObject(o, "damping_ratio", zeta);
  cJSON_AddNumberToObject(e, "flap", energy[AB_BEAM_KIND_FLAP]);
  cJSON_AddNumberToObject(e, "lag", energy[AB_BEAM_KIND_LAG]);
  cJSON_AddNumberToObject(e, "torsion", energy[AB_BEAM_KIND_TORSION]);
  cJSON_AddNumberToObject(e, "axial", energy[AB_BEAM_KIND_AXIAL]);
  cJSON_AddItemToObject(o, "energy", e);
  if (residual >= 0) cJSON_AddNumberToObject(o, "residual", residual);
  return o;
}

ab_status ab_cli_check_modes(ab_ctx *ctx, int n_modes, const ab_beam *b) {
  int n = ab_beam_n_dof(b);
  if (n_modes <= n) return AB_OK;
  return AB_ERR(ctx, AB_E_USAGE,
                "--modes %d is more than the model has: %d free DOFs (%d %s elements, after the root constraints) give "
                "at most %d modes; give --modes %d or less, or refine the mesh (--elements)",
                n_modes, n, ab_beam_n_elements(b), ab_beam_element_name(ab_beam_element_type(b)), n, n);
}

int ab_cli_resolved_max_order(const ab_beam *b, int kind) {
  int ne = ab_beam_n_elements(b);
  int linear =
      ab_beam_element_type(b) == AB_BEAM_TIMOSHENKO && (kind == AB_BEAM_KIND_TORSION || kind == AB_BEAM_KIND_AXIAL);
  return linear ? ne / 6 : ne / 2;
}

int ab_cli_mode_resolved(const ab_beam *b, int kind, int order) { return order <= ab_cli_resolved_max_order(b, kind); }

void ab_cli_warn_unresolved(ab_ctx *ctx, ab_srcloc loc, const ab_beam *b, int n, const char (*label)[8],
                            const ab_beam_kind *kind, const int *order) {
  char list[200];
  int len = 0, nu = 0, cut = 0;
  list[0] = '\0';
  for (int k = 0; k < n; k++) {
    if (ab_cli_mode_resolved(b, kind[k], order ? order[k] : atoi(label[k]))) continue;
    if (!cut && len < (int)sizeof list - 16)
      len += snprintf(list + len, sizeof list - (size_t)len, "%s%s", nu ? ", " : "", label[k]);
    else if (!cut)
      cut = 1, len += snprintf(list + len, sizeof list - (size_t)len, ", ...");
    nu++;
  }
  if (nu == 0) return;
  ab_warn_set(ctx, loc,
              "%d mode%s beyond what the mesh resolves (%s): on %d %s elements a mode is resolved up to order %d in "
              "flap and lag, %d in torsion and axial (frequency error below about 0.4 %%; 1 %% at about 1.3 times "
              "that order); refine the mesh (--elements) for them",
              nu, nu > 1 ? "s" : "", list, ab_beam_n_elements(b), ab_beam_element_name(ab_beam_element_type(b)),
              ab_cli_resolved_max_order(b, AB_BEAM_KIND_FLAP), ab_cli_resolved_max_order(b, AB_BEAM_KIND_TORSION));
}

ab_status ab_cli_sweep(ab_ctx *ctx, const ab_cli_common *c, const ab_input_model *m, const ab_cli_struct_opts *so,
                       int n_modes, int np, const double *H, const double *Omega, ab_beam **beam, ab_modal_sweep **sw,
                       ab_modal_sweep_opts *swo) {
  ab_status st = AB_OK;
  ab_modal_sym *sym = NULL;
  ab_modal_opts mo;
  double *Hc = NULL, *Oc = NULL;
  char buf[4096];
  *beam = NULL;
  *sw = NULL;
  AB_TRY(ab_beam_create(ctx, m, &so->beam, beam));
  if (so->modes_given) AB_TRY(ab_cli_check_modes(ctx, n_modes, *beam));
  if (c->dump_dir) AB_TRY(ab_cli_dump_matrices(ctx, c, *beam, ab_cli_out_path(c, c->dump_dir, buf, sizeof buf)));
  ab_modal_sweep_opts_default(swo);
  swo->n_track = n_modes < ab_beam_n_dof(*beam) ? n_modes : ab_beam_n_dof(*beam);
  ab_modal_opts_default(&mo);
  mo.n_modes = swo->n_track + swo->n_extra < ab_beam_n_dof(*beam) ? swo->n_track + swo->n_extra : ab_beam_n_dof(*beam);
  if (!H || !Omega) { /* the one not swept is the command's value at every point */
    AB_ALLOC(Hc, np);
    AB_ALLOC(Oc, np);
    for (int i = 0; i < np; i++) {
      Hc[i] = H ? H[i] : so->H;
      Oc[i] = Omega ? Omega[i] : so->omega;
    }
  }
  AB_TRY(ab_modal_structural_check(ctx, m, *beam, &mo, Hc ? Hc[0] : H[0]));
  AB_TRY(ab_modal_sym_create_beam(ctx, *beam, &mo, &sym));
  if (c->progress) fprintf(stderr, "aeroblade: sweep of %d points, %d branches ...\n", np, swo->n_track);
  AB_TRY(ab_modal_sweep_run(ctx, sym, ab_beam_M(*beam), ab_beam_dof_kind(*beam), np, Hc ? Hc : H, Oc ? Oc : Omega, swo,
                            sw));
cleanup:
  ab_modal_sym_destroy(&sym);
  ab_free(Hc);
  ab_free(Oc);
  return st;
}

void ab_cli_point_labels(int nb, const double *omega, const double *energy, int *order, ab_beam_kind *kind,
                         char (*label)[8]) {
  for (int b = 0; b < nb; b++) order[b] = b;
  for (int x = 1; x < nb; x++) /* insertion sort by frequency */
    for (int y = x; y > 0 && omega[order[y]] < omega[order[y - 1]]; y--) {
      const int t = order[y];
      order[y] = order[y - 1];
      order[y - 1] = t;
    }
  ab_modal_label_modes(nb, order, energy, kind, NULL, label);
}
