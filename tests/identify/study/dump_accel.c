/* dump_accel.c - study program (`make study`): the per-sample
 * solved lateral acceleration, yaw and roll accelerations of a scenario with the
 * full layout, the truth, and the raw lateral channel, as CSV on stdout, for
 * edge_padding.py. Built by `make study` (and `make tests`) as
 * build/study/dump_accel. Usage: dump_accel SCENARIO [SEED [NOISE]]. */
#include "testdata/testdata.h"
#include "identify/identify.h"
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
int main(int argc, char **argv)
{
    const char *name = argv[1];
    uint64_t seed = argc > 2 ? strtoull(argv[2], NULL, 10) : 0;
    int noise = argc > 3 ? (int)strtol(argv[3], NULL, 10) : 1;
    char err[1024];
    testdata_scenario s;
    if (testdata_scenario_make(name, seed, &s, err, sizeof err)) { fprintf(stderr, "%s\n", err); return 1; }
    s.noise = noise;
    ingest_recording rec; ingest_gear gear;
    ingest_recording_init(&rec); ingest_gear_init(&gear);
    if (testdata_generate(&s, &rec, &gear, err, sizeof err) || ingest_gear_apply(&gear, &rec, err, sizeof err)) { fprintf(stderr, "%s\n", err); return 1; }
    ident_layout L; ident_layout_init(&L);
    if (ident_layout_from_gear(&gear, IDENT_LAYOUT_ACCELERATION, NULL, &L, err, sizeof err)) { fprintf(stderr, "%s\n", err); return 1; }
    size_t n = rec.timebases[0].n;
    for (size_t c = 0; c < rec.n_channels; c++) { ingest_clip_result cr; ingest_check_clipping(&rec, &rec.channels[c], NULL, &cr, err, sizeof err); fprintf(stderr, "%s: min %g max %g runs %zu samples %zu first %zu\n", rec.channels[c].name, cr.min, cr.max, cr.n_runs, cr.n_samples, cr.first_index); }
    printf("t,ay,yaw,roll,flag,y_axle,y_c,psi,phi,yac,jdy\n"); ingest_channel *jdy = ingest_find_channel(&rec, "ACC_JD_Y");
    for (size_t i = 0; i < n; i++) {
        double t = ingest_channel_time(&rec, &rec.channels[0], i);
        double u[6] = {0};
        int fl = 0;
        for (size_t a = 0; a < L.n_solved; a++)
            for (size_t k = 0; k < L.n_sensors; k++) {
                ingest_channel *ch = ingest_find_channel(&rec, gear.channels[L.gear_channel[k]].name);
                u[L.solved[a]] += L.solve[a * L.n_sensors + k] * ch->samples[i];
                if (a == 0 && ch->flags[i]) fl |= 1 << k;
            }
        testdata_motion m; testdata_motion_eval(&s, t, &m);
        printf("%.10g,%.10g,%.10g,%.10g,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.17g\n", t, u[1], u[5], u[3], fl, m.y_axle.v, m.y_c.v, m.psi.v, m.phi.v, m.y_aircraft.v, jdy->samples[i]);
    }
    /* released, so that the sanitizer runs of test_study.sh see no leak */
    ident_layout_release(&L);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    return 0;
}
