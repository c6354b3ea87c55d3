/* aeroblade CLI plots, drawn by gnuplot (a real plotting program, not hand-written graphics).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The data travel inline as gnuplot datablocks in one script piped to gnuplot; the picture is written
 * to a temporary name and renamed onto the target only when gnuplot succeeded (never a half-written
 * file). Terminal by extension: .png (pngcairo), .svg, .pdf (pdfcairo). */
#define _POSIX_C_SOURCE 200809L
#include "cli/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#ifndef AB_GNUPLOT_PATH
#define AB_GNUPLOT_PATH "gnuplot"
#endif

static const char *ext_of(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot ? dot + 1 : "";
}

static void quoted(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

/* A picture is complete when its format's trailer is there: PNG's IEND chunk, SVG's closing tag, PDF's %%EOF.
 * gnuplot does not always notice a failed write (disk full), so the file is checked before it is renamed. */
static int picture_complete(const char *path, const char *ext) {
  char tail[256];
  size_t n;
  long size;
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) <= 0) {
    fclose(f);
    return 0;
  }
  fseek(f, size > (long)sizeof tail ? size - (long)sizeof tail : 0, SEEK_SET);
  n = fread(tail, 1, sizeof tail, f);
  fclose(f);
  for (size_t i = 0; i + 4 <= n; i++) {
    if (strcmp(ext, "png") == 0 && memcmp(tail + i, "IEND", 4) == 0) return 1;
    if (strcmp(ext, "svg") == 0 && i + 6 <= n && memcmp(tail + i, "</svg>", 6) == 0) return 1;
    if (strcmp(ext, "pdf") == 0 && i + 5 <= n && memcmp(tail + i, "%%EOF", 5) == 0) return 1;
  }
  return 0;
}

static void emit_panel(FILE *g, const ab_plot *p, int panel) {
  fprintf(g, "set title ");
  quoted(g, p->title);
  fprintf(g, " noenhanced\nset xlabel ");
  quoted(g, p->xlabel);
  fprintf(g, "\nset ylabel ");
  quoted(g, p->ylabel);
  fprintf(g, "\n");
  if (p->xmin < p->xmax)
    fprintf(g, "set xrange [%.17g:%.17g]\n", p->xmin, p->xmax);
  else
    fprintf(g, "set autoscale x\n");
  if (p->ymin < p->ymax)
    fprintf(g, "set yrange [%.17g:%.17g]\n", p->ymin, p->ymax);
  else
    fprintf(g, "set autoscale y\n");
  fprintf(g, "unset label\nunset arrow\n");
  if (p->extra) fprintf(g, "%s\n", p->extra);
  for (int s = 0; s < p->n_series; s++) {
    const ab_plot_series *se = &p->series[s];
    fprintf(g, "$p%dd%d << EOD\n", panel, s);
    for (int i = 0; i < se->n; i++) {
      if (isfinite(se->x[i]) && isfinite(se->y[i]))
        fprintf(g, "%.17g %.17g\n", se->x[i], se->y[i]); /* as the ranges: an end point stays inside */
      else
        fprintf(g, "\n"); /* a gap in the line */
    }
    fprintf(g, "EOD\n");
  }
  if (p->n_series == 0) { /* an empty panel keeps its axes and says so */
    fprintf(g, "set label 'nothing to show' at graph 0.5, graph 0.5 center\nplot NaN notitle\n");
    return;
  }
  fprintf(g, "plot ");
  for (int s = 0; s < p->n_series; s++) {
    const ab_plot_series *se = &p->series[s];
    const char *with;
    switch (se->style) {
      case AB_PLOT_POINTS:
        with = "points pt 7 ps 0.8";
        break;
      case AB_PLOT_LINESPOINTS:
        with = "linespoints pt 7 ps 0.6 lw 2";
        break;
      case AB_PLOT_DASHED:
        with = "lines dt 2 lw 1 lc rgb '#808080'";
        break;
      default:
        with = "lines lw 2";
        break;
    }
    fprintf(g, "%s$p%dd%d using 1:2 with %s ", s ? ", " : "", panel, s, with);
    if (se->dash > 0 && se->style != AB_PLOT_DASHED) fprintf(g, "dt %d ", se->dash);
    if (se->color > 0 && se->style != AB_PLOT_DASHED) fprintf(g, "lc %d ", se->color);
    if (se->title && se->title[0]) {
      fprintf(g, "title ");
      quoted(g, se->title);
    } else {
      fprintf(g, "notitle");
    }
  }
  fprintf(g, "\n");
}

/* The whole gnuplot script of a picture written to out. */
static void emit_script(FILE *g, const char *term, const char *out, const char *title, int n_panels,
                        const ab_plot *panels) {
  fprintf(g, "set terminal %s\nset output ", term);
  quoted(g, out);
  fprintf(g, "\nset encoding utf8\nset grid lc rgb '#d0d0d0'\nset key outside right top box opaque\n");
  /* gnuplot's fifth line colour is a yellow (#f0e442) hard to see on white: a dark brown in its place */
  fprintf(g, "set linetype 5 lc rgb '#8c510a'\n");
  if (n_panels > 1) {
    fprintf(g, "set multiplot layout %d,1 title ", n_panels);
    quoted(g, title ? title : "");
    fprintf(g, " noenhanced\n");
  }
  for (int k = 0; k < n_panels; k++) emit_panel(g, &panels[k], k);
  if (n_panels > 1) fprintf(g, "unset multiplot\n");
  fprintf(g, "set output\n");
}

ab_status ab_cli_plot_panels(ab_ctx *ctx, const char *path, const char *title, int n_panels, const ab_plot *panels) {
  ab_status st = AB_OK;
  char tmp[4200], errf[4300], cmd[4500], msg[512] = "";
  const char *ext = ext_of(path);
  char term[256];
  FILE *g = NULL;
  int rc, h = n_panels > 1 ? 420 * n_panels : 760;
  struct stat sb;

  if (strcmp(ext, "png") == 0)
    snprintf(term, sizeof term, "pngcairo size 1100,%d enhanced font 'DejaVu Sans,11'", h);
  else if (strcmp(ext, "svg") == 0)
    snprintf(term, sizeof term, "svg size 1100,%d enhanced font 'DejaVu Sans,11' background rgb 'white'", h);
  else if (strcmp(ext, "pdf") == 0)
    snprintf(term, sizeof term, "pdfcairo size 11in,%.2fin enhanced font 'DejaVu Sans,11'", h / 100.0);
  else
    return AB_ERR(ctx, AB_E_USAGE, "plot file %s: expected a .png, .svg or .pdf name", path);

  AB_TRY(ab_atomic_tmpname(ctx, path, tmp, sizeof tmp));
  snprintf(errf, sizeof errf, "%s.err", tmp);
  snprintf(cmd, sizeof cmd, "%s 2>'%s'", AB_GNUPLOT_PATH, errf);
  g = popen(cmd, "w");
  if (!g) {
    remove(tmp);
    return AB_ERR(ctx, AB_E_IO, "cannot run gnuplot to draw %s (apt-get install gnuplot-nox)", path);
  }
  emit_script(g, term, tmp, title, n_panels, panels);
  {
    const char *keep = getenv("AEROBLADE_PLOT_SCRIPT"); /* a copy of the script, to edit the picture or test it */
    FILE *kf = keep && keep[0] ? fopen(keep, "w") : NULL;
    if (kf) {
      emit_script(kf, term, path, title, n_panels, panels);
      fclose(kf);
    }
  }
  rc = pclose(g);
  g = NULL;
  {
    FILE *ef = fopen(errf, "r");
    if (ef) {
      char line[512];
      while (fgets(line, sizeof line, ef)) { /* the last non-blank line carries gnuplot's message */
        line[strcspn(line, "\r\n")] = 0;
        if (line[strspn(line, " \t^")]) snprintf(msg, sizeof msg, ": gnuplot says \"%s\"", line + strspn(line, " \t"));
      }
      fclose(ef);
    }
    remove(errf);
  }
  if (rc != 0 || stat(tmp, &sb) != 0 || sb.st_size == 0) {
    remove(tmp);
    return AB_ERR(ctx, AB_E_IO, "gnuplot failed to draw %s (exit status %d)%s", path,
                  WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, msg);
  }
  if (!picture_complete(tmp, ext)) {
    remove(tmp);
    return AB_ERR(ctx, AB_E_IO, "cannot write %s: the picture gnuplot wrote is incomplete (disk full?)", path);
  }
  AB_TRY(ab_atomic_rename(ctx, tmp, path));
cleanup:
  return st;
}

void ab_cli_plot_series_look(int k, ab_plot_series *se) {
  se->color = k % 8 + 1;
  se->dash = k / 8 % 5 + 1; /* gnuplot's dash types 1..5: solid, dashed, dotted, dash-dot, dash-dot-dot */
}

ab_status ab_cli_plot(ab_ctx *ctx, const ab_plot *p) { return ab_cli_plot_panels(ctx, p->path, p->title, 1, p); }
