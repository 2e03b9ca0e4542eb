/* cmd_screen.c - `shimmy screen MANIFEST.csv -o CAMPAIGN_DIR [-j N]
 * [--shard K/N] [--merge] [--report]`: every landing of a campaign screened
 * unattended (campaign/campaign.h). */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "campaign/campaign.h"
#include "cli/cli.h"

#define CMD "screen"

typedef struct screen_args {
    const char *manifest, *out;
    int merge;
    int shard_given;
    int jobs; /* -j (copied into p.jobs) */
    campaign_params p;
} screen_args;

/* The command's own rows: campaign_params has no table of its own. */
static const shimmy_param jobs_row = {"jobs", "", SHIMMY_P_INT, 0, 1, 1024, 0, 0,
                                      "worker processes"};
static const shimmy_param timeout_row = {"timeout_s", "s", SHIMMY_P_DOUBLE, 0, 0, INFINITY,
                                         SHIMMY_P_LO_OPEN, 0, "wall-clock limit per entry"};
static const shimmy_param memory_row = {"memory_mb", "MiB", SHIMMY_P_DOUBLE, 0, 0, INFINITY, 0,
                                        0, "address-space limit per worker, 0 = none"};

static int parse_unsigned(const char *s, unsigned lo, unsigned hi, unsigned *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0 || v < (long)lo || v > (long)hi)
        return -1;
    *out = (unsigned)v;
    return 0;
}

static int conv_shard(const char *cmd, const cli_opt *o, const char *text, void *args)
{
    (void)o;
    screen_args *a = args;
    const char *slash = strchr(text, '/');
    char buf[32];
    unsigned k, n;
    int bad = slash == NULL || (size_t)(slash - text) >= sizeof buf;
    if (!bad) {
        memcpy(buf, text, (size_t)(slash - text));
        buf[slash - text] = '\0';
        bad = parse_unsigned(buf, 0, 1000000, &k) != 0 ||
              parse_unsigned(slash + 1, 1, 1000000, &n) != 0 || k >= n;
    }
    if (bad)
        return cli_usage_error(cmd, "--shard: '%s' is not K/N with 0 <= K < N", text);
    a->p.shard_k = k;
    a->p.shard_n = n;
    a->shard_given = 1;
    return -1;
}

static const cli_opt options[] = {
    CLI_OPT_STR("output", 'o', PATH, 0, screen_args, out, "DIR",
                "campaign directory (created; reused to resume)"),
    CLI_OPT_NUM("jobs", 'j', INT, screen_args, jobs, &jobs_row, "N",
                "worker processes (default: the online cores)"),
    CLI_OPT_CONV("shard", 0, screen_args, p, conv_shard, NULL, "K/N",
                 "screen only entries i with i % N == K (0 <= K < N), for\n"
                 "GNU parallel or a Slurm job array; writes no tables"),
    CLI_OPT_FLAG("merge", 0, screen_args, merge,
                 "build campaign.csv, events.csv and index.html from the\n"
                 "stored results (after the shards), screening nothing"),
    CLI_OPT_FLAG("report", 0, screen_args, p.report,
                 "the full investigation report per entry (slower)"),
    CLI_OPT_NUM("timeout", 0, DOUBLE, screen_args, p.timeout_s, &timeout_row, "S",
                "wall-clock limit per entry"),
    CLI_OPT_NUM("memory", 0, DOUBLE, screen_args, p.memory_mb, &memory_row, "MB",
                "address-space limit per worker, 0 = none"),
    CLI_OPT_FLAG("retry-errors", 0, screen_args, p.retry_errors,
                 "run failed entries again even if their inputs are\n"
                 "unchanged (a timeout on a busy machine, say)"),
    CLI_OPT_REFERENCE(screen_args, p.analysis),
    CLI_OPT_HIGHPASS(screen_args, p.analysis),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out,
        "Usage: shimmy screen MANIFEST.csv -o CAMPAIGN_DIR [-j N] [--shard K/N] [--merge]\n"
        "                     [--report] [options]\n"
        "Screens every landing of a campaign: each manifest entry (CSV columns\n"
        "id,recording,gear[,model], paths relative to the manifest) is investigated\n"
        "as `shimmy analyse` does, in its own single-threaded worker process, so a\n"
        "crash, a hang or running out of memory is that entry's error. With a model\n"
        "file, its linear stability at each event's speed joins the results.\n"
        "Results are stored per entry and reused while the content (SHA-256) of its\n"
        "recording, gear and model files and the settings are unchanged: an\n"
        "interrupted screen goes on where it stopped when run again.\n\n"
        "CAMPAIGN_DIR receives:\n"
        "  campaign.csv   one row per entry: status ok|error, message, verdict, events,\n"
        "                 the decisive event's t_start_s,f_hz,v_mps,lambda_m,eta_m,xi_deg,\n"
        "                 growth_per_s,w_over_a,robustness; with a model its\n"
        "                 predicted_stable,predicted_f_hz,predicted_damping_ratio,\n"
        "                 predicted_max_real_per_s at that event's speed\n"
        "  events.csv     one row per event of every entry\n"
        "  index.html     the campaign page: sortable table, every event on one\n"
        "                 stability-circle plot coloured by verdict, links per entry\n"
        "  entries/ID/    entry.json (status, hashes, cost), log.txt, summary.json,\n"
        "                 characteristics.csv (and the report with --report)\n\n"
        "Options (each at most once):\n");
    cli_print_options(out, s, args);
    fprintf(out,
        "\nProgress (done, failed, remaining, rate, time left) goes to stderr when it is\n"
        "a terminal; every failed entry is named on stderr.\n"
        "Exit status: 0 every entry ok, 1 some entries failed (\"3 of 19 entries\n"
        "failed\") or an input error, 2 usage error.\n");
}

static const cli_spec spec = {CMD, options, sizeof options / sizeof options[0], print_help};

static int parse_args(int argc, char **argv, screen_args *a)
{
    memset(a, 0, sizeof *a);
    campaign_params_init(&a->p);
    a->jobs = (int)a->p.jobs;
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, a, &pos);
    if (rc >= 0)
        return rc;
    a->p.jobs = (unsigned)a->jobs;
    if (pos.n_pos == 0)
        return cli_usage_error(CMD, "expected one MANIFEST.csv");
    if (pos.n_pos > 1)
        return cli_usage_error(CMD, "expected one MANIFEST, got '%s' and '%s'", pos.pos[0],
                               pos.pos[1]);
    a->manifest = pos.pos[0];
    if (a->out == NULL)
        return cli_usage_error(CMD, "expected -o CAMPAIGN_DIR");
    if (a->merge && a->shard_given)
        return cli_usage_error(CMD, "--merge reads every shard's results: give it without "
                                    "--shard, after the shards have run");
    return cli_check_analysis(CMD, &a->p.analysis); /* as identify and analyse */
}

/* Progress and failed entries on stderr. */
typedef struct note_ctx {
    int tty;
    int line_open;
    size_t selected;
} note_ctx;

static void fmt_time(double s, char *buf, size_t n)
{
    if (!isfinite(s))
        snprintf(buf, n, "?");
    else if (s < 90)
        snprintf(buf, n, "%.0f s", s);
    else if (s < 5400)
        snprintf(buf, n, "%.0f min", s / 60);
    else
        snprintf(buf, n, "%.1f h", s / 3600);
}

static void on_progress(const campaign_progress *pr, void *ctx)
{
    note_ctx *c = ctx;
    if (pr->entry != NULL && !pr->ok) {
        if (c->line_open)
            fputs("\r\033[K", stderr);
        c->line_open = 0;
        fprintf(stderr, "shimmy: %s: %s\n", pr->entry->id, pr->message);
    }
    if (!c->tty)
        return;
    char left[32];
    fmt_time(pr->left_s, left, sizeof left);
    const campaign_tally *t = pr->tally;
    fprintf(stderr, "\rscreen: %zu done, %zu failed, %zu remaining, %.2f entries/s, %s left\033[K",
            t->ok + t->failed, t->failed, pr->remaining,
            isfinite(pr->rate_per_s) ? pr->rate_per_s : 0.0, left);
    c->line_open = 1;
}

int cli_cmd_screen(int argc, char **argv)
{
    screen_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    char err[SHIMMY_ERRLEN];
    note_ctx nc = {.tty = isatty(2)};
    a.p.notify = on_progress;
    a.p.notify_ctx = &nc;
    a.p.progress = nc.tty;

    campaign_manifest m;
    campaign_manifest_init(&m);
    shimmy_status st = campaign_manifest_read(a.manifest, &m, err, sizeof err);
    campaign_tally t;
    memset(&t, 0, sizeof t);
    if (st == SHIMMY_OK && !a.merge) {
        st = campaign_screen(&m, a.out, &a.p, &t, err, sizeof err);
        if (nc.line_open)
            fputs("\r\033[K", stderr);
        if (st == SHIMMY_OK || t.run > 0)
            printf("screened %zu of %zu entries%s: %zu ok, %zu failed (%zu run now, %zu "
                   "unchanged since an earlier run) in %.1f s\n",
                   t.selected, t.total, a.shard_given ? " (this shard)" : "", t.ok, t.failed,
                   t.run, t.reused, t.elapsed_s);
    }
    size_t failed = t.failed, total = t.selected;
    if (st == SHIMMY_OK && !a.shard_given) {
        st = campaign_merge(&m, a.out, &a.p, &t, err, sizeof err);
        failed = t.failed;
        total = t.total;
        if (st == SHIMMY_OK)
            printf("campaign: %s/campaign.csv, %s/events.csv, %s/index.html\n", a.out, a.out,
                   a.out);
        if (st == SHIMMY_OK && a.merge && t.missing > 0)
            cli_error("%zu of %zu entries have no current result (not screened yet, or "
                      "stale): see campaign.csv",
                      t.missing, t.total);
    }
    campaign_manifest_release(&m);
    if (st != SHIMMY_OK) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    if (failed > 0) {
        cli_error("%zu of %zu entries failed", failed, total);
        return CLI_EXIT_ERROR;
    }
    return CLI_EXIT_OK;
}
