/*
 * bench_filtfilt.c - times the zero-phase filter on a recording-shaped
 * array for tests/bench/bench_filtfilt.sh, which runs SciPy on the same
 * array side by side.
 *
 *   bench_filtfilt INPUT.f64 OUTPUT.f64 [RUNS]
 *
 * Makes 8 channels x 2e6 samples at 2048 Hz (offset, drift, a slow wander,
 * a 13 Hz oscillation and pseudo-random noise; deterministic), writes them
 * to INPUT.f64 (little-endian doubles, channel-major), runs a 4th-order
 * Butterworth high-pass at 0.5 Hz with dsp_sosfiltfilt RUNS times (create,
 * execute, destroy each time; default 5), writes the result to OUTPUT.f64
 * and prints "c_median_s <seconds> threads <n>".
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "dsp/dsp.h"

#define NCH 8
#define NSAMP 2000000
#define FS 2048.0
#define FC 0.5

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

static int write_file(const char *path, const double *v, size_t n)
{
    FILE *fp = fopen(path, "wb");
    if (fp == NULL || fwrite(v, sizeof *v, n, fp) != n) {
        fprintf(stderr, "bench_filtfilt: cannot write %s\n", path);
        if (fp != NULL)
            fclose(fp);
        return 1;
    }
    return fclose(fp) != 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_filtfilt INPUT.f64 OUTPUT.f64 [RUNS]\n");
        return 2;
    }
    int runs = argc > 3 ? (int)strtol(argv[3], NULL, 10) : 5;
    if (runs < 1 || runs > 100)
        runs = 5;
    const size_t n = NSAMP, total = (size_t)NCH * NSAMP;
    double *x = malloc(total * sizeof *x), *y = malloc(total * sizeof *y);
    if (x == NULL || y == NULL) {
        fprintf(stderr, "bench_filtfilt: out of memory\n");
        return 1;
    }
    uint64_t s = 0x9E3779B97F4A7C15u;
    for (size_t c = 0; c < NCH; c++)
        for (size_t i = 0; i < n; i++) {
            double t = (double)i / FS;
            s = s * 6364136223846793005u + 1442695040888963407u;
            double u = (double)(s >> 11) / 9007199254740992.0 - 0.5;
            x[c * n + i] = 0.2 * (double)c + 1e-3 * t + 0.5 * sin(2 * M_PI * 0.05 * t + (double)c) +
                           sin(2 * M_PI * 13.0 * t) + 0.1 * u;
        }
    if (write_file(argv[1], x, total))
        return 1;
    double sos[6 * DSP_BUTTER_MAX_SECTIONS];
    size_t nsec;
    char err[SHIMMY_ERRLEN];
    if (dsp_butter(4, DSP_HIGHPASS, FC, 0, FS, sos, &nsec, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "bench_filtfilt: %s\n", err);
        return 1;
    }
    double times[100];
    size_t threads = 0;
    for (int r = 0; r < runs; r++) {
        double t0 = now_s();
        dsp_sosfiltfilt *h;
        if (dsp_sosfiltfilt_create(sos, nsec, n, NCH, 0, DSP_PADLEN_DEFAULT, &h, err,
                                   sizeof err) != SHIMMY_OK) {
            fprintf(stderr, "bench_filtfilt: %s\n", err);
            return 1;
        }
        dsp_sosfiltfilt_execute(h, x, y);
        threads = dsp_sosfiltfilt_get_threads(h);
        dsp_sosfiltfilt_destroy(h);
        times[r] = now_s() - t0;
    }
    qsort(times, (size_t)runs, sizeof times[0], cmp_double);
    if (write_file(argv[2], y, total))
        return 1;
    printf("c_median_s %.6f threads %zu runs %d\n", times[runs / 2], threads, runs);
    free(x);
    free(y);
    return 0;
}
