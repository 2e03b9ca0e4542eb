/* describing.c - harmonic-balance linearisations of the non-linear elements
 * (thesis eq. 5.3-5.7, 5.13-5.19) and a direct numerical harmonic balance. */
#include "model/nonlinear.h"

#include <math.h>

double model_df_freeplay(double a_m, double a_fp)
{
    if (!(a_m > a_fp))
        return 0.0;
    /* Dead zone of half width a_fp: the first Fourier coefficient of
     * dz(a_m sin wt) over a_m, the classical describing function. */
    double r = a_fp / a_m;
    return 1.0 - (2.0 / M_PI) * (asin(r) + r * sqrt(1.0 - r * r));
}

double model_df_freeplay_eq53(double a_m, double a_fp)
{
    return a_m > a_fp ? 1.0 - a_fp / a_m : 0.0; /* eq. 5.3 */
}

double model_df_freeplay_eq54(double a_m, double a_fp)
{
    double r = a_fp / a_m;
    return a_m > a_fp ? 1.0 - r * r : 0.0; /* eq. 5.4 */
}

double model_df_friction(double f_w, double a_m, double omega)
{
    return 4.0 * f_w / (M_PI * omega * a_m); /* eq. 5.7 */
}

double model_preload_spring_force(double c_1, double c_2, double f_p, double x)
{
    double x_p = f_p / c_1, ax = fabs(x);
    if (ax <= x_p)
        return c_1 * x;
    double f = f_p + c_2 * (ax - x_p);
    return x < 0.0 ? -f : f;
}

double model_df_preload_spring(double c_1, double c_2, double f_p, double a_m)
{
    if (a_m <= f_p / c_1)
        return c_1;
    double th = asin(f_p / (a_m * c_1)); /* eq. 5.15 */
    double s2 = sin(2.0 * th);
    /* eq. 5.14 */
    return (a_m * a_m * c_1 * (2.0 * th - s2) + a_m * a_m * c_2 * (M_PI - 2.0 * th + s2) +
            4.0 * f_p * a_m * cos(th) * (1.0 - c_2 / c_1)) /
           (a_m * a_m * M_PI);
}

double model_df_quadratic_damping(double k_q, double a_m, double omega)
{
    return 8.0 / (3.0 * M_PI) * a_m * k_q * omega; /* eq. 5.19 */
}

void model_df_numeric(model_df_force_fn force, void *ctx, double a_m, double omega,
                      size_t n_points, double *c_eq, double *k_eq)
{
    /* Over one period int x^2 dt = a_m^2 T / 2 and int x'^2 dt = (a_m w)^2 T / 2
     * (eq. 5.13, 5.17); the midpoint rule in the phase theta = w t. */
    double sx = 0.0, sv = 0.0;
    for (size_t i = 0; i < n_points; i++) {
        double th = 2.0 * M_PI * ((double)i + 0.5) / (double)n_points;
        double x = a_m * sin(th), v = a_m * omega * cos(th);
        double f = force(ctx, x, v);
        sx += f * x;
        sv += f * v;
    }
    double mean_x2 = 0.5 * a_m * a_m, mean_v2 = 0.5 * (a_m * omega) * (a_m * omega);
    *c_eq = sx / (double)n_points / mean_x2;
    *k_eq = sv / (double)n_points / mean_v2;
}
