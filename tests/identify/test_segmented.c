/*
 * The segmented identification (identify/segmented.h) against the whole
 * record's: synthetic recordings of several minutes (the "shimmy" scenario
 * stretched as the identify benchmark's, tests/bench/gen_identify.c, at
 * 1024 Hz, MAT v5) analysed whole (segment_s = 0) and in short segments
 * give the same verdict, the same events (count, verdicts, start and end
 * within one hop), the same table (window count and start times, usable,
 * present and event of every window) and the event windows' f, growth, eta
 * and xi within 1e-6 relative (1e-4 deg for xi): the motion in a core is
 * the whole record's to ~1e-10 (the pad, ident_segment_pad_s), so what is
 * left is rounding (measured: 2e-8 at most, tests/e2e/check_segments.py on
 * the 300 s benchmark record). Cases: the event inside a core, an event
 * straddling a segment boundary (boundaries fixed; and by default moved to a
 * quiet second), a gap of every channel longer than two
 * cores (segments without a valid motion), a record barely longer than one
 * segment, the automatic choice (whole for a short record), bad segment
 * lengths, and the padding formula.
 */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "identify/segmented.h"
#include "testdata/testdata.h"
#include "tests/support/test_support.h"

/* |got - want| <= tol (absolute) */
#define assert_near(got, want, tol) assert_close((got) - (want), 0.0, 1.0, (tol))

/* The benchmark's scenario over [0, duration] at 1024 Hz with the event
 * moved by shift s (from 4.4-9.0 s), optionally every channel NaN over
 * [gap0, gap1). Writes dir/name.mat (+ .gear); returns the paths. */
static void make_record(const char *dir, const char *name, double duration, double shift,
                        double gap0, double gap1, char *rec, char *gear, size_t len)
{
    char err[SHIMMY_ERRLEN];
    testdata_scenario s;
    assert_int_equal(testdata_scenario_make("shimmy", 0, &s, err, sizeof err), SHIMMY_OK);
    s.rate_hz = 1024.0;
    s.t_start_s = 0.0;
    s.t_end_s = duration;
    s.speed.v_td_mps = 70.0;
    s.speed.d1_mps2 = s.speed.d2_mps2 = 0.9;
    if (duration > 60.0) { /* braking ends around 55 s: 20 m/s from then on */
        s.speed.d2_mps2 = 0.0;
        s.speed.t_b_s = 55.0;
        s.speed.tau_b_s = 1.0;
    }
    testdata_wave *y = &s.event.yaw;
    y->t_ref_s += shift;
    y->win.t_start_s += shift;
    y->win.t_in_s += shift;
    y->win.t_out_s += shift;
    y->win.t_end_s += shift;
    s.n_dropouts = 0;
    s.clip.present = 0;
    if (gap1 > gap0) {
        s.faults = 1;
        for (size_t k = 0; k < s.n_sensors && k < TESTDATA_MAX_DROPOUTS; k++)
            s.dropouts[s.n_dropouts++] = (testdata_dropout){k, gap0, gap1};
    }
    snprintf(rec, len, "%s/%s.mat", dir, name);
    snprintf(gear, len, "%s/%s.gear", dir, name);
    shimmy_status st = testdata_write(&s, rec, INGEST_FORMAT_MAT_V5, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

typedef struct run {
    ingest_gear gear;
    ingest_recording rec;
    ident_analysis an;
    ident_segment_info info;
} run;

static void analyse_q(const char *rec, const char *gear, double segment_s, int quiet, run *r)
{
    ingest_gear_init(&r->gear);
    ingest_recording_init(&r->rec);
    ident_analysis_init(&r->an);
    ident_analysis_params p;
    ident_analysis_params_init(&p);
    ident_segment_params sp;
    ident_segment_params_init(&sp);
    sp.segment_s = segment_s;
    sp.quiet_boundaries = quiet;
    char err[SHIMMY_ERRLEN];
    shimmy_status st = ident_analysis_run_segmented(rec, gear, NAN, NAN, &p, &sp, &r->gear,
                                                    &r->rec, &r->an, &r->info, err,
                                                    sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

static void analyse(const char *rec, const char *gear, double segment_s, run *r)
{
    analyse_q(rec, gear, segment_s, 1, r);
}

static void release(run *r)
{
    ident_analysis_release(&r->an);
    ingest_recording_release(&r->rec);
    ingest_gear_release(&r->gear);
}

/* The properties of the header comment; returns the largest relative
 * difference of the event windows' f. */
static void same_result(const run *w, const run *s)
{
    const ident_char_result *a = &w->an.result, *b = &s->an.result;
    assert_int_equal(w->info.segmented, 0);
    assert_int_equal(s->info.segmented, 1);
    assert_true(s->info.n_segments >= 2);
    assert_int_equal(a->verdict, b->verdict);
    assert_int_equal(a->rule, b->rule);
    assert_int_equal(a->n_windows, b->n_windows);
    assert_int_equal(a->window_n, b->window_n);
    assert_int_equal(a->hop_n, b->hop_n);
    assert_close(b->f_dom_hz, a->f_dom_hz, 1e-9, 0);
    for (size_t k = 0; k < a->n_windows; k++) {
        const ident_char_window *x = &a->windows[k], *z = &b->windows[k];
        assert_near(z->t_start_s, x->t_start_s, 1e-6);
        assert_int_equal(x->usable, z->usable);
        assert_int_equal(x->present, z->present);
        assert_int_equal(x->event, z->event);
        if (x->event < 0 || !x->usable)
            continue;
        assert_close(z->f_hz, x->f_hz, 1e-6, 0);
        assert_close(z->growth_per_s, x->growth_per_s, 1e-6, 1e-3);
        assert_close(z->eta_m, x->eta_m, 1e-6, 0);
        assert_near(z->xi_deg, x->xi_deg, 1e-4);
    }
    assert_int_equal(a->n_events, b->n_events);
    for (size_t e = 0; e < a->n_events; e++) {
        const ident_char_event *x = &a->events[e], *z = &b->events[e];
        assert_int_equal(x->verdict, z->verdict);
        assert_near(z->t_start_s, x->t_start_s, a->hop_s);
        assert_near(z->t_end_s, x->t_end_s, a->hop_s);
        assert_close(z->f_hz.median, x->f_hz.median, 1e-6, 0);
        assert_close(z->growth_per_s, x->growth_per_s, 1e-6, 1e-3);
        assert_close(z->eta_m.median, x->eta_m.median, 1e-6, 0);
        assert_near(z->xi_deg.median, x->xi_deg.median, 1e-4);
        assert_close(z->peak_psi_rad, x->peak_psi_rad, 1e-6, 0);
        assert_near(z->t_peak_psi_s, x->t_peak_psi_s, 1e-6);
    }
    /* the axis re-runs: the same verdict per sensor */
    assert_int_equal(w->an.plaus.n_axis, s->an.plaus.n_axis);
    for (size_t i = 0; i < w->an.plaus.n_axis; i++) {
        assert_string_equal(w->an.plaus.axis[i].channel, s->an.plaus.axis[i].channel);
        assert_int_equal(w->an.plaus.axis[i].verdict, s->an.plaus.axis[i].verdict);
    }
    assert_int_equal(w->an.plaus.roll.computed, s->an.plaus.roll.computed);
    /* in segments nothing of the record is kept */
    assert_int_equal(s->an.motion.n, 0);
    assert_int_equal(s->rec.n_channels, 0);
    assert_true(s->an.motion.settings.integrated);
}

static void compare_case(const char *name, double duration, double shift, double gap0,
                         double gap1, double segment_s, int quiet, ident_verdict want)
{
    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    char rec[512], gear[512];
    make_record(dir, name, duration, shift, gap0, gap1, rec, gear, sizeof rec);
    run w, s;
    analyse(rec, gear, 0.0, &w);
    analyse_q(rec, gear, segment_s, quiet, &s);
    assert_int_equal(w.an.result.verdict, want);
    assert_true(w.an.result.n_events >= 1);
    same_result(&w, &s);
    /* one event, whole, however the boundaries cut it */
    const ident_char_event *ev = &s.an.result.events[0];
    if (shift > 50 && !quiet)
        assert_true(ev->t_start_s < segment_s && ev->t_end_s > segment_s);
    /* quiet boundaries: the one through the event is moved out of it */
    assert_int_equal(s.info.n_moved, quiet && shift > 50 ? 1 : 0);
    assert_near(s.info.segment_s, segment_s, 0);
    release(&w);
    release(&s);
    test_support_rmtree(dir);
}

/* 180 s, the event at 29.4-34.0 s inside the first 60 s core */
static void event_inside_a_core(void **state)
{
    (void)state;
    compare_case("inside", 180.0, 25.0, 0, 0, 60.0, 1, IDENT_VERDICT_SHIMMY);
}

/* the event moved to 59.4-64.0 s (after the braking, at 20 m/s: lambda
 * 24a, outside the circle): with the boundaries fixed, the one at 60 s
 * runs through it and the event is merged from two segments; by default
 * the boundary moves to a quiet second */
static void event_straddles_a_boundary(void **state)
{
    (void)state;
    compare_case("straddle", 180.0, 55.0, 0, 0, 60.0, 0, IDENT_VERDICT_OTHER);
    compare_case("moved", 180.0, 55.0, 0, 0, 60.0, 1, IDENT_VERDICT_OTHER);
}

/* every channel NaN over 95-170 s: the core 120-150 s has no valid motion
 * at all (its windows are unusable rows, as in the whole analysis), the
 * cores beside it are cut by the gap */
static void segments_without_samples(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    char rec[512], gear[512];
    make_record(dir, "gap", 240.0, 25.0, 95.0, 170.0, rec, gear, sizeof rec);
    run w, s;
    analyse(rec, gear, 0.0, &w);
    analyse(rec, gear, 30.0, &s);
    assert_int_equal(w.an.result.verdict, IDENT_VERDICT_SHIMMY);
    assert_int_equal(s.info.n_segments, 8);
    assert_true(s.info.n_failed >= 1); /* 120-150 s, loaded 114.5-155.5 s */
    same_result(&w, &s);
    /* a window inside the gap is unusable in both */
    for (size_t k = 0; k < s.an.result.n_windows; k++)
        if (s.an.result.windows[k].t_start_s > 100 && s.an.result.windows[k].t_end_s < 160)
            assert_false(s.an.result.windows[k].usable);
    release(&w);
    release(&s);
    test_support_rmtree(dir);
}

/* 62 s with segments of 60 s: a second core of 2 s */
static void barely_longer_than_a_segment(void **state)
{
    (void)state;
    compare_case("barely", 62.0, 25.0, 0, 0, 60.0, 1, IDENT_VERDICT_SHIMMY);
}

/* automatic: a short record (and a small file) is analysed whole; segment
 * lengths out of the range are refused with the row's message */
static void automatic_and_bad_lengths(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    char rec[512], gear[512];
    make_record(dir, "auto", 62.0, 25.0, 0, 0, rec, gear, sizeof rec);
    run w;
    analyse(rec, gear, NAN, &w);
    assert_int_equal(w.info.segmented, 0);
    assert_true(w.an.motion.n > 0);
    release(&w);
    double bad[] = {-1.0, 5.0, 1e9};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        run r;
        ingest_gear_init(&r.gear);
        ingest_recording_init(&r.rec);
        ident_analysis_init(&r.an);
        ident_segment_params sp = {bad[i], 1};
        char err[SHIMMY_ERRLEN];
        shimmy_status st = ident_analysis_run_segmented(rec, gear, NAN, NAN, NULL, &sp,
                                                        &r.gear, &r.rec, &r.an, &r.info,
                                                        err, sizeof err);
        assert_int_equal(st, SHIMMY_ERR_INVALID);
        assert_non_null(strstr(err, "segment_s"));
        release(&r);
    }
    test_support_rmtree(dir);
}

/* the screen worker's call: the investigation in segments has the whole
 * one's verdict, events and landing (touchdown, contacts, spin-up), and
 * keeps nothing of the record */
static void investigation_in_segments(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    char rec[512], gear[512], err[SHIMMY_ERRLEN];
    make_record(dir, "inv", 150.0, 25.0, 0, 0, rec, gear, sizeof rec);
    ident_investigation w, s;
    ident_investigation_init(&w);
    ident_investigation_init(&s);
    assert_int_equal(ident_investigate(rec, gear, NULL, &w, err, sizeof err), SHIMMY_OK);
    ident_segment_params sp = {40.0, 1};
    ident_segment_info info;
    shimmy_status st = ident_investigate_segmented(rec, gear, NULL, &sp, &s, &info, err,
                                                   sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    assert_int_equal(info.segmented, 1);
    assert_int_equal(info.n_segments, 4);
    assert_int_equal(s.rec.n_channels, 0);
    assert_int_equal(s.an.result.verdict, w.an.result.verdict);
    assert_int_equal(s.an.result.n_events, w.an.result.n_events);
    assert_int_equal(s.an.result.n_windows, w.an.result.n_windows);
    const ident_landing *a = &w.landing, *b = &s.landing;
    assert_true(isfinite(a->t_touchdown_s));
    assert_near(b->t_touchdown_s, a->t_touchdown_s, 1e-9);
    assert_string_equal(b->touchdown_by, a->touchdown_by);
    assert_int_equal(b->on_ground_at_start, a->on_ground_at_start);
    assert_int_equal(b->n_contacts, a->n_contacts);
    for (size_t k = 0; k < a->n_contacts; k++) {
        assert_true(isnan(a->t_contact_s[k]) == isnan(b->t_contact_s[k]));
        if (isfinite(a->t_contact_s[k]))
            assert_near(b->t_contact_s[k], a->t_contact_s[k], 1e-9);
        assert_true(isnan(a->t_liftoff_s[k]) == isnan(b->t_liftoff_s[k]));
    }
    assert_int_equal(b->n_wheels, a->n_wheels);
    for (size_t k = 0; k < a->n_wheels; k++)
        assert_near(b->t_spinup_s[k], a->t_spinup_s[k], 1e-9);
    json_t *sum = ident_investigation_summary_json(&s);
    assert_non_null(sum);
    assert_int_equal(ident_segment_settings_json(sum, &info), 0);
    json_t *sg = json_object_get(json_object_get(sum, "settings"), "segments");
    assert_true(json_is_true(json_object_get(sg, "segmented")));
    assert_int_equal(json_integer_value(json_object_get(sg, "n_segments")), 4);
    json_decref(sum);
    ident_investigation_release(&w);
    ident_investigation_release(&s);
    test_support_rmtree(dir);
}

/* pad = ln(1e12) / (2 pi f_hp sin(pi / 2N)) + unreliable_s + window_cycles /
 * band_lo at the defaults: 4.60 + 0.1 + 0.8 s */
static void pad_formula(void **state)
{
    (void)state;
    ident_analysis_params p;
    ident_analysis_params_init(&p);
    double fs = 2048.0;
    double decay = log(1e12) / (2 * M_PI * 2.5 * sin(M_PI / 8));
    assert_near(ident_segment_pad_s(&p, fs), decay + 0.1 + 4.0 / 5.0, 1.0 / fs);
    p.chr.window_s = 2.0;
    assert_near(ident_segment_pad_s(&p, fs), decay + 0.1 + 2.0, 1.0 / fs);
    p.motion.highpass_hz = 1.25; /* half the corner: twice the decay */
    assert_near(ident_segment_pad_s(&p, fs), 2 * decay + 0.1 + 2.0, 1.0 / fs);
}

int test_identify_segmented(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pad_formula),
        cmocka_unit_test(automatic_and_bad_lengths),
        cmocka_unit_test(event_inside_a_core),
        cmocka_unit_test(event_straddles_a_boundary),
        cmocka_unit_test(segments_without_samples),
        cmocka_unit_test(barely_longer_than_a_segment),
        cmocka_unit_test(investigation_in_segments),
    };
    return cmocka_run_group_tests_name("identify: segmented analysis", tests, NULL, NULL);
}
