/* Tests of the CSV field splitting (csv_lexer.c, libcsv underneath), the
 * layer that every row of the reader goes through. The csv-spectrum files
 * are text tables, not recordings, so they are checked here, field by field
 * against the expected parse that csv-spectrum ships as JSON (read with
 * jansson), rather than through ingest_read_csv, which would skip their text
 * columns. The reader's own use of the lexer is tested in test_csv_reader.c. */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/csv_internal.h"
#include "tests/support/test_support.h"

#define SPECTRUM "tests/data/csv/csv-spectrum"

typedef struct table {
    char **cells;      /* row-major, n_rows x max fields */
    size_t *row_fields;
    size_t *row_lines;
    size_t *cell_lines;
    size_t n_rows, n_cells, cap_cells, cap_rows;
} table;

static void table_field(void *ctx, const char *text, size_t len, size_t col, size_t line)
{
    table *t = ctx;
    (void)col;
    if (t->n_cells == t->cap_cells) {
        t->cap_cells = t->cap_cells ? 2 * t->cap_cells : 16;
        t->cells = realloc(t->cells, t->cap_cells * sizeof *t->cells);
        t->cell_lines = realloc(t->cell_lines, t->cap_cells * sizeof *t->cell_lines);
        assert_non_null(t->cells);
        assert_non_null(t->cell_lines);
    }
    char *copy = malloc(len + 1);
    assert_non_null(copy);
    memcpy(copy, text, len + 1);
    t->cell_lines[t->n_cells] = line;
    t->cells[t->n_cells++] = copy;
}

static void table_row(void *ctx, size_t n_fields, size_t line)
{
    table *t = ctx;
    if (t->n_rows == t->cap_rows) {
        t->cap_rows = t->cap_rows ? 2 * t->cap_rows : 16;
        t->row_fields = realloc(t->row_fields, t->cap_rows * sizeof *t->row_fields);
        t->row_lines = realloc(t->row_lines, t->cap_rows * sizeof *t->row_lines);
        assert_non_null(t->row_fields);
        assert_non_null(t->row_lines);
    }
    t->row_lines[t->n_rows] = line;
    t->row_fields[t->n_rows++] = n_fields;
}

static void table_free(table *t)
{
    for (size_t i = 0; i < t->n_cells; i++)
        free(t->cells[i]);
    free(t->cells);
    free(t->cell_lines);
    free(t->row_fields);
    free(t->row_lines);
    memset(t, 0, sizeof *t);
}

/* Splits text, fed in pieces of `piece` bytes (0: all at once). */
static void split(const char *text, size_t n, unsigned char delim, size_t piece, table *t)
{
    memset(t, 0, sizeof *t);
    ingest_csv_lexer lx;
    assert_int_equal(ingest_csv_lexer_init(&lx, delim, '\n', 1, table_field, table_row, t),
                     SHIMMY_OK);
    size_t step = piece ? piece : n;
    for (size_t pos = 0; pos < n; pos += step) {
        size_t len = n - pos < step ? n - pos : step;
        assert_int_equal(ingest_csv_lexer_feed(&lx, text + pos, len, NULL), SHIMMY_OK);
    }
    assert_int_equal(ingest_csv_lexer_finish(&lx), SHIMMY_OK);
    ingest_csv_lexer_release(&lx);
}

static char *slurp(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        print_error("cannot open %s\n", path);
        fail();
    }
    char *buf = malloc(1 << 16);
    assert_non_null(buf);
    *n = fread(buf, 1, 1 << 16, fp);
    fclose(fp);
    return buf;
}

/* The field of row r (0 = header), column c, or NULL. */
static const char *cell(const table *t, size_t r, size_t c)
{
    size_t first = 0;
    for (size_t i = 0; i < r; i++)
        first += t->row_fields[i];
    return c < t->row_fields[r] ? t->cells[first + c] : NULL;
}

static void check_spectrum(const char *name)
{
    char path[256];
    size_t n;
    snprintf(path, sizeof path, SPECTRUM "/csvs/%s.csv", name);
    char *text = slurp(path, &n);
    snprintf(path, sizeof path, SPECTRUM "/json/%s.json", name);
    json_error_t jerr;
    json_t *want = json_load_file(path, 0, &jerr);
    if (want == NULL) {
        print_error("%s: %s\n", path, jerr.text);
        fail();
    }
    if (json_is_object(want)) { /* location_coordinates.json: one bare object */
        json_t *list = json_array();
        json_array_append(list, want);
        json_decref(want);
        want = list;
    }
    for (size_t piece = 0; piece <= 7; piece += 7) { /* whole, then in 7-byte pieces */
        table t;
        split(text, n, ',', piece, &t);
        assert_int_equal(t.n_rows, json_array_size(want) + 1);
        for (size_t r = 1; r < t.n_rows; r++) {
            json_t *obj = json_array_get(want, r - 1);
            assert_int_equal(t.row_fields[r], json_object_size(obj));
            assert_int_equal(t.row_fields[0], json_object_size(obj));
            for (size_t c = 0; c < t.row_fields[r]; c++) {
                const char *key = cell(&t, 0, c), *got = cell(&t, r, c);
                const char *expect = json_string_value(json_object_get(obj, key));
                assert_non_null(expect);
                /* csv-spectrum's JSON has a slip here: the CSV says 2095257564 */
                if (strcmp(name, "location_coordinates") == 0 &&
                    strcmp(key, "Contact Phone Number") == 0)
                    expect = "2095257564";
                if (strcmp(got, expect) != 0) {
                    print_error("%s row %zu '%s': got '%s', want '%s'\n", name, r, key, got,
                                expect);
                    fail();
                }
            }
        }
        table_free(&t);
    }
    json_decref(want);
    free(text);
}

static void spectrum_matches_its_json(void **state)
{
    (void)state;
    static const char *const names[] = {
        "comma_in_quotes", "empty",        "empty_crlf",    "escaped_quotes",
        "json",            "location_coordinates", "newlines", "newlines_crlf",
        "quotes_and_newlines", "simple",   "simple_crlf",   "utf8"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        check_spectrum(names[i]);
}

static void lines_of_rows_and_fields(void **state)
{
    (void)state;
    /* line 1: header; 2-3: a row with a quoted line end; 4 blank; 5: CRLF row;
     * 6: a row without final line end */
    const char text[] = "a,b\n1,\"x\ny\"\n\n3 , 4\r\n\"5\",6";
    for (size_t piece = 0; piece <= 3; piece++) {
        table t;
        split(text, sizeof text - 1, ',', piece, &t);
        assert_int_equal(t.n_rows, 4);
        size_t want_row_lines[] = {1, 2, 5, 6};
        for (size_t r = 0; r < 4; r++) {
            assert_int_equal(t.row_fields[r], 2);
            assert_int_equal(t.row_lines[r], want_row_lines[r]);
        }
        assert_string_equal(cell(&t, 1, 1), "x\ny");
        assert_int_equal(t.cell_lines[3], 2); /* the quoted field starts on line 2 */
        assert_string_equal(cell(&t, 2, 0), "3"); /* spaces around fields trimmed */
        assert_string_equal(cell(&t, 2, 1), "4");
        assert_string_equal(cell(&t, 3, 0), "5");
        assert_int_equal(t.cell_lines[6], 6);
        table_free(&t);
    }
}

static void other_delimiters_and_cr_lines(void **state)
{
    (void)state;
    table t;
    const char semi[] = "x;y\n\"1,5\";2,25\n";
    split(semi, sizeof semi - 1, ';', 0, &t);
    assert_int_equal(t.n_rows, 2);
    assert_string_equal(cell(&t, 1, 0), "1,5");
    assert_string_equal(cell(&t, 1, 1), "2,25");
    table_free(&t);
    const char tab[] = "x\ty\n 1\t\t3\n";
    split(tab, sizeof tab - 1, '\t', 0, &t);
    assert_int_equal(t.row_fields[1], 3); /* an empty field between the tabs */
    assert_string_equal(cell(&t, 1, 0), "1");
    assert_string_equal(cell(&t, 1, 1), "");
    table_free(&t);
    /* CR-only lines counted with term '\r' */
    memset(&t, 0, sizeof t);
    ingest_csv_lexer lx;
    const char cr[] = "a,b\r1,2\r3,4";
    assert_int_equal(ingest_csv_lexer_init(&lx, ',', '\r', 1, table_field, table_row, &t),
                     SHIMMY_OK);
    assert_int_equal(ingest_csv_lexer_feed(&lx, cr, sizeof cr - 1, NULL), SHIMMY_OK);
    assert_int_equal(ingest_csv_lexer_finish(&lx), SHIMMY_OK);
    ingest_csv_lexer_release(&lx);
    assert_int_equal(t.n_rows, 3);
    assert_int_equal(t.row_lines[2], 3);
    table_free(&t);
}

int test_ingest_csv_split(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(spectrum_matches_its_json),
        cmocka_unit_test(lines_of_rows_and_fields),
        cmocka_unit_test(other_delimiters_and_cr_lines),
    };
    return cmocka_run_group_tests_name("ingest/csv_split", tests, NULL, NULL);
}
