/* options.c - the declarative option parser (cli/options.h). */
#include "cli/options.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

#define CLI_OPTS_MAX 64 /* options of one command */

const shimmy_param cli_row_time_s = {"time_s", "s", SHIMMY_P_DOUBLE, 0, -INFINITY, INFINITY,
                                     SHIMMY_P_NAN_OK, 0, "a time of the recording's clock"};
const shimmy_param cli_row_shift_s = {"shift_s", "s", SHIMMY_P_DOUBLE, 0, -INFINITY, INFINITY,
                                      SHIMMY_P_NAN_OK, 0,
                                      "time added to the simulation's clock"};

const shimmy_param *cli_opt_row(const cli_opt *o)
{
    if (o->row != NULL)
        return o->row;
    if (o->table == NULL || o->table_n == NULL || o->key == NULL)
        return NULL;
    return shimmy_param_find(o->table, *o->table_n, o->key);
}

const char *cli_opt_display(const cli_opt *o, char *buf, size_t len)
{
    if (o->short_name != 0)
        snprintf(buf, len, "-%c", o->short_name);
    else
        snprintf(buf, len, "--%s", o->name ? o->name : "?");
    return buf;
}

static const cli_opt *find_long(const cli_spec *s, const char *name, size_t len, size_t *k)
{
    for (size_t i = 0; i < s->n_opts; i++)
        if (s->opts[i].name != NULL && strlen(s->opts[i].name) == len &&
            strncmp(s->opts[i].name, name, len) == 0) {
            *k = i;
            return &s->opts[i];
        }
    return NULL;
}

static const cli_opt *find_short(const cli_spec *s, char c, size_t *k)
{
    for (size_t i = 0; i < s->n_opts; i++)
        if (s->opts[i].short_name != 0 && s->opts[i].short_name == c) {
            *k = i;
            return &s->opts[i];
        }
    return NULL;
}

/* Every item of a comma-separated list is non-empty. */
static int list_ok(const char *text)
{
    size_t n = strlen(text);
    return n > 0 && text[0] != ',' && text[n - 1] != ',' && strstr(text, ",,") == NULL;
}

/* Stores one value of option o (typed as `typed`). Returns -1 or the code. */
static int store(const cli_spec *s, const cli_opt *o, const char *typed, const char *val,
                 void *args)
{
    char shown[64], err[SHIMMY_ERRLEN];
    cli_opt_display(o, shown, sizeof shown);
    char *at = (char *)args + o->offset;
    if (val[0] == '\0')
        return cli_usage_error(s->cmd, "option '%s' needs a value", typed);
    switch (o->kind) {
    case CLI_ARG_FLAG: break;
    case CLI_ARG_LIST:
        if (!list_ok(val))
            return cli_usage_error(s->cmd, "%s '%s': expected a comma-separated list of "
                                           "non-empty items",
                                   shown, val);
        /* fall through */
    case CLI_ARG_STRING:
    case CLI_ARG_PATH:
        if (o->convert != NULL)
            return o->convert(s->cmd, o, val, args);
        if (o->flags & CLI_REPEAT) {
            cli_list *l = (cli_list *)(void *)at;
            if (l->n >= CLI_LIST_MAX)
                return cli_usage_error(s->cmd, "at most %d %s options", CLI_LIST_MAX, shown);
            l->v[l->n++] = val;
        } else
            *(const char **)(void *)at = val;
        return -1;
    case CLI_ARG_DOUBLE:
    case CLI_ARG_INT: {
        const shimmy_param *row = cli_opt_row(o);
        if (row == NULL)
            return cli_usage_error(s->cmd, "%s: no parameter '%s'", shown,
                                   o->key ? o->key : "?");
        if (shimmy_param_parse(row, at, val, err, sizeof err) != SHIMMY_OK)
            return cli_usage_error(s->cmd, "%s: %s", shown, err);
        return -1;
    }
    }
    return -1;
}

int cli_parse(const cli_spec *s, int argc, char **argv, void *args, cli_args *pos)
{
    memset(pos, 0, sizeof *pos);
    if (s->n_opts > CLI_OPTS_MAX)
        return cli_usage_error(s->cmd, "internal: more than %d options", CLI_OPTS_MAX);
    for (size_t i = 0; i < s->n_opts; i++)
        if ((s->opts[i].kind == CLI_ARG_DOUBLE || s->opts[i].kind == CLI_ARG_INT) &&
            cli_opt_row(&s->opts[i]) == NULL)
            return cli_usage_error(s->cmd, "internal: --%s has no parameter row '%s'",
                                   s->opts[i].name ? s->opts[i].name : "?",
                                   s->opts[i].key ? s->opts[i].key : "?");
    /* help first, wherever it is: it never depends on the other options */
    for (int i = 1; i < argc && strcmp(argv[i], "--") != 0; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            s->help(stdout, s, args);
            return CLI_EXIT_OK;
        }
        if (strcmp(argv[i], "--list-options") == 0) {
            cli_list_options(stdout, s);
            return CLI_EXIT_OK;
        }
    }
    unsigned char seen[CLI_OPTS_MAX];
    memset(seen, 0, sizeof seen);
    int only_args = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (only_args || a[0] != '-' || a[1] == '\0') {
            if (pos->n_pos >= CLI_POS_MAX)
                return cli_usage_error(s->cmd, "unexpected argument '%s' (too many)", a);
            pos->pos[pos->n_pos++] = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            only_args = 1;
            continue;
        }
        const cli_opt *o;
        const char *val = NULL;
        char typed[96];
        size_t k = 0;
        if (a[1] == '-') {
            const char *eq = strchr(a + 2, '=');
            size_t len = eq ? (size_t)(eq - (a + 2)) : strlen(a + 2);
            snprintf(typed, sizeof typed, "--%.*s", (int)(len < 80 ? len : 80), a + 2);
            o = find_long(s, a + 2, len, &k);
            if (o == NULL)
                return cli_usage_error(s->cmd, "unknown option '%s'", typed);
            if (eq != NULL) {
                if (o->kind == CLI_ARG_FLAG)
                    return cli_usage_error(s->cmd, "option '%s' takes no value", typed);
                val = eq + 1;
            }
        } else {
            snprintf(typed, sizeof typed, "-%c", a[1]);
            o = find_short(s, a[1], &k);
            if (o == NULL || (a[2] != '\0' && o->kind == CLI_ARG_FLAG))
                return cli_usage_error(s->cmd, "unknown option '%s'", a);
            if (a[2] != '\0')
                val = a + 2;
        }
        char shown[64];
        cli_opt_display(o, shown, sizeof shown);
        if (seen[k] && !(o->flags & CLI_REPEAT))
            return cli_usage_error(s->cmd, "%s given twice", shown);
        seen[k] = 1;
        if (o->kind == CLI_ARG_FLAG) {
            *(int *)(void *)((char *)args + o->offset) = 1;
            continue;
        }
        if (val == NULL) {
            if (i + 1 >= argc)
                return cli_usage_error(s->cmd, "option '%s' needs a value", typed);
            val = argv[++i];
        }
        int rc = store(s, o, typed, val, args);
        if (rc >= 0)
            return rc;
        if (o->flags & CLI_PAIR) {
            if (i + 1 >= argc || argv[i + 1][0] == '\0')
                return cli_usage_error(s->cmd, "option '%s' needs two values (%s)", typed,
                                       o->metavar ? o->metavar : "");
            *(const char **)(void *)((char *)args + o->offset + sizeof(const char *)) =
                argv[++i];
        }
    }
    return -1;
}

/* The row's unit, range and default as "(Hz, > 0, default 2)". */
static void row_note(const shimmy_param *row, const void *obj, char *buf, size_t len)
{
    char range[96];
    shimmy_param_range_text(row, range, sizeof range);
    if (strcmp(range, "finite") == 0)
        range[0] = '\0';
    size_t n = (size_t)snprintf(buf, len, "(");
    const char *sep = "";
    if (row->unit[0] != '\0' && n < len) {
        n += (size_t)snprintf(buf + n, len - n, "%s", row->unit);
        sep = ", ";
    }
    if (range[0] != '\0' && n < len) {
        n += (size_t)snprintf(buf + n, len - n, "%s%s", sep, range);
        sep = ", ";
    }
    if (row->type != SHIMMY_P_DOUBLE && n < len) {
        n += (size_t)snprintf(buf + n, len - n, "%swhole", sep);
        sep = ", ";
    }
    double v = obj != NULL ? shimmy_param_get(row, obj) : NAN;
    if (isfinite(v) && n < len)
        n += (size_t)snprintf(buf + n, len - n, "%sdefault %.6g", sep, v);
    if (n < len)
        snprintf(buf + n, len - n, ")");
    if (strcmp(buf, "()") == 0)
        buf[0] = '\0';
}

#define HELP_COL 24

void cli_print_options(FILE *out, const cli_spec *s, const void *args)
{
    for (size_t i = 0; i < s->n_opts; i++) {
        const cli_opt *o = &s->opts[i];
        if (o->flags & CLI_HIDDEN)
            continue;
        char left[128];
        size_t n = (size_t)snprintf(left, sizeof left, "  ");
        if (o->short_name != 0)
            n += (size_t)snprintf(left + n, sizeof left - n, "-%c%s", o->short_name,
                                  o->name ? ", " : "");
        if (o->name != NULL && n < sizeof left)
            n += (size_t)snprintf(left + n, sizeof left - n, "--%s", o->name);
        if (o->kind != CLI_ARG_FLAG && n < sizeof left)
            n += (size_t)snprintf(left + n, sizeof left - n, " %s",
                                  o->metavar ? o->metavar : "VALUE");
        if ((int)n >= HELP_COL - 1)
            fprintf(out, "%s\n%*s", left, HELP_COL, "");
        else
            fprintf(out, "%-*s", HELP_COL, left);
        for (const char *h = o->help ? o->help : ""; *h; h++) {
            fputc(*h, out);
            if (*h == '\n')
                fprintf(out, "%*s", HELP_COL, "");
        }
        char note[192] = "";
        const shimmy_param *row = cli_opt_row(o);
        int number = o->kind == CLI_ARG_DOUBLE || o->kind == CLI_ARG_INT;
        if (row != NULL) /* the default only where the value is the row's field */
            row_note(row, args && number ? (const char *)args + o->offset : NULL, note,
                     sizeof note);
        else if (o->show != NULL && args != NULL) {
            char def[96];
            o->show((const char *)args + o->offset, def, sizeof def);
            if (def[0] != '\0')
                snprintf(note, sizeof note, "(default %s)", def);
        }
        if (o->flags & CLI_REPEAT)
            snprintf(note, sizeof note, "(repeatable)");
        if (note[0] != '\0') {
            size_t hl = o->help ? strlen(o->help) : 0;
            const char *last = o->help ? strrchr(o->help, '\n') : NULL;
            size_t lastlen = last ? strlen(last + 1) : hl;
            if (HELP_COL + lastlen + 1 + strlen(note) > 88)
                fprintf(out, "\n%*s%s", HELP_COL, "", note);
            else
                fprintf(out, " %s", note);
        }
        fputc('\n', out);
    }
    fprintf(out, "%-*s%s\n", HELP_COL, "  -h, --help", "this text");
}

static const char *kind_name(cli_arg_kind k)
{
    switch (k) {
    case CLI_ARG_FLAG: return "flag";
    case CLI_ARG_STRING: return "string";
    case CLI_ARG_PATH: return "path";
    case CLI_ARG_DOUBLE: return "double";
    case CLI_ARG_INT: return "int";
    case CLI_ARG_LIST: return "list";
    }
    return "?";
}

void cli_list_options(FILE *out, const cli_spec *s)
{
    for (size_t i = 0; i < s->n_opts; i++) {
        const cli_opt *o = &s->opts[i];
        const shimmy_param *row = cli_opt_row(o);
        char sh[4] = "-";
        if (o->short_name != 0)
            snprintf(sh, sizeof sh, "-%c", o->short_name);
        fprintf(out, "%s%s\t%s\t%s\t%s\t%s", o->name ? "--" : "", o->name ? o->name : "-", sh,
                kind_name(o->kind), (o->flags & CLI_REPEAT) ? "repeat" : "once",
                o->metavar ? o->metavar : "-");
        if (row != NULL) {
            char range[96];
            shimmy_param_range_text(row, range, sizeof range);
            fprintf(out, "\t%s\t%.17g\t%.17g\t%d\t%d\t%s\n", row->unit[0] ? row->unit : "-",
                    row->lo, row->hi, (row->flags & SHIMMY_P_LO_OPEN) != 0,
                    (row->flags & SHIMMY_P_HI_OPEN) != 0, range);
        } else
            fprintf(out, "\t-\t-\t-\t-\t-\t-\n");
    }
}
