/* cmd_analyse.c - `shimmy analyse RECORDING --gear GEAR -o OUTDIR [--force]`:
 * the whole investigation (ingest, axle motion, characteristics, energy
 * judgement, verdict) and its report: report.html, report.pdf, the figures
 * (PNG and SVG), characteristics.csv, motion.mat and summary.json in OUTDIR.
 *
 * Atomicity: everything is built in a temporary directory beside OUTDIR
 * (".OUTDIR.tmpXXXXXX"); when OUTDIR does not exist it is renamed into
 * place in one step, else (empty, or --force) each file is renamed over its
 * old version, stale figures of an earlier run are removed, and the
 * temporary directory goes. A failure leaves OUTDIR as it was. */
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "identify/identify.h"
#include "model/gear.h"
#include "report/report.h"

#define CMD "analyse"

static void print_help(void)
{
    ident_analysis_params p;
    ident_analysis_params_init(&p);
    printf(
        "Usage: shimmy analyse RECORDING --gear GEAR -o OUTDIR [--force] [options]\n"
        "Runs the whole investigation of a landing recording (CSV or MAT): axle motion\n"
        "from the accelerometers (thesis section 6.1), shimmy characteristics per window,\n"
        "events, the energy judgement with the W = 0 circles of the tyre models\n"
        "(section 2.3) and the verdict, and writes the investigation report.\n\n"
        "OUTDIR receives:\n"
        "  report.html          the report, one self-contained file (inline SVG figures)\n"
        "  report.pdf           the same report, A4\n"
        "  figures/NN_name.png  every figure (150 dpi) and .svg\n"
        "  characteristics.csv  one row per analysis window (as `shimmy identify`)\n"
        "  motion.mat           the axle motion (as `shimmy motion`), MAT v5\n"
        "  summary.json         events, verdicts, reasons, landing events, settings\n\n"
        "Options:\n"
        "  --gear GEAR          gear file (required): channels, layout, tyre a, sigma, t_p\n"
        "  -o, --output OUTDIR  output directory; it must not exist or be empty\n"
        "  --force              write into an existing non-empty OUTDIR (its report\n"
        "                       files are replaced, other files are left alone)\n"
        "  --reference MODEL    tyre model of the verdict (default straight_tangent)\n"
        "  --highpass HZ        motion high-pass corner (default %g Hz; below the band's\n"
        "                       lower edge)\n"
        "  --window-cycles N    window length in cycles of the dominant frequency (%g)\n"
        "  --hop-cycles N       hop between windows in cycles (%g)\n"
        "  --band LO,HI         shimmy band in Hz (%g,%g)\n"
        "  --from T, --to T     analyse only the recording's samples from T to T (s)\n"
        "  --model MODEL.ini    a gear model (see `shimmy stability`): its modes at the\n"
        "                       main event's speed join the event's stability-circle\n"
        "                       figure and a table \"predicted against measured\"\n"
        "Every option may be given once.\n"
        "  -h, --help           this text\n\n"
        "stdout: one line per event, the verdict, and the paths of report.html and\n"
        "report.pdf. Progress goes to stderr when it is a terminal.\n"
        "Exit status: 0 success (whatever the verdict), 1 input or processing error,\n"
        "2 usage error.\n",
        p.motion.highpass_hz, p.chr.window_cycles, p.chr.hop_cycles, p.chr.fit.band_lo_hz,
        p.chr.fit.band_hi_hz);
}

typedef struct analyse_args {
    const char *input, *gear, *out, *model;
    int force;
    double range[2]; /* --from, --to (s), NAN: open */
    cli_provenance pv; /* command line, input hashes */
    ident_analysis_params p;
} analyse_args;

static int parse_args(int argc, char **argv, analyse_args *a)
{
    enum { O_GEAR = 256, O_FORCE, O_MODEL };
    static const struct option longopts[] = {{"gear", required_argument, NULL, O_GEAR},
                                             {"output", required_argument, NULL, 'o'},
                                             {"force", no_argument, NULL, O_FORCE},
                                             CLI_ANALYSIS_LONGOPTS,
                                             {"model", required_argument, NULL, O_MODEL},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    ident_analysis_params_init(&a->p);
    a->range[0] = a->range[1] = NAN;
    unsigned seen = 0;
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
        case 'o':
            if ((rc = cli_set_once(&a->out, optarg, CMD, "-o")) >= 0)
                return rc;
            break;
        case O_FORCE:
            if (a->force)
                return cli_usage_error(CMD, "--force given twice");
            a->force = 1;
            break;
        case CLI_OPT_REFERENCE:
        case CLI_OPT_HIGHPASS:
        case CLI_OPT_WINDOW_CYCLES:
        case CLI_OPT_HOP_CYCLES:
        case CLI_OPT_BAND:
        case CLI_OPT_FROM:
        case CLI_OPT_TO:
            if ((rc = cli_option_analysis(CMD, c, optarg, &a->p, a->range, &seen)) >= 0)
                return rc;
            break;
        case O_MODEL:
            if ((rc = cli_set_once(&a->model, optarg, CMD, "--model")) >= 0)
                return rc;
            break;
        case ':': return cli_usage_error(CMD, "option '%s' needs a value", argv[optind - 1]);
        default: return cli_usage_error(CMD, "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind >= argc)
        return cli_usage_error(CMD, "expected one RECORDING");
    if (optind + 1 < argc)
        return cli_usage_error(CMD, "expected one RECORDING, got '%s' and '%s'", argv[optind],
                               argv[optind + 1]);
    a->input = argv[optind];
    if (a->gear == NULL)
        return cli_usage_error(CMD, "--gear GEAR is required (channels and tyre parameters)");
    if (a->out == NULL || a->out[0] == '\0')
        return cli_usage_error(CMD, "expected -o OUTDIR");
    return cli_check_highpass_band(CMD, &a->p);
}

/* ------------------------------------------------------- directories -- */

/* 1: exists as a non-empty directory, 0: absent or empty directory, -1:
 * error (message in err: not a directory, unreadable). */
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

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s != NULL)
        snprintf(s, n, "%s/%s", a, b);
    return s;
}

/* Creates the directories of path (like mkdir -p); 0 on success. */
static int mkdir_parents(char *path)
{
    for (char *p = path + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        int bad = mkdir(path, 0777) != 0 && errno != EEXIST;
        *p = '/';
        if (bad)
            return -1;
    }
    return 0;
}

/* The temporary sibling of out: "<parent>/.<base>.tmpXXXXXX" (created, and
 * the parent directories with it). */
static char *make_temp_dir(const char *out, char *err, size_t errlen)
{
    size_t len = strlen(out);
    while (len > 1 && out[len - 1] == '/')
        len--;
    const char *slash = NULL;
    for (size_t i = 0; i < len; i++)
        if (out[i] == '/')
            slash = out + i;
    size_t dlen = slash ? (size_t)(slash - out) : 0;
    const char *base = slash ? slash + 1 : out;
    size_t blen = len - (size_t)(base - out);
    size_t n = dlen + blen + 32;
    char *t = malloc(n);
    if (t == NULL) {
        shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        return NULL;
    }
    if (slash)
        snprintf(t, n, "%.*s/.%.*s.tmpXXXXXX", (int)(dlen ? dlen : 1), dlen ? out : "/",
                 (int)blen, base);
    else
        snprintf(t, n, ".%.*s.tmpXXXXXX", (int)blen, base);
    if (mkdir_parents(t) != 0 || mkdtemp(t) == NULL) {
        shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create a temporary directory "
                                                 "beside it: %s",
                    out, strerror(errno));
        free(t);
        return NULL;
    }
    /* mkdtemp makes it private; the report gets the usual permissions */
    mode_t mask = umask(0);
    umask(mask);
    chmod(t, 0777 & ~mask);
    return t;
}

/* Removes the files of dir and dir/figures (what this command wrote), then
 * the directories. */
static void remove_tree(const char *dir)
{
    for (int level = 1; level >= 0; level--) {
        char *d = level ? join(dir, "figures") : shimmy_strdup(dir);
        if (d == NULL)
            return;
        DIR *h = opendir(d);
        if (h != NULL) {
            struct dirent *e;
            while ((e = readdir(h)) != NULL) {
                if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                    continue;
                char *f = join(d, e->d_name);
                if (f != NULL && !(level == 0 && strcmp(e->d_name, "figures") == 0))
                    unlink(f);
                free(f);
            }
            closedir(h);
        }
        rmdir(d);
        free(d);
    }
}

static int is_figure_name(const char *s)
{
    size_t n = strlen(s);
    return n > 7 && s[0] >= '0' && s[0] <= '9' && s[1] >= '0' && s[1] <= '9' && s[2] == '_' &&
           (strcmp(s + n - 4, ".png") == 0 || strcmp(s + n - 4, ".svg") == 0);
}

#define MAX_FIGURE_FILES 256

/* The figure files in dir (sorted, owned strings); returns the count. */
static size_t figure_names(const char *dir, char **names)
{
    DIR *h = opendir(dir);
    size_t n = 0;
    if (h == NULL)
        return 0;
    struct dirent *e;
    while ((e = readdir(h)) != NULL && n < MAX_FIGURE_FILES)
        if (is_figure_name(e->d_name) && (names[n] = shimmy_strdup(e->d_name)) != NULL)
            n++;
    closedir(h);
    return n;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Moves every file of tmp (and tmp/figures) over its namesake in out, then
 * removes the figures of an earlier run that this one did not write. */
static shimmy_status install_into(const char *tmp, const char *out, char *err, size_t errlen)
{
    shimmy_status st = SHIMMY_OK;
    char *tf = join(tmp, "figures"), *of = join(out, "figures");
    char *fresh[MAX_FIGURE_FILES];
    size_t nfresh = tf ? figure_names(tf, fresh) : 0;
    qsort(fresh, nfresh, sizeof fresh[0], cmp_str);
    if (tf == NULL || of == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    else if (mkdir(of, 0777) != 0 && errno != EEXIST)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: %s", of, strerror(errno));
    for (int level = 1; level >= 0 && st == SHIMMY_OK; level--) {
        const char *src = level ? tf : tmp, *dst = level ? of : out;
        DIR *h = opendir(src);
        if (h == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: %s", src, strerror(errno));
            break;
        }
        struct dirent *e;
        while (st == SHIMMY_OK && (e = readdir(h)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0 ||
                (level == 0 && strcmp(e->d_name, "figures") == 0))
                continue;
            char *a = join(src, e->d_name), *b = join(dst, e->d_name);
            if (a == NULL || b == NULL)
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            else if (rename(a, b) != 0)
                st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot replace: %s", b,
                                 strerror(errno));
            free(a);
            free(b);
        }
        closedir(h);
    }
    if (st == SHIMMY_OK) {
        char *old[MAX_FIGURE_FILES];
        size_t nold = figure_names(of, old);
        for (size_t i = 0; i < nold; i++) {
            const char *key = old[i];
            if (bsearch(&key, fresh, nfresh, sizeof fresh[0], cmp_str) == NULL) {
                char *f = join(of, old[i]);
                if (f != NULL)
                    unlink(f);
                free(f);
            }
            free(old[i]);
        }
    }
    for (size_t i = 0; i < nfresh; i++)
        free(fresh[i]);
    free(tf);
    free(of);
    return st;
}

/* ------------------------------------------------------------ output -- */

static json_t *num_or_null(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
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
    json_object_set_new(o, "t_touchdown_s", num_or_null(L->t_touchdown_s));
    json_object_set_new(o, "touchdown_by",
                        L->touchdown_by[0] ? json_string(L->touchdown_by) : json_null());
    json_object_set_new(o, "on_ground_at_start", json_boolean(L->on_ground_at_start));
    for (size_t k = 0; k < L->n_contacts; k++)
        json_array_append_new(contacts, json_pack("{s:o, s:o}", "t_contact_s",
                                                  num_or_null(L->t_contact_s[k]),
                                                  "t_liftoff_s", num_or_null(L->t_liftoff_s[k])));
    json_object_set_new(o, "contacts", contacts);
    const char *names = m->settings.wheels;
    for (size_t k = 0; k < L->n_wheels; k++) {
        char name[128];
        const char *s = names;
        for (size_t i = 0; i < k && s != NULL; i++)
            if ((s = strstr(s, ", ")) != NULL)
                s += 2;
        if (s == NULL)
            snprintf(name, sizeof name, "wheel_%zu", k + 1);
        else
            snprintf(name, sizeof name, "%.*s", (int)strcspn(s, ","), s);
        json_object_set_new(spin, name, num_or_null(L->t_spinup_s[k]));
    }
    json_object_set_new(o, "t_spinup_s", spin);
    json_object_set_new(set, "strut_threshold_m", json_real(lp->strut_threshold_m));
    json_object_set_new(set, "min_air_s", json_real(lp->min_air_s));
    json_object_set_new(set, "wheel_fraction", json_real(lp->wheel_fraction));
    json_object_set_new(set, "spinup_fraction", json_real(lp->spinup_fraction));
    json_object_set_new(set, "hold_s", json_real(lp->hold_s));
    json_object_set_new(set, "v_min_mps", json_real(lp->v_min_mps));
    json_object_set_new(o, "settings", set);
    return o;
}

/* The report's files, for summary.json: report.html, report.pdf and the
 * figures in order. */
static json_t *files_json(const char *tmp)
{
    json_t *o = json_pack("{s:s, s:s}", "html", "report.html", "pdf", "report.pdf");
    json_t *figs = json_array();
    char *fd = join(tmp, "figures");
    char *names[MAX_FIGURE_FILES];
    size_t n = fd ? figure_names(fd, names) : 0;
    free(fd);
    qsort(names, n, sizeof names[0], cmp_str);
    for (size_t i = 0; i < n; i++) {
        char p[300];
        snprintf(p, sizeof p, "figures/%s", names[i]);
        json_array_append_new(figs, json_string(p));
        free(names[i]);
    }
    if (o == NULL || figs == NULL) {
        json_decref(o);
        json_decref(figs);
        return NULL;
    }
    json_object_set_new(o, "figures", figs);
    json_object_set_new(o, "characteristics", json_string("characteristics.csv"));
    json_object_set_new(o, "motion", json_string("motion.mat"));
    return o;
}

static void analysis_date(char *buf, size_t len)
{
    /* SOURCE_DATE_EPOCH (reproducible builds' convention) fixes the date. */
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
    shimmy_progress("analyse", 0.3 + 0.7 * fraction);
}

typedef struct run {
    ingest_gear gear;
    ingest_recording rec;
    ident_analysis an;
    ingest_time_result *time;
    ingest_channel_stats *stats;
    ident_landing landing;
    ident_landing_params lp;
    model_gear model;                          /* --model, when given */
    model_gear_mode modes[MODEL_GEAR_MAX_N];   /* its modes at the main event's speed */
    size_t n_modes;
    int has_modes;
    double model_v_mps;
} run;

static shimmy_status analyse(const analyse_args *a, run *r, char *err, size_t errlen)
{
    shimmy_progress("analyse", 0.0);
    shimmy_status st;
    if (a->model != NULL && (st = model_gear_read(a->model, NULL, 0, &r->model, err, errlen)))
        return st;
    st = cli_load_recording_range(a->input, a->gear, a->range[0], a->range[1], &r->gear,
                                  &r->rec, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    shimmy_progress("analyse", 0.1);
    st = ident_analysis_run(&r->rec, &r->gear, &a->p, &r->an, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    shimmy_progress("analyse", 0.25);
    size_t nt = r->rec.n_timebases, nc = r->rec.n_channels;
    r->time = calloc(nt ? nt : 1, sizeof *r->time);
    r->stats = calloc(nc ? nc : 1, sizeof *r->stats);
    if (r->time == NULL || r->stats == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < nt; i++) {
        st = ingest_check_timebase(&r->rec.timebases[i], NULL, &r->time[i], err, errlen);
        if (st != SHIMMY_OK) {
            shimmy_err_prefix(err, errlen, "%s", a->input);
            return st;
        }
    }
    for (size_t c = 0; c < nc; c++) {
        ingest_channel *ch = &r->rec.channels[c];
        st = ingest_channel_stats_compute(&r->rec, ch, NULL, &r->time[ch->timebase],
                                          &r->stats[c], err, errlen);
        if (st != SHIMMY_OK)
            return st;
    }
    long me = report_analysis_main_event(&r->an.result);
    if (a->model != NULL && me >= 0 && r->an.result.events[me].v_mps.median > 0) {
        r->model_v_mps = r->an.result.events[me].v_mps.median;
        st = model_gear_modes(&r->model, r->model_v_mps, r->modes, &r->n_modes, err, errlen);
        if (st != SHIMMY_OK) {
            shimmy_err_prefix(err, errlen, "%s at %.2f m/s", a->model, r->model_v_mps);
            return st;
        }
        r->has_modes = 1;
    }
    ident_landing_params_init(&r->lp);
    return ident_landing_from_motion(&r->an.motion, r->gear.rolling_radius_m, &r->lp,
                                     &r->landing, err, errlen);
}

static shimmy_status write_outputs(const analyse_args *a, run *r, const char *tmp, char *err,
                                   size_t errlen)
{
    char *p = join(tmp, "characteristics.csv");
    shimmy_status st = p ? ident_char_write_csv(&r->an.result, p, err, errlen)
                         : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(p);
    if (st != SHIMMY_OK)
        return st;
    p = join(tmp, "motion.mat");
    st = p ? ident_motion_write(&r->an.motion, p, err, errlen)
           : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(p);
    if (st != SHIMMY_OK)
        return st;

    char date[64];
    analysis_date(date, sizeof date);
    static const char *const files[] = {"characteristics.csv", "motion.mat", "summary.json"};
    report_analysis in = {
        .recording_path = a->input,
        .gear_path = a->gear,
        .date = date,
        .rec = &r->rec,
        .gear = &r->gear,
        .stats = r->stats,
        .time = r->time,
        .an = &r->an,
        .landing = &r->landing,
        .landing_params = &r->lp,
        .files = files,
        .nfiles = 3,
        .progress = progress,
        .command_line = a->pv.command_line,
        .recording_sha256 = a->pv.recording_sha256,
        .gear_sha256 = a->pv.gear_sha256,
    };
    report_prediction pred = {a->model, NAN, r->modes, 0};
    if (a->model != NULL && r->has_modes) {
        pred.v_mps = r->model_v_mps;
        pred.n_modes = r->n_modes;
        in.prediction = &pred;
    }
    st = report_analysis_write(&in, NULL, tmp, err, errlen);
    if (st != SHIMMY_OK)
        return st;

    json_t *root = ident_analysis_summary_json(&r->an, a->input, a->gear);
    if (root != NULL)
        cli_provenance_json(root, &a->pv, &r->gear);
    json_t *land = landing_json(&r->landing, &r->lp, &r->an.motion);
    json_t *rep = files_json(tmp);
    if (root == NULL || land == NULL || rep == NULL) {
        json_decref(root);
        json_decref(land);
        json_decref(rep);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    json_object_set_new(root, "landing", land);
    json_object_set_new(root, "report", rep);
    json_object_set_new(root, "analysis_date", json_string(date));
    p = join(tmp, "summary.json");
    st = p ? cli_write_json(root, p, err, errlen)
           : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(p);
    json_decref(root);
    return st;
}

static void print_result(const ident_char_result *r, const run *rn, const char *out)
{
    for (size_t e = 0; e < r->n_events; e++) {
        const ident_char_event *ev = &r->events[e];
        printf("event %zu: %.2f-%.2f s: %s (f %.2f Hz, lambda %.2f m = %.1fa, eta %.3f m, "
               "xi %.0f deg, growth %+.2f 1/s)\n",
               e + 1, ev->t_start_s, ev->t_end_s, ident_verdict_name(ev->verdict),
               ev->f_hz.median, ev->lambda_m.median, ev->lambda_over_a.median,
               ev->eta_m.median, ev->xi_deg.median, ev->growth_per_s);
        if (isfinite(ev->peak_psi_rad)) {
            printf("  peak yaw %.2f deg at %.2f s", ev->peak_psi_rad * 180.0 / M_PI,
                   ev->t_peak_psi_s);
            if (isfinite(ev->peak_y_c_m))
                printf("; peak y_c %.1f mm at %.2f s", 1e3 * ev->peak_y_c_m, ev->t_peak_y_c_s);
            printf("%s\n", ev->yaw_only_windows ? "; yaw only (lateral invalid) in part" : "");
        }
        if (ev->decay_of >= 0)
            printf("  the decay of event %ld, not a new occurrence\n", ev->decay_of + 1);
    }
    printf("verdict: %s\n", ident_verdict_name(r->verdict));
    for (size_t k = 0, j = 0; rn->has_modes && k < rn->n_modes; k++)
        if (rn->modes[k].im > 0)
            printf("model mode %zu at %.2f m/s: f %.2f Hz, damping %.2f %%, eta %.3f m, xi %.0f "
                   "deg, lambda %.2f m\n",
                   ++j, rn->model_v_mps, rn->modes[k].freq_hz, 100 * rn->modes[k].damping,
                   rn->modes[k].eta_m, rn->modes[k].xi_deg, rn->modes[k].wavelength_m);
    size_t n = strlen(out);
    while (n > 1 && out[n - 1] == '/')
        n--;
    printf("report: %.*s/report.html\n", (int)n, out);
    printf("report: %.*s/report.pdf\n", (int)n, out);
}

int cli_cmd_analyse(int argc, char **argv)
{
    analyse_args a;
    cli_provenance pv;
    cli_provenance_command(argc, argv, &pv); /* before getopt reorders argv */
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    a.pv = pv;
    char err[SHIMMY_ERRLEN];
    if (cli_provenance_hash(&a.pv, a.input, a.gear, err, sizeof err) !=
        SHIMMY_OK) {
        cli_error("%s", err);
        return CLI_EXIT_ERROR;
    }
    int exists = 0;
    int state = dir_state(a.out, &exists, err, sizeof err);
    if (state < 0) {
        cli_error("%s", err);
        return CLI_EXIT_ERROR;
    }
    if (state == 1 && !a.force) {
        cli_error("%s: exists and is not empty: give --force to replace the report in it",
                  a.out);
        return CLI_EXIT_ERROR;
    }

    run r;
    memset(&r, 0, sizeof r);
    ingest_gear_init(&r.gear);
    ingest_recording_init(&r.rec);
    ident_analysis_init(&r.an);
    model_gear_init(&r.model);
    char *tmp = NULL;
    shimmy_status st = analyse(&a, &r, err, sizeof err);
    if (st == SHIMMY_OK && (tmp = make_temp_dir(a.out, err, sizeof err)) == NULL)
        st = SHIMMY_ERR_IO;
    if (st == SHIMMY_OK)
        st = write_outputs(&a, &r, tmp, err, sizeof err);
    if (st == SHIMMY_OK) {
        if (!exists && rename(tmp, a.out) == 0) {
            free(tmp);
            tmp = NULL;
        } else if (!exists && errno != EEXIST && errno != ENOTEMPTY)
            st = shimmy_errf(err, sizeof err, SHIMMY_ERR_IO, "%s: cannot create: %s", a.out,
                             strerror(errno));
        else
            st = install_into(tmp, a.out, err, sizeof err);
    }
    if (tmp != NULL) {
        remove_tree(tmp);
        free(tmp);
    }
    shimmy_progress_done("analyse");
    if (st == SHIMMY_OK) {
        print_result(&r.an.result, &r, a.out);
        cli_print_plausibility(stdout, &r.an.plaus);
    }
    else
        cli_error("%s", err);
    free(r.time);
    free(r.stats);
    ident_analysis_release(&r.an);
    ingest_recording_release(&r.rec);
    ingest_gear_release(&r.gear);
    model_gear_release(&r.model);
    return cli_exit_for(st);
}
