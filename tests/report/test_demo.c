/*
 * The sample figures and the 3-page sample report, written to
 * $BUILD/report-demo/ (default build/report-demo/) for people to look at, and
 * checked there: every SVG parses as XML, every PNG decodes with the expected
 * size, every PDF has its page count and text (pdftotext), the HTML is
 * self-contained with unique ids (tests/report/check_outputs.py).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "report/report.h"
#include "tests/report/sample.h"
#include "tests/support/test_support.h"

static void demo_dir(char *buf, size_t len)
{
    const char *b = getenv("BUILD");
    snprintf(buf, len, "%s/report-demo", b != NULL && b[0] ? b : "build");
    mkdir(b != NULL && b[0] ? b : "build", 0777);
    mkdir(buf, 0777);
}

static int run_checker(const char *args)
{
    const char *py = getenv("PYTHON");
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s tests/report/check_outputs.py %s",
             py != NULL && py[0] ? py : "/usr/bin/python3", args);
    return system(cmd);
}

static void demo_renders_every_kind(void **state)
{
    (void)state;
    char dir[512], path[700], err[SHIMMY_ERRLEN];
    demo_dir(dir, sizeof dir);
    sample_build();
    struct {
        const char *name;
        report_figure fig;
    } figs[] = {
        {"operating", sample_operating()},
        {"accelerations", sample_accelerations()},
        {"axle", sample_axle()},
        {"characteristics", sample_characteristics()},
        {"spectrogram", sample_spectrogram()},
        {"polar", sample_polar()},
        {"fig215", sample_fig215()},
        {"robustness", sample_bars()},
    };
    static const char *const exts[] = {"svg", "png", "pdf"};
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++) {
        for (size_t e = 0; e < 3; e++) {
            snprintf(path, sizeof path, "%s/%s.%s", dir, figs[i].name, exts[e]);
            shimmy_status st = report_figure_render(&figs[i].fig, path, err, sizeof err);
            if (st != SHIMMY_OK)
                fprintf(stderr, "%s: %s\n", path, err);
            assert_int_equal(st, SHIMMY_OK);
        }
        double w, h;
        report_figure_size(&figs[i].fig, &w, &h);
        char args[1200];
        /* PNG at 150 dpi */
        snprintf(args, sizeof args, "figure %s/%s %ld %ld", dir, figs[i].name,
                 (long)(w / 25.4 * 150.0 + 0.5), (long)(h / 25.4 * 150.0 + 0.5));
        assert_int_equal(run_checker(args), 0);
    }
}

static void demo_sample_report(void **state)
{
    (void)state;
    char dir[512], path[700], err[SHIMMY_ERRLEN];
    demo_dir(dir, sizeof dir);
    sample_build();
    snprintf(path, sizeof path, "%s/report.pdf", dir);
    shimmy_status st = sample_report(path, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    snprintf(path, sizeof path, "%s/report.html", dir);
    st = sample_report(path, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    char args[1200];
    snprintf(args, sizeof args, "report %s/report 3", dir);
    assert_int_equal(run_checker(args), 0);
}

int test_report_demo(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(demo_renders_every_kind),
        cmocka_unit_test(demo_sample_report),
    };
    return cmocka_run_group_tests_name("report/demo", tests, NULL, NULL);
}
