/* cmd_stability_amplitude.c - `shimmy stability MODEL.ini --speed V
 * --amplitude A0:A1:N`: the least damping of the gear with its non-linear
 * elements replaced by their describing functions, against the amplitude
 * (thesis section 5.6, figure 5.27), and the predicted limit cycle where it
 * crosses zero (model_sim_limit_cycle). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "model/gear.h"
#include "model/nonlinear.h"
#include "model/simulate.h"
#include "report/report.h"
#include "common/numeric.h"

#define CMD "stability"

/* Figure 5.27: least damping (%) and frequency against the amplitude, the
 * limit cycles marked. */
static shimmy_status draw(const double *zeta, const double *freq, size_t n, double a0,
                          double a1, const model_sim_cycles *lc, const char *out, char *err,
                          size_t errlen)
{
    double *x = malloc(3 * n * sizeof *x);
    if (x == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    double *zp = x + n, *zero = zp + n;
    for (size_t i = 0; i < n; i++) {
        x[i] = a0 + (a1 - a0) * (double)i / (double)(n - 1);
        zp[i] = 100.0 * zeta[i];
        zero[i] = 0.0;
    }
    report_curve cz[2] = {{"least damped mode", x, zp, NULL, NULL, n, REPORT_DRAW_LINE, 0, 0},
                          {NULL, x, zero, NULL, NULL, n, REPORT_DRAW_LINE, 2, 0}};
    report_curve cf = {"its frequency", x, freq, NULL, NULL, n, REPORT_DRAW_LINE, 0, 0};
    report_panel panels[2] = {
        {"damping ratio (%)", NULL, cz, 2, NULL, 0, NAN, NAN, NAN, NAN},
        {"frequency (Hz)", NULL, &cf, 1, NULL, 0, NAN, NAN, NAN, NAN}};
    report_vmarker mk[2];
    size_t nmk = 0;
    const double deg = SHIMMY_RAD_PER_DEG;
    if (!isnan(lc->a_stable))
        mk[nmk++] = (report_vmarker){lc->a_stable / deg, "limit cycle"};
    if (!isnan(lc->a_unstable))
        mk[nmk++] = (report_vmarker){lc->a_unstable / deg, "unstable limit cycle"};
    report_timeseries ts = {"Least damping against amplitude (harmonic balance)",
                            "amplitude (deg)", panels, 2, mk, nmk, NAN, NAN};
    report_figure fig = report_figure_timeseries(&ts);
    shimmy_status st = report_figure_render(&fig, out, err, errlen);
    free(x);
    return st;
}

int cli_stability_amplitude(const model_gear *g, const char *const *set, size_t nset,
                            double v_mps, const char *range, const char *out)
{
    char buf[128];
    double a0, a1, nd;
    char *c1 = NULL, *c2 = NULL;
    if (strlen(range) < sizeof buf) {
        memcpy(buf, range, strlen(range) + 1);
        c1 = strchr(buf, ':');
        c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    }
    if (c2 == NULL)
        return cli_usage_error(CMD, "--amplitude '%s': expected A0:A1:N (degrees)", range);
    *c1 = *c2 = '\0';
    if (cli_parse_double(buf, &a0) || cli_parse_double(c1 + 1, &a1) ||
        cli_parse_double(c2 + 1, &nd) || !(a0 > 0) || !(a1 > a0) || nd != floor(nd) ||
        nd < 2 || nd > 1e5)
        return cli_usage_error(CMD,
                               "--amplitude '%s': expected A0:A1:N with 0 < A0 < A1 (degrees) "
                               "and 2 <= N <= 100000",
                               range);
    int figure = cli_has_extension(out, ".svg") || cli_has_extension(out, ".png") ||
                 cli_has_extension(out, ".pdf");
    if (!figure && !cli_has_extension(out, ".csv") && strcmp(out, "-") != 0)
        return cli_usage_error(CMD, "-o %s: expected .csv, .svg, .png, .pdf or -", out);
    size_t n = (size_t)nd;
    char err[SHIMMY_ERRLEN];
    model_nonlinear nl;
    model_sim_plant pl;
    shimmy_status st = model_nonlinear_read(g->path, set, nset, &nl, err, sizeof err);
    if (st == SHIMMY_OK)
        st = model_sim_elements_for_gear(g, &nl, err, sizeof err);
    if (st == SHIMMY_OK && !nl.freeplay.present && !nl.friction.present && !nl.damper.present)
        st = shimmy_errf(err, sizeof err, SHIMMY_ERR_INVALID,
                         "%s: --amplitude needs a non-linear element in yaw ([freeplay], "
                         "[friction] or [nonlinear_damper])",
                         g->path);
    if (st == SHIMMY_OK)
        st = model_sim_plant_from_gear(g, v_mps, &pl, err, sizeof err);
    double *zeta = NULL, *freq = NULL;
    model_sim_cycles lc;
    if (st == SHIMMY_OK) {
        zeta = malloc(n * sizeof *zeta);
        freq = malloc(n * sizeof *freq);
        if (zeta == NULL || freq == NULL)
            st = shimmy_errf(err, sizeof err, SHIMMY_ERR_NOMEM, "out of memory");
    }
    const double deg = SHIMMY_RAD_PER_DEG;
    if (st == SHIMMY_OK)
        st = model_sim_limit_cycle(&pl, &nl, v_mps, a0 * deg, a1 * deg, n, zeta, freq, &lc, err,
                                   sizeof err);
    shimmy_afile af;
    if (st == SHIMMY_OK && figure)
        st = draw(zeta, freq, n, a0, a1, &lc, out, err, sizeof err);
    else if (st == SHIMMY_OK)
        st = shimmy_afile_open(&af, out, err, sizeof err);
    if (st == SHIMMY_OK && !figure) {
        fprintf(af.fp, "amplitude_deg,damping_ratio,freq_hz\n");
        for (size_t i = 0; i < n; i++) {
            char b1[32], b2[32], b3[32];
            double a = a0 + (a1 - a0) * (double)i / (double)(n - 1);
            fprintf(af.fp, "%s,%s,%s\n", shimmy_format_double(b1, sizeof b1, a),
                    shimmy_format_double(b2, sizeof b2, zeta[i]),
                    shimmy_format_double(b3, sizeof b3, freq[i]));
        }
        st = shimmy_afile_commit(&af, err, sizeof err);
    }
    if (st == SHIMMY_OK && strcmp(out, "-") != 0) {
        const char *of = nl.damper.present ? "the damper's rotation x_d" : "the yaw element";
        if (isnan(lc.a_stable) && isnan(lc.a_unstable))
            printf("no limit cycle between %g and %g deg (least damping %+.4f %% to %+.4f %%)\n",
                   a0, a1, 100 * zeta[0], 100 * zeta[n - 1]);
        if (!isnan(lc.a_stable))
            printf("limit cycle: amplitude %.6g deg of %s, %.4f Hz (least damping crosses zero "
                   "from below)\n",
                   lc.a_stable / deg, of, lc.f_stable);
        if (!isnan(lc.a_unstable))
            printf("unstable limit cycle (threshold): amplitude %.6g deg of %s, %.4f Hz "
                   "(smaller disturbances decay, larger ones grow)\n",
                   lc.a_unstable / deg, of, lc.f_unstable);
    }
    free(zeta);
    free(freq);
    if (st != SHIMMY_OK) {
        cli_error("%s", err);
        return cli_exit_for(st);
    }
    return CLI_EXIT_OK;
}
