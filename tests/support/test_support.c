/* test_support.c - helpers shared by the cmocka test programs. */
#include "tests/support/test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/common.h"

int test_support_close(double got, double want, double rel, double floor_abs,
                       const char *file, int line)
{
    double scale = fabs(want) > floor_abs ? fabs(want) : floor_abs;
    if (fabs(got - want) <= rel * scale)
        return 1;
    fprintf(stderr, "%s:%d: got %.17g, want %.17g (rel tol %g, floor %g)\n", file, line,
            got, want, rel, floor_abs);
    return 0;
}

char *test_support_tmpdir(void)
{
    char *dir = shimmy_strdup("/tmp/shimmy-test-XXXXXX");
    if (dir != NULL && mkdtemp(dir) == NULL) {
        free(dir);
        return NULL;
    }
    return dir;
}

void test_support_rmtree(char *dir)
{
    if (dir == NULL)
        return;
    size_t n = strlen(dir) + 16;
    char *cmd = malloc(n);
    if (cmd != NULL && strncmp(dir, "/tmp/shimmy-test-", 17) == 0) {
        snprintf(cmd, n, "rm -rf '%s'", dir);
        if (system(cmd) != 0)
            fprintf(stderr, "could not remove %s\n", dir);
    }
    free(cmd);
    free(dir);
}
