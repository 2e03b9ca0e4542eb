/*
 * doc.c - the document API: argument checks, numbering of figures and
 * tables, and dispatch to the PDF (page_pdf.c) or HTML (html.c) back end.
 */
#include "report/report_internal.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAX_TEXT 100000 /* bytes of one paragraph or cell */
#define MAX_COLS 20

struct report_doc {
    rp_pdf *pdf;   /* exactly one of pdf, html */
    rp_html *html;
    char *path;
    size_t nfigures, ntables;
    int failed;    /* a drawing step failed: finish refuses */
    char fail_msg[SHIMMY_ERRLEN];
};

report_doc *report_doc_create(const char *path, char *err, size_t errlen)
{
    report_doc *d = NULL;
    report_doc_open(path, &d, err, errlen);
    return d;
}

static report_doc *doc_open(const char *path, shimmy_status *st, char *err, size_t errlen)
{
    *st = SHIMMY_ERR_INVALID;
    if (path == NULL || path[0] == '\0') {
        shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "no output path for the report");
        return NULL;
    }
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    if (slash != NULL && dot != NULL && dot < slash)
        dot = NULL;
    int pdf = dot != NULL && strcasecmp(dot, ".pdf") == 0;
    int html = dot != NULL && (strcasecmp(dot, ".html") == 0 || strcasecmp(dot, ".htm") == 0);
    if (!pdf && !html) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                          "%s: unknown report format '%s' (expected .pdf or .html)", path,
                          dot != NULL ? dot : "");
        return NULL;
    }
    report_doc *d = calloc(1, sizeof *d);
    if (d == NULL || (d->path = shimmy_strdup(path)) == NULL) {
        free(d);
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
        return NULL;
    }
    if (pdf)
        d->pdf = rp_pdf_open(path, st, err, errlen);
    else
        d->html = rp_html_open(path, st, err, errlen);
    if (d->pdf == NULL && d->html == NULL) {
        free(d->path);
        free(d);
        return NULL;
    }
    *st = SHIMMY_OK;
    return d;
}

shimmy_status report_doc_open(const char *path, report_doc **out, char *err, size_t errlen)
{
    shimmy_status st;
    *out = doc_open(path, &st, err, errlen);
    return st;
}

static shimmy_status check_doc(const report_doc *d, char *err, size_t errlen)
{
    if (d == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "no report document");
    return SHIMMY_OK;
}

static shimmy_status check_str(const report_doc *d, const char *what, const char *s,
                               int required, char *err, size_t errlen)
{
    if (s == NULL || s[0] == '\0') {
        if (required)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: %s is missing", d->path,
                               what);
        return SHIMMY_OK;
    }
    if (strlen(s) > MAX_TEXT)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: %s is longer than %d bytes",
                           d->path, what, MAX_TEXT);
    return SHIMMY_OK;
}

static shimmy_status nomem(const report_doc *d, shimmy_status st, char *err, size_t errlen)
{
    if (st == SHIMMY_OK)
        return st;
    return shimmy_errf(err, errlen, st, "%s: %s", d->path, shimmy_status_str(st));
}

static shimmy_status check_kv(const report_doc *d, const report_kv *items, size_t n,
                              char *err, size_t errlen)
{
    if (n > 0 && items == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: %zu items but no array",
                           d->path, n);
    for (size_t i = 0; i < n; i++)
        if (check_str(d, "item key", items[i].key, 1, err, errlen) ||
            check_str(d, "item value", items[i].value, 0, err, errlen))
            return SHIMMY_ERR_INVALID;
    return SHIMMY_OK;
}

shimmy_status report_doc_title(report_doc *d, const char *title, const report_kv *items,
                               size_t nitems, char *err, size_t errlen)
{
    if (check_doc(d, err, errlen) || check_str(d, "title", title, 1, err, errlen) ||
        check_kv(d, items, nitems, err, errlen))
        return SHIMMY_ERR_INVALID;
    return nomem(d, d->pdf ? rp_pdf_title(d->pdf, title, items, nitems)
                           : rp_html_title(d->html, title, items, nitems), err, errlen);
}

shimmy_status report_doc_heading(report_doc *d, int level, const char *text, char *err,
                                 size_t errlen)
{
    if (check_doc(d, err, errlen) || check_str(d, "heading", text, 1, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (level != 1 && level != 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: heading level %d (expected 1 or 2)", d->path, level);
    return nomem(d, d->pdf ? rp_pdf_heading(d->pdf, level, text)
                           : rp_html_heading(d->html, level, text), err, errlen);
}

shimmy_status report_doc_paragraph(report_doc *d, const char *text, char *err, size_t errlen)
{
    if (check_doc(d, err, errlen) || check_str(d, "paragraph", text, 1, err, errlen))
        return SHIMMY_ERR_INVALID;
    return nomem(d, d->pdf ? rp_pdf_paragraph(d->pdf, text) : rp_html_paragraph(d->html, text),
                 err, errlen);
}

shimmy_status report_doc_verdict(report_doc *d, const char *verdict, const char *reasons,
                                 char *err, size_t errlen)
{
    if (check_doc(d, err, errlen) || check_str(d, "verdict", verdict, 1, err, errlen) ||
        check_str(d, "reasons", reasons, 0, err, errlen))
        return SHIMMY_ERR_INVALID;
    return nomem(d, d->pdf ? rp_pdf_verdict(d->pdf, verdict, reasons)
                           : rp_html_verdict(d->html, verdict, reasons), err, errlen);
}

shimmy_status report_doc_table(report_doc *d, const report_table *t, char *err, size_t errlen)
{
    if (check_doc(d, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (t == NULL || t->ncols < 1 || t->ncols > MAX_COLS || t->header == NULL ||
        (t->nrows > 0 && t->cells == NULL))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: table needs 1 to %d columns, a header and its cells", d->path,
                           MAX_COLS);
    if (check_str(d, "table caption", t->caption, 0, err, errlen))
        return SHIMMY_ERR_INVALID;
    for (size_t j = 0; j < t->ncols; j++)
        if (check_str(d, "table header", t->header[j], 0, err, errlen))
            return SHIMMY_ERR_INVALID;
    for (size_t i = 0; i < t->nrows * t->ncols; i++)
        if (check_str(d, "table cell", t->cells[i], 0, err, errlen))
            return SHIMMY_ERR_INVALID;
    if (t->align != NULL)
        for (size_t j = 0; j < t->ncols; j++)
            if (t->align[j] != REPORT_ALIGN_LEFT && t->align[j] != REPORT_ALIGN_RIGHT &&
                t->align[j] != REPORT_ALIGN_CENTRE)
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "%s: table column %zu: unknown alignment %d", d->path,
                                   j + 1, (int)t->align[j]);
    if (!(t->font_pt == 0.0 || (t->font_pt >= 6.0 && t->font_pt <= 12.0)))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: table font size %g pt (expected 0 or 6 to 12)", d->path,
                           t->font_pt);
    size_t number = ++d->ntables;
    return nomem(d, d->pdf ? rp_pdf_table(d->pdf, t, number) : rp_html_table(d->html, t, number),
                 err, errlen);
}

shimmy_status report_doc_kvlist(report_doc *d, const report_kv *items, size_t nitems,
                                char *err, size_t errlen)
{
    if (check_doc(d, err, errlen) || check_kv(d, items, nitems, err, errlen))
        return SHIMMY_ERR_INVALID;
    return nomem(d, d->pdf ? rp_pdf_kvlist(d->pdf, items, nitems)
                           : rp_html_kvlist(d->html, items, nitems), err, errlen);
}

shimmy_status report_doc_figure(report_doc *d, const report_figure *fig, const char *caption,
                                char *err, size_t errlen)
{
    if (check_doc(d, err, errlen) || check_str(d, "figure caption", caption, 0, err, errlen))
        return SHIMMY_ERR_INVALID;
    shimmy_status st = report_figure_check(fig, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "%s: figure %zu", d->path, d->nfigures + 1);
        return st;
    }
    size_t number = ++d->nfigures;
    st = d->pdf ? rp_pdf_figure(d->pdf, fig, number, caption, err, errlen)
                : rp_html_figure(d->html, fig, number, caption, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "%s: figure %zu", d->path, number);
        if (d->pdf != NULL && !d->failed) { /* the page may hold half a figure */
            d->failed = 1;
            shimmy_errf(d->fail_msg, sizeof d->fail_msg, st, "%s", err != NULL ? err : "");
        }
    }
    return st;
}

shimmy_status report_doc_page_break(report_doc *d, char *err, size_t errlen)
{
    if (check_doc(d, err, errlen))
        return SHIMMY_ERR_INVALID;
    return nomem(d, d->pdf ? rp_pdf_page_break(d->pdf) : rp_html_page_break(d->html), err,
                 errlen);
}

size_t report_doc_pages(const report_doc *d)
{
    if (d == NULL)
        return 0;
    return d->pdf ? rp_pdf_pages(d->pdf) : rp_html_pages(d->html);
}

shimmy_status report_doc_finish(report_doc *d, char *err, size_t errlen)
{
    if (check_doc(d, err, errlen))
        return SHIMMY_ERR_INVALID;
    shimmy_status st;
    if (d->failed) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: not written, a figure failed: %s",
                         d->path, d->fail_msg);
        if (d->pdf)
            rp_pdf_abort(d->pdf);
        else
            rp_html_abort(d->html);
    } else {
        st = d->pdf ? rp_pdf_finish(d->pdf, err, errlen) : rp_html_finish(d->html, err, errlen);
    }
    free(d->path);
    free(d);
    return st;
}

void report_doc_destroy(report_doc *d)
{
    if (d == NULL)
        return;
    if (d->pdf)
        rp_pdf_abort(d->pdf);
    if (d->html)
        rp_html_abort(d->html);
    free(d->path);
    free(d);
}
