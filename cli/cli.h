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
/* The analysis options shared by identify and analyse (and --from/--to by
 * motion): --reference, --highpass, --window-cycles, --hop-cycles, --band,
 * --from, --to. CLI_ANALYSIS_LONGOPTS goes into a getopt_long table; the
 * option codes are CLI_OPT_*. cli_option_analysis parses one of them into p
 * (range[0], range[1]: --from, --to in s, NAN when not given); a repeated
 * option is a usage error (seen: the caller's bits, start 0). Returns -1
 * when stored, else the exit code. */
enum {
    CLI_OPT_REFERENCE = 512, CLI_OPT_HIGHPASS, CLI_OPT_WINDOW_CYCLES, CLI_OPT_HOP_CYCLES,
    CLI_OPT_BAND, CLI_OPT_FROM, CLI_OPT_TO
};
#define CLI_ANALYSIS_LONGOPTS                                                               \
    {"reference", required_argument, NULL, CLI_OPT_REFERENCE},                             \
        {"highpass", required_argument, NULL, CLI_OPT_HIGHPASS},                           \
        {"window-cycles", required_argument, NULL, CLI_OPT_WINDOW_CYCLES},                 \
        {"hop-cycles", required_argument, NULL, CLI_OPT_HOP_CYCLES},                       \
        {"band", required_argument, NULL, CLI_OPT_BAND},                                   \
        {"from", required_argument, NULL, CLI_OPT_FROM},                                   \
        {"to", required_argument, NULL, CLI_OPT_TO}
int cli_option_analysis(const char *cmd, int code, const char *text,
                        struct ident_analysis_params *p, double range[2], unsigned *seen);

/* --from T / --to T (s, finite): stores the time in *slot, which must be NAN
 * before (a repeated option is a usage error). Returns -1 or the code. */
int cli_option_time(const char *cmd, const char *opt, const char *text, double *slot);
/* Reads and converts like cli_load_recording, then crops to [from, to]
 * (NAN: open) when either is given. */
shimmy_status cli_load_recording_range(const char *rec_path, const char *gear_path,
                                       double from_s, double to_s, ingest_gear *gear,
                                       ingest_recording *rec, char *err, size_t errlen);

/* After all options: a high-pass corner at or above the band's lower edge
 * is a usage error with the reason. Returns -1 when fine, else the code. */
int cli_check_highpass_band(const char *cmd, const struct ident_analysis_params *p);

/* The plausibility findings of an analysis on fp (issue 13): every warning
 * and error as "warning: TEXT", then the axis-sensitivity sentences of
 * changed verdicts and the roll bound as "check: TEXT". */
struct ident_plaus;
void cli_print_plausibility(FILE *fp, const struct ident_plaus *pl);

/* Provenance of a result (issue 13): the command line as typed (arguments
 * with blanks or quotes single-quoted), the SHA-256 of the recording and of
 * the gear file ("" when not a regular file, e.g. "-"). */
typedef struct cli_provenance {
    char command_line[2048];
    char recording_sha256[SHIMMY_SHA256_HEX];
    char gear_sha256[SHIMMY_SHA256_HEX];
} cli_provenance;
/* The command line from argv of the subcommand (argv[0] its name), before
 * the option parser reorders argv; clears the hashes. */
void cli_provenance_command(int argc, char **argv, cli_provenance *out);
/* The hashes. Errors: a file that cannot be read (SHIMMY_ERR_IO, path). */
shimmy_status cli_provenance_hash(cli_provenance *pv, const char *recording,
                                  const char *gear, char *err, size_t errlen);
/* Adds "provenance" (command_line, version, build_commit, recording_sha256,
 * gear_sha256) and "case" (the gear file's [case] keys given, {} when none)
 * to a summary object. */
void cli_provenance_json(struct json_t *root, const cli_provenance *pv,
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
