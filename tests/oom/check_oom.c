/*
 * check_oom.c - fault injection over the main paths (issue 11 item 8): the
 * k-th allocation of shimmy's code fails (tests/oom/failalloc.c, linker
 * --wrap) for k over every allocation of a path (or an even sample of them
 * where a path makes more than WALK_MAX), on a short synthetic landing:
 * CSV read, MAT read, axle motion, identification, and the whole analyse
 * output (investigation, report, summary into an output directory).
 * Every failure must return SHIMMY_ERR_NOMEM (or SHIMMY_OK when the failed
 * allocation was optional: SQLite's "benign" failure), leak nothing
 * (AddressSanitizer's leak check at exit: `make check-oom` runs it under
 * ASan) and leave no output.
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/adir.h"
#include "identify/identify.h"
#include "identify/investigation.h"
#include "ingest/survey.h"
#include "report/report.h"
#include "testdata/testdata.h"
#include "tests/oom/failalloc.h"
#include "tests/support/test_support.h"

#define WALK_MAX 400    /* runs per path at the most */
#define WALK_REPORT 40  /* the report path is slow: fewer runs */

static char *dir;       /* temporary folder of the inputs and outputs */
static char csv_path[512], mat_path[512], csv_gear[512], mat_gear[512], out_path[600];

typedef shimmy_status (*step_fn)(char *err, size_t errlen);

/* Runs fn with the k-th allocation failing for k in [0, total) (every k, or
 * an even sample of at most max_runs), total counted in a clean run. */
static void walk(const char *what, step_fn fn, long max_runs)
{
    /* SHIMMY_OOM_RUNS caps the runs per path (a quicker, sparser walk) */
    const char *cap = getenv("SHIMMY_OOM_RUNS");
    long c = cap != NULL ? strtol(cap, NULL, 10) : 0;
    if (c > 0 && c < max_runs)
        max_runs = c;
    char err[SHIMMY_ERRLEN];
    failalloc_after(-1);
    shimmy_status st = fn(err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s: clean run: %s\n", what, err);
    assert_int_equal(st, SHIMMY_OK);
    long total = failalloc_count();
    assert_true(total > 0);
    long stride = total <= max_runs ? 1 : (total + max_runs - 1) / max_runs;
    long runs = 0, nomem = 0, benign = 0, wrong = 0;
    for (long k = 0; k < total; k += stride) {
        failalloc_after(k);
        err[0] = '\0';
        st = fn(err, sizeof err);
        int fired = failalloc_fired();
        failalloc_after(-1);
        if (!fired)
            continue; /* the path took another branch: fewer allocations */
        runs++;
        if (st == SHIMMY_OK) {
            benign++;
            continue;
        }
        if (st != SHIMMY_ERR_NOMEM) {
            /* every case is listed, then the test fails */
            print_error("%s: allocation %ld of %ld failed: status %s, not out of memory: "
                        "%s\n",
                        what, k, total, shimmy_status_str(st), err);
            wrong++;
            continue;
        }
        nomem++;
    }
    printf("%s: %ld allocations, %ld failed one at a time (every %ld): %ld out of memory, "
           "%ld benign, %ld wrong status\n",
           what, total, runs, stride, nomem, benign, wrong);
    assert_int_equal(wrong, 0);
}

static shimmy_status load(const char *rec, const char *gear, char *err, size_t errlen)
{
    ingest_gear g;
    ingest_recording r;
    ingest_gear_init(&g);
    ingest_recording_init(&r);
    shimmy_status st = ingest_load(rec, gear, &g, &r, err, errlen);
    ingest_recording_release(&r);
    ingest_gear_release(&g);
    return st;
}

static shimmy_status step_csv(char *err, size_t errlen)
{
    return load(csv_path, csv_gear, err, errlen);
}

static shimmy_status step_mat(char *err, size_t errlen)
{
    return load(mat_path, mat_gear, err, errlen);
}

/* The loaded recording for the later stages (loaded before the walk). */
static ingest_gear gear;
static ingest_recording rec;

static shimmy_status step_motion(char *err, size_t errlen)
{
    ident_motion m;
    ident_motion_init(&m);
    shimmy_status st = ident_motion_compute(&rec, &gear, NULL, &m, err, errlen);
    ident_motion_release(&m);
    return st;
}

static shimmy_status step_identify(char *err, size_t errlen)
{
    ident_analysis an;
    ident_analysis_init(&an);
    shimmy_status st = ident_analysis_run(&rec, &gear, NULL, &an, err, errlen);
    ident_analysis_release(&an);
    return st;
}

/* Entries of path (-1: absent). */
static int entries(const char *path)
{
    DIR *d = opendir(path);
    if (d == NULL)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* `shimmy analyse` without the command: investigation, report into an
 * output directory; a failure leaves neither OUTDIR nor a temporary. */
static shimmy_status step_analyse(char *err, size_t errlen)
{
    ident_investigation inv;
    shimmy_adir d = {0};
    ident_investigation_init(&inv);
    shimmy_status st = ident_investigate(csv_path, csv_gear, NULL, &inv, err, errlen);
    if (st == SHIMMY_OK)
        st = shimmy_adir_open(&d, out_path, 0, err, errlen);
    if (st == SHIMMY_OK)
        st = report_investigation_write(&inv, NULL, NULL, &d, NULL, err, errlen);
    if (st == SHIMMY_OK)
        st = shimmy_adir_commit(&d, err, errlen);
    else
        shimmy_adir_abort(&d);
    ident_investigation_release(&inv);
    int left = entries(dir);
    if (st == SHIMMY_OK) {
        test_support_rmtree(shimmy_strdup(out_path));
    } else if (left != 4) { /* the two inputs and their gear files only */
        print_error("analyse failed (%s) and left %d entries in %s\n", err, left, dir);
        return SHIMMY_ERR_IO;
    }
    return st;
}

static int setup(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    dir = test_support_tmpdir();
    testdata_scenario scn;
    assert_int_equal(testdata_scenario_make("damped", 0, &scn, err, sizeof err), SHIMMY_OK);
    /* a short landing keeps the walk quick: 8 s around the event */
    scn.t_end_s = scn.t_start_s + 8.0;
    if (testdata_scenario_check(&scn, err, sizeof err) != SHIMMY_OK)
        print_error("%s\n", err);
    snprintf(csv_path, sizeof csv_path, "%s/r.csv", dir);
    snprintf(mat_path, sizeof mat_path, "%s/m.mat", dir);
    snprintf(csv_gear, sizeof csv_gear, "%s/r.gear", dir);
    snprintf(mat_gear, sizeof mat_gear, "%s/m.gear", dir);
    snprintf(out_path, sizeof out_path, "%s/out", dir);
    assert_int_equal(testdata_write(&scn, csv_path, INGEST_FORMAT_CSV, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(testdata_write(&scn, mat_path, INGEST_FORMAT_MAT_V5, err, sizeof err),
                     SHIMMY_OK);
    /* truth files are not needed */
    char p[600];
    snprintf(p, sizeof p, "%s/r.truth.json", dir);
    remove(p);
    snprintf(p, sizeof p, "%s/m.truth.json", dir);
    remove(p);
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    assert_int_equal(ingest_load(csv_path, csv_gear, &gear, &rec, err, sizeof err),
                     SHIMMY_OK);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    test_support_rmtree(dir);
    return 0;
}

static void csv_read(void **state)
{
    (void)state;
    walk("CSV read", step_csv, WALK_MAX);
}

static void mat_read(void **state)
{
    (void)state;
    walk("MAT read", step_mat, WALK_MAX);
}

static void motion(void **state)
{
    (void)state;
    walk("motion", step_motion, WALK_MAX);
}

static void identify(void **state)
{
    (void)state;
    walk("identify", step_identify, WALK_MAX);
}

static void analyse(void **state)
{
    (void)state;
    walk("analyse (investigation, report, output directory)", step_analyse, WALK_REPORT);
}

int test_oom(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_read), cmocka_unit_test(mat_read), cmocka_unit_test(motion),
        cmocka_unit_test(identify), cmocka_unit_test(analyse),
    };
    return cmocka_run_group_tests_name("oom", tests, setup, teardown);
}

int main(void);
int main(void)
{
    return test_oom() != 0;
}
