/*
 * cmd_stability.c - `shimmy stability`: eigenvalues of a gear model (thesis
 * chapters 2 and 3) at one speed or over a sweep with tracked modes and the
 * threshold speed, the open-loop transfer function with its margins
 * (eq. 2.29-2.38), stability maps over two parameters, and their figures.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "model/gear.h"
#include "model/nonlinear.h"
#include "report/report_stability.h"
#include "common/numeric.h"

#define CMD "stability"
#define MAX_SET 64
#define NYQ_N 4000

typedef struct range3 {
    double a, b;
    size_t n;
} range3;

static int parse_range(const char *text, range3 *r)
{
    char buf[128];
    if (strlen(text) >= sizeof buf)
        return -1;
    memcpy(buf, text, strlen(text) + 1);
    char *c1 = strchr(buf, ':');
    char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2)
        return -1;
    *c1 = *c2 = '\0';
    double n;
    if (cli_parse_double(buf, &r->a) || cli_parse_double(c1 + 1, &r->b) ||
        cli_parse_double(c2 + 1, &n))
        return -1;
    if (!(r->b > r->a) || n != floor(n) || n < 2 || n > 1e6)
        return -1;
    r->n = (size_t)n;
    return 0;
}

static double at(const range3 *r, size_t i)
{
    return r->a + (r->b - r->a) * (double)i / (double)(r->n - 1);
}

static void put_num(FILE *fp, double v, int last)
{
    char b[40];
    if (isfinite(v))
        fputs(shimmy_format_double(b, sizeof b, v), fp);
    fputc(last ? '\n' : ',', fp);
}

static shimmy_status write_modes_csv(const model_gear_sweep *s, const char *path, char *err,
                                     size_t errlen)
{
    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st)
        return st;
    fprintf(af.fp, "speed_mps,mode,real_per_s,imag_rad_per_s,freq_hz,damping_ratio,eta_m,xi_deg,"
                   "wavelength_m\n");
    for (size_t i = 0; i < s->n_speeds; i++)
        for (size_t k = 0; k < s->n_modes; k++) {
            const model_gear_mode *m = &s->modes[i * s->n_modes + k];
            if (m->im < 0)
                continue; /* the conjugate of a listed mode */
            put_num(af.fp, s->v_mps[i], 0);
            fprintf(af.fp, "%zu,", k + 1);
            put_num(af.fp, m->re, 0);
            put_num(af.fp, m->im, 0);
            put_num(af.fp, m->freq_hz, 0);
            put_num(af.fp, m->damping, 0);
            put_num(af.fp, m->im > 0 ? m->eta_m : NAN, 0);
            put_num(af.fp, m->im > 0 ? m->xi_deg : NAN, 0);
            put_num(af.fp, m->im > 0 ? m->wavelength_m : NAN, 1);
        }
    return shimmy_afile_commit(&af, err, errlen);
}

typedef struct stab_args {
    const char *model, *sweep, *plot, *out, *map[2], *amplitude;
    double speed, fmax;
    cli_list set;
} stab_args;

static const shimmy_param speed_row = {"speed", "", SHIMMY_P_DOUBLE, 0, 0, INFINITY,
                                       SHIMMY_P_LO_OPEN | SHIMMY_P_NAN_OK, 0,
                                       "one speed (model-file units)"};
static const shimmy_param fmax_row = {"fmax", "Hz", SHIMMY_P_DOUBLE, 0, 0, INFINITY,
                                      SHIMMY_P_LO_OPEN, 0,
                                      "highest frequency of the open loop"};

static const cli_opt options[] = {
    CLI_OPT_NUM("speed", 0, DOUBLE, stab_args, speed, &speed_row, "V", "one speed"),
    CLI_OPT_STR("sweep", 0, STRING, 0, stab_args, sweep, "V0:V1:N",
                "N >= 2 speeds from V0 to V1 (0 < V0 < V1)"),
    CLI_OPT_STR("set", 0, STRING, CLI_REPEAT, stab_args, set, "SEC.KEY=VAL",
                "override a model-file key, e.g.\n--set structure.yaw_stiffness=18"),
    {"map", 0, CLI_ARG_STRING, CLI_PAIR, offsetof(stab_args, map), NULL, NULL, NULL, NULL, NULL,
     NULL, "P1=A:B:N P2=A:B:N",
     "stability map at --speed over two keys (A < B,\n"
     "N >= 2), e.g. --map structure.mechanical_trail=-0.5:1:61\n"
     "structure.yaw_stiffness=0:40:81"},
    CLI_OPT_STR("plot", 0, STRING, 0, stab_args, plot, "KIND",
                "what -o draws or tabulates: speed (damping and frequency\n"
                "against speed, fig. 3.2; default of --sweep), modes (the\n"
                "modes on the polar plane with W = 0 circles, fig. 3.3;\n"
                "default of --speed), nyquist (open loop at --speed, fig.\n"
                "2.29/3.5), map (default of --map)"),
    CLI_OPT_NUM("fmax", 0, DOUBLE, stab_args, fmax, &fmax_row, "HZ",
                "highest frequency of the open loop"),
    CLI_OPT_STR("amplitude", 0, STRING, 0, stab_args, amplitude, "A0:A1:N",
                "with --speed: least damping against the amplitude (deg)\n"
                "of the non-linear elements' describing functions (fig.\n"
                "5.27) and the predicted limit cycle; table amplitude_deg,\n"
                "damping_ratio,freq_hz, or the figure (.svg|.png|.pdf)"),
    CLI_OPT_STR("output", 'o', PATH, 0, stab_args, out, "OUT",
                "OUT.csv or - the table; OUT.svg|.png|.pdf the figure"),
};

static void print_help(FILE *out, const cli_spec *s, const void *args)
{
    fprintf(out,
        "Usage: shimmy stability MODEL.ini (--speed V | --sweep V0:V1:N) [OPTIONS] -o OUT\n"
        "Linear stability of a gear model (Besselink 2000, chapters 2-3): eigenvalues\n"
        "(LAPACK dgeev) with each mode's shape at road level, modes tracked over a sweep\n"
        "by eigenvector continuity (MAC), the threshold speed by root bracketing, the\n"
        "open-loop transfer function (eq. 2.29-2.38) and stability maps.\n"
        "Speeds and --map values are in the model file's units: V* (R_ref per second)\n"
        "for a non-dimensional file, m/s for an SI file.\n"
        "\n"
        "Options (each at most once, --set repeatable):\n");
    cli_print_options(out, s, args);
    fprintf(out,
        "\n"
        "Tables (CSV):\n"
        "  speed, modes: speed_mps,mode,real_per_s,imag_rad_per_s,freq_hz,damping_ratio,\n"
        "    eta_m,xi_deg,wavelength_m - one row per eigenvalue with Im >= 0 per speed;\n"
        "    oscillatory modes are numbered 1.. by increasing frequency at the first speed\n"
        "    and keep their number over the sweep (a real pair that turns complex\n"
        "    keeps the numbers of its branches); real eigenvalues follow; freq_hz is\n"
        "    Im/2pi, damping_ratio -Re/|lambda|, eta_m and xi_deg the mode's y_c against\n"
        "    psi (xi: phase lead of y_c), wavelength_m 2 pi V / Im (empty when real).\n"
        "  nyquist: f_hz,re,im,magnitude,phase_deg of H = -H_lg H_tyre (eq. 2.38).\n"
        "  map: P1,P2 (file units),max_real_per_s,least_damping_ratio.\n"
        "A summary (threshold speed, margins) is printed unless -o is -.\n"
        "Exit status: 0 success, 1 input or processing error, 2 usage error.\n");
}

static const cli_spec spec = {CMD, options, sizeof options / sizeof options[0], print_help};

static int parse_args(int argc, char **argv, stab_args *a)
{
    memset(a, 0, sizeof *a);
    a->speed = NAN;
    a->fmax = 40;
    cli_args pos;
    int rc = cli_parse(&spec, argc, argv, a, &pos);
    if (rc >= 0)
        return rc;
    if (pos.n_pos > 1)
        return cli_usage_error(CMD, "one model file, not '%s' too", pos.pos[1]);
    a->model = pos.n_pos > 0 ? pos.pos[0] : NULL;
    return -1;
}

/* P=A:B:N -> name (into buf) and range */
static int parse_map(const char *text, char *name, size_t n, range3 *r)
{
    const char *eq = strchr(text, '=');
    if (eq == NULL || (size_t)(eq - text) >= n || eq == text)
        return -1;
    memcpy(name, text, (size_t)(eq - text));
    name[eq - text] = '\0';
    return parse_range(eq + 1, r);
}

static int run_map(const model_gear *g, double v, const char *m1, const char *m2,
                   const char *plot, const char *out, int quiet)
{
    char n1[96], n2[96], err[SHIMMY_ERRLEN];
    range3 r1, r2;
    if (parse_map(m1, n1, sizeof n1, &r1) || parse_map(m2, n2, sizeof n2, &r2))
        return cli_usage_error(CMD, "--map '%s' '%s': expected SEC.KEY=A:B:N twice (A < B, "
                                    "N >= 2)", m1, m2);
    double dummy;
    if (model_gear_param_get(g, n1, &dummy) || model_gear_param_get(g, n2, &dummy))
        return cli_usage_error(CMD, "--map: '%s' or '%s' is not a numeric model key "
                                    "(section.key of the model file)", n1, n2);
    if (r1.n * r2.n > 4000000)
        return cli_usage_error(CMD, "--map: at most 4e6 points");
    double *p1 = malloc(r1.n * sizeof *p1), *p2 = malloc(r2.n * sizeof *p2);
    double *s1 = malloc(r1.n * sizeof *s1), *s2 = malloc(r2.n * sizeof *s2);
    double *z = malloc(r1.n * r2.n * sizeof *z), *ld = malloc(r1.n * r2.n * sizeof *ld);
    int rc = CLI_EXIT_OK;
    shimmy_status st = SHIMMY_OK;
    if (!p1 || !p2 || !s1 || !s2 || !z || !ld) {
        st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < r1.n; i++) {
        p1[i] = at(&r1, i);
        model_gear_param_to_si(g, n1, p1[i], &s1[i]);
    }
    for (size_t j = 0; j < r2.n; j++) {
        p2[j] = at(&r2, j);
        model_gear_param_to_si(g, n2, p2[j], &s2[j]);
    }
    st = model_gear_map(g, v, n1, s1, r1.n, n2, s2, r2.n, z, ld, err, sizeof err);
    if (st)
        goto done;
    if (plot != NULL && strcmp(plot, "map") != 0) {
        rc = cli_usage_error(CMD, "--map draws --plot map only");
        goto done;
    }
    if (cli_has_extension(out, ".csv") || !strcmp(out, "-")) {
        shimmy_afile af;
        st = shimmy_afile_open(&af, out, err, sizeof err);
        if (st)
            goto done;
        fprintf(af.fp, "%s,%s,max_real_per_s,least_damping_ratio\n", n1, n2);
        for (size_t i = 0; i < r1.n; i++)
            for (size_t j = 0; j < r2.n; j++) {
                put_num(af.fp, p1[i], 0);
                put_num(af.fp, p2[j], 0);
                put_num(af.fp, z[i * r2.n + j], 0);
                put_num(af.fp, ld[i * r2.n + j], 1);
            }
        st = shimmy_afile_commit(&af, err, sizeof err);
    } else {
        char title[256];
        snprintf(title, sizeof title, "Stability map at V = %.4g", v / model_gear_speed_ref(g));
        st = report_stability_map(p1, r1.n, n1, p2, r2.n, n2, z, title, out, err, sizeof err);
    }
    if (!st && !quiet) {
        size_t unstable = 0;
        for (size_t i = 0; i < r1.n * r2.n; i++)
            unstable += z[i] > 0;
        printf("map %zu x %zu at V = %g: %zu unstable points (%.1f %%)\n", r1.n, r2.n,
               v / model_gear_speed_ref(g), unstable,
               100.0 * (double)unstable / (double)(r1.n * r2.n));
    }
done:
    if (st) {
        cli_error("%s", err);
        rc = cli_exit_for(st);
    }
    free(p1);
    free(p2);
    free(s1);
    free(s2);
    free(z);
    free(ld);
    return rc;
}

static int run_nyquist(const model_gear *g, double v, double fmax, const char *out, int quiet)
{
    char err[SHIMMY_ERRLEN];
    double *f = malloc(NYQ_N * sizeof *f);
    double complex *h = malloc(NYQ_N * sizeof *h);
    int rc = CLI_EXIT_OK;
    shimmy_status st = SHIMMY_OK;
    if (!f || !h) {
        st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t k = 0; k < NYQ_N; k++)
        f[k] = fmax * (double)(k + 1) / NYQ_N;
    st = model_gear_open_loop(g, v, f, NYQ_N, h, err, sizeof err);
    if (st)
        goto done;
    model_margins mg;
    model_margins_compute(f, h, NYQ_N, &mg);
    if (cli_has_extension(out, ".csv") || !strcmp(out, "-")) {
        shimmy_afile af;
        st = shimmy_afile_open(&af, out, err, sizeof err);
        if (st)
            goto done;
        fprintf(af.fp, "f_hz,re,im,magnitude,phase_deg\n");
        for (size_t k = 0; k < NYQ_N; k++) {
            put_num(af.fp, f[k], 0);
            put_num(af.fp, creal(h[k]), 0);
            put_num(af.fp, cimag(h[k]), 0);
            put_num(af.fp, cabs(h[k]), 0);
            put_num(af.fp, carg(h[k]) * SHIMMY_DEG_PER_RAD, 1);
        }
        st = shimmy_afile_commit(&af, err, sizeof err);
    } else {
        char title[128];
        snprintf(title, sizeof title, "Nyquist plot at V = %.4g", v / model_gear_speed_ref(g));
        st = report_stability_nyquist(f, h, NYQ_N, &mg, title, out, err, sizeof err);
    }
    if (!st && !quiet)
        printf("open loop at V = %g: gain margin %.4g dB at %.4g Hz, phase margin %.4g deg at "
               "%.4g Hz\n",
               v / model_gear_speed_ref(g), mg.gain_margin_db, mg.gain_freq_hz,
               mg.phase_margin_deg, mg.phase_freq_hz);
done:
    if (st) {
        cli_error("%s", err);
        rc = cli_exit_for(st);
    }
    free(f);
    free(h);
    return rc;
}

int cli_cmd_stability(int argc, char **argv)
{
    stab_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc != -1)
        return rc;
    if (a.model == NULL || a.out == NULL)
        return cli_usage_error(CMD, "a model file and -o are required");
    const int has_speed = !isnan(a.speed);
    if (has_speed == (a.sweep != NULL))
        return cli_usage_error(CMD, "give one of --speed and --sweep");
    if (a.map[0] != NULL && !has_speed)
        return cli_usage_error(CMD, "--map needs --speed");
    const char *plot = a.plot;
    if (plot == NULL)
        plot = a.map[0] ? "map" : a.sweep ? "speed" : "modes";
    if (strcmp(plot, "speed") && strcmp(plot, "modes") && strcmp(plot, "nyquist") &&
        strcmp(plot, "map"))
        return cli_usage_error(CMD, "--plot '%s': expected speed, modes, nyquist or map", plot);
    if (!strcmp(plot, "map") && a.map[0] == NULL)
        return cli_usage_error(CMD, "--plot map needs --map");
    if (!strcmp(plot, "nyquist") && !has_speed)
        return cli_usage_error(CMD, "--plot nyquist needs --speed");
    int is_csv = cli_has_extension(a.out, ".csv") || !strcmp(a.out, "-");
    if (!is_csv && !cli_has_extension(a.out, ".svg") && !cli_has_extension(a.out, ".png") &&
        !cli_has_extension(a.out, ".pdf"))
        return cli_usage_error(CMD, "-o %s: expected .csv, .svg, .png, .pdf or -", a.out);
    double fmax = a.fmax;
    double v1 = has_speed ? a.speed : 0;
    range3 sw = {0, 0, 0};
    if (a.sweep && (parse_range(a.sweep, &sw) || !(sw.a > 0)))
        return cli_usage_error(CMD, "--sweep '%s': expected V0:V1:N with 0 < V0 < V1, N >= 2",
                               a.sweep);
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    /* --set of the non-linear element sections go to model/nonlinear.h */
    const char *gset[MAX_SET];
    size_t ngset = 0;
    for (size_t i = 0; i < a.set.n; i++)
        if (!model_nonlinear_is_override(a.set.v[i]))
            gset[ngset++] = a.set.v[i];
    shimmy_status st = model_gear_read(a.model, gset, ngset, &g, err, sizeof err);
    if (st) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    const double vref = model_gear_speed_ref(&g);
    if (a.amplitude) {
        rc = !has_speed ? cli_usage_error(CMD, "--amplitude needs --speed")
                        : cli_stability_amplitude(&g, a.set.v, a.set.n, v1 * vref,
                                                       a.amplitude, a.out);
        model_gear_release(&g);
        return rc;
    }
    const int quiet = !strcmp(a.out, "-");
    if (a.map[0]) {
        rc = run_map(&g, v1 * vref, a.map[0], a.map[1], a.plot, a.out, quiet);
        model_gear_release(&g);
        return rc;
    }
    if (!strcmp(plot, "nyquist")) {
        rc = run_nyquist(&g, v1 * vref, fmax, a.out, quiet);
        model_gear_release(&g);
        return rc;
    }
    size_t n = a.sweep ? sw.n : 1;
    double *v = malloc(n * sizeof *v);
    model_gear_sweep s;
    model_gear_sweep_init(&s);
    rc = CLI_EXIT_OK;
    if (v == NULL) {
        st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < n; i++)
        v[i] = (a.sweep ? at(&sw, i) : v1) * vref;
    st = model_gear_sweep_run(&g, v, n, &s, err, sizeof err);
    if (st)
        goto done;
    const char *slabel = isnan(g.ref_length) ? "speed (m/s)" : "V* (R_ref/s)";
    if (is_csv)
        st = write_modes_csv(&s, a.out, err, sizeof err);
    else if (!strcmp(plot, "speed"))
        st = report_stability_speed(&s, vref, slabel, "Frequency and damping against speed",
                                    a.out, err, sizeof err);
    else
        st = report_stability_modes(&g, &s, vref, "Modes at road level", a.out, err, sizeof err);
    if (st)
        goto done;
    if (!quiet) {
        if (a.sweep) {
            double vt;
            int u0;
            st = model_gear_threshold(&g, v[0], v[n - 1], n < 20 ? 20 : n,
                                      1e-9 * (v[n - 1] - v[0]), &vt, &u0, err, sizeof err);
            if (st)
                goto done;
            if (u0)
                printf("unstable at V = %g (the lowest speed of the sweep)\n", v[0] / vref);
            else if (isnan(vt))
                printf("stable from V = %g to %g\n", v[0] / vref, v[n - 1] / vref);
            else
                printf("threshold: unstable from V = %.6g (%.6g m/s)\n", vt / vref, vt);
        } else {
            for (size_t k = 0; k < s.n_modes; k++)
                if (s.modes[k].im > 0)
                    printf("mode %zu: %.4f Hz, damping %.4f %%, eta %.4g m, xi %.2f deg, "
                           "lambda %.4g m\n",
                           k + 1, s.modes[k].freq_hz, 100 * s.modes[k].damping, s.modes[k].eta_m,
                           s.modes[k].xi_deg, s.modes[k].wavelength_m);
        }
    }
done:
    if (st) {
        cli_error("%s", err);
        rc = cli_exit_for(st);
    }
    free(v);
    model_gear_sweep_release(&s);
    model_gear_release(&g);
    return rc;
}
