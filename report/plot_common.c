/*
 * plot_common.c - PLplot stream setup guarded against PLplot's exit(), the
 * palette and style sequence, and small drawing helpers shared by the figure
 * kinds.
 *
 * Why the guard: PLplot reports fatal errors through plexit(), which calls a
 * user handler and then exit(). A library must not exit, so the handler
 * installed here longjmps back into rp_run(), which ends the stream and
 * returns SHIMMY_ERR_IO. PLplot's handlers take no user data, so the guard of
 * the figure being drawn is reached through one file-static pointer (PLplot
 * is single-threaded anyway; see report.h).
 */
#include "report/report_internal.h"

#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <plplot.h>

/* ---------------------------------------------------------------------- */
/* The guard                                                              */
/* ---------------------------------------------------------------------- */

typedef struct rp_guard {
    jmp_buf jb;
    int armed;       /* plexit may longjmp to jb */
    int failed;      /* plexit was called */
    int warned;      /* plabort was called */
    char msg[256];   /* first message */
} rp_guard;

static rp_guard *g_guard; /* the figure being drawn (PLplot passes no user data) */

static void guard_note(const char *msg)
{
    if (g_guard != NULL && g_guard->msg[0] == '\0')
        snprintf(g_guard->msg, sizeof g_guard->msg, "%s", msg != NULL ? msg : "");
}

static int on_plexit(PLCHAR_VECTOR msg)
{
    if (g_guard != NULL && g_guard->armed) {
        guard_note(msg);
        g_guard->failed = 1;
        g_guard->armed = 0;
        longjmp(g_guard->jb, 1);
    }
    return 1;
}

static void on_plabort(PLCHAR_VECTOR msg)
{
    if (g_guard != NULL) {
        guard_note(msg);
        g_guard->warned = 1;
    }
}

/* Style sequence: Okabe-Ito colours (distinguishable by colour-blind
 * readers) with dash patterns and markers for black-and-white, then four
 * more (sky blue, purple, brown, grey) with PLplot's remaining dashes
 * (it has eight) and open markers: the ten (colour, dash, marker) triples
 * differ pairwise, so `circles` tells all ten tyre models apart. */
static const int style_rgb[RP_NSTYLES][3] = {
    {0, 114, 178}, {213, 94, 0},  {0, 158, 115},  {204, 121, 167}, {230, 159, 0},
    {0, 0, 0},     {86, 180, 233}, {117, 64, 160}, {140, 86, 45},   {120, 120, 120},
};
static const int style_dash[RP_NSTYLES] = {1, 2, 3, 4, 5, 6, 7, 8, 2, 3};
static const char *const style_marker[RP_NSTYLES] = {"●", "■", "▲", "◆", "▼",
                                                     "✚", "○", "□", "△", "◇"};

static void set_palette(void)
{
    plscmap0n(RP_NCOL0);
    plscol0(RP_WHITE, 255, 255, 255);
    plscol0(RP_BLACK, 0, 0, 0);
    plscol0(RP_GREY, 90, 90, 90);
    plscol0(RP_GRID, 200, 200, 200);
    plscol0(RP_SHADE, 215, 215, 215);
    for (int i = 0; i < RP_NSTYLES; i++)
        plscol0(RP_STYLE0 + i, style_rgb[i][0], style_rgb[i][1], style_rgb[i][2]);
    plscol0a(RP_UNSTABLE, 213, 94, 0, 0.13);
    plscol0(RP_BOXBG, 245, 245, 245);
    plscol0(RP_HATCH, 110, 110, 110);
}

static shimmy_status draw_kind(const report_figure *fig, rp_ctx *c)
{
    switch (fig->kind) {
    case REPORT_FIG_TIMESERIES: return rp_draw_timeseries(fig->u.timeseries, c);
    case REPORT_FIG_SPECTROGRAM: return rp_draw_spectrogram(fig->u.spectrogram, c);
    case REPORT_FIG_POLAR: return rp_draw_polar(fig->u.polar, c);
    case REPORT_FIG_BARS: return rp_draw_bars(fig->u.bars, c);
    case REPORT_FIG_LAYOUT: return rp_draw_layout(fig->u.layout, c);
    }
    return SHIMMY_ERR_INVALID;
}

static int device_available(const char *name)
{
    enum { MAXDEV = 128 };
    const char *menu[MAXDEV], *devs[MAXDEV];
    PLCHAR_VECTOR *pm = menu, *pd = devs;
    int n = MAXDEV;
    plgDevs(&pm, &pd, &n);
    for (int i = 0; i < n && i < MAXDEV; i++)
        if (devs[i] != NULL && strcmp(devs[i], name) == 0)
            return 1;
    return 0;
}

shimmy_status rp_run(const report_figure *fig, const rp_target *target, double w_mm,
                     double h_mm, char *err, size_t errlen)
{
    if (!device_available(target->device))
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "the PLplot device '%s' is not installed (plplot-driver-cairo)",
                           target->device);
    /* Static, not automatic: objects changed between setjmp and longjmp must
     * not live in this frame (their values would be indeterminate). */
    static rp_guard guard;
    static rp_ctx ctx;
    memset(&guard, 0, sizeof guard);
    memset(&ctx, 0, sizeof ctx);
    ctx.k = target->k;
    ctx.w_mm = w_mm;
    ctx.h_mm = h_mm;
    ctx.ch_mm = 3.2; /* 9 pt: the body text size of a printed A4 report */
    static shimmy_status draw_status;
    draw_status = SHIMMY_OK;

    PLINT prev = 0, strm = -1;
    plgstrm(&prev);
    plmkstrm(&strm);
    if (strm < 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "PLplot: no free plot stream");

    g_guard = &guard;
    plsexit(on_plexit);
    plsabort(on_plabort);
    if (setjmp(guard.jb) == 0) {
        guard.armed = 1;
        double pts_per_mm = 72.0 / 25.4;
        PLINT xl = (PLINT)lround(w_mm * pts_per_mm * target->k);
        PLINT yl = (PLINT)lround(h_mm * pts_per_mm * target->k);
        plsdev(target->device);
        if (target->file != NULL)
            plsfnam(target->file);
        plspage(0.0, 0.0, xl, yl, 0, 0);
        plscolbg(255, 255, 255);
        plinit();
        if (target->cairo != NULL)
            pl_cmd(PLESC_DEVINIT, target->cairo);
        set_palette();
        pladv(0);
        rp_charsize(&ctx, 1.0);
        rp_width(&ctx, 0.75);
        draw_status = draw_kind(fig, &ctx);
    }
    /* End the stream, also after a failure; a second plexit inside plend1
     * lands here with the guard disarmed. */
    if (setjmp(guard.jb) == 0) {
        guard.armed = 1;
        plend1();
    }
    guard.armed = 0;
    plsexit(NULL);
    plsabort(NULL);
    g_guard = NULL;
    plsstrm(prev);
    for (size_t i = 0; i < ctx.nscratch; i++)
        free(ctx.scratch[i]);
    ctx.nscratch = 0;

    if (guard.failed)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "PLplot failed: %s", guard.msg);
    if (draw_status == SHIMMY_OK && ctx.nomem)
        draw_status = SHIMMY_ERR_NOMEM;
    if (draw_status != SHIMMY_OK)
        return shimmy_errf(err, errlen, draw_status, "drawing the figure: %s",
                           shimmy_status_str(draw_status));
    if (guard.warned)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "PLplot: %s", guard.msg);
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------- */
/* Helpers                                                                */
/* ---------------------------------------------------------------------- */

void *rp_alloc(rp_ctx *c, size_t size)
{
    if (c->nscratch >= RP_MAX_SCRATCH)
        return NULL;
    void *p = calloc(1, size > 0 ? size : 1);
    if (p != NULL)
        c->scratch[c->nscratch++] = p;
    else
        c->nomem = 1;
    return p;
}

shimmy_status rp_check_text(const char *what, const char *s, int required, char *err,
                            size_t errlen)
{
    if (s == NULL || s[0] == '\0') {
        if (required)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s is missing", what);
        return SHIMMY_OK;
    }
    if (strlen(s) >= REPORT_MAX_LABEL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s is %zu bytes long (at most %d)", what, strlen(s),
                           REPORT_MAX_LABEL - 1);
    return SHIMMY_OK;
}

size_t rp_minmax(const double *v, size_t n, double *lo, double *hi)
{
    size_t count = 0;
    if (v == NULL)
        return 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i]))
            continue;
        if (count == 0 || v[i] < *lo)
            *lo = v[i];
        if (count == 0 || v[i] > *hi)
            *hi = v[i];
        count++;
    }
    return count;
}

void rp_pad(double *lo, double *hi, double frac)
{
    double span = *hi - *lo;
    if (!(span > 1e-300 * (fabs(*lo) + fabs(*hi)) && span > 0.0)) {
        double half = fabs(*lo) > 0.0 ? 0.1 * fabs(*lo) : 0.5;
        *lo -= half;
        *hi += half;
        return;
    }
    *lo -= frac * span;
    *hi += frac * span;
}

double rp_nice_step(double span, int target_ticks)
{
    if (!(span > 0.0) || target_ticks < 1)
        return 1.0;
    double raw = span / target_ticks;
    double p = pow(10.0, floor(log10(raw)));
    double m = raw / p;
    double nice = m < 1.5 ? 1.0 : m < 2.25 ? 2.0 : m < 3.5 ? 2.5 : m < 7.5 ? 5.0 : 10.0;
    return nice * p;
}

double rp_text_width_mm(const rp_ctx *c, const char *s, double scale)
{
    /* Average advance of DejaVu Sans is about 0.6 em; count UTF-8 characters. */
    size_t chars = 0;
    for (const unsigned char *p = (const unsigned char *)s; p != NULL && *p; p++)
        if ((*p & 0xC0) != 0x80)
            chars++;
    return 0.6 * c->ch_mm * scale * (double)chars;
}

void rp_viewport(const rp_ctx *c, double x0, double x1, double y0, double y1)
{
    plsvpa(x0 * c->k, x1 * c->k, y0 * c->k, y1 * c->k);
}

/* PLplot's cairo driver hands its font size in points to pango, whose cairo
 * font map lays text out at 96 dpi, so glyphs come out 96/72 larger than
 * PLplot's character height: ask for 72/96 of the wanted size. */
#define PANGO_DPI_FIX (72.0 / 96.0)

void rp_charsize(const rp_ctx *c, double scale)
{
    plschr(c->ch_mm * c->k * PANGO_DPI_FIX, scale);
}

void rp_width(const rp_ctx *c, double width_pt)
{
    plwidth(width_pt * c->k);
}

int rp_style_colour(int style)
{
    return RP_STYLE0 + (style < 0 ? 0 : style) % RP_NSTYLES;
}

int rp_style_dash(int style)
{
    return style_dash[(style < 0 ? 0 : style) % RP_NSTYLES];
}

const char *rp_style_marker(int style)
{
    return style_marker[(style < 0 ? 0 : style) % RP_NSTYLES];
}

void rp_style(const rp_ctx *c, int style)
{
    plcol0(rp_style_colour(style));
    pllsty(rp_style_dash(style));
    rp_width(c, 1.3);
}

void rp_colormap(report_colormap cmap)
{
    /* Viridis sampled at 5 points (its luminance rises monotonically). */
    static const double vpos[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
    static const double vr[5] = {68 / 255.0, 59 / 255.0, 33 / 255.0, 94 / 255.0, 253 / 255.0};
    static const double vg[5] = {1 / 255.0, 82 / 255.0, 145 / 255.0, 201 / 255.0, 231 / 255.0};
    static const double vb[5] = {84 / 255.0, 139 / 255.0, 140 / 255.0, 98 / 255.0, 37 / 255.0};
    static const double gpos[2] = {0.0, 1.0};
    static const double gv[2] = {1.0, 0.0};
    plscmap1n(256);
    if (cmap == REPORT_CMAP_GREY)
        plscmap1l(1, 2, gpos, gv, gv, gv, NULL);
    else
        plscmap1l(1, 5, vpos, vr, vg, vb, NULL);
}

/* Copies text doubling PLplot's escape character '#'. */
static void escape(const char *in, char *out, size_t outlen)
{
    size_t j = 0;
    for (size_t i = 0; in != NULL && in[i] != '\0' && j + 2 < outlen; i++) {
        if (in[i] == '#')
            out[j++] = '#';
        out[j++] = in[i];
    }
    out[j] = '\0';
}

void rp_mtex(const char *side, double disp, double pos, double just, const char *text)
{
    char buf[2 * REPORT_MAX_LABEL + 2];
    escape(text, buf, sizeof buf);
    plmtex(side, disp, pos, just, buf);
}

void rp_ptex(double x, double y, double dx, double dy, double just, const char *text)
{
    char buf[2 * REPORT_MAX_LABEL + 2];
    escape(text, buf, sizeof buf);
    plptex(x, y, dx, dy, just, buf);
}

void rp_polyline(const double *x, const double *y, size_t n)
{
    size_t i = 0;
    while (i < n) {
        while (i < n && !(isfinite(x[i]) && isfinite(y[i])))
            i++;
        size_t start = i;
        while (i < n && isfinite(x[i]) && isfinite(y[i]))
            i++;
        if (i - start >= 2)
            plline((PLINT)(i - start), x + start, y + start);
    }
}

void rp_curve(rp_ctx *c, const report_curve *cv, int style)
{
    rp_style(c, style);
    if (cv->draw != REPORT_DRAW_POINTS)
        rp_polyline(cv->x, cv->y, cv->n);
    pllsty(1);
    if (cv->y_lo != NULL && cv->y_hi != NULL) {
        rp_width(c, 0.8);
        for (size_t i = 0; i < cv->n; i++) {
            if (!(isfinite(cv->x[i]) && isfinite(cv->y_lo[i]) && isfinite(cv->y_hi[i])))
                continue;
            PLFLT xx = cv->x[i], lo = cv->y_lo[i], hi = cv->y_hi[i];
            plerry(1, &xx, &lo, &hi);
        }
    }
    /* Markers: every point, or for a line only its lone finite samples
     * (between breaks), which a polyline would not show. */
    rp_charsize(c, 0.75);
    const char *m = rp_style_marker(style);
    for (size_t i = 0; i < cv->n; i++) {
        if (!(isfinite(cv->x[i]) && isfinite(cv->y[i])))
            continue;
        if (cv->draw == REPORT_DRAW_LINE) {
            int before = i > 0 && isfinite(cv->x[i - 1]) && isfinite(cv->y[i - 1]);
            int after = i + 1 < cv->n && isfinite(cv->x[i + 1]) && isfinite(cv->y[i + 1]);
            if (before || after)
                continue;
        }
        PLFLT xx = cv->x[i], yy = cv->y[i];
        plstring(1, &xx, &yy, m);
    }
    rp_charsize(c, 1.0);
    rp_width(c, 0.75);
}

/* ---------------------------------------------------------------------- */
/* Legends                                                                */
/* ---------------------------------------------------------------------- */

void rp_legend_line(rp_legend *lg, const char *text, int style, int line, int marker)
{
    if (lg->n >= RP_MAX_LEGEND || text == NULL || text[0] == '\0')
        return;
    int i = lg->n++;
    lg->opt[i] = (line ? PL_LEGEND_LINE : 0) | (marker ? PL_LEGEND_SYMBOL : 0);
    lg->text[i] = text;
    lg->colour[i] = style >= 100 ? style - 100 : rp_style_colour(style);
    lg->dash[i] = style >= 100 ? 1 : rp_style_dash(style);
    lg->symbol[i] = style >= 100 ? "●" : rp_style_marker(style);
    lg->pattern[i] = 0;
}

void rp_legend_box(rp_legend *lg, const char *text, int colour, int pattern)
{
    if (lg->n >= RP_MAX_LEGEND || text == NULL || text[0] == '\0')
        return;
    for (int i = 0; i < lg->n; i++)
        if ((lg->opt[i] & PL_LEGEND_COLOR_BOX) && strcmp(lg->text[i], text) == 0)
            return; /* one entry per label */
    int i = lg->n++;
    lg->opt[i] = PL_LEGEND_COLOR_BOX;
    lg->text[i] = text;
    lg->colour[i] = colour;
    lg->dash[i] = 1;
    lg->symbol[i] = "";
    lg->pattern[i] = pattern;
}

/* Legend geometry in PLplot's units: text offset 0.8 character widths,
 * text scale 0.9, rows 1.9 character heights apart. */
#define LEG_TEXT_SCALE 0.9
#define LEG_SPACING 1.9
#define LEG_SAMPLE_MM 8.0

double rp_legend_entry_width_mm(const rp_ctx *c, const rp_legend *lg)
{
    double w = 0.0;
    for (int i = 0; i < lg->n; i++)
        w = fmax(w, rp_text_width_mm(c, lg->text[i], LEG_TEXT_SCALE));
    return lg->n > 0 ? w + LEG_SAMPLE_MM + 4.0 : 0.0;
}

double rp_legend_row_mm(const rp_ctx *c)
{
    return LEG_SPACING * LEG_TEXT_SCALE * c->ch_mm * PANGO_DPI_FIX;
}

double rp_legend_fit(const rp_ctx *c, const rp_legend *lg, double width_mm, int *ncolumns)
{
    double ew = rp_legend_entry_width_mm(c, lg);
    int cols = ew > 0.0 ? (int)(width_mm / ew) : 1;
    cols = cols < 1 ? 1 : cols > lg->n ? lg->n : cols;
    *ncolumns = cols;
    int rows = lg->n > 0 ? (lg->n + cols - 1) / cols : 0;
    return rows > 0 ? rows * rp_legend_row_mm(c) + 1.0 : 0.0;
}

double rp_legend_draw(const rp_ctx *c, const rp_legend *lg, int above, int ncolumns,
                      double dx_mm, double dy_mm)
{
    if (lg->n == 0)
        return 0.0;
    PLFLT vx0, vx1, vy0, vy1;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    double vw_mm = (vx1 - vx0) * c->w_mm, vh_mm = (vy1 - vy0) * c->h_mm;
    char texts[RP_MAX_LEGEND][2 * REPORT_MAX_LABEL + 2];
    const char *tp[RP_MAX_LEGEND];
    PLINT opt[RP_MAX_LEGEND], col[RP_MAX_LEGEND], dash[RP_MAX_LEGEND], pat[RP_MAX_LEGEND];
    PLINT textcol[RP_MAX_LEGEND], nsym[RP_MAX_LEGEND];
    PLFLT lw[RP_MAX_LEGEND], bscale[RP_MAX_LEGEND], bw[RP_MAX_LEGEND], sscale[RP_MAX_LEGEND];
    for (int i = 0; i < lg->n; i++) {
        escape(lg->text[i], texts[i], sizeof texts[i]);
        tp[i] = texts[i];
        opt[i] = lg->opt[i];
        col[i] = lg->colour[i];
        dash[i] = lg->dash[i];
        pat[i] = lg->pattern[i];
        textcol[i] = RP_BLACK;
        nsym[i] = 1;
        lw[i] = 1.3 * c->k;
        bscale[i] = 0.9;
        bw[i] = 0.5 * c->k;
        sscale[i] = 0.75;
    }
    PLFLT w = 0.0, h = 0.0;
    rp_charsize(c, 1.0);
    /* Right of the viewport, top-aligned: the inside top-left corner moved
     * right by 1 + dx. Above it, right-aligned: the inside bottom-right
     * corner moved up by 1 + dy (PLplot's outside corners sit diagonally). */
    PLINT pos = PL_POSITION_VIEWPORT | PL_POSITION_INSIDE |
                (above ? PL_POSITION_RIGHT | PL_POSITION_BOTTOM
                       : PL_POSITION_LEFT | PL_POSITION_TOP);
    double x = above ? dx_mm / vw_mm : 1.0 + dx_mm / vw_mm;
    double y = above ? 1.0 + dy_mm / vh_mm : dy_mm / vh_mm;
    int ncol = above ? (ncolumns > 0 ? ncolumns : lg->n) : 1;
    int nrow = (lg->n + ncol - 1) / ncol;
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_ROW_MAJOR, pos, x, y,
             LEG_SAMPLE_MM / vw_mm, RP_WHITE, RP_BLACK, 1, nrow, ncol, lg->n, opt, 0.8,
             LEG_TEXT_SCALE, LEG_SPACING, 0.0, textcol, tp, col, pat, bscale, bw, col, dash, lw,
             col, sscale, nsym, lg->symbol);
    pllsty(1);
    return h * vh_mm;
}
