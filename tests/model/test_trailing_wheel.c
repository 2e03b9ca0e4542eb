/*
 * The trailing wheel (eq. 2.3, 2.10, 2.26) against the thesis: tables
 * 2.1-2.3, the structure-only frequencies, eq. 2.13 with the energy circle,
 * eq. 2.6, the facts of section 2.2 and the optimised design of 2.5.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/gear.h"
#include "tests/support/test_support.h"

#define BASELINE "models/trailing_wheel_baseline.ini"

static void load(const char *path, const char *const *set, size_t nset, model_gear *g)
{
    char err[SHIMMY_ERRLEN];
    model_gear_init(g);
    shimmy_status st = model_gear_read(path, set, nset, g, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

/* The oscillatory modes at V* (thesis units: V = V* R_ref). */
static size_t osc_modes(const model_gear *g, double vstar, model_gear_mode *out)
{
    model_gear_mode m[MODEL_GEAR_MAX_N];
    size_t n = 0, k = 0;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_modes(g, vstar * model_gear_speed_ref(g), m, &n, err, sizeof err),
                     SHIMMY_OK);
    for (size_t i = 0; i < n; i++)
        if (m[i].im > 0)
            out[k++] = m[i];
    return k;
}

/* Tables 2.1-2.3 (V* = 150): every frequency to 0.01 Hz, damping to 0.01
 * points. (All but one agree to the printed digits; c_psi* = 18 gives
 * 14.9874 Hz where table 2.2 prints 14.98.) */
static void tables_2_1_to_2_3(void **state)
{
    (void)state;
    static const struct {
        const char *set[2];
        double f1, d1, f2, d2;
    } rows[] = {
        {{"tyre.cornering_stiffness=4", NULL}, 13.36, 1.27, 21.89, 0.99},
        {{"tyre.cornering_stiffness=10", NULL}, 14.95, 1.70, 21.83, 1.95},
        {{"tyre.cornering_stiffness=22", NULL}, 17.87, -0.58, 21.69, 5.84},
        {{"structure.yaw_stiffness=12", NULL}, 14.79, -2.57, 20.26, 4.60},
        {{"structure.yaw_stiffness=18", NULL}, 14.98, 4.25, 23.39, 0.66},
        {{"structure.yaw_stiffness=24", NULL}, 15.02, 7.01, 26.32, -0.33},
        {{"tyre.relaxation_length=0.6", "structure.gear_length=3"}, 15.52, 12.95, 21.21, -0.94},
        {{"tyre.relaxation_length=1.2", "structure.gear_length=3"}, 15.44, 4.26, 21.40, 1.24},
        {{"tyre.relaxation_length=2.0", "structure.gear_length=3"}, 14.71, -0.80, 21.71, 1.59},
    };
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        model_gear g;
        load(BASELINE, rows[r].set, rows[r].set[1] ? 2 : 1, &g);
        model_gear_mode m[MODEL_GEAR_MAX_N];
        size_t n = osc_modes(&g, 150, m);
        assert_int_equal(n, 2);
        printf("  %-28s %-26s %6.2f Hz (%5.2f %%)  %6.2f Hz (%5.2f %%)\n", rows[r].set[0],
               rows[r].set[1] ? rows[r].set[1] : "", m[0].freq_hz, 100 * m[0].damping,
               m[1].freq_hz, 100 * m[1].damping);
        assert_true(fabs(m[0].freq_hz - rows[r].f1) <= 0.01);
        assert_true(fabs(m[1].freq_hz - rows[r].f2) <= 0.01);
        assert_true(fabs(100 * m[0].damping - rows[r].d1) <= 0.01);
        assert_true(fabs(100 * m[1].damping - rows[r].d2) <= 0.01);
        model_gear_release(&g);
    }
}

/* Section 2.5: the structure without tyre forces has 12.26 and 21.92 Hz. */
static void structure_frequencies(void **state)
{
    (void)state;
    model_gear g;
    load(BASELINE, NULL, 0, &g);
    model_gear_ss p;
    model_gear_ss_init(&p);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_ss_build(&g, 150, MODEL_GEAR_NO_TYRE_FORCES, &p, err, sizeof err),
                     SHIMMY_OK);
    double re[MODEL_GEAR_MAX_N], im[MODEL_GEAR_MAX_N], f[2];
    assert_int_equal(model_eig(p.A, p.n, re, im, NULL, err, sizeof err), SHIMMY_OK);
    size_t k = 0;
    for (size_t i = 0; i < p.n; i++)
        if (im[i] > 0 && k < 2)
            f[k++] = im[i] / (2 * M_PI);
    assert_int_equal(k, 2);
    if (f[0] > f[1]) {
        double t = f[0];
        f[0] = f[1];
        f[1] = t;
    }
    assert_true(fabs(f[0] - 12.26) <= 0.005);
    assert_true(fabs(f[1] - 21.92) <= 0.005);
    model_gear_ss_release(&p);
    model_gear_release(&g);
}

/* Eq. 2.13 (e* = 0.4, c_y* = 15, q = k_y = k_psi = 0, no gyroscopes): the roots
 * r1, r2 are c_psi* = 13.95 and 18.90, and there a mode has zero real part at
 * every speed, whose road-level shape lies on the straight-tangent W = 0 circle
 * at its wavelength (energy method and eigen-analysis agree). */
static void eq_2_13_marginal_modes_on_the_circle(void **state)
{
    (void)state;
    const double m = 1, Iz = 0.5, a = 0.4, s = 1.2, tp = 0.2, C = 10, cy = 15, e = 0.4;
    double r1 = Iz * (C - e * cy) / (m * (s + a)) + Iz * cy / m + cy * e * (s + a) - cy * e * e -
                C * tp;
    double r2 = cy * (e + tp) * (Iz - e * m * tp) / (m * tp);
    double lo = fmin(r1, r2), hi = fmax(r1, r2);
    assert_true(fabs(lo - 13.95) <= 0.005);
    assert_true(fabs(hi - 18.90) <= 0.005);
    for (int which = 0; which < 2; which++) {
        char cpsi[64];
        snprintf(cpsi, sizeof cpsi, "structure.yaw_stiffness=%.17g", which ? hi : lo);
        const char *set[] = {cpsi, "structure.lateral_damping=0", "structure.yaw_damping=0"};
        model_gear g;
        load(BASELINE, set, 3, &g);
        model_tyre_ss ty;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(model_tyre_ss_build(g.tyre_model, g.a, g.sigma, g.t_p, NULL, &ty, err,
                                             sizeof err),
                         SHIMMY_OK);
        for (double v = 30; v <= 300; v += 45) {
            model_gear_mode md[MODEL_GEAR_MAX_N];
            size_t n = osc_modes(&g, v, md);
            size_t k = fabs(md[0].re) < fabs(md[1].re) ? 0 : 1;
            assert_true(n == 2);
            assert_true(fabs(md[k].re) < 1e-8 * md[k].im);
            /* distance from the W = 0 circle at the mode's wavelength */
            double xc, yc, r;
            int inside;
            assert_int_equal(model_tyre_ss_circle(&ty, md[k].wavelength_m, &xc, &yc, &r, &inside), 0);
            double xi = md[k].xi_deg * M_PI / 180;
            double d = hypot(md[k].eta_m * cos(xi) - xc, md[k].eta_m * sin(xi) - yc);
            if (v == 120)
                printf("  c_psi* = %.4f, V* = %.0f: %.2f Hz, eta %.4f, xi %.2f deg, lambda %.3f: "
                       "|d - r| = %.1e\n",
                       which ? hi : lo, v, md[k].freq_hz, md[k].eta_m, md[k].xi_deg,
                       md[k].wavelength_m, fabs(d - r));
            assert_true(fabs(d - r) < 1e-6 * (r + a));
            /* the other mode is outside its circle, so damped (inside unstable) */
            size_t o = 1 - k;
            assert_int_equal(model_tyre_ss_circle(&ty, md[o].wavelength_m, &xc, &yc, &r, &inside), 0);
            double xo = md[o].xi_deg * M_PI / 180;
            double dout = hypot(md[o].eta_m * cos(xo) - xc, md[o].eta_m * sin(xo) - yc);
            assert_true(inside && dout > r);
            assert_true(md[o].re < 0);
        }
        model_gear_release(&g);
    }
}

/* Eq. 2.6, rigid support (eq. 2.3, section 2.1 data, V* = 120): oscillatory
 * unstable exactly for -t_p < e < sigma + a, monotonically unstable for
 * e < -(t_p + c_psi / C_f,alpha). */
static void eq_2_6_limits(void **state)
{
    (void)state;
    const double tp = 0.2, sa = 1.6, mono = -(0.2 + 15.0 / 10.0);
    const double es[] = {tp, sa, mono}; /* the three limits (|e|) */
    (void)es;
    const double probe[][2] = {
        /* e*, expected: 0 stable, 1 oscillatory unstable, 2 monotonic unstable */
        {-0.2 - 1e-3, 0}, {-0.2 + 1e-3, 1}, {0.5, 1}, {1.6 - 1e-3, 1}, {1.6 + 1e-3, 0},
        {-1.0, 0},        {mono + 1e-3, 0}, {mono - 1e-3, 2}, {-2.5, 2},
    };
    (void)tp;
    (void)sa;
    for (size_t i = 0; i < sizeof probe / sizeof probe[0]; i++) {
        char e[64];
        snprintf(e, sizeof e, "structure.mechanical_trail=%.17g", probe[i][0]);
        const char *set[] = {e, "structure.lateral_stiffness=inf", "structure.yaw_damping=0",
                             "structure.lateral_damping=0"};
        model_gear g;
        load(BASELINE, set, 4, &g);
        model_gear_mode md[MODEL_GEAR_MAX_N];
        size_t n = 0;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(model_gear_modes(&g, 120, md, &n, err, sizeof err), SHIMMY_OK);
        int osc = 0, mon = 0;
        for (size_t k = 0; k < n; k++) {
            if (md[k].re > 0 && md[k].im > 0)
                osc = 1;
            if (md[k].re > 0 && md[k].im == 0)
                mon = 1;
        }
        int got = osc ? 1 : mon ? 2 : 0;
        if (got != (int)probe[i][1])
            printf("  e* = %g: got %d, expected %d\n", probe[i][0], got, (int)probe[i][1]);
        assert_int_equal(got, (int)probe[i][1]);
        model_gear_release(&g);
    }
}

/* Section 2.2 (m* = 1, I_z* = 0.5, c_psi* = 15, V* = 120, no damping). */
static void section_2_2_facts(void **state)
{
    (void)state;
    /* rigid support: monotonic below e* = -1.7, oscillatory in (-0.2, 1.6)
     * (covered exactly by eq_2_6_limits); with c_y* = 15: the second
     * oscillatory mode is unstable below e* ~ 0.24, and the least damped
     * mode's damping never exceeds 1.5 % (its maximum near e* = 0.5). */
    double best = -1, best_e = NAN, e_unstable_top = NAN;
    for (double e = -0.1; e <= 1.0 + 1e-9; e += 0.01) {
        char es[64];
        snprintf(es, sizeof es, "structure.mechanical_trail=%.17g", e);
        const char *set[] = {es, "structure.yaw_damping=0", "structure.lateral_damping=0"};
        model_gear g;
        load(BASELINE, set, 3, &g);
        model_gear_mode md[MODEL_GEAR_MAX_N];
        size_t n = osc_modes(&g, 120, md);
        double dmin = INFINITY;
        int second_unstable = 0;
        for (size_t k = 0; k < n; k++) {
            dmin = fmin(dmin, md[k].damping);
            if (md[k].re > 0)
                second_unstable = 1;
        }
        if (second_unstable && e < 0.5)
            e_unstable_top = e;
        if (dmin > best) {
            best = dmin;
            best_e = e;
        }
        model_gear_release(&g);
    }
    printf("  c_y* = 15: unstable up to e* = %.2f; best least-damped mode %.2f %% at e* = %.2f\n",
           e_unstable_top, 100 * best, best_e);
    assert_true(fabs(e_unstable_top - 0.24) <= 0.02);
    assert_true(best > 0 && best < 0.015);
    /* the thesis reads "near e* = 0.5" off figure 2.8; the model's maximum of
     * the least damped mode is at 0.39 (where the two modes' damping cross;
     * mode 2 alone peaks at 0.5 with 1.54 %) */
    assert_true(best_e > 0.3 && best_e < 0.55);
}

/* Section 2.5: the optimised design is stable over the speed range. */
static void optimised_design_is_stable(void **state)
{
    (void)state;
    model_gear g;
    load("models/trailing_wheel_optimised.ini", NULL, 0, &g);
    for (double v = 10; v <= 250; v += 5) {
        double mx;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(model_gear_max_real(&g, v, &mx, err, sizeof err), SHIMMY_OK);
        assert_true(mx < 0);
    }
    model_gear_release(&g);
}

int test_model_trailing_wheel(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tables_2_1_to_2_3),
        cmocka_unit_test(structure_frequencies),
        cmocka_unit_test(eq_2_13_marginal_modes_on_the_circle),
        cmocka_unit_test(eq_2_6_limits),
        cmocka_unit_test(section_2_2_facts),
        cmocka_unit_test(optimised_design_is_stable),
    };
    return cmocka_run_group_tests_name("model/trailing_wheel", tests, NULL, NULL);
}
