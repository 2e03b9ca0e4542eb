/*
 * butter.c - digital Butterworth design as second-order sections, step for
 * step as scipy.signal.butter(N, Wn, btype, fs=fs, output='sos') (SciPy
 * 1.10): buttap -> lp2{lp,hp,bp,bs}_zpk of the pre-warped corners ->
 * bilinear_zpk (fs' = 2) -> zpk2sos(pairing='nearest'). Following SciPy's
 * order of operations (including its sorting and tie rules) makes the
 * sections, not just the overall response, the same to rounding.
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "dsp/dsp.h"

typedef double complex cplx;

/* Up to 2 N poles/zeros for band types, plus one padding entry. */
#define MAXR (2 * DSP_BUTTER_MAX_ORDER + 2)

typedef struct roots {
    cplx v[MAXR];
    size_t n;
} roots;

static void roots_push(roots *r, cplx v) { r->v[r->n++] = v; }

static void roots_delete(roots *r, size_t i)
{
    memmove(r->v + i, r->v + i + 1, (r->n - i - 1) * sizeof r->v[0]);
    r->n--;
}

/* numpy.isreal: imaginary part exactly zero. */
static int is_real(cplx v) { return cimag(v) == 0.0; }

static size_t count_real(const roots *r)
{
    size_t c = 0;
    for (size_t i = 0; i < r->n; i++)
        c += (size_t)is_real(r->v[i]);
    return c;
}

/* Stable insertion sort by key(v) ascending, then key2(v) ascending. */
static void sort_by(cplx *v, size_t n, double (*key)(cplx), double (*key2)(cplx))
{
    for (size_t i = 1; i < n; i++) {
        cplx t = v[i];
        size_t j = i;
        while (j > 0) {
            double k1a = key(v[j - 1]), k1b = key(t);
            int greater = k1a > k1b || (k1a == k1b && key2 != NULL && key2(v[j - 1]) > key2(t));
            if (!greater)
                break;
            v[j] = v[j - 1];
            j--;
        }
        v[j] = t;
    }
}

static double key_re(cplx v) { return creal(v); }
static double key_absim(cplx v) { return fabs(cimag(v)); }

/*
 * SciPy's _cplxreal followed by concatenation: one element (positive
 * imaginary part) of each conjugate pair, sorted by real part (runs of equal
 * real part by |imag|), averaged with its partner, then the real values
 * sorted. Conjugate partners are assumed present (true for real filters).
 */
static void cplxreal(roots *r)
{
    const double tol = 100 * DBL_EPSILON;
    cplx z[MAXR], zp[MAXR], zn[MAXR], out[MAXR];
    size_t n = r->n, nr = 0, np_ = 0, nn = 0;
    memcpy(z, r->v, n * sizeof z[0]);
    sort_by(z, n, key_re, key_absim);
    double zr[MAXR];
    for (size_t i = 0; i < n; i++) {
        if (fabs(cimag(z[i])) <= tol * cabs(z[i]))
            zr[nr++] = creal(z[i]);
        else if (cimag(z[i]) > 0)
            zp[np_++] = z[i];
        else
            zn[nn++] = z[i];
    }
    size_t m = np_ < nn ? np_ : nn;
    /* Runs of (approximately) the same real part, each sorted by |imag|. */
    size_t start = 0;
    while (start < m) {
        size_t stop = start;
        while (stop + 1 < m && creal(zp[stop + 1]) - creal(zp[stop]) <= tol * cabs(zp[stop]))
            stop++;
        if (stop > start) {
            sort_by(zp + start, stop - start + 1, key_absim, NULL);
            sort_by(zn + start, stop - start + 1, key_absim, NULL);
        }
        start = stop + 1;
    }
    size_t k = 0;
    for (size_t i = 0; i < m; i++)
        out[k++] = (zp[i] + conj(zn[i])) / 2;
    for (size_t i = 0; i < nr; i++)
        out[k++] = zr[i];
    memcpy(r->v, out, k * sizeof out[0]);
    r->n = k;
}

/* First index of min |1 - |p|| (digital "worst": closest to the unit
 * circle), optionally among real values only. */
static size_t idx_worst(const roots *p, int real_only)
{
    size_t best = (size_t)-1;
    double bd = 0;
    for (size_t i = 0; i < p->n; i++) {
        if (real_only && !is_real(p->v[i]))
            continue;
        double d = fabs(1 - cabs(p->v[i]));
        if (best == (size_t)-1 || d < bd) {
            best = i;
            bd = d;
        }
    }
    return best;
}

enum { NEAR_ANY, NEAR_REAL, NEAR_COMPLEX };

/* SciPy's _nearest_real_complex_idx: the element of fro closest to `to`
 * among those of the requested kind (first on ties). */
static size_t nearest_idx(const roots *fro, cplx to, int which)
{
    size_t best = (size_t)-1;
    double bd = 0;
    for (size_t i = 0; i < fro->n; i++) {
        int re = is_real(fro->v[i]);
        if ((which == NEAR_REAL && !re) || (which == NEAR_COMPLEX && re))
            continue;
        double d = cabs(fro->v[i] - to);
        if (best == (size_t)-1 || d < bd) {
            best = i;
            bd = d;
        }
    }
    return best;
}

/* Polynomial with the given 0..2 roots, real part, highest power first. */
static size_t poly(const cplx *r, size_t n, double *c)
{
    cplx a[3] = {1, 0, 0};
    for (size_t i = 0; i < n; i++) {
        /* convolve with [1, -r] */
        cplx b[3] = {a[0], a[1] - r[i] * a[0], a[2] - r[i] * a[1]};
        memcpy(a, b, sizeof a);
    }
    for (size_t i = 0; i <= n; i++)
        c[i] = creal(a[i]);
    return n + 1;
}

/* SciPy's _single_zpksos with k = 1: coefficients right-aligned. */
static void single_sos(const cplx *z, size_t nz, const cplx *p, size_t np_, double *sos)
{
    double b[3], a[3];
    size_t lb = poly(z, nz, b), la = poly(p, np_, a);
    for (int i = 0; i < 6; i++)
        sos[i] = 0;
    for (size_t i = 0; i < lb; i++)
        sos[3 - lb + i] = b[i];
    for (size_t i = 0; i < la; i++)
        sos[6 - la + i] = a[i];
}

/* zpk2sos(z, p, k, pairing='nearest') for a digital system. */
static size_t zpk2sos(roots *z, roots *p, double k, double *sos)
{
    while (p->n < z->n)
        roots_push(p, 0);
    while (z->n < p->n)
        roots_push(z, 0);
    size_t nsec = (p->n + 1) / 2;
    if (p->n % 2 == 1) {
        roots_push(p, 0);
        roots_push(z, 0);
    }
    cplxreal(z);
    cplxreal(p);

    for (size_t si = nsec; si-- > 0;) {
        double *row = sos + 6 * si;
        size_t i1 = idx_worst(p, 0);
        cplx p1 = p->v[i1];
        roots_delete(p, i1);
        if (is_real(p1) && count_real(p) == 0) {
            /* last remaining real pole */
            size_t iz = nearest_idx(z, p1, NEAR_REAL);
            cplx zz[2] = {z->v[iz], 0}, pp[2] = {p1, 0};
            roots_delete(z, iz);
            single_sos(zz, 2, pp, 2, row);
        } else if (p->n + 1 == z->n && !is_real(p1) && count_real(p) == 1 &&
                   count_real(z) == 1) {
            /* one real pole and one real zero left: pair with a complex zero */
            size_t iz = nearest_idx(z, p1, NEAR_COMPLEX);
            cplx zz[2] = {z->v[iz], conj(z->v[iz])}, pp[2] = {p1, conj(p1)};
            roots_delete(z, iz);
            single_sos(zz, 2, pp, 2, row);
        } else {
            cplx p2;
            if (is_real(p1)) {
                size_t i2 = idx_worst(p, 1);
                p2 = p->v[i2];
                roots_delete(p, i2);
            } else {
                p2 = conj(p1);
            }
            cplx pp[2] = {p1, p2};
            if (z->n > 0) {
                size_t iz = nearest_idx(z, p1, NEAR_ANY);
                cplx z1 = z->v[iz];
                roots_delete(z, iz);
                if (!is_real(z1)) {
                    cplx zz[2] = {z1, conj(z1)};
                    single_sos(zz, 2, pp, 2, row);
                } else if (z->n > 0) {
                    size_t iz2 = nearest_idx(z, p1, NEAR_REAL);
                    cplx zz[2] = {z1, z->v[iz2]};
                    roots_delete(z, iz2);
                    single_sos(zz, 2, pp, 2, row);
                } else {
                    single_sos(&z1, 1, pp, 2, row);
                }
            } else {
                single_sos(NULL, 0, pp, 2, row);
            }
        }
    }
    for (int i = 0; i < 3; i++)
        sos[i] *= k;
    return nsec;
}

size_t dsp_butter_nsec(int order, dsp_btype type)
{
    if (order < 1 || order > DSP_BUTTER_MAX_ORDER)
        return 0;
    switch (type) {
    case DSP_LOWPASS:
    case DSP_HIGHPASS:
        return (size_t)(order + 1) / 2;
    case DSP_BANDPASS:
    case DSP_BANDSTOP:
        return (size_t)order;
    }
    return 0;
}

static const char *btype_name(dsp_btype t)
{
    switch (t) {
    case DSP_LOWPASS: return "low-pass";
    case DSP_HIGHPASS: return "high-pass";
    case DSP_BANDPASS: return "band-pass";
    case DSP_BANDSTOP: return "band-stop";
    }
    return "?";
}

shimmy_status dsp_butter(int order, dsp_btype type, double f1, double f2, double fs,
                         double *sos, size_t *nsec, char *err, size_t errlen)
{
    if (nsec != NULL)
        *nsec = 0;
    if (type != DSP_LOWPASS && type != DSP_HIGHPASS && type != DSP_BANDPASS &&
        type != DSP_BANDSTOP)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Butterworth: unknown filter type %d", (int)type);
    if (order < 1 || order > DSP_BUTTER_MAX_ORDER)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Butterworth: order %d is out of range 1..%d", order,
                           DSP_BUTTER_MAX_ORDER);
    if (!(isfinite(fs) && fs > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Butterworth: sample rate %g Hz must be positive", fs);
    int band = type == DSP_BANDPASS || type == DSP_BANDSTOP;
    double nyq = fs / 2;
    if (!(isfinite(f1) && f1 > 0 && f1 < nyq))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Butterworth %s: %s %g Hz must be in (0, %g) Hz (below the "
                           "Nyquist frequency of fs = %g Hz)",
                           btype_name(type), band ? "lower band edge" : "corner", f1, nyq, fs);
    if (band && !(isfinite(f2) && f2 > f1 && f2 < nyq))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Butterworth %s: upper band edge %g Hz must be in (%g, %g) Hz "
                           "(above the lower edge, below the Nyquist frequency of fs = %g Hz)",
                           btype_name(type), f2, f1, nyq, fs);

    const int n = order;
    /* Analogue prototype (buttap): p = -exp(j pi m / 2N), m = -N+1, -N+3, ... */
    roots z = {.n = 0}, p = {.n = 0};
    cplx proto[DSP_BUTTER_MAX_ORDER];
    for (int i = 0; i < n; i++) {
        double m = (double)(-n + 1 + 2 * i);
        proto[i] = -cexp(I * (M_PI * m / (2.0 * n)));
    }
    /* Pre-warp (fs' = 2): warped = 2 fs' tan(pi Wn / fs') with Wn = 2 f / fs. */
    const double fsd = 2.0;
    double w1 = 2 * fsd * tan(M_PI * (2 * f1 / fs) / fsd);
    double w2 = band ? 2 * fsd * tan(M_PI * (2 * f2 / fs) / fsd) : 0;
    double k = 1;
    cplx prod = 1;
    switch (type) {
    case DSP_LOWPASS:
        for (int i = 0; i < n; i++)
            roots_push(&p, w1 * proto[i]);
        k = pow(w1, n);
        break;
    case DSP_HIGHPASS:
        for (int i = 0; i < n; i++) {
            roots_push(&p, w1 / proto[i]);
            prod *= -proto[i];
        }
        for (int i = 0; i < n; i++)
            roots_push(&z, 0);
        k = creal(1.0 / prod);
        break;
    case DSP_BANDPASS:
    case DSP_BANDSTOP: {
        double bw = w2 - w1, wo = sqrt(w1 * w2);
        cplx pl[DSP_BUTTER_MAX_ORDER], sq[DSP_BUTTER_MAX_ORDER];
        for (int i = 0; i < n; i++) {
            pl[i] = type == DSP_BANDPASS ? proto[i] * bw / 2 : (bw / 2) / proto[i];
            sq[i] = csqrt(pl[i] * pl[i] - wo * wo);
        }
        for (int i = 0; i < n; i++)
            roots_push(&p, pl[i] + sq[i]);
        for (int i = 0; i < n; i++)
            roots_push(&p, pl[i] - sq[i]);
        if (type == DSP_BANDPASS) {
            for (int i = 0; i < n; i++)
                roots_push(&z, 0);
            k = pow(bw, n);
        } else {
            for (int i = 0; i < n; i++)
                roots_push(&z, I * wo);
            for (int i = 0; i < n; i++)
                roots_push(&z, -I * wo);
            for (int i = 0; i < n; i++)
                prod *= -proto[i];
            k = creal(1.0 / prod);
        }
        break;
    }
    }
    /* Bilinear transform (bilinear_zpk with fs' = 2). */
    const double fs2 = 2 * fsd;
    size_t degree = p.n - z.n;
    cplx num = 1, den = 1;
    for (size_t i = 0; i < z.n; i++) {
        num *= fs2 - z.v[i];
        z.v[i] = (fs2 + z.v[i]) / (fs2 - z.v[i]);
    }
    for (size_t i = 0; i < p.n; i++) {
        den *= fs2 - p.v[i];
        p.v[i] = (fs2 + p.v[i]) / (fs2 - p.v[i]);
    }
    for (size_t i = 0; i < degree; i++)
        roots_push(&z, -1);
    k *= creal(num / den);

    size_t ns = zpk2sos(&z, &p, k, sos);
    if (nsec != NULL)
        *nsec = ns;
    return SHIMMY_OK;
}

void dsp_sos_response(const double *sos, size_t nsec, double f, double fs, double *re,
                      double *im)
{
    double w = 2 * M_PI * f / fs;
    cplx e1 = cexp(-I * w), e2 = cexp(-2 * I * w), h = 1;
    for (size_t s = 0; s < nsec; s++) {
        const double *c = sos + 6 * s;
        h *= (c[0] + c[1] * e1 + c[2] * e2) / (c[3] + c[4] * e1 + c[5] * e2);
    }
    if (re != NULL)
        *re = creal(h);
    if (im != NULL)
        *im = cimag(h);
}

shimmy_status dsp_sos_check(const double *sos, size_t nsec, char *err, size_t errlen)
{
    if (sos == NULL || nsec == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "SOS filter: at least one second-order section is needed");
    for (size_t s = 0; s < nsec; s++) {
        for (int i = 0; i < 6; i++)
            if (!isfinite(sos[6 * s + i]))
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "SOS filter: section %zu coefficient %d is not finite", s, i);
        if (sos[6 * s + 3] != 1.0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "SOS filter: section %zu has a0 = %g; a0 must be 1", s,
                               sos[6 * s + 3]);
    }
    return SHIMMY_OK;
}
