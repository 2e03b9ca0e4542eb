/*
 * cmd_compare.c - `shimmy compare MEASURED SIMULATED --gear GEAR
 * [--sim-gear GEAR] -o OUTDIR [--shift S] [--force]`: a measured event
 * against a simulation of it (thesis section 6.2). Thin: each side is
 * analysed as `shimmy identify` does (a recording, or a motion file), the
 * comparison is identify/compare.h, the report report_comparison_write.
 * Everything is computed before OUTDIR is touched, so a refusal (no event
 * on one side, no overlap after the shift, incompatible gear files) leaves
 * nothing there; the outputs are written into a temporary directory beside
 * OUTDIR and put in place at the end.
 */
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "identify/compare.h"
#include "identify/identify.h"
#include "report/report.h"

#define CMD "compare"

static void print_help(void)
{
    printf(
        "Usage: shimmy compare MEASURED SIMULATED --gear GEAR [--sim-gear GEAR] -o OUTDIR\n"
        "                      [--shift S] [--force] [--reference MODEL] [--highpass HZ]\n"
        "Compares a measured landing with a simulation of it (thesis section 6.2): both\n"
        "go through the same motion and characteristics stages, each with its own gear\n"
        "file; MEASURED and SIMULATED are recordings (CSV, MAT) or motion files written by\n"
        "`shimmy motion` (road-level y_c and psi: what a simulation usually gives).\n"
        "The simulation is brought onto the measured time base (polyphase resampling) and\n"
        "shifted in time; events are paired by overlap; per pair the differences\n"
        "(simulated minus measured) of f, lambda, eta, xi, growth rate and damping ratio\n"
        "with their standard errors, per window the same against time, and the\n"
        "Sprague & Geers magnitude, phase and combined errors and the correlation of y_c\n"
        "and psi over the overlap.\n\n"
        "OUTDIR receives:\n"
        "  comparison.json      shift_s, pairs (events, differences, metrics), summary\n"
        "  differences.csv      one row per window pair\n"
        "  report.html          the report, one self-contained file\n"
        "  report.pdf           the same report, A4\n"
        "  figures/NN_name.png  every figure (150 dpi) and .svg\n\n"
        "Options:\n"
        "  --gear GEAR          gear file of the measurement (required)\n"
        "  --sim-gear GEAR      gear file of the simulation (default: --gear)\n"
        "  -o, --output OUTDIR  output directory; it must not exist or be empty\n"
        "  --shift S            time (s) added to the simulation's clock to align it\n"
        "                       with the measurement (default: automatic, from the onset\n"
        "                       of the yaw envelopes refined by cross-correlating them)\n"
        "  --force              replace the files of an existing non-empty OUTDIR\n"
        "  --reference MODEL    tyre model of the verdicts and circles (default\n"
        "                       straight_tangent)\n"
        "  --highpass HZ        motion high-pass corner for recordings\n"
        "  -h, --help           this text\n\n"
        "stdout: the shift, one line per event pair, the paths of the reports.\n"
        "Refusals (exit 1, nothing written): a side without an oscillation above the\n"
        "thresholds, no overlap after the shift, gear files whose tyre a, sigma or t_p\n"
        "differ by more than 2 %%.\n"
        "Exit status: 0 success, 1 input or processing error, 2 usage error.\n");
}

typedef struct compare_args {
    const char *measured, *simulated, *gear, *sim_gear, *out, *shift;
    int force;
    ident_analysis_params p;
    ident_compare_params cp;
} compare_args;

static int parse_args(int argc, char **argv, compare_args *a)
{
    enum { O_GEAR = 256, O_SIMGEAR, O_FORCE, O_SHIFT, O_REF, O_HP };
    static const struct option longopts[] = {{"gear", required_argument, NULL, O_GEAR},
                                             {"sim-gear", required_argument, NULL, O_SIMGEAR},
                                             {"output", required_argument, NULL, 'o'},
                                             {"force", no_argument, NULL, O_FORCE},
                                             {"shift", required_argument, NULL, O_SHIFT},
                                             {"reference", required_argument, NULL, O_REF},
                                             {"highpass", required_argument, NULL, O_HP},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    ident_analysis_params_init(&a->p);
    ident_compare_params_init(&a->cp);
    opterr = 0;
    optind = 1;
    int c, rc;
    while ((c = getopt_long(argc, argv, ":o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'h': print_help(); return CLI_EXIT_OK;
        case O_GEAR:
            if ((rc = cli_set_once(&a->gear, optarg, CMD, "--gear")) >= 0)
                return rc;
            break;
        case O_SIMGEAR:
            if ((rc = cli_set_once(&a->sim_gear, optarg, CMD, "--sim-gear")) >= 0)
                return rc;
            break;
        case 'o':
            if ((rc = cli_set_once(&a->out, optarg, CMD, "-o")) >= 0)
                return rc;
            break;
        case O_SHIFT:
            if ((rc = cli_set_once(&a->shift, optarg, CMD, "--shift")) >= 0)
                return rc;
            if (cli_parse_double(optarg, &a->cp.shift_s) != 0)
                return cli_usage_error(CMD, "--shift: '%s' is not a time in seconds", optarg);
            break;
        case O_FORCE: a->force = 1; break;
        case O_REF:
            if ((rc = cli_option_reference(CMD, optarg, &a->p)) >= 0)
                return rc;
            break;
        case O_HP:
            if ((rc = cli_option_highpass(CMD, optarg, &a->p)) >= 0)
                return rc;
            break;
        case ':': return cli_usage_error(CMD, "option '%s' needs a value", argv[optind - 1]);
        default: return cli_usage_error(CMD, "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (argc - optind != 2)
        return cli_usage_error(CMD, "expected MEASURED and SIMULATED (got %d input%s)",
                               argc - optind, argc - optind == 1 ? "" : "s");
    a->measured = argv[optind];
    a->simulated = argv[optind + 1];
    if (a->gear == NULL)
        return cli_usage_error(CMD, "--gear GEAR is required (the measurement's gear file)");
    if (a->sim_gear == NULL)
        a->sim_gear = a->gear;
    if (a->out == NULL || a->out[0] == '\0')
        return cli_usage_error(CMD, "expected -o OUTDIR");
    return -1;
}

/* ------------------------------------------------------------ a side -- */

typedef struct side {
    ingest_gear gear;
    ingest_recording rec;
    ident_analysis an;
} side;

static void side_init(side *s)
{
    ingest_gear_init(&s->gear);
    ingest_recording_init(&s->rec);
    ident_analysis_init(&s->an);
}

static void side_release(side *s)
{
    ident_analysis_release(&s->an);
    ingest_recording_release(&s->rec);
    ingest_gear_release(&s->gear);
}

/* The analysis of one side, as `shimmy identify` runs it: a motion file is
 * characterised directly, a recording goes through the motion stage. */
static shimmy_status analyse_side(const char *input, const char *gear,
                                  const ident_analysis_params *p, side *s, char *err,
                                  size_t errlen)
{
    shimmy_status st;
    if (ident_motion_file_detect(input)) {
        st = ingest_gear_read(gear, &s->gear, err, errlen);
        if (st == SHIMMY_OK)
            st = ident_motion_read(input, &s->an.motion, err, errlen);
        if (st == SHIMMY_OK &&
            (st = ident_analysis_run_motion(&s->gear, p, &s->an, err, errlen)) != SHIMMY_OK &&
            strncmp(err, gear, strlen(gear)) != 0)
            shimmy_err_prefix(err, errlen, "%s", input);
        return st;
    }
    st = cli_load_recording(input, gear, &s->gear, &s->rec, err, errlen);
    if (st == SHIMMY_OK)
        st = ident_analysis_run(&s->rec, &s->gear, p, &s->an, err, errlen);
    return st;
}

/* ------------------------------------------------------- output directory -- */
/* A temporary directory beside OUTDIR, renamed to it (absent or empty
 * OUTDIR) or whose files replace their namesakes in it (--force). */

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s != NULL)
        snprintf(s, n, "%s/%s", a, b);
    return s;
}

/* 1 non-empty directory, 0 absent or empty, -1 error (err filled). */
static int dir_state(const char *path, int *exists, char *err, size_t errlen)
{
    struct stat st;
    *exists = 0;
    if (stat(path, &st) != 0) {
        if (errno == ENOENT)
            return 0;
        shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: exists and is not a directory", path);
        return -1;
    }
    *exists = 1;
    DIR *d = opendir(path);
    if (d == NULL) {
        shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
        return -1;
    }
    int nonempty = 0;
    struct dirent *e;
    while (!nonempty && (e = readdir(d)) != NULL)
        nonempty = strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return nonempty;
}

static char *make_temp_dir(const char *out, char *err, size_t errlen)
{
    size_t len = strlen(out);
    while (len > 1 && out[len - 1] == '/')
        len--;
    size_t n = len + 32;
    char *t = malloc(n);
    if (t == NULL) {
        shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        return NULL;
    }
    const char *slash = NULL;
    for (size_t i = 0; i < len; i++)
        if (out[i] == '/')
            slash = out + i;
    if (slash != NULL)
        snprintf(t, n, "%.*s/.%.*s.tmpXXXXXX", (int)(slash - out), out,
                 (int)(len - (size_t)(slash + 1 - out)), slash + 1);
    else
        snprintf(t, n, ".%.*s.tmpXXXXXX", (int)len, out);
    if (slash == out) /* "/name" */
        snprintf(t, n, "/.%.*s.tmpXXXXXX", (int)(len - 1), out + 1);
    for (char *q = t + 1; *q; q++) { /* the parents, as mkdir -p */
        if (*q != '/')
            continue;
        *q = '\0';
        mkdir(t, 0777);
        *q = '/';
    }
    if (mkdtemp(t) == NULL) {
        shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                    "%s: cannot create a temporary directory beside it: %s", out,
                    strerror(errno));
        free(t);
        return NULL;
    }
    mode_t mask = umask(0);
    umask(mask);
    chmod(t, 0777 & ~mask);
    return t;
}

/* Applies fn to every file of dir and dir/figures (relative names). */
static shimmy_status each_file(const char *dir, shimmy_status (*fn)(const char *rel, void *),
                               void *ctx)
{
    shimmy_status st = SHIMMY_OK;
    for (int level = 0; level < 2 && st == SHIMMY_OK; level++) {
        char *d = level ? join(dir, "figures") : shimmy_strdup(dir);
        DIR *h = d ? opendir(d) : NULL;
        struct dirent *e;
        while (h != NULL && st == SHIMMY_OK && (e = readdir(h)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0 ||
                (level == 0 && strcmp(e->d_name, "figures") == 0))
                continue;
            char *rel = level ? join("figures", e->d_name) : shimmy_strdup(e->d_name);
            st = rel ? fn(rel, ctx) : SHIMMY_ERR_NOMEM;
            free(rel);
        }
        if (h != NULL)
            closedir(h);
        free(d);
    }
    return st;
}

typedef struct move_ctx {
    const char *from, *to;
    char *err;
    size_t errlen;
} move_ctx;

static shimmy_status move_one(const char *rel, void *vctx)
{
    move_ctx *c = vctx;
    char *a = join(c->from, rel), *b = join(c->to, rel);
    shimmy_status st = SHIMMY_OK;
    if (a == NULL || b == NULL)
        st = shimmy_errf(c->err, c->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    else if (c->to != NULL && rename(a, b) != 0)
        st = shimmy_errf(c->err, c->errlen, SHIMMY_ERR_IO, "%s: cannot replace: %s", b,
                         strerror(errno));
    free(a);
    free(b);
    return st;
}

static shimmy_status unlink_one(const char *rel, void *vdir)
{
    char *p = join(vdir, rel);
    if (p != NULL)
        unlink(p);
    free(p);
    return SHIMMY_OK;
}

static void remove_tree(const char *dir)
{
    each_file(dir, unlink_one, (void *)dir);
    char *f = join(dir, "figures");
    if (f != NULL)
        rmdir(f);
    free(f);
    rmdir(dir);
}

/* Puts tmp in place as out. */
static shimmy_status install(const char *tmp, const char *out, int exists, char *err,
                             size_t errlen)
{
    if (!exists && rename(tmp, out) == 0)
        return SHIMMY_OK;
    if (!exists && errno != EEXIST && errno != ENOTEMPTY)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create: %s", out,
                           strerror(errno));
    char *of = join(out, "figures");
    if (of == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    shimmy_status st = SHIMMY_OK;
    if (mkdir(of, 0777) != 0 && errno != EEXIST)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: %s", of, strerror(errno));
    free(of);
    move_ctx c = {tmp, out, err, errlen};
    if (st == SHIMMY_OK)
        st = each_file(tmp, move_one, &c);
    return st;
}

/* ------------------------------------------------------------ outputs -- */

static void comparison_date(char *buf, size_t len)
{
    const char *e = getenv("SOURCE_DATE_EPOCH");
    time_t t = time(NULL);
    if (e != NULL && e[0] != '\0') {
        char *end = NULL;
        long long v = strtoll(e, &end, 10);
        if (end != e && *end == '\0' && v >= 0)
            t = (time_t)v;
    }
    struct tm tm;
    if (gmtime_r(&t, &tm) == NULL || strftime(buf, len, "%Y-%m-%d %H:%M UTC", &tm) == 0)
        snprintf(buf, len, "unknown");
}

static void progress(const char *what, double fraction)
{
    (void)what;
    shimmy_progress("compare", 0.5 + 0.5 * fraction);
}

static shimmy_status write_outputs(const compare_args *a, const side *m, const side *s,
                                   const ident_comparison *c, const char *dir, char *err,
                                   size_t errlen)
{
    char *p = join(dir, "comparison.json");
    json_t *root = ident_compare_json(c, &m->an, &s->an, a->measured, a->gear, a->simulated,
                                      a->sim_gear);
    shimmy_status st;
    if (p == NULL || root == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    else {
        char date[64];
        comparison_date(date, sizeof date);
        json_object_set_new(root, "comparison_date", json_string(date));
        st = cli_write_json(root, p, err, errlen);
    }
    json_decref(root);
    free(p);
    if (st != SHIMMY_OK)
        return st;
    p = join(dir, "differences.csv");
    st = p ? ident_compare_write_csv(c, &m->an, &s->an, p, err, errlen)
           : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(p);
    if (st != SHIMMY_OK)
        return st;
    char date[64];
    comparison_date(date, sizeof date);
    static const char *const files[] = {"comparison.json", "differences.csv"};
    report_comparison in = {
        .measured_path = a->measured,
        .measured_gear = a->gear,
        .simulated_path = a->simulated,
        .simulated_gear = a->sim_gear,
        .date = date,
        .measured = &m->an,
        .simulated = &s->an,
        .cmp = c,
        .files = files,
        .nfiles = 2,
        .progress = progress,
    };
    return report_comparison_write(&in, dir, err, errlen);
}

static void print_result(const ident_comparison *c, const side *m, const side *s,
                         const char *out)
{
    printf("shift: %+.4f s (%s)\n", c->shift_s, c->align.automatic ? "automatic" : "given");
    for (size_t k = 0; k < c->n_pairs; k++) {
        const ident_compare_pair *pr = &c->pairs[k];
        const ident_char_event *em = &m->an.result.events[pr->measured];
        const ident_char_event *es = &s->an.result.events[pr->simulated];
        printf("pair %zu: measured event %zu (%.2f-%.2f s) ~ simulated event %zu "
               "(%.2f-%.2f s): df %+.2f %%, dlambda %+.2f %%, deta %+.2f %%, dxi %+.1f deg, "
               "dgrowth %+.2f 1/s; S&G psi %.3f, y_c %.3f\n",
               k + 1, pr->measured + 1, em->t_start_s, em->t_end_s, pr->simulated + 1,
               es->t_start_s + c->shift_s, es->t_end_s + c->shift_s, pr->d.f_pct.value,
               pr->d.lambda_pct.value, pr->d.eta_pct.value, pr->d.xi_deg.value,
               pr->d.growth_per_s.value, pr->psi.combined, pr->y_c.combined);
    }
    size_t n = strlen(out);
    while (n > 1 && out[n - 1] == '/')
        n--;
    printf("report: %.*s/report.html\n", (int)n, out);
    printf("report: %.*s/report.pdf\n", (int)n, out);
}

int cli_cmd_compare(int argc, char **argv)
{
    compare_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    char err[SHIMMY_ERRLEN];
    int exists = 0;
    int state = dir_state(a.out, &exists, err, sizeof err);
    if (state < 0) {
        cli_error("%s", err);
        return CLI_EXIT_ERROR;
    }
    if (state == 1 && !a.force) {
        cli_error("%s: exists and is not empty: give --force to replace the comparison in it",
                  a.out);
        return CLI_EXIT_ERROR;
    }
    side m, s;
    side_init(&m);
    side_init(&s);
    ident_comparison c;
    ident_comparison_init(&c);
    char *tmp = NULL;
    shimmy_progress("compare", 0.0);
    shimmy_status st = analyse_side(a.measured, a.gear, &a.p, &m, err, sizeof err);
    if (st == SHIMMY_OK) {
        shimmy_progress("compare", 0.25);
        st = analyse_side(a.simulated, a.sim_gear, &a.p, &s, err, sizeof err);
    }
    if (st == SHIMMY_OK) {
        shimmy_progress("compare", 0.45);
        st = ident_compare(&m.an, &s.an, &a.cp, &c, NULL, err, sizeof err);
    }
    if (st == SHIMMY_OK && (tmp = make_temp_dir(a.out, err, sizeof err)) == NULL)
        st = SHIMMY_ERR_IO;
    if (st == SHIMMY_OK)
        st = write_outputs(&a, &m, &s, &c, tmp, err, sizeof err);
    if (st == SHIMMY_OK)
        st = install(tmp, a.out, exists, err, sizeof err);
    if (tmp != NULL) {
        remove_tree(tmp); /* gone already when renamed into place */
        free(tmp);
    }
    shimmy_progress_done("compare");
    if (st == SHIMMY_OK)
        print_result(&c, &m, &s, a.out);
    else
        cli_error("%s", err);
    ident_comparison_release(&c);
    side_release(&m);
    side_release(&s);
    return cli_exit_for(st);
}
