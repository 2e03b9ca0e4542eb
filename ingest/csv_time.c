/* csv_time.c - which column of a CSV file is the time, and in what unit
 * (the rule is documented in csv_reader.c). */
#include "ingest/csv_internal.h"

#include <math.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>

static int is_lower(char c)
{
    return c >= 'a' && c <= 'z';
}

static int tier_t_unit(const char *name);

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
    if (starts_with_nocase(name, "timestamp") || tier_t_unit(name))
        return 1;
    return starts_with_nocase(name, "time") && !is_lower(name[4]);
}

typedef struct time_unit time_unit;
static const time_unit *lookup_unit(const char *text);

/* Tier 2 too: "t_" or "t " and a time unit ("t_us", "T ms"). */
static int tier_t_unit(const char *name)
{
    return (name[0] == 't' || name[0] == 'T') && (name[1] == '_' || name[1] == ' ') &&
           lookup_unit(name + 2) != NULL;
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

struct time_unit {
    const char *text;
    double seconds;
};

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
            /* m is an integer below 2^53: its digits counted exactly in
             * integer arithmetic (no fmod and division per digit) */
            uint64_t u = (uint64_t)m;
            while (d == 0 && u >= 10 && u % 10 == 0)
                u /= 10; /* 1000: one significant digit */
            int s = 0;
            while (s < 18 && (double)u >= p10[s])
                s++;
            *sig = s;
            return d;
        }
    }
    return -1;
}

void ingest_csv_time_resolution(const double *t, size_t n, double *quantum, int *digits)
{
    /* The printing format is the column's: about 65536 evenly spaced cells
     * (and the last) find it. Missing a cell with more digits could only
     * make the resolution coarser (more lenient). */
    const size_t want = 65536;
    size_t step = n > want ? n / want : 1;
    int dmax = 0, smax = 0;
    for (size_t k = 0; k <= n / step; k++) {
        size_t i = k * step < n ? k * step : n - 1; /* the last cell at the end */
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

/* ------------------------------------------------ times written as text */

typedef struct cursor {
    const char *s;
    size_t n, i;
} cursor;

/* Exactly `digits` decimal digits (or 1..digits when !exact). */
static int take_int(cursor *c, int digits, int exact, long long *v)
{
    long long x = 0;
    int k = 0;
    while (k < digits && c->i < c->n && c->s[c->i] >= '0' && c->s[c->i] <= '9') {
        x = x * 10 + (c->s[c->i++] - '0');
        k++;
    }
    *v = x;
    return k > 0 && (!exact || k == digits);
}

static int take_char(cursor *c, char ch)
{
    if (c->i < c->n && c->s[c->i] == ch) {
        c->i++;
        return 1;
    }
    return 0;
}

/* Optional fraction after '.' or ',' (at most 12 digits kept). */
static void take_fraction(cursor *c, double *frac, int *digits)
{
    *frac = 0.0;
    *digits = 0;
    if (c->i + 1 >= c->n || (c->s[c->i] != '.' && c->s[c->i] != ',') ||
        !(c->s[c->i + 1] >= '0' && c->s[c->i + 1] <= '9'))
        return;
    c->i++;
    double scale = 0.1;
    while (c->i < c->n && c->s[c->i] >= '0' && c->s[c->i] <= '9') {
        if (*digits < 12) {
            *frac += (c->s[c->i] - '0') * scale;
            scale *= 0.1;
            (*digits)++;
        }
        c->i++;
    }
    /* the same double as the decimal text: round(frac 10^d) / 10^d */
    double p = pow(10.0, *digits);
    *frac = nearbyint(*frac * p) / p;
}

/* hh:mm[:ss] into seconds; 0 when malformed. */
static int take_hms(cursor *c, long long *sec)
{
    long long h, m, s = 0;
    if (!take_int(c, 2, 0, &h) || !take_char(c, ':') || !take_int(c, 2, 1, &m))
        return 0;
    if (take_char(c, ':') && !take_int(c, 2, 1, &s))
        return 0;
    if (h > 24 || m > 59 || s > 60)
        return 0;
    *sec = h * 3600 + m * 60 + s;
    return 1;
}

/* Days from 1970-01-01 of a civil date (H. Hinnant's days_from_civil). */
static long long days_from_civil(long long y, long long m, long long d)
{
    y -= m <= 2;
    long long era = (y >= 0 ? y : y - 399) / 400;
    long long yoe = y - era * 400;
    long long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    long long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + doe - 719468;
}

static int valid_date(long long y, long long m, long long d)
{
    return y >= 1900 && y <= 2200 && m >= 1 && m <= 12 && d >= 1 && d <= 31;
}

ingest_csv_clock ingest_csv_parse_clock(const char *s, size_t n, long long *whole, double *frac,
                                        int *frac_digits)
{
    *whole = 0;
    *frac = 0.0;
    *frac_digits = 0;
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        n--;
    cursor c = {s, n, 0};
    long long a, b, d, sec;
    /* YYYY-MM-DD or YYYY/MM/DD, then nothing (date) or [T ]time [zone] */
    if (take_int(&c, 4, 1, &a) && (take_char(&c, '-') || take_char(&c, '/'))) {
        char sep = s[c.i - 1];
        if (!take_int(&c, 2, 1, &b) || !take_char(&c, sep) || !take_int(&c, 2, 1, &d) ||
            !valid_date(a, b, d))
            return INGEST_CSV_CLOCK_NONE;
        long long day = days_from_civil(a, b, d);
        if (c.i == n) {
            *whole = day * 86400;
            return INGEST_CSV_CLOCK_DATE;
        }
        if (!take_char(&c, 'T') && !take_char(&c, ' ') && !take_char(&c, 't'))
            return INGEST_CSV_CLOCK_NONE;
        if (!take_hms(&c, &sec))
            return INGEST_CSV_CLOCK_NONE;
        take_fraction(&c, frac, frac_digits);
        long long offset = 0;
        if (take_char(&c, 'Z') || take_char(&c, 'z'))
            ;
        else if (c.i < n && (s[c.i] == '+' || s[c.i] == '-')) {
            int sign = s[c.i++] == '-' ? -1 : 1;
            long long oh, om = 0;
            if (!take_int(&c, 2, 1, &oh))
                return INGEST_CSV_CLOCK_NONE;
            take_char(&c, ':');
            if (c.i < n && !take_int(&c, 2, 1, &om))
                return INGEST_CSV_CLOCK_NONE;
            offset = sign * (oh * 3600 + om * 60);
        }
        if (c.i != n)
            return INGEST_CSV_CLOCK_NONE;
        *whole = day * 86400 + sec - offset;
        return INGEST_CSV_CLOCK_ISO;
    }
    /* DD.MM.YYYY (a date column) */
    c.i = 0;
    if (take_int(&c, 2, 0, &d) && take_char(&c, '.') && take_int(&c, 2, 0, &b) &&
        take_char(&c, '.') && take_int(&c, 4, 1, &a) && c.i == n) {
        if (!valid_date(a, b, d))
            return INGEST_CSV_CLOCK_NONE;
        *whole = days_from_civil(a, b, d) * 86400;
        return INGEST_CSV_CLOCK_DATE;
    }
    /* DDD:hh:mm:ss (IRIG) or hh:mm:ss */
    c.i = 0;
    if (take_int(&c, 3, 1, &a) && take_char(&c, ':')) {
        if (a < 1 || a > 366 || !take_hms(&c, &sec))
            return INGEST_CSV_CLOCK_NONE;
        take_fraction(&c, frac, frac_digits);
        if (c.i != n)
            return INGEST_CSV_CLOCK_NONE;
        *whole = (a - 1) * 86400 + sec;
        return INGEST_CSV_CLOCK_DAY_OF_YEAR;
    }
    c.i = 0;
    if (take_hms(&c, &sec)) {
        take_fraction(&c, frac, frac_digits);
        if (c.i != n)
            return INGEST_CSV_CLOCK_NONE;
        *whole = sec;
        return INGEST_CSV_CLOCK_TIME_OF_DAY;
    }
    return INGEST_CSV_CLOCK_NONE;
}
