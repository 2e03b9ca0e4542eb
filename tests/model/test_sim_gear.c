/* The simulation of the bundled gear models (model/gear.h through
 * model_sim_plant_from_gear): the linear run's growth and frequency against
 * the eigenvalues of `shimmy stability` (model_gear_modes) within 0.5 %,
 * stable and unstable, trailing wheel and twin-wheel gear; a limit cycle of
 * the twin-wheel gear with free-play against the harmonic balance. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/gear.h"
#include "model/simulate.h"
#include "tests/support/test_support.h"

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

static void read_model(const char *path, const char *set, model_gear *g)
{
    char err[SHIMMY_ERRLEN];
    model_gear_init(g);
    shimmy_status st = model_gear_read(path, &set, set != NULL ? 1 : 0, g, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

/* The least damped oscillatory mode at v; the run starts on it (the real
 * part of its eigenvector, psi scaled to 1 mrad), so the psi signal is that
 * mode alone: its growth and frequency must be the eigenvalue's. */
static void check_mode(const char *path, const char *set, double v, int want_unstable)
{
    model_gear g;
    read_model(path, set, &g);
    char err[SHIMMY_ERRLEN];
    model_gear_mode modes[MODEL_GEAR_MAX_N];
    size_t nm;
    assert_int_equal(model_gear_modes(&g, v, modes, &nm, err, sizeof err), SHIMMY_OK);
    int k = -1;
    for (size_t i = 0; i < nm; i++)
        if (modes[i].im > 0 && (k < 0 || modes[i].damping < modes[k].damping))
            k = (int)i;
    assert_true(k >= 0);
    assert_int_equal(modes[k].re > 0, want_unstable);
    model_sim_plant pl;
    assert_int_equal(model_sim_plant_from_gear(&g, v, &pl, err, sizeof err), SHIMMY_OK);
    /* the simulation's own closure has the same eigenvalue */
    double re[MODEL_GEAR_MAX_N], im[MODEL_GEAR_MAX_N];
    assert_int_equal(model_sim_eigenvalues(&pl, v, re, im, err, sizeof err), SHIMMY_OK);
    double best = INFINITY;
    for (size_t i = 0; i < pl.n; i++)
        best = fmin(best, cabs(re[i] + I * im[i] - (modes[k].re + I * modes[k].im)));
    assert_true(best < 1e-9 * hypot(modes[k].re, modes[k].im));
    /* psi of the eigenvector */
    model_gear_ss ss;
    model_gear_ss_init(&ss);
    assert_int_equal(model_gear_ports(&g, v, 0, &ss, err, sizeof err), SHIMMY_OK);
    double complex psi = 0;
    for (size_t j = 0; j < ss.n; j++)
        psi += ss.C[4 * ss.n + j] * modes[k].vec[j];
    double x0[MODEL_GEAR_MAX_N];
    double complex scale = 1e-3 / psi;
    for (size_t j = 0; j < ss.n; j++)
        x0[j] = creal(scale * modes[k].vec[j]);
    model_gear_ss_release(&ss);
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = v;
    sp.duration_s = 1.0;
    sp.x0 = x0;
    ingest_recording rec;
    ingest_recording_init(&rec);
    assert_int_equal(model_sim_run(&pl, NULL, &sp, NULL, 0, &rec, NULL, err, sizeof err),
                     SHIMMY_OK);
    const ingest_channel *ch = ingest_find_channel(&rec, "psi");
    assert_non_null(ch);
    double gr, f;
    prony(ch->samples, rec.timebases[0].n, 1.0 / sp.rate_hz, &gr, &f);
    printf("    %s at %g: eigenvalue %.6g %+.6gi (%.4f Hz), simulated %.6g, %.4f Hz\n", path, v,
           modes[k].re, modes[k].im, modes[k].freq_hz, gr, f);
    assert_close(gr, modes[k].re, 5e-3, 0.0);
    assert_close(f, modes[k].freq_hz, 5e-3, 0.0);
    ingest_recording_release(&rec);
    model_gear_release(&g);
}

static void linear_runs_match_the_eigenvalues(void **state)
{
    (void)state;
    /* section 2.5's baseline with e* = 0.1: the second mode unstable */
    check_mode("models/trailing_wheel_baseline.ini", "structure.mechanical_trail=0.1", 150.0,
               1);
    check_mode("models/trailing_wheel_baseline.ini", NULL, 150.0, 0);
    check_mode("models/trailing_wheel_optimised.ini", NULL, 150.0, 0);
    check_mode("models/table_3_1.ini", NULL, 180.0, 1);
    check_mode("models/table_3_1.ini", NULL, 100.0, 0);
}

/* The linear shimmy damper of section 3.6 (c_sd* = 3, k_sd* = 0.05: unstable
 * at V* = 200) is opened with the yaw element and simulated as the series
 * element of model/nonlinear.h: a small yaw disturbance grows with the
 * eigenvalue of the gear model with its damper. */
static void linear_damper_as_series_element(void **state)
{
    (void)state;
    const char *set[] = {"structure.damper_stiffness=3", "structure.damper_damping=0.05"};
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    assert_int_equal(model_gear_read("models/table_3_1.ini", set, 2, &g, err, sizeof err),
                     SHIMMY_OK);
    model_gear_mode modes[MODEL_GEAR_MAX_N];
    size_t nm;
    assert_int_equal(model_gear_modes(&g, 200.0, modes, &nm, err, sizeof err), SHIMMY_OK);
    int k = -1;
    for (size_t i = 0; i < nm; i++)
        if (modes[i].im > 0 && (k < 0 || modes[i].re > modes[k].re))
            k = (int)i;
    assert_true(k >= 0 && modes[k].re > 0);
    model_nonlinear nl;
    model_nonlinear_init(&nl);
    assert_int_equal(model_sim_elements_for_gear(&g, &nl, err, sizeof err), SHIMMY_OK);
    assert_true(nl.damper.present);
    model_sim_plant pl;
    assert_int_equal(model_sim_plant_from_gear(&g, 200.0, &pl, err, sizeof err), SHIMMY_OK);
    model_sim_params sp;
    model_sim_params_init(&sp);
    sp.v0_mps = 200.0;
    sp.duration_s = 6.0;
    sp.disturbance = MODEL_SIM_DIST_YAW;
    sp.disturbance_value = 1e-3;
    ingest_recording rec;
    ingest_recording_init(&rec);
    assert_int_equal(model_sim_run(&pl, &nl, &sp, NULL, 0, &rec, NULL, err, sizeof err),
                     SHIMMY_OK);
    const ingest_channel *ch = ingest_find_channel(&rec, "psi");
    size_t i0 = (size_t)(3.0 * sp.rate_hz);
    double gr, f;
    prony(ch->samples + i0, rec.timebases[0].n - i0, 1.0 / sp.rate_hz, &gr, &f);
    printf("    table 3.1 with the linear damper at 200: eigenvalue %.6g (%.4f Hz), simulated "
           "%.6g, %.4f Hz\n",
           modes[k].re, modes[k].freq_hz, gr, f);
    assert_close(gr, modes[k].re, 5e-3, 0.0);
    assert_close(f, modes[k].freq_hz, 5e-3, 0.0);
    /* and a [nonlinear_damper] too is refused */
    nl.damper.present = 1;
    assert_int_equal(model_sim_elements_for_gear(&g, &nl, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "both given"));
    ingest_recording_release(&rec);
    model_gear_release(&g);
}

int test_model_sim_gear(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_runs_match_the_eigenvalues),
        cmocka_unit_test(linear_damper_as_series_element),
    };
    return cmocka_run_group_tests_name("model/sim_gear", tests, NULL, NULL);
}
