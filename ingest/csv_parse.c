/* csv_parse.c - the data rows of a CSV file into one array of doubles per
 * column, with several workers when the file allows it (the byte ranges and
 * pass 1 are in csv_chunk.c).
 *
 * Two passes over the data, each split into byte ranges (chunks) that start
 * at line beginnings, CHUNKS_PER_WORKER per worker, which the workers take
 * in turn from a shared counter (a worker slowed by other load on the
 * machine takes fewer), each reading its range in blocks (ingest_csv_tuning)
 * with pread into the worker's own buffer (memory stays bounded: the file
 * is never held whole; pread costs a quarter of what mapping the file does
 * on a machine where page-table changes are expensive):
 *   1. count: line ends per chunk (an upper bound of its rows, so that the
 *      column arrays are allocated once at their final size), and whether a
 *      quoted field spans a line end (then a split at a line beginning could
 *      fall inside a field, so the parse runs as one chunk);
 *   2. parse: each worker has its own libcsv parser (csv_lexer.c) and writes
 *      its rows at its own offset in the shared column arrays.
 * Column types are decided per chunk and merged in file order afterwards:
 * the first non-empty, non-missing cell of a column decides whether it is
 * numeric or text (csv_reader.c). */
#include "ingest/csv_internal.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { COL_UNDECIDED = 0, COL_NUMERIC, COL_TEXT };

#define TEXT_KEEP 48 /* bytes of a bad cell kept for the message */
#define SHRINK_MIN_ROWS 4096 /* fewer unused rows than this stay allocated */
#define MAX_WORKERS 64
/* Chunks per worker when there are several workers (load balance; each
 * still at least tune->min_chunk_bytes). */
#define CHUNKS_PER_WORKER 4

typedef struct ingest_csv_colstate {
    int state;
    size_t decided_line;      /* line of the cell that made the column text */
    char decided_text[TEXT_KEEP];
    size_t mixed_line;        /* first text cell after numbers (0: none) */
    char mixed_text[TEXT_KEEP];
} col_state;

typedef ingest_csv_chunk chunk;

void ingest_csv_data_release(ingest_csv_data *data)
{
    if (data == NULL)
        return;
    for (size_t c = 0; c < data->n_cols; c++) {
        if (data->values != NULL)
            free(data->values[c]);
        if (data->text_example != NULL)
            free(data->text_example[c]);
    }
    free(data->values);
    free(data->is_text);
    free(data->mixed);
    free(data->text_example);
    free(data->text_line);
    memset(data, 0, sizeof *data);
}

/* ------------------------------------------------------------ pass 2 -- */

/* A bad cell's text for a message: control characters escaped (\\n, \\r,
 * \\t, \\xNN), shortened to TEXT_KEEP bytes without cutting a UTF-8
 * sequence. */
static void keep_text(char *dst, const char *text, size_t len)
{
    size_t o = 0;
    for (size_t i = 0; i < len;) {
        unsigned char c = (unsigned char)text[i];
        char piece[8];
        size_t k, used = 1;
        if (c < 0x20) {
            const char *named = c == '\n' ? "\\n" : c == '\r' ? "\\r" : c == '\t' ? "\\t" : NULL;
            if (named != NULL)
                snprintf(piece, sizeof piece, "%s", named);
            else
                snprintf(piece, sizeof piece, "\\x%02X", c);
            k = strlen(piece);
        } else {
            while (c >= 0xC0 && used < 4 && i + used < len &&
                   ((unsigned char)text[i + used] & 0xC0) == 0x80)
                used++;
            memcpy(piece, text + i, used);
            k = used;
        }
        if (o + k + 4 > TEXT_KEEP) {
            memcpy(dst + o, "...", 4);
            return;
        }
        memcpy(dst + o, piece, k);
        o += k;
        i += used;
    }
    dst[o] = '\0';
}

static void fail_not_number(chunk *ck, size_t col, const char *text, size_t line)
{
    ingest_csv_chunk_fail(ck, SHIMMY_ERR_FORMAT, line, "%s:%zu: column %zu ('%s'): '%s' is not a number",
               ck->path, line, col + 1, ck->lay->names[col], text);
}

/* A cell that is neither a number nor a missing-value token. */
static void text_cell(chunk *ck, col_state *cs, size_t col, const char *text, size_t len,
                      size_t line)
{
    size_t bad;
    if (ingest_csv_utf8_invalid(text, len, &bad)) {
        if (text[bad] == '\0')
            ingest_csv_chunk_fail(ck, SHIMMY_ERR_FORMAT, line,
                       "%s:%zu: column %zu ('%s'): NUL byte: the file is binary or UTF-16 "
                       "text, not UTF-8 CSV",
                       ck->path, line, col + 1, ck->lay->names[col]);
        else
            ingest_csv_chunk_fail(ck, SHIMMY_ERR_FORMAT, line,
                       "%s:%zu: column %zu ('%s'): byte 0x%02X is not UTF-8 (Latin-1 or "
                       "Windows-1252 text?): save the file as UTF-8",
                       ck->path, line, col + 1, ck->lay->names[col],
                       (unsigned char)text[bad]);
        return;
    }
    if (cs->state == COL_TEXT)
        return;
    if (cs->state == COL_UNDECIDED) {
        cs->state = COL_TEXT;
        cs->decided_line = line;
        keep_text(cs->decided_text, text, len);
        return;
    }
    /* A numeric column: in the first chunk that is final; later chunks
     * cannot know yet whether an earlier chunk made the column text. */
    if (cs->mixed_line != 0)
        return;
    cs->mixed_line = line;
    keep_text(cs->mixed_text, text, len);
    if (ck->is_first && !(ck->lay->lenient != NULL && ck->lay->lenient[col]))
        fail_not_number(ck, col, cs->mixed_text, line);
}

static void data_field(void *ctx, const char *text, size_t len, size_t col, size_t line)
{
    chunk *ck = ctx;
    if (ck->st != SHIMMY_OK)
        return;
    if (col >= ck->lay->n_cols) {
        if (len > 0 || col > ck->lay->n_cols)
            ck->extra = 1;
        return;
    }
    if (ck->rows >= ck->cap) {
        ingest_csv_chunk_fail(ck, SHIMMY_ERR_FORMAT, line,
                   "%s:%zu: more rows than line ends (mixed CR and LF line ends?)",
                   ck->path, line);
        return;
    }
    col_state *cs = &ck->cs[col];
    if (cs->state != COL_TEXT) {
        double *dst = &ck->cols[col][ck->row0 + ck->rows];
        int r = len > 0 ? ingest_csv_parse_number(text, len, ck->lay->decimal_comma, dst) : 0;
        if (r == 1) {
            cs->state = cs->state == COL_UNDECIDED ? COL_NUMERIC : cs->state;
            return;
        }
        if (r < 0) {
            ingest_csv_chunk_fail(ck, SHIMMY_ERR_NOMEM, line, "%s: out of memory", ck->path);
            return;
        }
        if (ingest_csv_is_nan_token(text, len)) {
            *dst = NAN;
            return;
        }
    }
    text_cell(ck, cs, col, text, len, line);
}

static void data_row(void *ctx, size_t n_fields, size_t line)
{
    chunk *ck = ctx;
    if (ck->st != SHIMMY_OK)
        return;
    size_t n_cols = ck->lay->n_cols;
    int ok = n_fields == n_cols || (n_fields == n_cols + 1 && !ck->extra);
    ck->extra = 0;
    if (!ok) {
        ingest_csv_chunk_fail(ck, SHIMMY_ERR_FORMAT, line,
                   "%s:%zu: %zu field%s, but the header (line %zu) has %zu column%s",
                   ck->path, line, n_fields, n_fields == 1 ? "" : "s", ck->lay->header_line,
                   n_cols, n_cols == 1 ? "" : "s");
        return;
    }
    ck->rows++;
}

static void *parse_chunk(void *arg)
{
    chunk *ck = arg;
    if (ingest_csv_lexer_init(&ck->lx, ck->lay->delim, ck->lay->term, ck->first_line,
                              data_field, data_row, ck) != SHIMMY_OK) {
        ingest_csv_chunk_fail(ck, SHIMMY_ERR_NOMEM, 0, "%s: out of memory", ck->path);
        return NULL;
    }
    for (off_t off = ck->begin; off < ck->end && ck->st == SHIMMY_OK;) {
        size_t want = ingest_csv_block_want(off, ck->end, ck->block);
        ssize_t got = ingest_csv_read_at(ck->fd, ck->buf, want, off);
        if (got <= 0) {
            ingest_csv_chunk_fail(ck, SHIMMY_ERR_IO, 0, "%s: read error: %s", ck->path,
                       got < 0 ? strerror(errno) : "file shrank while reading");
            break;
        }
        if (ingest_csv_lexer_feed(&ck->lx, ck->buf, (size_t)got, NULL) != SHIMMY_OK)
            ingest_csv_chunk_fail(ck, SHIMMY_ERR_NOMEM, 0, "%s: out of memory", ck->path);
        off += got;
        if (ck->done_bytes != NULL) {
            size_t done = atomic_fetch_add(ck->done_bytes, (size_t)got) + (size_t)got;
            if (ck->progress)
                shimmy_progress("reading CSV", (double)done / (double)ck->total_bytes);
        }
    }
    if (ck->st == SHIMMY_OK && ingest_csv_lexer_finish(&ck->lx) != SHIMMY_OK)
        ingest_csv_chunk_fail(ck, SHIMMY_ERR_NOMEM, 0, "%s: out of memory", ck->path);
    ingest_csv_lexer_release(&ck->lx);
    return NULL;
}

/* ------------------------------------------------------------ workers -- */

/* The workers of a pass: each takes the next chunk not yet taken (in file
 * order) until none is left, with its own block buffer. More chunks than
 * workers balance the load when a core is busy with something else (a
 * shared machine): a worker that is slowed down takes fewer chunks. */
typedef struct pool {
    chunk *cks;
    size_t n;
    atomic_size_t next;
    void *(*fn)(void *);
} pool;

typedef struct pool_worker {
    pool *p;
    char *buf;
    int main; /* the calling thread: reports progress */
} pool_worker;

static void *pool_run(void *arg)
{
    pool_worker *w = arg;
    for (;;) {
        size_t i = atomic_fetch_add(&w->p->next, 1);
        if (i >= w->p->n)
            break;
        chunk *ck = &w->p->cks[i];
        ck->buf = w->buf;
        ck->progress = w->main && ck->total_bytes > ((off_t)64 << 20);
        w->p->fn(ck);
    }
    return NULL;
}

/* Runs fn on every chunk with n_workers workers: the calling thread and
 * n_workers - 1 threads (a thread that cannot be started leaves its share
 * to the others). */
static void run_all(chunk *cks, size_t n, char **bufs, size_t n_workers, void *(*fn)(void *))
{
    pool p = {.cks = cks, .n = n, .fn = fn};
    atomic_init(&p.next, 0);
    pool_worker w[MAX_WORKERS];
    pthread_t tid[MAX_WORKERS];
    int started[MAX_WORKERS] = {0};
    for (size_t k = 0; k < n_workers; k++)
        w[k] = (pool_worker){.p = &p, .buf = bufs[k], .main = k == 0};
    for (size_t k = 1; k < n_workers; k++)
        started[k] = pthread_create(&tid[k], NULL, pool_run, &w[k]) == 0;
    pool_run(&w[0]);
    for (size_t k = 1; k < n_workers; k++)
        if (started[k])
            pthread_join(tid[k], NULL);
}

/* Chunk boundaries: near equal byte ranges, each moved to the start of the
 * next line. A range may come out empty (a very long line). */
/* ------------------------------------------------------------- merge -- */

/* The earliest error in file order: a worker's own, or a text cell in a
 * column that turned out numeric. Returns 1 and fills err if there is one. */
static int first_error(chunk *cks, size_t n, size_t n_cols, char *err, size_t errlen,
                       shimmy_status *st)
{
    size_t best_line = (size_t)-1;
    int found = 0;
    for (size_t k = 0; k < n; k++)
        if (cks[k].st != SHIMMY_OK && (!found || cks[k].err_line < best_line)) {
            found = 1;
            best_line = cks[k].err_line;
            *st = cks[k].st;
            shimmy_errf(err, errlen, cks[k].st, "%s", cks[k].err);
        }
    for (size_t c = 0; c < n_cols; c++) {
        size_t k0 = 0;
        while (k0 < n && cks[k0].cs[c].state == COL_UNDECIDED)
            k0++;
        if (k0 == n || cks[k0].cs[c].state != COL_NUMERIC)
            continue;
        if (cks[0].lay->lenient != NULL && cks[0].lay->lenient[c])
            continue; /* numbers, then text: a text column (merge) */
        for (size_t k = k0; k < n; k++) {
            const col_state *cs = &cks[k].cs[c];
            size_t line = cs->state == COL_TEXT ? cs->decided_line : cs->mixed_line;
            if ((cs->state == COL_TEXT || cs->mixed_line != 0) && line < best_line) {
                found = 1;
                best_line = line;
                *st = SHIMMY_ERR_FORMAT;
                shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                            "%s:%zu: column %zu ('%s'): '%s' is not a number", cks[k].path,
                            line, c + 1, cks[k].lay->names[c],
                            cs->state == COL_TEXT ? cs->decided_text : cs->mixed_text);
                break;
            }
        }
    }
    return found;
}

/* Column types, then the rows of every chunk moved together (only needed
 * when a chunk had fewer rows than line ends: blank lines). */
static shimmy_status merge(chunk *cks, size_t n, ingest_csv_data *data)
{
    for (size_t c = 0; c < data->n_cols; c++) {
        size_t k0 = 0;
        while (k0 < n && cks[k0].cs[c].state == COL_UNDECIDED)
            k0++;
        if (k0 < n && cks[k0].cs[c].state == COL_TEXT) {
            data->is_text[c] = 1;
            data->text_line[c] = cks[k0].cs[c].decided_line;
            data->text_example[c] = shimmy_strdup(cks[k0].cs[c].decided_text);
            if (data->text_example[c] == NULL)
                return SHIMMY_ERR_NOMEM;
            free(data->values[c]);
            data->values[c] = NULL;
        } else if (k0 < n && cks[0].lay->lenient != NULL && cks[0].lay->lenient[c]) {
            /* a column the gear file does not use: numbers, then text in
             * some chunk (the first such cell in file order) */
            size_t k = k0;
            while (k < n && cks[k].cs[c].state != COL_TEXT && cks[k].cs[c].mixed_line == 0)
                k++;
            if (k == n)
                continue;
            const col_state *cs = &cks[k].cs[c];
            data->is_text[c] = 1;
            data->mixed[c] = 1;
            data->text_line[c] = cs->state == COL_TEXT ? cs->decided_line : cs->mixed_line;
            data->text_example[c] =
                shimmy_strdup(cs->state == COL_TEXT ? cs->decided_text : cs->mixed_text);
            if (data->text_example[c] == NULL)
                return SHIMMY_ERR_NOMEM;
            free(data->values[c]);
            data->values[c] = NULL;
        }
    }
    size_t rows = 0;
    for (size_t k = 0; k < n; k++) {
        if (cks[k].row0 != rows && cks[k].rows > 0)
            for (size_t c = 0; c < data->n_cols; c++)
                if (data->values[c] != NULL)
                    memmove(data->values[c] + rows, data->values[c] + cks[k].row0,
                            cks[k].rows * sizeof(double));
        rows += cks[k].rows;
    }
    data->n_rows = rows;
    size_t capacity = cks[n - 1].row0 + cks[n - 1].cap;
    if (capacity - rows < SHRINK_MIN_ROWS) /* not worth a realloc */
        return SHIMMY_OK;
    for (size_t c = 0; c < data->n_cols && rows > 0; c++) {
        if (data->values[c] == NULL)
            continue;
        double *shrunk = realloc(data->values[c], rows * sizeof(double));
        if (shrunk != NULL)
            data->values[c] = shrunk;
    }
    return SHIMMY_OK;
}

/* ------------------------------------------------------------ driver -- */

/* A column array (malloc-compatible: free and realloc work on it). Ones of
 * at least one huge page are aligned to 2 MiB, rounded up to whole huge
 * pages (at most 2 MiB more, which a 4 KiB tail would touch nearly as much)
 * and marked for transparent huge pages where the system offers them: each
 * row is written once, and touching 72 MB in 4 KiB pages costs 18000 page
 * faults (a sixth of the parse of a 1e6-row file; the earlier limit of
 * 8 MiB missed exactly the 8 MB columns of 1e6 rows). */
double *ingest_csv_alloc_doubles(size_t n)
{
    return shimmy_alloc_large(n * sizeof(double));
}

static shimmy_status allocate(ingest_csv_data *data, size_t n_cols, size_t total)
{
    data->n_cols = n_cols;
    data->values = calloc(n_cols, sizeof *data->values);
    data->is_text = calloc(n_cols, sizeof *data->is_text);
    data->mixed = calloc(n_cols ? n_cols : 1, sizeof *data->mixed);
    data->text_example = calloc(n_cols, sizeof *data->text_example);
    data->text_line = calloc(n_cols, sizeof *data->text_line);
    if (data->values == NULL || data->is_text == NULL || data->text_example == NULL ||
        data->text_line == NULL || data->mixed == NULL)
        return SHIMMY_ERR_NOMEM;
    for (size_t c = 0; c < n_cols; c++)
        if ((data->values[c] = ingest_csv_alloc_doubles(total > 0 ? total : 1)) == NULL)
            return SHIMMY_ERR_NOMEM;
    return SHIMMY_OK;
}

/* After pass 1: one chunk for the whole range if a quoted field spans a
 * line end; then row offsets, capacities and first lines of the chunks. */
static size_t plan_rows(chunk *cks, size_t *n, const ingest_csv_layout *lay)
{
    int spanning = 0;
    for (size_t k = 0; k < *n; k++)
        spanning |= cks[k].spanning;
    if (spanning && *n > 1) {
        for (size_t k = 1; k < *n; k++) {
            cks[0].n_lf += cks[k].n_lf;
            cks[0].n_cr += cks[k].n_cr;
            cks[0].n_crlf += cks[k].n_crlf;
        }
        cks[0].end = cks[*n - 1].end;
        *n = 1;
    }
    size_t total = 0, line = lay->data_line;
    for (size_t k = 0; k < *n; k++) {
        /* A chunk that ends before the end of the data ends just after a
         * line end, so every row it holds ends at one of its line ends. */
        /* every chunk that reaches the end of the data may hold a last row
         * without a line end (several do when the chunks after it are
         * empty: a file whose last line is its only data row) */
        cks[k].cap = ingest_csv_chunk_breaks(&cks[k]) + (cks[k].end >= cks[*n - 1].end ? 1 : 0);
        cks[k].row0 = total;
        cks[k].first_line = line;
        total += cks[k].cap;
        line += lay->term == '\r' ? cks[k].n_cr : cks[k].n_lf;
    }
    return total;
}

static void free_chunks(chunk *cks, size_t n, char **bufs, size_t n_workers)
{
    for (size_t k = 0; k < n; k++)
        free(cks[k].cs);
    free(cks);
    for (size_t k = 0; k < n_workers; k++)
        free(bufs[k]);
}

void ingest_csv_tuning_default(ingest_csv_tuning *tune)
{
    tune->block_bytes = INGEST_CSV_BLOCK_BYTES;
    tune->min_chunk_bytes = INGEST_CSV_MIN_CHUNK_BYTES;
}

shimmy_status ingest_csv_parse_data(const char *path, int fd, off_t file_size,
                                    const ingest_csv_layout *lay, int threads,
                                    const ingest_csv_tuning *tune, ingest_csv_data *data,
                                    char *err, size_t errlen)
{
    memset(data, 0, sizeof *data);
    off_t begin = lay->data_offset, end = file_size > begin ? file_size : begin;
    size_t workers = threads < 1 ? 1 : threads > MAX_WORKERS ? MAX_WORKERS : (size_t)threads;
    size_t n = workers > 1 ? workers * CHUNKS_PER_WORKER : 1;
    while (n > 1 && (end - begin) / (off_t)n < tune->min_chunk_bytes)
        n--;
    if (workers > n)
        workers = n;
    size_t n_alloc = n;
    char *bufs[MAX_WORKERS] = {NULL};
    atomic_size_t done_bytes;
    atomic_init(&done_bytes, 0);
    chunk *cks = calloc(n, sizeof *cks);
    if (cks == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    shimmy_status st = SHIMMY_OK;
    for (size_t k = 0; k < workers && st == SHIMMY_OK; k++)
        if ((bufs[k] = malloc(tune->block_bytes)) == NULL)
            st = SHIMMY_ERR_NOMEM;
    for (size_t k = 0; k < n && st == SHIMMY_OK; k++) {
        cks[k] = (chunk){.path = path, .fd = fd, .lay = lay, .is_first = k == 0,
                         .block = tune->block_bytes, .buf = bufs[0],
                         .total_bytes = end - begin};
        cks[k].cs = calloc(lay->n_cols, sizeof *cks[k].cs);
        if (cks[k].cs == NULL)
            st = SHIMMY_ERR_NOMEM;
    }
    if (st == SHIMMY_OK && ingest_csv_split_chunks(cks, n, begin, end) != SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: read error: %s", path,
                         strerror(errno));
    else if (st != SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    if (st == SHIMMY_OK) {
        run_all(cks, n, bufs, workers, ingest_csv_count_chunk);
        if (!first_error(cks, n, 0, err, errlen, &st)) {
            size_t total = plan_rows(cks, &n, lay);
            if (allocate(data, lay->n_cols, total) != SHIMMY_OK)
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
            for (size_t k = 0; k < n && st == SHIMMY_OK; k++)
                cks[k].cols = data->values;
        }
    }
    if (st == SHIMMY_OK) {
        if (n < workers)
            workers = n; /* one chunk: a quoted field spans a line end */
        for (size_t k = 0; k < n; k++)
            cks[k].done_bytes = &done_bytes;
        run_all(cks, n, bufs, workers, parse_chunk);
        if (end - begin > ((off_t)64 << 20))
            shimmy_progress_done("reading CSV");
        data->threads = (int)workers;
        if (!first_error(cks, n, lay->n_cols, err, errlen, &st) &&
            merge(cks, n, data) != SHIMMY_OK)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    }
    free_chunks(cks, n_alloc, bufs, MAX_WORKERS);
    if (st != SHIMMY_OK)
        ingest_csv_data_release(data);
    return st;
}

/* ------------------------------------------------- line of a data row -- */

typedef struct row_finder {
    size_t want, rows, line;
    ingest_csv_lexer *lx;
} row_finder;

static void finder_field(void *ctx, const char *text, size_t len, size_t col, size_t line)
{
    row_finder *f = ctx;
    (void)text;
    (void)len;
    if (col == 0 && f->rows == f->want) {
        f->line = line;
        f->lx->stop = 1;
    }
}

static void finder_row(void *ctx, size_t n_fields, size_t line)
{
    (void)n_fields;
    (void)line;
    ((row_finder *)ctx)->rows++;
}

size_t ingest_csv_line_of_row(int fd, off_t file_size, const ingest_csv_layout *lay,
                              size_t row)
{
    row_finder f = {.want = row};
    ingest_csv_lexer lx;
    f.lx = &lx;
    char *buf = malloc(INGEST_CSV_BLOCK_BYTES);
    if (buf == NULL || ingest_csv_lexer_init(&lx, lay->delim, lay->term, lay->data_line,
                                             finder_field, finder_row, &f) != SHIMMY_OK) {
        free(buf);
        return 0;
    }
    for (off_t off = lay->data_offset; off < file_size && f.line == 0;) {
        size_t want = ingest_csv_block_want(off, file_size, INGEST_CSV_BLOCK_BYTES);
        ssize_t got = ingest_csv_read_at(fd, buf, want, off);
        if (got <= 0 || ingest_csv_lexer_feed(&lx, buf, (size_t)got, NULL) != SHIMMY_OK)
            break;
        off += got;
    }
    if (f.line == 0)
        ingest_csv_lexer_finish(&lx);
    ingest_csv_lexer_release(&lx);
    free(buf);
    return f.line;
}

/* ------------------------------------------------ one text column -- */

typedef struct column_reader {
    size_t col, row;
    ingest_csv_cell_fn fn;
    void *ctx;
    int stop;
    ingest_csv_lexer *lx;
} column_reader;

static void column_field(void *ctx, const char *text, size_t len, size_t col, size_t line)
{
    column_reader *r = ctx;
    if (col == r->col && !r->stop && r->fn(r->ctx, r->row, text, len, line) != 0) {
        r->stop = 1;
        r->lx->stop = 1;
    }
}

static void column_row(void *ctx, size_t n_fields, size_t line)
{
    (void)n_fields;
    (void)line;
    ((column_reader *)ctx)->row++;
}

shimmy_status ingest_csv_read_column_text(int fd, off_t file_size, const ingest_csv_layout *lay,
                                          size_t col, ingest_csv_cell_fn fn, void *ctx)
{
    column_reader r = {.col = col, .fn = fn, .ctx = ctx};
    ingest_csv_lexer lx;
    r.lx = &lx;
    char *buf = malloc(INGEST_CSV_BLOCK_BYTES);
    if (buf == NULL || ingest_csv_lexer_init(&lx, lay->delim, lay->term, lay->data_line,
                                             column_field, column_row, &r) != SHIMMY_OK) {
        free(buf);
        return SHIMMY_ERR_NOMEM;
    }
    shimmy_status st = SHIMMY_OK;
    for (off_t off = lay->data_offset; off < file_size && !r.stop;) {
        size_t want = ingest_csv_block_want(off, file_size, INGEST_CSV_BLOCK_BYTES);
        ssize_t got = ingest_csv_read_at(fd, buf, want, off);
        if (got <= 0) {
            st = SHIMMY_ERR_IO;
            break;
        }
        if (ingest_csv_lexer_feed(&lx, buf, (size_t)got, NULL) != SHIMMY_OK) {
            st = SHIMMY_ERR_NOMEM;
            break;
        }
        off += got;
    }
    if (st == SHIMMY_OK && !r.stop && ingest_csv_lexer_finish(&lx) != SHIMMY_OK)
        st = SHIMMY_ERR_NOMEM;
    ingest_csv_lexer_release(&lx);
    free(buf);
    return st;
}
