/*
 * check_oom.c - fault injection over the main paths (issue 11 item 8): the
 * k-th allocation of shimmy's code fails (tests/oom/failalloc.c, linker
 * --wrap) on a short synthetic landing, path by path: CSV read, MAT v5 and
 * v7.3 read, axle motion, identification, the plausibility checks, the axis
 * sensitivity re-runs (on their own, and within the analysis, concurrent
 * with its characteristics), the investigation, the report into an output
 * directory, the comparison of two analyses with its report, the gear
 * model's stability (sweep, threshold, open loop, figure) and the two
 * simulations (synthetic scenario; gear model with its elements); and the
 * JSON summaries of identify (with the provenance), of the investigation
 * and of the comparison, with jansson's own allocations failing in turn too
 * (json_set_alloc_funcs; the paths marked json in the table).
 *
 * Which k: a clean run counts the allocations of the path (total) and hashes
 * the innermost `depth` frames of the call stack of each (its site: with the
 * whole stack, 24 frames, the same malloc line reached through another
 * caller is another site; the report paths, which draw a dozen figures
 * through the same plotting code, use 3 frames: the allocating line and two
 * callers). When total <= WALK_ALL every k fails in turn; otherwise the
 * first allocation of every distinct site plus `even` evenly spaced ones
 * (so every site fails at least once and loops are sampled). The table at
 * the end lists depth and even per path; each path prints its counts.
 * SHIMMY_OOM_PATH=WORD runs only the paths whose name contains WORD;
 * SHIMMY_OOM_TRACE=1 prints the stack of each failing allocation.
 *
 * Pass criterion (asserted for every k whose failure fired): the status is
 * SHIMMY_ERR_NOMEM, the work folder the path writes into is left empty (no
 * output file, no temporary directory), and at the end of each path
 * LeakSanitizer finds nothing (`make check-oom` runs it under ASan). A path
 * that returned SHIMMY_OK although one of its allocations failed went on
 * silently: that fails the test.
 */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include "common/adir.h"
#include "identify/compare.h"
#include "identify/identify.h"
#include "identify/investigation.h"
#include "ingest/survey.h"
#include "model/gear.h"
#include "model/nonlinear.h"
#include "model/simulate.h"
#include "report/report.h"
#include "report/report_stability.h"
#include "testdata/testdata.h"
#include "tests/oom/failalloc.h"
#include "tests/support/test_support.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#define WALK_ALL 300 /* every k up to this many allocations */

static char *dir;      /* temporary folder of the inputs */
static char work[600]; /* where the paths write (must stay empty on failure) */
static char csv_path[512], mat_path[512], m73_path[512], csv_gear[512], mat_gear[512],
    m73_gear[512], out_path[700], out_file[700], out_svg[700];
static const char *model_path = "models/table_3_1.ini";
static const char *model_nl_path = "models/table_3_1_freeplay.ini"; /* with an element */

typedef shimmy_status (*step_fn)(char *err, size_t errlen);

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

/* Empties the work folder (after a successful run). */
static void clear_work(void)
{
    test_support_rmtree(shimmy_strdup(work));
    assert_int_equal(mkdir(work, 0777), 0);
}

typedef struct site_k {
    uint64_t site;
    long k;
} site_k;

static int by_site(const void *a, const void *b)
{
    const site_k *x = a, *y = b;
    if (x->site != y->site)
        return x->site < y->site ? -1 : 1;
    return x->k < y->k ? -1 : x->k > y->k;
}

/* 1 when the path named what is selected by SHIMMY_OOM_PATH. */
static int selected(const char *what)
{
    const char *only = getenv("SHIMMY_OOM_PATH");
    return only == NULL || only[0] == '\0' || strstr(what, only) != NULL;
}

/* Walks fn (see the file comment); json: jansson's allocations are walked
 * too (failalloc_json). */
static void walk(const char *what, step_fn fn, int depth, long even, int json)
{
    if (!selected(what))
        skip();
    failalloc_json(json);
    char err[SHIMMY_ERRLEN];
    failalloc_record(depth);
    failalloc_after(-1);
    shimmy_status st = fn(err, sizeof err);
    failalloc_record(0);
    if (st != SHIMMY_OK)
        print_error("%s: clean run: %s\n", what, err);
    assert_int_equal(st, SHIMMY_OK);
    long total = failalloc_count();
    assert_true(total > 0);
    clear_work();
    /* which k */
    unsigned char *pick = calloc((size_t)total, 1);
    site_k *sk = malloc((size_t)total * sizeof *sk);
    assert_non_null(pick);
    assert_non_null(sk);
    for (long k = 0; k < total; k++)
        sk[k] = (site_k){failalloc_site(k), k};
    qsort(sk, (size_t)total, sizeof *sk, by_site);
    long n_sites = 0;
    for (long i = 0; i < total; i++)
        if (i == 0 || sk[i].site != sk[i - 1].site) {
            n_sites++;
            pick[sk[i].k] = 1; /* the first allocation of each site */
        }
    free(sk);
    int all = total <= WALK_ALL;
    for (long i = 0; i < even; i++)
        pick[(long)((double)i * (double)total / (double)even)] = 1;
    long runs = 0, nomem = 0, missed = 0, bad = 0;
    for (long k = 0; k < total; k++) {
        if (!all && !pick[k])
            continue;
        failalloc_after(k);
        err[0] = '\0';
        st = fn(err, sizeof err);
        int fired = failalloc_fired();
        failalloc_after(-1);
        int left = entries(work);
        if (st == SHIMMY_OK)
            clear_work();
        if (!fired) {
            missed++; /* the path took another branch: fewer allocations */
            continue;
        }
        runs++;
        if (st == SHIMMY_ERR_NOMEM && left == 0) {
            nomem++;
            continue;
        }
        /* every case is listed (with the failing allocation's stack under
         * SHIMMY_OOM_TRACE=1), then the test fails */
        if (st != SHIMMY_ERR_NOMEM)
            print_error("%s: allocation %ld of %ld failed: status %s, not out of memory%s%s\n",
                        what, k, total, shimmy_status_str(st), st == SHIMMY_OK ? "" : ": ",
                        st == SHIMMY_OK ? " (the path went on silently)" : err);
        if (left != 0)
            print_error("%s: allocation %ld of %ld failed and %d entries were left in the "
                        "output folder\n",
                        what, k, total, left);
        if (getenv("SHIMMY_OOM_TRACE") != NULL) {
            failalloc_trace(1);
            failalloc_after(k);
            (void)fn(err, sizeof err);
            failalloc_after(-1);
            failalloc_trace(0);
            if (entries(work) != 0)
                clear_work();
        }
        if (entries(work) != 0)
            clear_work();
        bad++;
    }
    free(pick);
    printf("%s: %ld allocations at %ld sites (%d frames); %s: %ld failed, %ld out of memory "
           "with nothing left%s\n",
           what, total, n_sites, depth,
           all ? "every k" : "first k of each site + evenly spaced", runs, nomem,
           missed ? " (some k not reached)" : "");
    failalloc_json(0);
    assert_int_equal(bad, 0);
    assert_int_equal(nomem, runs);
#if defined(__SANITIZE_ADDRESS__)
    assert_int_equal(__lsan_do_recoverable_leak_check(), 0);
#endif
}

/* ------------------------------------------------------------- paths -- */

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

static shimmy_status step_mat73(char *err, size_t errlen)
{
    return load(m73_path, m73_gear, err, errlen);
}

/* Loaded before the walks, for the later stages. */
static ingest_gear gear, mgear;
static ingest_recording rec, mrec;
static ident_analysis an, man; /* of the CSV and the MAT v5 recording */
static ident_investigation inv;
static ident_analysis_params checked; /* the checks, without the axis re-runs */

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
    ident_analysis_params p = checked;
    p.checks = 0;
    ident_analysis a;
    ident_analysis_init(&a);
    shimmy_status st = ident_analysis_run(&rec, &gear, &p, &a, err, errlen);
    ident_analysis_release(&a);
    return st;
}

/* The checks of the gear file against its recording, the roll bound and
 * their JSON (on the analysis done before). */
static shimmy_status step_plausible(char *err, size_t errlen)
{
    ident_plaus pl;
    ident_plaus_init(&pl);
    ident_plaus_gear(&gear, &checked.plaus, &pl); /* allocates nothing */
    shimmy_status st = ident_plaus_recording(&rec, &gear, &checked.plaus, &pl);
    if (st == SHIMMY_OK)
        st = ident_plaus_roll_bound(&an, &gear, &checked.plaus, &pl);
    if (st != SHIMMY_OK)
        st = shimmy_errf(err, errlen, st, "out of memory");
    if (st == SHIMMY_OK) {
        json_t *j = ident_plaus_json(&pl);
        if (j == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        json_decref(j);
    }
    return st;
}

/* `shimmy identify --json`: the summary of the analysis with its
 * provenance, written to a file. */
static shimmy_status step_summary(char *err, size_t errlen)
{
    shimmy_provenance pv;
    memset(&pv, 0, sizeof pv);
    snprintf(pv.command_line, sizeof pv.command_line, "shimmy identify r.csv --gear r.gear");
    json_t *root = ident_analysis_summary_json(&an, csv_path, csv_gear);
    if (root != NULL && ident_provenance_json(root, &pv, &gear) != 0) {
        json_decref(root);
        root = NULL;
    }
    if (root == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    shimmy_status st = report_write_json(root, out_file, err, errlen);
    json_decref(root);
    return st;
}

/* The summary of the investigation (summary.json of `shimmy analyse`). */
static shimmy_status step_inv_summary(char *err, size_t errlen)
{
    json_t *root = ident_investigation_summary_json(&inv);
    if (root == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    shimmy_status st = report_write_json(root, out_file, err, errlen);
    json_decref(root);
    return st;
}

/* The analysis re-run with each sensor's axis reversed, and with the sides
 * swapped. */
static shimmy_status step_sensitivity(char *err, size_t errlen)
{
    ident_plaus saved = an.plaus;
    /* reuse NULL: each re-run computes everything */
    shimmy_status st = ident_plaus_axis_run(&rec, &gear, &checked, &an, NULL, err, errlen);
    an.plaus = saved;
    return st;
}

/* The whole analysis as `shimmy identify` runs it: the checks, and the
 * axis re-runs from the reuse on two threads, begun beside the analysis'
 * own characteristics (a failure there leaves re-runs in flight). */
static shimmy_status step_identify_axis(char *err, size_t errlen)
{
    ident_analysis_params p = checked;
    p.plaus.axis_sensitivity = 1;
    p.plaus.threads = 2;
    ident_analysis a;
    ident_analysis_init(&a);
    shimmy_status st = ident_analysis_run(&rec, &gear, &p, &a, err, errlen);
    ident_analysis_release(&a);
    return st;
}

/* What `shimmy analyse` computes: load, survey, analysis, landing. */
static shimmy_status step_investigate(char *err, size_t errlen)
{
    ident_investigation i;
    ident_investigation_init(&i);
    shimmy_status st = ident_investigate(csv_path, csv_gear, &checked, &i, err, errlen);
    ident_investigation_release(&i);
    return st;
}

/* The report of the investigation into an output directory; a failure
 * leaves neither OUTDIR nor a temporary. Coarser series and one event's
 * figures keep a run short (the same code draws them). */
static shimmy_status step_report(char *err, size_t errlen)
{
    report_analysis_params p;
    report_analysis_params_init(&p);
    p.plot_columns = 100;
    p.max_event_figures = 1;
    p.spec_overlap = 0.5;
    shimmy_adir d = {0};
    shimmy_status st = shimmy_adir_open(&d, out_path, 0, err, errlen);
    if (st == SHIMMY_OK)
        st = report_investigation_write(&inv, NULL, &p, &d, NULL, err, errlen);
    if (st == SHIMMY_OK)
        st = shimmy_adir_commit(&d, err, errlen);
    else
        shimmy_adir_abort(&d);
    return st;
}

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *p = malloc(n);
    if (p != NULL)
        snprintf(p, n, "%s/%s", a, b);
    return p;
}

/* `shimmy compare` after its two analyses: the comparison, its JSON and
 * CSV, the report, in an output directory. */
static shimmy_status step_compare(char *err, size_t errlen)
{
    ident_compare_params cp;
    ident_compare_params_init(&cp);
    ident_comparison c;
    ident_comparison_init(&c);
    shimmy_adir d = {0};
    shimmy_status st = shimmy_adir_open(&d, out_path, 0, err, errlen);
    if (st == SHIMMY_OK)
        st = ident_compare(&an, &man, &cp, &c, NULL, err, errlen);
    if (st == SHIMMY_OK) {
        char *p = join(shimmy_adir_path(&d), "comparison.json");
        json_t *root =
            ident_compare_json(&c, &an, &man, csv_path, csv_gear, mat_path, mat_gear);
        st = p != NULL && root != NULL
                 ? report_write_json(root, p, err, errlen)
                 : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        json_decref(root);
        free(p);
    }
    if (st == SHIMMY_OK) {
        char *p = join(shimmy_adir_path(&d), "differences.csv");
        st = p != NULL ? ident_compare_write_csv(&c, &an, &man, p, err, errlen)
                       : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        free(p);
    }
    if (st == SHIMMY_OK) {
        static const char *const files[] = {"comparison.json", "differences.csv"};
        report_comparison in = {
            .measured_path = csv_path,
            .measured_gear = csv_gear,
            .simulated_path = mat_path,
            .simulated_gear = mat_gear,
            .date = "2026-01-01 00:00 UTC",
            .measured = &an,
            .simulated = &man,
            .cmp = &c,
            .files = files,
            .nfiles = 2,
        };
        st = report_comparison_write(&in, shimmy_adir_path(&d), err, errlen);
    }
    if (st == SHIMMY_OK)
        st = shimmy_adir_commit(&d, err, errlen);
    else
        shimmy_adir_abort(&d);
    ident_comparison_release(&c);
    return st;
}

/* comparison.json alone (the JSON of the path above, walked with every
 * frame of the stack so that each of its keys fails). */
static shimmy_status step_compare_json(char *err, size_t errlen)
{
    ident_compare_params cp;
    ident_compare_params_init(&cp);
    ident_comparison c;
    ident_comparison_init(&c);
    shimmy_status st = ident_compare(&an, &man, &cp, &c, NULL, err, errlen);
    if (st == SHIMMY_OK) {
        json_t *root =
            ident_compare_json(&c, &an, &man, csv_path, csv_gear, mat_path, mat_gear);
        st = root != NULL ? report_write_json(root, out_file, err, errlen)
                          : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        json_decref(root);
    }
    ident_comparison_release(&c);
    return st;
}

/* `shimmy stability`: the model file, a speed sweep of the modes, the
 * threshold, the open loop and its margins, the figure. */
static shimmy_status step_stability(char *err, size_t errlen)
{
    model_gear g;
    model_gear_init(&g);
    model_gear_sweep s;
    model_gear_sweep_init(&s);
    shimmy_status st = model_gear_read(model_path, NULL, 0, &g, err, errlen);
    double vref = st == SHIMMY_OK ? model_gear_speed_ref(&g) : 1.0;
    double v[4] = {0.5 * vref, 1.0 * vref, 2.0 * vref, 4.0 * vref};
    if (st == SHIMMY_OK)
        st = model_gear_sweep_run(&g, v, 4, &s, err, errlen);
    if (st == SHIMMY_OK) {
        double vt;
        int u0;
        st = model_gear_threshold(&g, v[0], v[3], 8, 1e-6 * v[3], &vt, &u0, err, errlen);
    }
    if (st == SHIMMY_OK) {
        double f[32];
        double complex h[32];
        for (size_t i = 0; i < 32; i++)
            f[i] = 0.5 + (double)i;
        st = model_gear_open_loop(&g, v[1], f, 32, h, err, errlen);
        model_margins m;
        if (st == SHIMMY_OK)
            model_margins_compute(f, h, 32, &m);
    }
    if (st == SHIMMY_OK)
        st = report_stability_speed(&s, vref, "speed (m/s)", "Frequency and damping", out_svg,
                                    err, errlen);
    model_gear_sweep_release(&s);
    model_gear_release(&g);
    return st;
}

/* `shimmy simulate SCENARIO`: the synthetic landing written as CSV (with
 * its gear and truth files). */
static shimmy_status step_simulate(char *err, size_t errlen)
{
    testdata_scenario scn;
    shimmy_status st = testdata_scenario_make("damped", 0, &scn, err, errlen);
    scn.t_end_s = scn.t_start_s + 4.0;
    if (st == SHIMMY_OK)
        st = testdata_write(&scn, out_file, INGEST_FORMAT_CSV, err, errlen);
    return st;
}

/* `shimmy simulate --model`: the gear model with its elements integrated
 * in time, written as CSV. */
static shimmy_status step_simulate_model(char *err, size_t errlen)
{
    model_gear g;
    model_gear_init(&g);
    model_nonlinear nl;
    ingest_recording r;
    ingest_recording_init(&r);
    model_sim_params p;
    model_sim_params_init(&p);
    p.duration_s = 0.5;
    p.v0_mps = 100.0; /* V* (the model's reference speed), as `--speed 100` */
    shimmy_status st = model_gear_read(model_nl_path, NULL, 0, &g, err, errlen);
    if (st == SHIMMY_OK)
        st = model_nonlinear_read(model_nl_path, NULL, 0, &nl, err, errlen);
    if (st == SHIMMY_OK)
        st = model_sim_elements_for_gear(&g, &nl, err, errlen);
    model_sim_plant pl;
    if (st == SHIMMY_OK) {
        p.v0_mps *= model_gear_speed_ref(&g);
        p.decel_mps2 *= model_gear_speed_ref(&g);
        st = model_sim_plant_from_gear(&g, p.v0_mps, &pl, err, errlen);
    }
    if (st == SHIMMY_OK)
        st = model_sim_run(&pl, &nl, &p, NULL, 0, &r, NULL, err, errlen);
    if (st == SHIMMY_OK)
        st = ingest_write_csv(&r, out_file, err, errlen);
    ingest_recording_release(&r);
    model_gear_release(&g);
    return st;
}

/* ------------------------------------------------------------ set-up -- */

static void write_input(const testdata_scenario *scn, const char *path, ingest_format f)
{
    char err[SHIMMY_ERRLEN];
    shimmy_status st = testdata_write(scn, path, f, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    /* truth files are not needed */
    char p[600];
    snprintf(p, sizeof p, "%.*s.truth.json", (int)(strrchr(path, '.') - path), path);
    remove(p);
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
    snprintf(m73_path, sizeof m73_path, "%s/h.mat", dir);
    snprintf(csv_gear, sizeof csv_gear, "%s/r.gear", dir);
    snprintf(mat_gear, sizeof mat_gear, "%s/m.gear", dir);
    snprintf(m73_gear, sizeof m73_gear, "%s/h.gear", dir);
    snprintf(work, sizeof work, "%s/work", dir);
    snprintf(out_path, sizeof out_path, "%s/out", work);
    snprintf(out_file, sizeof out_file, "%s/out.csv", work);
    snprintf(out_svg, sizeof out_svg, "%s/out.svg", work);
    write_input(&scn, csv_path, INGEST_FORMAT_CSV);
    write_input(&scn, mat_path, INGEST_FORMAT_MAT_V5);
    write_input(&scn, m73_path, INGEST_FORMAT_MAT_V73);
    assert_int_equal(mkdir(work, 0777), 0);
    ident_analysis_params_init(&checked);
    checked.plaus.axis_sensitivity = 0; /* walked on their own */
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    ingest_gear_init(&mgear);
    ingest_recording_init(&mrec);
    ident_analysis_init(&an);
    ident_analysis_init(&man);
    ident_investigation_init(&inv);
    assert_int_equal(ingest_load(csv_path, csv_gear, &gear, &rec, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(ingest_load(mat_path, mat_gear, &mgear, &mrec, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(ident_analysis_run(&rec, &gear, &checked, &an, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(ident_analysis_run(&mrec, &mgear, &checked, &man, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(ident_investigate(csv_path, csv_gear, NULL, &inv, err, sizeof err),
                     SHIMMY_OK);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    ident_investigation_release(&inv);
    ident_analysis_release(&an);
    ident_analysis_release(&man);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    ingest_recording_release(&mrec);
    ingest_gear_release(&mgear);
    test_support_rmtree(dir);
    return 0;
}

#define PATH_TEST(name, what, fn, depth, even, json) \
    static void name(void **state)                    \
    {                                                 \
        (void)state;                                  \
        walk(what, fn, depth, even, json);            \
    }
/* json 1: jansson's allocations are walked too (the builders of the JSON
 * files; the others' JSON is not walked yet) */
/*        test            name                            path                 depth even json */
PATH_TEST(csv_read,       "CSV read",                     step_csv,            24, 120, 0)
PATH_TEST(mat_read,       "MAT v5 read",                  step_mat,            24, 120, 0)
PATH_TEST(mat73_read,     "MAT v7.3 read",                step_mat73,          24, 120, 0)
PATH_TEST(motion,         "motion",                       step_motion,         24, 120, 0)
PATH_TEST(identify,       "identify",                     step_identify,       24, 120, 0)
PATH_TEST(summary,        "identify summary (JSON)",      step_summary,        24, 120, 1)
PATH_TEST(plausible,      "plausibility checks",          step_plausible,      24, 120, 1)
PATH_TEST(sensitivity,    "axis sensitivity re-runs",     step_sensitivity,    24, 40,  0)
PATH_TEST(identify_axis,  "identify with the axis re-runs", step_identify_axis, 24, 40,  0)
PATH_TEST(investigate,    "investigation",                step_investigate,    8, 40,   0)
PATH_TEST(inv_summary,    "investigation summary (JSON)", step_inv_summary,    24, 120, 1)
PATH_TEST(report,         "report (output directory)",    step_report,         3, 10,   0)
PATH_TEST(compare,        "compare (comparison, report)", step_compare,        3, 10,   1)
PATH_TEST(compare_json,   "comparison JSON",              step_compare_json,   24, 120, 1)
PATH_TEST(stability,      "stability (gear model)",       step_stability,      8, 60,   0)
PATH_TEST(simulate,       "simulate (scenario)",          step_simulate,       8, 60,   0)
PATH_TEST(simulate_model, "simulate (gear model)",        step_simulate_model, 8, 60,   0)

int test_oom(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_read),    cmocka_unit_test(mat_read),
        cmocka_unit_test(mat73_read),  cmocka_unit_test(motion),
        cmocka_unit_test(identify),    cmocka_unit_test(summary),
        cmocka_unit_test(plausible),   cmocka_unit_test(sensitivity),
        cmocka_unit_test(identify_axis),
        cmocka_unit_test(investigate), cmocka_unit_test(inv_summary),
        cmocka_unit_test(report),      cmocka_unit_test(compare),
        cmocka_unit_test(compare_json),
        cmocka_unit_test(stability),   cmocka_unit_test(simulate),
        cmocka_unit_test(simulate_model),
    };
    return cmocka_run_group_tests_name("oom", tests, setup, teardown);
}

int main(void);
int main(void)
{
    /* jansson allocates through the wrapper (counted in the json paths) */
    json_set_alloc_funcs(failalloc_json_malloc, free);
    return test_oom() != 0;
}
