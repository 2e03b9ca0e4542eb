/* gen_identify.c - writes the recording of the identify benchmark: the
 * "shimmy" scenario (testdata/README.md, seed 0) stretched to a landing
 * roll-out of 60 s sampled at 2048 Hz with 8 channels (4 accelerometers,
 * 2 wheel speeds, ground speed, strut deflection: the strut pressure is
 * left out), with its gear and truth files beside it:
 *
 *   gen_identify OUT.csv|OUT.mat [DURATION_S]
 *
 * DURATION_S (default 60) longer than 60 s makes a long record (the memory
 * benchmark's one hour): the braking ends around 55 s (the deceleration
 * falls to 0 there, 20 m/s from then on: a long roll-out and taxi) and the
 * rest is the scenario's quiet motion and noise.
 *
 * Changes to the scenario: v_td 70 m/s braking at 0.9 m/s^2 (18 m/s at
 * 60 s); the event moved to 29.4-34.0 s (interior 30.0-32.5 s, t_ref 30 s,
 * f 11 Hz - 0.15 Hz/s, lambda about 4.1 m = 48a, inside the straight-tangent
 * circle); no dropouts, so that the motion is one segment for both the
 * tool and the reference pipeline (tests/bench/reference_pipeline.py).
 * Noise, bias, drift, runway bumps and the aircraft's lateral motion as in
 * the scenario. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "testdata/testdata.h"

int main(int argc, char **argv);

int main(int argc, char **argv)
{
    double duration = 60.0;
    if (argc == 3) {
        char *end = NULL;
        duration = strtod(argv[2], &end);
        if (end == argv[2] || *end != '\0' || !(duration >= 60.0 && duration <= 86400.0)) {
            fprintf(stderr, "gen_identify: duration '%s': need 60 to 86400 s\n", argv[2]);
            return 2;
        }
    }
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: gen_identify OUT.csv|OUT.mat [DURATION_S]\n");
        return 2;
    }
    char err[SHIMMY_ERRLEN];
    testdata_scenario s;
    if (testdata_scenario_make("shimmy", 0, &s, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "gen_identify: %s\n", err);
        return 1;
    }
    s.description = "identify benchmark: the shimmy scenario as a 60 s roll-out at 2048 Hz, "
                    "8 channels, event at 29.4-34.0 s, no dropouts";
    s.rate_hz = 2048.0;
    s.t_start_s = 0.0;
    s.t_end_s = duration;
    s.speed.v_td_mps = 70.0;
    s.speed.d1_mps2 = s.speed.d2_mps2 = 0.9;
    if (duration > 60.0) { /* braking ends: 0.9 m/s^2 down to 0 around 55 s */
        s.speed.d2_mps2 = 0.0;
        s.speed.t_b_s = 55.0;
        s.speed.tau_b_s = 1.0;
    }
    const double shift = 25.0;
    testdata_wave *y = &s.event.yaw;
    y->t_ref_s += shift;
    y->win.t_start_s += shift;
    y->win.t_in_s += shift;
    y->win.t_out_s += shift;
    y->win.t_end_s += shift;
    /* 8 channels: drop the strut pressure (the generic layout's last) */
    if (s.n_sensors != 9 || strcmp(s.sensors[8].name, "STRUT_P") != 0) {
        fprintf(stderr, "gen_identify: the shimmy scenario's channels changed\n");
        return 1;
    }
    s.n_sensors = 8;
    s.n_dropouts = 0;
    const char *dot = strrchr(argv[1], '.');
    ingest_format fmt = dot && strcmp(dot, ".mat") == 0 ? INGEST_FORMAT_MAT_V5
                                                        : INGEST_FORMAT_CSV;
    if (testdata_write(&s, argv[1], fmt, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "gen_identify: %s\n", err);
        return 1;
    }
    return 0;
}
