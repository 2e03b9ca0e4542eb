/* Tests of the CSV reader's number conversion (csv_number.c): the oracle is
 * strtod in the C locale, compared bit for bit (sign of zero included), on
 * edge cases and on seeded random strings of many shapes. Also the
 * missing-value tokens and the UTF-8 check. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/csv_internal.h"
#include "tests/support/test_support.h"

static uint64_t rng = 0x2545F4914F6CDD1Du;

static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static unsigned below(unsigned n)
{
    return (unsigned)(next_u64() % n);
}

/* Fails with the text when the conversion differs from strtod in any bit. */
static void check_same_as_strtod(const char *text)
{
    double got = 0.0;
    int r = ingest_csv_parse_number(text, strlen(text), 0, &got);
    char *end;
    double want = strtod(text, &end);
    if (r != 1 || *end != '\0' || memcmp(&got, &want, sizeof got) != 0) {
        print_error("'%s': got %d %.17g, strtod %.17g\n", text, r, got, want);
        fail();
    }
}

static void check_not_number(const char *text, int decimal_comma)
{
    double v = 12345.0;
    if (ingest_csv_parse_number(text, strlen(text), decimal_comma, &v) != 0) {
        print_error("'%s' taken as the number %.17g\n", text, v);
        fail();
    }
}

static void edge_cases_match_strtod(void **state)
{
    (void)state;
    static const char *const cases[] = {
        "0", "-0", "+0", "0.0", "-0.0", "00000", "-000.000", "1", "-1", "+1", ".5", "-.5",
        "5.", "1e10", "1E-10", "1e+10", "1e0", "1e-0", "0e999", "-0e-999",
        "1e22", "1e23", "1e-22", "1e-23", "123456789e22", "123456789e-22",
        "9007199254740991", "9007199254740992", "9007199254740993", "9007199254740993.0",
        "9007199254740993e-5", "9007199254740992e22", "9007199254740992e-22",
        "18446744073709551615", "18446744073709551616", "9999999999999999999",
        "10000000000000000000", "1771692777698352608", "1771693918912085487",
        "123456789012345678901234567890", "0.1", "0.2", "0.3", "0.30000000000000004",
        "1.7976931348623157e308", "1.7976931348623158e308", "1.7976931348623159e308",
        "1e308", "1e309", "-1e400", "2.2250738585072011e-308", "2.2250738585072014e-308",
        "4.9406564584124654e-324", "2.4703282292062327e-324", "2.4703282292062328e-324",
        "1e-320", "1e-400", "0.000000000000000000000000000001",
        "00000000000000000000000000001", "1.00000000000000000000000000001",
        "1.000000000000000000", "123.456000000000000000", "0.00048828125",
        "976.5625", "-0.00528493308", "1.20000005e-05", "619709293.200",
        "3.14159265358979323846264338327950288", "2.718281828459045",
        "0.1e1", "100e-2", "1e0000000000000000000000000000000001",
        "1e-99999999999999999999", "inf", "-inf", "+inf", "INF", "Infinity", "-INFINITY",
        "infinity"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        check_same_as_strtod(cases[i]);
}

static void non_numbers_are_refused(void **state)
{
    (void)state;
    static const char *const cases[] = {
        "", "+", "-", ".", "-.", "e5", "E", "1e", "1e+", "1e-", "1.2.3", "1,5", "0x10",
        "0x1p3", " 1", "1 ", "nan", "NaN", "1d5", "--1", "+-1", "1e5.5", "abc", "1a",
        "in", "infinit", "infx", "1_000", "\xc2\xbd"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        check_not_number(cases[i], 0);
    check_not_number("1.234,5", 1);
    check_not_number("1,2,3", 1);
    double v;
    assert_int_equal(ingest_csv_parse_number("1\0" "2", 3, 0, &v), 0); /* NUL inside */
    /* The length is respected: "12" of "123" */
    assert_int_equal(ingest_csv_parse_number("123", 2, 0, &v), 1);
    assert_true(v == 12.0);
}

static void decimal_comma_is_strtod_with_a_point(void **state)
{
    (void)state;
    static const char *const cases[] = {"1,5", "-0,001", "1,5e3", "12345,678901234567890",
                                        "0,1", ",5", "7,", "9007199254740993,0"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char point[64];
        snprintf(point, sizeof point, "%s", cases[i]);
        *strchr(point, ',') = '.';
        double got, want = strtod(point, NULL);
        assert_int_equal(ingest_csv_parse_number(cases[i], strlen(cases[i]), 1, &got), 1);
        assert_memory_equal(&got, &want, sizeof got);
    }
    double got, want = 2.5;
    assert_int_equal(ingest_csv_parse_number("2.5", 3, 1, &got), 1); /* '.' still works */
    assert_memory_equal(&got, &want, sizeof got);
}

/* Random doubles (every bit pattern that is finite) printed the ways data
 * loggers and numeric libraries print them. */
static void random_printed_doubles_match_strtod(void **state)
{
    (void)state;
    static const char *const formats[] = {"%.17g", "%.15g", "%.9g", "%.6g", "%.3g",
                                          "%.20e", "%.12f", "%.1f", "%g"};
    char text[512];
    for (int i = 0; i < 40000; i++) {
        double d;
        uint64_t bits = next_u64();
        memcpy(&d, &bits, sizeof d);
        if (!isfinite(d))
            continue;
        if (i % 2 == 0) /* also plain magnitudes, as in recordings */
            d = ((double)(bits >> 11) / 9007199254740992.0 - 0.5) * pow(10.0, below(12) - 6.0);
        for (size_t f = 0; f < sizeof formats / sizeof formats[0]; f++) {
            snprintf(text, sizeof text, formats[f], d);
            check_same_as_strtod(text);
        }
    }
}

/* Millions of numbers as recordings hold them: a million random values
 * each printed with %.9g (the bench files), %.17g (round-trip exports) and
 * %.6f (fixed decimals), from sensor-like magnitudes (normal-ish values
 * times 10^-6 .. 10^6) and from random bit patterns; 3 million strings,
 * each bit-identical to strtod. */
static void millions_of_logger_numbers_match_strtod(void **state)
{
    (void)state;
    static const char *const formats[] = {"%.9g", "%.17g", "%.6f"};
    char text[512];
    size_t checked = 0;
    for (int i = 0; i < 1000000; i++) {
        uint64_t bits = next_u64();
        double d;
        if (i % 4 == 3) {
            memcpy(&d, &bits, sizeof d);
            if (!isfinite(d) || fabs(d) > 1e300)
                d = (double)(int64_t)bits * 1e-12;
        } else {
            /* sum of uniforms: roughly normal, then a decade from 1e-6 to 1e6 */
            double u = 0.0;
            for (int k = 0; k < 4; k++)
                u += (double)(next_u64() >> 11) / 9007199254740992.0;
            d = (u - 2.0) * pow(10.0, (double)below(13) - 6.0);
        }
        for (size_t f = 0; f < sizeof formats / sizeof formats[0]; f++) {
            snprintf(text, sizeof text, formats[f], d);
            check_same_as_strtod(text);
            checked++;
        }
    }
    assert_int_equal(checked, 3000000);
}

/* The extended-precision path's hard cases (csv_number.c): decimals within
 * 10^-19 of the midpoint between two neighbouring doubles, printed with
 * 17-20 significant digits (just below, at and above the midpoint as far as
 * the digits go), where rounding twice would differ from rounding once; and
 * the neighbours themselves. 600 000 strings, each bit-identical to strtod. */
static void near_midpoints_match_strtod(void **state)
{
    (void)state;
    static const char *const formats[] = {"%.16e", "%.17e", "%.18e", "%.19e"};
    char text[128];
    for (int i = 0; i < 100000; i++) {
        double u = (double)(next_u64() >> 11) / 9007199254740992.0;
        double d = (u + 0.5) * pow(10.0, (double)below(40) - 20.0);
        double up = nextafter(d, INFINITY);
        long double mid = ((long double)d + (long double)up) / 2.0L;
        snprintf(text, sizeof text, "%.18Le", mid);
        check_same_as_strtod(text);
        snprintf(text, sizeof text, "%.19Le", mid);
        check_same_as_strtod(text);
        for (size_t f = 0; f < sizeof formats / sizeof formats[0]; f++) {
            snprintf(text, sizeof text, formats[f], i % 2 ? d : up);
            check_same_as_strtod(text);
        }
    }
}

/* Random digit strings: 1-25 digits, a point anywhere or none, leading zeros,
 * trailing zeros, exponents from -350 to 350: crosses every boundary of the
 * fast path (19 digits, 2^53, |e| = 22) and the subnormal and overflow
 * ranges. */
static void random_digit_strings_match_strtod(void **state)
{
    (void)state;
    char text[128];
    for (int i = 0; i < 200000; i++) {
        size_t n = 0;
        if (below(3) == 0)
            text[n++] = below(2) ? '-' : '+';
        unsigned zeros = below(4) == 0 ? below(6) : 0;
        for (unsigned z = 0; z < zeros; z++)
            text[n++] = '0';
        unsigned digits = 1 + below(25), point = below(digits + 2);
        for (unsigned k = 0; k < digits; k++) {
            if (k == point)
                text[n++] = '.';
            text[n++] = (char)('0' + (below(5) == 0 ? 0 : below(10)));
        }
        if (below(2) == 0) {
            int e = (int)below(701) - 350;
            if (below(8) == 0)
                e = (int)below(45) - 22;
            n += (size_t)snprintf(text + n, sizeof text - n, "%c%d", below(2) ? 'e' : 'E', e);
        }
        text[n] = '\0';
        check_same_as_strtod(text);
    }
}

static void nan_tokens(void **state)
{
    (void)state;
    static const char *const yes[] = {"",     "NaN",   "nan",    "NAN",   "-nan", "-NaN",
                                      "+nan", "NA",    "na",     "N/A",   "n/a",  "#N/A",
                                      "#NA",  "NULL",  "null",   "None",  "NONE", "<NA>",
                                      "1.#IND", "-1.#IND", "1.#QNAN", "-1.#QNAN", "#N/A N/A"};
    static const char *const no[] = {"n",  "nanx", "NaN ", " NA", "N-A", "NULLS", ".",
                                     "0",  "-",    "nil",  "NA/", "#N", "not a number"};
    for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++)
        assert_true(ingest_csv_is_nan_token(yes[i], strlen(yes[i])));
    for (size_t i = 0; i < sizeof no / sizeof no[0]; i++)
        if (ingest_csv_is_nan_token(no[i], strlen(no[i]))) {
            print_error("'%s' taken as a missing value\n", no[i]);
            fail();
        }
}

static void utf8_check(void **state)
{
    (void)state;
    size_t bad = 99;
    static const char *const good[] = {"", "abc", "\xca\xa4", "\xe2\x82\xac", "\xf0\x9f\x9b\xac",
                                       "37\xef\xbf\xbd" "36'", "\xc2\xb5s", "\xed\x9f\xbf",
                                       "\xf4\x8f\xbf\xbf"};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++)
        assert_int_equal(ingest_csv_utf8_invalid(good[i], strlen(good[i]), &bad), 0);
    struct {
        const char *s;
        size_t n, off;
    } bads[] = {
        {"ab\xa9", 3, 2},            /* Latin-1 copyright sign */
        {"\xc0\x80", 2, 0},          /* overlong NUL */
        {"\xe0\x80\xaf", 3, 0},      /* overlong '/' */
        {"x\xed\xa0\x80", 4, 1},     /* UTF-16 surrogate */
        {"\xf4\x90\x80\x80", 4, 0},  /* above U+10FFFF */
        {"\xe2\x82", 2, 0},          /* truncated */
        {"ok\xff", 3, 2},
        {"a\0b", 3, 1},              /* NUL */
    };
    for (size_t i = 0; i < sizeof bads / sizeof bads[0]; i++) {
        assert_int_equal(ingest_csv_utf8_invalid(bads[i].s, bads[i].n, &bad), 1);
        assert_int_equal(bad, bads[i].off);
    }
}

int test_ingest_csv_number(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(edge_cases_match_strtod),
        cmocka_unit_test(non_numbers_are_refused),
        cmocka_unit_test(decimal_comma_is_strtod_with_a_point),
        cmocka_unit_test(random_printed_doubles_match_strtod),
        cmocka_unit_test(millions_of_logger_numbers_match_strtod),
        cmocka_unit_test(random_digit_strings_match_strtod),
        cmocka_unit_test(near_midpoints_match_strtod),
        cmocka_unit_test(nan_tokens),
        cmocka_unit_test(utf8_check),
    };
    return cmocka_run_group_tests_name("ingest/csv_number", tests, NULL, NULL);
}
