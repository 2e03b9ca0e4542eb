/*
 * analysis_internal.h - shared by the files of the investigation report
 * (report/analysis_*.c, report/figures_*.c) only.
 */
#ifndef SHIMMY_ANALYSIS_INTERNAL_H
#define SHIMMY_ANALYSIS_INTERNAL_H

#include <stddef.h>

#include "report/report.h"

/* Memory of the figure descriptions: every block is freed by ra_free. An
 * allocation failure is remembered (oom) and returns NULL. */
typedef struct ra_arena {
    void **p;
    size_t n, cap;
    int oom;
} ra_arena;

void *ra_alloc(ra_arena *a, size_t size);           /* zeroed */
double *ra_doubles(ra_arena *a, size_t n);          /* NaN-filled, n >= 1 */
char *ra_printf(ra_arena *a, const char *fmt, ...) SHIMMY_PRINTF(2, 3);
void ra_free(ra_arena *a);

/* Where a figure goes in the report. */
enum { RA_SEC_EVENTS = 0, RA_SEC_MEASURED = 1, RA_SEC_GEAR = 2 };

#define RA_MAX_FIGS 40

typedef struct ra_fig {
    const char *stem;     /* "operating"; the file is figures/NN_stem, NN the
                             figure's number in the document */
    const char *caption;  /* full caption */
    int section;          /* RA_SEC_* */
    long event;           /* the event it belongs to (0-based), -1: none */
    report_figure fig;
} ra_fig;

typedef struct ra_figs {
    ra_fig f[RA_MAX_FIGS];
    size_t n;
    ra_arena mem;
    /* the analysis as the figures saw it */
    double t0, t1;        /* motion span (s) */
} ra_figs;

/* A series reduced for plotting: the points of x[0..n), y[0..n) within
 * [x0, x1], or per time bin (ncols bins over [x0, x1]) the minimum and the
 * maximum in time order when there are more than 2 ncols points; a bin with
 * a non-finite sample adds a NaN (a break). Arrays from the arena. */
typedef struct ra_series {
    double *x, *y;
    size_t n;
} ra_series;
int ra_reduce(ra_arena *a, const double *x, const double *y, size_t n, double x0, double x1,
              size_t ncols, ra_series *out);
/* The same with the mean of each bin instead of its extremes (for slowly
 * varying quantities read off the figure: speeds, strut deflection). */
int ra_reduce_mean(ra_arena *a, const double *x, const double *y, size_t n, double x0,
                   double x1, size_t ncols, ra_series *out);

/* Adds a figure (copies nothing: descriptions live in fs->mem). Returns 0,
 * or -1 when full. */
/* A unit for people: "m/s^2" -> "m/s²", "m^3" -> "m³" (arena copy). */
const char *ra_unit_text(ra_arena *a, const char *unit);
int ra_add(ra_figs *fs, const char *stem, int section, report_figure fig,
           const char *caption);
/* The same for a figure of event e (0-based). */
int ra_add_event(ra_figs *fs, const char *stem, long e, report_figure fig,
                 const char *caption);

/* The figure builders (figures_measured.c, figures_events.c). Each adds
 * zero or more figures; a figure without data is left out (its absence is
 * said in the report's text). Return SHIMMY_OK or the error (out of memory,
 * a failed spectrogram setup). */
shimmy_status ra_fig_operating(const report_analysis *in, const report_analysis_params *p,
                               ra_figs *fs, char *err, size_t errlen);
shimmy_status ra_fig_accelerations(const report_analysis *in,
                                   const report_analysis_params *p, ra_figs *fs, char *err,
                                   size_t errlen);
shimmy_status ra_fig_spectrogram(const report_analysis *in, const report_analysis_params *p,
                                 ra_figs *fs, char *err, size_t errlen);
shimmy_status ra_fig_axle(const report_analysis *in, const report_analysis_params *p,
                          ra_figs *fs, char *err, size_t errlen);
shimmy_status ra_fig_characteristics(const report_analysis *in,
                                     const report_analysis_params *p, ra_figs *fs,
                                     char *err, size_t errlen);
shimmy_status ra_fig_stability(const report_analysis *in, const report_analysis_params *p,
                               ra_figs *fs, char *err, size_t errlen);

/* The time range the event figures show: the events +- margin, within the
 * motion; the whole motion when there is no event. */
void ra_event_range(const report_analysis *in, const report_analysis_params *p, double *x0,
                    double *x1);

/* A curve / panel / time series with the defaults (NaN ranges, no shades). */
report_curve ra_curve(const char *label, const double *x, const double *y, size_t n,
                      report_draw draw, int style);
report_panel ra_panel(const char *ylabel, const report_curve *c, size_t n);
report_timeseries ra_series_fig(const char *title, const report_panel *p, size_t n);

/* Wheel names of the motion (settings.wheels split at ", "), k < n_wheels. */
const char *ra_wheel_name(ra_arena *a, const ident_motion *m, size_t k);

#endif
