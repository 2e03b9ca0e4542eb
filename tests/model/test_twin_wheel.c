/* The twin-wheel gear (section 3.1, eq. 3.1-3.13) and its options
 * (sections 3.5-3.7) against the thesis's chapter 3. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/gear.h"
#include "tests/support/test_support.h"

#define T31 "models/table_3_1.ini"

static void load(const char *path, const char *const *set, size_t nset, model_gear *g)
{
    char err[SHIMMY_ERRLEN];
    model_gear_init(g);
    shimmy_status st = model_gear_read(path, set, nset, g, err, sizeof err);
    if (st)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

/* Damping of the least damped oscillatory mode below fmax_hz (1 if none). */
static double least_damping(const model_gear *g, double v, double fmax_hz)
{
    model_gear_mode m[MODEL_GEAR_MAX_N];
    size_t n;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_modes(g, v, m, &n, err, sizeof err), SHIMMY_OK);
    double d = 1.0;
    for (size_t i = 0; i < n; i++)
        if (m[i].im > 0 && m[i].freq_hz < fmax_hz)
            d = fmin(d, m[i].damping);
    return d;
}

/* Largest real part over V* = v0..v1 (step 5). */
static double worst_real(const model_gear *g, double v0, double v1)
{
    double w = -INFINITY;
    for (double v = v0; v <= v1 + 1e-9; v += 5) {
        double r;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(model_gear_max_real(g, v, &r, err, sizeof err), SHIMMY_OK);
        w = fmax(w, r);
    }
    return w;
}

/* Table 3.1 becomes unstable at V* = 150 (within 1), by root bracketing. */
static void table_3_1_threshold(void **state)
{
    (void)state;
    model_gear g;
    load(T31, NULL, 0, &g);
    double vt;
    int unstable0;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_threshold(&g, 50, 250, 41, 1e-6, &vt, &unstable0, err, sizeof err),
                     SHIMMY_OK);
    printf("  table 3.1: threshold V* = %.4f\n", vt);
    assert_false(unstable0);
    assert_true(fabs(vt - 150) <= 1);
    /* the bracket is a root: stable just below, unstable just above */
    double lo, hi;
    assert_int_equal(model_gear_max_real(&g, vt - 1e-3, &lo, err, sizeof err), SHIMMY_OK);
    assert_int_equal(model_gear_max_real(&g, vt + 1e-3, &hi, err, sizeof err), SHIMMY_OK);
    assert_true(lo < 0 && hi > 0);
    model_gear_release(&g);
}

/* Section 3.2: 12.08, 22.22, 34.62 Hz open loop (no tyre forces) with the
 * polar inertia left out of the yaw inertia (DESIGN.md section 2). */
static void open_loop_frequencies(void **state)
{
    (void)state;
    const char *set[] = {"structure.wheel_polar_inertia=0"};
    model_gear g;
    load(T31, set, 1, &g);
    model_gear_ss p;
    model_gear_ss_init(&p);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_ss_build(&g, 0, MODEL_GEAR_NO_TYRE_FORCES, &p, err, sizeof err),
                     SHIMMY_OK);
    double re[MODEL_GEAR_MAX_N], im[MODEL_GEAR_MAX_N], f[3];
    assert_int_equal(model_eig(p.A, p.n, re, im, NULL, err, sizeof err), SHIMMY_OK);
    size_t k = 0;
    for (size_t i = 0; i < p.n; i++)
        if (im[i] > 0 && k < 3)
            f[k++] = im[i] / (2 * M_PI);
    assert_int_equal(k, 3);
    for (int a = 0; a < 3; a++)
        for (int b = a + 1; b < 3; b++)
            if (f[b] < f[a]) {
                double t = f[a];
                f[a] = f[b];
                f[b] = t;
            }
    printf("  open loop: %.4f %.4f %.4f Hz\n", f[0], f[1], f[2]);
    assert_true(fabs(f[0] - 12.08) <= 0.005);
    assert_true(fabs(f[1] - 22.22) <= 0.005);
    assert_true(fabs(f[2] - 34.62) <= 0.005);
    /* every structural mode has the modal damping kappa_m = 0.02 (eq. 3.8) */
    for (size_t i = 0; i < p.n; i++)
        if (im[i] > 0)
            assert_close(-re[i] / hypot(re[i], im[i]), 0.02, 1e-9, 0);
    model_gear_ss_release(&p);
    model_gear_release(&g);
}

/* Section 3.3: without the wheels' polar inertia (gyroscopic = no) the two
 * lowest modes have about 4 % damping at V* = 50 and about 7.5 % at 200. */
static void without_gyroscopes(void **state)
{
    (void)state;
    const char *set[] = {"model.gyroscopic=no"};
    model_gear g;
    load(T31, set, 1, &g);
    double d50 = least_damping(&g, 50, 30), d200 = least_damping(&g, 200, 30);
    printf("  no gyroscopes: lowest two modes' least damping %.2f %% (V* = 50), %.2f %% (200)\n",
           100 * d50, 100 * d200);
    assert_true(fabs(100 * d50 - 4.0) <= 0.5);
    assert_true(fabs(100 * d200 - 7.5) <= 0.5);
    assert_true(worst_real(&g, 50, 200) < 0);
    model_gear_release(&g);
}

/* Section 3.3: l* = 3 is (marginally) stable from V* = 50 to 200; the
 * configurations of table 3.2 are stable from 50 to 200. */
static void stable_designs(void **state)
{
    (void)state;
    const char *l3[] = {"structure.gear_length=3"};
    model_gear g;
    load(T31, l3, 1, &g);
    assert_true(worst_real(&g, 50, 200) < 0);
    double d = 1;
    for (double v = 50; v <= 200; v += 10)
        d = fmin(d, least_damping(&g, v, 1e9));
    printf("  l* = 3: least damping %.2f %% over V* = 50..200\n", 100 * d);
    assert_true(d > 0 && d < 0.02); /* marginal: below the structural 2 % */
    model_gear_release(&g);
    const char *cfg[] = {"models/config_1.ini", "models/config_2.ini"};
    for (int i = 0; i < 2; i++) {
        load(cfg[i], NULL, 0, &g);
        assert_true(worst_real(&g, 50, 200) < 0);
        model_gear_release(&g);
    }
}

/* Section 3.4: the zero-trail gear is unstable above V* = 170 at a cant
 * angle of 0 and clearly more stable at -20 deg. */
static void zero_trail_cant_angle(void **state)
{
    (void)state;
    model_gear g;
    load("models/zero_trail.ini", NULL, 0, &g);
    double vt;
    int u0;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_threshold(&g, 50, 250, 41, 1e-6, &vt, &u0, err, sizeof err),
                     SHIMMY_OK);
    double d0 = 1;
    for (double v = 50; v <= 200; v += 10)
        d0 = fmin(d0, least_damping(&g, v, 1e9));
    model_gear_release(&g);
    const char *cant[] = {"structure.cant_angle=-20"};
    load("models/zero_trail.ini", cant, 1, &g);
    double d20 = 1;
    for (double v = 50; v <= 200; v += 10)
        d20 = fmin(d20, least_damping(&g, v, 1e9));
    printf("  zero trail: threshold V* = %.2f; least damping 50..200: %.2f %% (0 deg), %.2f %% "
           "(-20 deg)\n",
           vt, 100 * d0, 100 * d20);
    assert_false(u0);
    assert_true(vt > 165 && vt < 175);
    assert_true(d20 > 0.02 && d20 > d0 + 0.02);
    assert_true(worst_real(&g, 50, 200) < 0);
    model_gear_release(&g);
}

/* Mode tracking by MAC: in table 3.1 the unstable mode and a 17.4 Hz mode
 * cross near V* = 200; the tracked "mode 1" (16.5 Hz at V* = 50) stays the
 * unstable one, where ordering by frequency would swap them. */
static void mac_tracking_through_the_crossing(void **state)
{
    (void)state;
    model_gear g;
    load(T31, NULL, 0, &g);
    double v[41];
    for (int i = 0; i < 41; i++)
        v[i] = 50 + 5 * i;
    model_gear_sweep s;
    model_gear_sweep_init(&s);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_sweep_run(&g, v, 41, &s, err, sizeof err), SHIMMY_OK);
    assert_int_equal(s.n_modes, 7); /* 3 oscillatory, 1 real, 3 conjugates */
    const model_gear_mode *m150 = &s.modes[20 * s.n_modes], *m200 = &s.modes[30 * s.n_modes];
    printf("  V* = 200: mode 1 %.2f Hz (%.2f %%), mode 2 %.2f Hz (%.2f %%)\n", m200[0].freq_hz,
           100 * m200[0].damping, m200[1].freq_hz, 100 * m200[1].damping);
    assert_true(m150[0].re > 0);           /* unstable from 150 */
    assert_true(m200[0].re > 0);           /* still mode 1 */
    assert_true(m200[1].re < 0);
    assert_true(m200[0].im > m200[1].im);  /* frequencies have crossed */
    assert_true(fabs(m200[0].freq_hz - 17.8) < 0.1);
    assert_true(fabs(m200[1].freq_hz - 17.4) < 0.1);
    /* continuity: neighbouring rows of each oscillatory mode are close in MAC */
    for (size_t i = 1; i < s.n_speeds; i++)
        for (size_t k = 0; k < 3; k++)
            assert_true(model_mac(s.modes[(i - 1) * s.n_modes + k].vec,
                                  s.modes[i * s.n_modes + k].vec, MODEL_GEAR_MAX_N) > 0.8);
    model_gear_sweep_release(&s);
    model_gear_release(&g);
}

/* Section 3.5: the tuned mass q_t* = -1.5, m_t* = 0.025, k_t* = 0.002,
 * c_t* = 0.5 has 15.9 Hz and 0.2 damping on its own (eq. 3.14), and makes the
 * baseline stable at high speed. */
static void tuned_mass(void **state)
{
    (void)state;
    const char *set[] = {"structure.tuned_mass=0.025", "structure.tuned_offset=-1.5",
                         "structure.tuned_stiffness=0.5", "structure.tuned_damping=0.002"};
    model_gear g;
    load(T31, set, 4, &g);
    model_gear_structure s;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_structure_build(&g, 100, &s, err, sizeof err), SHIMMY_OK);
    assert_int_equal(s.nd, 4);
    double m = s.M[3 * 4 + 3], c = s.Cs[3 * 4 + 3], k = s.K[3 * 4 + 3];
    double f = sqrt(c / m) / (2 * M_PI), kappa = k / (2 * sqrt(m * c));
    printf("  tuned mass alone: %.2f Hz, damping %.3f\n", f, kappa);
    assert_true(fabs(f - 15.9) <= 0.05);
    assert_true(fabs(kappa - 0.2) <= 0.005);
    assert_true(worst_real(&g, 50, 200) < 0);
    model_gear_release(&g);
}

/* Section 3.6: the linear shimmy damper in series with c_psi (c_sd* = 3, 8
 * states): best k_sd* near 0.3 at V* = 200 and 0.15 at V* = 100 (least
 * damped mode below 30 Hz), unstable at V* = 200 for k_sd* below 0.1. */
static void shimmy_damper(void **state)
{
    (void)state;
    const double ks[] = {0.05, 0.08, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6};
    const size_t nk = sizeof ks / sizeof ks[0];
    double best[2] = {0, 0}, bestk[2] = {0, 0};
    const double speeds[2] = {100, 200};
    for (size_t i = 0; i < nk; i++) {
        char kk[64];
        snprintf(kk, sizeof kk, "structure.damper_damping=%g", ks[i]);
        const char *set[] = {"structure.damper_stiffness=3", kk};
        model_gear g;
        load(T31, set, 2, &g);
        if (i == 0) {
            model_gear_ss p;
            model_gear_ss_init(&p);
            char err[SHIMMY_ERRLEN];
            assert_int_equal(model_gear_ports(&g, 200, 0, &p, err, sizeof err), SHIMMY_OK);
            assert_int_equal(p.n, 8);
            model_gear_ss_release(&p);
        }
        for (int s = 0; s < 2; s++) {
            double d = least_damping(&g, speeds[s], 30);
            if (d > best[s]) {
                best[s] = d;
                bestk[s] = ks[i];
            }
            if (s == 1 && ks[i] < 0.1)
                assert_true(d < 0);
        }
        model_gear_release(&g);
    }
    printf("  shimmy damper: best k_sd* %.3f at V* = 100 (%.2f %%), %.3f at V* = 200 (%.2f %%)\n",
           bestk[0], 100 * best[0], bestk[1], 100 * best[1]);
    assert_true(fabs(bestk[0] - 0.15) <= 0.03);
    assert_true(fabs(bestk[1] - 0.3) <= 0.05);
}

/* Section 3.7: co-rotating wheels (c_a* = 4) remove the high-speed instability. */
static void corotating_wheels(void **state)
{
    (void)state;
    const char *set[] = {"structure.corotating_stiffness=4"};
    model_gear g;
    load(T31, set, 1, &g);
    assert_true(worst_real(&g, 50, 200) < 0);
    /* with dR_e/d delta = 0 the shaft is a pure yaw stiffness (2w/R_e)^2 c_a */
    model_gear_release(&g);
    /* (without modal damping, which eq. 3.7-3.9 would build on c_psi) */
    const char *set2[] = {"structure.corotating_stiffness=4", "tyre.rolling_radius_slope=0",
                          "structure.modal_damping=0"};
    const char *set3[] = {"tyre.rolling_radius_slope=0", "structure.modal_damping=0"};
    model_gear a, b;
    load(T31, set2, 3, &a);
    load(T31, set3, 2, &b);
    double extra = pow(2 * b.w / b.R_e, 2) * 4 * 500; /* c_a* F_ref R_ref */
    char cps[64];
    snprintf(cps, sizeof cps, "structure.yaw_stiffness=%.17g", (b.c_psi + extra) / 500);
    const char *set4[] = {"tyre.rolling_radius_slope=0", "structure.modal_damping=0", cps};
    model_gear_release(&b);
    load(T31, set4, 3, &b);
    model_gear_mode ma[MODEL_GEAR_MAX_N], mb[MODEL_GEAR_MAX_N];
    size_t na, nb;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_gear_modes(&a, 150, ma, &na, err, sizeof err), SHIMMY_OK);
    assert_int_equal(model_gear_modes(&b, 150, mb, &nb, err, sizeof err), SHIMMY_OK);
    /* a has one more (real, zero) eigenvalue: the shaft twist is an integral */
    size_t j = 0;
    for (size_t i = 0; i < na; i++) {
        if (ma[i].im == 0 && fabs(ma[i].re) < 1e-6)
            continue;
        assert_true(j < nb);
        assert_close(ma[i].im, mb[j].im, 1e-6, 1e-6);
        assert_close(ma[i].re, mb[j].re, 1e-6, 1e-6);
        j++;
    }
    model_gear_release(&a);
    model_gear_release(&b);
}

int test_model_twin_wheel(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table_3_1_threshold),
        cmocka_unit_test(open_loop_frequencies),
        cmocka_unit_test(without_gyroscopes),
        cmocka_unit_test(stable_designs),
        cmocka_unit_test(zero_trail_cant_angle),
        cmocka_unit_test(mac_tracking_through_the_crossing),
        cmocka_unit_test(tuned_mass),
        cmocka_unit_test(shimmy_damper),
        cmocka_unit_test(corotating_wheels),
    };
    return cmocka_run_group_tests_name("model/twin_wheel", tests, NULL, NULL);
}
