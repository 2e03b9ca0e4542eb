/* cmd_screen.c - `shimmy screen MANIFEST.csv -o CAMPAIGN_DIR [-j N]
 * [--shard K/N] [--merge] [--report]`: every landing of a campaign screened
 * unattended (campaign/campaign.h). */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "campaign/campaign.h"
#include "cli/cli.h"

#define CMD "screen"

static void print_help(void)
{
    campaign_params p;
    campaign_params_init(&p);
    printf(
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
        "Options:\n"
        "  -o, --output DIR     campaign directory (created; reused to resume)\n"
        "  -j, --jobs N         worker processes (default: the online cores, here %u)\n"
        "  --shard K/N          screen only entries i with i %% N == K (0 <= K < N), for\n"
        "                       GNU parallel or a Slurm job array; writes no tables\n"
        "  --merge              build campaign.csv, events.csv and index.html from the\n"
        "                       stored results (after the shards), screening nothing\n"
        "  --report             the full investigation report per entry (slower)\n"
        "  --timeout S          wall-clock limit per entry in s (default %g)\n"
        "  --memory MB          address-space limit per worker in MiB, 0 = none\n"
        "                       (default %g)\n"
        "  --retry-errors       run failed entries again even if their inputs are\n"
        "                       unchanged (a timeout on a busy machine, say)\n"
        "  --reference MODEL    tyre model of the verdict (default straight_tangent)\n"
        "  --highpass HZ        motion high-pass corner (default %g Hz)\n"
        "  -h, --help           this text\n\n"
        "Progress (done, failed, remaining, rate, time left) goes to stderr when it is\n"
        "a terminal; every failed entry is named on stderr.\n"
        "Exit status: 0 every entry ok, 1 some entries failed (\"3 of 19 entries\n"
        "failed\") or an input error, 2 usage error.\n",
        p.jobs, p.timeout_s, p.memory_mb, p.analysis.motion.highpass_hz);
}

typedef struct screen_args {
    const char *manifest, *out;
    int merge;
    int shard_given;
    campaign_params p;
} screen_args;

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

static int parse_shard(const char *s, unsigned *k, unsigned *n)
{
    const char *slash = strchr(s, '/');
    char buf[32];
    if (slash == NULL || (size_t)(slash - s) >= sizeof buf)
        return -1;
    memcpy(buf, s, (size_t)(slash - s));
    buf[slash - s] = '\0';
    if (parse_unsigned(buf, 0, 1000000, k) != 0 || parse_unsigned(slash + 1, 1, 1000000, n) != 0)
        return -1;
    return *k < *n ? 0 : -1;
}

static int parse_args(int argc, char **argv, screen_args *a)
{
    enum { O_SHARD = 256, O_MERGE, O_REPORT, O_TIMEOUT, O_MEMORY, O_RETRY, O_REF, O_HP };
    static const struct option longopts[] = {{"output", required_argument, NULL, 'o'},
                                             {"jobs", required_argument, NULL, 'j'},
                                             {"shard", required_argument, NULL, O_SHARD},
                                             {"merge", no_argument, NULL, O_MERGE},
                                             {"report", no_argument, NULL, O_REPORT},
                                             {"timeout", required_argument, NULL, O_TIMEOUT},
                                             {"memory", required_argument, NULL, O_MEMORY},
                                             {"retry-errors", no_argument, NULL, O_RETRY},
                                             {"reference", required_argument, NULL, O_REF},
                                             {"highpass", required_argument, NULL, O_HP},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    campaign_params_init(&a->p);
    opterr = 0;
    optind = 1;
    int c, rc;
    while ((c = getopt_long(argc, argv, ":o:j:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'h': print_help(); return CLI_EXIT_OK;
        case 'o':
            if ((rc = cli_set_once(&a->out, optarg, CMD, "-o")) >= 0)
                return rc;
            break;
        case 'j':
            if (parse_unsigned(optarg, 1, 1024, &a->p.jobs) != 0)
                return cli_usage_error(CMD, "-j: '%s' is not a whole number 1..1024", optarg);
            break;
        case O_SHARD:
            if (a->shard_given)
                return cli_usage_error(CMD, "--shard given twice");
            if (parse_shard(optarg, &a->p.shard_k, &a->p.shard_n) != 0)
                return cli_usage_error(CMD, "--shard: '%s' is not K/N with 0 <= K < N",
                                       optarg);
            a->shard_given = 1;
            break;
        case O_MERGE: a->merge = 1; break;
        case O_REPORT: a->p.report = 1; break;
        case O_TIMEOUT:
            if (cli_parse_double(optarg, &a->p.timeout_s) != 0 || !(a->p.timeout_s > 0))
                return cli_usage_error(CMD, "--timeout: '%s' is not a number of seconds > 0",
                                       optarg);
            break;
        case O_MEMORY:
            if (cli_parse_double(optarg, &a->p.memory_mb) != 0 || !(a->p.memory_mb >= 0))
                return cli_usage_error(CMD, "--memory: '%s' is not a number of MiB >= 0",
                                       optarg);
            break;
        case O_RETRY: a->p.retry_errors = 1; break;
        case O_REF:
            if ((rc = cli_option_reference(CMD, optarg, &a->p.analysis)) >= 0)
                return rc;
            break;
        case O_HP:
            if ((rc = cli_option_highpass(CMD, optarg, &a->p.analysis)) >= 0)
                return rc;
            break;
        case ':': return cli_usage_error(CMD, "option '%s' needs a value", argv[optind - 1]);
        default: return cli_usage_error(CMD, "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind >= argc)
        return cli_usage_error(CMD, "expected one MANIFEST.csv");
    if (optind + 1 < argc)
        return cli_usage_error(CMD, "expected one MANIFEST, got '%s' and '%s'", argv[optind],
                               argv[optind + 1]);
    a->manifest = argv[optind];
    if (a->out == NULL || a->out[0] == '\0')
        return cli_usage_error(CMD, "expected -o CAMPAIGN_DIR");
    if (a->merge && a->shard_given)
        return cli_usage_error(CMD, "--merge reads every shard's results: give it without "
                                    "--shard, after the shards have run");
    return -1;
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
