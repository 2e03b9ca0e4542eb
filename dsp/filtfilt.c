/*
 * filtfilt.c - zero-phase forward-backward SOS filtering of many channels,
 * the algorithm of scipy.signal.sosfiltfilt (odd extension, sosfilt_zi
 * initial conditions scaled by the first extended sample, then by the last
 * forward output for the backward pass).
 *
 * Speed: the biquad recurrence is serial in time, so the work is spread
 * across channels. Channels are taken BLOCK at a time and interleaved
 * (sample-major, channel-minor) in a small chunk buffer; the innermost loop
 * over the BLOCK channels has no dependence between iterations and the
 * compiler vectorises it. Blocks are shared among worker threads. With
 * fewer channels than BLOCK per worker (the axle motion's two or three
 * components), a block holds fewer channels (its other lanes repeat its
 * first one): the recurrence is latency-bound, so a block of one channel
 * costs about what a full block does, and the workers share the channels
 * instead of one worker taking them all. A lane's arithmetic is the same
 * whatever the other lanes hold, so the result does not depend on it.
 *
 * Memory per worker: a chunk buffer of CHUNK x BLOCK samples, the padlen x
 * BLOCK right extension and the filter state; the forward pass writes
 * straight into the output, which the backward pass then overwrites in
 * place, so no full-length temporary is needed. The left extension's
 * forward outputs are never needed (sosfiltfilt discards them after the
 * backward pass), only the state it leaves.
 */
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "dsp/dsp_internal.h"

#define BLOCK 4    /* channels filtered together (vector lanes) */
#define CHUNK 512  /* samples per chunk buffer */

typedef struct ff_scratch {
    double *buf;  /* CHUNK * BLOCK */
    double *rbuf; /* padlen * BLOCK (right extension), NULL when padlen = 0 */
    double *st;   /* nsec * 2 * BLOCK filter state */
} ff_scratch;

struct dsp_sosfiltfilt {
    size_t nsec, n, nch, padlen, nblocks;
    size_t per;        /* channels per block, 1 .. BLOCK */
    double *co;        /* nsec * 5: b0 b1 b2 a1 a2 */
    double *zi;        /* nsec * 2: sosfilt_zi */
    ff_scratch *scr;   /* one per worker */
    dsp_pool *pool;
    const double *x;   /* the running job */
    double *y;
};

/* The recurrence over len interleaved samples of BLOCK channels, in place. */
static void run_chunk(const double *restrict co, size_t nsec, double *restrict st,
                      double *restrict buf, size_t len)
{
    for (size_t i = 0; i < len; i++) {
        double *restrict v = buf + i * BLOCK;
        for (size_t s = 0; s < nsec; s++) {
            const double b0 = co[5 * s], b1 = co[5 * s + 1], b2 = co[5 * s + 2];
            const double a1 = co[5 * s + 3], a2 = co[5 * s + 4];
            double *restrict z0 = st + s * 2 * BLOCK;
            double *restrict z1 = z0 + BLOCK;
#pragma GCC ivdep
            for (size_t c = 0; c < BLOCK; c++) {
                double xi = v[c];
                double yi = b0 * xi + z0[c];
                z0[c] = b1 * xi - a1 * yi + z1[c];
                z1[c] = b2 * xi - a2 * yi;
                v[c] = yi;
            }
        }
    }
}

static void set_state(const dsp_sosfiltfilt *h, double *st, const double *v0)
{
    for (size_t s = 0; s < h->nsec; s++)
        for (size_t c = 0; c < BLOCK; c++) {
            st[s * 2 * BLOCK + c] = h->zi[2 * s] * v0[c];
            st[s * 2 * BLOCK + BLOCK + c] = h->zi[2 * s + 1] * v0[c];
        }
}

/* Filters channels [b * per, min(nch, (b + 1) * per)). Lanes beyond them
 * repeat the block's first channel and are never written back. */
static void filter_block(const dsp_sosfiltfilt *h, ff_scratch *sc, size_t b)
{
    const size_t n = h->n, pad = h->padlen, nsec = h->nsec;
    const size_t c0 = b * h->per;
    const size_t nc = h->nch - c0 < h->per ? h->nch - c0 : h->per;
    const double *xp[BLOCK];
    double *yp[BLOCK];
    for (size_t c = 0; c < BLOCK; c++) {
        size_t ch = c0 + (c < nc ? c : 0);
        xp[c] = h->x + ch * n;
        yp[c] = h->y + ch * n;
    }
    double *buf = sc->buf, *rbuf = sc->rbuf, *st = sc->st;
    double first[BLOCK], last[BLOCK], v0[BLOCK];
    for (size_t c = 0; c < BLOCK; c++) {
        first[c] = xp[c][0];
        last[c] = xp[c][n - 1];
    }
    /* Right extension inputs 2 x[n-1] - x[n-2-j], read before the forward
     * pass may overwrite x (in-place use). */
    for (size_t j = 0; j < pad; j++)
        for (size_t c = 0; c < BLOCK; c++)
            rbuf[j * BLOCK + c] = 2 * last[c] - xp[c][n - 2 - j];

    /* Forward pass, started from zi times the first extended sample. */
    for (size_t c = 0; c < BLOCK; c++)
        v0[c] = pad > 0 ? 2 * first[c] - xp[c][pad] : first[c];
    set_state(h, st, v0);
    for (size_t j0 = 0; j0 < pad; j0 += CHUNK) { /* left extension */
        size_t len = pad - j0 < CHUNK ? pad - j0 : CHUNK;
        for (size_t k = 0; k < len; k++)
            for (size_t c = 0; c < BLOCK; c++)
                buf[k * BLOCK + c] = 2 * first[c] - xp[c][pad - (j0 + k)];
        run_chunk(h->co, nsec, st, buf, len);
    }
    for (size_t i0 = 0; i0 < n; i0 += CHUNK) { /* the signal */
        size_t len = n - i0 < CHUNK ? n - i0 : CHUNK;
        for (size_t k = 0; k < len; k++)
            for (size_t c = 0; c < BLOCK; c++)
                buf[k * BLOCK + c] = xp[c][i0 + k];
        run_chunk(h->co, nsec, st, buf, len);
        for (size_t c = 0; c < nc; c++)
            for (size_t k = 0; k < len; k++)
                yp[c][i0 + k] = buf[k * BLOCK + c];
    }
    if (pad > 0)
        run_chunk(h->co, nsec, st, rbuf, pad); /* right extension, kept */

    /* Backward pass, started from zi times the last forward output. For
     * duplicated lanes the forward output read from y is channel c0's,
     * harmless as those lanes are discarded. */
    for (size_t c = 0; c < BLOCK; c++)
        v0[c] = pad > 0 ? rbuf[(pad - 1) * BLOCK + c] : yp[c][n - 1];
    set_state(h, st, v0);
    for (size_t j0 = 0; j0 < pad; j0 += CHUNK) { /* right extension, reversed */
        size_t len = pad - j0 < CHUNK ? pad - j0 : CHUNK;
        for (size_t k = 0; k < len; k++)
            for (size_t c = 0; c < BLOCK; c++)
                buf[k * BLOCK + c] = rbuf[(pad - 1 - j0 - k) * BLOCK + c];
        run_chunk(h->co, nsec, st, buf, len);
    }
    for (size_t r0 = 0; r0 < n; r0 += CHUNK) { /* the signal, reversed */
        size_t len = n - r0 < CHUNK ? n - r0 : CHUNK;
        size_t top = n - 1 - r0; /* sample index of buf[0] */
        for (size_t k = 0; k < len; k++)
            for (size_t c = 0; c < BLOCK; c++)
                buf[k * BLOCK + c] = yp[c][top - k];
        run_chunk(h->co, nsec, st, buf, len);
        for (size_t c = 0; c < nc; c++)
            for (size_t k = 0; k < len; k++)
                yp[c][top - k] = buf[k * BLOCK + c];
    }
}

static void ff_worker(void *ctx, size_t w, size_t nw)
{
    dsp_sosfiltfilt *h = ctx;
    for (size_t b = w; b < h->nblocks; b += nw)
        filter_block(h, &h->scr[w], b);
}

size_t dsp_sosfiltfilt_padlen_default(const double *sos, size_t nsec)
{
    size_t zb = 0, za = 0;
    for (size_t s = 0; s < nsec; s++) {
        zb += sos[6 * s + 2] == 0.0;
        za += sos[6 * s + 5] == 0.0;
    }
    return 3 * (2 * nsec + 1 - (zb < za ? zb : za));
}

void dsp_sosfiltfilt_destroy(dsp_sosfiltfilt *h)
{
    if (h == NULL)
        return;
    dsp_pool_destroy(h->pool);
    if (h->scr != NULL) {
        for (size_t w = 0; w < h->nblocks; w++) {
            free(h->scr[w].buf);
            free(h->scr[w].rbuf);
            free(h->scr[w].st);
        }
        free(h->scr);
    }
    free(h->co);
    free(h->zi);
    free(h);
}

shimmy_status dsp_sosfiltfilt_create(const double *sos, size_t nsec, size_t n_samples,
                                     size_t n_channels, size_t threads, size_t padlen,
                                     dsp_sosfiltfilt **out, char *err, size_t errlen)
{
    *out = NULL;
    shimmy_status st = dsp_sos_check(sos, nsec, err, errlen);
    if (st == SHIMMY_OK)
        st = dsp_sos_check_zi(sos, nsec, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (n_channels == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "zero-phase filter: at least one channel is needed");
    if (padlen == DSP_PADLEN_DEFAULT)
        padlen = dsp_sosfiltfilt_padlen_default(sos, nsec);
    if (n_samples <= padlen)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "zero-phase filter: %zu samples per channel, but the signal must "
                           "be longer than the padding length %zu (%zu sections)",
                           n_samples, padlen, nsec);

    dsp_sosfiltfilt *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "zero-phase filter: out of memory");
    h->nsec = nsec;
    h->n = n_samples;
    h->nch = n_channels;
    h->padlen = padlen;
    size_t nw = threads == 0 ? dsp_ncpu() : threads;
    h->per = BLOCK;
    if (nw > 1 && n_channels < BLOCK * nw) /* share the channels among the workers */
        h->per = (n_channels + nw - 1) / nw;
    h->nblocks = (n_channels + h->per - 1) / h->per;
    if (nw > h->nblocks)
        nw = h->nblocks;
    h->co = malloc(nsec * 5 * sizeof *h->co);
    h->zi = malloc(nsec * 2 * sizeof *h->zi);
    /* One scratch per block slot up to nblocks, so destroy can free by
     * nblocks; only nw are used. */
    h->scr = calloc(h->nblocks, sizeof *h->scr);
    int ok = h->co != NULL && h->zi != NULL && h->scr != NULL;
    for (size_t w = 0; ok && w < nw; w++) {
        h->scr[w].buf = malloc(CHUNK * BLOCK * sizeof(double));
        h->scr[w].st = malloc(nsec * 2 * BLOCK * sizeof(double));
        if (padlen > 0)
            h->scr[w].rbuf = malloc(padlen * BLOCK * sizeof(double));
        ok = h->scr[w].buf != NULL && h->scr[w].st != NULL &&
             (padlen == 0 || h->scr[w].rbuf != NULL);
    }
    if (!ok) {
        dsp_sosfiltfilt_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "zero-phase filter: out of memory");
    }
    for (size_t s = 0; s < nsec; s++) {
        const double *c = sos + 6 * s;
        double *d = h->co + 5 * s;
        d[0] = c[0];
        d[1] = c[1];
        d[2] = c[2];
        d[3] = c[4];
        d[4] = c[5];
    }
    dsp_sosfilt_zi(sos, nsec, h->zi);
    st = dsp_pool_create(nw, &h->pool, err, errlen);
    if (st != SHIMMY_OK) {
        dsp_sosfiltfilt_destroy(h);
        return st;
    }
    *out = h;
    return SHIMMY_OK;
}

void dsp_sosfiltfilt_execute(dsp_sosfiltfilt *h, const double *x, double *y)
{
    h->x = x;
    h->y = y;
    dsp_pool_run(h->pool, ff_worker, h);
    h->x = NULL;
    h->y = NULL;
}

size_t dsp_sosfiltfilt_get_threads(const dsp_sosfiltfilt *h) { return dsp_pool_size(h->pool); }

shimmy_status dsp_sosfiltfilt_once(const double *sos, size_t nsec, const double *x, size_t n,
                                   double *y, char *err, size_t errlen)
{
    dsp_sosfiltfilt *h;
    shimmy_status st =
        dsp_sosfiltfilt_create(sos, nsec, n, 1, 1, DSP_PADLEN_DEFAULT, &h, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    dsp_sosfiltfilt_execute(h, x, y);
    dsp_sosfiltfilt_destroy(h);
    return SHIMMY_OK;
}
