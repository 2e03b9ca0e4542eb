/* analysis.c - the whole identification: recording -> motion ->
 * characteristics and verdict, with the tyre parameters from the gear file
 * (identify.h, section "analysis"). */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "identify/identify.h"

void ident_analysis_params_init(ident_analysis_params *p)
{
    ident_motion_params_init(&p->motion);
    ident_char_params_init(&p->chr);
}

void ident_analysis_init(ident_analysis *a)
{
    memset(a, 0, sizeof *a);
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

/* a from the gear file (required); sigma and t_p from the gear file, else
 * the section 6.1 assumptions sigma = 3a, t_p = 0.5a (figure 2.15). A value
 * set in the parameters (not NAN) wins over the gear file. */
static shimmy_status tyre_from_gear(const ingest_gear *gear, ident_analysis *out,
                                    char *err, size_t errlen)
{
    ident_tyre_params *t = &out->params.tyre;
    if (!isfinite(t->a))
        t->a = gear->half_contact_length_m;
    if (!(t->a > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: [tyre] half_contact_length (a, m) is needed: the W = 0 "
                           "circles and eta/a, lambda/a are in units of a",
                           gear->path ? gear->path : "gear file");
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
    return SHIMMY_OK;
}

static shimmy_status characterise(const ingest_gear *gear, const ident_analysis_params *p,
                                  ident_analysis *out, char *err, size_t errlen)
{
    shimmy_status st = tyre_from_gear(gear, out, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    unsigned char *reason = malloc(out->motion.n > 0 ? out->motion.n : 1);
    if (reason == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    ident_char_input in;
    ident_motion_char_input(&out->motion, reason, &in);
    st = ident_char_analyse(&in, &out->params, &out->result, err, errlen);
    free(reason);
    (void)p;
    return st;
}

shimmy_status ident_analysis_run(const ingest_recording *rec, const ingest_gear *gear,
                                 const ident_analysis_params *p, ident_analysis *out,
                                 char *err, size_t errlen)
{
    ident_analysis_params defaults;
    if (p == NULL) {
        ident_analysis_params_init(&defaults);
        p = &defaults;
    }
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
    shimmy_status st = ident_motion_compute(rec, gear, &p->motion, &out->motion, err, errlen);
    if (st == SHIMMY_OK)
        st = characterise(gear, p, out, err, errlen);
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
    out->params = p->chr;
    out->from_motion_file = 1;
    return characterise(gear, p, out, err, errlen);
}

json_t *ident_analysis_summary_json(const ident_analysis *a, const char *input_path,
                                    const char *gear_path)
{
    json_t *root = ident_char_summary_json(&a->result, &a->params);
    if (root == NULL)
        return NULL;
    json_object_set_new(root, "recording", json_string(input_path ? input_path : ""));
    json_object_set_new(root, "input_kind",
                        json_string(a->from_motion_file ? "motion" : "recording"));
    json_object_set_new(root, "gear", json_string(gear_path ? gear_path : ""));
    json_t *notes = json_array();
    for (size_t i = 0; i < a->n_notes; i++)
        json_array_append_new(notes, json_string(a->notes[i]));
    json_object_set_new(root, "notes", notes);
    json_t *settings = json_object_get(root, "settings");
    if (settings != NULL)
        json_object_set_new(settings, "motion", ident_motion_settings_json(&a->motion));
    return root;
}
