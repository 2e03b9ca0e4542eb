/* layout_gear.c - the sensor layout of a gear file (its acceleration, or its
 * displacement and angle, channels) through ident_layout_analyse. */
#include "identify/identify.h"

#include <stdlib.h>
#include <string.h>

static int uses(ident_layout_kind kind, ingest_role role)
{
    if (kind == IDENT_LAYOUT_ACCELERATION)
        return role == INGEST_ROLE_ACCELERATION;
    return role == INGEST_ROLE_DISPLACEMENT || role == INGEST_ROLE_ANGLE;
}

shimmy_status ident_layout_from_gear(const ingest_gear *gear, ident_layout_kind kind,
                                     const ident_layout_params *p, ident_layout *out,
                                     char *err, size_t errlen)
{
    ident_layout_release(out);
    size_t n = 0;
    for (size_t i = 0; i < gear->n_channels; i++)
        n += uses(kind, gear->channels[i].role) && gear->channels[i].has_axis;
    ident_sensor *sensors = calloc(n > 0 ? n : 1, sizeof *sensors);
    size_t *map = malloc((n > 0 ? n : 1) * sizeof *map);
    if (sensors == NULL || map == NULL) {
        free(sensors);
        free(map);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    char list[512];
    size_t used = 0, m = 0;
    list[0] = '\0';
    for (size_t i = 0; i < gear->n_channels; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        if (!uses(kind, gc->role) || !gc->has_axis)
            continue;
        ident_sensor *s = &sensors[m];
        memcpy(s->axis, gc->axis, sizeof s->axis);
        if (gc->has_position)
            memcpy(s->position_m, gc->position_m, sizeof s->position_m);
        s->rotational = gc->role == INGEST_ROLE_ANGLE;
        map[m++] = i;
        if (used < sizeof list)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s (line %u)",
                                     used ? ", " : "", gc->name, gc->line);
    }
    shimmy_status st = ident_layout_analyse(sensors, n, kind, p, out, err, errlen);
    free(sensors);
    if (st != SHIMMY_OK) {
        free(map);
        const char *path = gear->path ? gear->path : "gear";
        const char *what = kind == IDENT_LAYOUT_ACCELERATION ? "accelerometer layout"
                                                             : "displacement-sensor layout";
        if (n > 0)
            shimmy_err_prefix(err, errlen, "%s: %s (%s)", path, what, list);
        else
            shimmy_err_prefix(err, errlen, "%s: %s", path, what);
        return st;
    }
    out->gear_channel = map;
    return SHIMMY_OK;
}
