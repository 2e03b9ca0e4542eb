/*
 * Report documents: the same calls make a PDF (page count and text checked
 * with pdfinfo/pdftotext) and a self-contained HTML file (no external
 * reference, unique ids, escaped text); long text and tables flow over
 * pages; bad inputs give clear errors; nothing is left behind on failure.
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "report/report.h"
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

static int shell(const char *fmt, const char *a, const char *b)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, fmt, a, b);
    return system(cmd);
}

static const char *python(void)
{
    const char *py = getenv("PYTHON");
    return py != NULL && py[0] ? py : "/usr/bin/python3";
}

static char *read_all(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    rewind(fp);
    char *s = malloc((size_t)n + 1);
    if (s != NULL && fread(s, 1, (size_t)n, fp) == (size_t)n)
        s[n] = '\0';
    fclose(fp);
    return s;
}

/* pdftotext output of path (owned). */
static char *pdf_text(const char *path)
{
    char out[600];
    snprintf(out, sizeof out, "%s.txt", path);
    if (shell("pdftotext -layout '%s' '%s'", path, out) != 0)
        return NULL;
    return read_all(out);
}

static size_t count_of(const char *hay, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(hay, needle); p != NULL; p = strstr(p + 1, needle))
        n++;
    return n;
}

/* One description written as PDF and HTML. */
static shimmy_status build(const char *path, size_t nrows, size_t nsentences)
{
    char err[SHIMMY_ERRLEN];
    report_doc *d = report_doc_create(path, err, sizeof err);
    if (d == NULL)
        return SHIMMY_ERR_IO;
    shimmy_status st = SHIMMY_OK;
    report_kv kv[2] = {{"Recording", "r<1>.csv"}, {"Gear file", NULL}};
    st |= report_doc_title(d, "Doc test & <title>", kv, 2, err, sizeof err);
    st |= report_doc_verdict(d, "damped", "<script>alert(1)</script> decays at 2.5 1/s",
                             err, sizeof err);
    st |= report_doc_heading(d, 1, "Long text", err, sizeof err);
    size_t cap = nsentences * 64 + 64, len = 0;
    char *text = malloc(cap);
    for (size_t i = 0; i < nsentences; i++)
        len += (size_t)snprintf(text + len, cap - len,
                                "Sentence number %zu of the flowing paragraph. ", i + 1);
    st |= report_doc_paragraph(d, text, err, sizeof err);
    free(text);
    const char *hdr[3] = {"window", "f (Hz)", "xi (deg)"};
    char **cells = calloc(nrows * 3, sizeof *cells);
    for (size_t i = 0; i < nrows * 3; i++) {
        cells[i] = malloc(32);
        snprintf(cells[i], 32, i % 3 == 0 ? "w%zu" : "%zu.5", i / 3 + 1);
    }
    report_align al[3] = {REPORT_ALIGN_LEFT, REPORT_ALIGN_RIGHT, REPORT_ALIGN_CENTRE};
    report_table t = {"Windows.", 3, nrows, hdr, (const char *const *)cells, al, 0.0};
    st |= report_doc_table(d, &t, err, sizeof err);
    for (size_t i = 0; i < nrows * 3; i++)
        free(cells[i]);
    free(cells);
    report_figure f = sample_fig215();
    st |= report_doc_figure(d, &f, "Figure 2.15 <again>.", err, sizeof err);
    f = sample_bars();
    st |= report_doc_figure(d, &f, "Bars.", err, sizeof err);
    report_kv settings[1] = {{"threshold", "0.2 1/s"}};
    st |= report_doc_kvlist(d, settings, 1, err, sizeof err);
    if (st != SHIMMY_OK) {
        fprintf(stderr, "%s\n", err);
        report_doc_destroy(d);
        return st;
    }
    st = report_doc_finish(d, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    return st;
}

static int pdf_pages(const char *path)
{
    char out[600];
    snprintf(out, sizeof out, "%s.info", path);
    if (shell("pdfinfo '%s' > '%s'", path, out) != 0)
        return -1;
    char *s = read_all(out);
    const char *p = s != NULL ? strstr(s, "Pages:") : NULL;
    int n = p != NULL ? (int)strtol(p + 6, NULL, 10) : -1;
    free(s);
    return n;
}

static void pdf_flows_text_and_tables(void **state)
{
    (void)state;
    char path[512];
    snprintf(path, sizeof path, "%s/doc.pdf", tmpdir);
    assert_int_equal(build(path, 120, 400), SHIMMY_OK);
    int pages = pdf_pages(path);
    fprintf(stderr, "doc.pdf: %d pages\n", pages);
    assert_true(pages >= 5);
    char *txt = pdf_text(path);
    assert_non_null(txt);
    assert_non_null(strstr(txt, "Doc test & <title>"));
    assert_non_null(strstr(txt, "<script>alert(1)</script> decays"));
    assert_non_null(strstr(txt, "Sentence number 1 of"));
    assert_non_null(strstr(txt, "Sentence number 400 of"));
    assert_non_null(strstr(txt, "Table 1: Windows."));
    assert_non_null(strstr(txt, "w120"));
    assert_non_null(strstr(txt, "Figure 2: Bars."));
    assert_non_null(strstr(txt, "threshold"));
    /* 120 rows do not fit one page: the header repeats */
    assert_true(count_of(txt, "xi (deg)") >= 2);
    /* every page has its number */
    char num[32];
    snprintf(num, sizeof num, "page %d", pages);
    assert_non_null(strstr(txt, num));
    free(txt);
}

static void html_is_self_contained_and_escaped(void **state)
{
    (void)state;
    char path[512];
    snprintf(path, sizeof path, "%s/doc.html", tmpdir);
    assert_int_equal(build(path, 5, 3), SHIMMY_OK);
    assert_int_equal(shell("%s tests/report/check_outputs.py html '%s' 2", python(), path), 0);
    char *html = read_all(path);
    assert_non_null(html);
    assert_null(strstr(html, "<script"));
    assert_non_null(strstr(html, "&lt;script&gt;alert(1)&lt;/script&gt; decays"));
    assert_non_null(strstr(html, "<title>Doc test &amp; &lt;title&gt;</title>"));
    assert_non_null(strstr(html, "r&lt;1&gt;.csv"));
    assert_non_null(strstr(html, "<b>Figure 1:</b> Figure 2.15 &lt;again&gt;."));
    assert_non_null(strstr(html, "<td class=\"c\">1.5</td>"));
    assert_null(strstr(html, "<?xml"));
    free(html);
}

static size_t entries(const char *dir)
{
    DIR *d = opendir(dir);
    size_t n = 0;
    struct dirent *e;
    while (d != NULL && (e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    if (d != NULL)
        closedir(d);
    return n;
}

static void pages_and_page_breaks(void **state)
{
    (void)state;
    char path[512], err[SHIMMY_ERRLEN];
    snprintf(path, sizeof path, "%s/breaks.pdf", tmpdir);
    report_doc *d = report_doc_create(path, err, sizeof err);
    assert_non_null(d);
    assert_int_equal(report_doc_page_break(d, err, sizeof err), SHIMMY_OK); /* empty: no-op */
    assert_int_equal(report_doc_paragraph(d, "one", err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_doc_page_break(d, err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_doc_page_break(d, err, sizeof err), SHIMMY_OK); /* still empty */
    assert_int_equal(report_doc_paragraph(d, "two", err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_doc_page_break(d, err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_doc_heading(d, 2, "three", err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_doc_pages(d), 3);
    assert_int_equal(report_doc_finish(d, err, sizeof err), SHIMMY_OK);
    assert_int_equal(pdf_pages(path), 3);
}

static void bad_documents_are_reported(void **state)
{
    (void)state;
    char path[512], err[SHIMMY_ERRLEN];
    snprintf(path, sizeof path, "%s/report.docx", tmpdir);
    assert_null(report_doc_create(path, err, sizeof err));
    fprintf(stderr, "expected error: %s\n", err);
    assert_non_null(strstr(err, "unknown report format '.docx' (expected .pdf or .html)"));
    assert_null(report_doc_create("/nonexistent-dir/for/sure/r.pdf", err, sizeof err));
    fprintf(stderr, "expected error: %s\n", err);
    assert_non_null(strstr(err, "/nonexistent-dir/for/sure/r.pdf"));
    assert_null(report_doc_create("/nonexistent-dir/for/sure/r.html", err, sizeof err));
    assert_non_null(strstr(err, "/nonexistent-dir/for/sure/r.html"));

    char dir[256];
    snprintf(dir, sizeof dir, "%.200s/bad", tmpdir);
    assert_int_equal(mkdir(dir, 0755), 0);
    static const char *const exts[2] = {"pdf", "html"};
    for (int e = 0; e < 2; e++) {
        snprintf(path, sizeof path, "%s/r.%s", dir, exts[e]);
        report_doc *d = report_doc_create(path, err, sizeof err);
        assert_non_null(d);
        assert_int_equal(report_doc_heading(d, 3, "x", err, sizeof err), SHIMMY_ERR_INVALID);
        assert_non_null(strstr(err, "heading level 3 (expected 1 or 2)"));
        assert_int_equal(report_doc_paragraph(d, NULL, err, sizeof err), SHIMMY_ERR_INVALID);
        assert_non_null(strstr(err, "paragraph is missing"));
        report_table t = {NULL, 0, 0, NULL, NULL, NULL, 0.0};
        assert_int_equal(report_doc_table(d, &t, err, sizeof err), SHIMMY_ERR_INVALID);
        assert_non_null(strstr(err, "table needs 1 to 20 columns"));
        const char *hdr[1] = {"h"}, *cells[1] = {"c"};
        report_align al[1] = {(report_align)7};
        report_table t2 = {NULL, 1, 1, hdr, cells, al, 0.0};
        assert_int_equal(report_doc_table(d, &t2, err, sizeof err), SHIMMY_ERR_INVALID);
        assert_non_null(strstr(err, "column 1: unknown alignment 7"));
        report_table t3 = {NULL, 1, 1, hdr, cells, NULL, 3.0};
        assert_int_equal(report_doc_table(d, &t3, err, sizeof err), SHIMMY_ERR_INVALID);
        assert_non_null(strstr(err, "table font size 3 pt"));
        report_kv kv[1] = {{NULL, "v"}};
        assert_int_equal(report_doc_kvlist(d, kv, 1, err, sizeof err), SHIMMY_ERR_INVALID);
        assert_non_null(strstr(err, "item key is missing"));
        /* an invalid figure is refused; the document stays usable */
        report_bars bad = {0};
        report_figure f = report_figure_bars(&bad);
        assert_int_equal(report_doc_figure(d, &f, "c", err, sizeof err), SHIMMY_ERR_INVALID);
        fprintf(stderr, "expected error: %s\n", err);
        assert_non_null(strstr(err, "figure 1: bar chart"));
        f = sample_bars();
        assert_int_equal(report_doc_figure(d, &f, "ok", err, sizeof err), SHIMMY_OK);
        assert_int_equal(report_doc_finish(d, err, sizeof err), SHIMMY_OK);
        char *body = e == 0 ? pdf_text(path) : read_all(path);
        assert_non_null(body);
        assert_non_null(strstr(body, e == 0 ? "Figure 1: ok" : "<b>Figure 1:</b> ok"));
        free(body);
        if (e == 0) { /* the text file of pdf_text */
            char txt[600];
            snprintf(txt, sizeof txt, "%s.txt", path);
            unlink(txt);
        }
        unlink(path);
    }
    /* abandoned documents leave nothing behind */
    for (int e = 0; e < 2; e++) {
        snprintf(path, sizeof path, "%s/gone.%s", dir, exts[e]);
        report_doc *d = report_doc_create(path, err, sizeof err);
        assert_non_null(d);
        assert_int_equal(report_doc_paragraph(d, "text", err, sizeof err), SHIMMY_OK);
        report_doc_destroy(d);
    }
    assert_int_equal(entries(dir), 0);
    report_doc_destroy(NULL);
    assert_int_equal(report_doc_finish(NULL, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_int_equal(report_doc_pages(NULL), 0);
}

static void svg_ids_are_prefixed(void **state)
{
    (void)state;
    /* through the public result: two identical figures in one page */
    char path[512], err[SHIMMY_ERRLEN];
    snprintf(path, sizeof path, "%s/twice.html", tmpdir);
    report_doc *d = report_doc_create(path, err, sizeof err);
    assert_non_null(d);
    report_figure f = sample_spectrogram();
    assert_int_equal(report_doc_figure(d, &f, "a", err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_doc_figure(d, &f, "b", err, sizeof err), SHIMMY_OK);
    assert_int_equal(report_doc_finish(d, err, sizeof err), SHIMMY_OK);
    assert_int_equal(shell("%s tests/report/check_outputs.py html '%s' 2", python(), path), 0);
    char *html = read_all(path);
    assert_non_null(html);
    assert_non_null(strstr(html, "id=\"f1-"));
    assert_non_null(strstr(html, "id=\"f2-"));
    assert_non_null(strstr(html, "href=\"#f2-"));
    free(html);
}

int test_report_doc(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pdf_flows_text_and_tables),
        cmocka_unit_test(html_is_self_contained_and_escaped),
        cmocka_unit_test(pages_and_page_breaks),
        cmocka_unit_test(bad_documents_are_reported),
        cmocka_unit_test(svg_ids_are_prefixed),
    };
    return cmocka_run_group_tests_name("report/doc", tests, setup, teardown);
}
