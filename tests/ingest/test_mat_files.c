/*
 * Tests of the low-level MAT reading (ingest/mat_internal.h) on real files
 * written by MATLAB (v4, v5 both byte orders, compressed or not, v7.3) and
 * SciPy: every numeric array has the class, dimensions and values that
 * SciPy's loadmat / h5py give (tests/golden/mat/NAME.json, made by
 * tests/golden/make_mat_expected.py). Values must be identical doubles;
 * the sum is compared to 1e-12 relative (both sides add in the same order,
 * the tolerance only covers a compiler contracting the additions).
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "ingest/mat_internal.h"
#include "tests/ingest/test_mat_util.h"
#include "tests/support/test_support.h"

#define DATA_DIR "tests/data/mat"
#define GOLDEN_DIR "tests/golden/mat"

/* Compares one golden entry with the listing; returns the number of
 * mismatches (printed). */
static int compare_entry(const char *file, const json_t *g, const ingest_mat_listing *l)
{
    const char *name = json_string_value(json_object_get(g, "name"));
    const ingest_mat_array *a = ingest_mat_listing_find(l, name);
    if (a == NULL) {
        fprintf(stderr, "%s: '%s' missing from the listing\n", file, name);
        return 1;
    }
    int bad = 0;
    const char *cls = json_string_value(json_object_get(g, "class"));
    if (strcmp(cls, a->class_name) != 0) {
        fprintf(stderr, "%s: '%s': class %s, loadmat says %s\n", file, name, a->class_name,
                cls);
        bad++;
    }
    const json_t *dims = json_object_get(g, "dims");
    int dims_ok = json_array_size(dims) == a->rank;
    for (size_t i = 0; dims_ok && i < a->rank; i++)
        dims_ok = (size_t)json_integer_value(json_array_get(dims, i)) == a->dims[i];
    size_t n = (size_t)json_integer_value(json_object_get(g, "n"));
    if (!dims_ok || n != a->n) {
        fprintf(stderr, "%s: '%s': dims or count differ (%zu elements, loadmat %zu)\n", file,
                name, a->n, n);
        return bad + 1;
    }
    double sum = 0.0;
    for (size_t i = 0; i < a->n; i++)
        sum += a->values[i];
    double want = tmu_json_num(json_object_get(g, "sum"));
    if (!tmu_same(sum, want) && !(fabs(sum - want) <= 1e-12 * fabs(want))) {
        fprintf(stderr, "%s: '%s': sum %.17g, loadmat %.17g\n", file, name, sum, want);
        bad++;
    }
    const json_t *all = json_object_get(g, "values");
    const json_t *head = json_object_get(g, "head"), *tail = json_object_get(g, "tail");
    for (size_t i = 0; all != NULL && i < json_array_size(all); i++)
        if (!tmu_same(a->values[i], tmu_json_num(json_array_get(all, i)))) {
            fprintf(stderr, "%s: '%s'[%zu] = %.17g, loadmat %.17g\n", file, name, i,
                    a->values[i], tmu_json_num(json_array_get(all, i)));
            bad++;
        }
    for (size_t i = 0; head != NULL && i < json_array_size(head); i++) {
        size_t j = a->n - json_array_size(tail) + i;
        if (!tmu_same(a->values[i], tmu_json_num(json_array_get(head, i))) ||
            !tmu_same(a->values[j], tmu_json_num(json_array_get(tail, i)))) {
            fprintf(stderr, "%s: '%s': first/last values differ at %zu\n", file, name, i);
            bad++;
        }
    }
    return bad;
}

static int compare_file(const char *json_path, size_t *n_files, size_t *n_arrays)
{
    json_error_t e;
    json_t *g = json_load_file(json_path, 0, &e);
    if (g == NULL) {
        fprintf(stderr, "%s: %s\n", json_path, e.text);
        return 1;
    }
    const char *file = json_string_value(json_object_get(g, "source"));
    char *mat = tmu_path(DATA_DIR, file);
    ingest_mat_listing l;
    char err[SHIMMY_ERRLEN];
    int bad = 0;
    if (ingest_mat_list(mat, &l, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "%s: %s\n", file, err);
        bad = 1;
    } else {
        const json_t *arrays = json_object_get(g, "arrays");
        size_t i;
        const json_t *entry;
        json_array_foreach(arrays, i, entry) bad += compare_entry(file, entry, &l);
        if (l.n_arrays != json_array_size(arrays)) {
            fprintf(stderr, "%s: %zu numeric arrays listed, loadmat has %zu\n", file,
                    l.n_arrays, json_array_size(arrays));
            for (size_t k = 0; k < l.n_arrays; k++)
                if (tmu_dump_array(g, l.arrays[k].name) == NULL)
                    fprintf(stderr, "  extra: %s (%s)\n", l.arrays[k].name,
                            l.arrays[k].class_name);
            bad++;
        }
        (*n_files)++;
        *n_arrays += l.n_arrays;
        ingest_mat_listing_release(&l);
    }
    free(mat);
    json_decref(g);
    return bad;
}

static void every_numeric_array_matches_loadmat(void **state)
{
    (void)state;
    DIR *d = opendir(GOLDEN_DIR);
    assert_non_null(d);
    struct dirent *de;
    int bad = 0;
    size_t n_files = 0, n_arrays = 0;
    while ((de = readdir(d)) != NULL) {
        size_t len = strlen(de->d_name);
        if (len < 6 || strcmp(de->d_name + len - 5, ".json") != 0)
            continue;
        char *p = tmu_path(GOLDEN_DIR, de->d_name);
        bad += compare_file(p, &n_files, &n_arrays);
        free(p);
    }
    closedir(d);
    fprintf(stderr, "compared %zu arrays of %zu files\n", n_arrays, n_files);
    assert_true(n_files >= 30);
    assert_true(n_arrays >= 400);
    assert_int_equal(bad, 0);
}

static void formats_and_byte_orders_are_detected(void **state)
{
    (void)state;
    static const struct {
        const char *file;
        ingest_format format;
        int big, compressed;
    } cases[] = {
        {"matio_test_le.mat", INGEST_FORMAT_MAT_V5, 0, 1},
        {"matio_test_be.mat", INGEST_FORMAT_MAT_V5, 1, 1},
        {"matio_test_le_v6.mat", INGEST_FORMAT_MAT_V5, 0, 0},
        {"matio_test_be_v6.mat", INGEST_FORMAT_MAT_V5, 1, 0},
        {"matio_test_cases_v4_le.mat", INGEST_FORMAT_MAT_V4, 0, 0},
        {"matio_test_cases_v4_be.mat", INGEST_FORMAT_MAT_V4, 1, 0},
        {"scipy_testdouble_4.2c_SOL2.mat", INGEST_FORMAT_MAT_V4, 1, 0},
        {"matio_test_le_hdf5.mat", INGEST_FORMAT_MAT_V73, 0, 0},
        {"matjl_v7.3_struct.mat", INGEST_FORMAT_MAT_V73, 0, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *p = tmu_path(DATA_DIR, cases[i].file);
        ingest_mat_info info;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(ingest_mat_check(p, &info, err, sizeof err), SHIMMY_OK);
        assert_int_equal(info.format, cases[i].format);
        if (info.format != INGEST_FORMAT_MAT_V73) {
            assert_int_equal(info.big_endian, cases[i].big);
            assert_int_equal(info.compressed, cases[i].compressed);
        }
        ingest_mat_info_release(&info);
        free(p);
    }
}

/* The listing names what it cannot read as numbers. */
static void skipped_arrays_say_why(void **state)
{
    (void)state;
    static const struct {
        const char *file, *skipped;
    } cases[] = {
        {"scipy_testcomplex_7.4_GLNX86.mat", "testcomplex: complex"},
        {"scipy_testsparse_7.4_GLNX86.mat", "testsparse: sparse"},
        {"scipy_testobject_7.4_GLNX86.mat", "testobject: object"},
        {"scipy_testfunc_7.4_GLNX86.mat", "testfunc: function handle"},
        {"matio_test_le.mat", "easy.c: char"},
        {"matio_test_cases_v4_le.mat", "var11: complex"},
        {"matio_test_cases_v4_le.mat", "var21: sparse"},
        {"matio_test_le_hdf5.mat", "sp: sparse"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *p = tmu_path(DATA_DIR, cases[i].file);
        ingest_mat_listing l;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(ingest_mat_list(p, &l, err, sizeof err), SHIMMY_OK);
        int found = 0;
        for (size_t k = 0; k < l.n_skipped; k++)
            found |= strcmp(l.skipped[k], cases[i].skipped) == 0;
        if (!found)
            fprintf(stderr, "%s: no skipped entry '%s'\n", cases[i].file, cases[i].skipped);
        assert_true(found);
        ingest_mat_listing_release(&l);
        free(p);
    }
}

/* Char arrays and cellstr lists decode to UTF-8. */
static void text_decodes(void **state)
{
    (void)state;
    char *p = tmu_path(DATA_DIR, "matio_test_le.mat");
    ingest_mat_file f;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_mat_file_read(p, &f, err, sizeof err), SHIMMY_OK);
    int seen = 0;
    for (size_t i = 0; i < f.n; i++) {
        if (strcmp(f.vars[i]->name, "c") != 0)
            continue;
        char **list;
        size_t n;
        assert_true(ingest_mat_string_list(f.vars[i], &list, &n));
        assert_int_equal(n, 2);
        assert_string_equal(list[0], "char array1");
        assert_string_equal(list[1], "char array2");
        ingest_mat_free_strings(list, n);
        seen = 1;
    }
    assert_true(seen);
    ingest_mat_file_release(&f);
    free(p);
    size_t n;
    unsigned short *u = ingest_mat_utf16_from_utf8("\xc2\xb5m \xf0\x9f\x98\x80", &n);
    assert_non_null(u);
    assert_int_equal(n, 5); /* U+00B5, m, space, surrogate pair */
    assert_int_equal(u[0], 0xb5);
    assert_int_equal(u[3], 0xd83d);
    assert_int_equal(u[4], 0xde00);
    free(u);
}

int test_ingest_mat_files(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_numeric_array_matches_loadmat),
        cmocka_unit_test(formats_and_byte_orders_are_detected),
        cmocka_unit_test(skipped_arrays_say_why),
        cmocka_unit_test(text_decodes),
    };
    return cmocka_run_group_tests_name("ingest/mat files", tests, NULL, NULL);
}
