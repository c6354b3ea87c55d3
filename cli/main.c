/* aeroblade command-line program: dispatch, common options, error printing, exit codes. ab_cli_main is the program's
 * main() (cli/program.c).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 *   aeroblade <command> MODEL [options]      (docs/cli.md)
 * Exit status: 0 success; 1 bad input or usage; 2 numerical failure; 3 internal error. */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "export/ab_runtime.h"

typedef struct command {
  const char *name;
  ab_cli_command_fn fn;
  const char *usage;
  const char *summary;
  int no_files; /* writes no files: --out DIR is not created for it */
} command;

static const command commands[] = {
    {"modes", ab_cli_modes,
     "aeroblade modes MODEL [--rpm X | --omega X] [--modes N] [--element timoshenko|flt] [--elements N] [--H X]\n"
     "                      [--coriolis] [--shapes FILE.csv] [--plot FILE.png|.svg|.pdf] [--dump-matrices DIR]\n"
     "                      [--method arpack|dense] [--json]\n"
     "  --shapes: CSV of the shapes at the nodes; complex (gyroscopic/damped) modes add imaginary parts as *_im "
     "columns\n"
     "  --plot: flap w, lag v and torsion phi against radius, each curve scaled to peak magnitude 1, the legend\n"
     "  giving label and frequency (and the energy share of a secondary component)",
     "rotating natural frequencies and mode shapes", 0},
    {"fan", ab_cli_fan,
     "aeroblade fan MODEL --rpm FROM:TO:N [--modes N] [--element timoshenko|flt] [--elements N] [--H X]\n"
     "                    [--plot FILE.png|.svg|.pdf] [--per-rev] [--json]\n"
     "  --per-rev: frequencies as omega / rotor speed, in the table and on the plot's axis",
     "fan (Campbell) diagram: frequencies over a rotor-speed sweep, MAC-tracked branches, per-rev crossings", 0},
    {"hstudy", ab_cli_hstudy,
     "aeroblade hstudy MODEL --H 0.5,0.75,1,1.5,2|FROM:TO:N [--rpm X] [--modes N] [--H-flap X] [--H-lag X]\n"
     "                       [--H-torsion X] [--H-axial X] [--mass-factor X] [--response [--revs N]] [--plot FILE]\n"
     "                       [--json]",
     "stiffness-factor study: frequencies versus H (H scales structural stiffness only)", 0},
    {"simulate", ab_cli_simulate,
     "aeroblade simulate MODEL [--revs N] [--dpsi DEG] [--collective DEG] [--mu X | --airspeed V [--alpha-disk DEG]]\n"
     "                         [--rpm X] [--modes N] [--history FILE.csv] [--plot FILE.png|.svg|.pdf]\n"
     "                         [--integrator etd|etdrk4|rk4|abm4|auto] [--json]\n"
     "  --airspeed: m/s, at --alpha-disk deg (flow up through the disk positive); held when the rotor speed is free\n"
     "  --rpm: the rotor speed to start from (rotor.speed_dof free or governed: also the governor's set speed)",
     "time simulation of the modal-reduced aeroelastic rotor (history CSV, real-time factor)", 0},
    {"trim", ab_cli_trim,
     "aeroblade trim MODEL --ct X [--mu X] [--modes N] [--integrator etd|etdrk4|rk4|abm4|auto] [--json]\n"
     "aeroblade trim MODEL --autorotation --collective DEG (--airspeed V [--alpha-disk DEG] | --descent V) [--json]\n"
     "  --ct: thrust coefficient CT = T / (rho pi R^2 (Omega R)^2), 0 < X <= 0.1 (real rotors: 0.002-0.02)\n"
     "  --autorotation: the rotor speed of zero shaft torque (disk angle positive: flow up through the disk)",
     "trim the aeroelastic rotor: hover collective, or wind-tunnel trim (zero 1/rev flapping) in forward flight", 1},
    {"stability", ab_cli_stability,
     "aeroblade stability MODEL [--ct X | --collective DEG] [--mu X] [--rpm X | --rpm FROM:TO:N] [--modes N]\n"
     "                          [--ground-height X] [--method auto|eigen|floquet] [--plot FILE.png|.svg|.pdf]\n"
     "                          [--plot-modes N|all (default 10: the least-damped modes drawn)]\n"
     "                          [--json]\n"
     "  linearised about the periodic state (trimmed to --ct, or at --collective); hover: multiblade eigenvalues,\n"
     "  forward flight: Floquet exponents; real part [1/s] > 0 is unstable",
     "aeroelastic stability: modal damping and frequency of the linearised rotor (one speed or a sweep)", 0},
    {"linearize", ab_cli_linearize,
     "aeroblade linearize MODEL [--ct X | --collective DEG] [--mu X] [--modes N] [-o FILE.mat|.json] [--json]\n"
     "  the derivatives of the hub forces X, Y, Z, moments L, M, N (fixed hub frame) and shaft torque Q by the hub's\n"
     "  velocity u, v, w, rate p, q, r, the controls theta_0, theta_1c, theta_1s and the rotor speed, about the\n"
     "  trimmed (or fixed-collective) periodic state, blade and inflow states re-equilibrated; -o writes the\n"
     "  aeroelastic linear model A, B, C, D (multiblade coordinates, named states, inputs and outputs)",
     "rotor derivatives and the aeroelastic linear model for a flight model", 1},
    {"sweep", ab_cli_sweep_command,
     "aeroblade sweep STUDY.yaml [-o FILE.csv] [--resume] [--json]\n"
     "  STUDY.yaml: model, analysis (modes|trim|stability|simulate), options, and a grid, cases or monte_carlo\n"
     "  (docs/cli.md \"sweep\"); one CSV row per point in the study's order, with a status column.\n"
     "  Under mpirun / srun the points are shared among the ranks (the file is the same). --resume completes\n"
     "  the FILE.csv.partial an interrupted run left.",
     "parameter study: one analysis over a grid, a list of cases or Monte Carlo samples (MPI-parallel)", 0},
    {"check", ab_cli_check, "aeroblade check MODEL [--rpm X | --omega X] [--json]",
     "validate a model and summarise it (mass, moments, Lock number, solidity, root centrifugal force)", 0},
    {"polar", ab_cli_polar,
     "aeroblade polar FILE.c81 --alpha DEG --mach M [--plot FILE.png|.svg|.pdf] [--json]\n"
     "  --alpha and --mach each take one value, a range FROM:TO:N (N values, both ends included) or a list\n"
     "  X1,X2,...; a range or list gives a table of points (Mach outer, alpha inner). --plot draws CL, CD, CM\n"
     "  against alpha, a curve per Mach (against Mach when one alpha is given).",
     "look up CL, CD, CM in a C81 airfoil table (one point, or over alpha and Mach ranges)", 0},
    {"inflow", ab_cli_inflow, "aeroblade inflow MODEL --ct X [--mu X] [--cmx X --cmy X] [--alpha-disk DEG] [--json]",
     "steady inflow of the model's inflow model under given loads", 1},
    {"convert", ab_cli_convert, "aeroblade convert FILE.bmi -o DIR",
     "write the aeroblade model (YAML + CSV) of a BModes input", 0},
    {"export", ab_cli_export,
     "aeroblade export MODEL --format mat|json -o FILE [--modes N] [--structure-only] [--json]\n"
     "                [--linear [--ct X | --collective DEG] [--mu X]]\n"
     "aeroblade export MODEL --format elastodyn -o FILE.dat [--rpm X] [--json]\n"
     "  --structure-only: no aero block needed (no airfoils, chord 0, meta inflow \"none\"; not loadable by the\n"
     "  runtime). elastodyn: OpenFAST ElastoDyn blade file, distributed properties and the x^2..x^6 polynomials\n"
     "  of flap 1, flap 2, edge 1 fitted to the cantilevered modes at --rpm (default 0, non-rotating).\n"
     "  --linear: the aeroelastic linear model of `linearize` added (lti_A .. lti_D, named)",
     "export the reduced blade for a flight model (MAT v5 or JSON) or an ElastoDyn blade file", 0},
};
#define N_COMMANDS ((int)(sizeof commands / sizeof commands[0]))

static void usage(FILE *f) {
  fprintf(f,
          "aeroblade %s - finite-element aeroelastic rotor-blade solver\n\n"
          "usage: aeroblade <command> MODEL [options]\n\ncommands:\n",
          AB_VERSION_STRING);
  for (int i = 0; i < N_COMMANDS; i++) fprintf(f, "  %-9s %s\n", commands[i].name, commands[i].summary);
  fprintf(f,
          "\ncommon options:\n"
          "  --json              one JSON object on stdout (schemas: docs/cli.md)\n"
          "  --out DIR           directory for output files (CSV, plots, exports); created if missing\n"
          "  --dump-matrices DIR write the constrained global matrices (Matrix Market) and their DOF map dofs.csv\n"
          "  --quiet             no progress and no \"wrote FILE\" lines on stderr\n"
          "  --help              this text, or a command's options: aeroblade <command> --help\n"
          "  --version           print the version\n\n"
          "MODEL is an aeroblade YAML model (docs/input-format.md) or an NREL BModes .bmi file.\n"
          "Exit status: 0 ok, 1 bad input or usage, 2 numerical failure, 3 internal error.\n");
}

/* ---- option helpers (cli.h) --------------------------------------------------------------------- */

void ab_cli_wrote(const ab_cli_common *c, const char *path) {
  if (!c->quiet) fprintf(stderr, "wrote %s\n", path);
}

/* "--name", "--name=value", or for one-letter names "-n". */
static int match(const char *arg, const char *name, const char **eqval) {
  size_t n = strlen(name);
  if (n == 1 && arg[0] == '-' && arg[1] == name[0] && arg[2] == '\0') {
    *eqval = NULL;
    return 1;
  }
  if (arg[0] != '-' || arg[1] != '-') return 0;
  if (strncmp(arg + 2, name, n) != 0) return 0;
  if (arg[2 + n] == '\0') {
    *eqval = NULL;
    return 1;
  }
  if (arg[2 + n] == '=') {
    *eqval = arg + 3 + n;
    return 1;
  }
  return 0;
}

int ab_cli_opt_str(ab_cli_args *a, const char *name, const char **val) {
  for (int i = 0; i < a->argc; i++) {
    const char *eq;
    if (a->used[i]) continue; /* consumed already (an option, its value, or a positional) */
    if (!match(a->argv[i], name, &eq)) continue;
    a->used[i] = 1;
    if (eq) {
      *val = eq;
      return 1;
    }
    if (i + 1 < a->argc) {
      a->used[i + 1] = 2;
      *val = a->argv[i + 1];
      return 1;
    }
    *val = NULL;
    return 1;
  }
  return 0;
}

int ab_cli_flag(ab_cli_args *a, const char *name) {
  for (int i = 0; i < a->argc; i++) {
    const char *eq;
    if (a->used[i]) continue;
    if (match(a->argv[i], name, &eq) && !eq) {
      a->used[i] = 1;
      return 1;
    }
  }
  return 0;
}

/* A finite number at s ending at the end or at one of the characters of `stops`: 1 with *v and *next (the stop). */
static int finite_number(const char *s, const char *stops, double *v, const char **next) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s || errno == ERANGE || !isfinite(*v) || (*end != '\0' && !strchr(stops, *end))) return 0;
  *next = end;
  return 1;
}

int ab_cli_opt_double(ab_ctx *ctx, ab_cli_args *a, const char *name, double *val) {
  const char *s = NULL, *end;
  double v;
  if (!ab_cli_opt_str(a, name, &s)) return 0;
  if (!s) {
    AB_ERR(ctx, AB_E_USAGE, "--%s needs a value", name);
    return -1;
  }
  if (!finite_number(s, "", &v, &end)) {
    AB_ERR(ctx, AB_E_USAGE, "--%s expects a number, got \"%s\"", name, s);
    return -1;
  }
  *val = v;
  return 1;
}

/* FROM:TO:N into v[N] (ends included); 0, or -1 with the error recorded. */
static int range_values(ab_ctx *ctx, const char *name, const char *s, double **v, int *n) {
  double from, to, k;
  const char *p;
  if (!finite_number(s, ":", &from, &p) || *p != ':' || !finite_number(p + 1, ":", &to, &p) || *p != ':' ||
      !finite_number(p + 1, "", &k, &p)) {
    AB_ERR(ctx, AB_E_USAGE, "--%s expects FROM:TO:N (e.g. 0:10:11), got \"%s\"", name, s);
    return -1;
  }
  if (!(to > from) || k != floor(k) || k < 2 || k > AB_CLI_MAX_VALUES) {
    AB_ERR(ctx, AB_E_USAGE, "--%s %s: need FROM < TO and a whole N with 2 <= N <= %d", name, s, AB_CLI_MAX_VALUES);
    return -1;
  }
  *n = (int)k;
  *v = malloc((size_t)*n * sizeof **v);
  if (!*v) {
    AB_ERR(ctx, AB_E_NOMEM, "--%s: out of memory for %d values", name, *n);
    return -1;
  }
  for (int i = 0; i < *n; i++) (*v)[i] = from + (to - from) * i / (*n - 1);
  (*v)[*n - 1] = to; /* exactly: 0:0.9:19 would otherwise end at 0.8999999999999999 */
  return 0;
}

/* X or X1,X2,... into v[n]; 0, or -1 with the error recorded. */
static int list_values(ab_ctx *ctx, const char *name, const char *s, double **v, int *n) {
  int k = 1;
  const char *p = s;
  for (const char *q = s; *q; q++) k += *q == ',';
  if (k > AB_CLI_MAX_VALUES) {
    AB_ERR(ctx, AB_E_USAGE, "--%s: at most %d values, got %d", name, AB_CLI_MAX_VALUES, k);
    return -1;
  }
  *v = malloc((size_t)k * sizeof **v);
  if (!*v) {
    AB_ERR(ctx, AB_E_NOMEM, "--%s: out of memory for %d values", name, k);
    return -1;
  }
  for (*n = 0; *n < k; p++) {
    if (!finite_number(p, ",", &(*v)[(*n)++], &p)) {
      if (k == 1)
        AB_ERR(ctx, AB_E_USAGE, "--%s expects a number, got \"%s\"", name, s);
      else
        AB_ERR(ctx, AB_E_USAGE, "--%s expects a comma-separated list of numbers, got \"%s\"", name, s);
      free(*v);
      *v = NULL;
      return -1;
    }
  }
  return 0;
}

int ab_cli_parse_values(ab_ctx *ctx, const char *name, const char *s, double **v, int *n, int *multi) {
  *v = NULL;
  *n = 0;
  *multi = 0;
  if (!s) {
    AB_ERR(ctx, AB_E_USAGE, "--%s needs a value", name);
    return -1;
  }
  *multi = strchr(s, ':') || strchr(s, ',');
  return (strchr(s, ':') ? range_values : list_values)(ctx, name, s, v, n);
}

int ab_cli_opt_values(ab_ctx *ctx, ab_cli_args *a, const char *name, double **v, int *n, int *multi) {
  const char *s = NULL;
  *v = NULL;
  *n = 0;
  *multi = 0;
  if (!ab_cli_opt_str(a, name, &s)) return 0;
  return ab_cli_parse_values(ctx, name, s, v, n, multi) ? -1 : 1;
}

int ab_cli_opt_int(ab_ctx *ctx, ab_cli_args *a, const char *name, int *val) {
  const char *s = NULL;
  char *end;
  long v;
  if (!ab_cli_opt_str(a, name, &s)) return 0;
  if (!s) {
    AB_ERR(ctx, AB_E_USAGE, "--%s needs a value", name);
    return -1;
  }
  errno = 0;
  v = strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno == ERANGE || v < INT_MIN || v > INT_MAX) {
    AB_ERR(ctx, AB_E_USAGE, "--%s expects a whole number, got \"%s\"", name, s);
    return -1;
  }
  *val = (int)v;
  return 1;
}

const char *ab_cli_positional(ab_cli_args *a, int i) {
  int k = 0;
  for (int j = 0; j < a->argc; j++) {
    if (a->used[j]) continue;
    if (a->argv[j][0] == '-' && a->argv[j][1] != '\0') continue;
    if (k++ == i) {
      a->used[j] = 3;
      return a->argv[j];
    }
  }
  return NULL;
}

int ab_cli_unused(ab_ctx *ctx, ab_cli_args *a) {
  int bad = 0;
  for (int i = 0; i < a->argc; i++) {
    if (a->used[i]) continue;
    if (a->argv[i][0] == '-' && a->argv[i][1] != '\0')
      AB_ERR(ctx, AB_E_USAGE, "unknown option %s (see --help)", a->argv[i]);
    else
      AB_ERR(ctx, AB_E_USAGE, "unexpected argument \"%s\" (see --help)", a->argv[i]);
    bad++;
  }
  return bad;
}

const char *ab_cli_out_path(const ab_cli_common *c, const char *name, char *buf, size_t n) {
  if (c->out_dir && name[0] != '/')
    snprintf(buf, n, "%s/%s", c->out_dir, name);
  else
    snprintf(buf, n, "%s", name);
  return buf;
}

ab_status ab_cli_mkdir_p(ab_ctx *ctx, const char *what, const char *dir) {
  struct stat sb;
  char *p;
  int err = 0;
  if (!dir[0]) return AB_ERR(ctx, AB_E_USAGE, "%s: empty directory name", what);
  if (!(p = ab_strdup(ctx, dir))) return AB_E_NOMEM; /* recorded by ab_malloc */
  /* each parent in turn, then the directory itself */
  for (char *q = p + 1;; q++) {
    char keep = *q;
    if (keep != '/' && keep != '\0') continue;
    if (q[-1] != '/') { /* not a doubled or trailing slash */
      *q = '\0';
      if (mkdir(p, 0777) != 0 && errno != EEXIST) err = errno;
      *q = keep;
    }
    if (err || !keep) break;
  }
  ab_free(p);
  if (!err && stat(dir, &sb) != 0) err = errno;
  if (!err && !S_ISDIR(sb.st_mode)) err = ENOTDIR;
  if (err) return AB_ERR(ctx, AB_E_IO, "%s: cannot create directory %s: %s", what, dir, strerror(err));
  return AB_OK;
}

int ab_cli_file_sha256(const char *path, char hex[65]) {
  FILE *f = path ? fopen(path, "rb") : NULL;
  unsigned char *buf = NULL;
  size_t n = 0, cap = 0, got;
  int ok = 0;
  if (!f) return 0;
  do {
    if (n == cap) {
      unsigned char *nb = realloc(buf, cap = cap ? 2 * cap : 65536);
      if (!nb) goto done;
      buf = nb;
    }
    got = fread(buf + n, 1, cap - n, f);
    n += got;
  } while (got > 0);
  if (ferror(f)) goto done;
  ab_coupling_sha256_hex(buf, n, hex);
  ok = 1;
done:
  free(buf);
  fclose(f);
  return ok;
}

void ab_cli_json_print(const ab_cli_common *c, const char *input, void *obj) {
  char hex[65], *s;
  cJSON *o = obj, *args = cJSON_CreateArray();
  cJSON_AddStringToObject(o, "version", AB_VERSION_STRING);
  if (ab_cli_file_sha256(input, hex))
    cJSON_AddStringToObject(o, "model_sha256", hex);
  else
    cJSON_AddNullToObject(o, "model_sha256");
  for (int i = 0; i < c->argc; i++) cJSON_AddItemToArray(args, cJSON_CreateString(c->argv[i]));
  cJSON_AddItemToObject(o, "arguments", args);
  s = cJSON_Print(o);
  if (s) {
    fputs(s, stdout);
    fputc('\n', stdout);
    cJSON_free(s);
  }
  cJSON_Delete((cJSON *)obj);
}

/* ---- main ---------------------------------------------------------------------------------------- */

static void print_errors(const ab_ctx *ctx) {
  char buf[1024];
  for (int i = 0; i < ab_ctx_warning_count(ctx); i++) {
    ab_err_format(ab_ctx_warning_get(ctx, i), buf, sizeof buf);
    fprintf(stderr, "%s\n", buf);
  }
  for (int i = 0; i < ab_ctx_error_count(ctx); i++) {
    ab_err_format(ab_ctx_error_get(ctx, i), buf, sizeof buf);
    fprintf(stderr, "%s\n", buf);
  }
  if (ab_ctx_error_dropped(ctx) > 0)
    fprintf(stderr, "aeroblade: %d more errors not shown\n", ab_ctx_error_dropped(ctx));
}

/* OpenBLAS starts a thread per core and spins them on every BLAS call; on a blade problem's small dense blocks
 * (projected eigenproblems of the sweeps, ARPACK's vector work) that costs more than it gives: `fan` over 400 speeds
 * took 0.30 s wall / 0.31 s CPU with the default threads against 0.10 s / 0.10 s with one (BO-105, 2 cores).
 * One thread unless the user chose (OPENBLAS_NUM_THREADS / OMP_NUM_THREADS); the weak reference keeps any other
 * BLAS working. */
extern void openblas_set_num_threads(int n) __attribute__((weak));
static void blas_threads(void) {
  if (openblas_set_num_threads && !getenv("OPENBLAS_NUM_THREADS") && !getenv("OMP_NUM_THREADS"))
    openblas_set_num_threads(1);
}

int ab_cli_main(int argc, char **argv) {
  ab_ctx *ctx = NULL;
  ab_cli_common common = {0};
  ab_cli_args args = {0};
  const command *cmd = NULL;
  int rc;

  if (argc < 2) {
    usage(stderr);
    return 1;
  }
  blas_threads();
  if (strcmp(argv[1], "--version") == 0) {
    printf("aeroblade %s\n", AB_VERSION_STRING);
    return 0;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return 0;
  }
  for (int i = 0; i < N_COMMANDS; i++)
    if (strcmp(argv[1], commands[i].name) == 0) cmd = &commands[i];
  if (!cmd) {
    fprintf(stderr, "aeroblade: error: unknown command \"%s\" (commands:", argv[1]);
    for (int i = 0; i < N_COMMANDS; i++) fprintf(stderr, " %s", commands[i].name);
    fprintf(stderr, ")\n");
    return 1;
  }
  if (ab_ctx_create(&ctx) != AB_OK) {
    fprintf(stderr, "aeroblade: error: out of memory\n");
    return 3;
  }
  args.argc = argc - 2;
  args.argv = argv + 2;
  args.used = calloc((size_t)args.argc + 1, 1);
  common.argc = args.argc;
  common.argv = args.argv;
  if (!args.used) {
    fprintf(stderr, "aeroblade: error: out of memory\n");
    ab_ctx_destroy(&ctx);
    return 3;
  }
  if (ab_cli_flag(&args, "help")) {
    printf("usage: %s\n\n%s\n", cmd->usage, cmd->summary);
    printf("common: --json  --out DIR  --dump-matrices DIR  --quiet  --help  --version\n");
    free(args.used);
    ab_ctx_destroy(&ctx);
    return 0;
  }
  common.json = ab_cli_flag(&args, "json");
  common.quiet = ab_cli_flag(&args, "quiet");
  if (ab_cli_opt_str(&args, "out", &common.out_dir) && !common.out_dir)
    AB_ERR(ctx, AB_E_USAGE, "--out needs a directory");
  if (ab_cli_opt_str(&args, "dump-matrices", &common.dump_dir) && !common.dump_dir)
    AB_ERR(ctx, AB_E_USAGE, "--dump-matrices needs a directory");
  common.progress = !common.quiet && isatty(fileno(stderr));

  /* --out DIR: created (with its parents) for the commands that write files into it */
  if (ab_ctx_error_count(ctx) == 0 && common.out_dir && !cmd->no_files)
    (void)ab_cli_mkdir_p(ctx, "--out", common.out_dir);
  if (ab_ctx_error_count(ctx) == 0)
    rc = cmd->fn(ctx, &args, &common);
  else
    rc = 1;
  if (ab_ctx_error_count(ctx) > 0) {
    print_errors(ctx);
    if (rc == 0) rc = ab_status_exit_code(ab_ctx_status(ctx));
    if (rc == 0) rc = 3;
  } else if (ab_ctx_warning_count(ctx) > 0) {
    print_errors(ctx);
  }
  fflush(stdout);
  free(args.used);
  ab_ctx_destroy(&ctx);
  return rc;
}
