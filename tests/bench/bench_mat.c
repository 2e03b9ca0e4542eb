/*
 * bench_mat.c - speed of the MAT reader on an uncompressed v5 file.
 *
 *   bench_mat write FILE ROWS     writes ROWS samples of a time vector and 8
 *                                 channels (doubles) with ingest_write_mat
 *   bench_mat read FILE MIN_MBPS  reads FILE with ingest_read_mat twice; the
 *                                 figure is the first read (a command reads
 *                                 one file per process): decoded bytes (8 x
 *                                 samples of every channel and explicit time
 *                                 vector) per second of wall time, 1 MB =
 *                                 10^6 bytes; exit 1 below MIN_MBPS
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ingest/ingest.h"

enum { N_CHANNELS = 8 };

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int write_file(const char *path, size_t rows)
{
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_recording_init(&rec);
    size_t tb;
    if (ingest_recording_add_timebase(&rec, rows, 2048.0, 0.0, NULL, "rate", &tb, err,
                                      sizeof err) != SHIMMY_OK)
        goto fail;
    for (int c = 0; c < N_CHANNELS; c++) {
        double *x = malloc(rows * sizeof *x);
        if (x == NULL)
            goto fail;
        for (size_t i = 0; i < rows; i++) /* values with full mantissas */
            x[i] = (c + 1) * sin(0.001 * (double)i * (c + 1)) + 1e-3 * (double)(i % 97);
        char name[16];
        snprintf(name, sizeof name, "CH%d", c + 1);
        if (ingest_recording_add_channel(&rec, name, "m/s^2", x, tb, err, sizeof err) !=
            SHIMMY_OK)
            goto fail;
    }
    if (ingest_write_mat(&rec, path, INGEST_FORMAT_MAT_V5, err, sizeof err) != SHIMMY_OK)
        goto fail;
    ingest_recording_release(&rec);
    return 0;
fail:
    fprintf(stderr, "bench_mat: %s\n", err);
    ingest_recording_release(&rec);
    return 1;
}

static int read_file(const char *path, double min_mbps)
{
    double first = 0.0, bytes = 0.0;
    for (int run = 0; run < 2; run++) {
        char err[SHIMMY_ERRLEN];
        ingest_recording rec;
        ingest_recording_init(&rec);
        double t0 = now_s();
        if (ingest_read_mat(path, NULL, &rec, err, sizeof err) != SHIMMY_OK) {
            fprintf(stderr, "bench_mat: %s\n", err);
            return 1;
        }
        double dt = now_s() - t0;
        bytes = 0.0;
        for (size_t i = 0; i < rec.n_channels; i++)
            bytes += 8.0 * (double)ingest_channel_length(&rec, &rec.channels[i]);
        for (size_t i = 0; i < rec.n_timebases; i++)
            bytes += rec.timebases[i].t_s ? 8.0 * (double)rec.timebases[i].n : 0.0;
        double mbps = bytes / dt / 1e6;
        if (run == 0)
            first = mbps;
        printf("mat: read %d: %zu channels, %.1f MB decoded in %.3f s (%.0f MB/s)\n",
               run + 1, rec.n_channels, bytes / 1e6, dt, mbps);
        ingest_recording_release(&rec);
    }
    int pass = first >= min_mbps;
    printf("mat: uncompressed v5 read: %.0f MB/s (first read; target >= %.0f MB/s): %s\n",
           first, min_mbps, pass ? "PASS" : "FAIL");
    return pass ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc == 4 && strcmp(argv[1], "write") == 0)
        return write_file(argv[2], strtoul(argv[3], NULL, 10));
    if (argc == 4 && strcmp(argv[1], "read") == 0)
        return read_file(argv[2], strtod(argv[3], NULL));
    fprintf(stderr, "usage: bench_mat write FILE ROWS | bench_mat read FILE MIN_MBPS\n");
    return 2;
}
