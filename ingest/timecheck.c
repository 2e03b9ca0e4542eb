/* timecheck.c - checks a time base: explicit times strictly increasing,
 * gaps (an interval longer than gap_factor times the median) and jitter (RMS
 * deviation of the other intervals from the median, relative to it). */
#include "ingest/ingest.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ingest_time_params_init(ingest_time_params *p)
{
    p->gap_factor = 1.5;
    p->jitter_tol = 0.01;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

shimmy_status ingest_check_timebase(const ingest_timebase *tb,
                                    const ingest_time_params *p,
                                    ingest_time_result *res, char *err, size_t errlen)
{
    ingest_time_params def;
    if (p == NULL) {
        ingest_time_params_init(&def);
        p = &def;
    }
    if (!(p->gap_factor > 1.0) || !isfinite(p->gap_factor) || !(p->jitter_tol >= 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "time check: gap_factor %g must be > 1 and jitter_tol %g >= 0",
                           p->gap_factor, p->jitter_tol);
    ingest_time_result r;
    memset(&r, 0, sizeof r);
    r.median_dt_s = NAN;
    r.first_gap_s = NAN;
    const char *src = tb->source ? tb->source : "time";
    if (tb->t_s == NULL) {
        r.uniform = 1;
        if (tb->rate_hz > 0.0 && tb->n >= 2)
            r.median_dt_s = 1.0 / tb->rate_hz;
        /* gaps found in the file's times (filled with NaN rows) */
        r.n_gaps = tb->n_gaps;
        if (tb->n_gaps > 0) {
            r.first_gap_s = tb->first_gap_s;
            r.largest_gap_s = tb->largest_gap_s;
        }
        *res = r;
        return SHIMMY_OK;
    }
    const double *t = tb->t_s;
    for (size_t i = 0; i < tb->n; i++) {
        if (!isfinite(t[i]))
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "time '%s': sample %zu is %g (times must be finite)", src, i,
                               t[i]);
        if (i > 0 && !(t[i] > t[i - 1]))
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "time '%s' is not increasing at sample %zu (from 0): %.9g s after "
                               "%.9g s",
                               src, i, t[i], t[i - 1]);
    }
    if (tb->n < 2) {
        *res = r;
        return SHIMMY_OK;
    }
    size_t m = tb->n - 1;
    double *dt = malloc(m * sizeof *dt);
    if (dt == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < m; i++)
        dt[i] = t[i + 1] - t[i];
    qsort(dt, m, sizeof *dt, cmp_double);
    double med = m % 2 ? dt[m / 2] : 0.5 * (dt[m / 2 - 1] + dt[m / 2]);
    free(dt);
    r.median_dt_s = med;
    double limit = p->gap_factor * med, ss = 0.0;
    size_t used = 0;
    for (size_t i = 0; i < m; i++) {
        double d = t[i + 1] - t[i];
        if (d > limit) {
            if (r.n_gaps == 0)
                r.first_gap_s = t[i];
            r.n_gaps++;
            if (d > r.largest_gap_s)
                r.largest_gap_s = d;
        } else {
            ss += (d - med) * (d - med);
            used++;
        }
    }
    r.jitter = used > 0 ? sqrt(ss / (double)used) / med : 0.0;
    r.jitter_flag = r.jitter > p->jitter_tol;
    *res = r;
    return SHIMMY_OK;
}
