/* cmd_info.c - `shimmy info RECORDING [--gear GEAR] [--json]`: a table of
 * the channels of a recording (unit, samples, rate, duration, min, max,
 * mean, RMS, NaN count, suspected clipping, time gaps and jitter), its time
 * bases and the reader's notes; with --gear, each channel's role, the
 * conversion to SI and the sensor-layout check. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cmd_info.h"
#include "report/report.h"

typedef struct info_args {
    const char *gear, *layout;
    int json;
    ident_analysis_params p; /* the identification check's settings */
} info_args;

static const cli_opt options[] = {
    CLI_OPT_STR("gear", 0, PATH, 0, info_args, gear, "GEAR",
                "read the recording as the gear file describes it, convert\n"
                "its channels to SI and check the sensor layout (lateral\n"
                "translation and yaw of the axle must be observable)"),
    CLI_OPT_STR("output", 'o', PATH, 0, info_args, layout, "LAYOUT",
                "with --gear: the sensor layout figure (.svg, .png, .pdf:\n"
                "plan and side view of the gear frame, every sensor's\n"
                "position and axis)"),
    CLI_OPT_FLAG("json", 0, info_args, json, "the same as JSON on stdout"),
    CLI_OPT_REFERENCE(info_args, p),
    CLI_OPT_HIGHPASS(info_args, p),
    CLI_OPT_PARAM("window-cycles", DOUBLE, info_args, p.chr, ident_char_params_table,
                  "window_cycles", "N", "with --gear: identify's window length in cycles"),
    CLI_OPT_PARAM("hop-cycles", DOUBLE, info_args, p.chr, ident_char_params_table,
                  "hop_cycles", "N", "with --gear: identify's hop between windows in cycles"),
    CLI_OPT_CONV("band", 0, info_args, p, cli_conv_band, cli_show_band, "LO,HI",
                 "with --gear: identify's shimmy band in Hz, for the\nidentification check"),
};

static void usage(FILE *out, const cli_spec *s, const void *args)
{
    ingest_clip_params cp;
    ingest_time_params tp;
    ingest_clip_params_init(&cp);
    ingest_time_params_init(&tp);
    fprintf(out,
            "Usage: shimmy info RECORDING [--gear GEAR [-o LAYOUT.svg|.png|.pdf] [analysis "
            "options]] [--json]\n"
            "RECORDING may be left out when GEAR lists the parts of the recording\n"
            "([recording] files =): they are the recording; one given must be a part.\n"
            "Lists the channels of a recording (CSV or MAT): unit, samples, rate,\n"
            "duration, min, max, mean, RMS, NaN count, suspected clipping (runs of at\n"
            "least %zu samples stuck at the channel's extreme) and time gaps (intervals\n"
            "over %.1f x the median) or jitter (RMS interval deviation over %g %%).\n"
            "\nOptions (each at most once):\n",
            cp.min_run, tp.gap_factor, 100.0 * tp.jitter_tol);
    cli_print_options(out, s, args);
    fprintf(out, "\nExit status: 0 success, 1 input or processing error, 2 usage error.\n");
}

static const cli_spec spec = {"info", options, sizeof options / sizeof options[0], usage};

static void info_release(info_data *d)
{
    ingest_recording_release(&d->rec);
    ingest_gear_release(&d->gear);
    ingest_survey_release(&d->survey);
    free(d->channels);
    ident_layout_release(&d->layout[0]);
    ident_layout_release(&d->layout[1]);
}

/* Reads, converts and checks everything; prints the error and returns the
 * exit code on failure, 0 on success. */
static int gather(info_data *d, const char *gear_path)
{
    char err[SHIMMY_ERRLEN];
    shimmy_status st = ingest_load(d->path, gear_path, &d->gear, &d->rec, err, sizeof err);
    if (st != SHIMMY_OK)
        goto fail;
    d->have_gear = gear_path != NULL;
    st = ingest_survey(&d->rec, NULL, NULL, &d->survey, err, sizeof err);
    if (st != SHIMMY_OK)
        goto fail;
    d->channels = calloc(d->rec.n_channels ? d->rec.n_channels : 1, sizeof *d->channels);
    if (d->channels == NULL) {
        st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
        goto fail;
    }
    for (size_t c = 0; c < d->rec.n_channels; c++) {
        d->channels[c].st = &d->survey.stats[c];
        d->channels[c].gear =
            d->have_gear ? ingest_gear_find(&d->gear, d->rec.channels[c].name) : NULL;
    }
    if (d->have_gear) {
        int any[2] = {0, 0};
        for (size_t i = 0; i < d->gear.n_channels; i++) {
            ingest_role r = d->gear.channels[i].role;
            any[IDENT_LAYOUT_ACCELERATION] |= r == INGEST_ROLE_ACCELERATION;
            any[IDENT_LAYOUT_DISPLACEMENT] |=
                r == INGEST_ROLE_DISPLACEMENT || r == INGEST_ROLE_ANGLE;
        }
        if (!any[0] && !any[1]) {
            st = shimmy_errf(err, sizeof err, SHIMMY_ERR_INVALID,
                             "%s: no acceleration, displacement or angle channels: the "
                             "lateral motion and yaw of the axle cannot be found",
                             d->gear.path);
            goto fail;
        }
        for (int k = 0; k < 2; k++) {
            if (!any[k])
                continue;
            st = ident_layout_from_gear(&d->gear, (ident_layout_kind)k, &d->layout_params,
                                        &d->layout[k], err, sizeof err);
            if (st != SHIMMY_OK)
                goto fail;
            d->have_layout[k] = 1;
        }
        ident_plaus_params pp;
        ident_plaus_params_init(&pp);
        ident_plaus_gear(&d->gear, &pp, &d->plaus);
        st = ident_plaus_recording(&d->rec, &d->gear, &pp, &d->plaus);
        if (st != SHIMMY_OK) {
            /* incomplete checks must not print as "validation: ok" */
            shimmy_errf(err, sizeof err, st, "%s: out of memory in the plausibility checks",
                        d->path);
            goto fail;
        }
        /* the same checks as identify and motion: the identification runs
         * (identify's settings, or the analysis options given), so
         * "validation: ok" means the analysis will */
        ident_analysis an;
        ident_analysis_init(&an);
        st = ident_analysis_run(&d->rec, &d->gear, &d->analysis_params, &an, err, sizeof err);
        if (st == SHIMMY_OK) {
            d->analysis_events = an.result.n_events;
            snprintf(d->analysis_verdict, sizeof d->analysis_verdict, "%s",
                     ident_verdict_name(an.result.verdict));
        }
        ident_analysis_release(&an);
        if (st == SHIMMY_ERR_NOMEM)
            goto fail; /* not a refusal of the recording: the machine's limit */
        if (st != SHIMMY_OK) {
            snprintf(d->analysis_error, sizeof d->analysis_error, "%s", err);
            st = SHIMMY_OK;
        }
    }
    return 0;
fail:
    cli_error("%s", err);
    return cli_exit_for(st);
}

/* Prints a number in a fixed width; "-" for NaN. */
static void put_num(double v, int width)
{
    if (isnan(v))
        printf(" %*s", width, "-");
    else
        printf(" %*.*g", width, width - 6 > 4 ? width - 6 : 4, v);
}

static void unit_text(const ingest_channel *ch, const info_channel *s, char *buf, size_t len)
{
    const char *from = s->gear && s->gear->unit ? s->gear->unit : ch->unit_file;
    if (ch->converted)
        snprintf(buf, len, "%s -> %s", from[0] ? from : "?", ch->unit);
    else
        snprintf(buf, len, "%s", ch->unit[0] ? ch->unit : "-");
}

static void print_text(const info_data *d)
{
    const ingest_recording *rec = &d->rec;
    printf("recording: %s (%s%s%s)\n", d->path, ingest_format_name(rec->format),
           rec->format_detail ? ", " : "", rec->format_detail ? rec->format_detail : "");
    for (size_t i = 0; i < rec->n_parts; i++) {
        char part[1024];
        ingest_part_describe(&rec->parts[i], part, sizeof part);
        printf("  file %zu: %s\n", i + 1, part);
    }
    for (size_t i = 0; i < rec->n_timebases; i++) {
        const ingest_timebase *tb = &rec->timebases[i];
        const ingest_time_result *tr = &d->survey.time[i];
        printf("time base %zu: source %s, %zu samples, t0 %.9g s, rate %.9g Hz, %s", i + 1,
               tb->source, tb->n, tb->t0_s, tb->rate_hz,
               tr->uniform ? "uniform" : "explicit times");
        if (!tr->uniform && isfinite(tr->median_dt_s))
            printf(", median interval %.6g s, %zu gap%s, jitter %.3g %%%s", tr->median_dt_s,
                   tr->n_gaps, tr->n_gaps == 1 ? "" : "s", 100.0 * tr->jitter,
                   tr->jitter_flag ? " (JITTER)" : "");
        if (tr->n_gaps > 0)
            printf("; first gap at %.9g s, largest %.6g s", tr->first_gap_s,
                   tr->largest_gap_s);
        if (tb->fitted)
            printf("; rate and start fitted to the times: resolution %.3g s, residual %.3g s "
                   "(RMS %.3g s)%s",
                   tb->resolution_s, tb->residual_s, tb->residual_rms_s,
                   tb->jittered ? ", JITTER beyond the resolution" : "");
        char clock[64];
        ingest_timebase_clock(tb, tb->t0_s, clock, sizeof clock);
        if (clock[0] != '\0')
            printf("; starts %s", clock);
        printf("\n");
    }

    int wname = 7, wunit = 4, wrole = 4;
    char ubuf[160];
    for (size_t c = 0; c < rec->n_channels; c++) {
        int n = (int)strlen(rec->channels[c].name);
        wname = n > wname ? n : wname;
        unit_text(&rec->channels[c], &d->channels[c], ubuf, sizeof ubuf);
        n = (int)strlen(ubuf);
        wunit = n > wunit ? n : wunit;
        if (d->channels[c].gear) {
            n = (int)strlen(ingest_role_name(d->channels[c].gear->role));
            wrole = n > wrole ? n : wrole;
        }
    }
    printf("\n%-*s", wname, "channel");
    if (d->have_gear)
        printf("  %-*s", wrole, "role");
    printf("  %-*s %9s %9s %11s %11s %11s %11s %11s %6s  %-26s %s\n", wunit, "unit", "samples",
           "rate_Hz", "duration_s", "min [unit]", "max [unit]", "mean [unit]", "rms [unit]",
           "nan", "clipping (runs/samples@s)", "time");
    for (size_t c = 0; c < rec->n_channels; c++) {
        const ingest_channel *ch = &rec->channels[c];
        const info_channel *s = &d->channels[c];
        const ingest_time_result *tr = &d->survey.time[ch->timebase];
        printf("%-*s", wname, ch->name);
        if (d->have_gear)
            printf("  %-*s", wrole, s->gear ? ingest_role_name(s->gear->role) : "-");
        unit_text(ch, s, ubuf, sizeof ubuf);
        printf("  %-*s %9zu", wunit, ubuf, s->st->n);
        put_num(s->st->rate_hz > 0 ? s->st->rate_hz : NAN, 9);
        put_num(s->st->duration_s, 11);
        put_num(s->st->clip.min, 11);
        put_num(s->st->clip.max, 11);
        put_num(s->st->mean, 11);
        put_num(s->st->rms, 11);
        printf(" %6zu  ", s->st->nan_count);
        char clip[64];
        if (s->st->clip.n_runs > 0)
            snprintf(clip, sizeof clip, "CLIPPED %zu/%zu@%.6g", s->st->clip.n_runs,
                     s->st->clip.n_samples, s->st->clip_first_s);
        else
            snprintf(clip, sizeof clip, "%s", s->st->clip.constant ? "constant" : "-");
        printf("%-26s ", clip);
        if (tr->n_gaps > 0)
            printf("GAPS %zu@%.6g%s\n", tr->n_gaps, tr->first_gap_s,
                   tr->jitter_flag ? " JITTER" : "");
        else
            printf("%s\n", tr->jitter_flag ? "JITTER" : "ok");
    }
    if (rec->n_events > 0) {
        printf("\nevents of the recording:\n");
        for (size_t i = 0; i < rec->n_events; i++) {
            const ingest_event *ev = &rec->events[i];
            char clock[64];
            ingest_timebase_clock(&rec->timebases[ev->timebase], ev->t_s, clock, sizeof clock);
            printf("  %.9g s%s%s%s: %s (column '%s', line %zu)\n", ev->t_s, clock[0] ? " (" : "",
                   clock, clock[0] ? ")" : "", ev->label, ev->source, ev->line);
        }
    }
    if (rec->n_notes > 0) {
        printf("\nnotes:\n");
        for (size_t i = 0; i < rec->n_notes; i++)
            printf("  - %s\n", rec->notes[i]);
    }
    if (!d->have_gear)
        return;
    const ingest_gear *g = &d->gear;
    printf("\ngear file: %s\n", g->path);
    const double *vals[] = {&g->loaded_radius_m, &g->rolling_radius_m,
                            &g->half_contact_length_m, &g->relaxation_length_m,
                            &g->pneumatic_trail_m};
    const char *labels[] = {"loaded radius R", "rolling radius R_e", "half contact length a",
                            "relaxation length sigma", "pneumatic trail t_p"};
    for (int i = 0; i < 5; i++)
        if (isfinite(*vals[i])) {
            printf("  %-24s %.6g m", labels[i], *vals[i]);
            if (i >= 3 && isfinite(g->half_contact_length_m))
                printf(" (%.4g a)", *vals[i] / g->half_contact_length_m);
            printf("\n");
        } else if (i >= 3 && isfinite(i == 3 ? g->relaxation_length_per_a
                                               : g->pneumatic_trail_per_a)) {
            /* tyre load: a multiple of an a that comes from the strut load */
            printf("  %-24s %.4g a\n", labels[i],
                   i == 3 ? g->relaxation_length_per_a : g->pneumatic_trail_per_a);
        }
    /* tyre load */
    if (isfinite(g->piston_area_m2))
        printf("  %-24s %.6g m^2, %u wheel(s) per strut\n", "piston area A0",
               g->piston_area_m2, g->wheels_per_strut);
    if (isfinite(g->precharge_pressure_pa))
        printf("  %-24s P0 %.6g Pa, V0 %.6g m^3, n %.4g\n", "strut gas (eq. 5.1)",
               g->precharge_pressure_pa, g->initial_gas_volume_m3, g->polytropic_exponent);
    if (isfinite(g->unloaded_radius_m))
        printf("  %-24s R0 %.6g m, c_z %.6g N/m\n", "tyre (a from load)",
               g->unloaded_radius_m, g->vertical_stiffness_npm);
    for (size_t i = 0; i < g->n_channels; i++)
        if (g->channels[i].role == INGEST_ROLE_ACCELERATION ||
            g->channels[i].role == INGEST_ROLE_DISPLACEMENT ||
            g->channels[i].role == INGEST_ROLE_ANGLE) {
            const ingest_gear_channel *gc = &g->channels[i];
            printf("  %-24s %s", gc->name, ingest_role_name(gc->role));
            if (gc->has_position)
                printf(" at (%.4g, %.4g, %.4g) m", gc->position_m[0], gc->position_m[1],
                       gc->position_m[2]);
            printf(" axis (%.4g, %.4g, %.4g)\n", gc->axis[0], gc->axis[1], gc->axis[2]);
        }
    for (int k = 0; k < 2; k++) {
        if (!d->have_layout[k])
            continue;
        char text[256];
        ident_layout_describe(&d->layout[k], text, sizeof text);
        printf("%s layout: %zu sensors; %s; condition number %.4g\n",
               k == IDENT_LAYOUT_ACCELERATION ? "accelerometer" : "displacement-sensor",
               d->layout[k].n_sensors, text, d->layout[k].condition);
    }
    const char *with = d->analysis_given ? "the analysis options given" : "the default settings";
    if (d->analysis_error[0] != '\0')
        printf("identification: REFUSED with %s: %s\n", with, d->analysis_error);
    else
        printf("identification: runs with %s (%zu event%s, verdict %s)\n", with,
               d->analysis_events, d->analysis_events == 1 ? "" : "s", d->analysis_verdict);
    for (size_t i = 0; i < d->plaus.n; i++)
        printf("plausibility: %s: %s\n", ident_plaus_level_name(d->plaus.items[i].level),
               d->plaus.items[i].text);
    int worst = ident_plaus_worst(&d->plaus);
    if (d->analysis_error[0] != '\0')
        printf("validation: FAILED (identify and motion would refuse this recording with "
               "this gear file: see 'identification' above)\n");
    else if (worst == IDENT_PLAUS_ERROR)
        printf("validation: FAILED (the plausibility error above: the gear file cannot be "
               "right)\n");
    else if (worst == IDENT_PLAUS_WARNING)
        printf("validation: ok, with warnings (every gear channel found and converted to "
               "SI; lateral translation and yaw observable; see the plausibility warnings "
               "above)\n");
    else
        printf("validation: ok (every gear channel found and converted to SI; lateral "
               "translation and yaw observable)\n");
}

int cli_cmd_info(int argc, char **argv)
{
    info_args a;
    memset(&a, 0, sizeof a);
    ident_analysis_params_init(&a.p);
    cli_args pos;
    int prc = cli_parse(&spec, argc, argv, &a, &pos);
    if (prc >= 0)
        return prc;
    const char *path = pos.n_pos > 0 ? pos.pos[0] : NULL, *gear_path = a.gear,
               *layout_path = a.layout;
    int json = a.json;
    if (pos.n_pos > 1)
        return cli_usage_error("info", "expected one RECORDING, got '%s' and '%s'", path,
                               pos.pos[1]);
    /* identify's analysis options, for the identification check: given when
     * any of them is on the command line (long options are never abbreviated) */
    static const char *const analysis_opts[] = {"--reference", "--highpass",
                                                "--window-cycles", "--hop-cycles", "--band"};
    int given = 0;
    for (int i = 1; i < argc; i++)
        for (size_t k = 0; k < sizeof analysis_opts / sizeof analysis_opts[0]; k++) {
            size_t n = strlen(analysis_opts[k]);
            if (strncmp(argv[i], analysis_opts[k], n) == 0 &&
                (argv[i][n] == '\0' || argv[i][n] == '='))
                given = 1;
        }
    ident_analysis_params analysis = a.p;
    char path_buf[4096];
    prc = cli_recording_arg("info", "RECORDING", gear_path, path, path_buf, sizeof path_buf,
                            &path);
    if (prc >= 0)
        return prc;
    if (layout_path != NULL && gear_path == NULL)
        return cli_usage_error("info", "-o LAYOUT needs --gear GEAR (the layout figure shows "
                                       "the gear file's sensors)");
    if (given && gear_path == NULL)
        return cli_usage_error("info", "--reference, --highpass, --window-cycles, --hop-cycles "
                                       "and --band need --gear GEAR (they set the "
                                       "identification check)");
    int hrc = given ? cli_check_analysis("info", &analysis) : -1;
    if (hrc >= 0)
        return hrc;

    info_data d;
    memset(&d, 0, sizeof d);
    d.path = path;
    ingest_recording_init(&d.rec);
    ingest_gear_init(&d.gear);
    ident_layout_init(&d.layout[0]);
    ident_layout_init(&d.layout[1]);
    ingest_survey_init(&d.survey);
    ident_plaus_init(&d.plaus);
    ident_layout_params_init(&d.layout_params);
    d.analysis_params = analysis;
    d.analysis_given = given;
    int rc = gather(&d, gear_path);
    if (rc == 0) {
        if (json)
            rc = cli_info_print_json(&d) == 0 ? CLI_EXIT_OK : CLI_EXIT_ERROR;
        else
            print_text(&d);
        if (rc == 0 && (ident_plaus_worst(&d.plaus) == IDENT_PLAUS_ERROR ||
                        d.analysis_error[0] != '\0'))
            rc = CLI_EXIT_ERROR;
        if (layout_path != NULL) {
            static report_layout_sensor sensors[64];
            report_layout lay;
            report_layout_from_gear(&d.gear, sensors, &lay);
            lay.title = "Sensor layout in the gear frame (x forward, y left, z up)";
            report_figure fig = report_figure_layout(&lay);
            char err[SHIMMY_ERRLEN];
            shimmy_status st = report_figure_render(&fig, layout_path, err, sizeof err);
            if (st != SHIMMY_OK) {
                cli_error("%s", err);
                rc = cli_exit_for(st);
            }
        }
        if (fflush(stdout) != 0 || ferror(stdout)) {
            cli_error("cannot write to stdout");
            rc = CLI_EXIT_ERROR;
        }
    }
    info_release(&d);
    return rc;
}
