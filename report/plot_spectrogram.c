/*
 * plot_spectrogram.c - time x frequency image with a colour bar and overlaid
 * curves (wheel-rotation frequency and its harmonics).
 */
#include "report/report_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <plplot.h>

#define MAX_CELLS 4000000.0
#define DEFAULT_SPAN_DB 60.0

static int range_ok(double lo, double hi)
{
    return (isnan(lo) && isnan(hi)) || (isfinite(lo) && isfinite(hi) && lo < hi);
}

/* Frequency bins shown: j0..j1 inclusive; returns 0 when the band is empty. */
static int band(const report_spectrogram *sp, size_t *j0, size_t *j1)
{
    *j0 = 0;
    *j1 = sp->nf - 1;
    if (isnan(sp->fmin))
        return 1;
    int found = 0;
    for (size_t j = 0; j < sp->nf; j++) {
        double f = sp->f0 + (double)j * sp->df;
        if (f < sp->fmin || f > sp->fmax)
            continue;
        if (!found)
            *j0 = j;
        *j1 = j;
        found = 1;
    }
    return found && *j1 > *j0;
}

shimmy_status rp_check_spectrogram(const report_spectrogram *sp, char *err, size_t errlen)
{
    if (sp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "spectrogram: no description");
    if (rp_check_text("spectrogram: title", sp->title, 0, err, errlen) ||
        rp_check_text("spectrogram: x label", sp->xlabel, 0, err, errlen) ||
        rp_check_text("spectrogram: y label", sp->ylabel, 0, err, errlen) ||
        rp_check_text("spectrogram: colour-bar label", sp->zlabel, 1, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (sp->z == NULL || sp->nt < 2 || sp->nf < 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "spectrogram: %zu x %zu bins (at least 2 x 2 needed)", sp->nt,
                           sp->nf);
    if ((double)sp->nt * (double)sp->nf > MAX_CELLS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "spectrogram: %zu x %zu bins (at most %.0f; decimate first)",
                           sp->nt, sp->nf, MAX_CELLS);
    if (!(isfinite(sp->t0) && isfinite(sp->dt) && sp->dt > 0.0 && isfinite(sp->f0) &&
          isfinite(sp->df) && sp->df > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "spectrogram: axes t0 %g dt %g f0 %g df %g (finite, dt, df > 0)",
                           sp->t0, sp->dt, sp->f0, sp->df);
    if (!range_ok(sp->fmin, sp->fmax) || !range_ok(sp->zmin, sp->zmax))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "spectrogram: frequency or colour range is not NaN/NaN or lo < hi");
    if (sp->cmap != REPORT_CMAP_VIRIDIS && sp->cmap != REPORT_CMAP_GREY)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "spectrogram: unknown colormap %d",
                           (int)sp->cmap);
    size_t j0, j1;
    if (!band(sp, &j0, &j1))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "spectrogram: fewer than 2 frequency bins in [%g, %g] Hz",
                           sp->fmin, sp->fmax);
    size_t finite = 0;
    for (size_t i = 0; i < sp->nt; i++)
        for (size_t j = j0; j <= j1; j++)
            finite += isfinite(sp->z[i * sp->nf + j]) != 0;
    if (finite == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "spectrogram: no finite data in the displayed band");
    if (sp->nlines > 0 && sp->lines == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "spectrogram: lines missing");
    if (sp->nlines > RP_MAX_LEGEND)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "spectrogram: %zu lines (at most %d)",
                           sp->nlines, RP_MAX_LEGEND);
    for (size_t i = 0; i < sp->nlines; i++) {
        char where[48];
        snprintf(where, sizeof where, "spectrogram: line %zu", i + 1);
        if (rp_check_curve(&sp->lines[i], where, err, errlen))
            return SHIMMY_ERR_INVALID;
    }
    return SHIMMY_OK;
}

shimmy_status rp_draw_spectrogram(const report_spectrogram *sp, rp_ctx *c)
{
    const double W = c->w_mm, H = c->h_mm, ch = c->ch_mm;
    size_t j0, j1;
    band(sp, &j0, &j1);
    size_t nfb = j1 - j0 + 1;

    double zmin = sp->zmin, zmax = sp->zmax;
    if (!isfinite(zmin)) {
        double span = sp->z_span > 0.0 && isfinite(sp->z_span) ? sp->z_span : DEFAULT_SPAN_DB;
        zmax = -HUGE_VAL;
        for (size_t i = 0; i < sp->nt; i++)
            for (size_t j = j0; j <= j1; j++)
                if (isfinite(sp->z[i * sp->nf + j]) && sp->z[i * sp->nf + j] > zmax)
                    zmax = sp->z[i * sp->nf + j];
        zmin = zmax - span;
    }

    /* Clamped copy (no data -> lowest colour) addressed as PLplot's matrix. */
    double *img = rp_alloc(c, sp->nt * nfb * sizeof *img);
    const double **rows = rp_alloc(c, sp->nt * sizeof *rows);
    if (img == NULL || rows == NULL)
        return SHIMMY_ERR_NOMEM;
    for (size_t i = 0; i < sp->nt; i++) {
        for (size_t j = 0; j < nfb; j++) {
            double v = sp->z[i * sp->nf + j0 + j];
            img[i * nfb + j] = !isfinite(v) || v < zmin ? zmin : v > zmax ? zmax : v;
        }
        rows[i] = img + i * nfb;
    }

    double tlo = sp->t0 - 0.5 * sp->dt, thi = sp->t0 + ((double)sp->nt - 0.5) * sp->dt;
    double flo = sp->f0 + ((double)j0 - 0.5) * sp->df;
    double fhi = sp->f0 + ((double)j1 + 0.5) * sp->df;

    rp_legend lg;
    memset(&lg, 0, sizeof lg);
    for (size_t i = 0; i < sp->nlines; i++) {
        const report_curve *cv = &sp->lines[i];
        int st = cv->style >= 0 ? cv->style : (int)i + 1; /* style 0 (blue) hides in viridis */
        rp_legend_line(&lg, cv->label, st, cv->draw != REPORT_DRAW_POINTS,
                       cv->draw != REPORT_DRAW_LINE);
    }
    double title_h = sp->title != NULL && sp->title[0] != '\0' ? 1.6 * ch + 2.0 : 2.0;
    double left = 22.0, right = 34.0, bottom = 14.0;
    int legend_cols = 1;
    double legend_h = rp_legend_fit(c, &lg, W - left - right, &legend_cols);
    double top = title_h + legend_h + 2.0;

    rp_viewport(c, left, W - right, bottom, H - top);
    plwind(tlo, thi, flo, fhi);
    rp_colormap(sp->cmap);
    plimage(rows, (PLINT)sp->nt, (PLINT)nfb, tlo, thi, flo, fhi, zmin, zmax, tlo, thi, flo,
            fhi);

    for (size_t i = 0; i < sp->nlines; i++) {
        const report_curve *cv = &sp->lines[i];
        int st = cv->style >= 0 ? cv->style : (int)i + 1;
        /* a white halo under each line keeps it visible on dark and light cells */
        plcol0(RP_WHITE);
        pllsty(1);
        rp_width(c, 3.2);
        if (cv->draw != REPORT_DRAW_POINTS)
            rp_polyline(cv->x, cv->y, cv->n);
        rp_curve(c, cv, st);
    }
    plcol0(RP_BLACK);
    rp_width(c, 0.75);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    rp_mtex("l", 4.2, 0.5, 0.5, sp->ylabel != NULL && sp->ylabel[0] ? sp->ylabel
                                                                      : "frequency (Hz)");
    rp_mtex("b", 3.4, 0.5, 0.5, sp->xlabel != NULL && sp->xlabel[0] ? sp->xlabel
                                                                     : "time (s)");
    if (lg.n > 0)
        rp_legend_draw(c, &lg, 1, legend_cols, 0.0, 0.5);

    /* colour bar right of the image */
    {
        PLFLT vx0, vx1, vy0, vy1;
        plgvpd(&vx0, &vx1, &vy0, &vy1);
        double vw_mm = (vx1 - vx0) * W, vh_mm = (vy1 - vy0) * H;
        PLFLT cw = 0.0, chh = 0.0;
        PLINT label_opt = PL_COLORBAR_LABEL_RIGHT;
        char zlabel[2 * REPORT_MAX_LABEL + 2];
        size_t k = 0;
        for (size_t i = 0; sp->zlabel[i] != '\0' && k + 2 < sizeof zlabel; i++) {
            if (sp->zlabel[i] == '#')
                zlabel[k++] = '#';
            zlabel[k++] = sp->zlabel[i];
        }
        zlabel[k] = '\0';
        const char *labels[1] = {zlabel};
        const char *axis_opts[1] = {"bcvtm"};
        PLFLT ticks[1] = {0.0};
        PLINT sub_ticks[1] = {0};
        PLINT n_values[1] = {2};
        PLFLT vals[2] = {zmin, zmax};
        const PLFLT *values[1] = {vals};
        rp_charsize(c, 0.9);
        plcolorbar(&cw, &chh, PL_COLORBAR_IMAGE | PL_COLORBAR_LABEL_RIGHT,
                   PL_POSITION_VIEWPORT | PL_POSITION_INSIDE | PL_POSITION_LEFT |
                       PL_POSITION_TOP,
                   1.0 + 3.0 / vw_mm, 0.0, 4.0 / vw_mm, 1.0, RP_WHITE, RP_BLACK, 1, 0.0, 0.0, 0, 0.0, 1, &label_opt,
                   labels, 1, axis_opts, ticks, sub_ticks, n_values, values);
        (void)vh_mm;
        rp_charsize(c, 1.0);
    }
    if (sp->title != NULL && sp->title[0] != '\0') {
        rp_viewport(c, 0.0, W, H - title_h, H);
        plwind(0.0, 1.0, 0.0, 1.0);
        plcol0(RP_BLACK);
        rp_charsize(c, 1.15);
        rp_ptex(0.5, 0.45, 1.0, 0.0, 0.5, sp->title);
        rp_charsize(c, 1.0);
    }
    return SHIMMY_OK;
}
