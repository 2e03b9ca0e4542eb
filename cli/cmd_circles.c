/*
 * cmd_circles.c - `shimmy circles`: the W = 0 energy circles of the tyre
 * models (thesis sections 2.3 and 4.4) for given tyre parameters and
 * wavelengths, the energy and robustness of measured points, and Bode data
 * of the transfer functions (figures 4.12-4.14), as CSV.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "identify/identify.h"
#include "report/report.h"
#include "common/numeric.h"

#define CMD "circles"
#define MAX_LIST 64
#define BODE_N 200
#define BODE_MIN 1e-3
#define BODE_MAX 0.5
#define MAX_FIG_CIRCLES 20 /* legend entries of one figure */

static void print_help(FILE *out, const cli_spec *s, const void *args);

typedef struct circles_args {
    const char *a, *sigma, *tp, *lambda, *models, *out, *rogers_eps;
    cli_list points;
    int bode;
    model_tyre_params p; /* the numbers, through model_tyre_params_table */
} circles_args;

#define TYRE(name, kind, key, metavar, help)                                                \
    CLI_OPT_PARAM(name, kind, circles_args, p, model_tyre_params_table, key, metavar, help)
/* a length ("0.085", "3a") checked against the tyre table's row after a is known */
#define LENGTH(name, field, key, metavar, help)                                             \
    {name, 0, CLI_ARG_STRING, 0, offsetof(circles_args, field), model_tyre_params_table,     \
     &model_tyre_params_table_n, key, NULL, NULL, NULL, metavar, help}
static const cli_opt options[] = {
    LENGTH("a", a, "a_m", "M", "half contact length a in m, required"),
    LENGTH("sigma", sigma, "sigma_m", "S", "relaxation length, required"),
    LENGTH("tp", tp, "t_p_m", "T",
           "pneumatic trail, required; segel uses the string's\n"
           "own (eq. 4.23) and says so"),
    CLI_OPT_STR("lambda", 0, LIST, 0, circles_args, lambda, "L,...", "wavelengths (> 0), required"),
    CLI_OPT_STR("models", 0, LIST, 0, circles_args, models, "LIST",
                "all (default) or a comma-separated list of:\n"
                "straight_tangent segel von_schlippe smiley parabolic\n"
                "kluiters rogers keldysh moreland modified_moreland"),
    CLI_OPT_STR("point", 0, STRING, CLI_REPEAT, circles_args, points, "ETA,XI",
                "a measured point: eta (m or multiple of a), xi (deg);\n"
                "writes OUT.points.csv"),
    CLI_OPT_FLAG("bode", 0, circles_args, bode, "also write OUT.bode.csv (transfer functions)"),
    TYRE("v", DOUBLE, "v", "V",
         "forward speed; needed by --moreland-tau > 0,\n"
         "--moreland-kv, --keldysh-kv, --keldysh-kbeta"),
    TYRE("cfa", DOUBLE, "cfa", "C",
         "cornering stiffness; needed by the absolute\n"
         "stiffness and damping overrides below"),
    TYRE("smiley-n", INT, "smiley_n", "N", "Smiley Taylor order"),
    TYRE("kluiters-n", INT, "kluiters_n", "N", "Kluiters Pade order (eq. 4.47)"),
    LENGTH("rogers-eps", rogers_eps, "rogers_eps", "L", "Rogers' epsilon (a length, default 0)"),
    TYRE("moreland-tau", DOUBLE, "moreland_tau", "S", "tyre time constant (default eq. 4.81)"),
    TYRE("moreland-cv", DOUBLE, "moreland_c_v", "K",
         "lateral stiffness c_v (default C_fa/(sigma+a) with\n"
         "tau from 4.81, else C_fa/sigma, eq. 4.82)"),
    TYRE("moreland-kv", DOUBLE, "moreland_k_v", "K", "lateral damping k_v"),
    TYRE("keldysh-p-alpha", DOUBLE, "keldysh_p_alpha", "P", "Keldysh p_alpha (default eq. 4.68)"),
    TYRE("keldysh-p-beta", DOUBLE, "keldysh_p_beta", "P", "Keldysh p_beta (default eq. 4.68)"),
    TYRE("keldysh-cv", DOUBLE, "keldysh_c_v", "K", "Keldysh c_v (default eq. 4.68)"),
    TYRE("keldysh-cbeta", DOUBLE, "keldysh_c_beta", "K", "Keldysh c_beta (default eq. 4.68)"),
    TYRE("keldysh-kv", DOUBLE, "keldysh_k_v", "K", "Keldysh lateral damping k_v"),
    TYRE("keldysh-kbeta", DOUBLE, "keldysh_k_beta", "K", "Keldysh yaw damping k_beta"),
    CLI_OPT_STR("output", 'o', PATH, 0, circles_args, out, "OUT",
                "OUT.csv: output file, or - for stdout (not with --point,\n"
                "--bode); OUT.svg|.png|.pdf: the stability-circle figure\n"
                "instead (thesis figures 2.15, 4.24-4.27): the W = 0 circles\n"
                "in units of a with the unstable side shaded and the --point\n"
                "points (not --bode)"),
};

static const cli_spec spec = {CMD, options, sizeof options / sizeof options[0], print_help};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out,
        "Usage: shimmy circles --a M --sigma S --tp T --lambda L[,L...] [OPTIONS] -o OUT.csv\n"
        "W = 0 energy circles of linear tyre models (Besselink 2000, sections 2.3 and 4.4):\n"
        "inside or outside each circle the tyre feeds energy into a lateral-yaw motion\n"
        "of amplitude ratio eta and phase lead xi (y_c over psi) at wavelength lambda.\n"
        "Lengths are in metres or multiples of a (\"3a\", \"0.5a\").\n"
        "\nOptions (each at most once, --point repeatable):\n");
    cli_print_options(out, s, args);
    fprintf(out,
        "\n"
        "OUT.csv, one row per model and wavelength:\n"
        "  model,lambda_m,lambda_over_a,xc_over_a,yc_over_a,r_over_a,xc_m,yc_m,r_m,\n"
        "  inside_is_unstable\n"
        "  inside_is_unstable is 1 when W > 0 inside the circle, 0 when outside. If the\n"
        "  circle degenerates to a line, r is inf, (xc, yc) the line's point nearest the\n"
        "  origin, and 1 means W > 0 on the far side; r = nan: W never vanishes\n"
        "  (1: W < 0 everywhere, 0: W > 0 everywhere).\n"
        "OUT.points.csv (--point), one row per point, wavelength and model:\n"
        "  model,lambda_m,lambda_over_a,eta_m,eta_over_a,xi_deg,W_over_a,inside,robustness\n"
        "  W_over_a = W / (a_m^2 C_fa a), energy per cycle, > 0 on the unstable side;\n"
        "  inside = 1 when W > 0; robustness = fraction of the tyre-parameter box (sigma\n"
        "  2a..3.5a in 16 steps, t_p 0.3a..0.9a in 13 steps) in which W > 0.\n"
        "OUT.bode.csv (--bode), one row per model and a/lambda (%d values, log-spaced\n"
        "  from %g to %g): model,a_over_lambda, then NAME_mag,NAME_phase_deg for\n"
        "  fy_alpha mz_alpha fy_phi mz_phi fy_psi mz_psi (side slip, turn slip, pure yaw),\n"
        "  normalised by C_fa, C_ma = -t_p C_fa, and a for turn slip; phases unwrapped.\n"
        "The figure is the polar plot of `shimmy analyse`: distance eta/a, angle xi;\n"
        "at most %d circles (models x wavelengths).\n"
        "Exit status: 0 success, 1 processing error, 2 usage error.\n",
        BODE_N, BODE_MIN, BODE_MAX, MAX_FIG_CIRCLES);
}

/* Splits `text` at commas into `items` (pointers into the owned copy
 * `*buf`). Empty items are an error. Returns the count, or -1. */
static int split_list(const char *text, char **buf, char *items[MAX_LIST])
{
    *buf = shimmy_strdup(text);
    if (*buf == NULL)
        return -1;
    int n = 0;
    char *p = *buf;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        if (*p == '\0' || n >= MAX_LIST)
            return -1;
        items[n++] = p;
        if (!comma)
            return n;
        p = comma + 1;
    }
}

/* The rows of the lengths that are not tyre parameters. */
static const shimmy_param lambda_row = {"lambda_m", "m", SHIMMY_P_DOUBLE, 0, 0, INFINITY,
                                        SHIMMY_P_LO_OPEN, 0, "wavelength"};
static const shimmy_param eta_row = {"eta_m", "m", SHIMMY_P_DOUBLE, 0, 0, INFINITY, 0, 0,
                                     "amplitude ratio eta of a point"};

/* A length in m or a multiple of a, checked against row (NULL: the tyre
 * table's row with this key). */
static int length_arg(const char *opt, const char *text, double a, const shimmy_param *row,
                      const char *key, double *out)
{
    if (cli_parse_length(text, a, out) != 0)
        return cli_usage_error(CMD, "%s '%s': expected a length in m or a multiple of a "
                                    "(e.g. 0.25 or 3a)", opt, text);
    if (row == NULL)
        row = shimmy_param_find(model_tyre_params_table, model_tyre_params_table_n, key);
    if (row != NULL && !shimmy_param_valid(row, *out)) {
        char range[96], shown[64];
        shimmy_param_range_text(row, range, sizeof range);
        if (text[strlen(text) - 1] == 'a')
            snprintf(shown, sizeof shown, "%s = %g m", text, *out);
        else
            snprintf(shown, sizeof shown, "%s m", text);
        return cli_usage_error(CMD, "%s: %s: must be %s (%s)", opt, shown, range, row->help);
    }
    return 0;
}

typedef struct circles_job {
    model_tyre_params p;
    double lambda[MAX_LIST];
    int n_lambda;
    model_tyre tyres[MODEL_TYRE_N_MODELS];
    int n_models;
    double eta[MAX_LIST], xi_deg[MAX_LIST];
    size_t n_points;
} circles_job;

static int setup(const circles_args *ar, circles_job *job)
{
    if (ar->a == NULL || ar->sigma == NULL || ar->tp == NULL || ar->lambda == NULL ||
        ar->out == NULL)
        return cli_usage_error(CMD, "--a, --sigma, --tp, --lambda and -o are required");
    double a, sigma, tp;
    int rc;
    if ((rc = length_arg("--a", ar->a, NAN, NULL, "a_m", &a)) ||
        (rc = length_arg("--sigma", ar->sigma, a, NULL, "sigma_m", &sigma)) ||
        (rc = length_arg("--tp", ar->tp, a, NULL, "t_p_m", &tp)))
        return rc;
    model_tyre_params *p = &job->p;
    *p = ar->p; /* the numbers given, the defaults of the others */
    p->a = a;
    p->sigma = sigma;
    p->t_p = tp;
    if (ar->rogers_eps &&
        (rc = length_arg("--rogers-eps", ar->rogers_eps, a, NULL, "rogers_eps", &p->rogers_eps)))
        return rc;
    char *buf = NULL, *items[MAX_LIST];
    int n = split_list(ar->lambda, &buf, items);
    if (n < 0) {
        free(buf);
        return cli_usage_error(CMD, "--lambda '%s': expected a comma-separated list of up "
                                    "to %d lengths", ar->lambda, MAX_LIST);
    }
    for (int i = 0; i < n; i++)
        if ((rc = length_arg("--lambda", items[i], a, &lambda_row, NULL, &job->lambda[i]))) {
            free(buf);
            return rc;
        }
    job->n_lambda = n;
    free(buf);

    int chosen[MODEL_TYRE_N_MODELS], nm = 0;
    if (ar->models == NULL || strcmp(ar->models, "all") == 0) {
        for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
            chosen[nm++] = m;
    } else {
        n = split_list(ar->models, &buf, items);
        if (n < 0) {
            free(buf);
            return cli_usage_error(CMD, "--models '%s': expected 'all' or a comma-separated "
                                        "list of model names", ar->models);
        }
        for (int i = 0; i < n; i++) {
            int id = model_tyre_model_find(items[i]);
            int dup = 0;
            for (int k = 0; k < nm; k++)
                dup |= chosen[k] == id;
            if (id < 0 || dup) {
                rc = cli_usage_error(CMD, "--models: %s model '%s' (known: straight_tangent "
                                          "segel von_schlippe smiley parabolic kluiters "
                                          "rogers keldysh moreland modified_moreland)",
                                     id < 0 ? "unknown" : "repeated", items[i]);
                free(buf);
                return rc;
            }
            chosen[nm++] = id;
        }
        free(buf);
    }
    char err[SHIMMY_ERRLEN];
    for (int i = 0; i < nm; i++) {
        if (model_tyre_bind(&job->tyres[i], (model_tyre_model)chosen[i], p, err, sizeof err))
            return cli_usage_error(CMD, "%s: %s", model_tyre_model_name((model_tyre_model)chosen[i]),
                                   err);
        if (job->tyres[i].note[0])
            fprintf(stderr, "shimmy %s: note: %s\n", CMD, job->tyres[i].note);
    }
    job->n_models = nm;

    for (size_t i = 0; i < ar->points.n; i++) {
        const char *text = ar->points.v[i];
        const char *comma = strchr(text, ',');
        char eta_txt[64];
        size_t len = comma ? (size_t)(comma - text) : 0;
        if (comma == NULL || len == 0 || len >= sizeof eta_txt || strchr(comma + 1, ',') ||
            cli_parse_double(comma + 1, &job->xi_deg[i]) != 0)
            return cli_usage_error(CMD, "--point '%s': expected ETA,XI (eta in m or a "
                                        "multiple of a, xi in degrees)", text);
        memcpy(eta_txt, text, len);
        eta_txt[len] = '\0';
        if ((rc = length_arg("--point", eta_txt, a, &eta_row, NULL, &job->eta[i])))
            return rc;
        job->xi_deg[i] = fmod(fmod(job->xi_deg[i], 360.0) + 360.0, 360.0);
    }
    job->n_points = ar->points.n;
    return 0;
}

static void write_circles(FILE *fp, const circles_job *job)
{
    const double a = job->p.a;
    fprintf(fp, "model,lambda_m,lambda_over_a,xc_over_a,yc_over_a,r_over_a,xc_m,yc_m,r_m,"
                "inside_is_unstable\n");
    for (int m = 0; m < job->n_models; m++)
        for (int l = 0; l < job->n_lambda; l++) {
            model_tyre_circle c;
            model_tyre_circle_at(&job->tyres[m], job->lambda[l], &c);
            fprintf(fp, "%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n",
                    model_tyre_model_name(job->tyres[m].model), job->lambda[l],
                    job->lambda[l] / a, c.xc / a, c.yc / a, c.r / a, c.xc, c.yc, c.r,
                    c.inside_is_unstable);
        }
}

static shimmy_status write_points(FILE *fp, const circles_job *job, char *err, size_t errlen)
{
    const double a = job->p.a;
    model_tyre_box box;
    model_tyre_box_init(&box);
    fprintf(fp, "model,lambda_m,lambda_over_a,eta_m,eta_over_a,xi_deg,W_over_a,inside,"
                "robustness\n");
    for (size_t i = 0; i < job->n_points; i++)
        for (int l = 0; l < job->n_lambda; l++)
            for (int m = 0; m < job->n_models; m++) {
                const model_tyre *t = &job->tyres[m];
                double xi = job->xi_deg[i] * SHIMMY_RAD_PER_DEG, frac;
                double w = model_tyre_energy(t, job->lambda[l], job->eta[i], xi);
                shimmy_status st = model_tyre_robustness(t->model, &job->p, &box,
                                                         job->lambda[l], job->eta[i], xi,
                                                         &frac, err, errlen);
                if (st)
                    return st;
                fprintf(fp, "%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%.6g\n",
                        model_tyre_model_name(t->model), job->lambda[l], job->lambda[l] / a,
                        job->eta[i], job->eta[i] / a, job->xi_deg[i], w / a, w > 0, frac);
            }
    return SHIMMY_OK;
}

static shimmy_status write_bode(FILE *fp, const circles_job *job, char *err, size_t errlen)
{
    double al[BODE_N], mag[MODEL_TYRE_BODE_N * BODE_N], ph[MODEL_TYRE_BODE_N * BODE_N];
    for (int i = 0; i < BODE_N; i++)
        al[i] = BODE_MIN * pow(BODE_MAX / BODE_MIN, i / (BODE_N - 1.0));
    fprintf(fp, "model,a_over_lambda");
    for (size_t j = 0; j < MODEL_TYRE_BODE_N; j++)
        fprintf(fp, ",%s_mag,%s_phase_deg", model_tyre_bode_name(j), model_tyre_bode_name(j));
    fputc('\n', fp);
    for (int m = 0; m < job->n_models; m++) {
        const model_tyre *t = &job->tyres[m];
        shimmy_status st = model_tyre_bode(t, al, BODE_N, mag, ph, err, errlen);
        if (st)
            return st;
        for (int i = 0; i < BODE_N; i++) {
            fprintf(fp, "%s,%.10g", model_tyre_model_name(t->model), al[i]);
            for (size_t j = 0; j < MODEL_TYRE_BODE_N; j++)
                fprintf(fp, ",%.10g,%.10g", mag[MODEL_TYRE_BODE_N * i + j],
                        ph[MODEL_TYRE_BODE_N * i + j]);
            fputc('\n', fp);
        }
    }
    return SHIMMY_OK;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* OUT.csv -> OUT.<what>.csv (owned) */
static char *companion(const char *out, const char *what)
{
    size_t n = strlen(out) - 4, len = n + strlen(what) + 6;
    char *s = malloc(len);
    if (s)
        snprintf(s, len, "%.*s.%s.csv", (int)n, out, what);
    return s;
}

/* The stability-circle figure (report_polar, as in the report of `shimmy
 * analyse`): every model's circle at every wavelength, the points. */
static int write_figure(const circles_args *ar)
{
    circles_job *job = calloc(1, sizeof *job);
    if (job == NULL) {
        cli_error("out of memory");
        return CLI_EXIT_ERROR;
    }
    int rc = setup(ar, job);
    if (rc) {
        free(job);
        return rc;
    }
    size_t total = (size_t)job->n_models * (size_t)job->n_lambda;
    if (total > MAX_FIG_CIRCLES) {
        int nm = job->n_models, nl = job->n_lambda;
        free(job);
        return cli_usage_error(CMD, "%zu circles (%d models x %d wavelengths) do not fit one "
                                    "figure (at most %d): choose --models or fewer --lambda",
                               total, nm, nl, MAX_FIG_CIRCLES);
    }
    double a = job->p.a;
    report_circle circ[MAX_FIG_CIRCLES];
    char labels[MAX_FIG_CIRCLES][96];
    size_t nc = 0, skipped = 0;
    for (int m = 0; m < job->n_models; m++)
        for (int l = 0; l < job->n_lambda; l++) {
            model_tyre_circle c;
            model_tyre_circle_at(&job->tyres[m], job->lambda[l], &c);
            if (c.kind != MODEL_TYRE_CIRCLE || !(c.r > 0.0) || !isfinite(c.r)) {
                skipped++;
                continue;
            }
            if (job->n_models > 1)
                snprintf(labels[nc], sizeof labels[nc], "%s, λ = %.3ga",
                         model_tyre_model_name(job->tyres[m].model), job->lambda[l] / a);
            else
                snprintf(labels[nc], sizeof labels[nc], "λ = %.3ga", job->lambda[l] / a);
            circ[nc] = (report_circle){c.xc / a, c.yc / a, c.r / a, labels[nc],
                                       c.inside_is_unstable, (int)nc};
            nc++;
        }
    if (skipped > 0)
        fprintf(stderr, "shimmy %s: note: %zu of %zu W = 0 sets are lines or empty, not "
                        "circles: left out of the figure\n",
                CMD, skipped, total);
    double eta_a[MAX_LIST];
    for (size_t i = 0; i < job->n_points; i++)
        eta_a[i] = job->eta[i] / a;
    char title[REPORT_MAX_LABEL];
    if (job->n_models == 1)
        snprintf(title, sizeof title, "W = 0 circles, %s (σ = %.3ga, t_p = %.3ga)",
                 model_tyre_model_name(job->tyres[0].model), job->tyres[0].sigma / a,
                 job->tyres[0].t_p / a);
    else
        snprintf(title, sizeof title, "W = 0 circles (σ = %.3ga, t_p = %.3ga)",
                 job->p.sigma / a, job->p.t_p / a);
    report_polar pl;
    memset(&pl, 0, sizeof pl);
    pl.title = title;
    pl.circles = circ;
    pl.ncircles = nc;
    pl.eta_over_a = eta_a;
    pl.xi_deg = job->xi_deg;
    pl.npoints = job->n_points;
    pl.points_label = "measured points";
    report_figure fig = report_figure_polar(&pl);
    char err[SHIMMY_ERRLEN];
    shimmy_status st = nc + job->n_points == 0
                           ? shimmy_errf(err, sizeof err, SHIMMY_ERR_INVALID,
                                         "nothing to draw: no circle and no --point")
                           : report_figure_render(&fig, ar->out, err, sizeof err);
    free(job);
    if (st != SHIMMY_OK) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    return CLI_EXIT_OK;
}

int cli_cmd_circles(int argc, char **argv)
{
    circles_args ar;
    memset(&ar, 0, sizeof ar);
    model_tyre_params_init(&ar.p, NAN, NAN, NAN);
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, &ar, &pos);
    if (rc >= 0)
        return rc;
    if (pos.n_pos > 0)
        return cli_usage_error(CMD, "unexpected argument '%s' (every input is an option)",
                               pos.pos[0]);
    int figure = ar.out && (ends_with(ar.out, ".svg") || ends_with(ar.out, ".png") ||
                            ends_with(ar.out, ".pdf"));
    if (figure && ar.bode)
        return cli_usage_error(CMD, "--bode writes CSV: give -o OUT.csv");
    if (figure)
        return write_figure(&ar);
    if (ar.out && strcmp(ar.out, "-") != 0 && !ends_with(ar.out, ".csv"))
        return cli_usage_error(CMD, "-o %s: the output name must end in .csv (or be - for "
                                    "stdout)", ar.out);
    if (ar.out && strcmp(ar.out, "-") == 0 && (ar.points.n > 0 || ar.bode))
        return cli_usage_error(CMD, "--point and --bode write files beside OUT.csv: give "
                                    "-o a file name");
    circles_job *job = calloc(1, sizeof *job);
    if (job == NULL) {
        cli_error("out of memory");
        return CLI_EXIT_ERROR;
    }
    if ((rc = setup(&ar, job))) {
        free(job);
        return rc;
    }

    char err[SHIMMY_ERRLEN];
    shimmy_status st = SHIMMY_OK;
    shimmy_afile files[3];
    memset(files, 0, sizeof files);
    char *names[3] = {NULL, NULL, NULL};
    int nf = 0;
    names[nf++] = shimmy_strdup(ar.out);
    if (job->n_points > 0)
        names[nf++] = companion(ar.out, "points");
    if (ar.bode)
        names[nf++] = companion(ar.out, "bode");
    for (int f = 0; f < nf && st == SHIMMY_OK; f++) {
        if (names[f] == NULL) {
            st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
            break;
        }
        st = shimmy_afile_open(&files[f], names[f], err, sizeof err);
    }
    if (st == SHIMMY_OK) {
        int f = 0;
        write_circles(files[f++].fp, job);
        if (job->n_points > 0)
            st = write_points(files[f++].fp, job, err, sizeof err);
        if (st == SHIMMY_OK && ar.bode)
            st = write_bode(files[f++].fp, job, err, sizeof err);
    }
    /* companions first, the main file last: a complete OUT.csv means the
     * whole run succeeded */
    for (int f = nf - 1; f >= 0; f--) {
        if (st == SHIMMY_OK)
            st = shimmy_afile_commit(&files[f], err, sizeof err);
        else
            shimmy_afile_abort(&files[f]);
    }
    for (int f = 0; f < nf; f++)
        free(names[f]);
    free(job);
    if (st != SHIMMY_OK) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    return CLI_EXIT_OK;
}
