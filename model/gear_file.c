/*
 * gear_file.c - the gear model file (DESIGN.md section 11): INI read with
 * inih, --set overrides, SI or the thesis's non-dimensional units (eq. 1.1).
 *
 * Entries are first collected with their line numbers (so that [model] type
 * may come anywhere and --set can replace a line), then interpreted against
 * one key table: section, name, dimension, which model types use it, whether
 * it is required, its default and its valid range.
 */
#include "common/numeric.h"
#include "model/gear.h"
#include "model/nonlinear.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Dimensions as exponents of (mass, length, force); time is 1 s (eq. 1.1). */
typedef enum dim {
    D_NONE = 0, /* dimensionless number */
    D_MASS,     /* kg */
    D_LENGTH,   /* m */
    D_INERTIA,  /* kg m^2 */
    D_FORCE,    /* N, N/rad */
    D_LSTIFF,   /* N/m, N s/m */
    D_RSTIFF,   /* N m/rad, N m s/rad */
    D_ANGLE,    /* degrees in the file, rad in SI */
    D_BOOL,     /* yes/no */
    D_TYPE,     /* model type */
    D_TYRE      /* tyre-model name */
} dim;

enum { T_TW = 1, T_TWIN = 2, T_ALL = 3 };
enum { SEC_MODEL, SEC_STRUCTURE, SEC_TYRE, N_SEC };
static const char *const sec_names[N_SEC] = {"model", "structure", "tyre"};

typedef enum range { R_ANY, R_POS, R_NONNEG, R_POS_INF, R_UNIT } range;

typedef struct key_def {
    int sec;
    const char *name;
    dim d;
    int types;      /* T_TW, T_TWIN */
    int required;   /* bit per type that requires it */
    double def;     /* default in the file's units (NAN: derived below) */
    range rng;
    size_t off;     /* offset of the double field in model_gear (or -1) */
} key_def;

#define OFF(f) offsetof(model_gear, f)
#define NOFF ((size_t)-1)
static const key_def keys[] = {
    {SEC_MODEL, "type", D_TYPE, T_ALL, T_ALL, 0, R_ANY, NOFF},
    {SEC_MODEL, "reference_mass", D_NONE, T_ALL, 0, NAN, R_POS, OFF(ref_mass)},
    {SEC_MODEL, "reference_length", D_NONE, T_ALL, 0, NAN, R_POS, OFF(ref_length)},
    {SEC_MODEL, "reference_force", D_NONE, T_ALL, 0, NAN, R_POS, OFF(ref_force)},
    {SEC_MODEL, "gyroscopic", D_BOOL, T_ALL, 0, 1, R_ANY, NOFF},
    /* trailing wheel (eq. 2.3, 2.10, 2.26) */
    {SEC_STRUCTURE, "mass", D_MASS, T_TW, T_TW, 0, R_POS, OFF(mass)},
    {SEC_STRUCTURE, "yaw_inertia", D_INERTIA, T_TW, T_TW, 0, R_NONNEG, OFF(yaw_inertia)},
    {SEC_STRUCTURE, "rolling_radius", D_LENGTH, T_TW, 0, 1, R_POS, OFF(rolling_radius)}, /* needed with gyroscopes */
    {SEC_STRUCTURE, "lateral_damping", D_LSTIFF, T_TW, 0, 0, R_NONNEG, OFF(lateral_damping)},
    {SEC_STRUCTURE, "yaw_damping", D_RSTIFF, T_TW, 0, 0, R_NONNEG, OFF(yaw_damping)},
    /* shared */
    {SEC_STRUCTURE, "wheel_polar_inertia", D_INERTIA, T_ALL, T_TWIN, 0, R_NONNEG, NOFF},
    {SEC_STRUCTURE, "gear_length", D_LENGTH, T_ALL, T_TWIN, INFINITY, R_POS_INF, NOFF},
    {SEC_STRUCTURE, "mechanical_trail", D_LENGTH, T_ALL, T_ALL, 0, R_ANY, OFF(e)},
    {SEC_STRUCTURE, "cg_offset", D_LENGTH, T_ALL, 0, 0, R_ANY, OFF(q)},
    {SEC_STRUCTURE, "lateral_stiffness", D_LSTIFF, T_ALL, T_TWIN, INFINITY, R_POS_INF, OFF(c_y)},
    {SEC_STRUCTURE, "yaw_stiffness", D_RSTIFF, T_ALL, T_ALL, 0, R_NONNEG, OFF(c_psi)},
    /* twin-wheel gear (table 3.1) */
    {SEC_STRUCTURE, "strut_mass", D_MASS, T_TWIN, T_TWIN, 0, R_NONNEG, OFF(m_s)},
    {SEC_STRUCTURE, "axle_mass", D_MASS, T_TWIN, T_TWIN, 0, R_NONNEG, OFF(m_a)},
    {SEC_STRUCTURE, "wheel_mass", D_MASS, T_TWIN, T_TWIN, 0, R_NONNEG, OFF(m_w)},
    {SEC_STRUCTURE, "axle_inertia", D_INERTIA, T_TWIN, T_TWIN, 0, R_NONNEG, OFF(I_a)},
    {SEC_STRUCTURE, "wheel_diametral_inertia", D_INERTIA, T_TWIN, T_TWIN, 0, R_NONNEG, OFF(I_w)},
    {SEC_STRUCTURE, "modal_damping", D_NONE, T_TWIN, 0, 0, R_UNIT, OFF(kappa_m)},
    {SEC_STRUCTURE, "half_track", D_LENGTH, T_TWIN, T_TWIN, 0, R_POS, OFF(w)},
    {SEC_STRUCTURE, "cant_angle", D_ANGLE, T_TWIN, 0, 0, R_ANY, OFF(theta)},
    {SEC_STRUCTURE, "roll_stiffness", D_RSTIFF, T_TWIN, T_TWIN, 0, R_POS, OFF(c_phi)},
    {SEC_STRUCTURE, "bob_mass", D_MASS, T_TWIN, 0, 0, R_NONNEG, OFF(m_b)},
    {SEC_STRUCTURE, "bob_offset", D_LENGTH, T_TWIN, 0, 0, R_ANY, OFF(q_b)},
    {SEC_STRUCTURE, "tuned_mass", D_MASS, T_TWIN, 0, 0, R_NONNEG, OFF(m_t)},
    {SEC_STRUCTURE, "tuned_offset", D_LENGTH, T_TWIN, 0, 0, R_ANY, OFF(q_t)},
    {SEC_STRUCTURE, "tuned_stiffness", D_LSTIFF, T_TWIN, 0, 0, R_NONNEG, OFF(c_t)},
    {SEC_STRUCTURE, "tuned_damping", D_LSTIFF, T_TWIN, 0, 0, R_NONNEG, OFF(k_t)},
    {SEC_STRUCTURE, "damper_stiffness", D_RSTIFF, T_TWIN, 0, 0, R_NONNEG, OFF(c_sd)},
    {SEC_STRUCTURE, "damper_damping", D_RSTIFF, T_TWIN, 0, 0, R_NONNEG, OFF(k_sd)},
    {SEC_STRUCTURE, "corotating_stiffness", D_RSTIFF, T_TWIN, 0, 0, R_NONNEG, OFF(c_a)},
    /* tyre */
    {SEC_TYRE, "model", D_TYRE, T_ALL, 0, 0, R_ANY, NOFF},
    {SEC_TYRE, "half_contact_length", D_LENGTH, T_ALL, T_ALL, 0, R_POS, OFF(a)},
    {SEC_TYRE, "pneumatic_trail", D_LENGTH, T_ALL, T_ALL, 0, R_NONNEG, OFF(t_p)},
    {SEC_TYRE, "relaxation_length", D_LENGTH, T_ALL, T_ALL, 0, R_POS, OFF(sigma)},
    {SEC_TYRE, "cornering_stiffness", D_FORCE, T_ALL, T_ALL, 0, R_POS, OFF(cfa)},
    {SEC_TYRE, "unloaded_radius", D_LENGTH, T_TWIN, T_TWIN, 0, R_POS, OFF(R0)},
    {SEC_TYRE, "rolling_radius_slope", D_NONE, T_TWIN, 0, -1.0 / 3.0, R_ANY, OFF(dre_ddelta)},
    {SEC_TYRE, "vertical_stiffness", D_LSTIFF, T_TWIN, T_TWIN, 0, R_POS, OFF(c_z)},
    {SEC_TYRE, "vertical_load", D_FORCE, T_TWIN, T_TWIN, 0, R_NONNEG, OFF(F_z)},
};
#define N_KEYS (sizeof keys / sizeof keys[0])

static int find_key(int sec, const char *name)
{
    for (size_t i = 0; i < N_KEYS; i++)
        if (keys[i].sec == sec && strcmp(keys[i].name, name) == 0)
            return (int)i;
    return -1;
}

static int find_section(const char *name)
{
    for (int s = 0; s < N_SEC; s++)
        if (strcmp(sec_names[s], name) == 0)
            return s;
    return -1;
}

/* The scale from file units to SI for dimension d (1 for an SI file). */
static double dim_scale(const model_gear *g, dim d)
{
    if (d == D_ANGLE)
        return SHIMMY_RAD_PER_DEG;
    if (isnan(g->ref_mass))
        return 1.0;
    const double m = g->ref_mass, L = g->ref_length, F = g->ref_force;
    switch (d) {
    case D_MASS:
        return m;
    case D_LENGTH:
        return L;
    case D_INERTIA:
        return m * L * L;
    case D_FORCE:
        return F;
    case D_LSTIFF:
        return F / L;
    case D_RSTIFF:
        return F * L;
    default:
        return 1.0;
    }
}

/* ------------------------------------------------------------ entries -- */

typedef struct entry {
    int key;         /* index into keys */
    char *value;     /* owned */
    unsigned line;   /* 0: from --set */
    const char *set; /* the --set text (borrowed) when line == 0 */
} entry;

#define SEC_ELEMENT (-3)

typedef struct reader {
    const char *name;
    FILE *fp;          /* file source, or */
    const char *text;  /* string source */
    size_t pos;
    char *buf;
    size_t cap;
    unsigned line;
    int section;       /* -1 before any section, -2 unknown, SEC_ELEMENT a
                          non-linear element's section (model/nonlinear.h) */
    entry ent[N_KEYS];
    unsigned seen[N_KEYS];
    shimmy_status status;
    char *err;
    size_t errlen;
} reader;

static int fail(reader *r, shimmy_status st, const char *fmt, ...) SHIMMY_PRINTF(3, 4);
static int fail(reader *r, shimmy_status st, const char *fmt, ...)
{
    if (r->status)
        return 0;
    r->status = st;
    if (r->err != NULL && r->errlen > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(r->err, r->errlen, fmt, ap);
        va_end(ap);
    }
    return 0;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
        s[--n] = '\0';
    return s;
}

/* inih reader: one line per call, '#' and ';' comments removed, line counted. */
static char *read_line(char *str, int num, void *stream)
{
    reader *r = stream;
    if (r->status)
        return NULL;
    const char *line;
    if (r->fp != NULL) {
        errno = 0;
        ssize_t len = getline(&r->buf, &r->cap, r->fp);
        if (len < 0) {
            if (ferror(r->fp))
                fail(r, SHIMMY_ERR_IO, "%s:%u: cannot read: %s", r->name, r->line + 1,
                     strerror(errno));
            return NULL;
        }
        if (memchr(r->buf, '\0', (size_t)len) != NULL) {
            fail(r, SHIMMY_ERR_FORMAT, "%s:%u: NUL byte (not a text file?)", r->name,
                 r->line + 1);
            return NULL;
        }
        line = r->buf;
    } else {
        if (r->text[r->pos] == '\0')
            return NULL;
        const char *nl = strchr(r->text + r->pos, '\n');
        size_t len = nl ? (size_t)(nl - (r->text + r->pos)) + 1 : strlen(r->text + r->pos);
        if (len + 1 > r->cap) {
            char *nb = realloc(r->buf, len + 1);
            if (nb == NULL) {
                fail(r, SHIMMY_ERR_NOMEM, "out of memory");
                return NULL;
            }
            r->buf = nb;
            r->cap = len + 1;
        }
        memcpy(r->buf, r->text + r->pos, len);
        r->buf[len] = '\0';
        r->pos += len;
        line = r->buf;
    }
    r->line++;
    char *s = r->buf;
    (void)line;
    char *c = strpbrk(s, "#;");
    if (c != NULL)
        *c = '\0';
    s = trim(s);
    if ((size_t)num < strlen(s) + 2) {
        fail(r, SHIMMY_ERR_FORMAT, "%s:%u: line too long", r->name, r->line);
        return NULL;
    }
    if (*s == '[') {
        char *e = strchr(s, ']');
        if (e == NULL || e[1] != '\0') {
            fail(r, SHIMMY_ERR_FORMAT, "%s:%u: '%s': expected '[section]'", r->name, r->line, s);
            return NULL;
        }
        *e = '\0';
        char *nm = trim(s + 1);
        r->section = find_section(nm);
        if (r->section < 0 && model_nonlinear_is_section(nm))
            r->section = SEC_ELEMENT; /* read by model_nonlinear_read */
        else if (r->section < 0) {
            fail(r, SHIMMY_ERR_FORMAT,
                 "%s:%u: unknown section [%s] (expected [model], [structure], [tyre] or an "
                 "element section: [freeplay], [friction], [nonlinear_damper], "
                 "[tyre_saturation])",
                 r->name, r->line, nm);
            return NULL;
        }
        *e = ']';
        s[0] = '[';
    } else if (*s != '\0' && strchr(s, '=') == NULL) {
        fail(r, SHIMMY_ERR_FORMAT, "%s:%u: '%s': expected 'key = value', a [section] or a comment",
             r->name, r->line, s);
        return NULL;
    }
    /* hand inih the cleaned line; it re-parses section and key */
    size_t n = strlen(s);
    memmove(str, s, n);
    str[n] = '\n';
    str[n + 1] = '\0';
    return str;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    (void)section;
    reader *r = user;
    if (r->status)
        return 0;
    if (r->section == SEC_ELEMENT)
        return 1;
    if (r->section < 0)
        return fail(r, SHIMMY_ERR_FORMAT, "%s:%u: key '%s' before any [section]", r->name,
                    r->line, name);
    int k = find_key(r->section, name);
    if (k < 0)
        return fail(r, SHIMMY_ERR_FORMAT, "%s:%u: unknown key '%s' in [%s]", r->name, r->line,
                    name, sec_names[r->section]);
    if (value == NULL || *value == '\0')
        return fail(r, SHIMMY_ERR_FORMAT, "%s:%u: [%s] %s has no value", r->name, r->line,
                    sec_names[r->section], name);
    if (r->seen[k])
        return fail(r, SHIMMY_ERR_FORMAT, "%s:%u: [%s] %s given twice (first on line %u)",
                    r->name, r->line, sec_names[r->section], name, r->seen[k]);
    r->seen[k] = r->line;
    r->ent[k].key = k;
    r->ent[k].value = shimmy_strdup(value);
    r->ent[k].line = r->line;
    if (r->ent[k].value == NULL)
        return fail(r, SHIMMY_ERR_NOMEM, "out of memory");
    return 1;
}

/* "file:line" or "--set section.key" for messages. */
static void where(const reader *r, const entry *e, char *buf, size_t n)
{
    if (e->line > 0)
        snprintf(buf, n, "%s:%u", r->name, e->line);
    else
        snprintf(buf, n, "--set %s.%s", sec_names[keys[e->key].sec], keys[e->key].name);
}

static int apply_override(reader *r, const char *text)
{
    const char *eq = strchr(text, '=');
    const char *dot = strchr(text, '.');
    if (eq == NULL || dot == NULL || dot > eq)
        return fail(r, SHIMMY_ERR_FORMAT, "--set %s: expected section.key=value", text);
    char sec[64], key[96];
    size_t ls = (size_t)(dot - text), lk = (size_t)(eq - dot - 1);
    if (ls == 0 || ls >= sizeof sec || lk == 0 || lk >= sizeof key)
        return fail(r, SHIMMY_ERR_FORMAT, "--set %s: expected section.key=value", text);
    memcpy(sec, text, ls);
    sec[ls] = '\0';
    memcpy(key, dot + 1, lk);
    key[lk] = '\0';
    int s = find_section(trim(sec));
    if (s < 0 && model_nonlinear_is_section(sec))
        return 1; /* an element key: the linear gear does not use it */
    if (s < 0)
        return fail(r, SHIMMY_ERR_FORMAT, "--set %s: unknown section [%s]", text, sec);
    int k = find_key(s, trim(key));
    if (k < 0)
        return fail(r, SHIMMY_ERR_FORMAT, "--set %s: unknown key '%s' in [%s]", text, key, sec);
    char *v = shimmy_strdup(eq + 1);
    if (v == NULL)
        return fail(r, SHIMMY_ERR_NOMEM, "out of memory");
    char *tv = trim(v);
    if (*tv == '\0') {
        free(v);
        return fail(r, SHIMMY_ERR_FORMAT, "--set %s: no value", text);
    }
    memmove(v, tv, strlen(tv) + 1);
    free(r->ent[k].value);
    r->ent[k].key = k;
    r->ent[k].value = v;
    r->ent[k].line = 0;
    r->ent[k].set = text;
    r->seen[k] = 1;
    return 1;
}

static int parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || errno == ERANGE)
        return -1;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0' || isnan(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_bool(const char *s, int *out)
{
    if (!strcasecmp(s, "yes") || !strcasecmp(s, "true") || !strcmp(s, "1") || !strcasecmp(s, "on"))
        *out = 1;
    else if (!strcasecmp(s, "no") || !strcasecmp(s, "false") || !strcmp(s, "0") ||
             !strcasecmp(s, "off"))
        *out = 0;
    else
        return -1;
    return 0;
}

static double *field(model_gear *g, size_t off) { return (double *)((char *)g + off); }

/* Derived quantities of the twin-wheel gear: R, R_e (eq. 3.10-3.13). */
static void derive(model_gear *g)
{
    if (g->type == MODEL_GEAR_TWIN_WHEEL) {
        double delta = g->F_z / g->c_z;
        g->R = g->R0 - delta;
        g->R_e = g->R0 + g->dre_ddelta * delta;
        g->l = g->gear_length;
        g->I_p = g->polar_inertia;
    } else {
        g->R = g->rolling_radius;
        g->R_e = g->rolling_radius;
    }
}

static void interpret(reader *r, model_gear *g)
{
    char at[160];
    /* type first: it decides which keys belong */
    int kt = find_key(SEC_MODEL, "type");
    if (r->ent[kt].value == NULL) {
        fail(r, SHIMMY_ERR_FORMAT, "%s: [model] type is missing (twin_wheel_gear or trailing_wheel)",
             r->name);
        return;
    }
    where(r, &r->ent[kt], at, sizeof at);
    if (strcmp(r->ent[kt].value, "trailing_wheel") == 0)
        g->type = MODEL_GEAR_TRAILING_WHEEL;
    else if (strcmp(r->ent[kt].value, "twin_wheel_gear") == 0)
        g->type = MODEL_GEAR_TWIN_WHEEL;
    else {
        fail(r, SHIMMY_ERR_FORMAT, "%s: [model] type = %s: expected twin_wheel_gear or trailing_wheel",
             at, r->ent[kt].value);
        return;
    }
    int tbit = g->type == MODEL_GEAR_TRAILING_WHEEL ? T_TW : T_TWIN;
    /* references of eq. 1.1 */
    const char *rn[3] = {"reference_mass", "reference_length", "reference_force"};
    int nref = 0;
    for (int i = 0; i < 3; i++)
        nref += r->ent[find_key(SEC_MODEL, rn[i])].value != NULL;
    if (nref != 0 && nref != 3) {
        fail(r, SHIMMY_ERR_FORMAT,
             "%s: [model] reference_mass, reference_length and reference_force go together "
             "(non-dimensional values, eq. 1.1): give all three or none",
             r->name);
        return;
    }
    for (size_t i = 0; i < N_KEYS; i++)
        if (r->ent[i].value != NULL && !(keys[i].types & tbit)) {
            where(r, &r->ent[i], at, sizeof at);
            fail(r, SHIMMY_ERR_FORMAT, "%s: [%s] %s is not a key of a %s model", at,
                 sec_names[keys[i].sec], keys[i].name, r->ent[kt].value);
            return;
        }
    for (size_t i = 0; i < N_KEYS && !r->status; i++) {
        const key_def *k = &keys[i];
        entry *e = &r->ent[i];
        if (e->value != NULL)
            where(r, e, at, sizeof at);
        if (!(k->types & tbit))
            continue;
        if (e->value == NULL && (k->required & tbit)) {
            fail(r, SHIMMY_ERR_FORMAT, "%s: [%s] %s is missing (required for a %s model)",
                 r->name, sec_names[k->sec], k->name, r->ent[kt].value);
            return;
        }
        if (k->d == D_TYPE)
            continue;
        if (k->d == D_BOOL) {
            int b = 1;
            if (e->value != NULL && parse_bool(e->value, &b)) {
                fail(r, SHIMMY_ERR_FORMAT, "%s: [%s] %s = %s: expected yes or no", at,
                     sec_names[k->sec], k->name, e->value);
                return;
            }
            g->gyroscopic = b;
            continue;
        }
        if (k->d == D_TYRE) {
            int id = model_tyre_ss_find(e->value != NULL ? e->value : "straight_tangent");
            if (id < 0) {
                char list[512] = "";
                for (int j = 0; j < model_tyre_ss_count(); j++) {
                    size_t l = strlen(list);
                    snprintf(list + l, sizeof list - l, "%s%s", j ? ", " : "", model_tyre_ss_name(j));
                }
                fail(r, SHIMMY_ERR_FORMAT, "%s: [tyre] model = %s: unknown (expected one of %s)",
                     at, e->value, list);
                return;
            }
            g->tyre_model = id;
            continue;
        }
        double v = k->def;
        if (e->value == NULL && isnan(v))
            continue; /* optional, absent (the references of an SI file) */
        if (e->value != NULL && parse_number(e->value, &v)) {
            fail(r, SHIMMY_ERR_FORMAT, "%s: [%s] %s = '%s' is not a number", at,
                 sec_names[k->sec], k->name, e->value);
            return;
        }
        int ok = 1;
        const char *want = "";
        switch (k->rng) {
        case R_POS:
            ok = isfinite(v) && v > 0;
            want = "> 0";
            break;
        case R_NONNEG:
            ok = isfinite(v) && v >= 0;
            want = ">= 0";
            break;
        case R_POS_INF:
            ok = v > 0;
            want = "> 0 (or inf)";
            break;
        case R_UNIT:
            ok = isfinite(v) && v >= 0 && v < 1;
            want = "in [0, 1)";
            break;
        default:
            ok = isfinite(v);
            want = "finite";
            break;
        }
        if (!ok) {
            if (e->value != NULL)
                fail(r, SHIMMY_ERR_FORMAT, "%s: [%s] %s = %s: must be %s", at, sec_names[k->sec],
                     k->name, e->value, want);
            else
                fail(r, SHIMMY_ERR_FORMAT, "%s: [%s] %s: must be given", r->name,
                     sec_names[k->sec], k->name);
            return;
        }
        if (k->sec == SEC_MODEL) {
            *field(g, k->off) = v;
            continue;
        }
        /* the references are already read: [model] leads the table */
        double sv = v * dim_scale(g, k->d);
        if (strcmp(k->name, "wheel_polar_inertia") == 0)
            g->polar_inertia = sv;
        else if (strcmp(k->name, "gear_length") == 0)
            g->gear_length = sv;
        else
            *field(g, k->off) = sv;
    }
    if (r->status)
        return;
    if (nref == 3) {
        double ratio = g->ref_force / (g->ref_mass * g->ref_length);
        if (!(fabs(ratio / 500.0 - 1.0) <= 1e-9)) {
            fail(r, SHIMMY_ERR_FORMAT,
                 "%s: [model] references: F_ref t_ref^2 / (m_ref R_ref) = %.10g, but eq. 1.1 "
                 "needs 500 (t_ref = 1 s)",
                 r->name, ratio);
            return;
        }
    }
    if (g->type == MODEL_GEAR_TRAILING_WHEEL && isfinite(g->gear_length) &&
        g->polar_inertia > 0 && g->gyroscopic &&
        r->ent[find_key(SEC_STRUCTURE, "rolling_radius")].value == NULL) {
        fail(r, SHIMMY_ERR_FORMAT,
             "%s: [structure] rolling_radius is missing: the gyroscopic coupling (finite "
             "gear_length, wheel_polar_inertia > 0, eq. 2.26-2.27) needs R_e",
             r->name);
        return;
    }
    if (g->type == MODEL_GEAR_TWIN_WHEEL) {
        double delta = g->F_z / g->c_z;
        if (!(g->R0 - delta > 0)) {
            fail(r, SHIMMY_ERR_FORMAT,
                 "%s: [tyre] vertical_load / vertical_stiffness = %g m is not below the "
                 "unloaded_radius %g m (eq. 3.10-3.11)",
                 r->name, delta, g->R0);
            return;
        }
        if (g->m_s + g->m_a + 2 * g->m_w <= 0) {
            fail(r, SHIMMY_ERR_FORMAT, "%s: [structure] the gear has no mass", r->name);
            return;
        }
        if ((g->m_t > 0) != (g->c_t > 0)) {
            fail(r, SHIMMY_ERR_FORMAT,
                 "%s: [structure] tuned_mass and tuned_stiffness go together (both > 0)", r->name);
            return;
        }
    }
    derive(g);
}

void model_gear_init(model_gear *g)
{
    memset(g, 0, sizeof *g);
    g->ref_mass = g->ref_length = g->ref_force = NAN;
    g->gyroscopic = 1;
    g->gear_length = INFINITY;
    g->c_y = INFINITY;
}

void model_gear_release(model_gear *g)
{
    if (g == NULL)
        return;
    free(g->path);
    model_gear_init(g);
}

static shimmy_status read_common(reader *r, const char *const *overrides, size_t n_over,
                                 model_gear *g)
{
    model_gear_release(g);
    g->path = shimmy_strdup(r->name);
    if (g->path == NULL)
        fail(r, SHIMMY_ERR_NOMEM, "%s: out of memory", r->name);
    r->section = -1;
    int rc = r->status ? 0 : ini_parse_stream(read_line, r, handler, r);
    if (!r->status && rc == -2)
        fail(r, SHIMMY_ERR_NOMEM, "out of memory");
    else if (!r->status && rc != 0)
        fail(r, SHIMMY_ERR_FORMAT, "%s:%d: syntax error", r->name, rc > 0 ? rc : (int)r->line);
    for (size_t i = 0; i < n_over && !r->status; i++)
        apply_override(r, overrides[i]);
    if (!r->status)
        interpret(r, g);
    free(r->buf);
    for (size_t i = 0; i < N_KEYS; i++)
        free(r->ent[i].value);
    if (r->status) {
        model_gear_release(g);
        return r->status;
    }
    return SHIMMY_OK;
}

shimmy_status model_gear_read(const char *path, const char *const *overrides,
                              size_t n_overrides, model_gear *g, char *err, size_t errlen)
{
    FILE *fp = fopen(path, "r");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    reader r;
    memset(&r, 0, sizeof r);
    r.name = path;
    r.fp = fp;
    r.err = err;
    r.errlen = errlen;
    shimmy_status st = read_common(&r, overrides, n_overrides, g);
    fclose(fp);
    return st;
}

shimmy_status model_gear_read_string(const char *text, const char *name,
                                     const char *const *overrides, size_t n_overrides,
                                     model_gear *g, char *err, size_t errlen)
{
    reader r;
    memset(&r, 0, sizeof r);
    r.name = name;
    r.text = text;
    r.err = err;
    r.errlen = errlen;
    return read_common(&r, overrides, n_overrides, g);
}

/* ------------------------------------------------------- parameters -- */

static int param_key(const char *name)
{
    const char *dot = strchr(name, '.');
    if (dot == NULL || (size_t)(dot - name) >= 32)
        return -1;
    char sec[32];
    memcpy(sec, name, (size_t)(dot - name));
    sec[dot - name] = '\0';
    int s = find_section(sec);
    if (s < 0)
        return -1;
    int k = find_key(s, dot + 1);
    if (k < 0 || keys[k].d == D_TYPE || keys[k].d == D_BOOL || keys[k].d == D_TYRE ||
        keys[k].sec == SEC_MODEL)
        return -1;
    return k;
}

static double *param_field(model_gear *g, int k)
{
    if (strcmp(keys[k].name, "wheel_polar_inertia") == 0)
        return &g->polar_inertia;
    if (strcmp(keys[k].name, "gear_length") == 0)
        return &g->gear_length;
    return field(g, keys[k].off);
}

shimmy_status model_gear_param_get(const model_gear *g, const char *name, double *si)
{
    int k = param_key(name);
    if (k < 0)
        return SHIMMY_ERR_NOT_FOUND;
    *si = *param_field((model_gear *)g, k);
    return SHIMMY_OK;
}

shimmy_status model_gear_param_set(model_gear *g, const char *name, double si, char *err,
                                   size_t errlen)
{
    int k = param_key(name);
    if (k < 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND, "%s: not a numeric model key",
                           name);
    *param_field(g, k) = si;
    derive(g);
    return SHIMMY_OK;
}

shimmy_status model_gear_param_to_si(const model_gear *g, const char *name, double v,
                                     double *si)
{
    int k = param_key(name);
    if (k < 0)
        return SHIMMY_ERR_NOT_FOUND;
    *si = v * dim_scale(g, keys[k].d);
    return SHIMMY_OK;
}

double model_gear_speed_ref(const model_gear *g)
{
    return isnan(g->ref_length) ? 1.0 : g->ref_length; /* R_ref / (1 s) */
}
