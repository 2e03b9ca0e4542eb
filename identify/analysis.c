/* analysis.c - the whole identification: recording -> motion ->
 * characteristics and verdict, with the tyre parameters from the gear file
 * (identify/analysis.h). */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/survey.h"
#include "identify/identify.h"

void ident_analysis_params_init(ident_analysis_params *p)
{
    ident_motion_params_init(&p->motion);
    ident_char_params_init(&p->chr);
    ident_plaus_params_init(&p->plaus);
    p->checks = 1;
}

void ident_analysis_init(ident_analysis *a)
{
    memset(a, 0, sizeof *a);
    ident_plaus_init(&a->plaus);
    ident_motion_init(&a->motion);
    ident_char_result_init(&a->result);
}

void ident_analysis_release(ident_analysis *a)
{
    if (a == NULL)
        return;
    ident_motion_release(&a->motion);
    ident_char_result_release(&a->result);
    a->n_notes = 0;
    a->from_motion_file = 0;
    free(a->a_m); /* tyre load */
    a->a_m = NULL;
    a->a_source[0] = '\0';
    free(a->marks);
    a->marks = NULL;
    a->n_marks = 0;
    ident_plaus_init(&a->plaus);
}

/* The recording's events (marker labels) on the motion's time axis. */
static shimmy_status copy_marks(const ingest_recording *rec, ident_analysis *out, char *err,
                                size_t errlen)
{
    if (rec->n_events == 0)
        return SHIMMY_OK;
    out->marks = calloc(rec->n_events, sizeof *out->marks);
    if (out->marks == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    const ident_motion_settings *ms = &out->motion.settings;
    for (size_t i = 0; i < rec->n_events; i++) {
        const ingest_event *ev = &rec->events[i];
        const ingest_timebase *tb = &rec->timebases[ev->timebase];
        ident_mark *m = &out->marks[out->n_marks++];
        snprintf(m->label, sizeof m->label, "%s", ev->label);
        snprintf(m->source, sizeof m->source, "%s", ev->source);
        m->t_s = ev->t_s + (tb->origin == ms->time_origin ? tb->origin_s - ms->time_origin_s
                                                          : 0.0);
        ingest_timebase_clock(tb, ev->t_s, m->clock, sizeof m->clock);
    }
    return SHIMMY_OK;
}

static void add_note(ident_analysis *a, const char *fmt, ...) SHIMMY_PRINTF(2, 3);
static void add_note(ident_analysis *a, const char *fmt, ...)
{
    if (a->n_notes >= IDENT_ANALYSIS_MAX_NOTES)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a->notes[a->n_notes++], sizeof a->notes[0], fmt, ap);
    va_end(ap);
}

/* ------------------------------------------------------------ tyre load -- */

static int cmp_double(const void *x, const void *y)
{
    double u = *(const double *)x, v = *(const double *)y;
    return (u > v) - (u < v);
}

/* Median, min and max of the finite values of x (NAN when none). */
static void finite_stats(const double *x, size_t n, double *med, double *lo, double *hi,
                         double *buf)
{
    size_t c = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]))
            buf[c++] = x[i];
    *med = *lo = *hi = NAN;
    if (c == 0)
        return;
    qsort(buf, c, sizeof *buf, cmp_double);
    *med = c % 2 ? buf[c / 2] : 0.5 * (buf[c / 2 - 1] + buf[c / 2]);
    *lo = buf[0];
    *hi = buf[c - 1];
}

/* The first channel of a role in the gear file, "" when none. */
static const char *channel_of(const ingest_gear *gear, ingest_role role)
{
    for (size_t i = 0; i < gear->n_channels; i++)
        if (gear->channels[i].role == role)
            return gear->channels[i].name;
    return "";
}

/* A value for people: four significant digits (the gear file keeps the
 * exact one: 0.017671458676442587 m² reads 0.01767 m²). */
static char *fmt4(char *buf, size_t n, double v)
{
    snprintf(buf, n, "%.4g", v);
    return buf;
}

/*
 * a per sample from the strut load (model/tyre_load.h: gauge
 * pressure x A0 or eq. 5.1 -> F_z per tyre -> delta = F_z / c_z -> eq. 4.85)
 * into a_m (caller's, motion.n values); the pressure when the motion has it,
 * else the deflection. *src describes it. SHIMMY_ERR_NOT_FOUND when the gear
 * file and the motion do not allow it (*src then says what is missing).
 */
static shimmy_status a_from_load(const ingest_gear *gear, const ident_motion *m,
                                 double *a_m, char *src, size_t srclen, char *err,
                                 size_t errlen)
{
    model_tyre_load L;
    unsigned bits = model_tyre_load_from_gear(gear, &L);
    int use_p = (bits & MODEL_TYRE_LOAD_PRESSURE) && m->strut_pa != NULL;
    int use_d = !use_p && (bits & MODEL_TYRE_LOAD_DEFLECTION) && m->strut_m != NULL;
    if (!use_p && !use_d) {
        snprintf(src, srclen, "%s",
                 bits == 0 ? "" :
                 bits == MODEL_TYRE_LOAD_PRESSURE
                     ? " (the gear file's tyre data need the strut pressure, which a "
                       "motion file does not carry: give the recording, or the eq. 5.1 "
                       "constants for the strut deflection)"
                     : " (the motion has no strut deflection)");
        return SHIMMY_ERR_NOT_FOUND;
    }
    size_t n_bad = 0;
    shimmy_status st = model_tyre_load_series(&L, use_p ? m->strut_pa : NULL, m->strut_m,
                                              m->n, a_m, &n_bad, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    char b[3][32];
    snprintf(src, srclen,
             "strut load: %s channel %s%s, piston area %s m², %u wheel(s) per strut, "
             "linear tyre c_z = %s N/m, R0 = %s m, eq. 4.85 (r_a1 = %g, r_a2 = %g)%s",
             use_p ? "strut_pressure" : "strut_deflection",
             channel_of(gear, use_p ? INGEST_ROLE_STRUT_PRESSURE : INGEST_ROLE_STRUT_DEFLECTION),
             use_p ? " (gauge) x piston area" : " and eq. 5.1",
             fmt4(b[0], sizeof b[0], L.piston_area_m2), L.wheels,
             fmt4(b[1], sizeof b[1], L.cz_npm), fmt4(b[2], sizeof b[2], L.r0_m), L.r_a1,
             L.r_a2,
             n_bad ? "; some samples gave no a (no load or out of range)" : "");
    return SHIMMY_OK;
}

/* a from the gear file, else from the strut load (a per sample in
 * out->a_m, nominal a = its median); sigma and t_p from the gear file,
 * else the section 6.1 assumptions sigma = 3a, t_p = 0.5a (figure 2.15).
 * A value set in the parameters (not NAN) wins over the gear file. */
static shimmy_status tyre_from_gear(const ingest_gear *gear, ident_analysis *out,
                                    char *err, size_t errlen)
{
    model_tyre_params *t = &out->params.tyre;
    const ident_motion *m = &out->motion;
    const char *gname = gear->path ? gear->path : "gear file";
    snprintf(out->a_source, sizeof out->a_source, "parameters");
    if (!isfinite(t->a) && isfinite(gear->half_contact_length_m)) {
        t->a = gear->half_contact_length_m;
        snprintf(out->a_source, sizeof out->a_source, "gear file");
    }
    /* tyre load: a from the strut load, or (with a given) only noted */
    double *a_m = m->n > 0 ? malloc(2 * m->n * sizeof *a_m) : NULL;
    if (m->n > 0 && a_m == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    char src[IDENT_MOTION_TEXT] = "";
    shimmy_status st = a_m ? a_from_load(gear, m, a_m, src, sizeof src, err, errlen)
                           : SHIMMY_ERR_NOT_FOUND;
    if (st != SHIMMY_OK && st != SHIMMY_ERR_NOT_FOUND) {
        free(a_m);
        return st;
    }
    double med = NAN, lo = NAN, hi = NAN;
    if (st == SHIMMY_OK)
        finite_stats(a_m, m->n, &med, &lo, &hi, a_m + m->n);
    if (st == SHIMMY_OK && !(med > 0)) {
        add_note(out, "the strut load gives no a (%s)", src);
        st = SHIMMY_ERR_NOT_FOUND;
        src[0] = '\0';
    }
    if (isfinite(t->a) && st == SHIMMY_OK) {
        add_note(out, "a = %.4g m from the %s is used; the %s would give a = %.4g m "
                      "(median over the record, %.4g-%.4g m)",
                 t->a, out->a_source, src, med, lo, hi);
    } else if (!isfinite(t->a) && st == SHIMMY_OK) {
        t->a = med;
        out->a_m = a_m;
        a_m = NULL;
        snprintf(out->a_source, sizeof out->a_source, "%s", src);
        add_note(out, "a from the strut load: %.4g-%.4g m over the record (median %.4g m)",
                 lo, hi, med);
    }
    free(a_m);
    if (!(t->a > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: [tyre] half_contact_length (a, m) is needed: the W = 0 "
                           "circles and eta/a, lambda/a are in units of a (or, for a from "
                           "the strut load, [tyre] unloaded_radius and vertical_stiffness, "
                           "[gear] piston_area and a strut_pressure channel, or a "
                           "strut_deflection channel and the eq. 5.1 constants)%s",
                           gname, src);
    /* sigma and t_p follow a (with a per sample) when given as multiples of
     * a or defaulted; in metres they stay */
    out->params.sigma_follows_a = !isfinite(t->sigma) && !isfinite(gear->relaxation_length_m);
    out->params.t_p_follows_a = !isfinite(t->t_p) && !isfinite(gear->pneumatic_trail_m);
    if (!isfinite(t->sigma) && isfinite(gear->relaxation_length_per_a)) {
        t->sigma = gear->relaxation_length_per_a * t->a;
        out->params.sigma_follows_a = 1;
    }
    if (!isfinite(t->t_p) && isfinite(gear->pneumatic_trail_per_a)) {
        t->t_p = gear->pneumatic_trail_per_a * t->a;
        out->params.t_p_follows_a = 1;
    }
    if (!isfinite(t->sigma)) {
        t->sigma = gear->relaxation_length_m;
        if (!isfinite(t->sigma)) {
            t->sigma = 3.0 * t->a;
            add_note(out, "relaxation length not in the gear file: sigma = 3a = %.4g m, as "
                          "thesis section 6.1 assumes", t->sigma);
        }
    }
    if (!isfinite(t->t_p)) {
        t->t_p = gear->pneumatic_trail_m;
        if (!isfinite(t->t_p)) {
            t->t_p = 0.5 * t->a;
            add_note(out, "pneumatic trail not in the gear file: t_p = 0.5a = %.4g m, as "
                          "thesis section 6.1 assumes", t->t_p);
        }
    }
    /* Who names the file: a, sigma and t_p come from the gear file (or the
     * section 6.1 defaults built on its a), so a set the tyre models refuse
     * is the gear file's fault, said here rather than later under the
     * recording's name (ident_char_analyse binds the same models). */
    for (int k = 0; k < MODEL_TYRE_N_MODELS; k++) {
        model_tyre probe;
        st = model_tyre_bind(&probe, (model_tyre_model)k, t, err, errlen);
        if (st != SHIMMY_OK) {
            if (strcmp(out->a_source, "parameters") != 0)
                shimmy_err_prefix(err, errlen, "%s", gname);
            return st;
        }
    }
    return SHIMMY_OK;
}

/* The characteristics of out->motion with the tyre parameters already in
 * out->params (tyre_from_gear). data: the file the motion comes from
 * (recording or motion file), named in the message of a fault of the data;
 * the gear file's faults name the gear file themselves (tyre_from_gear). */
static shimmy_status char_stage(const char *data, ident_analysis *out, char *err,
                                size_t errlen)
{
    unsigned char *reason = malloc(out->motion.n > 0 ? out->motion.n : 1);
    if (reason == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    ident_char_input in;
    ident_motion_char_input(&out->motion, reason, &in);
    in.a_m = out->a_m; /* tyre load: NULL when a is constant */
    shimmy_status st = ident_char_analyse(&in, &out->params, &out->result, err, errlen);
    free(reason);
    if (st != SHIMMY_OK && data != NULL && data[0] != '\0')
        shimmy_err_prefix(err, errlen, "%s", data);
    return st;
}

/* tyre_from_gear, then char_stage. */
static shimmy_status characterise(const ingest_gear *gear, const char *data,
                                  ident_analysis *out, char *err, size_t errlen)
{
    shimmy_status st = tyre_from_gear(gear, out, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    return char_stage(data, out, err, errlen);
}

/* The gear file's own checks (positions); an error among them stops the
 * analysis with its sentence. */
static shimmy_status gear_checks(const ingest_gear *gear, const ident_analysis_params *p,
                                 ident_analysis *out, char *err, size_t errlen)
{
    ident_plaus_init(&out->plaus);
    if (!p->checks)
        return SHIMMY_OK;
    ident_plaus_gear(gear, &p->plaus, &out->plaus);
    for (size_t i = 0; i < out->plaus.n; i++)
        if (out->plaus.items[i].level == IDENT_PLAUS_ERROR)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s",
                               out->plaus.items[i].text);
    return SHIMMY_OK;
}

shimmy_status ident_analysis_run(const ingest_recording *rec, const ingest_gear *gear,
                                 const ident_analysis_params *p, ident_analysis *out,
                                 char *err, size_t errlen)
{
    return ident_analysis_run_reuse(rec, gear, p, NULL, out, err, errlen);
}

shimmy_status ident_analysis_run_reuse(const ingest_recording *rec, const ingest_gear *gear,
                                       const ident_analysis_params *p,
                                       ident_motion_reuse *reuse, ident_analysis *out,
                                       char *err, size_t errlen)
{
    ident_analysis_params defaults;
    if (p == NULL) {
        ident_analysis_params_init(&defaults);
        p = &defaults;
    }
    /* the axis-sensitivity re-runs: what a sensor's axis does not change is
     * computed once, by this motion (borrowed by the reuse until the end) */
    ident_motion_reuse own;
    ident_motion_reuse_init(&own);
    if (reuse == NULL && p->checks && p->plaus.axis_sensitivity && p->plaus.axis_reuse)
        reuse = &own;
    ident_analysis_release(out);
    out->params = p->chr;
    /* Without a speed source the motion could be computed, but neither the
     * wavelength nor the energy judgement: say so before the work. */
    int have_speed = 0;
    for (size_t i = 0; i < gear->n_channels; i++)
        have_speed |= gear->channels[i].role == INGEST_ROLE_GROUND_SPEED ||
                      gear->channels[i].role == INGEST_ROLE_WHEEL_SPEED;
    if (!have_speed)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: no ground_speed or wheel_speed channel: the ground speed V "
                           "is needed for the wavelength lambda = V / f and the energy "
                           "judgement (give a channel with role = ground_speed, or "
                           "wheel_speed channels and [gear] rolling_radius)",
                           gear->path ? gear->path : "gear file");
    shimmy_status st = gear_checks(gear, p, out, err, errlen);
    if (st != SHIMMY_OK) {
        ident_analysis_release(out);
        return st;
    }
    if (p->checks && ident_plaus_recording(rec, gear, &p->plaus, &out->plaus) != SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (st == SHIMMY_OK)
        st = ident_motion_compute_reuse(rec, gear, &p->motion, reuse, &out->motion, err, errlen);
    if (st == SHIMMY_OK)
        st = copy_marks(rec, out, err, errlen);
    if (st == SHIMMY_OK)
        st = tyre_from_gear(gear, out, err, errlen);
    /* the axis-sensitivity re-runs need the motion and the tyre parameters
     * only: they start now, beside this analysis' characteristics, and are
     * collected after its roll bound (the sentences in the same order) */
    ident_plaus_axis_work *axis = NULL;
    if (st == SHIMMY_OK && p->checks && p->plaus.axis_sensitivity)
        st = ident_plaus_axis_start(rec, gear, p, out, reuse == &own ? &own : NULL, &axis,
                                    err, errlen);
    if (st == SHIMMY_OK)
        st = char_stage(rec->source_path, out, err, errlen);
    if (st == SHIMMY_OK && p->checks &&
        ident_plaus_roll_bound(out, gear, &p->plaus, &out->plaus) != SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (axis != NULL) {
        /* joined in every case (a failure above: the re-runs left are not run) */
        shimmy_status ast = ident_plaus_axis_finish(axis, st == SHIMMY_OK ? out : NULL, err,
                                                    errlen);
        if (st == SHIMMY_OK)
            st = ast;
    }
    ident_motion_reuse_release(&own);
    if (st != SHIMMY_OK)
        ident_analysis_release(out);
    return st;
}

shimmy_status ident_analysis_run_motion(const ingest_gear *gear,
                                        const ident_analysis_params *p,
                                        ident_analysis *out, char *err, size_t errlen)
{
    ident_analysis_params defaults;
    if (p == NULL) {
        ident_analysis_params_init(&defaults);
        p = &defaults;
    }
    ident_char_result_release(&out->result);
    out->n_notes = 0;
    free(out->a_m); /* tyre load */
    out->a_m = NULL;
    out->params = p->chr;
    out->from_motion_file = 1;
    shimmy_status st = gear_checks(gear, p, out, err, errlen);
    if (st == SHIMMY_OK)
        st = characterise(gear, out->motion.file, out, err, errlen);
    if (st == SHIMMY_OK && p->checks &&
        ident_plaus_roll_bound(out, gear, &p->plaus, &out->plaus) != SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    return st;
}

shimmy_status ident_analysis_run_file(const char *input, const char *gear_path,
                                      const ident_analysis_params *p, ingest_gear *gear,
                                      ingest_recording *rec, ident_analysis *out, char *err,
                                      size_t errlen)
{
    return ident_analysis_run_file_range(input, gear_path, NAN, NAN, p, gear, rec, out, err,
                                         errlen);
}

shimmy_status ident_analysis_run_file_range(const char *input, const char *gear_path,
                                            double from_s, double to_s,
                                            const ident_analysis_params *p, ingest_gear *gear,
                                            ingest_recording *rec, ident_analysis *out,
                                            char *err, size_t errlen)
{
    shimmy_status st;
    int ranged = !isnan(from_s) || !isnan(to_s);
    if (ident_motion_file_detect(input) && ranged)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: --from/--to apply to recordings, not to a motion file (write "
                           "the motion of the range with `shimmy motion --from T --to T`)",
                           input);
    if (ident_motion_file_detect(input)) {
        st = ingest_gear_read(gear_path, gear, err, errlen);
        if (st == SHIMMY_OK)
            st = ident_motion_read(input, &out->motion, err, errlen);
        if (st == SHIMMY_OK)
            st = ident_analysis_run_motion(gear, p, out, err, errlen);
        return st;
    }
    st = ingest_load_range(input, gear_path, from_s, to_s, gear, rec, err, errlen);
    if (st == SHIMMY_OK)
        st = ident_analysis_run(rec, gear, p, out, err, errlen);
    return st;
}

json_t *ident_analysis_summary_json(const ident_analysis *a, const char *input_path,
                                    const char *gear_path)
{
    int bad = 0;
    json_t *root = ident_char_summary_json(&a->result, &a->params);
    if (root == NULL)
        return NULL;
    bad |= json_object_set_new(root, "recording", json_string(input_path ? input_path : ""));
    bad |= json_object_set_new(root, "input_kind",
                               json_string(a->from_motion_file ? "motion" : "recording"));
    bad |= json_object_set_new(root, "gear", json_string(gear_path ? gear_path : ""));
    json_t *notes = json_array();
    for (size_t i = 0; i < a->n_notes; i++)
        bad |= json_array_append_new(notes, json_string(a->notes[i]));
    bad |= json_object_set_new(root, "notes", notes);
    bad |= json_object_set_new(root, "plausibility", ident_plaus_json(&a->plaus));
    json_t *settings = json_object_get(root, "settings");
    if (settings != NULL)
        bad |= json_object_set_new(settings, "motion", ident_motion_settings_json(&a->motion));
    /* absolute times keep their origin: each event's wall-clock times */
    json_t *events = json_object_get(root, "events");
    const ident_motion_settings *ms = &a->motion.settings;
    for (size_t e = 0; ms->time_origin != INGEST_ORIGIN_RELATIVE && e < a->result.n_events &&
                       e < json_array_size(events);
         e++) {
        ingest_timebase tb;
        memset(&tb, 0, sizeof tb);
        tb.origin = ms->time_origin;
        tb.origin_s = ms->time_origin_s;
        char c0[64], c1[64];
        ingest_timebase_clock(&tb, a->result.events[e].t_start_s, c0, sizeof c0);
        ingest_timebase_clock(&tb, a->result.events[e].t_end_s, c1, sizeof c1);
        bad |=
            json_object_set_new(json_array_get(events, e), "t_start_clock", json_string(c0));
        bad |= json_object_set_new(json_array_get(events, e), "t_end_clock", json_string(c1));
    }
    /* the recording's own events: marker labels with their times */
    json_t *marks = json_array();
    for (size_t i = 0; i < a->n_marks; i++) {
        const ident_mark *m = &a->marks[i];
        bad |= json_array_append_new(
            marks,
            json_pack("{s:s, s:s, s:f, s:o}", "label", m->label, "source", m->source, "t_s",
                      m->t_s, "t_clock", m->clock[0] ? json_string(m->clock) : json_null()));
    }
    bad |= json_object_set_new(root, "recording_events", marks);
    /* tyre load: where a came from */
    json_t *tyre = json_object_get(json_object_get(settings, "characteristics"), "tyre");
    if (tyre != NULL)
        bad |= json_object_set_new(tyre, "a_source", json_string(a->a_source));
    if (bad) {
        json_decref(root);
        return NULL;
    }
    return root;
}
