/* Test groups of common/ (each returns the number of failed tests). */
#ifndef SHIMMY_TESTS_COMMON_H
#define SHIMMY_TESTS_COMMON_H
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

int test_common_status(void);
int test_common_atomic_file(void);
#endif
