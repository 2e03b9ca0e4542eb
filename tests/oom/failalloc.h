/* failalloc.h - fault injection for the allocations of shimmy's code
 * (tests/oom/failalloc.c). */
#ifndef SHIMMY_FAILALLOC_H
#define SHIMMY_FAILALLOC_H

/* The allocation after n more succeed fails (n = 0: the next one); -1:
 * none fails. Resets the count. */
void failalloc_after(long n);
/* 1 when the armed failure has happened. */
int failalloc_fired(void);
/* Allocations since failalloc_after. */
long failalloc_count(void);

#endif
