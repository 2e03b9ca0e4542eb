/*
 * tyre_statespace.c - state-space forms of the linear tyre models (see
 * tyre_statespace.h). This file is the only place that uses the tyre
 * transfer-function API (the `*_tyre_*` functions of the tyre-model table).
 */
#include "model/tyre_statespace.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/tyre.h" /* the tyre transfer functions (one place) */
#include "model/gear.h"        /* model_eig */

/* ---- the tyre-model table (transfer functions) ---- */
#define TYRE_FIND(name) model_tyre_model_find(name)
#define TYRE_NAME(id) model_tyre_model_name((model_tyre_model)(id))
#define TYRE_N_MODELS MODEL_TYRE_N_MODELS
#define TYRE_STRAIGHT_TANGENT MODEL_TYRE_STRAIGHT_TANGENT
#define TYRE_SEGEL MODEL_TYRE_SEGEL
#define TYRE_VON_SCHLIPPE MODEL_TYRE_VON_SCHLIPPE
#define TYRE_SMILEY MODEL_TYRE_SMILEY
#define TYRE_KLUITERS MODEL_TYRE_KLUITERS
#define TYRE_ROGERS MODEL_TYRE_ROGERS
#define TYRE_KELDYSH MODEL_TYRE_KELDYSH
typedef model_tyre tyre_bound;
typedef model_tyre_params tyre_params;
#define TYRE_PARAMS_INIT(p, a, s, t) model_tyre_params_init((p), (a), (s), (t))
#define TYRE_BIND(t, id, p, err, n) model_tyre_bind((t), (model_tyre_model)(id), (p), (err), (n))
#define TYRE_TRANSFER(t, q, h) model_tyre_transfer((t), (q), (h))

int model_tyre_ss_find(const char *name) { return TYRE_FIND(name); }
const char *model_tyre_ss_name(int model)
{
    if (model < 0 || model >= TYRE_N_MODELS)
        return NULL;
    return TYRE_NAME(model);
}
int model_tyre_ss_count(void) { return TYRE_N_MODELS; }

void model_tyre_ss_params_init(model_tyre_ss_params *p)
{
    p->order = 0;
    p->lambda_min = 4.0;
    p->n_points = 200;
}

int model_tyre_ss_order(int model)
{
    switch (model) {
    case TYRE_STRAIGHT_TANGENT:
        return 1;
    case TYRE_SEGEL:
    case TYRE_VON_SCHLIPPE:
        return 4; /* approximation order of the delay models */
    case TYRE_SMILEY:
        return 3; /* Taylor order 3: D(q) of degree 3 (eq. 4.36-4.39) */
    case TYRE_KLUITERS:
        return 3; /* Pade n = 2 times the relaxation d(q) (eq. 4.46-4.52) */
    case TYRE_ROGERS:
        return 2; /* Pade n = 1 times d(q) */
    default:
        return 2; /* parabolic 1, Keldysh 2, Moreland <= 2: the fit picks
                     the smallest order that reproduces them */
    }
}

static int is_delay_model(int model) { return model == TYRE_SEGEL || model == TYRE_VON_SCHLIPPE; }

/* Evaluates the exact model bound in t->... (kept in a static struct per call). */
static void exact_eval(const tyre_bound *b, double complex q, double complex h[4])
{
    TYRE_TRANSFER(b, q, h);
}

static shimmy_status bind_model(int model, double a, double sigma, double t_p, tyre_bound *b,
                                char *err, size_t errlen)
{
    tyre_params p;
    TYRE_PARAMS_INIT(&p, a, sigma, t_p);
    return TYRE_BIND(b, model, &p, err, errlen);
}

/*
 * Levy / Sanathanan-Koerner fit of h_i(x) ~ N_i(x) / D(x), x = q L, D monic of
 * degree n, N_i of degree n, on the points xs[0..m) (imaginary axis). hs[4m]
 * are the functions scaled by 1/scale_i. d[0..n) receives D's lower
 * coefficients, b[4 * (n+1)] the numerators. Returns the largest relative
 * residual |N/D - h| / max(|h|, 1) over the points, or INFINITY on failure.
 */
static double fit_rational(const double complex *xs, const double complex *hs, size_t m,
                           int n, double *d, double *b)
{
    size_t nu = (size_t)n + 4 * (size_t)(n + 1);
    size_t rows = 2 * 4 * m;
    double *Amat = malloc(rows * nu * sizeof *Amat);
    double *rhs = malloc((rows > nu ? rows : nu) * sizeof *rhs);
    double *w = malloc(m * sizeof *w);
    double *sv = malloc(nu * sizeof *sv);
    double res = INFINITY;
    if (Amat == NULL || rhs == NULL || w == NULL || sv == NULL)
        goto done;
    for (size_t k = 0; k < m; k++)
        w[k] = 1.0;
    for (int it = 0; it < 8; it++) {
        memset(Amat, 0, rows * nu * sizeof *Amat);
        size_t r = 0;
        for (size_t k = 0; k < m; k++) {
            double complex x = xs[k];
            for (int i = 0; i < 4; i++) {
                double complex h = hs[4 * k + (size_t)i];
                double complex xp = 1.0;
                double complex row[64];
                for (size_t c = 0; c < nu; c++)
                    row[c] = 0.0;
                for (int j = 0; j <= n; j++) {
                    if (j < n)
                        row[j] = -h * xp;                         /* -h d_j x^j */
                    row[(size_t)n + (size_t)i * (size_t)(n + 1) + (size_t)j] = xp; /* b_ij x^j */
                    if (j < n)
                        xp *= x;
                }
                double complex rr = h * xp; /* h x^n */
                for (size_t c = 0; c < nu; c++) {
                    Amat[r * nu + c] = creal(row[c]) * w[k];
                    Amat[(r + 1) * nu + c] = cimag(row[c]) * w[k];
                }
                rhs[r] = creal(rr) * w[k];
                rhs[r + 1] = cimag(rr) * w[k];
                r += 2;
            }
        }
        lapack_int rank;
        lapack_int info = LAPACKE_dgelsd(LAPACK_ROW_MAJOR, (lapack_int)rows, (lapack_int)nu, 1,
                                         Amat, (lapack_int)nu, rhs, 1, sv, 1e-13, &rank);
        if (info != 0)
            goto done;
        for (int j = 0; j < n; j++)
            d[j] = rhs[j];
        for (int i = 0; i < 4; i++)
            for (int j = 0; j <= n; j++)
                b[i * (n + 1) + j] = rhs[(size_t)n + (size_t)i * (size_t)(n + 1) + (size_t)j];
        /* SK weights 1/|D(x)| for the next pass; the residual of this one */
        res = 0.0;
        for (size_t k = 0; k < m; k++) {
            double complex x = xs[k], den = 0.0, xp = 1.0;
            for (int j = 0; j < n; j++) {
                den += d[j] * xp;
                xp *= x;
            }
            den += xp;
            w[k] = 1.0 / fmax(cabs(den), 1e-300);
            for (int i = 0; i < 4; i++) {
                double complex num = 0.0, xq = 1.0;
                for (int j = 0; j <= n; j++) {
                    num += b[i * (n + 1) + j] * xq;
                    xq *= x;
                }
                double complex h = hs[4 * k + (size_t)i];
                double e = cabs(num / den - h) / fmax(cabs(h), 1.0);
                if (e > res)
                    res = e;
            }
        }
    }
done:
    free(Amat);
    free(rhs);
    free(w);
    free(sv);
    return res;
}

shimmy_status model_tyre_ss_build(int model, double a, double sigma, double t_p,
                                  const model_tyre_ss_params *par, model_tyre_ss *out,
                                  char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    out->model = model;
    if (model < 0 || model >= TYRE_N_MODELS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "tyre model %d unknown", model);
    tyre_bound bnd;
    shimmy_status st = bind_model(model, a, sigma, t_p, &bnd, err, errlen);
    if (st)
        return st;
    out->a = bnd.a;
    out->sigma = bnd.sigma;
    out->t_p = bnd.t_p;
    if (model == TYRE_STRAIGHT_TANGENT) {
        /* eq. 2.1: sigma dalpha'/ds + alpha' = alpha + a phi (with
         * phi = -psi'/V: V psi - a psi' - y_c' = V (alpha + a phi));
         * F_y = C_fa alpha', M_z = -t_p C_fa alpha'. */
        out->n = 1;
        out->A[0] = -1.0 / sigma;
        out->B[0] = 1.0 / sigma;
        out->B[1] = a / sigma;
        out->C[0] = 1.0;
        out->C[1] = -t_p;
        return SHIMMY_OK;
    }
    model_tyre_ss_params defaults;
    if (par == NULL) {
        model_tyre_ss_params_init(&defaults);
        par = &defaults;
    }
    const double L = a + sigma;
    const double scale[4] = {1.0, L, L, L * L};
    size_t m = par->n_points < 20 ? 20 : par->n_points;
    double complex *xs = malloc(m * sizeof *xs);
    double complex *hs = malloc(4 * m * sizeof *hs);
    if (xs == NULL || hs == NULL) {
        free(xs);
        free(hs);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    /* wavelengths log-spaced from lambda_min a to 4000 a, plus q = 0 */
    double lmin = (par->lambda_min > 0 ? par->lambda_min : 4.0) * a, lmax = 4000.0 * a;
    for (size_t k = 0; k < m; k++) {
        double complex q;
        if (k == 0)
            q = 0.0;
        else {
            double f = (double)(k - 1) / (double)(m - 2);
            double lambda = lmax * pow(lmin / lmax, f);
            q = I * 2.0 * M_PI / lambda;
        }
        double complex h[4];
        exact_eval(&bnd, q, h);
        xs[k] = q * L;
        for (int i = 0; i < 4; i++)
            hs[4 * k + (size_t)i] = h[i] / scale[i];
    }
    int nmax = par->order > 0 ? par->order : model_tyre_ss_order(model);
    if (nmax > MODEL_TYRE_SS_MAX / 2)
        nmax = MODEL_TYRE_SS_MAX / 2;
    int n0 = (par->order > 0 || is_delay_model(model)) ? nmax : 1;
    double d[MODEL_TYRE_SS_MAX], b[4 * (MODEL_TYRE_SS_MAX + 1)];
    int n = 0;
    double res = INFINITY;
    for (int nn = n0; nn <= nmax; nn++) {
        res = fit_rational(xs, hs, m, nn, d, b);
        n = nn;
        if (is_delay_model(model) || par->order > 0 || res < 1e-9)
            break;
    }
    free(xs);
    free(hs);
    if (!isfinite(res) || (!is_delay_model(model) && par->order <= 0 && res >= 1e-6))
        return shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                           "%s: no rational state-space form up to order %d (residual %g)",
                           model_tyre_ss_name(model), nmax, res);
    /* Companion matrix in x = qL: dz/dx = Ac z + e_n u; poles must be stable. */
    double Ac[MODEL_TYRE_SS_MAX * MODEL_TYRE_SS_MAX] = {0};
    for (int i = 0; i + 1 < n; i++)
        Ac[i * n + i + 1] = 1.0;
    for (int j = 0; j < n; j++)
        Ac[(n - 1) * n + j] = -d[j];
    double re[MODEL_TYRE_SS_MAX], im[MODEL_TYRE_SS_MAX];
    st = model_eig(Ac, (size_t)n, re, im, NULL, err, errlen);
    if (st)
        return st;
    for (int j = 0; j < n; j++)
        if (!(re[j] < 0))
            return shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                               "%s: the rational approximation of order %d has an unstable "
                               "pole (%g%+gi per a+sigma); choose another order",
                               model_tyre_ss_name(model), n, re[j], im[j]);
    /* Does phi act at all (Moreland: H_Fy,phi = H_Mz,phi = 0)? */
    int phi_acts = 0;
    for (int i = 2; i < 4; i++)
        for (int j = 0; j <= n; j++)
            if (fabs(b[i * (n + 1) + j]) > 1e-12)
                phi_acts = 1;
    size_t nb = phi_acts ? 2 : 1, N = nb * (size_t)n;
    out->n = N;
    for (size_t blk = 0; blk < nb; blk++) {
        size_t o = blk * (size_t)n;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                out->A[(o + (size_t)i) * N + o + (size_t)j] = Ac[i * n + j] / L;
        out->B[(o + (size_t)n - 1) * 2 + blk] = 1.0 / L;
        for (int r = 0; r < 2; r++) {
            int fi = (int)blk * 2 + r; /* h index: alpha -> 0, 1; phi -> 2, 3 */
            double bn = b[fi * (n + 1) + n];
            for (int j = 0; j < n; j++)
                out->C[(size_t)r * N + o + (size_t)j] = (b[fi * (n + 1) + j] - bn * d[j]) * scale[fi];
            out->D[r * 2 + (int)blk] = bn * scale[fi];
        }
    }
    return SHIMMY_OK;
}

void model_tyre_ss_transfer(const model_tyre_ss *t, double complex q, double complex h[4])
{
    /* (qI - A) X = B, solved by complex Gaussian elimination (n <= 16). */
    size_t n = t->n;
    double complex M[MODEL_TYRE_SS_MAX][MODEL_TYRE_SS_MAX + 2];
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++)
            M[i][j] = (i == j ? q : 0.0) - t->A[i * n + j];
        M[i][n] = t->B[i * 2];
        M[i][n + 1] = t->B[i * 2 + 1];
    }
    for (size_t c = 0; c < n; c++) {
        size_t p = c;
        for (size_t r = c + 1; r < n; r++)
            if (cabs(M[r][c]) > cabs(M[p][c]))
                p = r;
        if (p != c)
            for (size_t j = 0; j < n + 2; j++) {
                double complex tmp = M[c][j];
                M[c][j] = M[p][j];
                M[p][j] = tmp;
            }
        for (size_t r = 0; r < n; r++) {
            if (r == c || M[c][c] == 0.0)
                continue;
            double complex f = M[r][c] / M[c][c];
            for (size_t j = c; j < n + 2; j++)
                M[r][j] -= f * M[c][j];
        }
    }
    for (int out = 0; out < 2; out++)
        for (int in = 0; in < 2; in++) {
            double complex s = t->D[out * 2 + in];
            for (size_t i = 0; i < n; i++)
                s += t->C[(size_t)out * n + i] * M[i][n + (size_t)in] / M[i][i];
            h[in * 2 + out] = s; /* h0 Fy,alpha h1 Mz,alpha h2 Fy,phi h3 Mz,phi */
        }
}

void model_tyre_ss_exact(const model_tyre_ss *t, double complex q, double complex h[4])
{
    tyre_bound b;
    if (bind_model(t->model, t->a, t->sigma, t->t_p, &b, NULL, 0)) {
        h[0] = h[1] = h[2] = h[3] = NAN;
        return;
    }
    exact_eval(&b, q, h);
}

double model_tyre_ss_error(const model_tyre_ss *t, double lambda_min, double lambda_max,
                           size_t n)
{
    const double sc[4] = {1.0, t->a, t->a, t->a * t->a};
    double worst = 0.0;
    for (size_t k = 0; k < n; k++) {
        double f = n > 1 ? (double)k / (double)(n - 1) : 0.0;
        double lambda = lambda_max * pow(lambda_min / lambda_max, f);
        double complex q = I * 2.0 * M_PI / lambda, he[4], hs[4];
        model_tyre_ss_exact(t, q, he);
        model_tyre_ss_transfer(t, q, hs);
        for (int i = 0; i < 4; i++) {
            double e = cabs(hs[i] - he[i]) / fmax(cabs(he[i]), sc[i]);
            if (e > worst)
                worst = e;
        }
    }
    return worst;
}

double model_tyre_ss_energy(const model_tyre_ss *t, double lambda, double eta, double xi)
{
    tyre_bound b;
    if (bind_model(t->model, t->a, t->sigma, t->t_p, &b, NULL, 0))
        return NAN;
    return model_tyre_energy(&b, lambda, eta, xi);
}

int model_tyre_ss_circle(const model_tyre_ss *t, double lambda, double *xc, double *yc,
                         double *r, int *inside_unstable)
{
    tyre_bound b;
    if (bind_model(t->model, t->a, t->sigma, t->t_p, &b, NULL, 0))
        return -1;
    model_tyre_circle c;
    model_tyre_circle_at(&b, lambda, &c);
    if (c.kind != MODEL_TYRE_CIRCLE)
        return -1;
    *xc = c.xc;
    *yc = c.yc;
    *r = c.r;
    *inside_unstable = c.inside_is_unstable;
    return 0;
}
