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

typedef struct simulate_args {
    const char *out, *seed, *format;
} simulate_args;

static const cli_opt options[] = {
    CLI_OPT_STR("output", 'o', PATH, 0, simulate_args, out, "FILE",
                "recording to write: .csv, or .mat (MAT v5 unless --format)"),
    CLI_OPT_STR("seed", 0, STRING, 0, simulate_args, seed, "N",
                "0 (default): the nominal parameter set; N > 0 draws the\n"
                "varied parameters within their documented ranges\n"
                "(a whole number, 0 to 2^64 - 1)"),
    CLI_OPT_STR("format", 0, STRING, 0, simulate_args, format, "v5|v73",
                "MAT-file version (.mat only; default v5)"),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out, "Usage: shimmy simulate SCENARIO -o RECORDING.csv|.mat [--seed N] "
                 "[--format v5|v73]\n"
                 "       shimmy simulate --model MODEL.ini --speed V --duration T -o RECORDING "
                 "(see shimmy simulate --model x --help)\n"
                 "Writes a synthetic landing recording with exactly known motion, its gear\n"
                 "file (RECORDING with extension .gear) and its truth file (.truth.json).\n\n"
                 "Scenarios:\n");
    const char *const *names = testdata_scenario_names();
    for (size_t i = 0; names[i] != NULL; i++)
        fprintf(out, "  %-10s %s\n", names[i], testdata_scenario_summary(names[i]));
    fprintf(out, "\nOptions (each at most once):\n");
    cli_print_options(out, s, args);
    fprintf(out, "\nParameter sets and ranges: testdata/README.md.\n"
                 "Exit status: 0 success, 1 write error, 2 usage error.\n");
}

static const cli_spec spec = {"simulate", options, sizeof options / sizeof options[0],
                              print_help};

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

int cli_cmd_simulate(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) /* a gear model instead of a scenario */
        if (strcmp(argv[i], "--model") == 0 || strncmp(argv[i], "--model=", 8) == 0)
            return cli_cmd_simulate_model(argc, argv);
    simulate_args a;
    memset(&a, 0, sizeof a);
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, &a, &pos);
    if (rc >= 0)
        return rc;
    const char *scenario = pos.n_pos > 0 ? pos.pos[0] : NULL, *out = a.out,
               *seed_text = a.seed, *format_text = a.format;
    if (pos.n_pos > 1)
        return cli_usage_error("simulate", "unexpected argument '%s' (one SCENARIO)",
                               pos.pos[1]);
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
    if (cli_has_extension(out, ".csv")) {
        if (format_text != NULL)
            return cli_usage_error("simulate", "--format applies to .mat output only");
        format = INGEST_FORMAT_CSV;
    } else if (cli_has_extension(out, ".mat")) {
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
