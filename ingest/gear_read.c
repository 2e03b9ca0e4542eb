/*
 * gear_read.c - the gear-file reader (INI, parsed with inih).
 *
 * The format is documented for users in README.md ("The gear file"). In short:
 *
 *   [recording]  time = NAME  |  rate = HZ [start = S], files = PART PART ...
 *   [gear]       loaded_radius = LENGTH, rolling_radius = LENGTH,
 *                piston_area = M2, wheels_per_strut = N, precharge_pressure = PA,
 *                initial_gas_volume = M3, polytropic_exponent = N,
 *                ambient_pressure = PA
 *   [tyre]       half_contact_length = M, relaxation_length = LENGTH,
 *                pneumatic_trail = LENGTH, unloaded_radius = M,
 *                vertical_stiffness = N/M
 *   [channel NAME]  role, position = X Y Z, axis, unit, scale, offset, file
 *
 * LENGTH is metres or a multiple of the half contact length a ("3a", "0.5a",
 * "a"); a may come later in the file, so these are resolved at the end.
 * Without a in the file, relaxation_length and pneumatic_trail may still be
 * multiples of a when the tyre data for a from the strut load are given
 * (unloaded_radius, vertical_stiffness, piston_area): the analysis applies
 * the multiple to the a it computes.
 * `#` and `;` start a comment at the start of a line or after a blank.
 *
 * Why a custom reader around inih: the installed inih is built without line
 * numbers in the handler, strips only `;` inline comments, treats indented
 * lines as continuations and never reports empty sections. The reader below
 * feeds inih one physical line per call (so its line count is ours), strips
 * both comment characters, removes the indentation and handles section
 * headers itself (so `[channel X]` with no keys, unknown sections and
 * channel names containing `]` are seen). inih then splits `key = value`.
 */
#include "ingest/ingest.h"

#include <ini.h>

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdarg.h>
#include <errno.h>
#include <iconv.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum section { SEC_NONE, SEC_RECORDING, SEC_GEAR, SEC_TYRE, SEC_CHANNEL, SEC_CASE };

/* Keys of the fixed sections, by section; index = bit in `seen`. */
static const char *const recording_keys[] = {"time",     "rate",      "start",
                                             "skip_lines", "delimiter", "decimal",
                                             "encoding", "time_format", "files", NULL};
static const char *const gear_keys[] = {"loaded_radius",      "rolling_radius",
                                        "piston_area",        "wheels_per_strut",
                                        "precharge_pressure", "initial_gas_volume",
                                        "polytropic_exponent", "ambient_pressure",
                                        NULL};
static const char *const tyre_keys[] = {"half_contact_length", "relaxation_length",
                                        "pneumatic_trail",     "unloaded_radius",
                                        "vertical_stiffness",  NULL};
static const char *const channel_keys[] = {"role", "unit", "position", "axis",
                                           "scale", "offset", "file", NULL};
enum { K_TIME, K_RATE, K_START, K_SKIP, K_DELIM, K_DECIMAL, K_ENCODING, K_TIME_FORMAT,
       K_FILES };
enum { K_LOADED, K_ROLLING, K_PISTON, K_WHEELS, K_P0, K_V0, K_NPOLY, K_PB, N_GEAR_KEYS };
enum { K_A, K_SIGMA, K_TP, K_R0, K_CZ };
enum { K_ROLE, K_UNIT, K_POSITION, K_AXIS, K_SCALE, K_OFFSET, K_FILE };

/* Lengths that may be given as multiples of a: resolved in finish(). */
enum { L_LOADED, L_ROLLING, L_SIGMA, L_TP, N_LENGTHS };
static const char *const length_label[N_LENGTHS] = {
    "[gear] loaded_radius", "[gear] rolling_radius", "[tyre] relaxation_length",
    "[tyre] pneumatic_trail"};

#define GROW(key, unit, type, field, lo, hi, flags, help)                                  \
    {key, unit, SHIMMY_P_##type, offsetof(ingest_gear, field), lo, hi, flags, 0, help}
const shimmy_param ingest_gear_params_table[] = {
    GROW("rate", "Hz", DOUBLE, rate_hz, 0, INFINITY, SHIMMY_P_LO_OPEN, "[recording] sample rate"),
    GROW("loaded_radius", "m", DOUBLE, loaded_radius_m, 0, INFINITY, SHIMMY_P_LO_OPEN,
         "[gear] loaded radius R"),
    GROW("rolling_radius", "m", DOUBLE, rolling_radius_m, 0, INFINITY, SHIMMY_P_LO_OPEN,
         "[gear] rolling radius R_e"),
    GROW("piston_area", "m^2", DOUBLE, piston_area_m2, 0, INFINITY, SHIMMY_P_LO_OPEN,
         "[gear] strut piston area A0"),
    GROW("wheels_per_strut", "", INT, wheels_per_strut, 1, 64, 0,
         "[gear] wheels sharing the strut load"),
    GROW("precharge_pressure", "Pa", DOUBLE, precharge_pressure_pa, 0, INFINITY,
         SHIMMY_P_LO_OPEN, "[gear] eq. 5.1 precharge pressure P0 (absolute)"),
    GROW("initial_gas_volume", "m^3", DOUBLE, initial_gas_volume_m3, 0, INFINITY,
         SHIMMY_P_LO_OPEN, "[gear] eq. 5.1 gas volume V0"),
    GROW("polytropic_exponent", "", DOUBLE, polytropic_exponent, 1, 2, 0,
         "[gear] eq. 5.1 polytropic exponent n (1 isothermal)"),
    GROW("ambient_pressure", "Pa", DOUBLE, ambient_pressure_pa, 0, INFINITY, 0,
         "[gear] eq. 5.1 ambient pressure P_b"),
    GROW("half_contact_length", "m", DOUBLE, half_contact_length_m, 0, INFINITY,
         SHIMMY_P_LO_OPEN, "[tyre] half contact length a"),
    GROW("relaxation_length", "m", DOUBLE, relaxation_length_m, 0, INFINITY, SHIMMY_P_LO_OPEN,
         "[tyre] relaxation length sigma"),
    GROW("pneumatic_trail", "m", DOUBLE, pneumatic_trail_m, 0, INFINITY, 0,
         "[tyre] pneumatic trail t_p (0: Moreland's model)"),
    GROW("unloaded_radius", "m", DOUBLE, unloaded_radius_m, 0, INFINITY, SHIMMY_P_LO_OPEN,
         "[tyre] unloaded radius R0"),
    GROW("vertical_stiffness", "N/m", DOUBLE, vertical_stiffness_npm, 0, INFINITY,
         SHIMMY_P_LO_OPEN, "[tyre] vertical stiffness c_z"),
};
const size_t ingest_gear_params_table_n =
    sizeof ingest_gear_params_table / sizeof ingest_gear_params_table[0];

/* The row of a numeric key (ingest_gear_params_table). */
static const shimmy_param *key_row(const char *key)
{
    return shimmy_param_find(ingest_gear_params_table, ingest_gear_params_table_n, key);
}

/* A vector whose squared norm is within this of 1 is taken as already unit
 * length and kept bit for bit, so that written axes read back identically
 * (renormalising a unit vector can change its last bit). */
#define UNIT_NORM2_TOL (8.0 * DBL_EPSILON)

typedef struct chan_extra {
    unsigned seen;      /* bits of channel_keys given */
    unsigned role_line; /* line of role = */
} chan_extra;

typedef struct parser {
    FILE *fp;
    const char *path;
    unsigned line;
    char *buf;
    size_t cap;
    ingest_gear *gear;
    enum section section;
    size_t chan;              /* current channel (SEC_CHANNEL) */
    chan_extra *extra;        /* one per gear channel */
    unsigned sec_line[4];     /* header line of [recording], [gear], [tyre] */
    unsigned case_line;       /* header line of [case], 0 none */
    unsigned case_key_line[INGEST_CASE_N_KEYS];
    unsigned seen[4];         /* keys given, per fixed section */
    unsigned key_line[4][N_GEAR_KEYS + 2]; /* line of each fixed-section key */
    char *len_text[N_LENGTHS];
    unsigned len_line[N_LENGTHS];
    int failed;
    shimmy_status status;
    char *err;
    size_t errlen;
} parser;

static int fail(parser *p, unsigned line, shimmy_status st, const char *fmt, ...)
    SHIMMY_PRINTF(4, 5);

/* Records the first error as "path:line: message"; returns 0 for inih. */
static int fail(parser *p, unsigned line, shimmy_status st, const char *fmt, ...)
{
    if (p->failed)
        return 0;
    p->failed = 1;
    p->status = st;
    char msg[SHIMMY_ERRLEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    shimmy_errf(p->err, p->errlen, st, "%s:%u: %s", p->path, line, msg);
    return 0;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

static char *trim(char *s)
{
    while (is_blank(*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && is_blank(s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* Cuts a `#` or `;` comment: at the start of the text or after a blank. */
static void strip_comment(char *s)
{
    for (size_t i = 0; s[i] != '\0'; i++)
        if ((s[i] == '#' || s[i] == ';') && (i == 0 || is_blank(s[i - 1]))) {
            s[i] = '\0';
            return;
        }
}

/* Parses a whole string as a finite double. */
static int parse_number(const char *s, double *out)
{
    if (*s == '\0')
        return -1;
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* A length: metres, or k times a written "ka" / "a" (*mult_a = 1, *out = k). */
static int parse_length(const char *s, double *out, int *mult_a)
{
    size_t n = strlen(s);
    *mult_a = 0;
    if (n > 0 && s[n - 1] == 'a') {
        *mult_a = 1;
        if (n == 1) {
            *out = 1.0;
            return 0;
        }
        char tmp[64];
        if (n - 1 >= sizeof tmp)
            return -1;
        memcpy(tmp, s, n - 1);
        tmp[n - 1] = '\0';
        return parse_number(trim(tmp), out);
    }
    return parse_number(s, out);
}

/* Three numbers separated by blanks and/or commas. */
static int parse_vec3(const char *s, double v[3])
{
    const char *q = s;
    for (int i = 0; i < 3; i++) {
        while (is_blank(*q) || (i > 0 && *q == ','))
            q++;
        char *end = NULL;
        errno = 0;
        v[i] = strtod(q, &end);
        if (end == q || errno == ERANGE || !isfinite(v[i]))
            return -1;
        if (*end != '\0' && !is_blank(*end) && *end != ',')
            return -1;
        q = end;
    }
    while (is_blank(*q))
        q++;
    return *q == '\0' ? 0 : -1;
}

static const char *section_label(const parser *p, char *buf, size_t len)
{
    switch (p->section) {
    case SEC_RECORDING: return "[recording]";
    case SEC_GEAR: return "[gear]";
    case SEC_TYRE: return "[tyre]";
    case SEC_CHANNEL:
        snprintf(buf, len, "[channel %s]", p->gear->channels[p->chan].name);
        return buf;
    case SEC_CASE: return "[case]";
    case SEC_NONE: break;
    }
    return "(no section)";
}

static int open_section(parser *p, char *s)
{
    size_t n = strlen(s);
    if (n < 2 || s[n - 1] != ']')
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "section header '%s' must end with ']'", s);
    s[n - 1] = '\0';
    char *name = trim(s + 1);
    static const char *const fixed[] = {NULL, "recording", "gear", "tyre"};
    for (int k = SEC_RECORDING; k <= SEC_TYRE; k++)
        if (strcmp(name, fixed[k]) == 0) {
            if (p->sec_line[k] != 0)
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "section [%s] appears twice (first at line %u)", name,
                            p->sec_line[k]);
            p->sec_line[k] = p->line;
            p->section = (enum section)k;
            return 1;
        }
    if (strcmp(name, "case") == 0) {
        if (p->case_line != 0)
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "section [case] appears twice (first at line %u)", p->case_line);
        p->case_line = p->line;
        p->section = SEC_CASE;
        return 1;
    }
    if (strncmp(name, "channel", 7) == 0 && (name[7] == '\0' || is_blank(name[7]))) {
        char *cname = trim(name + 7);
        if (*cname == '\0')
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel] needs the channel's name: [channel NAME]");
        const ingest_gear_channel *old = ingest_gear_find(p->gear, cname);
        if (old != NULL)
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel %s] appears twice (first at line %u)", cname,
                        old->line);
        chan_extra *ex = realloc(p->extra, (p->gear->n_channels + 1) * sizeof *ex);
        if (ex == NULL)
            return fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
        p->extra = ex;
        char err[SHIMMY_ERRLEN];
        ingest_gear_channel *gc =
            ingest_gear_add_channel(p->gear, cname, INGEST_ROLE_NONE, err, sizeof err);
        if (gc == NULL)
            return fail(p, p->line, SHIMMY_ERR_NOMEM, "%s", err);
        gc->line = p->line;
        p->chan = p->gear->n_channels - 1;
        ex[p->chan] = (chan_extra){0, 0};
        p->section = SEC_CHANNEL;
        return 1;
    }
    return fail(p, p->line, SHIMMY_ERR_FORMAT,
                "unknown section [%s] (expected [recording], [gear], [tyre], [case] or "
                "[channel NAME])",
                name);
}

/* inih's reader: one physical line per call, comments and indentation
 * removed, section headers consumed here (inih sees an empty line). */
static char *read_line(char *str, int num, void *stream)
{
    parser *p = stream;
    if (p->failed)
        return NULL;
    errno = 0;
    ssize_t len = getline(&p->buf, &p->cap, p->fp);
    if (len < 0) {
        if (ferror(p->fp))
            fail(p, p->line + 1, SHIMMY_ERR_IO, "cannot read: %s", strerror(errno));
        return NULL;
    }
    p->line++;
    if (memchr(p->buf, '\0', (size_t)len) != NULL) {
        fail(p, p->line, SHIMMY_ERR_FORMAT, "NUL byte in the line (not a text file?)");
        return NULL;
    }
    char *s = p->buf;
    if (p->line == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF)
        s += 3;
    strip_comment(s);
    s = trim(s);
    str[0] = '\0';
    if (*s == '\0')
        return str;
    if (*s == '[')
        return open_section(p, s) ? str : NULL;
    if (strchr(s, '=') == NULL && strchr(s, ':') == NULL) {
        fail(p, p->line, SHIMMY_ERR_FORMAT,
             "'%s': expected 'key = value', a [section] or a comment", s);
        return NULL;
    }
    if (*s == '=' || *s == ':') {
        fail(p, p->line, SHIMMY_ERR_FORMAT, "'%s': the key is missing before '%c'", s,
             *s);
        return NULL;
    }
    size_t n = strlen(s);
    if (num < 3 || n + 3 > (size_t)num) {
        fail(p, p->line, SHIMMY_ERR_FORMAT,
             "line too long (at most %d characters without comments)", num - 3);
        return NULL;
    }
    memcpy(str, s, n + 1);
    return str;
}

static int key_index(const char *const *keys, const char *name)
{
    for (int i = 0; keys[i] != NULL; i++)
        if (strcmp(keys[i], name) == 0)
            return i;
    return -1;
}

static void key_list(const char *const *keys, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; keys[i] != NULL && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "", keys[i]);
}

static int set_length(parser *p, int which, const char *label, const char *value)
{
    double v;
    int mult;
    if (parse_length(value, &v, &mult) != 0)
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "%s: '%s' is not a length (metres, or a multiple of a such as 3a)",
                    label, value);
    char *copy = shimmy_strdup(value);
    if (copy == NULL)
        return fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
    p->len_text[which] = copy;
    p->len_line[which] = p->line;
    return 1;
}

/* Tyre-load keys: a plain number in SI within [lo, hi] (lo excluded when
 * lo_open), written to *dest. */
/* A number checked against the row of its key (label and what: the message). */
static int set_number(parser *p, const char *label, const char *value, const char *key,
                      const char *what, double *dest)
{
    double v;
    const shimmy_param *row = key_row(key);
    if (parse_number(value, &v) != 0 || row == NULL || !shimmy_param_valid(row, v))
        return fail(p, p->line, SHIMMY_ERR_FORMAT, "%s: '%s' is not %s", label, value,
                    what);
    *dest = v;
    return 1;
}

/* [gear] keys of the strut (a from the strut load). */
static int strut_key(parser *p, int k, const char *value)
{
    ingest_gear *g = p->gear;
    switch (k) {
    case K_PISTON:
        return set_number(p, "[gear] piston_area", value, "piston_area",
                          "an area > 0 in m^2", &g->piston_area_m2);
    case K_WHEELS: {
        double v = NAN;
        if (!set_number(p, "[gear] wheels_per_strut", value, "wheels_per_strut",
                        "a whole number of wheels, 1 to 64", &v))
            return 0;
        if (v != floor(v))
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[gear] wheels_per_strut: '%s' is not a whole number of wheels, "
                        "1 to 64",
                        value);
        g->wheels_per_strut = (unsigned)v;
        return 1;
    }
    case K_P0:
        return set_number(p, "[gear] precharge_pressure", value, "precharge_pressure",
                          "a pressure > 0 in Pa (absolute)", &g->precharge_pressure_pa);
    case K_V0:
        return set_number(p, "[gear] initial_gas_volume", value, "initial_gas_volume",
                          "a volume > 0 in m^3", &g->initial_gas_volume_m3);
    case K_NPOLY:
        return set_number(p, "[gear] polytropic_exponent", value, "polytropic_exponent",
                          "a number from 1 (isothermal) to 2", &g->polytropic_exponent);
    default:
        return set_number(p, "[gear] ambient_pressure", value, "ambient_pressure",
                          "a pressure >= 0 in Pa", &g->ambient_pressure_pa);
    }
}

/* `files = a.csv "part two.csv" ...`: names separated by blanks, a name
 * with blanks in double quotes. Each name once. */
static int parse_files(parser *p, const char *value)
{
    ingest_gear *g = p->gear;
    const char *s = value;
    for (;;) {
        while (is_blank(*s))
            s++;
        if (*s == '\0')
            break;
        const char *b = s, *e;
        if (*s == '"') {
            b = ++s;
            e = strchr(s, '"');
            if (e == NULL)
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] files: a quote (\") is not closed");
            s = e + 1;
        } else {
            while (*s != '\0' && !is_blank(*s))
                s++;
            e = s;
        }
        if (e == b)
            return fail(p, p->line, SHIMMY_ERR_FORMAT, "[recording] files: an empty name");
        char **f = realloc(g->files, (g->n_files + 1) * sizeof *f);
        if (f == NULL)
            return fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
        g->files = f;
        char *name = malloc((size_t)(e - b) + 1);
        if (name == NULL)
            return fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
        memcpy(name, b, (size_t)(e - b));
        name[e - b] = '\0';
        for (size_t i = 0; i < g->n_files; i++)
            if (strcmp(g->files[i], name) == 0) {
                int r = fail(p, p->line, SHIMMY_ERR_FORMAT,
                             "[recording] files: '%s' is listed twice", name);
                free(name);
                return r;
            }
        g->files[g->n_files++] = name;
    }
    if (g->n_files == 0)
        return fail(p, p->line, SHIMMY_ERR_FORMAT, "[recording] files: no file names");
    g->files_line = p->line;
    return 1;
}

static int fixed_key(parser *p, int sec, const char *name, const char *value)
{
    const char *const *keys = sec == SEC_RECORDING ? recording_keys
                              : sec == SEC_GEAR    ? gear_keys
                                                   : tyre_keys;
    const char *sname = sec == SEC_RECORDING ? "recording" : sec == SEC_GEAR ? "gear" : "tyre";
    int k = key_index(keys, name);
    if (k < 0) {
        char list[256];
        key_list(keys, list, sizeof list);
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "unknown key '%s' in [%s] (expected %s)", name, sname, list);
    }
    if (p->seen[sec] & (1u << k))
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "[%s] %s is given twice (first at line %u)", sname, name,
                    p->key_line[sec][k]);
    p->seen[sec] |= 1u << k;
    p->key_line[sec][k] = p->line;
    ingest_gear *g = p->gear;
    double v;
    if (sec == SEC_RECORDING) {
        switch (k) {
        case K_TIME:
            if (p->seen[sec] & (1u << K_RATE))
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] give either time or rate, not both "
                            "(rate at line %u)",
                            p->key_line[sec][K_RATE]);
            g->time_channel = shimmy_strdup(value);
            g->time_line = p->line;
            return g->time_channel ? 1 : fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
        case K_RATE:
            if (p->seen[sec] & (1u << K_TIME))
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] give either time or rate, not both "
                            "(time at line %u)",
                            p->key_line[sec][K_TIME]);
            if (parse_number(value, &v) != 0 || !shimmy_param_valid(key_row("rate"), v))
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] rate: '%s' is not a sample rate "
                            "(a number > 0, in Hz)",
                            value);
            g->rate_hz = v;
            return 1;
        case K_SKIP: {
            char *end;
            errno = 0;
            unsigned long long n = strtoull(value, &end, 10);
            if (end == value || *end != '\0' || errno != 0 || value[0] == '-' || n > 1000000)
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] skip_lines: '%s' is not a number of lines "
                            "(0 to 1000000)",
                            value);
            g->skip_lines = (size_t)n;
            return 1;
        }
        case K_DELIM: {
            static const char *const names[] = {",", ";", "tab", "\\t", "|", "space", NULL};
            static const char chars[] = {',', ';', '\t', '\t', '|', ' '};
            for (int i = 0; names[i] != NULL; i++)
                if (strcmp(value, names[i]) == 0) {
                    g->delimiter = chars[i];
                    return 1;
                }
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[recording] delimiter: '%s' is not one of , ; tab | space", value);
        }
        case K_DECIMAL:
            if (strcmp(value, ".") == 0 || strcmp(value, "point") == 0)
                g->decimal = '.';
            else if (strcmp(value, ",") == 0 || strcmp(value, "comma") == 0)
                g->decimal = ',';
            else
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] decimal: '%s' is not . (point) or , (comma)", value);
            return 1;
        case K_ENCODING: {
            iconv_t cd = iconv_open("UTF-8", value);
            if (cd == (iconv_t)-1)
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] encoding: '%s' is not an encoding iconv knows (e.g. "
                            "utf-8, latin1, windows-1252, utf-16)",
                            value);
            iconv_close(cd);
            g->encoding = shimmy_strdup(value);
            return g->encoding ? 1 : fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
        }
        case K_TIME_FORMAT: {
            static const char *const forms[] = {
                "s",       "ms",      "us",        "ns",          "unix_s",
                "unix_ms", "unix_us", "unix_ns",   "iso8601",     "time_of_day",
                "day_of_year", NULL};
            for (int i = 0; forms[i] != NULL; i++)
                if (strcmp(value, forms[i]) == 0) {
                    g->time_format = shimmy_strdup(value);
                    return g->time_format ? 1
                                          : fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
                }
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[recording] time_format: '%s' is not one of s, ms, us, ns, unix_s, "
                        "unix_ms, unix_us, unix_ns, iso8601, time_of_day, day_of_year",
                        value);
        }
        case K_FILES:
            return parse_files(p, value);
        default:
            if (parse_number(value, &v) != 0)
                return fail(p, p->line, SHIMMY_ERR_FORMAT,
                            "[recording] start: '%s' is not a number (s)", value);
            g->start_s = v;
            return 1;
        }
    }
    if (sec == SEC_GEAR && k != K_LOADED && k != K_ROLLING)
        return strut_key(p, k, value);
    if (sec == SEC_TYRE && k == K_R0)
        return set_number(p, "[tyre] unloaded_radius", value, "unloaded_radius",
                          "a length > 0 in m (R0; not a multiple of a)",
                          &g->unloaded_radius_m);
    if (sec == SEC_TYRE && k == K_CZ)
        return set_number(p, "[tyre] vertical_stiffness", value, "vertical_stiffness",
                          "a stiffness > 0 in N/m", &g->vertical_stiffness_npm);
    if (sec == SEC_GEAR)
        return set_length(p, k == K_LOADED ? L_LOADED : L_ROLLING,
                          k == K_LOADED ? "[gear] loaded_radius" : "[gear] rolling_radius",
                          value);
    if (k == K_A) {
        if (parse_number(value, &v) != 0 ||
            !shimmy_param_valid(key_row("half_contact_length"), v))
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[tyre] half_contact_length: '%s' is not a length > 0 in m "
                        "(a itself cannot be a multiple of a)",
                        value);
        g->half_contact_length_m = v;
        return 1;
    }
    return set_length(p, k == K_SIGMA ? L_SIGMA : L_TP,
                      k == K_SIGMA ? "[tyre] relaxation_length" : "[tyre] pneumatic_trail",
                      value);
}

static int parse_axis(const char *value, double axis[3])
{
    static const char *const names[] = {"x", "y", "z", "-x", "-y", "-z", "+x", "+y", "+z"};
    for (int i = 0; i < 9; i++)
        if (strcmp(value, names[i]) == 0) {
            axis[0] = axis[1] = axis[2] = 0.0;
            axis[i % 3] = (i >= 3 && i < 6) ? -1.0 : 1.0;
            return 0;
        }
    double v[3];
    if (parse_vec3(value, v) != 0)
        return -1;
    double n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (!(n2 > 0.0) || !isfinite(n2))
        return -2;
    double s = fabs(n2 - 1.0) <= UNIT_NORM2_TOL ? 1.0 : 1.0 / sqrt(n2);
    for (int i = 0; i < 3; i++)
        axis[i] = v[i] * s;
    return 0;
}

static int channel_key(parser *p, const char *name, const char *value)
{
    ingest_gear_channel *gc = &p->gear->channels[p->chan];
    chan_extra *ex = &p->extra[p->chan];
    int k = key_index(channel_keys, name);
    if (k < 0) {
        char list[256];
        key_list(channel_keys, list, sizeof list);
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "unknown key '%s' in [channel %s] (expected %s)", name, gc->name,
                    list);
    }
    if (ex->seen & (1u << k))
        return fail(p, p->line, SHIMMY_ERR_FORMAT, "[channel %s] %s is given twice",
                    gc->name, name);
    ex->seen |= 1u << k;
    double v;
    switch (k) {
    case K_ROLE:
        gc->role = ingest_role_from_name(value);
        ex->role_line = p->line;
        if (gc->role == INGEST_ROLE_NONE)
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel %s] role: unknown role '%s' (expected acceleration, "
                        "displacement, angle, ground_speed, wheel_speed, "
                        "strut_deflection or strut_pressure)",
                        gc->name, value);
        return 1;
    case K_UNIT:
        gc->unit = shimmy_strdup(value);
        return gc->unit ? 1 : fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
    case K_POSITION:
        if (parse_vec3(value, gc->position_m) != 0)
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel %s] position: '%s' is not three numbers 'x y z' (m, "
                        "gear frame)",
                        gc->name, value);
        gc->has_position = 1;
        return 1;
    case K_AXIS: {
        int r = parse_axis(value, gc->axis);
        if (r == -2)
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel %s] axis: '%s' is the zero vector (no direction)",
                        gc->name, value);
        if (r != 0)
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel %s] axis: '%s' is not an axis (expected x, y, z, -x, "
                        "-y, -z or a direction vector 'x y z')",
                        gc->name, value);
        gc->has_axis = 1;
        return 1;
    }
    case K_FILE:
        gc->file = shimmy_strdup(value);
        gc->file_line = p->line;
        return gc->file ? 1 : fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
    case K_SCALE:
        if (parse_number(value, &v) != 0 || !(v > 0.0))
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel %s] scale: '%s' is not a finite number > 0", gc->name,
                        value);
        gc->scale = v;
        return 1;
    default:
        if (parse_number(value, &v) != 0)
            return fail(p, p->line, SHIMMY_ERR_FORMAT,
                        "[channel %s] offset: '%s' is not a finite number", gc->name,
                        value);
        gc->offset = v;
        return 1;
    }
}

/* [case]: free text per key, each once. */
static int case_key(parser *p, const char *name, const char *value)
{
    int k = 0;
    while (k < INGEST_CASE_N_KEYS && strcmp(ingest_case_key_name(k), name) != 0)
        k++;
    if (k == INGEST_CASE_N_KEYS)
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "unknown key '%s' in [case] (expected aircraft, flight, test_point, "
                    "gear_position, case_number, analyst, reviewer or revision)", name);
    if (p->case_key_line[k] != 0)
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "[case] %s given twice (first at line %u)", name, p->case_key_line[k]);
    p->case_key_line[k] = p->line;
    p->gear->case_info[k] = shimmy_strdup(value);
    if (p->gear->case_info[k] == NULL)
        return fail(p, p->line, SHIMMY_ERR_NOMEM, "out of memory");
    return 1;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    (void)section; /* sections are tracked by read_line */
    parser *p = user;
    if (p->failed)
        return 0;
    char buf[256];
    if (p->section == SEC_NONE)
        return fail(p, p->line, SHIMMY_ERR_FORMAT,
                    "key '%s' before any [section]", name);
    if (value == NULL || *value == '\0')
        return fail(p, p->line, SHIMMY_ERR_FORMAT, "%s %s has no value",
                    section_label(p, buf, sizeof buf), name);
    if (p->section == SEC_CHANNEL)
        return channel_key(p, name, value);
    if (p->section == SEC_CASE)
        return case_key(p, name, value);
    return fixed_key(p, (int)p->section, name, value);
}

/* Tyre-load keys that only make sense together. */
static void finish_load(parser *p)
{
    const ingest_gear *g = p->gear;
    unsigned gs = p->seen[SEC_GEAR], ts = p->seen[SEC_TYRE];
    const unsigned *gl = p->key_line[SEC_GEAR], *tl = p->key_line[SEC_TYRE];
    static const int eq51[3] = {K_P0, K_V0, K_NPOLY};
    int n51 = 0, first = -1, missing = -1;
    for (int j = 0; j < 3; j++) {
        if (gs & (1u << eq51[j])) {
            n51++;
            if (first < 0)
                first = eq51[j];
        } else if (missing < 0)
            missing = eq51[j];
    }
    if (n51 > 0 && n51 < 3)
        fail(p, gl[first], SHIMMY_ERR_FORMAT,
             "[gear] precharge_pressure, initial_gas_volume and polytropic_exponent go "
             "together (eq. 5.1, strut force from deflection): %s is missing",
             gear_keys[missing]);
    else if (n51 == 3 && !isfinite(g->piston_area_m2))
        fail(p, gl[K_P0], SHIMMY_ERR_FORMAT,
             "[gear] the eq. 5.1 constants need piston_area (m^2) as well");
    else if ((gs & (1u << K_PB)) && n51 == 0)
        fail(p, gl[K_PB], SHIMMY_ERR_FORMAT,
             "[gear] ambient_pressure is only used with the eq. 5.1 constants "
             "(precharge_pressure, initial_gas_volume, polytropic_exponent)");
    else if ((gs & (1u << K_WHEELS)) && !isfinite(g->piston_area_m2))
        fail(p, gl[K_WHEELS], SHIMMY_ERR_FORMAT,
             "[gear] wheels_per_strut is only used with piston_area (a from the strut "
             "load)");
    else if (((ts >> K_R0) & 1u) != ((ts >> K_CZ) & 1u))
        fail(p, tl[(ts & (1u << K_R0)) ? K_R0 : K_CZ], SHIMMY_ERR_FORMAT,
             "[tyre] unloaded_radius and vertical_stiffness go together (a from the strut "
             "load): %s is missing",
             (ts & (1u << K_R0)) ? "vertical_stiffness" : "unloaded_radius");
}

/* Checks made once the whole file is known. */
static void finish(parser *p)
{
    ingest_gear *g = p->gear;
    double a = g->half_contact_length_m;
    double *dest[N_LENGTHS] = {&g->loaded_radius_m, &g->rolling_radius_m,
                               &g->relaxation_length_m, &g->pneumatic_trail_m};
    /* tyre load: sigma and t_p as multiples of a also when a comes from the
     * strut load (the tyre data and the piston area given) */
    double *per_a[N_LENGTHS] = {NULL, NULL, &g->relaxation_length_per_a,
                                &g->pneumatic_trail_per_a};
    int load = isfinite(g->unloaded_radius_m) && isfinite(g->vertical_stiffness_npm) &&
               isfinite(g->piston_area_m2);
    for (int i = 0; i < N_LENGTHS && !p->failed; i++) {
        if (p->len_text[i] == NULL)
            continue;
        double v;
        int mult;
        parse_length(p->len_text[i], &v, &mult);
        if (mult && !isfinite(a) && !(load && per_a[i] != NULL)) {
            fail(p, p->len_line[i], SHIMMY_ERR_FORMAT,
                 "%s = %s is a multiple of a, but [tyre] half_contact_length is not "
                 "given%s",
                 length_label[i], p->len_text[i],
                 per_a[i] != NULL ? " (nor unloaded_radius, vertical_stiffness and [gear] "
                                    "piston_area, for a from the strut load)"
                                  : "");
            break;
        }
        double m = mult ? v * a : v; /* NAN: a comes from the strut load */
        /* The trail may be zero (Moreland's model) but no length is negative:
         * the rows say so (ingest_gear_params_table). */
        static const char *const keys[N_LENGTHS] = {"loaded_radius", "rolling_radius",
                                                    "relaxation_length", "pneumatic_trail"};
        const shimmy_param *row = key_row(keys[i]);
        double chk = isfinite(m) ? m : v;
        if (!shimmy_param_valid(row, chk)) {
            char range[96];
            shimmy_param_range_text(row, range, sizeof range);
            fail(p, p->len_line[i], SHIMMY_ERR_FORMAT, "%s = %s must be %s", length_label[i],
                 p->len_text[i], range);
            break;
        }
        *dest[i] = m;
        if (mult && per_a[i] != NULL)
            *per_a[i] = v;
    }
    if (!p->failed)
        finish_load(p);
    if (!p->failed && (p->seen[SEC_RECORDING] & (1u << K_START)) && g->rate_hz <= 0.0)
        fail(p, p->key_line[SEC_RECORDING][K_START], SHIMMY_ERR_FORMAT,
             "[recording] start is only used with rate (the time channel gives the "
             "start)");
    for (size_t i = 0; i < g->n_channels && !p->failed; i++) {
        const ingest_gear_channel *gc = &g->channels[i];
        unsigned line = p->extra[i].role_line;
        const char *r = ingest_role_name(gc->role);
        if (gc->role == INGEST_ROLE_NONE)
            fail(p, gc->line, SHIMMY_ERR_FORMAT,
                 "[channel %s] has no role (add 'role = acceleration', 'role = "
                 "wheel_speed', ...)",
                 gc->name);
        else if ((gc->role == INGEST_ROLE_ACCELERATION ||
                  gc->role == INGEST_ROLE_DISPLACEMENT) &&
                 !gc->has_position)
            fail(p, line, SHIMMY_ERR_FORMAT,
                 "[channel %s] role %s needs 'position = x y z' (m, gear frame)", gc->name,
                 r);
        else if ((gc->role == INGEST_ROLE_ACCELERATION ||
                  gc->role == INGEST_ROLE_DISPLACEMENT || gc->role == INGEST_ROLE_ANGLE) &&
                 !gc->has_axis)
            fail(p, line, SHIMMY_ERR_FORMAT,
                 "[channel %s] role %s needs 'axis = x|y|z|-x|-y|-z' or a direction "
                 "vector",
                 gc->name, r);
        else if (g->time_channel != NULL && strcmp(g->time_channel, gc->name) == 0)
            fail(p, gc->line, SHIMMY_ERR_FORMAT,
                 "[channel %s] is also the time channel ([recording] time, line %u)",
                 gc->name, g->time_line);
    }
}

shimmy_status ingest_gear_read(const char *path, ingest_gear *gear, char *err,
                               size_t errlen)
{
    ingest_gear_release(gear);
    FILE *fp = fopen(path, "r");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    parser p;
    memset(&p, 0, sizeof p);
    p.fp = fp;
    p.path = path;
    p.gear = gear;
    p.err = err;
    p.errlen = errlen;
    gear->path = shimmy_strdup(path);
    if (gear->path == NULL)
        fail(&p, 0, SHIMMY_ERR_NOMEM, "out of memory");
    int rc = p.failed ? 0 : ini_parse_stream(read_line, &p, handler, &p);
    if (!p.failed && rc == -2)
        fail(&p, p.line, SHIMMY_ERR_NOMEM, "out of memory");
    else if (!p.failed && rc != 0)
        fail(&p, (unsigned)(rc > 0 ? rc : (int)p.line), SHIMMY_ERR_FORMAT, "syntax error");
    if (!p.failed)
        finish(&p);
    fclose(fp);
    free(p.buf);
    free(p.extra);
    for (int i = 0; i < N_LENGTHS; i++)
        free(p.len_text[i]);
    if (p.failed) {
        ingest_gear_release(gear);
        return p.status;
    }
    return SHIMMY_OK;
}
