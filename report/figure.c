/*
 * figure.c - the figure description wrapper: checks, sizes, and rendering to
 * files (atomically), to SVG text and into a cairo context.
 */
#include "report/report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include <cairo.h>

#define DEFAULT_WIDTH_MM 170.0 /* the text width of an A4 page with 20 mm margins */
#define DEFAULT_DPI 150.0

static report_figure make(report_figure_kind kind)
{
    report_figure f;
    memset(&f, 0, sizeof f);
    f.kind = kind;
    return f;
}

report_figure report_figure_timeseries(const report_timeseries *ts)
{
    report_figure f = make(REPORT_FIG_TIMESERIES);
    f.u.timeseries = ts;
    return f;
}

report_figure report_figure_spectrogram(const report_spectrogram *sp)
{
    report_figure f = make(REPORT_FIG_SPECTROGRAM);
    f.u.spectrogram = sp;
    return f;
}

report_figure report_figure_polar(const report_polar *polar)
{
    report_figure f = make(REPORT_FIG_POLAR);
    f.u.polar = polar;
    return f;
}

report_figure report_figure_bars(const report_bars *bars)
{
    report_figure f = make(REPORT_FIG_BARS);
    f.u.bars = bars;
    return f;
}

report_figure report_figure_layout(const report_layout *layout)
{
    report_figure f = make(REPORT_FIG_LAYOUT);
    f.u.layout = layout;
    return f;
}

double rp_default_height_mm(const report_figure *fig)
{
    switch (fig->kind) {
    case REPORT_FIG_TIMESERIES: {
        size_t np = fig->u.timeseries != NULL ? fig->u.timeseries->npanels : 1;
        if (np < 1 || np > REPORT_MAX_PANELS)
            np = 1;
        return 36.0 + 40.0 * (double)np;
    }
    case REPORT_FIG_SPECTROGRAM: return 100.0;
    case REPORT_FIG_POLAR: return 130.0;
    case REPORT_FIG_LAYOUT: return 95.0;
    case REPORT_FIG_BARS: {
        size_t n = fig->u.bars != NULL ? fig->u.bars->n : 1;
        double h = 30.0 + 8.0 * (double)n;
        return h < 60.0 ? 60.0 : h > 250.0 ? 250.0 : h;
    }
    }
    return 100.0;
}

void report_figure_size(const report_figure *fig, double *width_mm, double *height_mm)
{
    *width_mm = fig->width_mm > 0.0 ? fig->width_mm : DEFAULT_WIDTH_MM;
    *height_mm = fig->height_mm > 0.0 ? fig->height_mm : rp_default_height_mm(fig);
}

shimmy_status report_figure_check(const report_figure *fig, char *err, size_t errlen)
{
    if (fig == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "no figure");
    /* 9 pt text needs room: smaller figures would overlap their labels */
    double min_w = fig->kind == REPORT_FIG_POLAR ? 120.0 : 100.0;
    double min_h = fig->kind == REPORT_FIG_POLAR ? 90.0 : 50.0;
    if (fig->kind == REPORT_FIG_TIMESERIES && fig->u.timeseries != NULL &&
        fig->u.timeseries->npanels > 1 && fig->u.timeseries->npanels <= REPORT_MAX_PANELS)
        min_h = 30.0 + 25.0 * (double)fig->u.timeseries->npanels;
    if (fig->width_mm != 0.0 && !(fig->width_mm >= min_w && fig->width_mm <= 400.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "figure width %g mm (expected 0 or %g to 400)", fig->width_mm, min_w);
    if (fig->height_mm != 0.0 && !(fig->height_mm >= min_h && fig->height_mm <= 400.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "figure height %g mm (expected 0 or %g to 400)", fig->height_mm,
                           min_h);
    if (fig->png_dpi != 0.0 && !(fig->png_dpi >= 50.0 && fig->png_dpi <= 600.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "PNG resolution %g dpi (expected 0 or 50 to 600)", fig->png_dpi);
    switch (fig->kind) {
    case REPORT_FIG_TIMESERIES: return rp_check_timeseries(fig->u.timeseries, err, errlen);
    case REPORT_FIG_SPECTROGRAM: return rp_check_spectrogram(fig->u.spectrogram, err, errlen);
    case REPORT_FIG_POLAR: return rp_check_polar(fig->u.polar, err, errlen);
    case REPORT_FIG_BARS: return rp_check_bars(fig->u.bars, err, errlen);
    case REPORT_FIG_LAYOUT: return rp_check_layout(fig->u.layout, err, errlen);
    }
    return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "unknown figure kind %d",
                       (int)fig->kind);
}

static const char *device_for(const char *path)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (dot == NULL || (slash != NULL && dot < slash))
        return NULL;
    if (strcasecmp(dot, ".svg") == 0)
        return "svgcairo";
    if (strcasecmp(dot, ".png") == 0)
        return "pngcairo";
    if (strcasecmp(dot, ".pdf") == 0)
        return "pdfcairo";
    return NULL;
}

/*
 * PNG: PLplot's extcairo device draws into a cairo image surface scaled from
 * points to pixels, so a PNG is the PDF/SVG figure at png_dpi (pngcairo would
 * instead shrink dash patterns and tick lengths, which PLplot sizes in device
 * millimetres, by the resolution factor).
 */
static shimmy_status render_png(const report_figure *fig, const char *file, double w,
                                double h, char *err, size_t errlen)
{
    double dpi = fig->png_dpi > 0.0 ? fig->png_dpi : DEFAULT_DPI;
    int wpx = (int)lround(w / 25.4 * dpi), hpx = (int)lround(h / 25.4 * dpi);
    cairo_surface_t *surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wpx, hpx);
    cairo_t *cr = cairo_create(surface);
    shimmy_status st = SHIMMY_OK;
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "cairo: %s",
                         cairo_status_to_string(cairo_status(cr)));
    if (st == SHIMMY_OK) {
        cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
        cairo_paint(cr);
        cairo_scale(cr, dpi / 72.0, dpi / 72.0);
        rp_target tg = {"extcairo", NULL, cr, 1.0};
        st = rp_run(fig, &tg, w, h, err, errlen);
    }
    cairo_destroy(cr);
    if (st == SHIMMY_OK) {
        cairo_surface_flush(surface);
        cairo_status_t cs = cairo_surface_write_to_png(surface, file);
        if (cs != CAIRO_STATUS_SUCCESS)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "writing the PNG: %s",
                             cairo_status_to_string(cs));
    }
    cairo_surface_destroy(surface);
    return st;
}

/* Renders to a file by name (PLplot or cairo opens it) and checks it was
 * written. */
static shimmy_status render_to(const report_figure *fig, const char *device,
                               const char *file, char *err, size_t errlen)
{
    double w, h;
    report_figure_size(fig, &w, &h);
    shimmy_status st;
    if (strcmp(device, "pngcairo") == 0) {
        st = render_png(fig, file, w, h, err, errlen);
    } else {
        rp_target tg = {device, file, NULL, 1.0};
        st = rp_run(fig, &tg, w, h, err, errlen);
    }
    if (st != SHIMMY_OK)
        return st;
    FILE *fp = fopen(file, "rb");
    long size = -1;
    if (fp != NULL && fseek(fp, 0, SEEK_END) == 0)
        size = ftell(fp);
    if (fp != NULL)
        fclose(fp);
    if (size <= 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "the plot driver wrote no output");
    return SHIMMY_OK;
}

shimmy_status report_figure_render(const report_figure *fig, const char *path, char *err,
                                   size_t errlen)
{
    if (path == NULL || path[0] == '\0')
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "no output path for the figure");
    const char *device = device_for(path);
    if (device == NULL) {
        const char *dot = strrchr(path, '.');
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "%s: unknown figure format '%s' (expected .svg, .png or .pdf)",
                           path, dot != NULL ? dot : "");
    }
    shimmy_status st = report_figure_check(fig, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "%s", path);
        return st;
    }
    char *tmp = shimmy_temp_path_for(path, err, errlen);
    if (tmp == NULL)
        return SHIMMY_ERR_IO;
    st = render_to(fig, device, tmp, err, errlen);
    if (st == SHIMMY_OK)
        st = shimmy_rename_into(tmp, path, err, errlen);
    else
        shimmy_err_prefix(err, errlen, "%s", path);
    if (st != SHIMMY_OK)
        unlink(tmp);
    free(tmp);
    return st;
}

shimmy_status rp_figure_svg(const report_figure *fig, const char *near_path, char **svg,
                            size_t *len, char *err, size_t errlen)
{
    *svg = NULL;
    *len = 0;
    shimmy_status st = report_figure_check(fig, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    char *tmp = shimmy_temp_path_for(near_path, err, errlen);
    if (tmp == NULL)
        return SHIMMY_ERR_IO;
    st = render_to(fig, "svgcairo", tmp, err, errlen);
    FILE *fp = st == SHIMMY_OK ? fopen(tmp, "rb") : NULL;
    if (st == SHIMMY_OK && fp == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot read back the figure", tmp);
    if (fp != NULL) {
        long size = -1;
        if (fseek(fp, 0, SEEK_END) == 0)
            size = ftell(fp);
        rewind(fp);
        char *buf = size > 0 ? malloc((size_t)size + 1) : NULL;
        if (buf == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "reading back the figure");
        } else if (fread(buf, 1, (size_t)size, fp) != (size_t)size) {
            free(buf);
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "reading back the figure");
        } else {
            buf[size] = '\0';
            *svg = buf;
            *len = (size_t)size;
        }
        fclose(fp);
    }
    unlink(tmp);
    free(tmp);
    return st;
}

shimmy_status rp_figure_cairo(const report_figure *fig, void *cairo_context, char *err,
                              size_t errlen)
{
    shimmy_status st = report_figure_check(fig, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    double w, h;
    report_figure_size(fig, &w, &h);
    rp_target tg = {"extcairo", NULL, cairo_context, 1.0};
    return rp_run(fig, &tg, w, h, err, errlen);
}
