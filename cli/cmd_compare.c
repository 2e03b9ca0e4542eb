/*
 * cmd_compare.c - `shimmy compare MEASURED SIMULATED --gear GEAR
 * [--sim-gear GEAR] -o OUTDIR [--shift S] [--force]`: a measured event
 * against a simulation of it (thesis section 6.2). Thin: each side is
 * analysed as `shimmy identify` does (a recording, or a motion file), the
 * comparison is identify/compare.h, the report report_comparison_write.
 * OUTDIR is one transaction (common/adir.h): the outputs are written into
 * a temporary directory beside it and put in place at the end, so a refusal
 * (no event on one side, no overlap after the shift, incompatible gear
 * files), a failure or an interruption leaves OUTDIR as it was; --force
 * replaces it as a whole.
 */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/cli.h"
#include "common/adir.h"
#include "identify/compare.h"
#include "identify/identify.h"
#include "ingest/survey.h"
#include "report/report.h"

#define CMD "compare"

typedef struct compare_args {
    const char *measured, *simulated, *gear, *sim_gear, *out;
    char measured_buf[4096]; /* the first part, when the parts are the recording */
    int force;
    ident_analysis_params p;
    ident_compare_params cp;
} compare_args;

static const cli_opt options[] = {
    CLI_OPT_STR("gear", 0, PATH, 0, compare_args, gear, "GEAR",
                "gear file of the measurement (required)"),
    CLI_OPT_STR("sim-gear", 0, PATH, 0, compare_args, sim_gear, "GEAR",
                "gear file of the simulation (default: --gear)"),
    CLI_OPT_STR("output", 'o', PATH, 0, compare_args, out, "OUTDIR",
                "output directory; it must not exist or be empty"),
    CLI_OPT_NUM("shift", 0, DOUBLE, compare_args, cp.shift_s, &cli_row_shift_s, "S",
                "time (s) added to the simulation's clock to align it\n"
                "with the measurement (default: automatic, from the onset\n"
                "of the yaw envelopes refined by cross-correlating them)"),
    CLI_OPT_FLAG("force", 0, compare_args, force,
                 "replace an existing non-empty OUTDIR as a whole"),
    CLI_OPT_REFERENCE(compare_args, p),
    CLI_OPT_HIGHPASS(compare_args, p),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out,
        "Usage: shimmy compare MEASURED SIMULATED --gear GEAR [--sim-gear GEAR] -o OUTDIR\n"
        "                      [--shift S] [--force] [--reference MODEL] [--highpass HZ]\n"
        "MEASURED may be left out when GEAR lists the parts of the recording\n"
        "([recording] files =): they are the recording; one given must be a part.\n"
        "Compares a measured landing with a simulation of it (thesis section 6.2): both\n"
        "go through the same motion and characteristics stages, each with its own gear\n"
        "file; MEASURED and SIMULATED are recordings (CSV, MAT) or motion files written by\n"
        "`shimmy motion` (road-level y_c and psi: what a simulation usually gives).\n"
        "The simulation is brought onto the measured time base (polyphase resampling) and\n"
        "shifted in time; events are paired by overlap; per pair the differences\n"
        "(simulated minus measured) of f, lambda, eta, xi, growth rate and damping ratio\n"
        "with their standard errors, per window the same against time, and the\n"
        "Sprague & Geers magnitude, phase and combined errors and the correlation of y_c\n"
        "and psi over the overlap.\n\n"
        "OUTDIR receives:\n"
        "  comparison.json      shift_s, pairs (events, differences, metrics), summary\n"
        "  differences.csv      one row per window pair\n"
        "  report.html          the report, one self-contained file\n"
        "  report.pdf           the same report, A4\n"
        "  figures/NN_name.png  every figure (150 dpi) and .svg\n\n"
        "Options (each at most once):\n");
    cli_print_options(out, s, args);
    fprintf(out,
        "\nstdout: the shift, one line per event pair, the paths of the reports.\n"
        "Refusals (exit 1, nothing written): a side without an oscillation above the\n"
        "thresholds, no overlap after the shift, gear files whose tyre a, sigma or t_p\n"
        "differ by more than 2 %%.\n"
        "Exit status: 0 success, 1 input or processing error, 2 usage error.\n");
}

static const cli_spec spec = {CMD, options, sizeof options / sizeof options[0], print_help};

static int parse_args(int argc, char **argv, compare_args *a)
{
    memset(a, 0, sizeof *a);
    ident_analysis_params_init(&a->p);
    ident_compare_params_init(&a->cp);
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, a, &pos);
    if (rc >= 0)
        return rc;
    /* MEASURED may be left out when --gear lists the parts of the recording */
    int parts = pos.n_pos == 1 && cli_gear_lists_parts(a->gear);
    if (pos.n_pos != 2 && !parts)
        return cli_usage_error(CMD, "expected MEASURED and SIMULATED (got %zu input%s)",
                               pos.n_pos, pos.n_pos == 1 ? "" : "s");
    a->simulated = pos.pos[pos.n_pos - 1];
    if (a->gear != NULL) {
        rc = cli_recording_arg(CMD, "MEASURED", a->gear, parts ? NULL : pos.pos[0],
                               a->measured_buf, sizeof a->measured_buf, &a->measured);
        if (rc >= 0)
            return rc;
    } else {
        a->measured = pos.pos[0];
    }
    if (a->gear == NULL)
        return cli_usage_error(CMD, "--gear GEAR is required (the measurement's gear file)");
    if (a->sim_gear == NULL)
        a->sim_gear = a->gear;
    if (a->out == NULL)
        return cli_usage_error(CMD, "expected -o OUTDIR");
    return cli_check_analysis(CMD, &a->p);
}

/* ------------------------------------------------------------ a side -- */

typedef struct side {
    ingest_gear gear;
    ingest_recording rec;
    ident_analysis an;
} side;

static void side_init(side *s)
{
    ingest_gear_init(&s->gear);
    ingest_recording_init(&s->rec);
    ident_analysis_init(&s->an);
}

static void side_release(side *s)
{
    ident_analysis_release(&s->an);
    ingest_recording_release(&s->rec);
    ingest_gear_release(&s->gear);
}

/* The analysis of one side, as `shimmy identify` runs it: a motion file is
 * characterised directly, a recording goes through the motion stage. */
static shimmy_status analyse_side(const char *input, const char *gear,
                                  const ident_analysis_params *p, side *s, char *err,
                                  size_t errlen)
{
    return ident_analysis_run_file(input, gear, p, &s->gear, &s->rec, &s->an, err, errlen);
}

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s != NULL)
        snprintf(s, n, "%s/%s", a, b);
    return s;
}


static void progress(const char *what, double fraction)
{
    (void)what;
    shimmy_progress("compare", 0.5 + 0.5 * fraction);
}

static shimmy_status write_outputs(const compare_args *a, const side *m, const side *s,
                                   const ident_comparison *c, const char *dir, char *err,
                                   size_t errlen)
{
    char *p = join(dir, "comparison.json");
    json_t *root = ident_compare_json(c, &m->an, &s->an, a->measured, a->gear, a->simulated,
                                      a->sim_gear);
    shimmy_status st;
    if (p == NULL || root == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    else {
        char date[64];
        shimmy_result_date(date, sizeof date);
        json_object_set_new(root, "comparison_date", json_string(date));
        st = report_write_json(root, p, err, errlen);
    }
    json_decref(root);
    free(p);
    if (st != SHIMMY_OK)
        return st;
    p = join(dir, "differences.csv");
    st = p ? ident_compare_write_csv(c, &m->an, &s->an, p, err, errlen)
           : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    free(p);
    if (st != SHIMMY_OK)
        return st;
    char date[64];
    shimmy_result_date(date, sizeof date);
    static const char *const files[] = {"comparison.json", "differences.csv"};
    report_comparison in = {
        .measured_path = a->measured,
        .measured_gear = a->gear,
        .simulated_path = a->simulated,
        .simulated_gear = a->sim_gear,
        .date = date,
        .measured = &m->an,
        .simulated = &s->an,
        .cmp = c,
        .files = files,
        .nfiles = 2,
        .progress = progress,
    };
    return report_comparison_write(&in, dir, err, errlen);
}

static void print_result(const ident_comparison *c, const side *m, const side *s,
                         const char *out)
{
    printf("shift: %+.4f s (%s)\n", c->shift_s, c->align.automatic ? "automatic" : "given");
    for (size_t k = 0; k < c->n_pairs; k++) {
        const ident_compare_pair *pr = &c->pairs[k];
        const ident_char_event *em = &m->an.result.events[pr->measured];
        const ident_char_event *es = &s->an.result.events[pr->simulated];
        printf("pair %zu: measured event %zu (%.2f-%.2f s) ~ simulated event %zu "
               "(%.2f-%.2f s): df %+.2f %%, dlambda %+.2f %%, deta %+.2f %%, dxi %+.1f deg, "
               "dgrowth %+.2f 1/s; S&G psi %.3f, y_c %.3f\n",
               k + 1, pr->measured + 1, em->t_start_s, em->t_end_s, pr->simulated + 1,
               es->t_start_s + c->shift_s, es->t_end_s + c->shift_s, pr->d.f_pct.value,
               pr->d.lambda_pct.value, pr->d.eta_pct.value, pr->d.xi_deg.value,
               pr->d.growth_per_s.value, pr->psi.combined, pr->y_c.combined);
    }
    size_t n = strlen(out);
    while (n > 1 && out[n - 1] == '/')
        n--;
    printf("report: %.*s/report.html\n", (int)n, out);
    printf("report: %.*s/report.pdf\n", (int)n, out);
}

int cli_cmd_compare(int argc, char **argv)
{
    compare_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    char err[SHIMMY_ERRLEN];
    shimmy_adir dir = {0};
    side m, s;
    side_init(&m);
    side_init(&s);
    ident_comparison c;
    ident_comparison_init(&c);
    /* OUTDIR is checked before the long work: a usage slip fails at once */
    shimmy_status st = shimmy_adir_open(&dir, a.out, a.force, err, sizeof err);
    shimmy_progress("compare", 0.0);
    if (st == SHIMMY_OK)
        st = analyse_side(a.measured, a.gear, &a.p, &m, err, sizeof err);
    if (st == SHIMMY_OK) {
        shimmy_progress("compare", 0.25);
        st = analyse_side(a.simulated, a.sim_gear, &a.p, &s, err, sizeof err);
    }
    if (st == SHIMMY_OK) {
        shimmy_progress("compare", 0.45);
        st = ident_compare(&m.an, &s.an, &a.cp, &c, NULL, err, sizeof err);
    }
    if (st == SHIMMY_OK)
        st = write_outputs(&a, &m, &s, &c, shimmy_adir_path(&dir), err, sizeof err);
    if (st == SHIMMY_OK)
        st = shimmy_adir_commit(&dir, err, sizeof err);
    else
        shimmy_adir_abort(&dir);
    shimmy_progress_done("compare");
    if (st == SHIMMY_OK)
        print_result(&c, &m, &s, a.out);
    else
        cli_error("%s", err);
    ident_comparison_release(&c);
    side_release(&m);
    side_release(&s);
    return cli_exit_for(st);
}
