/* progress.c - progress lines on stderr, only when stderr is a terminal. */
#include "common/common.h"

#include <string.h>
#include <unistd.h>

static const char *only; /* shimmy_progress_only */

void shimmy_progress_only(const char *prefix)
{
    only = prefix;
}

static int shown(const char *what)
{
    return only == NULL || strncmp(what, only, strlen(only)) == 0;
}

static int stderr_is_terminal(void)
{
    return isatty(STDERR_FILENO);
}

void shimmy_progress(const char *what, double fraction)
{
    if (!stderr_is_terminal() || !shown(what))
        return;
    if (fraction < 0.0)
        fraction = 0.0;
    if (fraction > 1.0)
        fraction = 1.0;
    fprintf(stderr, "\r%s: %3.0f %%", what, 100.0 * fraction);
    fflush(stderr);
}

void shimmy_progress_done(const char *what)
{
    if (!stderr_is_terminal() || !shown(what))
        return;
    fprintf(stderr, "\r%s: done \n", what);
    fflush(stderr);
}
