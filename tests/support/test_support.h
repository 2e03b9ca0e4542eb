/*
 * test_support.h - what every cmocka test file includes: cmocka itself (with
 * the headers it needs first) and small helpers shared by the test programs.
 * Test groups are functions `int test_<folder>_<topic>(void)` written at the
 * start of a line; the build generates each program's main from them.
 */
#ifndef SHIMMY_TEST_SUPPORT_H
#define SHIMMY_TEST_SUPPORT_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

/* Asserts |got - want| <= rel * max(|want|, floor_abs). */
#define assert_close(got, want, rel, floor_abs)                                   \
    assert_true(test_support_close((got), (want), (rel), (floor_abs), __FILE__, \
                                   __LINE__))
int test_support_close(double got, double want, double rel, double floor_abs,
                       const char *file, int line);

/* Makes a fresh temporary directory (owned string, removed by
 * test_support_rmtree). */
char *test_support_tmpdir(void);
void test_support_rmtree(char *dir);

#endif
