/* nonlinear_read.c - the model-file sections of the non-linear elements
 * ([freeplay], [friction], [nonlinear_damper], [tyre_saturation]): keys,
 * ranges, required keys, eq. 1.1 conversion; a reader of these sections. */
#include "common/numeric.h"
#include "model/nonlinear.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void model_nonlinear_init(model_nonlinear *nl)
{
    memset(nl, 0, sizeof *nl);
    nl->friction.regularisation_rps = NAN;
    nl->freeplay.half_gap_rad = NAN;
    nl->friction.moment_nm = NAN;
    nl->damper.centre_stiffness = nl->damper.off_centre_stiffness = NAN;
    nl->damper.preload_nm = nl->damper.quadratic_damping = NAN;
    nl->damper.linear_damping = NAN;
    nl->damper.regularisation_rps = NAN;
    nl->saturation.friction_coefficient = nl->saturation.vertical_load_n = NAN;
}

/* One key: where it is stored, its range, and whether it is required. */
typedef enum { R_POSITIVE, R_NONNEGATIVE } range_kind;
typedef struct key_spec {
    const char *section, *key;
    size_t offset;      /* of the double in model_nonlinear */
    range_kind range;
    int required;
    double to_si;       /* factor applied when reading (degrees -> rad) */
    int scale;          /* 0 none, 1 F_ref R_ref (moments, per rad), 2 F_ref */
    const char *unit;   /* for messages and print */
} key_spec;

#define OFF(field) offsetof(model_nonlinear, field)
static const key_spec KEYS[] = {
    {"freeplay", "half_gap", OFF(freeplay.half_gap_rad), R_POSITIVE, 1, SHIMMY_RAD_PER_DEG, 0,
     "deg"},
    {"friction", "moment", OFF(friction.moment_nm), R_POSITIVE, 1, 1.0, 1, "N m"},
    {"friction", "regularisation_rate", OFF(friction.regularisation_rps), R_POSITIVE, 0, 1.0,
     0, "rad/s"},
    {"nonlinear_damper", "centre_stiffness", OFF(damper.centre_stiffness), R_POSITIVE, 1,
     1.0, 1, "N m/rad"},
    {"nonlinear_damper", "off_centre_stiffness", OFF(damper.off_centre_stiffness),
     R_NONNEGATIVE, 1, 1.0, 1, "N m/rad"},
    {"nonlinear_damper", "preload", OFF(damper.preload_nm), R_NONNEGATIVE, 1, 1.0, 1, "N m"},
    {"nonlinear_damper", "quadratic_damping", OFF(damper.quadratic_damping), R_NONNEGATIVE,
     1, 1.0, 1, "N m s^2/rad^2"},
    {"nonlinear_damper", "linear_damping", OFF(damper.linear_damping), R_NONNEGATIVE, 0, 1.0,
     1, "N m s/rad"},
    {"nonlinear_damper", "regularisation_rate", OFF(damper.regularisation_rps), R_POSITIVE, 0,
     1.0, 0, "rad/s"},
    {"tyre_saturation", "friction_coefficient", OFF(saturation.friction_coefficient),
     R_POSITIVE, 1, 1.0, 0, ""},
    {"tyre_saturation", "vertical_load", OFF(saturation.vertical_load_n), R_POSITIVE, 0, 1.0,
     2, "N"},
};
#define N_KEYS (sizeof KEYS / sizeof KEYS[0])

static const char *const SECTIONS[] = {"freeplay", "friction", "nonlinear_damper",
                                       "tyre_saturation"};

int model_nonlinear_is_section(const char *section)
{
    for (size_t i = 0; i < sizeof SECTIONS / sizeof SECTIONS[0]; i++)
        if (strcmp(section, SECTIONS[i]) == 0)
            return 1;
    return 0;
}

static double *slot(model_nonlinear *nl, const key_spec *k)
{
    return (double *)(void *)((char *)nl + k->offset);
}

/* The present flag and header line of a section. */
static void section_fields(model_nonlinear *nl, const char *section, int **present,
                           unsigned **line)
{
    if (strcmp(section, "freeplay") == 0) {
        *present = &nl->freeplay.present;
        *line = &nl->freeplay.line;
    } else if (strcmp(section, "friction") == 0) {
        *present = &nl->friction.present;
        *line = &nl->friction.line;
    } else if (strcmp(section, "nonlinear_damper") == 0) {
        *present = &nl->damper.present;
        *line = &nl->damper.line;
    } else {
        *present = &nl->saturation.present;
        *line = &nl->saturation.line;
    }
}

void model_nonlinear_section(model_nonlinear *nl, const char *section, unsigned line)
{
    int *present;
    unsigned *hl;
    if (!model_nonlinear_is_section(section))
        return;
    section_fields(nl, section, &present, &hl);
    if (!*present) {
        *present = 1;
        *hl = line;
    }
}

/* The expected keys of a section, for messages: "half_gap" or "a, b, c". */
static void key_list(const char *section, char *buf, size_t n)
{
    buf[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < N_KEYS; i++) {
        if (strcmp(KEYS[i].section, section) != 0)
            continue;
        int w = snprintf(buf + used, n - used, "%s%s", used ? ", " : "", KEYS[i].key);
        if (w < 0 || (size_t)w >= n - used)
            return;
        used += (size_t)w;
    }
}

shimmy_status model_nonlinear_key(model_nonlinear *nl, const char *path, unsigned line,
                                  unsigned header_line, const char *section,
                                  const char *key, const char *value, char *err,
                                  size_t errlen)
{
    /* "file:line", or the --set label alone (line 0) */
    char at[600];
    if (line > 0)
        snprintf(at, sizeof at, "%s:%u", path, line);
    else
        snprintf(at, sizeof at, "%s", path);
    const key_spec *k = NULL;
    for (size_t i = 0; i < N_KEYS; i++)
        if (strcmp(KEYS[i].section, section) == 0 && strcmp(KEYS[i].key, key) == 0)
            k = &KEYS[i];
    if (k == NULL) {
        char list[256];
        key_list(section, list, sizeof list);
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: unknown key '%s' in [%s] (expected %s)", at, key,
                           section, list);
    }
    model_nonlinear_section(nl, section, header_line);
    double *dst = slot(nl, k);
    if (!isnan(*dst))
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: [%s] %s: given twice", at, section, key);
    char *end = NULL;
    errno = 0;
    double v = strtod(value, &end);
    while (end != NULL && (*end == ' ' || *end == '\t'))
        end++;
    if (end == value || end == NULL || *end != '\0' || errno == ERANGE || !isfinite(v))
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: [%s] %s: '%s' is not a number%s%s", at, section,
                           key, value, k->unit[0] ? " in " : "", k->unit);
    if (k->range == R_POSITIVE ? !(v > 0.0) : !(v >= 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: [%s] %s: %s must be %s (got %g%s%s)", at, section,
                           key, key, k->range == R_POSITIVE ? "> 0" : ">= 0", v,
                           k->unit[0] ? " " : "", k->unit);
    *dst = v * k->to_si;
    return SHIMMY_OK;
}

shimmy_status model_nonlinear_finish(model_nonlinear *nl, const char *path,
                                     double force_ref_n, double length_ref_m, char *err,
                                     size_t errlen)
{
    for (size_t i = 0; i < N_KEYS; i++) {
        const key_spec *k = &KEYS[i];
        int *present;
        unsigned *line;
        section_fields(nl, k->section, &present, &line);
        if (!*present)
            continue;
        double *v = slot(nl, k);
        if (k->required && isnan(*v))
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "%s:%u: [%s]: missing key '%s'", path, *line, k->section,
                               k->key);
        if (!isnan(*v) && k->scale == 1)
            *v *= force_ref_n * length_ref_m;
        else if (!isnan(*v) && k->scale == 2)
            *v *= force_ref_n;
    }
    if (nl->damper.present && isnan(nl->damper.linear_damping))
        nl->damper.linear_damping = 0.0;
    if (nl->damper.present && isnan(nl->damper.regularisation_rps))
        nl->damper.regularisation_rps = MODEL_DAMPER_REG_DEFAULT;
    if (nl->damper.present &&
        !(nl->damper.quadratic_damping + nl->damper.linear_damping > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s:%u: [nonlinear_damper]: quadratic_damping or linear_damping "
                           "must be > 0 (a damper without damping locks the series spring)",
                           path, nl->damper.line);
    if (nl->friction.present && isnan(nl->friction.regularisation_rps))
        nl->friction.regularisation_rps = MODEL_FRICTION_REG_DEFAULT;
    if (nl->damper.present && nl->damper.off_centre_stiffness > nl->damper.centre_stiffness)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s:%u: [nonlinear_damper]: off_centre_stiffness (%g) must not "
                           "exceed centre_stiffness (%g) (figure 5.24: stiff about the "
                           "centre, softer beyond the preload)",
                           path, nl->damper.line, nl->damper.off_centre_stiffness,
                           nl->damper.centre_stiffness);
    return SHIMMY_OK;
}

/* ------------------------------------------------ stand-alone reader -- */

typedef struct read_ctx {
    model_nonlinear *nl;
    const char *path;
    FILE *fp;
    unsigned line;          /* physical line just read */
    char section[64];       /* section of the last header seen by read_line */
    unsigned header_line;
    double ref_length, ref_force; /* NAN when absent */
    shimmy_status st;
    char *err;
    size_t errlen;
} read_ctx;

/* inih reader: one physical line per call (so the line count is ours, the
 * installed inih passes no line numbers); comments after '#' or ';' at the
 * start or after a blank are removed; section headers are noted here. */
static char *read_line(char *str, int num, void *stream)
{
    read_ctx *c = stream;
    if (fgets(str, num, c->fp) == NULL)
        return NULL;
    c->line++;
    for (char *q = str; *q != '\0'; q++)
        if ((*q == '#' || *q == ';') && (q == str || q[-1] == ' ' || q[-1] == '\t')) {
            q[0] = '\n';
            q[1] = '\0';
            break;
        }
    char *s = str;
    while (*s == ' ' || *s == '\t')
        s++;
    if (*s == '[') {
        char *close = strchr(s, ']');
        size_t len = close != NULL ? (size_t)(close - s - 1) : 0;
        if (len >= sizeof c->section)
            len = sizeof c->section - 1;
        memcpy(c->section, s + 1, len);
        c->section[len] = '\0';
        c->header_line = c->line;
        model_nonlinear_section(c->nl, c->section, c->line);
    }
    if (s != str)
        memmove(str, s, strlen(s) + 1);
    return str;
}

static int on_key(void *user, const char *section, const char *name, const char *value)
{
    read_ctx *c = user;
    if (c->st != SHIMMY_OK)
        return 0;
    if (strcmp(section, "model") == 0) {
        double *dst = strcmp(name, "reference_length") == 0  ? &c->ref_length
                      : strcmp(name, "reference_force") == 0 ? &c->ref_force
                                                             : NULL;
        if (dst != NULL) {
            char *end;
            *dst = strtod(value, &end);
            if (end == value)
                *dst = NAN;
        }
        return 1;
    }
    if (!model_nonlinear_is_section(section))
        return 1;
    c->st = model_nonlinear_key(c->nl, c->path, c->line, c->header_line, section, name,
                                value, c->err, c->errlen);
    return c->st == SHIMMY_OK;
}

int model_nonlinear_is_override(const char *text)
{
    const char *dot = strchr(text, '.');
    char sec[64];
    if (dot == NULL || (size_t)(dot - text) >= sizeof sec)
        return 0;
    memcpy(sec, text, (size_t)(dot - text));
    sec[dot - text] = '\0';
    return model_nonlinear_is_section(sec);
}

/* "section.key=value" replacing (or adding) that key, before the conversion. */
static shimmy_status apply_override(model_nonlinear *nl, const char *text, char *err,
                                    size_t errlen)
{
    const char *dot = strchr(text, '.'), *eq = strchr(text, '=');
    char sec[64], key[64];
    if (dot == NULL || eq == NULL || eq < dot || (size_t)(dot - text) >= sizeof sec ||
        (size_t)(eq - dot - 1) >= sizeof key)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "--set %s: expected section.key=value",
                           text);
    memcpy(sec, text, (size_t)(dot - text));
    sec[dot - text] = '\0';
    memcpy(key, dot + 1, (size_t)(eq - dot - 1));
    key[eq - dot - 1] = '\0';
    for (size_t i = 0; i < N_KEYS; i++)
        if (strcmp(KEYS[i].section, sec) == 0 && strcmp(KEYS[i].key, key) == 0)
            *slot(nl, &KEYS[i]) = NAN;
    char label[160];
    snprintf(label, sizeof label, "--set %s.%s", sec, key);
    /* line 0: the messages name the label alone ("--set s.k: [s] k: ...") */
    return model_nonlinear_key(nl, label, 0, 0, sec, key, eq + 1, err, errlen);
}

shimmy_status model_nonlinear_read(const char *path, const char *const *overrides,
                                   size_t n_overrides, model_nonlinear *nl, char *err,
                                   size_t errlen)
{
    model_nonlinear_init(nl);
    FILE *fp = fopen(path, "r");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    read_ctx c = {.nl = nl, .path = path, .fp = fp, .ref_length = NAN, .ref_force = NAN,
                  .st = SHIMMY_OK, .err = err, .errlen = errlen};
    int rc = ini_parse_stream(read_line, &c, on_key, &c);
    fclose(fp);
    if (c.st != SHIMMY_OK)
        return c.st;
    if (rc != 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s:%u: syntax error", path, c.line);
    for (size_t i = 0; i < n_overrides; i++) {
        if (!model_nonlinear_is_override(overrides[i]))
            continue;
        shimmy_status st = apply_override(nl, overrides[i], err, errlen);
        if (st != SHIMMY_OK)
            return st;
    }
    double f = 1.0, l = 1.0;
    if (!isnan(c.ref_force) && !isnan(c.ref_length)) {
        f = c.ref_force;
        l = c.ref_length;
    }
    return model_nonlinear_finish(nl, path, f, l, err, errlen);
}

void model_nl_damper_linear(model_nl_damper *d, double c_sd, double k_sd)
{
    memset(d, 0, sizeof *d);
    d->present = 1;
    d->centre_stiffness = d->off_centre_stiffness = c_sd;
    d->preload_nm = 0.0;
    d->quadratic_damping = 0.0;
    d->linear_damping = k_sd;
    d->regularisation_rps = MODEL_DAMPER_REG_DEFAULT;
}
