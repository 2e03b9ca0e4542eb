/*
 * cli.h - the command layer: one function per subcommand, and the small
 * helpers they share. Only this layer prints to the user and chooses exit
 * codes (DESIGN.md section 5): 0 success, 1 input or processing error,
 * 2 usage error. Errors go to stderr as "shimmy: FILE:LINE: message".
 */
#ifndef SHIMMY_CLI_H
#define SHIMMY_CLI_H

#include <stdio.h>

#include "common/common.h"
#include "cli/options.h"
#include "ingest/ingest.h"

enum { CLI_EXIT_OK = 0, CLI_EXIT_ERROR = 1, CLI_EXIT_USAGE = 2 };

/* A subcommand: argv[0] is the subcommand's name. Returns the exit code. */
typedef int (*cli_command_fn)(int argc, char **argv);

typedef struct cli_command {
    const char *name;
    cli_command_fn run;
    const char *summary; /* one line for `shimmy --help` */
} cli_command;

/* Prints "shimmy: <message>\n" on stderr. */
void cli_error(const char *fmt, ...) SHIMMY_PRINTF(1, 2);

/* Prints "shimmy <cmd>: <message>\n" and "Try 'shimmy <cmd> --help'." on
 * stderr and returns CLI_EXIT_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) SHIMMY_PRINTF(2, 3);

/* Maps a library status to an exit code: invalid arguments are 1 here too,
 * since they come from input files; usage errors are decided by the caller. */
int cli_exit_for(shimmy_status status);

/*
 * Parses a length in metres, or a multiple of the half contact length a
 * ("3a", "0.5a", "a"). a_m may be NAN when no a is known: then "3a" is an
 * error. Returns 0 on success, -1 on a malformed or non-finite value.
 */
int cli_parse_length(const char *text, double a_m, double *out_m);

/* 1 when path ends in ext (case-insensitive, e.g. ".csv") after a file name. */
int cli_has_extension(const char *path, const char *ext);

/* Parses a finite double (whole string). Returns 0 on success. */
int cli_parse_double(const char *text, double *out);

/* Option conversions shared by the commands (cli/options.h): the option's
 * value goes to the ident_analysis_params at o->offset in args.
 * --reference MODEL: a tyre-model name (an unknown one lists the models);
 * --band LO,HI: the shimmy band in Hz, 0 < LO < HI. */
struct cli_opt;
int cli_conv_reference(const char *cmd, const struct cli_opt *o, const char *text, void *args);
int cli_conv_band(const char *cmd, const struct cli_opt *o, const char *text, void *args);
void cli_show_reference(const void *at, char *buf, size_t len);
void cli_show_band(const void *at, char *buf, size_t len);

/* The analysis options of identify and analyse (and, in part, motion,
 * compare, screen): rows of a cli_opt table; type is the command's args
 * struct, p its ident_analysis_params field, range its double[2] for
 * --from, --to (s, NAN: open). The numbers are the library's rows. */
#define CLI_OPT_REFERENCE(type, p)                                                          \
    CLI_OPT_CONV("reference", 0, type, p, cli_conv_reference, cli_show_reference, "MODEL",    \
                 "tyre model of the verdict (straight_tangent is the\nconservative choice "  \
                 "of thesis section 7.1)")
#define CLI_OPT_HIGHPASS(type, p)                                                           \
    CLI_OPT_PARAM("highpass", DOUBLE, type, p.motion, ident_motion_params_table,            \
                  "highpass_hz", "HZ",                                                      \
                  "motion high-pass corner (recordings only; below the\nband's lower edge)")
#define CLI_ANALYSIS_OPTS(type, p, range)                                                   \
    CLI_OPT_REFERENCE(type, p), CLI_OPT_HIGHPASS(type, p),                                  \
        CLI_OPT_PARAM("window-cycles", DOUBLE, type, p.chr, ident_char_params_table,        \
                      "window_cycles", "N",                                                 \
                      "window length in cycles of the dominant frequency"),                 \
        CLI_OPT_PARAM("hop-cycles", DOUBLE, type, p.chr, ident_char_params_table,           \
                      "hop_cycles", "N", "hop between windows in cycles (at most the window)"), \
        CLI_OPT_CONV("band", 0, type, p, cli_conv_band, cli_show_band, "LO,HI",             \
                     "shimmy band in Hz (0 < LO < HI)"),                                    \
        CLI_OPT_NUM("from", 0, DOUBLE, type, range[0], &cli_row_time_s, "T",                \
                    "only the recording's samples from T"),                                 \
        CLI_OPT_NUM("to", 0, DOUBLE, type, range[1], &cli_row_time_s, "T",                  \
                    "only the recording's samples up to T")

/* After all options: what one row cannot check, as a usage error naming
 * the options: the hop at most the window (--hop-cycles, --window-cycles),
 * a high-pass corner below the band's lower edge (with the reason).
 * Returns -1 when fine, else the exit code. */
struct ident_analysis_params;
int cli_check_analysis(const char *cmd, const struct ident_analysis_params *p);

/*
 * The RECORDING argument of a command that reads one through --gear GEAR
 * (gear_path, NULL when not given); given: the argument, NULL when absent;
 * what: its name in the messages ("RECORDING", "MEASURED"). When GEAR's
 * [recording] files = lists the parts, they are the recording: without an
 * argument *out is the first part (its path, in buf of len), and an argument
 * that is not one of the parts is a usage error naming both. Without
 * files = (or without --gear) the argument is required. A gear file that
 * cannot be read is left to the load when an argument is given. Returns -1
 * with *out set, else the exit code after the message.
 */
int cli_recording_arg(const char *cmd, const char *what, const char *gear_path,
                      const char *given, char *buf, size_t len, const char **out);
/* 1 when the gear file (NULL: none) reads and lists [recording] files =. */
int cli_gear_lists_parts(const char *gear_path);

/* The plausibility findings of an analysis on fp (issue 13): every warning
 * and error as "warning: TEXT", then the axis-sensitivity sentences of
 * changed verdicts and the roll bound as "check: TEXT". */
struct ident_plaus;
void cli_print_plausibility(FILE *fp, const struct ident_plaus *pl);

/* Provenance of a result (common.h, shimmy_provenance). */
typedef shimmy_provenance cli_provenance;
/* The command line from argv of the subcommand (argv[0] its name), before
 * the option parser reorders argv; clears the hashes. */
void cli_provenance_command(int argc, char **argv, cli_provenance *out);
/* The hashes. Errors: a file that cannot be read (SHIMMY_ERR_IO, path). */
shimmy_status cli_provenance_hash(cli_provenance *pv, const char *recording,
                                  const char *gear, char *err, size_t errlen);
/* The hashes on a thread of their own while the analysis runs (cli_provenance_
 * hash_begin), collected by cli_provenance_hash_end, which must follow every
 * begin (it joins the thread) and returns what cli_provenance_hash would
 * have. Hashing a 20 MB recording is about 13 ms, done beside the analysis'
 * serial stretches instead of after it; and the hash is of the file as it
 * was when the analysis read it, not some time later. When no thread can
 * be started, end hashes in the caller's thread. The strings must outlive
 * the end call. */
typedef struct cli_hash_task {
    cli_provenance *pv;
    const char *recording, *gear;
    int started;             /* 1: the thread runs */
    unsigned long thread;    /* its pthread_t (pthread.h stays out of cli.h) */
    shimmy_status st;
    char err[SHIMMY_ERRLEN];
} cli_hash_task;
void cli_provenance_hash_begin(cli_hash_task *t, cli_provenance *pv, const char *recording,
                               const char *gear);
shimmy_status cli_provenance_hash_end(cli_hash_task *t, char *err, size_t errlen);
/* Adds "provenance" (command_line, version, build_commit, recording_sha256,
 * gear_sha256) and "case" (the gear file's [case] keys given, {} when none)
 * to a summary object. Returns 0, or -1 when out of memory. */
struct json_t;
int cli_provenance_json(struct json_t *root, const cli_provenance *pv,
                        const ingest_gear *gear);

/* The subcommands (each in its own cmd_*.c). */
int cli_cmd_info(int argc, char **argv);
int cli_cmd_identify(int argc, char **argv);
int cli_cmd_circles(int argc, char **argv);
int cli_cmd_simulate(int argc, char **argv);
/* `shimmy simulate --model ...` (cmd_simulate_model.c); cli_cmd_simulate hands over. */
int cli_cmd_simulate_model(int argc, char **argv);
/* `shimmy stability MODEL --speed V --amplitude A0:A1:N -o OUT.csv|-`
 * (cmd_stability_amplitude.c); v_mps in m/s. */
struct model_gear;
int cli_stability_amplitude(const struct model_gear *g, const char *const *set, size_t nset,
                            double v_mps, const char *range, const char *out);
int cli_cmd_motion(int argc, char **argv);
int cli_cmd_analyse(int argc, char **argv);
int cli_cmd_stability(int argc, char **argv);
int cli_cmd_compare(int argc, char **argv);
int cli_cmd_screen(int argc, char **argv);

#endif /* SHIMMY_CLI_H */
