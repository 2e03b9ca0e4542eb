/* bench_simulate.c - time-domain simulation of a gear model: 10 s of the
 * twin-wheel gear of table 3.1 with yaw free-play (models/
 * table_3_1_freeplay.ini) at 2048 Hz output, the library call only (no file
 * written). Prints "simulate SECONDS steps N events N rhs N amplitude_deg A"
 * (median of RUNS runs). Usage: bench_simulate MODEL.ini SPEED RUNS */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "ingest/ingest.h"
#include "model/gear.h"
#include "model/nonlinear.h"
#include "model/simulate.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: bench_simulate MODEL.ini SPEED RUNS\n");
        return 2;
    }
    char err[SHIMMY_ERRLEN];
    model_gear g;
    model_gear_init(&g);
    model_nonlinear nl;
    model_sim_plant pl;
    double v = strtod(argv[2], NULL);
    int runs = (int)strtol(argv[3], NULL, 10);
    if (runs < 1 || runs > 100)
        runs = 5;
    if (model_gear_read(argv[1], NULL, 0, &g, err, sizeof err) ||
        model_nonlinear_read(argv[1], NULL, 0, &nl, err, sizeof err) ||
        model_sim_plant_from_gear(&g, v * model_gear_speed_ref(&g), &pl, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    model_sim_params p;
    model_sim_params_init(&p);
    p.v0_mps = v * model_gear_speed_ref(&g);
    p.duration_s = 10.0;
    p.rate_hz = 2048.0;
    p.disturbance = MODEL_SIM_DIST_YAW;
    p.disturbance_value = 1.0 * M_PI / 180.0;
    double t[100], amp = 0.0;
    model_sim_stats st = {0};
    for (int r = 0; r < runs; r++) {
        ingest_recording rec;
        ingest_recording_init(&rec);
        double t0 = now();
        if (model_sim_run(&pl, &nl, &p, NULL, 0, &rec, &st, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        t[r] = now() - t0;
        const ingest_channel *d = ingest_find_channel(&rec, "yaw_element_angle");
        size_t n = rec.timebases[0].n;
        amp = 0.0;
        for (size_t i = n - 2048; d != NULL && i < n; i++)
            amp = fmax(amp, fabs(d->samples[i]));
        ingest_recording_release(&rec);
    }
    qsort(t, (size_t)runs, sizeof t[0], cmp);
    printf("simulate %.6f steps %zu events %zu rhs %zu amplitude_deg %.6f states %zu\n",
           t[runs / 2], st.steps, st.events, st.rhs_calls, amp * 180.0 / M_PI, pl.n);
    model_gear_release(&g);
    return 0;
}
