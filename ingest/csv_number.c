/* csv_number.c - text to double for the CSV reader: exact (the same double as
 * strtod in the C locale) and fast for the short decimals that data loggers
 * write; missing-value tokens; UTF-8 validation of text cells. */
#include "ingest/csv_internal.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* 10^0 .. 10^22: every one is exactly representable as a double (5^22 <
 * 2^53), which is what makes the fast path exact. */
static const double pow10_exact[23] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

#define MAX_MANTISSA_DIGITS 19            /* 10^19 - 1 < 2^64 */
#define MAX_EXACT_MANTISSA ((uint64_t)1 << 53)
#define EXPONENT_CLAMP 100000L            /* far beyond any double's range */

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

/*
 * The round-trip exports (NumPy, pandas, MATLAB's %.17g: 16-17 significant
 * digits) miss the exact path above, whose mantissa must stay below 2^53,
 * and strtod's multi-precision path cost a third of a CSV read. With the
 * x87 extended format (64-bit significand) they are converted exactly in
 * most cases: a mantissa below 2^64 and 10^k for k <= 27 (5^27 < 2^64) are
 * exact there, so q = m / 10^k (or m * 10^k) is the exact quotient rounded
 * once, within half a unit of its last (64th) bit. Rounding q to double
 * rounds a second time, which can differ from rounding the exact value only
 * when a double midpoint (the low 11 of the 64 bits = 0x400) lies between
 * them: when q's low 11 bits are 2 or more units away from 0x400 the
 * exact value is on q's side and (double)q is the correctly rounded result,
 * bit for bit strtod's. The rest (about 3 in 2048) go to strtod. Every
 * q here is a normal double (1e-27 <= |q| < 2^64 1e27).
 */
#if defined(__x86_64__) && LDBL_MANT_DIG == 64
#define EXTENDED_PATH 1
#define EXTENDED_MAX_EXP 27
static const long double pow10_extended[EXTENDED_MAX_EXP + 1] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

/* m 10^e10 for m > 0, |e10| <= 27, into *out; 0 when too near a midpoint. */
static int extended_path(uint64_t m, int e10, double *out)
{
    long double q = e10 < 0 ? (long double)m / pow10_extended[-e10]
                            : (long double)m * pow10_extended[e10];
    uint64_t significand; /* the x87 format: the 64-bit significand first */
    memcpy(&significand, &q, sizeof significand);
    unsigned low = (unsigned)(significand & 0x7FF);
    if (low >= 0x3FF && low <= 0x401)
        return 0;
    *out = (double)q;
    return 1;
}
#else
#define EXTENDED_PATH 0
#endif

/* "inf" or "infinity" (any case) after an optional sign already skipped. */
static int is_infinity_word(const char *p, size_t n)
{
    return (n == 3 && strncasecmp(p, "inf", 3) == 0) ||
           (n == 8 && strncasecmp(p, "infinity", 8) == 0);
}

/* strtod on a NUL-terminated copy with '.' as the decimal separator. The text
 * has passed the grammar check, so strtod consumes all of it. */
static int slow_path(const char *s, size_t n, int decimal_comma, double *out)
{
    char small[128];
    char *copy = n < sizeof small ? small : malloc(n + 1);
    if (copy == NULL)
        return -1;
    memcpy(copy, s, n);
    copy[n] = '\0';
    if (decimal_comma) {
        char *comma = memchr(copy, ',', n);
        if (comma != NULL)
            *comma = '.';
    }
    char *end = NULL;
    *out = strtod(copy, &end);
    int ok = end == copy + n;
    if (copy != small)
        free(copy);
    return ok;
}

/* Digits from p on, accumulated into *m (wrapping past 19 digits, which
 * the caller detects by the count); returns the end of the digits. */
static const char *take_digits(const char *p, const char *end, uint64_t *m)
{
    uint64_t v = *m;
    unsigned d;
    while (p < end && (d = (unsigned)(unsigned char)*p - '0') <= 9) {
        v = v * 10u + d;
        p++;
    }
    *m = v;
    return p;
}

int ingest_csv_parse_number(const char *s, size_t n, int decimal_comma, double *out)
{
    const char *p = s, *end = s + n;
    int negative = 0;
    if (p < end && (*p == '-' || *p == '+')) {
        negative = *p == '-';
        p++;
    }
    /* value = mantissa * 10^exp10, mantissa = the significant digits */
    const char *start = p;
    while (p < end && *p == '0')
        p++; /* leading zeros */
    uint64_t mantissa = 0;
    const char *sig = p;
    p = take_digits(p, end, &mantissa);
    size_t n_sig = (size_t)(p - sig);
    int any_digit = p > start;
    long exp10 = 0;
    if (p < end && (*p == '.' || (decimal_comma && *p == ','))) {
        const char *frac = ++p;
        if (n_sig == 0)
            while (p < end && *p == '0')
                p++; /* zeros before the first significant digit */
        sig = p;
        p = take_digits(p, end, &mantissa);
        n_sig += (size_t)(p - sig);
        exp10 = -(long)(p - frac);
        any_digit |= p > frac;
    }
    if (!any_digit) {
        if (!is_infinity_word(p, (size_t)(end - p)))
            return 0;
        *out = negative ? -INFINITY : INFINITY;
        return 1;
    }
    if (p < end && (*p == 'e' || *p == 'E')) {
        p++;
        int exp_negative = 0;
        if (p < end && (*p == '-' || *p == '+')) {
            exp_negative = *p == '-';
            p++;
        }
        if (p == end || !is_digit(*p))
            return 0;
        long e = 0;
        for (; p < end && is_digit(*p); p++)
            if (e < EXPONENT_CLAMP)
                e = e * 10 + (*p - '0');
        exp10 += exp_negative ? -e : e;
    }
    if (p != end)
        return 0;
    if (n_sig > MAX_MANTISSA_DIGITS)
        return slow_path(s, n, decimal_comma, out);
    if (mantissa == 0) {
        *out = negative ? -0.0 : 0.0;
        return 1;
    }
    if (mantissa <= MAX_EXACT_MANTISSA && exp10 >= -22 && exp10 <= 22) {
        double v = (double)mantissa;
        v = exp10 < 0 ? v / pow10_exact[-exp10] : v * pow10_exact[exp10];
        *out = negative ? -v : v;
        return 1;
    }
#if EXTENDED_PATH
    if (exp10 >= -EXTENDED_MAX_EXP && exp10 <= EXTENDED_MAX_EXP &&
        extended_path(mantissa, (int)exp10, out)) {
        if (negative)
            *out = -*out;
        return 1;
    }
#endif
    return slow_path(s, n, decimal_comma, out);
}

int ingest_csv_is_nan_token(const char *s, size_t n)
{
    static const char *const tokens[] = {
        "nan",  "-nan",   "+nan",   "na",      "n/a",    "#n/a",     "#n/a n/a", "#na",
        "null", "none",   "<na>",   "1.#ind",  "-1.#ind", "1.#qnan", "-1.#qnan"};
    if (n == 0)
        return 1;
    if (n > 8)
        return 0;
    for (size_t i = 0; i < sizeof tokens / sizeof tokens[0]; i++)
        if (strlen(tokens[i]) == n && strncasecmp(s, tokens[i], n) == 0)
            return 1;
    return 0;
}

/* Length of the UTF-8 sequence starting at s[0] (at most n bytes available),
 * or 0 when it is not a valid one (overlong forms, surrogates and code points
 * above U+10FFFF are invalid, RFC 3629). */
static size_t utf8_sequence(const unsigned char *s, size_t n)
{
    unsigned c = s[0];
    size_t len;
    unsigned lo = 0x80, hi = 0xBF; /* allowed range of the second byte */
    if (c < 0x80)
        return c == 0 ? 0 : 1;
    if (c >= 0xC2 && c <= 0xDF)
        len = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        if (c == 0xE0)
            lo = 0xA0;
        if (c == 0xED)
            hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        if (c == 0xF0)
            lo = 0x90;
        if (c == 0xF4)
            hi = 0x8F;
    } else
        return 0;
    if (n < len || s[1] < lo || s[1] > hi)
        return 0;
    for (size_t i = 2; i < len; i++)
        if (s[i] < 0x80 || s[i] > 0xBF)
            return 0;
    return len;
}

int ingest_csv_utf8_invalid(const char *s, size_t n, size_t *bad_off)
{
    const unsigned char *u = (const unsigned char *)s;
    size_t i = 0;
    while (i < n) {
        if (u[i] >= 0x20 && u[i] < 0x80) {
            i++;
            continue;
        }
        size_t len = utf8_sequence(u + i, n - i);
        if (len == 0) {
            if (bad_off != NULL)
                *bad_off = i;
            return 1;
        }
        i += len;
    }
    return 0;
}
