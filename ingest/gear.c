/* gear.c - the gear model: init/release, roles, lookups, read options. */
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
    /* tyre load */
    gear->relaxation_length_per_a = gear->pneumatic_trail_per_a = NAN;
    gear->piston_area_m2 = gear->precharge_pressure_pa = NAN;
    gear->initial_gas_volume_m3 = gear->polytropic_exponent = NAN;
    gear->ambient_pressure_pa = gear->unloaded_radius_m = NAN;
    gear->vertical_stiffness_npm = NAN;
    gear->wheels_per_strut = 1;
}

void ingest_gear_release(ingest_gear *gear)
{
    if (gear == NULL)
        return;
    for (size_t i = 0; i < gear->n_channels; i++) {
        free(gear->channels[i].name);
        free(gear->channels[i].unit);
        free(gear->channels[i].file);
    }
    for (size_t i = 0; i < gear->n_files; i++)
        free(gear->files[i]);
    free(gear->files);
    free(gear->channels);
    free(gear->used_names);
    free(gear->path);
    free(gear->time_channel);
    for (int k = 0; k < INGEST_CASE_N_KEYS; k++)
        free(gear->case_info[k]);
    free(gear->encoding);
    free(gear->time_format);
    ingest_gear_init(gear);
}

static const char *const role_names[] = {
    [INGEST_ROLE_NONE] = "none",
    [INGEST_ROLE_ACCELERATION] = "acceleration",
    [INGEST_ROLE_DISPLACEMENT] = "displacement",
    [INGEST_ROLE_ANGLE] = "angle",
    [INGEST_ROLE_GROUND_SPEED] = "ground_speed",
    [INGEST_ROLE_WHEEL_SPEED] = "wheel_speed",
    [INGEST_ROLE_STRUT_DEFLECTION] = "strut_deflection",
    [INGEST_ROLE_STRUT_PRESSURE] = "strut_pressure",
};

static const char *const role_si[] = {
    [INGEST_ROLE_NONE] = NULL,
    [INGEST_ROLE_ACCELERATION] = "m/s^2",
    [INGEST_ROLE_DISPLACEMENT] = "m",
    [INGEST_ROLE_ANGLE] = "rad",
    [INGEST_ROLE_GROUND_SPEED] = "m/s",
    [INGEST_ROLE_WHEEL_SPEED] = "rad/s",
    [INGEST_ROLE_STRUT_DEFLECTION] = "m",
    [INGEST_ROLE_STRUT_PRESSURE] = "Pa",
};

#define N_ROLES (sizeof role_names / sizeof role_names[0])

const char *ingest_role_name(ingest_role role)
{
    if ((size_t)role < N_ROLES)
        return role_names[role];
    return "none";
}

ingest_role ingest_role_from_name(const char *name)
{
    for (size_t r = 1; r < N_ROLES; r++)
        if (strcmp(name, role_names[r]) == 0)
            return (ingest_role)r;
    return INGEST_ROLE_NONE;
}

const char *ingest_role_si_unit(ingest_role role)
{
    if ((size_t)role < N_ROLES)
        return role_si[role];
    return NULL;
}

const ingest_gear_channel *ingest_gear_find(const ingest_gear *gear, const char *name)
{
    for (size_t i = 0; i < gear->n_channels; i++)
        if (strcmp(gear->channels[i].name, name) == 0)
            return &gear->channels[i];
    return NULL;
}

ingest_gear_channel *ingest_gear_add_channel(ingest_gear *gear, const char *name,
                                             ingest_role role, char *err,
                                             size_t errlen)
{
    if (name == NULL || *name == '\0') {
        shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "gear channel without a name");
        return NULL;
    }
    if (ingest_gear_find(gear, name) != NULL) {
        shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "gear channel '%s' is given twice",
                    name);
        return NULL;
    }
    ingest_gear_channel *chs =
        realloc(gear->channels, (gear->n_channels + 1) * sizeof *chs);
    if (chs != NULL)
        gear->channels = chs;
    const char **names =
        realloc(gear->used_names, (gear->n_channels + 1) * sizeof *names);
    if (names != NULL)
        gear->used_names = names;
    char *copy = shimmy_strdup(name);
    if (chs == NULL || names == NULL || copy == NULL) {
        free(copy);
        shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        return NULL;
    }
    ingest_gear_channel *gc = &chs[gear->n_channels];
    memset(gc, 0, sizeof *gc);
    gc->name = copy;
    gc->role = role;
    gc->scale = 1.0;
    names[gear->n_channels] = copy;
    gear->n_channels++;
    return gc;
}

void ingest_gear_read_options(const ingest_gear *gear, ingest_read_options *opt)
{
    ingest_read_options_init(opt);
    opt->time_name = gear->time_channel;
    opt->rate_hz = gear->rate_hz;
    opt->start_s = gear->rate_hz > 0.0 ? gear->start_s : 0.0;
    opt->used_names = gear->used_names;
    opt->skip_lines = gear->skip_lines;
    opt->delimiter = gear->delimiter;
    opt->decimal = gear->decimal;
    opt->encoding = gear->encoding;
    opt->time_format = gear->time_format;
    opt->n_used_names = gear->used_names != NULL ? gear->n_channels : 0;
}

static const char *const case_keys[INGEST_CASE_N_KEYS] = {
    "aircraft", "flight", "test_point", "gear_position",
    "case_number", "analyst", "reviewer", "revision"};
static const char *const case_labels[INGEST_CASE_N_KEYS] = {
    "Aircraft", "Flight", "Test point", "Gear position",
    "Case number", "Analyst", "Reviewer", "Revision"};

const char *ingest_case_key_name(int k)
{
    return k >= 0 && k < INGEST_CASE_N_KEYS ? case_keys[k] : NULL;
}

const char *ingest_case_key_label(int k)
{
    return k >= 0 && k < INGEST_CASE_N_KEYS ? case_labels[k] : NULL;
}
