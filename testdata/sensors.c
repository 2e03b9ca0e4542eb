/* sensors.c - what each channel reads: accelerometers by the linear
 * small-angle rigid-body projection n . (a + alpha x r) (testdata.h), the
 * operating channels from operating.c; then the unit, white noise, bias and
 * its drift, amplifier clipping and dropouts. */
#include "testdata/testdata.h"
#include "testdata/td_internal.h"

#include <math.h>
#include <stdio.h>

double testdata_sensor_clean(const testdata_scenario *scn, size_t k, double t)
{
    const testdata_sensor *s = &scn->sensors[k];
    double si = 0.0;
    switch (s->quantity) {
    case TESTDATA_Q_ACCELERATION: {
        testdata_motion m;
        testdata_motion_eval(scn, t, &m);
        const double *r = s->position_m, *n = s->axis;
        /* alpha = (phi'', 0, psi''); alpha x r = (-psi'' r_y,
         * psi'' r_x - phi'' r_z, phi'' r_y). */
        double ax = m.x_axle.d2 + m.ax_aircraft - m.psi.d2 * r[1];
        double ay = m.y_axle.d2 + m.y_aircraft.d2 + m.psi.d2 * r[0] - m.phi.d2 * r[2];
        double az = m.phi.d2 * r[1];
        si = n[0] * ax + n[1] * ay + n[2] * az;
        break;
    }
    case TESTDATA_Q_WHEEL_SPEED:
        si = testdata_wheel_speed(scn, s->wheel, t);
        break;
    case TESTDATA_Q_GROUND_SPEED:
        si = testdata_ground_speed(scn, t);
        break;
    case TESTDATA_Q_STRUT_DEFLECTION:
        si = testdata_strut_deflection(scn, t);
        break;
    case TESTDATA_Q_STRUT_PRESSURE:
        si = testdata_strut_pressure(&scn->strut, testdata_strut_deflection(scn, t));
        break;
    }
    return si / s->si_per_unit;
}

double td_clip_level(const testdata_scenario *scn)
{
    const testdata_clip *c = &scn->clip;
    const testdata_sensor *s = &scn->sensors[c->sensor];
    /* The amplifier's range: just above everything the channel reads before
     * t_s (the clean reading evaluated densely, at TD_CLIP_STEP_S, plus bias,
     * drift and TD_CLIP_NOISE_SIGMAS noise deviations), so nothing before t_s
     * reaches it and the growing oscillation saturates it right after. */
    double peak = 0.0;
    size_t n = (size_t)ceil((c->t_s - scn->t_start_s) / TD_CLIP_STEP_S);
    for (size_t i = 0; i <= n; i++) {
        double t = fmin(scn->t_start_s + (double)i * TD_CLIP_STEP_S, c->t_s);
        double v = fabs(testdata_sensor_clean(scn, c->sensor, t));
        if (v > peak)
            peak = v;
    }
    return peak + fabs(s->bias) + fabs(s->drift_per_s) * (c->t_s - scn->t_start_s) +
           TD_CLIP_NOISE_SIGMAS * s->noise_sd;
}

void td_sensor_samples(const testdata_scenario *scn, size_t k, size_t n, double t0,
                       double rate, double *out)
{
    const testdata_sensor *s = &scn->sensors[k];
    td_rng rng;
    char label[2 * TESTDATA_NAME_MAX + 2];
    snprintf(label, sizeof label, "%s/%s", scn->name, s->name);
    td_rng_seed_label(&rng, scn->seed, label);
    int clip = scn->faults && scn->clip.present && scn->clip.sensor == k;
    for (size_t i = 0; i < n; i++) {
        double t = t0 + (double)i / rate;
        double v = testdata_sensor_clean(scn, k, t);
        if (scn->noise)
            v += s->bias + s->drift_per_s * (t - scn->t_start_s) +
                 s->noise_sd * td_rng_gauss(&rng);
        if (clip && t >= scn->clip.t_s) {
            /* The amplifier saturates: samples stick at the extreme. */
            if (v > scn->clip.level)
                v = scn->clip.level;
            else if (v < -scn->clip.level)
                v = -scn->clip.level;
        }
        if (scn->faults)
            for (size_t d = 0; d < scn->n_dropouts; d++)
                if (scn->dropouts[d].sensor == k && t >= scn->dropouts[d].t_start_s &&
                    t < scn->dropouts[d].t_end_s)
                    v = NAN;
        out[i] = v;
    }
}
