/* csv_time.c - which column of a CSV file is the time, and in what unit
 * (the rule is documented in csv_reader.c). */
#include "ingest/csv_internal.h"

#include <math.h>
#include <string.h>
#include <strings.h>

static int is_lower(char c)
{
    return c >= 'a' && c <= 'z';
}

static int starts_with_nocase(const char *s, const char *prefix)
{
    return strncasecmp(s, prefix, strlen(prefix)) == 0;
}

/* Tier 1: the whole name is time, t, timestamp, time_s or time_sec. */
static int tier_exact(const char *name)
{
    static const char *const exact[] = {"time", "t", "timestamp", "time_s", "time_sec"};
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++)
        if (strcasecmp(name, exact[i]) == 0)
            return 1;
    return 0;
}

/* Tier 2: starts with "timestamp", or with "time" not followed by a lower-case
 * letter ("time_ms", "TimeUS", "Time_GPS"; not "timer", "timeout"). */
static int tier_prefix(const char *name)
{
    if (starts_with_nocase(name, "timestamp"))
        return 1;
    return starts_with_nocase(name, "time") && !is_lower(name[4]);
}

/* Tier 3: ends with " time" or "_time" ("GPS Time", "elapsed_time"). */
static int tier_suffix(const char *name)
{
    size_t n = strlen(name);
    return n > 5 && strcasecmp(name + n - 4, "time") == 0 &&
           (name[n - 5] == ' ' || name[n - 5] == '_');
}

long ingest_csv_find_time_column(char *const *names, const int *usable, size_t n_cols)
{
    int (*const tiers[3])(const char *) = {tier_exact, tier_prefix, tier_suffix};
    for (int t = 0; t < 3; t++)
        for (size_t c = 0; c < n_cols; c++)
            if (usable[c] && tiers[t](names[c]))
                return (long)c;
    return -1;
}

typedef struct time_unit {
    const char *text;
    double seconds;
} time_unit;

static const time_unit time_units[] = {
    {"s", 1.0},        {"sec", 1.0},           {"secs", 1.0},     {"second", 1.0},
    {"seconds", 1.0},  {"ms", 1e-3},           {"msec", 1e-3},    {"millisecond", 1e-3},
    {"milliseconds", 1e-3},                    {"us", 1e-6},      {"usec", 1e-6},
    {"\xc2\xb5s", 1e-6} /* micro sign */,      {"\xce\xbcs", 1e-6} /* Greek mu */,
    {"microsecond", 1e-6},                     {"microseconds", 1e-6},
    {"ns", 1e-9},      {"nsec", 1e-9},         {"nanosecond", 1e-9},
    {"nanoseconds", 1e-9},                     {"min", 60.0},     {"minute", 60.0},
    {"minutes", 60.0}, {"h", 3600.0},          {"hr", 3600.0},    {"hour", 3600.0},
    {"hours", 3600.0}};

static const time_unit *lookup_unit(const char *text)
{
    for (size_t i = 0; i < sizeof time_units / sizeof time_units[0]; i++)
        if (strcasecmp(text, time_units[i].text) == 0)
            return &time_units[i];
    return NULL;
}

double ingest_csv_time_factor(const char *name, const char *unit, int *known,
                              const char **what)
{
    *known = 1;
    *what = "";
    if (unit != NULL && unit[0] != '\0') {
        const time_unit *u = lookup_unit(unit);
        if (u == NULL) {
            *known = 0;
            return 1.0;
        }
        *what = u->text;
        return u->seconds;
    }
    /* No unit: the name's suffix after "timestamp" or "time", e.g. "_ns". */
    const char *suffix = NULL;
    if (starts_with_nocase(name, "timestamp"))
        suffix = name + 9;
    else if (starts_with_nocase(name, "time"))
        suffix = name + 4;
    else if ((name[0] == 't' || name[0] == 'T') && (name[1] == '_' || name[1] == ' '))
        suffix = name + 1; /* t_us, t_ms */
    if (suffix == NULL)
        return 1.0;
    while (*suffix == '_' || *suffix == ' ' || *suffix == '-')
        suffix++;
    const time_unit *u = *suffix != '\0' ? lookup_unit(suffix) : NULL;
    if (u == NULL)
        return 1.0;
    *what = u->text;
    return u->seconds;
}

/* Decimals of x as printed by the shortest decimal that reads back to it
 * with at most 17 digits: the smallest d with round(x 10^d) / 10^d == x (the
 * division is the correctly rounded one the number parser does for such
 * text). *sig is the number of significant digits of that decimal. -1 when
 * no d up to 17 fits (x did not come from short decimal text). */
static int printed_decimals(double x, int *sig)
{
    static const double p10[18] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,
                                   1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17};
    double a = fabs(x);
    *sig = 0;
    if (a == 0.0)
        return 0;
    for (int d = 0; d < 18; d++) {
        double m = nearbyint(a * p10[d]);
        if (m > 9007199254740992.0)
            return -1;
        if (m / p10[d] == a) {
            int s = 0;
            while (m >= 1.0 && fmod(m, 10.0) == 0.0 && d == 0)
                m /= 10.0; /* 1000: one significant digit */
            for (; m >= 1.0; m = floor(m / 10.0))
                s++;
            *sig = s;
            return d;
        }
    }
    return -1;
}

void ingest_csv_time_resolution(const double *t, size_t n, double *quantum, int *digits)
{
    int dmax = 0, smax = 0;
    for (size_t i = 0; i < n; i++) {
        int s, d = printed_decimals(t[i], &s);
        if (d < 0 || s > 16) { /* a binary double printed in full: exact */
            *quantum = 0.0;
            *digits = 0;
            return;
        }
        dmax = d > dmax ? d : dmax;
        smax = s > smax ? s : smax;
    }
    *quantum = pow(10.0, -dmax);
    *digits = smax;
}
