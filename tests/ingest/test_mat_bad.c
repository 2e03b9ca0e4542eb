/*
 * Bad MAT-files: corrupted, malformed and truncated files must fail with a
 * message naming the file (and the variable where known), never crash,
 * leak (the suite runs under ASan) or print matio/HDF5 messages.
 */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ingest/ingest.h"
#include "ingest/mat_internal.h"
#include "tests/ingest/test_mat_util.h"
#include "tests/support/test_support.h"

#define DATA_DIR "tests/data/mat"

/* Reads path both ways (listing, recording); both must fail with status
 * st and a message containing the path and `phrase`. */
static void expect_failure(const char *path, shimmy_status st, const char *phrase)
{
    char err[SHIMMY_ERRLEN];
    ingest_mat_listing l;
    shimmy_status got = ingest_mat_list(path, &l, err, sizeof err);
    if (got != st || strstr(err, path) == NULL || strstr(err, phrase) == NULL)
        fprintf(stderr, "%s: status %d, message: %s (want '%s')\n", path, got, err, phrase);
    assert_int_equal(got, st);
    assert_non_null(strstr(err, path));
    assert_non_null(strstr(err, phrase));
    assert_int_equal(l.n_arrays, 0);

    ingest_recording rec;
    ingest_recording_init(&rec);
    got = ingest_read_mat(path, NULL, &rec, err, sizeof err);
    assert_int_equal(got, st);
    assert_non_null(strstr(err, phrase));
    assert_int_equal(rec.n_channels, 0);
    ingest_recording_release(&rec);
}

static void corrupted_files_fail_clearly(void **state)
{
    (void)state;
    expect_failure(DATA_DIR "/scipy_corrupted_zlib_checksum.mat", SHIMMY_ERR_FORMAT,
                   "compressed data are corrupt (zlib: incorrect data check)");
    expect_failure(DATA_DIR "/scipy_corrupted_zlib_data.mat", SHIMMY_ERR_FORMAT,
                   "variable 'datagrid': compressed data end before the end of the zlib stream");
    expect_failure(DATA_DIR "/scipy_malformed1.mat", SHIMMY_ERR_FORMAT,
                   "needs 658840 bytes at offset 136, the file has only 2072 more");
    expect_failure(DATA_DIR "/scipy_bad_miuint32.mat", SHIMMY_ERR_FORMAT,
                   "dimensions are stored as uint32");
    expect_failure(DATA_DIR "/scipy_miuint32_for_miint32.mat", SHIMMY_ERR_FORMAT,
                   "variable 'an_array': dimensions are stored as uint32");
}

/* Truncated copies of good files, cut inside a variable. */
static void truncated_files_fail_clearly(void **state)
{
    (void)state;
    static const struct {
        const char *file;
        long keep;          /* bytes kept; < 0: size + keep */
        const char *phrase; /* expected in the message */
    } cases[] = {
        {"matio_test_le_v6.mat", 6000, "the file is truncated"},
        {"matio_test_le_v6.mat", -5, "variable 'cells_with_structs': needs"},
        {"matio_test_be_v6.mat", 9000, "the file is truncated"},
        {"matio_test_le.mat", 2500, "the file is truncated"},
        {"matio_test_be.mat", -1, "the file is truncated"},
        {"matjl_big_endian_spikes.mat", 9000, "variable 'spikes': needs"},
        {"pymatreader_bti_raw_v7.mat", 300000, "variable 'data': needs"},
        {"matio_test_cases_v4_be.mat", 900, "the file is truncated"},
        {"matio_test_cases_v4_le.mat", 130, "variable 'var1': needs 165 bytes"},
        {"matio_test_le_v6.mat", 100, "the MAT-file header is incomplete"},
        {"matio_test_le_hdf5.mat", 30000, "the file is truncated: its HDF5 superblock"},
        {"matio_test_le_hdf5.mat", 400, "MAT v7.3 header but no HDF5 data"},
        {"matjl_v7.3_struct.mat", -100, "the file is truncated: its HDF5 superblock gives 11104"},
    };
    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *src = tmu_path(DATA_DIR, cases[i].file);
        char name[64];
        snprintf(name, sizeof name, "cut%zu.mat", i);
        char *dst = tmu_path(dir, name);
        long size = tmu_file_size(src), keep = cases[i].keep;
        if (keep < 0)
            keep += size;
        assert_int_equal(tmu_copy_prefix(src, dst, keep), 0);
        expect_failure(dst, SHIMMY_ERR_FORMAT, cases[i].phrase);
        free(src);
        free(dst);
    }
    test_support_rmtree(dir);
}

static void not_mat_files_fail_clearly(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char *empty = tmu_path(dir, "empty.mat"), *text = tmu_path(dir, "text.mat");
    FILE *fp = fopen(empty, "wb");
    fclose(fp);
    fp = fopen(text, "wb");
    fputs("time,ACC_X\n0,1\n0.1,2\n", fp);
    fclose(fp);
    expect_failure(empty, SHIMMY_ERR_FORMAT, "empty file, not a MAT-file");
    expect_failure(text, SHIMMY_ERR_FORMAT, "not a MAT-file");
    expect_failure("no/such/file.mat", SHIMMY_ERR_IO, "cannot open");
    free(empty);
    free(text);
    test_support_rmtree(dir);
}

/* A compressed variable with a flipped byte in its zlib stream. */
static void damaged_zlib_stream_fails(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char *dst = tmu_path(dir, "flip.mat");
    long size = tmu_file_size(DATA_DIR "/matjl_big_endian_spikes.mat");
    assert_int_equal(tmu_copy_prefix(DATA_DIR "/matjl_big_endian_spikes.mat", dst, size), 0);
    FILE *fp = fopen(dst, "r+b");
    assert_non_null(fp);
    fseek(fp, size / 2, SEEK_SET);
    int c = fgetc(fp);
    fseek(fp, size / 2, SEEK_SET);
    fputc(c ^ 0x5a, fp);
    fclose(fp);
    char err[SHIMMY_ERRLEN];
    ingest_mat_listing l;
    assert_int_equal(ingest_mat_list(dst, &l, err, sizeof err), SHIMMY_ERR_FORMAT);
    assert_non_null(strstr(err, "variable 'spikes': compressed data are corrupt"));
    free(dst);
    test_support_rmtree(dir);
}

/* matio and HDF5 report through the log function: nothing reaches stderr. */
static void library_messages_do_not_reach_stderr(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char *cut = tmu_path(dir, "cut.mat"), *log = tmu_path(dir, "stderr.txt");
    assert_int_equal(tmu_copy_prefix(DATA_DIR "/matio_test_le_hdf5.mat", cut, 30000), 0);
    fflush(stderr);
    int saved = dup(2);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    assert_true(saved >= 0 && fd >= 0);
    dup2(fd, 2);
    close(fd);
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_recording_init(&rec);
    shimmy_status st = ingest_read_mat(cut, NULL, &rec, err, sizeof err);
    shimmy_status st2 = ingest_read_mat(DATA_DIR "/scipy_testobject_7.4_GLNX86.mat", NULL,
                                        &rec, err, sizeof err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    assert_int_equal(st, SHIMMY_ERR_FORMAT);
    assert_int_equal(st2, SHIMMY_ERR_NOT_FOUND); /* only an object: no channels */
    assert_int_equal(tmu_file_size(log), 0);
    ingest_recording_release(&rec);
    free(cut);
    free(log);
    test_support_rmtree(dir);
}

int test_ingest_mat_bad(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(corrupted_files_fail_clearly),
        cmocka_unit_test(truncated_files_fail_clearly),
        cmocka_unit_test(not_mat_files_fail_clearly),
        cmocka_unit_test(damaged_zlib_stream_fails),
        cmocka_unit_test(library_messages_do_not_reach_stderr),
    };
    return cmocka_run_group_tests_name("ingest/mat bad files", tests, NULL, NULL);
}
