/* aeroblade CLI internals: one source file per subcommand (cmd_<name>.c), dispatched from main.c.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A command function receives the arguments after the subcommand name and the parsed common
 * options, prints its human table (or one JSON object with --json, docs/cli.md) on stdout, and
 * returns the process exit code (0 ok, 1 bad input/usage, 2 numerical failure, 3 internal).
 * Errors recorded in ctx are printed by main() as "file:line:col: error: ..." on stderr.
 */
#ifndef AB_CLI_H
#define AB_CLI_H

#include <stdio.h>

#include "core/ab_core.h"

typedef struct ab_cli_common {
  int json;             /* --json */
  int quiet;            /* --quiet */
  const char *out_dir;  /* --out DIR (NULL = current directory) */
  const char *dump_dir; /* --dump-matrices DIR */
  int progress;         /* progress on stderr allowed (stderr is a terminal and not --quiet) */
  int argc;             /* the command's arguments as given (after the command name), for the JSON's provenance */
  char *const *argv;
} ab_cli_common;

/* Option access over argv (after the subcommand): options may appear anywhere; positional
 * arguments are those not starting with "--" (and not consumed as an option value). */
typedef struct ab_cli_args {
  int argc;
  char **argv;
  unsigned char *used; /* argc flags: consumed by an option lookup */
} ab_cli_args;

/* Returns 1 and sets *val when --name VALUE (or --name=VALUE) is present. */
int ab_cli_opt_str(ab_cli_args *a, const char *name, const char **val);
/* Returns 1 when the flag --name is present. */
int ab_cli_flag(ab_cli_args *a, const char *name);
/* Numeric options: 0 absent, 1 present and valid, -1 present but invalid (error recorded in ctx). */
int ab_cli_opt_double(ab_ctx *ctx, ab_cli_args *a, const char *name, double *val);
int ab_cli_opt_int(ab_ctx *ctx, ab_cli_args *a, const char *name, int *val);
/* Numeric option with one or several values: X, a range FROM:TO:N (N evenly spaced values, both ends included,
 * FROM < TO) or a list X1,X2,... (at most AB_CLI_MAX_VALUES values). 0 absent, 1 present and valid (*v malloc'ed with
 * *n values, the caller frees it; *multi = 1 for a range or a list, 0 for a single X), -1 invalid (error recorded). */
#define AB_CLI_MAX_VALUES 100000
int ab_cli_opt_values(ab_ctx *ctx, ab_cli_args *a, const char *name, double **v, int *n, int *multi);
/* The same on the text s of option --name (NULL: "needs a value"): 0, or -1 with the error recorded. */
int ab_cli_parse_values(ab_ctx *ctx, const char *name, const char *s, double **v, int *n, int *multi);
/* i-th positional argument (0-based), NULL if absent. */
const char *ab_cli_positional(ab_cli_args *a, int i);
/* After all lookups: record an error for every argument not consumed (unknown option). Returns 0 if none. */
int ab_cli_unused(ab_ctx *ctx, ab_cli_args *a);
/* mkdir -p: create dir and any missing parents (an existing directory is fine). AB_E_IO with
 * "<what>: cannot create directory DIR: <reason>" when a part exists as a file or cannot be made. */
ab_status ab_cli_mkdir_p(ab_ctx *ctx, const char *what, const char *dir);
/* Announce a file just written: "wrote PATH" on stderr, unless --quiet (every command, every file). */
void ab_cli_wrote(const ab_cli_common *c, const char *path);
/* Join --out DIR and a file name into buf. */
const char *ab_cli_out_path(const ab_cli_common *c, const char *name, char *buf, size_t n);

/* Print a cJSON object to stdout (and free it), with the run's provenance added: "version" (program version),
 * "model_sha256" (SHA-256 of the bytes of the input file, the command's MODEL / FILE; null if it cannot be read) and
 * "arguments" (the command's arguments as given: every option that shaped the result). Declared with void* to keep
 * cJSON out of this header. */
void ab_cli_json_print(const ab_cli_common *c, const char *input, void *cjson_object);
/* SHA-256 of a file's bytes as 64 hex digits (coupling's ab_coupling_sha256_hex); 0 when it cannot be read. */
int ab_cli_file_sha256(const char *path, char hex[65]);

/* The program: argv[1] the command (cli/main.c), called by main() (cli/program.c) and the start-up benchmark. */
int ab_cli_main(int argc, char **argv);

/* Subcommands. */
typedef int (*ab_cli_command_fn)(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_modes(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_check(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_polar(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_inflow(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_convert(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_fan(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_hstudy(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_simulate(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_trim(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_export(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_stability(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
int ab_cli_linearize(ab_ctx *ctx, ab_cli_args *args, const ab_cli_common *common);
/* The operating point of `linearize` and `export --linear` from the options --ct X | --collective DEG and --mu X
 * (consumed from args; the model's trim or operating block otherwise): the rotor at its trimmed (or fixed-collective)
 * periodic state, *tr its controls and averages, *trimmed 1 when trimmed (*ct its target). `cmd` names the command in
 * messages. */
struct ab_coupling_blade;
struct ab_coupling_trim_result;
struct ab_coupling_derivs;
struct ab_coupling_lti;
struct ab_coupling_rotor;
/* At the rotor's periodic operating point: the derivatives into *dv and the linear model with its steady-state gain
 * matched to them (the model of `linearize -o` and `export --linear`). */
ab_status ab_cli_linear_model(ab_ctx *ctx, struct ab_coupling_rotor *rot, struct ab_coupling_derivs *dv,
                              struct ab_coupling_lti **lti);
struct ab_coupling_rotor;
struct ab_input_model;
ab_status ab_cli_operating_point(ab_ctx *ctx, ab_cli_args *args, const char *cmd, const struct ab_input_model *model,
                                 const struct ab_coupling_blade *bl, struct ab_coupling_rotor **rot,
                                 struct ab_coupling_trim_result *tr, int *trimmed, double *ct, double *mu);
int ab_cli_sweep_command(ab_ctx *ctx, ab_cli_args *args,
                         const ab_cli_common *common); /* `sweep` (ab_cli_sweep is fan/hstudy's MAC sweep) */

#endif
