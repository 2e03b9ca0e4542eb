/* golden.c - see golden.h. */
#include "tests/dsp/golden.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/support/test_support.h"

typedef struct garray {
    char name[64];
    size_t rows, cols;
    double *v;
} garray;

struct golden {
    garray *a;
    size_t n;
};

void golden_free(golden *g)
{
    if (g == NULL)
        return;
    for (size_t i = 0; i < g->n; i++)
        free(g->a[i].v);
    free(g->a);
    free(g);
}

golden *golden_load(const char *file)
{
    char path[512];
    snprintf(path, sizeof path, "tests/golden/dsp/%s", file);
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        fprintf(stderr, "golden: cannot open %s (run the tests from the repository root)\n",
                path);
        return NULL;
    }
    golden *g = calloc(1, sizeof *g);
    char line[256];
    int ok = g != NULL && fgets(line, sizeof line, fp) != NULL &&
             strcmp(line, "SHIMMY-GOLDEN 1\n") == 0;
    while (ok && fgets(line, sizeof line, fp) != NULL) {
        if (line[0] == '#')
            continue;
        garray ga;
        memset(&ga, 0, sizeof ga);
        if (sscanf(line, "@ %63s %zu %zu", ga.name, &ga.rows, &ga.cols) != 3) {
            ok = 0;
            break;
        }
        size_t cnt = ga.rows * ga.cols;
        ga.v = malloc((cnt > 0 ? cnt : 1) * sizeof *ga.v);
        garray *na = realloc(g->a, (g->n + 1) * sizeof *na);
        if (ga.v == NULL || na == NULL || fread(ga.v, sizeof(double), cnt, fp) != cnt) {
            free(ga.v);
            if (na != NULL)
                g->a = na;
            ok = 0;
            break;
        }
        g->a = na;
        g->a[g->n++] = ga;
    }
    fclose(fp);
    if (!ok) {
        fprintf(stderr, "golden: %s is malformed\n", path);
        golden_free(g);
        return NULL;
    }
    return g;
}

const double *golden_get(const golden *g, const char *name, size_t *rows, size_t *cols)
{
    for (size_t i = 0; g != NULL && i < g->n; i++)
        if (strcmp(g->a[i].name, name) == 0) {
            if (rows != NULL)
                *rows = g->a[i].rows;
            if (cols != NULL)
                *cols = g->a[i].cols;
            return g->a[i].v;
        }
    fprintf(stderr, "golden: no array '%s'\n", name);
    return NULL;
}

const double *golden_getf(const golden *g, size_t *rows, size_t *cols, const char *fmt, ...)
{
    char name[64];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(name, sizeof name, fmt, ap);
    va_end(ap);
    return golden_get(g, name, rows, cols);
}

double golden_peak(const double *a, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        if (fabs(a[i]) > m)
            m = fabs(a[i]);
    return m;
}

int golden_compare(const char *what, const double *got, const double *want, size_t n,
                   double rel, double floor_abs)
{
    double worst = 0;
    size_t iw = 0, bad = 0;
    for (size_t i = 0; i < n; i++) {
        double scale = fabs(want[i]) > floor_abs ? fabs(want[i]) : floor_abs;
        double e = fabs(got[i] - want[i]) / scale;
        if (!(e <= rel))
            bad++;
        if (!(e <= worst)) {
            worst = e;
            iw = i;
        }
    }
    print_message("%s: max relative error %.2e (tolerance %.0e, %zu values)\n", what, worst,
                  rel, n);
    if (bad > 0)
        fprintf(stderr, "%s: %zu of %zu values exceed %g; worst [%zu] got %.17g want %.17g\n",
                what, bad, n, rel, iw, got[iw], want[iw]);
    return bad == 0;
}

double golden_worst(const double *got, const double *want, size_t n, double floor_abs)
{
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double scale = fabs(want[i]) > floor_abs ? fabs(want[i]) : floor_abs;
        double e = fabs(got[i] - want[i]) / scale;
        if (!(e <= worst))
            worst = isnan(e) ? INFINITY : e;
    }
    return worst;
}
