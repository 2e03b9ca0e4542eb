/*
 * The investigation as one library call (identify/investigation.h):
 * flight228 (bundled recording) gives the section 6.1 verdict with the
 * survey and the landing filled, writes nothing, and its summary carries the
 * landing, the date and the deciding rule; a missing gear file is named
 * first in the message.
 */
#include <dirent.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "identify/investigation.h"
#include "tests/support/test_support.h"

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL)
        return -1;
    int n = 0;
    while (readdir(d) != NULL)
        n++;
    closedir(d);
    return n;
}

static void flight228_in_one_call(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    int before_here = count_entries("."), before_data = count_entries("testdata");
    setenv("SOURCE_DATE_EPOCH", "946684800", 1);
    ident_investigation inv;
    ident_investigation_init(&inv);
    shimmy_status st = ident_investigate("testdata/flight228.csv", "testdata/flight228.gear",
                                         NULL, &inv, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    assert_string_equal(ident_verdict_name(inv.an.result.verdict), "shimmy");
    assert_int_equal(inv.an.result.rule, IDENT_RULE_WORST_EVENT);
    assert_string_equal(inv.date, "2000-01-01 00:00 UTC");
    assert_int_equal(inv.survey.n_channels, inv.rec.n_channels);
    assert_int_equal(inv.survey.n_timebases, inv.rec.n_timebases);
    for (size_t c = 0; c < inv.rec.n_channels; c++)
        assert_true(inv.survey.stats[c].n > 0);
    /* flight228 touches down inside the record and bounces (thesis 6.1) */
    assert_true(isfinite(inv.landing.t_touchdown_s));
    assert_true(inv.landing.n_contacts >= 2);
    /* nothing written, here or beside the inputs */
    assert_int_equal(count_entries("."), before_here);
    assert_int_equal(count_entries("testdata"), before_data);

    json_t *sum = ident_investigation_summary_json(&inv);
    assert_non_null(sum);
    assert_string_equal(json_string_value(json_object_get(sum, "verdict")), "shimmy");
    assert_string_equal(json_string_value(json_object_get(sum, "verdict_rule")),
                        "worst_event");
    assert_string_equal(json_string_value(json_object_get(sum, "analysis_date")),
                        "2000-01-01 00:00 UTC");
    assert_non_null(json_object_get(json_object_get(sum, "landing"), "contacts"));
    json_decref(sum);

    /* released and reused: a second call starts from scratch */
    st = ident_investigate("testdata/flight228.csv", "no/such.gear", NULL, &inv, err,
                           sizeof err);
    assert_int_not_equal(st, SHIMMY_OK);
    assert_true(strncmp(err, "no/such.gear", 12) == 0); /* the file first */
    assert_int_equal(inv.an.result.n_events, 0);
    ident_investigation_release(&inv);
    unsetenv("SOURCE_DATE_EPOCH");
}

int test_identify_investigation(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flight228_in_one_call),
    };
    return cmocka_run_group_tests_name("identify/investigation", tests, NULL, NULL);
}
