/*
 * plot_bars.c - horizontal bar chart with value labels (robustness of the
 * verdict: per tyre model, the fraction of the tyre-parameter box with W > 0).
 */
#include "report/report_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <plplot.h>

#define MAX_BARS 40

shimmy_status rp_check_bars(const report_bars *b, char *err, size_t errlen)
{
    if (b == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "bar chart: no description");
    if (rp_check_text("bar chart: title", b->title, 0, err, errlen) ||
        rp_check_text("bar chart: x label", b->xlabel, 1, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (b->n < 1 || b->n > MAX_BARS || b->labels == NULL || b->values == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "bar chart: %zu bars (expected 1 to %d, with labels and values)",
                           b->n, MAX_BARS);
    for (size_t i = 0; i < b->n; i++) {
        char what[40];
        snprintf(what, sizeof what, "bar chart: label %zu", i + 1);
        if (rp_check_text(what, b->labels[i], 1, err, errlen))
            return SHIMMY_ERR_INVALID;
    }
    int range_nan = isnan(b->vmin) && isnan(b->vmax);
    if (!range_nan && !(isfinite(b->vmin) && isfinite(b->vmax) && b->vmin < b->vmax))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "bar chart: range [%g, %g] is not NaN/NaN or finite lo < hi",
                           b->vmin, b->vmax);
    if (b->decimals < -1 || b->decimals > 6)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "bar chart: %d decimals (expected -1 to 6)", b->decimals);
    return SHIMMY_OK;
}

shimmy_status rp_draw_bars(const report_bars *b, rp_ctx *c)
{
    const double W = c->w_mm, H = c->h_mm, ch = c->ch_mm;
    double vmin = isfinite(b->vmin) ? b->vmin : 0.0, vmax = isfinite(b->vmax) ? b->vmax : 1.0;
    int dec = b->decimals < 0 ? 2 : b->decimals;
    double label_w = 0.0;
    for (size_t i = 0; i < b->n; i++)
        label_w = fmax(label_w, rp_text_width_mm(c, b->labels[i], 1.0));
    double title_h = b->title != NULL && b->title[0] != '\0' ? 1.6 * ch + 2.0 : 3.0;
    double left = fmin(label_w + 5.0, 0.45 * W), right = 6.0 + 0.6 * ch * (dec + 3);
    double bottom = 13.0, top = title_h + 1.0;
    double n = (double)b->n;

    rp_viewport(c, left, W - right, bottom, H - top);
    plwind(vmin, vmax, 0.0, n);
    plcol0(RP_GRID);
    rp_width(c, 0.4);
    plbox("g", 0.0, 0, "", 0.0, 0);
    for (size_t i = 0; i < b->n; i++) {
        double yc = n - (double)i - 0.5, v = b->values[i];
        char text[48];
        if (isfinite(v)) {
            double end = fmin(fmax(v, vmin), vmax);
            PLFLT xs[4] = {vmin, end, end, vmin};
            PLFLT ys[4] = {yc - 0.32, yc - 0.32, yc + 0.32, yc + 0.32};
            plcol0(RP_STYLE0);
            plpsty(0);
            plfill(4, xs, ys);
            plcol0(RP_BLACK);
            rp_width(c, 0.6);
            PLFLT ox[5] = {vmin, end, end, vmin, vmin};
            PLFLT oy[5] = {yc - 0.32, yc - 0.32, yc + 0.32, yc + 0.32, yc - 0.32};
            plline(5, ox, oy);
            snprintf(text, sizeof text, "%.*f", dec, v);
            /* value just past the bar end; inside it, in white, when the bar
             * (nearly) fills the axis: text is clipped at the axis */
            if (end > vmax - 0.12 * (vmax - vmin)) {
                plcol0(RP_WHITE);
                rp_ptex(end - 0.012 * (vmax - vmin), yc, 1.0, 0.0, 1.0, text);
                plcol0(RP_BLACK);
            } else
                rp_ptex(end + 0.012 * (vmax - vmin), yc, 1.0, 0.0, 0.0, text);
        } else {
            plcol0(RP_BLACK);
            rp_ptex(vmin + 0.012 * (vmax - vmin), yc, 1.0, 0.0, 0.0, "n/a");
        }
        rp_mtex("lv", 0.8, yc / n, 1.0, b->labels[i]);
    }
    plcol0(RP_BLACK);
    rp_width(c, 0.75);
    plbox("bcnst", 0.0, 0, "bc", 0.0, 0);
    rp_mtex("b", 3.4, 0.5, 0.5, b->xlabel);
    if (b->title != NULL && b->title[0] != '\0') {
        rp_viewport(c, 0.0, W, H - title_h, H);
        plwind(0.0, 1.0, 0.0, 1.0);
        rp_charsize(c, 1.15);
        rp_ptex(0.5, 0.45, 1.0, 0.0, 0.5, b->title);
        rp_charsize(c, 1.0);
    }
    return SHIMMY_OK;
}
