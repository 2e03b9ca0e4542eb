/* Axle motion with clipped and missing samples: sensors dropped while the
 * others observe, components invalid otherwise, segments never integrated
 * through a gap, and the unreliable ends honest next to every cut. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

static int has_note(const ident_motion *m, const char *text)
{
    for (size_t i = 0; i < m->n_notes; i++)
        if (strstr(m->notes[i], text) != NULL)
            return 1;
    return 0;
}

static void compute(mfx *f, ident_motion *m)
{
    char err[SHIMMY_ERRLEN];
    ident_motion_init(m);
    shimmy_status st = ident_motion_compute(&f->rec, &f->gear, NULL, m, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

/* Flight 228: the lateral accelerometer saturates at 18.0 s below its
 * earlier peaks. Lateral is invalid from the first stuck sample until the
 * oscillation falls below the level again; yaw (from the wheel-centre
 * accelerometers) stays valid; the analysable interval 16.0-17.6 s is
 * reliable and accurate. */
static void lateral_clip(int spike)
{
    mfx f;
    assert_int_equal(mfx_make(&f, "flight228", 0, 1), 0);
    if (spike) {
        /* A shock at touchdown larger than the amplifier's later rail: the
         * rail is no longer the channel's extreme, so ingest's check does not
         * flag the clipped runs; the plateau check does. */
        ingest_channel *ch = ingest_find_channel(&f.rec, "ACC_JD_Y");
        double peak = 0;
        for (size_t i = 0; i < ingest_channel_length(&f.rec, ch); i++)
            peak = fmax(peak, fabs(ch->samples[i]));
        ch->samples[(size_t)(2.6 * 1024)] = 1.5 * peak;
        ch->samples[(size_t)(2.6 * 1024) + 3] = -1.5 * peak;
    }
    ident_motion m;
    compute(&f, &m);
    assert_true(has_note(&m, spike ? "ACC_JD_Y: 537 samples stuck at a plateau below the "
                                     "channel's extreme"
                                   : "ACC_JD_Y: 537 samples flagged as clipped"));
    size_t clip = mfx_index(&m, f.scn.clip.t_s);
    /* The first stuck sample is within a period after 18 s. */
    size_t first_bad = clip;
    while (first_bad < m.n && (m.valid[first_bad] & IDENT_MOTION_LATERAL))
        first_bad++;
    assert_true(m.t_s[first_bad] >= 18.0 && m.t_s[first_bad] < 18.08);
    for (size_t i = first_bad; i < mfx_index(&m, 19.0); i++) {
        assert_false(m.valid[i] & (IDENT_MOTION_LATERAL | IDENT_MOTION_CONTACT |
                                   IDENT_MOTION_RELIABLE));
        assert_true(isnan(m.y_axle_m[i]) && isnan(m.y_c_m[i]));
        assert_true(m.valid[i] & IDENT_MOTION_YAW);
        assert_true(isfinite(m.psi_rad[i]));
    }
    /* Reliable up to the unreliable end before the clip, not inside it. */
    size_t u = (size_t)llround(m.settings.unreliable_s * m.rate_hz);
    for (size_t i = mfx_index(&m, 16.0); i < first_bad - u; i++)
        assert_true(m.valid[i] & IDENT_MOTION_RELIABLE);
    for (size_t i = first_bad - u; i < first_bad; i++)
        assert_false(m.valid[i] & IDENT_MOTION_RELIABLE);
    assert_int_equal(m.settings.n_segments[0], 2);
    assert_int_equal(m.settings.n_segments[1], 1);
    /* Yaw after the clip still matches the truth (its own segment goes on). */
    double worst = 0, peak = 0;
    for (size_t i = mfx_index(&m, 18.1); i < mfx_index(&m, 19.0); i++) {
        testdata_motion tm;
        testdata_motion_eval(&f.scn, m.t_s[i], &tm);
        worst = fmax(worst, fabs(m.psi_rad[i] - tm.psi.v));
        peak = fmax(peak, fabs(tm.psi.v));
    }
    printf("flight228 yaw 18.1-19.0 s (after the lateral clip): max error %.3g of the peak\n",
           worst / peak);
    assert_true(worst < 0.01 * peak);
    ident_motion_release(&m);
    mfx_release(&f);
}

static void flight228_lateral_clip(void **state)
{
    (void)state;
    lateral_clip(0);
    lateral_clip(1);
}

/* Shimmy: the dome's longitudinal accelerometer drops out (3.00-3.05 s):
 * the solve goes on without it (lateral and yaw do not need it), nothing is
 * invalid, two availability patterns. */
static void dropout_of_a_redundant_sensor(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "shimmy", 0, 1), 0);
    ident_motion m;
    compute(&f, &m);
    assert_true(has_note(&m, "ACC_JD_X: 52 missing samples"));
    assert_int_equal(m.settings.n_patterns, 2);
    for (size_t i = 0; i < m.n; i++)
        assert_true((m.valid[i] & (IDENT_MOTION_LATERAL | IDENT_MOTION_YAW)) ==
                    (IDENT_MOTION_LATERAL | IDENT_MOTION_YAW));
    assert_int_equal(m.settings.n_segments[0], 1);
    assert_false(has_note(&m, "invalid on"));
    ident_motion_release(&m);
    mfx_release(&f);
}

/* Roll layout: the upper lateral accelerometer drops out inside the event.
 * Without it roll is not estimable and lateral is not either (the dome's
 * lateral reading mixes a_y and roll), so both are invalid there and y_c
 * with them; yaw stays valid. Short gaps are bridged. */
static void roll_sensor_dropout(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "roll", 0, 1), 0);
    assert_true(mfx_nan(&f, "ACC_UP_Y", 6.0, 6.1) > 0);
    assert_int_equal(mfx_nan(&f, "ACC_WI_X", 5.5, 5.5015), 2); /* bridged */
    ident_motion m;
    compute(&f, &m);
    size_t a = mfx_index(&m, 6.0), b = mfx_index(&m, 6.1);
    for (size_t i = a; i < b; i++) {
        assert_false(m.valid[i] & (IDENT_MOTION_LATERAL | IDENT_MOTION_ROLL |
                                   IDENT_MOTION_CONTACT | IDENT_MOTION_RELIABLE));
        assert_true(m.valid[i] & IDENT_MOTION_YAW);
    }
    assert_true(m.valid[mfx_index(&m, 5.5)] & IDENT_MOTION_BRIDGED);
    assert_true(m.valid[mfx_index(&m, 5.5)] & IDENT_MOTION_RELIABLE);
    assert_int_equal(m.settings.n_bridged_runs, 3); /* every component needs WI_X here */
    assert_int_equal(m.settings.n_segments[0], 2);
    assert_int_equal(m.settings.n_segments[2], 2);
    assert_int_equal(m.settings.n_segments[1], 1);
    mfx_fit r;
    mfx_compare(&f, &m, 5.0, 7.5, &r);
    mfx_print("roll with the upper sensor lost on 6.0-6.1 s", &r);
    assert_true(r.corr_yc > 0.999 && fabs(r.amp_yc - 1) < 0.02 && fabs(r.xi_err_deg) < 1);
    ident_motion_release(&m);
    mfx_release(&f);
}

/* The unreliable ends are honest: every sensor is cut inside the event
 * (0.01 s gaps), and in every one-period window of reliable samples next to
 * a cut the cut run differs from the uncut run by less than 1.5 % of the
 * truth's amplitude (so amplitude within 1.5 % and phase within 0.9 deg of
 * what the uncut data give); where the oscillation is large against the
 * noise (flight228), the cut run also meets 2 % / 1 deg against the truth
 * itself. (The shimmy and roll events start at a few mm, where one-period
 * windows are noise-limited near 2 % / 1 deg even without a cut.) */
static void edges_next_to_cuts(const char *name, uint64_t seed, const double *cuts,
                               size_t ncuts, int absolute)
{
    mfx f;
    assert_int_equal(mfx_make(&f, name, seed, 1), 0);
    ident_motion m0, m;
    compute(&f, &m0);
    const char *acc[] = {"ACC_JD_X", "ACC_JD_Y", "ACC_WI_X", "ACC_WO_X", "ACC_UP_Y"};
    for (size_t c = 0; c < ncuts; c++)
        for (size_t k = 0; k < 5; k++)
            mfx_nan(&f, acc[k], cuts[c], cuts[c] + 0.01);
    compute(&f, &m);
    assert_int_equal(m.settings.n_segments[1], ncuts + 1); /* yaw: cut only here */
    assert_int_equal(m.n, m0.n);
    /* The difference as a motion of its own, on the cut run's flags. */
    ident_motion d = m;
    d.y_c_m = malloc(m.n * sizeof *d.y_c_m);
    d.psi_rad = malloc(m.n * sizeof *d.psi_rad);
    for (size_t i = 0; i < m.n; i++) {
        d.y_c_m[i] = m.y_c_m[i] - m0.y_c_m[i];
        d.psi_rad[i] = m.psi_rad[i] - m0.psi_rad[i];
    }
    d.settings.roll_observable = 0;
    const testdata_window *w = &f.scn.event.yaw.win;
    double worst_diff = 0, worst_amp = 0, worst_ph = 0, nearest = INFINITY;
    size_t windows = 0;
    for (double t = w->t_in_s; t < w->t_out_s; t += 0.005) {
        double per = 1.0 / testdata_event_frequency(&f.scn, t);
        size_t i0 = mfx_index(&m, t), i1 = mfx_index(&m, t + per);
        int all = i1 < m.n;
        for (size_t i = i0; i <= i1 && all; i++)
            all = (m.valid[i] & IDENT_MOTION_RELIABLE) && (m0.valid[i] & IDENT_MOTION_RELIABLE);
        if (!all)
            continue;
        double dist = INFINITY; /* of the window from the nearest cut */
        for (size_t c = 0; c < ncuts; c++)
            dist = fmin(dist, fmin(fabs(t - cuts[c] - 0.01), fabs(t + per - cuts[c])));
        if (dist > 0.5)
            continue;
        mfx_fit r, rd;
        mfx_compare(&f, &d, t, t + per, &rd);
        mfx_compare(&f, &m, t, t + per, &r);
        windows++;
        nearest = fmin(nearest, dist);
        worst_diff = fmax(worst_diff, fmax(rd.amp_yc, rd.amp_psi));
        worst_amp = fmax(worst_amp, fmax(fabs(r.amp_yc - 1), fabs(r.amp_psi - 1)));
        worst_ph = fmax(worst_ph, fmax(fmax(fabs(r.ph_yc), fabs(r.ph_psi)), fabs(r.xi_err_deg)));
    }
    printf("%s seed %llu cut at %zu places: %zu one-period windows within 0.5 s of a cut "
           "(nearest %.3f s): cut - uncut up to %.2f %% of the amplitude; against the truth "
           "amplitude %.2f %%, phase %.2f deg\n",
           name, (unsigned long long)seed, ncuts, windows, nearest, 100 * worst_diff,
           100 * worst_amp, worst_ph);
    assert_true(windows > 20 && nearest < m.settings.unreliable_s + 0.01);
    assert_true(worst_diff < 0.015);
    if (absolute)
        assert_true(worst_amp < 0.02 && worst_ph < 1.0);
    free(d.y_c_m);
    free(d.psi_rad);
    ident_motion_release(&m);
    ident_motion_release(&m0);
    mfx_release(&f);
}

static void unreliable_ends_are_honest(void **state)
{
    (void)state;
    /* Cuts at least min_segment_s (1 s) apart, else the stretch between is
     * dropped. */
    const double shimmy_cuts[] = {5.6, 6.8};
    const double f228_cuts[] = {16.4, 17.45};
    edges_next_to_cuts("shimmy", 0, shimmy_cuts, 2, 0);
    edges_next_to_cuts("shimmy", 5, shimmy_cuts, 2, 0);
    edges_next_to_cuts("roll", 2, shimmy_cuts, 2, 0);
    edges_next_to_cuts("flight228", 0, f228_cuts, 2, 1);
    edges_next_to_cuts("flight228", 9, f228_cuts, 2, 1);
    edges_next_to_cuts("flight228", 4, f228_cuts, 2, 1);
}

int test_identify_motion_faults(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flight228_lateral_clip),
        cmocka_unit_test(dropout_of_a_redundant_sensor),
        cmocka_unit_test(roll_sensor_dropout),
        cmocka_unit_test(unreliable_ends_are_honest),
    };
    return cmocka_run_group_tests_name("identify/motion_faults", tests, NULL, NULL);
}
