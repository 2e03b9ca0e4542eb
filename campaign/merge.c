/* merge.c - the campaign tables (campaign.csv, events.csv, DESIGN.md section
 * 12) and the campaign page (index.html) from the entries' folders. */
#include "campaign/campaign_internal.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report/report.h"

/* The decisive event's fields in campaign.csv, after id..events. */
static const char *const event_cols[] = {"t_start_s", "f_hz",         "v_mps",
                                         "lambda_m",  "eta_m",        "xi_deg",
                                         "growth_per_s", "w_over_a", "robustness"};
#define N_EVENT_COLS (sizeof event_cols / sizeof event_cols[0])
static const char *const events_csv_cols[] = {
    "t_start_s", "t_end_s", "f_hz",         "v_mps",         "lambda_m",  "lambda_over_a",
    "a_m",       "eta_m",   "eta_over_a",   "xi_deg",        "growth_per_s",
    "damping_ratio", "w_over_a", "robustness", "verdict"};
#define N_EVENTS_CSV_COLS (sizeof events_csv_cols / sizeof events_csv_cols[0])
/* The gear model's prediction at the event's median speed (summary.json
 * "prediction", an entry with a model file), last in both tables; empty
 * without a model or for an event without a speed. */
static const char *const predicted_cols[] = {"predicted_stable", "predicted_f_hz",
                                             "predicted_damping_ratio",
                                             "predicted_max_real_per_s"};
#define N_PREDICTED_COLS (sizeof predicted_cols / sizeof predicted_cols[0])

/* Verdicts in the order of their weight (identify's rule). */
static const char *const verdicts[] = {"shimmy", "other", "forced", "damped", "none"};
#define N_VERDICTS 5

typedef struct row {
    const campaign_entry *e;
    int ok;
    char *error;      /* owned */
    json_t *summary;  /* ok rows (reference held) */
    json_t *entry;    /* entry.json, when any */
    const char *verdict;
    const char *reference;  /* reference model of the summary */
    int report;             /* the entry has report/report.html */
    json_t *decisive; /* borrowed from summary, or NULL */
    size_t decisive_k;      /* its index in the events */
    const json_t *predicted; /* "prediction" "events" of the summary, or NULL */
} row;

static double num(const json_t *o, const char *key)
{
    const json_t *v = json_object_get(o, key);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

/* Value of a column of an event; "w_over_a" and "robustness" are of the
 * reference model; NAN when absent. */
static double event_value(const json_t *ev, const char *col, const char *ref)
{
    if (strcmp(col, "w_over_a") == 0 || strcmp(col, "robustness") == 0)
        return ref ? num(json_object_get(ev, col), ref) : NAN;
    return num(ev, col);
}

static void put_num(FILE *fp, double v)
{
    char b[40];
    if (isfinite(v))
        fputs(shimmy_format_double(b, sizeof b, v), fp);
}

/* The prediction of event k (0-based) of row r, NULL when none. */
static const json_t *event_prediction(const row *r, size_t k)
{
    size_t i;
    const json_t *p;
    json_array_foreach(r->predicted, i, p)
    {
        const json_t *ev = json_object_get(p, "event");
        if (json_is_integer(ev) && json_integer_value(ev) == (json_int_t)k + 1)
            return p;
    }
    return NULL;
}

/* The predicted_* cells, each after a comma (empty cells for NULL). */
static void put_prediction(FILE *fp, const json_t *p)
{
    const json_t *st = json_object_get(p, "stable");
    fputc(',', fp);
    if (json_is_boolean(st))
        fputs(json_is_true(st) ? "yes" : "no", fp);
    fputc(',', fp);
    put_num(fp, num(p, "freq_hz"));
    fputc(',', fp);
    put_num(fp, num(p, "damping_ratio"));
    fputc(',', fp);
    put_num(fp, num(p, "max_real_per_s"));
}

static void load_row(row *r, const campaign_entry *e, const char *dir, const char *settings,
                     int check_keys)
{
    memset(r, 0, sizeof *r);
    r->e = e;
    r->entry = campaign_entry_load(dir, e->id);
    char msg[SHIMMY_ERRLEN] = "";
    const char *status = r->entry ? json_string_value(json_object_get(r->entry, "status")) : NULL;
    if (r->entry == NULL || status == NULL)
        snprintf(msg, sizeof msg, "no result: not screened yet (its shard has not run, or "
                                  "was interrupted)");
    else if (check_keys) {
        campaign_key k;
        campaign_entry_key(e, settings, &k);
        const char *old = json_string_value(json_object_get(r->entry, "key"));
        if (old == NULL || strcmp(old, k.key) != 0)
            snprintf(msg, sizeof msg,
                     "stale result: its recording, gear or model file or the settings "
                     "changed since it was screened (screen it again)");
    }
    if (msg[0] == '\0' && strcmp(status, "ok") != 0) {
        const char *m = json_string_value(json_object_get(r->entry, "error"));
        snprintf(msg, sizeof msg, "%s", m ? m : "failed");
    }
    if (msg[0] == '\0') {
        char *ed = campaign_join(dir, "entries");
        char *d = ed ? campaign_join(ed, e->id) : NULL;
        char *f = d ? campaign_join(d, "summary.json") : NULL;
        json_error_t je;
        r->summary = f ? json_load_file(f, 0, &je) : NULL;
        if (r->summary == NULL)
            snprintf(msg, sizeof msg, "%s: unreadable summary: %s", f ? f : e->id,
                     f ? je.text : "out of memory");
        free(ed);
        free(d);
        free(f);
    }
    if (msg[0] != '\0') {
        r->error = shimmy_strdup(msg);
        json_decref(r->summary);
        r->summary = NULL;
        return;
    }
    r->ok = 1;
    {
        char *ed = campaign_join(dir, "entries");
        char *d = ed ? campaign_join(ed, e->id) : NULL;
        char *f = d ? campaign_join(d, "report/report.html") : NULL;
        r->report = f != NULL && access(f, F_OK) == 0;
        free(ed);
        free(d);
        free(f);
    }
    /* the merge needs the verdict, the events, the characteristics
     * settings (reference model, tyre) and the prediction: the rest of a
     * summary (windows, plausibility, landing, motion settings, notes) is
     * dropped, so the merge's memory grows by the events of the campaign */
    static const char *const keep[] = {"verdict", "events", "settings", "prediction"};
    const char *key;
    json_t *val, *tmp;
    json_object_foreach_safe(r->summary, tmp, key, val)
    {
        size_t k = 0;
        while (k < sizeof keep / sizeof keep[0] && strcmp(key, keep[k]) != 0)
            k++;
        if (k == sizeof keep / sizeof keep[0])
            json_object_del(r->summary, key);
    }
    json_t *set = json_object_get(r->summary, "settings");
    json_object_foreach_safe(set, tmp, key, val)
    {
        if (strcmp(key, "characteristics") != 0)
            json_object_del(set, key);
    }
    r->verdict = json_string_value(json_object_get(r->summary, "verdict"));
    r->reference = json_string_value(json_object_get(
        json_object_get(json_object_get(r->summary, "settings"), "characteristics"),
        "reference_model"));
    const json_t *evs = json_object_get(r->summary, "events");
    size_t i;
    const json_t *ev;
    json_array_foreach(evs, i, ev)
    {
        const char *v = json_string_value(json_object_get(ev, "verdict"));
        if (r->verdict && v && strcmp(v, r->verdict) == 0) {
            r->decisive = (json_t *)ev;
            r->decisive_k = i;
            break;
        }
    }
    r->predicted = json_object_get(json_object_get(r->summary, "prediction"), "events");
}

static shimmy_status write_campaign_csv(const row *rows, size_t n, const char *dir, char *err,
                                        size_t errlen)
{
    char *path = campaign_join(dir, "campaign.csv");
    shimmy_afile af;
    shimmy_status st = path ? shimmy_afile_open(&af, path, err, errlen)
                            : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(path);
    if (st != SHIMMY_OK)
        return st;
    FILE *fp = af.fp;
    fputs("id,recording,status,error,verdict,events", fp);
    for (size_t c = 0; c < N_EVENT_COLS; c++)
        fprintf(fp, ",%s", event_cols[c]);
    for (size_t c = 0; c < N_PREDICTED_COLS; c++)
        fprintf(fp, ",%s", predicted_cols[c]);
    fputc('\n', fp);
    for (size_t i = 0; i < n; i++) {
        const row *r = &rows[i];
        campaign_csv_cell(fp, r->e->id);
        fputc(',', fp);
        campaign_csv_cell(fp, r->e->recording);
        fprintf(fp, ",%s,", r->ok ? "ok" : "error");
        campaign_csv_cell(fp, r->error);
        fputc(',', fp);
        if (r->ok) {
            campaign_csv_cell(fp, r->verdict);
            fprintf(fp, ",%zu", json_array_size(json_object_get(r->summary, "events")));
        } else
            fputc(',', fp);
        for (size_t c = 0; c < N_EVENT_COLS; c++) {
            fputc(',', fp);
            if (r->decisive)
                put_num(fp, event_value(r->decisive, event_cols[c], r->reference));
        }
        put_prediction(fp, r->decisive ? event_prediction(r, r->decisive_k) : NULL);
        fputc('\n', fp);
    }
    return shimmy_afile_commit(&af, err, errlen);
}

static shimmy_status write_events_csv(const row *rows, size_t n, const char *dir, char *err,
                                      size_t errlen)
{
    char *path = campaign_join(dir, "events.csv");
    shimmy_afile af;
    shimmy_status st = path ? shimmy_afile_open(&af, path, err, errlen)
                            : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(path);
    if (st != SHIMMY_OK)
        return st;
    FILE *fp = af.fp;
    fputs("id,event,reference_model", fp);
    for (size_t c = 0; c < N_EVENTS_CSV_COLS; c++)
        fprintf(fp, ",%s", events_csv_cols[c]);
    for (size_t c = 0; c < N_PREDICTED_COLS; c++)
        fprintf(fp, ",%s", predicted_cols[c]);
    fputc('\n', fp);
    for (size_t i = 0; i < n; i++) {
        const row *r = &rows[i];
        if (!r->ok)
            continue;
        size_t k;
        const json_t *ev;
        json_array_foreach(json_object_get(r->summary, "events"), k, ev)
        {
            campaign_csv_cell(fp, r->e->id);
            fprintf(fp, ",%zu,", k + 1);
            campaign_csv_cell(fp, r->reference);
            for (size_t c = 0; c < N_EVENTS_CSV_COLS; c++) {
                fputc(',', fp);
                if (strcmp(events_csv_cols[c], "verdict") == 0)
                    campaign_csv_cell(fp, json_string_value(json_object_get(ev, "verdict")));
                else
                    put_num(fp, event_value(ev, events_csv_cols[c], r->reference));
            }
            put_prediction(fp, event_prediction(r, k));
            fputc('\n', fp);
        }
    }
    return shimmy_afile_commit(&af, err, errlen);
}

/* ------------------------------------------------------------ index -- */

static void html_text(FILE *fp, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", fp); break;
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '"': fputs("&quot;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

static int verdict_index(const char *v)
{
    for (int i = 0; i < N_VERDICTS; i++)
        if (v != NULL && strcmp(v, verdicts[i]) == 0)
            return i;
    return -1;
}

/* The stability-circle plot of every event (SVG text, owned) or NULL with
 * the reason in why. Circles: the reference model's W = 0 circle at the
 * shortest, median and longest lambda/a of the events, with sigma/a and
 * t_p/a of the first ok entry (stated in the caption). */
static char *events_plot(const row *rows, size_t n, const char *dir, char *caption,
                         size_t caplen, char *why, size_t whylen)
{
    size_t np = 0;
    for (size_t i = 0; i < n; i++)
        if (rows[i].ok)
            np += json_array_size(json_object_get(rows[i].summary, "events"));
    if (np == 0) {
        snprintf(why, whylen, "no events in the campaign");
        return NULL;
    }
    double *eta = calloc(np, sizeof *eta), *xi = calloc(np, sizeof *xi),
           *lam = calloc(np, sizeof *lam);
    int *grp = calloc(np, sizeof *grp);
    char *svg = NULL;
    if (!eta || !xi || !lam || !grp) {
        snprintf(why, whylen, "out of memory");
        goto done;
    }
    size_t m = 0, nl = 0;
    double sigma_a = NAN, tp_a = NAN;
    const char *ref = NULL;
    for (size_t i = 0; i < n; i++) {
        if (!rows[i].ok)
            continue;
        const json_t *tyre = json_object_get(
            json_object_get(json_object_get(rows[i].summary, "settings"), "characteristics"),
            "tyre");
        if (ref == NULL && rows[i].reference != NULL && isfinite(num(tyre, "a_m"))) {
            ref = rows[i].reference;
            sigma_a = num(tyre, "sigma_m") / num(tyre, "a_m");
            tp_a = num(tyre, "t_p_m") / num(tyre, "a_m");
        }
        size_t k;
        const json_t *ev;
        json_array_foreach(json_object_get(rows[i].summary, "events"), k, ev)
        {
            eta[m] = num(ev, "eta_over_a");
            xi[m] = num(ev, "xi_deg");
            grp[m] = verdict_index(json_string_value(json_object_get(ev, "verdict")));
            double la = num(ev, "lambda_over_a");
            if (isfinite(la) && la > 0)
                lam[nl++] = la;
            m++;
        }
    }
    /* circles at the shortest, median and longest wavelength */
    report_circle circ[3];
    char labels[3][64];
    size_t nc = 0;
    int model = -1;
    for (int k = 0; ref != NULL && k < MODEL_TYRE_N_MODELS; k++)
        if (strcmp(model_tyre_model_name((model_tyre_model)k), ref) == 0)
            model = k;
    if (model >= 0 && nl > 0 && isfinite(sigma_a) && isfinite(tp_a)) {
        for (size_t a = 1; a < nl; a++) /* insertion sort: nl is the event count */
            for (size_t b = a; b > 0 && lam[b - 1] > lam[b]; b--) {
                double t = lam[b];
                lam[b] = lam[b - 1];
                lam[b - 1] = t;
            }
        double pick[3] = {lam[0], lam[nl / 2], lam[nl - 1]};
        const char *tag[3] = {"shortest", "median", "longest"};
        model_tyre_params tp;
        model_tyre_params_init(&tp, 1.0, sigma_a, tp_a);
        model_tyre tyre;
        char e2[SHIMMY_ERRLEN];
        if (model_tyre_bind(&tyre, (model_tyre_model)model, &tp, e2, sizeof e2) == SHIMMY_OK)
            for (int k = 0; k < 3; k++) {
                if (k > 0 && pick[k] < 1.01 * pick[k - 1] && !(k == 2 && nc == 0))
                    continue;
                model_tyre_circle c;
                model_tyre_circle_at(&tyre, pick[k], &c);
                if (c.kind != MODEL_TYRE_CIRCLE || !(c.r > 0) || !isfinite(c.r))
                    continue;
                snprintf(labels[nc], sizeof labels[nc], "λ = %.1fa (%s)", pick[k], tag[k]);
                circ[nc] = (report_circle){.xc = c.xc, .yc = c.yc, .r = c.r,
                                           .label = labels[nc],
                                           .unstable_inside = c.inside_is_unstable,
                                           .style = 5};
                nc++;
            }
    }
    const char *glabels[N_VERDICTS];
    for (int g = 0; g < N_VERDICTS; g++)
        glabels[g] = verdicts[g];
    report_polar pl;
    memset(&pl, 0, sizeof pl);
    pl.title = "Every event of the campaign, coloured by verdict";
    pl.circles = circ;
    pl.ncircles = nc;
    pl.eta_over_a = eta;
    pl.xi_deg = xi;
    pl.npoints = m;
    pl.group = grp;
    pl.ngroups = N_VERDICTS;
    pl.group_labels = glabels;
    if (nc > 0)
        snprintf(caption, caplen,
                 "Each point is one event (median eta/a and xi). Circles: W = 0 of the %s "
                 "model with sigma = %.3ga, t_p = %.3ga (the first entry's tyre) at the "
                 "shortest, median and longest wavelength of the events; the shaded side "
                 "is unstable.",
                 ref, sigma_a, tp_a);
    else
        snprintf(caption, caplen, "Each point is one event (median eta/a and xi).");
    report_figure fig = report_figure_polar(&pl);
    char *tmp = campaign_join(dir, ".index-plot.svg");
    char e3[SHIMMY_ERRLEN];
    if (tmp == NULL)
        snprintf(why, whylen, "out of memory");
    else if (report_figure_render(&fig, tmp, e3, sizeof e3) != SHIMMY_OK)
        snprintf(why, whylen, "%s", e3);
    else {
        svg = campaign_slurp(tmp, NULL);
        if (svg == NULL)
            snprintf(why, whylen, "%s: unreadable", tmp);
    }
    if (tmp != NULL)
        remove(tmp);
    free(tmp);
done:
    free(eta);
    free(xi);
    free(lam);
    free(grp);
    return svg;
}

static const char page_style[] =
    "body{font-family:sans-serif;margin:1.5em;color:#222}"
    "table{border-collapse:collapse;font-size:13px}"
    "th,td{border:1px solid #ccc;padding:3px 6px}"
    "th{background:#eee;cursor:pointer;user-select:none}"
    "td.n{text-align:right;font-variant-numeric:tabular-nums}"
    "tr.error td{background:#fde8e8}"
    ".v-shimmy{color:#b00;font-weight:bold}.v-other{color:#a60}"
    ".v-forced{color:#06a}.v-damped{color:#080}.v-none{color:#666}"
    "figure{margin:1em 0}figure svg{max-width:100%;height:auto}";

/* Click on a header: sort by that column (numbers numerically, empty cells
 * last), a second click reverses. */
static const char page_script[] =
    "function sortBy(th){var t=th.closest('table'),b=t.tBodies[0],i=th.cellIndex;"
    "var asc=th.dataset.asc!=='1';th.dataset.asc=asc?'1':'0';"
    "var rows=Array.prototype.slice.call(b.rows);"
    "rows.sort(function(x,y){var a=x.cells[i].dataset.k||x.cells[i].textContent,"
    "c=y.cells[i].dataset.k||y.cells[i].textContent;"
    "if(a===''&&c!=='')return 1;if(c===''&&a!=='')return -1;"
    "var p=parseFloat(a),q=parseFloat(c),r;"
    "if(!isNaN(p)&&!isNaN(q))r=p-q;else r=a<c?-1:a>c?1:0;return asc?r:-r;});"
    "rows.forEach(function(r){b.appendChild(r);});}";

static void cell_num(FILE *fp, double v)
{
    char b[40];
    fputs("<td class=\"n\">", fp);
    if (isfinite(v)) {
        snprintf(b, sizeof b, "%.4g", v);
        fputs(b, fp);
    }
    fputs("</td>", fp);
}

static shimmy_status write_index(const row *rows, size_t n, const char *dir,
                                 const campaign_tally *t, char *err, size_t errlen)
{
    char caption[600], why[SHIMMY_ERRLEN] = "";
    char *svg = events_plot(rows, n, dir, caption, sizeof caption, why, sizeof why);
    char *path = campaign_join(dir, "index.html");
    shimmy_afile af;
    shimmy_status st = path ? shimmy_afile_open(&af, path, err, errlen)
                            : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(path);
    if (st != SHIMMY_OK) {
        free(svg);
        return st;
    }
    FILE *fp = af.fp;
    size_t count[N_VERDICTS] = {0};
    for (size_t i = 0; i < n; i++)
        if (rows[i].ok && verdict_index(rows[i].verdict) >= 0)
            count[verdict_index(rows[i].verdict)]++;
    fprintf(fp, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                "<title>Campaign screening</title><style>%s</style><script>%s</script>"
                "</head><body>\n<h1>Campaign screening</h1>\n<p>",
            page_style, page_script);
    fprintf(fp, "%zu entries: %zu ok, %zu failed.", t->total, t->ok, t->failed);
    for (int g = 0; g < N_VERDICTS; g++)
        fprintf(fp, " %s: %zu.", verdicts[g], count[g]);
    fputs(" Manifest: ", fp);
    html_text(fp, "campaign.csv, events.csv beside this page.");
    fputs("</p>\n", fp);
    if (svg != NULL) {
        fputs("<figure>", fp);
        const char *s = strstr(svg, "<svg");
        fputs(s ? s : svg, fp);
        fputs("<figcaption>", fp);
        html_text(fp, caption);
        fputs("</figcaption></figure>\n", fp);
    } else {
        fputs("<p>No stability-circle plot: ", fp);
        html_text(fp, why);
        fputs(".</p>\n", fp);
    }
    static const char *const head[] = {"id",        "status", "verdict", "events",
                                       "speed (m/s)", "f (Hz)", "λ/a",   "η/a",
                                       "ξ (deg)",   "growth (1/s)", "margin W/a",
                                       "robustness", "model",  "model f (Hz)",
                                       "model damping (%)", "message"};
    fputs("<table id=\"campaign\"><thead><tr>", fp);
    for (size_t c = 0; c < sizeof head / sizeof head[0]; c++) {
        fputs("<th onclick=\"sortBy(this)\" title=\"sort\">", fp);
        html_text(fp, head[c]);
        fputs("</th>", fp);
    }
    fputs("</tr></thead><tbody>\n", fp);
    for (size_t i = 0; i < n; i++) {
        const row *r = &rows[i];
        const json_t *ev = r->decisive;
        int has_report = r->ok && r->report;
        fprintf(fp, "<tr class=\"%s\"><td><a href=\"entries/", r->ok ? "ok" : "error");
        html_text(fp, r->e->id);
        fprintf(fp, "/%s\">", has_report ? "report/report.html" : "summary.json");
        html_text(fp, r->e->id);
        fprintf(fp, "</a></td><td>%s</td>", r->ok ? "ok" : "error");
        if (r->ok) {
            int vi = verdict_index(r->verdict);
            /* sort key: the verdict's weight */
            fprintf(fp, "<td data-k=\"%d\" class=\"v-", vi);
            html_text(fp, r->verdict);
            fputs("\">", fp);
            html_text(fp, r->verdict);
            fprintf(fp, "</td><td class=\"n\">%zu</td>",
                    json_array_size(json_object_get(r->summary, "events")));
        } else
            fputs("<td data-k=\"9\"></td><td></td>", fp);
        static const char *const cols[] = {"v_mps",  "f_hz",         "lambda_over_a",
                                           "eta_over_a", "xi_deg",   "growth_per_s",
                                           "w_over_a", "robustness"};
        for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
            cell_num(fp, ev ? event_value(ev, cols[c], r->reference) : NAN);
        /* the gear model at the decisive event's speed */
        const json_t *pe = ev ? event_prediction(r, r->decisive_k) : NULL;
        const json_t *pst = json_object_get(pe, "stable");
        if (json_is_boolean(pst))
            fprintf(fp, "<td class=\"%s\">%s</td>", json_is_true(pst) ? "v-damped" : "v-shimmy",
                    json_is_true(pst) ? "stable" : "unstable");
        else
            fputs("<td></td>", fp);
        cell_num(fp, num(pe, "freq_hz"));
        cell_num(fp, 100.0 * num(pe, "damping_ratio"));
        fputs("<td>", fp);
        html_text(fp, r->error);
        fprintf(fp, " <a href=\"entries/");
        html_text(fp, r->e->id);
        fputs("/log.txt\">log</a></td></tr>\n", fp);
    }
    fputs("</tbody></table>\n<p>Speed, frequency, λ/a, η/a, ξ, growth, margin (W/a of the "
          "reference model: &gt; 0 unstable) and robustness are those of the decisive "
          "event (the first whose verdict is the recording's). Model: the linear "
          "stability of the entry's gear model (manifest column model) at that event's "
          "median speed (unstable: an eigenvalue with a positive real part), with the "
          "frequency and damping ratio of its least damped oscillatory mode.</p>\n"
          "</body></html>\n",
          fp);
    free(svg);
    return shimmy_afile_commit(&af, err, errlen);
}

shimmy_status campaign_merge(const campaign_manifest *m, const char *dir,
                             const campaign_params *p, campaign_tally *t, char *err,
                             size_t errlen)
{
    char settings[512];
    campaign_settings_text(p, settings, sizeof settings);
    row *rows = calloc(m->n ? m->n : 1, sizeof *rows);
    if (rows == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    t->total = m->n;
    t->ok = t->failed = t->missing = 0;
    for (size_t i = 0; i < m->n; i++) {
        load_row(&rows[i], &m->entries[i], dir, settings, 1);
        if (rows[i].ok)
            t->ok++;
        else {
            t->failed++;
            if (rows[i].entry == NULL || strncmp(rows[i].error, "stale", 5) == 0)
                t->missing++;
        }
    }
    shimmy_status st = write_campaign_csv(rows, m->n, dir, err, errlen);
    if (st == SHIMMY_OK)
        st = write_events_csv(rows, m->n, dir, err, errlen);
    if (st == SHIMMY_OK)
        st = write_index(rows, m->n, dir, t, err, errlen);
    for (size_t i = 0; i < m->n; i++) {
        free(rows[i].error);
        json_decref(rows[i].summary);
        json_decref(rows[i].entry);
    }
    free(rows);
    return st;
}
