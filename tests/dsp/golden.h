/*
 * golden.h - reading the SciPy golden vectors of tests/golden/dsp/ (written
 * by tests/golden/make_golden.py; format described there) and comparing
 * arrays with a stated tolerance. Helpers for the dsp test program only.
 */
#ifndef SHIMMY_TESTS_DSP_GOLDEN_H
#define SHIMMY_TESTS_DSP_GOLDEN_H

#include <stddef.h>

typedef struct golden golden;

/* Loads tests/golden/dsp/<file> (tests run from the repository root);
 * NULL with a message on stderr when it cannot be read. */
golden *golden_load(const char *file);
/* The array `name` (row-major), its shape in rows/cols (either may be
 * NULL); NULL with a message on stderr when absent. Owned by g. */
const double *golden_get(const golden *g, const char *name, size_t *rows, size_t *cols);
/* Like golden_get but prints-free and formatted: golden_getf(g, &r, &c, "sos%d", i). */
const double *golden_getf(const golden *g, size_t *rows, size_t *cols, const char *fmt, ...);
void golden_free(golden *g);

/* max |a[i]| */
double golden_peak(const double *a, size_t n);

/*
 * Checks |got[i] - want[i]| <= rel * max(|want[i]|, floor_abs) for all i and
 * prints (cmocka print_message) the largest error found as a multiple of
 * that scale, so the test log shows the measured agreement. Returns 1 when
 * every element passes.
 */
/* The largest |got - want| / max(|want|, floor_abs); a NaN counts as
 * infinite. */
double golden_worst(const double *got, const double *want, size_t n, double floor_abs);

int golden_compare(const char *what, const double *got, const double *want, size_t n,
                   double rel, double floor_abs);

#endif
