/* manifest.c - the campaign manifest: id,recording,gear[,model] (CSV, read
 * with libcsv), paths relative to the manifest's folder. */
#include "campaign/campaign_internal.h"

#include <csv.h>
#include <stdlib.h>
#include <string.h>

enum { COL_ID, COL_REC, COL_GEAR, COL_MODEL, NCOLS };
static const char *const col_names[NCOLS] = {"id", "recording", "gear", "model"};
#define MAX_CELLS 16

typedef struct parse_state {
    const char *path;
    campaign_manifest *m;
    size_t cap;
    size_t line, row_line;   /* current physical line; line where the row began */
    int in_row;
    char *cells[MAX_CELLS];
    size_t ncells;
    int too_many;
    int have_header;
    int col[NCOLS];          /* cell index of each column, -1 absent */
    size_t ncols;            /* cells in the header */
    char *dir;               /* manifest folder with '/', "" for none */
    shimmy_status st;
    char *err;
    size_t errlen;
} parse_state;

static void clear_cells(parse_state *s)
{
    for (size_t i = 0; i < s->ncells; i++)
        free(s->cells[i]);
    s->ncells = 0;
    s->too_many = 0;
}

static void on_field(void *data, size_t len, void *ctx)
{
    parse_state *s = ctx;
    if (!s->in_row) {
        s->in_row = 1;
        s->row_line = s->line;
    }
    if (s->ncells >= MAX_CELLS) {
        s->too_many = 1;
        return;
    }
    char *c = malloc(len + 1);
    if (c == NULL) {
        if (s->st == SHIMMY_OK)
            s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_NOMEM, "out of memory");
        return;
    }
    if (len > 0)
        memcpy(c, data, len);
    c[len] = '\0';
    /* surrounding blanks are not part of a cell (hand-edited manifests) */
    size_t a = 0, b = len;
    while (a < b && (c[a] == ' ' || c[a] == '\t'))
        a++;
    while (b > a && (c[b - 1] == ' ' || c[b - 1] == '\t'))
        b--;
    memmove(c, c + a, b - a);
    c[b - a] = '\0';
    s->cells[s->ncells++] = c;
}

static int valid_id(const char *id)
{
    size_t n = strlen(id);
    if (n == 0 || n >= CAMPAIGN_MAX_ID || id[0] == '.')
        return 0;
    for (size_t i = 0; i < n; i++) {
        char c = id[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '.' || c == '_' || c == '-'))
            return 0;
    }
    return 1;
}

static char *resolve(const parse_state *s, const char *rel)
{
    if (rel[0] == '/' || s->dir[0] == '\0')
        return shimmy_strdup(rel);
    return campaign_join(s->dir, rel);
}

static void header_row(parse_state *s)
{
    for (int k = 0; k < NCOLS; k++)
        s->col[k] = -1;
    for (size_t i = 0; i < s->ncells; i++) {
        int k;
        for (k = 0; k < NCOLS; k++)
            if (strcmp(s->cells[i], col_names[k]) == 0)
                break;
        if (k == NCOLS) {
            s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_FORMAT,
                                "%s:%zu: column %zu: unknown column '%s' (the columns are "
                                "id, recording, gear and optionally model)",
                                s->path, s->row_line, i + 1, s->cells[i]);
            return;
        }
        if (s->col[k] >= 0) {
            s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_FORMAT,
                                "%s:%zu: column '%s' appears twice", s->path, s->row_line,
                                s->cells[i]);
            return;
        }
        s->col[k] = (int)i;
    }
    for (int k = 0; k < COL_MODEL; k++)
        if (s->col[k] < 0) {
            s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_FORMAT,
                                "%s:%zu: header has no '%s' column (expected "
                                "id,recording,gear[,model])",
                                s->path, s->row_line, col_names[k]);
            return;
        }
    s->ncols = s->ncells;
    s->have_header = 1;
}

static void entry_row(parse_state *s)
{
    if (s->ncells != s->ncols) {
        s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_FORMAT,
                            "%s:%zu: %s%zu cells, the header has %zu", s->path, s->row_line,
                            s->too_many ? "more than " : "", s->ncells, s->ncols);
        return;
    }
    const char *v[NCOLS];
    for (int k = 0; k < NCOLS; k++)
        v[k] = s->col[k] >= 0 ? s->cells[s->col[k]] : "";
    for (int k = 0; k < COL_MODEL; k++)
        if (v[k][0] == '\0') {
            s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_FORMAT,
                                "%s:%zu: empty '%s' cell", s->path, s->row_line,
                                col_names[k]);
            return;
        }
    if (!valid_id(v[COL_ID])) {
        s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_FORMAT,
                            "%s:%zu: id '%s' is not usable as a folder name (letters, "
                            "digits, '.', '_', '-', not starting with '.', < %d bytes)",
                            s->path, s->row_line, v[COL_ID], CAMPAIGN_MAX_ID);
        return;
    }
    campaign_manifest *m = s->m;
    for (size_t i = 0; i < m->n; i++)
        if (strcmp(m->entries[i].id, v[COL_ID]) == 0) {
            s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_FORMAT,
                                "%s:%zu: id '%s' repeats line %zu", s->path, s->row_line,
                                v[COL_ID], m->entries[i].line);
            return;
        }
    if (m->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 64;
        campaign_entry *e = realloc(m->entries, cap * sizeof *e);
        if (e == NULL) {
            s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_NOMEM, "out of memory");
            return;
        }
        m->entries = e;
        s->cap = cap;
    }
    campaign_entry *e = &m->entries[m->n];
    memset(e, 0, sizeof *e);
    e->line = s->row_line;
    e->id = shimmy_strdup(v[COL_ID]);
    e->recording = shimmy_strdup(v[COL_REC]);
    e->gear = shimmy_strdup(v[COL_GEAR]);
    e->recording_path = resolve(s, v[COL_REC]);
    e->gear_path = resolve(s, v[COL_GEAR]);
    int bad = !e->id || !e->recording || !e->gear || !e->recording_path || !e->gear_path;
    if (v[COL_MODEL][0] != '\0') {
        e->model = shimmy_strdup(v[COL_MODEL]);
        e->model_path = resolve(s, v[COL_MODEL]);
        bad = bad || !e->model || !e->model_path;
    }
    m->n++; /* released with the manifest even when incomplete */
    if (bad)
        s->st = shimmy_errf(s->err, s->errlen, SHIMMY_ERR_NOMEM, "out of memory");
}

static void on_row(int c, void *ctx)
{
    (void)c;
    parse_state *s = ctx;
    if (s->st == SHIMMY_OK) {
        int blank = s->ncells == 0 || (s->ncells == 1 && s->cells[0][0] == '\0');
        int comment = s->ncells > 0 && s->cells[0][0] == '#';
        if (!blank && !comment) {
            if (!s->have_header)
                header_row(s);
            else
                entry_row(s);
        }
    }
    clear_cells(s);
    s->in_row = 0;
}

void campaign_manifest_init(campaign_manifest *m)
{
    memset(m, 0, sizeof *m);
}

void campaign_manifest_release(campaign_manifest *m)
{
    if (m == NULL)
        return;
    for (size_t i = 0; i < m->n; i++) {
        campaign_entry *e = &m->entries[i];
        free(e->id);
        free(e->recording);
        free(e->gear);
        free(e->model);
        free(e->recording_path);
        free(e->gear_path);
        free(e->model_path);
    }
    free(m->entries);
    free(m->path);
    memset(m, 0, sizeof *m);
}

shimmy_status campaign_manifest_read(const char *path, campaign_manifest *m, char *err,
                                     size_t errlen)
{
    campaign_manifest_release(m);
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    parse_state s;
    memset(&s, 0, sizeof s);
    s.path = path;
    s.m = m;
    s.err = err;
    s.errlen = errlen;
    const char *slash = strrchr(path, '/');
    s.dir = slash ? campaign_strndup(path, (size_t)(slash - path) + 1) : shimmy_strdup("");
    m->path = shimmy_strdup(path);
    struct csv_parser p;
    if (s.dir == NULL || m->path == NULL || csv_init(&p, CSV_STRICT | CSV_STRICT_FINI) != 0) {
        fclose(fp);
        free(s.dir);
        campaign_manifest_release(m);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    while (s.st == SHIMMY_OK && (len = getline(&line, &cap, fp)) > 0) {
        s.line++;
        if (csv_parse(&p, line, (size_t)len, on_field, on_row, &s) != (size_t)len &&
            s.st == SHIMMY_OK)
            s.st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s:%zu: %s", path, s.line,
                               csv_strerror(csv_error(&p)));
    }
    if (s.st == SHIMMY_OK && ferror(fp))
        s.st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: read error", path);
    if (s.st == SHIMMY_OK && csv_fini(&p, on_field, on_row, &s) != 0 && s.st == SHIMMY_OK)
        s.st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s:%zu: %s (a quote not closed?)",
                           path, s.row_line, csv_strerror(csv_error(&p)));
    csv_free(&p);
    clear_cells(&s);
    free(line);
    fclose(fp);
    free(s.dir);
    if (s.st == SHIMMY_OK && !s.have_header)
        s.st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: empty manifest (expected a header id,recording,gear[,model])",
                           path);
    else if (s.st == SHIMMY_OK && m->n == 0)
        s.st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: no entries after the header",
                           path);
    if (s.st != SHIMMY_OK)
        campaign_manifest_release(m);
    return s.st;
}
