/* cmd_motion.c - `shimmy motion RECORDING --gear GEAR -o MOTION.csv|.mat
 * [--highpass HZ]`: the axle motion (identify/motion.h)
 * written as a motion file that `shimmy identify` and MATLAB, Octave or
 * Python read. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "cli/cli.h"
#include "identify/identify.h"
#include "ingest/survey.h"

typedef struct motion_args {
    const char *gear, *out;
    double range[2]; /* --from, --to (s), NAN: open */
    ident_motion_params p;
} motion_args;

static const cli_opt options[] = {
    CLI_OPT_STR("gear", 0, PATH, 0, motion_args, gear, "GEAR",
                "gear file describing the channels (required)"),
    CLI_OPT_STR("output", 'o', PATH, 0, motion_args, out, "FILE",
                "motion file: .csv (settings in '#' lines, then columns\n"
                "time_s, y_axle_m, y_c_m, psi_deg, phi_deg, v_mps,\n"
                "[strut_deflection_m,] [wheel_1_hz, ...,] valid), .mat\n"
                "(MAT v5), or - (CSV on stdout)"),
    CLI_OPT_PARAM("highpass", DOUBLE, motion_args, p, ident_motion_params_table, "highpass_hz",
                  "HZ",
                  "high-pass corner (below the 5-40 Hz shimmy band, above\n"
                  "the aircraft's own motion below 2 Hz)"),
    CLI_OPT_NUM("from", 0, DOUBLE, motion_args, range[0], &cli_row_time_s, "T",
                "only the recording's samples from T"),
    CLI_OPT_NUM("to", 0, DOUBLE, motion_args, range[1], &cli_row_time_s, "T",
                "only the recording's samples up to T"),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    const ident_motion_params *p = &((const motion_args *)args)->p;
    fprintf(out,
            "Usage: shimmy motion RECORDING --gear GEAR -o MOTION.csv|.mat [--highpass HZ]\n"
            "                     [--from T] [--to T]\n"
            "RECORDING may be left out when GEAR lists the parts of the recording\n"
            "([recording] files =): they are the recording; one given must be a part.\n"
            "Computes the motion of the wheel axle from the recording's sensors: lateral\n"
            "displacement of the axle centre and of the tyre contact centre, yaw and roll\n"
            "(NaN when the sensors cannot observe it), ground speed and strut deflection.\n"
            "Accelerations are solved per sample by least squares over the valid sensors\n"
            "and integrated twice (zero-phase %d-th order Butterworth high-pass, AR\n"
            "padding at segment ends); displacement and angle channels are used as they\n"
            "are. Clipped or missing samples are never integrated through.\n\n"
            "Options (each at most once):\n",
            p->highpass_order);
    cli_print_options(out, s, args);
    fprintf(out,
            "\nvalid (bits): 1 lateral, 2 yaw, 4 roll, 8 y_c, 16 reliable (y_c and psi\n"
            "valid and %g s or more from every segment end: the samples to analyse),\n"
            "32 bridged (interpolated across a gap of at most %g s).\n"
            "Exit status: 0 success, 1 input or processing error, 2 usage error.\n",
            p->unreliable_s, p->max_bridge_s);
}

static const cli_spec spec = {"motion", options, sizeof options / sizeof options[0],
                              print_help};

int cli_cmd_motion(int argc, char **argv)
{
    motion_args a;
    memset(&a, 0, sizeof a);
    a.range[0] = a.range[1] = NAN;
    ident_motion_params_init(&a.p);
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, &a, &pos);
    if (rc >= 0)
        return rc;
    const char *rec_path = pos.n_pos > 0 ? pos.pos[0] : NULL, *gear_path = a.gear,
               *out = a.out;
    double *range = a.range;
    if (pos.n_pos > 1)
        return cli_usage_error("motion", "expected one RECORDING, got '%s' and '%s'",
                               rec_path, pos.pos[1]);
    char rec_buf[4096];
    rc = cli_recording_arg("motion", "RECORDING", gear_path, rec_path, rec_buf, sizeof rec_buf,
                           &rec_path);
    if (rc >= 0)
        return rc;
    if (gear_path == NULL)
        return cli_usage_error("motion", "--gear GEAR is required (it says which channel "
                                         "is which sensor)");
    if (out == NULL)
        return cli_usage_error("motion", "expected -o MOTION.csv|.mat");
    if (strcmp(out, "-") != 0 && !cli_has_extension(out, ".csv") && !cli_has_extension(out, ".mat"))
        return cli_usage_error("motion",
                               "-o: '%s': expected a file name ending in .csv or .mat, or -",
                               out);
    ident_motion_params p = a.p;

    char err[SHIMMY_ERRLEN];
    const char *inputs[] = {rec_path, gear_path};
    if (shimmy_check_output_path(out, "-o", inputs, 2, err, sizeof err) != SHIMMY_OK) {
        cli_error("%s", err);
        return CLI_EXIT_ERROR;
    }
    ingest_gear gear;
    ingest_recording rec;
    ident_motion m;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    ident_motion_init(&m);
    shimmy_status st = ingest_load_range(rec_path, gear_path, range[0], range[1], &gear, &rec,
                                         err, sizeof err);
    if (st == SHIMMY_OK) /* its messages name their file */
        st = ident_motion_compute(&rec, &gear, &p, &m, err, sizeof err);
    if (st == SHIMMY_OK)
        st = ident_motion_write(&m, out, err, sizeof err);
    if (st != SHIMMY_OK)
        cli_error("%s", err);
    ident_motion_release(&m);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    return cli_exit_for(st);
}
