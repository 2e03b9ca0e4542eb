/* csv_chunk.c - the byte ranges (chunks) of a CSV file that the parse
 * workers share out (csv_parse.c): reading a range in blocks, pass 1 (line
 * ends counted, quoted fields across line ends detected), and the split of
 * the data into ranges that start at line beginnings. */
#include "ingest/csv_internal.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

typedef ingest_csv_chunk chunk;

/* Quote state of the spanning-field scan (a copy of libcsv's states). */
enum { Q_FIELD_START = 0, Q_UNQUOTED, Q_QUOTED, Q_MAYBE_END };

/* Bytes to read at from: a block, or what is left before to. */
size_t ingest_csv_block_want(off_t from, off_t to, size_t block)
{
    return (size_t)(to - from) < block ? (size_t)(to - from) : block;
}

/* Reads up to want bytes at off; returns the count (0 at end), or -1. */
ssize_t ingest_csv_read_at(int fd, char *buf, size_t want, off_t off)
{
    size_t got = 0;
    while (got < want) {
        ssize_t r = pread(fd, buf + got, want - got, off + (off_t)got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return -1;
        if (r == 0)
            break;
        got += (size_t)r;
    }
    return (ssize_t)got;
}

void ingest_csv_chunk_fail(chunk *ck, shimmy_status st, size_t line, const char *fmt, ...)
{
    if (ck->st != SHIMMY_OK)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ck->err, sizeof ck->err, fmt, ap);
    va_end(ap);
    ck->st = st;
    ck->err_line = line;
    ck->lx.stop = 1;
}

/* ------------------------------------------------------------ pass 1 -- */

static void count_char(const char *b, size_t n, char c, size_t *count)
{
    const char *end = b + n;
    for (const char *p = b; (p = memchr(p, c, (size_t)(end - p))) != NULL; p++)
        (*count)++;
}

/* Follows libcsv's quote states through a block (only blocks holding a quote,
 * or entered inside a quoted field, need it); a line end inside a quoted
 * field marks the chunk as spanning. */
static void scan_quotes(chunk *ck, const unsigned char *b, size_t n)
{
    unsigned char delim = ck->lay->delim;
    int s = ck->qstate;
    for (size_t i = 0; i < n && !ck->spanning; i++) {
        unsigned char c = b[i];
        if (c == '"')
            s = s == Q_FIELD_START ? Q_QUOTED
                : s == Q_UNQUOTED  ? Q_UNQUOTED
                : s == Q_QUOTED    ? Q_MAYBE_END
                                   : Q_QUOTED;
        else if (c == '\r' || c == '\n') {
            if (s == Q_QUOTED)
                ck->spanning = 1;
            s = Q_FIELD_START;
        } else if (c == delim)
            s = s == Q_QUOTED ? Q_QUOTED : Q_FIELD_START;
        else if (c == ' ' || c == '\t')
            continue;
        else if (s == Q_FIELD_START)
            s = Q_UNQUOTED;
        else if (s == Q_MAYBE_END)
            s = Q_QUOTED;
    }
    ck->qstate = s;
}

/* After a block without quotes the state is that of its last character. */
static void settle_quote_state(chunk *ck, const unsigned char *b, size_t n)
{
    for (size_t i = n; i-- > 0;) {
        if (b[i] == ' ' || b[i] == '\t')
            continue;
        ck->qstate = (b[i] == '\r' || b[i] == '\n' || b[i] == ck->lay->delim)
                         ? Q_FIELD_START
                         : Q_UNQUOTED;
        return;
    }
}

static void count_block(chunk *ck, const char *b, size_t n)
{
    count_char(b, n, '\n', &ck->n_lf);
    const char *end = b + n;
    for (const char *p = b; (p = memchr(p, '\r', (size_t)(end - p))) != NULL; p++) {
        ck->n_cr++;
        ck->n_crlf += p + 1 < end && p[1] == '\n';
    }
    if (ck->prev_cr && n > 0 && b[0] == '\n')
        ck->n_crlf++;
    ck->prev_cr = n > 0 && b[n - 1] == '\r';
    if (ck->spanning)
        return;
    if (ck->qstate == Q_QUOTED || ck->qstate == Q_MAYBE_END || memchr(b, '"', n) != NULL)
        scan_quotes(ck, (const unsigned char *)b, n);
    else
        settle_quote_state(ck, (const unsigned char *)b, n);
}

void *ingest_csv_count_chunk(void *arg)
{
    chunk *ck = arg;
    for (off_t off = ck->begin; off < ck->end;) {
        size_t want = ingest_csv_block_want(off, ck->end, ck->block);
        ssize_t got = ingest_csv_read_at(ck->fd, ck->buf, want, off);
        if (got <= 0) {
            ingest_csv_chunk_fail(ck, SHIMMY_ERR_IO, 0, "%s: read error: %s", ck->path,
                       got < 0 ? strerror(errno) : "file shrank while reading");
            break;
        }
        count_block(ck, ck->buf, (size_t)got);
        off += got;
    }
    return NULL;
}

/* Line ends of any kind (CR LF counted once): at most this many rows end. */
size_t ingest_csv_chunk_breaks(const chunk *ck)
{
    return ck->n_lf + ck->n_cr - ck->n_crlf;
}

/* ------------------------------------------------------------- split -- */

shimmy_status ingest_csv_split_chunks(chunk *cks, size_t n, off_t begin, off_t end)
{
    cks[0].begin = begin;
    for (size_t k = 1; k < n; k++) {
        off_t pos = begin + (off_t)((double)(end - begin) * (double)k / (double)n);
        if (pos < cks[k - 1].begin)
            pos = cks[k - 1].begin;
        off_t at = end;
        while (pos < end) {
            size_t want = ingest_csv_block_want(pos, end, cks[0].block);
            ssize_t got = ingest_csv_read_at(cks[0].fd, cks[0].buf, want, pos);
            if (got <= 0)
                return SHIMMY_ERR_IO;
            const char *eol = memchr(cks[0].buf, cks[0].lay->term, (size_t)got);
            if (eol != NULL) {
                at = pos + (off_t)(eol - cks[0].buf) + 1;
                break;
            }
            pos += got;
        }
        cks[k - 1].end = at;
        cks[k].begin = at;
    }
    cks[n - 1].end = end;
    return SHIMMY_OK;
}
