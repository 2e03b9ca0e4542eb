/* failalloc.c - the k-th allocation of shimmy's own code fails (EXAMPLES.md
 * section 5): linked only into build-asan/tests/check_oom with
 * -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc, so the library is the one
 * every other program uses. Allocations inside other libraries (libc's own,
 * matio, jansson, FFTW, PLplot) are not counted: they are not shimmy's
 * branches; except jansson's in the paths that tests/oom/check_oom.c routes
 * through failalloc_json_malloc (json_set_alloc_funcs), since shimmy builds
 * its summaries with it.
 *
 * Sites: while recording (failalloc_record), every allocation's call stack
 * (the return addresses above the wrapper, at most `depth` of them, up to
 * FA_DEPTH) is hashed, so that a walk can fail each distinct site (with the
 * whole stack, the same malloc line reached through a different caller is
 * another site) at least once. */
#include <errno.h>
#include <execinfo.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "tests/oom/failalloc.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/common_interface_defs.h>
#endif

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);

#define FA_DEPTH 24 /* frames hashed per site */

/* Worker threads (dsp/pool.c, the CSV parser) allocate too: the counters are
 * atomic, so a count is exact although the order across threads is not. */
static long countdown = -1; /* -1: never fail */
static long counted;
static int fired;
static int trace;
static int recording; /* frames hashed per site; 0: not recording */
static uint64_t *sites;     /* [counted] while recording (realloc'd with __real_) */
static size_t sites_cap;

void failalloc_after(long n)
{
    __atomic_store_n(&countdown, n, __ATOMIC_SEQ_CST);
    __atomic_store_n(&fired, 0, __ATOMIC_SEQ_CST);
    __atomic_store_n(&counted, 0, __ATOMIC_SEQ_CST);
}

int failalloc_fired(void)
{
    return __atomic_load_n(&fired, __ATOMIC_SEQ_CST);
}

long failalloc_count(void)
{
    return __atomic_load_n(&counted, __ATOMIC_SEQ_CST);
}

void failalloc_trace(int on)
{
    trace = on;
}

void failalloc_record(int depth)
{
    recording = depth < 0 ? 0 : depth > FA_DEPTH ? FA_DEPTH : depth;
}

uint64_t failalloc_site(long k)
{
    return k >= 0 && (size_t)k < sites_cap && sites != NULL ? sites[k] : 0;
}

/* FNV-1a over the return addresses of the stack (skipping this file's
 * frames: fail_now and the wrapper). */
static uint64_t stack_hash(void)
{
    void *pc[FA_DEPTH + 2];
    int n = backtrace(pc, recording + 2);
    uint64_t h = 1469598103934665603ull;
    for (int i = 2; i < n; i++) {
        uintptr_t a = (uintptr_t)pc[i];
        for (size_t b = 0; b < sizeof a; b++) {
            h ^= (a >> (8 * b)) & 0xffu;
            h *= 1099511628211ull;
        }
    }
    return h;
}

static void record(long k)
{
    if ((size_t)k >= sites_cap) {
        size_t cap = sites_cap ? 2 * sites_cap : 4096;
        while (cap <= (size_t)k)
            cap *= 2;
        uint64_t *s = __real_realloc(sites, cap * sizeof *s);
        if (s == NULL)
            return;
        for (size_t i = sites_cap; i < cap; i++)
            s[i] = 0;
        sites = s;
        sites_cap = cap;
    }
    sites[k] = stack_hash();
}

/* 1 when this allocation is to fail (break here to see the failing call). */
static int fail_now(void)
{
    long k = __atomic_fetch_add(&counted, 1, __ATOMIC_SEQ_CST);
    if (recording)
        record(k);
    long c = __atomic_load_n(&countdown, __ATOMIC_SEQ_CST);
    if (c < 0)
        return 0;
    if (c == 0) {
        long want = 0;
        if (!__atomic_compare_exchange_n(&countdown, &want, -1, 0, __ATOMIC_SEQ_CST,
                                         __ATOMIC_SEQ_CST))
            return 0;
        __atomic_store_n(&fired, 1, __ATOMIC_SEQ_CST);
#if defined(__SANITIZE_ADDRESS__)
        if (trace)
            __sanitizer_print_stack_trace();
#endif
        return 1;
    }
    __atomic_fetch_sub(&countdown, 1, __ATOMIC_SEQ_CST);
    return 0;
}

static int json_counted; /* failalloc_json: jansson's allocations counted */

void failalloc_json(int on)
{
    json_counted = on;
}

void *failalloc_json_malloc(size_t n)
{
    return json_counted ? __wrap_malloc(n) : __real_malloc(n);
}

void *__wrap_malloc(size_t n)
{
    if (fail_now()) {
        errno = ENOMEM; /* as the C library's allocator */
        return NULL;
    }
    return __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t size)
{
    if (fail_now()) {
        errno = ENOMEM; /* as the C library's allocator */
        return NULL;
    }
    return __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t n)
{
    if (fail_now()) {
        errno = ENOMEM; /* as the C library's allocator */
        return NULL;
    }
    return __real_realloc(p, n);
}
