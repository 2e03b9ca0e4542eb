/*
 * stability_figures.c - the figures of report_stability.h, built from the
 * public figure descriptions of report.h.
 */
#include "report/report_stability.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/report.h"
#include "common/numeric.h"

#define MAX_MODES MODEL_GEAR_MAX_N

static shimmy_status nomem(char *err, size_t errlen)
{
    return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
}

/* A mode is drawn when it is oscillatory at some speed of the sweep. */
static int is_oscillatory(const model_gear_sweep *s, size_t k)
{
    for (size_t i = 0; i < s->n_speeds; i++)
        if (s->modes[i * s->n_modes + k].im > 0)
            return 1;
    return 0;
}

shimmy_status report_stability_speed(const model_gear_sweep *s, double speed_scale,
                                     const char *speed_label, const char *title,
                                     const char *path, char *err, size_t errlen)
{
    const size_t ns = s->n_speeds, nm = s->n_modes;
    double *x = malloc(ns * sizeof *x);
    double *f = malloc(ns * nm * sizeof *f), *d = malloc(ns * nm * sizeof *d);
    report_curve *cf = calloc(nm, sizeof *cf), *cd = calloc(nm, sizeof *cd);
    char (*labels)[32] = calloc(nm, sizeof *labels);
    shimmy_status st = SHIMMY_OK;
    if (!x || !f || !d || !cf || !cd || !labels) {
        st = nomem(err, errlen);
        goto done;
    }
    for (size_t i = 0; i < ns; i++)
        x[i] = s->v_mps[i] / speed_scale;
    size_t nc = 0;
    for (size_t k = 0; k < nm; k++) {
        if (!is_oscillatory(s, k))
            continue;
        double *fk = f + nc * ns, *dk = d + nc * ns;
        for (size_t i = 0; i < ns; i++) {
            const model_gear_mode *m = &s->modes[i * nm + k];
            fk[i] = m->im > 0 ? m->freq_hz : NAN;
            dk[i] = m->im > 0 ? 100 * m->damping : NAN;
        }
        snprintf(labels[nc], sizeof labels[nc], "mode %zu", k + 1);
        cf[nc] = (report_curve){labels[nc], x, fk, NULL, NULL, ns,
                                ns > 1 ? REPORT_DRAW_LINE : REPORT_DRAW_POINTS, (int)nc, 0};
        cd[nc] = cf[nc];
        cd[nc].y = dk;
        cd[nc].label = NULL;
        nc++;
    }
    if (nc == 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "no oscillatory mode to draw");
        goto done;
    }
    report_panel panels[2] = {
        {"damping ratio (%)", NULL, cd, nc, NULL, 0, NAN, NAN, NAN, NAN},
        {"frequency (Hz)", NULL, cf, nc, NULL, 0, NAN, NAN, NAN, NAN},
    };
    report_timeseries ts = {title, speed_label, panels, 2, NULL, 0, NAN, NAN};
    report_figure fig = report_figure_timeseries(&ts);
    st = report_figure_render(&fig, path, err, errlen);
done:
    free(x);
    free(f);
    free(d);
    free(cf);
    free(cd);
    free(labels);
    return st;
}

shimmy_status report_stability_modes(const model_gear *g, const model_gear_sweep *s,
                                     double speed_scale, const char *title, const char *path,
                                     char *err, size_t errlen)
{
    const size_t ns = s->n_speeds, nm = s->n_modes;
    model_tyre_ss ty;
    shimmy_status st = model_tyre_ss_build(g->tyre_model, g->a, g->sigma, g->t_p, NULL, &ty,
                                           err, errlen);
    if (st)
        return st;
    const double a = g->a;
    double *eta = malloc(ns * nm * sizeof *eta), *xi = malloc(ns * nm * sizeof *xi);
    double *tv = malloc(ns * nm * sizeof *tv);
    (void)0;
    if (!eta || !xi || !tv) {
        free(eta);
        free(xi);
        free(tv);
        return nomem(err, errlen);
    }
    /* mode by mode over the speeds, a break between modes (the path of a
     * mode's shape with speed, as figure 3.3) */
    double *eta2 = realloc(eta, (ns + 1) * nm * sizeof *eta);
    double *xi2 = realloc(xi, (ns + 1) * nm * sizeof *xi);
    double *tv2 = realloc(tv, (ns + 1) * nm * sizeof *tv);
    if (eta2)
        eta = eta2;
    if (xi2)
        xi = xi2;
    if (tv2)
        tv = tv2;
    if (!eta2 || !xi2 || !tv2) {
        free(eta);
        free(xi);
        free(tv);
        return nomem(err, errlen);
    }
    size_t np = 0;
    for (size_t k = 0; k < nm; k++) {
        if (!is_oscillatory(s, k))
            continue;
        for (size_t i = 0; i < ns; i++) {
            const model_gear_mode *m = &s->modes[i * nm + k];
            int ok = m->im > 0 && isfinite(m->eta_m);
            eta[np] = ok ? m->eta_m / a : NAN;
            xi[np] = ok ? m->xi_deg : NAN;
            tv[np] = s->v_mps[i] / speed_scale;
            np++;
        }
        eta[np] = xi[np] = tv[np] = NAN;
        np++;
    }
    /* circles: every mode at a single speed, else the least stable mode
     * (largest real part over the sweep) at up to four speeds */
    report_circle circles[12];
    char clab[12][80];
    size_t nc = 0;
    size_t worst = 0;
    double wre = -INFINITY;
    for (size_t k = 0; k < nm; k++)
        for (size_t i = 0; i < ns; i++) {
            const model_gear_mode *m = &s->modes[i * nm + k];
            if (m->im > 0 && m->re > wre) {
                wre = m->re;
                worst = k;
            }
        }
    for (size_t q = 0; q < 4 && nc < 12; q++) {
        size_t i = ns == 1 ? 0 : (ns - 1) * q / 3;
        if (q > 0 && ns == 1)
            break;
        for (size_t k = 0; k < nm && nc < 12; k++) {
            if (ns > 1 && k != worst)
                continue;
            const model_gear_mode *m = &s->modes[i * nm + k];
            if (!(m->im > 0) || !isfinite(m->wavelength_m))
                continue;
            double xc, yc, r;
            int inside;
            if (model_tyre_ss_circle(&ty, m->wavelength_m, &xc, &yc, &r, &inside) != 0)
                continue;
            snprintf(clab[nc], sizeof clab[nc], "mode %zu: λ = %.1fa (V = %.4g)", k + 1,
                     m->wavelength_m / a, s->v_mps[i] / speed_scale);
            circles[nc] = (report_circle){xc / a, yc / a, r / a, clab[nc], inside, (int)nc};
            nc++;
        }
    }
    report_polar pol = {.title = title,
                        .circles = circles,
                        .ncircles = nc,
                        .eta_over_a = eta,
                        .xi_deg = xi,
                        .t = ns > 1 ? tv : NULL,
                        .npoints = np,
                        .points_label = "modes at road level (path: speed)",
                        .t_label = "speed"};
    report_figure fig = report_figure_polar(&pol);
    st = report_figure_render(&fig, path, err, errlen);
    free(eta);
    free(xi);
    free(tv);
    return st;
}

shimmy_status report_stability_nyquist(const double *f_hz, const double complex *h, size_t n,
                                       const model_margins *m, const char *title,
                                       const char *path, char *err, size_t errlen)
{
    (void)f_hz;
    double *x = malloc((n + 361) * sizeof *x), *y = malloc((n + 361) * sizeof *y);
    if (!x || !y) {
        free(x);
        free(y);
        return nomem(err, errlen);
    }
    /* square root of the amplitude radially (thesis figure 2.29): the point
     * (-1, 0) and the unit circle stay where they are */
    for (size_t k = 0; k < n; k++) {
        double r = sqrt(cabs(h[k])), ph = carg(h[k]);
        x[k] = r * cos(ph);
        y[k] = r * sin(ph);
    }
    double *ux = x + n, *uy = y + n;
    for (int k = 0; k < 361; k++) {
        ux[k] = cos(k * SHIMMY_RAD_PER_DEG);
        uy[k] = sin(k * SHIMMY_RAD_PER_DEG);
    }
    static const double mx[1] = {-1.0}, my[1] = {0.0};
    char lab[160];
    snprintf(lab, sizeof lab, "open loop (gain margin %.3g dB, phase margin %.3g deg)",
             m->gain_margin_db, m->phase_margin_deg);
    report_curve curves[3] = {
        {lab, x, y, NULL, NULL, n, REPORT_DRAW_LINE, 0, 0},
        {"|H| = 1", ux, uy, NULL, NULL, 361, REPORT_DRAW_LINE, 2, 0},
        {"(-1, 0)", mx, my, NULL, NULL, 1, REPORT_DRAW_POINTS, 1, 0},
    };
    report_panel panel = {"Im, square root of the amplitude", NULL, curves, 3, NULL, 0,
                          NAN, NAN, NAN, NAN};
    report_timeseries ts = {title, "Re, square root of the amplitude", &panel, 1, NULL, 0,
                            NAN, NAN};
    report_figure fig = report_figure_timeseries(&ts);
    fig.height_mm = 150;
    shimmy_status st = report_figure_render(&fig, path, err, errlen);
    free(x);
    free(y);
    return st;
}

shimmy_status report_stability_map(const double *p1, size_t n1, const char *label1,
                                   const double *p2, size_t n2, const char *label2,
                                   const double *z, const char *title, const char *path,
                                   char *err, size_t errlen)
{
    if (n1 < 2 || n2 < 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "map: need >= 2 points per axis");
    double zmin = INFINITY, zmax = -INFINITY;
    for (size_t i = 0; i < n1 * n2; i++)
        if (isfinite(z[i])) {
            zmin = fmin(zmin, z[i]);
            zmax = fmax(zmax, z[i]);
        }
    if (!(zmax > zmin))
        zmax = zmin + 1;
    /* zero contour: interpolated crossings along both grid directions */
    size_t cap = 2 * n1 * n2;
    double *cx = malloc(cap * sizeof *cx), *cy = malloc(cap * sizeof *cy);
    if (!cx || !cy) {
        free(cx);
        free(cy);
        return nomem(err, errlen);
    }
    size_t nz = 0;
    for (size_t i = 0; i < n1; i++)
        for (size_t j = 0; j < n2; j++) {
            double a = z[i * n2 + j];
            if (j + 1 < n2) {
                double b = z[i * n2 + j + 1];
                if ((a > 0) != (b > 0) && isfinite(a) && isfinite(b)) {
                    cx[nz] = p1[i];
                    cy[nz++] = p2[j] + (p2[j + 1] - p2[j]) * a / (a - b);
                }
            }
            if (i + 1 < n1) {
                double b = z[(i + 1) * n2 + j];
                if ((a > 0) != (b > 0) && isfinite(a) && isfinite(b)) {
                    cx[nz] = p1[i] + (p1[i + 1] - p1[i]) * a / (a - b);
                    cy[nz++] = p2[j];
                }
            }
        }
    report_curve line = {"stability boundary (largest real part = 0)", cx, cy, NULL, NULL, nz,
                         REPORT_DRAW_POINTS, 1, 0};
    report_spectrogram sp = {title, label1, label2, "largest real part (1/s)", z, n1, n2,
                             p1[0], (p1[n1 - 1] - p1[0]) / (double)(n1 - 1),
                             p2[0], (p2[n2 - 1] - p2[0]) / (double)(n2 - 1), NAN, NAN,
                             zmin, zmax, NAN, REPORT_CMAP_VIRIDIS, nz ? &line : NULL, nz ? 1 : 0};
    report_figure fig = report_figure_spectrogram(&sp);
    shimmy_status st = report_figure_render(&fig, path, err, errlen);
    free(cx);
    free(cy);
    return st;
}
