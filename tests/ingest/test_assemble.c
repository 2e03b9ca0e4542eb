/* Tests of a recording assembled from several files (assemble.c,
 * ingest_read_recording): parts concatenated in time with the gap between
 * them as NaN rows, a channel from a slower file put on the recording's grid
 * by linear interpolation, marker events moved with their part, and the
 * refusals. The files are written here from closed forms, so the oracle is
 * exact: a linear ramp is reproduced exactly by linear interpolation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "tests/support/test_support.h"

static char *dir;

static int setup(void **state)
{
    (void)state;
    dir = test_support_tmpdir();
    return dir == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    test_support_rmtree(dir); /* frees dir */
    return 0;
}

static const char *path_of(const char *name)
{
    static char buf[4][600];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

/* rows i0..i1-1 of t = t0 + i / rate, x = sin(i), y = i; a marker "TD" at
 * row mark (or none) */
static void write_part(const char *name, double t0, double rate, int i0, int i1, int mark)
{
    FILE *fp = fopen(path_of(name), "w");
    assert_non_null(fp);
    fprintf(fp, "time [s],X [g],Y [m]%s\n", mark >= 0 ? ",Marker" : "");
    for (int i = i0; i < i1; i++) {
        fprintf(fp, "%.9f,%.17g,%d", t0 + i / rate, sin((double)i), i);
        if (mark >= 0)
            fprintf(fp, ",%s", i == mark ? "TD" : "0");
        fprintf(fp, "\n");
    }
    assert_int_equal(fclose(fp), 0);
}

static void write_gear(const char *name, const char *text)
{
    FILE *fp = fopen(path_of(name), "w");
    assert_non_null(fp);
    fputs(text, fp);
    assert_int_equal(fclose(fp), 0);
}

static shimmy_status load(const char *rec, const char *gear_name, ingest_gear *g,
                          ingest_recording *r, char *err, size_t errlen)
{
    ingest_gear_init(g);
    ingest_recording_init(r);
    shimmy_status st = ingest_gear_read(path_of(gear_name), g, err, errlen);
    if (st == SHIMMY_OK)
        st = ingest_read_recording(path_of(rec), g, r, err, errlen);
    return st;
}

static void parts_with_a_gap(void **state)
{
    (void)state;
    /* 100 Hz; rows 0-99, then 130-199 (30 rows missing); a marker in part 2 */
    write_part("a.csv", 5.0, 100.0, 0, 100, -1);
    write_part("b.csv", 5.0, 100.0, 130, 200, 150);
    write_gear("g.gear", "[recording]\ntime = time\nfiles = a.csv b.csv\n[channel Y]\n"
                         "role = ground_speed\n");
    ingest_gear g;
    ingest_recording r;
    char err[SHIMMY_ERRLEN] = "";
    shimmy_status st = load("b.csv", "g.gear", &g, &r, err, sizeof err);
    if (st != SHIMMY_OK)
        fail_msg("%s", err);
    assert_int_equal(r.n_timebases, 1);
    const ingest_timebase *tb = &r.timebases[0];
    assert_int_equal(tb->n, 200);
    assert_true(fabs(tb->rate_hz - 100.0) < 1e-9 && fabs(tb->t0_s - 5.0) < 1e-9);
    assert_int_equal(tb->n_gaps, 1);
    assert_int_equal(tb->n_inserted, 30);
    const ingest_channel *y = ingest_find_channel(&r, "Y");
    assert_non_null(y);
    assert_int_equal(y->nan_count, 30);
    for (int i = 0; i < 200; i++) {
        if (i >= 100 && i < 130)
            assert_true(isnan(y->samples[i]));
        else
            assert_true(y->samples[i] == (double)i); /* row i at t0 + i / rate */
    }
    assert_int_equal(r.n_parts, 2);
    assert_int_equal(r.parts[1].rows_before, 30);
    assert_true(fabs(r.parts[1].t_first_s - 6.3) < 1e-9);
    /* the marker of part 2 on the joined axis */
    assert_int_equal(r.n_events, 1);
    assert_string_equal(r.events[0].label, "TD");
    assert_true(fabs(r.events[0].t_s - 6.5) < 1e-9);
    ingest_recording_release(&r);
    ingest_gear_release(&g);
}

static void slow_channel_is_interpolated(void **state)
{
    (void)state;
    /* main 100 Hz from 5 s, 200 rows; slow file 10 Hz from 4.5 s to 6.5 s:
     * its Y column is i (a ramp in time: Y = 10 (t - 4.5)) */
    write_part("main.csv", 5.0, 100.0, 0, 200, -1);
    FILE *fp = fopen(path_of("slow.csv"), "w");
    assert_non_null(fp);
    fprintf(fp, "time [s],S [m/s]\n");
    for (int i = 0; i <= 20; i++)
        fprintf(fp, "%.6f,%d\n", 4.5 + i / 10.0, i);
    assert_int_equal(fclose(fp), 0);
    write_gear("s.gear", "[recording]\ntime = time\n[channel S]\nrole = ground_speed\n"
                         "file = slow.csv\n");
    ingest_gear g;
    ingest_recording r;
    char err[SHIMMY_ERRLEN] = "";
    shimmy_status st = load("main.csv", "s.gear", &g, &r, err, sizeof err);
    if (st != SHIMMY_OK)
        fail_msg("%s", err);
    const ingest_channel *s = ingest_find_channel(&r, "S");
    assert_non_null(s);
    assert_int_equal(s->timebase, ingest_find_channel(&r, "X")->timebase);
    assert_string_equal(s->unit_file, "m/s");
    size_t nan = 0;
    for (int i = 0; i < 200; i++) {
        double t = 5.0 + i / 100.0, want = 10.0 * (t - 4.5);
        if (t > 6.5 + 1e-9) {
            assert_true(isnan(s->samples[i]));
            nan++;
        } else if (fabs(s->samples[i] - want) > 1e-9)
            fail_msg("sample %d (t %.2f s): %.12g, want %.12g", i, t, s->samples[i], want);
    }
    assert_int_equal(nan, 200 - 151); /* 6.51 .. 6.99 s are outside its range */
    assert_int_equal(r.n_parts, 2);
    assert_string_equal(r.parts[1].channels, "S");
    ingest_recording_release(&r);
    ingest_gear_release(&g);
}

static void refusals_name_file_and_difference(void **state)
{
    (void)state;
    static const struct {
        const char *gear, *rec, *message;
    } cases[] = {
        /* overlap: b2 starts at row 90 of a2's 100 */
        {"[recording]\ntime = time\nfiles = a2.csv b2.csv\n", "a2.csv",
         "the parts overlap by 10 samples"},
        {"[recording]\ntime = time\nfiles = b3.csv a2.csv\n", "a2.csv",
         "list the parts in time order"},
        {"[recording]\ntime = time\nfiles = a2.csv r3.csv\n", "a2.csv",
         "r3.csv: sample rate 200 Hz differs from"},
        {"[recording]\ntime = time\nfiles = a2.csv m3.csv\n", "a2.csv", "no channel 'Y'"},
        {"[recording]\ntime = time\nfiles = a2.csv b3.csv\n", "main.csv",
         "is not one of them"},
        {"[recording]\ntime = time\n[channel S]\nrole = ground_speed\nfile = late.csv\n",
         "a2.csv", "the time ranges do not overlap"},
        {"[recording]\ntime = time\n[channel S]\nrole = ground_speed\nfile = fast.csv\n",
         "a2.csv", "faster than the recording's 100 Hz"},
        {"[recording]\ntime = time\n[channel Z]\nrole = ground_speed\nfile = late.csv\n",
         "a2.csv", "[channel Z] file = late.csv: it has no channel 'Z'"},
    };
    write_part("a2.csv", 0.0, 100.0, 0, 100, -1);
    write_part("b2.csv", 0.0, 100.0, 90, 150, -1);
    write_part("b3.csv", 0.0, 100.0, 100, 150, -1);
    write_part("r3.csv", 0.0, 200.0, 200, 300, -1);
    write_part("main.csv", 0.0, 100.0, 0, 10, -1);
    FILE *fp = fopen(path_of("m3.csv"), "w");
    assert_non_null(fp);
    fprintf(fp, "time [s],X [g]\n");
    for (int i = 100; i < 150; i++)
        fprintf(fp, "%.9f,%g\n", i / 100.0, 0.5);
    assert_int_equal(fclose(fp), 0);
    fp = fopen(path_of("late.csv"), "w");
    assert_non_null(fp);
    fprintf(fp, "time [s],S [m/s]\n");
    for (int i = 0; i < 10; i++)
        fprintf(fp, "%.3f,%d\n", 100.0 + i, i);
    assert_int_equal(fclose(fp), 0);
    fp = fopen(path_of("fast.csv"), "w");
    assert_non_null(fp);
    fprintf(fp, "time [s],S [m/s]\n");
    for (int i = 0; i < 400; i++)
        fprintf(fp, "%.6f,%d\n", i / 400.0, i);
    assert_int_equal(fclose(fp), 0);
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        write_gear("bad.gear", cases[k].gear);
        ingest_gear g;
        ingest_recording r;
        char err[SHIMMY_ERRLEN] = "";
        shimmy_status st = load(cases[k].rec, "bad.gear", &g, &r, err, sizeof err);
        if (st == SHIMMY_OK || strstr(err, cases[k].message) == NULL)
            fail_msg("case %zu: status %d, '%s', expected '%s'", k, (int)st, err,
                     cases[k].message);
        assert_int_equal(r.n_channels, 0); /* released on failure */
        ingest_gear_release(&g);
    }
}

int test_ingest_assemble(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(parts_with_a_gap),
        cmocka_unit_test(slow_channel_is_interpolated),
        cmocka_unit_test(refusals_name_file_and_difference),
    };
    return cmocka_run_group_tests_name("ingest/assemble", tests, setup, teardown);
}
