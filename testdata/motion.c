/* motion.c - the prescribed kinematics: smooth windows, windowed waves with
 * exponential envelopes and drifting frequency, and the gear's motion
 * (yaw, roll, lateral, fore-aft) with exact analytic derivatives. */
#include "testdata/testdata.h"
#include "testdata/td_internal.h"

#include <math.h>
#include "common/numeric.h"

void td_smoothstep(double u, double *s, double *ds, double *dds)
{
    if (u <= 0.0) {
        *s = *ds = *dds = 0.0;
        return;
    }
    if (u >= 1.0) {
        *s = 1.0;
        *ds = *dds = 0.0;
        return;
    }
    /* S = 35u^4 - 84u^5 + 70u^6 - 20u^7: S', S'' and S''' vanish at both
     * ends, so the accelerations of a windowed wave are continuous and so is
     * their rate (a trapezoid integration of them has no start-up error). */
    double v = 1.0 - u, u2 = u * u;
    *s = u2 * u2 * (35.0 - 84.0 * u + 70.0 * u2 - 20.0 * u2 * u);
    *ds = 140.0 * u2 * u * v * v * v;
    *dds = 420.0 * u2 * v * v * (1.0 - 2.0 * u);
}

/* w(t) and its derivatives (testdata_window). */
static void window_eval(const testdata_window *w, double t, testdata_kin *out)
{
    double s, ds, dds;
    if (t <= w->t_start_s || t >= w->t_end_s) {
        out->v = out->d1 = out->d2 = 0.0;
    } else if (t < w->t_in_s) {
        double len = w->t_in_s - w->t_start_s;
        td_smoothstep((t - w->t_start_s) / len, &s, &ds, &dds);
        out->v = s;
        out->d1 = ds / len;
        out->d2 = dds / (len * len);
    } else if (t <= w->t_out_s) {
        out->v = 1.0;
        out->d1 = out->d2 = 0.0;
    } else {
        double len = w->t_end_s - w->t_out_s;
        td_smoothstep((t - w->t_out_s) / len, &s, &ds, &dds);
        out->v = 1.0 - s;
        out->d1 = -ds / len;
        out->d2 = -dds / (len * len);
    }
}

/* ln cosh x without overflow: |x| + ln(1 + e^{-2|x|}) - ln 2. */
static double lncosh(double x)
{
    double ax = fabs(x);
    return ax + log1p(exp(-2.0 * ax)) - M_LN2;
}

void testdata_wave_envelope(const testdata_wave *w, double t, testdata_kin *out)
{
    testdata_kin win;
    window_eval(&w->win, t, &win);
    if (win.v == 0.0 && win.d1 == 0.0 && win.d2 == 0.0) {
        out->v = out->d1 = out->d2 = 0.0;
        return;
    }
    double g = w->growth_per_s;
    double e = w->amp * exp(g * (t - w->t_ref_s));
    /* A = E w, A' = E (g w + w'), A'' = E (g^2 w + 2 g w' + w''). */
    out->v = e * win.v;
    out->d1 = e * (g * win.v + win.d1);
    out->d2 = e * (g * g * win.v + 2.0 * g * win.d1 + win.d2);
}

double testdata_wave_frequency(const testdata_wave *w, double t)
{
    double f = w->f0_hz + w->f1_hz_per_s * (t - w->t_ref_s);
    if (w->df_hz != 0.0)
        f += 0.5 * w->df_hz * tanh((t - w->t_f_s) / w->tau_f_s);
    return f;
}

void testdata_wave_theta(const testdata_wave *w, double t, testdata_kin *out)
{
    /* theta = theta0 + 2 pi [f0 tau + f1 tau^2 / 2
     *         + (df/2) tau_f (ln cosh((t - t_f)/tau_f) - ln cosh((t_ref - t_f)/tau_f))],
     * tau = t - t_ref: the exact integral of f. */
    double tau = t - w->t_ref_s;
    double integral = w->f0_hz * tau + 0.5 * w->f1_hz_per_s * tau * tau;
    double dfdt = w->f1_hz_per_s;
    if (w->df_hz != 0.0) {
        double u = (t - w->t_f_s) / w->tau_f_s;
        double u0 = (w->t_ref_s - w->t_f_s) / w->tau_f_s;
        integral += 0.5 * w->df_hz * w->tau_f_s * (lncosh(u) - lncosh(u0));
        double th = tanh(u);
        dfdt += 0.5 * w->df_hz * (1.0 - th * th) / w->tau_f_s;
    }
    out->v = w->phase0_rad + 2.0 * M_PI * integral;
    out->d1 = 2.0 * M_PI * testdata_wave_frequency(w, t);
    out->d2 = 2.0 * M_PI * dfdt;
}

void testdata_wave_eval(const testdata_wave *w, double t, double phase_rad, double scale,
                        testdata_kin *out)
{
    testdata_kin a, th;
    testdata_wave_envelope(w, t, &a);
    if (a.v == 0.0 && a.d1 == 0.0 && a.d2 == 0.0) {
        out->v = out->d1 = out->d2 = 0.0;
        return;
    }
    testdata_wave_theta(w, t, &th);
    double s = sin(th.v + phase_rad), c = cos(th.v + phase_rad);
    /* s = A sin, s' = A' sin + A th' cos,
     * s'' = (A'' - A th'^2) sin + (2 A' th' + A th'') cos. */
    out->v = scale * a.v * s;
    out->d1 = scale * (a.d1 * s + a.v * th.d1 * c);
    out->d2 = scale * ((a.d2 - a.v * th.d1 * th.d1) * s +
                       (2.0 * a.d1 * th.d1 + a.v * th.d2) * c);
}

static void kin_add(testdata_kin *acc, const testdata_kin *x)
{
    acc->v += x->v;
    acc->d1 += x->d1;
    acc->d2 += x->d2;
}

void testdata_motion_eval(const testdata_scenario *scn, double t, testdata_motion *m)
{
    const testdata_kin zero = {0.0, 0.0, 0.0};
    m->psi = m->phi = m->y_c = m->y_axle = m->x_axle = m->y_aircraft = zero;
    const testdata_event *ev = &scn->event;
    if (ev->present) {
        const double deg = SHIMMY_RAD_PER_DEG;
        testdata_wave_eval(&ev->yaw, t, 0.0, 1.0, &m->psi);
        testdata_wave_eval(&ev->yaw, t, ev->xi_deg * deg, ev->eta_m, &m->y_c);
        if (ev->roll_ratio != 0.0)
            testdata_wave_eval(&ev->yaw, t, ev->roll_phase_deg * deg, ev->roll_ratio,
                               &m->phi);
        /* y_axle = y_c - R phi (DESIGN.md section 3). */
        double r = scn->loaded_radius_m;
        m->y_axle.v = m->y_c.v - r * m->phi.v;
        m->y_axle.d1 = m->y_c.d1 - r * m->phi.d1;
        m->y_axle.d2 = m->y_c.d2 - r * m->phi.d2;
    }
    for (size_t i = 0; i < scn->n_waves; i++) {
        testdata_kin k;
        testdata_wave_eval(&scn->fore_aft[i], t, 0.0, 1.0, &k);
        kin_add(&m->x_axle, &k);
    }
    for (size_t i = 0; i < scn->n_sines; i++) {
        const testdata_sine *s = &scn->lateral[i];
        double w = 2.0 * M_PI * s->f_hz, arg = w * t + s->phase_rad;
        m->y_aircraft.v += s->amp * sin(arg);
        m->y_aircraft.d1 += s->amp * w * cos(arg);
        m->y_aircraft.d2 -= s->amp * w * w * sin(arg);
    }
    m->ax_aircraft = testdata_ground_accel(scn, t);
}

double testdata_event_frequency(const testdata_scenario *scn, double t)
{
    return testdata_wave_frequency(&scn->event.yaw, t);
}

double testdata_event_wavelength(const testdata_scenario *scn, double t)
{
    return testdata_ground_speed(scn, t) / testdata_event_frequency(scn, t);
}
