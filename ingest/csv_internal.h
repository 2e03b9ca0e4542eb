/*
 * csv_internal.h - private interface between the files of the CSV reader
 * (csv_reader.c documents the reader as a whole):
 *
 *   csv_number.c  exact fast number conversion, NaN tokens, UTF-8 check
 *   csv_lexer.c   field splitting on libcsv, fed line by line (line numbers)
 *   csv_sniff.c   encoding, line ends, comments, delimiter, header and units
 *   csv_time.c    the time-column rule and the time unit
 *   csv_chunk.c   byte ranges for the workers: block reads, line-end counts
 *   csv_parse.c   parsing the data rows into columns (threads)
 *   csv_reader.c  ingest_read_csv: the steps above, then the recording
 *
 * Not part of the public API (ingest.h); the tests use it to check the
 * field splitting and the number conversion directly.
 */
#ifndef SHIMMY_INGEST_CSV_INTERNAL_H
#define SHIMMY_INGEST_CSV_INTERNAL_H

#include <csv.h>
#include <stdatomic.h>
#include <stddef.h>
#include <sys/types.h>

#include "ingest/ingest.h"

/* ------------------------------------------------------ csv_number.c -- */

/*
 * Converts the n bytes at s (not necessarily NUL-terminated) to the double
 * that strtod gives for the same text in the C locale, bit for bit.
 * Accepted: [+-] digits [. digits] [(e|E) [+-] digits] (also ".5", "5."),
 * and [+-]inf / [+-]infinity (any case). With decimal_comma != 0 a ','
 * is accepted in place of the '.'. Nothing else (no spaces, no hex).
 * Returns 1 and sets *out for a number, 0 when the text is not a number,
 * -1 when memory for the slow path could not be allocated.
 *
 * Fast path (Clinger 1990): when at most 19 significant digits give a
 * mantissa m <= 2^53 and the decimal exponent e has |e| <= 22, both m and
 * 10^|e| are exact doubles and one correctly rounded multiplication or
 * division gives the correctly rounded result. Otherwise strtod runs on a
 * NUL-terminated copy.
 */
int ingest_csv_parse_number(const char *s, size_t n, int decimal_comma, double *out);

/* 1 when the n bytes at s are a missing-value token: empty, or (ignoring
 * case) nan, -nan, +nan, na, n/a, #n/a, #n/a n/a, #na, null, none, <na>,
 * 1.#ind, -1.#ind, 1.#qnan, -1.#qnan (pandas' default list). */
int ingest_csv_is_nan_token(const char *s, size_t n);

/* 0 when the n bytes are valid UTF-8 without NUL; else 1, with *bad_off the
 * offset of the first bad byte (a NUL byte counts as bad). */
int ingest_csv_utf8_invalid(const char *s, size_t n, size_t *bad_off);

/* ------------------------------------------------------- csv_lexer.c -- */

/* Called for every field: text is NUL-terminated (len bytes, quotes
 * removed, leading and trailing spaces of unquoted fields trimmed), col is
 * its 0-based index in the row, line the 1-based line where it starts. */
typedef void (*ingest_csv_field_fn)(void *ctx, const char *text, size_t len,
                                    size_t col, size_t line);
/* Called at the end of every row with its number of fields and the line
 * where the row starts. */
typedef void (*ingest_csv_row_fn)(void *ctx, size_t n_fields, size_t line);

typedef struct ingest_csv_lexer {
    struct csv_parser parser;  /* libcsv state */
    ingest_csv_field_fn on_field;
    ingest_csv_row_fn on_row;
    void *ctx;
    unsigned char term;        /* byte that ends a line for counting: '\n' or '\r' */
    size_t line;               /* 1-based number of the line being fed */
    size_t row_line;           /* line where the current row starts */
    size_t field_line;         /* line where the current field starts */
    size_t col;                /* fields seen so far in the current row */
    int stop;                  /* set by a callback: feeding stops after the line */
    int initialised;
} ingest_csv_lexer;

/* Sets up a lexer for delimiter delim; first_line is the number of the first
 * line that will be fed. Fails only for lack of memory. */
shimmy_status ingest_csv_lexer_init(ingest_csv_lexer *lx, unsigned char delim,
                                    unsigned char term, size_t first_line,
                                    ingest_csv_field_fn on_field,
                                    ingest_csv_row_fn on_row, void *ctx);

/* Feeds n bytes, one line at a time (so that callbacks know the line). If a
 * callback sets lx->stop, feeding stops at the end of that line; *consumed
 * (may be NULL) is the number of bytes fed. Fails only for lack of memory. */
shimmy_status ingest_csv_lexer_feed(ingest_csv_lexer *lx, const char *buf, size_t n,
                                    size_t *consumed);

/* Ends the input: a last row without a final line end is delivered. */
shimmy_status ingest_csv_lexer_finish(ingest_csv_lexer *lx);

/* Frees the lexer (accepts one that was never initialised, zeroed). */
void ingest_csv_lexer_release(ingest_csv_lexer *lx);

/* ------------------------------------------------------- csv_sniff.c -- */

/* The bytes read at the start of a file to find its layout (header, units
 * row, delimiter): the header and units rows must end within them. */
#define INGEST_CSV_HEAD_BYTES ((size_t)1 << 20)
/* ... read again 8x larger, up to this, when the header does not end
 * within them (a long metadata block above it). */
#define INGEST_CSV_HEAD_MAX ((size_t)64 << 20)

/* "Channel N unit: U" lines of a metadata block kept, at most. */
#define INGEST_CSV_META_UNITS 64

/* What the first lines of a file say about the rest. */
typedef struct ingest_csv_layout {
    unsigned char delim;     /* ',' ';' '\t' or '|' */
    unsigned char term;      /* '\n' (LF and CRLF files) or '\r' (CR-only files) */
    int crlf;                /* the first line ends with CR LF */
    int decimal_comma;       /* ',' is a decimal separator (any delimiter but ',') */
    int bom;                 /* a UTF-8 byte-order mark was skipped */
    int units_row;           /* the second row holds the units */
    int header_trailing;     /* the header ended with an empty field (dropped) */
    size_t n_comments;       /* comment and blank lines skipped before the header */
    size_t header_line;      /* 1-based line of the header */
    size_t n_cols;           /* number of columns */
    char **names;            /* n_cols channel names (unit removed), owned */
    char **units;            /* n_cols units ("" when none), owned */
    off_t data_offset;       /* byte offset of the first data row in the file */
    size_t data_line;        /* 1-based line of the first data row */
    size_t n_meta;           /* metadata lines above the header (kept as notes) */
    int head_short;          /* set with the error when the header or the table
                              * does not end within the head read: the reader
                              * then reads a longer head (no message matching) */
    int need_more;           /* only narrow lines up to the end of the head: the
                                table may start beyond it */
    double meta_rate_hz;     /* a sample rate given there, 0 when none */
    /* units given there, for columns without one (csv_sniff.c, metadata_units) */
    char meta_units_list[160];  /* "s, g, g, ..." of a "Units:" line; "" none */
    size_t meta_units_line;     /* its line */
    size_t n_meta_unit;         /* "Channel N unit: U" lines */
    size_t meta_unit_col[INGEST_CSV_META_UNITS]; /* N: 1-based header column */
    char meta_unit[INGEST_CSV_META_UNITS][32];   /* U */
    unsigned char *lenient;  /* n_cols flags or NULL: a column the gear file does
                                not use; text after numbers makes it a text
                                column (skipped), not an error; owned */
} ingest_csv_layout;

void ingest_csv_layout_release(ingest_csv_layout *lay);

/*
 * Finds the layout from the first n bytes of the file (head; whole = the
 * head is the whole file); opt (may be NULL) gives skip_lines, delimiter
 * and decimal when the gear file sets them. Encoding errors (UTF-16, NUL bytes, bytes that are
 * not UTF-8 in the header), an empty file or a missing header are errors
 * naming path and line. Repairs (renamed columns) are noted in rec.
 */
shimmy_status ingest_csv_sniff(const char *path, const unsigned char *head, size_t n,
                               int whole, const ingest_read_options *opt,
                               ingest_recording *rec, ingest_csv_layout *lay, char *err,
                               size_t errlen);

/* Splits a header cell "name [unit]" or "name (unit)" into owned copies of
 * name and unit (unit "" when there is none). Returns 0, or -1 when out of
 * memory. */
int ingest_csv_split_name_unit(const char *cell, char **name, char **unit);

/* -------------------------------------------------------- csv_time.c -- */

/* The column that the name rule (csv_reader.c) makes the time column, among
 * the columns with usable[c] != 0; -1 when none. */
long ingest_csv_find_time_column(char *const *names, const int *usable, size_t n_cols);

/*
 * Seconds per unit of the time column, from its unit text (s, ms, us, ns,
 * min, h and their long forms) or, when that is empty, from the name's
 * suffix ("time_ms", "TimeUS", "timestamp_ns"). Returns the factor (1 for
 * seconds) and sets *known to 0 when a non-empty unit is not recognised
 * (then 1 is returned). *what is the unit found ("ms"; "" when none).
 */
double ingest_csv_time_factor(const char *name, const char *unit, int *known,
                              const char **what);

/* Printed resolution of a column of times as read (in the column's own
 * unit): *quantum the unit of the last decimal printed in any cell (10^-d
 * for the largest d), *digits the most significant digits printed in any
 * cell (%.9g: 9). A cell that is a binary double printed in full (17
 * digits, or no short decimal) makes both 0 (exact). */
void ingest_csv_time_resolution(const double *t, size_t n, double *quantum, int *digits);

/* ------------------------------------------------------- csv_parse.c -- */

/* Bytes read per block by each worker: the parse holds one block per
 * worker, so memory stays bounded whatever the file size. */
#define INGEST_CSV_BLOCK_BYTES ((size_t)1 << 20)
/* A worker thread is used only for at least this many bytes of data (a
 * thread costs little, but tiny ranges gain nothing). */
#define INGEST_CSV_MIN_CHUNK_BYTES ((off_t)8 << 20)

/* Sizes of the parse; the defaults above, smaller in tests so that block
 * and chunk boundaries fall inside small files. */
typedef struct ingest_csv_tuning {
    size_t block_bytes;     /* >= 1 */
    off_t min_chunk_bytes;  /* >= 1 */
} ingest_csv_tuning;

void ingest_csv_tuning_default(ingest_csv_tuning *tune);

/* An array of n doubles that free and realloc accept, on transparent huge
 * pages from 2 MiB up where the system offers them (a column, or a scratch
 * array of intervals: 8 MB in 4 KiB pages is 2000 page faults). NULL when
 * out of memory. */
double *ingest_csv_alloc_doubles(size_t n);

/* The data rows of a file, one array per column. */
typedef struct ingest_csv_data {
    size_t n_rows;
    size_t n_cols;
    double **values;   /* n_cols arrays of n_rows doubles (owned; NULL for
                          text columns and once taken over) */
    int *is_text;      /* n_cols flags: the column is text (skipped) */
    unsigned char *mixed; /* n_cols flags: a lenient column with numbers, then
                            text (text_example is its first text cell) */
    char **text_example; /* n_cols: for text columns the first text cell
                            (owned, shortened), else NULL */
    size_t *text_line; /* n_cols: line of that cell */
    int threads;       /* workers used */
} ingest_csv_data;

void ingest_csv_data_release(ingest_csv_data *data);

/*
 * Parses the rows from lay->data_offset to file_size of the open file fd
 * with up to `threads` workers (>= 1). Non-numeric cells in numeric columns,
 * ragged rows, NUL bytes and bytes that are not UTF-8 are errors naming path,
 * line and column.
 */
shimmy_status ingest_csv_parse_data(const char *path, int fd, off_t file_size,
                                    const ingest_csv_layout *lay, int threads,
                                    const ingest_csv_tuning *tune, ingest_csv_data *data,
                                    char *err, size_t errlen);

/* Called with the cell of one column in every data row (row 0-based, text
 * NUL-terminated, line where it starts); non-zero stops the reading. */
typedef int (*ingest_csv_cell_fn)(void *ctx, size_t row, const char *text, size_t len,
                                  size_t line);

/* Reads the cells of column col of every data row again (for a column that
 * holds text, such as ISO-8601 times), in order, single-threaded. Fails
 * with SHIMMY_ERR_IO or SHIMMY_ERR_NOMEM (no message). */
shimmy_status ingest_csv_read_column_text(int fd, off_t file_size, const ingest_csv_layout *lay,
                                          size_t col, ingest_csv_cell_fn fn, void *ctx);

/* A time written as text (csv_time.c): the kind found in a cell. */
typedef enum ingest_csv_clock {
    INGEST_CSV_CLOCK_NONE = 0,
    INGEST_CSV_CLOCK_ISO,          /* 2026-03-14T10:22:31.123456Z (zone optional:
                                      UTC assumed; +hh:mm offsets applied) */
    INGEST_CSV_CLOCK_TIME_OF_DAY,  /* 10:22:31.123456 */
    INGEST_CSV_CLOCK_DAY_OF_YEAR,  /* IRIG 075:10:22:33.516 */
    INGEST_CSV_CLOCK_DATE          /* 2026-03-14, 14.03.2026, 2026/03/14 (a date column) */
} ingest_csv_clock;

/* Parses a time written as text. *whole gets the whole seconds (ISO: Unix
 * seconds; time of day: seconds after midnight; day of year: seconds after
 * 1 January 00:00; date: Unix seconds of its midnight), *frac the fraction
 * [0, 1), *frac_digits the decimals written. Returns the kind, or
 * INGEST_CSV_CLOCK_NONE when the text is none of these. */
ingest_csv_clock ingest_csv_parse_clock(const char *s, size_t n, long long *whole, double *frac,
                                        int *frac_digits);

/* ------------------------------------------ csv_chunk.c, csv_parse.c -- */

/* One worker's byte range [begin, end) of the data and its results. */
typedef struct ingest_csv_chunk {
    const char *path;
    int fd;
    off_t begin, end;
    const ingest_csv_layout *lay;
    int is_first;             /* starts at the first data row */
    int progress;             /* report progress (the calling thread) */
    size_t block;             /* bytes per read */
    char *buf;                /* block bytes (the worker's, set before each pass) */
    off_t total_bytes;        /* of all chunks together (progress) */
    atomic_size_t *done_bytes; /* shared by the chunks of pass 2 (progress), or NULL */
    /* pass 1 */
    size_t n_lf, n_cr, n_crlf;
    int prev_cr;
    int qstate;
    int spanning;             /* a quoted field spans a line end */
    /* pass 2 */
    double **cols;
    size_t row0, cap, first_line;
    size_t rows;
    int extra;                /* current row: a non-empty field after the last column */
    struct ingest_csv_colstate *cs; /* per column (csv_parse.c) */
    ingest_csv_lexer lx;
    shimmy_status st;
    size_t err_line;
    char err[SHIMMY_ERRLEN];
} ingest_csv_chunk;

/* Bytes to read at from: a block, or what is left before to. */
size_t ingest_csv_block_want(off_t from, off_t to, size_t block);
/* Reads up to want bytes at off (retrying short reads); the count read (0 at
 * the end of the file), or -1 with errno set. */
ssize_t ingest_csv_read_at(int fd, char *buf, size_t want, off_t off);
/* Records the chunk's first error (later ones are ignored) and stops its
 * lexer; line 0 when no line applies. */
void ingest_csv_chunk_fail(ingest_csv_chunk *ck, shimmy_status st, size_t line,
                           const char *fmt, ...) SHIMMY_PRINTF(4, 5);
/* Pass 1 on one chunk (a thread function, arg = ingest_csv_chunk *). */
void *ingest_csv_count_chunk(void *arg);
/* Line ends of any kind in the chunk (CR LF counted once). */
size_t ingest_csv_chunk_breaks(const ingest_csv_chunk *ck);
/* Sets begin/end of n chunks: near equal ranges of [begin, end), each moved
 * to the next line beginning; uses cks[0].buf. */
shimmy_status ingest_csv_split_chunks(ingest_csv_chunk *cks, size_t n, off_t begin,
                                      off_t end);

/* The 1-based line of data row `row` (0-based), by parsing again from the
 * first data row; 0 when it cannot be found. For error messages only. */
size_t ingest_csv_line_of_row(int fd, off_t file_size, const ingest_csv_layout *lay,
                              size_t row);

/* ------------------------------------------------------ csv_reader.c -- */

/* ingest_read_csv on an open file (a regular file, read with pread; not
 * closed here); path names it in messages and in rec->source_path. */
shimmy_status ingest_csv_read_fd(const char *path, int fd, const ingest_read_options *opt,
                                 ingest_recording *rec, char *err, size_t errlen);

/* ingest_read_csv with the given tuning (ingest_read_csv uses the
 * defaults). */
shimmy_status ingest_csv_read_tuned(const char *path, const ingest_read_options *opt,
                                    const ingest_csv_tuning *tune, ingest_recording *rec,
                                    char *err, size_t errlen);

#endif /* SHIMMY_INGEST_CSV_INTERNAL_H */
