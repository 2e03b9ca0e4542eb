/*
 * The cost measures of the characteristics stage change no result:
 *  - the spectral gate (identify/characteristics.h, step 1a): with the gate
 *    on, the events (every field, bit for bit), the verdicts and their
 *    rules, and every window that was fitted are those of fitting every
 *    window (gate_factor = 0); a gated window is one that, fitted, is not
 *    present; and the measured bound A_psi / (sqrt(2) sigma_psi) of every
 *    fitted window stays below half the gate factor (the margin NOTES.md
 *    states);
 *  - the fit threads: 1 and 3 threads give the same windows and events bit
 *    for bit.
 * Over every synthetic scenario (the whole pipeline from the recording:
 * motion, then characteristics) and the committed flight228 recording.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/survey.h"
#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

typedef struct gate_stats {
    size_t windows, gated, fitted;
    double max_ratio; /* A_psi / (sqrt(2) sigma_psi) over fitted windows */
} gate_stats;

static void run(const ingest_recording *rec, const ingest_gear *gear, double gate,
                size_t threads, ident_analysis *a)
{
    ident_analysis_params p;
    ident_analysis_params_init(&p);
    p.checks = 0;
    p.chr.gate_factor = gate;
    p.chr.threads = threads;
    char err[SHIMMY_ERRLEN];
    ident_analysis_init(a);
    shimmy_status st = ident_analysis_run(rec, gear, &p, a, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

/* full: the gate off; g: the gate on. */
static void same_results(const char *name, const ident_char_result *full,
                         const ident_char_result *g, const ident_char_params *p,
                         gate_stats *gs)
{
    assert_int_equal(g->verdict, full->verdict);
    assert_int_equal(g->rule, full->rule);
    assert_int_equal(g->n_events, full->n_events);
    assert_int_equal(g->n_windows, full->n_windows);
    assert_int_equal(g->n_usable, full->n_usable);
    assert_int_equal(g->n_present, full->n_present);
    assert_int_equal(full->n_gated, 0);
    assert_true(isnan(full->gate_rms_psi_rad));
    if (g->n_events > 0) {
        assert_memory_equal(g->events, full->events, g->n_events * sizeof *g->events);
        assert_int_equal(g->n_reasons, full->n_reasons);
        assert_memory_equal(g->reasons, full->reasons, sizeof g->reasons);
    }
    size_t gated = 0;
    for (size_t k = 0; k < g->n_windows; k++) {
        const ident_char_window *wg = &g->windows[k], *wf = &full->windows[k];
        assert_int_equal(wf->gated, 0);
        if (wf->fit_ok && wf->rms_psi_rad > 0) {
            double ratio = wf->amp_psi_rad / (M_SQRT2 * wf->rms_psi_rad);
            gs->max_ratio = fmax(gs->max_ratio, ratio);
            gs->fitted++;
        }
        if (!wg->gated) {
            if (memcmp(wg, wf, sizeof *wg) != 0)
                print_error("%s: window %zu differs with the gate\n", name, k);
            assert_memory_equal(wg, wf, sizeof *wg);
            continue;
        }
        gated++;
        /* gated: not fitted, and fitted it would not be present */
        assert_int_equal(wg->fit_ok, 0);
        assert_int_equal(wg->present, 0);
        assert_int_equal(wf->present, 0);
        assert_true(wf->rms_psi_rad < g->gate_rms_psi_rad);
        assert_true(!(wf->amp_psi_rad >= p->min_amp_psi_rad));
        assert_int_equal(wg->event, -1);
    }
    assert_int_equal(gated, g->n_gated);
    gs->windows += g->n_windows;
    gs->gated += gated;
}

static void same_threads(const ident_char_result *a, const ident_char_result *b)
{
    assert_int_equal(a->n_windows, b->n_windows);
    assert_int_equal(a->n_events, b->n_events);
    assert_int_equal(a->n_gated, b->n_gated);
    assert_memory_equal(a->windows, b->windows, a->n_windows * sizeof *a->windows);
    if (a->n_events > 0)
        assert_memory_equal(a->events, b->events, a->n_events * sizeof *a->events);
    assert_memory_equal(a->reasons, b->reasons, sizeof a->reasons);
    assert_int_equal(a->verdict, b->verdict);
}

static void check_recording(const char *name, const ingest_recording *rec,
                            const ingest_gear *gear, gate_stats *gs)
{
    ident_analysis full, g1, g3;
    run(rec, gear, 0.0, 1, &full);
    run(rec, gear, 4.0, 1, &g1);
    run(rec, gear, 4.0, 3, &g3);
    same_results(name, &full.result, &g1.result, &g1.params, gs);
    same_threads(&g1.result, &g3.result);
    if (getenv("SHIMMY_GATE_REPORT") != NULL)
        fprintf(stderr, "%-20s %5zu windows, %5zu gated, verdict %s\n", name,
                g1.result.n_windows, g1.result.n_gated,
                ident_verdict_name(g1.result.verdict));
    ident_analysis_release(&full);
    ident_analysis_release(&g1);
    ident_analysis_release(&g3);
}

static void gate_changes_no_result(void **state)
{
    (void)state;
    gate_stats gs;
    memset(&gs, 0, sizeof gs);
    const char *const *names = testdata_scenario_names();
    for (size_t i = 0; names[i] != NULL; i++) {
        mfx f;
        assert_int_equal(mfx_make(&f, names[i], 1, 1), 0);
        check_recording(names[i], &f.rec, &f.gear, &gs);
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
    check_recording("testdata/flight228", &rec, &gear, &gs);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    if (getenv("SHIMMY_GATE_REPORT") != NULL)
        fprintf(stderr, "%zu windows, %zu gated; max A_psi / (sqrt 2 rms_psi) %.3f over %zu "
                        "fitted\n",
                gs.windows, gs.gated, gs.max_ratio, gs.fitted);
    /* the gate skips most windows of these records (they are mostly quiet)
     * and the bound keeps a factor of 2 to the gate factor */
    assert_true(gs.gated > gs.windows / 4);
    assert_true(gs.max_ratio < 0.5 * 4.0);
}

int test_identify_char_gate(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gate_changes_no_result),
    };
    return cmocka_run_group_tests_name("identify/char_gate", tests, NULL, NULL);
}
