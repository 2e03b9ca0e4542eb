/*
 * csv_reader.c - ingest_read_csv: a recording from a CSV export.
 *
 * What the reader accepts, and how it decides (the files: csv_internal.h):
 *
 * Encoding. UTF-8, with or without a byte-order mark (EF BB BF, skipped).
 *   A UTF-16 byte-order mark (FF FE, FE FF), a NUL byte anywhere (UTF-16
 *   without mark, binary data) and bytes that are not UTF-8 (Latin-1,
 *   Windows-1252) in the header or in any cell that is not a number are
 *   errors naming the file and line. Number cells are ASCII by definition,
 *   so every byte that is used is checked.
 *
 * Lines. LF, CRLF or CR alone, from the first line end in the file (line
 *   numbers in messages count that kind); blank lines are skipped anywhere
 *   (so in a one-column file an empty cell, which is a blank line, is
 *   skipped too); the last line needs no line end. Lines before the header that are blank
 *   or start with '#' (after spaces) are comments and skipped.
 *
 * Fields (libcsv, csv_lexer.c). Fields in double quotes may hold delimiters,
 *   doubled quotes and line ends; spaces around unquoted fields (spaces after
 *   delimiters) are trimmed.
 *
 * Delimiter. The one of ',' ';' tab found most often (outside quotes) in the
 *   header line; a tie goes to the one found as often in the next line, then
 *   to the order , ; tab. With ';' a decimal comma is accepted ("1,5" and
 *   "1.5" both read 1.5).
 *
 * Header. The first row gives the channel names. A cell "name [unit]" or
 *   "name (unit)" gives the unit too. A header that ends with a delimiter
 *   (an empty last field) has that field dropped. Empty names become
 *   column_<N>, repeated names get _2, _3 (with a note).
 *
 * Units row. The second row holds units when at least one of its cells is
 *   text (not a number, not a missing-value token) and none is a number.
 *   Its cells may be bare ("m/s^2") or bracketed ("[m/s^2]"); a unit given
 *   in the header wins.
 *
 * Rows. Every row has as many fields as the header has columns, or one more
 *   that is empty (a trailing delimiter); anything else is an error with the
 *   line ("file.csv:12: 4 fields, but the header (line 1) has 3 columns").
 *
 * Cells. A number is what strtod reads in the C locale (decimal, with
 *   exponent; inf and infinity too), converted to exactly the same double
 *   (csv_number.c). Empty cells and missing-value tokens (nan, -nan, na, n/a,
 *   #n/a, null, none, <na>, ..., any case: pandas' list) are NaN; each
 *   channel with NaN gets a note with the count.
 *
 * Text columns. The first cell of a column that is neither empty nor a
 *   missing-value token decides: if it is not a number, the column is text
 *   and is skipped with a note (its cells are still checked to be UTF-8);
 *   a text column that the gear file uses (opt->used_names) is an error.
 *   If it is a number, the column is numeric, and any later cell that is not
 *   a number is an error naming file, line, column and the text:
 *   "file.csv:12: column 3 ('ACC_Y'): 'abc' is not a number".
 *
 * Time base, in this order:
 *   1. opt->time_name: that column (its name, or "name [unit]" as written);
 *      absent is an error listing the columns; text is an error.
 *   2. opt->rate_hz > 0: uniform, rate_hz from opt->start_s; every column
 *      is a channel.
 *   3. The time column by name (case ignored), the first numeric column of
 *      the first tier that matches: (a) time, t, timestamp, time_s,
 *      time_sec; (b) starting with "timestamp", or with "time" not followed
 *      by a lower-case letter (Time_GPS, time_ms, TimeUS; not timer);
 *      (c) ending in " time" or "_time" (GPS Time, elapsed_time).
 *   4. None: the samples are indexed (rate 0), with a note.
 *   The time column becomes the time base (explicit times, rate from the
 *   median interval, t0 the first time), not a channel. It must have no
 *   empty or missing cell. Its unit, from the header or units row, else from
 *   the name's suffix (time_ms, TimeUS, timestamp_ns), converts it to
 *   seconds: s, ms, us, ns, min, h (and long forms). Without a unit, a time
 *   column of integers from 1e17 up is taken as nanoseconds since an epoch
 *   (1e17 ns is 1973; seconds, ms or us since 1970 are far smaller). Every
 *   conversion is noted.
 *
 * Speed and memory (csv_parse.c): the file is read in blocks by up to
 * opt->threads workers (0: all cores), each on its own byte range split at
 * line beginnings, unless a quoted field spans a line end; the row count is
 * found first, so that each column is allocated once at its final size.
 * Memory is the decoded doubles plus one block per worker.
 */
#include "common/numeric.h"
#include "ingest/csv_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* Integers at least this large, without a unit, are nanoseconds (above). */
#define NS_TIMESTAMP_MIN 1e17

typedef struct csv_job {
    const char *path;
    const ingest_read_options *opt;
    int fd;
    off_t size;
    ingest_csv_layout lay;
    ingest_csv_data data;
    ingest_recording *rec;
    char *err;
    size_t errlen;
    int time_text;   /* the time column holds times written as text */
    long date_col;   /* a date column that goes with a time-of-day column, -1 */
} csv_job;

/* 1 when want names column c: its name, or its header text with the unit. */
static int column_is(const ingest_csv_layout *lay, size_t c, const char *want)
{
    if (strcmp(lay->names[c], want) == 0)
        return 1;
    if (lay->units[c][0] == '\0')
        return 0;
    char buf[512];
    snprintf(buf, sizeof buf, "%s [%s]", lay->names[c], lay->units[c]);
    if (strcmp(buf, want) == 0)
        return 1;
    snprintf(buf, sizeof buf, "%s (%s)", lay->names[c], lay->units[c]);
    return strcmp(buf, want) == 0;
}

static int is_used(const ingest_read_options *opt, const ingest_csv_layout *lay, size_t c)
{
    for (size_t i = 0; i < opt->n_used_names; i++)
        if (opt->used_names[i] != NULL && column_is(lay, c, opt->used_names[i]))
            return 1;
    return 0;
}

/* "a, b, c" (shortened to fit) for messages. */
static void list_columns(const ingest_csv_layout *lay, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t c = 0; c < lay->n_cols && used + 1 < len; c++) {
        int k = snprintf(buf + used, len - used, "%s%s", c > 0 ? ", " : "", lay->names[c]);
        if (k < 0 || (size_t)k >= len - used) {
            if (len > 4)
                memcpy(buf + len - 4, "...", 4);
            return;
        }
        used += (size_t)k;
    }
}

/* ---------------------------------------------------------- time base -- */

/* Median of the n - 1 intervals of t (NaN when n < 2; *nomem set to 1 and
 * NaN when out of memory). */
static double median_interval(const double *t, size_t n, int *nomem)
{
    if (n < 2)
        return NAN;
    size_t m = n - 1;
    double *d = ingest_csv_alloc_doubles(m);
    if (d == NULL) {
        *nomem = 1;
        return NAN;
    }
    for (size_t i = 0; i < m; i++)
        d[i] = t[i + 1] - t[i];
    double med = shimmy_median(d, m);
    free(d);
    return med;
}

static int all_integers_from(const double *t, size_t n, double min)
{
    if (n == 0 || !(fabs(t[0]) >= min))
        return 0;
    for (size_t i = 0; i < n; i++)
        if (t[i] != floor(t[i]))
            return 0;
    return 1;
}

/* Epoch ranges without a unit: values from 2000-01-01 to 2100-01-01 in s,
 * ms or us are Unix times in that unit (ns: from NS_TIMESTAMP_MIN). */
#define EPOCH_MIN_S 946684800.0
#define EPOCH_MAX_S 4102444800.0

static int all_in(const double *t, size_t n, double lo, double hi)
{
    return n > 0 && t[0] >= lo && t[n - 1] <= hi && t[n - 1] >= lo;
}

/* Converts the time column to seconds (see the file comment) and sets the
 * resolution fields of its time base *tbv. */
static shimmy_status time_to_seconds(csv_job *job, size_t tc, double *t, size_t n,
                                     ingest_timebase *tbv)
{
    const char *name = job->lay.names[tc], *unit = job->lay.units[tc], *what;
    int known, digits;
    double quantum;
    ingest_csv_time_resolution(t, n, &quantum, &digits);
    double factor = ingest_csv_time_factor(name, unit, &known, &what);
    double origin_units = 0.0; /* subtracted before scaling (epoch) */
    const char *tf = job->opt->time_format;
    if (tf != NULL) {
        /* [recording] time_format: the unit (and epoch) as given */
        static const char *const units[] = {"s", "ms", "us", "ns"};
        static const double f[] = {1.0, 1e-3, 1e-6, 1e-9};
        int unix_time = strncmp(tf, "unix_", 5) == 0;
        const char *u = unix_time ? tf + 5 : tf;
        for (int k = 0; k < 4; k++)
            if (strcmp(u, units[k]) == 0) {
                factor = f[k];
                what = units[k];
                known = 1;
                tbv->origin = unix_time ? INGEST_ORIGIN_UNIX : INGEST_ORIGIN_RELATIVE;
                ingest_recording_note(job->rec, "time column '%s': time_format = %s (gear file)",
                                      name, tf);
                tf = "";
                break;
            }
        if (tf[0] != '\0')
            return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                               "%s: time column '%s' holds numbers, but the gear file says "
                               "time_format = %s (times written as text)",
                               job->path, name, tf);
    } else if (!known)
        ingest_recording_note(job->rec,
                              "time column '%s' has the unit '%s', which is not a time "
                              "unit (s, ms, us, ns, min, h): taken as seconds",
                              name, unit);
    else if (what[0] == '\0' && all_integers_from(t, n, NS_TIMESTAMP_MIN)) {
        factor = 1e-9;
        what = "ns";
        ingest_recording_note(job->rec,
                              "time column '%s' has no unit and holds integers from %.0f: "
                              "taken as nanoseconds",
                              name, t[0]);
        tbv->origin = INGEST_ORIGIN_UNIX;
    } else if (what[0] == '\0') {
        static const double f[] = {1.0, 1e-3, 1e-6};
        static const char *const u[] = {"s", "ms", "us"};
        for (int k = 0; k < 3; k++)
            if (all_in(t, n, EPOCH_MIN_S / f[k], EPOCH_MAX_S / f[k])) {
                factor = f[k];
                what = k == 0 ? "" : u[k];
                tbv->origin = INGEST_ORIGIN_UNIX;
                ingest_recording_note(job->rec,
                                      "time column '%s' has no unit and holds %.17g to %.17g: "
                                      "taken as Unix time in %s (UTC)",
                                      name, t[0], t[n - 1], u[k]);
                break;
            }
        if (tbv->origin == INGEST_ORIGIN_RELATIVE)
            tbv->unit_assumed = 1; /* judged by ingest_check_time_unit */
    }
    if (tbv->origin == INGEST_ORIGIN_UNIX) {
        /* whole seconds of the first time; exact in the column's numbers */
        origin_units = factor < 1.0 ? floor(t[0] * factor) * nearbyint(1.0 / factor)
                                    : floor(t[0]);
        tbv->origin_s = origin_units * factor;
        /* the digits limit applies to the absolute values: take the coarsest */
        if (digits > 0) {
            double e = floor(log10(fabs(t[n - 1])));
            double r = pow(10.0, e - digits + 1);
            quantum = r > quantum ? r : quantum;
            digits = 0;
        }
    }
    tbv->res_quantum_s = quantum * factor;
    tbv->res_digits = digits;
    tbv->res_unit_s = factor;
    if (factor == 1.0 && origin_units == 0.0)
        return SHIMMY_OK;
    for (size_t i = 0; i < n; i++)
        t[i] = (t[i] - origin_units) * factor;
    if (factor != 1.0)
        ingest_recording_note(job->rec, "time column '%s' is in %s: converted to seconds",
                              name, what);
    return SHIMMY_OK;
}

static shimmy_status time_from_column(csv_job *job, size_t tc, size_t *tb)
{
    size_t n = job->data.n_rows;
    double *t = job->data.values[tc];
    for (size_t i = 0; i < n; i++)
        if (!isfinite(t[i]))
            return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                               "%s:%zu: time column %zu ('%s') has an empty, missing or "
                               "infinite cell (data row %zu)",
                               job->path,
                               ingest_csv_line_of_row(job->fd, job->size, &job->lay, i),
                               tc + 1, job->lay.names[tc], i + 1);
    ingest_timebase tbv;
    memset(&tbv, 0, sizeof tbv);
    shimmy_status st = time_to_seconds(job, tc, t, n, &tbv);
    if (st != SHIMMY_OK)
        return st;
    int nomem = 0;
    double dt = median_interval(t, n, &nomem), rate = 0.0;
    if (nomem)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (dt > 0.0 && isfinite(1.0 / dt))
        rate = 1.0 / dt;
    else if (n > 1)
        ingest_recording_note(job->rec,
                              "time column '%s' does not increase (median interval %g s): "
                              "rate unknown",
                              job->lay.names[tc], dt);
    job->data.values[tc] = NULL; /* the time base owns it now */
    st = ingest_recording_add_timebase(job->rec, n, rate, t[0], t, job->lay.names[tc], tb,
                                       job->err, job->errlen);
    if (st == SHIMMY_OK) {
        ingest_timebase *b = &job->rec->timebases[*tb];
        b->res_quantum_s = tbv.res_quantum_s;
        b->res_digits = tbv.res_digits;
        b->res_unit_s = tbv.res_unit_s;
        b->origin = tbv.origin;
        b->origin_s = tbv.origin_s;
        b->unit_assumed = tbv.unit_assumed;
    }
    return st;
}

/* ------------------------------------------------ times as text -- */

typedef struct clock_cells {
    size_t n;
    long long *whole;
    double *frac;
    int max_digits;
    ingest_csv_clock kind; /* of the first cell */
    size_t bad_line;       /* a cell of another kind (0: none) */
    char bad[64];
} clock_cells;

static int clock_cell(void *ctx, size_t row, const char *text, size_t len, size_t line)
{
    clock_cells *cc = ctx;
    if (row >= cc->n)
        return 1;
    int digits;
    ingest_csv_clock k = ingest_csv_parse_clock(text, len, &cc->whole[row], &cc->frac[row],
                                                &digits);
    if (row == 0)
        cc->kind = k;
    if (k == INGEST_CSV_CLOCK_NONE || k != cc->kind) {
        cc->bad_line = line;
        snprintf(cc->bad, sizeof cc->bad, "%.*s", (int)(len < 60 ? len : 60), text);
        return 1;
    }
    cc->max_digits = digits > cc->max_digits ? digits : cc->max_digits;
    return 0;
}

static void clock_cells_release(clock_cells *cc)
{
    free(cc->whole);
    free(cc->frac);
}

/* Reads column c as times written as text; SHIMMY_ERR_NOT_FOUND (no
 * message) when its first cell is not one, an error naming the line when a
 * later cell is not of the same kind. */
static shimmy_status read_clock_column(csv_job *job, size_t c, clock_cells *cc)
{
    memset(cc, 0, sizeof *cc);
    cc->n = job->data.n_rows;
    cc->whole = calloc(cc->n ? cc->n : 1, sizeof *cc->whole);
    cc->frac = calloc(cc->n ? cc->n : 1, sizeof *cc->frac);
    if (cc->whole == NULL || cc->frac == NULL)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    shimmy_status st =
        ingest_csv_read_column_text(job->fd, job->size, &job->lay, c, clock_cell, cc);
    if (st != SHIMMY_OK)
        return shimmy_errf(job->err, job->errlen, st, "%s: %s while reading column %zu again",
                           job->path, st == SHIMMY_ERR_IO ? "read error" : "out of memory",
                           c + 1);
    if (cc->kind == INGEST_CSV_CLOCK_NONE)
        return SHIMMY_ERR_NOT_FOUND;
    if (cc->bad_line != 0)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                           "%s:%zu: time column %zu ('%s'): '%s' is not a time of the form "
                           "of the first cell (ISO 8601 2026-03-14T10:22:31.5Z, time of day "
                           "10:22:31.5, IRIG day of year 075:10:22:31.5, or a date)",
                           job->path, cc->bad_line, c + 1, job->lay.names[c], cc->bad);
    return SHIMMY_OK;
}

/* A column named date (or starting with "date") holding dates, for a
 * time-of-day column; -1 when none. */
static long find_date_column(const csv_job *job, size_t tc)
{
    for (size_t c = 0; c < job->lay.n_cols; c++)
        if (c != tc && job->data.is_text[c] &&
            strncasecmp(job->lay.names[c], "date", 4) == 0)
            return (long)c;
    return -1;
}

static const char *clock_name(ingest_csv_clock k)
{
    switch (k) {
    case INGEST_CSV_CLOCK_ISO: return "ISO 8601 date and time";
    case INGEST_CSV_CLOCK_TIME_OF_DAY: return "time of day";
    case INGEST_CSV_CLOCK_DAY_OF_YEAR: return "IRIG day-of-year time";
    case INGEST_CSV_CLOCK_DATE: return "date";
    case INGEST_CSV_CLOCK_NONE: break;
    }
    return "text";
}

/* The time base of a time column written as text (and a date column). */
static shimmy_status time_from_text(csv_job *job, size_t tc, size_t *tb)
{
    clock_cells cc, dc;
    memset(&dc, 0, sizeof dc);
    shimmy_status st = read_clock_column(job, tc, &cc);
    if (st == SHIMMY_ERR_NOT_FOUND)
        st = shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                         "%s:%zu: the time column %zu ('%s') holds text ('%s') that is not a "
                         "time (ISO 8601 2026-03-14T10:22:31.5Z, time of day 10:22:31.5, IRIG "
                         "075:10:22:31.5, or numbers)",
                         job->path, job->data.text_line[tc], tc + 1, job->lay.names[tc],
                         job->data.text_example[tc]);
    int origin = cc.kind == INGEST_CSV_CLOCK_ISO           ? INGEST_ORIGIN_UNIX
                 : cc.kind == INGEST_CSV_CLOCK_DAY_OF_YEAR ? INGEST_ORIGIN_DAY_OF_YEAR
                                                           : INGEST_ORIGIN_TIME_OF_DAY;
    if (st == SHIMMY_OK && cc.kind == INGEST_CSV_CLOCK_DATE)
        st = shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                         "%s:%zu: the time column %zu ('%s') holds dates only ('%s'): the "
                         "time of day is needed",
                         job->path, job->data.text_line[tc], tc + 1, job->lay.names[tc],
                         job->data.text_example[tc]);
    long date_col = -1;
    if (st == SHIMMY_OK && cc.kind == INGEST_CSV_CLOCK_TIME_OF_DAY &&
        (date_col = find_date_column(job, tc)) >= 0) {
        st = read_clock_column(job, (size_t)date_col, &dc);
        if (st == SHIMMY_OK && dc.kind == INGEST_CSV_CLOCK_DATE) {
            for (size_t i = 0; i < cc.n; i++)
                cc.whole[i] += dc.whole[i];
            origin = INGEST_ORIGIN_UNIX;
            job->date_col = date_col;
        } else if (st == SHIMMY_ERR_NOT_FOUND || st == SHIMMY_OK)
            st = SHIMMY_OK, date_col = -1;
    }
    size_t n = job->data.n_rows;
    double *t = st == SHIMMY_OK ? malloc((n ? n : 1) * sizeof *t) : NULL;
    if (st == SHIMMY_OK && t == NULL)
        st = shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (st != SHIMMY_OK) {
        clock_cells_release(&cc);
        clock_cells_release(&dc);
        return st;
    }
    /* times of day past midnight: + 1 day each time the clock goes back
     * by more than 12 h */
    long long day_add = 0, origin_whole = cc.whole[0];
    size_t rollovers = 0;
    for (size_t i = 0; i < n; i++) {
        if (origin == INGEST_ORIGIN_TIME_OF_DAY && i > 0 &&
            cc.whole[i] < cc.whole[i - 1] - 43200) {
            day_add += 86400;
            rollovers++;
        }
        long long w = cc.whole[i] + (origin == INGEST_ORIGIN_TIME_OF_DAY ? day_add : 0);
        t[i] = (double)(w - origin_whole) + cc.frac[i];
    }
    ingest_recording_note(job->rec,
                          "time column '%s' holds %s text (%s ...)%s%s%s: read as seconds from its "
                          "first whole second%s",
                          job->lay.names[tc], clock_name(cc.kind), job->data.text_example[tc],
                          date_col >= 0 ? ", with the dates of column '" : "",
                          date_col >= 0 ? job->lay.names[date_col] : "",
                          date_col >= 0 ? "'" : "",
                          origin == INGEST_ORIGIN_UNIX ? " (UTC unless a zone is given)" : "");
    if (rollovers > 0)
        ingest_recording_note(job->rec, "time column '%s' passes midnight %zu time%s: a day "
                                        "added each time",
                              job->lay.names[tc], rollovers, rollovers == 1 ? "" : "s");
    int nomem = 0;
    double dt = median_interval(t, n, &nomem);
    if (nomem) {
        free(t);
        clock_cells_release(&cc);
        clock_cells_release(&dc);
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    st = ingest_recording_add_timebase(job->rec, n, dt > 0.0 ? 1.0 / dt : 0.0, t[0], t,
                                       job->lay.names[tc], tb, job->err, job->errlen);
    if (st == SHIMMY_OK) {
        ingest_timebase *b = &job->rec->timebases[*tb];
        b->res_quantum_s = pow(10.0, -cc.max_digits);
        b->res_digits = 0;
        b->res_unit_s = 1.0;
        b->origin = origin;
        b->origin_s = (double)origin_whole;
    }
    clock_cells_release(&cc);
    clock_cells_release(&dc);
    return st;
}

/* The time column under the rule of the file comment; -1 when none. */
static shimmy_status choose_time_column(csv_job *job, long *tc)
{
    const ingest_csv_layout *lay = &job->lay;
    const ingest_read_options *opt = job->opt;
    *tc = -1;
    if (opt->time_name != NULL) {
        for (size_t c = 0; c < lay->n_cols && *tc < 0; c++)
            if (column_is(lay, c, opt->time_name))
                *tc = (long)c;
        char cols[400];
        list_columns(lay, cols, sizeof cols);
        if (*tc < 0)
            return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOT_FOUND,
                               "%s: no column '%s' for the time; the columns are: %s",
                               job->path, opt->time_name, cols);
        if (job->data.is_text[*tc]) {
            /* times written as text, or an error naming the cell */
            clock_cells cc;
            shimmy_status st = read_clock_column(job, (size_t)*tc, &cc);
            clock_cells_release(&cc);
            if (st == SHIMMY_ERR_NOT_FOUND)
                return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                                   "%s:%zu: the time column %ld ('%s') holds text ('%s')",
                                   job->path, job->data.text_line[*tc], *tc + 1,
                                   lay->names[*tc], job->data.text_example[*tc]);
            if (st != SHIMMY_OK)
                return st;
            job->time_text = 1;
        }
        return SHIMMY_OK;
    }
    if (opt->rate_hz > 0.0)
        return SHIMMY_OK;
    int *usable = malloc(lay->n_cols * sizeof *usable);
    if (usable == NULL)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < lay->n_cols; c++)
        usable[c] = 1;
    long any = ingest_csv_find_time_column(lay->names, usable, lay->n_cols);
    for (size_t c = 0; c < lay->n_cols; c++)
        usable[c] = !job->data.is_text[c];
    *tc = ingest_csv_find_time_column(lay->names, usable, lay->n_cols);
    free(usable);
    if (any >= 0 && *tc < 0 && job->data.is_text[any]) {
        /* no numeric time column: times written as text? */
        clock_cells cc;
        shimmy_status st = read_clock_column(job, (size_t)any, &cc);
        clock_cells_release(&cc);
        if (st == SHIMMY_OK && cc.kind != INGEST_CSV_CLOCK_DATE) {
            *tc = any; /* times written as text */
            job->time_text = 1;
            return SHIMMY_OK;
        }
        if (st != SHIMMY_OK && st != SHIMMY_ERR_NOT_FOUND)
            return st;
    }
    if (any >= 0 && any != *tc && job->data.is_text[any])
        ingest_recording_note(job->rec,
                              "column '%s' looks like the time but holds text ('%s', line "
                              "%zu): not used as the time",
                              lay->names[any], job->data.text_example[any],
                              job->data.text_line[any]);
    return SHIMMY_OK;
}

static shimmy_status add_time_base(csv_job *job, long tc, size_t *tb)
{
    const ingest_read_options *opt = job->opt;
    size_t n = job->data.n_rows;
    if (tc >= 0 && job->time_text)
        return time_from_text(job, (size_t)tc, tb);
    if (tc >= 0)
        return time_from_column(job, (size_t)tc, tb);
    if (opt->time_name == NULL && opt->rate_hz > 0.0)
        return ingest_recording_add_timebase(job->rec, n, opt->rate_hz, opt->start_s, NULL,
                                             "rate", tb, job->err, job->errlen);
    if (opt->time_name == NULL && job->lay.meta_rate_hz > 0.0) {
        ingest_recording_note(job->rec,
                              "no time column: the sample rate %.9g Hz of the metadata above "
                              "the header is used, from 0 s",
                              job->lay.meta_rate_hz);
        return ingest_recording_add_timebase(job->rec, n, job->lay.meta_rate_hz, 0.0, NULL,
                                             "metadata", tb, job->err, job->errlen);
    }
    ingest_recording_note(job->rec,
                          "no time column (looked for time, t, timestamp, time..., ... time) "
                          "and no rate given: the samples are indexed; name the time column "
                          "or give the rate in the gear file");
    return ingest_recording_add_timebase(job->rec, n, 0.0, 0.0, NULL, "index", tb, job->err,
                                         job->errlen);
}

/* ------------------------------------------------------ markers -- */

typedef struct marker_scan {
    const csv_job *job;
    const ingest_timebase *tb;
    size_t tb_index;
    size_t found;
    const char *name;
} marker_scan;

static int marker_cell(void *ctx, size_t row, const char *text, size_t len, size_t line)
{
    marker_scan *m = ctx;
    double v;
    if (len == 0 || ingest_csv_parse_number(text, len, m->job->lay.decimal_comma, &v) == 1 ||
        ingest_csv_is_nan_token(text, len))
        return 0;
    if (m->found++ < 20) {
        double t = row < m->tb->n ? (m->tb->t_s != NULL ? m->tb->t_s[row]
                                                        : m->tb->t0_s + (m->tb->rate_hz > 0
                                                                             ? (double)row /
                                                                                   m->tb->rate_hz
                                                                             : (double)row))
                                  : NAN;
        ingest_recording_note(m->job->rec, "marker '%.*s' in column '%s' at %.9g s (line %zu)",
                              (int)(len < 60 ? len : 60), text, m->name, t, line);
        /* and an event of the recording (out of memory: the note stays) */
        char e[8];
        ingest_recording_add_event(m->job->rec, text, len, m->name, m->tb_index, t, line, e,
                                   sizeof e);
    }
    return 0;
}

/* A column the gear file does not use that holds numbers, then text: a
 * marker column when it has a few labels (each kept as a note with its
 * time), else skipped with a note. */
static void note_mixed_column(csv_job *job, size_t c, size_t tb)
{
    marker_scan m = {.job = job, .tb = &job->rec->timebases[tb], .tb_index = tb,
                     .name = job->lay.names[c]};
    size_t before = job->rec->n_notes;
    ingest_csv_read_column_text(job->fd, job->size, &job->lay, c, marker_cell, &m);
    if (m.found > 0 && m.found <= 20) {
        ingest_recording_note(job->rec,
                              "column %zu ('%s') holds numbers and %zu text label%s (first "
                              "'%s', line %zu); the gear file does not use it: kept as "
                              "markers (events of the recording), not as a channel",
                              c + 1, job->lay.names[c], m.found, m.found == 1 ? "" : "s",
                              job->data.text_example[c], job->data.text_line[c]);
        return;
    }
    /* many labels: not a marker column; drop the label notes and events */
    while (job->rec->n_notes > before)
        free(job->rec->notes[--job->rec->n_notes]);
    size_t k = 0, ne = job->rec->n_events; /* in time order: this column's anywhere */
    for (size_t i = 0; i < ne; i++) {
        ingest_event *ev = &job->rec->events[i];
        if (strcmp(ev->source, job->lay.names[c]) == 0) {
            free(ev->label);
            free(ev->source);
        } else
            job->rec->events[k++] = *ev;
    }
    job->rec->n_events = k;
    ingest_recording_note(job->rec,
                          "column %zu ('%s') holds numbers and text ('%s', line %zu); the gear "
                          "file does not use it: skipped",
                          c + 1, job->lay.names[c], job->data.text_example[c],
                          job->data.text_line[c]);
}

/* ----------------------------------------------------------- channels -- */

static shimmy_status add_channels(csv_job *job, long tc, size_t tb)
{
    const ingest_csv_layout *lay = &job->lay;
    for (size_t c = 0; c < lay->n_cols; c++) {
        if ((long)c == tc || (long)c == job->date_col)
            continue;
        if (job->data.mixed[c]) {
            note_mixed_column(job, c, tb);
            continue;
        }
        if (job->data.is_text[c]) {
            if (is_used(job->opt, lay, c))
                return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                                   "%s:%zu: column %zu ('%s'), used by the gear file, "
                                   "holds text: '%s' is not a number",
                                   job->path, job->data.text_line[c], c + 1, lay->names[c],
                                   job->data.text_example[c]);
            const char *ex = job->data.text_example[c];
            double v;
            int comma = lay->delim != ';' && ingest_csv_parse_number(ex, strlen(ex), 1, &v) == 1;
            ingest_recording_note(job->rec, "column %zu ('%s') is text ('%s', line %zu): skipped%s",
                                  c + 1, lay->names[c], ex, job->data.text_line[c],
                                  comma ? " (a decimal comma is read only when ';' is the "
                                          "delimiter)"
                                        : "");
            continue;
        }
        double *v = job->data.values[c];
        job->data.values[c] = NULL;
        shimmy_status st = ingest_recording_add_channel(job->rec, lay->names[c], lay->units[c],
                                                        v, tb, job->err, job->errlen);
        if (st != SHIMMY_OK)
            return st;
        const ingest_channel *ch = &job->rec->channels[job->rec->n_channels - 1];
        if (ch->nan_count > 0)
            ingest_recording_note(job->rec,
                                  "column '%s': %zu of %zu cells empty or missing (NaN)",
                                  ch->name, ch->nan_count, job->data.n_rows);
    }
    if (job->rec->n_channels == 0) {
        size_t t = 0;
        while (t < lay->n_cols && !job->data.is_text[t])
            t++;
        if (t == lay->n_cols)
            return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                               "%s: no numeric column besides the time", job->path);
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                           "%s:%zu: no numeric column%s: column %zu ('%s') holds text "
                           "('%s'), and so do the others",
                           job->path, job->data.text_line[t],
                           tc >= 0 ? " besides the time" : "", t + 1, lay->names[t],
                           job->data.text_example[t]);
    }
    return SHIMMY_OK;
}

static shimmy_status describe(csv_job *job)
{
    const ingest_csv_layout *lay = &job->lay;
    char buf[256];
    snprintf(buf, sizeof buf, "CSV, %s delimiter, %s line ends%s%s%s",
             lay->delim == '\t' ? "tab" : lay->delim == ';' ? "';'" : "','",
             lay->term == '\r' ? "CR" : lay->crlf ? "CRLF" : "LF",
             lay->decimal_comma && (lay->delim == ';' || job->opt->decimal == ',')
                 ? ", decimal comma"
                 : "",
             lay->bom ? ", UTF-8 byte-order mark" : "",
             lay->units_row ? ", units in the second row" : "");
    job->rec->format = INGEST_FORMAT_CSV;
    job->rec->source_path = shimmy_strdup(job->path);
    job->rec->format_detail = shimmy_strdup(buf);
    if (lay->n_comments > 0)
        ingest_recording_note(job->rec, "%zu comment or blank line%s before the header skipped",
                              lay->n_comments, lay->n_comments == 1 ? "" : "s");
    if (lay->header_trailing)
        ingest_recording_note(job->rec,
                              "the header ends with a delimiter: its empty last field is "
                              "ignored");
    if (job->rec->source_path == NULL || job->rec->format_detail == NULL)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    return SHIMMY_OK;
}

static shimmy_status build_recording(csv_job *job)
{
    if (job->data.n_rows == 0)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_FORMAT,
                           "%s:%zu: no data rows after the header", job->path,
                           job->lay.data_line);
    long tc;
    size_t tb;
    shimmy_status st = choose_time_column(job, &tc);
    if (st == SHIMMY_OK)
        st = add_time_base(job, tc, &tb);
    if (st == SHIMMY_OK)
        st = add_channels(job, tc, tb);
    if (st == SHIMMY_OK)
        st = describe(job);
    return st;
}

/* With a gear file (opt->used_names), the columns it does not use and
 * that cannot be the time are lenient: text after numbers makes them text
 * columns (skipped or markers) instead of an error. */
static shimmy_status mark_lenient(csv_job *job)
{
    ingest_csv_layout *lay = &job->lay;
    if (job->opt->n_used_names == 0 || lay->n_cols == 0)
        return SHIMMY_OK;
    lay->lenient = calloc(lay->n_cols, 1);
    int *all = malloc(lay->n_cols * sizeof *all);
    if (lay->lenient == NULL || all == NULL) {
        free(all);
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    for (size_t c = 0; c < lay->n_cols; c++)
        all[c] = 1;
    long tc = ingest_csv_find_time_column(lay->names, all, lay->n_cols);
    free(all);
    for (size_t c = 0; c < lay->n_cols; c++)
        lay->lenient[c] = !is_used(job->opt, lay, c) && (long)c != tc &&
                          !(job->opt->time_name != NULL && column_is(lay, c, job->opt->time_name));
    return SHIMMY_OK;
}

/* ------------------------------------------------------------- entry -- */

static shimmy_status open_input(csv_job *job, unsigned char **head, size_t *n, size_t limit)
{
    if (job->fd < 0)
        job->fd = open(job->path, O_RDONLY | O_CLOEXEC);
    if (job->fd < 0)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_IO, "%s: cannot open: %s",
                           job->path, strerror(errno));
    struct stat sb;
    if (fstat(job->fd, &sb) != 0 || !S_ISREG(sb.st_mode))
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_IO,
                           "%s: not a regular file", job->path);
    job->size = sb.st_size;
    size_t want = (off_t)limit < sb.st_size ? limit : (size_t)sb.st_size;
    *head = malloc(want > 0 ? want : 1);
    if (*head == NULL)
        return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    size_t got = 0;
    while (got < want) {
        ssize_t r = pread(job->fd, *head + got, want - got, (off_t)got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return shimmy_errf(job->err, job->errlen, SHIMMY_ERR_IO, "%s: read error: %s",
                               job->path, r < 0 ? strerror(errno) : "unexpected end");
        got += (size_t)r;
    }
    *n = got;
    return SHIMMY_OK;
}

static int worker_count(const ingest_read_options *opt)
{
    if (opt->threads > 0)
        return opt->threads;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)(n < 64 ? n : 64) : 1;
}

shimmy_status ingest_read_csv(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen)
{
    ingest_csv_tuning tune;
    ingest_csv_tuning_default(&tune);
    return ingest_csv_read_tuned(path, opt, &tune, rec, err, errlen);
}

static shimmy_status read_csv(const char *path, int fd, const ingest_read_options *opt,
                              const ingest_csv_tuning *tune, ingest_recording *rec, char *err,
                              size_t errlen);

shimmy_status ingest_csv_read_fd(const char *path, int fd, const ingest_read_options *opt,
                                 ingest_recording *rec, char *err, size_t errlen)
{
    ingest_csv_tuning tune;
    ingest_csv_tuning_default(&tune);
    return read_csv(path, fd, opt, &tune, rec, err, errlen);
}

shimmy_status ingest_csv_read_tuned(const char *path, const ingest_read_options *opt,
                                    const ingest_csv_tuning *tune, ingest_recording *rec,
                                    char *err, size_t errlen)
{
    return read_csv(path, -1, opt, tune, rec, err, errlen);
}

static shimmy_status read_csv(const char *path, int fd, const ingest_read_options *opt,
                              const ingest_csv_tuning *tune, ingest_recording *rec, char *err,
                              size_t errlen)
{
    int own_fd = fd < 0;
    ingest_read_options defaults;
    if (opt == NULL) {
        ingest_read_options_init(&defaults);
        opt = &defaults;
    }
    ingest_recording_release(rec);
    csv_job job = {.path = path, .opt = opt, .fd = fd, .rec = rec, .err = err,
                   .errlen = errlen, .date_col = -1};
    unsigned char *head = NULL;
    size_t n = 0;
    /* The layout from the first MiB; when the header (after a long
     * metadata block) does not end within it, from 8x more, up to 64 MiB. */
    shimmy_status st;
    for (size_t limit = INGEST_CSV_HEAD_BYTES;; limit *= 8) {
        st = open_input(&job, &head, &n, limit);
        if (st == SHIMMY_OK)
            st = ingest_csv_sniff(path, head, n, (off_t)n == job.size, opt, rec, &job.lay,
                                  err, errlen);
        free(head);
        head = NULL;
        if (st != SHIMMY_ERR_FORMAT || (off_t)n >= job.size || limit >= INGEST_CSV_HEAD_MAX ||
            !job.lay.head_short)
            break;
        ingest_recording_release(rec); /* the notes of the shorter head */
    }
    if (st == SHIMMY_OK)
        st = mark_lenient(&job);
    if (st == SHIMMY_OK) {
        st = ingest_csv_parse_data(path, job.fd, job.size, &job.lay, worker_count(opt), tune,
                                   &job.data, err, errlen);
        if (st == SHIMMY_OK)
            st = build_recording(&job);
        ingest_csv_data_release(&job.data);
    }
    ingest_csv_layout_release(&job.lay); /* also when mark_lenient failed */
    if (job.fd >= 0 && own_fd)
        close(job.fd);
    if (st != SHIMMY_OK)
        ingest_recording_release(rec);
    return st;
}
