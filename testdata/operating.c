/* operating.c - the operating conditions of the landing: ground speed with
 * the deceleration of lift dumpers and reversers, wheel spin-up at
 * touchdown (asymmetric, with a bounce as in figure 6.6), strut deflection
 * with a bumpy touchdown and settling (figure 6.5) and the strut's gas
 * pressure from eq. 5.1. */
#include "testdata/testdata.h"
#include "testdata/td_internal.h"

#include <math.h>

/* tau ln(1 + exp(x)), computed without overflow. */
static double softplus(double x, double tau)
{
    return tau * (x > 0.0 ? x + log1p(exp(-x)) : log1p(exp(x)));
}

double testdata_ground_speed(const testdata_scenario *scn, double t)
{
    const testdata_speed_law *s = &scn->speed;
    double t_td = scn->landing.t_td1_s;
    double v = s->v_td_mps - s->d1_mps2 * (t - t_td);
    if (s->d2_mps2 != s->d1_mps2)
        v -= (s->d2_mps2 - s->d1_mps2) *
             (softplus((t - s->t_b_s) / s->tau_b_s, s->tau_b_s) -
              softplus((t_td - s->t_b_s) / s->tau_b_s, s->tau_b_s));
    return v;
}

double testdata_ground_accel(const testdata_scenario *scn, double t)
{
    const testdata_speed_law *s = &scn->speed;
    double a = -s->d1_mps2;
    if (s->d2_mps2 != s->d1_mps2)
        a -= (s->d2_mps2 - s->d1_mps2) / (1.0 + exp(-(t - s->t_b_s) / s->tau_b_s));
    return a;
}

int testdata_on_ground(const testdata_scenario *scn, double t)
{
    const testdata_landing *l = &scn->landing;
    if (t < l->t_td1_s)
        return 0;
    return !(l->bounce && t >= l->t_lo1_s && t < l->t_td2_s);
}

static double smooth(double u)
{
    double s, ds, dds;
    td_smoothstep(u, &s, &ds, &dds);
    return s;
}

double testdata_wheel_speed(const testdata_scenario *scn, int wheel, double t)
{
    const testdata_landing *l = &scn->landing;
    const testdata_wheels *w = &scn->wheels;
    double re = scn->rolling_radius_m, su = w->spinup_s[wheel];
    if (t < l->t_td1_s)
        return 0.0;
    if (!l->bounce)
        return smooth((t - l->t_td1_s) / su) * testdata_ground_speed(scn, t) / re;
    double frac = w->first_fraction[wheel];
    if (t < l->t_lo1_s)
        return smooth((t - l->t_td1_s) / su) * frac * testdata_ground_speed(scn, t) / re;
    double w_lo = smooth((l->t_lo1_s - l->t_td1_s) / su) * frac *
                  testdata_ground_speed(scn, l->t_lo1_s) / re;
    if (t < l->t_td2_s)
        return w_lo * exp(-(t - l->t_lo1_s) / w->air_tau_s);
    double w0 = w_lo * exp(-(l->t_td2_s - l->t_lo1_s) / w->air_tau_s);
    double s = smooth((t - l->t_td2_s) / su);
    return (1.0 - s) * w0 + s * testdata_ground_speed(scn, t) / re;
}

double testdata_strut_deflection(const testdata_scenario *scn, double t)
{
    if (!testdata_on_ground(scn, t))
        return 0.0;
    const testdata_strut *st = &scn->strut;
    const testdata_landing *l = &scn->landing;
    double s = 0.0;
    for (size_t i = 0; i < st->n_bumps; i++) {
        const testdata_bump *b = &st->bumps[i];
        if (t >= b->t0_s && t <= b->t0_s + b->duration_s) {
            double x = sin(M_PI * (t - b->t0_s) / b->duration_s);
            s += b->height_m * x * x;
        }
    }
    double t_last = l->bounce ? l->t_td2_s : l->t_td1_s;
    if (t >= t_last)
        s += st->ext_m * smooth((t - t_last) / st->settle_s);
    if (st->rise_m != 0.0)
        s += st->rise_m * 0.5 * (1.0 + tanh((t - st->t_f_s) / st->tau_f_s));
    if (st->dump_m != 0.0)
        s += st->dump_m * smooth((t - st->t_dump_s) / st->dump_s);
    return s;
}

double testdata_strut_pressure(const testdata_strut *st, double s_m)
{
    /* Eq. 5.1: F_s = P0 A0 (V0 / (V0 - A0 dl))^n - P_b A0; the gauge pressure
     * of the gas is F_s / A0. */
    return st->p0_pa * pow(st->v0_m3 / (st->v0_m3 - st->a0_m2 * s_m), st->n_poly) -
           st->pb_pa;
}
