/*
 * Tests of the energy per cycle (phasor method) and the W = 0 circles
 * against the closed forms of thesis section 2.3 and the invariant points
 * and model comparisons of section 4.4 (figures 4.24-4.27), and the event
 * of section 6.1.
 */
#include <complex.h>
#include <math.h>
#include <stdint.h>

#include "model/tyre.h"
#include "tests/support/test_support.h"

#define A 0.085

static void bind_ok(model_tyre *t, model_tyre_model id, const model_tyre_params *p)
{
    char err[SHIMMY_ERRLEN] = "";
    shimmy_status st = model_tyre_bind(t, id, p, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("bind %s: %s\n", model_tyre_model_name(id), err);
    assert_int_equal(st, SHIMMY_OK);
}

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double uniform(double lo, double hi) /* xorshift64*, seeded above */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    uint64_t r = rng_state * 2685821657736338717ull;
    return lo + (hi - lo) * (double)(r >> 11) / 9007199254740992.0;
}

/* eq. 2.22 divided by a_m^2 C_fa, with w/V = 2 pi / lambda */
static double eq_2_22(double a, double s, double tp, double lambda, double x, double y)
{
    double k = 2 * M_PI / lambda;
    return -M_PI * k / (1 + s * s * k * k) *
           (x * x + y * y + (s + a - tp) * x + (1 / k - s * k * (tp + a)) * y - tp * (s + a));
}

static void straight_tangent_is_eq_2_22(void **state)
{
    (void)state;
    for (int i = 0; i < 2000; i++) {
        double a = uniform(0.02, 0.3), s = uniform(1, 5) * a, tp = uniform(0.1, 1) * a;
        double lambda = uniform(3, 120) * a, eta = uniform(0, 10) * a;
        double xi = uniform(0, 2 * M_PI), v = uniform(1, 150);
        model_tyre_params p;
        model_tyre t;
        model_tyre_params_init(&p, a, s, tp);
        p.v = v; /* the result must not depend on V */
        bind_ok(&t, MODEL_TYRE_STRAIGHT_TANGENT, &p);
        double w = model_tyre_energy(&t, lambda, eta, xi);
        double want = eq_2_22(a, s, tp, lambda, eta * cos(xi), eta * sin(xi));
        /* relative to the size of the terms (W itself passes through 0) */
        double k = 2 * M_PI / lambda, scale = M_PI * k / (1 + s * s * k * k) *
                                              (eta * eta + (s + a) * (eta + a) + eta / k);
        assert_close(w, want, 1e-12, scale);
        /* the straight-tangent circle: centre eq. 2.25, basis points */
        model_tyre_circle c;
        model_tyre_circle_at(&t, lambda, &c);
        assert_int_equal(c.kind, MODEL_TYRE_CIRCLE);
        assert_int_equal(c.inside_is_unstable, 1);
        assert_close(c.xc, -0.5 * (s + a - tp), 1e-12, a);
        assert_close(c.yc, -(lambda / (4 * M_PI) - M_PI * s / lambda * (tp + a)), 1e-12, a);
        assert_close(hypot(-(s + a) - c.xc, c.yc), c.r, 1e-12, a);
        assert_close(hypot(tp - c.xc, c.yc), c.r, 1e-12, a);
    }
}

static void quadratic_coefficients_give_the_phasor_energy(void **state)
{
    (void)state;
    /* for every model: the circle's coefficients reproduce W everywhere,
     * and W vanishes on the circle */
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        model_tyre_params p;
        model_tyre t;
        model_tyre_params_init(&p, A, 3 * A, 0.5 * A);
        bind_ok(&t, (model_tyre_model)m, &p);
        for (int i = 0; i < 200; i++) {
            double lambda = uniform(5, 100) * A, eta = uniform(0, 8) * A;
            double xi = uniform(0, 2 * M_PI), x = eta * cos(xi), y = eta * sin(xi);
            model_tyre_circle c;
            model_tyre_circle_at(&t, lambda, &c);
            double wq = M_PI * (c.q2 * (x * x + y * y) + c.qx * x + c.qy * y + c.q0);
            double scale = fabs(c.q2) * eta * eta + (fabs(c.qx) + fabs(c.qy)) * eta + fabs(c.q0);
            assert_close(model_tyre_energy(&t, lambda, eta, xi), wq, 1e-12, M_PI * scale);
            if (c.kind == MODEL_TYRE_CIRCLE) {
                double ex = c.xc + c.r * cos(xi), ey = c.yc + c.r * sin(xi);
                double w0 = model_tyre_energy(&t, lambda, hypot(ex, ey), atan2(ey, ex));
                double s0 = fabs(c.q2) * (ex * ex + ey * ey) + (fabs(c.qx) + fabs(c.qy)) *
                            hypot(ex, ey) + fabs(c.q0);
                assert_close(w0, 0.0, 1, 1e-11 * s0);
            }
        }
    }
}

/* |W| at (x, 0) relative to the size of the quadratic's terms there */
static double rel_energy_at(const model_tyre *t, double lambda, double x)
{
    model_tyre_circle c;
    model_tyre_circle_at(t, lambda, &c);
    double scale = M_PI * (fabs(c.q2) * x * x + (fabs(c.qx) + fabs(c.qy)) * fabs(x) + fabs(c.q0));
    return fabs(model_tyre_energy(t, lambda, fabs(x), x < 0 ? M_PI : 0.0)) / scale;
}

static void invariant_points(void **state)
{
    (void)state;
    const double s = 3 * A, tp = 0.5 * A;
    static const model_tyre_model strings[] = {
        MODEL_TYRE_STRAIGHT_TANGENT, MODEL_TYRE_SEGEL, MODEL_TYRE_VON_SCHLIPPE,
        MODEL_TYRE_SMILEY, MODEL_TYRE_PARABOLIC, MODEL_TYRE_KLUITERS, MODEL_TYRE_ROGERS,
        MODEL_TYRE_KELDYSH};
    const size_t ns = sizeof strings / sizeof strings[0];
    model_tyre_params p, pm;
    model_tyre_params_init(&p, A, s, tp);
    pm = p;
    pm.moreland_tau = 0.0; /* section 4.4: path dependent, tau = 0 */
    for (double lf = 2; lf <= 200; lf *= 1.13) {
        double lambda = lf * A;
        for (size_t i = 0; i < ns; i++) {
            model_tyre t;
            bind_ok(&t, strings[i], &p);
            /* (-(sigma+a), 0): the leading contact point does not move, the
             * contact line stays straight, forces are elastic: W = 0 */
            assert_close(rel_energy_at(&t, lambda, -(s + A)), 0, 1, 1e-12);
            /* (-sigma, 0) of the thesis's section 4.4 is not a common point
             * (DESIGN.md section 2: a slip of the seed text) */
            if (lf < 100)
                assert_true(rel_energy_at(&t, lambda, -s) > 1e-3);
        }
        model_tyre t;
        bind_ok(&t, MODEL_TYRE_STRAIGHT_TANGENT, &p);
        assert_close(rel_energy_at(&t, lambda, tp), 0, 1, 1e-12);
        for (int mod = 0; mod < 2; mod++) {
            bind_ok(&t, mod ? MODEL_TYRE_MODIFIED_MORELAND : MODEL_TYRE_MORELAND, &pm);
            assert_close(rel_energy_at(&t, lambda, -s), 0, 1, 1e-12);
            assert_close(rel_energy_at(&t, lambda, tp), 0, 1, 1e-12);
            assert_true(rel_energy_at(&t, lambda, -(s + A)) > 1e-3);
        }
    }
}

/* distance between two circles relative to the reference radius: the
 * larger of |centre - centre_ref| and |r - r_ref|, over r_ref */
static double circle_distance(const model_tyre_circle *c, const model_tyre_circle *ref)
{
    double dc = hypot(c->xc - ref->xc, c->yc - ref->yc);
    return fmax(dc, fabs(c->r - ref->r)) / ref->r;
}

static void circle_of(model_tyre_model id, double tp, double lambda_over_a, model_tyre_circle *c)
{
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, 3 * A, tp);
    bind_ok(&t, id, &p);
    model_tyre_circle_at(&t, lambda_over_a * A, c);
    assert_int_equal(c->kind, MODEL_TYRE_CIRCLE);
}

static void models_agree_at_long_wavelength(void **state)
{
    (void)state;
    /* figure 4.24 (lambda = 80a, sigma = 3a, t_p = 0.5a): all but Moreland
     * agree. Measured: at most 2.2% (Segel) against the straight tangent
     * circle; Moreland 5.7% (tau from 4.81), 7.8% (tau = 0). */
    model_tyre_circle ref, c;
    circle_of(MODEL_TYRE_STRAIGHT_TANGENT, 0.5 * A, 80, &ref);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        circle_of((model_tyre_model)m, 0.5 * A, 80, &c);
        double d = circle_distance(&c, &ref);
        if (m == MODEL_TYRE_MORELAND || m == MODEL_TYRE_MODIFIED_MORELAND)
            assert_true(d > 0.05);
        else
            assert_true(d < 0.025);
    }
}

static void models_at_short_wavelengths(void **state)
{
    (void)state;
    const double segel_tp = 37.0 / 48.0 * A;
    model_tyre_circle vs, c;
    /* figure 4.26, lambda = 10a: Kluiters 0.4%, Smiley 1.0% from Von
     * Schlippe; Von Schlippe with Segel's t_p 1.8% from Segel; straight
     * tangent 24%, Moreland more than 50% away */
    circle_of(MODEL_TYRE_VON_SCHLIPPE, 0.5 * A, 10, &vs);
    circle_of(MODEL_TYRE_KLUITERS, 0.5 * A, 10, &c);
    assert_true(circle_distance(&c, &vs) < 0.01);
    circle_of(MODEL_TYRE_SMILEY, 0.5 * A, 10, &c);
    assert_true(circle_distance(&c, &vs) < 0.02);
    circle_of(MODEL_TYRE_STRAIGHT_TANGENT, 0.5 * A, 10, &c);
    assert_true(circle_distance(&c, &vs) > 0.15);
    circle_of(MODEL_TYRE_MORELAND, 0.5 * A, 10, &c);
    assert_true(circle_distance(&c, &vs) > 0.15);
    circle_of(MODEL_TYRE_MODIFIED_MORELAND, 0.5 * A, 10, &c);
    assert_true(circle_distance(&c, &vs) > 0.15);
    model_tyre_circle sg, vs2;
    circle_of(MODEL_TYRE_SEGEL, 0.5 * A, 10, &sg);
    circle_of(MODEL_TYRE_VON_SCHLIPPE, segel_tp, 10, &vs2);
    assert_true(circle_distance(&vs2, &sg) < 0.03);

    /* the spread of the string-based models about Von Schlippe grows as
     * the wavelength shrinks (figures 4.24-4.27) */
    static const model_tyre_model others[] = {MODEL_TYRE_SEGEL, MODEL_TYRE_SMILEY,
                                              MODEL_TYRE_PARABOLIC, MODEL_TYRE_KLUITERS,
                                              MODEL_TYRE_ROGERS, MODEL_TYRE_KELDYSH};
    static const double lambdas[] = {80, 20, 10, 6};
    double prev = 0;
    for (size_t l = 0; l < 4; l++) {
        circle_of(MODEL_TYRE_VON_SCHLIPPE, 0.5 * A, lambdas[l], &vs);
        double spread = 0;
        for (size_t i = 0; i < sizeof others / sizeof others[0]; i++) {
            circle_of(others[i], 0.5 * A, lambdas[l], &c);
            spread = fmax(spread, circle_distance(&c, &vs));
        }
        assert_true(spread > 1.5 * prev);
        prev = spread;
    }
}

static void parabolic_circle_turns_inside_out(void **state)
{
    (void)state;
    /* the parabolic model's Re H_Fy,alpha(jw) = (1 - k^2 K sigma) / (1 +
     * k^2 sigma^2), K = (a/(sigma+a))^2 (sigma + 2a/3), changes sign at
     * lambda = 2 pi sqrt(K sigma) = 5.2098a (sigma = 3a): there W = 0 is a
     * line, and at shorter wavelengths W > 0 outside the circle. */
    const double s = 3 * A, k = pow(A / (s + A), 2) * (s + 2 * A / 3);
    const double lambda_line = 2 * M_PI * sqrt(k * s);
    assert_close(lambda_line / A, 5.2098, 1e-4, 0);
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, s, 0.5 * A);
    bind_ok(&t, MODEL_TYRE_PARABOLIC, &p);
    model_tyre_circle c;
    model_tyre_circle_at(&t, lambda_line, &c);
    assert_int_equal(c.kind, MODEL_TYRE_LINE);
    assert_true(isinf(c.r));
    /* the line passes through (-(sigma+a), 0) and W has the side it says */
    assert_close(c.qx * -(s + A) + c.q0, 0, 1, 1e-12 * fabs(c.q0));
    double fx = c.xc, fy = c.yc, n = hypot(fx, fy);
    double far = model_tyre_energy(&t, lambda_line, 2 * n, atan2(fy, fx));
    assert_int_equal(far > 0, c.inside_is_unstable);
    model_tyre_circle_at(&t, 5 * A, &c);
    assert_int_equal(c.kind, MODEL_TYRE_CIRCLE);
    assert_int_equal(c.inside_is_unstable, 0);
    assert_true(model_tyre_energy(&t, 5 * A, hypot(c.xc, c.yc), atan2(c.yc, c.xc)) < 0);
    model_tyre_circle_at(&t, 5.5 * A, &c);
    assert_int_equal(c.inside_is_unstable, 1);
}

static void section_6_1_event_is_inside_every_circle(void **state)
{
    (void)state;
    /* 50a < lambda < 60a, 5a < eta < 6a, 215 < xi < 235 deg, sigma = 3a,
     * t_p = 0.5a: W > 0 for every model on a grid including the corners */
    model_tyre_params p;
    model_tyre_params_init(&p, A, 3 * A, 0.5 * A);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        model_tyre t;
        bind_ok(&t, (model_tyre_model)m, &p);
        double wmin = INFINITY;
        for (int il = 0; il <= 4; il++)
            for (int ie = 0; ie <= 4; ie++)
                for (int ix = 0; ix <= 8; ix++) {
                    double lambda = (50 + 2.5 * il) * A, eta = (5 + 0.25 * ie) * A;
                    double xi = (215 + 2.5 * ix) * M_PI / 180;
                    wmin = fmin(wmin, model_tyre_energy(&t, lambda, eta, xi));
                }
        assert_true(wmin > 0);
    }
}

static void empty_and_degenerate_sets(void **state)
{
    (void)state;
    /* Moreland with a large time constant at long wavelength: whatever the
     * set, the reported side agrees with W at the centre or far away */
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, 3 * A, 0.5 * A);
    p.v = 30;
    for (double tau = 0; tau <= 0.2; tau += 0.01) {
        p.moreland_tau = tau;
        bind_ok(&t, MODEL_TYRE_MORELAND, &p);
        for (double lf = 5; lf < 100; lf *= 1.3) {
            model_tyre_circle c;
            model_tyre_circle_at(&t, lf * A, &c);
            if (c.kind == MODEL_TYRE_LINE)
                continue;
            double wc = model_tyre_energy(&t, lf * A, hypot(c.xc, c.yc), atan2(c.yc, c.xc));
            if (c.kind == MODEL_TYRE_CIRCLE && c.r > 0)
                assert_int_equal(wc > 0, c.inside_is_unstable);
            if (c.kind == MODEL_TYRE_EMPTY) /* W < 0 everywhere iff 'inside unstable' */
                assert_int_equal(wc < 0, c.inside_is_unstable);
        }
    }
}

int test_model_tyre_energy(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(straight_tangent_is_eq_2_22),
        cmocka_unit_test(quadratic_coefficients_give_the_phasor_energy),
        cmocka_unit_test(invariant_points),
        cmocka_unit_test(models_agree_at_long_wavelength),
        cmocka_unit_test(models_at_short_wavelengths),
        cmocka_unit_test(parabolic_circle_turns_inside_out),
        cmocka_unit_test(section_6_1_event_is_inside_every_circle),
        cmocka_unit_test(empty_and_degenerate_sets),
    };
    return cmocka_run_group_tests_name("model/tyre_energy", tests, NULL, NULL);
}
