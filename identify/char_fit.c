/*
 * char_fit.c - joint fit of two damped sinusoids with one frequency and one
 * growth rate (identify/characteristics.h, step 2):
 *
 *   s_k(tau) = e^{g tau} (a_k sin(w tau) + b_k cos(w tau)) + c_k + d_k tau / T,
 *   k = 0, 1, tau = t - t_mid, w = 2 pi f, T = half the window length,
 *
 * by variable projection: for given (w, g) the linear coefficients are the
 * least-squares solution (one Gram matrix serves both signals, since they
 * share the basis), and Levenberg-Marquardt steps (w, g) on the reduced
 * Gauss-Newton system (the Schur complement of the linear block of J^T J;
 * J^T r vanishes on the linear block at the projection). The start is the
 * spectral peak in the band; g starts at 0.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "identify/identify.h"

#define MAX_LIN 5                 /* sin, cos, offset, slope, curvature */
#define MAX_P (2 + 2 * MAX_LIN)   /* w, g and both signals' linear terms */
#define REANCHOR 64               /* recompute e^{(g + jw) tau} directly every
                                     REANCHOR samples (recurrence in between) */

struct ident_dsfit {
    size_t n;
    double rate, dt;
    ident_dsfit_params p;
    int m;                 /* linear terms per signal: 2 + trend */
    double *s[2];          /* normalised signals */
    double *col[MAX_LIN];  /* basis columns: e^{g tau} sin(w tau),
                              e^{g tau} cos(w tau) (per step), then the
                              trend terms (fixed) */
    double *tau;           /* s */
    double gram_tt[MAX_LIN * MAX_LIN]; /* trend-trend block of B^T B (fixed) */
    double rhs_t[2][MAX_LIN];          /* trend part of B^T s_k (per window) */
    double *pad;           /* start spectrum input, nfft */
    double *psd, *psd_sum; /* nfreq */
    size_t nfft, nfreq;
    dsp_welch *welch;
};

void ident_dsfit_params_init(ident_dsfit_params *p)
{
    p->band_lo_hz = 5.0;
    p->band_hi_hz = 40.0;
    p->pad_factor = 8.0;
    p->trend = 3;
    p->max_iter = 50;
    p->tol = 1e-10;
}

void ident_dsfit_destroy(ident_dsfit *h)
{
    if (h == NULL)
        return;
    free(h->s[0]);
    free(h->s[1]);
    for (int j = 0; j < MAX_LIN; j++)
        free(h->col[j]);
    free(h->tau);
    free(h->pad);
    free(h->psd);
    free(h->psd_sum);
    dsp_welch_destroy(h->welch);
    free(h);
}

shimmy_status ident_dsfit_create(size_t n, double rate_hz, const ident_dsfit_params *p,
                                 ident_dsfit **out, char *err, size_t errlen)
{
    *out = NULL;
    ident_dsfit_params def;
    if (p == NULL) {
        ident_dsfit_params_init(&def);
        p = &def;
    }
    if (n < 8)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "window of %zu samples: need at least 8", n);
    if (!(isfinite(rate_hz) && rate_hz > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "sample rate %g Hz: must be > 0", rate_hz);
    if (!(p->band_lo_hz > 0 && p->band_hi_hz > p->band_lo_hz &&
          p->band_hi_hz < 0.5 * rate_hz))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "band %g-%g Hz: need 0 < low < high < rate / 2 = %g Hz",
                           p->band_lo_hz, p->band_hi_hz, 0.5 * rate_hz);
    if (!(p->pad_factor >= 1 && p->pad_factor <= 64))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "pad factor %g: must be in [1, 64]", p->pad_factor);
    if (p->trend < 0 || p->trend > 3)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "trend %d: must be 0 (none), 1 (offset), 2 (offset + slope) or "
                           "3 (offset + slope + curvature)",
                           p->trend);
    if (p->max_iter < 1 || !(p->tol > 0 && p->tol < 1))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "iterations %d, tolerance %g: need >= 1 and 0 < tol < 1",
                           p->max_iter, p->tol);
    ident_dsfit *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    h->n = n;
    h->rate = rate_hz;
    h->dt = 1.0 / rate_hz;
    h->p = *p;
    h->m = 2 + p->trend;
    h->nfft = dsp_fftsize_good((size_t)ceil(p->pad_factor * (double)n));
    shimmy_status st = SHIMMY_OK;
    if (h->nfft == 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "window too long");
        goto fail;
    }
    h->s[0] = malloc(n * sizeof(double));
    h->s[1] = malloc(n * sizeof(double));
    int cols_ok = 1;
    for (int j = 0; j < h->m; j++)
        cols_ok &= (h->col[j] = malloc(n * sizeof(double))) != NULL;
    h->tau = malloc(n * sizeof(double));
    h->pad = calloc(h->nfft, sizeof(double));
    double *win = calloc(h->nfft, sizeof(double));
    if (!h->s[0] || !h->s[1] || !cols_ok || !h->tau || !h->pad || !win) {
        free(win);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        goto fail;
    }
    for (size_t i = 0; i < n; i++) {
        h->tau[i] = ((double)i - 0.5 * (double)(n - 1)) * h->dt;
        /* symmetric Hann over the window, zeros in the padding */
        win[i] = 0.5 - 0.5 * cos(2.0 * M_PI * (double)i / (double)(n - 1));
        /* trend terms on u = tau / half-length in [-1, 1]: 1, u, u^2 - 1/3
         * (Legendre shapes, well conditioned) */
        double u = 2.0 * (double)i / (double)(n - 1) - 1.0;
        if (h->m > 2)
            h->col[2][i] = 1.0;
        if (h->m > 3)
            h->col[3][i] = u;
        if (h->m > 4)
            h->col[4][i] = u * u - 1.0 / 3.0;
    }
    for (int j = 2; j < h->m; j++)
        for (int k = 2; k < h->m; k++) {
            double g = 0;
            for (size_t i = 0; i < n; i++)
                g += h->col[j][i] * h->col[k][i];
            h->gram_tt[j * h->m + k] = g;
        }
    /* One periodogram of the zero-padded window (a Welch estimate with a
     * single segment); its scaling is irrelevant, only the peak is used. */
    st = dsp_welch_create(h->nfft, h->nfft, 0, rate_hz, win, &h->welch, err, errlen);
    free(win);
    if (st)
        goto fail;
    h->nfreq = dsp_welch_nfreq(h->welch);
    h->psd = malloc(h->nfreq * sizeof(double));
    h->psd_sum = malloc(h->nfreq * sizeof(double));
    if (!h->psd || !h->psd_sum) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        goto fail;
    }
    *out = h;
    return SHIMMY_OK;
fail:
    ident_dsfit_destroy(h);
    return st;
}

/* Cholesky factorisation of the symmetric positive definite m x m matrix a
 * (row-major, lower triangle used) in place; 0 on success. */
static int chol(double *a, int m)
{
    for (int j = 0; j < m; j++) {
        double d = a[j * m + j];
        for (int k = 0; k < j; k++)
            d -= a[j * m + k] * a[j * m + k];
        if (!(d > 0) || !isfinite(d))
            return -1;
        d = sqrt(d);
        a[j * m + j] = d;
        for (int i = j + 1; i < m; i++) {
            double s = a[i * m + j];
            for (int k = 0; k < j; k++)
                s -= a[i * m + k] * a[j * m + k];
            a[i * m + j] = s / d;
        }
    }
    return 0;
}

/* Solves L L^T x = b in place (b becomes x). */
static void chol_solve(const double *l, int m, double *b)
{
    for (int i = 0; i < m; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++)
            s -= l[i * m + k] * b[k];
        b[i] = s / l[i * m + i];
    }
    for (int i = m - 1; i >= 0; i--) {
        double s = b[i];
        for (int k = i + 1; k < m; k++)
            s -= l[k * m + i] * b[k];
        b[i] = s / l[i * m + i];
    }
}

/* Sum of squares of s_k left after a least-squares fit of the trend terms
 * alone; also stores the trend part of B^T s_k. */
static double trend_residual(ident_dsfit *h, int k)
{
    const int m = h->m, nt = m - 2;
    const size_t n = h->n;
    const double *s = h->s[k];
    double ss = 0;
    for (size_t i = 0; i < n; i++)
        ss += s[i] * s[i];
    for (int j = 2; j < m; j++) {
        double r = 0;
        for (size_t i = 0; i < n; i++)
            r += h->col[j][i] * s[i];
        h->rhs_t[k][j] = r;
    }
    if (nt == 0)
        return ss;
    double gram[MAX_LIN * MAX_LIN], c[MAX_LIN];
    for (int j = 0; j < nt; j++) {
        c[j] = h->rhs_t[k][2 + j];
        for (int l = 0; l < nt; l++)
            gram[j * nt + l] = h->gram_tt[(2 + j) * m + 2 + l];
    }
    if (chol(gram, nt))
        return ss;
    chol_solve(gram, nt, c);
    double expl = 0;
    for (int j = 0; j < nt; j++)
        expl += c[j] * h->rhs_t[k][2 + j];
    return ss - expl;
}

/* Fills col[0], col[1] for (w, g): e^{(g + jw) tau} by a complex recurrence,
 * recomputed directly every REANCHOR samples to bound rounding growth. */
static void fill_basis(ident_dsfit *h, double w, double g)
{
    double er = exp(g * h->dt), cr = er * cos(w * h->dt), sr = er * sin(w * h->dt);
    double zr = 0, zi = 0;
    for (size_t i = 0; i < h->n; i++) {
        if (i % REANCHOR == 0) {
            double e = exp(g * h->tau[i]);
            zr = e * cos(w * h->tau[i]);
            zi = e * sin(w * h->tau[i]);
        } else {
            double nr = zr * cr - zi * sr, ni = zr * sr + zi * cr;
            zr = nr;
            zi = ni;
        }
        h->col[1][i] = zr;
        h->col[0][i] = zi;
    }
}

typedef struct lin_state {
    double gram_raw[MAX_LIN * MAX_LIN]; /* B^T B */
    double gram[MAX_LIN * MAX_LIN];     /* its Cholesky factor */
    double coef[2][MAX_LIN];
    double cost;                        /* sum of squared residuals, both signals */
    double ss_res[2];
} lin_state;

/* Linear least squares at (w, g); 0 on success. */
static int project(ident_dsfit *h, double w, double g, lin_state *ls)
{
    const int m = h->m;
    const size_t n = h->n;
    fill_basis(h, w, g);
    const double *es = h->col[0], *ec = h->col[1], *s0 = h->s[0], *s1 = h->s[1];
    double gram[MAX_LIN * MAX_LIN] = {0}, rhs[2][MAX_LIN] = {{0}};
    double gss = 0, gsc = 0, gcc = 0, r0s = 0, r0c = 0, r1s = 0, r1c = 0;
    double gst[MAX_LIN] = {0}, gct[MAX_LIN] = {0};
    /* one pass for the Gram sums (the trend columns: up to 3, named so that
     * the sums stay in registers) */
    const double *t2 = m > 2 ? h->col[2] : es, *t3 = m > 3 ? h->col[3] : es,
                 *t4 = m > 4 ? h->col[4] : es;
    double s2 = 0, c2 = 0, s3 = 0, c3 = 0, s4 = 0, c4 = 0;
    for (size_t i = 0; i < n; i++) {
        double a = es[i], b = ec[i];
        gss += a * a;
        gsc += a * b;
        gcc += b * b;
        r0s += a * s0[i];
        r0c += b * s0[i];
        r1s += a * s1[i];
        r1c += b * s1[i];
        s2 += a * t2[i];
        c2 += b * t2[i];
        s3 += a * t3[i];
        c3 += b * t3[i];
        s4 += a * t4[i];
        c4 += b * t4[i];
    }
    gst[2] = s2;
    gct[2] = c2;
    gst[3] = s3;
    gct[3] = c3;
    gst[4] = s4;
    gct[4] = c4; /* entries j >= m are not used */
    gram[0] = gss;
    gram[1] = gram[m] = gsc;
    gram[m + 1] = gcc;
    for (int j = 2; j < m; j++) {
        gram[j * m] = gram[j] = gst[j];
        gram[j * m + 1] = gram[m + j] = gct[j];
        for (int l = 2; l < m; l++)
            gram[j * m + l] = h->gram_tt[j * m + l];
        rhs[0][j] = h->rhs_t[0][j];
        rhs[1][j] = h->rhs_t[1][j];
    }
    rhs[0][0] = r0s;
    rhs[0][1] = r0c;
    rhs[1][0] = r1s;
    rhs[1][1] = r1c;
    memcpy(ls->gram_raw, gram, sizeof gram);
    if (chol(gram, m))
        return -1;
    memcpy(ls->gram, gram, sizeof gram);
    for (int k = 0; k < 2; k++) {
        memcpy(ls->coef[k], rhs[k], sizeof rhs[k]);
        chol_solve(gram, m, ls->coef[k]);
    }
    double ss0 = 0, ss1 = 0;
    const double *c0 = ls->coef[0], *c1 = ls->coef[1];
    /* absent trend terms get coefficient 0 (their column pointer is es) */
    double a2 = m > 2 ? c0[2] : 0, a3 = m > 3 ? c0[3] : 0, a4 = m > 4 ? c0[4] : 0;
    double b2 = m > 2 ? c1[2] : 0, b3 = m > 3 ? c1[3] : 0, b4 = m > 4 ? c1[4] : 0;
    for (size_t i = 0; i < n; i++) {
        double m0 = c0[0] * es[i] + c0[1] * ec[i] + a2 * t2[i] + a3 * t3[i] + a4 * t4[i];
        double m1 = c1[0] * es[i] + c1[1] * ec[i] + b2 * t2[i] + b3 * t3[i] + b4 * t4[i];
        double e0 = s0[i] - m0, e1 = s1[i] - m1;
        ss0 += e0 * e0;
        ss1 += e1 * e1;
    }
    ls->ss_res[0] = ss0;
    ls->ss_res[1] = ss1;
    ls->cost = ss0 + ss1;
    return isfinite(ls->cost) ? 0 : -1;
}

/*
 * The full normal matrix N = J^T J (parameters w, g, coef[0][0..m),
 * coef[1][0..m)) and the reduced Gauss-Newton system for (w, g):
 * M = N_nn - N_nl N_ll^-1 N_ln, q = J_n^T r (J: derivatives of the model).
 * The basis columns must be those of the state ls.
 */
static void normal_matrix(const ident_dsfit *h, const lin_state *ls, double *nmat,
                          double mred[4], double q[2])
{
    const int m = h->m, np = 2 + 2 * m;
    const size_t n = h->n;
    memset(nmat, 0, (size_t)(np * np) * sizeof(double));
    /* With te = tau e^{g tau} sin(w tau), tc = tau e^{g tau} cos(w tau), the
     * derivatives of signal k's model c0 es + c1 ec + trend are
     * dw = c0 tc - c1 te and dg = c0 te + c1 tc: every sum over the samples
     * below is a combination of sums that do not depend on the signal's
     * coefficients, so one pass serves both signals. */
    const double *es = h->col[0], *ec = h->col[1], *tau = h->tau;
    double qss = 0, qsc = 0, qcc = 0;              /* te te, te tc, tc tc */
    double rs[2] = {0, 0}, rc[2] = {0, 0};         /* te s_k, tc s_k */
    double ps[MAX_LIN] = {0}, pc[MAX_LIN] = {0};   /* te b_j, tc b_j */
    const double *s0 = h->s[0], *s1 = h->s[1];
    for (size_t i = 0; i < n; i++) {
        double te = tau[i] * es[i], tc = tau[i] * ec[i];
        qss += te * te;
        qsc += te * tc;
        qcc += tc * tc;
        rs[0] += te * s0[i];
        rc[0] += tc * s0[i];
        rs[1] += te * s1[i];
        rc[1] += tc * s1[i];
        ps[0] += te * es[i];
        pc[0] += tc * es[i];
        pc[1] += tc * ec[i];
    }
    ps[1] = pc[0]; /* te ec = tc es */
    for (int j = 2; j < m; j++) {
        const double *b = h->col[j];
        double as = 0, ac = 0;
        for (size_t i = 0; i < n; i++) {
            double tb = tau[i] * b[i];
            as += tb * es[i];
            ac += tb * ec[i];
        }
        ps[j] = as;
        pc[j] = ac;
    }
    double nww = 0, nwg = 0, ngg = 0, qw = 0, qg = 0;
    double cw[2][MAX_LIN], cg[2][MAX_LIN];
    for (int k = 0; k < 2; k++) {
        const double *c = ls->coef[k];
        const double c0 = c[0], c1 = c[1];
        nww += c0 * c0 * qcc - 2 * c0 * c1 * qsc + c1 * c1 * qss;
        nwg += c0 * c0 * qsc + c0 * c1 * (qcc - qss) - c1 * c1 * qsc;
        ngg += c0 * c0 * qss + 2 * c0 * c1 * qsc + c1 * c1 * qcc;
        /* te r and tc r with r = s_k - sum_j c_j b_j */
        double ers = rs[k], erc = rc[k];
        for (int j = 0; j < m; j++) {
            ers -= c[j] * ps[j];
            erc -= c[j] * pc[j];
            cw[k][j] = c0 * pc[j] - c1 * ps[j];
            cg[k][j] = c0 * ps[j] + c1 * pc[j];
        }
        qw += c0 * erc - c1 * ers;
        qg += c0 * ers + c1 * erc;
    }
    q[0] = qw;
    q[1] = qg;
    nmat[0] = nww;
    nmat[1] = nmat[np] = nwg;
    nmat[np + 1] = ngg;
    for (int k = 0; k < 2; k++) {
        int off = 2 + k * m;
        for (int j = 0; j < m; j++) {
            nmat[off + j] = nmat[(off + j) * np] = cw[k][j];
            nmat[np + off + j] = nmat[(off + j) * np + 1] = cg[k][j];
            for (int l = 0; l < m; l++)
                nmat[(off + j) * np + off + l] = ls->gram_raw[j * m + l];
        }
    }
    /* Schur complement: M = N_nn - sum_k N_nk G^-1 N_kn */
    mred[0] = nww;
    mred[1] = mred[2] = nwg;
    mred[3] = ngg;
    for (int k = 0; k < 2; k++) {
        double xw[MAX_LIN], xg[MAX_LIN];
        memcpy(xw, cw[k], sizeof xw);
        memcpy(xg, cg[k], sizeof xg);
        chol_solve(ls->gram, m, xw);
        chol_solve(ls->gram, m, xg);
        double sww = 0, swg = 0, sgg = 0;
        for (int j = 0; j < m; j++) {
            sww += cw[k][j] * xw[j];
            swg += cw[k][j] * xg[j];
            sgg += cg[k][j] * xg[j];
        }
        mred[0] -= sww;
        mred[1] -= swg;
        mred[2] -= swg;
        mred[3] -= sgg;
    }
}

/* Inverse of an SPD np x np matrix by Cholesky; 0 on success. */
static int spd_inverse(const double *a, int np, double *inv)
{
    double l[MAX_P * MAX_P];
    memcpy(l, a, (size_t)(np * np) * sizeof(double));
    if (chol(l, np))
        return -1;
    for (int c = 0; c < np; c++) {
        double e[MAX_P] = {0};
        e[c] = 1;
        chol_solve(l, np, e);
        for (int r = 0; r < np; r++)
            inv[r * np + c] = e[r];
    }
    return 0;
}

/* Spectral start: peak of the summed periodograms in the band, parabolic
 * interpolation of the log power over the three bins around it. */
static double start_frequency(ident_dsfit *h)
{
    for (size_t j = 0; j < h->nfreq; j++)
        h->psd_sum[j] = 0;
    for (int k = 0; k < 2; k++) {
        memcpy(h->pad, h->s[k], h->n * sizeof(double));
        /* the rest of pad stays zero (calloc, never written) */
        dsp_welch_execute(h->welch, h->pad, h->psd);
        for (size_t j = 0; j < h->nfreq; j++)
            h->psd_sum[j] += h->psd[j];
    }
    double df = h->rate / (double)h->nfft;
    size_t lo = (size_t)ceil(h->p.band_lo_hz / df), hi = (size_t)floor(h->p.band_hi_hz / df);
    if (lo < 1)
        lo = 1;
    if (hi > h->nfreq - 2)
        hi = h->nfreq - 2;
    if (hi < lo)
        return NAN;
    size_t best = lo;
    for (size_t j = lo; j <= hi; j++)
        if (h->psd_sum[j] > h->psd_sum[best])
            best = j;
    double pm = h->psd_sum[best - 1], p0 = h->psd_sum[best], pp = h->psd_sum[best + 1];
    double delta = 0;
    if (pm > 0 && p0 > 0 && pp > 0) {
        double lm = log(pm), l0 = log(p0), lp = log(pp);
        double den = lm - 2 * l0 + lp;
        if (den < 0)
            delta = 0.5 * (lm - lp) / den;
        if (delta > 0.5)
            delta = 0.5;
        if (delta < -0.5)
            delta = -0.5;
    }
    return ((double)best + delta) * df;
}

static void result_nan(ident_dsfit_result *r)
{
    r->ok = 0;
    r->iterations = 0;
    r->f0_hz = r->f_hz = r->g_per_s = NAN;
    for (int k = 0; k < 2; k++) {
        r->amp[k] = r->phase_rad[k] = r->r2[k] = r->amp_se[k] = r->phase_se_rad[k] = NAN;
    }
    r->r2_joint = r->f_se_hz = r->g_se_per_s = NAN;
    r->ratio = r->ratio_se = r->dphase_rad = r->dphase_se_rad = NAN;
}

void ident_dsfit_execute(ident_dsfit *h, const double *x0, const double *x1,
                         ident_dsfit_result *r)
{
    result_nan(r);
    const size_t n = h->n;
    const int m = h->m, np = 2 + 2 * m;
    const double *x[2] = {x0, x1};
    double rms[2], ss_osc[2];
    for (int k = 0; k < 2; k++) {
        double mean = 0;
        for (size_t i = 0; i < n; i++)
            mean += x[k][i];
        mean /= (double)n;
        if (!isfinite(mean))
            return;
        double ss = 0;
        for (size_t i = 0; i < n; i++) {
            double d = x[k][i] - mean;
            ss += d * d;
        }
        rms[k] = sqrt(ss / (double)n);
        if (!(rms[k] > 0) || !isfinite(rms[k]))
            return;
        for (size_t i = 0; i < n; i++)
            h->s[k][i] = (x[k][i] - mean) / rms[k];
        /* variance left after the trend terms alone: what the oscillation
         * has to explain */
        ss_osc[k] = trend_residual(h, k);
    }
    double f0 = start_frequency(h);
    r->f0_hz = f0;
    if (!isfinite(f0))
        return;
    double w = 2 * M_PI * f0, g = 0, mu = 1e-3;
    lin_state ls, trial;
    if (project(h, w, g, &ls))
        return;
    double nmat[MAX_P * MAX_P], mred[4], q[2];
    int converged = 0, it;
    for (it = 1; it <= h->p.max_iter && !converged; it++) {
        normal_matrix(h, &ls, nmat, mred, q);
        for (;;) {
            double a00 = mred[0] * (1 + mu), a11 = mred[3] * (1 + mu), a01 = mred[1];
            double det = a00 * a11 - a01 * a01;
            if (!(det > 0) || !isfinite(det)) {
                mu *= 10;
                if (mu > 1e10) {
                    converged = -1;
                    break;
                }
                continue;
            }
            double dw = (a11 * q[0] - a01 * q[1]) / det;
            double dg = (a00 * q[1] - a01 * q[0]) / det;
            /* a step below the tolerance: converged (tested before the
             * cost, which cannot resolve such steps) */
            if (fabs(dw) <= h->p.tol * w && fabs(dg) <= h->p.tol * w) {
                converged = 1;
                break;
            }
            double wn = w + dw, gn = g + dg;
            if (wn > 0 && project(h, wn, gn, &trial) == 0 && trial.cost <= ls.cost) {
                w = wn;
                g = gn;
                ls = trial;
                mu = mu / 3 > 1e-12 ? mu / 3 : 1e-12;
                break;
            }
            mu *= 4;
            if (mu > 1e10) {
                /* no step lowers the cost: a minimum to rounding */
                converged = 1;
                break;
            }
        }
    }
    converged = converged == 1;
    /* final normal matrix at the solution (basis for (w, g) is current) */
    fill_basis(h, w, g);
    normal_matrix(h, &ls, nmat, mred, q);
    r->iterations = it - 1;
    r->f_hz = w / (2 * M_PI);
    r->g_per_s = g;
    double inv[MAX_P * MAX_P];
    double dof = (double)(2 * n) - (double)np;
    double s2 = dof > 0 ? ls.cost / dof : NAN;
    int have_cov = spd_inverse(nmat, np, inv) == 0 && isfinite(s2);
    double var[MAX_P * MAX_P];
    for (int i = 0; i < np * np; i++)
        var[i] = have_cov ? s2 * inv[i] : NAN;
    r->f_se_hz = sqrt(var[0]) / (2 * M_PI);
    r->g_se_per_s = sqrt(var[np + 1]);
    double grad_a[2][2];
    for (int k = 0; k < 2; k++) {
        double a = ls.coef[k][0], b = ls.coef[k][1];
        double amp = hypot(a, b);
        r->amp[k] = amp * rms[k];
        r->phase_rad[k] = atan2(b, a);
        r->r2[k] = ss_osc[k] > 0 ? 1 - ls.ss_res[k] / ss_osc[k] : NAN;
        int ia = 2 + k * m, ib = ia + 1;
        double va = var[ia * np + ia], vb = var[ib * np + ib], cab = var[ia * np + ib];
        grad_a[k][0] = a / amp;
        grad_a[k][1] = b / amp;
        double a2 = amp * amp;
        r->amp_se[k] = rms[k] * sqrt(grad_a[k][0] * grad_a[k][0] * va +
                                     2 * grad_a[k][0] * grad_a[k][1] * cab +
                                     grad_a[k][1] * grad_a[k][1] * vb);
        /* d phi = (a db - b da) / A^2 */
        double pa = -b / a2, pb = a / a2;
        r->phase_se_rad[k] = sqrt(pa * pa * va + 2 * pa * pb * cab + pb * pb * vb);
    }
    r->r2_joint = 1 - ls.cost / (ss_osc[0] + ss_osc[1]);
    r->ratio = r->amp[0] / r->amp[1];
    double dp = r->phase_rad[0] - r->phase_rad[1];
    dp = fmod(dp, 2 * M_PI);
    if (dp < 0)
        dp += 2 * M_PI;
    if (dp >= 2 * M_PI)
        dp = 0;
    r->dphase_rad = dp;
    /* first-order propagation with the covariance of (a0, b0, a1, b1) */
    {
        int idx[4] = {2, 3, 2 + m, 3 + m};
        double a0 = ls.coef[0][0], b0 = ls.coef[0][1], a1 = ls.coef[1][0],
               b1 = ls.coef[1][1];
        double A0 = a0 * a0 + b0 * b0, A1 = a1 * a1 + b1 * b1;
        double gl[4] = {a0 / A0, b0 / A0, -a1 / A1, -b1 / A1}; /* d ln ratio */
        double gp[4] = {-b0 / A0, a0 / A0, b1 / A1, -a1 / A1}; /* d (phi0 - phi1) */
        double vl = 0, vp = 0;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                double c = var[idx[i] * np + idx[j]];
                vl += gl[i] * gl[j] * c;
                vp += gp[i] * gp[j] * c;
            }
        r->ratio_se = r->ratio * sqrt(vl);
        r->dphase_se_rad = sqrt(vp);
    }
    r->ok = converged && isfinite(r->f_hz) && isfinite(r->g_per_s) &&
            r->f_hz >= h->p.band_lo_hz && r->f_hz <= h->p.band_hi_hz && r->amp[0] > 0 &&
            r->amp[1] > 0 && isfinite(r->ratio);
}
