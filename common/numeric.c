/* numeric.c - the shared selection and median (common/numeric.h), and the
 * allocation of large arrays on huge pages (common.h). */
#include "common/numeric.h"

#include <stdlib.h>
#include <sys/mman.h>

#include "common/common.h"

void *shimmy_alloc_large(size_t bytes)
{
    if (bytes == 0)
        bytes = 1;
#if defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    if (bytes >= huge) {
        void *p = NULL;
        bytes = (bytes + huge - 1) / huge * huge;
        if (posix_memalign(&p, huge, bytes) != 0)
            return NULL;
        (void)madvise(p, bytes, MADV_HUGEPAGE); /* advice only: failure is harmless */
        return p;
    }
#endif
    return malloc(bytes);
}

/* The k-th smallest of v[0..n) (0-based, k < n), partially reordering v:
 * Hoare's selection with a median-of-three pivot, O(n) on average (a full
 * sort of every channel for its median was the motion stage's largest
 * cost). */
double shimmy_select_kth(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        double a = v[lo], b = v[mid], c = v[hi];
        double piv = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
        size_t i = lo, j = hi;
        for (;;) {
            while (v[i] < piv)
                i++;
            while (v[j] > piv)
                j--;
            if (i >= j)
                break;
            double t = v[i];
            v[i] = v[j];
            v[j] = t;
            i++;
            j--;
        }
        /* v[lo..j] <= piv <= v[j+1..hi] */
        if (k <= j)
            hi = j;
        else
            lo = j + 1;
    }
    return v[k];
}

double shimmy_median(double *x, size_t n)
{
    if (n == 0)
        return NAN;
    double upper = shimmy_select_kth(x, n, n / 2);
    if (n % 2)
        return upper;
    /* the lower middle is the largest of the part below n / 2 */
    double lower = x[0];
    for (size_t i = 1; i < n / 2; i++)
        lower = x[i] > lower ? x[i] : lower;
    return 0.5 * (lower + upper);
}
