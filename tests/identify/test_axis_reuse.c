/*
 * The cheap axis-sensitivity re-runs (ident_motion_reuse: the readings on
 * the common grid and the operating data taken from the analysis instead of
 * computed again per re-run) change no result:
 *  - the whole analysis with the plausibility checks, reuse on and off
 *    (ident_plaus_params.axis_reuse): the plausibility results (every item's
 *    text, every re-run's verdict, eta and xi, the mirrored re-run, the roll
 *    bound) and the analysis' own events and verdict are bit for bit equal;
 *  - each re-run's motion itself: with every layout sensor's axis reversed
 *    in turn, and with every y position negated, the motion computed from
 *    the reuse is that of ident_motion_compute bit for bit (every array,
 *    the settings, the notes), and the reuse really was taken (the readings
 *    kept, the same sensors).
 *  - the re-runs computed at once (ident_plaus_params.threads 3: more
 *    threads than re-runs on some layouts, and than cores here, the first
 *    re-runs beside the analysis' own characteristics) against one after
 *    another (threads 1): every re-run's verdict, eta and xi, the mirrored
 *    re-run and every sentence, bit for bit.
 * Over every synthetic scenario and the committed flight228 recording.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/survey.h"
#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

static void run(const ingest_recording *rec, const ingest_gear *gear, int reuse,
                size_t threads, ident_analysis *a)
{
    ident_analysis_params p;
    ident_analysis_params_init(&p);
    p.plaus.axis_reuse = reuse;
    p.plaus.threads = threads;
    char err[SHIMMY_ERRLEN];
    ident_analysis_init(a);
    shimmy_status st = ident_analysis_run(rec, gear, &p, a, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

static void same_array(const char *name, const char *what, const double *x, const double *y,
                       size_t n)
{
    assert_true((x == NULL) == (y == NULL));
    if (x != NULL && memcmp(x, y, n * sizeof *x) != 0) {
        print_error("%s: %s differs with the reuse\n", name, what);
        fail();
    }
}

static void same_motion(const char *name, const ident_motion *a, const ident_motion *b)
{
    assert_int_equal(a->n, b->n);
    assert_true(a->rate_hz == b->rate_hz);
    size_t n = a->n;
    same_array(name, "t_s", a->t_s, b->t_s, n);
    same_array(name, "y_axle_m", a->y_axle_m, b->y_axle_m, n);
    same_array(name, "y_c_m", a->y_c_m, b->y_c_m, n);
    same_array(name, "psi_rad", a->psi_rad, b->psi_rad, n);
    same_array(name, "phi_rad", a->phi_rad, b->phi_rad, n);
    same_array(name, "v_mps", a->v_mps, b->v_mps, n);
    same_array(name, "strut_m", a->strut_m, b->strut_m, n);
    same_array(name, "strut_pa", a->strut_pa, b->strut_pa, n);
    same_array(name, "psi_acc_rad_s2", a->psi_acc_rad_s2, b->psi_acc_rad_s2, n);
    assert_int_equal(a->n_wheels, b->n_wheels);
    for (size_t k = 0; k < a->n_wheels; k++)
        same_array(name, "wheel_hz", a->wheel_hz[k], b->wheel_hz[k], n);
    assert_memory_equal(a->valid, b->valid, n);
    assert_memory_equal(&a->settings, &b->settings, sizeof a->settings);
    assert_int_equal(a->n_notes, b->n_notes);
    for (size_t i = 0; i < a->n_notes; i++)
        assert_string_equal(a->notes[i], b->notes[i]);
}

/* The motion of gear copy g: computed whole, and from the reuse r, plain
 * and lean (r->lean: borrowed time axis and operating data, no yaw
 * acceleration kept; every other array the same), the lean one in the
 * working memory scr that the previous re-runs' motions used (their values
 * left in it must not matter). */
static void motion_both_ways(const char *name, const ingest_recording *rec,
                             const ingest_gear *g, const ident_motion_params *mp,
                             ident_motion_reuse *r, ident_motion_scratch *scr)
{
    ident_motion_params lp = *mp;
    lp.scratch = scr;
    ident_motion whole, cheap, lean;
    ident_motion_init(&whole);
    ident_motion_init(&cheap);
    ident_motion_init(&lean);
    char err[SHIMMY_ERRLEN];
    shimmy_status s1 = ident_motion_compute(rec, g, mp, &whole, err, sizeof err);
    shimmy_status s2 = ident_motion_compute_reuse(rec, g, mp, r, &cheap, err, sizeof err);
    r->lean = 1;
    shimmy_status s3 = ident_motion_compute_reuse(rec, g, &lp, r, &lean, err, sizeof err);
    r->lean = 0;
    assert_int_equal(s1, s2);
    assert_int_equal(s1, s3);
    if (s1 == SHIMMY_OK) {
        same_motion(name, &whole, &cheap);
        assert_int_equal(cheap.borrowed, 0);
        /* lean: borrowed from the reuse's first motion, and the yaw
         * acceleration not kept */
        assert_int_equal(lean.borrowed, 1);
        assert_int_equal(lean.block_lent, 1);
        assert_ptr_equal(lean.block, scr->p[0]);
        assert_ptr_equal(lean.v_mps, r->src->v_mps);
        assert_null(lean.psi_acc_rad_s2);
        lean.psi_acc_rad_s2 = whole.psi_acc_rad_s2;
        same_motion(name, &whole, &lean);
        lean.psi_acc_rad_s2 = NULL;
    }
    ident_motion_release(&whole);
    ident_motion_release(&cheap);
    ident_motion_release(&lean);
}

/* Every re-run's motion, as ident_plaus_axis_run makes them. */
static void motions_equal(const char *name, const ingest_recording *rec,
                          const ingest_gear *gear)
{
    ident_motion_params mp;
    ident_motion_params_init(&mp);
    ident_motion_reuse r;
    ident_motion_reuse_init(&r);
    ident_motion_scratch scr;
    ident_motion_scratch_init(&scr);
    ident_motion main_m;
    ident_motion_init(&main_m);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_motion_compute_reuse(rec, gear, &mp, &r, &main_m, err, sizeof err),
                     SHIMMY_OK);
    assert_true(r.filled);
    assert_non_null(r.input); /* these records are small: the readings are kept */
    assert_ptr_equal(r.src, &main_m);
    ingest_gear copy = *gear;
    copy.channels = malloc(gear->n_channels * sizeof *copy.channels);
    assert_non_null(copy.channels);
    memcpy(copy.channels, gear->channels, gear->n_channels * sizeof *copy.channels);
    size_t reversed = 0;
    for (size_t i = 0; i < gear->n_channels; i++) {
        ingest_gear_channel *gc = &copy.channels[i];
        int used = main_m.settings.integrated ? gc->role == INGEST_ROLE_ACCELERATION
                                              : gc->role == INGEST_ROLE_DISPLACEMENT ||
                                                    gc->role == INGEST_ROLE_ANGLE;
        if (!used || !gc->has_axis)
            continue;
        for (int k = 0; k < 3; k++)
            gc->axis[k] = -gc->axis[k];
        motion_both_ways(name, rec, &copy, &mp, &r, &scr);
        copy.channels[i] = gear->channels[i];
        reversed++;
    }
    assert_true(reversed > 0);
    for (size_t i = 0; i < gear->n_channels; i++)
        if (copy.channels[i].has_position)
            copy.channels[i].position_m[1] = -copy.channels[i].position_m[1];
    motion_both_ways(name, rec, &copy, &mp, &r, &scr);
    ident_motion_scratch_release(&scr);
    free(copy.channels);
    ident_motion_reuse_release(&r);
    ident_motion_release(&main_m);
}

/* b's plausibility results and analysis are a's, bit for bit. */
static void same_analysis(const char *name, const ident_analysis *full,
                          const ident_analysis *cheap)
{
    const ident_plaus *a = &full->plaus, *b = &cheap->plaus;
    assert_true(a->n_axis > 0);
    assert_int_equal(a->n, b->n);
    for (size_t i = 0; i < a->n; i++) {
        assert_int_equal(a->items[i].level, b->items[i].level);
        assert_string_equal(a->items[i].check, b->items[i].check);
        assert_string_equal(a->items[i].channel, b->items[i].channel);
        assert_string_equal(a->items[i].text, b->items[i].text);
    }
    assert_int_equal(a->n_axis, b->n_axis);
    assert_memory_equal(a->axis, b->axis, a->n_axis * sizeof *a->axis);
    assert_memory_equal(&a->mirror_y, &b->mirror_y, sizeof a->mirror_y);
    assert_memory_equal(&a->roll, &b->roll, sizeof a->roll);
    /* the analysis itself */
    assert_int_equal(full->result.verdict, cheap->result.verdict);
    assert_int_equal(full->result.n_events, cheap->result.n_events);
    if (full->result.n_events > 0)
        assert_memory_equal(full->result.events, cheap->result.events,
                            full->result.n_events * sizeof *full->result.events);
    same_motion(name, &full->motion, &cheap->motion);
}

static void check_recording(const char *name, const ingest_recording *rec,
                            const ingest_gear *gear)
{
    /* each re-run computes everything, one after another: the reference */
    ident_analysis full, cheap, conc;
    run(rec, gear, 0, 1, &full);
    run(rec, gear, 1, 1, &cheap);
    run(rec, gear, 1, 3, &conc);
    same_analysis(name, &full, &cheap);
    same_analysis(name, &full, &conc);
    const ident_plaus *b = &conc.plaus;
    if (getenv("SHIMMY_REUSE_REPORT") != NULL)
        for (size_t i = 0; i < b->n; i++)
            if (strcmp(b->items[i].check, "axis") == 0 || strcmp(b->items[i].check, "frame") == 0)
                fprintf(stderr, "%-20s %s\n", name, b->items[i].text);
    ident_analysis_release(&full);
    ident_analysis_release(&cheap);
    ident_analysis_release(&conc);
    motions_equal(name, rec, gear);
}

static void reuse_changes_no_result(void **state)
{
    (void)state;
    const char *const *names = testdata_scenario_names();
    for (size_t i = 0; names[i] != NULL; i++) {
        mfx f;
        assert_int_equal(mfx_make(&f, names[i], 1, 1), 0);
        check_recording(names[i], &f.rec, &f.gear);
        mfx_release(&f);
    }
    /* the committed flight228 recording, through the readers */
    ingest_gear gear;
    ingest_recording rec;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    char err[SHIMMY_ERRLEN];
    shimmy_status st = ingest_load_range("testdata/flight228.csv", "testdata/flight228.gear",
                                         NAN, NAN, &gear, &rec, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    check_recording("testdata/flight228", &rec, &gear);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
}

int test_identify_axis_reuse(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reuse_changes_no_result),
    };
    return cmocka_run_group_tests_name("identify/axis_reuse", tests, NULL, NULL);
}
