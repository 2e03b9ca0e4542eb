/* cmd_simulate.c - `shimmy simulate SCENARIO -o RECORDING.csv|.mat [--seed N]
 * [--format v5|v73]`: writes a synthetic landing recording, its gear file and
 * its truth file (testdata/testdata.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli/cli.h"
#include "testdata/testdata.h"

static void print_help(void)
{
    printf("Usage: shimmy simulate SCENARIO -o RECORDING.csv|.mat [--seed N] "
           "[--format v5|v73]\n"
           "Writes a synthetic landing recording with exactly known motion, its gear\n"
           "file (RECORDING with extension .gear) and its truth file (.truth.json).\n\n"
           "Scenarios:\n");
    const char *const *names = testdata_scenario_names();
    for (size_t i = 0; names[i] != NULL; i++)
        printf("  %-10s %s\n", names[i], testdata_scenario_summary(names[i]));
    printf("\nOptions:\n"
           "  -o, --output FILE  recording to write: .csv, or .mat (MAT v5 unless --format)\n"
           "  --seed N           0 (default): the nominal parameter set; N > 0 draws the\n"
           "                     varied parameters within their documented ranges\n"
           "  --format v5|v73    MAT-file version (.mat only; default v5)\n"
           "  -h, --help         this text\n\n"
           "Parameter sets and ranges: testdata/README.md.\n"
           "Exit status: 0 success, 1 write error, 2 usage error.\n");
}

/* A seed: decimal digits only, within 64 bits. */
static int parse_seed(const char *text, uint64_t *out)
{
    if (text == NULL || *text == '\0' || strspn(text, "0123456789") != strlen(text))
        return -1;
    errno = 0;
    unsigned long long v = strtoull(text, NULL, 10);
    if (errno == ERANGE || v > UINT64_MAX)
        return -1;
    *out = (uint64_t)v;
    return 0;
}

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && strcasecmp(path + n - e, ext) == 0 && path[n - e - 1] != '/';
}

/* The value of option `name` at argv[*i]: "--name=V" or "--name V". */
static const char *option_value(int argc, char **argv, int *i, const char *name,
                                const char *shortname, int *missing)
{
    const char *a = argv[*i];
    size_t n = strlen(name);
    *missing = 0;
    if (strncmp(a, name, n) == 0 && a[n] == '=')
        return a + n + 1;
    if (strcmp(a, name) == 0 || (shortname != NULL && strcmp(a, shortname) == 0)) {
        if (*i + 1 >= argc) {
            *missing = 1;
            return NULL;
        }
        return argv[++*i];
    }
    return NULL;
}

int cli_cmd_simulate(int argc, char **argv)
{
    const char *scenario = NULL, *out = NULL, *seed_text = NULL, *format_text = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            print_help();
            return CLI_EXIT_OK;
        }
        int m1, m2, m3;
        if ((v = option_value(argc, argv, &i, "--output", "-o", &m1)) != NULL)
            out = v;
        else if ((v = option_value(argc, argv, &i, "--seed", NULL, &m2)) != NULL)
            seed_text = v;
        else if ((v = option_value(argc, argv, &i, "--format", NULL, &m3)) != NULL)
            format_text = v;
        else if (m1 || m2 || m3)
            return cli_usage_error("simulate", "option '%s' needs a value", a);
        else if (a[0] == '-' && a[1] != '\0')
            return cli_usage_error("simulate", "unknown option '%s'", a);
        else if (scenario == NULL)
            scenario = a;
        else
            return cli_usage_error("simulate", "unexpected argument '%s' (one SCENARIO)", a);
    }
    if (scenario == NULL)
        return cli_usage_error("simulate", "expected a SCENARIO");
    if (out == NULL)
        return cli_usage_error("simulate", "expected -o RECORDING.csv|.mat");

    char err[SHIMMY_ERRLEN];
    testdata_scenario scn;
    uint64_t seed = 0;
    if (seed_text != NULL && parse_seed(seed_text, &seed) != 0)
        return cli_usage_error("simulate",
                               "--seed: '%s' is not a non-negative integer (0 to %llu)",
                               seed_text, (unsigned long long)UINT64_MAX);
    ingest_format format;
    if (has_ext(out, ".csv")) {
        if (format_text != NULL)
            return cli_usage_error("simulate", "--format applies to .mat output only");
        format = INGEST_FORMAT_CSV;
    } else if (has_ext(out, ".mat")) {
        if (format_text == NULL || strcmp(format_text, "v5") == 0)
            format = INGEST_FORMAT_MAT_V5;
        else if (strcmp(format_text, "v73") == 0 || strcmp(format_text, "v7.3") == 0)
            format = INGEST_FORMAT_MAT_V73;
        else
            return cli_usage_error("simulate", "--format: '%s' is not v5 or v73",
                                   format_text);
    } else {
        return cli_usage_error("simulate",
                               "-o: '%s': expected a file name ending in .csv or .mat", out);
    }
    shimmy_status st = testdata_scenario_make(scenario, seed, &scn, err, sizeof err);
    if (st == SHIMMY_ERR_NOT_FOUND)
        return cli_usage_error("simulate", "%s", err);
    if (st == SHIMMY_OK)
        st = testdata_write(&scn, out, format, err, sizeof err);
    if (st != SHIMMY_OK) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    return CLI_EXIT_OK;
}
