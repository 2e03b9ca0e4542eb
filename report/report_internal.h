/*
 * report_internal.h - shared between the files of report/ (not public).
 *
 * Figure drawing is split into: a check of the description (before PLplot is
 * touched), and a draw function run by rp_run() inside a fresh PLplot stream
 * guarded against PLplot's exit() (see plot_common.c). Lengths in layouts are
 * physical millimetres of the printed figure; rp_ctx.k converts them to
 * PLplot's device millimetres (they differ for raster output).
 */
#ifndef SHIMMY_REPORT_INTERNAL_H
#define SHIMMY_REPORT_INTERNAL_H

#include <stddef.h>

#include "report/report.h"

/* Number of entries of the curve style sequence (colour, dash, marker). */
#define RP_NSTYLES 10 /* one per tyre model: `circles` draws all ten apart */

/* Colour map 0 indices used by the figures. */
enum {
    RP_WHITE = 0,
    RP_BLACK = 1,
    RP_GREY = 2,        /* secondary lines, marker lines */
    RP_GRID = 3,        /* grid lines */
    RP_SHADE = 4,       /* shaded intervals */
    RP_STYLE0 = 5,      /* RP_NSTYLES style colours follow */
    RP_UNSTABLE = 15,   /* translucent fill of the unstable side */
    RP_BOXBG = 16,      /* text box background */
    RP_HATCH = 17,      /* hatch lines */
    RP_NCOL0 = 18
};

#define RP_MAX_SCRATCH 16

typedef struct rp_ctx {
    double k;           /* PLplot mm per physical mm */
    double w_mm, h_mm;  /* physical figure size */
    double ch_mm;       /* physical character height (font size) */
    void *scratch[RP_MAX_SCRATCH]; /* freed by rp_run, also after a PLplot failure */
    size_t nscratch;
    int nomem;                     /* set by rp_alloc when calloc fails: the
                                      figure then fails with SHIMMY_ERR_NOMEM */
} rp_ctx;

/* Where rp_run draws. */
typedef struct rp_target {
    const char *device; /* "svgcairo", "pngcairo", "pdfcairo" or "extcairo" */
    const char *file;   /* output file of file devices, else NULL */
    void *cairo;        /* extcairo: the cairo_t to draw into, else NULL */
    double k;           /* device units per point / (72 / 25.4 per mm) */
} rp_target;

/* Draws fig (already checked) into a fresh PLplot stream on target, of
 * physical size w_mm x h_mm; ends the stream and restores the previous one. */
shimmy_status rp_run(const report_figure *fig, const rp_target *target, double w_mm,
                     double h_mm, char *err, size_t errlen);

/* ---- per kind: check and draw (draw may fail only for lack of memory) ---- */
shimmy_status rp_check_timeseries(const report_timeseries *ts, char *err, size_t errlen);
shimmy_status rp_check_spectrogram(const report_spectrogram *sp, char *err, size_t errlen);
shimmy_status rp_check_polar(const report_polar *p, char *err, size_t errlen);
shimmy_status rp_check_bars(const report_bars *b, char *err, size_t errlen);
shimmy_status rp_draw_timeseries(const report_timeseries *ts, rp_ctx *c);
shimmy_status rp_draw_spectrogram(const report_spectrogram *sp, rp_ctx *c);
shimmy_status rp_draw_polar(const report_polar *p, rp_ctx *c);
shimmy_status rp_draw_bars(const report_bars *b, rp_ctx *c);
shimmy_status rp_check_layout(const report_layout *l, char *err, size_t errlen);
shimmy_status rp_draw_layout(const report_layout *l, rp_ctx *c);
double rp_default_height_mm(const report_figure *fig);

/* ---- helpers (plot_common.c) ---- */
void *rp_alloc(rp_ctx *c, size_t size);              /* scratch memory, NULL if full */
shimmy_status rp_check_text(const char *what, const char *s, int required, char *err,
                            size_t errlen);
/* Finite min and max of v[0..n) into lo and hi (unchanged if none); returns the count. */
size_t rp_minmax(const double *v, size_t n, double *lo, double *hi);
/* Pads [lo, hi] by frac of its span (or makes a unit span around a single value). */
void rp_pad(double *lo, double *hi, double frac);
double rp_nice_step(double span, int target_ticks);
double rp_text_width_mm(const rp_ctx *c, const char *s, double scale);

void rp_viewport(const rp_ctx *c, double x0, double x1, double y0, double y1); /* mm */
void rp_charsize(const rp_ctx *c, double scale);     /* scale * ch_mm */
void rp_width(const rp_ctx *c, double width_pt);     /* line width in points */
void rp_style(const rp_ctx *c, int style);           /* colour and dash of a style */
int rp_style_colour(int style);
int rp_style_dash(int style);                        /* pllsty number */
const char *rp_style_marker(int style);              /* UTF-8 glyph */
void rp_colormap(report_colormap cmap);              /* sets colour map 1 */

/* PLplot text with '#' (PLplot's escape) protected. Texts stay below
 * 2 * REPORT_MAX_LABEL bytes, under the cairo driver's 500-character limit
 * (beyond it the driver prints to stdout and draws nothing). */
void rp_mtex(const char *side, double disp, double pos, double just, const char *text);
void rp_ptex(double x, double y, double dx, double dy, double just, const char *text);
/* Polyline through the finite points, broken at non-finite ones. */
void rp_polyline(const double *x, const double *y, size_t n);
/* A curve: line/markers/error bars in its style (scratch for marker arrays). */
void rp_curve(rp_ctx *c, const report_curve *cv, int style);

/* Legend entry collector for pllegend. */
#define RP_MAX_LEGEND 24
typedef struct rp_legend {
    int n;
    int opt[RP_MAX_LEGEND];
    const char *text[RP_MAX_LEGEND];
    int colour[RP_MAX_LEGEND];   /* line/symbol/box colour */
    int dash[RP_MAX_LEGEND];
    const char *symbol[RP_MAX_LEGEND];
    int pattern[RP_MAX_LEGEND];
} rp_legend;
/* A line and/or marker entry in style `style` (0..: the style sequence;
 * 100 + c: colour-map-0 colour c, solid line, dot marker). NULL/"" text: none. */
void rp_legend_line(rp_legend *lg, const char *text, int style, int line, int marker);
/* A filled box entry (colour, PLplot fill pattern); one entry per text. */
void rp_legend_box(rp_legend *lg, const char *text, int colour, int pattern);
/* Draws the legend outside the current viewport: right of it, top-aligned
 * (above = 0, one column), or above it, right-aligned (above = 1, in
 * ncolumns columns, 0 = one row); dx, dy offsets in mm; returns its height
 * in mm. */
double rp_legend_draw(const rp_ctx *c, const rp_legend *lg, int above, int ncolumns,
                      double dx_mm, double dy_mm);
/* Width of one legend entry (sample and the longest text) and row height, mm. */
double rp_legend_entry_width_mm(const rp_ctx *c, const rp_legend *lg);
double rp_legend_row_mm(const rp_ctx *c);
/* Columns of a legend above a plot width_mm wide (into *ncolumns) and the
 * height it takes, mm (0 for an empty legend). */
double rp_legend_fit(const rp_ctx *c, const rp_legend *lg, double width_mm, int *ncolumns);
/* Checks one curve; where names it in messages ("panel 2: curve 1"). */
shimmy_status rp_check_curve(const report_curve *cv, const char *where, char *err,
                             size_t errlen);

/* ---- documents ---- */
/* Renders fig to an SVG text (owned, NUL-terminated) through a temporary file
 * beside near_path. */
shimmy_status rp_figure_svg(const report_figure *fig, const char *near_path, char **svg,
                            size_t *len, char *err, size_t errlen);
/* Draws fig into a cairo context at the current user-space origin; the
 * figure occupies w_mm x h_mm there (in points of the context). */
shimmy_status rp_figure_cairo(const report_figure *fig, void *cairo_context, char *err,
                              size_t errlen);

/* ---- document back ends (page_pdf.c, html.c); doc.c checks arguments
 * and numbers figures and tables before calling them ---- */
typedef struct rp_pdf rp_pdf;
/* *st: the status of a failure (NULL returned). */
rp_pdf *rp_pdf_open(const char *path, shimmy_status *st, char *err, size_t errlen);
shimmy_status rp_pdf_title(rp_pdf *d, const char *title, const report_kv *items, size_t n);
shimmy_status rp_pdf_heading(rp_pdf *d, int level, const char *text);
shimmy_status rp_pdf_paragraph(rp_pdf *d, const char *text);
shimmy_status rp_pdf_verdict(rp_pdf *d, const char *verdict, const char *reasons);
shimmy_status rp_pdf_table(rp_pdf *d, const report_table *t, size_t number);
shimmy_status rp_pdf_kvlist(rp_pdf *d, const report_kv *items, size_t n);
shimmy_status rp_pdf_figure(rp_pdf *d, const report_figure *fig, size_t number,
                            const char *caption, char *err, size_t errlen);
shimmy_status rp_pdf_page_break(rp_pdf *d);
size_t rp_pdf_pages(const rp_pdf *d);
shimmy_status rp_pdf_finish(rp_pdf *d, char *err, size_t errlen); /* frees d */
void rp_pdf_abort(rp_pdf *d);

typedef struct rp_html rp_html;
/* *st: the status of a failure (NULL returned). */
rp_html *rp_html_open(const char *path, shimmy_status *st, char *err, size_t errlen);
shimmy_status rp_html_title(rp_html *d, const char *title, const report_kv *items, size_t n);
shimmy_status rp_html_heading(rp_html *d, int level, const char *text);
shimmy_status rp_html_paragraph(rp_html *d, const char *text);
shimmy_status rp_html_verdict(rp_html *d, const char *verdict, const char *reasons);
shimmy_status rp_html_table(rp_html *d, const report_table *t, size_t number);
shimmy_status rp_html_kvlist(rp_html *d, const report_kv *items, size_t n);
shimmy_status rp_html_figure(rp_html *d, const report_figure *fig, size_t number,
                             const char *caption, char *err, size_t errlen);
shimmy_status rp_html_page_break(rp_html *d);
size_t rp_html_pages(const rp_html *d);
shimmy_status rp_html_finish(rp_html *d, char *err, size_t errlen); /* frees d */
void rp_html_abort(rp_html *d);

/* Rewrites every id="X", href="#X" and url(#X) of an SVG text to carry
 * prefix, and drops the XML prolog: ids stay unique when several SVGs are
 * inlined in one HTML page. Returns an owned string, NULL on no memory. */
char *rp_svg_prefix_ids(const char *svg, const char *prefix);

#endif /* SHIMMY_REPORT_INTERNAL_H */
