/* cmd_motion.c - `shimmy motion RECORDING --gear GEAR -o MOTION.csv|.mat
 * [--highpass HZ]`: the axle motion (identify/identify.h, "axle motion")
 * written as a motion file that `shimmy identify` and MATLAB, Octave or
 * Python read. */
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
           "  -h, --help         this text\n\n"
           "valid (bits): 1 lateral, 2 yaw, 4 roll, 8 y_c, 16 reliable (y_c and psi\n"
           "valid and %g s or more from every segment end: the samples to analyse),\n"
           "32 bridged (interpolated across a gap of at most %g s).\n"
           "Exit status: 0 success, 1 input or processing error, 2 usage error.\n",
           p.highpass_order, p.highpass_hz, p.unreliable_s, p.max_bridge_s);
}

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && strcasecmp(path + n - e, ext) == 0 && path[n - e - 1] != '/';
}

/* "--name=V" or "--name V" (or the short name) at argv[*i]. */
static const char *option_value(int argc, char **argv, int *i, const char *name,
                                const char *shortname, int *missing)
{
    const char *a = argv[*i];
    size_t n = strlen(name);
    *missing = 0;
    if (strncmp(a, name, n) == 0 && a[n] == '=')
        return a + n + 1;
    if (strcmp(a, name) == 0 || (shortname != NULL && strcmp(a, shortname) == 0)) {
        if (*i + 1 >= argc) {
            *missing = 1;
            return NULL;
        }
        return argv[++*i];
    }
    return NULL;
}

int cli_cmd_motion(int argc, char **argv)
{
    const char *rec_path = NULL, *gear_path = NULL, *out = NULL, *hp_text = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            print_help();
            return CLI_EXIT_OK;
        }
        int m1, m2, m3;
        const char **slot = NULL;
        const char *opt = NULL;
        if ((v = option_value(argc, argv, &i, "--gear", NULL, &m1)) != NULL)
            slot = &gear_path, opt = "--gear";
        else if ((v = option_value(argc, argv, &i, "--output", "-o", &m2)) != NULL)
            slot = &out, opt = "-o";
        else if ((v = option_value(argc, argv, &i, "--highpass", NULL, &m3)) != NULL)
            slot = &hp_text, opt = "--highpass";
        else if (m1 || m2 || m3)
            return cli_usage_error("motion", "option '%s' needs a value", a);
        else if (a[0] == '-' && a[1] != '\0')
            return cli_usage_error("motion", "unknown option '%s'", a);
        else if (rec_path == NULL) {
            rec_path = a;
            continue;
        } else
            return cli_usage_error("motion", "expected one RECORDING, got '%s' and '%s'",
                                   rec_path, a);
        if (*slot != NULL)
            return cli_usage_error("motion", "%s given twice", opt);
        if (*v == '\0')
            return cli_usage_error("motion", "%s needs a value", opt);
        *slot = v;
    }
    if (rec_path == NULL)
        return cli_usage_error("motion", "expected one RECORDING");
    if (gear_path == NULL)
        return cli_usage_error("motion", "--gear GEAR is required (it says which channel "
                                         "is which sensor)");
    if (out == NULL)
        return cli_usage_error("motion", "expected -o MOTION.csv|.mat");
    if (strcmp(out, "-") != 0 && !has_ext(out, ".csv") && !has_ext(out, ".mat"))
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
    shimmy_status st = cli_load_recording(rec_path, gear_path, &gear, &rec, err, sizeof err);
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
