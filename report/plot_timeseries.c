/*
 * plot_timeseries.c - stacked panels sharing the time axis (figures 6.5-6.11):
 * curves, error bars, shaded intervals, labelled vertical markers, optional
 * right axis; legends right of each panel.
 */
#include "report/report_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <plplot.h>

static int range_ok(double lo, double hi)
{
    return (isnan(lo) && isnan(hi)) || (isfinite(lo) && isfinite(hi) && lo < hi);
}

shimmy_status rp_check_curve(const report_curve *cv, const char *where, char *err,
                             size_t errlen)
{
    char what[96];
    snprintf(what, sizeof what, "%s: label", where);
    if (rp_check_text(what, cv->label, 0, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (cv->x == NULL || cv->y == NULL || cv->n == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: empty series (no samples)",
                           where);
    if ((cv->y_lo == NULL) != (cv->y_hi == NULL))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: error bars need both y_lo and y_hi", where);
    if (cv->draw != REPORT_DRAW_LINE && cv->draw != REPORT_DRAW_POINTS &&
        cv->draw != REPORT_DRAW_LINE_POINTS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: unknown draw mode %d",
                           where, (int)cv->draw);
    size_t finite = 0;
    for (size_t i = 0; i < cv->n; i++)
        finite += isfinite(cv->x[i]) && isfinite(cv->y[i]);
    if (finite == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: no finite data (all %zu samples are NaN or infinite)", where,
                           cv->n);
    return SHIMMY_OK;
}

static void curve_name(char *buf, size_t len, const char *prefix, size_t i,
                       const report_curve *cv)
{
    if (cv->label != NULL && cv->label[0] != '\0')
        snprintf(buf, len, "%scurve %zu ('%.40s')", prefix, i + 1, cv->label);
    else
        snprintf(buf, len, "%scurve %zu", prefix, i + 1);
}

shimmy_status rp_check_timeseries(const report_timeseries *ts, char *err, size_t errlen)
{
    if (ts == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "time series: no description");
    if (rp_check_text("time series: title", ts->title, 0, err, errlen) ||
        rp_check_text("time series: x label", ts->xlabel, 0, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (ts->panels == NULL || ts->npanels < 1 || ts->npanels > REPORT_MAX_PANELS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "time series: %zu panels (expected 1 to %d)", ts->npanels,
                           REPORT_MAX_PANELS);
    if (!range_ok(ts->xmin, ts->xmax))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "time series: x range [%g, %g] is not NaN/NaN or finite lo < hi",
                           ts->xmin, ts->xmax);
    if (ts->nmarkers > 0 && ts->markers == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "time series: markers missing");
    for (size_t m = 0; m < ts->nmarkers; m++) {
        char what[64];
        snprintf(what, sizeof what, "marker %zu: label", m + 1);
        if (!isfinite(ts->markers[m].x))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "marker %zu: position is not finite", m + 1);
        if (rp_check_text(what, ts->markers[m].label, 0, err, errlen))
            return SHIMMY_ERR_INVALID;
    }
    for (size_t p = 0; p < ts->npanels; p++) {
        const report_panel *pn = &ts->panels[p];
        char where[160], what[160];
        snprintf(what, sizeof what, "panel %zu: y label", p + 1);
        if (rp_check_text(what, pn->ylabel, 1, err, errlen))
            return SHIMMY_ERR_INVALID;
        snprintf(what, sizeof what, "panel %zu: right y label", p + 1);
        if (rp_check_text(what, pn->ylabel_right, 0, err, errlen))
            return SHIMMY_ERR_INVALID;
        if (pn->curves == NULL || pn->ncurves == 0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "panel %zu: no curves",
                               p + 1);
        if (pn->ncurves > RP_MAX_LEGEND / 2)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "panel %zu: %zu curves (at most %d)", p + 1, pn->ncurves,
                               RP_MAX_LEGEND / 2);
        if (!range_ok(pn->ymin, pn->ymax) || !range_ok(pn->yrmin, pn->yrmax))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "panel %zu: y range is not NaN/NaN or finite lo < hi", p + 1);
        int right = 0;
        for (size_t i = 0; i < pn->ncurves; i++) {
            char prefix[32];
            snprintf(prefix, sizeof prefix, "panel %zu: ", p + 1);
            curve_name(where, sizeof where, prefix, i, &pn->curves[i]);
            if (rp_check_curve(&pn->curves[i], where, err, errlen))
                return SHIMMY_ERR_INVALID;
            right |= pn->curves[i].right_axis != 0;
        }
        if (right && (pn->ylabel_right == NULL || pn->ylabel_right[0] == '\0'))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "panel %zu: a curve uses the right axis but it has no label",
                               p + 1);
        if (pn->nshades > 0 && pn->shades == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "panel %zu: shades missing",
                               p + 1);
        for (size_t s = 0; s < pn->nshades; s++) {
            const report_shade *sh = &pn->shades[s];
            if (!(isfinite(sh->x0) && isfinite(sh->x1) && sh->x0 < sh->x1))
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "panel %zu: shade %zu: [%g, %g] is not a finite interval",
                                   p + 1, s + 1, sh->x0, sh->x1);
            if (sh->style < 0 || sh->style > 2)
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "panel %zu: shade %zu: style %d (expected 0, 1 or 2)",
                                   p + 1, s + 1, sh->style);
            snprintf(what, sizeof what, "panel %zu: shade %zu: label", p + 1, s + 1);
            if (rp_check_text(what, sh->label, 0, err, errlen))
                return SHIMMY_ERR_INVALID;
        }
    }
    return SHIMMY_OK;
}

/* y range of the curves on one axis (error bars included). */
static void y_range(const report_panel *pn, int right, double fix_lo, double fix_hi,
                    double *lo, double *hi)
{
    if (isfinite(fix_lo)) {
        *lo = fix_lo;
        *hi = fix_hi;
        return;
    }
    size_t count = 0;
    for (size_t i = 0; i < pn->ncurves; i++) {
        const report_curve *cv = &pn->curves[i];
        if ((cv->right_axis != 0) != right)
            continue;
        const double *src[3] = {cv->y, cv->y_lo, cv->y_hi};
        for (int s = 0; s < 3; s++) {
            double a = 0.0, b = 0.0;
            if (rp_minmax(src[s], cv->n, &a, &b) == 0)
                continue;
            if (count == 0 || a < *lo)
                *lo = a;
            if (count == 0 || b > *hi)
                *hi = b;
            count++;
        }
    }
    if (count == 0) {
        *lo = 0.0;
        *hi = 1.0;
        return;
    }
    rp_pad(lo, hi, 0.05);
}

static int shade_pattern(int style)
{
    return style == 1 ? 3 : style == 2 ? 8 : 0; /* PLplot patterns: 45 deg, crossed */
}

static void draw_shade(const rp_ctx *c, const report_shade *sh, double xmin, double xmax,
                       double ylo, double yhi)
{
    double x0 = fmax(sh->x0, xmin), x1 = fmin(sh->x1, xmax);
    if (!(x1 > x0))
        return;
    PLFLT xs[4] = {x0, x1, x1, x0}, ys[4] = {ylo, ylo, yhi, yhi};
    plcol0(sh->style == 0 ? RP_SHADE : RP_HATCH);
    rp_width(c, 0.5);
    plpsty(shade_pattern(sh->style));
    plfill(4, xs, ys);
    plpsty(0);
}

/* x range over every panel; padded when points are drawn (so the first and
 * last point do not sit on the frame). */
static void x_range(const report_timeseries *ts, double *xmin, double *xmax)
{
    *xmin = ts->xmin;
    *xmax = ts->xmax;
    if (isfinite(*xmin))
        return;
    size_t count = 0;
    int points = 0;
    for (size_t p = 0; p < ts->npanels; p++)
        for (size_t i = 0; i < ts->panels[p].ncurves; i++) {
            const report_curve *cv = &ts->panels[p].curves[i];
            double a = 0.0, b = 0.0;
            if (rp_minmax(cv->x, cv->n, &a, &b) == 0)
                continue;
            points |= cv->draw != REPORT_DRAW_LINE;
            if (count == 0 || a < *xmin)
                *xmin = a;
            if (count == 0 || b > *xmax)
                *xmax = b;
            count++;
        }
    if (!(*xmax > *xmin))
        rp_pad(xmin, xmax, 0.0);
    else if (points)
        rp_pad(xmin, xmax, 0.04);
}

static int panel_has_right(const report_panel *pn)
{
    for (size_t i = 0; i < pn->ncurves; i++)
        if (pn->curves[i].right_axis)
            return 1;
    return 0;
}

static int curve_style(const report_curve *cv, size_t i)
{
    return cv->style >= 0 ? cv->style : (int)i;
}

/*
 * Layout, top to bottom: title, the top panel's legend, vertical-marker
 * labels, panel 1, (gap, legend, panel)..., x axis. Legends sit above their
 * panel, right-aligned, in as many columns as fit: they never hide data and
 * the panels keep the full width.
 */
shimmy_status rp_draw_timeseries(const report_timeseries *ts, rp_ctx *c)
{
    const double W = c->w_mm, H = c->h_mm, ch = c->ch_mm;
    const size_t np = ts->npanels;
    double xmin, xmax;
    x_range(ts, &xmin, &xmax);

    int any_right = 0;
    for (size_t p = 0; p < np; p++)
        any_right |= panel_has_right(&ts->panels[p]);
    const double left = 22.0, right = any_right ? 18.0 : 6.0, bottom = 14.0, gap = 3.0;
    const double plot_w = W - left - right;

    rp_legend lg[REPORT_MAX_PANELS];
    int lg_cols[REPORT_MAX_PANELS];
    double lg_h[REPORT_MAX_PANELS];
    for (size_t p = 0; p < np; p++) {
        const report_panel *pn = &ts->panels[p];
        memset(&lg[p], 0, sizeof lg[p]);
        for (size_t i = 0; i < pn->ncurves; i++) {
            const report_curve *cv = &pn->curves[i];
            char *text = NULL;
            if (cv->right_axis && cv->label != NULL && cv->label[0] != '\0') {
                size_t len = strlen(cv->label) + 16;
                text = rp_alloc(c, len);
                if (text != NULL)
                    snprintf(text, len, "%s (right axis)", cv->label);
            }
            rp_legend_line(&lg[p], text != NULL ? text : cv->label, curve_style(cv, i),
                           cv->draw != REPORT_DRAW_POINTS, cv->draw != REPORT_DRAW_LINE);
        }
        for (size_t s = 0; s < pn->nshades; s++)
            rp_legend_box(&lg[p], pn->shades[s].label,
                          pn->shades[s].style == 0 ? RP_SHADE : RP_HATCH,
                          shade_pattern(pn->shades[s].style));
        lg_h[p] = rp_legend_fit(c, &lg[p], plot_w, &lg_cols[p]);
    }

    /* Vertical-marker labels above the top panel, left-aligned at their line.
     * Placed from the rightmost marker leftwards, each in the lowest row where
     * it does not overlap: labels in lower rows then lie right of every
     * leader line that passes them, so no leader line crosses a label. */
    const double row_h = 0.85 * ch + 1.3;
    enum { MAXM = 64, MAXROWS = 4 };
    int mrow[MAXM], nrows = 0;
    double mx[MAXM], mw[MAXM];
    size_t nm = ts->nmarkers < MAXM ? ts->nmarkers : MAXM, order[MAXM];
    for (size_t m = 0; m < nm; m++) {
        order[m] = m;
        mrow[m] = -1;
        const report_vmarker *vm = &ts->markers[m];
        mx[m] = (vm->x - xmin) / (xmax - xmin) * plot_w; /* mm from the panel's left */
        mw[m] = vm->label != NULL ? rp_text_width_mm(c, vm->label, 0.85) + 0.8 : 0.0;
    }
    for (size_t i = 1; i < nm; i++) /* insertion sort by x */
        for (size_t j = i; j > 0 && mx[order[j - 1]] > mx[order[j]]; j--) {
            size_t tmp = order[j];
            order[j] = order[j - 1];
            order[j - 1] = tmp;
        }
    double row_start[MAXROWS];
    for (int r = 0; r < MAXROWS; r++)
        row_start[r] = HUGE_VAL;
    for (size_t k = nm; k-- > 0;) {
        size_t m = order[k];
        const report_vmarker *vm = &ts->markers[m];
        if (vm->label == NULL || vm->label[0] == '\0' || vm->x < xmin || vm->x > xmax)
            continue;
        int r = 0;
        while (r < MAXROWS - 1 && mx[m] + mw[m] + 1.0 > row_start[r])
            r++;
        mrow[m] = r;
        row_start[r] = mx[m];
        if (r + 1 > nrows)
            nrows = r + 1;
    }
    int has_title = ts->title != NULL && ts->title[0] != '\0';
    double title_h = has_title ? 1.6 * ch + 1.5 : 1.5;
    double marker_h = nrows > 0 ? nrows * row_h + 1.0 : 0.0;
    double top = title_h + lg_h[0] + marker_h + (lg_h[0] > 0.0 ? 1.0 : 0.0);
    double gaps = 0.0;
    for (size_t p = 1; p < np; p++)
        gaps += gap + lg_h[p];
    double ph = (H - top - bottom - gaps) / (double)np;

    double y1 = H - top; /* top of the current panel, mm from the bottom */
    for (size_t p = 0; p < np; p++) {
        const report_panel *pn = &ts->panels[p];
        if (p > 0)
            y1 -= gap + lg_h[p];
        double y0 = y1 - ph;
        int has_right = panel_has_right(pn);
        double ylo = 0.0, yhi = 1.0, yrlo = 0.0, yrhi = 1.0;
        y_range(pn, 0, pn->ymin, pn->ymax, &ylo, &yhi);
        y_range(pn, 1, pn->yrmin, pn->yrmax, &yrlo, &yrhi);

        rp_viewport(c, left, left + plot_w, y0, y1);
        plwind(xmin, xmax, ylo, yhi);
        for (size_t s = 0; s < pn->nshades; s++)
            draw_shade(c, &pn->shades[s], xmin, xmax, ylo, yhi);
        plcol0(RP_GRID);
        rp_width(c, 0.4);
        pllsty(1);
        plbox("g", 0.0, 0, "g", 0.0, 0);
        plcol0(RP_GREY);
        rp_width(c, 0.7);
        pllsty(3);
        for (size_t m = 0; m < ts->nmarkers; m++) {
            PLFLT xs[2] = {ts->markers[m].x, ts->markers[m].x}, ys[2] = {ylo, yhi};
            if (xs[0] >= xmin && xs[0] <= xmax)
                plline(2, xs, ys);
        }
        pllsty(1);
        for (size_t i = 0; i < pn->ncurves; i++)
            if (!pn->curves[i].right_axis)
                rp_curve(c, &pn->curves[i], curve_style(&pn->curves[i], i));
        plcol0(RP_BLACK);
        rp_width(c, 0.75);
        plbox(p + 1 == np ? "bcnst" : "bcst", 0.0, 0, has_right ? "bnstv" : "bcnstv", 0.0, 0);
        rp_mtex("l", 5.8, 0.5, 0.5, pn->ylabel);
        if (p + 1 == np)
            rp_mtex("b", 3.4, 0.5, 0.5,
                    ts->xlabel != NULL && ts->xlabel[0] ? ts->xlabel : "time (s)");
        if (has_right) {
            plwind(xmin, xmax, yrlo, yrhi);
            for (size_t i = 0; i < pn->ncurves; i++)
                if (pn->curves[i].right_axis)
                    rp_curve(c, &pn->curves[i], curve_style(&pn->curves[i], i));
            plcol0(RP_BLACK);
            rp_width(c, 0.75);
            plbox("", 0.0, 0, "cmstv", 0.0, 0);
            rp_mtex("r", 5.6, 0.5, 0.5, pn->ylabel_right);
        }
        rp_legend_draw(c, &lg[p], 1, lg_cols[p], 0.0, p == 0 ? marker_h + 0.5 : 0.5);

        if (p == 0 && nrows > 0) { /* marker labels with leader lines */
            rp_viewport(c, left, left + plot_w, y1, y1 + marker_h);
            plwind(0.0, plot_w, 0.0, marker_h); /* mm */
            for (size_t m = 0; m < nm; m++) {
                if (mrow[m] < 0)
                    continue;
                double base = 0.6 + mrow[m] * row_h;
                PLFLT xs[2] = {mx[m], mx[m]}, ys[2] = {0.0, base + 0.85 * ch};
                plcol0(RP_GREY);
                rp_width(c, 0.5);
                plline(2, xs, ys);
                plcol0(RP_BLACK);
                rp_charsize(c, 0.85);
                double tx = fmin(mx[m] + 0.8, W - left - mw[m] - 0.5); /* stay on the page */
                rp_ptex(tx, base + 0.5 * 0.85 * ch, 1.0, 0.0, 0.0, ts->markers[m].label);
                rp_charsize(c, 1.0);
            }
        }
        y1 = y0;
    }
    if (has_title) {
        rp_viewport(c, 0.0, W, H - title_h, H);
        plwind(0.0, 1.0, 0.0, 1.0);
        plcol0(RP_BLACK);
        rp_charsize(c, 1.15);
        rp_ptex(0.5, 0.45, 1.0, 0.0, 0.5, ts->title);
        rp_charsize(c, 1.0);
    }
    return SHIMMY_OK;
}
