/* libFuzzer harness: the export loader of the simulator runtime (ab_coupling_runtime_load, export/ab_runtime.h),
 * which tells JSON from MAT v5 by content: the input is written to a scratch file and loaded; a load that
 * succeeds must also take one step. SPDX-License-Identifier: GPL-2.0-or-later */
// clang-format off
#include "fuzz_common.h" /* first: it asks for the POSIX declarations */
// clang-format on
#include "export/ab_runtime.h"

/* the runtime started at rest: the loader under test, without a periodic solve per input */
static const ab_coupling_runtime_opts *rest_opts(void) {
  static ab_coupling_runtime_opts o;
  ab_coupling_runtime_opts_default(&o);
  o.start = AB_COUPLING_RUNTIME_START_REST;
  return &o;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ab_ctx *ctx = NULL;
  ab_coupling_runtime *rt = NULL;
  char path[128];
  ab_status st;
  fuzz_write("export.bin", data, size, path, sizeof path);
  if (ab_ctx_create(&ctx) != AB_OK) abort();
  st = ab_coupling_runtime_load(ctx, path, rest_opts(), &rt);
  fuzz_check_status(ctx, st);
  if ((st == AB_OK) != (rt != NULL)) abort();
  if (rt) {
    ab_ctx_clear(ctx);
    st = ab_coupling_runtime_step(ctx, rt);
    if (st != AB_OK && st != AB_E_DIVERGED) abort(); /* a loaded model steps or reports divergence */
  }
  ab_coupling_runtime_destroy(&rt);
  ab_ctx_destroy(&ctx);
  return 0;
}
