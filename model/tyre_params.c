/*
 * tyre_params.c - tyre parameters from load (thesis section 4.6) and the
 * strut force (section 5.1, eq. 5.1). Each is a small empirical formula; the
 * value is returned only when every input is in its valid range and the
 * result is physical (positive), so a wrong unit shows up as an error rather
 * than as a silently odd number.
 */
#include <math.h>

#include "model/tyre_params.h"

static shimmy_status pos(const char *fn, const char *what, double x, char *err,
                         size_t errlen)
{
    if (!(isfinite(x) && x > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: %s = %g: must be > 0",
                           fn, what, x);
    return SHIMMY_OK;
}

static shimmy_status nonneg(const char *fn, const char *what, double x, char *err,
                            size_t errlen)
{
    if (!(isfinite(x) && x >= 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: %s = %g: must be >= 0",
                           fn, what, x);
    return SHIMMY_OK;
}

/* R0 > 0 and 0 <= delta < 2 R0 (a deflection beyond the diameter is a unit error) */
static shimmy_status deflection(const char *fn, double r0, double delta, char *err,
                                size_t errlen)
{
    shimmy_status st;
    if ((st = pos(fn, "R0 (unloaded radius, m)", r0, err, errlen)) ||
        (st = nonneg(fn, "delta (tyre deflection, m)", delta, err, errlen)))
        return st;
    if (delta >= 2 * r0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: delta = %g m is not below the tyre diameter 2 R0 = %g m",
                           fn, delta, 2 * r0);
    return SHIMMY_OK;
}

static shimmy_status pressures(const char *fn, double w_t, double p, double p_r, char *err,
                               size_t errlen)
{
    shimmy_status st;
    if ((st = pos(fn, "w_t (tyre width, m)", w_t, err, errlen)) ||
        (st = pos(fn, "p (inflation pressure, Pa)", p, err, errlen)) ||
        (st = pos(fn, "p_r (rated pressure, Pa)", p_r, err, errlen)))
        return st;
    return SHIMMY_OK;
}

static shimmy_status positive_result(const char *fn, const char *what, double x,
                                     double *out, char *err, size_t errlen)
{
    if (!(isfinite(x) && x > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: %s = %g is not positive: the deflection is outside the "
                           "range of the formula", fn, what, x);
    *out = x;
    return SHIMMY_OK;
}

shimmy_status model_tyre_half_contact_sh(double r0, double delta, double *a, char *err,
                                         size_t errlen)
{
    shimmy_status st = deflection("eq. 4.83", r0, delta, err, errlen);
    if (st)
        return st;
    double x = delta / (2 * r0);
    *a = 1.7 * r0 * sqrt(x - x * x); /* eq. 4.83 */
    return SHIMMY_OK;
}

shimmy_status model_tyre_half_contact(double r0, double delta, double r_a1, double r_a2,
                                      double *a, char *err, size_t errlen)
{
    shimmy_status st;
    if ((st = deflection("eq. 4.85", r0, delta, err, errlen)) ||
        (st = pos("eq. 4.85", "r_a1", r_a1, err, errlen)) ||
        (st = pos("eq. 4.85", "r_a2", r_a2, err, errlen)))
        return st;
    double x = delta / r0;
    *a = r_a1 * r0 * (x + r_a2 * sqrt(x)); /* eq. 4.85 */
    return SHIMMY_OK;
}

shimmy_status model_tyre_cornering_stiffness(double w_t, double p, double p_r, double r0,
                                             double delta, double *cfa, char *err,
                                             size_t errlen)
{
    shimmy_status st;
    if ((st = pressures("eq. 4.86", w_t, p, p_r, err, errlen)) ||
        (st = deflection("eq. 4.86", r0, delta, err, errlen)))
        return st;
    double x = delta / (2 * r0);
    double f = x <= 0.0875 ? 1.2 * x - 8.8 * x * x : 0.0674 - 0.34 * x; /* eq. 4.86 */
    return positive_result("eq. 4.86", "C_f,alpha", 57.0 * w_t * w_t * (p + 0.44 * p_r) * f,
                           cfa, err, errlen);
}

shimmy_status model_tyre_relaxation_sh(double w_t, double p, double p_r, double r0,
                                       double delta, double *sigma, char *err,
                                       size_t errlen)
{
    shimmy_status st;
    if ((st = pressures("eq. 4.88", w_t, p, p_r, err, errlen)) ||
        (st = deflection("eq. 4.88", r0, delta, err, errlen)))
        return st;
    double x = delta / (2 * r0), f; /* eq. 4.88 */
    if (x <= 0.053)
        f = 11.0 * x;
    else if (x <= 0.068)
        f = 64.0 * x - 500.0 * x * x - 1.4045;
    else
        f = 0.9075 - 4.0 * x;
    return positive_result("eq. 4.88", "sigma", w_t * (2.8 - 0.8 * p / p_r) * f, sigma, err,
                           errlen);
}

shimmy_status model_tyre_relaxation_alsobrook(double r0, double delta, double delta_max,
                                              double *sigma, char *err, size_t errlen)
{
    shimmy_status st;
    if ((st = pos("eq. 4.89", "R0 (unloaded radius, m)", r0, err, errlen)) ||
        (st = pos("eq. 4.89", "delta_max (bottoming deflection, m)", delta_max, err,
                  errlen)) ||
        (st = nonneg("eq. 4.89", "delta (tyre deflection, m)", delta, err, errlen)))
        return st;
    if (delta > delta_max)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "eq. 4.89: delta = %g m exceeds delta_max = %g m", delta,
                           delta_max);
    *sigma = 3.106 * r0 * pow(100.0 * delta / delta_max, 0.624); /* eq. 4.89 */
    return SHIMMY_OK;
}

shimmy_status model_tyre_relaxation_string(double cfa, double c_v, double a, double *sigma,
                                           char *err, size_t errlen)
{
    shimmy_status st;
    if ((st = pos("eq. 4.90", "C_f,alpha (N/rad)", cfa, err, errlen)) ||
        (st = pos("eq. 4.90", "c_v (N/m)", c_v, err, errlen)) ||
        (st = nonneg("eq. 4.90", "a (m)", a, err, errlen)))
        return st;
    return positive_result("eq. 4.90", "sigma", cfa / c_v - a, sigma, err, errlen);
}

shimmy_status model_tyre_lateral_stiffness(double w_t, double p, double p_r, double delta,
                                           double *c_v, char *err, size_t errlen)
{
    shimmy_status st;
    if ((st = pressures("eq. 4.91", w_t, p, p_r, err, errlen)) ||
        (st = nonneg("eq. 4.91", "delta (tyre deflection, m)", delta, err, errlen)))
        return st;
    return positive_result("eq. 4.91", "c_v",
                           2.0 * w_t * (p + 0.24 * p_r) * (1.0 - 0.7 * delta / w_t), c_v,
                           err, errlen);
}

double model_tyre_pneumatic_trail(double a, double factor)
{
    return factor * a;
}

shimmy_status model_strut_force(double p0, double p_b, double a0, double v0, double dl,
                                double n, double *force, char *err, size_t errlen)
{
    shimmy_status st;
    if ((st = pos("eq. 5.1", "P0 (precharge pressure, Pa)", p0, err, errlen)) ||
        (st = nonneg("eq. 5.1", "P_b (ambient pressure, Pa)", p_b, err, errlen)) ||
        (st = pos("eq. 5.1", "A0 (piston area, m^2)", a0, err, errlen)) ||
        (st = pos("eq. 5.1", "V0 (initial air volume, m^3)", v0, err, errlen)) ||
        (st = nonneg("eq. 5.1", "deflection (m)", dl, err, errlen)))
        return st;
    if (!(isfinite(n) && n >= 1.0 && n <= 2.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "eq. 5.1: polytropic coefficient n = %g: must be in [1, 2]", n);
    double vol = v0 - a0 * dl;
    if (!(vol > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "eq. 5.1: deflection %g m compresses the air volume %g m^3 to "
                           "nothing (A0 dl = %g m^3)", dl, v0, a0 * dl);
    *force = p0 * a0 * pow(v0 / vol, n) - p_b * a0; /* eq. 5.1 */
    return SHIMMY_OK;
}

shimmy_status model_strut_force_pressure(double p, double p_b, double a0, double *force,
                                         char *err, size_t errlen)
{
    shimmy_status st;
    if ((st = nonneg("strut force", "p (strut pressure, Pa)", p, err, errlen)) ||
        (st = nonneg("strut force", "P_b (ambient pressure, Pa)", p_b, err, errlen)) ||
        (st = pos("strut force", "A0 (piston area, m^2)", a0, err, errlen)))
        return st;
    *force = (p - p_b) * a0; /* pressure term of eq. 5.1 */
    return SHIMMY_OK;
}
