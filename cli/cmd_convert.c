/* aeroblade convert: write the aeroblade model (YAML + sections CSV) of a BModes input (docs/cli.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 *   aeroblade convert FILE.bmi -o DIR [--json]
 * Reads FILE.bmi (and its section-properties file) with BModes's conventions (docs/bmodes.md) and writes
 * DIR/<stem>.yaml and DIR/<stem>_sections.csv, <stem> being the input's name without its extension. DIR is
 * created when missing (one level). A YAML model is accepted too (it is rewritten in normal form). */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "input/ab_input.h"

/* Base name of path without its last extension. */
static char *stem_of(ab_ctx *ctx, const char *path) {
  const char *b = strrchr(path, '/');
  const char *dot;
  size_t n;
  char *s;
  b = b ? b + 1 : path;
  dot = strrchr(b, '.');
  n = dot && dot != b ? (size_t)(dot - b) : strlen(b);
  s = ab_malloc(ctx, n + 1);
  if (!s) return NULL;
  memcpy(s, b, n);
  s[n] = '\0';
  return s;
}

int ab_cli_convert(ab_ctx *ctx, ab_cli_args *a, const ab_cli_common *c) {
  ab_status st = AB_OK;
  ab_input_model *m = NULL;
  const char *path, *dir = NULL;
  char *stem = NULL;
  char yaml[4096], csv[4096];
  int has_o;

  has_o = ab_cli_opt_str(a, "o", &dir);
  path = ab_cli_positional(a, 0);
  AB_CHECK(!has_o || dir, AB_E_USAGE, "convert: -o needs a directory");
  if (!has_o) dir = c->out_dir;
  AB_CHECK(path != NULL, AB_E_USAGE, "convert: missing FILE.bmi (usage: aeroblade convert FILE.bmi -o DIR)");
  AB_CHECK(dir != NULL, AB_E_USAGE, "convert: -o DIR is required (the directory for the YAML and CSV files)");
  if (ab_cli_unused(ctx, a)) {
    st = AB_E_USAGE;
    goto cleanup;
  }
  AB_TRY(ab_input_model_read(ctx, path, &m));
  stem = stem_of(ctx, path);
  if (!stem) {
    st = AB_E_NOMEM;
    goto cleanup;
  }
  AB_TRY(ab_cli_mkdir_p(ctx, "convert", dir));
  AB_TRY(ab_input_model_write(ctx, m, dir, stem));
  snprintf(yaml, sizeof yaml, "%s/%s.yaml", dir, stem);
  snprintf(csv, sizeof csv, "%s/%s_sections.csv", dir, stem);
  ab_cli_wrote(c, yaml);
  ab_cli_wrote(c, csv);
  if (c->json) {
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddStringToObject(o, "command", "convert") || !cJSON_AddStringToObject(o, "model", path) ||
        !cJSON_AddStringToObject(o, "source_format", m->format ? m->format : "") ||
        !cJSON_AddStringToObject(o, "yaml", yaml) || !cJSON_AddStringToObject(o, "sections", csv) ||
        !cJSON_AddNumberToObject(o, "stations", m->sections.n) ||
        !cJSON_AddNumberToObject(o, "nodes", m->n_nodes > 0 ? m->n_nodes : m->n_elements + 1) ||
        !cJSON_AddNumberToObject(o, "point_masses", m->n_point_masses)) {
      cJSON_Delete(o);
      st = AB_ERR(ctx, AB_E_NOMEM, "convert: out of memory building the JSON output");
      goto cleanup;
    }
    ab_cli_json_print(c, path, o);
  } else {
    printf("model     %s (%s)\n", path, m->format ? m->format : "?");
    printf("stations  %d, nodes %d, point masses %d\n", m->sections.n, m->n_nodes > 0 ? m->n_nodes : m->n_elements + 1,
           m->n_point_masses);
    printf("wrote     %s\nwrote     %s\n", yaml, csv);
  }
cleanup:
  ab_input_model_destroy(&m);
  ab_free(stem);
  return st == AB_OK ? 0 : ab_status_exit_code(st);
}
