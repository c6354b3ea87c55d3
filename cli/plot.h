/* aeroblade CLI plots (gnuplot). SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef AB_CLI_PLOT_H
#define AB_CLI_PLOT_H

#include "core/ab_core.h"

enum { AB_PLOT_LINES = 0, AB_PLOT_POINTS = 1, AB_PLOT_LINESPOINTS = 2, AB_PLOT_DASHED = 3 };

typedef struct ab_plot_series {
  const char *title; /* legend entry ("" or NULL: none) */
  int n;
  const double *x, *y; /* non-finite values break the line */
  int style;
  int dash;  /* gnuplot dash type of a line (1 solid, 2 dashed, 3 dotted, ...); 0: the style's own */
  int color; /* line colour: gnuplot linetype 1..8 (its colour cycle); 0: by the series' position in the plot */
} ab_plot_series;

/* Distinct colour and dash of the k-th (0-based) of many series: the eight colours, solid for the first eight
 * series, then dashed, dotted, ... (the same k gives the same look in every panel). */
void ab_cli_plot_series_look(int k, ab_plot_series *se);

typedef struct ab_plot {
  const char *path; /* .png, .svg or .pdf */
  const char *title, *xlabel, *ylabel;
  double xmin, xmax, ymin, ymax; /* ranges; min >= max = automatic */
  const char *extra;             /* extra gnuplot commands (labels, arrows), may be NULL */
  int n_series;
  const ab_plot_series *series;
} ab_plot;

/* Draw the plot; the file appears whole or not at all. */
ab_status ab_cli_plot(ab_ctx *ctx, const ab_plot *p);
/* Several panels stacked vertically in one file (each panel's own path is ignored). */
ab_status ab_cli_plot_panels(ab_ctx *ctx, const char *path, const char *title, int n_panels, const ab_plot *panels);

#endif
