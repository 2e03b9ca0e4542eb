/*
 * timebase.c - explicit sample times made into uniform time bases
 * (ingest_timebase_regularise, rules in ingest.h and README.md, "Time
 * bases").
 *
 * The rate is not 1 / median interval: the median of rounded intervals is a
 * rounded value (1/1024 s printed with 4 decimals has intervals of 0.0009
 * and 0.0010 s, median 0.001 s: "1000 Hz"). Instead:
 *
 *  1. Gaps. An interval longer than 1.5 x the median interval plus one unit
 *     of the printed resolution is a gap (missing rows, a clock jump); the
 *     times between gaps are segments, each with consecutive sample indices.
 *  2. Rate. One interval dt for all segments, each with its own start, by
 *     least squares of t against the sample index (the pooled within-segment
 *     regression: dt = sum_j S_kt,j / sum_j S_kk,j). All samples count, so a
 *     rate from times rounded to q seconds is good to about q / (N dt) x the
 *     rate.
 *  3. Segments on one grid. Each segment after the first is placed at the
 *     grid index nearest to its fitted start; the missing rows become NaN
 *     samples of every channel, which the analysis treats as it treats empty
 *     cells: a break never filtered or integrated across. A start that is
 *     more than the tolerance off the grid (a clock jump that is not a whole
 *     number of intervals) is noted with its shift.
 *  4. Uniformity. Each residual t_i - (start_j + k dt) is judged against the
 *     printed resolution of that time (half a unit of its last printed digit
 *     is quantisation, not jitter). Within it, or within INGEST_JITTER_TOL of
 *     an interval (noted), the base becomes uniform (t_s freed). Beyond both
 *     it is jitter: the explicit times are kept, the base is marked jittered
 *     and the analysis refuses it naming the jitter and the tolerance.
 */
#include "common/numeric.h"
#include "ingest/ingest.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* An interval longer than this many median intervals is a gap. */
#define GAP_FACTOR 1.5
/* Rows inserted at gaps: at most this many times the rows read (plus
 * FILL_SLACK), so a clock jump of hours cannot ask for gigabytes. */
#define FILL_FACTOR 4.0
#define FILL_SLACK ((size_t)1 << 22)
/* A fitted rate within this many samples of drift over the record of an
 * integer rate is that integer. */
#define SNAP_SAMPLES 0.01

/* Resolution of times by decade: resolution_at without a log10 and a pow
 * per sample (the decade changes rarely along a time column). */
typedef struct res_cache {
    double lo, hi; /* |t| / unit in [lo, hi) has resolution q */
    double q;
} res_cache;

/* Resolution of time t (s) of base tb (see ingest_timebase.res_digits). */
static double resolution_at(const ingest_timebase *tb, double t)
{
    double q = tb->res_quantum_s;
    if (tb->res_digits > 0 && t != 0.0) {
        double unit = tb->res_unit_s > 0.0 ? tb->res_unit_s : 1.0;
        double e = floor(log10(fabs(t) / unit));
        double r = unit * pow(10.0, e - tb->res_digits + 1);
        q = r > q ? r : q;
    }
    return q;
}

static double resolution_cached(const ingest_timebase *tb, double t, res_cache *c)
{
    if (tb->res_digits <= 0 || t == 0.0)
        return resolution_at(tb, t);
    double unit = tb->res_unit_s > 0.0 ? tb->res_unit_s : 1.0, a = fabs(t) / unit;
    if (!(a >= c->lo && a < c->hi)) {
        double e = floor(log10(a));
        c->lo = pow(10.0, e);
        c->hi = c->lo * 10.0;
        c->q = resolution_at(tb, t);
    }
    return c->q;
}

/* Tolerance of a residual at time t in a segment of len samples: half the
 * resolution, plus the error of the fitted line itself (rounding errors of
 * RMS q / sqrt(12) give a line good to about 2 q / sqrt(12 len) at its ends;
 * 2 q / sqrt(len) is generous), plus what the arithmetic loses. */
static double tolerance_at(const ingest_timebase *tb, double t, double dt, size_t len)
{
    double q = resolution_at(tb, t);
    return q * (0.5 + 2.0 / sqrt((double)(len > 0 ? len : 1))) + 1e-7 * dt +
           16.0 * DBL_EPSILON * fabs(t);
}

typedef struct segment {
    size_t row;   /* first row */
    size_t len;   /* rows */
    double t_ref; /* t[row], the reference the sums are taken from */
    double mean_i, mean_t; /* means of the local index and of t - t_ref */
    double start; /* fitted time of its first row */
    long long k0; /* grid index of its first row */
} segment;

static void drop_note(ingest_recording *rec, const char *prefix)
{
    size_t n = strlen(prefix), o = 0;
    for (size_t i = 0; i < rec->n_notes; i++) {
        if (strncmp(rec->notes[i], prefix, n) == 0) {
            free(rec->notes[i]);
            continue;
        }
        rec->notes[o++] = rec->notes[i];
    }
    rec->n_notes = o;
}

/* Moves the samples of every channel on base b to their grid rows, NaN in
 * between. */
static shimmy_status fill_gaps(ingest_recording *rec, size_t b, const segment *seg,
                               size_t n_seg, size_t n_total, char *err, size_t errlen)
{
    for (size_t c = 0; c < rec->n_channels; c++) {
        ingest_channel *ch = &rec->channels[c];
        if (ch->timebase != b)
            continue;
        double *v = malloc(n_total * sizeof *v);
        unsigned char *fl = ch->flags != NULL ? calloc(n_total, 1) : NULL;
        if (v == NULL || (ch->flags != NULL && fl == NULL)) {
            free(v);
            free(fl);
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        }
        for (size_t i = 0; i < n_total; i++)
            v[i] = NAN;
        if (fl != NULL)
            memset(fl, INGEST_FLAG_MISSING, n_total);
        for (size_t j = 0; j < n_seg; j++) {
            memcpy(v + seg[j].k0, ch->samples + seg[j].row, seg[j].len * sizeof *v);
            if (fl != NULL)
                memcpy(fl + seg[j].k0, ch->flags + seg[j].row, seg[j].len);
        }
        free(ch->samples);
        free(ch->flags);
        ch->samples = v;
        ch->flags = fl;
        ch->nan_count += n_total - rec->timebases[b].n;
    }
    return SHIMMY_OK;
}

/* Orders doubles as unsigned integers (IEEE total order: -0 before +0). */
static uint64_t order_key(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return (u >> 63) ? ~u : u | (UINT64_C(1) << 63);
}

static double from_order_key(uint64_t k)
{
    uint64_t u = (k >> 63) ? k & ~(UINT64_C(1) << 63) : ~k;
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

double ingest_median_interval(const double *t, size_t n, int *oom)
{
    *oom = 0;
    if (n < 2)
        return NAN;
    size_t m = n - 1, k = m / 2;
    size_t *hist = malloc(((size_t)1 << 16) * sizeof *hist);
    if (hist == NULL) {
        *oom = 1;
        return NAN;
    }
    /* radix selection, 16 bits a pass from the top: the bucket holding the
     * k-th key, then the k-th within it, the intervals computed anew each
     * pass instead of kept */
    uint64_t prefix = 0, mask = 0;
    for (int shift = 48; shift >= 0; shift -= 16) {
        memset(hist, 0, ((size_t)1 << 16) * sizeof *hist);
        for (size_t i = 0; i < m; i++) {
            uint64_t key = order_key(t[i + 1] - t[i]);
            if ((key & mask) == prefix)
                hist[(key >> shift) & 0xffff]++;
        }
        size_t b = 0;
        while (hist[b] <= k)
            k -= hist[b++];
        prefix |= (uint64_t)b << shift;
        mask |= UINT64_C(0xffff) << shift;
    }
    free(hist);
    return from_order_key(prefix);
}

/* The segments of t at its gaps; *n_seg of them in *out (owned). */
static shimmy_status find_segments(const ingest_timebase *tb, segment **out, size_t *n_seg,
                                   char *err, size_t errlen)
{
    const double *t = tb->t_s;
    size_t n = tb->n, m = n - 1;
    int oom;
    double med = ingest_median_interval(t, n, &oom);
    if (oom)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    double res = resolution_at(tb, t[n - 1]);
    double limit = GAP_FACTOR * (med > res ? med : res) + res;
    size_t count = 1;
    for (size_t i = 0; i < m; i++)
        count += t[i + 1] - t[i] > limit;
    segment *seg = calloc(count, sizeof *seg);
    if (seg == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    size_t j = 0;
    seg[0].row = 0;
    for (size_t i = 0; i < m; i++)
        if (t[i + 1] - t[i] > limit) {
            seg[j].len = i + 1 - seg[j].row;
            seg[++j].row = i + 1;
        }
    seg[j].len = n - seg[j].row;
    *out = seg;
    *n_seg = count;
    return SHIMMY_OK;
}

/* Pooled least squares: one dt, a start per segment. Returns dt (NaN when
 * no segment has two rows). */
static double fit_segments(const double *t, segment *seg, size_t n_seg)
{
    double skt = 0.0, skk = 0.0;
    for (size_t j = 0; j < n_seg; j++) {
        segment *s = &seg[j];
        s->t_ref = t[s->row];
        s->mean_i = 0.5 * (double)(s->len - 1);
        double sum = 0.0;
        for (size_t i = 0; i < s->len; i++)
            sum += t[s->row + i] - s->t_ref;
        s->mean_t = sum / (double)s->len;
        for (size_t i = 0; i < s->len; i++) {
            double di = (double)i - s->mean_i;
            skt += di * (t[s->row + i] - s->t_ref - s->mean_t);
            skk += di * di;
        }
    }
    if (!(skk > 0.0))
        return NAN;
    double dt = skt / skk;
    for (size_t j = 0; j < n_seg; j++)
        seg[j].start = seg[j].t_ref + seg[j].mean_t - dt * seg[j].mean_i;
    return dt;
}

shimmy_status ingest_timebase_regularise(ingest_recording *rec, size_t b, char *err,
                                         size_t errlen)
{
    if (b >= rec->n_timebases)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "time base %zu does not exist",
                           b + 1);
    ingest_timebase *tb = &rec->timebases[b];
    tb->first_gap_s = NAN;
    if (tb->t_s == NULL || tb->n < 3)
        return SHIMMY_OK;
    const double *t = tb->t_s;
    const char *name = tb->source ? tb->source : "time";
    for (size_t i = 0; i < tb->n; i++)
        if (!isfinite(t[i]) || (i > 0 && t[i] < t[i - 1]))
            return SHIMMY_OK; /* ingest_check_timebase names the sample */
    segment *seg = NULL;
    size_t n_seg = 0;
    shimmy_status st = find_segments(tb, &seg, &n_seg, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    double dt = fit_segments(t, seg, n_seg);
    if (!(dt > 0.0) || !isfinite(1.0 / dt)) {
        free(seg);
        return SHIMMY_OK; /* constant times: ingest_check_timebase reports them */
    }
    /* Grid index of each segment, and clock jumps off the grid. */
    double worst_shift = 0.0;
    size_t worst_seg = 0;
    seg[0].k0 = 0;
    for (size_t j = 1; j < n_seg; j++) {
        double k = (seg[j].start - seg[0].start) / dt;
        seg[j].k0 = llround(k);
        long long min_k = seg[j - 1].k0 + (long long)seg[j - 1].len;
        if (seg[j].k0 < min_k)
            seg[j].k0 = min_k;
        double shift = fabs((double)seg[j].k0 - k) * dt;
        if (shift > worst_shift) {
            worst_shift = shift;
            worst_seg = j;
        }
    }
    /* Residuals against each segment's own start. */
    double rmax = 0.0, ss = 0.0, excess = 0.0, res_max = 0.0;
    size_t at = 0, over = 0;
    res_cache rc = {1.0, 0.0, 0.0};
    for (size_t j = 0; j < n_seg; j++) {
        double fit_err = 2.0 / sqrt((double)seg[j].len);
        for (size_t i = 0; i < seg[j].len; i++) {
            size_t row = seg[j].row + i;
            double r = (t[row] - seg[j].t_ref) - (seg[j].start - seg[j].t_ref + dt * (double)i);
            double q = resolution_cached(tb, t[row], &rc);
            /* tolerance_at, with the resolution from the cache */
            double a = fabs(r), tol = q * (0.5 + fit_err) + 1e-7 * dt +
                                      16.0 * DBL_EPSILON * fabs(t[row]);
            res_max = q > res_max ? q : res_max;
            ss += r * r;
            if (a > rmax) {
                rmax = a;
                at = row;
            }
            if (a > tol) {
                over++;
                excess = a - tol > excess ? a - tol : excess;
            }
        }
    }
    /* Tidy values where they make no difference: an integer rate when it
     * drifts less than SNAP_SAMPLES over the record, the first time as the
     * start when it is within 1 % of its resolution, or within the fit's
     * uncertainty, of the fitted one. */
    double span = (double)(seg[n_seg - 1].k0 + (long long)seg[n_seg - 1].len - 1);
    double rate = 1.0 / dt, whole = nearbyint(rate);
    if (whole > 0.0 && fabs(span * (1.0 / whole - dt)) * rate <= SNAP_SAMPLES)
        dt = 1.0 / whole;
    double start = seg[0].start;
    double rms = sqrt(ss / (double)tb->n);
    if (fabs(t[0] - start) <= 0.01 * resolution_at(tb, t[0]) + 1e-9 * dt +
                                   10.0 * rms / sqrt((double)seg[0].len) +
                                   16.0 * DBL_EPSILON * fabs(t[0]))
        start = t[0]; /* within the fit's own uncertainty */
    tb->fitted = 1;
    tb->resolution_s = res_max;
    tb->residual_s = rmax;
    tb->residual_rms_s = sqrt(ss / (double)tb->n);
    tb->rate_hz = 1.0 / dt;
    tb->t0_s = start;
    tb->n_gaps = n_seg - 1;
    for (size_t j = 1; j < n_seg; j++) {
        double gap = t[seg[j].row] - t[seg[j].row - 1];
        if (j == 1)
            tb->first_gap_s = t[seg[j].row - 1];
        tb->largest_gap_s = gap > tb->largest_gap_s ? gap : tb->largest_gap_s;
    }
    if (over > 0 && rmax > INGEST_JITTER_TOL * dt) {
        tb->jittered = 1;
        ingest_recording_note(rec,
                              "time '%s': sample times jitter by up to %.3g s (sample %zu, "
                              "%.3g %% of the %.6g s interval; RMS %.3g s) beyond the "
                              "printed resolution %.3g s: not uniform",
                              name, rmax, at, 100.0 * rmax / dt, dt, tb->residual_rms_s,
                              res_max);
        free(seg);
        return SHIMMY_OK;
    }
    if (over > 0)
        ingest_recording_note(rec,
                              "time '%s': %zu sample times are up to %.3g s off the fitted "
                              "grid, beyond the printed resolution %.3g s but within %g %% "
                              "of an interval: taken as uniform",
                              name, over, rmax, res_max, 100.0 * INGEST_JITTER_TOL);
    size_t n_total = (size_t)seg[n_seg - 1].k0 + seg[n_seg - 1].len;
    if ((double)n_total > FILL_FACTOR * (double)tb->n + (double)FILL_SLACK) {
        free(seg);
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "time '%s': the gap of %.6g s after %.9g s would need %zu missing "
                           "rows for %zu rows read; split the recording at the gap",
                           name, tb->largest_gap_s, tb->first_gap_s, n_total - tb->n, tb->n);
    }
    if (n_seg > 1) {
        st = fill_gaps(rec, b, seg, n_seg, n_total, err, errlen);
        if (st != SHIMMY_OK) {
            free(seg);
            return st;
        }
        tb->n_inserted = n_total - tb->n;
        ingest_recording_note(rec,
                              "time '%s': %zu gap%s (first after %.9g s, largest %.6g s): %zu "
                              "missing rows inserted as NaN, so the analysis breaks there "
                              "(nothing is filtered or integrated across a gap)",
                              name, n_seg - 1, n_seg == 2 ? "" : "s", tb->first_gap_s,
                              tb->largest_gap_s, tb->n_inserted);
        if (worst_shift > tolerance_at(tb, t[seg[worst_seg].row], dt, seg[worst_seg].len))
            ingest_recording_note(rec,
                                  "time '%s': the segment from %.9g s is %.3g s (%.3g "
                                  "intervals) off the grid of the first (a clock jump): "
                                  "placed at the nearest sample",
                                  name, t[seg[worst_seg].row], worst_shift, worst_shift / dt);
    }
    free(seg);
    free(tb->t_s);
    tb->t_s = NULL;
    tb->n = n_total;
    return SHIMMY_OK;
}

shimmy_status ingest_recording_regularise(ingest_recording *rec, char *err, size_t errlen)
{
    for (size_t b = 0; b < rec->n_timebases; b++) {
        shimmy_status st = ingest_timebase_regularise(rec, b, err, errlen);
        if (st != SHIMMY_OK)
            return st;
    }
    return SHIMMY_OK;
}

shimmy_status ingest_apply_rate(ingest_recording *rec, double rate_hz, double start_s,
                                char *err, size_t errlen)
{
    for (size_t b = 0; b < rec->n_timebases; b++) {
        ingest_timebase *tb = &rec->timebases[b];
        if (tb->t_s == NULL && !tb->fitted) {
            /* indexed: the given rate makes it uniform */
            char *src = shimmy_strdup("rate");
            if (src == NULL)
                return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            free(tb->source);
            tb->source = src;
            tb->rate_hz = rate_hz;
            tb->t0_s = start_s;
            drop_note(rec, "no time column");
            continue;
        }
        /* A time column as well: they must agree within half an interval
         * over the whole recording. */
        double fitted = tb->rate_hz, dur = (double)(tb->n > 0 ? tb->n - 1 : 0) / fitted;
        double drift = fabs(dur * (rate_hz - fitted)); /* samples */
        if (!(drift <= 0.5) || !isfinite(fitted))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "[recording] rate = %.9g Hz, but the time column '%s' gives "
                               "%.9g Hz (over %.6g s the two differ by %.3g samples): remove "
                               "`rate` from the gear file (the time column is used), or "
                               "correct it",
                               rate_hz, tb->source, fitted, dur, drift);
        ingest_recording_note(rec,
                              "[recording] rate %.9g Hz agrees with the time column '%s' "
                              "(%.9g Hz): the time column is used (its start and gaps)",
                              rate_hz, tb->source, fitted);
    }
    return SHIMMY_OK;
}

/* ------------------------------------------------------- wall clock -- */

/* y, m, d of a day count from 1970-01-01 (H. Hinnant's civil_from_days). */
static void civil_from_days(long long z, long long *y, unsigned *m, unsigned *d)
{
    z += 719468;
    long long era = (z >= 0 ? z : z - 146096) / 146097;
    unsigned doe = (unsigned)(z - era * 146097);
    unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    long long yy = (long long)yoe + era * 400;
    unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    unsigned mp = (5 * doy + 2) / 153;
    *d = doy - (153 * mp + 2) / 5 + 1;
    *m = mp < 10 ? mp + 3 : mp - 9;
    *y = yy + (*m <= 2);
}

void ingest_timebase_clock(const ingest_timebase *tb, double t, char *buf, size_t len)
{
    if (len == 0)
        return;
    buf[0] = '\0';
    if (tb == NULL || tb->origin == INGEST_ORIGIN_RELATIVE || !isfinite(t))
        return;
    double abs_s = t + tb->origin_s;
    double whole = floor(abs_s);
    long ms = lround((abs_s - whole) * 1000.0);
    if (ms >= 1000) {
        ms -= 1000;
        whole += 1.0;
    }
    long long s = (long long)whole;
    long long days = s >= 0 ? s / 86400 : -((-s + 86399) / 86400);
    long long sod = s - days * 86400;
    int hh = (int)(sod / 3600), mm = (int)(sod / 60 % 60), ss = (int)(sod % 60);
    if (tb->origin == INGEST_ORIGIN_UNIX) {
        long long y;
        unsigned mo, d;
        civil_from_days(days, &y, &mo, &d);
        snprintf(buf, len, "%04lld-%02u-%02uT%02d:%02d:%02d.%03ldZ", y, mo, d, hh, mm, ss, ms);
    } else if (tb->origin == INGEST_ORIGIN_DAY_OF_YEAR)
        snprintf(buf, len, "%03lld:%02d:%02d:%02d.%03ld", days + 1, hh, mm, ss, ms);
    else
        snprintf(buf, len, "%02d:%02d:%02d.%03ld", (int)((days * 24 + hh) % 24 + 24) % 24, mm,
                 ss, ms);
}

void ingest_timebase_describe(const ingest_timebase *tb, char *buf, size_t len)
{
    if (len == 0)
        return;
    char clock[64];
    ingest_timebase_clock(tb, tb->t0_s, clock, sizeof clock);
    int k;
    if (tb->fitted)
        k = snprintf(buf, len,
                     "time column '%s': %.9g Hz from t0 %.9g s, fitted to %zu times (least "
                     "squares against the sample index), printed resolution %.3g s, "
                     "residual %.3g s (RMS %.3g s)%s; %zu gap%s, %zu rows inserted",
                     tb->source, tb->rate_hz, tb->t0_s, tb->n - tb->n_inserted,
                     tb->resolution_s, tb->residual_s, tb->residual_rms_s,
                     tb->jittered ? ", jitter beyond the resolution" : "", tb->n_gaps,
                     tb->n_gaps == 1 ? "" : "s", tb->n_inserted);
    else if (tb->t_s != NULL)
        k = snprintf(buf, len, "time '%s': %zu explicit times, %.9g Hz", tb->source, tb->n,
                     tb->rate_hz);
    else
        k = snprintf(buf, len, "%s: %.9g Hz from t0 %.9g s (uniform as given)", tb->source,
                     tb->rate_hz, tb->t0_s);
    size_t used = k > 0 ? (size_t)k : 0;
    if (clock[0] != '\0' && used < len)
        snprintf(buf + used, len - used, "; t0 is %s", clock);
}

/* -------------------------------------------------------- time unit -- */

/* Rates a vibration recording can have: an unlabelled time column implying
 * a rate below RATE_LO or above RATE_HI is refused naming the likely unit
 * (a 5 Hz flight-data export in seconds then needs "Time [s]" or
 * time_format = s). */
#define RATE_LO 10.0
#define RATE_HI 1e6

/* The likely unit of unlabelled times with interval d (in the column's
 * numbers): the first of ms, us, ns giving a plausible rate. */
static const char *likely_unit(double d)
{
    static const char *const names[] = {"ms", "us", "ns"};
    static const double f[] = {1e-3, 1e-6, 1e-9};
    for (int i = 0; i < 3; i++) {
        double r = 1.0 / (d * f[i]);
        if (r >= RATE_LO && r <= RATE_HI)
            return names[i];
    }
    return NULL;
}

shimmy_status ingest_check_time_unit(ingest_recording *rec, char *err, size_t errlen)
{
    for (size_t b = 0; b < rec->n_timebases; b++) {
        const ingest_timebase *tb = &rec->timebases[b];
        double rate = tb->rate_hz;
        if (!tb->unit_assumed || !tb->fitted || !(rate > 0.0) || tb->n < 2)
            continue; /* times that do not increase: ingest_check_timebase says so */
        const char *lu = likely_unit(1.0 / rate);
        if (rate < RATE_LO || rate > RATE_HI)
            return shimmy_errf(
                err, errlen, SHIMMY_ERR_FORMAT,
                "time column '%s' has no unit, and as seconds its values imply %.6g Hz "
                "(interval %.6g), not a vibration recording's rate (%g Hz to %g MHz)%s%s%s%s%s",
                tb->source, rate, 1.0 / rate, RATE_LO, RATE_HI * 1e-6,
                lu ? ": the times are probably in " : "", lu ? lu : "",
                lu ? "; write the unit in the header ('" : "", lu ? tb->source : "",
                lu ? " [unit]') or set [recording] time_format in the gear file"
                   : ": give the unit in the header ('name [s]') or set [recording] "
                     "time_format");
    }
    return SHIMMY_OK;
}
