/* char_test.h - helpers shared by the tests of the characteristics stage
 * (header-only): a seeded Gaussian generator and array-level inputs built
 * from the exact motion of a synthetic scenario (testdata.h) plus noise and
 * faults of the kind the motion stage leaves. */
#ifndef SHIMMY_CHAR_TEST_H
#define SHIMMY_CHAR_TEST_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "identify/identify.h"
#include "testdata/testdata.h"

#define CT_DEG (M_PI / 180.0)

typedef struct ct_rng {
    uint64_t s;
} ct_rng;

static inline uint64_t ct_next(ct_rng *r)
{
    /* splitmix64 */
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static inline double ct_uniform(ct_rng *r)
{
    return (double)(ct_next(r) >> 11) * 0x1.0p-53;
}

static inline double ct_gauss(ct_rng *r)
{
    double u = ct_uniform(r), v = ct_uniform(r);
    if (u < 1e-300)
        u = 1e-300;
    return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

/*
 * Noise and faults of the array-level inputs (what a motion stage leaves):
 * white noise on y_c and psi, slow drift (two sines below 2 Hz: the
 * high-pass filter's leftovers of the aircraft's own motion), speed and
 * wheel-speed noise, the ends of the record marked unreliable (filter
 * transients), the samples around acceleration dropouts marked unreliable,
 * speed dropouts NaN, and a clipped lateral channel: y_c clamped and marked
 * lateral_invalid from the clip time on.
 */
typedef struct ct_noise {
    double y_sd_m, psi_sd_rad;         /* white, per sample */
    double y_drift_m, psi_drift_rad;   /* amplitude of each drift sine */
    double v_sd_mps, wheel_sd_hz;
    double end_s;                      /* unreliable at each end */
    double gap_margin_s;               /* unreliable around dropouts */
} ct_noise;

static inline void ct_noise_default(ct_noise *n)
{
    /* white noise about twice (in amplitude) the in-band noise the simulated
     * accelerometers leave after double integration near 15 Hz */
    n->y_sd_m = 0.03e-3;
    n->psi_sd_rad = 0.003 * CT_DEG;
    n->y_drift_m = 0.3e-3;
    n->psi_drift_rad = 0.01 * CT_DEG;
    n->v_sd_mps = 0.05;
    n->wheel_sd_hz = 0.3 / (2 * M_PI);
    n->end_s = 0.5;
    n->gap_margin_s = 0.3;
}

typedef struct ct_input {
    testdata_scenario scn;
    ident_char_input in;
    double *y_c, *psi, *v, *wheel[2];
    unsigned char *reason;
} ct_input;

static inline void ct_free(ct_input *c)
{
    free(c->y_c);
    free(c->psi);
    free(c->v);
    free(c->wheel[0]);
    free(c->wheel[1]);
    free(c->reason);
    memset(c, 0, sizeof *c);
}

/* Builds the input of scenario `name`, seed `seed`; noise NULL: exact. */
static inline int ct_make(ct_input *c, const char *name, uint64_t seed,
                          const ct_noise *noise)
{
    memset(c, 0, sizeof *c);
    char err[SHIMMY_ERRLEN];
    if (testdata_scenario_make(name, seed, &c->scn, err, sizeof err) != SHIMMY_OK)
        return -1;
    const testdata_scenario *s = &c->scn;
    size_t n = (size_t)floor((s->t_end_s - s->t_start_s) * s->rate_hz) + 1;
    c->y_c = malloc(n * sizeof(double));
    c->psi = malloc(n * sizeof(double));
    c->v = malloc(n * sizeof(double));
    c->wheel[0] = malloc(n * sizeof(double));
    c->wheel[1] = malloc(n * sizeof(double));
    c->reason = calloc(n, 1);
    if (!c->y_c || !c->psi || !c->v || !c->wheel[0] || !c->wheel[1] || !c->reason) {
        ct_free(c);
        return -1;
    }
    ct_rng r = {seed * 7919u + 17u};
    double ph[4];
    for (int k = 0; k < 4; k++)
        ph[k] = 2 * M_PI * ct_uniform(&r);
    double peak = 0; /* lateral peak over the 1.5 periods before the clip */
    const testdata_clip *clip = &s->clip;
    int clipped = clip->present && s->faults;
    if (clipped) {
        double f = testdata_event_frequency(s, clip->t_s);
        for (double t = clip->t_s - 1.5 / f; t < clip->t_s; t += 1e-4) {
            testdata_motion m;
            testdata_motion_eval(s, t, &m);
            peak = fmax(peak, fabs(m.y_c.v));
        }
    }
    for (size_t i = 0; i < n; i++) {
        double t = s->t_start_s + (double)i / s->rate_hz;
        testdata_motion m;
        testdata_motion_eval(s, t, &m);
        double y = m.y_c.v, p = m.psi.v, v = testdata_ground_speed(s, t);
        double w0 = testdata_wheel_speed(s, 0, t) / (2 * M_PI);
        double w1 = testdata_wheel_speed(s, 1, t) / (2 * M_PI);
        if (noise != NULL) {
            y += noise->y_sd_m * ct_gauss(&r) +
                 noise->y_drift_m * (sin(2 * M_PI * 0.45 * t + ph[0]) +
                                     sin(2 * M_PI * 1.3 * t + ph[1]));
            p += noise->psi_sd_rad * ct_gauss(&r) +
                 noise->psi_drift_rad * (sin(2 * M_PI * 0.7 * t + ph[2]) +
                                         sin(2 * M_PI * 1.9 * t + ph[3]));
            v += noise->v_sd_mps * ct_gauss(&r);
            w0 += noise->wheel_sd_hz * ct_gauss(&r);
            w1 += noise->wheel_sd_hz * ct_gauss(&r);
            if (t < s->t_start_s + noise->end_s || t > s->t_end_s - noise->end_s)
                c->reason[i] |= IDENT_CHAR_UNRELIABLE;
        }
        if (clipped && t >= clip->t_s) {
            y = fmax(-0.8 * peak, fmin(0.8 * peak, y));
            c->reason[i] |= IDENT_CHAR_LATERAL_INVALID;
        }
        if (s->faults && noise != NULL)
            for (size_t d = 0; d < s->n_dropouts; d++) {
                const testdata_dropout *dr = &s->dropouts[d];
                testdata_quantity q = s->sensors[dr->sensor].quantity;
                if (q == TESTDATA_Q_GROUND_SPEED) {
                    if (t >= dr->t_start_s && t < dr->t_end_s)
                        v = NAN;
                } else if (q == TESTDATA_Q_ACCELERATION &&
                           t >= dr->t_start_s - noise->gap_margin_s &&
                           t < dr->t_end_s + noise->gap_margin_s) {
                    c->reason[i] |= IDENT_CHAR_UNRELIABLE;
                }
            }
        c->y_c[i] = y;
        c->psi[i] = p;
        c->v[i] = v;
        c->wheel[0][i] = w0;
        c->wheel[1][i] = w1;
    }
    ident_char_input *in = &c->in;
    memset(in, 0, sizeof *in);
    in->n = n;
    in->t0_s = s->t_start_s;
    in->rate_hz = s->rate_hz;
    in->y_c = c->y_c;
    in->psi = c->psi;
    in->v = c->v;
    in->reason = c->reason;
    in->n_wheels = 2;
    in->wheel_hz[0] = c->wheel[0];
    in->wheel_hz[1] = c->wheel[1];
    return 0;
}

static inline int ct_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of n values (the array is left as it was). */
static inline double char_median_copy(const double *x, size_t n)
{
    double *c = malloc(n * sizeof *c);
    if (c == NULL || n == 0) {
        free(c);
        return NAN;
    }
    memcpy(c, x, n * sizeof *c);
    qsort(c, n, sizeof *c, ct_cmp);
    double m = n % 2 ? c[n / 2] : 0.5 * (c[n / 2 - 1] + c[n / 2]);
    free(c);
    return m;
}

/* Parameters from the scenario's tyre. */
static inline void ct_params(const testdata_scenario *s, ident_char_params *p)
{
    ident_char_params_init(p);
    model_tyre_params_init(&p->tyre, s->a_m, s->sigma_m, s->tp_m);
}

#endif
