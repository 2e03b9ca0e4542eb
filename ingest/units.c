/* units.c - unit conversion to SI with UDUNITS-2, in the context of a role
 * (rules in ingest.h, section "units"). */
#include "ingest/ingest.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <udunits2.h>

struct ingest_units {
    ut_system *sys;
};

shimmy_status ingest_units_create(ingest_units **out, char *err, size_t errlen)
{
    *out = NULL;
    ingest_units *u = calloc(1, sizeof *u);
    if (u == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    /* UDUNITS-2 prints its own messages on stderr by default; ours come back
     * through err. The handler is process-wide (a UDUNITS-2 limitation). */
    ut_set_error_message_handler(ut_ignore);
    u->sys = ut_read_xml(NULL);
    if (u->sys == NULL) {
        int code = (int)ut_get_status();
        free(u);
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                           "cannot load the UDUNITS-2 unit database (status %d); set "
                           "UDUNITS2_XML_PATH to udunits2.xml",
                           code);
    }
    *out = u;
    return SHIMMY_OK;
}

void ingest_units_destroy(ingest_units *units)
{
    if (units == NULL)
        return;
    ut_free_system(units->sys);
    free(units);
}

typedef struct alias {
    const char *token;
    const char *replacement;
} alias;

/* Spellings UDUNITS-2 does not know, or reads otherwise than engineers mean. */
static const alias common_aliases[] = {
    {"deg", "(arc_degree)"}, {"degs", "(arc_degree)"}, {"rev", "(revolution)"},
    {"kn", "(knot)"},        {NULL, NULL}};
/* Acceleration: g is standard gravity (UDUNITS-2 reads it as the gram). */
static const alias accel_aliases[] = {{"g", "(standard_free_fall)"},
                                      {"G", "(standard_free_fall)"},
                                      {"gn", "(standard_free_fall)"},
                                      {"mg", "(0.001 standard_free_fall)"},
                                      {NULL, NULL}};
/* Wheel speed: Hz counts revolutions (UDUNITS-2 makes 1 Hz = 1 rad/s since the
 * radian is dimensionless); r/min is rpm. */
static const alias wheel_aliases[] = {
    {"Hz", "(revolution/s)"}, {"r", "(revolution)"}, {NULL, NULL}};

static int ident_char(char c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' ||
           (unsigned char)c >= 0x80;
}

static const char *lookup(const alias *list, const char *tok, size_t n)
{
    for (; list != NULL && list->token != NULL; list++)
        if (strlen(list->token) == n && memcmp(list->token, tok, n) == 0)
            return list->replacement;
    return NULL;
}

/* Rewrites the identifiers of `unit` by the context's aliases into out.
 * Returns -1 when out is too small. */
static int rewrite(const char *unit, ingest_role role, char *out, size_t len)
{
    const alias *ctx = role == INGEST_ROLE_ACCELERATION  ? accel_aliases
                       : role == INGEST_ROLE_WHEEL_SPEED ? wheel_aliases
                                                         : NULL;
    size_t o = 0;
    for (const char *s = unit; *s != '\0';) {
        const char *piece = s;
        size_t n = 1;
        if (ident_char(*s)) {
            n = 0;
            while (ident_char(s[n]))
                n++;
            const char *rep = lookup(ctx, s, n);
            if (rep == NULL)
                rep = lookup(common_aliases, s, n);
            if (rep != NULL) {
                size_t r = strlen(rep);
                if (o + r >= len)
                    return -1;
                memcpy(out + o, rep, r);
                o += r;
                s += n;
                continue;
            }
        }
        if (o + n >= len)
            return -1;
        memcpy(out + o, piece, n);
        o += n;
        s += n;
    }
    out[o] = '\0';
    return 0;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

/* Whole-unit spellings of data-acquisition software (compared in lower
 * case without dots and blanks, so "RPM", "r.p.m.", "KTS", "Knots", "K.I.A.S."
 * match), by role (INGEST_ROLE_NONE: any). Gauge suffixes: gauge = 1. */
typedef struct spelling {
    const char *key;
    const char *udunits;
    ingest_role role;
    int gauge; /* 1 gauge, -1 absolute, 0 neither */
} spelling;

static const spelling spellings[] = {
    {"rpm", "(revolution/minute)", INGEST_ROLE_NONE, 0},
    {"rpms", "(revolution/minute)", INGEST_ROLE_NONE, 0},
    {"r/min", "(revolution/minute)", INGEST_ROLE_NONE, 0},
    {"rev/min", "(revolution/minute)", INGEST_ROLE_NONE, 0},
    {"revs/min", "(revolution/minute)", INGEST_ROLE_NONE, 0},
    {"rps", "(revolution/second)", INGEST_ROLE_NONE, 0},
    {"rev/s", "(revolution/second)", INGEST_ROLE_NONE, 0},
    {"psi", "psi", INGEST_ROLE_NONE, 0},
    {"psig", "psi", INGEST_ROLE_NONE, 1},
    {"psia", "psi", INGEST_ROLE_NONE, -1},
    {"lbf/in^2", "psi", INGEST_ROLE_NONE, 0},
    {"bar", "bar", INGEST_ROLE_NONE, 0},
    {"barg", "bar", INGEST_ROLE_NONE, 1},
    {"bara", "bar", INGEST_ROLE_NONE, -1},
    {"kpag", "kPa", INGEST_ROLE_NONE, 1},
    {"kpaa", "kPa", INGEST_ROLE_NONE, -1},
    {"mpag", "MPa", INGEST_ROLE_NONE, 1},
    {"kt", "(knot)", INGEST_ROLE_NONE, 0},
    {"kts", "(knot)", INGEST_ROLE_NONE, 0},
    {"kn", "(knot)", INGEST_ROLE_NONE, 0},
    {"knot", "(knot)", INGEST_ROLE_NONE, 0},
    {"knots", "(knot)", INGEST_ROLE_NONE, 0},
    {"kias", "(knot)", INGEST_ROLE_NONE, 0},
    {"kcas", "(knot)", INGEST_ROLE_NONE, 0},
    {"ktas", "(knot)", INGEST_ROLE_NONE, 0},
    {"keas", "(knot)", INGEST_ROLE_NONE, 0},
    {"kgs", "(knot)", INGEST_ROLE_NONE, 0},
    {"mph", "(mile/hour)", INGEST_ROLE_NONE, 0},
    {"mi/h", "(mile/hour)", INGEST_ROLE_NONE, 0},
    {"kph", "(kilometer/hour)", INGEST_ROLE_NONE, 0},
    {"kmh", "(kilometer/hour)", INGEST_ROLE_NONE, 0},
    {"kmph", "(kilometer/hour)", INGEST_ROLE_NONE, 0},
    {"km/hr", "(kilometer/hour)", INGEST_ROLE_NONE, 0},
    {"m/sec", "m/s", INGEST_ROLE_NONE, 0},
    {"rad/sec", "rad/s", INGEST_ROLE_NONE, 0},
    {"deg", "(arc_degree)", INGEST_ROLE_NONE, 0},
    {"degs", "(arc_degree)", INGEST_ROLE_NONE, 0},
    {"degree", "(arc_degree)", INGEST_ROLE_NONE, 0},
    {"degrees", "(arc_degree)", INGEST_ROLE_NONE, 0},
    {"\xc2\xb0", "(arc_degree)", INGEST_ROLE_NONE, 0},
    {"deg/s", "(arc_degree/second)", INGEST_ROLE_NONE, 0},
    {"deg/sec", "(arc_degree/second)", INGEST_ROLE_NONE, 0},
    {"dps", "(arc_degree/second)", INGEST_ROLE_NONE, 0},
    {"\xc2\xb0/s", "(arc_degree/second)", INGEST_ROLE_NONE, 0},
    {"g", "(standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"gs", "(standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"g's", "(standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"g0", "(standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"gn", "(standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"gee", "(standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"mg", "(0.001 standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"milli-g", "(0.001 standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"millig", "(0.001 standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"milli-gs", "(0.001 standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {"mgs", "(0.001 standard_free_fall)", INGEST_ROLE_ACCELERATION, 0},
    {NULL, NULL, INGEST_ROLE_NONE, 0}};

/* The unit in lower case without dots and blanks ("K.I.A.S." -> "kias"). */
static void spelling_key(const char *unit, char *out, size_t len)
{
    size_t o = 0;
    for (const char *s = unit; *s != '\0' && o + 1 < len; s++) {
        if (*s == '.' || is_blank(*s))
            continue;
        out[o++] = (char)((*s >= 'A' && *s <= 'Z') ? *s + 32 : *s);
    }
    out[o] = '\0';
}

static const spelling *find_spelling(const char *unit, ingest_role role)
{
    char key[64];
    if (strlen(unit) >= sizeof key)
        return NULL;
    spelling_key(unit, key, sizeof key);
    for (const spelling *sp = spellings; sp->key != NULL; sp++)
        if (strcmp(sp->key, key) == 0 && (sp->role == INGEST_ROLE_NONE || sp->role == role))
            return sp;
    return NULL;
}

int ingest_units_gauge(const char *unit)
{
    if (unit == NULL)
        return 0;
    const spelling *sp = find_spelling(unit, INGEST_ROLE_STRUT_PRESSURE);
    return sp != NULL ? sp->gauge : 0;
}

shimmy_status ingest_units_to_si(const ingest_units *units, ingest_role role,
                                 const char *unit, double *factor, double *offset,
                                 char *err, size_t errlen)
{
    const char *si = ingest_role_si_unit(role);
    if (si == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "no role given for unit '%s'",
                           unit ? unit : "");
    if (unit == NULL)
        unit = "";
    /* UDUNITS-2 wants no surrounding blanks. */
    char trimmed[256];
    while (is_blank(*unit))
        unit++;
    size_t n = strlen(unit);
    while (n > 0 && is_blank(unit[n - 1]))
        n--;
    if (n == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "no unit (a %s needs one convertible to %s)",
                           ingest_role_name(role), si);
    if (n >= sizeof trimmed)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "unit text too long");
    memcpy(trimmed, unit, n);
    trimmed[n] = '\0';
    char text[1024];
    const spelling *sp = find_spelling(trimmed, role);
    if (sp != NULL)
        snprintf(text, sizeof text, "%s", sp->udunits);
    else if (rewrite(trimmed, role, text, sizeof text) != 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "unit '%s' too long", trimmed);

    ut_unit *from = ut_parse(units->sys, text, UT_UTF8);
    if (from == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "unit '%s' is not understood (UDUNITS-2 syntax, e.g. m/s^2, "
                           "km/h, deg, rpm, bar)",
                           trimmed);
    ut_unit *to = ut_parse(units->sys, si, UT_ASCII);
    shimmy_status st = SHIMMY_OK;
    cv_converter *cv = NULL;
    if (to == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                         "the UDUNITS-2 database does not know '%s'", si);
    else if (!ut_are_convertible(from, to))
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                         "unit '%s' does not fit role %s: it cannot be converted to %s",
                         trimmed, ingest_role_name(role), si);
    if (st == SHIMMY_OK &&
        (role == INGEST_ROLE_ANGLE || role == INGEST_ROLE_WHEEL_SPEED)) {
        /* The radian is dimensionless in UDUNITS-2, so "1" or "1/s" would
         * convert with factor 1; demand an angle in the definition. */
        char def[256];
        int len = ut_format(from, def, sizeof def, UT_ASCII | UT_DEFINITION);
        if (len < 0 || (size_t)len >= sizeof def || strstr(def, "rad") == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "unit '%s' does not fit role %s: it has no angle in it (say "
                             "%s)",
                             trimmed, ingest_role_name(role),
                             role == INGEST_ROLE_ANGLE ? "rad or deg"
                                                       : "rad/s, rpm or Hz (rev/s)");
    }
    if (st == SHIMMY_OK) {
        cv = ut_get_converter(from, to);
        if (cv == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "unit '%s' cannot be converted to %s", trimmed, si);
    }
    if (st == SHIMMY_OK) {
        /* Every conversion between these units is affine. */
        double c0 = cv_convert_double(cv, 0.0);
        double c1 = cv_convert_double(cv, 1.0);
        if (!isfinite(c0) || !isfinite(c1) || c1 == c0)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "unit '%s' has no usable conversion to %s", trimmed, si);
        *offset = c0;
        *factor = c1 - c0;
    }
    cv_free(cv);
    ut_free(to);
    ut_free(from);
    return st;
}
