/* main.c - the shimmy command: a table of subcommands. */
#include <stdio.h>
#include <string.h>
#ifdef __GLIBC__ /* defined by the headers above */
#include <malloc.h>
#endif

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

/* The allocator settings of the whole process, set here and not in the
 * library: a library must not change how its caller's process allocates.
 * An analysis allocates and frees its motion arrays (n doubles each) again
 * for every axis-sensitivity re-run; glibc hands arrays above its mmap
 * threshold back to the kernel on free and trims the heap's top, so each
 * re-run faulted its pages in afresh (a quarter of the CPU time of
 * `shimmy identify` on the 60 s bench record). Arrays up to 32 MiB come
 * from the heap and the heap is kept (glibc only; the peak is unchanged,
 * memory freed stays with the process, which runs one command and ends). */
static void malloc_settings(void)
{
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

int main(int argc, char **argv)
{
    malloc_settings();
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
