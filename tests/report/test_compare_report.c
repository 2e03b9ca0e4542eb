/*
 * The comparison report (report.h, "The comparison report"): two synthetic
 * landings of the generator (the shimmy scenario, nominal and seed 3) are
 * analysed and compared; the report writes the four figures as PNG and SVG,
 * report.pdf and report.html, the HTML carries the summary paragraph of
 * ident_compare_summary and both recordings' names; missing input is
 * refused with a message.
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "identify/compare.h"
#include "report/report.h"
#include "testdata/testdata.h"
#include "tests/support/test_support.h"

typedef struct side {
    testdata_scenario scn;
    ingest_recording rec;
    ingest_gear gear;
    ident_analysis an;
} side;

static void side_make(side *s, const char *name, uint64_t seed)
{
    char err[SHIMMY_ERRLEN];
    memset(s, 0, sizeof *s);
    ingest_recording_init(&s->rec);
    ingest_gear_init(&s->gear);
    ident_analysis_init(&s->an);
    assert_int_equal(testdata_scenario_make(name, seed, &s->scn, err, sizeof err), SHIMMY_OK);
    assert_int_equal(testdata_generate(&s->scn, &s->rec, &s->gear, err, sizeof err), SHIMMY_OK);
    assert_int_equal(ingest_gear_apply(&s->gear, &s->rec, err, sizeof err), SHIMMY_OK);
    assert_int_equal(ident_analysis_run(&s->rec, &s->gear, NULL, &s->an, err, sizeof err),
                     SHIMMY_OK);
}

static void side_release(side *s)
{
    ident_analysis_release(&s->an);
    ingest_recording_release(&s->rec);
    ingest_gear_release(&s->gear);
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s != NULL && fread(s, 1, (size_t)n, fp) == (size_t)n)
        s[n] = '\0';
    fclose(fp);
    return s;
}

static void report_of_two_landings(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN], path[600];
    side m, s;
    side_make(&m, "shimmy", 0);
    side_make(&s, "shimmy", 3);
    ident_comparison c;
    ident_comparison_init(&c);
    shimmy_status st = ident_compare(&m.an, &s.an, NULL, &c, NULL, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    assert_true(c.n_pairs >= 1 && c.n_windows >= 4);

    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    static const char *const files[] = {"comparison.json", "differences.csv"};
    report_comparison in = {.measured_path = "measured.csv",
                            .measured_gear = "measured.gear",
                            .simulated_path = "simulated.mat",
                            .simulated_gear = "simulated.gear",
                            .date = "2000-01-01 00:00 UTC",
                            .measured = &m.an,
                            .simulated = &s.an,
                            .cmp = &c,
                            .files = files,
                            .nfiles = 2};
    st = report_comparison_write(&in, dir, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    static const char *const figs[] = {"01_stability", "02_axle_motion", "03_characteristics",
                                       "04_differences"};
    for (size_t k = 0; k < 4; k++)
        for (int x = 0; x < 2; x++) {
            struct stat sb;
            snprintf(path, sizeof path, "%s/figures/%s.%s", dir, figs[k], x ? "svg" : "png");
            assert_int_equal(stat(path, &sb), 0);
            assert_true(sb.st_size > 1000);
        }
    snprintf(path, sizeof path, "%s/report.pdf", dir);
    char *pdf = slurp(path);
    assert_non_null(pdf);
    assert_memory_equal(pdf, "%PDF", 4);
    free(pdf);
    snprintf(path, sizeof path, "%s/report.html", dir);
    char *html = slurp(path);
    assert_non_null(html);
    char sum[4096];
    ident_compare_summary(&c, &m.an, &s.an, sum, sizeof sum);
    /* the second sentence up to its ';' (nothing in it is HTML-escaped) */
    const char *s2 = strstr(sum, "The measurement has");
    assert_non_null(s2);
    char first[200];
    snprintf(first, sizeof first, "%.*s", (int)strcspn(s2, ";"), s2);
    assert_non_null(strstr(html, first));
    assert_non_null(strstr(html, "simulated.mat"));
    assert_non_null(strstr(html, "measured.gear"));
    assert_non_null(strstr(html, "Sprague &amp; Geers"));
    size_t nsvg = 0;
    for (const char *p = html; (p = strstr(p, "<svg")) != NULL; p++)
        nsvg++;
    assert_int_equal(nsvg, 4);
    free(html);

    /* missing input */
    in.cmp = NULL;
    assert_int_equal(report_comparison_write(&in, dir, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "comparison report"));
    test_support_rmtree(dir);
    ident_comparison_release(&c);
    side_release(&m);
    side_release(&s);
}

int test_report_compare(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(report_of_two_landings),
    };
    return cmocka_run_group_tests_name("report/compare", tests, NULL, NULL);
}
