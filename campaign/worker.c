/* worker.c - one entry's analysis, in the forked worker process: the same
 * steps as `shimmy identify` (gear file, recording, gear applied, motion,
 * characteristics, verdict) into summary.json and characteristics.csv, or,
 * with the report, `shimmy analyse` exec'd into the entry's folder. */
#include "campaign/campaign_internal.h"
#include "ingest/survey.h"

#include <jansson.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

/* `shimmy analyse` into tmp/report (a folder it creates), after the
 * summary and the table are written, so that an entry's folder has the same
 * summary.json with and without the report. */
static void exec_analyse(const campaign_entry *e, const char *tmp, const campaign_params *p)
{
    char *out = campaign_join(tmp, "report");
    if (out == NULL)
        finish(tmp, SHIMMY_ERR_NOMEM, "out of memory");
    fflush(NULL);
    char hp[64];
    snprintf(hp, sizeof hp, "%.17g", p->analysis.motion.highpass_hz);
    const char *ref = model_tyre_model_name(p->analysis.chr.reference);
    if (e->model_path != NULL) /* the gear model's modes join the report */
        execl(p->self_exe, "shimmy", "analyse", e->recording_path, "--gear", e->gear_path,
              "--model", e->model_path, "-o", out, "--reference", ref,
              "--highpass", hp, (char *)NULL);
    else
        execl(p->self_exe, "shimmy", "analyse", e->recording_path, "--gear", e->gear_path,
              "-o", out, "--reference", ref, "--highpass", hp, (char *)NULL);
    char msg[SHIMMY_ERRLEN];
    snprintf(msg, sizeof msg, "%s: cannot run the analysis: %s", p->self_exe, strerror(errno));
    finish(tmp, SHIMMY_ERR_IO, msg);
}

void campaign_worker_run(const campaign_entry *e, const char *tmp, const campaign_params *p)
{
    char err[SHIMMY_ERRLEN] = "";
    fault_hook(e->id);
    if (e->model_path != NULL) {
        FILE *fp = fopen(e->model_path, "rb");
        if (fp == NULL) {
            snprintf(err, sizeof err, "%s: cannot open the model file: %s", e->model_path,
                     strerror(errno));
            finish(tmp, SHIMMY_ERR_IO, err);
        }
        fclose(fp);
    }

    ingest_gear gear;
    ingest_recording rec;
    ident_analysis an;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    ident_analysis_init(&an);
    /* the one load path of every command (gear file, parts, unit conversion) */
    shimmy_status st =
        ingest_load(e->recording_path, e->gear_path, &gear, &rec, err, sizeof err);
    /* the screen's parallelism is across entries: each worker's filter
     * threads share the cores with the other workers (results do not
     * depend on the thread count) */
    ident_analysis_params ap = p->analysis;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    size_t share = ncpu > 0 && p->jobs > 0 ? (size_t)ncpu / p->jobs : 1;
    ap.motion.threads = share >= 1 ? share : 1;
    if (st == SHIMMY_OK)
        st = ident_analysis_run(&rec, &gear, &ap, &an, err, sizeof err);
    char *csv = campaign_join(tmp, "characteristics.csv");
    char *sum = campaign_join(tmp, "summary.json");
    if (st == SHIMMY_OK && (csv == NULL || sum == NULL))
        st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
    if (st == SHIMMY_OK)
        st = ident_char_write_csv(&an.result, csv, err, sizeof err);
    if (st == SHIMMY_OK) {
        json_t *root = ident_analysis_summary_json(&an, e->recording_path, e->gear_path);
        if (root == NULL ||
            json_dump_file(root, sum, JSON_INDENT(2) | JSON_PRESERVE_ORDER |
                                          JSON_REAL_PRECISION(15)) != 0)
            st = shimmy_errf(err, sizeof err, SHIMMY_ERR_IO, "%s: cannot write", sum);
        json_decref(root);
    }
    if (st == SHIMMY_OK)
        printf("verdict: %s\n", ident_verdict_name(an.result.verdict));
    free(csv);
    free(sum);
    ident_analysis_release(&an);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    if (st == SHIMMY_OK && p->report)
        exec_analyse(e, tmp, p); /* does not return */
    finish(tmp, st, err);
}
