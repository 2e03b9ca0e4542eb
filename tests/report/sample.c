/* sample.c - synthetic landing data and sample figures (see sample.h). */
#include "tests/report/sample.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define RATE 512.0
#define NS 2048             /* 4 s */
#define T_TOUCHDOWN 0.50
#define T_SPINUP_IN 0.53
#define T_SPINUP_OUT 0.58
#define T_EVENT0 2.00
#define T_EVENT1 3.40
#define F_SHIMMY 13.0
#define R_E 0.55            /* rolling radius, m */
#define A_HALF 0.085        /* half contact length a, m */
#define CLIP_G 4.0
#define NWIN 15             /* characteristics windows */
#define SP_WIN 256
#define SP_HOP 32
#define SP_NT ((NS - SP_WIN) / SP_HOP + 1)
#define SP_NF 31            /* 0..60 Hz, 2 Hz bins */
#define NMODELS 10

static unsigned long rng_state = 12345;
static double noise(void)
{
    rng_state = rng_state * 6364136223846793005UL + 1442695040888963407UL;
    return ((double)((rng_state >> 33) & 0xFFFFFF) / (double)0xFFFFFF) - 0.5;
}

static double t[NS], vground[NS], strut_mm[NS], w_in[NS], w_out[NS];
static double acc_jd[NS], acc_in[NS], acc_out[NS], yaw_acc[NS];
static double yc_mm[NS], psi_deg[NS];
static double wt[NWIN], wf[NWIN], wf_lo[NWIN], wf_hi[NWIN], wl[NWIN], wl_lo[NWIN],
    wl_hi[NWIN], wxi[NWIN], wxi_lo[NWIN], wxi_hi[NWIN], weta[NWIN], weta_lo[NWIN],
    weta_hi[NWIN];
static double spec[SP_NT * SP_NF], sp_t[SP_NT], sp_f1[SP_NT], sp_f2[SP_NT];
static report_shade acc_shades[32];
static size_t nacc_shades;

static report_curve op_c1[2], op_c2[2], acc_c[3], ax_c1[1], ax_c2[1], ch_c[4][1], sp_lines[2];
static report_panel op_p[2], acc_p[3], ax_p[2], ch_p[4];
static report_vmarker op_m[3], ax_m[1];
static report_shade ax_shade[1];
static report_timeseries ts_op, ts_acc, ts_ax, ts_ch;
static report_spectrogram sp;
static report_circle circles[SAMPLE_NCIRCLES];
static char circle_labels[SAMPLE_NCIRCLES][32];
static report_polar polar, fig215;
static const char *model_names[NMODELS] = {
    "straight_tangent", "segel", "von_schlippe", "smiley", "parabolic",
    "kluiters", "rogers", "keldysh", "moreland", "modified_moreland"};
static const double model_frac[NMODELS] = {0.92, 0.88, 0.90, 0.87, 0.91,
                                           0.89, 0.76, 0.74, 0.41, 0.55};
static report_bars bars;

void sample_st_circle(double sigma, double tp, double lambda, double *xc, double *yc,
                      double *r)
{
    /* eq. 2.25 (a = 1) */
    *xc = -0.5 * (sigma + 1.0 - tp);
    *yc = -(lambda / (4.0 * PI) - PI * sigma / lambda * (tp + 1.0));
    /* the circle bundle passes through (-(sigma + a), 0) and (t_p, 0) */
    *r = hypot(*xc + (sigma + 1.0), *yc);
}

static double event_env(double ti)
{
    if (ti < T_EVENT0 - 0.2 || ti > T_EVENT1 + 0.3)
        return 0.0;
    double x = (ti - (T_EVENT0 - 0.2)) / (T_EVENT1 + 0.3 - T_EVENT0 + 0.2);
    return sin(PI * x) * (0.3 + 0.7 * x);
}

static void build_signals(void)
{
    for (int i = 0; i < NS; i++) {
        double ti = i / RATE, dt = ti - T_TOUCHDOWN;
        t[i] = ti;
        vground[i] = 72.0 - (dt > 0 ? 2.5 * dt : 0.0) + 0.05 * noise();
        strut_mm[i] = dt > 0 ? 180.0 * (1.0 - exp(-dt / 0.15)) +
                                   25.0 * exp(-dt / 0.3) * sin(2 * PI * 3.0 * dt)
                             : 0.0;
        double win = vground[i] / R_E;
        w_in[i] = ti < T_SPINUP_IN ? 0.0
                                   : win * (1.0 - exp(-(ti - T_SPINUP_IN) / 0.02)) +
                                         2.0 * sin(2 * PI * F_SHIMMY * ti) * event_env(ti);
        w_out[i] = ti < T_SPINUP_OUT ? 0.0
                                     : win * (1.0 - exp(-(ti - T_SPINUP_OUT) / 0.02)) -
                                           2.0 * sin(2 * PI * F_SHIMMY * ti) * event_env(ti);
        double env = event_env(ti), ph = 2 * PI * F_SHIMMY * ti;
        double wheel_f = vground[i] / (2 * PI * R_E);
        double impact = dt > 0 && dt < 0.15 ? 6.0 * exp(-dt / 0.03) * sin(2 * PI * 40 * dt) : 0;
        acc_jd[i] = 6.0 * env * sin(ph + 0.4) + impact + 0.1 * noise() +
                    0.15 * sin(2 * PI * wheel_f * ti);
        acc_in[i] = 3.0 * env * sin(ph + 1.2) + 0.7 * impact + 0.1 * noise();
        acc_out[i] = 3.0 * env * sin(ph - 1.2) + 0.7 * impact + 0.1 * noise();
        if (fabs(acc_jd[i]) > CLIP_G)
            acc_jd[i] = copysign(CLIP_G, acc_jd[i]);
        if (ti > 3.10 && ti < 3.18)
            acc_in[i] = NAN; /* dropped samples */
        yaw_acc[i] = 900.0 * env * sin(ph) + 40.0 * sin(2 * PI * wheel_f * ti) +
                     15.0 * sin(2 * PI * 2 * wheel_f * ti) + 5.0 * noise();
        yc_mm[i] = 12.0 * env * sin(ph + 220.0 * PI / 180.0);
        psi_deg[i] = 0.76 * env * sin(ph);
    }
    /* shade the clipped runs of the jacking-dome channel */
    nacc_shades = 0;
    for (int i = 0; i < NS && nacc_shades < 30;) {
        if (fabs(acc_jd[i]) < CLIP_G) {
            i++;
            continue;
        }
        int s = i;
        while (i < NS && fabs(acc_jd[i]) >= CLIP_G)
            i++;
        acc_shades[nacc_shades++] = (report_shade){t[s] - 0.5 / RATE, t[i - 1] + 0.5 / RATE, 0,
                                                   "clipped"};
    }
}

static void build_characteristics(void)
{
    for (int k = 0; k < NWIN; k++) {
        double tm = T_EVENT0 + 0.1 * k, v = 72.0 - 2.5 * (tm - T_TOUCHDOWN);
        wt[k] = tm;
        wf[k] = 12.4 + 0.8 * sin(0.4 * k) + 0.1 * noise();
        double ef = 0.15 + 0.1 * fabs(noise());
        wf_lo[k] = wf[k] - ef;
        wf_hi[k] = wf[k] + ef;
        wl[k] = v / wf[k] / A_HALF; /* lambda / a */
        wl_lo[k] = wl[k] * (1.0 - ef / wf[k]);
        wl_hi[k] = wl[k] * (1.0 + ef / wf[k]);
        wxi[k] = 225.0 + 8.0 * sin(0.5 * k) + 2.0 * noise();
        wxi_lo[k] = wxi[k] - 4.0;
        wxi_hi[k] = wxi[k] + 4.0;
        weta[k] = 5.5 + 0.4 * sin(0.3 * k + 1.0) + 0.1 * noise();
        weta_lo[k] = weta[k] - 0.3;
        weta_hi[k] = weta[k] + 0.3;
    }
    wf[6] = NAN; /* a window without a result */
}

/* Short-time power spectrum (Hann window, direct DFT), dB re 1 (rad/s^2)^2/Hz. */
static void build_spectrogram(void)
{
    for (int m = 0; m < SP_NT; m++) {
        int i0 = m * SP_HOP;
        sp_t[m] = t[i0] + 0.5 * SP_WIN / RATE;
        double v = 72.0 - 2.5 * (sp_t[m] - T_TOUCHDOWN);
        sp_f1[m] = sp_t[m] > T_SPINUP_OUT + 0.1 ? v / (2 * PI * R_E) : NAN;
        sp_f2[m] = 2.0 * sp_f1[m];
        double wsum = 0.0;
        for (int n = 0; n < SP_WIN; n++) {
            double w = 0.5 - 0.5 * cos(2 * PI * n / SP_WIN);
            wsum += w * w;
        }
        for (int j = 0; j < SP_NF; j++) {
            double f = 2.0 * j, re = 0.0, im = 0.0;
            for (int n = 0; n < SP_WIN; n++) {
                double w = 0.5 - 0.5 * cos(2 * PI * n / SP_WIN);
                re += w * yaw_acc[i0 + n] * cos(2 * PI * f * n / RATE);
                im -= w * yaw_acc[i0 + n] * sin(2 * PI * f * n / RATE);
            }
            double psd = 2.0 * (re * re + im * im) / (RATE * wsum);
            spec[m * SP_NF + j] = 10.0 * log10(psd + 1e-12);
        }
    }
}

static report_curve curve(const char *label, const double *x, const double *y, size_t n,
                          report_draw draw, int style)
{
    report_curve c;
    memset(&c, 0, sizeof c);
    c.label = label;
    c.x = x;
    c.y = y;
    c.n = n;
    c.draw = draw;
    c.style = style;
    return c;
}

static report_panel panel(const char *ylabel, const report_curve *c, size_t n)
{
    report_panel p;
    memset(&p, 0, sizeof p);
    p.ylabel = ylabel;
    p.curves = c;
    p.ncurves = n;
    p.ymin = p.ymax = p.yrmin = p.yrmax = NAN;
    return p;
}

static report_timeseries series(const char *title, const report_panel *p, size_t n)
{
    report_timeseries ts;
    memset(&ts, 0, sizeof ts);
    ts.title = title;
    ts.panels = p;
    ts.npanels = n;
    ts.xmin = ts.xmax = NAN;
    return ts;
}

static void build_figures(void)
{
    op_c1[0] = curve("ground speed", t, vground, NS, REPORT_DRAW_LINE, 0);
    op_c1[1] = curve("strut deflection", t, strut_mm, NS, REPORT_DRAW_LINE, 1);
    op_c1[1].right_axis = 1;
    op_c2[0] = curve("inboard wheel", t, w_in, NS, REPORT_DRAW_LINE, 0);
    op_c2[1] = curve("outboard wheel", t, w_out, NS, REPORT_DRAW_LINE, 1);
    op_p[0] = panel("ground speed (m/s)", op_c1, 2);
    op_p[0].ylabel_right = "strut deflection (mm)";
    op_p[1] = panel("wheel speed (rad/s)", op_c2, 2);
    op_m[0] = (report_vmarker){T_TOUCHDOWN, "touchdown"};
    op_m[1] = (report_vmarker){T_SPINUP_IN, "spin-up inboard"};
    op_m[2] = (report_vmarker){T_SPINUP_OUT, "spin-up outboard"};
    ts_op = series("Operating conditions", op_p, 2);
    ts_op.markers = op_m;
    ts_op.nmarkers = 3;

    acc_c[0] = curve("ACC_JD_Y", t, acc_jd, NS, REPORT_DRAW_LINE, 0);
    acc_c[1] = curve("ACC_IB_X", t, acc_in, NS, REPORT_DRAW_LINE, 1);
    acc_c[2] = curve("ACC_OB_X", t, acc_out, NS, REPORT_DRAW_LINE, 2);
    static report_shade dropped[1] = {{3.10, 3.18, 1, "dropped"}};
    acc_p[0] = panel("jacking dome lateral (g)", &acc_c[0], 1);
    acc_p[0].shades = acc_shades;
    acc_p[0].nshades = nacc_shades;
    acc_p[1] = panel("inboard long. (g)", &acc_c[1], 1);
    acc_p[1].shades = dropped;
    acc_p[1].nshades = 1;
    acc_p[2] = panel("outboard long. (g)", &acc_c[2], 1);
    ts_acc = series("Raw accelerations", acc_p, 3);

    ax_c1[0] = curve("y_c (no roll channel: y_c = y_axle)", t, yc_mm, NS, REPORT_DRAW_LINE, 0);
    ax_c2[0] = curve("ψ", t, psi_deg, NS, REPORT_DRAW_LINE, 1);
    ax_shade[0] = (report_shade){T_EVENT0, T_EVENT1, 0, "analysed event"};
    ax_p[0] = panel("y_c (mm)", ax_c1, 1);
    ax_p[0].shades = ax_shade;
    ax_p[0].nshades = 1;
    ax_p[1] = panel("ψ (deg)", ax_c2, 1);
    ax_p[1].shades = ax_shade;
    ax_p[1].nshades = 1;
    ax_m[0] = (report_vmarker){T_EVENT0, "event start"};
    ts_ax = series("Axle motion", ax_p, 2);
    ts_ax.xmin = 1.6;
    ts_ax.xmax = 3.8;
    ts_ax.markers = ax_m;
    ts_ax.nmarkers = 1;

    const double *ys[4] = {wf, wl, wxi, weta}, *lo[4] = {wf_lo, wl_lo, wxi_lo, weta_lo},
                 *hi[4] = {wf_hi, wl_hi, wxi_hi, weta_hi};
    const char *yl[4] = {"f (Hz)", "λ / a", "ξ (deg)", "η / a"};
    for (int k = 0; k < 4; k++) {
        ch_c[k][0] = curve(k == 0 ? "window median ± stderr" : NULL, wt, ys[k], NWIN,
                           REPORT_DRAW_POINTS, 0);
        ch_c[k][0].y_lo = lo[k];
        ch_c[k][0].y_hi = hi[k];
        ch_p[k] = panel(yl[k], ch_c[k], 1);
    }
    ts_ch = series("Characteristics per window", ch_p, 4);

    sp_lines[0] = curve("wheel rotation", sp_t, sp_f1, SP_NT, REPORT_DRAW_LINE, -1);
    sp_lines[1] = curve("2 × wheel rotation", sp_t, sp_f2, SP_NT, REPORT_DRAW_LINE, -1);
    memset(&sp, 0, sizeof sp);
    sp.title = "Yaw acceleration spectrogram";
    sp.zlabel = "PSD (dB re 1 (rad/s²)²/Hz)";
    sp.z = spec;
    sp.nt = SP_NT;
    sp.nf = SP_NF;
    sp.t0 = sp_t[0];
    sp.dt = SP_HOP / RATE;
    sp.f0 = 0.0;
    sp.df = 2.0;
    sp.fmin = sp.fmax = NAN;
    sp.zmin = sp.zmax = NAN;
    sp.z_span = 50.0;
    sp.lines = sp_lines;
    sp.nlines = 2;

    for (int k = 0; k < SAMPLE_NCIRCLES; k++) {
        double lambda = 20.0 * (k + 1);
        sample_st_circle(SAMPLE_SIGMA, SAMPLE_TP, lambda, &circles[k].xc, &circles[k].yc,
                         &circles[k].r);
        snprintf(circle_labels[k], sizeof circle_labels[k], "λ = %.0fa", lambda);
        circles[k].label = circle_labels[k];
        circles[k].unstable_inside = 1;
        circles[k].style = k;
    }
    memset(&fig215, 0, sizeof fig215);
    fig215.title = "W = 0 circles, straight tangent (σ = 3a, tₚ = 0.5a)";
    fig215.circles = circles;
    fig215.ncircles = SAMPLE_NCIRCLES;
    polar = fig215;
    polar.title = "Stability circles and measured windows";
    polar.eta_over_a = weta;
    polar.xi_deg = wxi;
    polar.t = wt;
    polar.npoints = NWIN;
    polar.text = "Verdict: shimmy.\nAll 15 windows lie inside the λ = 40a…60a circles "
                 "(W > 0): the tyres feed energy into the gear.";

    memset(&bars, 0, sizeof bars);
    bars.title = "Robustness of the verdict";
    bars.xlabel = "fraction of the tyre-parameter box with W > 0";
    bars.labels = model_names;
    bars.values = model_frac;
    bars.n = NMODELS;
    bars.vmin = bars.vmax = NAN;
    bars.decimals = 2;
}

void sample_build(void)
{
    rng_state = 12345;
    build_signals();
    build_characteristics();
    build_spectrogram();
    build_figures();
}

report_figure sample_operating(void) { return report_figure_timeseries(&ts_op); }
report_figure sample_accelerations(void) { return report_figure_timeseries(&ts_acc); }
report_figure sample_axle(void) { return report_figure_timeseries(&ts_ax); }
report_figure sample_characteristics(void) { return report_figure_timeseries(&ts_ch); }
report_figure sample_spectrogram(void) { return report_figure_spectrogram(&sp); }
report_figure sample_polar(void) { return report_figure_polar(&polar); }
report_figure sample_fig215(void) { return report_figure_polar(&fig215); }
report_figure sample_bars(void) { return report_figure_bars(&bars); }

#define TRY(call)                     \
    do {                              \
        shimmy_status st_ = (call);   \
        if (st_ != SHIMMY_OK) {       \
            report_doc_destroy(doc);  \
            return st_;               \
        }                             \
    } while (0)

shimmy_status sample_report(const char *path, char *err, size_t errlen)
{
    report_doc *doc = report_doc_create(path, err, errlen);
    if (doc == NULL)
        return SHIMMY_ERR_IO;
    const report_kv title[] = {
        {"Recording", "flight228_rec23.mat"},
        {"Gear file", "flight228.gear"},
        {"Date", "2000-01-01 12:00 UTC"},
        {"Software", "shimmy " SHIMMY_VERSION},
    };
    TRY(report_doc_title(doc, "Shimmy investigation: flight 228, recording 23", title, 4, err,
                         errlen));
    TRY(report_doc_verdict(doc, "shimmy",
                           "A lateral-yaw oscillation at 12.4 Hz grew at 1.9 1/s between "
                           "2.00 s and 3.40 s; its frequency is not locked to the wheel "
                           "rotation (20.1 Hz) and all 15 windows lie inside the W = 0 circle "
                           "of the straight tangent model at λ = 55a (eta = 5.5a, xi = 225°). "
                           "Characters that must be escaped: <b> & \"quotes\".",
                           err, errlen));
    TRY(report_doc_heading(doc, 1, "Event characteristics", err, errlen));
    const char *hdr[] = {"quantity", "median", "min", "max", "stderr", "unit"};
    const char *cells[] = {
        "frequency f", "12.4", "12.0", "13.3", "0.05", "Hz",
        "wavelength λ", "4.63", "4.21", "4.74", "0.03", "m",
        "λ / a", "54.5", "49.5", "55.8", "0.4", "-",
        "amplitude ratio η", "0.468", "0.43", "0.51", "0.006", "m",
        "phase ξ", "225", "215", "234", "1.1", "deg",
        "growth rate", "1.9", "1.2", "2.6", "0.2", "1/s",
    };
    report_table tab = {"Medians over the event (15 windows of 0.2 s).", 6, 6, hdr, cells,
                        NULL, 0.0};
    TRY(report_doc_table(doc, &tab, err, errlen));
    TRY(report_doc_paragraph(doc,
                             "The lateral position of the contact centre is taken equal to "
                             "the lateral position of the axle (no roll channel).\nAll "
                             "numbers are traceable to the settings below.",
                             err, errlen));
    TRY(report_doc_heading(doc, 2, "Settings", err, errlen));
    const report_kv settings[] = {
        {"high-pass filter", "0.5 Hz, Butterworth order 4, zero phase"},
        {"analysis window", "0.2 s, hop 0.1 s"},
        {"half contact length a", "0.085 m"},
        {"relaxation length σ", "3a = 0.255 m"},
        {"pneumatic trail t_p", "0.5a = 0.0425 m"},
        {"growth threshold", "0.2 1/s"},
    };
    TRY(report_doc_kvlist(doc, settings, 6, err, errlen));
    TRY(report_doc_page_break(doc, err, errlen));
    report_figure f = sample_polar();
    TRY(report_doc_figure(doc, &f, "Stability circles (straight tangent, σ = 3a, t_p = 0.5a) "
                                   "with the measured windows coloured by time.",
                          err, errlen));
    f = sample_spectrogram();
    TRY(report_doc_figure(doc, &f, "Spectrogram of the yaw acceleration with the wheel "
                                   "rotation frequency and its second harmonic.",
                          err, errlen));
    TRY(report_doc_page_break(doc, err, errlen));
    f = sample_axle();
    TRY(report_doc_figure(doc, &f, "Axle motion during the event.", err, errlen));
    f = sample_bars();
    TRY(report_doc_figure(doc, &f, "Robustness of the verdict per tyre model.", err, errlen));
    return report_doc_finish(doc, err, errlen);
}
