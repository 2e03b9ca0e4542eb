/* Tests of the output directory as one transaction (common/adir.h): absent,
 * empty and non-empty OUTDIR, --force replacing the directory as a whole
 * (stale files of an earlier run gone), abort, a signal during the run, and
 * the temporary directories of killed runs removed by the next open. */
#define _GNU_SOURCE /* kill, fork */
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/adir.h"
#include "tests/support/test_support.h"

/* Entries of dir (without . and ..); names matching prefix when given. */
static int count_entries(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    if (d == NULL)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0 &&
            (prefix == NULL || strncmp(e->d_name, prefix, strlen(prefix)) == 0))
            n++;
    closedir(d);
    return n;
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs(text, fp);
    assert_int_equal(fclose(fp), 0);
}

static void read_text(const char *path, char *buf, size_t n)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    size_t got = fread(buf, 1, n - 1, fp);
    buf[got] = '\0';
    fclose(fp);
}

static void put(shimmy_adir *d, const char *name, const char *text)
{
    char err[SHIMMY_ERRLEN];
    char *p = shimmy_adir_file(d, name, err, sizeof err);
    assert_non_null(p);
    write_text(p, text);
    free(p);
}

static void absent_outdir_appears_on_commit_only(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char out[512], f[600], buf[64], err[SHIMMY_ERRLEN];
    snprintf(out, sizeof out, "%s/sub/out/", dir); /* parents created, slash dropped */
    shimmy_adir d = {0};
    assert_int_equal(shimmy_adir_open(&d, out, 0, err, sizeof err), SHIMMY_OK);
    put(&d, "a.txt", "new");
    snprintf(out, sizeof out, "%s/sub/out", dir);
    assert_int_equal(access(out, F_OK), -1); /* nothing visible before commit */
    assert_int_equal(shimmy_adir_commit(&d, err, sizeof err), SHIMMY_OK);
    snprintf(f, sizeof f, "%s/a.txt", out);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "new");
    assert_int_equal(count_entries(out, NULL), 1); /* no lock file in the output */
    snprintf(f, sizeof f, "%s/sub", dir);
    assert_int_equal(count_entries(f, NULL), 1); /* no temporary beside it */
    struct stat sb;
    assert_int_equal(stat(out, &sb), 0);
    mode_t mask = umask(022);
    umask(mask);
    assert_int_equal(sb.st_mode & 0777, 0777 & ~mask); /* not mkdtemp's 0700 */
    test_support_rmtree(dir);
}

static void empty_outdir_is_filled(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char out[512], f[600], buf[64], err[SHIMMY_ERRLEN];
    snprintf(out, sizeof out, "%s/out", dir);
    assert_int_equal(mkdir(out, 0777), 0);
    shimmy_adir d = {0};
    assert_int_equal(shimmy_adir_open(&d, out, 0, err, sizeof err), SHIMMY_OK);
    put(&d, "a.txt", "new");
    assert_int_equal(count_entries(out, NULL), 0);
    assert_int_equal(shimmy_adir_commit(&d, err, sizeof err), SHIMMY_OK);
    snprintf(f, sizeof f, "%s/a.txt", out);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "new");
    assert_int_equal(count_entries(dir, NULL), 1);
    test_support_rmtree(dir);
}

static void nonempty_outdir_needs_force(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char out[512], f[600], buf[64], err[SHIMMY_ERRLEN];
    snprintf(out, sizeof out, "%s/out", dir);
    assert_int_equal(mkdir(out, 0777), 0);
    snprintf(f, sizeof f, "%s/old.txt", out);
    write_text(f, "old");
    shimmy_adir d = {0};
    assert_int_equal(shimmy_adir_open(&d, out, 0, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_true(strncmp(err, out, strlen(out)) == 0); /* the directory first */
    assert_non_null(strstr(err, "--force"));
    shimmy_adir_abort(&d); /* harmless after a failed open */
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "old");
    assert_int_equal(count_entries(dir, NULL), 1);

    /* a file where the directory should be */
    snprintf(f, sizeof f, "%s/file", dir);
    write_text(f, "x");
    assert_int_equal(shimmy_adir_open(&d, f, 1, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "not a directory"));
    test_support_rmtree(dir);
}

static void force_replaces_the_whole_directory(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char out[512], f[600], buf[64], err[SHIMMY_ERRLEN];
    snprintf(out, sizeof out, "%s/out", dir);
    assert_int_equal(mkdir(out, 0777), 0);
    snprintf(f, sizeof f, "%s/report.html", out);
    write_text(f, "old report");
    snprintf(f, sizeof f, "%s/figures", out);
    assert_int_equal(mkdir(f, 0777), 0);
    snprintf(f, sizeof f, "%s/figures/09_stale.png", out); /* not written again */
    write_text(f, "stale");

    shimmy_adir d = {0};
    assert_int_equal(shimmy_adir_open(&d, out, 1, err, sizeof err), SHIMMY_OK);
    put(&d, "report.html", "new report");
    /* before commit the old directory is whole */
    snprintf(f, sizeof f, "%s/report.html", out);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "old report");
    assert_int_equal(shimmy_adir_commit(&d, err, sizeof err), SHIMMY_OK);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "new report");
    assert_int_equal(count_entries(out, NULL), 1); /* figures/ and the stale file gone */
    assert_int_equal(count_entries(dir, NULL), 1); /* the old one is not left beside */

    /* abort with --force keeps the old directory as it was */
    assert_int_equal(shimmy_adir_open(&d, out, 1, err, sizeof err), SHIMMY_OK);
    put(&d, "report.html", "abandoned");
    shimmy_adir_abort(&d);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "new report");
    assert_int_equal(count_entries(dir, NULL), 1);
    test_support_rmtree(dir);
}

/* A fake temporary directory of another run: ".out.tmp-<pid>-XXXXXX". */
static void make_fake_tmp(const char *dir, long pid, const char *tag, int with_lock,
                          char *path, size_t n)
{
    snprintf(path, n, "%s/.out.tmp-%ld-%s", dir, pid, tag);
    assert_int_equal(mkdir(path, 0700), 0);
    char f[700];
    snprintf(f, sizeof f, "%s/partial.html", path);
    write_text(f, "half");
    if (with_lock) {
        snprintf(f, sizeof f, "%s/.lock", path);
        write_text(f, "");
    }
}

static void stale_temporaries_are_removed_live_ones_kept(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char out[512], dead_nolock[600], dead_lock[600], live_lock[600], live_pid[600], f[700],
        err[SHIMMY_ERRLEN];
    snprintf(out, sizeof out, "%s/out", dir);
    /* a pid that is not running: a child that has exited and been reaped */
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0)
        _exit(0);
    assert_int_equal(waitpid(child, NULL, 0), child);
    make_fake_tmp(dir, (long)child, "aaaaaa", 0, dead_nolock, sizeof dead_nolock);
    make_fake_tmp(dir, (long)getppid(), "bbbbbb", 1, dead_lock, sizeof dead_lock);
    make_fake_tmp(dir, (long)getppid(), "cccccc", 1, live_lock, sizeof live_lock);
    make_fake_tmp(dir, (long)getppid(), "dddddd", 0, live_pid, sizeof live_pid);
    /* a run in progress holds its lock (flock: per open file, so this
     * descriptor's lock conflicts with the check's own open) */
    snprintf(f, sizeof f, "%s/.lock", live_lock);
    int fd = open(f, O_RDWR);
    assert_true(fd >= 0);
    assert_int_equal(flock(fd, LOCK_EX), 0);
    /* another directory's temporary is not ours to judge */
    char other[600];
    snprintf(other, sizeof other, "%s/.other.tmp-%ld-eeeeee", dir, (long)child);
    assert_int_equal(mkdir(other, 0700), 0);

    shimmy_adir d = {0};
    assert_int_equal(shimmy_adir_open(&d, out, 0, err, sizeof err), SHIMMY_OK);
    assert_int_equal(access(dead_nolock, F_OK), -1); /* pid gone, no lock */
    assert_int_equal(access(dead_lock, F_OK), -1);   /* lock free: its run died */
    assert_int_equal(access(live_lock, F_OK), 0);    /* locked: running */
    assert_int_equal(access(live_pid, F_OK), 0);     /* no lock yet, pid alive */
    assert_int_equal(access(other, F_OK), 0);
    /* and our own temporary is not stale for a second check */
    assert_int_equal(shimmy_adir_clean_stale(out), 0);
    assert_int_equal(access(shimmy_adir_path(&d), F_OK), 0);
    shimmy_adir_abort(&d);
    assert_int_equal(count_entries(dir, ".out.tmp-"), 2);
    close(fd);
    assert_int_equal(shimmy_adir_clean_stale(out), 1); /* the lock is free now */
    test_support_rmtree(dir);
}

/* A child opens OUTDIR, writes a file and is killed by sig. */
static int child_killed(const char *out, int force, int sig)
{
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        char err[SHIMMY_ERRLEN];
        shimmy_adir d = {0};
        if (shimmy_adir_open(&d, out, force, err, sizeof err) != SHIMMY_OK)
            _exit(3);
        char *p = shimmy_adir_file(&d, "report.html", err, sizeof err);
        FILE *fp = p ? fopen(p, "wb") : NULL;
        if (fp == NULL)
            _exit(4);
        fputs("half of a new report", fp);
        fclose(fp);
        kill(getpid(), sig);
        _exit(5); /* not reached */
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFSIGNALED(status));
    return WTERMSIG(status);
}

static void signals_leave_no_temporary_and_kill_is_cleaned_later(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char out[512], f[600], buf[64], err[SHIMMY_ERRLEN];
    snprintf(out, sizeof out, "%s/out", dir);

    /* SIGTERM and SIGINT: the handler removes the temporary, then the
     * process dies of the signal as it would have */
    assert_int_equal(child_killed(out, 0, SIGTERM), SIGTERM);
    assert_int_equal(count_entries(dir, NULL), 0);
    assert_int_equal(child_killed(out, 0, SIGINT), SIGINT);
    assert_int_equal(count_entries(dir, NULL), 0);

    /* an interrupted --force leaves the old directory whole */
    assert_int_equal(mkdir(out, 0777), 0);
    snprintf(f, sizeof f, "%s/report.html", out);
    write_text(f, "old report");
    assert_int_equal(child_killed(out, 1, SIGTERM), SIGTERM);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "old report");
    assert_int_equal(count_entries(dir, NULL), 1);

    /* SIGKILL cannot be caught: the temporary stays ... */
    assert_int_equal(child_killed(out, 1, SIGKILL), SIGKILL);
    assert_int_equal(count_entries(dir, ".out.tmp-"), 1);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "old report");
    /* ... until the next run for the same OUTDIR */
    shimmy_adir d = {0};
    assert_int_equal(shimmy_adir_open(&d, out, 1, err, sizeof err), SHIMMY_OK);
    assert_int_equal(count_entries(dir, ".out.tmp-"), 1); /* its own only */
    put(&d, "report.html", "new report");
    assert_int_equal(shimmy_adir_commit(&d, err, sizeof err), SHIMMY_OK);
    read_text(f, buf, sizeof buf);
    assert_string_equal(buf, "new report");
    assert_int_equal(count_entries(dir, NULL), 1);
    test_support_rmtree(dir);
}

int test_common_adir(void)
{
    /* SIGINT and SIGTERM at their default action before the first OUTDIR
     * is opened (adir.c installs its clean-up once per process, and leaves a
     * signal the process inherited as ignored ignored, rightly): a shell
     * starts a background job with SIGINT ignored, and the signal test
     * needs the handler */
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(absent_outdir_appears_on_commit_only),
        cmocka_unit_test(empty_outdir_is_filled),
        cmocka_unit_test(nonempty_outdir_needs_force),
        cmocka_unit_test(force_replaces_the_whole_directory),
        cmocka_unit_test(stale_temporaries_are_removed_live_ones_kept),
        cmocka_unit_test(signals_leave_no_temporary_and_kill_is_cleaned_later),
    };
    return cmocka_run_group_tests_name("common/adir", tests, NULL, NULL);
}
