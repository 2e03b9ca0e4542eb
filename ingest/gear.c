/* gear.c - placeholder until the gear-file reader lands. */
#include "ingest/ingest.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ingest_gear_init(ingest_gear *gear)
{
    memset(gear, 0, sizeof *gear);
    gear->loaded_radius_m = NAN;
    gear->rolling_radius_m = NAN;
    gear->half_contact_length_m = NAN;
    gear->relaxation_length_m = NAN;
    gear->pneumatic_trail_m = NAN;
}

void ingest_gear_release(ingest_gear *gear)
{
    if (gear == NULL)
        return;
    for (size_t i = 0; i < gear->n_channels; i++) {
        free(gear->channels[i].name);
        free(gear->channels[i].unit);
    }
    free(gear->channels);
    free(gear->path);
    free(gear->time_channel);
    ingest_gear_init(gear);
}

const char *ingest_role_name(ingest_role role)
{
    switch (role) {
    case INGEST_ROLE_ACCELERATION: return "acceleration";
    case INGEST_ROLE_DISPLACEMENT: return "displacement";
    case INGEST_ROLE_ANGLE: return "angle";
    case INGEST_ROLE_GROUND_SPEED: return "ground_speed";
    case INGEST_ROLE_WHEEL_SPEED: return "wheel_speed";
    case INGEST_ROLE_STRUT_DEFLECTION: return "strut_deflection";
    case INGEST_ROLE_STRUT_PRESSURE: return "strut_pressure";
    case INGEST_ROLE_NONE: break;
    }
    return "none";
}

shimmy_status ingest_gear_read(const char *path, ingest_gear *gear, char *err,
                               size_t errlen)
{
    (void)gear;
    return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                       "%s: the gear-file reader is not built yet", path);
}
