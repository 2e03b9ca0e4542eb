/* worker.c - one entry's investigation, in the forked worker process: one
 * ident_investigate (gear file, recording, axle motion, characteristics,
 * events, verdict, channel survey, landing; without the report,
 * ident_investigate_segmented: a long recording in segments, its memory
 * that of a segment, identify/segmented.h) gives summary.json and
 * characteristics.csv; with a model file the gear model's linear stability
 * at each event's median speed joins the summary ("prediction"); with the
 * report, report_investigation_write puts the whole `shimmy analyse` output
 * directory of the same investigation into report/. */
#include "campaign/campaign_internal.h"
#include "ingest/survey.h"

#include <jansson.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/adir.h"
#include "identify/investigation.h"
#include "identify/segmented.h"
#include "model/gear.h"
#include "report/report.h"

static void write_error(const char *tmp, const char *msg)
{
    char *path = campaign_join(tmp, "error.txt");
    FILE *fp = path ? fopen(path, "w") : NULL;
    if (fp != NULL) {
        fprintf(fp, "%s\n", msg);
        fclose(fp);
    }
    free(path);
    fprintf(stderr, "shimmy: %s\n", msg);
}

static void __attribute__((noreturn)) finish(const char *tmp, shimmy_status st, const char *msg)
{
    if (st != SHIMMY_OK)
        write_error(tmp, msg);
    fflush(NULL);
    _exit(st == SHIMMY_OK ? 0 : 1);
}

/* The test hook: SHIMMY_SCREEN_FAULT="ID:crash,ID:hang,ID:oom". */
static void fault_hook(const char *id)
{
    const char *spec = getenv("SHIMMY_SCREEN_FAULT");
    if (spec == NULL)
        return;
    size_t n = strlen(id);
    for (const char *s = spec; *s;) {
        size_t len = strcspn(s, ",");
        if (len > n + 1 && strncmp(s, id, n) == 0 && s[n] == ':') {
            const char *kind = s + n + 1;
            size_t klen = len - n - 1;
            fprintf(stderr, "test hook: %.*s\n", (int)klen, kind);
            fflush(stderr);
            if (klen == 5 && strncmp(kind, "crash", 5) == 0)
                raise(SIGSEGV);
            if (klen == 4 && strncmp(kind, "hang", 4) == 0)
                for (;;)
                    pause();
            if (klen == 3 && strncmp(kind, "oom", 3) == 0) {
                /* touch memory until the limit refuses it (at most 4 GiB when
                 * no limit is set, so the hook cannot take the machine down) */
                for (size_t total = 0;; total += (size_t)64 << 20) {
                    char *b = total < ((size_t)4 << 30) ? malloc((size_t)64 << 20) : NULL;
                    if (b == NULL) {
                        fprintf(stderr, "shimmy: out of memory after %zu MiB\n", total >> 20);
                        fflush(stderr);
                        abort();
                    }
                    memset(b, 1, (size_t)64 << 20);
                }
            }
        }
        s += len;
        if (*s == ',')
            s++;
    }
}

/* ---------------------------------------------------------- prediction -- */

/* The gear model's modes at one speed, and what the campaign tables take
 * from them. */
typedef struct prediction {
    double v_mps;
    model_gear_mode modes[MODEL_GEAR_MAX_N];
    size_t n_modes;
    double max_re; /* largest real part (1/s): > 0 unstable */
    long least;    /* the least damped oscillatory mode (Im > 0), -1: none */
} prediction;

static shimmy_status predict_at(const model_gear *g, const char *model_name, double v_mps,
                                prediction *pr, char *err, size_t errlen)
{
    pr->v_mps = v_mps;
    shimmy_status st = model_gear_modes(g, v_mps, pr->modes, &pr->n_modes, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "%s at %.2f m/s", model_name, v_mps);
        return st;
    }
    pr->max_re = -INFINITY;
    pr->least = -1;
    for (size_t k = 0; k < pr->n_modes; k++) {
        const model_gear_mode *m = &pr->modes[k];
        if (m->re > pr->max_re)
            pr->max_re = m->re;
        if (m->im > 0 && (pr->least < 0 || m->damping < pr->modes[pr->least].damping))
            pr->least = (long)k;
    }
    return SHIMMY_OK;
}

static json_t *num_or_null(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

/* One event's prediction as JSON: the speed, the verdict of the model, the
 * least damped oscillatory mode, and every mode (the columns of `shimmy
 * stability`'s table, DESIGN.md section 11). */
static json_t *prediction_json(size_t event, const prediction *pr)
{
    /* json_object_set_new and json_array_append_new take the value's
     * reference even when they fail: only o is released on failure */
    json_t *o = json_object(), *modes = json_array();
    if (o == NULL || modes == NULL || json_object_set_new(o, "modes", modes)) {
        json_decref(o);
        if (o == NULL)
            json_decref(modes);
        return NULL;
    }
    const model_gear_mode *l = pr->least >= 0 ? &pr->modes[pr->least] : NULL;
    int bad = json_object_set_new(o, "event", json_integer((json_int_t)event + 1)) ||
              json_object_set_new(o, "speed_mps", json_real(pr->v_mps)) ||
              json_object_set_new(o, "stable", json_boolean(!(pr->max_re > 0))) ||
              json_object_set_new(o, "max_real_per_s", num_or_null(pr->max_re)) ||
              json_object_set_new(o, "least_damped_mode",
                                  l ? json_integer(pr->least + 1) : json_null()) ||
              json_object_set_new(o, "freq_hz", num_or_null(l ? l->freq_hz : NAN)) ||
              json_object_set_new(o, "damping_ratio", num_or_null(l ? l->damping : NAN));
    for (size_t k = 0; !bad && k < pr->n_modes; k++) {
        const model_gear_mode *m = &pr->modes[k];
        json_t *j = json_object();
        bad = j == NULL || json_array_append_new(modes, j) ||
              json_object_set_new(j, "mode", json_integer((json_int_t)k + 1)) ||
              json_object_set_new(j, "real_per_s", num_or_null(m->re)) ||
              json_object_set_new(j, "imag_rad_per_s", num_or_null(m->im)) ||
              json_object_set_new(j, "freq_hz", num_or_null(m->freq_hz)) ||
              json_object_set_new(j, "damping_ratio", num_or_null(m->damping)) ||
              json_object_set_new(j, "eta_m", num_or_null(m->eta_m)) ||
              json_object_set_new(j, "xi_deg", num_or_null(m->xi_deg)) ||
              json_object_set_new(j, "wavelength_m", num_or_null(m->wavelength_m));
    }
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

/*
 * The summary's "prediction": the model (as the manifest names it) and, for
 * every event with a speed, the model's modes at the event's median speed.
 * main receives the main event's modes (the report's table "predicted
 * against measured"); main->n_modes stays 0 when it has none.
 */
static shimmy_status predict(const campaign_entry *e, const model_gear *g,
                             const ident_investigation *inv, json_t *summary, prediction *main,
                             char *err, size_t errlen)
{
    const ident_char_result *r = &inv->an.result;
    long me = report_analysis_main_event(r);
    json_t *o = json_object(), *events = json_array();
    if (o == NULL || events == NULL) {
        json_decref(o);
        json_decref(events);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    /* (the _new setters take the reference even when they fail) */
    if (json_object_set_new(o, "events", events) ||
        json_object_set_new(o, "model", json_string(e->model)) ||
        json_object_set_new(o, "at", json_string("each event's median speed"))) {
        json_decref(o);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    if (json_object_set_new(summary, "prediction", o))
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    static prediction pr; /* large (the eigenvectors): not on the stack */
    for (size_t k = 0; k < r->n_events; k++) {
        double v = r->events[k].v_mps.median;
        if (!(v > 0) || !isfinite(v))
            continue; /* no speed: nothing to predict at */
        shimmy_status st = predict_at(g, e->model_path, v, &pr, err, errlen);
        if (st != SHIMMY_OK)
            return st;
        json_t *j = prediction_json(k, &pr);
        if (j == NULL || json_array_append_new(events, j))
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        if ((long)k == me)
            *main = pr;
    }
    return SHIMMY_OK;
}

/* ------------------------------------------------------------- report -- */

/* The investigation's report into tmp/report (an atomic directory of its
 * own inside the entry's temporary folder), after the summary and the table
 * are written, so that an entry's folder has the same summary.json with and
 * without the report. */
static shimmy_status write_report(const ident_investigation *inv, const prediction *main,
                                  const campaign_entry *e, const char *tmp, char *err,
                                  size_t errlen)
{
    char *out = campaign_join(tmp, "report");
    if (out == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    shimmy_adir dir = {0};
    shimmy_status st = shimmy_adir_open(&dir, out, 0, err, errlen);
    free(out);
    report_prediction rp = {e->model_path, main->v_mps, main->modes, main->n_modes};
    if (st == SHIMMY_OK)
        st = report_investigation_write(inv, main->n_modes > 0 ? &rp : NULL, NULL, &dir, NULL,
                                        err, errlen);
    if (st == SHIMMY_OK)
        st = shimmy_adir_commit(&dir, err, errlen);
    else
        shimmy_adir_abort(&dir);
    return st;
}

/* ------------------------------------------------------------ the run -- */

/* What reproduces the entry by hand: the `shimmy analyse` command of the
 * same inputs and settings. */
static void command_line(const campaign_entry *e, const campaign_params *p, char *buf,
                         size_t n)
{
    char hp[40];
    shimmy_format_double(hp, sizeof hp, p->analysis.motion.highpass_hz);
    snprintf(buf, n, "shimmy analyse %s --gear %s%s%s --reference %s --highpass %s "
                     "(shimmy screen, entry %s)",
             e->recording_path, e->gear_path, e->model_path ? " --model " : "",
             e->model_path ? e->model_path : "",
             model_tyre_model_name(p->analysis.chr.reference), hp, e->id);
}

static void copy_hash(char *dst, size_t n, const char *hex)
{
    /* a file that could not be read has "unreadable: ..." instead */
    dst[0] = '\0';
    if (strlen(hex) == CAMPAIGN_HEX - 1 && strspn(hex, "0123456789abcdef") == CAMPAIGN_HEX - 1)
        snprintf(dst, n, "%s", hex);
}

void campaign_worker_run(const campaign_entry *e, const campaign_key *k, const char *tmp,
                         const campaign_params *p)
{
    char err[SHIMMY_ERRLEN] = "";
    fault_hook(e->id);
    model_gear model;
    model_gear_init(&model);
    shimmy_status st = SHIMMY_OK;
    /* the model file is checked before the long work */
    if (e->model_path != NULL)
        st = model_gear_read(e->model_path, NULL, 0, &model, err, sizeof err);

    /* the screen's parallelism is across entries, one worker per core: each
     * worker runs the identification single-threaded (results do not depend
     * on the thread count) */
    ident_analysis_params ap = p->analysis;
    ap.motion.threads = 1;
    ap.chr.threads = 1;
    ap.plaus.threads = 1; /* the axis-sensitivity re-runs one after another */
    ident_investigation inv;
    ident_investigation_init(&inv);
    /* without the report a long recording is analysed in segments (the
     * automatic choice of identify/segmented.h), so that the worker's memory
     * is that of a segment; the report's figures need the whole motion */
    ident_segment_info si;
    ident_segment_info_init(&si);
    if (st == SHIMMY_OK && p->report)
        st = ident_investigate(e->recording_path, e->gear_path, &ap, &inv, err, sizeof err);
    else if (st == SHIMMY_OK)
        st = ident_investigate_segmented(e->recording_path, e->gear_path, &ap, NULL, &inv, &si,
                                         err, sizeof err);
    command_line(e, p, inv.provenance.command_line, sizeof inv.provenance.command_line);
    copy_hash(inv.provenance.recording_sha256, sizeof inv.provenance.recording_sha256,
              k->recording);
    copy_hash(inv.provenance.gear_sha256, sizeof inv.provenance.gear_sha256, k->gear);

    static prediction main_pred; /* the main event's modes (large: static) */
    memset(&main_pred, 0, sizeof main_pred);
    json_t *root = NULL;
    if (st == SHIMMY_OK) {
        root = ident_investigation_summary_json(&inv);
        if (root != NULL && ident_segment_settings_json(root, &si) != 0) {
            json_decref(root);
            root = NULL;
        }
        if (root == NULL)
            st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
    }
    if (st == SHIMMY_OK && e->model_path != NULL)
        st = predict(e, &model, &inv, root, &main_pred, err, sizeof err);
    char *csv = campaign_join(tmp, "characteristics.csv");
    char *sum = campaign_join(tmp, "summary.json");
    if (st == SHIMMY_OK && (csv == NULL || sum == NULL))
        st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
    if (st == SHIMMY_OK)
        st = ident_char_write_csv(&inv.an.result, csv, err, sizeof err);
    if (st == SHIMMY_OK)
        st = report_write_json(root, sum, err, sizeof err);
    json_decref(root);
    free(csv);
    free(sum);
    if (st == SHIMMY_OK && p->report)
        st = write_report(&inv, &main_pred, e, tmp, err, sizeof err);
    if (st == SHIMMY_OK) {
        printf("verdict: %s\n", ident_verdict_name(inv.an.result.verdict));
        if (main_pred.n_modes > 0 && main_pred.least >= 0) {
            const model_gear_mode *m = &main_pred.modes[main_pred.least];
            printf("model at %.2f m/s: %s; least damped mode f %.2f Hz, damping %.2f %%\n",
                   main_pred.v_mps, main_pred.max_re > 0 ? "unstable" : "stable", m->freq_hz,
                   100 * m->damping);
        }
    }
    ident_investigation_release(&inv);
    model_gear_release(&model);
    finish(tmp, st, err);
}
