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

#define CMD "circles"
#define MAX_LIST 64
#define BODE_N 200
#define BODE_MIN 1e-3
#define BODE_MAX 0.5
#define MAX_FIG_CIRCLES 20 /* legend entries of one figure */

static void print_help(void)
{
    printf(
        "Usage: shimmy circles --a M --sigma S --tp T --lambda L[,L...] [OPTIONS] -o OUT.csv\n"
        "W = 0 energy circles of linear tyre models (Besselink 2000, sections 2.3 and 4.4):\n"
        "inside or outside each circle the tyre feeds energy into a lateral-yaw motion\n"
        "of amplitude ratio eta and phase lead xi (y_c over psi) at wavelength lambda.\n"
        "Lengths are in metres or multiples of a (\"3a\", \"0.5a\").\n"
        "\n"
        "  --a M              half contact length a (m, > 0), required\n"
        "  --sigma S          relaxation length (> 0), required\n"
        "  --tp T             pneumatic trail (>= 0), required; segel uses the string's\n"
        "                     own (eq. 4.23) and says so\n"
        "  --lambda L,...     wavelengths (> 0), required\n"
        "  --models LIST      all (default) or a comma-separated list of:\n"
        "                     straight_tangent segel von_schlippe smiley parabolic\n"
        "                     kluiters rogers keldysh moreland modified_moreland\n"
        "  --point ETA,XI     a measured point (repeatable): eta (m or multiple of a),\n"
        "                     xi (deg); writes OUT.points.csv\n"
        "  --bode             also write OUT.bode.csv (transfer functions)\n"
        "  --v V              forward speed (m/s); needed by --moreland-tau > 0,\n"
        "                     --moreland-kv, --keldysh-kv, --keldysh-kbeta\n"
        "  --cfa C            cornering stiffness (N/rad); needed by the absolute\n"
        "                     stiffness and damping overrides below\n"
        "  --smiley-n N       Smiley Taylor order (default 3)\n"
        "  --kluiters-n N     Kluiters Pade order (default 2, eq. 4.47)\n"
        "  --rogers-eps L     Rogers' epsilon (length, default 0)\n"
        "  --moreland-tau S   tyre time constant (s; default eq. 4.81)\n"
        "  --moreland-cv K    lateral stiffness c_v (N/m; default C_fa/(sigma+a) with\n"
        "                     tau from 4.81, else C_fa/sigma, eq. 4.82)\n"
        "  --moreland-kv K    lateral damping k_v (N s/m; default 0)\n"
        "  --keldysh-p-alpha P, --keldysh-p-beta P (1/m^2, 1/m), --keldysh-cv K (N/m),\n"
        "  --keldysh-cbeta K (N m/rad), --keldysh-kv K (N s/m), --keldysh-kbeta K\n"
        "                     (N m s/rad): Keldysh parameters (default eq. 4.68, no damping)\n"
        "  -o OUT.csv         output file, or - for stdout (not with --point, --bode)\n"
        "  -o OUT.svg|.png|.pdf  the stability-circle figure instead (thesis figures\n"
        "                     2.15, 4.24-4.27): the W = 0 circles in units of a with the\n"
        "                     unstable side shaded and the --point points (not --bode)\n"
        "  -h, --help         this text\n"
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

typedef struct circles_args {
    const char *a, *sigma, *tp, *lambda, *models, *out, *v, *cfa;
    const char *points[MAX_LIST];
    size_t n_points;
    int bode;
    /* model overrides: option name -> text */
    const char *smiley_n, *kluiters_n, *rogers_eps, *m_tau, *m_cv, *m_kv;
    const char *k_pa, *k_pb, *k_cv, *k_cb, *k_kv, *k_kb;
} circles_args;

typedef struct opt_slot {
    const char *name;
    size_t offset;
} opt_slot;

#define SLOT(name, field) {name, offsetof(circles_args, field)}
static const opt_slot slots[] = {
    SLOT("--a", a), SLOT("--sigma", sigma), SLOT("--tp", tp), SLOT("--lambda", lambda),
    SLOT("--models", models), SLOT("-o", out), SLOT("--v", v), SLOT("--cfa", cfa),
    SLOT("--smiley-n", smiley_n), SLOT("--kluiters-n", kluiters_n),
    SLOT("--rogers-eps", rogers_eps), SLOT("--moreland-tau", m_tau),
    SLOT("--moreland-cv", m_cv), SLOT("--moreland-kv", m_kv),
    SLOT("--keldysh-p-alpha", k_pa), SLOT("--keldysh-p-beta", k_pb),
    SLOT("--keldysh-cv", k_cv), SLOT("--keldysh-cbeta", k_cb),
    SLOT("--keldysh-kv", k_kv), SLOT("--keldysh-kbeta", k_kb),
};

static int parse_argv(int argc, char **argv, circles_args *ar)
{
    memset(ar, 0, sizeof *ar);
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "--bode") == 0) {
            ar->bode = 1;
            continue;
        }
        int is_point = strcmp(arg, "--point") == 0;
        const opt_slot *slot = NULL;
        for (size_t k = 0; k < sizeof slots / sizeof slots[0] && !is_point; k++)
            if (strcmp(arg, slots[k].name) == 0)
                slot = &slots[k];
        if (!is_point && slot == NULL)
            return cli_usage_error(CMD, "unknown option '%s'", arg);
        if (i + 1 >= argc)
            return cli_usage_error(CMD, "%s needs a value", arg);
        const char *val = argv[++i];
        if (is_point) {
            if (ar->n_points >= MAX_LIST)
                return cli_usage_error(CMD, "at most %d --point options", MAX_LIST);
            ar->points[ar->n_points++] = val;
        } else {
            const char **field = (const char **)((char *)ar + slot->offset);
            if (*field != NULL)
                return cli_usage_error(CMD, "%s given twice", arg);
            *field = val;
        }
    }
    return 0;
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

static int length_arg(const char *opt, const char *text, double a, int positive, double *out)
{
    if (cli_parse_length(text, a, out) != 0)
        return cli_usage_error(CMD, "%s '%s': expected a length in m or a multiple of a "
                                    "(e.g. 0.25 or 3a)", opt, text);
    if (positive ? !(*out > 0) : !(*out >= 0))
        return cli_usage_error(CMD, "%s %s: must be %s", opt, text, positive ? "> 0" : ">= 0");
    return 0;
}

/* an optional number: NULL text leaves *out unchanged */
static int number_arg(const char *opt, const char *text, double *out)
{
    if (text == NULL)
        return 0;
    if (cli_parse_double(text, out) != 0)
        return cli_usage_error(CMD, "%s '%s' is not a number", opt, text);
    return 0;
}

static int int_arg(const char *opt, const char *text, int *out)
{
    if (text == NULL)
        return 0;
    double x;
    if (cli_parse_double(text, &x) != 0 || x != floor(x) || x < 1 || x > 1000)
        return cli_usage_error(CMD, "%s '%s': expected a whole number >= 1", opt, text);
    *out = (int)x;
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
    if ((rc = length_arg("--a", ar->a, NAN, 1, &a)) ||
        (rc = length_arg("--sigma", ar->sigma, a, 1, &sigma)) ||
        (rc = length_arg("--tp", ar->tp, a, 0, &tp)))
        return rc;
    model_tyre_params *p = &job->p;
    model_tyre_params_init(p, a, sigma, tp);
    if ((rc = number_arg("--v", ar->v, &p->v)) || (rc = number_arg("--cfa", ar->cfa, &p->cfa)) ||
        (rc = int_arg("--smiley-n", ar->smiley_n, &p->smiley_n)) ||
        (rc = int_arg("--kluiters-n", ar->kluiters_n, &p->kluiters_n)) ||
        (rc = number_arg("--moreland-tau", ar->m_tau, &p->moreland_tau)) ||
        (rc = number_arg("--moreland-cv", ar->m_cv, &p->moreland_c_v)) ||
        (rc = number_arg("--moreland-kv", ar->m_kv, &p->moreland_k_v)) ||
        (rc = number_arg("--keldysh-p-alpha", ar->k_pa, &p->keldysh_p_alpha)) ||
        (rc = number_arg("--keldysh-p-beta", ar->k_pb, &p->keldysh_p_beta)) ||
        (rc = number_arg("--keldysh-cv", ar->k_cv, &p->keldysh_c_v)) ||
        (rc = number_arg("--keldysh-cbeta", ar->k_cb, &p->keldysh_c_beta)) ||
        (rc = number_arg("--keldysh-kv", ar->k_kv, &p->keldysh_k_v)) ||
        (rc = number_arg("--keldysh-kbeta", ar->k_kb, &p->keldysh_k_beta)))
        return rc;
    if (ar->rogers_eps && cli_parse_length(ar->rogers_eps, a, &p->rogers_eps) != 0)
        return cli_usage_error(CMD, "--rogers-eps '%s': expected a length", ar->rogers_eps);

    char *buf = NULL, *items[MAX_LIST];
    int n = split_list(ar->lambda, &buf, items);
    if (n < 0) {
        free(buf);
        return cli_usage_error(CMD, "--lambda '%s': expected a comma-separated list of up "
                                    "to %d lengths", ar->lambda, MAX_LIST);
    }
    for (int i = 0; i < n; i++)
        if ((rc = length_arg("--lambda", items[i], a, 1, &job->lambda[i]))) {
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

    for (size_t i = 0; i < ar->n_points; i++) {
        const char *text = ar->points[i];
        const char *comma = strchr(text, ',');
        char eta_txt[64];
        size_t len = comma ? (size_t)(comma - text) : 0;
        if (comma == NULL || len == 0 || len >= sizeof eta_txt || strchr(comma + 1, ',') ||
            cli_parse_double(comma + 1, &job->xi_deg[i]) != 0)
            return cli_usage_error(CMD, "--point '%s': expected ETA,XI (eta in m or a "
                                        "multiple of a, xi in degrees)", text);
        memcpy(eta_txt, text, len);
        eta_txt[len] = '\0';
        if ((rc = length_arg("--point", eta_txt, a, 0, &job->eta[i])))
            return rc;
        job->xi_deg[i] = fmod(fmod(job->xi_deg[i], 360.0) + 360.0, 360.0);
    }
    job->n_points = ar->n_points;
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
                double xi = job->xi_deg[i] * M_PI / 180.0, frac;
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
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            print_help();
            return CLI_EXIT_OK;
        }
    circles_args ar;
    int rc = parse_argv(argc, argv, &ar);
    if (rc)
        return rc;
    int figure = ar.out && (ends_with(ar.out, ".svg") || ends_with(ar.out, ".png") ||
                            ends_with(ar.out, ".pdf"));
    if (figure && ar.bode)
        return cli_usage_error(CMD, "--bode writes CSV: give -o OUT.csv");
    if (figure)
        return write_figure(&ar);
    if (ar.out && strcmp(ar.out, "-") != 0 && !ends_with(ar.out, ".csv"))
        return cli_usage_error(CMD, "-o %s: the output name must end in .csv (or be - for "
                                    "stdout)", ar.out);
    if (ar.out && strcmp(ar.out, "-") == 0 && (ar.n_points > 0 || ar.bode))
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
