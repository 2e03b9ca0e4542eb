/* analysis_util.c - memory, series reduction and small builders shared by
 * the investigation report's figures (analysis_internal.h). */
#include "report/analysis_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void *ra_alloc(ra_arena *a, size_t size)
{
    if (a->oom)
        return NULL;
    if (a->n == a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 64;
        void **p = realloc(a->p, cap * sizeof *p);
        if (p == NULL) {
            a->oom = 1;
            return NULL;
        }
        a->p = p;
        a->cap = cap;
    }
    void *b = calloc(1, size ? size : 1);
    if (b == NULL) {
        a->oom = 1;
        return NULL;
    }
    a->p[a->n++] = b;
    return b;
}

double *ra_doubles(ra_arena *a, size_t n)
{
    double *d = ra_alloc(a, (n ? n : 1) * sizeof *d);
    if (d != NULL)
        for (size_t i = 0; i < n; i++)
            d[i] = NAN;
    return d;
}

char *ra_printf(ra_arena *a, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int len = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (len < 0)
        return NULL;
    char *s = ra_alloc(a, (size_t)len + 1);
    if (s == NULL)
        return NULL;
    va_start(ap, fmt);
    vsnprintf(s, (size_t)len + 1, fmt, ap);
    va_end(ap);
    return s;
}

void ra_free(ra_arena *a)
{
    for (size_t i = 0; i < a->n; i++)
        free(a->p[i]);
    free(a->p);
    memset(a, 0, sizeof *a);
}

static int reduce(ra_arena *a, const double *x, const double *y, size_t n, double x0,
                  double x1, size_t ncols, int mean, ra_series *out)
{
    out->x = out->y = NULL;
    out->n = 0;
    size_t i0 = 0, i1 = n;
    while (i0 < n && !(x[i0] >= x0))
        i0++;
    while (i1 > i0 && !(x[i1 - 1] <= x1))
        i1--;
    size_t m = i1 - i0;
    if (m == 0)
        return 0;
    if (m <= 2 * ncols) {
        out->x = ra_doubles(a, m);
        out->y = ra_doubles(a, m);
        if (out->x == NULL || out->y == NULL)
            return -1;
        memcpy(out->x, x + i0, m * sizeof *x);
        memcpy(out->y, y + i0, m * sizeof *y);
        out->n = m;
        return 0;
    }
    out->x = ra_doubles(a, 3 * ncols);
    out->y = ra_doubles(a, 3 * ncols);
    if (out->x == NULL || out->y == NULL)
        return -1;
    double w = (x[i1 - 1] - x[i0]) / (double)ncols;
    size_t i = i0, k = 0;
    for (size_t b = 0; b < ncols && i < i1; b++) {
        double edge = b + 1 == ncols ? INFINITY : x[i0] + w * (double)(b + 1);
        size_t jmin = i1, jmax = i1, cnt = 0;
        double sx = 0.0, sy = 0.0;
        int broken = 0;
        for (; i < i1 && x[i] < edge; i++) {
            if (!isfinite(y[i])) {
                broken = 1;
                continue;
            }
            sx += x[i];
            sy += y[i];
            cnt++;
            if (jmin == i1 || y[i] < y[jmin])
                jmin = i;
            if (jmax == i1 || y[i] > y[jmax])
                jmax = i;
        }
        if (mean && cnt > 0) {
            out->x[k] = sx / (double)cnt;
            out->y[k++] = sy / (double)cnt;
        } else if (jmin != i1) {
            size_t first = jmin < jmax ? jmin : jmax, second = jmin < jmax ? jmax : jmin;
            out->x[k] = x[first];
            out->y[k++] = y[first];
            if (second != first) {
                out->x[k] = x[second];
                out->y[k++] = y[second];
            }
        }
        if (broken) {
            out->x[k] = x[i - 1];
            out->y[k++] = NAN;
        }
    }
    out->n = k;
    return 0;
}

int ra_reduce(ra_arena *a, const double *x, const double *y, size_t n, double x0, double x1,
              size_t ncols, ra_series *out)
{
    return reduce(a, x, y, n, x0, x1, ncols, 0, out);
}

int ra_reduce_mean(ra_arena *a, const double *x, const double *y, size_t n, double x0,
                   double x1, size_t ncols, ra_series *out)
{
    return reduce(a, x, y, n, x0, x1, ncols, 1, out);
}

int ra_add(ra_figs *fs, const char *stem, int section, report_figure fig, const char *caption)
{
    if (fs->n >= RA_MAX_FIGS)
        return -1;
    ra_fig *f = &fs->f[fs->n];
    f->stem = ra_printf(&fs->mem, "%s", stem);
    f->caption = caption;
    f->section = section;
    f->event = -1;
    f->fig = fig;
    if (f->stem == NULL || caption == NULL)
        return -1;
    fs->n++;
    return 0;
}

int ra_add_event(ra_figs *fs, const char *stem, long e, report_figure fig, const char *caption)
{
    if (ra_add(fs, stem, RA_SEC_EVENTS, fig, caption))
        return -1;
    fs->f[fs->n - 1].event = e;
    return 0;
}

void ra_event_range(const report_analysis *in, const report_analysis_params *p, double *x0,
                    double *x1)
{
    const ident_motion *m = &in->an->motion;
    const ident_char_result *r = &in->an->result;
    double t0 = m->t_s[0], t1 = m->t_s[m->n - 1];
    if (r->n_events == 0) {
        *x0 = t0;
        *x1 = t1;
        return;
    }
    double a = r->events[0].t_start_s, b = r->events[0].t_end_s;
    for (size_t e = 1; e < r->n_events; e++) {
        a = fmin(a, r->events[e].t_start_s);
        b = fmax(b, r->events[e].t_end_s);
    }
    *x0 = fmax(t0, a - p->event_margin_s);
    *x1 = fmin(t1, b + p->event_margin_s);
}

report_curve ra_curve(const char *label, const double *x, const double *y, size_t n,
                      report_draw draw, int style)
{
    report_curve c;
    memset(&c, 0, sizeof c);
    c.label = label;
    c.x = x;
    c.y = y;
    c.n = n;
    c.draw = draw;
    c.style = style;
    return c;
}

report_panel ra_panel(const char *ylabel, const report_curve *c, size_t n)
{
    report_panel p;
    memset(&p, 0, sizeof p);
    p.ylabel = ylabel;
    p.curves = c;
    p.ncurves = n;
    p.ymin = p.ymax = p.yrmin = p.yrmax = NAN;
    return p;
}

report_timeseries ra_series_fig(const char *title, const report_panel *p, size_t n)
{
    report_timeseries ts;
    memset(&ts, 0, sizeof ts);
    ts.title = title;
    ts.panels = p;
    ts.npanels = n;
    ts.xmin = ts.xmax = NAN;
    return ts;
}

const char *ra_wheel_name(ra_arena *a, const ident_motion *m, size_t k)
{
    const char *s = m->settings.wheels;
    for (size_t i = 0; i < k && s != NULL; i++) {
        s = strstr(s, ", ");
        if (s != NULL)
            s += 2;
    }
    if (s == NULL || *s == '\0' || strcmp(m->settings.wheels, "none") == 0)
        return ra_printf(a, "wheel %zu", k + 1);
    size_t len = strcspn(s, ",");
    return ra_printf(a, "%.*s", (int)len, s);
}

const char *ra_unit_text(ra_arena *a, const char *unit)
{
    if (unit == NULL)
        return NULL;
    char buf[128];
    size_t o = 0;
    for (const char *p = unit; *p && o + 4 < sizeof buf; p++) {
        if (p[0] == '^' && (p[1] == '2' || p[1] == '3') && !(p[2] >= '0' && p[2] <= '9')) {
            const char *sup = p[1] == '2' ? "\u00b2" : "\u00b3";
            memcpy(buf + o, sup, 2);
            o += 2;
            p++;
        } else
            buf[o++] = *p;
    }
    buf[o] = '\0';
    return ra_printf(a, "%s", buf);
}
