/* failalloc.h - fault injection for the allocations of shimmy's code
 * (tests/oom/failalloc.c). */
#ifndef SHIMMY_FAILALLOC_H
#define SHIMMY_FAILALLOC_H

#include <stddef.h>
#include <stdint.h>

/* The allocation after n more succeed fails (n = 0: the next one); -1:
 * none fails. Resets the count. */
void failalloc_after(long n);
/* 1 when the armed failure has happened. */
int failalloc_fired(void);
/* Allocations since failalloc_after. */
long failalloc_count(void);
/* 1: print the call stack of the failing allocation (under ASan). */
void failalloc_trace(int on);
/* depth > 0: record the hash of the innermost `depth` frames (at most 24)
 * of every allocation's call stack (slow: for the counting run of a walk);
 * 0: stop. The record of allocation k stays until overwritten. */
void failalloc_record(int depth);
/* The call-stack hash of allocation k of the last recorded run (0: none). */
uint64_t failalloc_site(long k);

/* jansson's allocator (json_set_alloc_funcs(failalloc_json_malloc, free)):
 * with failalloc_json(1) its allocations count and fail as shimmy's own do
 * (the JSON builders of the summaries are walked); with 0 they pass by. */
void failalloc_json(int on);
void *failalloc_json_malloc(size_t n);

#endif
