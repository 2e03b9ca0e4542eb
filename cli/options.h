/*
 * cli/options.h - the declarative option parser of every command.
 *
 * Each command describes its options once, in a static table of cli_opt
 * rows (long name, short name, argument kind, the library's parameter row
 * where the option is a library parameter, repeatable or not, metavar,
 * help). cli_parse reads argv with that table and stores every value into
 * the command's own argument struct (offsets); the same table prints the
 * options part of --help (units, ranges and defaults read from the rows)
 * and, for the tests, the hidden --list-options.
 *
 * Rules, the same for every command (README.md, "Command-line options"):
 *  - an unknown option, an option without its value, an empty value and a
 *    second occurrence of an option that is not repeatable are usage errors
 *    (exit 2) whose message names the option;
 *  - a number is converted and checked against its row's range
 *    (common/params.h): a value out of range is a usage error whose message
 *    gives the library's range and unit ("--window-cycles: 200: must be in
 *    [1, 100] (window length ...)");
 *  - "--name=value" and "--name value", "-o value" and "-ovalue" are the
 *    same; "--" ends the options; a lone "-" is an argument (stdin/stdout);
 *    arguments and options may come in any order.
 */
#ifndef SHIMMY_CLI_OPTIONS_H
#define SHIMMY_CLI_OPTIONS_H

#include <stddef.h>
#include <stdio.h>

#include "common/params.h"

typedef enum cli_arg_kind {
    CLI_ARG_FLAG = 0, /* no value: the int at offset is set to 1 */
    CLI_ARG_STRING,   /* a non-empty text: const char * at offset */
    CLI_ARG_PATH,     /* a non-empty file name (or -): const char * at offset */
    CLI_ARG_DOUBLE,   /* a number checked by the option's row; the row's
                         struct (its field at row->offset) is at offset */
    CLI_ARG_INT,      /* a whole number, the same way (row type SIZE or INT) */
    CLI_ARG_LIST      /* comma-separated non-empty items: const char * at offset */
} cli_arg_kind;

/* cli_opt flags. */
enum {
    CLI_REPEAT = 1u, /* may be given more than once: the values collect into
                        the cli_list at offset (STRING, PATH, LIST only) */
    CLI_HIDDEN = 2u, /* not in --help (still in --list-options) */
    CLI_PAIR = 4u    /* takes two arguments (--map P1 P2): the second goes to
                        the const char * right after the first */
};

#define CLI_LIST_MAX 64
#define CLI_POS_MAX 8

/* The values of a repeatable option, in the order given. */
typedef struct cli_list {
    const char *v[CLI_LIST_MAX];
    size_t n;
} cli_list;

struct cli_opt;
/*
 * A conversion of the command's own (a model name, LO,HI, K/N): called with
 * the option's text (non-empty) after the common checks; stores into args.
 * Returns -1 when stored, else the exit code after printing a usage error
 * (cli_usage_error naming the option).
 */
typedef int (*cli_opt_convert)(const char *cmd, const struct cli_opt *o, const char *text,
                               void *args);

typedef struct cli_opt {
    const char *name;  /* long name without "--" ("window-cycles"), NULL: short only */
    char short_name;   /* 'o', or 0 */
    cli_arg_kind kind;
    unsigned flags;    /* CLI_REPEAT, CLI_HIDDEN, CLI_PAIR */
    size_t offset;     /* where the value goes in the command's args (see kind) */
    /* The row of a number (DOUBLE, INT): the library's, found by key in a
     * parameter table (table, table_n, key), or the command's own (row) for
     * a number no library function checks (--from, -j). A STRING option may
     * name a row too, for a value its command converts and then checks
     * against the row (circles' "3a" lengths): the help shows its range. */
    const shimmy_param *table;
    const size_t *table_n;
    const char *key;
    const shimmy_param *row;
    cli_opt_convert convert; /* NULL: the kind's own storing */
    void (*show)(const void *at, char *buf, size_t len); /* the default, for --help
                                                           (convert options) */
    const char *metavar;     /* "FILE", "HZ"; NULL for a flag */
    const char *help;        /* what it does; '\n' starts an indented line */
} cli_opt;

/* Row initialisers. */
#define CLI_OPT_FLAG(name, sh, type, field, help)                                            \
    {name, sh, CLI_ARG_FLAG, 0, offsetof(type, field), NULL, NULL, NULL, NULL, NULL, NULL,      \
     NULL, help}
#define CLI_OPT_STR(name, sh, kind, flags, type, field, metavar, help)                         \
    {name, sh, CLI_ARG_##kind, flags, offsetof(type, field), NULL, NULL, NULL, NULL, NULL,      \
     NULL, metavar, help}
/* a library parameter: obj is the struct (in type) that the table describes */
#define CLI_OPT_PARAM(name, kind, type, obj, tbl, key, metavar, help)                         \
    {name, 0, CLI_ARG_##kind, 0, offsetof(type, obj), tbl, &tbl##_n, key, NULL, NULL, NULL,     \
     metavar, help}
/* a number with the command's own row (a row of offset 0: field is the number) */
#define CLI_OPT_NUM(name, sh, kind, type, field, rowp, metavar, help)                         \
    {name, sh, CLI_ARG_##kind, 0, offsetof(type, field), NULL, NULL, NULL, rowp, NULL, NULL,    \
     metavar, help}
/* a text converted by fn (into field); show prints field's default for --help */
#define CLI_OPT_CONV(name, sh, type, field, fn, show, metavar, help)                          \
    {name, sh, CLI_ARG_STRING, 0, offsetof(type, field), NULL, NULL, NULL, NULL, fn, show,     \
     metavar, help}

/* A command's options. */
typedef struct cli_spec {
    const char *cmd;         /* "identify" (the messages' "shimmy identify: ") */
    const cli_opt *opts;
    size_t n_opts;
    /* Prints --help on out: the usage lines and description, then
     * cli_print_options, then what follows. args holds the defaults. */
    void (*help)(FILE *out, const struct cli_spec *s, const void *args);
} cli_spec;

/* The arguments that are not options, in order. */
typedef struct cli_args {
    const char *pos[CLI_POS_MAX];
    size_t n_pos;
} cli_args;

/*
 * Parses argv[1..argc-1] (argv[0] is the command's name) with spec s into
 * args, which holds the defaults on entry (they are what --help shows).
 * -h / --help prints the help, --list-options the table (see
 * cli_list_options). Returns -1 to go on, CLI_EXIT_OK after the help,
 * or CLI_EXIT_USAGE after a usage error on stderr.
 */
int cli_parse(const cli_spec *s, int argc, char **argv, void *args, cli_args *pos);

/* The row of an option (NULL when it has none, or when the key is not in
 * its table: for a number a programming error that cli_parse reports). */
const shimmy_param *cli_opt_row(const cli_opt *o);

/* "--name" or, when the option has one, "-o" (as in the messages). */
const char *cli_opt_display(const cli_opt *o, char *buf, size_t len);

/* The options part of --help: one entry per option that is not hidden,
 * with the row's unit, range and default (read from args). */
void cli_print_options(FILE *out, const cli_spec *s, const void *args);

/*
 * The table as text, one line per option, tab-separated:
 *   --long  -s  kind  repeat|once  metavar  unit  lo  hi  lo_open  hi_open  range
 * ("-" for an empty field; lo, hi as %.17g, inf when unbounded; range as in
 * the messages, "must be " dropped). tests/e2e/test_option_rules.sh checks
 * every command against it.
 */
void cli_list_options(FILE *out, const cli_spec *s);

/* Rows of the command's own numbers (offset 0, for CLI_OPT_NUM). */
extern const shimmy_param cli_row_time_s;  /* --from, --to: s, finite, NAN: not given */
extern const shimmy_param cli_row_shift_s; /* --shift: s, finite, NAN: automatic */

#endif /* SHIMMY_CLI_OPTIONS_H */
