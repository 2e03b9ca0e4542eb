/* csv_sniff.c - the layout of a CSV file from its first bytes: encoding
 * (UTF-8 with or without byte-order mark; UTF-16 and NUL bytes refused),
 * line ends, comment lines before the header, the delimiter, the header
 * (names and "name [unit]" / "name (unit)"), and whether the second row
 * holds units. The rules are documented in csv_reader.c. */
#include "ingest/csv_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ingest_csv_layout_release(ingest_csv_layout *lay)
{
    if (lay == NULL)
        return;
    for (size_t c = 0; c < lay->n_cols; c++) {
        if (lay->names != NULL)
            free(lay->names[c]);
        if (lay->units != NULL)
            free(lay->units[c]);
    }
    free(lay->names);
    free(lay->units);
    free(lay->lenient);
    memset(lay, 0, sizeof *lay);
}

/* 1-based line of byte offset `off` in head: line ends counted before it. */
static size_t line_of_offset(const unsigned char *head, size_t off)
{
    size_t line = 1;
    for (size_t i = 0; i < off; i++)
        if (head[i] == '\n' || (head[i] == '\r' && (i + 1 >= off || head[i + 1] != '\n')))
            line++;
    return line;
}

static shimmy_status check_encoding(const char *path, const unsigned char *head, size_t n,
                                    char *err, size_t errlen)
{
    if (n >= 2 && ((head[0] == 0xFF && head[1] == 0xFE) || (head[0] == 0xFE && head[1] == 0xFF)))
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s:1: UTF-16 text (byte-order mark %02X %02X): save the file "
                           "as UTF-8",
                           path, head[0], head[1]);
    const unsigned char *nul = memchr(head, 0, n);
    if (nul != NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s:%zu: NUL byte at offset %zu: the file is binary or UTF-16 "
                           "text, not UTF-8 CSV",
                           path, line_of_offset(head, (size_t)(nul - head)),
                           (size_t)(nul - head));
    return SHIMMY_OK;
}

/* Offset just after the line that starts at pos (or n). */
static size_t next_line(const unsigned char *s, size_t n, size_t pos, unsigned char term)
{
    const unsigned char *eol = memchr(s + pos, term, n - pos);
    return eol != NULL ? (size_t)(eol - s) + 1 : n;
}

/* Line ends from the first one in the file: LF, CRLF or CR alone. */
static void detect_line_ends(const unsigned char *s, size_t n, size_t pos,
                             ingest_csv_layout *lay)
{
    lay->term = '\n';
    for (size_t i = pos; i < n; i++) {
        if (s[i] == '\n')
            return;
        if (s[i] == '\r') {
            if (i + 1 < n && s[i + 1] == '\n')
                lay->crlf = 1;
            else
                lay->term = '\r';
            return;
        }
    }
}

/* Skips blank lines and lines whose first non-blank character is '#'.
 * Returns the offset of the header line. */
static size_t skip_comments(const unsigned char *s, size_t n, size_t pos,
                            ingest_csv_layout *lay, size_t *line, size_t *last_comment,
                            size_t *last_comment_line)
{
    *last_comment = (size_t)-1;
    while (pos < n) {
        size_t i = pos;
        while (i < n && (s[i] == ' ' || s[i] == '\t'))
            i++;
        if (i < n && s[i] != '#' && s[i] != '\r' && s[i] != '\n')
            return pos;
        if (i < n && s[i] == '#') {
            i++;
            while (i < n && s[i] == ' ')
                i++;
            *last_comment = i; /* the text after '# ' */
            *last_comment_line = *line;
        }
        pos = next_line(s, n, pos, lay->term);
        lay->n_comments++;
        (*line)++;
    }
    return pos;
}

/* The candidate delimiters, in the order that breaks ties. */
static const unsigned char candidates[4] = {',', ';', '\t', '|'};
#define N_CANDIDATES 4

/* Occurrences of each candidate outside double quotes in one line. */
static void count_delimiters(const unsigned char *s, size_t n, size_t pos,
                             unsigned char term, size_t counts[N_CANDIDATES])
{
    for (int k = 0; k < N_CANDIDATES; k++)
        counts[k] = 0;
    int quoted = 0;
    for (size_t i = pos; i < n && s[i] != term; i++) {
        if (s[i] == '"')
            quoted = !quoted;
        else if (!quoted)
            for (int k = 0; k < N_CANDIDATES; k++)
                counts[k] += s[i] == candidates[k];
    }
}

/* The candidate found most often in the header line; a tie goes to the one
 * found as often in the next line, then to the order , ; tab |. No
 * candidate at all: a single column (',' is then as good as any). */
static unsigned char choose_delimiter(const unsigned char *s, size_t n, size_t pos,
                                      unsigned char term)
{
    size_t h[N_CANDIDATES], d[N_CANDIDATES];
    count_delimiters(s, n, pos, term, h);
    count_delimiters(s, n, next_line(s, n, pos, term), term, d);
    int best = -1;
    for (int i = 0; i < N_CANDIDATES; i++) {
        if (h[i] == 0)
            continue;
        if (best < 0 || h[i] > h[best] ||
            (h[i] == h[best] && d[i] == h[i] && d[best] != h[best]))
            best = i;
    }
    return best < 0 ? ',' : candidates[best];
}

/* Fields of the line at pos split at delim (outside quotes). */
static size_t count_fields(const unsigned char *s, size_t n, size_t pos, unsigned char term,
                           unsigned char delim)
{
    size_t f = 1;
    int quoted = 0;
    for (size_t i = pos; i < n && s[i] != term; i++) {
        if (s[i] == '"')
            quoted = !quoted;
        else if (!quoted && s[i] == delim)
            f++;
    }
    return f;
}

/* 1 when the line at pos ends within the head (a complete line). */
static int complete_line(const unsigned char *s, size_t n, size_t pos, unsigned char term)
{
    return memchr(s + pos, term, n - pos) != NULL;
}

static int blank_line(const unsigned char *s, size_t n, size_t pos)
{
    while (pos < n && (s[pos] == ' ' || s[pos] == '\t'))
        pos++;
    return pos >= n || s[pos] == '\r' || s[pos] == '\n';
}

/* A table of *fields columns starts at pos: at least two fields, and the
 * next two lines that are not blank have as many (or one more or one less:
 * a trailing delimiter in the rows or in the header). */
static int table_starts(const unsigned char *s, size_t n, size_t pos, unsigned char term,
                        size_t *fields, int *checked)
{
    unsigned char d = choose_delimiter(s, n, pos, term);
    size_t f = count_fields(s, n, pos, term, d);
    *fields = f;
    *checked = 0;
    if (f < 2)
        return 0;
    size_t p = pos;
    for (int k = 0; k < 2; k++) {
        do {
            if (!complete_line(s, n, p, term))
                return 1; /* the head ends: nothing against it */
            p = next_line(s, n, p, term);
        } while (p < n && blank_line(s, n, p));
        if (p >= n)
            return 1;
        size_t g = count_fields(s, n, p, term, d);
        if (g + 1 < f || g > f + 1)
            return 0;
        (*checked)++;
    }
    return 1;
}

/* Every field of the line at pos is a number (a data row). */
static int numeric_line(const unsigned char *s, size_t n, size_t pos, unsigned char term,
                        unsigned char delim, int decimal_comma)
{
    size_t i = pos, fields = 0;
    while (i <= n) {
        size_t j = i;
        while (j < n && s[j] != delim && s[j] != term && s[j] != '\r')
            j++;
        size_t a = i, b = j;
        while (a < b && s[a] == ' ')
            a++;
        while (b > a && s[b - 1] == ' ')
            b--;
        double v;
        if (b > a && ingest_csv_parse_number((const char *)s + a, b - a, decimal_comma, &v) != 1)
            return 0;
        fields++;
        if (j >= n || s[j] != delim)
            break;
        i = j + 1;
    }
    return fields > 0;
}

/* A sample rate in a metadata line ("Sample rate: 1024 Hz", "Sampling
 * frequency = 2 kHz", "fs,1000"); 0 when none. */
static double metadata_rate(const char *line)
{
    static const char *const keys[] = {"sample rate",        "sampling rate",
                                       "sample frequency",   "sampling frequency",
                                       "samplerate",         "sampling_rate",
                                       "sample_rate",        "scan rate",
                                       "fs"};
    char low[160];
    size_t n = 0;
    for (; line[n] != '\0' && n + 1 < sizeof low; n++)
        low[n] = (char)((line[n] >= 'A' && line[n] <= 'Z') ? line[n] + 32 : line[n]);
    low[n] = '\0';
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        size_t kl = strlen(keys[k]);
        if (strncmp(low, keys[k], kl) != 0)
            continue;
        const char *p = low + kl;
        while (*p == ' ' || *p == '\t' || *p == ':' || *p == '=' || *p == ',' || *p == ';' ||
               *p == '"' || (*p == '(' ) || *p == 'h' || *p == 'z' || *p == ')')
            p++; /* "Sample rate (Hz): 1024" too */
        char *end;
        double v = strtod(p, &end);
        if (end == p || !(v > 0.0) || !isfinite(v))
            return 0.0;
        while (*end == ' ' || *end == '"')
            end++;
        if (strncmp(end, "khz", 3) == 0)
            v *= 1e3;
        else if (strncmp(end, "mhz", 3) == 0)
            v *= 1e6;
        return v;
    }
    return 0.0;
}

/* A "Units:" / "Unit =" line (the list form of metadata_units) at p: never
 * the start of the table, however many fields it has. */
static int units_list_line(const unsigned char *s, size_t n, size_t p)
{
    static const char key[] = "unit";
    size_t i = 0;
    for (; i < 4; i++)
        if (p + i >= n || (s[p + i] | 0x20) != key[i])
            return 0;
    if (p + i < n && (s[p + i] | 0x20) == 's')
        i++;
    while (p + i < n && (s[p + i] == ' ' || s[p + i] == '\t'))
        i++;
    return p + i < n && (s[p + i] == ':' || s[p + i] == '=');
}

/* Units in a metadata line, for columns that have none: "Units: s, g, g"
 * (a list, one per column, separated by ',', ';', tabs or blanks) or
 * "Channel 3 unit: g" / "Unit 3: g" (column 3 of the header, 1-based, the
 * time column included). */
static void metadata_units(const char *line, size_t lineno, ingest_csv_layout *lay)
{
    char low[160];
    size_t n = 0;
    for (; line[n] != '\0' && n + 1 < sizeof low; n++)
        low[n] = (char)((line[n] >= 'A' && line[n] <= 'Z') ? line[n] + 32 : line[n]);
    low[n] = '\0';
    const char *p = low;
    long col = -1;
    if (strncmp(p, "channel", 7) == 0) {
        p += 7;
        char *end;
        col = strtol(p, &end, 10);
        if (end == p || col < 1)
            return;
        p = end;
        while (*p == ' ')
            p++;
        if (strncmp(p, "unit", 4) != 0)
            return;
        p += 4;
    } else if (strncmp(p, "unit", 4) == 0) {
        p += 4;
    } else
        return;
    if (*p == 's')
        p++;
    while (*p == ' ' || *p == '\t')
        p++;
    if (col < 0 && *p >= '0' && *p <= '9') { /* "Unit 3: g" */
        char *end;
        col = strtol(p, &end, 10);
        if (col < 1)
            return;
        p = end;
        while (*p == ' ')
            p++;
    }
    if (*p != ':' && *p != '=')
        return;
    p++;
    while (*p == ' ' || *p == '\t')
        p++;
    const char *value = line + (p - low); /* as written, not lowered */
    if (*value == '\0')
        return;
    if (col > 0) {
        if (lay->n_meta_unit < INGEST_CSV_META_UNITS) {
            lay->meta_unit_col[lay->n_meta_unit] = (size_t)col;
            snprintf(lay->meta_unit[lay->n_meta_unit], sizeof lay->meta_unit[0], "%s", value);
            lay->n_meta_unit++;
        }
    } else if (lay->meta_units_list[0] == '\0') {
        snprintf(lay->meta_units_list, sizeof lay->meta_units_list, "%s", value);
        lay->meta_units_line = lineno;
    }
}

/* The units of metadata_units for the columns that have none (noted). */
static void apply_metadata_units(ingest_csv_layout *lay, ingest_recording *rec)
{
    size_t given = 0;
    for (size_t k = 0; k < lay->n_meta_unit; k++) {
        size_t c = lay->meta_unit_col[k] - 1;
        if (c >= lay->n_cols) {
            ingest_recording_note(rec, "metadata: a unit for channel %zu, but the header has "
                                       "%zu columns: not used",
                                  c + 1, lay->n_cols);
            continue;
        }
        if (lay->units[c][0] != '\0')
            continue;
        char *u = shimmy_strdup(lay->meta_unit[k]);
        if (u == NULL)
            continue;
        free(lay->units[c]);
        lay->units[c] = u;
        given++;
    }
    if (lay->meta_units_list[0] != '\0') {
        /* split at ',' ';' or tabs when there are any, else at blanks */
        char buf[160], *items[128];
        size_t m = 0;
        snprintf(buf, sizeof buf, "%s", lay->meta_units_list);
        const char *seps = strpbrk(buf, ",;\t") != NULL ? ",;\t" : " ";
        char *q = buf;
        while (*q != '\0' && m < 128) {
            size_t len = strcspn(q, seps);
            char *item = q;
            q += len;
            if (*q != '\0')
                *q++ = '\0';
            while (*item == ' ' || *item == '[')
                item++;
            size_t l = strlen(item);
            while (l > 0 && (item[l - 1] == ' ' || item[l - 1] == ']'))
                item[--l] = '\0';
            if (l > 0 || seps[0] == ',')
                items[m++] = item;
        }
        size_t first = m == lay->n_cols ? 0 : m + 1 == lay->n_cols ? 1 : (size_t)-1;
        if (first == (size_t)-1)
            ingest_recording_note(rec,
                                  "metadata line %zu lists %zu units for %zu columns: not "
                                  "used",
                                  lay->meta_units_line, m, lay->n_cols);
        for (size_t k = 0; first != (size_t)-1 && k < m; k++) {
            size_t c = first + k;
            if (lay->units[c][0] != '\0' || items[k][0] == '\0' ||
                strcmp(items[k], "-") == 0)
                continue;
            char *u = shimmy_strdup(items[k]);
            if (u == NULL)
                continue;
            free(lay->units[c]);
            lay->units[c] = u;
            given++;
        }
    }
    if (given > 0)
        ingest_recording_note(rec,
                              "units of %zu column%s taken from the metadata above the header "
                              "(the columns had none)",
                              given, given == 1 ? "" : "s");
}

/* Lines above the header that are not the table (key: value, free text):
 * skipped from pos, each kept as a note; the table starts where a line and
 * the two after it have the same number of fields (table_starts). Returns
 * the position of the header, pos itself when line pos starts the table or
 * no table is found in the head. */
static size_t skip_metadata(const unsigned char *s, size_t n, size_t pos,
                            ingest_csv_layout *lay, size_t *line, ingest_recording *rec)
{
    size_t f0, f = 0;
    int checked;
    if (table_starts(s, n, pos, lay->term, &f0, &checked) && !units_list_line(s, n, pos))
        return pos;
    size_t p = pos, l = *line, count = 0;
    int found = 0;
    while (p < n) {
        if (!blank_line(s, n, p) && table_starts(s, n, p, lay->term, &f, &checked) &&
            checked > 0 && !units_list_line(s, n, p)) {
            found = 1;
            break;
        }
        count++;
        p = next_line(s, n, p, lay->term);
        l++;
    }
    /* narrow lines of text up to the end of the head (not a one-column
     * file of numbers): the table may start beyond it */
    if (!found && f0 < 2 && complete_line(s, n, pos, lay->term) &&
        !numeric_line(s, n, next_line(s, n, pos, lay->term), lay->term, ',', 0))
        lay->need_more = 1;
    /* only a block of clearly narrower lines (key: value, free text) is
     * metadata; a ragged table stays an error of the rows */
    if (!found || !complete_line(s, n, p, lay->term) || f < f0 + 2)
        return pos;
    /* the lines skipped, as notes */
    size_t q = pos, noted = 0;
    for (size_t k = 0; k < count; k++) {
        size_t e = next_line(s, n, q, lay->term), len = e - q;
        while (len > 0 && (s[q + len - 1] == '\n' || s[q + len - 1] == '\r'))
            len--;
        char text[160];
        size_t m = len < sizeof text - 1 ? len : sizeof text - 1;
        memcpy(text, s + q, m);
        text[m] = '\0';
        if (!blank_line(s, n, q)) {
            metadata_units(text, *line + k, lay);
            double r = metadata_rate(text);
            if (r > 0.0 && lay->meta_rate_hz == 0.0)
                lay->meta_rate_hz = r;
            if (noted++ < 40 || r > 0.0) /* the first 40, and any with a rate */
                ingest_recording_note(rec, "line %zu above the header: '%s'", *line + k,
                                      text);
        }
        q = e;
    }
    ingest_recording_note(rec,
                          "%zu line%s of metadata above the header (line %zu) kept as notes",
                          count, count == 1 ? "" : "s", l);
    lay->n_meta = count;
    *line = l;
    return p;
}

/* ------------------------------------------------ header and units rows */

typedef struct head_rows {
    char **cells[2];
    size_t n_cells[2];
    size_t line[2];
    size_t rows;
    int nomem;
    size_t bad_line, bad_col; /* a cell that is not UTF-8 (bad_line 0: none) */
    unsigned bad_byte;
} head_rows;

static void head_field(void *ctx, const char *text, size_t len, size_t col, size_t line)
{
    head_rows *h = ctx;
    if (h->rows >= 2 || h->nomem)
        return;
    size_t bad;
    if (h->bad_line == 0 && ingest_csv_utf8_invalid(text, len, &bad)) {
        h->bad_line = line;
        h->bad_col = col + 1;
        h->bad_byte = (unsigned char)text[bad];
    }
    size_t r = h->rows;
    char **cells = realloc(h->cells[r], (h->n_cells[r] + 1) * sizeof *cells);
    char *copy = malloc(len + 1);
    if (cells == NULL || copy == NULL) {
        if (cells != NULL)
            h->cells[r] = cells;
        free(copy);
        h->nomem = 1;
        return;
    }
    memcpy(copy, text, len + 1);
    h->cells[r] = cells;
    cells[h->n_cells[r]++] = copy;
}

static void head_row(void *ctx, size_t n_fields, size_t line)
{
    (void)n_fields;
    head_rows *h = ctx;
    if (h->rows < 2)
        h->line[h->rows++] = line;
}

static void head_rows_release(head_rows *h)
{
    for (int r = 0; r < 2; r++) {
        for (size_t i = 0; i < h->n_cells[r]; i++)
            free(h->cells[r][i]);
        free(h->cells[r]);
    }
}

/* Feeds the lexer until `want` rows are complete (or the head ends: then a
 * whole file is finished, so that a last row without line end counts). */
static shimmy_status feed_rows(ingest_csv_lexer *lx, head_rows *h, size_t want,
                               const unsigned char *s, size_t n, size_t *pos, int whole)
{
    while (h->rows < want && *pos < n) {
        lx->stop = 0;
        size_t used = 0;
        shimmy_status st = ingest_csv_lexer_feed(lx, (const char *)s + *pos, n - *pos, &used);
        *pos += used;
        if (st != SHIMMY_OK)
            return st;
        if (lx->stop == 0)
            break; /* the head ended inside the row */
    }
    if (h->rows < want && whole && *pos >= n)
        return ingest_csv_lexer_finish(lx);
    return h->nomem ? SHIMMY_ERR_NOMEM : SHIMMY_OK;
}


typedef struct stop_ctx {
    head_rows rows;
    ingest_csv_lexer *lx;
} stop_ctx;

static void stop_field(void *ctx, const char *text, size_t len, size_t col, size_t line)
{
    head_field(&((stop_ctx *)ctx)->rows, text, len, col, line);
}

/* A row has ended: stop feeding after this line (one row at a time). */
static void stop_at_rows(void *ctx, size_t n_fields, size_t line)
{
    stop_ctx *sc = ctx;
    head_row(&sc->rows, n_fields, line);
    sc->lx->stop = 1;
}

static char *trimmed_copy(const char *s, size_t len)
{
    while (len > 0 && (*s == ' ' || *s == '\t'))
        s++, len--;
    while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t'))
        len--;
    char *copy = malloc(len + 1);
    if (copy != NULL) {
        memcpy(copy, s, len);
        copy[len] = '\0';
    }
    return copy;
}

int ingest_csv_split_name_unit(const char *cell, char **name, char **unit)
{
    size_t len = strlen(cell);
    while (len > 0 && (cell[len - 1] == ' ' || cell[len - 1] == '\t'))
        len--;
    *name = *unit = NULL;
    if (len > 2 && (cell[len - 1] == ']' || cell[len - 1] == ')')) {
        char open = cell[len - 1] == ']' ? '[' : '(';
        const char *o = NULL;
        for (const char *p = cell; p < cell + len - 1; p++)
            if (*p == open)
                o = p;
        /* "gyro_rad[2]" (PX4 ulog2csv): an index, part of the name, not a unit */
        int index = o != NULL && cell[len - 1] == ']' && o + 1 < cell + len - 1;
        for (const char *p = o != NULL ? o + 1 : cell; index && p < cell + len - 1; p++)
            index = *p >= '0' && *p <= '9';
        if (o != NULL && o > cell && !index) {
            *name = trimmed_copy(cell, (size_t)(o - cell));
            *unit = trimmed_copy(o + 1, (size_t)(cell + len - 1 - (o + 1)));
            if (*name != NULL && (*name)[0] == '\0') {
                free(*name);
                free(*unit);
                *name = *unit = NULL;
            } else
                return *name != NULL && *unit != NULL ? 0 : -1;
        }
    }
    *name = trimmed_copy(cell, len);
    *unit = trimmed_copy("", 0);
    return *name != NULL && *unit != NULL ? 0 : -1;
}

/* A malformed number ("1,7" in a ',' file, "200.000.000"): only digits,
 * signs, points, commas and spaces. Units such as "1/s" are not. */
static int is_number_like(const char *s)
{
    int digit = 0;
    for (; *s != '\0'; s++) {
        if (*s >= '0' && *s <= '9')
            digit = 1;
        else if (strchr("+-., ", *s) == NULL)
            return 0;
    }
    return digit;
}

/* Units row rule: at least one cell is not empty, and no cell is a number,
 * a missing-value token or a malformed number. */
static int is_units_row(char **cells, size_t n, int decimal_comma)
{
    int text = 0;
    for (size_t i = 0; i < n; i++) {
        size_t len = strlen(cells[i]);
        double v;
        if (len == 0)
            continue;
        if (ingest_csv_parse_number(cells[i], len, decimal_comma, &v) == 1 ||
            ingest_csv_is_nan_token(cells[i], len) || is_number_like(cells[i]))
            return 0;
        text = 1;
    }
    return text;
}

/* A unit cell of a units row, without surrounding [] or (). */
static char *unit_cell(const char *cell)
{
    size_t len = strlen(cell);
    if (len >= 2 && ((cell[0] == '[' && cell[len - 1] == ']') ||
                     (cell[0] == '(' && cell[len - 1] == ')')))
        return trimmed_copy(cell + 1, len - 2);
    return trimmed_copy(cell, len);
}

/* Empty names become column_<N>; a repeated name gets _2, _3, ... */
static int fix_names(ingest_csv_layout *lay, ingest_recording *rec)
{
    for (size_t c = 0; c < lay->n_cols; c++) {
        char buf[300];
        if (lay->names[c][0] == '\0') {
            snprintf(buf, sizeof buf, "column_%zu", c + 1);
            ingest_recording_note(rec, "column %zu has no name in the header: named '%s'",
                                  c + 1, buf);
        } else {
            int repeats = 1;
            for (size_t k = 0; k < c; k++)
                repeats += strcmp(lay->names[k], lay->names[c]) == 0;
            if (repeats == 1)
                continue;
            snprintf(buf, sizeof buf, "%s_%d", lay->names[c], repeats);
            ingest_recording_note(rec, "column %zu repeats the name '%s': named '%s'", c + 1,
                                  lay->names[c], buf);
        }
        char *copy = shimmy_strdup(buf);
        if (copy == NULL)
            return -1;
        free(lay->names[c]);
        lay->names[c] = copy;
    }
    return 0;
}

static shimmy_status build_columns(const char *path, head_rows *h, ingest_recording *rec,
                                   ingest_csv_layout *lay, char *err, size_t errlen)
{
    size_t n = h->n_cells[0];
    if (n > 1 && h->cells[0][n - 1][0] == '\0') {
        n--; /* a trailing delimiter in the header */
        lay->header_trailing = 1;
    }
    lay->names = calloc(n, sizeof *lay->names);
    lay->units = calloc(n, sizeof *lay->units);
    if (lay->names == NULL || lay->units == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    lay->n_cols = n;
    for (size_t c = 0; c < n; c++)
        if (ingest_csv_split_name_unit(h->cells[0][c], &lay->names[c], &lay->units[c]) != 0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    if (h->rows >= 2 && is_units_row(h->cells[1], h->n_cells[1], lay->decimal_comma)) {
        lay->units_row = 1;
        for (size_t c = 0; c < n && c < h->n_cells[1]; c++) {
            if (lay->units[c][0] != '\0' || h->cells[1][c][0] == '\0')
                continue;
            char *u = unit_cell(h->cells[1][c]);
            if (u == NULL)
                return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
            free(lay->units[c]);
            lay->units[c] = u;
        }
    }
    if (fix_names(lay, rec) != 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    return SHIMMY_OK;
}

/* Reads the header row and the row after it with the lexer; decides the
 * units row and where the data start. */
static shimmy_status read_header(const char *path, const unsigned char *s, size_t n,
                                 size_t pos, int whole, ingest_recording *rec,
                                 ingest_csv_layout *lay, char *err, size_t errlen)
{
    stop_ctx sc = {0};
    ingest_csv_lexer lx;
    sc.lx = &lx;
    if (ingest_csv_lexer_init(&lx, lay->delim, lay->term, lay->header_line, stop_field,
                              stop_at_rows, &sc) != SHIMMY_OK)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    shimmy_status st = feed_rows(&lx, &sc.rows, 1, s, n, &pos, whole);
    size_t after_header = pos, line_after_header = lx.line;
    if (st == SHIMMY_OK && sc.rows.rows == 1)
        st = feed_rows(&lx, &sc.rows, 2, s, n, &pos, whole);
    size_t after_units = pos, line_after_units = lx.line;
    ingest_csv_lexer_release(&lx);
    head_rows *h = &sc.rows;
    if (st != SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    else if (h->bad_line != 0)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s:%zu: header field %zu: byte 0x%02X is not UTF-8 (Latin-1 or "
                         "Windows-1252 text?): save the file as UTF-8",
                         path, h->bad_line, h->bad_col, h->bad_byte);
    else if (h->rows == 0 || (h->rows == 1 && !whole)) {
        lay->head_short = 1;
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s:%zu: %s row does not end within the first %zu bytes", path,
                         h->rows == 0 ? lay->header_line : line_after_header,
                         h->rows == 0 ? "the header" : "the second", n);
    } else
        st = build_columns(path, h, rec, lay, err, errlen);
    if (st == SHIMMY_OK) {
        lay->data_offset = (off_t)(lay->units_row ? after_units : after_header);
        lay->data_line = lay->units_row ? line_after_units : line_after_header;
    }
    head_rows_release(h);
    return st;
}

/* skip_lines of the gear file: those lines, as notes (a sample rate among
 * them is taken as for a detected metadata block). */
static size_t skip_given(const unsigned char *s, size_t n, size_t pos, size_t count,
                         ingest_csv_layout *lay, size_t *line, ingest_recording *rec)
{
    size_t k = 0;
    for (; k < count && pos < n; k++) {
        size_t e = next_line(s, n, pos, lay->term), len = e - pos;
        while (len > 0 && (s[pos + len - 1] == '\n' || s[pos + len - 1] == '\r'))
            len--;
        char text[160];
        size_t m = len < sizeof text - 1 ? len : sizeof text - 1;
        memcpy(text, s + pos, m);
        text[m] = '\0';
        double r = metadata_rate(text);
        if (r > 0.0 && lay->meta_rate_hz == 0.0)
            lay->meta_rate_hz = r;
        metadata_units(text, *line, lay);
        if (k < 40 && m > 0)
            ingest_recording_note(rec, "line %zu skipped (skip_lines): '%s'", *line, text);
        (*line)++;
        pos = e;
    }
    lay->n_meta = k;
    return pos;
}

shimmy_status ingest_csv_sniff(const char *path, const unsigned char *head, size_t n,
                               int whole, const ingest_read_options *opt,
                               ingest_recording *rec, ingest_csv_layout *lay, char *err,
                               size_t errlen)
{
    memset(lay, 0, sizeof *lay);
    shimmy_status st = check_encoding(path, head, n, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    size_t pos = 0, line = 1;
    if (n >= 3 && head[0] == 0xEF && head[1] == 0xBB && head[2] == 0xBF) {
        lay->bom = 1;
        pos = 3;
    }
    detect_line_ends(head, n, pos, lay);
    int given_skip = opt != NULL && opt->skip_lines > 0;
    if (given_skip)
        pos = skip_given(head, n, pos, opt->skip_lines, lay, &line, rec);
    size_t last_comment, last_comment_line = 0;
    pos = skip_comments(head, n, pos, lay, &line, &last_comment, &last_comment_line);
    if (pos >= n)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: no header row: the file is empty or holds only blank or "
                           "comment lines",
                           path);
    /* NumPy savetxt writes the header as the last comment line ("# a,b")
     * above rows of numbers */
    unsigned char d0 = choose_delimiter(head, n, pos, lay->term);
    if (last_comment != (size_t)-1 && last_comment < pos &&
        numeric_line(head, n, pos, lay->term, d0, d0 != ',') &&
        count_fields(head, n, last_comment, lay->term, d0) ==
            count_fields(head, n, pos, lay->term, d0) &&
        !numeric_line(head, n, last_comment, lay->term, d0, d0 != ',')) {
        ingest_recording_note(rec,
                              "the header is the comment line %zu above the numbers (as "
                              "NumPy savetxt writes it)",
                              last_comment_line);
        pos = last_comment;
        line = last_comment_line;
        lay->n_comments--; /* that line is the header */
    } else if (!given_skip)
        pos = skip_metadata(head, n, pos, lay, &line, rec);
    if (lay->need_more && !whole) {
        lay->head_short = 1;
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s:%zu: no table (a header and rows with the same number of "
                           "fields) within the first %zu bytes",
                           path, line, n);
    }
    lay->header_line = line;
    lay->delim = opt != NULL && opt->delimiter != 0 ? (unsigned char)opt->delimiter
                                                   : choose_delimiter(head, n, pos, lay->term);
    /* a decimal comma with any delimiter but the comma ("1,5" and "1.5") */
    lay->decimal_comma = opt != NULL && opt->decimal != 0 ? opt->decimal == ','
                                                         : lay->delim != ',';
    if (lay->decimal_comma && lay->delim == ',')
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: decimal = comma needs a delimiter other than ','", path);
    st = read_header(path, head, n, pos, whole, rec, lay, err, errlen);
    if (st != SHIMMY_OK)
        ingest_csv_layout_release(lay);
    else
        apply_metadata_units(lay, rec);
    return st;
}
