/* util.c - helpers shared by the subcommands: messages, number parsing, the
 * conversions of the shared options (cli/options.h). */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli/cli.h"
#include "common/params.h"
#include "identify/identify.h"
#include "identify/investigation.h"

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("shimmy: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "shimmy %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\nTry 'shimmy %s --help'.\n", cmd);
    va_end(ap);
    return CLI_EXIT_USAGE;
}

int cli_exit_for(shimmy_status status)
{
    return status == SHIMMY_OK ? CLI_EXIT_OK : CLI_EXIT_ERROR;
}

int cli_parse_double(const char *text, double *out)
{
    if (text == NULL || *text == '\0')
        return -1;
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int cli_parse_length(const char *text, double a_m, double *out_m)
{
    if (text == NULL || *text == '\0')
        return -1;
    size_t n = strlen(text);
    if (text[n - 1] != 'a')
        return cli_parse_double(text, out_m);
    if (!isfinite(a_m))
        return -1;
    if (n == 1) {
        *out_m = a_m;
        return 0;
    }
    char buf[64];
    if (n - 1 >= sizeof buf)
        return -1;
    memcpy(buf, text, n - 1);
    buf[n - 1] = '\0';
    double k;
    if (cli_parse_double(buf, &k) != 0)
        return -1;
    *out_m = k * a_m;
    return 0;
}

int cli_has_extension(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && strcasecmp(path + n - e, ext) == 0 && path[n - e - 1] != '/';
}

int cli_conv_reference(const char *cmd, const cli_opt *o, const char *text, void *args)
{
    ident_analysis_params *p = (ident_analysis_params *)(void *)((char *)args + o->offset);
    int m = model_tyre_model_find(text);
    if (m < 0) {
        char names[256];
        size_t len = 0;
        names[0] = '\0';
        for (int k = 0; k < MODEL_TYRE_N_MODELS && len < sizeof names; k++)
            len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", k ? ", " : "",
                                    model_tyre_model_name((model_tyre_model)k));
        return cli_usage_error(cmd, "--reference: unknown tyre model '%s' (the models: %s)",
                               text, names);
    }
    p->chr.reference = (model_tyre_model)m;
    return -1;
}

void cli_show_reference(const void *at, char *buf, size_t len)
{
    const ident_analysis_params *p = at;
    snprintf(buf, len, "%s", model_tyre_model_name(p->chr.reference));
}

static int parse_band(const char *text, double *lo, double *hi)
{
    char buf[64];
    const char *comma = strchr(text, ',');
    if (comma == NULL || (size_t)(comma - text) >= sizeof buf)
        return -1;
    memcpy(buf, text, (size_t)(comma - text));
    buf[comma - text] = '\0';
    if (cli_parse_double(buf, lo) != 0 || cli_parse_double(comma + 1, hi) != 0)
        return -1;
    return *lo > 0 && *hi > *lo ? 0 : -1;
}

int cli_conv_band(const char *cmd, const cli_opt *o, const char *text, void *args)
{
    ident_analysis_params *p = (ident_analysis_params *)(void *)((char *)args + o->offset);
    double lo, hi;
    if (parse_band(text, &lo, &hi) != 0)
        return cli_usage_error(cmd, "--band: '%s' is not LO,HI in Hz with 0 < LO < HI", text);
    p->chr.fit.band_lo_hz = lo;
    p->chr.fit.band_hi_hz = hi;
    return -1;
}

void cli_show_band(const void *at, char *buf, size_t len)
{
    const ident_analysis_params *p = at;
    snprintf(buf, len, "%g,%g", p->chr.fit.band_lo_hz, p->chr.fit.band_hi_hz);
}

int cli_check_analysis(const char *cmd, const ident_analysis_params *p)
{
    if (!(p->chr.hop_cycles <= p->chr.window_cycles))
        return cli_usage_error(cmd,
                               "--hop-cycles %g: must be at most the window (--window-cycles "
                               "%g)",
                               p->chr.hop_cycles, p->chr.window_cycles);
    double hp = p->motion.highpass_hz, lo = p->chr.fit.band_lo_hz;
    if (hp >= lo)
        return cli_usage_error(cmd,
                               "--highpass %g Hz is at or above the lower edge of the shimmy "
                               "band (%g Hz): the double integration's high-pass would remove "
                               "the oscillation the characteristics measure there (give a "
                               "corner below %g Hz, or raise --band)",
                               hp, lo, lo);
    return -1;
}

void cli_print_plausibility(FILE *fp, const ident_plaus *pl)
{
    for (size_t i = 0; i < pl->n; i++)
        if (pl->items[i].level != IDENT_PLAUS_NOTE)
            fprintf(fp, "%s: %s\n", ident_plaus_level_name(pl->items[i].level),
                    pl->items[i].text);
    for (size_t i = 0; i < pl->n; i++) {
        const ident_plaus_item *it = &pl->items[i];
        if (it->level == IDENT_PLAUS_NOTE &&
            ((strcmp(it->check, "axis") == 0 && it->channel[0] != '\0') ||
             strcmp(it->check, "frame") == 0 || strcmp(it->check, "roll") == 0))
            fprintf(fp, "check: %s\n", it->text);
    }
}

int cli_recording_arg(const char *cmd, const char *what, const char *gear_path,
                      const char *given, char *buf, size_t len, const char **out)
{
    *out = given;
    if (gear_path == NULL)
        return given != NULL ? -1 : cli_usage_error(cmd, "expected one %s", what);
    char err[SHIMMY_ERRLEN];
    ingest_gear gear;
    ingest_gear_init(&gear);
    shimmy_status st = ingest_gear_read(gear_path, &gear, err, sizeof err);
    if (st != SHIMMY_OK) {
        if (given != NULL)
            return -1; /* the load reports the gear file's error */
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    int rc = -1;
    if (gear.n_files == 0) {
        if (given == NULL)
            rc = cli_usage_error(cmd,
                                 "expected one %s (%s has no [recording] files = naming "
                                 "the parts of the recording)",
                                 what, gear_path);
    } else if (given == NULL) {
        char *p = ingest_gear_part_path(&gear, 0);
        if (p == NULL || strlen(p) >= len) {
            cli_error("%s", p == NULL ? "out of memory" : "the first part's path is too long");
            rc = CLI_EXIT_ERROR;
        } else {
            memcpy(buf, p, strlen(p) + 1);
            *out = buf;
        }
        free(p);
    } else {
        long k = strcmp(given, "-") == 0 ? -1 : ingest_gear_part_find(&gear, given);
        if (k == -2) {
            cli_error("out of memory");
            rc = CLI_EXIT_ERROR;
        } else if (k < 0) {
            char parts[512];
            size_t used = 0;
            parts[0] = '\0';
            for (size_t i = 0; i < gear.n_files && used < sizeof parts; i++)
                used += (size_t)snprintf(parts + used, sizeof parts - used, "%s%s",
                                         i ? " " : "", gear.files[i]);
            rc = cli_usage_error(cmd,
                                 "%s '%s' is not one of the parts of the recording that %s:%u "
                                 "lists ([recording] files = %s): give one of them, or no "
                                 "%s (the parts are the recording)",
                                 what, given, gear_path, gear.files_line, parts, what);
        }
    }
    ingest_gear_release(&gear);
    return rc;
}

int cli_gear_lists_parts(const char *gear_path)
{
    if (gear_path == NULL)
        return 0;
    char err[SHIMMY_ERRLEN];
    ingest_gear gear;
    ingest_gear_init(&gear);
    int n = ingest_gear_read(gear_path, &gear, err, sizeof err) == SHIMMY_OK && gear.n_files > 0;
    ingest_gear_release(&gear);
    return n;
}

/* Appends one argument, single-quoted when it holds anything a shell would
 * split or expand. */
static void append_arg(char *buf, size_t cap, size_t *len, const char *arg)
{
    int quote = arg[0] == '\0' || strpbrk(arg, " \t\n'\"\\$`*?[]{}();&|<>~#!") != NULL;
    const char *sep = *len > 0 ? " " : "";
    if (*len < cap)
        *len += (size_t)snprintf(buf + *len, cap - *len, "%s%s", sep, quote ? "'" : "");
    for (const char *c = arg; *c && *len < cap; c++) {
        if (*c == '\'' && quote)
            *len += (size_t)snprintf(buf + *len, cap - *len, "'\\''");
        else
            *len += (size_t)snprintf(buf + *len, cap - *len, "%c", *c);
    }
    if (quote && *len < cap)
        *len += (size_t)snprintf(buf + *len, cap - *len, "'");
}

void cli_provenance_command(int argc, char **argv, cli_provenance *out)
{
    memset(out, 0, sizeof *out);
    size_t len = 0;
    append_arg(out->command_line, sizeof out->command_line, &len, "shimmy");
    for (int i = 0; i < argc; i++)
        append_arg(out->command_line, sizeof out->command_line, &len, argv[i]);
}

shimmy_status cli_provenance_hash(cli_provenance *pv, const char *recording,
                                  const char *gear, char *err, size_t errlen)
{
    shimmy_status st = SHIMMY_OK;
    if (recording != NULL && strcmp(recording, "-") != 0)
        st = shimmy_sha256_file(recording, pv->recording_sha256, err, errlen);
    if (st == SHIMMY_OK && gear != NULL && strcmp(gear, "-") != 0)
        st = shimmy_sha256_file(gear, pv->gear_sha256, err, errlen);
    return st;
}

static void *hash_thread(void *arg)
{
    cli_hash_task *t = arg;
    t->st = cli_provenance_hash(t->pv, t->recording, t->gear, t->err, sizeof t->err);
    return NULL;
}

void cli_provenance_hash_begin(cli_hash_task *t, cli_provenance *pv, const char *recording,
                               const char *gear)
{
    memset(t, 0, sizeof *t);
    t->pv = pv;
    t->recording = recording;
    t->gear = gear;
    pthread_t tid;
    _Static_assert(sizeof(pthread_t) <= sizeof t->thread, "pthread_t fits");
    if (pthread_create(&tid, NULL, hash_thread, t) == 0) {
        t->started = 1;
        memcpy(&t->thread, &tid, sizeof tid);
    }
}

shimmy_status cli_provenance_hash_end(cli_hash_task *t, char *err, size_t errlen)
{
    if (t->started) {
        pthread_t tid;
        memcpy(&tid, &t->thread, sizeof tid);
        pthread_join(tid, NULL);
        t->started = 0;
    } else {
        hash_thread(t);
    }
    if (t->st != SHIMMY_OK)
        snprintf(err, errlen, "%s", t->err);
    return t->st;
}

int cli_provenance_json(json_t *root, const cli_provenance *pv, const ingest_gear *gear)
{
    return ident_provenance_json(root, pv, gear);
}
