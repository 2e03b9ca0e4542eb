/* Tests of the time bases made by ingest_read (timebase.c, csv_time.c):
 * rates fitted by least squares from rounded times, gaps filled with NaN
 * rows, clock jumps, jitter, a [recording] rate against a time column,
 * time units from names and values, times written as text (ISO 8601, time
 * of day with a date column, IRIG day of year) and their wall-clock origin.
 * The files are written here with known rates, so the oracle is exact. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/csv_internal.h"
#include "ingest/ingest.h"
#include "tests/support/test_support.h"

/* |got - want| <= tol */
#define assert_near(got, want, tol) assert_true(fabs((got) - (want)) <= (tol))

static char *dir;
static char path[512];
static char err[SHIMMY_ERRLEN];

static int setup(void **state)
{
    (void)state;
    dir = test_support_tmpdir();
    return dir == NULL;
}

static int teardown(void **state)
{
    (void)state;
    test_support_rmtree(dir);
    dir = NULL;
    return 0;
}

/* A growing text buffer for the files. */
typedef struct text {
    char *s;
    size_t n, cap;
} text;

static void add(text *t, const char *fmt, ...) SHIMMY_PRINTF(2, 3);
static void add(text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(t->s + t->n, t->cap - t->n, fmt, ap);
        va_end(ap);
        assert_true(k >= 0);
        if ((size_t)k < t->cap - t->n) {
            t->n += (size_t)k;
            return;
        }
        t->cap = t->cap * 2 + (size_t)k + 64;
        t->s = realloc(t->s, t->cap);
        assert_non_null(t->s);
    }
}

static const char *put(const char *name, text *t)
{
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(t->s, 1, t->n, fp), t->n);
    assert_int_equal(fclose(fp), 0);
    free(t->s);
    memset(t, 0, sizeof *t);
    return path;
}

static void read_ok(const char *file, const ingest_read_options *opt, ingest_recording *rec)
{
    ingest_recording_init(rec);
    shimmy_status st = ingest_read(file, opt, rec, err, sizeof err);
    if (st != SHIMMY_OK) {
        print_error("%s\n", err);
        fail();
    }
}

static void read_fails_with(const char *file, const ingest_read_options *opt,
                            const char *part)
{
    ingest_recording rec;
    ingest_recording_init(&rec);
    shimmy_status st = ingest_read(file, opt, &rec, err, sizeof err);
    assert_int_not_equal(st, SHIMMY_OK);
    if (strstr(err, part) == NULL) {
        print_error("message '%s'\nlacks '%s'\n", err, part);
        fail();
    }
}

static int has_note(const ingest_recording *rec, const char *part)
{
    for (size_t i = 0; i < rec->n_notes; i++)
        if (strstr(rec->notes[i], part) != NULL)
            return 1;
    return 0;
}

/* n rows "time,a" at rate fs from t0, time printed with fmt. */
static const char *rows(const char *name, const char *header, const char *fmt, double fs,
                        double t0, size_t n)
{
    text t = {0};
    add(&t, "%s,a\n", header);
    for (size_t i = 0; i < n; i++) {
        add(&t, fmt, t0 + (double)i / fs);
        add(&t, ",%zu\n", i % 10);
    }
    return put(name, &t);
}

static void rounded_times_give_the_rate(void **state)
{
    (void)state;
    /* 1/1024 s printed with 4 decimals: intervals 0.0009 and 0.0010 s; the
     * median interval said 1000 Hz */
    ingest_recording rec;
    read_ok(rows("r4.csv", "time", "%.4f", 1024.0, 10.0, 15361), NULL, &rec);
    const ingest_timebase *tb = &rec.timebases[0];
    assert_null(tb->t_s);
    assert_true(tb->fitted);
    assert_true(tb->rate_hz == 1024.0);
    assert_true(tb->t0_s == 10.0);
    assert_true(tb->resolution_s == 1e-4);
    assert_true(tb->residual_s <= 0.5e-4 * 1.01);
    assert_int_equal(tb->n_gaps, 0);
    ingest_recording_release(&rec);
    /* %.9g of a time of day: 9 significant digits, 37351.1235 */
    read_ok(rows("tod.csv", "time", "%.9g", 2048.0, 37351.123456, 30000), NULL, &rec);
    tb = &rec.timebases[0];
    assert_null(tb->t_s);
    assert_true(tb->rate_hz == 2048.0);
    assert_close(tb->resolution_s, 1e-4, 1e-9, 0);
    assert_near(tb->t0_s, 37351.123456, 2e-6); /* not the printed 37351.1235 */
    ingest_recording_release(&rec);
    /* %.6f at 1000 Hz over 14 s and more: no drift refused */
    read_ok(rows("r6.csv", "time", "%.6f", 1000.0, 0.0, 20000), NULL, &rec);
    assert_true(rec.timebases[0].rate_hz == 1000.0 && rec.timebases[0].t_s == NULL);
    ingest_recording_release(&rec);
    /* a rate that is not an integer stays as fitted */
    read_ok(rows("r7.csv", "time", "%.7f", 1234.5678, 0.0, 20000), NULL, &rec);
    assert_close(rec.timebases[0].rate_hz, 1234.5678, 1e-9, 0);
    ingest_recording_release(&rec);
}

static void gaps_become_nan_rows(void **state)
{
    (void)state;
    text t = {0};
    add(&t, "time [s],a\n");
    for (size_t i = 0; i < 2000; i++)
        if (i < 300 || i >= 600) /* 0.3 s of rows missing */
            add(&t, "%.6f,%zu\n", (double)i / 1000.0, i);
    ingest_recording rec;
    read_ok(put("gap.csv", &t), NULL, &rec);
    const ingest_timebase *tb = &rec.timebases[0];
    assert_null(tb->t_s);
    assert_int_equal(tb->n, 2000);
    assert_true(tb->rate_hz == 1000.0 && tb->t0_s == 0.0);
    assert_int_equal(tb->n_gaps, 1);
    assert_int_equal(tb->n_inserted, 300);
    assert_close(tb->first_gap_s, 0.299, 1e-12, 0);
    assert_close(tb->largest_gap_s, 0.301, 1e-9, 0);
    const ingest_channel *a = ingest_find_channel(&rec, "a");
    assert_non_null(a);
    for (size_t i = 0; i < 2000; i++)
        if (i >= 300 && i < 600)
            assert_true(isnan(a->samples[i]));
        else
            assert_true(a->samples[i] == (double)i); /* every sample at its own time */
    assert_int_equal(a->nan_count, 300);
    assert_true(has_note(&rec, "1 gap (first after 0.299 s, largest 0.301 s): 300 missing "
                               "rows inserted as NaN"));
    ingest_time_result r;
    assert_int_equal(ingest_check_timebase(tb, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_gaps, 1);
    ingest_recording_release(&rec);

    /* a clock jump of 300.4 intervals: placed at the nearest sample, noted */
    for (size_t i = 0; i < 2000; i++)
        add(&t, "%s%.6f,%zu\n", i == 0 ? "t,a\n" : "",
            (double)i / 1000.0 + (i >= 1000 ? 0.3004 : 0.0), i);
    read_ok(put("jump.csv", &t), NULL, &rec);
    tb = &rec.timebases[0];
    assert_int_equal(tb->n, 2300);
    assert_int_equal(tb->n_inserted, 300);
    assert_true(has_note(&rec, "(a clock jump): placed at the nearest sample"));
    ingest_recording_release(&rec);
}

static void jitter_is_judged_against_the_resolution(void **state)
{
    (void)state;
    /* 0.3 % of an interval: accepted as uniform, with a note */
    text t = {0};
    add(&t, "time,a\n");
    unsigned s = 12345;
    for (size_t i = 0; i < 5000; i++) {
        s = s * 1103515245u + 12345u;
        double j = ((double)(s >> 8) / 16777216.0 - 0.5) * 0.006;
        add(&t, "%.9f,1\n", ((double)i + j) / 1000.0);
    }
    ingest_recording rec;
    read_ok(put("j3.csv", &t), NULL, &rec);
    assert_null(rec.timebases[0].t_s);
    assert_false(rec.timebases[0].jittered);
    assert_true(has_note(&rec, "within 1 % of an interval: taken as uniform"));
    ingest_recording_release(&rec);
    /* 5 %: kept explicit, marked, noted with the jitter and resolution */
    for (size_t i = 0; i < 5000; i++) {
        s = s * 1103515245u + 12345u;
        double j = ((double)(s >> 8) / 16777216.0 - 0.5) * 0.1;
        add(&t, "%s%.9f,1\n", i == 0 ? "time,a\n" : "", ((double)i + j) / 1000.0);
    }
    read_ok(put("j50.csv", &t), NULL, &rec);
    const ingest_timebase *tb = &rec.timebases[0];
    assert_non_null(tb->t_s);
    assert_true(tb->jittered);
    assert_close(tb->rate_hz, 1000.0, 1e-4, 0);
    assert_true(tb->residual_s > 0.04e-3 && tb->residual_s < 0.051e-3);
    assert_true(has_note(&rec, "beyond the printed resolution 1e-09 s: not uniform"));
    ingest_recording_release(&rec);
}

static void given_rate_against_the_time_column(void **state)
{
    (void)state;
    const char *f = rows("r1024.csv", "time", "%.6f", 1024.0, 10.0, 15361);
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.rate_hz = 1000.0;
    read_fails_with(f, &opt,
                    "[recording] rate = 1000 Hz, but the time column 'time' gives 1024 Hz "
                    "(over 15 s the two differ by 360 samples): remove `rate`");
    opt.rate_hz = 1024.0;
    ingest_recording rec;
    read_ok(f, &opt, &rec);
    assert_string_equal(rec.timebases[0].source, "time");
    assert_true(rec.timebases[0].t0_s == 10.0);
    assert_true(has_note(&rec, "[recording] rate 1024 Hz agrees with the time column 'time'"));
    assert_null(ingest_find_channel(&rec, "time"));
    ingest_recording_release(&rec);
    /* no time column: the rate makes the base */
    text t = {0};
    add(&t, "a,b\n1,2\n3,4\n5,6\n");
    opt.start_s = 2.0;
    read_ok(put("idx.csv", &t), &opt, &rec);
    assert_string_equal(rec.timebases[0].source, "rate");
    assert_true(rec.timebases[0].rate_hz == 1024.0 && rec.timebases[0].t0_s == 2.0);
    assert_false(has_note(&rec, "no time column"));
    ingest_recording_release(&rec);
}

static void time_units_from_names_and_values(void **state)
{
    (void)state;
    ingest_recording rec;
    /* integer ms at 1024 Hz (values repeat): 1 ms resolution */
    read_ok(rows("ms.csv", "time [ms]", "%.0f", 1.024, 0.0, 5000), NULL, &rec);
    assert_true(rec.timebases[0].rate_hz == 1024.0 && rec.timebases[0].t_s == NULL);
    assert_close(rec.timebases[0].resolution_s, 1e-3, 1e-12, 0);
    ingest_recording_release(&rec);
    read_ok(rows("tus.csv", "t_us", "%.0f", 2.048e-3, 0.0, 5000), NULL, &rec);
    assert_true(rec.timebases[0].rate_hz == 2048.0);
    ingest_recording_release(&rec);
    /* no unit: ms read as seconds would be 1 Hz */
    read_fails_with(rows("msnu.csv", "Time", "%.3f", 1.024, 0.0, 3000), NULL,
                    "time column 'Time' has no unit, and as seconds its values imply 1.024 Hz "
                    "(interval 0.976562), not a vibration recording's rate (10 Hz to 1 MHz): "
                    "the times are probably in ms");
    /* PX4 ulog2csv: microseconds since boot, no unit */
    read_fails_with(rows("px4.csv", "timestamp", "%.0f", 250e-6, 123456789.0, 1000), NULL,
                    "its values imply 0.00025 Hz (interval 4000), not a vibration recording's "
                    "rate (10 Hz to 1 MHz): the times are probably in us; write the unit in "
                    "the header ('timestamp [unit]')");
    /* Unix times without a unit: s (float), ms and us (integers) */
    read_ok(rows("es.csv", "time", "%.6f", 1024.0, 1773483751.123456, 5000), NULL, &rec);
    assert_int_equal(rec.timebases[0].origin, INGEST_ORIGIN_UNIX);
    assert_true(rec.timebases[0].origin_s == 1773483751.0);
    assert_true(rec.timebases[0].rate_hz == 1024.0 && rec.timebases[0].t_s == NULL);
    assert_near(rec.timebases[0].t0_s, 0.123456, 1e-6);
    char clock[64];
    ingest_timebase_clock(&rec.timebases[0], rec.timebases[0].t0_s, clock, sizeof clock);
    assert_string_equal(clock, "2026-03-14T10:22:31.123Z");
    ingest_recording_release(&rec);
    read_ok(rows("ems.csv", "timestamp", "%.0f", 1.0, 1773483751123.0, 5000), NULL, &rec);
    assert_int_equal(rec.timebases[0].origin, INGEST_ORIGIN_UNIX);
    assert_true(rec.timebases[0].rate_hz == 1000.0);
    assert_true(has_note(&rec, "taken as Unix time in ms"));
    ingest_recording_release(&rec);
    read_ok(rows("eus.csv", "timestamp", "%.0f", 1.024e-3, 1773483751123456.0, 5000), NULL,
            &rec);
    assert_true(rec.timebases[0].rate_hz == 1024.0);
    assert_true(rec.timebases[0].origin_s == 1773483751.0);
    ingest_recording_release(&rec);
}

static void times_written_as_text(void **state)
{
    (void)state;
    ingest_recording rec;
    text t = {0};
    /* ISO 8601 with a zone offset: 11:22:31+01:00 is 10:22:31Z */
    add(&t, "Time,a\n");
    for (size_t i = 0; i < 3000; i++) {
        double s = 31.123456 + (double)i / 1024.0;
        add(&t, "2026-03-14T11:22:%09.6f+01:00,%zu\n", s, i);
    }
    read_ok(put("iso.csv", &t), NULL, &rec);
    const ingest_timebase *tb = &rec.timebases[0];
    assert_int_equal(tb->origin, INGEST_ORIGIN_UNIX);
    assert_true(tb->origin_s == 1773483751.0);
    assert_true(tb->rate_hz == 1024.0 && tb->t_s == NULL);
    assert_near(tb->t0_s, 0.123456, 1e-6);
    assert_true(tb->resolution_s == 1e-6);
    assert_true(has_note(&rec, "holds ISO 8601 date and time text"));
    ingest_recording_release(&rec);
    /* a date column and a time-of-day column */
    add(&t, "Date,Time,a\n");
    for (size_t i = 0; i < 3000; i++)
        add(&t, "14.03.2026,10:22:%09.6f,%zu\n", 31.123456 + (double)i / 1000.0, i);
    read_ok(put("dt.csv", &t), NULL, &rec);
    tb = &rec.timebases[0];
    assert_int_equal(tb->origin, INGEST_ORIGIN_UNIX);
    assert_true(tb->origin_s == 1773483751.0 && tb->rate_hz == 1000.0);
    assert_null(ingest_find_channel(&rec, "Date"));
    assert_true(has_note(&rec, "with the dates of column 'Date'"));
    ingest_recording_release(&rec);
    /* IRIG day of year, millisecond resolution at 1024 Hz */
    add(&t, "Time,a\n");
    for (size_t i = 0; i < 3000; i++) {
        double s = 33.516 + (double)i / 1024.0;
        add(&t, "075:10:22:%06.3f,%zu\n", floor(s * 1000.0 + 0.5) / 1000.0, i);
    }
    read_ok(put("irig.csv", &t), NULL, &rec);
    tb = &rec.timebases[0];
    assert_int_equal(tb->origin, INGEST_ORIGIN_DAY_OF_YEAR);
    assert_true(tb->rate_hz == 1024.0);
    char clock[64];
    ingest_timebase_clock(tb, tb->t0_s, clock, sizeof clock);
    assert_string_equal(clock, "075:10:22:33.516");
    ingest_recording_release(&rec);
    /* a time of day passing midnight */
    add(&t, "time,a\n");
    for (size_t i = 0; i < 2000; i++) {
        double s = 86399.0 + (double)i / 1000.0;
        if (s >= 86400.0)
            s -= 86400.0;
        add(&t, "%02d:%02d:%06.3f,1\n", (int)(s / 3600), (int)fmod(s / 60, 60), fmod(s, 60));
    }
    read_ok(put("mid.csv", &t), NULL, &rec);
    assert_true(rec.timebases[0].rate_hz == 1000.0 && rec.timebases[0].t_s == NULL);
    assert_true(has_note(&rec, "passes midnight 1 time"));
    ingest_recording_release(&rec);
    /* text that is not a time in a time column named in the options */
    add(&t, "time,a\n10:00:00.0,1\n10:00:00.1,2\nlater,3\n");
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.time_name = "time";
    read_fails_with(put("bad.csv", &t), &opt,
                    ":4: time column 1 ('time'): 'later' is not a time of the form of the "
                    "first cell");
}

static void clock_texts(void **state)
{
    (void)state;
    long long w;
    double f;
    int d;
    assert_int_equal(ingest_csv_parse_clock("2026-03-14T10:22:31.123456Z", 27, &w, &f, &d),
                     INGEST_CSV_CLOCK_ISO);
    assert_true(w == 1773483751 && f == 0.123456 && d == 6);
    assert_int_equal(ingest_csv_parse_clock("2026-03-14 10:22:31-05:30", 25, &w, &f, &d),
                     INGEST_CSV_CLOCK_ISO);
    assert_true(w == 1773483751 + 5 * 3600 + 1800 && d == 0);
    assert_int_equal(ingest_csv_parse_clock("075:10:22:33.516", 16, &w, &f, &d),
                     INGEST_CSV_CLOCK_DAY_OF_YEAR);
    assert_true(w == 74 * 86400 + 10 * 3600 + 22 * 60 + 33 && f == 0.516);
    assert_int_equal(ingest_csv_parse_clock("10:22:31,5", 10, &w, &f, &d),
                     INGEST_CSV_CLOCK_TIME_OF_DAY);
    assert_true(w == 37351 && f == 0.5);
    assert_int_equal(ingest_csv_parse_clock("2026/03/14", 10, &w, &f, &d),
                     INGEST_CSV_CLOCK_DATE);
    assert_true(w == 1773446400);
    assert_int_equal(ingest_csv_parse_clock("2026-13-14T10:22:31", 19, &w, &f, &d),
                     INGEST_CSV_CLOCK_NONE);
    assert_int_equal(ingest_csv_parse_clock("10:61:00", 8, &w, &f, &d), INGEST_CSV_CLOCK_NONE);
    assert_int_equal(ingest_csv_parse_clock("1.5", 3, &w, &f, &d), INGEST_CSV_CLOCK_NONE);
    ingest_timebase tb;
    memset(&tb, 0, sizeof tb);
    char c[64];
    ingest_timebase_clock(&tb, 1.0, c, sizeof c);
    assert_string_equal(c, ""); /* relative times have no clock */
    tb.origin = INGEST_ORIGIN_TIME_OF_DAY;
    tb.origin_s = 86399.0;
    ingest_timebase_clock(&tb, 1.9996, c, sizeof c);
    assert_string_equal(c, "00:00:01.000");
}

int test_ingest_timebase(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rounded_times_give_the_rate),
        cmocka_unit_test(gaps_become_nan_rows),
        cmocka_unit_test(jitter_is_judged_against_the_resolution),
        cmocka_unit_test(given_rate_against_the_time_column),
        cmocka_unit_test(time_units_from_names_and_values),
        cmocka_unit_test(times_written_as_text),
        cmocka_unit_test(clock_texts),
    };
    return cmocka_run_group_tests_name("ingest/timebase", tests, setup, teardown);
}
