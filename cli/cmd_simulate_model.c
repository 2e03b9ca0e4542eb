/* cmd_simulate_model.c - `shimmy simulate --model MODEL.ini ...`: the
 * time-domain simulation of a gear model with its non-linear elements
 * (model/simulate.h), written as a recording and a gear file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "model/gear.h"
#include "model/nonlinear.h"
#include "model/simulate.h"
#include "common/numeric.h"

#define CMD "simulate"
#define MAX_SET 64

typedef struct opts {
    const char *model, *disturbance, *sensors, *out, *gear_out, *format;
    cli_list set;
    int linear;
    model_sim_params p; /* --speed, --decel, --duration, --rate */
} opts;

/* The command's own rows (model_sim_params has no table): speeds in the
 * model file's units, converted after the model is read. */
static const shimmy_param speed_row = {"speed", "", SHIMMY_P_DOUBLE, 0, 0, INFINITY,
                                       SHIMMY_P_LO_OPEN | SHIMMY_P_NAN_OK, 0,
                                       "ground speed at t = 0 (model-file units)"};
static const shimmy_param decel_row = {"decel", "", SHIMMY_P_DOUBLE, 0, 0, INFINITY, 0, 0,
                                       "constant deceleration (model-file units per s)"};
static const shimmy_param duration_row = {"duration", "s", SHIMMY_P_DOUBLE, 0, 0, INFINITY,
                                          SHIMMY_P_LO_OPEN | SHIMMY_P_NAN_OK, 0,
                                          "time simulated"};
static const shimmy_param rate_row = {"rate", "Hz", SHIMMY_P_DOUBLE, 0, 0, INFINITY,
                                      SHIMMY_P_LO_OPEN, 0, "output rate"};

static const cli_opt options[] = {
    CLI_OPT_STR("model", 0, PATH, 0, opts, model, "FILE",
                "the gear model file (README.md, \"Gear models\")"),
    CLI_OPT_NUM("speed", 0, DOUBLE, opts, p.v0_mps, &speed_row, "V",
                "ground speed at t = 0, in the model file's units (m/s, or\n"
                "R_ref/s for a non-dimensional file)"),
    CLI_OPT_NUM("decel", 0, DOUBLE, opts, p.decel_mps2, &decel_row, "A",
                "constant deceleration (landing roll), same units per s"),
    CLI_OPT_NUM("duration", 0, DOUBLE, opts, p.duration_s, &duration_row, "T",
                "seconds simulated"),
    CLI_OPT_NUM("rate", 0, DOUBLE, opts, p.rate_hz, &rate_row, "HZ", "output rate"),
    CLI_OPT_STR("disturbance", 0, STRING, 0, opts, disturbance, "D",
                "yaw=DEG initial yaw angle of the wheel (default yaw=0.1),\n"
                "lateral_velocity=M/S initial dy_c/dt, or pulse=T0,N[,WIDTH]\n"
                "a lateral force N (N) at the contact from T0 for WIDTH s\n"
                "(default 0.01)"),
    CLI_OPT_STR("sensors", 0, PATH, 0, opts, sensors, "GEAR",
                "also synthesise the acceleration channels of that gear file\n"
                "(its positions and axes), n . (a + alpha x r)"),
    CLI_OPT_STR("gear-out", 0, PATH, 0, opts, gear_out, "GEAR",
                "write a gear file describing the written channels (road-level\n"
                "y_c and psi, or the sensors with --sensors; speeds; the model's\n"
                "tyre parameters and radii), for identify, analyse, compare"),
    CLI_OPT_STR("set", 0, STRING, CLI_REPEAT, opts, set, "S.K=V", "override a model-file key"),
    CLI_OPT_FLAG("linear", 0, opts, linear, "leave the non-linear elements out"),
    CLI_OPT_STR("format", 0, STRING, 0, opts, format, "v5|v73",
                "MAT-file version (.mat only; default v5)"),
    CLI_OPT_STR("output", 'o', PATH, 0, opts, out, "FILE", "the recording: .csv or .mat"),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out,
        "Usage: shimmy simulate --model MODEL.ini --speed V --duration T -o RECORDING.csv|.mat\n"
        "                       [--decel A] [--rate HZ] [--disturbance yaw=DEG|\n"
        "                       lateral_velocity=M/S|pulse=T0,N[,WIDTH]] [--sensors GEAR]\n"
        "                       [--gear-out GEAR] [--set section.key=value ...] [--linear]\n"
        "                       [--format v5|v73]\n"
        "Simulates the gear model in the time domain, with the non-linear elements of its\n"
        "model file ([freeplay], [friction], [nonlinear_damper], [tyre_saturation]), and\n"
        "writes a recording that every other command reads.\n\n"
        "Options (each at most once, --set repeatable):\n");
    cli_print_options(out, s, args);
    fprintf(out,
        "\nChannels: time, y_c [m], psi [rad], ground_speed [m/s], wheel_N_speed [rad/s],\n"
        "y_axle [m], roll [rad], yaw_element_angle [rad], yaw_element_moment [N m],\n"
        "tyre_force [N], damper_angle [rad] (with a damper), then the sensors [m/s^2].\n"
        "Exit status: 0 success, 1 input or processing error, 2 usage error.\n");
}

static const cli_spec spec = {CMD, options, sizeof options / sizeof options[0], print_help};

static int parse_disturbance(const char *text, model_sim_params *p)
{
    const char *eq = strchr(text, '=');
    if (eq == NULL)
        return -1;
    size_t kn = (size_t)(eq - text);
    const char *v = eq + 1;
    if (kn == 3 && strncmp(text, "yaw", 3) == 0) {
        double deg;
        if (cli_parse_double(v, &deg) != 0)
            return -1;
        p->disturbance = MODEL_SIM_DIST_YAW;
        p->disturbance_value = deg * SHIMMY_RAD_PER_DEG;
        return 0;
    }
    if (kn == 16 && strncmp(text, "lateral_velocity", 16) == 0) {
        if (cli_parse_double(v, &p->disturbance_value) != 0)
            return -1;
        p->disturbance = MODEL_SIM_DIST_LAT_VELOCITY;
        return 0;
    }
    if (kn == 5 && strncmp(text, "pulse", 5) == 0) {
        char buf[128];
        if (strlen(v) >= sizeof buf)
            return -1;
        memcpy(buf, v, strlen(v) + 1);
        char *parts[3] = {buf, NULL, NULL};
        size_t np = 1;
        for (char *q = buf; *q != '\0'; q++)
            if (*q == ',') {
                if (np == 3)
                    return -1;
                *q = '\0';
                parts[np++] = q + 1;
            }
        if (np < 2 || cli_parse_double(parts[0], &p->pulse_t0_s) != 0 ||
            cli_parse_double(parts[1], &p->disturbance_value) != 0 ||
            (np == 3 && cli_parse_double(parts[2], &p->pulse_width_s) != 0))
            return -1;
        p->disturbance = MODEL_SIM_DIST_PULSE;
        return 0;
    }
    return -1;
}

/* The gear file describing the written channels. */
static shimmy_status gear_out(const opts *o, const model_gear *g, const model_sim_plant *pl,
                              const ingest_gear *sensors, char *err, size_t errlen)
{
    ingest_gear out;
    ingest_gear_init(&out);
    out.time_channel = shimmy_strdup("time");
    out.loaded_radius_m = pl->loaded_radius_m;
    out.rolling_radius_m = pl->rolling_radius_m;
    out.half_contact_length_m = g->a;
    out.relaxation_length_m = g->sigma;
    out.pneumatic_trail_m = g->t_p;
    shimmy_status st = out.time_channel != NULL
                           ? SHIMMY_OK
                           : shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    ingest_gear_channel *c;
    if (st == SHIMMY_OK && sensors == NULL) {
        /* road level: y_c read at the contact centre (0, 0, -R), psi about z */
        if ((c = ingest_gear_add_channel(&out, "y_c", INGEST_ROLE_DISPLACEMENT, err, errlen)) ==
            NULL)
            st = SHIMMY_ERR_INVALID;
        else {
            c->has_position = c->has_axis = 1;
            c->position_m[2] = -pl->loaded_radius_m;
            c->axis[1] = 1.0;
        }
        if (st == SHIMMY_OK &&
            (c = ingest_gear_add_channel(&out, "psi", INGEST_ROLE_ANGLE, err, errlen)) == NULL)
            st = SHIMMY_ERR_INVALID;
        else if (st == SHIMMY_OK) {
            c->has_axis = 1;
            c->axis[2] = 1.0;
        }
    }
    for (size_t k = 0; st == SHIMMY_OK && sensors != NULL && k < sensors->n_channels; k++) {
        const ingest_gear_channel *s = &sensors->channels[k];
        if (s->role != INGEST_ROLE_ACCELERATION)
            continue;
        if ((c = ingest_gear_add_channel(&out, s->name, INGEST_ROLE_ACCELERATION, err,
                                         errlen)) == NULL)
            st = SHIMMY_ERR_INVALID;
        else {
            c->has_position = c->has_axis = 1;
            memcpy(c->position_m, s->position_m, sizeof c->position_m);
            memcpy(c->axis, s->axis, sizeof c->axis);
        }
    }
    if (st == SHIMMY_OK &&
        ingest_gear_add_channel(&out, "ground_speed", INGEST_ROLE_GROUND_SPEED, err, errlen) ==
            NULL)
        st = SHIMMY_ERR_INVALID;
    for (size_t w = 0; st == SHIMMY_OK && w < pl->n_wheels; w++) {
        char name[48];
        snprintf(name, sizeof name, "wheel_%zu_speed", w + 1);
        if (ingest_gear_add_channel(&out, name, INGEST_ROLE_WHEEL_SPEED, err, errlen) == NULL)
            st = SHIMMY_ERR_INVALID;
    }
    if (st == SHIMMY_OK)
        st = ingest_gear_write(&out, o->gear_out, err, errlen);
    ingest_gear_release(&out);
    return st;
}

static int run(const opts *o)
{
    char err[SHIMMY_ERRLEN];
    model_sim_params p = o->p;
    double v;
    if (o->model == NULL)
        return cli_usage_error(CMD, "expected --model MODEL.ini");
    if (isnan(p.v0_mps) || isnan(p.duration_s))
        return cli_usage_error(CMD, "expected --speed V and --duration T");
    if (o->out == NULL)
        return cli_usage_error(CMD, "expected -o RECORDING.csv|.mat");
    p.disturbance = MODEL_SIM_DIST_YAW;
    p.disturbance_value = 0.1 * SHIMMY_RAD_PER_DEG;
    if (o->disturbance != NULL && parse_disturbance(o->disturbance, &p) != 0)
        return cli_usage_error(CMD,
                               "--disturbance: '%s': expected yaw=DEG, lateral_velocity=M/S "
                               "or pulse=T0,N[,WIDTH]",
                               o->disturbance);
    ingest_format format;
    if (cli_has_extension(o->out, ".csv")) {
        if (o->format != NULL)
            return cli_usage_error(CMD, "--format applies to .mat output only");
        format = INGEST_FORMAT_CSV;
    } else if (cli_has_extension(o->out, ".mat")) {
        if (o->format == NULL || strcmp(o->format, "v5") == 0)
            format = INGEST_FORMAT_MAT_V5;
        else if (strcmp(o->format, "v73") == 0 || strcmp(o->format, "v7.3") == 0)
            format = INGEST_FORMAT_MAT_V73;
        else
            return cli_usage_error(CMD, "--format: '%s' is not v5 or v73", o->format);
    } else {
        return cli_usage_error(CMD, "-o: '%s': expected a file name ending in .csv or .mat",
                               o->out);
    }
    p.linear_only = o->linear;
    /* the gear (model/gear.h) and its elements (model/nonlinear.h), --set split */
    const char *gear_set[MAX_SET];
    size_t n_gear_set = 0;
    for (size_t i = 0; i < o->set.n; i++)
        if (!model_nonlinear_is_override(o->set.v[i]))
            gear_set[n_gear_set++] = o->set.v[i];
    model_gear g;
    model_gear_init(&g);
    model_nonlinear nl;
    ingest_gear sensors;
    ingest_gear_init(&sensors);
    ingest_recording rec;
    ingest_recording_init(&rec);
    model_sim_sensor *ss = NULL;
    size_t n_ss = 0;
    shimmy_status st = model_gear_read(o->model, gear_set, n_gear_set, &g, err, sizeof err);
    if (st == SHIMMY_OK)
        st = model_nonlinear_read(o->model, o->set.v, o->set.n, &nl, err, sizeof err);
    if (st == SHIMMY_OK)
        st = model_sim_elements_for_gear(&g, &nl, err, sizeof err);
    v = model_gear_speed_ref(&g);
    p.v0_mps *= v;
    p.decel_mps2 *= v;
    model_sim_plant pl;
    if (st == SHIMMY_OK)
        st = model_sim_plant_from_gear(&g, p.v0_mps, &pl, err, sizeof err);
    if (st == SHIMMY_OK && o->sensors != NULL) {
        st = ingest_gear_read(o->sensors, &sensors, err, sizeof err);
        if (st == SHIMMY_OK) {
            ss = calloc(sensors.n_channels + 1, sizeof *ss);
            if (ss == NULL)
                st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
        }
        for (size_t k = 0; st == SHIMMY_OK && k < sensors.n_channels; k++) {
            const ingest_gear_channel *c = &sensors.channels[k];
            if (c->role != INGEST_ROLE_ACCELERATION)
                continue;
            ss[n_ss].name = c->name;
            memcpy(ss[n_ss].position_m, c->position_m, sizeof c->position_m);
            memcpy(ss[n_ss].axis, c->axis, sizeof c->axis);
            n_ss++;
        }
        if (st == SHIMMY_OK && n_ss == 0)
            st = shimmy_errf(err, sizeof err, SHIMMY_ERR_INVALID,
                             "%s: no acceleration channels to synthesise", o->sensors);
    }
    if (st == SHIMMY_OK)
        st = model_sim_run(&pl, &nl, &p, ss, n_ss, &rec, NULL, err, sizeof err);
    if (st == SHIMMY_OK)
        st = format == INGEST_FORMAT_CSV ? ingest_write_csv(&rec, o->out, err, sizeof err)
                                         : ingest_write_mat(&rec, o->out, format, err,
                                                            sizeof err);
    if (st == SHIMMY_OK && o->gear_out != NULL)
        st = gear_out(o, &g, &pl, o->sensors != NULL ? &sensors : NULL, err, sizeof err);
    free(ss);
    ingest_recording_release(&rec);
    ingest_gear_release(&sensors);
    model_gear_release(&g);
    if (st != SHIMMY_OK) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    return CLI_EXIT_OK;
}

int cli_cmd_simulate_model(int argc, char **argv)
{
    opts o;
    memset(&o, 0, sizeof o);
    model_sim_params_init(&o.p);
    o.p.v0_mps = o.p.duration_s = NAN; /* required */
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, &o, &pos);
    if (rc >= 0)
        return rc;
    if (pos.n_pos > 0)
        return cli_usage_error(CMD, "unexpected argument '%s' (a SCENARIO goes without --model)",
                               pos.pos[0]);
    return run(&o);
}
