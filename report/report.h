/*
 * report.h - figures and report documents of shimmy.
 *
 * This header is shared by several parts of report/; each part keeps its
 * declarations in its own headed section.
 */
#ifndef SHIMMY_REPORT_H
#define SHIMMY_REPORT_H

#include <stddef.h>

#include "common/adir.h"
#include "common/common.h"
#include "identify/identify.h"
#include "identify/investigation.h"
#include "ingest/ingest.h"
#include "model/gear.h"

/* ======================================================================
 * Figures (PLplot through its cairo devices)
 * ======================================================================
 *
 * A figure is described by plain arrays in small caller-owned structs (the
 * library copies nothing it does not need and never takes ownership) and
 * rendered by report_figure_render() to a file whose format follows the
 * extension: .svg, .png or .pdf (vector for SVG and PDF). The same
 * description is drawn into report documents (report_doc_figure).
 *
 * Looks: white background, labelled axes with units, legends; every curve of
 * a panel differs in line style and marker as well as colour, so figures stay
 * readable when printed in black and white. Sizes are in millimetres of the
 * printed figure, text is 9 pt: the defaults fit the 170 mm text width of an
 * A4 page. SVG and PDF come from PLplot's svgcairo and pdfcairo devices; PNG
 * from its extcairo device drawing into a cairo image surface scaled to
 * `png_dpi` (150 dpi by default: 1004 px for 170 mm, comfortable on a laptop
 * screen), so the PNG is the vector figure rasterised, dash patterns and tick
 * lengths included.
 *
 * Text: UTF-8 plain text (Greek letters and degree signs may be written
 * directly: "ψ (deg)"). Every string shown in a figure must be shorter than
 * REPORT_MAX_LABEL bytes.
 *
 * Thread safety: PLplot keeps global state, so figures must be rendered from
 * one thread at a time. Each figure gets a fresh PLplot stream that is ended
 * before the call returns; nothing carries over between figures. A PLplot
 * failure (which PLplot would answer with exit()) becomes SHIMMY_ERR_IO with
 * PLplot's message in err; PLplot warnings are reported the same way.
 */

#define REPORT_MAX_PANELS 4
#define REPORT_MAX_LABEL  200

/* How a curve is drawn. */
typedef enum report_draw {
    REPORT_DRAW_LINE = 0,   /* polyline; non-finite y values break it (gaps) */
    REPORT_DRAW_POINTS,     /* markers only */
    REPORT_DRAW_LINE_POINTS /* both */
} report_draw;

/*
 * One curve. x and y are arrays of n values; points whose x or y is not
 * finite are not drawn (a line is broken there). y_lo/y_hi, when both are
 * non-NULL, give the lower and upper ends of a vertical error bar per point
 * (same unit as y; a non-finite end means no bar for that point): this is
 * how characteristics with uncertainties are plotted (figure 6.11).
 */
typedef struct report_curve {
    const char *label;   /* legend text; NULL or "" keeps it out of the legend */
    const double *x;     /* [n] abscissa in the figure's x unit (s for time) */
    const double *y;     /* [n] ordinate in the panel's (or right axis') unit */
    const double *y_lo;  /* [n] or NULL: lower end of the error bar */
    const double *y_hi;  /* [n] or NULL: upper end of the error bar */
    size_t n;            /* >= 1, with at least one finite (x, y) */
    report_draw draw;
    int style;           /* -1: automatic (the curve's index in its panel);
                            0..: index into the style sequence (colour, dash
                            pattern, marker), for matching curves across
                            panels or figures */
    int right_axis;      /* non-zero: drawn against the panel's right axis */
} report_curve;

/* A shaded interval of x (e.g. clipped or dropped samples, the event). */
typedef struct report_shade {
    double x0, x1;       /* interval in the x unit, x0 < x1, finite */
    int style;           /* 0: light grey fill, 1: hatched, 2: cross-hatched */
    const char *label;   /* legend text; shades with equal labels share one
                            legend entry; NULL = not in the legend */
} report_shade;

/* A labelled vertical line across every panel (e.g. "touchdown"). */
typedef struct report_vmarker {
    double x;            /* position in the x unit, finite */
    const char *label;   /* written above the top panel; NULL = no label */
} report_vmarker;

/* One panel of a time-series figure. */
typedef struct report_panel {
    const char *ylabel;        /* left axis label with unit, required */
    const char *ylabel_right;  /* right axis label; required when a curve has
                                  right_axis set, else NULL */
    const report_curve *curves;
    size_t ncurves;            /* >= 1 */
    const report_shade *shades;
    size_t nshades;
    double ymin, ymax;         /* left axis range, or NaN = from the data
                                  (error bars included) with a 5 % margin */
    double yrmin, yrmax;       /* right axis range, NaN = from the data */
} report_panel;

/*
 * Time series: 1..REPORT_MAX_PANELS panels stacked top to bottom sharing the
 * x axis (figures 6.5-6.11). Legends are placed right of each panel.
 */
typedef struct report_timeseries {
    const char *title;         /* NULL = none */
    const char *xlabel;        /* NULL = "time (s)" */
    const report_panel *panels;
    size_t npanels;            /* 1..REPORT_MAX_PANELS */
    const report_vmarker *markers;
    size_t nmarkers;
    double xmin, xmax;         /* NaN = from the data of every panel */
} report_timeseries;

typedef enum report_colormap {
    REPORT_CMAP_VIRIDIS = 0,   /* perceptual, luminance rises monotonically
                                  (prints as a grey ramp) */
    REPORT_CMAP_GREY           /* white (low) to black (high) */
} report_colormap;

/*
 * Spectrogram: an image of z over time x frequency with a colour bar, and
 * curves drawn over it in (time s, frequency Hz), e.g. the wheel-rotation
 * frequency and its second harmonic.
 */
typedef struct report_spectrogram {
    const char *title;         /* NULL = none */
    const char *xlabel;        /* NULL = "time (s)" */
    const char *ylabel;        /* NULL = "frequency (Hz)" */
    const char *zlabel;        /* colour-bar label with unit, required,
                                  e.g. "PSD (dB re 1 (rad/s²)²/Hz)" */
    const double *z;           /* [nt * nf]: z[i * nf + j] at time t0 + i dt and
                                  frequency f0 + j df; non-finite = no data
                                  (drawn in the lowest colour) */
    size_t nt, nf;             /* >= 2 each, nt * nf <= 4e6 */
    double t0, dt;             /* s: centre of the first time bin; dt > 0 */
    double f0, df;             /* Hz: centre of the first frequency bin; df > 0 */
    double fmin, fmax;         /* displayed band (Hz), NaN = every bin */
    double zmin, zmax;         /* colour range (unit of z); NaN = automatic:
                                  [max - z_span, max] over the displayed band */
    double z_span;             /* automatic dynamic range; <= 0 or NaN = 60 */
    report_colormap cmap;
    const report_curve *lines; /* overlaid curves, x in s, y in Hz */
    size_t nlines;
} report_spectrogram;

/*
 * A W = 0 circle of the stability plot, in units of a (figure 2.15):
 * centre (xc, yc) and radius r in the plane (x_p, y_p) / a.
 */
typedef struct report_circle {
    double xc, yc;             /* centre / a, finite */
    double r;                  /* radius / a, > 0 */
    const char *label;         /* e.g. "λ = 50a" or a model name; NULL = none */
    int unstable_inside;       /* non-zero: W > 0 inside the circle (the
                                  straight tangent model, eq. 2.22); zero: W > 0
                                  outside. The unstable side is shaded. */
    int style;                 /* -1 automatic (index), else style index */
} report_circle;

/*
 * The stability-circle polar plot (figure 2.15 with measured points): the
 * distance from the origin is eta/a, the angle is xi, counter-clockwise from
 * the positive x axis, so a point sits at (eta/a cos xi, eta/a sin xi). The
 * plane is drawn with equal scales (circles are round), the axis ranges show
 * every circle, every point and the origin. The points are joined by a thin
 * path in their order; a non-finite point breaks it.
 */
typedef struct report_polar {
    const char *title;         /* NULL = none */
    const report_circle *circles;
    size_t ncircles;
    const double *eta_over_a;  /* [npoints] amplitude ratio / a, >= 0 */
    const double *xi_deg;      /* [npoints] phase lead of y_c over psi, deg */
    const double *t;           /* [npoints] time (s) colouring the points, or
                                  NULL (one colour) */
    size_t npoints;            /* ncircles + npoints >= 1; non-finite points
                                  are skipped */
    const char *points_label;  /* legend text, NULL = "measured windows" */
    /* Groups (e.g. the verdicts of a campaign's events): when group is not
     * NULL, point i is drawn in the colour and marker of style group[i]
     * (0..ngroups-1, others skipped), with one legend entry per group
     * (group_labels[ngroups]); no path joins the points and t is ignored. */
    const int *group;
    size_t ngroups;            /* 1..12 when group is given */
    const char *const *group_labels;
    const char *text;          /* box text (the verdict), NULL = none; '\n'
                                  starts a line, long lines are wrapped */
    const char *t_label;       /* colour-bar label of t, NULL = "time (s)" */
    /* A second set of points (a simulation against the measurement, say),
     * drawn as open triangles in the second style colour along a dashed
     * path, not coloured by time. npoints2 = 0: none. */
    const double *eta2_over_a; /* [npoints2] amplitude ratio / a, >= 0 */
    const double *xi2_deg;     /* [npoints2] deg */
    size_t npoints2;
    const char *points2_label; /* legend text, NULL = "second set" */
} report_polar;

/*
 * Horizontal bar chart with the value written at each bar (robustness: per
 * tyre model, the fraction of the tyre-parameter box with W > 0).
 */
typedef struct report_bars {
    const char *title;         /* NULL = none */
    const char *xlabel;        /* value axis label with unit, required */
    const char *const *labels; /* [n] bar names (top to bottom), required */
    const double *values;      /* [n] bar values; non-finite = "n/a" */
    size_t n;                  /* 1..40 */
    double vmin, vmax;         /* axis range; NaN = [0, 1] */
    int decimals;              /* decimals of the value labels, 0..6;
                                  -1 = 2 */
} report_bars;

/*
 * The sensor layout of a gear file (issue 13): a plan view (from above: x
 * forward to the right, y left upwards) and a side view (from the left: x
 * forward to the right, z up) of the gear frame, origin at the wheel-axle
 * centre, with the wheels, the axle and the strut, every sensor at its
 * position with its axis as an arrow (an axis out of the view plane as a
 * dot in a circle, into it as a cross in a circle) and its name.
 */
typedef struct report_layout_sensor {
    const char *name;          /* required */
    double position_m[3];      /* gear frame (m), finite */
    double axis[3];            /* unit vector (gear frame) */
    int rotational;            /* 1: an angle sensor (drawn at the origin) */
} report_layout_sensor;

typedef struct report_layout {
    const char *title;         /* NULL = none */
    const report_layout_sensor *sensors;
    size_t nsensors;           /* 0..64 */
    double wheel_radius_m;     /* > 0 (drawn wheel radius: the loaded radius) */
    double half_track_m;       /* lateral offset of each of two wheels (m), or
                                  NaN for one wheel on the axle centre */
} report_layout;

typedef enum report_figure_kind {
    REPORT_FIG_TIMESERIES = 0,
    REPORT_FIG_SPECTROGRAM,
    REPORT_FIG_POLAR,
    REPORT_FIG_BARS,
    REPORT_FIG_LAYOUT
} report_figure_kind;

/* A figure: one of the descriptions above plus its printed size. */
typedef struct report_figure {
    report_figure_kind kind;
    union {
        const report_timeseries *timeseries;
        const report_spectrogram *spectrogram;
        const report_polar *polar;
        const report_bars *bars;
        const report_layout *layout;
    } u;
    double width_mm;           /* 0 = default (170 mm); else 100..400
                                  (polar plot: 120..400) */
    double height_mm;          /* 0 = default for the kind; else 50..400
                                  (polar: 90..400; time series of n > 1
                                  panels: 30 + 25 n..400) */
    double png_dpi;            /* 0 = 150; else 50..600 (PNG only) */
} report_figure;

/* Figures with default size (the description is borrowed, not copied). */
report_figure report_figure_timeseries(const report_timeseries *ts);
report_figure report_figure_spectrogram(const report_spectrogram *sp);
report_figure report_figure_polar(const report_polar *polar);
report_figure report_figure_bars(const report_bars *bars);
report_figure report_figure_layout(const report_layout *layout);
/* The layout of a gear file's acceleration (else displacement and angle)
 * channels into *out, with the gear's loaded radius (0.5 m when absent) and
 * the half track from the wheel-centre sensors (|y| of the sensors on the
 * axle line, z = 0); sensors[] is the caller's, room for 64. */
void report_layout_from_gear(const ingest_gear *gear, report_layout_sensor *sensors,
                             report_layout *out);

/* Checks a description without drawing: SHIMMY_ERR_INVALID with the
 * offending element named (e.g. "panel 2: curve 'inboard': no finite data"). */
shimmy_status report_figure_check(const report_figure *fig, char *err, size_t errlen);

/*
 * Renders fig to path (.svg, .png or .pdf, case-insensitive), atomically:
 * PLplot writes a temporary file beside path which is renamed over path on
 * success; on failure any previous file at path is left intact.
 * Errors: SHIMMY_ERR_INVALID (description), SHIMMY_ERR_UNSUPPORTED (other
 * extension, or the cairo device missing), SHIMMY_ERR_IO (path not writable,
 * PLplot failure).
 */
shimmy_status report_figure_render(const report_figure *fig, const char *path, char *err,
                                   size_t errlen);

/* Printed size of fig in mm (defaults applied). */
void report_figure_size(const report_figure *fig, double *width_mm, double *height_mm);

/* ======================================================================
 * Report documents (one API, two formats: A4 PDF and self-contained HTML)
 * ======================================================================
 *
 * A document is built by a sequence of calls and written on finish; the same
 * sequence makes report.pdf and report.html. Every call copies what it needs,
 * so the caller's strings and arrays may be freed after each call. Figures
 * and tables are numbered in order ("Figure 3: caption").
 *
 * PDF: cairo's PDF surface, text laid out by pango (DejaVu Sans / any sans),
 * figures drawn by PLplot's extcairo device into the same cairo context, so
 * they stay vector. A4 portrait, 20 mm margins, page numbers in the footer.
 * HTML: one file, CSS inline, figures as inline SVG whose ids are made unique
 * per figure, no external resources; every text is HTML-escaped.
 */

typedef struct report_doc report_doc;

typedef enum report_align {
    REPORT_ALIGN_LEFT = 0,
    REPORT_ALIGN_RIGHT,
    REPORT_ALIGN_CENTRE
} report_align;

/* A key-value pair of a title block or settings list. */
typedef struct report_kv {
    const char *key;
    const char *value;         /* NULL = empty */
} report_kv;

typedef struct report_table {
    const char *caption;       /* NULL = none; shown as "Table N: caption" */
    size_t ncols;              /* 1..20 */
    size_t nrows;              /* >= 0 */
    const char *const *header; /* [ncols], required */
    const char *const *cells;  /* [nrows * ncols] row-major; a NULL cell is
                                  empty; may be NULL when nrows == 0 */
    const report_align *align; /* [ncols] or NULL (first column left, the
                                  others right: numbers) */
    double font_pt;            /* text size of the cells (pt): 0 = the body's
                                  9 pt, else 6..12, for wide tables (HTML:
                                  scaled alike) */
} report_table;

/* Starts a document for path (.pdf, .html or .htm). Returns NULL with err
 * filled (unknown extension: SHIMMY_ERR_UNSUPPORTED; unwritable directory). */
report_doc *report_doc_create(const char *path, char *err, size_t errlen);
/* The same with the failure's status (SHIMMY_ERR_NOMEM, _IO, _UNSUPPORTED,
 * _INVALID); *out is NULL on failure. */
shimmy_status report_doc_open(const char *path, report_doc **out, char *err, size_t errlen);

/* Title block: big title and key-value lines (recording, date, gear file,
 * version). The title also heads every PDF page footer and the HTML <title>. */
shimmy_status report_doc_title(report_doc *doc, const char *title, const report_kv *items,
                               size_t nitems, char *err, size_t errlen);
/* level 1 (section) or 2 (subsection). */
shimmy_status report_doc_heading(report_doc *doc, int level, const char *text, char *err,
                                 size_t errlen);
/* A paragraph of plain text; '\n' breaks the line. */
shimmy_status report_doc_paragraph(report_doc *doc, const char *text, char *err,
                                   size_t errlen);
/* The framed verdict box: the verdict word (e.g. "shimmy") and its reasons. */
shimmy_status report_doc_verdict(report_doc *doc, const char *verdict, const char *reasons,
                                 char *err, size_t errlen);
shimmy_status report_doc_table(report_doc *doc, const report_table *table, char *err,
                               size_t errlen);
/* A list of settings (two columns: name, value). */
shimmy_status report_doc_kvlist(report_doc *doc, const report_kv *items, size_t nitems,
                                char *err, size_t errlen);
/* A figure with its caption ("Figure N: caption"); the figure is checked and
 * drawn now (the description need not outlive the call). A figure wider than
 * the text is scaled down. */
shimmy_status report_doc_figure(report_doc *doc, const report_figure *fig,
                                const char *caption, char *err, size_t errlen);
/* Starts a new page (PDF) / a page break when printing (HTML). */
shimmy_status report_doc_page_break(report_doc *doc, char *err, size_t errlen);

/* Pages so far (PDF: pages begun; HTML: 1 + page breaks). */
size_t report_doc_pages(const report_doc *doc);

/*
 * Writes the document atomically and frees doc (also on failure). Fails if
 * an earlier call failed while drawing (the document would be incomplete).
 */
shimmy_status report_doc_finish(report_doc *doc, char *err, size_t errlen);
/* Abandons a document: frees it, removes the temporary file; NULL is fine. */
void report_doc_destroy(report_doc *doc);

/* ======================================================================
 * The investigation report of `shimmy analyse`
 * ======================================================================
 *
 * From a recording, its gear file and the analysis (identify.h: motion,
 * characteristics, events, energy judgement, verdict) to the figures and
 * the report a landing-gear engineer files (issue 7):
 *   figures/NN_name.png and .svg   every figure (PNG 150 dpi, SVG vector)
 *   report.pdf                     A4, figures vector, page numbers
 *   report.html                    one self-contained file (inline SVG)
 * Figures, in order (thesis figure numbers): operating conditions (6.5),
 * wheel speeds with spin-up (6.6), raw accelerations with clipped, missing
 * and time-gap stretches shaded (6.7-6.8), spectrogram of the yaw
 * acceleration with the wheel-rotation frequency and its second harmonic,
 * axle motion y_c and psi (6.10), characteristics per window with standard
 * errors (6.11), amplitudes and growth fits, the stability-circle plot per
 * event (2.15 with the measured windows), robustness per tyre model.
 * The report: title block, verdict box, per event a table of the
 * characteristics (medians, ranges, standard errors, units) and the energy
 * judgement per tyre model, the figures with captions, the settings and
 * assumptions, and the channel table of `shimmy info`.
 */

/* Presentation settings (report_analysis_params_init sets the defaults). */
typedef struct report_analysis_params {
    double spec_segment_s;   /* spectrogram segment (Hann) length (s), rounded
                                up to a fast FFT size; > 0; default 0.5 (2 Hz
                                resolution: the wheel harmonics stay apart
                                from the shimmy line, 8 segments per second) */
    double spec_overlap;     /* overlap fraction, 0 <= f < 1; default 0.875 */
    double spec_range_db;    /* largest colour range (dB): the colours span from
                                the 5th percentile of the displayed PSD (the
                                noise floor) to its maximum, at most this
                                much and at least 20 dB; > 0; default 90 */
    size_t plot_columns;     /* long series are reduced to the minimum and
                                maximum of this many time bins (the printed
                                envelope is unchanged, files stay small);
                                >= 100; default 1000 */
    double event_margin_s;   /* shown before and after the events in the
                                axle-motion and characteristics figures (s);
                                >= 0; default 1 */
    size_t max_event_figures;/* stability plots for at most this many events
                                (the main event first); >= 1; default 6 */
} report_analysis_params;

void report_analysis_params_init(report_analysis_params *p);

/* Its fields as rows (common/params.h): the report checks them and lists
 * them in its settings. */
extern const shimmy_param report_analysis_params_table[];
extern const size_t report_analysis_params_table_n;

/* What the report is made of (all borrowed). */
typedef struct report_analysis {
    const char *recording_path;   /* as given by the user (shown only) */
    const char *gear_path;        /* likewise */
    const char *date;             /* date of the analysis, e.g.
                                     "2024-05-01 12:00 UTC" */
    const ingest_recording *rec;  /* converted to SI (ingest_gear_apply), with
                                     the flags of ingest_channel_stats_compute */
    const ingest_gear *gear;
    const ingest_channel_stats *stats; /* [rec->n_channels] */
    const ingest_time_result *time;    /* [rec->n_timebases] */
    const ingest_time_params *time_params; /* used for time, NULL: defaults */
    const ident_analysis *an;     /* the analysis of rec (ident_analysis_run) */
    const ident_landing *landing; /* landing events, or NULL (not shown) */
    const ident_landing_params *landing_params; /* used, NULL: defaults */
    const char *const *files;     /* [nfiles] further files of the output
                                     directory (names relative to it), listed
                                     in the report; may be NULL */
    size_t nfiles;
    /* Progress of the figures and documents, or NULL (e.g. shimmy_progress). */
    void (*progress)(const char *what, double fraction);
    /* Provenance for the title block (NULL or "": not shown): the command
     * line, the SHA-256 of the recording and of the gear file (hex). */
    const char *command_line, *recording_sha256, *gear_sha256;
    /* A gear model's modes at the main event's speed (`analyse --model`), or
     * NULL: they join the event's stability-circle figure and a table
     * "predicted against measured". */
    const struct report_prediction *prediction;
} report_analysis;

/* The modes of a gear model at a speed (borrowed). */
typedef struct report_prediction {
    const char *model_path;         /* shown */
    double v_mps;                   /* speed of the modes (the main event's) */
    const model_gear_mode *modes;   /* [n_modes], Im >= 0 (model_gear_modes) */
    size_t n_modes;
} report_prediction;

/*
 * Writes the figures and both documents into the existing directory dir
 * (figures/ is created in it). p may be NULL (defaults). Every file is
 * written atomically; on failure the files written so far stay (the caller
 * builds into a temporary directory). Errors: invalid input (message names
 * it), SHIMMY_ERR_IO (with the path), those of the figure library.
 */
shimmy_status report_analysis_write(const report_analysis *in,
                                    const report_analysis_params *p, const char *dir,
                                    char *err, size_t errlen);

/* The main event of the analysis: the first event whose verdict is the
 * recording's verdict; -1 when there is none. */
long report_analysis_main_event(const ident_char_result *r);

/*
 * The whole output directory of `shimmy analyse` from an investigation
 * (identify/investigation.h), written into the open transaction dir
 * (common/adir.h; the caller commits or aborts it):
 *   characteristics.csv  ident_char_write_csv
 *   motion.mat           ident_motion_write
 *   report.html, report.pdf, figures/   report_analysis_write
 *   summary.json         ident_investigation_summary_json plus "report"
 *                        (the report's files: html, pdf, figures in order,
 *                        characteristics, motion)
 * pred: a gear model's modes for the report (`analyse --model`), or NULL.
 * p may be NULL (defaults); progress may be NULL. Errors name the file.
 */
shimmy_status report_investigation_write(const ident_investigation *inv,
                                         const report_prediction *pred,
                                         const report_analysis_params *p,
                                         const shimmy_adir *dir,
                                         void (*progress)(const char *what, double fraction),
                                         char *err, size_t errlen);

/* Writes a JSON document (indented, keys in insertion order, reals with 15
 * significant digits) atomically to path ("-": stdout). */
struct json_t;
shimmy_status report_write_json(const struct json_t *root, const char *path, char *err,
                                size_t errlen);

/* ======================================================================
 * The comparison report of `shimmy compare`
 * ======================================================================
 *
 * A measured event against its simulation (thesis section 6.2), from the
 * two analyses and their comparison (identify/compare.h):
 *   figures/NN_name.png and .svg   stability (both window sets on one
 *                                  stability-circle plot with the W = 0
 *                                  circles of the reference model at each
 *                                  side's median wavelength), axle_motion
 *                                  (overlaid y_c, psi and the yaw envelopes
 *                                  of the alignment), characteristics
 *                                  (f, lambda/a, eta/a, xi per window of
 *                                  both sides against time: figures 6.11
 *                                  and 6.19 on one set of axes),
 *                                  differences (per window pair)
 *   report.pdf, report.html        title block naming both recordings and
 *                                  gear files, the summary paragraph, the
 *                                  table of differences per event pair, the
 *                                  Sprague & Geers table with its formulas
 *                                  and window, the figures, the method
 * A figure without data is left out.
 */

struct ident_comparison;

/* What the report is made of (all borrowed). */
typedef struct report_comparison {
    const char *measured_path, *measured_gear;   /* as given (shown only) */
    const char *simulated_path, *simulated_gear;
    const char *date;                            /* e.g. "2024-05-01 12:00 UTC" */
    const ident_analysis *measured, *simulated;
    const struct ident_comparison *cmp;          /* ident_compare of the two */
    const char *const *files;                    /* further files of the
                                                    directory, listed; may be NULL */
    size_t nfiles;
    void (*progress)(const char *what, double fraction); /* or NULL */
} report_comparison;

/*
 * Writes the figures and both documents into the existing directory dir
 * (figures/ is created in it). Each file is written atomically; on failure
 * the files written so far stay (the caller builds into a temporary
 * directory). Errors: missing input, SHIMMY_ERR_IO with the path, those of
 * the figure library.
 */
shimmy_status report_comparison_write(const report_comparison *in, const char *dir, char *err,
                                      size_t errlen);

#endif /* SHIMMY_REPORT_H */
