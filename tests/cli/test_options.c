/* Tests of the declarative option parser (cli/options.h) on a table of its
 * own: every argument kind stored where its row says, --name=value, -ovalue,
 * "--" and "-", repeatable and pair options; unknown, repeated, valueless
 * and out-of-range options refused with exit 2 and a message naming the
 * option (and the row's range and unit); the help listing every option with
 * its unit, range and default. */
#define _GNU_SOURCE /* open_memstream */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "tests/support/test_support.h"

typedef struct targs {
    const char *out, *name, *words;
    int force;
    double hz;   /* through hz_row: (0, 50] Hz */
    int count;   /* through count_row: [1, 8], whole */
    double t;    /* any finite time, NAN: not given */
    cli_list set;
    const char *pair[2];
} targs;

static const shimmy_param hz_row = {"hz", "Hz", SHIMMY_P_DOUBLE, 0, 0, 50,
                                    SHIMMY_P_LO_OPEN, 0, "a corner frequency"};
static const shimmy_param count_row = {"count", "", SHIMMY_P_INT, 0, 1, 8, 0, 0, "a count"};

static const cli_opt opts[] = {
    CLI_OPT_STR("output", 'o', PATH, 0, targs, out, "FILE", "the output"),
    CLI_OPT_STR("name", 0, STRING, 0, targs, name, "NAME", "a name"),
    CLI_OPT_STR("words", 0, LIST, 0, targs, words, "A,B", "a list"),
    CLI_OPT_FLAG("force", 0, targs, force, "replace"),
    CLI_OPT_NUM("hz", 0, DOUBLE, targs, hz, &hz_row, "HZ", "a frequency"),
    CLI_OPT_NUM("count", 'n', INT, targs, count, &count_row, "N", "how many"),
    CLI_OPT_NUM("at", 0, DOUBLE, targs, t, &cli_row_time_s, "T", "a time"),
    CLI_OPT_STR("set", 0, STRING, CLI_REPEAT, targs, set, "K=V", "an override"),
    {"pair", 0, CLI_ARG_STRING, CLI_PAIR, offsetof(targs, pair), NULL, NULL, NULL, NULL, NULL,
     NULL, "P1 P2", "two values"},
};

static void help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out, "Usage: test\n");
    cli_print_options(out, s, args);
}

static const cli_spec spec = {"test", opts, sizeof opts / sizeof opts[0], help};

static char errbuf[4096];

/* Parses the NULL-terminated words (after "test") with stderr caught in errbuf. */
static int parse(targs *a, cli_args *pos, const char *const *words)
{
    char *argv[32];
    int argc = 0;
    argv[argc++] = (char *)"test";
    for (size_t i = 0; words[i] != NULL; i++)
        argv[argc++] = (char *)words[i];
    argv[argc] = NULL;
    memset(a, 0, sizeof *a);
    a->hz = 2.5;
    a->count = 3;
    a->t = NAN;
    fflush(stderr);
    FILE *tmp = tmpfile();
    assert_non_null(tmp);
    int saved = dup(2);
    dup2(fileno(tmp), 2);
    int rc = cli_parse(&spec, argc, argv, a, pos);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    rewind(tmp);
    size_t n = fread(errbuf, 1, sizeof errbuf - 1, tmp);
    errbuf[n] = '\0';
    fclose(tmp);
    return rc;
}

#define WORDS(...) ((const char *const[]){__VA_ARGS__, NULL})

static void every_kind_is_stored(void **state)
{
    (void)state;
    targs a;
    cli_args pos;
    assert_int_equal(parse(&a, &pos,
                           WORDS("in.csv", "-o", "x.csv", "--name=abc", "--words", "a,b",
                                 "--force", "--hz", "12.5", "-n4", "--at=-3", "--set", "k=1",
                                 "-", "--set", "k=2", "--pair", "p", "q", "--", "--hz")),
                     -1);
    assert_string_equal(a.out, "x.csv");
    assert_string_equal(a.name, "abc");
    assert_string_equal(a.words, "a,b");
    assert_int_equal(a.force, 1);
    assert_true(a.hz == 12.5);
    assert_int_equal(a.count, 4);
    assert_true(a.t == -3.0);
    assert_int_equal(a.set.n, 2);
    assert_string_equal(a.set.v[1], "k=2");
    assert_string_equal(a.pair[0], "p");
    assert_string_equal(a.pair[1], "q");
    /* arguments anywhere; "-" is one; after "--" everything is */
    assert_int_equal(pos.n_pos, 3);
    assert_string_equal(pos.pos[0], "in.csv");
    assert_string_equal(pos.pos[1], "-");
    assert_string_equal(pos.pos[2], "--hz");
    assert_string_equal(errbuf, "");
}

static void usage_errors_name_the_option(void **state)
{
    (void)state;
    targs a;
    cli_args pos;
    const struct {
        const char *const *words;
        const char *msg;
    } cases[] = {
        {WORDS("--bogus"), "shimmy test: unknown option '--bogus'"},
        {WORDS("-x"), "unknown option '-x'"},
        {WORDS("--force", "--force"), "--force given twice"},
        {WORDS("-o", "a", "--output", "b"), "-o given twice"},
        {WORDS("--hz", "1", "--hz=2"), "--hz given twice"},
        {WORDS("--name"), "option '--name' needs a value"},
        {WORDS("--name="), "option '--name' needs a value"},
        {WORDS("-o", ""), "option '-o' needs a value"},
        {WORDS("--force=1"), "option '--force' takes no value"},
        {WORDS("--words", "a,,b"), "--words 'a,,b': expected a comma-separated list"},
        {WORDS("--hz", "0"), "--hz: 0 Hz: must be in (0, 50] (a corner frequency)"},
        {WORDS("--hz", "50.5"), "--hz: 50.5 Hz: must be in (0, 50]"},
        {WORDS("--hz", "fast"), "--hz: 'fast' is not a number"},
        {WORDS("-n", "9"), "-n: 9: must be in [1, 8], a whole number (a count)"},
        {WORDS("--count", "2.5"), "-n: 2.5: must be in [1, 8], a whole number"},
        {WORDS("--at", "inf"), "--at: 'inf' is not a number"},
        {WORDS("--pair", "p"), "option '--pair' needs two values"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = parse(&a, &pos, cases[i].words);
        if (rc != CLI_EXIT_USAGE || strstr(errbuf, cases[i].msg) == NULL ||
            strstr(errbuf, "Try 'shimmy test --help'.") == NULL)
            fail_msg("case %zu: rc %d, stderr '%s', expected '%s'", i, rc, errbuf,
                     cases[i].msg);
    }
    /* a refused number leaves the default */
    assert_int_equal(parse(&a, &pos, WORDS("--hz", "0")), CLI_EXIT_USAGE);
    assert_true(a.hz == 2.5);
}

static void help_lists_every_option(void **state)
{
    (void)state;
    targs a;
    memset(&a, 0, sizeof a);
    a.hz = 2.5;
    a.count = 3;
    a.t = NAN;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    cli_print_options(f, &spec, &a);
    fclose(f);
    static const char *const want[] = {
        "-o, --output FILE", "--name NAME", "--words A,B", "--force", "--hz HZ",
        "(Hz, in (0, 50], default 2.5)", "-n, --count N", "(in [1, 8], whole, default 3)",
        "--at T", "(s)", "--set K=V", "(repeatable)", "--pair P1 P2", "-h, --help"};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++)
        if (strstr(buf, want[i]) == NULL)
            fail_msg("help lacks '%s':\n%s", want[i], buf);
    free(buf);
    /* --list-options: one line per option */
    buf = NULL;
    f = open_memstream(&buf, &len);
    cli_list_options(f, &spec);
    fclose(f);
    size_t lines = 0;
    for (const char *c = buf; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, spec.n_opts);
    assert_non_null(strstr(buf, "--count\t-n\tint\tonce\tN\t-\t1\t8\t0\t0\tin [1, 8]\n"));
    free(buf);
}

int test_cli_options(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_kind_is_stored),
        cmocka_unit_test(usage_errors_name_the_option),
        cmocka_unit_test(help_lists_every_option),
    };
    return cmocka_run_group_tests_name("cli/options", tests, NULL, NULL);
}
