/* Test program for common/. */
#include "tests/common/tests.h"

int main(void)
{
    int failed = 0;
    failed += test_common_status();
    failed += test_common_atomic_file();
    return failed != 0;
}
