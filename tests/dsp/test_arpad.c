/* Burg AR fit, linear prediction and AR edge padding: closed forms and exact
 * continuation of sums of (damped) sinusoids. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "tests/support/test_support.h"

/* AR(1) of a geometric sequence x_i = r^i: the reflection coefficient is
 * k = -2 sum r^i r^(i-1) / sum (r^2i + r^2(i-1)) = -2 r / (1 + r^2) exactly. */
static void burg_ar1_closed_form(void **state)
{
    (void)state;
    enum { N = 50 };
    double x[N], a[2], work[2 * N];
    for (double r = 0.3; r < 1.0; r += 0.3) {
        for (int i = 0; i < N; i++)
            x[i] = pow(r, i);
        dsp_burg(x, N, 1, a, work);
        assert_close(a[0], 1.0, 0, 0);
        assert_close(a[1], -2.0 * r / (1.0 + r * r), 1e-13, 0);
    }
}

/* Order 2 against a direct (non-recursive, not in place) evaluation of the
 * lattice: k1 from the data, the order-1 forward and backward errors
 * written out, k2 minimising their summed energy, then a = step-up(k1, k2);
 * and the k2 found is a minimum (perturbing it raises the error energy). */
static void burg_order2_direct(void **state)
{
    (void)state;
    enum { N = 200 };
    double x[N], f1[N], b1[N], a[3], work[2 * N];
    for (int i = 0; i < N; i++)
        x[i] = sin(0.3 * i) + 0.5 * sin(1.1 * i + 0.2) + 0.1 * cos(2.3 * i);
    double num = 0, den = 0;
    for (int i = 1; i < N; i++) {
        num += x[i] * x[i - 1];
        den += x[i] * x[i] + x[i - 1] * x[i - 1];
    }
    double k1 = -2 * num / den;
    for (int i = 1; i < N; i++) {
        f1[i] = x[i] + k1 * x[i - 1];  /* forward error of order 1 at i */
        b1[i] = x[i - 1] + k1 * x[i];  /* backward error of order 1 at i-1.. i */
    }
    num = den = 0;
    for (int i = 2; i < N; i++) {
        num += f1[i] * b1[i - 1];
        den += f1[i] * f1[i] + b1[i - 1] * b1[i - 1];
    }
    double k2 = -2 * num / den;
    dsp_burg(x, N, 2, a, work);
    assert_close(a[1], k1 + k2 * k1, 1e-12, 0);
    assert_close(a[2], k2, 1e-12, 0);
    double e0 = 0, e1 = 0;
    for (int i = 2; i < N; i++) {
        double fp = f1[i] + k2 * b1[i - 1], bp = b1[i - 1] + k2 * f1[i];
        double fq = f1[i] + (k2 + 1e-3) * b1[i - 1], bq = b1[i - 1] + (k2 + 1e-3) * f1[i];
        e0 += fp * fp + bp * bp;
        e1 += fq * fq + bq * bq;
    }
    assert_true(e1 > e0);
}

/* With the exact AR(2) model of a sinusoid, x[i] = 2 cos(w) x[i-1] - x[i-2],
 * the prediction is the sinusoid itself. */
static void prediction_with_exact_model(void **state)
{
    (void)state;
    enum { N = 10, M = 1000 };
    const double w = 0.37;
    double x[N], y[M], a[3] = {1.0, -2.0 * cos(w), 1.0};
    for (int i = 0; i < N; i++)
        x[i] = sin(w * i + 0.5);
    dsp_ar_predict(a, 2, x, N, M, y);
    for (int j = 0; j < M; j++)
        assert_close(y[j], sin(w * (N + j) + 0.5), 1e-10, 1.0);
}

static double tones(double t)
{
    return exp(-0.4 * t) * sin(2 * M_PI * 12.5 * t + 0.3) +
           0.4 * exp(-0.9 * t) * sin(2 * M_PI * 31.0 * t + 1.1);
}

/* White noise: Burg's model is stable, so its prediction decays. */
static void prediction_of_noise_is_bounded(void **state)
{
    (void)state;
    enum { N = 2000, M = 4000, P = 32 };
    double *x = malloc(N * sizeof *x), *y = malloc(M * sizeof *y);
    double *work = malloc(2 * N * sizeof *work), a[P + 1];
    unsigned s = 12345u;
    double peak = 0.0;
    for (int i = 0; i < N; i++) {
        s = s * 1103515245u + 12345u;
        x[i] = (double)(s >> 8) / (double)(1u << 24) - 0.5;
        peak = fmax(peak, fabs(x[i]));
    }
    dsp_burg(x, N, P, a, work);
    dsp_ar_predict(a, P, x, N, M, y);
    double tail = 0.0;
    for (int j = 0; j < M; j++) {
        assert_true(fabs(y[j]) <= 2.0 * peak);
        if (j >= M - 100)
            tail = fmax(tail, fabs(y[j]));
    }
    assert_true(tail < 1e-3 * peak);
    free(x);
    free(y);
    free(work);
}

/* The padded signal: the data in the middle unchanged, both extensions the
 * continuation of the tones (forwards and backwards in time) until the
 * taper, and the last sample of each extension close to 0. */
static void arpad_both_ends(void **state)
{
    (void)state;
    enum { N = 3000, L = 400, T = 100 };
    const double fs = 1024.0;
    dsp_arpad_params p = {.order = 8, .fit_n = 1024, .ext_n = L, .taper_n = T};
    dsp_arpad *h = NULL;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_arpad_create(&p, &h, err, sizeof err), SHIMMY_OK);
    double *x = malloc(N * sizeof *x), *y = malloc((N + 2 * L) * sizeof *y);
    for (int i = 0; i < N; i++)
        x[i] = tones(i / fs);
    assert_int_equal(dsp_arpad_execute(h, x, N, y), 0);
    assert_memory_equal(y + L, x, N * sizeof *x);
    /* Burg's estimate of noise-free tones is slightly biased (it is not the
     * exact AR(4) model), so the continuation drifts slowly: within 2 % of
     * the peak (1.4) over the first 0.1 s. */
    double worst = 0.0;
    for (int j = 0; j < 100; j++) {
        worst = fmax(worst, fabs(y[L + N + j] - tones((N + j) / fs)));
        worst = fmax(worst, fabs(y[L - 1 - j] - tones(-(j + 1) / fs)));
    }
    assert_true(worst < 0.02 * 1.4);
    assert_true(fabs(y[0]) < 1e-3 && fabs(y[N + 2 * L - 1]) < 1e-3);
    /* Too short for the model: zeros. */
    assert_int_equal(dsp_arpad_execute(h, x, 5, y), 0);
    assert_true(y[0] == 0.0 && y[L + 5] == 0.0 && y[L] == x[0]);
    dsp_arpad_destroy(h);
    dsp_arpad_destroy(NULL);
    free(x);
    free(y);
}

static void arpad_bad_parameters(void **state)
{
    (void)state;
    dsp_arpad *h = (dsp_arpad *)&h;
    char err[SHIMMY_ERRLEN];
    dsp_arpad_params p = {.order = 32, .fit_n = 32, .ext_n = 10, .taper_n = 5};
    assert_int_equal(dsp_arpad_create(&p, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_null(h);
    assert_non_null(strstr(err, "fit length > order"));
    p.fit_n = 100;
    p.taper_n = 11;
    assert_int_equal(dsp_arpad_create(&p, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "taper 11"));
}

/* Several channels padded together equal each padded alone, bit for bit:
 * 1 to 5 channels (two per lockstep group, a group with one), one of them
 * all zeros (Burg stops at the first step: zero error energy), one whose
 * prediction grows past the double range (replaced by zeros, counted), and
 * a signal no longer than the order (zeros). */
static void arpad_multi_equals_single(void **state)
{
    (void)state;
    dsp_arpad_params p = {.order = 24, .fit_n = 200, .ext_n = 150, .taper_n = 60};
    dsp_arpad *h = NULL;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_arpad_create(&p, &h, err, sizeof err), SHIMMY_OK);
    enum { NCH = 5, N = 700 };
    static double x[NCH][N], y1[NCH][N + 300], y2[NCH][N + 300];
    unsigned seed = 7;
    for (size_t c = 0; c < NCH; c++)
        for (size_t i = 0; i < N; i++) {
            seed = seed * 1103515245u + 12345u;
            double r = (double)(seed >> 8) / 16777216.0 - 0.5;
            x[c][i] = c == 1 ? 0.0 : sin(0.07 * (double)(c + 1) * (double)i) + 0.2 * r;
        }
    for (size_t i = 0; i < N; i++) /* overflows when continued */
        x[3][i] = i < 2 ? 1.0 : 1e300 * (double)i;
    for (size_t n = 10; n <= N; n += N - 10) {
        for (size_t nch = 1; nch <= NCH; nch++) {
            int bad1 = 0;
            for (size_t c = 0; c < nch; c++)
                bad1 += dsp_arpad_execute(h, x[c], n, y1[c]);
            const double *xs[NCH];
            double *ys[NCH];
            for (size_t c = 0; c < nch; c++) {
                xs[c] = x[c];
                ys[c] = y2[c];
            }
            int bad2 = dsp_arpad_execute_multi(h, xs, n, nch, ys);
            assert_int_equal(bad1, bad2);
            if (nch >= 4 && n > p.order)
                assert_true(bad1 > 0); /* the overflowing channel's ends */
            for (size_t c = 0; c < nch; c++)
                assert_memory_equal(y1[c], y2[c], (n + 2 * p.ext_n) * sizeof(double));
        }
    }
    dsp_arpad_destroy(h);
}

int test_dsp_arpad(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(burg_ar1_closed_form),
        cmocka_unit_test(burg_order2_direct),
        cmocka_unit_test(prediction_with_exact_model),
        cmocka_unit_test(prediction_of_noise_is_bounded),
        cmocka_unit_test(arpad_both_ends),
        cmocka_unit_test(arpad_multi_equals_single),
        cmocka_unit_test(arpad_bad_parameters),
    };
    return cmocka_run_group_tests_name("dsp/arpad", tests, NULL, NULL);
}
