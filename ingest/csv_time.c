/* csv_time.c - which column of a CSV file is the time, and in what unit
 * (the rule is documented in csv_reader.c). */
#include "ingest/csv_internal.h"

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
