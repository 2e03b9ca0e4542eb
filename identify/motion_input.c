/*
 * motion_input.c - the layout's channels on one uniform time base
 * (identify/motion.h, steps 2-3): validity of each reading
 * (NaN, ingest's clipping flags, plateaus), polyphase resampling of slower
 * channels to the highest rate, alignment of the starts; and linear
 * interpolation of the slow operating channels onto the motion's time base.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/numeric.h"
#include "dsp/dsp.h"
#include "identify/motion_internal.h"

/* Explicit sample times within this fraction of an interval of a uniform
 * grid are taken as uniform. */
#define MO_UNIFORM_TOL 0.01
/* Largest up or down factor of a resampling ratio, and the accepted error. */
#define MO_RESAMPLE_MAX 1000
#define MO_RESAMPLE_TOL 1e-9
/* A start offset within this fraction of a sample is an integer shift. */
#define MO_SHIFT_TOL 1e-6

void mo_input_init(mo_input *in) { memset(in, 0, sizeof *in); }

void mo_input_release(mo_input *in)
{
    free(in->x);
    free(in->bad);
    mo_input_init(in);
}

/* One channel before alignment: samples at t0 + i / fs. */
typedef struct chan {
    const char *name;
    double fs, t0;
    size_t n;
    double *x;
    unsigned char *bad;
} chan;


/* Plateaus (identify/motion.h step 3): runs of >= min_run equal samples beyond
 * frac of the largest deviation from the median. Returns samples flagged. */
static size_t flag_plateaus(const double *x, size_t n, const ingest_clip_params *cp,
                            double frac, unsigned char *bad, char *err, size_t errlen,
                            shimmy_status *st)
{
    *st = SHIMMY_OK;
    if (!(frac > 0.0))
        return 0;
    double *v = malloc((n ? n : 1) * sizeof *v);
    if (v == NULL) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        return 0;
    }
    size_t m = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i])) {
            v[m++] = x[i];
            lo = fmin(lo, x[i]);
            hi = fmax(hi, x[i]);
        }
    size_t flagged = 0;
    if (m > 0 && lo < hi) {
        double med = shimmy_median(v, m);
        double dev = fmax(hi - med, med - lo), tol = cp->rel_tol * (hi - lo);
        size_t i = 0;
        while (i < n) {
            if (!isfinite(x[i])) {
                i++;
                continue;
            }
            size_t j = i + 1;
            while (j < n && isfinite(x[j]) && fabs(x[j] - x[i]) <= tol)
                j++;
            if (j - i >= cp->min_run && fabs(x[i] - med) >= frac * dev)
                for (size_t q = i; q < j; q++) {
                    flagged += !bad[q];
                    bad[q] = 1;
                }
            i = j;
        }
    }
    free(v);
    return flagged;
}

/* Validity of a converted channel's readings into bad (n bytes). */
static shimmy_status channel_validity(const ingest_recording *rec, const ingest_channel *ch,
                                      const ident_motion_params *p, unsigned char *bad,
                                      ident_motion *m, char *err, size_t errlen)
{
    size_t n = ingest_channel_length(rec, ch);
    const unsigned char *flags = ch->flags;
    ingest_channel tmp = *ch;
    tmp.flags = NULL;
    ingest_clip_result cr;
    memset(&cr, 0, sizeof cr);
    if (flags == NULL) {
        /* A copy owns the flags; the recording stays as it is. */
        shimmy_status st = ingest_check_clipping(rec, &tmp, &p->clip, &cr, err, errlen);
        if (st != SHIMMY_OK) {
            free(tmp.flags);
            return st;
        }
        flags = tmp.flags;
    }
    size_t nflag = 0, nnan = 0;
    for (size_t i = 0; i < n; i++) {
        int b = !isfinite(ch->samples[i]) ||
                (flags != NULL && (flags[i] & (INGEST_FLAG_CLIPPED | INGEST_FLAG_MISSING)));
        nnan += !isfinite(ch->samples[i]);
        nflag += b && isfinite(ch->samples[i]);
        bad[i] = (unsigned char)b;
    }
    free(tmp.flags);
    shimmy_status st;
    size_t first = n;
    unsigned char *before = malloc(n ? n : 1);
    if (before == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    memcpy(before, bad, n);
    size_t npl = flag_plateaus(ch->samples, n, &p->clip, p->plateau_fraction, bad, err,
                               errlen, &st);
    for (size_t i = 0; i < n && npl > 0; i++)
        if (bad[i] && !before[i]) {
            first = i;
            break;
        }
    free(before);
    if (st != SHIMMY_OK)
        return st;
    if (nflag > 0)
        mo_note(m, "%s: %zu samples flagged as clipped", ch->name, nflag);
    if (npl > 0)
        mo_note(m,
                "%s: %zu samples stuck at a plateau below the channel's extreme (amplifier "
                "saturation), from %.6g s, are invalid",
                ch->name, npl, ingest_channel_time(rec, ch, first));
    if (nnan > 0)
        mo_note(m, "%s: %zu missing samples (NaN)", ch->name, nnan);
    return SHIMMY_OK;
}

/* Uniform rate and start of a channel's time base, or an error. */
static shimmy_status channel_grid(const ingest_recording *rec, const ingest_channel *ch,
                                  double *fs, double *t0, char *err, size_t errlen)
{
    const ingest_timebase *tb = &rec->timebases[ch->timebase];
    if (!(tb->rate_hz > 0.0) || !isfinite(tb->rate_hz))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "channel '%s': no sample rate (give [recording] time or rate "
                           "in the gear file)",
                           ch->name);
    *fs = tb->rate_hz;
    *t0 = tb->t_s != NULL && tb->n > 0 ? tb->t_s[0] : tb->t0_s;
    if (tb->t_s != NULL) {
        double worst = 0.0;
        size_t at = 0;
        for (size_t i = 0; i < tb->n; i++) {
            double d = fabs(tb->t_s[i] - (*t0 + (double)i / *fs));
            if (!(d <= worst)) {
                worst = d;
                at = i;
            }
        }
        if (!(worst <= MO_UNIFORM_TOL / *fs))
            return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                               "channel '%s': sample times are not uniform: they jitter by "
                               "up to %.3g s (sample %zu) about the %.9g Hz grid fitted to "
                               "them, beyond their printed resolution %.3g s and beyond the "
                               "tolerance of %g %% of an interval (%.3g s); motion needs "
                               "uniform sampling: resample the recording onto a uniform "
                               "grid, or give the times with more digits if they are rounded",
                               ch->name, tb->fitted ? tb->residual_s : worst, at, *fs,
                               tb->resolution_s, 100.0 * MO_UNIFORM_TOL,
                               MO_UNIFORM_TOL / *fs);
    }
    return SHIMMY_OK;
}

/* Polyphase resampling of c to fs (identify/motion.h step 2). */
static shimmy_status resample_chan(chan *c, double fs, char *desc, size_t desclen,
                                   char *err, size_t errlen)
{
    size_t up, down;
    double rel;
    shimmy_status st = dsp_rational_approx(fs / c->fs, MO_RESAMPLE_MAX, MO_RESAMPLE_TOL, &up,
                                           &down, &rel, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "channel '%s': resampling %.9g Hz to %.9g Hz",
                          c->name, c->fs, fs);
        return st;
    }
    dsp_resample *h = NULL;
    st = dsp_resample_create(up, down, c->n, &h, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    size_t nout = dsp_resample_nout(h);
    double *xin = malloc(c->n * sizeof *xin), *y = malloc(nout * sizeof *y);
    unsigned char *bad = calloc(nout, 1);
    if (xin == NULL || y == NULL || bad == NULL) {
        free(xin);
        free(y);
        free(bad);
        dsp_resample_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < c->n; i++)
        xin[i] = c->bad[i] ? 0.0 : c->x[i];
    dsp_resample_execute(h, xin, y);
    dsp_resample_destroy(h);
    /* The FIR has 2 L + 1 taps at the up-sampled rate, L = 10 max(up, down):
     * input i reaches outputs j with |j down - i up| <= L. Outside the
     * record counts as invalid (scipy pads with zeros there). */
    size_t L = 10 * (up > down ? up : down);
    for (size_t j = 0; j < nout; j++) {
        double pos = (double)j * (double)down; /* up-sampled index */
        if (pos < (double)L || pos + (double)L > (double)(c->n - 1) * (double)up)
            bad[j] = 1;
    }
    for (size_t i = 0; i < c->n; i++) {
        if (!c->bad[i])
            continue;
        double a = ((double)i * (double)up - (double)L) / (double)down;
        double b = ((double)i * (double)up + (double)L) / (double)down;
        size_t ja = a <= 0 ? 0 : (size_t)ceil(a);
        for (size_t j = ja; j < nout && (double)j <= b; j++)
            bad[j] = 1;
    }
    free(xin);
    free(c->x);
    free(c->bad);
    c->x = y;
    c->bad = bad;
    size_t used = strlen(desc);
    if (used < desclen)
        snprintf(desc + used, desclen - used, "%s%s %.9g Hz x %zu/%zu", used ? "; " : "",
                 c->name, c->fs, up, down);
    c->n = nout;
    c->fs = fs;
    return SHIMMY_OK;
}

/* Cubic Lagrange value of c at fractional index u (4 points), or NaN when a
 * point is missing or invalid. */
static double cubic_at(const chan *c, double u)
{
    double f = floor(u);
    if (f < 1.0 || f + 2.0 > (double)(c->n - 1))
        return NAN;
    size_t i0 = (size_t)f - 1;
    double v = 0.0;
    for (size_t a = 0; a < 4; a++) {
        if (c->bad[i0 + a])
            return NAN;
        double l = c->x[i0 + a];
        for (size_t b = 0; b < 4; b++)
            if (b != a)
                l *= (u - (double)(i0 + b)) / ((double)a - (double)b);
        v += l;
    }
    return v;
}

shimmy_status mo_input_build(const ingest_recording *rec, const ingest_gear *gear,
                             const ident_layout *L, const ident_motion_params *p,
                             mo_input *in, ident_motion *m, char *err, size_t errlen)
{
    mo_input_release(in);
    size_t ns = L->n_sensors;
    chan *c = calloc(ns ? ns : 1, sizeof *c);
    if (c == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    shimmy_status st = SHIMMY_OK;
    double fs = 0.0;
    for (size_t s = 0; s < ns && st == SHIMMY_OK; s++) {
        const ingest_gear_channel *gc = &gear->channels[L->gear_channel[s]];
        const ingest_channel *ch = ingest_find_channel(rec, gc->name);
        c[s].name = gc->name;
        if (ch == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                             "channel '%s' of the gear file is not in the recording",
                             gc->name);
            break;
        }
        if (!ch->converted) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "channel '%s' is not converted to SI (apply the gear file "
                             "first)",
                             gc->name);
            break;
        }
        st = channel_grid(rec, ch, &c[s].fs, &c[s].t0, err, errlen);
        if (st != SHIMMY_OK)
            break;
        if (s == 0) {
            const ingest_timebase *tb = &rec->timebases[ch->timebase];
            ingest_timebase_describe(tb, m->settings.time_base, sizeof m->settings.time_base);
            m->settings.time_origin = tb->origin;
            m->settings.time_origin_s = tb->origin_s;
        }
        c[s].n = ingest_channel_length(rec, ch);
        c[s].x = malloc((c[s].n ? c[s].n : 1) * sizeof *c[s].x);
        c[s].bad = malloc(c[s].n ? c[s].n : 1);
        if (c[s].x == NULL || c[s].bad == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            break;
        }
        memcpy(c[s].x, ch->samples, c[s].n * sizeof *c[s].x);
        st = channel_validity(rec, ch, p, c[s].bad, m, err, errlen);
        if (c[s].fs > fs)
            fs = c[s].fs;
    }
    char *desc = m->settings.resampling;
    desc[0] = '\0';
    for (size_t s = 0; s < ns && st == SHIMMY_OK; s++)
        if (c[s].fs != fs)
            st = resample_chan(&c[s], fs, desc, sizeof m->settings.resampling, err, errlen);
    if (st == SHIMMY_OK && desc[0] == '\0')
        snprintf(desc, sizeof m->settings.resampling, "none (every channel at %.9g Hz)", fs);
    else if (st == SHIMMY_OK) {
        char tmp[IDENT_MOTION_TEXT];
        int k = snprintf(tmp, sizeof tmp, "to %.9g Hz (the highest rate), polyphase: ", fs);
        size_t used = k > 0 && (size_t)k < sizeof tmp ? (size_t)k : 0;
        size_t dl = strlen(desc);
        if (dl > sizeof tmp - 1 - used)
            dl = sizeof tmp - 1 - used; /* truncated, never overflowing */
        memcpy(tmp + used, desc, dl);
        tmp[used + dl] = '\0';
        memcpy(desc, tmp, sizeof tmp);
    }
    /* Common span: where every channel has samples. */
    double t0 = -INFINITY, t1 = INFINITY;
    for (size_t s = 0; s < ns && st == SHIMMY_OK; s++) {
        t0 = fmax(t0, c[s].t0);
        t1 = fmin(t1, c[s].t0 + (double)(c[s].n - 1) / fs);
    }
    size_t n = 0;
    if (st == SHIMMY_OK) {
        double span = (t1 - t0) * fs;
        if (!(span >= 1.0))
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "the layout's channels do not overlap in time");
        else
            n = (size_t)floor(span + MO_SHIFT_TOL) + 1;
    }
    if (st == SHIMMY_OK) {
        in->x = shimmy_alloc_large(ns * n * sizeof *in->x); /* huge pages: motion.c */
        in->bad = malloc(ns * n);
        if (in->x == NULL || in->bad == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    for (size_t s = 0; s < ns && st == SHIMMY_OK; s++) {
        double off = (t0 - c[s].t0) * fs;
        double r = floor(off + 0.5);
        double *x = in->x + s * n;
        unsigned char *bad = in->bad + s * n;
        if (fabs(off - r) <= MO_SHIFT_TOL) {
            size_t k = (size_t)r;
            for (size_t i = 0; i < n; i++) {
                size_t j = k + i < c[s].n ? k + i : c[s].n - 1;
                x[i] = c[s].x[j];
                bad[i] = c[s].bad[j];
            }
        } else {
            for (size_t i = 0; i < n; i++) {
                x[i] = cubic_at(&c[s], off + (double)i);
                bad[i] = !isfinite(x[i]);
            }
            mo_note(m, "%s: start %.9g s is %.3g samples off the common grid: aligned by "
                       "cubic interpolation",
                    c[s].name, c[s].t0, off - floor(off));
        }
    }
    for (size_t s = 0; s < ns; s++) {
        free(c[s].x);
        free(c[s].bad);
    }
    free(c);
    if (st != SHIMMY_OK) {
        mo_input_release(in);
        return st;
    }
    in->n = n;
    in->fs = fs;
    in->t0 = t0;
    in->ns = ns;
    return SHIMMY_OK;
}

void mo_interp_channel(const ingest_recording *rec, const ingest_channel *ch, double t0,
                       double fs, size_t n, double *out)
{
    size_t nc = ingest_channel_length(rec, ch);
    size_t j = 0; /* index of a finite sample at or before t, advancing */
    while (j < nc && !isfinite(ch->samples[j]))
        j++;
    for (size_t i = 0; i < n; i++) {
        double t = t0 + (double)i / fs;
        out[i] = NAN;
        if (j >= nc)
            continue;
        /* Advance j to the last finite sample with time <= t. */
        for (;;) {
            size_t k = j + 1;
            while (k < nc && !isfinite(ch->samples[k]))
                k++;
            if (k >= nc || ingest_channel_time(rec, ch, k) > t)
                break;
            j = k;
        }
        double tj = ingest_channel_time(rec, ch, j);
        if (t < tj)
            continue; /* before the first finite sample */
        size_t k = j + 1;
        while (k < nc && !isfinite(ch->samples[k]))
            k++;
        if (k >= nc) {
            if (fabs(t - tj) <= MO_SHIFT_TOL / fs)
                out[i] = ch->samples[j];
            continue; /* after the last one */
        }
        double tk = ingest_channel_time(rec, ch, k);
        double w = (t - tj) / (tk - tj);
        out[i] = ch->samples[j] + w * (ch->samples[k] - ch->samples[j]);
    }
}
