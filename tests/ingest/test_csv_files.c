/* Tests of ingest_read_csv on real files written by others (tests/data/csv,
 * see PROVENANCE.md): the quirk collections of csvkit and csv-parser (each
 * bad file's message is checked), a flight-data-recorder export and an IMU
 * flight log. The two real logs hold no quotes, so every value is checked
 * against an independent oracle: the line split at commas by hand and each
 * cell converted with strtod. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/csv_internal.h"
#include "ingest/ingest.h"
#include "tests/support/test_support.h"

#define DATA "tests/data/csv/"

static char err[SHIMMY_ERRLEN];

static void read_ok(const char *file, ingest_recording *rec)
{
    ingest_recording_init(rec);
    if (ingest_read_csv(file, NULL, rec, err, sizeof err) != SHIMMY_OK) {
        print_error("%s\n", err);
        fail();
    }
}

static void read_fails(const char *name, const char *message)
{
    ingest_recording rec;
    ingest_recording_init(&rec);
    char file[256];
    snprintf(file, sizeof file, DATA "%s", name);
    assert_int_not_equal(ingest_read_csv(file, NULL, &rec, err, sizeof err), SHIMMY_OK);
    char want[SHIMMY_ERRLEN];
    snprintf(want, sizeof want, DATA "%s%s", name, message);
    assert_string_equal(err, want);
    assert_int_equal(rec.n_channels, 0);
}

static int has_note(const ingest_recording *rec, const char *text)
{
    for (size_t i = 0; i < rec->n_notes; i++)
        if (strcmp(rec->notes[i], text) == 0)
            return 1;
    print_error("no note '%s'\n", text);
    return 0;
}

/* ------------------------------------------- reliability reproducers -- */

static void indexed_names_stay_unique(void **state)
{
    (void)state;
    /* PX4 ulog2csv: acc[0], acc[1], acc[2] were acc, acc_2, acc_2 */
    ingest_recording rec;
    read_ok(DATA "csv-three-same-names.csv", &rec);
    assert_int_equal(rec.n_channels, 3);
    const char *names[3] = {"acc[0]", "acc[1]", "acc[2]"};
    for (int i = 0; i < 3; i++) {
        const ingest_channel *ch = ingest_find_channel(&rec, names[i]);
        assert_non_null(ch);
        assert_string_equal(ch->unit_file, "");
        assert_true(ch->samples[1] == 4.0 + i);
    }
    ingest_recording_release(&rec);
}

static void last_row_without_line_end_in_chunks(void **state)
{
    (void)state;
    /* 1 worker gave 1 channel; 3 workers on tiny chunks said "more rows
     * than line ends" */
    ingest_csv_tuning tune = {.block_bytes = 3, .min_chunk_bytes = 1};
    for (int threads = 1; threads <= 3; threads++) {
        ingest_read_options opt;
        ingest_read_options_init(&opt);
        opt.threads = threads;
        ingest_recording rec;
        ingest_recording_init(&rec);
        shimmy_status st = ingest_csv_read_tuned(DATA "csv-no-final-newline-split.csv", &opt,
                                                 &tune, &rec, err, sizeof err);
        if (st != SHIMMY_OK)
            print_error("%d workers: %s\n", threads, err);
        assert_int_equal(st, SHIMMY_OK);
        assert_int_equal(rec.n_channels, 1);
        assert_int_equal(rec.timebases[0].n, 1);
        assert_true(ingest_find_channel(&rec, "c")->samples[0] == 8.0);
        ingest_recording_release(&rec);
    }
}

/* ------------------------------------------------------- quirk files -- */

static void bad_files_fail_with_their_message(void **state)
{
    (void)state;
    read_fails("csvkit_bad.csv", ":2: 4 fields, but the header (line 1) has 3 columns");
    read_fails("csvparser_strict.csv", ":4: 4 fields, but the header (line 1) has 3 columns");
    read_fails("csvkit_empty.csv",
               ": no header row: the file is empty or holds only blank or comment lines");
    read_fails("csvkit_null_byte.csv",
               ":2: NUL byte at offset 6: the file is binary or UTF-16 text, not UTF-8 CSV");
    read_fails("csvkit_test_utf16_little.csv",
               ":1: UTF-16 text (byte-order mark FF FE): save the file as UTF-8");
    read_fails("csvkit_test_latin1.csv",
               ":3: column 3 ('c'): byte 0xA9 is not UTF-8 (Latin-1 or Windows-1252 text?): "
               "save the file as UTF-8");
    /* CR-only line ends: the quoted field holds a CR, and starts on line 3 */
    read_fails("csvkit_mac_newlines.csv",
               ":3: column 1 ('a'): 'Once upon\\ra time' is not a number");
    /* the byte-order mark is not part of the first name; the last cell is
     * text in a numeric column */
    read_fails("csvkit_test_utf8_bom.csv", ":3: column 3 ('baz'): '\xca\xa4' is not a number");
    /* one column of text (no known delimiter): its second row passes for
     * units, the third is text */
    read_fails("csvparser_backtick.csv",
               ":3: no numeric column: column 1 ('pokemon_id`p_desc') holds text "
               "('2`There is a bud on this'), and so do the others");
    read_fails("csvparser_bad-data.csv",
               ":3: no numeric column: column 1 ('column_1') holds text ('yes'), and so do "
               "the others");
}

static void quirk_files_that_read(void **state)
{
    (void)state;
    ingest_recording rec;
    /* NA/N/A/NONE/NULL tokens and an empty cell: five NaN channels; "." is text */
    read_ok(DATA "csvkit_blanks.csv", &rec);
    assert_int_equal(rec.n_channels, 5);
    for (size_t c = 0; c < 5; c++) {
        assert_int_equal(rec.channels[c].nan_count, 1);
        assert_true(isnan(rec.channels[c].samples[0]));
    }
    assert_true(has_note(&rec, "column 6 ('f') is text ('.', line 2): skipped"));
    assert_true(has_note(&rec, "column 'b': 1 of 1 cells empty or missing (NaN)"));
    ingest_recording_release(&rec);
    /* a decimal comma in a ',' file is text, and the note says why */
    read_ok(DATA "csvkit_test_locale.csv", &rec);
    assert_int_equal(rec.n_channels, 1);
    assert_true(has_note(&rec, "column 1 ('a') is text ('1,7', line 2): skipped (a decimal "
                               "comma is read only when ';' is the delimiter)"));
    ingest_recording_release(&rec);
    /* no final newline */
    read_ok(DATA "csvkit_test_precision.csv", &rec);
    assert_int_equal(rec.timebases[0].n, 1);
    assert_true(ingest_find_channel(&rec, "a")->samples[0] == 1.234567);
    ingest_recording_release(&rec);
    read_ok(DATA "csvkit_dummy.tsv", &rec);
    assert_string_equal(rec.format_detail, "CSV, tab delimiter, LF line ends");
    assert_true(ingest_find_channel(&rec, "c")->samples[0] == 3.0);
    ingest_recording_release(&rec);
    read_ok(DATA "csvparser_comment.csv", &rec);
    assert_int_equal(rec.n_channels, 3);
    assert_true(ingest_find_channel(&rec, "b")->samples[0] == 2.0);
    assert_true(has_note(&rec, "1 comment or blank line before the header skipped"));
    ingest_recording_release(&rec);
    /* quoted fields with line ends and doubled quotes: rows 1, 2, 3 */
    read_ok(DATA "csvparser_quotes+newlines.csv", &rec);
    const ingest_channel *a = ingest_find_channel(&rec, "a");
    assert_int_equal(rec.timebases[0].n, 3);
    assert_true(a->samples[0] == 1.0 && a->samples[1] == 2.0 && a->samples[2] == 3.0);
    assert_true(has_note(&rec, "column 2 ('b') is text ('ha \\n\"ha\" \\nha', line 2): skipped"));
    ingest_recording_release(&rec);
}

/* ------------------------------------------------------- real logs -- */

/* Checks every value of rec against the file split at commas by hand:
 * fields trimmed of spaces and CR, empty = NaN, strtod otherwise; the time
 * column against the time base, text columns (`text`) ignored. */
static void check_by_hand(const ingest_recording *rec, const char *file, const char *time,
                          const char *text)
{
    FILE *fp = fopen(file, "rb");
    assert_non_null(fp);
    char line[8192];
    char names[64][64];
    size_t n_names = 0, row = 0;
    assert_non_null(fgets(line, sizeof line, fp));
    for (char *p = line, *q; n_names < 64; p = q + 1) {
        q = p + strcspn(p, ",\r\n");
        size_t len = (size_t)(q - p);
        while (len > 0 && p[0] == ' ')
            p++, len--;
        snprintf(names[n_names++], sizeof names[0], "%.*s", (int)len, p);
        if (*q != ',')
            break;
    }
    const ingest_timebase *tb = &rec->timebases[0];
    while (fgets(line, sizeof line, fp) != NULL) {
        size_t c = 0;
        for (char *p = line, *q; c < n_names; p = q + 1, c++) {
            q = p + strcspn(p, ",\r\n");
            char cellbuf[64];
            snprintf(cellbuf, sizeof cellbuf, "%.*s", (int)(q - p), p);
            double want = cellbuf[0] != '\0' ? strtod(cellbuf, NULL) : NAN;
            const double *got = NULL;
            if (strcmp(names[c], time) == 0)
                got = &tb->t_s[row];
            else if (strcmp(names[c], text) != 0 && names[c][0] != '\0')
                got = &ingest_find_channel(rec, names[c])->samples[row];
            if (got != NULL && memcmp(got, &want, sizeof want) != 0 &&
                !(isnan(*got) && isnan(want))) {
                print_error("%s row %zu column '%s': got %.17g, want %.17g\n", file, row,
                            names[c], *got, want);
                fail();
            }
            if (*q != ',')
                break;
        }
        row++;
    }
    fclose(fp);
    assert_int_equal(row, tb->n);
}

static void flight_data_recorder_export(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(DATA "spacelide_Flt9_aircraft_FDR1.csv", &rec);
    assert_string_equal(rec.format_detail, "CSV, ',' delimiter, CRLF line ends");
    assert_int_equal(rec.n_channels, 11); /* 12 data fields, one of them the time */
    const ingest_timebase *tb = &rec.timebases[0];
    assert_string_equal(tb->source, "Time");
    assert_int_equal(tb->n, 18660);
    assert_true(tb->t0_s == 619709293.2);
    assert_true(tb->t_s[18659] == 619713180.5); /* the last line, without final newline */
    assert_close(tb->rate_hz, 5.0, 1e-6, 0); /* 0.2 s steps */
    const ingest_channel *az = ingest_find_channel(&rec, "a_z");
    assert_non_null(az);
    assert_true(az->samples[0] == -9.77962);
    assert_true(az->samples[1000] == -9.82391);
    assert_true(az->samples[18659] == -9.75986);
    assert_true(ingest_find_channel(&rec, "q_z")->samples[18659] == 0.00053);
    assert_true(has_note(&rec, "the header ends with a delimiter: its empty last field is "
                               "ignored"));
    check_by_hand(&rec, DATA "spacelide_Flt9_aircraft_FDR1.csv", "Time", "");
    ingest_recording_release(&rec);
}

static void imu_flight_log(void **state)
{
    (void)state;
    ingest_recording rec;
    read_ok(DATA "airbrakes_jackpot_launch_1.csv", &rec);
    /* 37 columns: the time, one text column, 35 channels */
    assert_int_equal(rec.n_channels, 35);
    const ingest_timebase *tb = &rec.timebases[0];
    assert_string_equal(tb->source, "timestamp_seconds");
    assert_int_equal(tb->n, 6616);
    assert_true(has_note(&rec, "column 1 ('state_letter') is text ('S', line 2): skipped"));
    assert_null(ingest_find_channel(&rec, "state_letter"));
    /* empty fields */
    const ingest_channel *apogee = ingest_find_channel(&rec, "predicted_apogee");
    assert_int_equal(apogee->nan_count, 1344);
    assert_true(has_note(&rec, "column 'predicted_apogee': 1344 of 6616 cells empty or "
                               "missing (NaN)"));
    /* 19-digit integers beyond 2^53, exactly as strtod reads them */
    const ingest_channel *ns = ingest_find_channel(&rec, "update_timestamp_ns");
    assert_true(ns->samples[0] == strtod("1771692777698352608", NULL));
    assert_true(ns->samples[6615] == strtod("1771693918912085487", NULL));
    /* the 1068 s gap: after row 500 (line 502) */
    assert_true(tb->t_s[501] - tb->t_s[500] > 1068.0);
    assert_close(tb->rate_hz, 1.0 / 0.01114017000008971, 1e-9, 0);
    check_by_hand(&rec, DATA "airbrakes_jackpot_launch_1.csv", "timestamp_seconds",
                  "state_letter");
    ingest_recording_release(&rec);
}

int test_ingest_csv_files(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(indexed_names_stay_unique),
        cmocka_unit_test(last_row_without_line_end_in_chunks),
        cmocka_unit_test(bad_files_fail_with_their_message),
        cmocka_unit_test(quirk_files_that_read),
        cmocka_unit_test(flight_data_recorder_export),
        cmocka_unit_test(imu_flight_log),
    };
    return cmocka_run_group_tests_name("ingest/csv_files", tests, NULL, NULL);
}
