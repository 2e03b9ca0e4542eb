/*
 * Figure rendering: every kind to .svg/.png/.pdf (validated by
 * check_outputs.py: XML, PNG decode and size, PDF pages and text), atomic
 * writes, independence of successive figures, PLplot failures caught, and
 * the messages of bad inputs.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <dirent.h>

#include "report/report.h"
#include "report/report_internal.h"
#include "tests/report/sample.h"
#include "tests/support/test_support.h"

static char *tmpdir;

static int setup(void **state)
{
    (void)state;
    tmpdir = test_support_tmpdir();
    sample_build();
    return tmpdir == NULL;
}

static int teardown(void **state)
{
    (void)state;
    test_support_rmtree(tmpdir);
    tmpdir = NULL;
    return 0;
}

static int check(const char *args)
{
    const char *py = getenv("PYTHON");
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s tests/report/check_outputs.py %s",
             py != NULL && py[0] ? py : "/usr/bin/python3", args);
    return system(cmd);
}

static void render_all(const char *name, report_figure fig, const char *texts)
{
    char path[512], err[SHIMMY_ERRLEN], args[1400];
    static const char *const exts[] = {"svg", "png", "pdf"};
    for (int e = 0; e < 3; e++) {
        snprintf(path, sizeof path, "%s/%s.%s", tmpdir, name, exts[e]);
        shimmy_status st = report_figure_render(&fig, path, err, sizeof err);
        if (st != SHIMMY_OK)
            fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SHIMMY_OK);
    }
    double w, h;
    report_figure_size(&fig, &w, &h);
    double dpi = fig.png_dpi > 0 ? fig.png_dpi : 150.0;
    snprintf(args, sizeof args, "figure %s/%s %ld %ld %s", tmpdir, name,
             lround(w / 25.4 * dpi), lround(h / 25.4 * dpi), texts);
    assert_int_equal(check(args), 0);
}

static void timeseries_renders(void **state)
{
    (void)state;
    render_all("ops", sample_operating(), "touchdown 'spin-up inboard' 'ground speed (m/s)' "
                                          "'strut deflection (mm)' 'time (s)'");
    render_all("acc", sample_accelerations(), "clipped dropped ACC_JD_Y");
}

static void characteristics_render(void **state)
{
    (void)state;
    render_all("chr", sample_characteristics(), "'f (Hz)' 'ξ (deg)' 'window median'");
}

static void spectrogram_renders(void **state)
{
    (void)state;
    render_all("spec", sample_spectrogram(), "'wheel rotation' 'frequency (Hz)' PSD");
    report_spectrogram sp = *sample_spectrogram().u.spectrogram;
    sp.cmap = REPORT_CMAP_GREY;
    sp.fmin = 4.0; /* a band, and a fixed colour range */
    sp.fmax = 30.0;
    sp.zmin = -10.0;
    sp.zmax = 40.0;
    sp.nlines = 1;
    render_all("spec_grey", report_figure_spectrogram(&sp), "'wheel rotation'");
}

static void polar_renders(void **state)
{
    (void)state;
    render_all("polar", sample_polar(), "'λ = 60a' 'Verdict: shimmy.' 'time (s)' 270°");
}

static void bars_render(void **state)
{
    (void)state;
    report_figure f = sample_bars();
    f.png_dpi = 96.0;
    render_all("bars", f, "straight_tangent modified_moreland 0.92 0.41");
}

static void file_bytes(const char *path, char **data, long *size)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    *size = ftell(fp);
    rewind(fp);
    *data = malloc((size_t)*size + 1);
    assert_non_null(*data);
    assert_int_equal(fread(*data, 1, (size_t)*size, fp), (size_t)*size);
    fclose(fp);
}

/* Drops the digits of cairo's process-wide surface counter ("surface12"). */
static void normalise_surface_ids(char *s)
{
    for (char *p = strstr(s, "\"surface"); p != NULL; p = strstr(p + 1, "\"surface")) {
        char *q = p + 8, *r = q;
        while (*r >= '0' && *r <= '9')
            r++;
        memmove(q, r, strlen(r) + 1);
    }
}

/* Nothing carries over between figures: a figure rendered after others is
 * byte-identical to the same figure rendered first (but for cairo's surface
 * counter). */
static void figures_are_independent(void **state)
{
    (void)state;
    char a[512], b[512], c[512], err[SHIMMY_ERRLEN];
    snprintf(a, sizeof a, "%s/first.svg", tmpdir);
    snprintf(b, sizeof b, "%s/between.png", tmpdir);
    snprintf(c, sizeof c, "%s/again.svg", tmpdir);
    report_figure bars = sample_bars(), spec = sample_spectrogram(), pol = sample_polar();
    assert_int_equal(report_figure_render(&bars, a, err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_figure_render(&spec, b, err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_figure_render(&pol, b, err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_figure_render(&bars, c, err, sizeof err), SHIMMY_OK);
    char *da, *dc;
    long na, nc;
    file_bytes(a, &da, &na);
    file_bytes(c, &dc, &nc);
    da[na] = dc[nc] = '\0';
    normalise_surface_ids(da);
    normalise_surface_ids(dc);
    assert_int_equal(strlen(da), strlen(dc));
    assert_string_equal(da, dc);
    free(da);
    free(dc);
}

static size_t count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    size_t n = 0;
    struct dirent *e;
    while (d != NULL && (e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0; /* hidden too */
    if (d != NULL)
        closedir(d);
    return n;
}

/* A failed render leaves the previous file intact and no temporary behind. */
static void failure_keeps_previous_file(void **state)
{
    (void)state;
    char dir[512], path[600], err[SHIMMY_ERRLEN];
    snprintf(dir, sizeof dir, "%s/keep", tmpdir);
    assert_int_equal(mkdir(dir, 0755), 0);
    snprintf(path, sizeof path, "%s/fig.svg", dir);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("previous", fp);
    fclose(fp);
    report_bars bad = {0};
    bad.xlabel = "x";
    bad.n = 0;
    report_figure f = report_figure_bars(&bad);
    assert_int_equal(report_figure_render(&f, path, err, sizeof err), SHIMMY_ERR_INVALID);
    char *data;
    long n;
    file_bytes(path, &data, &n);
    assert_int_equal(n, 8);
    assert_memory_equal(data, "previous", 8);
    free(data);
    assert_int_equal(count_entries(dir), 1);
    /* and a successful one replaces it, leaving only the file */
    f = sample_bars();
    assert_int_equal(report_figure_render(&f, path, err, sizeof err), SHIMMY_OK);
    assert_int_equal(count_entries(dir), 1);
}

/* PLplot's fatal errors (here: its output file cannot be opened, after which
 * PLplot calls exit()) become a status, and PLplot works afterwards. */
static void plplot_exit_is_caught(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN], path[512];
    report_figure f = sample_bars();
    rp_target tg = {"svgcairo", "/nonexistent-dir/for/sure/fig.svg", NULL, 1.0};
    fprintf(stderr, "(PLplot's own messages about the file follow)\n");
    shimmy_status st = rp_run(&f, &tg, 170.0, 100.0, err, sizeof err);
    assert_int_equal(st, SHIMMY_ERR_IO);
    fprintf(stderr, "message: %s\n", err);
    assert_non_null(strstr(err, "PLplot failed"));
    snprintf(path, sizeof path, "%s/after.svg", tmpdir);
    assert_int_equal(report_figure_render(&f, path, err, sizeof err), SHIMMY_OK);
    snprintf(path, sizeof path, "%s/after.png", tmpdir);
    assert_int_equal(report_figure_render(&f, path, err, sizeof err), SHIMMY_OK);
}

/* ---- bad inputs: each gives a clear message ---- */

static void expect_bad(const report_figure *f, const char *path_name, shimmy_status want,
                       const char *needle)
{
    char path[512], err[SHIMMY_ERRLEN];
    if (path_name[0] == '/')
        snprintf(path, sizeof path, "%s", path_name);
    else
        snprintf(path, sizeof path, "%s/%s", tmpdir, path_name);
    shimmy_status st = report_figure_render(f, path, err, sizeof err);
    fprintf(stderr, "expected error: %s\n", err);
    assert_int_equal(st, want);
    assert_non_null(strstr(err, needle));
    assert_int_not_equal(access(path, F_OK), 0);
}

static void bad_inputs_are_reported(void **state)
{
    (void)state;
    double t[3] = {0, 1, 2}, nan3[3] = {NAN, NAN, NAN}, y[3] = {1, 2, 3};
    report_curve empty = {"speed", t, y, NULL, NULL, 0, REPORT_DRAW_LINE, -1, 0};
    report_panel pn = {"v (m/s)", NULL, &empty, 1, NULL, 0, NAN, NAN, NAN, NAN};
    report_timeseries ts = {NULL, NULL, &pn, 1, NULL, 0, NAN, NAN};
    report_figure f = report_figure_timeseries(&ts);
    expect_bad(&f, "empty.svg", SHIMMY_ERR_INVALID, "panel 1: curve 1 ('speed'): empty series");

    report_curve nan_only = {"speed", t, nan3, NULL, NULL, 3, REPORT_DRAW_LINE, -1, 0};
    pn.curves = &nan_only;
    expect_bad(&f, "nan.png", SHIMMY_ERR_INVALID, "no finite data (all 3 samples are NaN");

    report_curve good = {"speed", t, y, NULL, NULL, 3, REPORT_DRAW_LINE, -1, 0};
    pn.curves = &good;
    expect_bad(&f, "figure.gif", SHIMMY_ERR_UNSUPPORTED,
               "unknown figure format '.gif' (expected .svg, .png or .pdf)");
    expect_bad(&f, "noextension", SHIMMY_ERR_UNSUPPORTED, "unknown figure format");
    expect_bad(&f, "/nonexistent-dir/for/sure/fig.pdf", SHIMMY_ERR_IO, "/nonexistent-dir");

    pn.ylabel = NULL;
    expect_bad(&f, "nolabel.svg", SHIMMY_ERR_INVALID, "panel 1: y label is missing");
    pn.ylabel = "v (m/s)";
    ts.npanels = 5;
    expect_bad(&f, "panels.svg", SHIMMY_ERR_INVALID, "5 panels (expected 1 to 4)");
    ts.npanels = 1;
    good.right_axis = 1;
    expect_bad(&f, "right.svg", SHIMMY_ERR_INVALID, "right axis but it has no label");
    good.right_axis = 0;
    report_shade sh = {2.0, 1.0, 0, "clipped"};
    pn.shades = &sh;
    pn.nshades = 1;
    expect_bad(&f, "shade.svg", SHIMMY_ERR_INVALID, "shade 1: [2, 1] is not a finite interval");
    pn.nshades = 0;
    ts.xmin = 3.0;
    ts.xmax = 1.0;
    expect_bad(&f, "range.svg", SHIMMY_ERR_INVALID, "x range [3, 1]");

    report_spectrogram sp = {0};
    sp.zlabel = "PSD (dB)";
    double z[4] = {NAN, NAN, NAN, NAN};
    sp.z = z;
    sp.nt = sp.nf = 2;
    sp.dt = sp.df = 1.0;
    sp.fmin = sp.fmax = sp.zmin = sp.zmax = NAN;
    f = report_figure_spectrogram(&sp);
    expect_bad(&f, "sp.svg", SHIMMY_ERR_INVALID, "spectrogram: no finite data");
    sp.nt = 1;
    expect_bad(&f, "sp1.svg", SHIMMY_ERR_INVALID, "1 x 2 bins (at least 2 x 2 needed)");

    report_polar p = {0};
    f = report_figure_polar(&p);
    expect_bad(&f, "p.svg", SHIMMY_ERR_INVALID, "nothing to draw");
    report_circle bad_circle = {0.0, 0.0, -1.0, "λ = 20a", 1, -1};
    p.circles = &bad_circle;
    p.ncircles = 1;
    expect_bad(&f, "p2.svg", SHIMMY_ERR_INVALID, "circle 1: centre (0, 0) radius -1");
    p.ncircles = 0;
    double eta[2] = {NAN, NAN}, xi[2] = {10, 20};
    p.eta_over_a = eta;
    p.xi_deg = xi;
    p.npoints = 2;
    expect_bad(&f, "p3.svg", SHIMMY_ERR_INVALID, "no finite point (all 2 are NaN)");
    double eta_ok[2] = {1.0, 2.0};
    int grp[2] = {0, 1};
    p.eta_over_a = eta_ok;
    p.group = grp;
    p.ngroups = 2; /* groups need their labels */
    expect_bad(&f, "p4.svg", SHIMMY_ERR_INVALID, "polar plot: 2 groups (1..12, with labels)");
    const char *glab[2] = {"shimmy", ""};
    p.group_labels = glab;
    expect_bad(&f, "p5.svg", SHIMMY_ERR_INVALID, "group 2: label");
    p.group = NULL;
    p.ngroups = 0;
    p.group_labels = NULL;

    const char *labels[1] = {"segel"};
    double v[1] = {0.5};
    report_bars b = {NULL, NULL, labels, v, 1, NAN, NAN, -1};
    f = report_figure_bars(&b);
    expect_bad(&f, "b.svg", SHIMMY_ERR_INVALID, "bar chart: x label is missing");

    char longlabel[REPORT_MAX_LABEL + 10];
    memset(longlabel, 'x', sizeof longlabel - 1);
    longlabel[sizeof longlabel - 1] = '\0';
    b.xlabel = longlabel;
    expect_bad(&f, "b2.svg", SHIMMY_ERR_INVALID, "x label is 209 bytes long (at most 199)");

    report_figure small = sample_polar();
    small.width_mm = 60.0;
    expect_bad(&small, "small.svg", SHIMMY_ERR_INVALID,
               "figure width 60 mm (expected 0 or 120 to 400)");
    small = sample_bars();
    small.png_dpi = 1000.0;
    expect_bad(&small, "dpi.png", SHIMMY_ERR_INVALID, "PNG resolution 1000 dpi");

    assert_int_equal(report_figure_render(NULL, "x.svg", NULL, 0), SHIMMY_ERR_INVALID);
}

/* Text with PLplot's escape character and markup-like characters is drawn
 * literally (pdftotext finds it). */
static void special_characters_are_literal(void **state)
{
    (void)state;
    const char *labels[2] = {"#1 <model> & co", "ψ/λ 50% \"q\""};
    double v[2] = {0.25, 0.75};
    report_bars b = {"Title #gh <b>", "fraction #", labels, v, 2, NAN, NAN, 1};
    render_all("special", report_figure_bars(&b),
               "'#1 <model> & co' 'ψ/λ 50% \"q\"' 'Title #gh <b>' 0.8");
}

int test_report_figures(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(timeseries_renders),
        cmocka_unit_test(characteristics_render),
        cmocka_unit_test(spectrogram_renders),
        cmocka_unit_test(polar_renders),
        cmocka_unit_test(bars_render),
        cmocka_unit_test(figures_are_independent),
        cmocka_unit_test(failure_keeps_previous_file),
        cmocka_unit_test(plplot_exit_is_caught),
        cmocka_unit_test(bad_inputs_are_reported),
        cmocka_unit_test(special_characters_are_literal),
    };
    return cmocka_run_group_tests_name("report/figures", tests, setup, teardown);
}
