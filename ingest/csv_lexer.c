/* csv_lexer.c - field splitting for the CSV reader, done by libcsv: quotes,
 * doubled quotes, delimiters inside quotes, line ends inside quotes, LF, CRLF
 * and CR-only line ends, blank lines, and trimming of the spaces around
 * unquoted fields (spaces after delimiters). This file only adds line
 * numbers: it hands libcsv one line at a time, so that every field and row
 * callback knows the line it ends on, for error messages. */
#include "ingest/csv_internal.h"

#include <string.h>

static void lexer_field(void *field, size_t len, void *data)
{
    ingest_csv_lexer *lx = data;
    size_t col = lx->col++;
    if (lx->on_field != NULL)
        lx->on_field(lx->ctx, field != NULL ? field : "", len, col, lx->field_line);
    lx->field_line = lx->line; /* the next field starts after this delimiter */
}

static void lexer_row(int c, void *data)
{
    ingest_csv_lexer *lx = data;
    (void)c;
    size_t n = lx->col;
    lx->col = 0;
    if (lx->on_row != NULL)
        lx->on_row(lx->ctx, n, lx->row_line);
}

shimmy_status ingest_csv_lexer_init(ingest_csv_lexer *lx, unsigned char delim,
                                    unsigned char term, size_t first_line,
                                    ingest_csv_field_fn on_field,
                                    ingest_csv_row_fn on_row, void *ctx)
{
    memset(lx, 0, sizeof *lx);
    /* CSV_APPEND_NULL: fields arrive NUL-terminated (strtod fallback).
     * Not CSV_STRICT: a stray quote inside an unquoted field is kept as a
     * character, as spreadsheet programs do. */
    if (csv_init(&lx->parser, CSV_APPEND_NULL) != 0)
        return SHIMMY_ERR_NOMEM;
    csv_set_delim(&lx->parser, delim);
    lx->on_field = on_field;
    lx->on_row = on_row;
    lx->ctx = ctx;
    lx->term = term;
    lx->line = first_line;
    lx->row_line = first_line;
    lx->field_line = first_line;
    lx->initialised = 1;
    return SHIMMY_OK;
}

shimmy_status ingest_csv_lexer_feed(ingest_csv_lexer *lx, const char *buf, size_t n,
                                    size_t *consumed)
{
    size_t pos = 0;
    while (pos < n && !lx->stop) {
        const char *eol = memchr(buf + pos, lx->term, n - pos);
        size_t len = eol != NULL ? (size_t)(eol - (buf + pos)) + 1 : n - pos;
        /* Between rows (libcsv's state 0, ROW_NOT_BEGUN): the next row
         * starts on this line, or on a later one if this one is blank. */
        if (lx->parser.pstate == 0 && lx->col == 0)
            lx->row_line = lx->line;
        /* States 0 and 1 (ROW_NOT_BEGUN, FIELD_NOT_BEGUN): no field is open,
         * so the next one starts on this line (or later). */
        if (lx->parser.pstate <= 1)
            lx->field_line = lx->line;
        if (csv_parse(&lx->parser, buf + pos, len, lexer_field, lexer_row, lx) != len) {
            if (consumed != NULL)
                *consumed = pos;
            return SHIMMY_ERR_NOMEM; /* libcsv fails only when out of memory */
        }
        pos += len;
        if (eol != NULL)
            lx->line++;
    }
    if (consumed != NULL)
        *consumed = pos;
    return SHIMMY_OK;
}

shimmy_status ingest_csv_lexer_finish(ingest_csv_lexer *lx)
{
    /* csv_fini delivers a last row that has no final line end; such a row
     * ends on the line being fed, which line counting already passed if
     * the input ended with a line end (then there is no pending row). */
    return csv_fini(&lx->parser, lexer_field, lexer_row, lx) == 0 ? SHIMMY_OK
                                                                  : SHIMMY_ERR_NOMEM;
}

void ingest_csv_lexer_release(ingest_csv_lexer *lx)
{
    if (lx != NULL && lx->initialised) {
        csv_free(&lx->parser);
        lx->initialised = 0;
    }
}
