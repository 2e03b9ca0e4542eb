/* cmd_analyse.c - `shimmy analyse RECORDING --gear GEAR -o OUTDIR [--force]`:
 * the whole investigation (ident_investigate: ingest, axle motion,
 * characteristics, energy judgement, verdict, landing events) and its
 * report (report_investigation_write: report.html, report.pdf, the figures
 * as PNG and SVG, characteristics.csv, motion.mat and summary.json), written
 * into OUTDIR as one transaction (common/adir.h: a failed or interrupted
 * run leaves OUTDIR as it was; --force replaces it as a whole). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "common/adir.h"
#include "common/numeric.h"
#include "identify/investigation.h"
#include "model/gear.h"
#include "report/report.h"

#define CMD "analyse"

typedef struct analyse_args {
    const char *input, *gear, *out, *model;
    char input_buf[4096]; /* the first part, when the parts are the recording */
    int force;
    double range[2]; /* --from, --to (s), NAN: open */
    cli_provenance pv; /* command line, input hashes */
    ident_analysis_params p;
} analyse_args;

static const cli_opt options[] = {
    CLI_OPT_STR("gear", 0, PATH, 0, analyse_args, gear, "GEAR",
                "gear file (required): channels, layout, tyre a, sigma, t_p"),
    CLI_OPT_STR("output", 'o', PATH, 0, analyse_args, out, "OUTDIR",
                "output directory; it must not exist or be empty"),
    CLI_OPT_FLAG("force", 0, analyse_args, force,
                 "replace an existing non-empty OUTDIR as a whole (the new\n"
                 "one is written beside it, then swapped in one step)"),
    CLI_ANALYSIS_OPTS(analyse_args, p, range),
    CLI_OPT_STR("model", 0, PATH, 0, analyse_args, model, "MODEL.ini",
                "a gear model (see `shimmy stability`): its modes at the\n"
                "main event's speed join the event's stability-circle\n"
                "figure and a table \"predicted against measured\""),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out,
            "Usage: shimmy analyse RECORDING --gear GEAR -o OUTDIR [--force] [options]\n"
            "RECORDING may be left out when GEAR lists the parts of the recording\n"
            "([recording] files =): they are the recording; one given must be a part.\n"
            "Runs the whole investigation of a landing recording (CSV or MAT): axle motion\n"
            "from the accelerometers (thesis section 6.1), shimmy characteristics per window,\n"
            "events, the energy judgement with the W = 0 circles of the tyre models\n"
            "(section 2.3) and the verdict, and writes the investigation report.\n\n"
            "OUTDIR receives:\n"
            "  report.html          the report, one self-contained file (inline SVG figures)\n"
            "  report.pdf           the same report, A4\n"
            "  figures/NN_name.png  every figure (150 dpi) and .svg\n"
            "  characteristics.csv  one row per analysis window (as `shimmy identify`)\n"
            "  motion.mat           the axle motion (as `shimmy motion`), MAT v5\n"
            "  summary.json         events, verdicts, reasons, landing events, settings\n\n"
            "Options (each at most once):\n");
    cli_print_options(out, s, args);
    fprintf(out,
            "\nstdout: one line per event, the verdict, and the paths of report.html and\n"
            "report.pdf. Progress goes to stderr when it is a terminal.\n"
            "Exit status: 0 success (whatever the verdict), 1 input or processing error,\n"
            "2 usage error.\n");
}

static const cli_spec spec = {CMD, options, sizeof options / sizeof options[0], print_help};

static int parse_args(int argc, char **argv, analyse_args *a)
{
    memset(a, 0, sizeof *a);
    ident_analysis_params_init(&a->p);
    a->range[0] = a->range[1] = NAN;
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, a, &pos);
    if (rc >= 0)
        return rc;
    if (pos.n_pos > 1)
        return cli_usage_error(CMD, "expected one RECORDING, got '%s' and '%s'", pos.pos[0],
                               pos.pos[1]);
    rc = cli_recording_arg(CMD, "RECORDING", a->gear, pos.n_pos > 0 ? pos.pos[0] : NULL,
                           a->input_buf, sizeof a->input_buf, &a->input);
    if (rc >= 0)
        return rc;
    if (a->gear == NULL)
        return cli_usage_error(CMD, "--gear GEAR is required (channels and tyre parameters)");
    if (a->out == NULL)
        return cli_usage_error(CMD, "expected -o OUTDIR");
    return cli_check_analysis(CMD, &a->p);
}

static void progress(const char *what, double fraction)
{
    (void)what;
    shimmy_progress("analyse", 0.3 + 0.7 * fraction);
}

/* A gear model's modes at the main event's speed (--model). */
typedef struct prediction {
    model_gear model;
    model_gear_mode modes[MODEL_GEAR_MAX_N];
    size_t n_modes;
    int has_modes;
    double v_mps;
} prediction;

static shimmy_status predict(const char *model_path, const ident_investigation *inv,
                             prediction *pr, char *err, size_t errlen)
{
    const ident_char_result *r = &inv->an.result;
    long me = report_analysis_main_event(r);
    if (me < 0 || !(r->events[me].v_mps.median > 0))
        return SHIMMY_OK; /* no event: nothing to predict against */
    pr->v_mps = r->events[me].v_mps.median;
    shimmy_status st = model_gear_modes(&pr->model, pr->v_mps, pr->modes, &pr->n_modes, err,
                                        errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "%s at %.2f m/s", model_path, pr->v_mps);
        return st;
    }
    pr->has_modes = 1;
    return SHIMMY_OK;
}

static void print_result(const ident_char_result *r, const ident_motion_settings *ms,
                         const prediction *pr, const char *out)
{
    /* absolute times: each event's wall-clock start, as identify prints it */
    ingest_timebase tb;
    memset(&tb, 0, sizeof tb);
    tb.origin = ms->time_origin;
    tb.origin_s = ms->time_origin_s;
    for (size_t e = 0; e < r->n_events; e++) {
        const ident_char_event *ev = &r->events[e];
        char clock[64], at[80] = "";
        ingest_timebase_clock(&tb, ev->t_start_s, clock, sizeof clock);
        if (clock[0] != '\0')
            snprintf(at, sizeof at, " (from %s)", clock);
        printf("event %zu: %.2f-%.2f s%s: %s (f %.2f Hz, lambda %.2f m = %.1fa, eta %.3f m, "
               "xi %.0f deg, growth %+.2f 1/s)\n",
               e + 1, ev->t_start_s, ev->t_end_s, at, ident_verdict_name(ev->verdict),
               ev->f_hz.median, ev->lambda_m.median, ev->lambda_over_a.median,
               ev->eta_m.median, ev->xi_deg.median, ev->growth_per_s);
        if (isfinite(ev->peak_psi_rad)) {
            printf("  peak yaw %.2f deg at %.2f s", SHIMMY_DEG_PER_RAD * ev->peak_psi_rad,
                   ev->t_peak_psi_s);
            if (isfinite(ev->peak_y_c_m))
                printf("; peak y_c %.1f mm at %.2f s", 1e3 * ev->peak_y_c_m, ev->t_peak_y_c_s);
            printf("%s\n", ev->yaw_only_windows ? "; yaw only (lateral invalid) in part" : "");
        }
        if (ev->decay_of >= 0)
            printf("  the decay of event %ld, not a new occurrence\n", ev->decay_of + 1);
    }
    printf("verdict: %s\n", ident_verdict_name(r->verdict));
    for (size_t k = 0, j = 0; pr->has_modes && k < pr->n_modes; k++)
        if (pr->modes[k].im > 0)
            printf("model mode %zu at %.2f m/s: f %.2f Hz, damping %.2f %%, eta %.3f m, xi %.0f "
                   "deg, lambda %.2f m\n",
                   ++j, pr->v_mps, pr->modes[k].freq_hz, 100 * pr->modes[k].damping,
                   pr->modes[k].eta_m, pr->modes[k].xi_deg, pr->modes[k].wavelength_m);
    size_t n = strlen(out);
    while (n > 1 && out[n - 1] == '/')
        n--;
    printf("report: %.*s/report.html\n", (int)n, out);
    printf("report: %.*s/report.pdf\n", (int)n, out);
}

int cli_cmd_analyse(int argc, char **argv)
{
    analyse_args a;
    cli_provenance pv;
    cli_provenance_command(argc, argv, &pv);
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    a.pv = pv;
    char err[SHIMMY_ERRLEN];
    const char *inputs[] = {a.input, a.gear};
    if (shimmy_check_output_path(a.out, "-o", inputs, 2, err, sizeof err) != SHIMMY_OK) {
        cli_error("%s", err);
        return CLI_EXIT_ERROR;
    }
    if (cli_provenance_hash(&a.pv, a.input, a.gear, err, sizeof err) != SHIMMY_OK) {
        cli_error("%s", err);
        return CLI_EXIT_ERROR;
    }
    ident_investigation inv;
    shimmy_adir dir = {0};
    static prediction pr; /* large (the modes): not on the stack */
    memset(&pr, 0, sizeof pr);
    ident_investigation_init(&inv);
    model_gear_init(&pr.model);
    /* OUTDIR and the model file are checked before the long work */
    shimmy_status st = shimmy_adir_open(&dir, a.out, a.force, err, sizeof err);
    if (st == SHIMMY_OK && a.model != NULL)
        st = model_gear_read(a.model, NULL, 0, &pr.model, err, sizeof err);
    shimmy_progress("analyse", 0.0);
    if (st == SHIMMY_OK)
        st = ident_investigate_range(a.input, a.gear, a.range[0], a.range[1], &a.p, &inv, err,
                                     sizeof err);
    inv.provenance = a.pv;
    if (st == SHIMMY_OK && a.model != NULL)
        st = predict(a.model, &inv, &pr, err, sizeof err);
    shimmy_progress("analyse", 0.3);
    report_prediction rp = {a.model, pr.v_mps, pr.modes, pr.n_modes};
    if (st == SHIMMY_OK)
        st = report_investigation_write(&inv, pr.has_modes ? &rp : NULL, NULL, &dir, progress,
                                        err, sizeof err);
    if (st == SHIMMY_OK)
        st = shimmy_adir_commit(&dir, err, sizeof err);
    else
        shimmy_adir_abort(&dir);
    shimmy_progress_done("analyse");
    if (st == SHIMMY_OK) {
        print_result(&inv.an.result, &inv.an.motion.settings, &pr, a.out);
        cli_print_plausibility(stdout, &inv.an.plaus);
    } else
        cli_error("%s", err);
    ident_investigation_release(&inv);
    model_gear_release(&pr.model);
    return cli_exit_for(st);
}
