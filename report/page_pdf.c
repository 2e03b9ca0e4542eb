/*
 * page_pdf.c - the PDF back end of report documents: A4 pages drawn with
 * cairo, text laid out with pango, figures drawn by PLplot's extcairo device
 * straight into the page's cairo context (so they stay vector).
 *
 * Layout works top-down with a cursor y (points from the top of the page).
 * Text flows line by line over page breaks; tables repeat their header on a
 * new page; figures and the verdict box are never split.
 */
#include "report/report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo-pdf.h>
#include <cairo.h>
#include <pango/pangocairo.h>

#define PAGE_W 595.2756 /* A4 in points */
#define PAGE_H 841.8898
#define MARGIN 56.6929  /* 20 mm */
#define TEXT_W (PAGE_W - 2.0 * MARGIN)
#define BOTTOM (PAGE_H - MARGIN)
#define FONT "DejaVu Sans, Sans"
#define PT_PER_MM (72.0 / 25.4)
#define MAX_COLS 20

struct rp_pdf {
    shimmy_afile af;
    cairo_surface_t *surface; /* the PDF */
    cairo_t *cr;              /* draws the current page's recording */
    /* Each page is drawn into a cairo recording surface and replayed into
     * the PDF at the end, when the number of pages is known ("page N of
     * M"); the replay keeps text and vectors as they are. */
    cairo_surface_t *rec;     /* the current page's recording */
    cairo_surface_t **done;   /* finished pages' recordings (owned) */
    size_t n_done, cap_done;
    int oom;
    double y;         /* cursor, points from the top */
    size_t page;      /* current page (1-based); 0 before the first */
    int page_empty;   /* nothing drawn on the current page yet */
    char *footer;     /* document title for the footer, owned */
    int write_failed;
};

static cairo_status_t write_cb(void *closure, const unsigned char *data, unsigned int length)
{
    rp_pdf *d = closure;
    if (fwrite(data, 1, length, d->af.fp) != length) {
        d->write_failed = 1;
        return CAIRO_STATUS_WRITE_ERROR;
    }
    return CAIRO_STATUS_SUCCESS;
}

rp_pdf *rp_pdf_open(const char *path, shimmy_status *st, char *err, size_t errlen)
{
    rp_pdf *d = calloc(1, sizeof *d);
    if (d == NULL) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
        return NULL;
    }
    if ((*st = shimmy_afile_open(&d->af, path, err, errlen)) != SHIMMY_OK) {
        free(d);
        return NULL;
    }
    d->surface = cairo_pdf_surface_create_for_stream(write_cb, d, PAGE_W, PAGE_H);
    cairo_rectangle_t ext = {0, 0, PAGE_W, PAGE_H};
    d->rec = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &ext);
    d->cr = cairo_create(d->rec);
    if (cairo_status(d->cr) != CAIRO_STATUS_SUCCESS) {
        cairo_status_t cs = cairo_status(d->cr);
        *st = shimmy_errf(err, errlen,
                          cs == CAIRO_STATUS_NO_MEMORY ? SHIMMY_ERR_NOMEM : SHIMMY_ERR_IO,
                          "%s: cairo: %s", path, cairo_status_to_string(cs));
        rp_pdf_abort(d);
        return NULL;
    }
    cairo_pdf_surface_set_metadata(d->surface, CAIRO_PDF_METADATA_CREATOR,
                                   "shimmy " SHIMMY_VERSION);
    d->y = MARGIN;
    return d;
}

/* ---- text ---- */

static PangoLayout *layout_new(rp_pdf *d, double size_pt, int bold, int italic, double width,
                               PangoAlignment align)
{
    PangoLayout *l = pango_cairo_create_layout(d->cr);
    /* points are the user unit of the PDF surface: lay text out at 72 dpi */
    pango_cairo_context_set_resolution(pango_layout_get_context(l), 72.0);
    pango_layout_context_changed(l);
    PangoFontDescription *fd = pango_font_description_from_string(FONT);
    pango_font_description_set_size(fd, (gint)lround(size_pt * PANGO_SCALE));
    if (bold)
        pango_font_description_set_weight(fd, PANGO_WEIGHT_BOLD);
    if (italic)
        pango_font_description_set_style(fd, PANGO_STYLE_ITALIC);
    pango_layout_set_font_description(l, fd);
    pango_font_description_free(fd);
    if (width > 0.0) {
        pango_layout_set_width(l, (int)lround(width * PANGO_SCALE));
        pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
    }
    pango_layout_set_alignment(l, align);
    return l;
}

static double layout_height(PangoLayout *l)
{
    int w, h;
    pango_layout_get_size(l, &w, &h);
    return (double)h / PANGO_SCALE;
}

static double layout_width(PangoLayout *l)
{
    int w, h;
    pango_layout_get_size(l, &w, &h);
    return (double)w / PANGO_SCALE;
}

static void set_text(PangoLayout *l, const char *text)
{
    pango_layout_set_text(l, text != NULL ? text : "", -1);
}

/* ---- pages ---- */

static void footer(rp_pdf *d, size_t page, size_t pages)
{
    char num[48];
    snprintf(num, sizeof num, "page %zu of %zu", page, pages);
    cairo_set_source_rgb(d->cr, 0.35, 0.35, 0.35);
    PangoLayout *l = layout_new(d, 8.0, 0, 0, TEXT_W, PANGO_ALIGN_LEFT);
    set_text(l, d->footer != NULL ? d->footer : "shimmy report");
    cairo_move_to(d->cr, MARGIN, PAGE_H - 0.6 * MARGIN);
    pango_cairo_show_layout(d->cr, l);
    pango_layout_set_alignment(l, PANGO_ALIGN_RIGHT);
    set_text(l, num);
    cairo_move_to(d->cr, MARGIN, PAGE_H - 0.6 * MARGIN);
    pango_cairo_show_layout(d->cr, l);
    g_object_unref(l);
    cairo_set_source_rgb(d->cr, 0, 0, 0);
}

/* Keeps the current page's recording and starts a new one. */
static void store_page(rp_pdf *d)
{
    if (d->n_done == d->cap_done) {
        size_t cap = d->cap_done ? 2 * d->cap_done : 16;
        cairo_surface_t **p = realloc(d->done, cap * sizeof *p);
        if (p == NULL) {
            d->oom = 1;
            return;
        }
        d->done = p;
        d->cap_done = cap;
    }
    d->done[d->n_done++] = cairo_surface_reference(d->rec);
    cairo_destroy(d->cr);
    cairo_surface_destroy(d->rec);
    cairo_rectangle_t ext = {0, 0, PAGE_W, PAGE_H};
    d->rec = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &ext);
    d->cr = cairo_create(d->rec);
}

static void new_page(rp_pdf *d)
{
    if (d->page > 0)
        store_page(d);
    d->page++;
    d->y = MARGIN;
    d->page_empty = 1;
}

/* Makes room for h points (a new page unless the page is empty). */
static void need(rp_pdf *d, double h)
{
    if (d->page == 0 || (d->y + h > BOTTOM && !d->page_empty))
        new_page(d);
}

/* Draws a layout at x, flowing its lines over page breaks, never a line
 * split, and never one line of a paragraph alone on a page (no widow or
 * orphan: a break moves one more line along, a block of up to four lines
 * moves whole). */
static void flow(rp_pdf *d, PangoLayout *l, double x)
{
    int n = pango_layout_get_line_count(l);
    double *ltop = malloc((size_t)(n > 0 ? n : 1) * 2 * sizeof *ltop);
    double *lbot = ltop != NULL ? ltop + (n > 0 ? n : 1) : NULL;
    if (ltop == NULL)
        d->oom = 1; /* drawn without the widow rule; the document then fails */
    if (ltop != NULL) {
        PangoLayoutIter *pre = pango_layout_get_iter(l);
        int k = 0;
        do {
            PangoRectangle lg;
            pango_layout_iter_get_line_extents(pre, NULL, &lg);
            if (k < n) {
                ltop[k] = (double)lg.y / PANGO_SCALE;
                lbot[k] = (double)(lg.y + lg.height) / PANGO_SCALE;
            }
            k++;
        } while (pango_layout_iter_next_line(pre));
        pango_layout_iter_free(pre);
    }
    if (d->page == 0)
        new_page(d);
    if (n <= 4 && d->y + layout_height(l) > BOTTOM && !d->page_empty)
        new_page(d);
    PangoLayoutIter *it = pango_layout_get_iter(l);
    double shift = 0.0; /* layout y (points) at the top of the current page part */
    int line = 0;
    do {
        PangoRectangle logical;
        pango_layout_iter_get_line_extents(it, NULL, &logical);
        double top = (double)logical.y / PANGO_SCALE;
        double bottom = (double)(logical.y + logical.height) / PANGO_SCALE;
        if (d->page == 0)
            new_page(d);
        int brk = d->y + bottom - shift > BOTTOM && !d->page_empty;
        /* the first line alone at the bottom of a page, or the next line
         * (the last) alone at the top of the next: break here instead */
        if (!brk && ltop != NULL && line + 1 < n && d->y + lbot[line + 1] - shift > BOTTOM &&
            (line == 0 || line + 2 == n) && n >= 2 && !d->page_empty)
            brk = 1;
        if (brk) {
            new_page(d);
            shift = top;
        }
        line++;
        int baseline = pango_layout_iter_get_baseline(it);
        cairo_move_to(d->cr, x + (double)logical.x / PANGO_SCALE,
                      d->y + (double)baseline / PANGO_SCALE - shift);
        pango_cairo_show_layout_line(d->cr, pango_layout_iter_get_line_readonly(it));
        d->page_empty = 0;
    } while (pango_layout_iter_next_line(it));
    d->y += layout_height(l) - shift;
    pango_layout_iter_free(it);
    free(ltop);
}

/* ---- blocks ---- */

shimmy_status rp_pdf_title(rp_pdf *d, const char *title, const report_kv *items, size_t n)
{
    free(d->footer);
    d->footer = shimmy_strdup(title);
    if (d->footer == NULL)
        return SHIMMY_ERR_NOMEM;
    cairo_pdf_surface_set_metadata(d->surface, CAIRO_PDF_METADATA_TITLE, title);
    need(d, 60.0);
    PangoLayout *l = layout_new(d, 18.0, 1, 0, TEXT_W, PANGO_ALIGN_LEFT);
    set_text(l, title);
    flow(d, l, MARGIN);
    g_object_unref(l);
    d->y += 6.0;
    /* key column as wide as the widest key */
    double kw = 0.0;
    PangoLayout *k = layout_new(d, 9.5, 1, 0, 0.0, PANGO_ALIGN_LEFT);
    for (size_t i = 0; i < n; i++) {
        set_text(k, items[i].key);
        kw = fmax(kw, layout_width(k));
    }
    kw = fmin(kw + 10.0, 0.4 * TEXT_W);
    PangoLayout *v = layout_new(d, 9.5, 0, 0, TEXT_W - kw, PANGO_ALIGN_LEFT);
    pango_layout_set_width(k, (int)lround((kw - 6.0) * PANGO_SCALE));
    for (size_t i = 0; i < n; i++) {
        set_text(k, items[i].key);
        set_text(v, items[i].value);
        double h = fmax(layout_height(k), layout_height(v));
        need(d, h);
        cairo_move_to(d->cr, MARGIN, d->y);
        pango_cairo_show_layout(d->cr, k);
        cairo_move_to(d->cr, MARGIN + kw, d->y);
        pango_cairo_show_layout(d->cr, v);
        d->page_empty = 0;
        d->y += h + 1.5;
    }
    g_object_unref(k);
    g_object_unref(v);
    d->y += 4.0;
    cairo_set_line_width(d->cr, 0.8);
    cairo_move_to(d->cr, MARGIN, d->y);
    cairo_line_to(d->cr, MARGIN + TEXT_W, d->y);
    cairo_stroke(d->cr);
    d->y += 10.0;
    return SHIMMY_OK;
}

shimmy_status rp_pdf_heading(rp_pdf *d, int level, const char *text)
{
    double size = level == 1 ? 14.0 : 11.5;
    PangoLayout *l = layout_new(d, size, 1, 0, TEXT_W, PANGO_ALIGN_LEFT);
    set_text(l, text);
    double before = d->page_empty || d->page == 0 ? 0.0 : (level == 1 ? 10.0 : 6.0);
    /* keep with the next block: demand room for a few lines more */
    need(d, before + layout_height(l) + 60.0);
    if (!d->page_empty)
        d->y += before;
    flow(d, l, MARGIN);
    g_object_unref(l);
    d->y += level == 1 ? 5.0 : 3.0;
    return SHIMMY_OK;
}

shimmy_status rp_pdf_paragraph(rp_pdf *d, const char *text)
{
    PangoLayout *l = layout_new(d, 10.0, 0, 0, TEXT_W, PANGO_ALIGN_LEFT);
    set_text(l, text);
    pango_layout_set_spacing(l, (int)(1.5 * PANGO_SCALE));
    flow(d, l, MARGIN);
    g_object_unref(l);
    d->y += 7.0;
    return SHIMMY_OK;
}

shimmy_status rp_pdf_verdict(rp_pdf *d, const char *verdict, const char *reasons)
{
    const double pad = 9.0, inner = TEXT_W - 2.0 * pad;
    PangoLayout *w = layout_new(d, 14.0, 1, 0, inner, PANGO_ALIGN_LEFT);
    char *word = g_markup_escape_text(verdict, -1);
    char *markup = g_strdup_printf("<span weight=\"normal\" size=\"small\">Verdict:</span>  %s",
                                   word);
    pango_layout_set_markup(w, markup, -1);
    g_free(markup);
    g_free(word);
    PangoLayout *r = layout_new(d, 10.0, 0, 0, inner, PANGO_ALIGN_LEFT);
    set_text(r, reasons);
    pango_layout_set_spacing(r, (int)(1.5 * PANGO_SCALE));
    int has_reasons = reasons != NULL && reasons[0] != '\0';
    double h = pad + layout_height(w) + (has_reasons ? 4.0 + layout_height(r) : 0.0) + pad;
    need(d, h);
    cairo_rectangle(d->cr, MARGIN, d->y, TEXT_W, h);
    cairo_set_source_rgb(d->cr, 0.93, 0.93, 0.93);
    cairo_fill_preserve(d->cr);
    cairo_set_source_rgb(d->cr, 0, 0, 0);
    cairo_set_line_width(d->cr, 1.6);
    cairo_stroke(d->cr);
    cairo_move_to(d->cr, MARGIN + pad, d->y + pad);
    pango_cairo_show_layout(d->cr, w);
    if (has_reasons) {
        cairo_move_to(d->cr, MARGIN + pad, d->y + pad + layout_height(w) + 4.0);
        pango_cairo_show_layout(d->cr, r);
    }
    g_object_unref(w);
    g_object_unref(r);
    d->page_empty = 0;
    d->y += h + 12.0;
    return SHIMMY_OK;
}

static PangoAlignment pango_align(const report_table *t, size_t j)
{
    report_align a = t->align != NULL ? t->align[j] : j == 0 ? REPORT_ALIGN_LEFT
                                                             : REPORT_ALIGN_RIGHT;
    return a == REPORT_ALIGN_RIGHT ? PANGO_ALIGN_RIGHT
           : a == REPORT_ALIGN_CENTRE ? PANGO_ALIGN_CENTER
                                      : PANGO_ALIGN_LEFT;
}

/* One row of cells (header when cells == t->header); returns its height. */
static double row_layouts(rp_pdf *d, const report_table *t, const char *const *cells,
                          const double *cw, int bold, double size, PangoLayout **out)
{
    const double padx = 4.0, pady = 2.5;
    double h = 0.0;
    for (size_t j = 0; j < t->ncols; j++) {
        out[j] = layout_new(d, size, bold, 0, cw[j] - 2.0 * padx, pango_align(t, j));
        set_text(out[j], cells[j]);
        h = fmax(h, layout_height(out[j]));
    }
    return h + 2.0 * pady;
}

static void row_draw(rp_pdf *d, const report_table *t, const double *cw, PangoLayout **ls,
                     double h, int header)
{
    const double padx = 4.0, pady = 2.5;
    double x = MARGIN, total = 0.0;
    for (size_t j = 0; j < t->ncols; j++)
        total += cw[j];
    if (header) {
        cairo_rectangle(d->cr, MARGIN, d->y, total, h);
        cairo_set_source_rgb(d->cr, 0.94, 0.94, 0.94);
        cairo_fill(d->cr);
        cairo_set_source_rgb(d->cr, 0, 0, 0);
        cairo_set_line_width(d->cr, 0.8);
        cairo_move_to(d->cr, MARGIN, d->y);
        cairo_line_to(d->cr, MARGIN + total, d->y);
        cairo_stroke(d->cr);
    }
    for (size_t j = 0; j < t->ncols; j++) {
        cairo_move_to(d->cr, x + padx, d->y + pady);
        pango_cairo_show_layout(d->cr, ls[j]);
        x += cw[j];
    }
    d->y += h;
    cairo_set_line_width(d->cr, header ? 0.8 : 0.3);
    if (!header)
        cairo_set_source_rgb(d->cr, 0.6, 0.6, 0.6);
    cairo_move_to(d->cr, MARGIN, d->y);
    cairo_line_to(d->cr, MARGIN + total, d->y);
    cairo_stroke(d->cr);
    cairo_set_source_rgb(d->cr, 0, 0, 0);
    d->page_empty = 0;
}

static void free_row(PangoLayout **ls, size_t n)
{
    for (size_t j = 0; j < n; j++)
        g_object_unref(ls[j]);
}

/* Column widths: natural widths, scaled down to the text width if needed. */
/* Width of the widest word of text (a cell never breaks inside a word:
 * "strut_deflection" stays whole). */
static double widest_word(PangoLayout *l, const char *text)
{
    double w = 0.0;
    char word[256];
    const char *p = text ? text : "";
    while (*p) {
        while (*p == ' ')
            p++;
        size_t k = 0;
        while (p[k] && p[k] != ' ')
            k++;
        if (k > 0) {
            size_t m = k < sizeof word - 1 ? k : sizeof word - 1;
            memcpy(word, p, m);
            word[m] = '\0';
            set_text(l, word);
            w = fmax(w, layout_width(l));
        }
        p += k;
    }
    return w;
}

static void column_widths(rp_pdf *d, const report_table *t, double size, double *cw)
{
    PangoLayout *l = layout_new(d, size, 1, 0, 0.0, PANGO_ALIGN_LEFT);
    double sum = 0.0, minw[MAX_COLS];
    for (size_t j = 0; j < t->ncols; j++) {
        set_text(l, t->header[j]);
        cw[j] = layout_width(l);
        minw[j] = widest_word(l, t->header[j]);
        for (size_t i = 0; i < t->nrows; i++) {
            const char *cell = t->cells[i * t->ncols + j];
            set_text(l, cell);
            cw[j] = fmax(cw[j], layout_width(l));
            minw[j] = fmax(minw[j], widest_word(l, cell));
        }
        cw[j] += 8.0 + 2.0;
        minw[j] += 8.0 + 2.0;
        sum += cw[j];
    }
    g_object_unref(l);
    double summin = 0.0;
    for (size_t j = 0; j < t->ncols; j++)
        summin += minw[j];
    if (sum > TEXT_W && summin <= TEXT_W) {
        /* Water-filling above each column's widest word: cap the widest
         * columns at c with sum(max(min(w_j, c), minw_j)) = TEXT_W. */
        double lo = 0.0, hi = TEXT_W;
        for (int it = 0; it < 60; it++) {
            double c = 0.5 * (lo + hi), tot = 0.0;
            for (size_t j = 0; j < t->ncols; j++)
                tot += fmax(fmin(cw[j], c), minw[j]);
            if (tot > TEXT_W)
                hi = c;
            else
                lo = c;
        }
        for (size_t j = 0; j < t->ncols; j++)
            cw[j] = fmax(fmin(cw[j], lo), minw[j]);
        return;
    }
    if (sum > TEXT_W) {
        /* Water-filling: cap the widest columns at the one width c with
         * sum(min(w_j, c)) = TEXT_W, so that only they wrap and narrow
         * columns (names, numbers) keep their words whole. */
        double lo = 0.0, hi = TEXT_W;
        for (int it = 0; it < 60; it++) {
            double c = 0.5 * (lo + hi), tot = 0.0;
            for (size_t j = 0; j < t->ncols; j++)
                tot += fmin(cw[j], c);
            if (tot > TEXT_W)
                hi = c;
            else
                lo = c;
        }
        for (size_t j = 0; j < t->ncols; j++)
            cw[j] = fmin(cw[j], lo);
    }
}

static PangoLayout *caption_layout(rp_pdf *d, const char *label, size_t number,
                                   const char *text)
{
    char head[48];
    snprintf(head, sizeof head, "%s %zu:", label, number);
    char *esc = g_markup_escape_text(text != NULL ? text : "", -1);
    char *markup = g_strdup_printf("<b>%s</b> %s", head, esc);
    PangoLayout *l = layout_new(d, 9.0, 0, 0, TEXT_W, PANGO_ALIGN_LEFT);
    pango_layout_set_markup(l, markup, -1);
    g_free(markup);
    g_free(esc);
    return l;
}

/* A caption above a table: kept with the table's first rows. */
static void caption(rp_pdf *d, const char *label, size_t number, const char *text)
{
    PangoLayout *l = caption_layout(d, label, number, text);
    need(d, layout_height(l) + 40.0);
    flow(d, l, MARGIN);
    g_object_unref(l);
}

static shimmy_status draw_table(rp_pdf *d, const report_table *t, const char *const *header,
                                size_t number, double size)
{
    double cw[MAX_COLS];
    column_widths(d, t, size, cw);
    PangoLayout *hl[MAX_COLS], *rl[MAX_COLS];
    double hh = header != NULL ? row_layouts(d, t, header, cw, 1, size, hl) : 0.0;
    if (number > 0 && t->caption != NULL && t->caption[0] != '\0') {
        caption(d, "Table", number, t->caption);
        d->y += 2.0;
    }
    for (size_t i = 0; i < t->nrows || (i == 0 && t->nrows == 0); i++) {
        double rh = 0.0;
        if (t->nrows > 0)
            rh = row_layouts(d, t, t->cells + i * t->ncols, cw, 0, size, rl);
        int new_page_needed = d->page == 0 || (d->y + hh + rh > BOTTOM && !d->page_empty);
        if (new_page_needed)
            new_page(d);
        if (header != NULL && (i == 0 || new_page_needed))
            row_draw(d, t, cw, hl, hh, 1);
        if (t->nrows > 0) {
            row_draw(d, t, cw, rl, rh, 0);
            free_row(rl, t->ncols);
        }
        if (t->nrows == 0)
            break;
    }
    if (header != NULL)
        free_row(hl, t->ncols);
    d->y += 10.0;
    return SHIMMY_OK;
}

shimmy_status rp_pdf_table(rp_pdf *d, const report_table *t, size_t number)
{
    return draw_table(d, t, t->header, number, t->font_pt > 0.0 ? t->font_pt : 9.0);
}

shimmy_status rp_pdf_kvlist(rp_pdf *d, const report_kv *items, size_t n)
{
    const char **cells = malloc((2 * n + 1) * sizeof *cells);
    if (cells == NULL)
        return SHIMMY_ERR_NOMEM;
    for (size_t i = 0; i < n; i++) {
        cells[2 * i] = items[i].key;
        cells[2 * i + 1] = items[i].value;
    }
    static const report_align align[2] = {REPORT_ALIGN_LEFT, REPORT_ALIGN_LEFT};
    static const char *const none[2] = {"", ""};
    report_table t = {NULL, 2, n, none, cells, align, 0.0};
    shimmy_status st = draw_table(d, &t, NULL, 0, 9.0);
    free(cells);
    return st;
}

shimmy_status rp_pdf_figure(rp_pdf *d, const report_figure *fig, size_t number,
                            const char *cap, char *err, size_t errlen)
{
    double w_mm, h_mm;
    report_figure_size(fig, &w_mm, &h_mm);
    double w = w_mm * PT_PER_MM, h = h_mm * PT_PER_MM;
    double scale = fmin(1.0, TEXT_W / w);
    PangoLayout *cl = caption_layout(d, "Figure", number, cap);
    double cap_h = layout_height(cl);
    double max_h = BOTTOM - MARGIN - cap_h - 6.0;
    if (h * scale > max_h)
        scale = max_h / h;
    need(d, h * scale + 4.0 + cap_h);
    double x = MARGIN + 0.5 * (TEXT_W - w * scale);
    cairo_save(d->cr);
    cairo_translate(d->cr, x, d->y);
    cairo_scale(d->cr, scale, scale);
    cairo_rectangle(d->cr, 0, 0, w, h);
    cairo_clip(d->cr);
    shimmy_status st = rp_figure_cairo(fig, d->cr, err, errlen);
    cairo_restore(d->cr);
    d->page_empty = 0;
    d->y += h * scale + 4.0;
    flow(d, cl, MARGIN);
    g_object_unref(cl);
    d->y += 12.0;
    return st;
}

shimmy_status rp_pdf_page_break(rp_pdf *d)
{
    if (d->page == 0)
        new_page(d);
    if (!d->page_empty)
        new_page(d);
    return SHIMMY_OK;
}

size_t rp_pdf_pages(const rp_pdf *d)
{
    return d->page;
}

static void release(rp_pdf *d)
{
    if (d->cr != NULL)
        cairo_destroy(d->cr);
    if (d->rec != NULL)
        cairo_surface_destroy(d->rec);
    for (size_t i = 0; i < d->n_done; i++)
        cairo_surface_destroy(d->done[i]);
    free(d->done);
    d->done = NULL;
    d->n_done = 0;
    if (d->surface != NULL)
        cairo_surface_destroy(d->surface);
    free(d->footer);
}

shimmy_status rp_pdf_finish(rp_pdf *d, char *err, size_t errlen)
{
    if (d->page == 0)
        new_page(d);
    store_page(d);
    /* replay every page into the PDF with its footer, now that the number
     * of pages is known */
    cairo_t *pdf = cairo_create(d->surface);
    cairo_t *rec_cr = d->cr;
    d->cr = pdf;
    for (size_t i = 0; i < d->n_done; i++) {
        cairo_set_source_surface(pdf, d->done[i], 0, 0);
        cairo_paint(pdf);
        footer(d, i + 1, d->n_done);
        cairo_show_page(pdf);
    }
    d->cr = rec_cr;
    cairo_destroy(pdf);
    cairo_surface_finish(d->surface);
    cairo_status_t cs = cairo_surface_status(d->surface);
    release(d);
    shimmy_status st;
    if (cs == CAIRO_STATUS_SUCCESS && d->oom)
        cs = CAIRO_STATUS_NO_MEMORY;
    if (cs != CAIRO_STATUS_SUCCESS || d->write_failed) {
        st = shimmy_errf(err, errlen,
                         cs == CAIRO_STATUS_NO_MEMORY && !d->write_failed ? SHIMMY_ERR_NOMEM
                                                                          : SHIMMY_ERR_IO,
                         "%s: writing the PDF failed: %s", d->af.path,
                         cairo_status_to_string(cs));
        shimmy_afile_abort(&d->af);
    } else {
        st = shimmy_afile_commit(&d->af, err, errlen);
    }
    free(d);
    return st;
}

void rp_pdf_abort(rp_pdf *d)
{
    if (d == NULL)
        return;
    if (d->surface != NULL)
        cairo_surface_finish(d->surface);
    release(d);
    shimmy_afile_abort(&d->af);
    free(d);
}
