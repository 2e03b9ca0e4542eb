/* util.c - helpers shared by the subcommands: messages, number parsing. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <jansson.h>

#include "cli/cli.h"
#include "identify/identify.h"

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

shimmy_status cli_write_json(const struct json_t *root, const char *path, char *err,
                             size_t errlen)
{
    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    /* 15 significant digits: every measured quantity is far less precise,
     * and 0.05 stays 0.05 for the reader. */
    if (json_dumpf(root, af.fp, JSON_INDENT(2) | JSON_PRESERVE_ORDER |
                                    JSON_REAL_PRECISION(15)) != 0 ||
        fputc('\n', af.fp) == EOF) {
        return shimmy_afile_fail(&af, err, errlen);
    }
    return shimmy_afile_commit(&af, err, errlen);
}

int cli_has_extension(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && strcasecmp(path + n - e, ext) == 0 && path[n - e - 1] != '/';
}

int cli_set_once(const char **slot, const char *value, const char *cmd, const char *opt)
{
    if (*slot != NULL)
        return cli_usage_error(cmd, "%s given twice", opt);
    if (*value == '\0')
        return cli_usage_error(cmd, "%s needs a value", opt);
    *slot = value;
    return -1;
}

int cli_option_reference(const char *cmd, const char *text, ident_analysis_params *p)
{
    int m = model_tyre_model_find(text);
    if (m < 0)
        return cli_usage_error(cmd, "--reference: unknown tyre model '%s'", text);
    p->chr.reference = (model_tyre_model)m;
    return -1;
}

int cli_option_highpass(const char *cmd, const char *text, ident_analysis_params *p)
{
    if (cli_parse_double(text, &p->motion.highpass_hz) != 0 || !(p->motion.highpass_hz > 0.0))
        return cli_usage_error(cmd, "--highpass: '%s' is not a frequency > 0 (Hz)", text);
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
             strcmp(it->check, "roll") == 0))
            fprintf(fp, "check: %s\n", it->text);
    }
}
