/* cmd_motion.c - `shimmy motion RECORDING --gear GEAR -o MOTION.csv|.mat
 * [--highpass HZ]`: the axle motion (identify/motion.h)
 * written as a motion file that `shimmy identify` and MATLAB, Octave or
 * Python read. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "cli/cli.h"
#include "identify/identify.h"

static void print_help(void)
{
    ident_motion_params p;
    ident_motion_params_init(&p);
    printf("Usage: shimmy motion RECORDING --gear GEAR -o MOTION.csv|.mat [--highpass HZ]\n"
           "                     [--from T] [--to T]\n"
           "Computes the motion of the wheel axle from the recording's sensors: lateral\n"
           "displacement of the axle centre and of the tyre contact centre, yaw and roll\n"
           "(NaN when the sensors cannot observe it), ground speed and strut deflection.\n"
           "Accelerations are solved per sample by least squares over the valid sensors\n"
           "and integrated twice (zero-phase %d-th order Butterworth high-pass, AR\n"
           "padding at segment ends); displacement and angle channels are used as they\n"
           "are. Clipped or missing samples are never integrated through.\n\n"
           "Options:\n"
           "  --gear GEAR        gear file describing the channels (required)\n"
           "  -o, --output FILE  motion file: .csv (settings in '#' lines, then columns\n"
           "                     time_s, y_axle_m, y_c_m, psi_deg, phi_deg, v_mps,\n"
           "                     [strut_deflection_m,] [wheel_1_hz, ...,] valid), .mat\n"
           "                     (MAT v5), or - (CSV on stdout)\n"
           "  --highpass HZ      high-pass corner (default %g Hz: below the 5-40 Hz shimmy\n"
           "                     band, above the aircraft's own motion below 2 Hz)\n"
           "  --from T, --to T   only the recording's samples from T to T (s)\n"
           "  -h, --help         this text\n\n"
           "valid (bits): 1 lateral, 2 yaw, 4 roll, 8 y_c, 16 reliable (y_c and psi\n"
           "valid and %g s or more from every segment end: the samples to analyse),\n"
           "32 bridged (interpolated across a gap of at most %g s).\n"
           "Exit status: 0 success, 1 input or processing error, 2 usage error.\n",
           p.highpass_order, p.highpass_hz, p.unreliable_s, p.max_bridge_s);
}

int cli_cmd_motion(int argc, char **argv)
{
    const char *rec_path = NULL, *gear_path = NULL, *out = NULL, *hp_text = NULL;
    enum { O_GEAR = 256, O_HP, O_FROM, O_TO };
    double range[2] = {NAN, NAN};
    int seen_from = 0, seen_to = 0;
    static const struct option longopts[] = {{"gear", required_argument, NULL, O_GEAR},
                                             {"output", required_argument, NULL, 'o'},
                                             {"highpass", required_argument, NULL, O_HP},
                                             {"from", required_argument, NULL, O_FROM},
                                             {"to", required_argument, NULL, O_TO},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    opterr = 0;
    optind = 1;
    int c, rc;
    while ((c = getopt_long(argc, argv, ":o:h", longopts, NULL)) != -1) {
        switch (c) {
        case 'h': print_help(); return CLI_EXIT_OK;
        case O_GEAR:
            if ((rc = cli_set_once(&gear_path, optarg, "motion", "--gear")) >= 0)
                return rc;
            break;
        case 'o':
            if ((rc = cli_set_once(&out, optarg, "motion", "-o")) >= 0)
                return rc;
            break;
        case O_HP:
            if ((rc = cli_set_once(&hp_text, optarg, "motion", "--highpass")) >= 0)
                return rc;
            break;
        case O_FROM:
            if (seen_from++)
                return cli_usage_error("motion", "--from given twice");
            if ((rc = cli_option_time("motion", "--from", optarg, &range[0])) >= 0)
                return rc;
            break;
        case O_TO:
            if (seen_to++)
                return cli_usage_error("motion", "--to given twice");
            if ((rc = cli_option_time("motion", "--to", optarg, &range[1])) >= 0)
                return rc;
            break;
        case ':':
            return cli_usage_error("motion", "option '%s' needs a value", argv[optind - 1]);
        default: return cli_usage_error("motion", "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc)
        rec_path = argv[optind++];
    if (optind < argc)
        return cli_usage_error("motion", "expected one RECORDING, got '%s' and '%s'",
                               rec_path, argv[optind]);
    if (rec_path == NULL)
        return cli_usage_error("motion", "expected one RECORDING");
    if (gear_path == NULL)
        return cli_usage_error("motion", "--gear GEAR is required (it says which channel "
                                         "is which sensor)");
    if (out == NULL)
        return cli_usage_error("motion", "expected -o MOTION.csv|.mat");
    if (strcmp(out, "-") != 0 && !cli_has_extension(out, ".csv") && !cli_has_extension(out, ".mat"))
        return cli_usage_error("motion",
                               "-o: '%s': expected a file name ending in .csv or .mat, or -",
                               out);
    ident_motion_params p;
    ident_motion_params_init(&p);
    if (hp_text != NULL && (cli_parse_double(hp_text, &p.highpass_hz) != 0 ||
                            !(p.highpass_hz > 0)))
        return cli_usage_error("motion", "--highpass: '%s' is not a frequency > 0 (Hz)",
                               hp_text);

    char err[SHIMMY_ERRLEN];
    ingest_gear gear;
    ingest_recording rec;
    ident_motion m;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    ident_motion_init(&m);
    shimmy_status st = cli_load_recording_range(rec_path, gear_path, range[0], range[1],
                                                &gear, &rec, err, sizeof err);
    if (st == SHIMMY_OK) {
        st = ident_motion_compute(&rec, &gear, &p, &m, err, sizeof err);
        if (st != SHIMMY_OK && strncmp(err, rec_path, strlen(rec_path)) != 0 &&
            strncmp(err, gear_path, strlen(gear_path)) != 0)
            shimmy_err_prefix(err, sizeof err, "%s", rec_path);
    }
    if (st == SHIMMY_OK)
        st = ident_motion_write(&m, out, err, sizeof err);
    if (st != SHIMMY_OK)
        cli_error("%s", err);
    ident_motion_release(&m);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    return cli_exit_for(st);
}
