/* Tests of atomic output files: nothing appears until commit, abort leaves
 * the previous file intact, no temporary is left behind. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/common.h"
#include "tests/support/test_support.h"

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            n++;
    closedir(d);
    return n;
}

static void read_file(const char *path, char *buf, size_t n)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    size_t got = fread(buf, 1, n - 1, fp);
    buf[got] = '\0';
    fclose(fp);
}

static void commit_replaces_and_abort_keeps(void **state)
{
    (void)state;
    char dir[] = "/tmp/shimmy-afile-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256];
    snprintf(path, sizeof path, "%s/out.txt", dir);
    char err[SHIMMY_ERRLEN];

    shimmy_afile af;
    assert_int_equal(shimmy_afile_open(&af, path, err, sizeof err), SHIMMY_OK);
    fputs("first", af.fp);
    assert_int_equal(access(path, F_OK), -1); /* not visible before commit */
    assert_int_equal(shimmy_afile_commit(&af, err, sizeof err), SHIMMY_OK);
    char buf[64];
    read_file(path, buf, sizeof buf);
    assert_string_equal(buf, "first");
    struct stat sb;
    assert_int_equal(stat(path, &sb), 0);
    mode_t mask = umask(022);
    umask(mask);
    assert_int_equal(sb.st_mode & 0777, 0666 & ~mask); /* as fopen would, not 0600 */

    assert_int_equal(shimmy_afile_open(&af, path, err, sizeof err), SHIMMY_OK);
    fputs("second, abandoned", af.fp);
    shimmy_afile_abort(&af);
    read_file(path, buf, sizeof buf);
    assert_string_equal(buf, "first");
    assert_int_equal(count_entries(dir), 1); /* no temporary left */

    remove(path);
    rmdir(dir);
}

static void open_in_missing_directory_fails_with_path(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    shimmy_afile af;
    assert_int_equal(shimmy_afile_open(&af, "/nonexistent-dir/x.csv", err, sizeof err),
                     SHIMMY_ERR_IO);
    assert_non_null(strstr(err, "/nonexistent-dir/x.csv"));
    shimmy_afile_abort(&af); /* harmless after a failed open */
}

int test_common_atomic_file(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(commit_replaces_and_abort_keeps),
        cmocka_unit_test(open_in_missing_directory_fails_with_path),
    };
    return cmocka_run_group_tests_name("common/atomic_file", tests, NULL, NULL);
}
