/* Tests of ingest_read_csv on small files written here: every layout rule
 * of csv_reader.c, each bad-input message, the round trip through the CSV
 * writer (bit-identical doubles), and the multi-worker path with tiny blocks
 * and chunks so that block and chunk boundaries fall everywhere. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/csv_internal.h"
#include "ingest/ingest.h"
#include "tests/support/test_support.h"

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

/* Writes n bytes (n = 0: strlen) to dir/name; path holds its name. */
static const char *put(const char *name, const char *text, size_t n)
{
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    size_t len = n ? n : strlen(text);
    assert_int_equal(fwrite(text, 1, len, fp), len);
    assert_int_equal(fclose(fp), 0);
    return path;
}

static void read_ok(const char *file, const ingest_read_options *opt, ingest_recording *rec)
{
    ingest_recording_init(rec);
    shimmy_status st = ingest_read_csv(file, opt, rec, err, sizeof err);
    if (st != SHIMMY_OK) {
        print_error("%s\n", err);
        fail();
    }
}

/* Reading fails with exactly "<path><rest>". */
static void read_fails(const char *file, const ingest_read_options *opt, const char *rest)
{
    ingest_recording rec;
    ingest_recording_init(&rec);
    assert_int_not_equal(ingest_read_csv(file, opt, &rec, err, sizeof err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 0); /* left empty */
    assert_null(rec.notes);
    char want[SHIMMY_ERRLEN];
    snprintf(want, sizeof want, "%s%s", file, rest);
    assert_string_equal(err, want);
}

static int has_note(const ingest_recording *rec, const char *text)
{
    for (size_t i = 0; i < rec->n_notes; i++)
        if (strcmp(rec->notes[i], text) == 0)
            return 1;
    print_error("no note '%s'; notes:\n", text);
    for (size_t i = 0; i < rec->n_notes; i++)
        print_error("  %s\n", rec->notes[i]);
    return 0;
}

static const ingest_channel *channel(const ingest_recording *rec, const char *name)
{
    const ingest_channel *ch = ingest_find_channel(rec, name);
    if (ch == NULL) {
        print_error("no channel '%s'\n", name);
        fail();
    }
    return ch;
}

static void assert_samples(const ingest_channel *ch, const double *want, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (memcmp(&ch->samples[i], &want[i], sizeof(double)) != 0 &&
            !(isnan(ch->samples[i]) && isnan(want[i]))) {
            print_error("%s[%zu]: got %.17g, want %.17g\n", ch->name, i, ch->samples[i],
                        want[i]);
            fail();
        }
}

/* ------------------------------------------------------------ layouts -- */

static void header_units_and_time(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(put("a.csv", "Time [s],ACC_X [g],Speed (km/h),flag\n0,1.5,10,1\n0.5,-2.25,20,0\n"
                         "1.0,3e-3,30,1\n",
                0),
            NULL, &rec);
    assert_int_equal(rec.format, INGEST_FORMAT_CSV);
    assert_string_equal(rec.format_detail, "CSV, ',' delimiter, LF line ends");
    assert_int_equal(rec.n_timebases, 1);
    const ingest_timebase *tb = &rec.timebases[0];
    assert_string_equal(tb->source, "Time");
    assert_int_equal(tb->n, 3);
    assert_true(tb->rate_hz == 2.0);
    assert_true(tb->t0_s == 0.0);
    assert_non_null(tb->t_s);
    assert_true(tb->t_s[2] == 1.0);
    assert_int_equal(rec.n_channels, 3);
    const ingest_channel *a = channel(&rec, "ACC_X");
    assert_string_equal(a->unit_file, "g");
    assert_string_equal(channel(&rec, "Speed")->unit_file, "km/h");
    assert_string_equal(channel(&rec, "flag")->unit_file, "");
    const double want[] = {1.5, -2.25, 3e-3};
    assert_samples(a, want, 3);
    assert_int_equal(a->nan_count, 0);
    assert_string_equal(rec.source_path, path);
    ingest_recording_release(&rec);
}

static void units_row(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(put("u.csv", "time,ACC_Y,P,T [degC]\ns,[m/s^2],(bar),K\n0,1,2,3\n1,4,5,6\n", 0),
            NULL, &rec);
    assert_string_equal(rec.format_detail,
                        "CSV, ',' delimiter, LF line ends, units in the second row");
    assert_string_equal(channel(&rec, "ACC_Y")->unit_file, "m/s^2");
    assert_string_equal(channel(&rec, "P")->unit_file, "bar");
    assert_string_equal(channel(&rec, "T")->unit_file, "degC"); /* the header's unit wins */
    assert_int_equal(rec.timebases[0].n, 2);
    ingest_recording_release(&rec);
    read_ok(put("u1.csv", "t;w;x\ns;1/s;-\n0;1,5;2\n", 0), NULL, &rec);
    assert_string_equal(channel(&rec, "w")->unit_file, "1/s");
    assert_string_equal(channel(&rec, "x")->unit_file, "-");
    ingest_recording_release(&rec);
    /* a row with a number is data, even with text in it ... */
    read_ok(put("u2.csv", "t,a,b\n0,x,1\n1,y,2\n", 0), NULL, &rec);
    assert_int_equal(rec.timebases[0].n, 2);
    assert_true(has_note(&rec, "column 2 ('a') is text ('x', line 2): skipped"));
    ingest_recording_release(&rec);
    /* ... and so is a row of missing values */
    read_ok(put("u3.csv", "t,a\n0,NA\n1,2\n", 0), NULL, &rec);
    assert_int_equal(rec.timebases[0].n, 2);
    ingest_recording_release(&rec);
}

static void delimiters(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(put("semi.csv", "zeit;a [m];b\n0;1,5;\"2,25\"\n0,5;-0,125;3.5\n", 0), NULL, &rec);
    assert_string_equal(rec.format_detail, "CSV, ';' delimiter, LF line ends, decimal comma");
    const double a[] = {1.5, -0.125}, b[] = {2.25, 3.5};
    assert_samples(channel(&rec, "a"), a, 2);
    assert_samples(channel(&rec, "b"), b, 2);
    assert_string_equal(channel(&rec, "zeit")->unit_file, ""); /* no time column by name */
    ingest_recording_release(&rec);
    read_ok(put("tab.tsv", "t\tx\ty\n0\t1\t2\n1\t3\t4\n", 0), NULL, &rec);
    assert_string_equal(rec.format_detail, "CSV, tab delimiter, LF line ends");
    assert_int_equal(rec.n_channels, 2);
    ingest_recording_release(&rec);
    /* the header decides: ',' inside quotes is not counted */
    read_ok(put("q.csv", "\"t\";\"a,b\";\"c\"\n1;2;3\n", 0), NULL, &rec);
    assert_non_null(ingest_find_channel(&rec, "a,b"));
    ingest_recording_release(&rec);
}

static void line_ends_bom_comments_spaces(void **state)
{
    (void)state;
    ingest_recording rec;
    const double want[] = {1.0, 2.0, 3.0};
    /* CRLF, BOM, two comment lines, spaces after delimiters, trailing
     * delimiter in the header and in some rows, no final newline */
    read_ok(put("crlf.csv",
                "\xef\xbb\xbf# exported by a logger\r\n  # second comment\r\ntime, v ,\r\n"
                "0, 1\r\n1, 2,\r\n2 ,3",
                0),
            NULL, &rec);
    assert_string_equal(rec.format_detail,
                        "CSV, ',' delimiter, CRLF line ends, UTF-8 byte-order mark");
    assert_samples(channel(&rec, "v"), want, 3);
    assert_string_equal(rec.timebases[0].source, "time");
    assert_true(has_note(&rec, "2 comment or blank lines before the header skipped"));
    assert_true(has_note(&rec, "the header ends with a delimiter: its empty last field is "
                               "ignored"));
    ingest_recording_release(&rec);
    read_ok(put("cr.csv", "time,v\r0,1\r1,2\r\r2,3\r", 0), NULL, &rec);
    assert_string_equal(rec.format_detail, "CSV, ',' delimiter, CR line ends");
    assert_samples(channel(&rec, "v"), want, 3);
    ingest_recording_release(&rec);
    /* quoted header names and fields; a blank line between rows */
    read_ok(put("quoted.csv", "\"time\",\"v, volts\"\n\"0\",\"1\"\n\n1,2\n2,\"3\"\n", 0), NULL,
            &rec);
    assert_samples(channel(&rec, "v, volts"), want, 3);
    ingest_recording_release(&rec);
}

static void missing_values(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(put("nan.csv", "t,a,b\n0,,1\n1,NaN,N/A\n2,null,-nan\n3,4,NULL\n4,NA,none\n", 0),
            NULL, &rec);
    const ingest_channel *a = channel(&rec, "a"), *b = channel(&rec, "b");
    assert_int_equal(a->nan_count, 4);
    assert_int_equal(b->nan_count, 4);
    assert_true(a->samples[3] == 4.0);
    assert_true(isnan(a->samples[0]) && isnan(b->samples[4]));
    assert_true(has_note(&rec, "column 'a': 4 of 5 cells empty or missing (NaN)"));
    assert_true(has_note(&rec, "column 'b': 4 of 5 cells empty or missing (NaN)"));
    ingest_recording_release(&rec);
}

static void text_columns(void **state)
{
    (void)state;
    ingest_recording rec;
    const char *f = put("text.csv", "t,state,a,comment\n0,S,1,\n1,M,2,ok\n2,7,3,\"x, y\"\n", 0);
    read_ok(f, NULL, &rec);
    assert_int_equal(rec.n_channels, 1);
    assert_true(has_note(&rec, "column 2 ('state') is text ('S', line 2): skipped"));
    assert_true(has_note(&rec, "column 4 ('comment') is text ('ok', line 3): skipped"));
    ingest_recording_release(&rec);
    /* a text column that the gear file uses is an error */
    const char *used[] = {"a", "state"};
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.used_names = used;
    opt.n_used_names = 2;
    read_fails(f, &opt, ":2: column 2 ('state'), used by the gear file, holds text: 'S' is "
                        "not a number");
}

/* -------------------------------------------------------- bad inputs -- */

static void bad_cell(void **state)
{
    (void)state;
    read_fails(put("bad.csv", "t,ACC_X,ACC_Y\n0,1,2\n1,2,3\n2,3,abc\n3,4,5\n", 0), NULL,
               ":4: column 3 ('ACC_Y'): 'abc' is not a number");
    read_fails(put("bad2.csv", "t,x\n0,1\n1,\"a\nb\"\n", 0), NULL,
               ":3: column 2 ('x'): 'a\\nb' is not a number");
    read_fails(put("bad3.csv", "t,x\n0,1\n1,1.2.3\n", 0), NULL,
               ":3: column 2 ('x'): '1.2.3' is not a number");
    /* a decimal comma is not a number in a ',' file (quoted, else it would split) */
    read_fails(put("bad4.csv", "t,x\n0,1\n1,\"1,5\"\n", 0), NULL,
               ":3: column 2 ('x'): '1,5' is not a number");
    /* long texts are shortened */
    read_fails(put("bad5.csv",
                   "t,x\n0,1\n1,this cell holds a long text that does not fit a message\n", 0),
               NULL, ":3: column 2 ('x'): 'this cell holds a long text that does not fi...' "
                     "is not a number");
}

static void ragged_rows(void **state)
{
    (void)state;
    read_fails(put("long.csv", "t,a,b\n0,1,2\n1,2,3,4\n", 0), NULL,
               ":3: 4 fields, but the header (line 1) has 3 columns");
    read_fails(put("short.csv", "# c\nt,a,b\n0,1,2\n\n1,2\n", 0), NULL,
               ":5: 2 fields, but the header (line 2) has 3 columns");
    /* a trailing delimiter is one empty field more, not two */
    read_fails(put("two.csv", "t,a\n0,1,,\n", 0), NULL,
               ":2: 4 fields, but the header (line 1) has 2 columns");
}

static void empty_inputs(void **state)
{
    (void)state;
    read_fails(put("empty.csv", "", 0), NULL,
               ": no header row: the file is empty or holds only blank or comment lines");
    read_fails(put("nl.csv", "\n\r\n  \n", 0), NULL,
               ": no header row: the file is empty or holds only blank or comment lines");
    read_fails(put("comments.csv", "# only\n# comments\n", 0), NULL,
               ": no header row: the file is empty or holds only blank or comment lines");
    read_fails(put("header.csv", "time,a,b\n", 0), NULL, ":2: no data rows after the header");
    read_fails(put("header2.csv", "time,a,b", 0), NULL, ":1: no data rows after the header");
    read_fails(put("units.csv", "time,a\ns,m\n\n", 0), NULL, ":3: no data rows after the header");
    read_fails(put("onlytime.csv", "time\n0\n1\n", 0), NULL,
               ": no numeric column besides the time");
    snprintf(path, sizeof path, "%s/absent.csv", dir);
    ingest_recording rec;
    ingest_recording_init(&rec);
    assert_int_equal(ingest_read_csv(path, NULL, &rec, err, sizeof err), SHIMMY_ERR_IO);
    assert_non_null(strstr(err, "absent.csv: cannot open: "));
    assert_int_equal(ingest_read_csv(dir, NULL, &rec, err, sizeof err), SHIMMY_ERR_IO);
    assert_non_null(strstr(err, ": not a regular file"));
}

static void encodings(void **state)
{
    (void)state;
    read_fails(put("be.csv", "\xfe\xff\0t\0,\0a\0\n", 10), NULL,
               ":1: UTF-16 text (byte-order mark FE FF): save the file as UTF-8");
    read_fails(put("nobom16.csv", "t\0,\0a\0\n\0", 8), NULL,
               ":1: NUL byte at offset 1: the file is binary or UTF-16 text, not UTF-8 CSV");
    read_fails(put("latin1h.csv", "t,temp\xe9rature\n0,1\n", 0), NULL,
               ":1: header field 2: byte 0xE9 is not UTF-8 (Latin-1 or Windows-1252 text?): "
               "save the file as UTF-8");
    /* in a text column too (its cells are skipped, but checked) */
    read_fails(put("latin1t.csv", "t,a,name\n0,1,abc\n1,2,caf\xe9\n", 0), NULL,
               ":3: column 3 ('name'): byte 0xE9 is not UTF-8 (Latin-1 or Windows-1252 "
               "text?): save the file as UTF-8");
    /* a NUL byte beyond the first block read for the layout */
    size_t rows = 300000, n = 0;
    char *big = malloc(rows * 4 + 64);
    assert_non_null(big);
    n += (size_t)snprintf(big, 64, "t,a\n");
    for (size_t i = 0; i < rows; i++) {
        memcpy(big + n, "1,2\n", 4);
        n += 4;
    }
    memcpy(big + n, "3,\0\n", 4);
    read_fails(put("nul.csv", big, n + 4), NULL,
               ":300002: column 2 ('a'): NUL byte: the file is binary or UTF-16 text, not "
               "UTF-8 CSV");
    free(big);
}

/* --------------------------------------------------------- time base -- */

static const char *time_name_of(const char *header)
{
    static char source[64];
    char text[256];
    snprintf(text, sizeof text, "%s,z\n1,1,1\n2,2,2\n", header);
    ingest_recording rec;
    read_ok(put("name.csv", text, 0), NULL, &rec);
    snprintf(source, sizeof source, "%s", rec.timebases[0].source);
    ingest_recording_release(&rec);
    return source;
}

static void time_column_rule(void **state)
{
    (void)state;
    assert_string_equal(time_name_of("a,TIME"), "TIME");
    assert_string_equal(time_name_of("a,t"), "t");
    assert_string_equal(time_name_of("Timestamp,b"), "Timestamp");
    assert_string_equal(time_name_of("elapsed_time,time_s"), "time_s"); /* tier a first */
    assert_string_equal(time_name_of("Time_GPS,b"), "Time_GPS");
    assert_string_equal(time_name_of("a,timestamp_seconds"), "timestamp_seconds");
    assert_string_equal(time_name_of("GPS Time,b"), "GPS Time");
    assert_string_equal(time_name_of("timer,timeout"), "index");
    assert_string_equal(time_name_of("a,b"), "index");
    /* a text "Time" is not used, and is noted */
    ingest_recording rec;
    read_ok(put("tt.csv", "Time,elapsed_time,a\n12:00:01,0,1\n12:00:02,1,2\n", 0), NULL, &rec);
    assert_string_equal(rec.timebases[0].source, "elapsed_time");
    assert_true(has_note(&rec, "column 'Time' looks like the time but holds text ('12:00:01', "
                               "line 2): not used as the time"));
    ingest_recording_release(&rec);
    read_ok(put("idx.csv", "a,b\n1,2\n3,4\n", 0), NULL, &rec);
    assert_true(rec.timebases[0].rate_hz == 0.0);
    assert_null(rec.timebases[0].t_s);
    assert_int_equal(rec.n_channels, 2);
    assert_true(has_note(&rec, "no time column (looked for time, t, timestamp, time..., ... "
                               "time) and no rate given: the samples are indexed; name the "
                               "time column or give the rate in the gear file"));
    ingest_recording_release(&rec);
}

static void time_options(void **state)
{
    (void)state;
    const char *f = put("opt.csv", "time,clock [s],a\n0,10,1\n1,10.25,2\n2,10.5,3\n", 0);
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.time_name = "clock [s]";
    ingest_recording rec;
    read_ok(f, &opt, &rec);
    assert_string_equal(rec.timebases[0].source, "clock");
    assert_true(rec.timebases[0].rate_hz == 4.0);
    assert_true(rec.timebases[0].t0_s == 10.0);
    assert_non_null(ingest_find_channel(&rec, "time")); /* a channel now */
    ingest_recording_release(&rec);
    opt.time_name = "clock";
    read_ok(f, &opt, &rec);
    assert_string_equal(rec.timebases[0].source, "clock");
    ingest_recording_release(&rec);
    opt.time_name = "TIME";
    read_fails(f, &opt, ": no column 'TIME' for the time; the columns are: time, clock, a");
    opt.time_name = NULL;
    opt.rate_hz = 100.0;
    opt.start_s = 2.0;
    read_ok(f, &opt, &rec);
    assert_string_equal(rec.timebases[0].source, "rate");
    assert_true(rec.timebases[0].rate_hz == 100.0 && rec.timebases[0].t0_s == 2.0);
    assert_null(rec.timebases[0].t_s);
    assert_int_equal(rec.n_channels, 3);
    ingest_recording_release(&rec);
    opt.rate_hz = 0.0;
    opt.time_name = "s";
    read_fails(put("ts.csv", "t,s\n0,x\n1,y\n", 0), &opt,
               ":2: the time column 2 ('s') holds text ('x')");
    read_fails(put("tnan.csv", "# c\ntime,a\n0,1\n1,2\n\n,3\n", 0), NULL,
               ":6: time column 1 ('time') has an empty, missing or infinite cell (data row 3)");
}

static void time_units(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(put("ms.csv", "time [ms],a\n1000,1\n1002,2\n1004,3\n", 0), NULL, &rec);
    assert_true(rec.timebases[0].t0_s == 1.0);
    assert_true(rec.timebases[0].t_s[2] == 1004 * 1e-3);
    assert_close(rec.timebases[0].rate_hz, 500.0, 1e-12, 0);
    assert_true(has_note(&rec, "time column 'time' is in ms: converted to seconds"));
    ingest_recording_release(&rec);
    read_ok(put("us.csv", "TimeUS,a\n0,1\n2500,2\n", 0), NULL, &rec);
    assert_true(rec.timebases[0].t_s[1] == 2500 * 1e-6);
    assert_true(has_note(&rec, "time column 'TimeUS' is in us: converted to seconds"));
    ingest_recording_release(&rec);
    read_ok(put("ns.csv", "timestamp,a\n1771692777698352608,1\n1771692777708352608,2\n", 0),
            NULL, &rec);
    /* Unix time: the whole seconds of the first time are the origin */
    assert_int_equal(rec.timebases[0].origin, INGEST_ORIGIN_UNIX);
    assert_true(rec.timebases[0].origin_s == 1771692777.0);
    assert_close(rec.timebases[0].t0_s, 0.698352608, 1e-6, 0);
    assert_true(has_note(&rec, "time column 'timestamp' has no unit and holds integers from "
                               "1771692777698352640: taken as nanoseconds"));
    ingest_recording_release(&rec);
    read_ok(put("min.csv", "time,a\ns,V\n0,1\n0.5,2\n", 0), NULL, &rec);
    assert_true(rec.timebases[0].rate_hz == 2.0); /* the units row says seconds */
    ingest_recording_release(&rec);
    read_ok(put("odd.csv", "time [fortnight],a\n0,1\n1,2\n", 0), NULL, &rec);
    assert_true(has_note(&rec, "time column 'time' has the unit 'fortnight', which is not a "
                               "time unit (s, ms, us, ns, min, h): taken as seconds"));
    ingest_recording_release(&rec);
    /* median interval: a gap and jitter do not move it */
    read_ok(put("gap.csv", "t,a\n0,1\n0.1,1\n0.2,1\n0.3,1\n10,1\n10.1,1\n10.2,1\n", 0), NULL,
            &rec);
    assert_close(rec.timebases[0].rate_hz, 10.0, 1e-9, 0);
    ingest_recording_release(&rec);
}

static void names_repaired(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(put("names.csv", "t,a,,a\n0,1,2,3\n", 0), NULL, &rec);
    assert_non_null(ingest_find_channel(&rec, "column_3"));
    assert_non_null(ingest_find_channel(&rec, "a_2"));
    assert_true(has_note(&rec, "column 3 has no name in the header: named 'column_3'"));
    assert_true(has_note(&rec, "column 4 repeats the name 'a': named 'a_2'"));
    ingest_recording_release(&rec);
}

/* ------------------------------------------- writer round trip, workers -- */

static uint64_t rng = 0x9E3779B97F4A7C15u;
static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

/* A recording of n samples: explicit jittery times and two channels of
 * doubles of every magnitude (random bit patterns, NaN, -0). */
static void make_recording(ingest_recording *rec, size_t n)
{
    ingest_recording_init(rec);
    double *t = malloc(n * sizeof *t), *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    assert_true(t != NULL && a != NULL && b != NULL);
    for (size_t i = 0; i < n; i++) {
        t[i] = 1234.5 + (double)i / 2048.0 + (double)(next_u64() % 1000) * 1e-12;
        uint64_t bits = next_u64();
        memcpy(&a[i], &bits, sizeof bits);
        if (!isfinite(a[i]) || i % 17 == 0)
            a[i] = NAN;
        b[i] = i % 5 == 0 ? -0.0 : ((double)(next_u64() >> 11) / 9007199254740992.0 - 0.5) * 20;
    }
    size_t tb;
    assert_int_equal(ingest_recording_add_timebase(rec, n, 2048.0, t[0], t, "time", &tb, err,
                                                   sizeof err),
                     SHIMMY_OK);
    assert_int_equal(ingest_recording_add_channel(rec, "ACC_X", "m/s^2", a, tb, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(ingest_recording_add_channel(rec, "PSI", "deg", b, tb, err, sizeof err),
                     SHIMMY_OK);
}

static void assert_same_recording(const ingest_recording *got, const ingest_recording *want)
{
    assert_int_equal(got->n_channels, want->n_channels);
    size_t n = want->timebases[0].n;
    assert_int_equal(got->timebases[0].n, n);
    assert_memory_equal(got->timebases[0].t_s, want->timebases[0].t_s, n * sizeof(double));
    for (size_t c = 0; c < want->n_channels; c++) {
        const ingest_channel *g = channel(got, want->channels[c].name);
        assert_string_equal(g->unit_file, want->channels[c].unit);
        assert_int_equal(g->nan_count, want->channels[c].nan_count);
        for (size_t i = 0; i < n; i++) {
            double x = g->samples[i], y = want->channels[c].samples[i];
            if (!(isnan(x) && isnan(y)) && memcmp(&x, &y, sizeof x) != 0) {
                print_error("%s[%zu]: got %.17g, want %.17g\n", g->name, i, x, y);
                fail();
            }
        }
    }
}

static void writer_round_trip(void **state)
{
    (void)state;
    ingest_recording rec, back;
    make_recording(&rec, 5000);
    snprintf(path, sizeof path, "%s/written.csv", dir);
    assert_int_equal(ingest_write_csv(&rec, path, err, sizeof err), SHIMMY_OK);
    read_ok(path, NULL, &back);
    assert_same_recording(&back, &rec);
    assert_string_equal(back.timebases[0].source, "time");
    /* the same with 3 workers, 7-byte blocks and chunks from 512 bytes */
    ingest_recording_release(&back);
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.threads = 3;
    ingest_csv_tuning tune = {.block_bytes = 7, .min_chunk_bytes = 512};
    ingest_recording_init(&back);
    assert_int_equal(ingest_csv_read_tuned(path, &opt, &tune, &back, err, sizeof err), SHIMMY_OK);
    assert_same_recording(&back, &rec);
    ingest_recording_release(&back);
    ingest_recording_release(&rec);
}

/* Reads with 4 workers over tiny chunks; returns the status. */
static shimmy_status read_chunked(const char *file, ingest_recording *rec)
{
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.threads = 4;
    ingest_csv_tuning tune = {.block_bytes = 5, .min_chunk_bytes = 16};
    ingest_recording_init(rec);
    return ingest_csv_read_tuned(file, &opt, &tune, rec, err, sizeof err);
}

static void workers_agree(void **state)
{
    (void)state;
    /* blank lines (rows fewer than line ends), CR LF, a column empty at the
     * start, a text column with numbers further on */
    char text[8192];
    size_t n = (size_t)snprintf(text, sizeof text, "t,a,b,s\r\n");
    for (int i = 0; i < 200; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%d,%s,%d.25,%s\r\n%s", i,
                              i < 120 ? "" : "7.5", -i, i < 3 ? "x" : "12",
                              i % 9 == 0 ? "\r\n" : "");
    ingest_recording one, many;
    read_ok(put("w.csv", text, n), NULL, &one);
    assert_int_equal(read_chunked(path, &many), SHIMMY_OK);
    assert_int_equal(one.timebases[0].n, 200);
    assert_same_recording(&many, &one);
    assert_int_equal(channel(&many, "a")->nan_count, 120);
    assert_true(has_note(&many, "column 4 ('s') is text ('x', line 2): skipped"));
    ingest_recording_release(&one);
    ingest_recording_release(&many);
    /* a quoted field across a line end: the parse falls back to one chunk */
    n = (size_t)snprintf(text, sizeof text, "t,a,note\n");
    for (int i = 0; i < 100; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%d,%d,\"%s\"\n", i, 2 * i,
                              i == 50 ? "two\nlines" : "one");
    assert_int_equal(read_chunked(put("span.csv", text, n), &many), SHIMMY_OK);
    assert_int_equal(many.timebases[0].n, 100);
    assert_true(channel(&many, "a")->samples[99] == 198.0);
    ingest_recording_release(&many);
}

static void workers_report_the_first_error(void **state)
{
    (void)state;
    char text[8192];
    size_t n = (size_t)snprintf(text, sizeof text, "t,a\n");
    for (int i = 0; i < 300; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%d,%s\n", i,
                              i == 250 ? "late" : i == 150 ? "1,2" : "1");
    ingest_recording rec;
    const char *f = put("err.csv", text, n);
    assert_int_equal(read_chunked(f, &rec), SHIMMY_ERR_FORMAT);
    char want[SHIMMY_ERRLEN];
    snprintf(want, sizeof want, "%s:152: 3 fields, but the header (line 1) has 2 columns", f);
    assert_string_equal(err, want);
    /* a text cell in a later chunk of a numeric column */
    n = (size_t)snprintf(text, sizeof text, "t,a\n");
    for (int i = 0; i < 300; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%d,%s\n", i, i >= 250 ? "x" : "1");
    assert_int_equal(read_chunked(put("err2.csv", text, n), &rec), SHIMMY_ERR_FORMAT);
    snprintf(want, sizeof want, "%s:252: column 2 ('a'): 'x' is not a number", path);
    assert_string_equal(err, want);
}

int test_ingest_csv_reader(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(header_units_and_time),
        cmocka_unit_test(units_row),
        cmocka_unit_test(delimiters),
        cmocka_unit_test(line_ends_bom_comments_spaces),
        cmocka_unit_test(missing_values),
        cmocka_unit_test(text_columns),
        cmocka_unit_test(bad_cell),
        cmocka_unit_test(ragged_rows),
        cmocka_unit_test(empty_inputs),
        cmocka_unit_test(encodings),
        cmocka_unit_test(time_column_rule),
        cmocka_unit_test(time_options),
        cmocka_unit_test(time_units),
        cmocka_unit_test(names_repaired),
        cmocka_unit_test(writer_round_trip),
        cmocka_unit_test(workers_agree),
        cmocka_unit_test(workers_report_the_first_error),
    };
    return cmocka_run_group_tests_name("ingest/csv_reader", tests, setup, teardown);
}
