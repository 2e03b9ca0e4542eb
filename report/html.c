/*
 * html.c - the HTML back end of report documents: one self-contained file
 * (inline CSS, figures as inline SVG, no external resource of any kind),
 * print-friendly. Every text is HTML-escaped.
 */
#include "report/report_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct buf {
    char *s;
    size_t len, cap;
    int nomem;
} buf;

struct rp_html {
    char *path;
    char *title;
    buf body;
    size_t pages;
};

static void put_n(buf *b, const char *s, size_t n)
{
    if (b->nomem)
        return;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->len + n + 1)
            cap *= 2;
        char *p = realloc(b->s, cap);
        if (p == NULL) {
            b->nomem = 1;
            return;
        }
        b->s = p;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void put(buf *b, const char *s)
{
    put_n(b, s, strlen(s));
}

static void putf(buf *b, const char *fmt, ...) SHIMMY_PRINTF(2, 3);
static void putf(buf *b, const char *fmt, ...)
{
    char tmp[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (n > 0)
        put_n(b, tmp, (size_t)n < sizeof tmp ? (size_t)n : sizeof tmp - 1);
}

/* Escaped text; newlines become <br> when br is set. */
static void put_text(buf *b, const char *s, int br)
{
    for (const char *p = s != NULL ? s : ""; *p != '\0'; p++) {
        switch (*p) {
        case '&': put(b, "&amp;"); break;
        case '<': put(b, "&lt;"); break;
        case '>': put(b, "&gt;"); break;
        case '"': put(b, "&quot;"); break;
        case '\'': put(b, "&#39;"); break;
        case '\n':
            if (br) {
                put(b, "<br>\n");
                break;
            }
            put_n(b, p, 1);
            break;
        default: put_n(b, p, 1); break;
        }
    }
}

static shimmy_status status_of(const buf *b)
{
    return b->nomem ? SHIMMY_ERR_NOMEM : SHIMMY_OK;
}

rp_html *rp_html_open(const char *path, shimmy_status *st, char *err, size_t errlen)
{
    rp_html *d = calloc(1, sizeof *d);
    if (d == NULL || (d->path = shimmy_strdup(path)) == NULL) {
        free(d);
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
        return NULL;
    }
    /* fail now, not at the end, when the directory is not writable */
    shimmy_afile probe;
    if ((*st = shimmy_afile_open(&probe, path, err, errlen)) != SHIMMY_OK) {
        free(d->path);
        free(d);
        return NULL;
    }
    shimmy_afile_abort(&probe);
    d->pages = 1;
    return d;
}

shimmy_status rp_html_title(rp_html *d, const char *title, const report_kv *items, size_t n)
{
    free(d->title);
    d->title = shimmy_strdup(title);
    if (d->title == NULL)
        return SHIMMY_ERR_NOMEM;
    put(&d->body, "<header class=\"titleblock\">\n<h1>");
    put_text(&d->body, title, 0);
    put(&d->body, "</h1>\n<dl>\n");
    for (size_t i = 0; i < n; i++) {
        put(&d->body, "<dt>");
        put_text(&d->body, items[i].key, 0);
        put(&d->body, "</dt><dd>");
        put_text(&d->body, items[i].value, 1);
        put(&d->body, "</dd>\n");
    }
    put(&d->body, "</dl>\n</header>\n");
    return status_of(&d->body);
}

shimmy_status rp_html_heading(rp_html *d, int level, const char *text)
{
    putf(&d->body, "<h%d>", level + 1);
    put_text(&d->body, text, 0);
    putf(&d->body, "</h%d>\n", level + 1);
    return status_of(&d->body);
}

shimmy_status rp_html_paragraph(rp_html *d, const char *text)
{
    put(&d->body, "<p>");
    put_text(&d->body, text, 1);
    put(&d->body, "</p>\n");
    return status_of(&d->body);
}

shimmy_status rp_html_verdict(rp_html *d, const char *verdict, const char *reasons)
{
    put(&d->body, "<section class=\"verdict\">\n<p class=\"word\"><span>Verdict:</span> ");
    put_text(&d->body, verdict, 0);
    put(&d->body, "</p>\n");
    if (reasons != NULL && reasons[0] != '\0') {
        put(&d->body, "<p>");
        put_text(&d->body, reasons, 1);
        put(&d->body, "</p>\n");
    }
    put(&d->body, "</section>\n");
    return status_of(&d->body);
}

static const char *align_class(const report_table *t, size_t j)
{
    report_align a = t->align != NULL ? t->align[j] : j == 0 ? REPORT_ALIGN_LEFT
                                                             : REPORT_ALIGN_RIGHT;
    return a == REPORT_ALIGN_RIGHT ? " class=\"r\"" : a == REPORT_ALIGN_CENTRE ? " class=\"c\"" : "";
}

shimmy_status rp_html_table(rp_html *d, const report_table *t, size_t number)
{
    if (t->font_pt > 0.0)
        putf(&d->body, "<table id=\"table-%zu\" style=\"font-size:%.2fem\">\n", number,
             0.92 * t->font_pt / 9.0);
    else
        putf(&d->body, "<table id=\"table-%zu\">\n", number);
    if (t->caption != NULL && t->caption[0] != '\0') {
        putf(&d->body, "<caption><b>Table %zu:</b> ", number);
        put_text(&d->body, t->caption, 0);
        put(&d->body, "</caption>\n");
    }
    put(&d->body, "<thead><tr>");
    for (size_t j = 0; j < t->ncols; j++) {
        putf(&d->body, "<th%s>", align_class(t, j));
        put_text(&d->body, t->header[j], 0);
        put(&d->body, "</th>");
    }
    put(&d->body, "</tr></thead>\n<tbody>\n");
    for (size_t i = 0; i < t->nrows; i++) {
        put(&d->body, "<tr>");
        for (size_t j = 0; j < t->ncols; j++) {
            putf(&d->body, "<td%s>", align_class(t, j));
            put_text(&d->body, t->cells[i * t->ncols + j], 1);
            put(&d->body, "</td>");
        }
        put(&d->body, "</tr>\n");
    }
    put(&d->body, "</tbody>\n</table>\n");
    return status_of(&d->body);
}

shimmy_status rp_html_kvlist(rp_html *d, const report_kv *items, size_t n)
{
    put(&d->body, "<table class=\"kv\">\n<tbody>\n");
    for (size_t i = 0; i < n; i++) {
        put(&d->body, "<tr><th scope=\"row\">");
        put_text(&d->body, items[i].key, 0);
        put(&d->body, "</th><td>");
        put_text(&d->body, items[i].value, 1);
        put(&d->body, "</td></tr>\n");
    }
    put(&d->body, "</tbody>\n</table>\n");
    return status_of(&d->body);
}

static int starts(const char *p, const char *s)
{
    return strncmp(p, s, strlen(s)) == 0;
}

char *rp_svg_prefix_ids(const char *svg, const char *prefix)
{
    buf b = {0};
    const char *p = svg;
    if (starts(p, "<?xml")) { /* the prolog is not allowed inside HTML */
        const char *end = strstr(p, "?>");
        p = end != NULL ? end + 2 : p;
        while (*p == '\n' || *p == '\r')
            p++;
    }
    static const char *const marks[] = {" id=\"", "href=\"#", "url(#"};
    while (*p != '\0') {
        size_t m, k = sizeof marks / sizeof marks[0];
        for (m = 0; m < k; m++)
            if (starts(p, marks[m]))
                break;
        if (m < k) {
            put(&b, marks[m]);
            put(&b, prefix);
            p += strlen(marks[m]);
        } else {
            put_n(&b, p, 1);
            p++;
        }
    }
    if (b.nomem || b.s == NULL) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

shimmy_status rp_html_figure(rp_html *d, const report_figure *fig, size_t number,
                             const char *caption, char *err, size_t errlen)
{
    char *svg = NULL;
    size_t len = 0;
    shimmy_status st = rp_figure_svg(fig, d->path, &svg, &len, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    char prefix[32];
    snprintf(prefix, sizeof prefix, "f%zu-", number);
    char *fixed = rp_svg_prefix_ids(svg, prefix);
    free(svg);
    if (fixed == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    putf(&d->body, "<figure id=\"figure-%zu\">\n", number);
    /* cairo's <svg> has width/height in pt and a viewBox: CSS scales it */
    put(&d->body, fixed);
    free(fixed);
    putf(&d->body, "\n<figcaption><b>Figure %zu:</b> ", number);
    put_text(&d->body, caption, 0);
    put(&d->body, "</figcaption>\n</figure>\n");
    if (d->body.nomem)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    return SHIMMY_OK;
}

shimmy_status rp_html_page_break(rp_html *d)
{
    put(&d->body, "<div class=\"pagebreak\"></div>\n");
    d->pages++;
    return status_of(&d->body);
}

size_t rp_html_pages(const rp_html *d)
{
    return d->pages;
}

static const char *const css =
    "body{font-family:\"DejaVu Sans\",\"Helvetica Neue\",Arial,sans-serif;color:#111;"
    "background:#fff;max-width:60em;margin:2em auto;padding:0 1.2em;line-height:1.45}\n"
    "h1{font-size:1.7em;margin:0 0 .3em}h2{font-size:1.3em;margin:1.6em 0 .4em;"
    "border-bottom:1px solid #999}h3{font-size:1.08em;margin:1.2em 0 .3em}\n"
    ".titleblock{border-bottom:2px solid #000;padding-bottom:.6em;margin-bottom:1.2em}\n"
    ".titleblock dl{display:grid;grid-template-columns:max-content auto;gap:.1em 1.2em;"
    "margin:.4em 0}\n.titleblock dt{font-weight:bold}.titleblock dd{margin:0}\n"
    ".verdict{border:2px solid #000;background:#eee;padding:.7em 1em;margin:1em 0 1.4em}\n"
    ".verdict p{margin:.3em 0}.verdict .word{font-size:1.35em;font-weight:bold}\n"
    ".verdict .word span{font-size:.7em;font-weight:normal}\n"
    "table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.92em}\n"
    "th,td{padding:.25em .7em;border-bottom:1px solid #bbb;vertical-align:top}\n"
    "thead th{border-top:2px solid #000;border-bottom:2px solid #000;background:#f0f0f0}\n"
    "th{text-align:left}.r{text-align:right}.c{text-align:center}\n"
    "table.kv th{font-weight:normal;color:#333}\n"
    "caption{caption-side:top;text-align:left;padding-bottom:.3em}\n"
    "figure{margin:1.4em 0}figure svg{display:block;max-width:100%;height:auto}\n"
    "figcaption{font-size:.92em;margin-top:.3em}\n"
    ".pagebreak{break-after:page}\n"
    "@media print{body{max-width:none;margin:0;padding:0;font-size:10pt}"
    "figure,table,.verdict{break-inside:avoid}@page{size:A4;margin:20mm}}\n";

shimmy_status rp_html_finish(rp_html *d, char *err, size_t errlen)
{
    shimmy_status st = SHIMMY_OK;
    if (d->body.nomem)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", d->path);
    shimmy_afile af = {0};
    if (st == SHIMMY_OK)
        st = shimmy_afile_open(&af, d->path, err, errlen);
    if (st == SHIMMY_OK) {
        buf head = {0};
        put(&head, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                   "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                   "<meta name=\"generator\" content=\"shimmy " SHIMMY_VERSION "\">\n<title>");
        put_text(&head, d->title != NULL ? d->title : "shimmy report", 0);
        put(&head, "</title>\n<style>\n");
        put(&head, css);
        put(&head, "</style>\n</head>\n<body>\n");
        int ok = !head.nomem && fwrite(head.s, 1, head.len, af.fp) == head.len &&
                 (d->body.len == 0 || fwrite(d->body.s, 1, d->body.len, af.fp) == d->body.len) &&
                 fputs("</body>\n</html>\n", af.fp) >= 0;
        free(head.s);
        if (!ok) {
            st = shimmy_afile_fail(&af, err, errlen);
        } else {
            st = shimmy_afile_commit(&af, err, errlen);
        }
    }
    rp_html_abort(d);
    return st;
}

void rp_html_abort(rp_html *d)
{
    if (d == NULL)
        return;
    free(d->body.s);
    free(d->title);
    free(d->path);
    free(d);
}
