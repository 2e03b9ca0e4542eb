/*
 * gear_eig.c - eigen-analysis of the gear models: eigenvalues (LAPACKE
 * dgeev), the mode at road level (eta, xi, wavelength: DESIGN.md section 11),
 * tracking over a sweep by eigenvector continuity (MAC), the threshold speed
 * by root bracketing, the open-loop transfer function (eq. 2.29-2.38) and its
 * margins.
 */
#include "common/linalg.h"
#include "common/numeric.h"
#include "model/gear.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NMAX MODEL_GEAR_MAX_N

shimmy_status model_eig(const double *A, size_t n, double *re, double *im,
                        double complex *vecs, char *err, size_t errlen)
{
    if (n == 0 || n > NMAX)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "eigenvalues of %zu x %zu", n, n);
    return shimmy_eig(A, n, re, im, vecs, err, errlen);
}

double model_mac(const double complex *a, const double complex *b, size_t n)
{
    double complex ab = 0;
    double aa = 0, bb = 0;
    for (size_t i = 0; i < n; i++) {
        ab += conj(a[i]) * b[i];
        aa += creal(a[i] * conj(a[i]));
        bb += creal(b[i] * conj(b[i]));
    }
    if (aa <= 0 || bb <= 0)
        return 0.0;
    return creal(ab * conj(ab)) / (aa * bb);
}

static int mode_class(const model_gear_mode *m) { return m->im > 0 ? 0 : m->im == 0 ? 1 : 2; }

static int mode_cmp(const void *pa, const void *pb)
{
    const model_gear_mode *a = pa, *b = pb;
    if (mode_class(a) != mode_class(b))
        return mode_class(a) < mode_class(b) ? -1 : 1; /* oscillatory, real, conjugates */
    if (a->im != b->im)
        return a->im < b->im ? -1 : 1;
    if (a->re != b->re)
        return a->re > b->re ? -1 : 1;
    return 0;
}

/* Modes of ports p (A, with the output rows 3 = y_c and 4 = psi); with
 * `all` the conjugates (Im < 0) too, sorted last. */
static shimmy_status modes_of(const model_gear_ss *p, int all, model_gear_mode *modes,
                              size_t *nm, char *err, size_t errlen)
{
    const size_t n = p->n;
    double re[NMAX], im[NMAX];
    double complex vec[NMAX * NMAX];
    shimmy_status st = model_eig(p->A, n, re, im, vec, err, errlen);
    if (st)
        return st;
    size_t k = 0;
    for (size_t j = 0; j < n; j++) {
        if (im[j] < 0 && !all)
            continue;
        model_gear_mode *m = &modes[k++];
        memset(m, 0, sizeof *m);
        m->re = re[j];
        m->im = im[j];
        m->freq_hz = im[j] / (2 * M_PI);
        double mag = hypot(re[j], im[j]);
        m->damping = mag > 0 ? -re[j] / mag : NAN;
        /* normalise: unit norm, largest entry real positive */
        double nrm = 0;
        size_t big = 0;
        for (size_t i = 0; i < n; i++) {
            double a = cabs(vec[i * n + j]);
            nrm += a * a;
            if (a > cabs(vec[big * n + j]))
                big = i;
        }
        nrm = sqrt(nrm);
        double complex ph = vec[big * n + j] != 0 ? conj(vec[big * n + j]) / cabs(vec[big * n + j]) : 1;
        for (size_t i = 0; i < n; i++)
            m->vec[i] = nrm > 0 ? vec[i * n + j] * ph / nrm : 0;
        m->eta_m = m->xi_deg = m->wavelength_m = NAN;
        if (im[j] > 0) {
            double complex yc = 0, psi = 0;
            for (size_t i = 0; i < n; i++) {
                yc += p->C[3 * n + i] * m->vec[i];
                psi += p->C[4 * n + i] * m->vec[i];
            }
            if (cabs(psi) > 1e-14 * (cabs(yc) + 1e-300)) {
                double complex r = yc / psi;
                m->eta_m = cabs(r);
                double xi = carg(r) * SHIMMY_DEG_PER_RAD;
                if (xi < 0)
                    xi += 360.0;
                if (xi >= 360.0)
                    xi -= 360.0;
                m->xi_deg = xi;
            }
            m->wavelength_m = p->v_mps > 0 ? 2 * M_PI * p->v_mps / im[j] : NAN;
        }
    }
    qsort(modes, k, sizeof *modes, mode_cmp);
    *nm = k;
    return SHIMMY_OK;
}

shimmy_status model_gear_modes(const model_gear *g, double v_mps, model_gear_mode *modes,
                               size_t *n_modes, char *err, size_t errlen)
{
    model_gear_ss p;
    model_gear_ss_init(&p);
    shimmy_status st = model_gear_ss_build(g, v_mps, 0, &p, err, errlen);
    if (!st)
        st = modes_of(&p, 0, modes, n_modes, err, errlen);
    model_gear_ss_release(&p);
    return st;
}

shimmy_status model_gear_max_real(const model_gear *g, double v_mps, double *max_re,
                                  char *err, size_t errlen)
{
    model_gear_ss p;
    model_gear_ss_init(&p);
    shimmy_status st = model_gear_ss_build(g, v_mps, 0, &p, err, errlen);
    if (!st) {
        double re[NMAX], im[NMAX];
        st = model_eig(p.A, p.n, re, im, NULL, err, errlen);
        if (!st) {
            double mx = -INFINITY;
            for (size_t j = 0; j < p.n; j++)
                if (re[j] > mx)
                    mx = re[j];
            *max_re = mx;
        }
    }
    model_gear_ss_release(&p);
    return st;
}

/* ------------------------------------------------------------ sweep -- */

void model_gear_sweep_init(model_gear_sweep *s) { memset(s, 0, sizeof *s); }
void model_gear_sweep_release(model_gear_sweep *s)
{
    if (s == NULL)
        return;
    free(s->v_mps);
    free(s->modes);
    model_gear_sweep_init(s);
}

/* All n eigenvalues at v (conjugates included), for tracking. */
static shimmy_status modes_all(const model_gear *g, double v, model_gear_mode *m, size_t *nm,
                               size_t *nstate, char *err, size_t errlen)
{
    model_gear_ss p;
    model_gear_ss_init(&p);
    shimmy_status st = model_gear_ss_build(g, v, 0, &p, err, errlen);
    if (!st)
        st = modes_of(&p, 1, m, nm, err, errlen);
    *nstate = p.n;
    model_gear_ss_release(&p);
    return st;
}

shimmy_status model_gear_sweep_run(const model_gear *g, const double *v_mps, size_t n,
                                   model_gear_sweep *out, char *err, size_t errlen)
{
    model_gear_sweep_release(out);
    if (n == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "sweep: no speeds");
    model_gear_mode cur[NMAX];
    size_t nm = 0, nstate = 0;
    shimmy_status st = modes_all(g, v_mps[0], cur, &nm, &nstate, err, errlen);
    if (st)
        return st;
    out->v_mps = malloc(n * sizeof *out->v_mps);
    out->modes = malloc(n * nm * sizeof *out->modes);
    if (out->v_mps == NULL || out->modes == NULL) {
        model_gear_sweep_release(out);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    out->n_speeds = n;
    out->n_modes = nm;
    memcpy(out->v_mps, v_mps, n * sizeof *v_mps);
    memcpy(out->modes, cur, nm * sizeof *cur);
    for (size_t i = 1; i < n; i++) {
        model_gear_mode next[NMAX];
        size_t nn = 0, ns2 = 0;
        st = modes_all(g, v_mps[i], next, &nn, &ns2, err, errlen);
        if (!st && nn != nm)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC, "sweep: %zu eigenvalues at %g m/s "
                             "but %zu at %g m/s", nm, v_mps[0], nn, v_mps[i]);
        if (st) {
            model_gear_sweep_release(out);
            return st;
        }
        /* greedy assignment against the previous row: repeatedly the pair
         * (previous k, new j) of the best score, MAC minus 0.1 x the relative
         * eigenvalue distance (which keeps a mode and its conjugate, whose
         * shapes are alike when lightly damped, apart), until all assigned */
        const model_gear_mode *prev = &out->modes[(i - 1) * nm];
        int used_prev[NMAX] = {0}, used_new[NMAX] = {0};
        double score[NMAX][NMAX];
        for (size_t k = 0; k < nm; k++)
            for (size_t j = 0; j < nm; j++) {
                double dl = hypot(prev[k].re - next[j].re, prev[k].im - next[j].im);
                double sc = fmax(hypot(prev[k].re, prev[k].im), 1.0);
                score[k][j] = model_mac(prev[k].vec, next[j].vec, nstate) - 0.1 * dl / sc;
            }
        model_gear_mode *row = &out->modes[i * nm];
        for (size_t a = 0; a < nm; a++) {
            double best = -INFINITY;
            size_t bk = 0, bj = 0;
            for (size_t k = 0; k < nm; k++) {
                if (used_prev[k])
                    continue;
                for (size_t j = 0; j < nm; j++)
                    if (!used_new[j] && score[k][j] > best) {
                        best = score[k][j];
                        bk = k;
                        bj = j;
                    }
            }
            used_prev[bk] = used_new[bj] = 1;
            row[bk] = next[bj];
        }
    }
    return SHIMMY_OK;
}

shimmy_status model_gear_threshold(const model_gear *g, double v0, double v1, size_t n_scan,
                                   double tol_mps, double *v_threshold, int *unstable_at_v0,
                                   char *err, size_t errlen)
{
    if (!(v0 > 0 && v1 > v0 && n_scan >= 2 && tol_mps > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "threshold: need 0 < v0 < v1, >= 2 scan points, tol > 0");
    double prev_v = v0, prev_r;
    shimmy_status st = model_gear_max_real(g, v0, &prev_r, err, errlen);
    if (st)
        return st;
    *unstable_at_v0 = prev_r > 0;
    *v_threshold = NAN;
    for (size_t i = 1; i < n_scan; i++) {
        double v = v0 + (v1 - v0) * (double)i / (double)(n_scan - 1), r;
        st = model_gear_max_real(g, v, &r, err, errlen);
        if (st)
            return st;
        if ((prev_r > 0) != (r > 0) && !(prev_r > 0)) {
            /* bisection on [prev_v, v] */
            double lo = prev_v, hi = v;
            while (hi - lo > tol_mps) {
                double mid = 0.5 * (lo + hi), rm;
                st = model_gear_max_real(g, mid, &rm, err, errlen);
                if (st)
                    return st;
                if (rm > 0)
                    hi = mid;
                else
                    lo = mid;
            }
            *v_threshold = 0.5 * (lo + hi);
            return SHIMMY_OK;
        }
        prev_v = v;
        prev_r = r;
    }
    return SHIMMY_OK;
}

/* --------------------------------------------------------- open loop -- */

shimmy_status model_gear_open_loop_s(const model_gear *g, double v_mps,
                                     const double complex *s_per_s, size_t n, double complex *h,
                                     char *err, size_t errlen)
{
    if (!(v_mps > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "open loop: speed must be > 0");
    if (g->tyre_model != model_tyre_ss_find("straight_tangent"))
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "open loop (eq. 2.29-2.38) is defined for the straight tangent "
                           "tyre model");
    model_gear_ss p;
    model_gear_ss_init(&p);
    shimmy_status st = model_gear_ss_build(g, v_mps, MODEL_GEAR_NO_TYRE_FORCES, &p, err, errlen);
    if (st)
        return st;
    const size_t N = p.n, nu = p.nu;
    /* alpha_1 = psi - a dpsi/dt / V - dy_c/dt / V (eq. 2.28) over x */
    double ca[NMAX];
    for (size_t j = 0; j < N; j++)
        ca[j] = p.C[4 * N + j] - g->a / v_mps * p.C[6 * N + j] - p.C[5 * N + j] / v_mps;
    const double ntyre = g->type == MODEL_GEAR_TWIN_WHEEL ? 2.0 : 1.0;
    for (size_t k = 0; k < n; k++) {
        double complex s = s_per_s[k];
        lapack_complex_double Mz[NMAX * NMAX], bz[NMAX];
        lapack_int ipiv[NMAX];
        for (size_t i = 0; i < N; i++) {
            for (size_t j = 0; j < N; j++)
                Mz[i * N + j] = (i == j ? s : 0) - p.A[i * N + j];
            bz[i] = p.B[i * nu + 1]; /* the side force, where it acts (u[1]) */
        }
        lapack_int info = LAPACKE_zgesv(LAPACK_ROW_MAJOR, (lapack_int)N, 1, Mz, (lapack_int)N,
                                        ipiv, bz, 1);
        if (info != 0) {
            model_gear_ss_release(&p);
            return shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                               "open loop: singular at s = %g%+gi (a pole of the structure)",
                               creal(s), cimag(s));
        }
        double complex hlg = 0;
        for (size_t j = 0; j < N; j++)
            hlg += ca[j] * bz[j];                                             /* eq. 2.37 */
        double complex htyre = ntyre * g->cfa / (g->sigma / v_mps * s + 1.0); /* eq. 2.29 */
        h[k] = -hlg * htyre;                                                  /* eq. 2.38 */
    }
    model_gear_ss_release(&p);
    return SHIMMY_OK;
}

shimmy_status model_gear_open_loop(const model_gear *g, double v_mps, const double *f_hz,
                                   size_t n, double complex *h, char *err, size_t errlen)
{
    for (size_t k = 0; k < n; k++) {
        double complex s = I * 2 * M_PI * f_hz[k];
        shimmy_status st = model_gear_open_loop_s(g, v_mps, &s, 1, &h[k], err, errlen);
        if (st)
            return st;
    }
    return SHIMMY_OK;
}

void model_margins_compute(const double *f_hz, const double complex *h, size_t n,
                           model_margins *m)
{
    m->gain_margin_db = m->gain_freq_hz = m->phase_margin_deg = m->phase_freq_hz = NAN;
    if (n < 2)
        return;
    /* unwrapped phase in degrees */
    double prev = carg(h[0]) * SHIMMY_DEG_PER_RAD, offs = 0;
    double ph0 = prev;
    for (size_t k = 1; k < n; k++) {
        double raw = carg(h[k]) * SHIMMY_DEG_PER_RAD;
        double d = raw - prev;
        if (d > 180)
            offs -= 360;
        else if (d < -180)
            offs += 360;
        prev = raw;
        double ph1 = raw + offs;
        double a0 = cabs(h[k - 1]), a1 = cabs(h[k]);
        /* phase crossing of -180 (mod 360) */
        double kk = floor((ph0 + 180.0) / 360.0), kk1 = floor((ph1 + 180.0) / 360.0);
        if (kk != kk1) {
            double target = (kk > kk1 ? kk : kk1) * 360.0 - 180.0;
            double t = (target - ph0) / (ph1 - ph0);
            double amp = a0 + t * (a1 - a0);
            double gm = -20 * log10(amp);
            if (isnan(m->gain_margin_db) || gm < m->gain_margin_db) {
                m->gain_margin_db = gm;
                m->gain_freq_hz = f_hz[k - 1] + t * (f_hz[k] - f_hz[k - 1]);
            }
        }
        if ((a0 - 1) * (a1 - 1) < 0) {
            /* the phase distance to -180 deg at |H| = 1 */
            double t = (1 - a0) / (a1 - a0);
            double ph = ph0 + t * (ph1 - ph0);
            double w = fmod(ph, 360.0);
            if (w > 180)
                w -= 360;
            if (w <= -180)
                w += 360;
            double pm = 180.0 - fabs(w);
            if (isnan(m->phase_margin_deg) || pm < m->phase_margin_deg) {
                m->phase_margin_deg = pm;
                m->phase_freq_hz = f_hz[k - 1] + t * (f_hz[k] - f_hz[k - 1]);
            }
        }
        ph0 = ph1;
    }
}
