/* Tests of the time-domain simulation (model/simulate.h) on a trailing wheel
 * written out by hand (sim_fixture.h): linear growth and frequency against
 * the eigenvalues, limit cycles against the harmonic balance, convergence,
 * decay below the threshold speed, inputs, outputs, determinism, bad input. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "model/simulate.h"
#include "tests/model/sim_fixture.h"
#include "tests/support/test_support.h"

/* Growth rate (1/s) and frequency (Hz) of a single damped sinusoid sampled
 * at dt: s[k+1] = p1 s[k] + p2 s[k-1] with p1 = 2 r cos(theta), p2 = -r^2
 * (r = exp(g dt), theta = w dt), by least squares over the samples. */
static void prony(const double *s, size_t n, double dt, double *growth, double *freq)
{
    double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
    for (size_t k = 1; k + 1 < n; k++) {
        a11 += s[k] * s[k];
        a12 += s[k] * s[k - 1];
        a22 += s[k - 1] * s[k - 1];
        b1 += s[k + 1] * s[k];
        b2 += s[k + 1] * s[k - 1];
    }
    double det = a11 * a22 - a12 * a12;
    double p1 = (b1 * a22 - b2 * a12) / det, p2 = (a11 * b2 - a12 * b1) / det;
    double r = sqrt(-p2);
    *growth = log(r) / dt;
    *freq = acos(p1 / (2.0 * r)) / dt / (2.0 * M_PI);
}

/* The least damped eigenvalue of the fixture's closed loop and its
 * eigenvector's real part (3 states). */
static void fixture_mode(const tw_params *p, double v, double *re, double *im, double *x0)
{
    const size_t n = 3;
    double a[9] = {0}, b[12] = {0}, c[27] = {0}, d[36] = {0};
    tw_build((void *)p, v, a, b, c, d, NULL, 0);
    for (size_t j = 0; j < n; j++)
        a[0 * n + j] -= (p->c_psi * c[MODEL_SIM_Y_DPSI * n + j] +
                         p->k_psi * c[MODEL_SIM_Y_DPSI_RATE * n + j]) /
                        p->inertia;
    double wr[3], wi[3], vr[9], vl;
    assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', 3, a, 3, wr, wi, &vl, 1, vr, 3),
                     0);
    int k = wi[0] > 0 ? 0 : wi[1] > 0 ? 1 : 2;
    assert_true(wi[k] > 0);
    *re = wr[k];
    *im = wi[k];
    for (size_t j = 0; j < n; j++)
        x0[j] = 1e-3 * vr[j * n + (size_t)k] / fabs(vr[1 * n + (size_t)k] + 1e-300);
}

static ingest_channel *chan(const ingest_recording *rec, const char *name)
{
    ingest_channel *ch = ingest_find_channel(rec, name);
    assert_non_null(ch);
    return ch;
}

static double max_abs(const double *x, size_t i0, size_t i1)
{
    double m = 0;
    for (size_t i = i0; i < i1; i++)
        m = fmax(m, fabs(x[i]));
    return m;
}

static void run(const tw_params *p, const model_nonlinear *nl, const model_sim_params *sp,
                ingest_recording *rec)
{
    model_sim_plant pl;
    tw_plant((tw_params *)p, &pl);
    char err[SHIMMY_ERRLEN];
    ingest_recording_init(rec);
    shimmy_status st = model_sim_run(&pl, nl, sp, NULL, 0, rec, NULL, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

/* The fixture itself against eq. 2.4/2.5 (no damping): the characteristic
 * polynomial vanishes at the eigenvalues of the closed loop. */
static void fixture_is_eq23(void **state)
{
    (void)state;
    tw_params p = tw_default();
    p.k_psi = 0.0;
    model_sim_plant pl;
    tw_plant(&p, &pl);
    double re[3], im[3];
    char err[SHIMMY_ERRLEN];
    double v = 40.0;
    assert_int_equal(model_sim_eigenvalues(&pl, v, re, im, err, sizeof err), SHIMMY_OK);
    double a0 = p.inertia * p.sigma, a1 = p.inertia * v,
           a2 = p.c_psi * p.sigma + p.cfa * (p.e - p.a) * (p.e + p.t_p),
           a3 = p.c_psi * v + p.cfa * (p.e + p.t_p) * v;
    for (int i = 0; i < 3; i++) {
        double complex_re = re[i], complex_im = im[i];
        /* evaluate the cubic at lambda = re + i im */
        double lr = complex_re, li = complex_im;
        double l2r = lr * lr - li * li, l2i = 2 * lr * li;
        double l3r = l2r * lr - l2i * li, l3i = l2r * li + l2i * lr;
        double pr = a0 * l3r + a1 * l2r + a2 * lr + a3, pi = a0 * l3i + a1 * l2i + a2 * li;
        assert_true(hypot(pr, pi) < 1e-9 * a3);
    }
    /* eq. 2.6: oscillatory unstable exactly for -t_p < e < sigma + a */
    double es[] = {-0.3, -0.1, 0.5, 1.5, 1.7};
    int unstable[] = {0, 1, 1, 1, 0};
    for (int k = 0; k < 5; k++) {
        p.e = es[k];
        assert_int_equal(model_sim_eigenvalues(&pl, v, re, im, err, sizeof err), SHIMMY_OK);
        double mr = -INFINITY;
        for (int i = 0; i < 3; i++)
            if (im[i] != 0.0)
                mr = fmax(mr, re[i]);
        assert_int_equal(mr > 0.0, unstable[k]);
    }
}

/* Linear model: the simulated growth and frequency equal the eigenvalue
 * within 0.5 % (stable and unstable). */
static void linear_matches_eigenvalue(void **state)
{
    (void)state;
    const double es[] = {0.4, 1.0}; /* unstable, stable at 40 m/s */
    for (int k = 0; k < 2; k++) {
        tw_params p = tw_default();
        p.e = es[k];
        double re, im, x0[3];
        fixture_mode(&p, 40.0, &re, &im, x0);
        model_sim_params sp;
        model_sim_params_init(&sp);
        sp.v0_mps = 40.0;
        sp.duration_s = 2.0;
        sp.x0 = x0;
        ingest_recording rec;
        run(&p, NULL, &sp, &rec);
        const ingest_channel *psi = chan(&rec, "psi");
        double g, f;
        prony(psi->samples, rec.timebases[0].n, 1.0 / sp.rate_hz, &g, &f);
        assert_close(g, re, 5e-3, 0.0);
        assert_close(f, im / (2 * M_PI), 5e-3, 0.0);
        ingest_recording_release(&rec);
    }
    /* a small yaw disturbance on the unstable gear: the unstable mode
     * dominates after the others decay */
    tw_params p = tw_default();
    double re, im, x0[3];
    fixture_mode(&p, 40.0, &re, &im, x0);
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 40.0;
    sp.duration_s = 3.0;
    sp.disturbance = MODEL_SIM_DIST_YAW;
    sp.disturbance_value = 1e-3;
    ingest_recording rec;
    run(&p, NULL, &sp, &rec);
    const ingest_channel *psi = chan(&rec, "psi");
    size_t i0 = (size_t)(1.5 * sp.rate_hz);
    double g, f;
    prony(psi->samples + i0, rec.timebases[0].n - i0, 1.0 / sp.rate_hz, &g, &f);
    assert_close(g, re, 5e-3, 0.0);
    assert_close(f, im / (2 * M_PI), 5e-3, 0.0);
    ingest_recording_release(&rec);
}

/* The non-linear shimmy damper of section 5.6 on the unstable trailing
 * wheel (linear: -1.2 % damping at 30 m/s). */
static void damper_elements(model_nonlinear *nl)
{
    model_nonlinear_init(nl);
    nl->damper.present = 1;
    nl->damper.centre_stiffness = 20000.0;
    nl->damper.off_centre_stiffness = 2000.0;
    nl->damper.preload_nm = 5.0;
    nl->damper.quadratic_damping = 50.0;
    nl->damper.linear_damping = 0.0;
    nl->damper.regularisation_rps = MODEL_DAMPER_REG_DEFAULT;
}

/* Amplitude of a channel over the last `span_s` of a run. */
static double tail_amplitude(const ingest_recording *rec, const char *name, double span_s)
{
    const ingest_channel *ch = chan(rec, name);
    size_t n = rec->timebases[0].n, k = (size_t)(span_s * rec->timebases[0].rate_hz);
    return max_abs(ch->samples, n - k, n);
}

static void damper_limit_cycle_matches_harmonic_balance(void **state)
{
    (void)state;
    tw_params p = tw_default();
    model_sim_plant pl;
    tw_plant(&p, &pl);
    model_nonlinear nl;
    damper_elements(&nl);
    double zeta[300], freq[300];
    model_sim_cycles lc;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_sim_limit_cycle(&pl, &nl, 30.0, 1e-4, 0.03, 300, zeta, freq, &lc,
                                           err, sizeof err),
                     SHIMMY_OK);
    double a_lc = lc.a_stable;
    assert_true(zeta[0] < 0.0 && isfinite(a_lc));
    /* from below and from above the cycle: both settle on it */
    const double start[] = {0.2, 3.0};
    for (int k = 0; k < 2; k++) {
        model_sim_params sp;
        model_sim_params_init(&sp);
        sp.v0_mps = 30.0;
        sp.duration_s = 15.0;
        sp.disturbance = MODEL_SIM_DIST_YAW;
        sp.disturbance_value = start[k] * a_lc;
        ingest_recording rec;
        run(&p, &nl, &sp, &rec);
        double a_sim = tail_amplitude(&rec, "damper_angle", 2.0);
        printf("    damper limit cycle: simulated %.6g rad, harmonic balance %.6g rad (%.2f %%)\n",
               a_sim, a_lc, 100 * (a_sim / a_lc - 1));
        assert_close(a_sim, a_lc, 0.15, 0.0);
        ingest_recording_release(&rec);
    }
}

static void freeplay_limit_cycle_matches_harmonic_balance(void **state)
{
    (void)state;
    /* stable linear gear (e = 1 at 40 m/s) that free-play destabilises */
    tw_params p = tw_default();
    p.e = 1.0;
    model_sim_plant pl;
    tw_plant(&p, &pl);
    model_nonlinear nl;
    model_nonlinear_init(&nl);
    nl.freeplay.present = 1;
    nl.freeplay.half_gap_rad = 0.005;
    double zeta[200], freq[200];
    model_sim_cycles lc;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_sim_limit_cycle(&pl, &nl, 40.0, 1e-4, 0.1, 200, zeta, freq, &lc,
                                           err, sizeof err),
                     SHIMMY_OK);
    double a_lc = lc.a_stable;
    assert_true(isfinite(a_lc));
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 40.0;
    sp.duration_s = 20.0;
    sp.disturbance = MODEL_SIM_DIST_YAW;
    sp.disturbance_value = 0.01;
    ingest_recording rec;
    run(&p, &nl, &sp, &rec);
    double a_sim = tail_amplitude(&rec, "yaw_element_angle", 2.0);
    printf("    free-play limit cycle: simulated %.6g rad, harmonic balance %.6g rad (%.2f %%)\n",
           a_sim, a_lc, 100 * (a_sim / a_lc - 1));
    assert_close(a_sim, a_lc, 0.15, 0.0);
    /* the linear gear alone decays from the same disturbance */
    sp.linear_only = 1;
    ingest_recording lin;
    run(&p, &nl, &sp, &lin);
    assert_true(tail_amplitude(&lin, "psi", 2.0) < 1e-3 * 0.01);
    ingest_recording_release(&lin);
    ingest_recording_release(&rec);
}

/* Coulomb friction (section 5.4) on the unstable trailing wheel: eq. 5.7's
 * damping falls with amplitude, so the harmonic balance gives a threshold
 * (an unstable limit cycle): smaller disturbances decay, larger ones grow. */
static void friction_threshold(void **state)
{
    (void)state;
    tw_params p = tw_default();
    model_sim_plant pl;
    tw_plant(&p, &pl);
    model_nonlinear nl;
    model_nonlinear_init(&nl);
    nl.friction.present = 1;
    nl.friction.moment_nm = 2.0;
    nl.friction.regularisation_rps = MODEL_FRICTION_REG_DEFAULT;
    double zeta[200], freq[200];
    model_sim_cycles lc;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_sim_limit_cycle(&pl, &nl, 40.0, 1e-3, 0.1, 200, zeta, freq, &lc, err,
                                           sizeof err),
                     SHIMMY_OK);
    assert_true(zeta[0] > 0.0 && zeta[199] < 0.0 && isfinite(lc.a_unstable));
    assert_true(isnan(lc.a_stable));
    const double factor[] = {0.8, 1.25};
    for (int k = 0; k < 2; k++) {
        model_sim_params sp;
        model_sim_params_init(&sp);
        sp.v0_mps = 40.0;
        sp.duration_s = 3.0;
        sp.disturbance = MODEL_SIM_DIST_YAW;
        sp.disturbance_value = factor[k] * lc.a_unstable;
        ingest_recording rec;
        run(&p, &nl, &sp, &rec);
        const ingest_channel *psi = chan(&rec, "psi");
        double first = max_abs(psi->samples, 0, 256), last = tail_amplitude(&rec, "psi", 0.2);
        printf("    friction threshold %.5g rad: from %.2f of it, %.4g -> %.4g rad\n",
               lc.a_unstable, factor[k], first, last);
        if (k == 0)
            assert_true(last < 0.5 * first);
        else
            assert_true(last > 2.0 * first);
        ingest_recording_release(&rec);
    }
}

/* Halving the tolerance changes the limit-cycle amplitude by < 0.1 %. */
static void limit_cycle_converges(void **state)
{
    (void)state;
    tw_params p = tw_default();
    model_nonlinear nl;
    damper_elements(&nl);
    double amp[3];
    const double tol[] = {1e-8, 5e-9, 2.5e-9};
    for (int k = 0; k < 3; k++) {
        model_sim_params sp;
        model_sim_params_init(&sp);
        sp.v0_mps = 30.0;
        sp.duration_s = 10.0;
        sp.disturbance = MODEL_SIM_DIST_YAW;
        sp.disturbance_value = 1e-3;
        sp.rel_tol = tol[k];
        ingest_recording rec;
        run(&p, &nl, &sp, &rec);
        amp[k] = tail_amplitude(&rec, "damper_angle", 1.0);
        ingest_recording_release(&rec);
    }
    printf("    limit cycle at rtol 1e-8, 5e-9, 2.5e-9: %.9g %.9g %.9g rad\n", amp[0], amp[1],
           amp[2]);
    assert_close(amp[1], amp[0], 1e-3, 0.0);
    assert_close(amp[2], amp[1], 1e-3, 0.0);
}

/* Below the threshold speed a disturbance decays: the linear gear and the
 * gear with the non-linear damper (linear threshold between 10 and 40 m/s). */
static void below_threshold_decays(void **state)
{
    (void)state;
    tw_params p = tw_default();
    model_nonlinear nl;
    damper_elements(&nl);
    model_sim_plant pl;
    tw_plant(&p, &pl);
    char err[SHIMMY_ERRLEN];
    double re[3], im[3];
    assert_int_equal(model_sim_eigenvalues(&pl, 10.0, re, im, err, sizeof err), SHIMMY_OK);
    for (int i = 0; i < 3; i++)
        assert_true(re[i] < 0.0);
    assert_int_equal(model_sim_eigenvalues(&pl, 40.0, re, im, err, sizeof err), SHIMMY_OK);
    assert_true(fmax(re[0], fmax(re[1], re[2])) > 0.0);
    for (int lin = 0; lin < 2; lin++) {
        model_sim_params sp;
        model_sim_params_init(&sp);
        sp.v0_mps = 10.0;
        sp.duration_s = 4.0;
        sp.disturbance = MODEL_SIM_DIST_YAW;
        sp.disturbance_value = 0.01;
        sp.linear_only = lin;
        ingest_recording rec;
        run(&p, &nl, &sp, &rec);
        double a = tail_amplitude(&rec, "psi", 0.5);
        printf("    at 10 m/s (%s): psi 0.01 rad -> %.3g rad after 3.5 s\n",
               lin ? "linear" : "non-linear damper", a);
        assert_true(a < 0.01 * 0.01);
        ingest_recording_release(&rec);
    }
}

/* Inputs: deceleration, lateral-velocity disturbance, force pulse. */
static void inputs(void **state)
{
    (void)state;
    tw_params p = tw_default();
    p.e = 1.0;
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 40.0;
    sp.decel_mps2 = 2.0;
    sp.duration_s = 1.0;
    sp.rate_hz = 1000.0;
    sp.disturbance = MODEL_SIM_DIST_PULSE;
    sp.disturbance_value = 500.0;
    sp.pulse_t0_s = 0.3;
    sp.pulse_width_s = 0.02;
    ingest_recording rec;
    run(&p, NULL, &sp, &rec);
    assert_int_equal(rec.timebases[0].n, 1001);
    const ingest_channel *v = chan(&rec, "ground_speed"), *psi = chan(&rec, "psi"),
                         *w = chan(&rec, "wheel_1_speed");
    for (size_t i = 0; i < 1001; i += 100) {
        assert_close(v->samples[i], 40.0 - 2.0 * (double)i / 1000.0, 1e-14, 0.0);
        /* one wheel on the axis: V / R_e */
        assert_close(w->samples[i], v->samples[i] / 0.5, 1e-12, 0.0);
    }
    assert_true(max_abs(psi->samples, 0, 300) == 0.0); /* nothing before the pulse */
    assert_true(max_abs(psi->samples, 301, 400) > 1e-5);
    ingest_recording_release(&rec);
    /* initial lateral velocity: dy_c/dt = -e psi' = value at t = 0 */
    model_sim_params_init(&sp);
    sp.v0_mps = 40.0;
    sp.duration_s = 0.2;
    sp.rate_hz = 10000.0;
    sp.disturbance = MODEL_SIM_DIST_LAT_VELOCITY;
    sp.disturbance_value = 0.1;
    run(&p, NULL, &sp, &rec);
    const ingest_channel *yc = chan(&rec, "y_c");
    assert_close((yc->samples[1] - yc->samples[0]) * 1e4, 0.1, 2e-3, 0.0);
    ingest_recording_release(&rec);
}

/* Synthesised accelerometers: n . (a + alpha x r) with the exact derivatives. */
static void accelerometers(void **state)
{
    (void)state;
    tw_params p = tw_default();
    model_sim_plant pl;
    tw_plant(&p, &pl);
    model_sim_sensor s[2] = {{"ACC_Y", {0.3, 0.0, 0.2}, {0, 1, 0}},
                             {"ACC_X", {0.0, 0.5, 0.0}, {1, 0, 0}}};
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 40.0;
    sp.decel_mps2 = 1.5;
    sp.duration_s = 0.5;
    sp.rate_hz = 20000.0;
    sp.disturbance = MODEL_SIM_DIST_YAW;
    sp.disturbance_value = 1e-3;
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_sim_run(&pl, NULL, &sp, s, 2, &rec, NULL, err, sizeof err),
                     SHIMMY_OK);
    const ingest_channel *ya = chan(&rec, "y_axle"), *psi = chan(&rec, "psi"),
                         *ay = chan(&rec, "ACC_Y"), *ax = chan(&rec, "ACC_X");
    double h = 1.0 / sp.rate_hz;
    for (size_t i = 1000; i < 9000; i += 997) {
        double ydd = (ya->samples[i + 1] - 2 * ya->samples[i] + ya->samples[i - 1]) / (h * h);
        double pdd = (psi->samples[i + 1] - 2 * psi->samples[i] + psi->samples[i - 1]) / (h * h);
        assert_close(ay->samples[i], ydd + pdd * 0.3, 1e-4, 1e-3);
        assert_close(ax->samples[i], -1.5 - pdd * 0.5, 1e-4, 1e-3);
    }
    ingest_recording_release(&rec);
}

/* Same inputs, same bytes. */
static void deterministic(void **state)
{
    (void)state;
    tw_params p = tw_default();
    model_nonlinear nl;
    damper_elements(&nl);
    nl.freeplay.present = 1;
    nl.freeplay.half_gap_rad = 0.001;
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 30.0;
    sp.duration_s = 1.0;
    sp.disturbance = MODEL_SIM_DIST_YAW;
    sp.disturbance_value = 1e-3;
    ingest_recording a, b;
    run(&p, &nl, &sp, &a);
    run(&p, &nl, &sp, &b);
    assert_int_equal(a.n_channels, b.n_channels);
    for (size_t k = 0; k < a.n_channels; k++)
        assert_memory_equal(a.channels[k].samples, b.channels[k].samples,
                            a.timebases[0].n * sizeof(double));
    ingest_recording_release(&a);
    ingest_recording_release(&b);
}

static void bad_input(void **state)
{
    (void)state;
    tw_params p = tw_default();
    model_sim_plant pl;
    tw_plant(&p, &pl);
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 30.0;
    sp.duration_s = 1e6;
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_sim_run(&pl, NULL, &sp, NULL, 0, &rec, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "more than the memory limit"));
    sp.duration_s = 20.0;
    sp.decel_mps2 = 2.0;
    assert_int_equal(model_sim_run(&pl, NULL, &sp, NULL, 0, &rec, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "the gear stops at t = 15 s"));
    sp.decel_mps2 = 0.0;
    sp.v0_mps = -1.0;
    assert_int_equal(model_sim_run(&pl, NULL, &sp, NULL, 0, &rec, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_int_equal(rec.n_channels, 0);
    model_nonlinear nl;
    model_nonlinear_init(&nl);
    nl.saturation.present = 1;
    nl.saturation.friction_coefficient = 0.8;
    pl.vertical_load_n = NAN;
    sp.v0_mps = 30.0;
    sp.duration_s = 1.0;
    assert_int_equal(model_sim_run(&pl, &nl, &sp, NULL, 0, &rec, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "[tyre_saturation]: no vertical load"));
}

/* Tyre saturation caps the applied side force at mu F_z. */
static void tyre_saturation_caps_force(void **state)
{
    (void)state;
    tw_params p = tw_default(); /* unstable at 40 m/s: grows into the limit */
    model_nonlinear nl;
    model_nonlinear_init(&nl);
    nl.saturation.present = 1;
    nl.saturation.friction_coefficient = 0.02;
    nl.saturation.vertical_load_n = 5000.0;
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 40.0;
    sp.duration_s = 6.0;
    sp.disturbance = MODEL_SIM_DIST_YAW;
    sp.disturbance_value = 1e-3;
    ingest_recording rec;
    run(&p, &nl, &sp, &rec);
    const ingest_channel *f = chan(&rec, "tyre_force");
    size_t n = rec.timebases[0].n;
    assert_true(max_abs(f->samples, 0, n) <= 100.0 * (1 + 1e-12));
    assert_true(max_abs(f->samples, n - 2048, n) > 99.0);
    ingest_recording_release(&rec);
}

int test_model_simulate(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fixture_is_eq23),
        cmocka_unit_test(linear_matches_eigenvalue),
        cmocka_unit_test(damper_limit_cycle_matches_harmonic_balance),
        cmocka_unit_test(freeplay_limit_cycle_matches_harmonic_balance),
        cmocka_unit_test(friction_threshold),
        cmocka_unit_test(limit_cycle_converges),
        cmocka_unit_test(below_threshold_decays),
        cmocka_unit_test(inputs),
        cmocka_unit_test(accelerometers),
        cmocka_unit_test(deterministic),
        cmocka_unit_test(bad_input),
        cmocka_unit_test(tyre_saturation_caps_force),
    };
    return cmocka_run_group_tests_name("model/simulate", tests, NULL, NULL);
}
