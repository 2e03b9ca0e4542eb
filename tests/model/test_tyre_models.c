/*
 * Tests of the tyre-model table: the transfer functions as implemented (in
 * a cancellation-free form) against the literal formulas of the thesis,
 * the equivalences of sections 4.2-4.3, the Pade coefficients (4.47-4.48),
 * steady states, and parameter validation.
 */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "model/tyre.h"
#include "tests/support/test_support.h"

/* the thesis example: a = 85 mm, sigma = 3a, t_p = 0.5a (figure 2.15) */
#define A 0.085
#define SIG (3 * A)
#define TP (0.5 * A)

static void bind_ok(model_tyre *t, model_tyre_model id, const model_tyre_params *p)
{
    char err[SHIMMY_ERRLEN] = "";
    shimmy_status st = model_tyre_bind(t, id, p, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("bind %s: %s\n", model_tyre_model_name(id), err);
    assert_int_equal(st, SHIMMY_OK);
}

static void assert_cclose(double complex got, double complex want, double rel, double floor_abs)
{
    double scale = fmax(cabs(want), floor_abs);
    if (!(cabs(got - want) <= rel * scale)) {
        print_error("got %.15g%+.15gj want %.15g%+.15gj\n", creal(got), cimag(got),
                    creal(want), cimag(want));
        fail();
    }
}

/* --- literal transcriptions of the thesis (normalised by C_fa, C_ma = -t_p C_fa) --- */

static void literal_segel(double a, double s, double complex q, double complex h[4])
{
    /* eq. 4.19-4.22 with c_c from eq. 4.23 (C_fa = 1) */
    double cc = 1.0 / (2 * (s + a) * (s + a));
    double complex e = cexp(-2 * a * q);
    double complex b = 1 + (s * q - 1) / (s * q + 1) * e;
    h[0] = cc * (2 * (s + a) / q - b / (q * q));
    h[1] = -cc * (a * (1 + e) + q * (1 - e) * (s * (s + a) - 1 / (q * q))) / ((s * q + 1) * q * q);
    h[2] = cc * (2 * (s + a) / (q * q) - b * (s + a + 1 / q) / (q * q));
    h[3] = cc * (2 * a * (s * (s + a) + a * a / 3) / q) + h[1] * (s + a + 1 / q);
}

static void literal_von_schlippe(double a, double s, double tp, double complex q,
                                 double complex h[4])
{
    /* eq. 4.27-4.30 */
    double complex e = cexp(-2 * a * q), d = s * q + 1;
    h[0] = (2 * s * q + 1 - e) / (2 * (s + a) * d * q);
    h[1] = -tp * (1 - e) / (2 * a * d * q);
    h[2] = ((s - a) * q + 1 - (1 + (s + a) * q) * e) / (2 * (a + s) * d * q * q);
    h[3] = -tp * (-2 * a * s * q * q + (s - a) * q + 1 - (1 + (s + a) * q) * e) /
           (2 * a * d * q * q);
}

static void literal_smiley3(double a, double s, double tp, double complex q, double complex h[4])
{
    /* eq. 4.36-4.39 */
    double complex d = a * a * (3 * s + a) / 6 * q * q * q + a * (2 * s + a) / 2 * q * q +
                       (s + a) * q + 1;
    h[0] = (a * a * (3 * s + a) / (6 * (s + a)) * q * q + a * (2 * s + a) / (2 * (s + a)) * q + 1) / d;
    h[1] = -tp / d;
    h[2] = (a * a * (3 * s + a) / (6 * (s + a)) * q + a * (2 * s + a) / (2 * (s + a))) / d;
    h[3] = tp * (a * a * (3 * s + a) / 6 * q * q + a * (2 * s + a) / 2 * q) / d;
}

static void literal_parabolic(double a, double s, double tp, double complex q, double complex h[4])
{
    /* eq. 4.42-4.45 */
    double complex d = s * q + 1;
    double r = a / (s + a);
    h[0] = (-q * (s + 2 * a / 3) * r * r + 1) / d;
    h[1] = -tp * (-a * q + 1) / d;
    h[2] = (a - a * a / (s + a) * (s + 2 * a / 3) * (q + 1 / (s + a))) / d;
    h[3] = tp * (a * (s + a) * q) / d;
}

static void literal_kluiters2(double a, double s, double tp, double complex q, double complex h[4])
{
    /* eq. 4.49-4.52 */
    double complex d = a * a * s / 3 * q * q * q + (a * s + a * a / 3) * q * q + (a + s) * q + 1;
    h[0] = (a * a * s / (3 * (a + s)) * q * q + a * s / (a + s) * q + 1) / d;
    h[1] = -tp / d;
    h[2] = (-a * a * a / (3 * (a + s)) * q + a * s / (a + s)) / d;
    h[3] = tp * (a * a * s / 3 * q * q + (a * s + a * a / 3) * q) / d;
}

static void literal_rogers(double a, double s, double tp, double eps, double complex q,
                           double complex h[4])
{
    /* eq. 4.54-4.57 */
    double complex d = a * s * q * q + (a + s) * q + 1;
    h[0] = (a * s / (a + s) * q + 1) / d;
    h[1] = -tp / d;
    h[2] = (a * s / (a + s)) / d;
    h[3] = tp * (a * s * q + eps) / d;
}

/* eq. 4.64-4.67 in absolute units, divided by cfa at the end */
static void literal_keldysh(double pa, double pb, double cv, double cb, double kv, double kb,
                            double v, double cfa, double complex q, double complex h[4])
{
    double complex s = q * v, d = q * q + pb * q + pa;
    h[0] = (cv + kv * s) * (q + pb) / d / cfa;
    h[1] = (cb + kb * s) * (-pa) / d / cfa;
    h[2] = (cv + kv * s) / d / cfa;
    h[3] = (cb + kb * s) * q / d / cfa;
}

/* eq. 4.73-4.74 (and 4.78 when modified), absolute units, / cfa */
static void literal_moreland(double cfa, double tp, double cv, double kv, double tau, double v,
                             int modified, double complex q, double complex h[4])
{
    double complex s = q * v;
    double complex d = cfa / v * tau * s * s + (kv + cfa / v) * s + cv;
    double complex nf = kv * tau * s * s + (kv + cv * tau) * s + cv;
    double cma = -tp * cfa;
    h[0] = cfa * nf / d / cfa;
    h[1] = modified ? cma * nf / d / cfa : cma * (kv * s + cv) / d / cfa;
    h[2] = 0;
    h[3] = 0;
}

/* the points q = s/V where the literal forms are well conditioned: on the
 * imaginary axis (a/lambda from 0.01 to 0.4) and off it */
static const double complex qs_over_a[] = {0.0628 * I, 0.3 * I, 0.628 * I, 1.2566 * I, 2.5 * I,
                                           0.2 + 0.7 * I, 1.5 - 0.4 * I, 0.8};

#define NQ (sizeof qs_over_a / sizeof qs_over_a[0])

static void compare_all(const model_tyre *t, void (*lit)(double complex q, double complex h[4]),
                        double rel)
{
    for (size_t i = 0; i < NQ; i++) {
        double complex q = qs_over_a[i] / A, h[4], w[4];
        model_tyre_transfer(t, q, h);
        lit(q, w);
        for (int k = 0; k < 4; k++)
            assert_cclose(h[k], w[k], rel, 1e-9 * pow(A, k == 0 ? 0 : (k == 3 ? 2 : 1)));
    }
}

static void lit_segel(double complex q, double complex h[4]) { literal_segel(A, SIG, q, h); }
static void lit_vs(double complex q, double complex h[4]) { literal_von_schlippe(A, SIG, TP, q, h); }
static void lit_sm(double complex q, double complex h[4]) { literal_smiley3(A, SIG, TP, q, h); }
static void lit_par(double complex q, double complex h[4]) { literal_parabolic(A, SIG, TP, q, h); }
static void lit_kl(double complex q, double complex h[4]) { literal_kluiters2(A, SIG, TP, q, h); }
static void lit_ro(double complex q, double complex h[4]) { literal_rogers(A, SIG, TP, 0.02, q, h); }

static void string_models_match_the_thesis_formulas(void **state)
{
    (void)state;
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, SIG, TP);
    bind_ok(&t, MODEL_TYRE_SEGEL, &p);
    compare_all(&t, lit_segel, 1e-10);
    bind_ok(&t, MODEL_TYRE_VON_SCHLIPPE, &p);
    compare_all(&t, lit_vs, 1e-11);
    bind_ok(&t, MODEL_TYRE_SMILEY, &p);
    compare_all(&t, lit_sm, 1e-12);
    bind_ok(&t, MODEL_TYRE_PARABOLIC, &p);
    compare_all(&t, lit_par, 1e-12);
    bind_ok(&t, MODEL_TYRE_KLUITERS, &p);
    compare_all(&t, lit_kl, 1e-12);
    p.rogers_eps = 0.02;
    bind_ok(&t, MODEL_TYRE_ROGERS, &p);
    compare_all(&t, lit_ro, 1e-12);
}

static void segel_trail_from_the_string(void **state)
{
    (void)state;
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, SIG, TP);
    bind_ok(&t, MODEL_TYRE_SEGEL, &p);
    /* eq. 4.23 with sigma = 3a: t_p = 37/48 a (thesis p. 96) */
    assert_close(t.t_p, 37.0 / 48.0 * A, 1e-14, 0);
    assert_non_null(strstr(t.note, "0.7708a"));
    assert_non_null(strstr(t.note, "0.5a"));
    p.t_p = 37.0 / 48.0 * A;
    bind_ok(&t, MODEL_TYRE_SEGEL, &p);
    assert_string_equal(t.note, "");
    /* reciprocity of the string: H_Fy,phi = -H_Mz,alpha */
    double complex h[4];
    model_tyre_transfer(&t, 0.4 * I / A, h);
    assert_cclose(h[2], -h[1], 1e-14, 0);
}

static void keldysh_and_moreland_match_the_thesis_formulas(void **state)
{
    (void)state;
    const double cfa = 3.0e5, v = 40.0;
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, SIG, TP);
    p.cfa = cfa;
    p.v = v;
    p.keldysh_p_alpha = 30.0;
    p.keldysh_p_beta = 9.0;
    p.keldysh_c_v = 8.0e5;
    p.keldysh_c_beta = 2.0e3;
    p.keldysh_k_v = 500.0;
    p.keldysh_k_beta = 3.0;
    bind_ok(&t, MODEL_TYRE_KELDYSH, &p);
    for (size_t i = 0; i < NQ; i++) {
        double complex q = qs_over_a[i] / A, h[4], w[4];
        model_tyre_transfer(&t, q, h);
        literal_keldysh(30.0, 9.0, 8.0e5, 2.0e3, 500.0, 3.0, v, cfa, q, w);
        for (int k = 0; k < 4; k++)
            assert_cclose(h[k], w[k], 1e-12, 0);
    }
    p.moreland_tau = 0.01; /* section 4.5's value */
    p.moreland_c_v = 1.1e6;
    p.moreland_k_v = 800.0;
    for (int mod = 0; mod < 2; mod++) {
        bind_ok(&t, mod ? MODEL_TYRE_MODIFIED_MORELAND : MODEL_TYRE_MORELAND, &p);
        for (size_t i = 0; i < NQ; i++) {
            double complex q = qs_over_a[i] / A, h[4], w[4];
            model_tyre_transfer(&t, q, h);
            literal_moreland(cfa, TP, 1.1e6, 800.0, 0.01, v, mod, q, w);
            for (int k = 0; k < 4; k++)
                assert_cclose(h[k], w[k], 1e-12, 1e-300);
        }
    }
}

static void pade_order_two_is_eq_4_48(void **state)
{
    (void)state;
    /* eq. 4.47 for n = 2: a_0 = 1, a_1 = 1/2, a_2 = 1/12; with tau s = 2aq,
     * eq. 4.46 becomes (1 - aq + (aq)^2/3) / (1 + aq + (aq)^2/3), eq. 4.48.
     * The aft-point delay G = y2/y1 is recovered from the model through
     * eq. 4.25: H_Mz,alpha / C_ma = (1 - G) / (2aq (sigma q + 1)). */
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, SIG, TP);
    bind_ok(&t, MODEL_TYRE_KLUITERS, &p);
    for (size_t i = 0; i < NQ; i++) {
        double complex q = qs_over_a[i] / A, h[4];
        model_tyre_transfer(&t, q, h);
        double complex g = 1.0 - (h[1] / -TP) * 2 * A * q * (SIG * q + 1);
        double complex aq = A * q;
        double complex want = (1.0 - aq + aq * aq / 3) / (1.0 + aq + aq * aq / 3);
        assert_cclose(g, want, 1e-12, 1e-12);
    }
    /* any n: order 4 is closer to the pure delay than order 2 at a/lambda = 0.2 */
    double complex q = 2 * M_PI * 0.2 * I / A, h2[4], h4[4], hv[4];
    model_tyre_transfer(&t, q, h2);
    p.kluiters_n = 4;
    bind_ok(&t, MODEL_TYRE_KLUITERS, &p);
    model_tyre_transfer(&t, q, h4);
    bind_ok(&t, MODEL_TYRE_VON_SCHLIPPE, &p);
    model_tyre_transfer(&t, q, hv);
    assert_true(cabs(h4[1] - hv[1]) < 0.1 * cabs(h2[1] - hv[1]));
    /* Pade n = 16 is the pure delay (Von Schlippe) to 1e-10 */
    p.kluiters_n = 16;
    bind_ok(&t, MODEL_TYRE_KLUITERS, &p);
    model_tyre_transfer(&t, q, h4);
    for (int k = 0; k < 4; k++)
        assert_cclose(h4[k], hv[k], 1e-10, 1e-10);
}

static void steady_state_as_s_goes_to_zero(void **state)
{
    (void)state;
    model_tyre_params p;
    model_tyre_params_init(&p, A, SIG, TP);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        model_tyre t;
        bind_ok(&t, (model_tyre_model)m, &p);
        for (double qa = 1e-3; qa >= 1e-7; qa /= 10) {
            double complex h[4];
            model_tyre_transfer(&t, qa * I / A, h);
            /* H_Fy,alpha -> C_fa, H_Mz,alpha -> C_ma = -t_p C_fa (section 4.4) */
            assert_cclose(h[0], 1.0, 10 * qa, 0);
            assert_cclose(h[1], -t.t_p, 10 * qa, 0);
        }
    }
}

static void keldysh_with_4_68_is_rogers(void **state)
{
    (void)state;
    model_tyre_params p;
    model_tyre tk, tr;
    model_tyre_params_init(&p, A, SIG, TP);
    bind_ok(&tk, MODEL_TYRE_KELDYSH, &p);
    bind_ok(&tr, MODEL_TYRE_ROGERS, &p);
    for (size_t i = 0; i < NQ; i++) {
        double complex q = qs_over_a[i] / A, hk[4], hr[4];
        model_tyre_transfer(&tk, q, hk);
        model_tyre_transfer(&tr, q, hr);
        for (int k = 0; k < 4; k++)
            assert_cclose(hk[k], hr[k], 1e-12, 1e-15);
    }
}

static void moreland_equivalences(void **state)
{
    (void)state;
    model_tyre_params p;
    model_tyre tm, tr, ts;
    /* tau from eq. 4.81, k_v = 0: side slip identical to Rogers (section 4.3) */
    model_tyre_params_init(&p, A, SIG, TP);
    bind_ok(&tm, MODEL_TYRE_MORELAND, &p);
    bind_ok(&tr, MODEL_TYRE_ROGERS, &p);
    for (size_t i = 0; i < NQ; i++) {
        double complex q = qs_over_a[i] / A, hm[4], hr[4];
        model_tyre_transfer(&tm, q, hm);
        model_tyre_transfer(&tr, q, hr);
        assert_cclose(hm[0], hr[0], 1e-12, 0);
        assert_cclose(hm[1], hr[1], 1e-12, 0);
        assert_true(hm[2] == 0 && hm[3] == 0); /* eq. 4.75-4.76 */
    }
    /* the same with tau given explicitly at a speed, c_v from eq. 4.68 */
    const double cfa = 2.5e5, v = 60.0;
    p.cfa = cfa;
    p.v = v;
    p.moreland_tau = A * SIG / ((A + SIG) * v);
    p.moreland_c_v = cfa / (A + SIG);
    bind_ok(&tm, MODEL_TYRE_MORELAND, &p);
    double complex hm[4], hr[4];
    model_tyre_transfer(&tm, 0.5 * I / A, hm);
    model_tyre_transfer(&tr, 0.5 * I / A, hr);
    assert_cclose(hm[0], hr[0], 1e-12, 0);
    assert_cclose(hm[1], hr[1], 1e-12, 0);
    /* tau = 0, k_v = 0: straight tangent with a = 0, sigma = C_fa / c_v */
    model_tyre_params_init(&p, A, SIG, TP);
    p.moreland_tau = 0.0;
    bind_ok(&tm, MODEL_TYRE_MORELAND, &p); /* default c_v = C_fa / sigma (eq. 4.82) */
    model_tyre_params ps;
    model_tyre_params_init(&ps, 0.0, SIG, TP);
    bind_ok(&ts, MODEL_TYRE_STRAIGHT_TANGENT, &ps);
    for (size_t i = 0; i < NQ; i++) {
        double complex q = qs_over_a[i] / A, h1[4], h2[4];
        model_tyre_transfer(&tm, q, h1);
        model_tyre_transfer(&ts, q, h2);
        for (int k = 0; k < 4; k++)
            assert_cclose(h1[k], h2[k], 1e-14, 1e-300);
    }
    /* with an explicit c_v: sigma = C_fa / c_v */
    p.cfa = cfa;
    p.moreland_c_v = cfa / (2.2 * A);
    ps.sigma = 2.2 * A;
    bind_ok(&tm, MODEL_TYRE_MODIFIED_MORELAND, &p);
    bind_ok(&ts, MODEL_TYRE_STRAIGHT_TANGENT, &ps);
    for (size_t i = 0; i < NQ; i++) {
        double complex q = qs_over_a[i] / A, h1[4], h2[4];
        model_tyre_transfer(&tm, q, h1);
        model_tyre_transfer(&ts, q, h2);
        for (int k = 0; k < 4; k++)
            assert_cclose(h1[k], h2[k], 1e-14, 1e-300);
    }
}

static void smiley_order_three_and_general_n(void **state)
{
    (void)state;
    /* n = 1 of eq. 4.34 is the straight tangent model except for the turn
     * slip force (D2 = 0): H_Fy,alpha, H_Mz,alpha equal */
    model_tyre_params p;
    model_tyre t, ts;
    model_tyre_params_init(&p, A, SIG, TP);
    p.smiley_n = 1;
    bind_ok(&t, MODEL_TYRE_SMILEY, &p);
    model_tyre_params_init(&p, A, SIG + A, TP);
    bind_ok(&ts, MODEL_TYRE_STRAIGHT_TANGENT, &p);
    double complex h[4], hs[4];
    model_tyre_transfer(&t, 0.7 * I / A, h);
    model_tyre_transfer(&ts, 0.7 * I / A, hs);
    assert_cclose(h[0], hs[0], 1e-14, 0); /* 1 / ((sigma + a) q + 1) */
    assert_cclose(h[1], hs[1], 1e-14, 0);
    assert_true(h[2] == 0 && h[3] == 0);
}

static void names_and_validation(void **state)
{
    (void)state;
    static const char *names[] = {"straight_tangent", "segel", "von_schlippe", "smiley",
                                  "parabolic", "kluiters", "rogers", "keldysh", "moreland",
                                  "modified_moreland"};
    for (int i = 0; i < MODEL_TYRE_N_MODELS; i++) {
        assert_string_equal(model_tyre_model_name((model_tyre_model)i), names[i]);
        assert_int_equal(model_tyre_model_find(names[i]), i);
        assert_non_null(model_tyre_model_title((model_tyre_model)i));
        assert_non_null(model_tyre_model_params((model_tyre_model)i));
    }
    assert_int_equal(model_tyre_model_find("Segel"), -1);
    assert_int_equal(model_tyre_model_find(NULL), -1);
    assert_null(model_tyre_model_name(MODEL_TYRE_N_MODELS));

    char err[SHIMMY_ERRLEN];
    model_tyre_params p;
    model_tyre t;
    model_tyre_params_init(&p, A, -1.0, TP);
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_SEGEL, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "sigma = -1 m (relaxation length): must be > 0"));
    model_tyre_params_init(&p, -0.1, SIG, TP);
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_SEGEL, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "a = -0.1"));
    model_tyre_params_init(&p, A, SIG, NAN);
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_ROGERS, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "t_p = nan"));
    model_tyre_params_init(&p, A, SIG, TP);
    p.kluiters_n = 0;
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_KLUITERS, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "kluiters n = 0: the order must be 1..16"));
    model_tyre_params_init(&p, A, SIG, TP);
    p.moreland_tau = 0.01;
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_MORELAND, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "forward speed V"));
    model_tyre_params_init(&p, A, SIG, TP);
    p.keldysh_c_v = 1e6;
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_KELDYSH, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "cornering stiffness"));
    model_tyre_params_init(&p, 0.0, SIG, TP);
    assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_KELDYSH, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "eq. 4.68 needs a > 0"));
    assert_int_equal(model_tyre_bind(&t, (model_tyre_model)42, &p, err, sizeof err),
                     SHIMMY_ERR_INVALID);
}

int test_model_tyre_models(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(string_models_match_the_thesis_formulas),
        cmocka_unit_test(segel_trail_from_the_string),
        cmocka_unit_test(keldysh_and_moreland_match_the_thesis_formulas),
        cmocka_unit_test(pade_order_two_is_eq_4_48),
        cmocka_unit_test(steady_state_as_s_goes_to_zero),
        cmocka_unit_test(keldysh_with_4_68_is_rogers),
        cmocka_unit_test(moreland_equivalences),
        cmocka_unit_test(smiley_order_three_and_general_n),
        cmocka_unit_test(names_and_validation),
    };
    return cmocka_run_group_tests_name("model/tyre_models", tests, NULL, NULL);
}
