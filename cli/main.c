/* main.c - the shimmy command: a table of subcommands. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

static const cli_command commands[] = {
    {"info", cli_cmd_info, "table of the channels of a recording (and gear-file check)"},
    {"circles", cli_cmd_circles, "W = 0 energy circles of the tyre models (CSV), Bode data"},
    {"simulate", cli_cmd_simulate, "synthetic landing recording with gear and truth files"},
    {"motion", cli_cmd_motion, "axle motion (y_axle, y_c, yaw, roll, speed) from a recording"},
    {"identify", cli_cmd_identify, "shimmy characteristics, events, energy judgement, verdict"},
    {"analyse", cli_cmd_analyse, "the whole investigation: report (HTML, PDF), figures, data"},
    {"stability", cli_cmd_stability, "gear-model eigenvalues, threshold speed, Nyquist, maps"},
    {"compare", cli_cmd_compare, "a measured event against its simulation: differences, report"},
    {"screen", cli_cmd_screen, "a whole campaign: every landing, isolated, resumable, shards"},
};

static void print_help(FILE *out)
{
    fprintf(out,
            "Usage: shimmy COMMAND [ARGS...]\n"
            "Post-flight analysis of landing-gear shimmy (Besselink 2000).\n\nCommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(out, "\n'shimmy COMMAND --help' describes each command.\n"
                 "Exit status: 0 success, 1 input or processing error, 2 usage error.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        print_help(stderr);
        return CLI_EXIT_USAGE;
    }
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
        print_help(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("shimmy %s\n", SHIMMY_VERSION);
        return CLI_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return commands[i].run(argc - 1, argv + 1);
    cli_error("unknown command '%s' (try 'shimmy --help')", argv[1]);
    return CLI_EXIT_USAGE;
}
