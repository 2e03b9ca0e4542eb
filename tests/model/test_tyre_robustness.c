/*
 * Tests of the robustness fraction over the tyre-parameter box, the
 * per-model assessment used by the verdict, and the Bode data.
 */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "model/tyre.h"
#include "tests/support/test_support.h"

#define A 0.085

static double deg(double x) { return x * M_PI / 180; }

static void default_box_is_documented(void **state)
{
    (void)state;
    model_tyre_box b;
    model_tyre_box_init(&b);
    assert_true(b.sigma_min == 2.0 && b.sigma_max == 3.5 && b.n_sigma == 16);
    assert_true(b.tp_min == 0.3 && b.tp_max == 0.9 && b.n_tp == 13);
}

static void deep_inside_and_far_outside(void **state)
{
    (void)state;
    model_tyre_params p;
    model_tyre_box b;
    model_tyre_params_init(&p, A, 3 * A, 0.5 * A);
    model_tyre_box_init(&b);
    char err[SHIMMY_ERRLEN];
    /* lambda = 55a: every circle of the box has its centre within 0.9a of
     * (-1.5a, -4a) and a radius over 4a, so that point is inside all of
     * them; (21a, 21a) is far outside all of them */
    const double lambda = 55 * A;
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        double f = -1;
        assert_int_equal(model_tyre_robustness((model_tyre_model)m, &p, &b, lambda,
                                               hypot(1.5, 4) * A, atan2(-4, -1.5), &f, err,
                                               sizeof err),
                         SHIMMY_OK);
        assert_true(f == 1.0);
        assert_int_equal(model_tyre_robustness((model_tyre_model)m, &p, &b, lambda,
                                               30 * A, deg(45), &f, err, sizeof err),
                         SHIMMY_OK);
        assert_true(f == 0.0);
    }
}

/* eq. 2.22 (straight tangent), sign only */
static int st_unstable(double a, double s, double tp, double lambda, double x, double y)
{
    double k = 2 * M_PI / lambda;
    return x * x + y * y + (s + a - tp) * x + (1 / k - s * k * (tp + a)) * y - tp * (s + a) < 0;
}

static void partial_fraction_counts_the_grid(void **state)
{
    (void)state;
    /* a point on the nominal straight-tangent circle at 50a: part of the box
     * has it inside. Oracle: the grid counted by hand with eq. 2.22. */
    const double lambda = 50 * A;
    const double xc = -0.5 * (3.5 * A), yc = -(lambda / (4 * M_PI) - M_PI * 3 * A / lambda * 1.5 * A);
    const double r = hypot(0.5 * A - xc, yc);
    const double x = xc + r * cos(deg(200)), y = yc + r * sin(deg(200));
    model_tyre_params p;
    model_tyre_box b;
    model_tyre_params_init(&p, A, 3 * A, 0.5 * A);
    model_tyre_box_init(&b);
    int count = 0;
    for (int i = 0; i < 16; i++)
        for (int j = 0; j < 13; j++)
            count += st_unstable(A, (2 + 0.1 * i) * A, (0.3 + 0.05 * j) * A, lambda, x, y);
    double f;
    assert_int_equal(model_tyre_robustness(MODEL_TYRE_STRAIGHT_TANGENT, &p, &b, lambda,
                                           hypot(x, y), atan2(y, x), &f, NULL, 0),
                     SHIMMY_OK);
    assert_true(count > 0 && count < 16 * 13);
    assert_close(f, count / 208.0, 1e-15, 0);
    /* a 1 x 1 box is the nominal model: W > 0 or not */
    b.sigma_min = b.sigma_max = 3.0;
    b.tp_min = b.tp_max = 0.5;
    b.n_sigma = b.n_tp = 1;
    assert_int_equal(model_tyre_robustness(MODEL_TYRE_STRAIGHT_TANGENT, &p, &b, lambda,
                                           5.5 * A, deg(225), &f, NULL, 0),
                     SHIMMY_OK);
    assert_true(f == 1.0);
}

static void assessment_of_the_section_6_1_event(void **state)
{
    (void)state;
    /* figure 6.11: lambda 55a, eta 5.5a, xi 225 deg, inside every circle
     * for sigma = 3a, t_p = 0.5a, and for the whole plausible box */
    model_tyre_params p;
    model_tyre_params_init(&p, A, 3 * A, 0.5 * A);
    model_tyre_assessment out[MODEL_TYRE_N_MODELS];
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_tyre_assess(&p, 5.5, 225, 55, NULL, out, err, sizeof err), SHIMMY_OK);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        assert_int_equal(out[m].model, m);
        assert_int_equal(out[m].inside, 1);
        assert_true(out[m].w_over_a > 4.5); /* 4.92 (modified Moreland) .. 5.59 */
        assert_true(out[m].robustness == 1.0);
        assert_int_equal(out[m].circle.kind, MODEL_TYRE_CIRCLE);
    }
    /* W/a of the straight tangent is eq. 2.22 / a */
    double k = 2 * M_PI / 55, s = 3, tp = 0.5, x = 5.5 * cos(deg(225)), y = 5.5 * sin(deg(225));
    double w = -M_PI * k / (1 + s * s * k * k) *
               (x * x + y * y + (s + 1 - tp) * x + (1 / k - s * k * (tp + 1)) * y - tp * (s + 1));
    assert_close(out[MODEL_TYRE_STRAIGHT_TANGENT].w_over_a, w, 1e-12, 0);
    /* outside: the point mirrored to xi = 45 deg */
    assert_int_equal(model_tyre_assess(&p, 5.5, 45, 55, NULL, out, err, sizeof err), SHIMMY_OK);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        assert_int_equal(out[m].inside, 0);
        assert_true(out[m].robustness == 0.0);
    }
    /* bad input is named */
    assert_int_equal(model_tyre_assess(&p, 5.5, 225, -3, NULL, out, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "lambda/a = -3"));
    model_tyre_box b;
    model_tyre_box_init(&b);
    b.n_tp = 0;
    assert_int_equal(model_tyre_assess(&p, 5.5, 225, 55, &b, out, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "grid 16 x 0"));
    b.n_tp = 13;
    b.sigma_min = 0;
    assert_int_equal(model_tyre_assess(&p, 5.5, 225, 55, &b, out, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "tyre box: sigma 0a..3.5a"));
}

static void bode_data(void **state)
{
    (void)state;
    enum { N = 400 };
    double al[N], mag[6 * N], ph[6 * N];
    for (int i = 0; i < N; i++)
        al[i] = 1e-4 * pow(0.5 / 1e-4, i / (N - 1.0)); /* a/lambda 1e-4 .. 0.5 */
    model_tyre_params p;
    model_tyre t;
    char err[SHIMMY_ERRLEN];
    model_tyre_params_init(&p, A, 3 * A, 0.5 * A);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        assert_int_equal(model_tyre_bind(&t, (model_tyre_model)m, &p, err, sizeof err), 0);
        assert_int_equal(model_tyre_bode(&t, al, N, mag, ph, err, sizeof err), SHIMMY_OK);
        /* steady state (a/lambda <= 0.01, section 4.4): side slip and yaw 1 at 0 deg */
        static const int steady[] = {0, 1, 4, 5};
        for (int j = 0; j < 4; j++) {
            assert_close(mag[steady[j]], 1.0, 1e-2, 0);
            assert_close(ph[steady[j]], 0.0, 1, 1.0);
        }
        for (int i = 1; i < N; i++) /* unwrapped: no jumps between points, */
            for (int j = 0; j < 6; j++) /* except through a near-zero (the dips) */
                if (fmin(mag[6 * i + j], mag[6 * (i - 1) + j]) > 0.02)
                    assert_true(fabs(ph[6 * i + j] - ph[6 * (i - 1) + j]) < 45);
        /* figure 4.14: the dip of M_z to yaw near a/lambda = 0.1 (a local
         * minimum below 0.3 between a/lambda 0.05 and 0.15), absent in the
         * straight tangent and Moreland models (section 4.4) */
        double dip = INFINITY, at03 = 0;
        for (int i = 0; i < N; i++) {
            if (al[i] > 0.05 && al[i] < 0.15)
                dip = fmin(dip, mag[6 * i + 5]);
            if (al[i] <= 0.3)
                at03 = mag[6 * i + 5];
        }
        int has_dip = dip < 0.3 && dip < at03;
        assert_int_equal(has_dip, !(m == MODEL_TYRE_STRAIGHT_TANGENT || m == MODEL_TYRE_MORELAND ||
                                    m == MODEL_TYRE_MODIFIED_MORELAND));
        if (m == MODEL_TYRE_MORELAND)
            for (int i = 0; i < N; i++)
                assert_true(mag[6 * i + 2] == 0 && mag[6 * i + 3] == 0);
    }
    /* the straight tangent in closed form: |1/(1 + jk sigma)|, -atan(k sigma) */
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_STRAIGHT_TANGENT, &p, err, sizeof err), 0);
    assert_int_equal(model_tyre_bode(&t, al, N, mag, ph, err, sizeof err), SHIMMY_OK);
    for (int i = 0; i < N; i += 37) {
        double ks = 2 * M_PI * al[i] * 3;
        assert_close(mag[6 * i], 1 / hypot(1, ks), 1e-13, 0);
        assert_close(ph[6 * i], -atan(ks) * 180 / M_PI, 1e-12, 1e-12);
        assert_close(mag[6 * i + 2], 1 / hypot(1, ks), 1e-13, 0); /* a/(..) over a */
    }
    /* Segel's phase keeps turning at short wavelength: unwrapping matters */
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_SEGEL, &p, err, sizeof err), 0);
    assert_int_equal(model_tyre_bode(&t, al, N, mag, ph, err, sizeof err), SHIMMY_OK);
    assert_true(ph[6 * (N - 1) + 5] < -180 || ph[6 * (N - 1) + 3] < -180 ||
                ph[6 * (N - 1) + 1] < -180);
    assert_string_equal(model_tyre_bode_name(0), "fy_alpha");
    assert_string_equal(model_tyre_bode_name(5), "mz_psi");
    assert_null(model_tyre_bode_name(6));
    /* invalid */
    al[3] = 0;
    assert_int_equal(model_tyre_bode(&t, al, N, mag, ph, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "a/lambda[3] = 0"));
    model_tyre_params_init(&p, A, 3 * A, 0.0);
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_ROGERS, &p, err, sizeof err), 0);
    assert_int_equal(model_tyre_bode(&t, al, 1, mag, ph, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "t_p > 0"));
}

int test_model_tyre_robustness(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(default_box_is_documented),
        cmocka_unit_test(deep_inside_and_far_outside),
        cmocka_unit_test(partial_fraction_counts_the_grid),
        cmocka_unit_test(assessment_of_the_section_6_1_event),
        cmocka_unit_test(bode_data),
    };
    return cmocka_run_group_tests_name("model/tyre_robustness", tests, NULL, NULL);
}
