/* failalloc.c - the k-th allocation of shimmy's own code fails (EXAMPLES.md
 * section 5): linked only into build-asan/tests/check_oom with
 * -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc, so the library is the one
 * every other program uses. Allocations inside other libraries (libc's own,
 * matio, jansson, FFTW, PLplot) are not counted: they are not shimmy's
 * branches. */
#include <stddef.h>

#include "tests/oom/failalloc.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);

static long countdown = -1; /* -1: never fail */
static long counted;
static int fired;

void failalloc_after(long n)
{
    countdown = n;
    fired = 0;
    counted = 0;
}

int failalloc_fired(void)
{
    return fired;
}

long failalloc_count(void)
{
    return counted;
}

/* 1 when this allocation is to fail (break here to see the failing call). */
static int fail_now(void)
{
    counted++;
    if (countdown == 0) {
        countdown = -1;
        fired = 1;
        return 1;
    }
    if (countdown > 0)
        countdown--;
    return 0;
}

void *__wrap_malloc(size_t n)
{
    return fail_now() ? NULL : __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t size)
{
    return fail_now() ? NULL : __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t n)
{
    return fail_now() ? NULL : __real_realloc(p, n);
}
