/* modal/check.c: the structural check of a blade at rest (issue 8 "singular or indefinite stiffness (missing
 * constraint, zero-stiffness span) ... a specific message and exit code 2"). A clamped blade with a span of ~zero
 * stiffness is refused whatever the rotor speed; a sound clamped blade and an unsprung hinged one pass (the hinged
 * one's rigid modes are warnings of ab_modal_zero_modes, and the lag-flap rigid pair is exact: omega = 0).
 * SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#include "ab_test.h" /* first: it asks for the POSIX declarations */
// clang-format on
#include <stdio.h>
#include <string.h>

#include "beam/ab_beam.h"
#include "input/ab_input.h"
#include "modal/ab_modal.h"

static const char *const BLADE = "name: check\n"
                                 "rotor: {blades: 4, radius: 5.0, speed: 40.0}\n"
                                 "blade:\n"
                                 "  root: {type: %s, offset: 0.5}\n"
                                 "  elements: 9\n"
                                 "  sections:\n"
                                 "    columns: [r, mass, EI_flap, EI_lag, GJ, EA, I_flap, I_lag]\n"
                                 "    rows:\n"
                                 "      - [0.5, 10.0, 1e5, 1e6, 1e5, 1e9, 0.001, 0.01]\n"
                                 "      - [2.0, 10.0, 1e5, 1e6, 1e5, 1e9, 0.001, 0.01]\n"
                                 "      - [2.01, 10.0, %g, %g, %g, %g, 0.001, 0.01]\n"
                                 "      - [3.0, 10.0, %g, %g, %g, %g, 0.001, 0.01]\n"
                                 "      - [3.01, 10.0, 1e5, 1e6, 1e5, 1e9, 0.001, 0.01]\n"
                                 "      - [5.0, 10.0, 1e5, 1e6, 1e5, 1e9, 0.001, 0.01]\n";

/* status of ab_modal_structural_check on the blade (root type, stiffness of the 2.01..3.0 m span); the first error
 * message into msg; the number of warnings of ab_modal_zero_modes at rest into *nwarn */
static ab_status run(const char *root, double s, char *msg, size_t n, int *nwarn) {
  char text[2048];
  ab_ctx *ctx = NULL;
  ab_input_model *m = NULL;
  ab_beam *b = NULL;
  ab_modal_sym *sym = NULL;
  ab_modal_result *res = NULL;
  ab_modal_opts mo;
  ab_beam_opts bo;
  ab_status st;
  snprintf(text, sizeof text, BLADE, root, s, s, s, s, s, s, s, s);
  ab_ctx_create(&ctx);
  msg[0] = '\0';
  *nwarn = -1;
  st = ab_input_model_read_string(ctx, "check.yaml", text, strlen(text), &m);
  ab_beam_opts_default(&bo);
  if (st == AB_OK) st = ab_beam_create(ctx, m, &bo, &b);
  ab_modal_opts_default(&mo);
  mo.n_modes = 4;
  if (st == AB_OK) st = ab_modal_structural_check(ctx, m, b, &mo, 1.0);
  if (st == AB_OK && ab_modal_result_create(ctx, ab_beam_n_dof(b), 4, &res) == AB_OK &&
      ab_modal_sym_create(ctx, ab_beam_M(b), ab_beam_Ke(b), ab_beam_Komega(b), &mo, &sym) == AB_OK &&
      ab_modal_sym_solve(ctx, sym, 1.0, 0.0, res) == AB_OK &&
      ab_modal_classify(ctx, res, ab_beam_M(b), ab_beam_dof_kind(b)) == AB_OK) {
    int w0 = ab_ctx_warning_count(ctx);
    st = ab_modal_zero_modes(ctx, m, b, res, 1.0, 0.0);
    *nwarn = ab_ctx_warning_count(ctx) - w0;
  }
  if (ab_ctx_error_count(ctx)) ab_err_format(ab_ctx_error_get(ctx, 0), msg, n);
  ab_modal_result_destroy(&res);
  ab_modal_sym_destroy(&sym);
  ab_beam_destroy(&b);
  ab_input_model_destroy(&m);
  ab_ctx_destroy(&ctx);
  return st;
}

int main(void) {
  char msg[1024];
  int nw;
  /* EI = GJ = EA = 1e-12 over 1 m, 17 orders below the rest: passes the reader's "> 0" checks, K singular at rest */
  ab_status st = run("clamped", 1e-12, msg, sizeof msg, &nw);
  AB_TEST_CHECK(st == AB_E_SINGULAR, "zero-stiffness span: AB_E_SINGULAR (got %s: %s)", ab_status_name(st), msg);
  AB_TEST_CHECK(strstr(msg, "check.yaml:6:3: error: the stiffness is singular: mode 1 (") &&
                    strstr(msg, ") has zero frequency although the root is clamped: look for a span with (near) zero "
                                "EI_flap, EI_lag, GJ or EA in the section table, or a missing constraint"),
                "located message at the section table: %s", msg);
  st = run("clamped", 1e5, msg, sizeof msg, &nw);
  AB_TEST_CHECK(st == AB_OK && nw == 0, "sound clamped blade: AB_OK, no warning (got %s, %d: %s)", ab_status_name(st), nw,
                msg);
  /* an unsprung hinged blade at rest has rigid flap and lag modes (omega = 0): warnings, not errors */
  st = run("hinged", 1e5, msg, sizeof msg, &nw);
  AB_TEST_CHECK(st == AB_OK && nw == 2, "hinged blade: AB_OK with 2 rigid-mode warnings (got %s, %d: %s)",
                ab_status_name(st), nw, msg);
  return ab_test_summary();
}
