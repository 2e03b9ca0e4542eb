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

/* Stores an option's value in *slot; a second occurrence or an empty value
 * is a usage error (an analysis run twice with two gear files must not
 * silently take one of them). Returns -1 when stored, else the exit code. */
int cli_set_once(const char **slot, const char *value, const char *cmd, const char *opt);

/* 1 when path ends in ext (case-insensitive, e.g. ".csv") after a file name. */
int cli_has_extension(const char *path, const char *ext);

/* Parses a finite double (whole string). Returns 0 on success. */
int cli_parse_double(const char *text, double *out);

/* Reads the gear file, then the recording with the gear file's read options
 * (time channel or rate), then applies the gear file (channels exist, units
 * to SI). gear and rec must be initialised; the caller releases them. */
shimmy_status cli_load_recording(const char *rec_path, const char *gear_path,
                                 ingest_gear *gear, ingest_recording *rec, char *err,
                                 size_t errlen);

/* Writes a JSON document (indented, keys in insertion order, reals with 15
 * significant digits) atomically to path ("-": stdout). */
struct json_t;
shimmy_status cli_write_json(const struct json_t *root, const char *path, char *err,
                             size_t errlen);

/* The analysis options shared by `identify` and `analyse`: --reference MODEL
 * (a tyre-model name) and --highpass HZ (> 0). Each stores its value in p
 * and returns -1, or prints a usage error and returns its exit code. */
struct ident_analysis_params;
int cli_option_reference(const char *cmd, const char *text, struct ident_analysis_params *p);
int cli_option_highpass(const char *cmd, const char *text, struct ident_analysis_params *p);

/* The plausibility findings of an analysis on fp (issue 13): every warning
 * and error as "warning: TEXT", then the axis-sensitivity sentences of
 * changed verdicts and the roll bound as "check: TEXT". */
struct ident_plaus;
void cli_print_plausibility(FILE *fp, const struct ident_plaus *pl);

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

#endif /* SHIMMY_CLI_H */
