/* cmd_info_json.c - the JSON form of `shimmy info` (jansson). Non-finite
 * numbers are null; units are in the key names (_s, _hz) or next to the
 * values ("unit"). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli/cli.h"
#include "cli/cmd_info.h"

static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static json_t *str_or_null(const char *s)
{
    return s != NULL ? json_string(s) : json_null();
}

static json_t *timebase_json(const ingest_timebase *tb, const ingest_time_result *tr,
                             size_t index)
{
    json_t *o = json_pack(
        "{s:I, s:o, s:I, s:o, s:o, s:b, s:o, s:I, s:o, s:o, s:o, s:b}", "index",
        (json_int_t)index + 1, "source", str_or_null(tb->source), "samples", (json_int_t)tb->n,
        "t0_s", num(tb->t0_s), "rate_hz",
        num(tb->rate_hz > 0 ? tb->rate_hz : 1.0 / tr->median_dt_s), "uniform", tr->uniform,
        "median_interval_s", num(tr->median_dt_s), "gaps", (json_int_t)tr->n_gaps,
        "first_gap_s", num(tr->first_gap_s), "largest_gap_s",
        num(tr->n_gaps ? tr->largest_gap_s : NAN), "jitter", num(tr->jitter), "jitter_flag",
        tr->jitter_flag || tb->jittered);
    if (o == NULL)
        return NULL;
    /* how the times were judged (timebase.c) */
    char clock[64];
    ingest_timebase_clock(tb, tb->t0_s, clock, sizeof clock);
    json_object_set_new(o, "fitted", json_boolean(tb->fitted));
    json_object_set_new(o, "resolution_s", num(tb->fitted ? tb->resolution_s : NAN));
    json_object_set_new(o, "residual_s", num(tb->fitted ? tb->residual_s : NAN));
    json_object_set_new(o, "residual_rms_s", num(tb->fitted ? tb->residual_rms_s : NAN));
    json_object_set_new(o, "inserted_rows", json_integer((json_int_t)tb->n_inserted));
    json_object_set_new(o, "start_clock", clock[0] ? json_string(clock) : json_null());
    return o;
}

static json_t *channel_json(const info_data *d, size_t c)
{
    const ingest_channel *ch = &d->rec.channels[c];
    const info_channel *s = &d->channels[c];
    const ingest_time_result *tr = &d->survey.time[ch->timebase];
    json_t *clip = json_pack("{s:b, s:I, s:I, s:o, s:b}", "suspected", s->st->clip.n_runs > 0,
                             "runs", (json_int_t)s->st->clip.n_runs, "samples",
                             (json_int_t)s->st->clip.n_samples, "first_time_s",
                             num(s->st->clip_first_s), "constant", s->st->clip.constant);
    json_t *o = json_pack(
        "{s:s, s:s, s:s, s:b, s:o, s:I, s:I, s:o, s:o, s:o, s:o, s:o, s:o, s:I, s:o, s:b, "
        "s:b}",
        "name", ch->name, "unit_file", ch->unit_file, "unit", ch->unit, "converted",
        ch->converted, "role",
        s->gear ? json_string(ingest_role_name(s->gear->role)) : json_null(), "timebase",
        (json_int_t)ch->timebase + 1, "samples", (json_int_t)s->st->n, "rate_hz",
        num(s->st->rate_hz > 0 ? s->st->rate_hz : NAN), "duration_s", num(s->st->duration_s),
        "min", num(s->st->clip.min), "max", num(s->st->clip.max), "mean", num(s->st->mean),
        "rms", num(s->st->rms), "nan_count", (json_int_t)s->st->nan_count, "clipping", clip, "time_gaps",
        tr->n_gaps > 0, "time_jitter", tr->jitter_flag);
    if (o != NULL && s->gear != NULL && s->gear->unit != NULL)
        json_object_set_new(o, "unit_gear", json_string(s->gear->unit));
    return o;
}

static json_t *layout_json(const info_data *d, int k)
{
    const ident_layout *l = &d->layout[k];
    json_t *sensors = json_array(), *solved = json_array(), *zero = json_array();
    json_t *solve = json_array();
    for (size_t i = 0; i < l->n_sensors; i++)
        json_array_append_new(sensors, json_string(d->gear.channels[l->gear_channel[i]].name));
    for (int q = 0; q < IDENT_N_UNKNOWNS; q++)
        json_array_append_new(l->is_solved[q] ? solved : zero,
                              json_string(ident_unknown_name(l->kind, q)));
    for (size_t a = 0; a < l->n_solved; a++) {
        json_t *row = json_array();
        for (size_t i = 0; i < l->n_sensors; i++)
            json_array_append_new(row, num(l->solve[a * l->n_sensors + i]));
        json_array_append_new(solve, row);
    }
    char text[256];
    ident_layout_describe(l, text, sizeof text);
    return json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:s}", "kind",
                     k == IDENT_LAYOUT_ACCELERATION ? "acceleration" : "displacement",
                     "sensors", sensors, "solved", solved, "assumed_zero", zero,
                     "condition_number", num(l->condition), "solve_matrix", solve,
                     "description", text);
}

static json_t *gear_json(const info_data *d)
{
    const ingest_gear *g = &d->gear;
    json_t *layouts = json_array();
    for (int k = 0; k < 2; k++)
        if (d->have_layout[k])
            json_array_append_new(layouts, layout_json(d, k));
    json_t *chans = json_array();
    for (size_t i = 0; i < g->n_channels; i++) {
        const ingest_gear_channel *gc = &g->channels[i];
        json_t *o = json_pack("{s:s, s:s, s:I, s:o, s:f, s:f}", "name", gc->name, "role",
                              ingest_role_name(gc->role), "line", (json_int_t)gc->line,
                              "unit", str_or_null(gc->unit), "scale", gc->scale, "offset",
                              gc->offset);
        if (o != NULL && gc->has_position)
            json_object_set_new(o, "position_m",
                                json_pack("[f, f, f]", gc->position_m[0], gc->position_m[1],
                                          gc->position_m[2]));
        if (o != NULL && gc->has_axis)
            json_object_set_new(o, "axis",
                                json_pack("[f, f, f]", gc->axis[0], gc->axis[1], gc->axis[2]));
        json_array_append_new(chans, o);
    }
    json_t *plaus = ident_plaus_json(&d->plaus);
    if (plaus != NULL) {
        json_object_del(plaus, "axis_sensitivity"); /* analyses only */
        json_object_del(plaus, "roll_bound");
        json_object_del(plaus, "y_mirrored");
    }
    return json_pack("{s:o, s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:b}",
                     "plausibility", plaus ? plaus : json_null(), "path",
                     g->path, "time_channel", str_or_null(g->time_channel), "rate_hz",
                     num(g->rate_hz > 0 ? g->rate_hz : NAN), "loaded_radius_m",
                     num(g->loaded_radius_m), "rolling_radius_m", num(g->rolling_radius_m),
                     "half_contact_length_m", num(g->half_contact_length_m),
                     "relaxation_length_m", num(g->relaxation_length_m), "pneumatic_trail_m",
                     num(g->pneumatic_trail_m), "channels", chans, "layouts", layouts,
                     "settings",
                     json_pack("{s:f}", "max_condition", d->layout_params.max_condition),
                     "valid", ident_plaus_worst(&d->plaus) != IDENT_PLAUS_ERROR &&
                                  d->analysis_error[0] == '\0');
}

int cli_info_print_json(const info_data *d)
{
    const ingest_recording *rec = &d->rec;
    json_t *tbs = json_array(), *chans = json_array(), *notes = json_array();
    for (size_t i = 0; i < rec->n_timebases; i++)
        json_array_append_new(tbs, timebase_json(&rec->timebases[i], &d->survey.time[i], i));
    int bad = 0;
    for (size_t c = 0; c < rec->n_channels; c++)
        bad |= json_array_append_new(chans, channel_json(d, c)) != 0;
    for (size_t i = 0; i < rec->n_notes; i++)
        json_array_append_new(notes, json_string(rec->notes[i]));
    json_t *settings = json_pack(
        "{s:I, s:f, s:f, s:f}", "clip_min_run",
        (json_int_t)d->survey.clip_params.min_run, "clip_rel_tol",
        d->survey.clip_params.rel_tol, "gap_factor", d->survey.time_params.gap_factor,
        "jitter_tol", d->survey.time_params.jitter_tol);
    json_t *root = json_pack("{s:s, s:s, s:o, s:s, s:o, s:o, s:o, s:o}", "recording", d->path,
                             "format", ingest_format_name(rec->format), "format_detail",
                             str_or_null(rec->format_detail), "version", SHIMMY_VERSION,
                             "settings", settings, "timebases", tbs, "channels", chans,
                             "notes", notes);
    if (root != NULL) {
        /* the recording's own events: marker labels with their times */
        json_t *evs = json_array();
        for (size_t i = 0; i < rec->n_events; i++) {
            const ingest_event *ev = &rec->events[i];
            char clock[64];
            ingest_timebase_clock(&rec->timebases[ev->timebase], ev->t_s, clock, sizeof clock);
            json_array_append_new(evs, json_pack("{s:s, s:s, s:f, s:o, s:I}", "label",
                                                 ev->label, "source", ev->source, "t_s",
                                                 ev->t_s, "t_clock",
                                                 clock[0] ? json_string(clock) : json_null(),
                                                 "line", (json_int_t)ev->line));
        }
        json_object_set_new(root, "events", evs);
    }
    if (root != NULL && rec->n_parts > 0) {
        /* the files the recording was assembled from ([recording] files, file =) */
        json_t *parts = json_array();
        for (size_t i = 0; i < rec->n_parts; i++) {
            const ingest_part *p = &rec->parts[i];
            json_array_append_new(
                parts, json_pack("{s:s, s:s, s:o, s:I, s:f, s:o, s:o, s:I}", "path", p->path,
                                 "format", ingest_format_name(p->format), "channels",
                                 str_or_null(p->channels), "samples", (json_int_t)p->n,
                                 "rate_hz", p->rate_hz, "t_first_s",
                                 isfinite(p->t_first_s) ? json_real(p->t_first_s) : json_null(),
                                 "t_last_s",
                                 isfinite(p->t_last_s) ? json_real(p->t_last_s) : json_null(),
                                 "rows_before", (json_int_t)p->rows_before));
        }
        json_object_set_new(root, "parts", parts);
    }
    if (root != NULL && d->have_gear)
        json_object_set_new(root, "gear", gear_json(d));
    if (d->have_gear) {
        /* the identification run as a check (default settings) */
        json_t *idn = d->analysis_error[0] != '\0'
                          ? json_pack("{s:b, s:s}", "runs", 0, "error", d->analysis_error)
                          : json_pack("{s:b, s:I, s:s}", "runs", 1, "events",
                                      (json_int_t)d->analysis_events, "verdict",
                                      d->analysis_verdict);
        json_object_set_new(json_object_get(root, "gear"), "identification", idn);
    }
    char *text = root != NULL && !bad ? json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17))
                              : NULL;
    json_decref(root);
    if (text == NULL) {
        cli_error("cannot build the JSON document (out of memory or invalid text)");
        return -1;
    }
    fputs(text, stdout);
    fputc('\n', stdout);
    free(text);
    return 0;
}
