/* landing.c - touchdown, lift-off and wheel spin-up from the operating
 * channels (identify/landing.h): threshold crossings that must
 * hold for a short time, interpolated between samples. */
#include "identify/identify.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define TWO_PI 6.28318530717958647692

void ident_landing_params_init(ident_landing_params *p)
{
    p->strut_threshold_m = 0.002;
    p->min_air_s = 0.05;
    p->wheel_fraction = 0.05;
    p->spinup_fraction = 0.9;
    p->hold_s = 0.01;
    p->v_min_mps = 2.0;
}

#define ROW(key, unit, field, lo, hi, flags, help)                                         \
    {key, unit, SHIMMY_P_DOUBLE, offsetof(ident_landing_params, field), lo, hi, flags, 0, help}

/* In the order of the summary's landing.settings. */
const shimmy_param ident_landing_params_table[] = {
    ROW("strut_threshold_m", "m", strut_threshold_m, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "on the ground: strut deflection above this"),
    ROW("min_air_s", "s", min_air_s, 0, INFINITY, 0,
        "lift-off: the strut below its threshold at least this long"),
    ROW("wheel_fraction", "", wheel_fraction, 0, 1, SHIMMY_P_LO_OPEN | SHIMMY_P_HI_OPEN,
        "on the ground: a wheel's rim speed above this fraction of V (below spinup_fraction)"),
    ROW("spinup_fraction", "", spinup_fraction, 0, 1, SHIMMY_P_LO_OPEN,
        "spin-up: the rim speed reaches this fraction of V"),
    ROW("hold_s", "s", hold_s, 0, INFINITY, 0, "every condition held at least this long"),
    ROW("v_min_mps", "m/s", v_min_mps, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "wheel conditions only where the ground speed is above this"),
};
const size_t ident_landing_params_table_n =
    sizeof ident_landing_params_table / sizeof ident_landing_params_table[0];

/* A condition "margin > 0" on the samples: the strut deflection above its
 * threshold (wheel == NULL), or a wheel's rim speed above frac x V. */
typedef struct cond {
    const double *x;     /* strut (m) or wheel (rev/s) */
    const double *v;     /* ground speed, wheels only */
    double thr;          /* strut threshold (m) */
    double k;            /* wheels: 2 pi R_e */
    double frac, v_min;
    int wheel;
} cond;

/* Margin at sample i: > 0 where the condition holds, NaN where unknown. */
static double margin(const cond *c, size_t i)
{
    if (!c->wheel)
        return isfinite(c->x[i]) ? c->x[i] - c->thr : NAN;
    if (c->v == NULL || !isfinite(c->v[i]) || !(c->v[i] > c->v_min) || !isfinite(c->x[i]))
        return NAN;
    return c->k * c->x[i] - c->frac * c->v[i];
}

static int holds(const cond *c, size_t i, int want)
{
    double m = margin(c, i);
    return want ? m > 0.0 : m <= 0.0; /* NaN holds neither */
}

/* First i >= from where the condition equals `want` on hold consecutive
 * samples; n when none. */
static size_t first_held(const cond *c, size_t from, size_t n, size_t hold, int want)
{
    size_t run = 0;
    for (size_t i = from; i < n; i++) {
        run = holds(c, i, want) ? run + 1 : 0;
        if (run >= hold)
            return i + 1 - run;
    }
    return n;
}

/* Time where the margin crosses 0 between samples i - 1 and i (t[i] when the
 * sample before is unknown or i == 0). */
static double crossing(const cond *c, const double *t, size_t i)
{
    if (i == 0)
        return t[0];
    double m0 = margin(c, i - 1), m1 = margin(c, i);
    if (!isfinite(m0) || !isfinite(m1) || m0 == m1)
        return t[i];
    double u = m0 / (m0 - m1);
    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    return t[i - 1] + u * (t[i] - t[i - 1]);
}

static shimmy_status check(const ident_landing_params *p, char *err, size_t errlen)
{
    /* every field against its row; then what depends on two fields */
    shimmy_status st = shimmy_param_check(ident_landing_params_table,
                                          ident_landing_params_table_n, p, "landing", err,
                                          errlen);
    if (st != SHIMMY_OK)
        return st;
    if (!(p->wheel_fraction < p->spinup_fraction))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "landing: need 0 < wheel_fraction (%g) < spinup_fraction (%g) <= 1",
                           p->wheel_fraction, p->spinup_fraction);
    return SHIMMY_OK;
}

static size_t samples_for(double s, double dt)
{
    double k = ceil(s / dt - 1e-9);
    return k < 1.0 ? 1 : (size_t)k;
}

shimmy_status ident_landing_events(const double *t_s, size_t n, const double *strut_m,
                                   const double *v_mps, const double *const *wheel_hz,
                                   size_t n_wheels, double rolling_radius_m,
                                   const ident_landing_params *p, ident_landing *out,
                                   char *err, size_t errlen)
{
    ident_landing_params def;
    if (p == NULL) {
        ident_landing_params_init(&def);
        p = &def;
    }
    memset(out, 0, sizeof *out);
    out->t_touchdown_s = NAN;
    out->touchdown_by = "";
    for (size_t k = 0; k < IDENT_LANDING_MAX_CONTACTS; k++)
        out->t_contact_s[k] = out->t_liftoff_s[k] = NAN;
    for (size_t k = 0; k < IDENT_MOTION_MAX_WHEELS; k++)
        out->t_spinup_s[k] = NAN;
    shimmy_status st = check(p, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (n < 2 || t_s == NULL || !(t_s[n - 1] > t_s[0]))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "landing: need at least 2 samples with increasing times (got %zu)",
                           n);
    if (n_wheels > IDENT_MOTION_MAX_WHEELS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "landing: %zu wheels, at most %d", n_wheels,
                           IDENT_MOTION_MAX_WHEELS);
    double dt = (t_s[n - 1] - t_s[0]) / (double)(n - 1);
    size_t hold = samples_for(p->hold_s, dt), air = samples_for(p->min_air_s, dt);
    if (air < hold)
        air = hold;

    /* Strut contacts: on-runs separated by off-runs of at least min_air_s. */
    double t_strut = NAN;
    if (strut_m != NULL) {
        cond c = {strut_m, NULL, p->strut_threshold_m, 0.0, 0.0, 0.0, 0};
        size_t i = first_held(&c, 0, n, hold, 1);
        if (i == 0)
            out->on_ground_at_start = 1;
        while (i < n && out->n_contacts < IDENT_LANDING_MAX_CONTACTS) {
            size_t k = out->n_contacts++;
            out->t_contact_s[k] = i == 0 ? NAN : crossing(&c, t_s, i);
            size_t j = first_held(&c, i, n, air, 0);
            if (j >= n)
                break;
            out->t_liftoff_s[k] = crossing(&c, t_s, j);
            i = first_held(&c, j, n, hold, 1);
        }
        if (!out->on_ground_at_start && out->n_contacts > 0)
            t_strut = out->t_contact_s[0];
    }

    /* Wheels: first on the ground, and spin-up. */
    double t_wheel = NAN;
    int wheels = wheel_hz != NULL && n_wheels > 0 && v_mps != NULL &&
                 isfinite(rolling_radius_m) && rolling_radius_m > 0.0;
    out->n_wheels = wheels ? n_wheels : 0;
    for (size_t w = 0; w < out->n_wheels; w++) {
        if (wheel_hz[w] == NULL)
            continue;
        cond c = {wheel_hz[w], v_mps, 0.0, TWO_PI * rolling_radius_m, p->wheel_fraction,
                  p->v_min_mps, 1};
        size_t i = first_held(&c, 0, n, hold, 1);
        if (i == 0)
            out->on_ground_at_start = 1;
        else if (i < n) {
            double tw = crossing(&c, t_s, i);
            if (!(tw >= t_wheel))
                t_wheel = tw;
        }
        c.frac = p->spinup_fraction;
        i = first_held(&c, 0, n, hold, 1);
        if (i > 0 && i < n)
            out->t_spinup_s[w] = crossing(&c, t_s, i);
    }

    if (!out->on_ground_at_start) {
        if (isfinite(t_strut) && !(t_wheel < t_strut)) {
            out->t_touchdown_s = t_strut;
            out->touchdown_by = "strut deflection";
        } else if (isfinite(t_wheel)) {
            out->t_touchdown_s = t_wheel;
            out->touchdown_by = "wheel speed";
        }
    }
    return SHIMMY_OK;
}

shimmy_status ident_landing_from_motion(const ident_motion *m, double rolling_radius_m,
                                        const ident_landing_params *p, ident_landing *out,
                                        char *err, size_t errlen)
{
    const double *w[IDENT_MOTION_MAX_WHEELS] = {NULL};
    size_t nw = m->n_wheels < IDENT_MOTION_MAX_WHEELS ? m->n_wheels : IDENT_MOTION_MAX_WHEELS;
    for (size_t k = 0; k < nw; k++)
        w[k] = m->wheel_hz[k];
    return ident_landing_events(m->t_s, m->n, m->strut_m, m->v_mps, w, nw, rolling_radius_m,
                                p, out, err, errlen);
}
