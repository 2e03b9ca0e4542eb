/* gear_apply.c - applies a gear file to a recording: every gear channel
 * exists, has a unit that fits its role, and is scaled and converted to SI. */
#include "ingest/ingest.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Levenshtein distance, case-insensitive (so 'acc_x' suggests 'ACC_X').
 * Returns SIZE_MAX when out of memory. */
static size_t edit_distance(const char *a, const char *b)
{
    size_t m = strlen(a), n = strlen(b);
    size_t *row = malloc((n + 1) * sizeof *row);
    if (row == NULL)
        return (size_t)-1;
    for (size_t j = 0; j <= n; j++)
        row[j] = j;
    for (size_t i = 1; i <= m; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= n; j++) {
            size_t up = row[j];
            int same = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]);
            size_t best = diag + (same ? 0 : 1);
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            diag = up;
            row[j] = best;
        }
    }
    size_t d = row[n];
    free(row);
    return d;
}

/* Names a gear file may refer to: channels, and time columns the reader
 * turned into time bases. */
static int timebase_named(const ingest_timebase *tb)
{
    return tb->source != NULL && strcmp(tb->source, "rate") != 0 &&
           strcmp(tb->source, "index") != 0;
}

static int name_in_recording(const ingest_recording *rec, const char *name)
{
    if (ingest_find_channel(rec, name) != NULL)
        return 1;
    for (size_t i = 0; i < rec->n_timebases; i++)
        if (timebase_named(&rec->timebases[i]) && strcmp(rec->timebases[i].source, name) == 0)
            return 1;
    return 0;
}

/* The channel whose header cell, name and unit, is `cell` ("ACC_Y [g]" or
 * "ACC_Y (g)"), or NULL. */
static ingest_channel *find_with_unit(const ingest_recording *rec, const char *cell)
{
    for (size_t i = 0; i < rec->n_channels; i++) {
        ingest_channel *ch = &rec->channels[i];
        if (ch->unit_file[0] == '\0')
            continue;
        char a[600], b[600];
        snprintf(a, sizeof a, "%s [%s]", ch->name, ch->unit_file);
        snprintf(b, sizeof b, "%s (%s)", ch->name, ch->unit_file);
        if (strcmp(a, cell) == 0 || strcmp(b, cell) == 0)
            return ch;
    }
    return NULL;
}

static void consider(const char *cand, const char *name, const char **best, size_t *bestd)
{
    size_t d = edit_distance(name, cand);
    if (d < *bestd) {
        *bestd = d;
        *best = cand;
    }
}

static shimmy_status missing(const ingest_recording *rec, const char *gpath, unsigned line,
                             const char *what, const char *name, char *err, size_t errlen)
{
    const char *best = NULL;
    size_t bestd = (size_t)-1;
    for (size_t i = 0; i < rec->n_channels; i++)
        consider(rec->channels[i].name, name, &best, &bestd);
    for (size_t i = 0; i < rec->n_timebases; i++)
        if (timebase_named(&rec->timebases[i]))
            consider(rec->timebases[i].source, name, &best, &bestd);
    char list[SHIMMY_ERRLEN];
    size_t used = 0;
    list[0] = '\0';
    for (size_t i = 0; i < rec->n_timebases && used < sizeof list; i++)
        if (timebase_named(&rec->timebases[i]))
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s (time)",
                                     used ? ", " : "", rec->timebases[i].source);
    for (size_t i = 0; i < rec->n_channels && used < sizeof list; i++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", used ? ", " : "",
                                 rec->channels[i].name);
    const char *rpath = rec->source_path ? rec->source_path : "the recording";
    if (best == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                           "%s:%u: %s '%s' is not in %s, which has no channels", gpath, line,
                           what, name, rpath);
    return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                       "%s:%u: %s '%s' is not in %s (closest match: '%s'; available: %s)",
                       gpath, line, what, name, rpath, best, list);
}

static const char *unit_example(ingest_role role)
{
    switch (role) {
    case INGEST_ROLE_ACCELERATION: return "g or m/s^2";
    case INGEST_ROLE_DISPLACEMENT:
    case INGEST_ROLE_STRUT_DEFLECTION: return "mm or m";
    case INGEST_ROLE_ANGLE: return "deg or rad";
    case INGEST_ROLE_GROUND_SPEED: return "kt, km/h or m/s";
    case INGEST_ROLE_WHEEL_SPEED: return "rpm or rad/s";
    case INGEST_ROLE_STRUT_PRESSURE: return "bar, psi or Pa";
    case INGEST_ROLE_NONE: break;
    }
    return "an SI unit";
}

typedef struct plan {
    ingest_channel *ch;
    double gain, bias; /* si = gain * raw + bias */
    char *si;          /* owned until moved into ch->unit */
    const char *unit;  /* the unit converted from (borrowed) */
} plan;

shimmy_status ingest_gear_apply(const ingest_gear *gear, ingest_recording *rec,
                                char *err, size_t errlen)
{
    const char *gpath = gear->path ? gear->path : "gear";
    if (gear->time_channel != NULL && !name_in_recording(rec, gear->time_channel))
        return missing(rec, gpath, gear->time_line, "[recording] time channel",
                       gear->time_channel, err, errlen);
    if (gear->n_channels == 0)
        return SHIMMY_OK;
    plan *pl = calloc(gear->n_channels, sizeof *pl);
    if (pl == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    ingest_units *units = NULL;
    shimmy_status st = ingest_units_create(&units, err, errlen);
    for (size_t i = 0; i < gear->n_channels && st == SHIMMY_OK; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        ingest_channel *ch = ingest_find_channel(rec, gc->name);
        if (ch == NULL && (ch = find_with_unit(rec, gc->name)) != NULL) {
            /* [channel ACC_Y [g]] names the header cell "ACC_Y [g]": the
             * channel takes the gear file's name, so that it is found by it */
            char *copy = shimmy_strdup(gc->name);
            if (copy == NULL) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
                break;
            }
            ingest_recording_note(rec, "%s:%u: [channel %s] is the column '%s' with unit '%s'",
                                  gpath, gc->line, gc->name, ch->name, ch->unit_file);
            free(ch->name);
            ch->name = copy;
        }
        if (ch == NULL) {
            st = missing(rec, gpath, gc->line, "channel", gc->name, err, errlen);
            break;
        }
        if (ch->converted) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "%s:%u: [channel %s] is already converted to %s", gpath,
                             gc->line, gc->name, ch->unit);
            break;
        }
        const char *unit = gc->unit != NULL ? gc->unit : ch->unit_file;
        if (unit == NULL || unit[0] == '\0') {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "%s:%u: [channel %s] (%s) has no unit in %s: add 'unit = ...' "
                             "to its section (e.g. %s)",
                             gpath, gc->line, gc->name, ingest_role_name(gc->role),
                             rec->source_path ? rec->source_path : "the recording",
                             unit_example(gc->role));
            break;
        }
        double f, o;
        st = ingest_units_to_si(units, gc->role, unit, &f, &o, err, errlen);
        if (st != SHIMMY_OK) {
            shimmy_err_prefix(err, errlen, "%s:%u: [channel %s]%s", gpath, gc->line,
                              gc->name, gc->unit != NULL ? "" : " (unit from the recording)");
            break;
        }
        /* raw -> unit: x = scale * raw + offset; unit -> SI: f * x + o. */
        pl[i].ch = ch;
        pl[i].unit = unit;
        pl[i].gain = f * gc->scale;
        pl[i].bias = f * gc->offset + o;
        pl[i].si = shimmy_strdup(ingest_role_si_unit(gc->role));
        if (pl[i].si == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    ingest_units_destroy(units);
    if (st == SHIMMY_OK) {
        for (size_t i = 0; i < gear->n_channels; i++) {
            int gauge = ingest_units_gauge(pl[i].unit);
            if (gauge != 0 && gear->channels[i].role == INGEST_ROLE_STRUT_PRESSURE)
                ingest_recording_note(
                    rec, "[channel %s]: unit '%s' is %s pressure%s", gear->channels[i].name,
                    pl[i].unit, gauge > 0 ? "gauge" : "absolute",
                    gauge > 0 ? ": taken as the gauge strut pressure"
                              : ": the analysis takes the strut pressure as gauge; subtract "
                                "the ambient pressure with 'offset =' in its section");
        }
        for (size_t i = 0; i < gear->n_channels; i++) {
            ingest_channel *ch = pl[i].ch;
            size_t n = ingest_channel_length(rec, ch);
            for (size_t k = 0; k < n; k++)
                ch->samples[k] = pl[i].gain * ch->samples[k] + pl[i].bias;
            free(ch->unit);
            ch->unit = pl[i].si;
            pl[i].si = NULL;
            ch->converted = 1;
        }
    }
    for (size_t i = 0; i < gear->n_channels; i++)
        free(pl[i].si);
    free(pl);
    return st;
}
