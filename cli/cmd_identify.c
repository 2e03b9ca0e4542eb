/* cmd_identify.c - `shimmy identify RECORDING|MOTION --gear GEAR -o
 * CHARACTERISTICS.csv [--json SUMMARY.json]`: shimmy characteristics per
 * window, events, energy judgement and verdict (identify/analysis.h). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "identify/identify.h"
#include "identify/segmented.h"
#include "ingest/survey.h"
#include "report/report.h"
#include "common/numeric.h"

#define CMD "identify"

typedef struct identify_args {
    const char *input, *gear, *out, *json;
    char input_buf[4096]; /* the first part, when the parts are the recording */
    ident_analysis_params p;
    ident_segment_params seg; /* --segment */
    double range[2]; /* --from, --to (s), NAN: open */
} identify_args;

static const cli_opt options[] = {
    CLI_OPT_STR("gear", 0, PATH, 0, identify_args, gear, "GEAR", "gear file (required)"),
    CLI_OPT_STR("output", 'o', PATH, 0, identify_args, out, "FILE",
                "characteristics table, CSV (- for stdout)"),
    CLI_OPT_STR("json", 0, PATH, 0, identify_args, json, "FILE",
                "JSON summary: events, verdicts, reasons, settings"),
    CLI_ANALYSIS_OPTS(identify_args, p, range),
    CLI_OPT_PARAM("segment", DOUBLE, identify_args, seg, ident_segment_params_table,
                  "segment_s", "S",
                  "process the recording in segments of S s (0: whole; default: whole\n"
                  "when shorter than 600 s or its file below 64 MiB, else 300 s)"),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out,
            "Usage: shimmy identify RECORDING|MOTION --gear GEAR -o CHARACTERISTICS.csv\n"
            "                       [--json SUMMARY.json] [options]\n"
            "RECORDING may be left out when GEAR lists the parts of the recording\n"
            "([recording] files =): they are the recording; one given must be a part.\n"
            "Measures the shimmy characteristics of the axle motion (thesis section 6.1,\n"
            "figure 6.11) in windows of a few cycles: frequency, ground speed, wavelength,\n"
            "amplitude ratio eta, phase xi, growth rate; groups windows into events; judges\n"
            "each event with the W = 0 energy circles of the tyre models (section 2.3) and\n"
            "gives a verdict: shimmy, damped, forced, other or none.\n"
            "The input is a recording (its motion is computed as `shimmy motion` does) or\n"
            "a motion file written by `shimmy motion`. The gear file gives the tyre's a,\n"
            "sigma and t_p (default sigma = 3a, t_p = 0.5a as in section 6.1); without a,\n"
            "a comes per sample from the strut load when the gear file has the tyre data\n"
            "(README.md, \"The gear file\").\n"
            "A long recording is processed in segments (--segment), so that the memory\n"
            "is that of a segment; the table and the verdicts are those of the whole\n"
            "record (README.md, \"Long recordings\").\n\n"
            "Options (each at most once):\n");
    cli_print_options(out, s, args);
    fprintf(out,
            "\nstdout: one line per event with its verdict, then the recording's verdict.\n"
            "Exit status: 0 success (whatever the verdict), 1 input or processing error,\n"
            "2 usage error.\n");
}

static const cli_spec spec = {CMD, options, sizeof options / sizeof options[0], print_help};

/* Returns -1 to go on, else the exit code (help or usage error). */
static int parse_args(int argc, char **argv, identify_args *a)
{
    memset(a, 0, sizeof *a);
    ident_analysis_params_init(&a->p);
    ident_segment_params_init(&a->seg);
    a->range[0] = a->range[1] = NAN;
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, a, &pos);
    if (rc >= 0)
        return rc;
    if (pos.n_pos > 1)
        return cli_usage_error(CMD, "expected one input, got '%s' and '%s'", pos.pos[0],
                               pos.pos[1]);
    rc = cli_recording_arg(CMD, "RECORDING or MOTION file", a->gear,
                           pos.n_pos > 0 ? pos.pos[0] : NULL, a->input_buf,
                           sizeof a->input_buf, &a->input);
    if (rc >= 0)
        return rc;
    if (a->gear == NULL)
        return cli_usage_error(CMD, "--gear GEAR is required (channels and tyre "
                                    "parameters)");
    if (a->out == NULL)
        return cli_usage_error(CMD, "expected -o CHARACTERISTICS.csv");
    if (a->seg.segment_s > 0 && a->seg.segment_s < 10)
        return cli_usage_error(CMD, "--segment: %g s: must be 0 (the whole record) or at "
                                    "least 10 s",
                               a->seg.segment_s);
    return cli_check_analysis(CMD, &a->p);
}

static void print_verdicts(const ident_char_result *r, const ident_motion_settings *ms)
{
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
        printf("event %zu: %.2f-%.2f s%s: %s (f %.2f Hz, lambda %.2f m = %.1fa, "
               "eta %.3f m, xi %.0f deg, growth %+.2f 1/s)\n",
               e + 1, ev->t_start_s, ev->t_end_s, at, ident_verdict_name(ev->verdict),
               ev->f_hz.median, ev->lambda_m.median, ev->lambda_over_a.median,
               ev->eta_m.median, ev->xi_deg.median, ev->growth_per_s);
        if (isfinite(ev->peak_psi_rad)) {
            printf("  peak yaw %.2f deg at %.2f s", ev->peak_psi_rad * SHIMMY_DEG_PER_RAD,
                   ev->t_peak_psi_s);
            if (isfinite(ev->peak_y_c_m))
                printf("; peak y_c %.1f mm at %.2f s", 1e3 * ev->peak_y_c_m, ev->t_peak_y_c_s);
            printf("%s\n", ev->yaw_only_windows ? "; yaw only (lateral invalid) in part" : "");
        }
        if (ev->decay_of >= 0)
            printf("  the decay of event %ld, not a new occurrence\n", ev->decay_of + 1);
    }
    printf("verdict: %s\n", ident_verdict_name(r->verdict));
    if (r->n_events == 0)
        for (size_t i = 0; i < r->n_reasons; i++)
            printf("  %s\n", r->reasons[i]);
}

static shimmy_status write_json(const ident_analysis *an, const identify_args *a,
                                const cli_provenance *pv, const ingest_gear *gear,
                                const ident_segment_info *si, char *err, size_t errlen)
{
    json_t *root = ident_analysis_summary_json(an, a->input, a->gear);
    if (root == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (cli_provenance_json(root, pv, gear) != 0 ||
        ident_segment_settings_json(root, si) != 0) {
        json_decref(root);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    shimmy_status st = report_write_json(root, a->json, err, errlen);
    json_decref(root);
    return st;
}

int cli_cmd_identify(int argc, char **argv)
{
    cli_provenance pv;
    cli_provenance_command(argc, argv, &pv);
    identify_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;

    char err[SHIMMY_ERRLEN];
    const char *inputs[] = {a.input, a.gear};
    if (shimmy_check_output_path(a.out, "-o", inputs, 2, err, sizeof err) != SHIMMY_OK ||
        shimmy_check_output_path(a.json, "--json", inputs, 2, err, sizeof err) != SHIMMY_OK) {
        cli_error("%s", err);
        return CLI_EXIT_ERROR;
    }
    ingest_gear gear;
    ingest_recording rec;
    ident_analysis an;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    ident_analysis_init(&an);
    ident_segment_info si;
    cli_hash_task hash; /* the summary's input hashes, beside the analysis */
    if (a.json != NULL)
        cli_provenance_hash_begin(&hash, &pv, a.input, a.gear);
    shimmy_status st = ident_analysis_run_segmented(a.input, a.gear, a.range[0], a.range[1],
                                                    &a.p, &a.seg, &gear, &rec, &an, &si, err,
                                                    sizeof err);
    if (a.json != NULL) {
        char herr[SHIMMY_ERRLEN];
        shimmy_status hst = cli_provenance_hash_end(&hash, herr, sizeof herr);
        if (st == SHIMMY_OK && hst != SHIMMY_OK) {
            st = hst;
            snprintf(err, sizeof err, "%s", herr);
        }
    }
    if (st == SHIMMY_OK)
        st = ident_char_write_csv(&an.result, a.out, err, sizeof err);
    if (st == SHIMMY_OK && a.json != NULL)
        st = write_json(&an, &a, &pv, &gear, &si, err, sizeof err);
    if (st == SHIMMY_OK && strcmp(a.out, "-") != 0 &&
        (a.json == NULL || strcmp(a.json, "-") != 0)) {
        print_verdicts(&an.result, &an.motion.settings);
        cli_print_plausibility(stdout, &an.plaus);
    }
    if (st != SHIMMY_OK)
        cli_error("%s", err);
    ident_analysis_release(&an);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    return cli_exit_for(st);
}
