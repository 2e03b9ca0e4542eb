/*
 * ident_char_reason_name (nothing else in the program calls it): each
 * reason bit's name is what ident_char_reason_text writes for that bit
 * alone, the names are distinct, and a bit beyond the table has none.
 */
#include <string.h>

#include "identify/identify.h"
#include "tests/support/test_support.h"

static void reason_names_match_the_text(void **state)
{
    (void)state;
    for (unsigned i = 0; i < IDENT_CHAR_N_REASONS; i++) {
        const char *n = ident_char_reason_name(i);
        assert_non_null(n);
        char text[128];
        ident_char_reason_text(1u << i, text, sizeof text);
        assert_string_equal(text, n);
        for (unsigned j = 0; j < i; j++)
            assert_string_not_equal(n, ident_char_reason_name(j));
    }
    assert_null(ident_char_reason_name(IDENT_CHAR_N_REASONS));
    char text[256];
    ident_char_reason_text((1u << 0) | (1u << 3), text, sizeof text);
    char want[128];
    snprintf(want, sizeof want, "%s+%s", ident_char_reason_name(0), ident_char_reason_name(3));
    assert_string_equal(text, want);
}

int test_identify_reason_names(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reason_names_match_the_text),
    };
    return cmocka_run_group_tests_name("identify_reason_names", tests, NULL, NULL);
}
