/*
 * Long segments integrated in pieces (identify/motion.h, piece_s): the
 * motion equals the whole-segment integration within 1e-10 of the largest
 * |y_c| and |psi| at every sample (the overlap lets the high-pass transient
 * of a cut decay to 1e-12), the validity bits are identical, and the
 * characteristics keep their events and verdict with f, eta, xi, growth
 * within 1e-9 relative (measured: 1.3e-12 and 3.6e-11). On the shimmy scenario stretched to 300 s at
 * 1024 Hz (the event at 29.4-34 s as in the identify benchmark, braking
 * ending at 55 s), with 120 s pieces (the default: 3 pieces) and 30 s
 * pieces (10; a cut at 30 s lies inside the event).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

static void long_record(mfx *f)
{
    memset(f, 0, sizeof *f);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(testdata_scenario_make("shimmy", 0, &f->scn, err, sizeof err), SHIMMY_OK);
    testdata_scenario *s = &f->scn;
    s->t_start_s = 0.0;
    s->t_end_s = 300.0;
    s->speed.v_td_mps = 70.0;
    s->speed.d1_mps2 = 0.9;
    s->speed.d2_mps2 = 0.0;
    s->speed.t_b_s = 55.0;
    s->speed.tau_b_s = 1.0;
    const double shift = 25.0;
    testdata_wave *y = &s->event.yaw;
    y->t_ref_s += shift;
    y->win.t_start_s += shift;
    y->win.t_in_s += shift;
    y->win.t_out_s += shift;
    y->win.t_end_s += shift;
    s->n_dropouts = 0;
    assert_int_equal(mfx_generate(f), 0);
}

static void analyse(const mfx *f, double piece_s, ident_analysis *a)
{
    ident_analysis_params p;
    ident_analysis_params_init(&p);
    p.checks = 0;
    p.motion.piece_s = piece_s;
    char err[SHIMMY_ERRLEN];
    ident_analysis_init(a);
    shimmy_status st = ident_analysis_run(&f->rec, &f->gear, &p, a, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
}

static double max_abs(const double *x, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]))
            m = fmax(m, fabs(x[i]));
    return m;
}

/* Largest |a - b| / max |b| over the samples finite in both (NaN in the
 * same places is asserted). */
static double rel_diff(const double *a, const double *b, size_t n)
{
    double m = max_abs(b, n), d = 0;
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(isfinite(a[i]), isfinite(b[i]));
        if (isfinite(a[i]))
            d = fmax(d, fabs(a[i] - b[i]));
    }
    return d / m;
}

static double rel(double a, double b)
{
    return a == b ? 0.0 : fabs(a - b) / fmax(fabs(a), fabs(b));
}

static void pieces_equal_whole(void **state)
{
    (void)state;
    mfx f;
    long_record(&f);
    ident_analysis whole;
    analyse(&f, 0.0, &whole);
    const double pieces[] = {120.0, 30.0};
    for (size_t k = 0; k < sizeof pieces / sizeof pieces[0]; k++) {
        ident_analysis a;
        analyse(&f, pieces[k], &a);
        const ident_motion *m = &a.motion, *w = &whole.motion;
        assert_int_equal(m->n, w->n);
        assert_memory_equal(m->valid, w->valid, m->n);
        double dy = rel_diff(m->y_c_m, w->y_c_m, m->n);
        double dp = rel_diff(m->psi_rad, w->psi_rad, m->n);
        const ident_char_result *r = &a.result, *rw = &whole.result;
        assert_int_equal(r->verdict, rw->verdict);
        assert_int_equal(r->n_events, rw->n_events);
        assert_true(r->n_events >= 1);
        double de = 0;
        for (size_t e = 0; e < r->n_events; e++) {
            const ident_char_event *x = &r->events[e], *y = &rw->events[e];
            assert_int_equal(x->first, y->first);
            assert_int_equal(x->last, y->last);
            assert_int_equal(x->verdict, y->verdict);
            de = fmax(de, rel(x->f_hz.median, y->f_hz.median));
            de = fmax(de, rel(x->eta_m.median, y->eta_m.median));
            de = fmax(de, rel(x->xi_deg.median, y->xi_deg.median));
            de = fmax(de, rel(x->growth_per_s, y->growth_per_s));
        }
        fprintf(stderr, "    pieces of %g s: y_c %.2e, psi %.2e of the largest |value|; "
                        "events f, eta, xi, growth within %.2e relative\n",
                pieces[k], dy, dp, de);
        assert_true(dy < 1e-10 && dp < 1e-10);
        assert_true(de < 1e-9);
        ident_analysis_release(&a);
    }
    ident_analysis_release(&whole);
    mfx_release(&f);
}

int test_identify_motion_pieces(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pieces_equal_whole),
    };
    return cmocka_run_group_tests_name("identify/motion_pieces", tests, NULL, NULL);
}
