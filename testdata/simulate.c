/* simulate.c - builds the recording and its gear description from a
 * scenario, and writes the three files (recording, gear, truth). */
#include "testdata/testdata.h"
#include "testdata/td_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static ingest_role role_of(testdata_quantity q)
{
    switch (q) {
    case TESTDATA_Q_ACCELERATION: return INGEST_ROLE_ACCELERATION;
    case TESTDATA_Q_WHEEL_SPEED: return INGEST_ROLE_WHEEL_SPEED;
    case TESTDATA_Q_GROUND_SPEED: return INGEST_ROLE_GROUND_SPEED;
    case TESTDATA_Q_STRUT_DEFLECTION: return INGEST_ROLE_STRUT_DEFLECTION;
    case TESTDATA_Q_STRUT_PRESSURE: return INGEST_ROLE_STRUT_PRESSURE;
    }
    return INGEST_ROLE_NONE;
}

static shimmy_status fill_gear(const testdata_scenario *scn, ingest_gear *gear, char *err,
                               size_t errlen)
{
    gear->time_channel = shimmy_strdup("time");
    gear->rate_hz = 0.0;
    gear->start_s = 0.0;
    gear->loaded_radius_m = scn->loaded_radius_m;
    gear->rolling_radius_m = scn->rolling_radius_m;
    gear->half_contact_length_m = scn->a_m;
    gear->relaxation_length_m = scn->sigma_m;
    gear->pneumatic_trail_m = scn->tp_m;
    if (scn->tyre_r0_m > 0.0) { /* tyre load */
        gear->piston_area_m2 = scn->strut.a0_m2;
        gear->wheels_per_strut = scn->wheels_per_strut;
        gear->precharge_pressure_pa = scn->strut.p0_pa;
        gear->initial_gas_volume_m3 = scn->strut.v0_m3;
        gear->polytropic_exponent = scn->strut.n_poly;
        gear->ambient_pressure_pa = scn->strut.pb_pa;
        gear->unloaded_radius_m = scn->tyre_r0_m;
        gear->vertical_stiffness_npm = scn->tyre_cz_npm;
    }
    if (gear->time_channel == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < scn->n_sensors; k++) {
        const testdata_sensor *s = &scn->sensors[k];
        ingest_gear_channel *c =
            ingest_gear_add_channel(gear, s->name, role_of(s->quantity), err, errlen);
        if (c == NULL) /* the names are unique and given: out of memory */
            return ingest_gear_find(gear, s->name) != NULL || s->name[0] == '\0'
                       ? SHIMMY_ERR_INVALID
                       : SHIMMY_ERR_NOMEM;
        c->unit = shimmy_strdup(s->unit);
        if (c->unit == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        if (s->quantity == TESTDATA_Q_ACCELERATION) {
            c->has_position = c->has_axis = 1;
            memcpy(c->position_m, s->position_m, sizeof c->position_m);
            memcpy(c->axis, s->axis, sizeof c->axis);
        }
    }
    return SHIMMY_OK;
}

/* Number of samples: the span at the rate, both ends included. */
static size_t sample_count(const testdata_scenario *scn)
{
    return (size_t)llround((scn->t_end_s - scn->t_start_s) * scn->rate_hz) + 1;
}

shimmy_status testdata_generate(const testdata_scenario *scn, ingest_recording *rec,
                                ingest_gear *gear, char *err, size_t errlen)
{
    testdata_scenario check = *scn;
    shimmy_status st = testdata_scenario_check(&check, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    size_t n = sample_count(scn), tb;
    st = ingest_recording_add_timebase(rec, n, scn->rate_hz, scn->t_start_s, NULL, "time",
                                       &tb, err, errlen);
    for (size_t k = 0; st == SHIMMY_OK && k < scn->n_sensors; k++) {
        double *x = malloc(n * sizeof *x);
        if (x == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            break;
        }
        td_sensor_samples(&check, k, n, scn->t_start_s, scn->rate_hz, x);
        st = ingest_recording_add_channel(rec, scn->sensors[k].name, scn->sensors[k].unit,
                                          x, tb, err, errlen);
    }
    if (st == SHIMMY_OK && gear != NULL)
        st = fill_gear(scn, gear, err, errlen);
    if (st != SHIMMY_OK) {
        ingest_recording_release(rec);
        ingest_gear_release(gear);
    }
    return st;
}

char *testdata_companion_path(const char *path, const char *suffix)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    size_t stem = dot && dot != base ? (size_t)(dot - path) : strlen(path);
    size_t ns = strlen(suffix);
    char *out = malloc(stem + ns + 1);
    if (out == NULL)
        return NULL;
    memcpy(out, path, stem);
    memcpy(out + stem, suffix, ns + 1);
    return out;
}
