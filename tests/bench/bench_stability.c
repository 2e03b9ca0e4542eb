/*
 * bench_stability.c - times the gear-model stability analysis for
 * tests/bench/bench_stability.sh:
 *
 *   bench_stability MODEL.ini MATRICES.f64 EIGS.f64 [RUNS]
 *
 * 1. a sweep of 1000 speeds (V* = 10..300) with MAC mode tracking
 *    (model_gear_sweep_run), median of RUNS runs;
 * 2. a 101 x 101 stability map over mechanical trail (-0.5..1) and yaw
 *    stiffness (0..40) at V* = 200 (model_gear_map, largest real part), once;
 * 3. for the side-by-side reference: the 1000 system matrices A (n x n,
 *    row-major, little-endian doubles) to MATRICES.f64 and their eigenvalues
 *    (re, im pairs sorted by im then re) to EIGS.f64.
 * Prints "sweep_s <median> map_s <seconds> n <states>".
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "model/gear.h"

#define NV 1000
#define NM 101

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int cmp_eig(const void *a, const void *b)
{
    const double *x = a, *y = b;
    if (x[1] != y[1])
        return x[1] < y[1] ? -1 : 1;
    return (x[0] > y[0]) - (x[0] < y[0]);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: bench_stability MODEL.ini MATRICES.f64 EIGS.f64 [RUNS]\n");
        return 2;
    }
    int runs = argc > 4 ? (int)strtol(argv[4], NULL, 10) : 5;
    if (runs < 1)
        runs = 1;
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    if (model_gear_read(argv[1], NULL, 0, &g, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    const double vref = model_gear_speed_ref(&g);
    static double v[NV];
    for (int i = 0; i < NV; i++)
        v[i] = (10 + 290.0 * i / (NV - 1)) * vref;
    double *times = malloc((size_t)runs * sizeof *times);
    model_gear_sweep s;
    model_gear_sweep_init(&s);
    for (int r = 0; r < runs; r++) {
        double t0 = now_s();
        if (model_gear_sweep_run(&g, v, NV, &s, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        times[r] = now_s() - t0;
    }
    qsort(times, (size_t)runs, sizeof *times, cmp_double);
    double sweep_s = times[runs / 2];
    model_gear_sweep_release(&s);
    /* map */
    static double p1[NM], p2[NM], s1[NM], s2[NM], z[NM * NM];
    for (int i = 0; i < NM; i++) {
        p1[i] = -0.5 + 1.5 * i / (NM - 1);
        p2[i] = 40.0 * i / (NM - 1);
        model_gear_param_to_si(&g, "structure.mechanical_trail", p1[i], &s1[i]);
        model_gear_param_to_si(&g, "structure.yaw_stiffness", p2[i], &s2[i]);
    }
    double t0 = now_s();
    if (model_gear_map(&g, 200 * vref, "structure.mechanical_trail", s1, NM,
                       "structure.yaw_stiffness", s2, NM, z, NULL, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    double map_s = now_s() - t0;
    /* matrices and eigenvalues for the reference */
    FILE *fa = fopen(argv[2], "wb"), *fe = fopen(argv[3], "wb");
    if (!fa || !fe) {
        fprintf(stderr, "cannot write the matrices\n");
        return 1;
    }
    size_t n = 0;
    for (int i = 0; i < NV; i++) {
        model_gear_ss p;
        model_gear_ss_init(&p);
        if (model_gear_ss_build(&g, v[i], 0, &p, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        n = p.n;
        double re[MODEL_GEAR_MAX_N], im[MODEL_GEAR_MAX_N], pr[2 * MODEL_GEAR_MAX_N];
        model_eig(p.A, p.n, re, im, NULL, err, sizeof err);
        for (size_t k = 0; k < n; k++) {
            pr[2 * k] = re[k];
            pr[2 * k + 1] = im[k];
        }
        qsort(pr, n, 2 * sizeof *pr, cmp_eig);
        fwrite(p.A, sizeof *p.A, n * n, fa);
        fwrite(pr, sizeof *pr, 2 * n, fe);
        model_gear_ss_release(&p);
    }
    fclose(fa);
    fclose(fe);
    printf("sweep_s %.6f map_s %.6f n %zu\n", sweep_s, map_s, n);
    free(times);
    model_gear_release(&g);
    return 0;
}
