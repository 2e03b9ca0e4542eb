/* Tests of the error-buffer helpers. */
#include <stdlib.h>
#include <string.h>

#include "common/common.h"
#include "tests/support/test_support.h"

static void errf_fills_and_returns_status(void **state)
{
    (void)state;
    char err[64];
    shimmy_status st = shimmy_errf(err, sizeof err, SHIMMY_ERR_FORMAT, "%s:%d: bad", "f.csv", 12);
    assert_int_equal(st, SHIMMY_ERR_FORMAT);
    assert_string_equal(err, "f.csv:12: bad");
}

static void errf_truncates_without_overflow(void **state)
{
    (void)state;
    char err[8];
    memset(err, 'x', sizeof err);
    shimmy_errf(err, sizeof err, SHIMMY_ERR_IO, "%s", "a very long message");
    assert_int_equal(err[7], '\0');
    assert_string_equal(err, "a very ");
    assert_int_equal(shimmy_errf(NULL, 0, SHIMMY_ERR_IO, "x"), SHIMMY_ERR_IO);
}

static void prefix_adds_context(void **state)
{
    (void)state;
    char err[64] = "column 3: 'x' is not a number";
    shimmy_err_prefix(err, sizeof err, "%s:%d", "a.csv", 4);
    assert_string_equal(err, "a.csv:4: column 3: 'x' is not a number");
}

static void every_status_has_a_name(void **state)
{
    (void)state;
    for (int s = SHIMMY_OK; s <= SHIMMY_ERR_NOMEM; s++)
        assert_string_not_equal(shimmy_status_str((shimmy_status)s), "unknown status");
}

static void format_double_is_shortest_round_trip(void **state)
{
    (void)state;
    char b[32];
    assert_string_equal(shimmy_format_double(b, sizeof b, 0.52), "0.52");
    assert_string_equal(shimmy_format_double(b, sizeof b, -0.38), "-0.38");
    assert_string_equal(shimmy_format_double(b, sizeof b, 0.1 + 0.2), "0.30000000000000004");
    /* every value reads back exactly */
    double x = 1.0;
    for (int i = 0; i < 2000; i++) {
        x = x * 1.6180339887498949 + 1e-7 * i;
        if (x > 1e12)
            x /= 3.3e11;
        shimmy_format_double(b, sizeof b, x);
        assert_true(strtod(b, NULL) == x);
    }
}

int test_common_status(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(errf_fills_and_returns_status),
        cmocka_unit_test(errf_truncates_without_overflow),
        cmocka_unit_test(prefix_adds_context),
        cmocka_unit_test(every_status_has_a_name),
        cmocka_unit_test(format_double_is_shortest_round_trip),
    };
    return cmocka_run_group_tests_name("common/status", tests, NULL, NULL);
}
