/*
 * common/numeric.h - small numerics every part shares: the degree constants
 * and the selection and the median. (Eigenvalues and the pseudo-inverse:
 * common/linalg.h.)
 */
#ifndef SHIMMY_COMMON_NUMERIC_H
#define SHIMMY_COMMON_NUMERIC_H

#include <math.h>
#include <stddef.h>

/* Degrees per radian and radians per degree. */
#define SHIMMY_DEG_PER_RAD (180.0 / M_PI)
#define SHIMMY_RAD_PER_DEG (M_PI / 180.0)

/*
 * The k-th smallest of v[0..n) (0-based, k < n, n > 0). Reorders v so that
 * v[0..k) <= v[k] <= v[k+1..n) (quickselect, expected O(n)); v must hold
 * no NaN.
 */
double shimmy_select_kth(double *v, size_t n, size_t k);

/*
 * The median of x[0..n): the middle value, or the mean of the two middle
 * values for even n; NAN for n == 0. Reorders x (quickselect, expected
 * O(n)); x must hold no NaN (filter first).
 */
double shimmy_median(double *x, size_t n);

#endif /* SHIMMY_COMMON_NUMERIC_H */
