/* investigation.c - the whole investigation of one landing in one call
 * (identify/investigation.h). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "identify/investigation.h"

void ident_investigation_init(ident_investigation *inv)
{
    memset(inv, 0, sizeof *inv);
    ingest_gear_init(&inv->gear);
    ingest_recording_init(&inv->rec);
    ident_analysis_init(&inv->an);
    ingest_survey_init(&inv->survey);
    ident_landing_params_init(&inv->landing_params);
}

void ident_investigation_release(ident_investigation *inv)
{
    ingest_survey_release(&inv->survey);
    ident_analysis_release(&inv->an);
    ingest_recording_release(&inv->rec);
    ingest_gear_release(&inv->gear);
    free(inv->recording_path);
    free(inv->gear_path);
    ident_investigation_init(inv);
}


shimmy_status ident_investigate(const char *rec_path, const char *gear_path,
                                const ident_analysis_params *p, ident_investigation *out,
                                char *err, size_t errlen)
{
    return ident_investigate_range(rec_path, gear_path, NAN, NAN, p, out, err, errlen);
}

int ident_provenance_json(json_t *root, const shimmy_provenance *pv, const ingest_gear *gear)
{
    json_t *o = json_object();
    int bad = json_object_set_new(o, "command_line", json_string(pv->command_line));
    bad |= json_object_set_new(o, "version", json_string(SHIMMY_VERSION));
    bad |= json_object_set_new(o, "build_commit", json_string(shimmy_build_commit()));
    bad |= json_object_set_new(o, "recording_sha256",
                               pv->recording_sha256[0] ? json_string(pv->recording_sha256)
                                                       : json_null());
    bad |= json_object_set_new(
        o, "gear_sha256", pv->gear_sha256[0] ? json_string(pv->gear_sha256) : json_null());
    bad |= json_object_set_new(root, "provenance", o);
    json_t *c = json_object();
    for (int k = 0; gear != NULL && k < INGEST_CASE_N_KEYS; k++)
        if (gear->case_info[k] != NULL)
            bad |= json_object_set_new(c, ingest_case_key_name(k),
                                       json_string(gear->case_info[k]));
    bad |= json_object_set_new(root, "case", c);
    return bad ? -1 : 0;
}

shimmy_status ident_investigate_range(const char *rec_path, const char *gear_path,
                                      double from_s, double to_s,
                                      const ident_analysis_params *p,
                                      ident_investigation *out, char *err, size_t errlen)
{
    ident_investigation_release(out);
    shimmy_result_date(out->date, sizeof out->date);
    out->recording_path = shimmy_strdup(rec_path);
    out->gear_path = shimmy_strdup(gear_path);
    if (out->recording_path == NULL || out->gear_path == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", rec_path);
    shimmy_status st = ingest_load_range(rec_path, gear_path, from_s, to_s, &out->gear,
                                         &out->rec, err, errlen);
    if (st == SHIMMY_OK)
        st = ident_analysis_run(&out->rec, &out->gear, p, &out->an, err, errlen);
    if (st == SHIMMY_OK)
        st = ingest_survey(&out->rec, NULL, NULL, &out->survey, err, errlen);
    if (st == SHIMMY_OK)
        st = ident_landing_from_motion(&out->an.motion, out->gear.rolling_radius_m,
                                       &out->landing_params, &out->landing, err, errlen);
    return st;
}

/* ------------------------------------------------------------ summary -- */

static json_t *num_or_null(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

/* Name of wheel k: the k-th of the motion's ", "-separated wheel channels,
 * else "wheel_<k+1>". */
static void wheel_name(const char *names, size_t k, char *buf, size_t len)
{
    const char *s = names;
    for (size_t i = 0; i < k && s != NULL; i++)
        if ((s = strstr(s, ", ")) != NULL)
            s += 2;
    if (s == NULL || *s == '\0')
        snprintf(buf, len, "wheel_%zu", k + 1);
    else
        snprintf(buf, len, "%.*s", (int)strcspn(s, ","), s);
}

static json_t *landing_json(const ident_landing *L, const ident_landing_params *lp,
                            const ident_motion *m)
{
    json_t *o = json_object(), *contacts = json_array(), *spin = json_object(),
           *set = json_object();
    if (!o || !contacts || !spin || !set) {
        json_decref(o);
        json_decref(contacts);
        json_decref(spin);
        json_decref(set);
        return NULL;
    }
    int bad = 0;
    bad |= json_object_set_new(o, "t_touchdown_s", num_or_null(L->t_touchdown_s));
    bad |= json_object_set_new(
        o, "touchdown_by", L->touchdown_by[0] ? json_string(L->touchdown_by) : json_null());
    bad |= json_object_set_new(o, "on_ground_at_start", json_boolean(L->on_ground_at_start));
    for (size_t k = 0; k < L->n_contacts; k++)
        bad |= json_array_append_new(
            contacts, json_pack("{s:o, s:o}", "t_contact_s", num_or_null(L->t_contact_s[k]),
                                "t_liftoff_s", num_or_null(L->t_liftoff_s[k])));
    bad |= json_object_set_new(o, "contacts", contacts);
    for (size_t k = 0; k < L->n_wheels; k++) {
        char name[128];
        wheel_name(m->settings.wheels, k, name, sizeof name);
        bad |= json_object_set_new(spin, name, num_or_null(L->t_spinup_s[k]));
    }
    bad |= json_object_set_new(o, "t_spinup_s", spin);
    for (size_t i = 0; i < ident_landing_params_table_n; i++) /* the rows: their keys */
        bad |= json_object_set_new(set, ident_landing_params_table[i].key,
                                   json_real(shimmy_param_get(&ident_landing_params_table[i],
                                                              lp)));
    bad |= json_object_set_new(o, "settings", set);
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

json_t *ident_investigation_summary_json(const ident_investigation *inv)
{
    json_t *root = ident_analysis_summary_json(&inv->an, inv->recording_path, inv->gear_path);
    json_t *land = landing_json(&inv->landing, &inv->landing_params, &inv->an.motion);
    if (root == NULL || land == NULL || json_object_set_new(root, "landing", land) != 0 ||
        json_object_set_new(root, "analysis_date", json_string(inv->date)) != 0) {
        if (root == NULL)
            json_decref(land);
        json_decref(root);
        return NULL;
    }
    if (ident_provenance_json(root, &inv->provenance, &inv->gear) != 0) {
        json_decref(root);
        return NULL;
    }
    return root;
}
