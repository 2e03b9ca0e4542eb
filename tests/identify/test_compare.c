/*
 * Tests of the comparison of two analyses (identify/compare.h):
 *  - the Sprague & Geers metrics against their closed forms for
 *    m = sin(2 pi 13 t) over 20 periods and c = A sin(2 pi 13 t + phi):
 *    A = 1.2 gives M = 0.2, P = 0; phi = 30 deg gives M = 0, P = 1/6; both
 *    C = sqrt(0.04 + 1/36) = 0.2603 (the square root of the magnitude
 *    error kept: without it M would be 0.44);
 *  - the phase wrap into (-180, 180];
 *  - a motion against itself: shift 0, every difference 0, metrics 0;
 *  - imposed differences: a simulated motion at another sample rate (2000
 *    Hz against 1024 Hz) with a known start-time shift, frequency factor,
 *    eta factor and xi offset, written to a motion file and read back:
 *    shift within 0.03 s, f within 0.3 points, eta within 2 points, xi
 *    within 1 deg of the imposed values;
 *  - the refusals: no event on one side (the thresholds named), no overlap
 *    after a given shift, incompatible tyre data.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "identify/compare.h"
#include "tests/identify/char_test.h"
#include "tests/support/test_support.h"

/* --------------------------------------------------------- S&G metrics -- */

static void sg_closed_forms(void **state)
{
    (void)state;
    const double f = 13.0, fs = 1300.0; /* 100 samples per period */
    const size_t n = 2000;              /* 20 periods */
    double *m = malloc(n * sizeof *m), *c = malloc(n * sizeof *c);
    assert_non_null(m);
    assert_non_null(c);
    char err[SHIMMY_ERRLEN];
    ident_sg_metrics r;
    struct {
        double amp, phi_deg, M, P, C;
    } cases[] = {{1.2, 0.0, 0.2, 0.0, 0.2},
                 {1.0, 30.0, 0.0, 1.0 / 6.0, 1.0 / 6.0},
                 {1.2, 30.0, 0.2, 1.0 / 6.0, sqrt(0.04 + 1.0 / 36.0)},
                 {1.0, 0.0, 0.0, 0.0, 0.0}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        for (size_t i = 0; i < n; i++) {
            double t = (double)i / fs;
            m[i] = sin(2.0 * M_PI * f * t);
            c[i] = cases[k].amp * sin(2.0 * M_PI * f * t + cases[k].phi_deg * M_PI / 180.0);
        }
        assert_int_equal(ident_sg_compute(m, c, n, &r, err, sizeof err), SHIMMY_OK);
        assert_int_equal(r.n, n);
        assert_true(fabs(r.magnitude - cases[k].M) < 1e-9);
        assert_true(fabs(r.phase - cases[k].P) < 1e-7);
        assert_true(fabs(r.combined - cases[k].C) < 1e-7);
        assert_true(fabs(r.correlation - cos(cases[k].phi_deg * M_PI / 180.0)) < 1e-9);
    }
    /* the numbers of the issue, to four places */
    assert_true(fabs(sqrt(0.04 + 1.0 / 36.0) - 0.2603) < 5e-5);
    /* NaN pairs are skipped; too few and all-zero signals are refused */
    m[5] = NAN;
    assert_int_equal(ident_sg_compute(m, c, n, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n, n - 1);
    assert_int_equal(ident_sg_compute(m, c, 1, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    memset(c, 0, n * sizeof *c);
    assert_int_equal(ident_sg_compute(m, c, n, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "compared signal is zero"));
    free(m);
    free(c);
}

static void wrap_deg(void **state)
{
    (void)state;
    assert_true(ident_compare_wrap_deg(190.0) == -170.0);
    assert_true(ident_compare_wrap_deg(-190.0) == 170.0);
    assert_true(ident_compare_wrap_deg(180.0) == 180.0);
    assert_true(ident_compare_wrap_deg(-180.0) == 180.0);
    assert_true(ident_compare_wrap_deg(540.0) == 180.0);
    assert_true(ident_compare_wrap_deg(-350.0) == 10.0);
    assert_true(ident_compare_wrap_deg(0.0) == 0.0);
    assert_true(isnan(ident_compare_wrap_deg(NAN)));
}

/* ----------------------------------------------------- synthetic motion -- */

typedef struct synth {
    double rate_hz, t0_s, dur_s; /* record */
    double onset_s;              /* oscillation starts (own clock) */
    double f_hz, eta_m, xi_deg;  /* y_c = eta A sin(theta + xi), psi = A sin theta */
    double amp_rad;              /* peak yaw amplitude */
    double v_mps;
    double noise_rad;            /* white noise on psi (and eta x on y_c) */
    uint64_t seed;
} synth;

/* The envelope: a raised-cosine ramp to 0.2 over 0.3 s, exponential growth
 * to 1 over 2 s, exponential decay (rate 2 1/s) afterwards. */
static double envelope(double tau)
{
    if (tau <= 0.0)
        return 0.0;
    if (tau < 0.3)
        return 0.1 * (1.0 - cos(M_PI * tau / 0.3));
    if (tau < 2.3)
        return 0.2 * exp(log(5.0) / 2.0 * (tau - 0.3));
    return exp(-2.0 * (tau - 2.3));
}

static void synth_motion(const synth *s, ident_motion *m)
{
    ident_motion_release(m);
    size_t n = (size_t)(s->dur_s * s->rate_hz) + 1;
    m->n = n;
    m->rate_hz = s->rate_hz;
    m->t_s = malloc(n * sizeof(double));
    m->y_axle_m = malloc(n * sizeof(double));
    m->y_c_m = malloc(n * sizeof(double));
    m->psi_rad = malloc(n * sizeof(double));
    m->phi_rad = malloc(n * sizeof(double));
    m->v_mps = malloc(n * sizeof(double));
    m->valid = malloc(n);
    assert_non_null(m->t_s);
    assert_non_null(m->y_axle_m);
    assert_non_null(m->y_c_m);
    assert_non_null(m->psi_rad);
    assert_non_null(m->phi_rad);
    assert_non_null(m->v_mps);
    assert_non_null(m->valid);
    ct_rng rng = {s->seed};
    for (size_t i = 0; i < n; i++) {
        double t = s->t0_s + (double)i / s->rate_hz, tau = t - s->onset_s;
        double a = s->amp_rad * envelope(tau), th = 2.0 * M_PI * s->f_hz * tau;
        m->t_s[i] = t;
        m->psi_rad[i] = a * sin(th) + s->noise_rad * ct_gauss(&rng);
        m->y_c_m[i] = s->eta_m * (a * sin(th + s->xi_deg * M_PI / 180.0) +
                                  s->noise_rad * ct_gauss(&rng));
        m->y_axle_m[i] = m->y_c_m[i];
        m->phi_rad[i] = NAN;
        m->v_mps[i] = s->v_mps;
        m->valid[i] = IDENT_MOTION_LATERAL | IDENT_MOTION_YAW | IDENT_MOTION_CONTACT |
                      IDENT_MOTION_RELIABLE;
    }
    snprintf(m->settings.source, sizeof m->settings.source, "synthetic");
    snprintf(m->settings.layout_kind, sizeof m->settings.layout_kind, "displacement");
    m->settings.loaded_radius_m = NAN;
    m->settings.highpass_hz = NAN;
    m->settings.condition = m->settings.condition_worst = 1.0;
}

static const synth MEASURED = {1024.0, 10.0, 15.0, 15.0, 13.0, 0.45, 220.0,
                               1.0 * M_PI / 180.0, 57.0, 0.002 * M_PI / 180.0, 11};

static void tyre_gear(ingest_gear *g, double a)
{
    ingest_gear_init(g);
    g->half_contact_length_m = a;
    g->relaxation_length_m = 3.0 * a;
    g->pneumatic_trail_m = 0.5 * a;
}

static void analyse(const synth *s, double a, ident_analysis *an)
{
    char err[SHIMMY_ERRLEN];
    ingest_gear g;
    tyre_gear(&g, a);
    ident_analysis_init(an);
    synth_motion(s, &an->motion);
    shimmy_status st = ident_analysis_run_motion(&g, NULL, an, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "analysis: %s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    ingest_gear_release(&g);
}

static void against_itself(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ident_analysis an;
    analyse(&MEASURED, 0.085, &an);
    assert_true(an.result.n_events >= 1);
    ident_comparison c;
    ident_comparison_init(&c);
    shimmy_status st = ident_compare(&an, &an, NULL, &c, NULL, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    assert_true(c.align.automatic);
    assert_true(fabs(c.shift_s) < 1e-9);
    assert_int_equal(c.up, 1);
    assert_int_equal(c.down, 1);
    assert_int_equal(c.n_pairs, an.result.n_events);
    for (size_t k = 0; k < c.n_pairs; k++) {
        const ident_compare_pair *p = &c.pairs[k];
        assert_int_equal(p->measured, p->simulated);
        const ident_diff *d[] = {&p->d.f_hz,   &p->d.f_pct,        &p->d.lambda_pct,
                                 &p->d.eta_pct, &p->d.xi_deg,      &p->d.growth_per_s,
                                 &p->d.damping_ratio};
        for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
            assert_true(d[i]->value == 0.0);
        assert_true(fabs(p->y_c.magnitude) < 1e-12 && fabs(p->y_c.phase) < 1e-6);
        assert_true(fabs(p->psi.magnitude) < 1e-12 && fabs(p->psi.phase) < 1e-6);
        assert_true(fabs(p->psi.combined) < 1e-6 && fabs(p->psi.correlation - 1.0) < 1e-12);
        assert_true(p->n_windows > 3);
    }
    for (size_t w = 0; w < c.n_windows; w++) {
        assert_int_equal(c.windows[w].measured, c.windows[w].simulated);
        assert_true(c.windows[w].d.f_hz.value == 0.0 && c.windows[w].d.xi_deg.value == 0.0);
    }
    char sum[4096];
    ident_compare_summary(&c, &an, &an, sum, sizeof sum);
    assert_non_null(strstr(sum, "frequency is the same (+0.0 %) as the measured one"));
    ident_comparison_release(&c);
    ident_analysis_release(&an);
}

/* The imposed differences: the simulation starts 13.8 s earlier on its
 * clock (shift +13.8 s), at 2000 Hz, frequency x 1.04, eta x 0.85, xi + 8
 * deg. The simulated motion goes through a motion file (CSV). */
static void imposed_differences(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ident_analysis am, as;
    analyse(&MEASURED, 0.085, &am);
    synth sim = MEASURED;
    sim.rate_hz = 2000.0;
    sim.t0_s = 0.0;
    sim.dur_s = 9.0;
    sim.onset_s = 1.2;
    sim.f_hz = 13.0 * 1.04;
    sim.eta_m = 0.45 * 0.85;
    sim.xi_deg = 228.0;
    sim.seed = 12;
    analyse(&sim, 0.085, &as);
    /* through a motion file and back */
    char *dir = test_support_tmpdir();
    char path[512];
    snprintf(path, sizeof path, "%s/sim.motion.csv", dir);
    assert_int_equal(ident_motion_write(&as.motion, path, err, sizeof err), SHIMMY_OK);
    ident_analysis_release(&as);
    ident_analysis_init(&as);
    assert_int_equal(ident_motion_read(path, &as.motion, err, sizeof err), SHIMMY_OK);
    ingest_gear g;
    tyre_gear(&g, 0.085);
    assert_int_equal(ident_analysis_run_motion(&g, NULL, &as, err, sizeof err), SHIMMY_OK);
    ingest_gear_release(&g);
    test_support_rmtree(dir);

    ident_comparison c;
    ident_comparison_init(&c);
    shimmy_status st = ident_compare(&am, &as, NULL, &c, NULL, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    assert_int_equal(c.up, 64);
    assert_int_equal(c.down, 125);
    long k = ident_compare_main_pair(&c);
    assert_true(k >= 0);
    const ident_compare_pair *p = &c.pairs[k];
    fprintf(stderr, "  imposed: shift %.4f s (13.8), f %+.3f %% (+4), eta %+.2f %% (-15), xi "
                    "%+.2f deg (+8), lambda %+.2f %%, y_c S&G M %+.3f P %.3f, windows %zu, "
                    "envelope corr %.4f\n",
            c.shift_s, p->d.f_pct.value, p->d.eta_pct.value, p->d.xi_deg.value,
            p->d.lambda_pct.value, p->y_c.magnitude, p->y_c.phase, p->n_windows,
            c.align.correlation);
    assert_true(fabs(c.shift_s - 13.8) < 0.03);
    assert_true(fabs(p->d.f_pct.value - 4.0) < 0.3);
    assert_true(fabs(p->d.eta_pct.value + 15.0) < 2.0);
    assert_true(fabs(p->d.xi_deg.value - 8.0) < 1.0);
    /* lambda = V / f: 1 / 1.04 - 1 */
    assert_true(fabs(p->d.lambda_pct.value - 100.0 * (1.0 / 1.04 - 1.0)) < 0.3);
    assert_true(p->d.f_pct.se > 0.0 && p->d.f_pct.se < 1.0);
    assert_true(p->n_windows > 3);
    /* per window, in the event's interior */
    size_t good = 0;
    for (size_t w = 0; w < p->n_windows; w++) {
        const ident_compare_window *cw = &c.windows[p->first_window + w];
        good += fabs(cw->d.f_pct.value - 4.0) < 0.5 && fabs(cw->d.xi_deg.value - 8.0) < 2.0;
    }
    assert_true(good >= p->n_windows * 3 / 4);
    /* the simulated amplitudes are 0.85 x the measured for y_c only */
    assert_true(p->psi.magnitude > -0.05 && p->psi.magnitude < 0.05);
    assert_true(p->y_c.magnitude < -0.1);
    char sum[4096];
    ident_compare_summary(&c, &am, &as, sum, sizeof sum);
    assert_non_null(strstr(sum, "% higher than the measured one"));
    assert_non_null(strstr(sum, "% smaller than the measured"));

    /* a given shift is used as is; a shift that leaves no overlap is refused */
    ident_compare_params cp;
    ident_compare_params_init(&cp);
    cp.shift_s = 13.7;
    assert_int_equal(ident_compare(&am, &as, &cp, &c, NULL, err, sizeof err), SHIMMY_OK);
    assert_true(c.shift_s == 13.7 && !c.align.automatic);
    cp.shift_s = 100.0;
    assert_int_equal(ident_compare(&am, &as, &cp, &c, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no overlap after the shift"));
    assert_int_equal(c.n_pairs, 0);
    /* records overlap, events do not */
    cp.shift_s = 18.5;
    assert_int_equal(ident_compare(&am, &as, &cp, &c, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no overlap after the shift: no simulated event"));
    ident_comparison_release(&c);
    ident_analysis_release(&am);
    ident_analysis_release(&as);
}

static void refusals(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ident_analysis am, aq, aw;
    analyse(&MEASURED, 0.085, &am);
    synth quiet = MEASURED;
    quiet.amp_rad = 0.0;
    analyse(&quiet, 0.085, &aq);
    assert_int_equal(aq.result.n_events, 0);
    ident_comparison c;
    ident_comparison_init(&c);
    ident_compare_side side = IDENT_COMPARE_MEASURED;
    assert_int_equal(ident_compare(&am, &aq, NULL, &c, &side, err, sizeof err),
                     SHIMMY_ERR_NOT_FOUND);
    assert_int_equal(side, IDENT_COMPARE_SIMULATED);
    assert_non_null(strstr(err, "the simulation has no oscillation above the thresholds: yaw "
                                "amplitude >= 0.05 deg"));
    assert_int_equal(ident_compare(&aq, &am, NULL, &c, &side, err, sizeof err),
                     SHIMMY_ERR_NOT_FOUND);
    assert_int_equal(side, IDENT_COMPARE_MEASURED);
    assert_non_null(strstr(err, "the measurement has no oscillation above the thresholds"));
    /* another tyre: a 0.1 m against 0.085 m */
    analyse(&MEASURED, 0.1, &aw);
    assert_int_equal(ident_compare(&am, &aw, NULL, &c, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "incompatible gear files: tyre half contact length a"));
    /* bad parameters */
    ident_compare_params cp;
    ident_compare_params_init(&cp);
    cp.band_factor = 1.0;
    assert_int_equal(ident_compare(&am, &am, &cp, &c, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "band_factor"));
    ident_comparison_release(&c);
    ident_analysis_release(&am);
    ident_analysis_release(&aq);
    ident_analysis_release(&aw);
}

int test_identify_compare(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sg_closed_forms),
        cmocka_unit_test(wrap_deg),
        cmocka_unit_test(against_itself),
        cmocka_unit_test(imposed_differences),
        cmocka_unit_test(refusals),
    };
    return cmocka_run_group_tests_name("identify_compare", tests, NULL, NULL);
}
